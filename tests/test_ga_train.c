/* test_ga_train.c - evaluation and whole runs on the simulator, with tiny
 * settings: thread counts give identical results, the elite's recorded
 * fitness is re-measured exactly with its seeds and never drops in the
 * log, a run stopped and resumed (or extended) equals the uninterrupted
 * one, and bad input is refused before anything is written. */
#include "gnp_test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "ga/ga_checkpoint.h"
#include "ga/ga_config.h"
#include "ga/ga_eval.h"
#include "ga/ga_population.h"
#include "ga/ga_rand.h"
#include "ga/ga_train.h"
#include "io/io_file.h"
#include "io/io_genome.h"

static char tmpdir[] = "/tmp/test_ga_train_XXXXXX";

static int setup(void **state)
{
    (void)state;
    return mkdtemp(tmpdir) == NULL ? -1 : 0;
}

static int teardown(void **state)
{
    char cmd[128];
    (void)state;
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

static void tiny_config(ga_config_t *cfg)
{
    char err[GA_ERR_LEN];
    ga_config_default(cfg);
    if (ga_config_load(cfg, "configs/tiny.ini", err, sizeof err) != 0 ||
        ga_config_check(cfg, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    cfg->steps = 100;
    cfg->population = 10;
    cfg->generations = 5;
    cfg->checkpoint_every = 2;
}

static void random_population(ga_population_t *pop, const ga_config_t *cfg)
{
    ga_ops_params_t p = ga_ops_params(cfg);
    ga_rng_t rng;
    assert_int_equal(ga_population_alloc(pop, cfg->population), 0);
    ga_rng_seed(&rng, cfg->seed);
    ga_population_random(pop, &p, ga_rng_rand(&rng));
}

static void test_threads_give_identical_evaluations(void **state)
{
    ga_config_t cfg;
    ga_population_t a, b;
    ga_evaluator_t *e1, *e2;
    char err[GA_ERR_LEN];
    uint64_t trials, steps;
    uint32_t k;
    int learned_something = 0;
    (void)state;
    tiny_config(&cfg);
    cfg.trials = 2;
    random_population(&a, &cfg);
    random_population(&b, &cfg);
    e1 = ga_evaluator_new(&cfg, 1, NULL, err, sizeof err);
    e2 = ga_evaluator_new(&cfg, 2, NULL, err, sizeof err);
    assert_non_null(e1);
    assert_non_null(e2);
    assert_int_equal(ga_evaluator_threads(e2), 2);
    assert_int_equal(ga_evaluate_population(e1, &a, 3, &trials, &steps, err, sizeof err), 0);
    assert_int_equal(trials, 20);
    assert_int_equal(steps, 2000);
    assert_int_equal(ga_evaluate_population(e2, &b, 3, &trials, &steps, err, sizeof err), 0);
    for (k = 0; k < cfg.population; k++) {
        assert_true(a.ind[k].evaluated);
        assert_true(a.ind[k].fitness == b.ind[k].fitness);
        assert_true(a.ind[k].fitness >= -1.0 && a.ind[k].fitness <= 1.0);
        assert_memory_equal(&a.ind[k].learned, &b.ind[k].learned, sizeof(gnp_genome_t));
        learned_something |= memcmp(a.ind[k].learned.node, a.ind[k].genome.node,
                                    sizeof a.ind[k].genome.node) != 0;
        assert_int_equal(a.ind[k].eval_gen, 3);
        assert_int_equal(a.ind[k].eval_index, k);
    }
    /* On-line learning changed some Q values (written back by store_q). */
    assert_true(learned_something);
    /* Evaluated individuals are not evaluated again. */
    assert_int_equal(ga_evaluate_population(e1, &a, 4, &trials, &steps, err, sizeof err), 0);
    assert_int_equal(trials, 0);
    ga_population_free(&a);
    ga_population_free(&b);
    ga_evaluator_free(e1);
    ga_evaluator_free(e2);
}

/* A plain GNP (no learning) learns nothing; its learned genome is its
 * born one. */
static void test_method_gnp_does_not_learn(void **state)
{
    ga_config_t cfg;
    ga_population_t a;
    ga_evaluator_t *e;
    char err[GA_ERR_LEN];
    uint64_t trials, steps;
    uint32_t k;
    (void)state;
    tiny_config(&cfg);
    cfg.method = SIM_METHOD_GNP;
    random_population(&a, &cfg);
    e = ga_evaluator_new(&cfg, 2, NULL, err, sizeof err);
    assert_non_null(e);
    assert_int_equal(ga_evaluate_population(e, &a, 0, &trials, &steps, err, sizeof err), 0);
    for (k = 0; k < cfg.population; k++) {
        assert_memory_equal(a.ind[k].learned.node, a.ind[k].genome.node,
                            sizeof a.ind[k].genome.node);
    }
    ga_population_free(&a);
    ga_evaluator_free(e);
}

static void run_dir(char *out, size_t len, const char *name)
{
    snprintf(out, len, "%s/%s", tmpdir, name);
}

static void train_ok(const ga_config_t *cfg, const char *dir, uint32_t threads, bool resume)
{
    ga_train_options_t opt;
    ga_train_result_t res;
    char err[GA_ERR_LEN];
    int rc;
    ga_train_options_default(&opt);
    opt.run_dir = dir;
    opt.threads = threads;
    opt.resume = resume;
    rc = ga_train(cfg, &opt, &res, err, sizeof err);
    if (rc != GA_TRAIN_OK) {
        fail_msg("ga_train(%s): %d: %s", dir, rc, err);
    }
}

/* log.csv without the wall-clock columns (seconds, rates). */
static char *deterministic_log(const char *dir)
{
    char path[512], err[GA_ERR_LEN], *text, *out, *p, *o;
    size_t len;
    int field = 0;
    snprintf(path, sizeof path, "%s/log.csv", dir);
    if (io_file_read(path, 1u << 24, &text, &len, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    out = malloc(len + 1);
    assert_non_null(out);
    for (p = text, o = out; *p != '\0'; p++) {
        if (*p == '\n') {
            field = 0;
            *o++ = '\n';
        } else if (*p == ',') {
            if (++field < 5) {
                *o++ = ',';
            }
        } else if (field < 5) {
            *o++ = *p;
        }
    }
    *o = '\0';
    free(text);
    return out;
}

static char *read_text(const char *dir, const char *name)
{
    char path[512], err[GA_ERR_LEN], *text;
    size_t len;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    if (io_file_read(path, 1u << 24, &text, &len, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    return text;
}

/* The best column never decreases, and the elite's fitness, re-measured
 * with its recorded seeds from its born genome, is exactly what was
 * logged. */
static void test_elite_never_gets_worse_and_remeasures_exactly(void **state)
{
    ga_config_t cfg;
    char dir[256], path[300], err[GA_ERR_LEN], *log, *line;
    double prev = -2.0, last = 0.0, again;
    ga_checkpoint_info_t info;
    ga_population_t pop;
    ga_evaluator_t *e;
    gnp_genome_t g;
    io_genome_meta_t meta;
    int rows = 0;
    (void)state;
    tiny_config(&cfg);
    cfg.generations = 8;
    run_dir(dir, sizeof dir, "elite");
    train_ok(&cfg, dir, 2, false);
    log = deterministic_log(dir);
    for (line = strchr(log, '\n') + 1; *line != '\0'; line = strchr(line, '\n') + 1) {
        unsigned gen;
        unsigned long long evals;
        double best;
        assert_int_equal(sscanf(line, "%u,%llu,%lf", &gen, &evals, &best), 3);
        assert_int_equal(gen, rows);
        assert_true(best >= prev);
        prev = last = best;
        rows++;
    }
    assert_int_equal(rows, 8);
    free(log);
    /* The final checkpoint holds generation 8, whose elite is the best of
     * generation 7. */
    snprintf(path, sizeof path, "%s/checkpoint.bin", dir);
    if (ga_checkpoint_load(path, &info, &pop, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    assert_int_equal(info.next_gen, 8);
    assert_int_equal(pop.ind[0].origin, 1 /* elite */);
    assert_true(fabs(pop.ind[0].fitness - last) < 5e-9);
    e = ga_evaluator_new(&cfg, 1, NULL, err, sizeof err);
    assert_non_null(e);
    assert_int_equal(ga_remeasure(e, &pop.ind[0], &again, err, sizeof err), 0);
    assert_true(again == pop.ind[0].fitness);
    /* best.json carries the same individual, with its learned Q values. */
    snprintf(path, sizeof path, "%s/best.json", dir);
    io_genome_meta_init(&meta);
    if (io_genome_load(path, &g, &meta, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    assert_true(meta.fitness == pop.ind[0].fitness);
    assert_int_equal(meta.generation, 7);
    assert_string_equal(meta.name, "tiny");
    assert_memory_equal(g.node, pop.ind[0].learned.node, sizeof g.node);
    io_genome_meta_free(&meta);
    ga_population_free(&pop);
    ga_evaluator_free(e);
}

/* ga.elite_reeval: each generation the elite runs its next trial (a fresh
 * seed of its own family) and its fitness is the mean of all its trials;
 * re-measuring gives that mean exactly; newborns are untouched by it, and
 * a run with it still resumes and threads to the same result. */
static void test_elite_reeval_averages_its_trials(void **state)
{
    ga_config_t cfg;
    ga_population_t pop;
    ga_evaluator_t *e;
    char err[GA_ERR_LEN];
    uint64_t trials, steps;
    double first, again, sum;
    uint32_t gen;
    (void)state;
    tiny_config(&cfg);
    cfg.elite_reeval = true;
    random_population(&pop, &cfg);
    e = ga_evaluator_new(&cfg, 2, NULL, err, sizeof err);
    assert_non_null(e);
    assert_int_equal(ga_evaluate_population(e, &pop, 0, &trials, &steps, err, sizeof err), 0);
    assert_int_equal(trials, cfg.population);
    assert_int_equal(pop.ind[3].trials, 1);
    first = pop.ind[3].fitness;
    sum = first;
    /* Make individual 3 the elite of the next generations: it is evaluated,
     * so only its next trial runs. */
    pop.ind[3].origin = GA_ORIGIN_ELITE;
    for (gen = 1; gen <= 3; gen++) {
        double f;
        assert_int_equal(ga_evaluate_population(e, &pop, gen, &trials, &steps, err, sizeof err), 0);
        assert_int_equal(trials, 1);
        assert_int_equal(pop.ind[3].trials, gen + 1);
        assert_int_equal(pop.ind[3].eval_gen, 0); /* its seeds stay its own */
        f = pop.ind[3].fitness_sum - sum; /* the new trial's fitness */
        sum = pop.ind[3].fitness_sum;
        assert_true(pop.ind[3].fitness == sum / (double)(gen + 1));
        assert_true(f >= -1.0 && f <= 1.0);
    }
    /* Different seeds: not all four trials scored the same (a random genome
     * in a noisy arena), and the mean is what re-measuring gives. */
    assert_true(pop.ind[3].fitness != first || sum != 4.0 * first);
    assert_int_equal(ga_remeasure(e, &pop.ind[3], &again, err, sizeof err), 0);
    assert_true(again == pop.ind[3].fitness);
    /* Off: the elite is not run again. */
    ga_evaluator_free(e);
    cfg.elite_reeval = false;
    e = ga_evaluator_new(&cfg, 1, NULL, err, sizeof err);
    assert_non_null(e);
    assert_int_equal(ga_evaluate_population(e, &pop, 4, &trials, &steps, err, sizeof err), 0);
    assert_int_equal(trials, 0);
    assert_int_equal(pop.ind[3].trials, 4);
    ga_evaluator_free(e);
    ga_population_free(&pop);
}

/* ga.validate: the chosen individual is one of the count fittest, its score
 * is the best mean among them, widening the field never lowers the score,
 * and the thread count does not matter. */
static void test_validation_picks_the_best_mean(void **state)
{
    ga_config_t cfg;
    ga_population_t pop;
    ga_evaluator_t *e1, *e2;
    char err[GA_ERR_LEN];
    uint64_t trials, steps;
    uint32_t order[4], k;
    ga_validation_t v, v2, v_one, v_all;
    int among = 0;
    (void)state;
    tiny_config(&cfg);
    random_population(&pop, &cfg);
    e1 = ga_evaluator_new(&cfg, 1, NULL, err, sizeof err);
    e2 = ga_evaluator_new(&cfg, 2, NULL, err, sizeof err);
    assert_non_null(e1);
    assert_non_null(e2);
    assert_int_equal(ga_evaluate_population(e1, &pop, 0, &trials, &steps, err, sizeof err), 0);
    ga_population_best(&pop, order, 4);
    for (k = 1; k < 4; k++) {
        assert_true(pop.ind[order[k]].fitness <= pop.ind[order[k - 1]].fitness);
    }
    assert_int_equal(ga_validate(e1, &pop, 4, &v, err, sizeof err), 0);
    assert_int_equal(ga_validate(e2, &pop, 4, &v2, err, sizeof err), 0);
    assert_int_equal(v.chosen, v2.chosen);
    assert_true(v.score == v2.score);
    for (k = 0; k < 4; k++) {
        among |= order[k] == v.chosen;
    }
    assert_true(among);
    assert_true(v.score >= -1.0 && v.score <= 1.0);
    /* No contact limit by default: every candidate qualifies. */
    assert_int_equal(v.candidates, 4);
    assert_int_equal(v.qualifying, 4);
    assert_true(v.qualified);
    assert_int_equal(ga_validate(e1, &pop, 1, &v_one, err, sizeof err), 0);
    assert_int_equal(v_one.chosen, order[0]);
    assert_true(v.score >= v_one.score);
    assert_int_equal(ga_validate(e1, &pop, 1000, &v_all, err, sizeof err), 0);
    assert_int_equal(v_all.candidates, cfg.population);
    assert_true(v_all.score >= v.score);
    ga_evaluator_free(e1);
    ga_evaluator_free(e2);
    ga_population_free(&pop);
}

/* What ga_eval.h says one candidate's validation is, computed here from
 * the episodes themselves: start s, trial t with the seed
 * ga_seed_mix(seed, GA_VALIDATION_GEN, index, s + n_starts * t), for
 * ga.validate_steps steps; the mean score, and the largest contact share
 * of one start. */
typedef struct {
    uint32_t index;
    double score, contact;
} reference_t;

static reference_t reference_candidate(const ga_config_t *cfg, const sim_arena_t *arena,
                                       sim_pool_t *pool, const ga_population_t *pop, uint32_t index)
{
    reference_t r = {index, 0.0, 0.0};
    uint32_t s, t;
    for (s = 0; s < arena->n_starts; s++) {
        uint64_t contact = 0, steps = 0;
        for (t = 0; t < cfg->validate_trials; t++) {
            sim_job_t job;
            memset(&job, 0, sizeof job);
            job.episode = sim_episode_default();
            job.episode.genome = &pop->ind[index].learned;
            job.episode.learn = ga_config_learning(cfg);
            job.episode.steps = cfg->validate_steps;
            job.episode.noise_sigma = cfg->sensor_noise;
            job.episode.signal = cfg->signal;
            job.episode.score = cfg->score;
            job.episode.seed = ga_seed_mix(cfg->seed, GA_VALIDATION_GEN, index, s + arena->n_starts * t);
            job.episode.start = arena->start[s].pose;
            sim_pool_run(pool, &job, 1);
            assert_int_equal(job.status, SIM_EPISODE_OK);
            assert_int_equal(job.result.steps, cfg->validate_steps);
            r.score += job.result.fitness;
            contact += job.result.contact_steps;
            steps += job.result.steps;
        }
        if ((double)contact / (double)steps > r.contact) {
            r.contact = (double)contact / (double)steps;
        }
    }
    r.score /= (double)arena->n_starts * cfg->validate_trials;
    return r;
}

/* The rule of ga_eval.h over the references (in fitness order). */
static uint32_t reference_choice(const reference_t *ref, uint32_t n, double limit, uint32_t *qualifying)
{
    uint32_t k, best = 0;
    *qualifying = 0;
    for (k = 0; k < n; k++) {
        bool q = ref[k].contact <= limit, bq = ref[best].contact <= limit;
        *qualifying += q ? 1u : 0u;
        if (k == 0) {
            continue;
        }
        if (q != bq ? q : (!q && ref[k].contact != ref[best].contact ? ref[k].contact < ref[best].contact
                                                                      : ref[k].score > ref[best].score)) {
            best = k;
        }
    }
    return best;
}

/* Validate the N fittest of pop with limit on 1 and 2 threads: both give
 * the documented rule's choice over ref (the same N in fitness order), its
 * score and contact, and how many qualified (returned). */
static uint32_t check_validation(ga_config_t *cfg, const ga_population_t *pop, const reference_t *ref,
                                 uint32_t n, double limit)
{
    ga_evaluator_t *e[2];
    ga_validation_t v[2];
    char err[GA_ERR_LEN];
    uint32_t qualifying, want, k;
    cfg->validate_contact = limit;
    want = reference_choice(ref, n, limit, &qualifying);
    for (k = 0; k < 2; k++) {
        e[k] = ga_evaluator_new(cfg, k + 1, NULL, err, sizeof err);
        assert_non_null(e[k]);
        assert_int_equal(ga_validate(e[k], pop, n, &v[k], err, sizeof err), 0);
        ga_evaluator_free(e[k]);
        assert_int_equal(v[k].chosen, ref[want].index);
        assert_true(v[k].score == ref[want].score);
        assert_true(v[k].contact == ref[want].contact);
        assert_int_equal(v[k].candidates, n);
        assert_int_equal(v[k].qualifying, qualifying);
        assert_int_equal(v[k].qualified, ref[want].contact <= limit);
    }
    return qualifying;
}

/* ga.validate_steps, _trials and _contact: the choice, score and contact
 * are those of the documented rule on the candidates' own episodes, with
 * a limit that every candidate meets, one that some meet (and that
 * changes the choice), and one that none meets (the least contact wins);
 * 1 and 2 threads agree. */
static void test_validation_contact_limit_follows_its_rule(void **state)
{
    enum { N = 6 };
    ga_config_t cfg;
    ga_population_t pop;
    ga_evaluator_t *e;
    sim_arena_t *arena = malloc(sizeof *arena);
    sim_pool_t *pool;
    char err[GA_ERR_LEN];
    uint64_t trials, steps;
    uint32_t order[N], k, n = 0, any, free_choice;
    reference_t ref[N], bumping[N];
    double lo = 2.0, hi = -1.0, saved[N];
    (void)state;
    tiny_config(&cfg);
    cfg.population = 12;
    cfg.validate_steps = 120; /* not episode.steps (100) */
    cfg.validate_trials = 2;
    random_population(&pop, &cfg);
    e = ga_evaluator_new(&cfg, 1, NULL, err, sizeof err);
    assert_non_null(e);
    assert_int_equal(ga_evaluate_population(e, &pop, 0, &trials, &steps, err, sizeof err), 0);
    ga_evaluator_free(e);
    assert_non_null(arena);
    assert_int_equal(sim_arena_load(arena, cfg.arena, err, sizeof err), 0);
    pool = sim_pool_create(arena, cfg.ir_model, 1);
    assert_non_null(pool);
    ga_population_best(&pop, order, N);
    for (k = 0; k < N; k++) {
        ref[k] = reference_candidate(&cfg, arena, pool, &pop, order[k]);
        if (ref[k].contact > 0.0) {
            bumping[n++] = ref[k];
            lo = ref[k].contact < lo ? ref[k].contact : lo;
        }
        hi = ref[k].contact > hi ? ref[k].contact : hi;
    }
    /* Random genomes bump into walls, some more than others. */
    assert_true(n >= 2 && lo < hi);
    assert_int_equal(check_validation(&cfg, &pop, ref, N, 1.0), N);
    free_choice = reference_choice(ref, N, 1.0, &any);
    any = check_validation(&cfg, &pop, ref, N, (lo + hi) / 2.0);
    assert_true(any > 0 && any < N);
    assert_true(reference_choice(ref, N, (lo + hi) / 2.0, &any) != free_choice);
    /* None qualifies: the candidates that never touch a wall are taken
     * out of the field (their seeds depend on their index, not on who
     * else runs), and the least contact of the others wins. */
    for (k = 0; k < N; k++) {
        saved[k] = pop.ind[order[k]].fitness;
        if (ref[k].contact == 0.0) {
            pop.ind[order[k]].fitness = -2.0;
        }
    }
    assert_int_equal(check_validation(&cfg, &pop, bumping, n, lo / 2.0), 0);
    for (k = 0; k < N; k++) {
        pop.ind[order[k]].fitness = saved[k];
    }
    sim_pool_destroy(pool);
    free(arena);
    ga_population_free(&pop);
}

/* A whole run with ga.elite_reeval resumes to the same result. */
static void test_elite_reeval_run_resumes(void **state)
{
    ga_config_t cfg;
    char a[256], b[256];
    char *la, *lb;
    (void)state;
    tiny_config(&cfg);
    cfg.elite_reeval = true;
    cfg.generations = 6;
    run_dir(a, sizeof a, "reeval-whole");
    train_ok(&cfg, a, 1, false);
    cfg.generations = 3;
    run_dir(b, sizeof b, "reeval-parts");
    train_ok(&cfg, b, 2, false);
    cfg.generations = 6;
    train_ok(&cfg, b, 2, true);
    la = deterministic_log(a);
    lb = deterministic_log(b);
    assert_string_equal(la, lb);
    free(la);
    free(lb);
}

/* 1 thread and 2 threads: the same log and the same best genome; a run of
 * 3 generations extended to 6 equals a run of 6. */
static void test_threads_and_extension_give_the_same_run(void **state)
{
    ga_config_t cfg;
    char a[256], b[256], c[256];
    char *la, *lb, *lc, *ga, *gb, *gc;
    (void)state;
    tiny_config(&cfg);
    cfg.generations = 6;
    run_dir(a, sizeof a, "t1");
    run_dir(b, sizeof b, "t2");
    run_dir(c, sizeof c, "ext");
    train_ok(&cfg, a, 1, false);
    train_ok(&cfg, b, 2, false);
    cfg.generations = 3;
    train_ok(&cfg, c, 2, false);
    cfg.generations = 6;
    train_ok(&cfg, c, 1, true);
    la = deterministic_log(a);
    lb = deterministic_log(b);
    lc = deterministic_log(c);
    assert_string_equal(la, lb);
    assert_string_equal(la, lc);
    ga = read_text(a, "best.json");
    gb = read_text(b, "best.json");
    gc = read_text(c, "best.json");
    assert_string_equal(ga, gb);
    assert_string_equal(ga, gc);
    free(la);
    free(lb);
    free(lc);
    free(ga);
    free(gb);
    free(gc);
}

/* Refusals come before any write. */
static void test_bad_input_writes_nothing(void **state)
{
    ga_config_t cfg;
    ga_train_options_t opt;
    char dir[256], err[GA_ERR_LEN], *before, *after;
    struct stat st;
    (void)state;
    tiny_config(&cfg);
    snprintf(cfg.arena, sizeof cfg.arena, "%s", "tests/data/no-such.arena");
    run_dir(dir, sizeof dir, "badarena");
    ga_train_options_default(&opt);
    opt.run_dir = dir;
    assert_int_equal(ga_train(&cfg, &opt, NULL, err, sizeof err), GA_TRAIN_BAD_INPUT);
    assert_non_null(strstr(err, "no-such.arena"));
    assert_int_not_equal(stat(dir, &st), 0);

    tiny_config(&cfg);
    snprintf(cfg.start, sizeof cfg.start, "%s", "nowhere");
    assert_int_equal(ga_train(&cfg, &opt, NULL, err, sizeof err), GA_TRAIN_BAD_INPUT);
    assert_non_null(strstr(err, "episode.start"));
    assert_int_not_equal(stat(dir, &st), 0);

    /* An existing run is not overwritten without --force. */
    tiny_config(&cfg);
    cfg.generations = 2;
    run_dir(dir, sizeof dir, "existing");
    train_ok(&cfg, dir, 2, false);
    before = deterministic_log(dir);
    cfg.seed = 99;
    opt.run_dir = dir;
    assert_int_equal(ga_train(&cfg, &opt, NULL, err, sizeof err), GA_TRAIN_BAD_INPUT);
    assert_non_null(strstr(err, "--resume"));
    after = deterministic_log(dir);
    assert_string_equal(before, after);
    free(after);
    /* Resuming with other settings is refused too. */
    opt.resume = true;
    assert_int_equal(ga_train(&cfg, &opt, NULL, err, sizeof err), GA_TRAIN_BAD_INPUT);
    assert_non_null(strstr(err, "other settings"));
    after = deterministic_log(dir);
    assert_string_equal(before, after);
    free(after);
    free(before);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_threads_give_identical_evaluations),
        cmocka_unit_test(test_method_gnp_does_not_learn),
        cmocka_unit_test(test_elite_never_gets_worse_and_remeasures_exactly),
        cmocka_unit_test(test_elite_reeval_averages_its_trials),
        cmocka_unit_test(test_elite_reeval_run_resumes),
        cmocka_unit_test(test_validation_picks_the_best_mean),
        cmocka_unit_test(test_validation_contact_limit_follows_its_rule),
        cmocka_unit_test(test_threads_and_extension_give_the_same_run),
        cmocka_unit_test(test_bad_input_writes_nothing),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
