/* test_fuzzy.c - membership of a fuzzy judgment and the branch it draws. */
#include "gnp_test_util.h"

#include <math.h>

#include "gnp/gnp_fuzzy.h"
#include "gnp/gnp_rng.h"

static void test_membership_at_the_corners(void **state)
{
    (void)state;
    assert_int_equal(gnp_fuzzy_mu(0, 100, 300), 0);
    assert_int_equal(gnp_fuzzy_mu(100, 100, 300), 0);     /* x = beta */
    assert_int_equal(gnp_fuzzy_mu(101, 100, 300), 164);   /* ceil(32768/200) */
    assert_int_equal(gnp_fuzzy_mu(200, 100, 300), 16384); /* halfway */
    assert_int_equal(gnp_fuzzy_mu(299, 100, 300), 32605); /* ceil(199*32768/200) */
    assert_int_equal(gnp_fuzzy_mu(300, 100, 300), 32768); /* x = alpha */
    assert_int_equal(gnp_fuzzy_mu(1023, 100, 300), 32768);
    assert_int_equal(gnp_fuzzy_mu(5000, 100, 300), 32768); /* beyond the sensor range */
    assert_int_equal(gnp_fuzzy_mu(0, 0, 1), 0);
    assert_int_equal(gnp_fuzzy_mu(1, 0, 1), 32768);
    assert_int_equal(gnp_fuzzy_mu(1023, 1022, 1023), 32768);
    /* Above 1023 a value reads as 1023, also on a ramp that reaches past
     * it: ceil(1023 * 32768 / 2046) = 16384, whatever the value. */
    assert_int_equal(gnp_fuzzy_mu(1023, 0, 2046), 16384);
    assert_int_equal(gnp_fuzzy_mu(1024, 0, 2046), 16384);
    assert_int_equal(gnp_fuzzy_mu(1500, 0, 2046), 16384);
    assert_int_equal(gnp_fuzzy_mu(65535, 0, 2046), 16384);
}

static void test_membership_against_double(void **state)
{
    /* Within one 1/32768 step of the exact (x - beta) / (alpha - beta). */
    test_rng_t r = {3};
    int k;
    (void)state;
    for (k = 0; k < 20000; k++) {
        int beta = test_rng_int(&r, 0, 1022);
        int alpha = test_rng_int(&r, beta + 1, 1023);
        int x = test_rng_int(&r, 0, 1023);
        double exact = x <= beta ? 0.0 : x >= alpha ? 1.0 : (double)(x - beta) / (alpha - beta);
        double got = gnp_fuzzy_mu((uint16_t)x, (uint16_t)beta, (uint16_t)alpha) / 32768.0;
        assert_true(got >= exact && got - exact < 1.0 / 32768.0);
    }
}

static void test_branch_probability_is_exact(void **state)
{
    /* Over all 32768 values of u, "near" holds for exactly mu of them. */
    static const uint16_t cases[][3] = {
        {150, 100, 300}, {101, 100, 300}, {299, 100, 300}, {500, 0, 1023}, {7, 3, 10},
        {100, 100, 300}, {300, 100, 300}, {1, 0, 1023},    {1022, 0, 1023}};
    size_t c;
    (void)state;
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        unsigned near = 0, u;
        for (u = 0; u < 32768u; u++) {
            near += gnp_fuzzy_near(cases[c][0], cases[c][1], cases[c][2], (uint16_t)u) ? 1u : 0u;
        }
        assert_int_equal(near, gnp_fuzzy_mu(cases[c][0], cases[c][1], cases[c][2]));
    }
}

static void test_branch_frequency_matches_mu(void **state)
{
    /* With the core's PRNG, N = 100000 draws: the frequency of "near" is
     * within 5 standard deviations (5 sqrt(mu(1-mu)/N) <= 0.0079) of mu. */
    static const uint16_t cases[][3] = {{150, 100, 300}, {250, 100, 300}, {120, 100, 300}, {600, 0, 1023}};
    gnp_rng_t rng;
    size_t c;
    (void)state;
    gnp_rng_seed(&rng, 2024u);
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const int n = 100000;
        double mu = gnp_fuzzy_mu(cases[c][0], cases[c][1], cases[c][2]) / 32768.0;
        double bound = 5.0 * sqrt(mu * (1.0 - mu) / n);
        int near = 0, k;
        for (k = 0; k < n; k++) {
            near += gnp_fuzzy_near(cases[c][0], cases[c][1], cases[c][2], gnp_rng_u15(&rng)) ? 1 : 0;
        }
        assert_true(fabs((double)near / n - mu) < bound);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_membership_at_the_corners),
        cmocka_unit_test(test_membership_against_double),
        cmocka_unit_test(test_branch_probability_is_exact),
        cmocka_unit_test(test_branch_frequency_matches_mu),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
