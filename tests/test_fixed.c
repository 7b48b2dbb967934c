/* test_fixed.c - saturating fixed point at its boundaries, against double.
 *
 * Tolerance: every operation must return the correctly rounded, saturated
 * value, i.e. within 0.5 LSB of the double result clamped to the format
 * (exactly equal to round-half-away-from-zero of it).  */
#include "gnp_test_util.h"

#include <math.h>

#include "gnp/gnp_fixed.h"

#define Q12_LSB (1.0 / 4096.0)

/* The reference: round half away from zero, then clamp. */
static double ref_sat_q12(double v)
{
    double raw = v >= 0 ? floor(v * 4096.0 + 0.5) : -floor(-v * 4096.0 + 0.5);
    if (raw > 32767.0) {
        raw = 32767.0;
    }
    if (raw < -32768.0) {
        raw = -32768.0;
    }
    return raw;
}

/* Boundary operands: MIN, MIN+1, -1 LSB, 0, +1 LSB, MAX-1, MAX, and a few
 * ordinary values. */
static const int16_t edges[] = {-32768, -32767, -4097, -4096, -2048, -1, 0,
                                1,      2048,   4095,  4096,  32766, 32767};
#define N_EDGES (sizeof edges / sizeof edges[0])

static void test_add_sub_boundaries(void **state)
{
    size_t i, j;
    (void)state;
    for (i = 0; i < N_EDGES; i++) {
        for (j = 0; j < N_EDGES; j++) {
            double a = edges[i] * Q12_LSB, b = edges[j] * Q12_LSB;
            assert_int_equal(gnp_add_sat_q12(edges[i], edges[j]), (int)ref_sat_q12(a + b));
            assert_int_equal(gnp_sub_sat_q12(edges[i], edges[j]), (int)ref_sat_q12(a - b));
        }
    }
    assert_int_equal(gnp_add_sat_q12(GNP_Q12_MAX, 1), GNP_Q12_MAX);
    assert_int_equal(gnp_sub_sat_q12(GNP_Q12_MIN, 1), GNP_Q12_MIN);
    assert_int_equal(gnp_sub_sat_q12(0, GNP_Q12_MIN), GNP_Q12_MAX);
}

static void test_mul_boundaries(void **state)
{
    size_t i, j;
    (void)state;
    for (i = 0; i < N_EDGES; i++) {
        for (j = 0; j < N_EDGES; j++) {
            double a = edges[i] * Q12_LSB, b = edges[j] * Q12_LSB;
            assert_int_equal(gnp_mul_sat_q12(edges[i], edges[j]), (int)ref_sat_q12(a * b));
        }
    }
    /* MIN * MIN = 64 saturates to MAX, not to a wrapped negative. */
    assert_int_equal(gnp_mul_sat_q12(GNP_Q12_MIN, GNP_Q12_MIN), GNP_Q12_MAX);
    assert_int_equal(gnp_mul_sat_q12(GNP_Q12_MIN, GNP_Q12_MAX), GNP_Q12_MIN);
}

static void test_mul_random_against_double(void **state)
{
    test_rng_t r = {7};
    int k;
    (void)state;
    for (k = 0; k < 100000; k++) {
        int16_t a = (int16_t)test_rng_int(&r, -32768, 32767);
        int16_t b = (int16_t)test_rng_int(&r, -32768, 32767);
        assert_int_equal(gnp_mul_sat_q12(a, b), (int)ref_sat_q12(a * Q12_LSB * (b * Q12_LSB)));
    }
}

static void test_scale_by_probability(void **state)
{
    /* Unsaturated, correctly rounded x * p for |x| <= 65535. */
    static const int32_t xs[] = {-65535, -65534, -32768, -4097, -1, 0, 1, 4095, 32767, 65535};
    static const uint16_t ps[] = {0, 1, 328, 3277, 16384, 29491, 32767, 32768};
    size_t i, j;
    (void)state;
    for (i = 0; i < sizeof xs / sizeof xs[0]; i++) {
        for (j = 0; j < sizeof ps / sizeof ps[0]; j++) {
            double v = xs[i] * (ps[j] / 32768.0);
            double ref = v >= 0 ? floor(v + 0.5) : -floor(-v + 0.5);
            assert_int_equal(gnp_scale_p15(xs[i], ps[j]), (int32_t)ref);
        }
    }
    /* Symmetric rounding: f(-x) = -f(x). */
    assert_int_equal(gnp_scale_p15(-3, 16384), -gnp_scale_p15(3, 16384));
    /* Out-of-contract arguments are clamped, never overflow. */
    assert_int_equal(gnp_scale_p15(INT32_MAX, 40000), 65535);
    assert_int_equal(gnp_scale_p15(INT32_MIN, 32768), -65535);
    /* ... from the first value past the bound: x = +-65536 is x = +-65535. */
    {
        static const int32_t past[] = {65536, 65537, 100000, -65536, -65537, -100000};
        for (i = 0; i < sizeof past / sizeof past[0]; i++) {
            for (j = 0; j < sizeof ps / sizeof ps[0]; j++) {
                assert_int_equal(gnp_scale_p15(past[i], ps[j]), gnp_scale_p15(past[i] > 0 ? 65535 : -65535, ps[j]));
            }
        }
    }
}

static void test_round_shift_is_symmetric(void **state)
{
    (void)state;
    assert_int_equal(gnp_round_shift(3, 1), 2);   /* 1.5 -> 2 */
    assert_int_equal(gnp_round_shift(-3, 1), -2); /* -1.5 -> -2 */
    assert_int_equal(gnp_round_shift(1, 1), 1);   /* 0.5 -> 1 */
    assert_int_equal(gnp_round_shift(-1, 1), -1);
    assert_int_equal(gnp_round_shift(5, 2), 1); /* 1.25 -> 1 */
    assert_int_equal(gnp_round_shift(-5, 2), -1);
    assert_int_equal(gnp_round_shift(INT32_MAX - (1 << 14), 15), 65535);
    assert_int_equal(gnp_round_shift(-(INT32_MAX - (1 << 14)), 15), -65535);
}

static void test_p15_ratio_and_saturation(void **state)
{
    (void)state;
    assert_int_equal(GNP_P15_RATIO(1, 100), 328);
    assert_int_equal(GNP_P15_RATIO(15, 100), 4915);
    assert_int_equal(GNP_P15_RATIO(7, 10), 22938);
    assert_int_equal(GNP_P15_RATIO(9, 10), 29491);
    assert_int_equal(GNP_P15_RATIO(1, 1), 32768);
    assert_int_equal(gnp_sat_p15(70000u), 32768);
    assert_int_equal(gnp_sat_p15(32767u), 32767);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_add_sub_boundaries),
        cmocka_unit_test(test_mul_boundaries),
        cmocka_unit_test(test_mul_random_against_double),
        cmocka_unit_test(test_scale_by_probability),
        cmocka_unit_test(test_round_shift_is_symmetric),
        cmocka_unit_test(test_p15_ratio_and_saturation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
