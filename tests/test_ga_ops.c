/* test_ga_ops.c - the genetic operators with scripted decisions: known
 * parents give known children, Pm = 0 changes nothing, Pm = 1 changes every
 * gene that can change, offspring always validate, tournaments pick the
 * best of the drawn; and the random initialisation of the paper. */
#include "ga_test_rand.h"

#include <string.h>

#include "ga/ga_config.h"
#include "ga/ga_ops.h"
#include "ga/ga_rand.h"

static ga_ops_params_t paper_params(void)
{
    ga_config_t cfg;
    ga_config_default(&cfg);
    return ga_ops_params(&cfg);
}

static void random_genome(gnp_genome_t *g, uint64_t seed, const ga_ops_params_t *p)
{
    ga_rng_t rng;
    ga_rng_seed(&rng, seed);
    ga_genome_random(g, p, ga_rng_rand(&rng));
}

/* Give every Q value a distinct non-zero value, as after learning. */
static void fill_q(gnp_genome_t *g, int base)
{
    unsigned i, ip, q, c;
    int v = base;
    for (i = 0; i < g->n_nodes; i++) {
        if (g->node[i].kind == GNP_NODE_START) {
            continue;
        }
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            gnp_subnode_t *s = &g->node[i].sub[ip];
            s->q = (gnp_q12_t)(v++);
            for (q = 0; q < gnp_node_branches((gnp_node_kind_t)g->node[i].kind); q++) {
                for (c = 0; c < GNP_CONNECTIONS; c++) {
                    s->branch[q].q[c] = (gnp_q12_t)(v++);
                }
            }
        }
    }
    g->checksum = gnp_genome_checksum(g);
}

static void assert_valid(const gnp_genome_t *g)
{
    gnp_fault_t f;
    gnp_status_t st = gnp_genome_validate(g, &f);
    if (st != GNP_OK) {
        fail_msg("invalid genome: node %u sub %u: %s", f.node, f.sub, gnp_status_name(st));
    }
    assert_int_equal(g->checksum, gnp_genome_checksum(g));
}

static void test_init_follows_the_paper(void **state)
{
    ga_ops_params_t p = paper_params();
    gnp_genome_t g;
    unsigned i, ip, q, c, per_sensor[GNP_SENSORS] = {0}, per_wheel[GNP_WHEELS] = {0};
    (void)state;
    random_genome(&g, 7, &p);
    assert_valid(&g);
    assert_int_equal(g.n_nodes, 61);
    assert_int_equal(g.node[0].kind, GNP_NODE_START);
    assert_int_not_equal(g.node[0].sub[0].branch[0].target[0], 0);
    for (i = 1; i < 61; i++) {
        const gnp_node_t *n = &g.node[i];
        assert_int_equal(n->kind, i <= 40 ? GNP_NODE_JUDGMENT : GNP_NODE_PROCESSING);
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            const gnp_subnode_t *s = &n->sub[ip];
            /* per_node: both sub nodes carry the node's function. */
            assert_int_equal(s->function, n->sub[0].function);
            assert_int_equal(s->q, 0);
            if (n->kind == GNP_NODE_JUDGMENT) {
                assert_true(s->param[GNP_PARAM_BETA] >= 0);
                assert_true(s->param[GNP_PARAM_BETA] < s->param[GNP_PARAM_ALPHA]);
                assert_true(s->param[GNP_PARAM_ALPHA] <= GNP_SENSOR_MAX);
            } else {
                assert_in_range(s->param[GNP_PARAM_SPEED] + 10, 0, 20);
            }
            for (q = 0; q < gnp_node_branches((gnp_node_kind_t)n->kind); q++) {
                for (c = 0; c < GNP_CONNECTIONS; c++) {
                    assert_in_range(s->branch[q].target[c], 1, 60);
                    assert_int_equal(s->branch[q].q[c], 0);
                }
            }
        }
        if (n->kind == GNP_NODE_JUDGMENT) {
            per_sensor[n->sub[0].function]++;
            /* 5 consecutive nodes per sensor: nodes 1-5 judge s0, ... */
            assert_int_equal(n->sub[0].function, (i - 1) / 5);
        } else {
            per_wheel[n->sub[0].function]++;
        }
    }
    for (i = 0; i < GNP_SENSORS; i++) {
        assert_int_equal(per_sensor[i], 5);
    }
    assert_int_equal(per_wheel[GNP_WHEEL_RIGHT], 10);
    assert_int_equal(per_wheel[GNP_WHEEL_LEFT], 10);
}

/* Over many genomes, parameters and connections cover their whole ranges. */
static void test_init_covers_the_ranges(void **state)
{
    ga_ops_params_t p = paper_params();
    ga_rng_t rng;
    gnp_genome_t g;
    int speeds[21] = {0}, targets[61] = {0}, sensors[GNP_SENSORS] = {0};
    int min_beta = 1023, max_alpha = 0, k, i;
    (void)state;
    p.init_function = GA_INIT_RANDOM;
    ga_rng_seed(&rng, 99);
    for (k = 0; k < 200; k++) {
        ga_genome_random(&g, &p, ga_rng_rand(&rng));
        assert_valid(&g);
        for (i = 1; i < 61; i++) {
            const gnp_subnode_t *s = &g.node[i].sub[1];
            targets[s->branch[0].target[0]]++;
            if (g.node[i].kind == GNP_NODE_JUDGMENT) {
                sensors[s->function]++;
                if (s->param[0] < min_beta) {
                    min_beta = s->param[0];
                }
                if (s->param[1] > max_alpha) {
                    max_alpha = s->param[1];
                }
            } else {
                speeds[s->param[0] + 10]++;
            }
        }
    }
    assert_int_equal(targets[0], 0);
    for (i = 1; i < 61; i++) {
        assert_true(targets[i] > 0);
    }
    for (i = 0; i < 21; i++) {
        assert_true(speeds[i] > 0);
    }
    for (i = 0; i < GNP_SENSORS; i++) {
        assert_true(sensors[i] > 0);
    }
    assert_true(min_beta < 10);
    assert_true(max_alpha > 1013);
}

/* The same seed gives the same genome (the run's reproducibility). */
static void test_init_is_deterministic(void **state)
{
    ga_ops_params_t p = paper_params();
    gnp_genome_t a, b;
    (void)state;
    random_genome(&a, 5, &p);
    random_genome(&b, 5, &p);
    assert_memory_equal(&a, &b, sizeof a);
    random_genome(&b, 6, &p);
    assert_int_not_equal(a.checksum, b.checksum);
}

static void test_crossover_exchanges_the_scripted_nodes(void **state)
{
    ga_ops_params_t p = paper_params();
    gnp_genome_t a, b, ca, cb;
    script_item_t items[61];
    script_rand_t s;
    unsigned i;
    (void)state;
    random_genome(&a, 1, &p);
    random_genome(&b, 2, &p);
    fill_q(&a, 100);
    fill_q(&b, -3000);
    /* One draw per node; draws below Pc = 0.1 exchange: nodes 0, 3, 60. */
    for (i = 0; i < 61; i++) {
        items[i] = (script_item_t)SCRIPT_UNIT(i == 0 || i == 3 || i == 60 ? 0.0999 : 0.1);
    }
    script_init(&s, items, 61);
    ga_crossover(&a, &b, 0.1, &s.base, &ca, &cb);
    assert_int_equal(s.pos, 61);
    for (i = 0; i < 61; i++) {
        int swapped = i == 0 || i == 3 || i == 60;
        assert_memory_equal(&ca.node[i], swapped ? &b.node[i] : &a.node[i], sizeof ca.node[i]);
        assert_memory_equal(&cb.node[i], swapped ? &a.node[i] : &b.node[i], sizeof cb.node[i]);
    }
    assert_valid(&ca);
    assert_valid(&cb);
}

static void test_crossover_extremes(void **state)
{
    ga_ops_params_t p = paper_params();
    gnp_genome_t a, b, ca, cb;
    script_rand_t s;
    (void)state;
    random_genome(&a, 3, &p);
    random_genome(&b, 4, &p);
    script_constant(&s, 0.5, 1);
    ga_crossover(&a, &b, 0.0, &s.base, &ca, &cb);
    assert_memory_equal(ca.node, a.node, sizeof a.node);
    assert_memory_equal(cb.node, b.node, sizeof b.node);
    script_constant(&s, 0.999999, 1);
    ga_crossover(&a, &b, 1.0, &s.base, &ca, &cb);
    assert_memory_equal(ca.node, b.node, sizeof b.node);
    assert_memory_equal(cb.node, a.node, sizeof a.node);
}

static void test_mutation_at_pm0_changes_nothing(void **state)
{
    ga_ops_params_t p = paper_params();
    gnp_genome_t g, orig;
    script_rand_t s;
    int k;
    (void)state;
    p.pm = 0.0;
    for (k = 0; k < 20; k++) {
        random_genome(&g, (uint64_t)(10 + k), &p);
        fill_q(&g, k);
        orig = g;
        /* unit() just below 1: every draw is as unlikely as it gets. */
        script_constant(&s, 0.9999999, (uint64_t)k);
        assert_int_equal(ga_mutate(&g, &p, &s.base), 0);
        assert_memory_equal(&g, &orig, sizeof g);
    }
}

/* Pm = 1: every gene with another valid value changes, and its Q value
 * is reset; nothing else changes. */
static void test_mutation_at_pm1_changes_every_gene(void **state)
{
    ga_ops_params_t p = paper_params();
    gnp_genome_t g, orig;
    script_rand_t s;
    unsigned i, ip, q, c, genes = 0, changed;
    (void)state;
    p.pm = 1.0;
    random_genome(&g, 21, &p);
    /* Edge parameters that cannot move one way. */
    g.node[1].sub[0].param[GNP_PARAM_BETA] = 0;
    g.node[1].sub[0].param[GNP_PARAM_ALPHA] = 1;
    g.node[2].sub[1].param[GNP_PARAM_BETA] = 1022;
    g.node[2].sub[1].param[GNP_PARAM_ALPHA] = 1023;
    fill_q(&g, 1);
    orig = g;
    script_constant(&s, 0.0, 77);
    changed = ga_mutate(&g, &p, &s.base);
    assert_valid(&g);
    assert_int_not_equal(g.node[0].sub[0].branch[0].target[0],
                         orig.node[0].sub[0].branch[0].target[0]);
    genes++;
    for (i = 1; i < 61; i++) {
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            const gnp_subnode_t *a = &orig.node[i].sub[ip], *b = &g.node[i].sub[ip];
            assert_int_not_equal(a->function, b->function);
            assert_int_equal(b->q, 0);
            genes++;
            if (orig.node[i].kind == GNP_NODE_JUDGMENT) {
                /* beta moves first (within 0..alpha-1), then alpha (within
                 * beta'+1..1023); only the edge cases keep one. */
                if (a->param[0] == 0 && a->param[1] == 1) {
                    /* beta cannot move; alpha moves to 2..1023 */
                    assert_int_equal(b->param[0], 0);
                    assert_int_not_equal(b->param[1], 1);
                    genes += 1;
                } else if (i == 2 && ip == 1) {
                    /* beta moves below 1022 so alpha can still move */
                    assert_int_not_equal(b->param[0], 1022);
                    assert_int_not_equal(b->param[1], 1023);
                    genes += 2;
                } else {
                    assert_int_not_equal(a->param[0], b->param[0]);
                    genes += 1;
                    if (b->param[0] <= 1021) {
                        assert_int_not_equal(a->param[1], b->param[1]);
                        genes += 1;
                    }
                }
            } else {
                assert_int_not_equal(a->param[0], b->param[0]);
                genes++;
            }
            for (q = 0; q < gnp_node_branches((gnp_node_kind_t)orig.node[i].kind); q++) {
                for (c = 0; c < GNP_CONNECTIONS; c++) {
                    assert_int_not_equal(a->branch[q].target[c], b->branch[q].target[c]);
                    assert_int_equal(b->branch[q].q[c], 0);
                    genes++;
                }
            }
        }
    }
    assert_int_equal(changed, genes);
}

/* A scripted mutation: exactly the genes whose draw is below Pm change,
 * to the scripted values. */
static void test_mutation_scripted(void **state)
{
    ga_ops_params_t p = paper_params();
    gnp_genome_t g, orig;
    script_item_t items[4096];
    script_rand_t s;
    size_t n = 0;
    unsigned ip, q, c;
    (void)state;
    p.pm = 0.01;
    p.judgment_nodes = 1;
    p.processing_nodes = 1;
    random_genome(&g, 8, &p);
    fill_q(&g, 50);
    orig = g;
    /* node 0: its connection hits; below(2 - 1) = 0 -> the other target. */
    items[n++] = (script_item_t)SCRIPT_UNIT(0.005);
    items[n++] = (script_item_t)SCRIPT_BELOW(0);
    /* node 1 (judgment): sub 0's function hits -> below(7) = 6. */
    for (ip = 0; ip < GNP_SUBNODES; ip++) {
        if (ip == 0) {
            items[n++] = (script_item_t)SCRIPT_UNIT(0.0);
            items[n++] = (script_item_t)SCRIPT_BELOW(6);
        } else {
            items[n++] = (script_item_t)SCRIPT_UNIT(0.5);
        }
        items[n++] = (script_item_t)SCRIPT_UNIT(0.5); /* beta */
        items[n++] = (script_item_t)SCRIPT_UNIT(0.5); /* alpha */
        for (q = 0; q < 2; q++) {
            for (c = 0; c < GNP_CONNECTIONS; c++) {
                items[n++] = (script_item_t)SCRIPT_UNIT(0.5);
            }
        }
    }
    /* node 2 (processing): sub 1's speed hits -> below(20) = 0 -> -10, or
     * -9 if it was -10 already. */
    for (ip = 0; ip < GNP_SUBNODES; ip++) {
        items[n++] = (script_item_t)SCRIPT_UNIT(0.5); /* function */
        if (ip == 1) {
            items[n++] = (script_item_t)SCRIPT_UNIT(0.0);
            items[n++] = (script_item_t)SCRIPT_BELOW(0);
        } else {
            items[n++] = (script_item_t)SCRIPT_UNIT(0.5);
        }
        for (c = 0; c < GNP_CONNECTIONS; c++) {
            items[n++] = (script_item_t)SCRIPT_UNIT(0.5);
        }
    }
    script_init(&s, items, n);
    assert_int_equal(ga_mutate(&g, &p, &s.base), 3);
    assert_int_equal(s.pos, n);
    assert_valid(&g);
    assert_int_equal(g.node[0].sub[0].branch[0].target[0],
                     orig.node[0].sub[0].branch[0].target[0] == 1 ? 2 : 1);
    assert_int_equal(g.node[1].sub[0].function, orig.node[1].sub[0].function == 7 ? 6 : 7);
    assert_int_equal(g.node[1].sub[0].q, 0);
    assert_int_equal(g.node[2].sub[1].param[0], orig.node[2].sub[1].param[0] == -10 ? -9 : -10);
    assert_int_equal(g.node[2].sub[1].q, 0);
    /* Everything else as it was. */
    g.node[0] = orig.node[0];
    g.node[1].sub[0].function = orig.node[1].sub[0].function;
    g.node[1].sub[0].q = orig.node[1].sub[0].q;
    g.node[2].sub[1].param[0] = orig.node[2].sub[1].param[0];
    g.node[2].sub[1].q = orig.node[2].sub[1].q;
    assert_memory_equal(g.node, orig.node, sizeof g.node);
}

/* With mutate_function off, function IDs never change, even at Pm = 1. */
static void test_mutation_can_keep_functions(void **state)
{
    ga_ops_params_t p = paper_params();
    gnp_genome_t g, orig;
    script_rand_t s;
    unsigned i, ip;
    (void)state;
    p.pm = 1.0;
    p.mutate_function = false;
    random_genome(&g, 31, &p);
    orig = g;
    script_constant(&s, 0.0, 3);
    ga_mutate(&g, &p, &s.base);
    assert_valid(&g);
    for (i = 1; i < 61; i++) {
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            assert_int_equal(g.node[i].sub[ip].function, orig.node[i].sub[ip].function);
        }
    }
}

/* Thousands of offspring of random parents, at all rates: all valid. */
static void test_offspring_always_validate(void **state)
{
    ga_ops_params_t p = paper_params();
    gnp_genome_t a, b, ca, cb;
    ga_rng_t rng;
    int k;
    (void)state;
    ga_rng_seed(&rng, 2024);
    for (k = 0; k < 600; k++) {
        p.pm = (double)(k % 7) / 6.0;
        p.pc = (double)(k % 5) / 4.0;
        p.mutate_function = k % 2 == 0;
        p.judgment_nodes = 1 + (uint32_t)(k % 40);
        p.processing_nodes = 1 + (uint32_t)(k % 19);
        ga_genome_random(&a, &p, ga_rng_rand(&rng));
        ga_genome_random(&b, &p, ga_rng_rand(&rng));
        ga_crossover(&a, &b, p.pc, ga_rng_rand(&rng), &ca, &cb);
        assert_valid(&ca);
        assert_valid(&cb);
        ga_mutate(&ca, &p, ga_rng_rand(&rng));
        assert_valid(&ca);
    }
}

static void test_tournament_picks_the_best_drawn(void **state)
{
    const double fitness[10] = {0.1, 0.9, 0.3, 0.5, 0.5, -0.2, 0.0, 0.7, 0.2, 0.95};
    const script_item_t draws[] = {SCRIPT_BELOW(2), SCRIPT_BELOW(7), SCRIPT_BELOW(5)};
    const script_item_t ties[] = {SCRIPT_BELOW(4), SCRIPT_BELOW(3), SCRIPT_BELOW(0)};
    const script_item_t one[] = {SCRIPT_BELOW(6)};
    script_rand_t s;
    (void)state;
    script_init(&s, draws, 3);
    assert_int_equal(ga_tournament(fitness, 10, 3, &s.base), 7);
    assert_int_equal(s.pos, 3);
    /* Among equals the first drawn wins. */
    script_init(&s, ties, 3);
    assert_int_equal(ga_tournament(fitness, 10, 3, &s.base), 4);
    script_init(&s, one, 1);
    assert_int_equal(ga_tournament(fitness, 10, 1, &s.base), 6);
}

static void test_clear_q(void **state)
{
    ga_ops_params_t p = paper_params();
    gnp_genome_t g, fresh;
    (void)state;
    random_genome(&g, 12, &p);
    fresh = g;
    fill_q(&g, 9);
    ga_genome_clear_q(&g);
    assert_memory_equal(&g, &fresh, sizeof g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_init_follows_the_paper),
        cmocka_unit_test(test_init_covers_the_ranges),
        cmocka_unit_test(test_init_is_deterministic),
        cmocka_unit_test(test_crossover_exchanges_the_scripted_nodes),
        cmocka_unit_test(test_crossover_extremes),
        cmocka_unit_test(test_mutation_at_pm0_changes_nothing),
        cmocka_unit_test(test_mutation_at_pm1_changes_every_gene),
        cmocka_unit_test(test_mutation_scripted),
        cmocka_unit_test(test_mutation_can_keep_functions),
        cmocka_unit_test(test_offspring_always_validate),
        cmocka_unit_test(test_tournament_picks_the_best_drawn),
        cmocka_unit_test(test_clear_q),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
