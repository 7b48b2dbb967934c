/* test_ga_config.c - settings: the paper's defaults, INI files, errors that
 * name file:line and key, command-line overrides, proportions kept for
 * other population sizes, the exact fixed-point rates, write/read round
 * trip. */
#include "gnp_test_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "ga/ga_checkpoint.h"
#include "ga/ga_config.h"
#include "sim/sim_episode.h"

static char tmpdir[] = "/tmp/test_ga_config_XXXXXX";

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

/* Write text to tmpdir/name and return the path (static buffer). */
static const char *write_file(const char *name, const char *text)
{
    static char path[256];
    FILE *f;
    snprintf(path, sizeof path, "%s/%s", tmpdir, name);
    f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

static void test_defaults_are_table2(void **state)
{
    ga_config_t c;
    char err[GA_ERR_LEN];
    gnp_learning_t l;
    (void)state;
    ga_config_default(&c);
    assert_int_equal(ga_config_check(&c, err, sizeof err), 0);
    assert_int_equal(ga_config_nodes(&c), 61);
    assert_int_equal(c.judgment_nodes, 40);
    assert_int_equal(c.processing_nodes, 20);
    assert_int_equal(c.subnodes, 2);
    assert_int_equal(c.connections, 2);
    assert_int_equal(c.population, 300);
    assert_int_equal(c.elite, 1);
    assert_int_equal(c.crossover, 120);
    assert_int_equal(c.mutation, 179);
    assert_int_equal(c.tournament, 7);
    assert_true(c.pc == 0.1 && c.pm == 0.01);
    assert_true(c.epsilon == 0.01 && c.alpha == 0.10 && c.gamma == 0.9);
    assert_int_equal(c.steps, 1000);
    assert_int_equal(c.trials, 1);
    assert_true(c.sensor_noise == 50.0);
    assert_true(c.impl_epsilon == 0.01 && c.impl_alpha == 0.10);
    assert_int_equal(c.impl_steps, 3000);
    l = ga_config_learning(&c);
    /* The same integers as the core's GNP_P15_RATIO. */
    assert_int_equal(l.epsilon, GNP_P15_RATIO(1, 100));
    assert_int_equal(l.alpha, GNP_P15_RATIO(10, 100));
    assert_int_equal(l.gamma, GNP_P15_RATIO(9, 10));
    assert_true(l.learning);
    assert_int_equal(l.fixed_stages, 0);
}

static void test_p15_rounding(void **state)
{
    (void)state;
    assert_int_equal(sim_p15_from_real(0.01), 328);
    assert_int_equal(sim_p15_from_real(0.15), 4915);
    assert_int_equal(sim_p15_from_real(0.15), GNP_P15_RATIO(15, 100));
    assert_int_equal(sim_p15_from_real(0.70), GNP_P15_RATIO(70, 100));
    assert_int_equal(sim_p15_from_real(0.9), 29491);
    assert_int_equal(sim_p15_from_real(0.0), 0);
    assert_int_equal(sim_p15_from_real(1.0), 32768);
}

static void test_counts_keep_the_proportions(void **state)
{
    ga_config_t c;
    ga_counts_t n;
    static const unsigned table[][4] = {
        /* population, elite, crossover, mutation */
        {300, 1, 120, 179}, {30, 1, 12, 17}, {10, 1, 4, 5}, {100, 1, 40, 59},
        {3, 1, 2, 0},       {600, 2, 240, 358}, {7, 1, 2, 4},
    };
    size_t k;
    (void)state;
    ga_config_default(&c);
    for (k = 0; k < sizeof table / sizeof table[0]; k++) {
        c.population = table[k][0];
        n = ga_config_counts(&c);
        assert_int_equal(n.elite, table[k][1]);
        assert_int_equal(n.crossover, table[k][2]);
        assert_int_equal(n.mutation, table[k][3]);
    }
}

static void test_load_a_preset(void **state)
{
    ga_config_t c;
    char err[GA_ERR_LEN];
    const char *path = write_file("b.ini", "; case B\n[learning]\nepsilon = 0.15\nalpha = 0.70\n"
                                           "[ga]\npopulation = 40 ; inline comment\n"
                                           "q_inherit = reset\nmutate_function = false\n"
                                           "[run]\nseed = 12345678901\ncase = B\n");
    (void)state;
    ga_config_default(&c);
    assert_int_equal(ga_config_load(&c, path, err, sizeof err), 0);
    assert_true(c.epsilon == 0.15 && c.alpha == 0.70);
    assert_int_equal(c.population, 40);
    assert_int_equal(c.q_inherit, GA_Q_RESET);
    assert_false(c.mutate_function);
    assert_true(c.seed == 12345678901ull);
    assert_string_equal(c.case_name, "B");
    /* untouched settings keep their defaults */
    assert_int_equal(c.tournament, 7);
}

/* Each bad file: the message names the file, the line and the key. */
static void test_bad_files_name_file_line_and_key(void **state)
{
    static const struct {
        const char *text;
        const char *expect[3];
    } cases[] = {
        {"[ga]\npc = 0.1\npm = 2\n", {":3:", "pm", "outside"}},
        {"[ga]\n\npopulaton = 30\n", {":3:", "populaton", "unknown key"}},
        {"[gaa]\npc = 0.1\n", {":2:", "[gaa]", "unknown section"}},
        {"[run]\nseed = -4\n", {":2:", "seed", "non-negative integer"}},
        {"[run]\ngenerations = 12x\n", {":2:", "generations", "integer"}},
        {"[ga]\npc = abc\n", {":2:", "pc", "not a number"}},
        {"[ga]\nq_inherit = darwin\n", {":2:", "q_inherit", "lamarckian, reset"}},
        {"[ga]\nmutate_function = maybe\n", {":2:", "mutate_function", "true or false"}},
        {"[ga]\nthis line has no equals sign\n", {":2:", "syntax", ""}},
        {"[learning]\nmethod = sarsa\n", {":2:", "method", "tsrl, rl, gnp"}},
        {"[ga]\npc = 0.1\npm = 0.01\npc = 0.2\n", {":4:", "[ga] pc", "set twice"}},
        {"[learning]\nsignal = loud\n", {":2:", "signal", "noisy, clean, median3"}},
        {"[ga]\nvalidate = 20\nvalidate_trials = 0\n", {":3:", "validate_trials", "outside"}},
        {"[ga]\nvalidate_contact = 1.5\n", {":2:", "validate_contact", "outside"}},
        {"[ga]\nvalidate_contact = -0.01\n", {":2:", "validate_contact", "outside"}},
        {"[ga]\nvalidate_steps = -3\n", {":2:", "validate_steps", "non-negative integer"}},
    };
    size_t k, e;
    char err[GA_ERR_LEN];
    ga_config_t c;
    (void)state;
    for (k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const char *path = write_file("bad.ini", cases[k].text);
        ga_config_default(&c);
        assert_int_equal(ga_config_load(&c, path, err, sizeof err), -1);
        assert_non_null(strstr(err, "bad.ini"));
        for (e = 0; e < 3; e++) {
            if (strstr(err, cases[k].expect[e]) == NULL) {
                fail_msg("case %zu: '%s' lacks '%s'", k, err, cases[k].expect[e]);
            }
        }
    }
    /* A line too long for inih gets its own message, not nonsense. */
    {
        char text[400];
        memset(text, 'x', sizeof text);
        memcpy(text, "[run]\nname = ", 13);
        text[sizeof text - 2] = '\n';
        text[sizeof text - 1] = '\0';
        ga_config_default(&c);
        assert_int_equal(ga_config_load(&c, write_file("long.ini", text), err, sizeof err), -1);
        assert_non_null(strstr(err, ":2: line longer"));
    }
    ga_config_default(&c);
    assert_int_equal(ga_config_load(&c, "/nonexistent/x.ini", err, sizeof err), -1);
    assert_non_null(strstr(err, "/nonexistent/x.ini"));
}

static void test_overrides_and_checks(void **state)
{
    ga_config_t c;
    char err[GA_ERR_LEN];
    (void)state;
    ga_config_default(&c);
    assert_int_equal(ga_config_set(&c, "ga.population", "20", err, sizeof err), 0);
    assert_int_equal(c.population, 20);
    assert_int_equal(ga_config_set_assignment(&c, "learning.alpha=0.7", err, sizeof err), 0);
    assert_true(c.alpha == 0.7);
    assert_int_equal(ga_config_set(&c, "ga.nothing", "1", err, sizeof err), -1);
    assert_non_null(strstr(err, "ga.nothing"));
    assert_int_equal(ga_config_set(&c, "population", "1", err, sizeof err), -1);
    assert_int_equal(ga_config_set_assignment(&c, "ga.pc", err, sizeof err), -1);
    assert_int_equal(ga_config_set(&c, "ga.population", "1", err, sizeof err), -1);
    assert_non_null(strstr(err, "outside"));

    ga_config_default(&c);
    assert_int_equal(ga_config_set(&c, "ga.tournament", "0", err, sizeof err), -1);
    assert_non_null(strstr(err, "ga.tournament"));
    /* Drawn with replacement: a tournament larger than the population is
     * well defined. */
    c.population = 5;
    assert_int_equal(ga_config_check(&c, err, sizeof err), 0);
    ga_config_default(&c);
    c.judgment_nodes = 50;
    assert_int_equal(ga_config_check(&c, err, sizeof err), -1);
    assert_non_null(strstr(err, "GNP_MAX_NODES"));
    ga_config_default(&c);
    c.subnodes = 3;
    assert_int_equal(ga_config_check(&c, err, sizeof err), -1);
    assert_non_null(strstr(err, "network.subnodes"));
    ga_config_default(&c);
    c.crossover = 121;
    c.mutation = 178;
    assert_int_equal(ga_config_check(&c, err, sizeof err), -1);
    assert_non_null(strstr(err, "even"));
    ga_config_default(&c);
    snprintf(c.name, sizeof c.name, "%s", "bad name");
    assert_int_equal(ga_config_check(&c, err, sizeof err), -1);
    assert_non_null(strstr(err, "run.name"));
}

/* The written effective configuration reads back to the same settings. */
static void test_write_then_load_round_trips(void **state)
{
    ga_config_t a, b;
    char err[GA_ERR_LEN], path[256];
    FILE *f;
    (void)state;
    ga_config_default(&a);
    a.seed = 987654321;
    a.pc = 0.123456789012345;
    a.method = SIM_METHOD_RL;
    a.init_function = GA_INIT_RANDOM;
    a.mutate_function = false;
    snprintf(a.arena, sizeof a.arena, "%s", "some/dir/arena file.arena");
    snprintf(path, sizeof path, "%s/eff.ini", tmpdir);
    f = fopen(path, "w");
    assert_non_null(f);
    assert_int_equal(ga_config_write(&a, f), 0);
    fclose(f);
    ga_config_default(&b);
    if (ga_config_load(&b, path, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    assert_true(a.pc == b.pc);
    assert_string_equal(a.arena, b.arena);
    assert_true(ga_config_fingerprint(&a) == ga_config_fingerprint(&b));
    /* The fingerprint ignores what a resume may change, and nothing else. */
    b.generations += 5;
    b.checkpoint_every = 3;
    assert_true(ga_config_fingerprint(&a) == ga_config_fingerprint(&b));
    b.pm = 0.02;
    assert_true(ga_config_fingerprint(&a) != ga_config_fingerprint(&b));
}

/* Every preset in configs/ loads and passes the checks. */
static void test_presets_load(void **state)
{
    static const char *const presets[] = {"configs/case_a.ini", "configs/case_b.ini",
                                          "configs/default.ini", "configs/tiny.ini"};
    size_t k;
    char err[GA_ERR_LEN];
    ga_config_t c;
    (void)state;
    for (k = 0; k < sizeof presets / sizeof presets[0]; k++) {
        ga_config_default(&c);
        if (ga_config_load(&c, presets[k], err, sizeof err) != 0 ||
            ga_config_check(&c, err, sizeof err) != 0) {
            fail_msg("%s", err);
        }
    }
    ga_config_default(&c);
    assert_int_equal(ga_config_load(&c, "configs/case_b.ini", err, sizeof err), 0);
    assert_true(c.epsilon == 0.15 && c.alpha == 0.70 && c.population == 300);
    ga_config_default(&c);
    assert_int_equal(ga_config_load(&c, "configs/case_a.ini", err, sizeof err), 0);
    assert_true(c.epsilon == 0.01 && c.alpha == 0.10 && c.population == 300);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_are_table2),
        cmocka_unit_test(test_p15_rounding),
        cmocka_unit_test(test_counts_keep_the_proportions),
        cmocka_unit_test(test_load_a_preset),
        cmocka_unit_test(test_bad_files_name_file_line_and_key),
        cmocka_unit_test(test_overrides_and_checks),
        cmocka_unit_test(test_write_then_load_round_trips),
        cmocka_unit_test(test_presets_load),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
