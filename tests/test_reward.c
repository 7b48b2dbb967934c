/* test_reward.c - eq. (7) in fixed point: correctly rounded for all speeds. */
#include "gnp_test_util.h"

#include <math.h>
#include <string.h>

#include "gnp/gnp_reward.h"

static const uint16_t near_wall[GNP_SENSORS] = {0, 0, 0, 0, 0, 300, 50, 0};

static double ref_reward(int vr, int vl)
{
    return (vr + vl) / 20.0 * (1.0 - sqrt(fabs((double)(vr - vl)) / 20.0));
}

static void test_every_speed_pair_is_correctly_rounded(void **state)
{
    int vr, vl;
    (void)state;
    for (vr = -10; vr <= 10; vr++) {
        for (vl = -10; vl <= 10; vl++) {
            double ref = ref_reward(vr, vl) * 4096.0;
            int got = gnp_reward_q12(near_wall, (gnp_wheels_t){.right = (int8_t)vr, .left = (int8_t)vl});
            /* the nearest Q3.12 value: |got - ref| <= 0.5 LSB */
            assert_true(fabs(got - ref) <= 0.5);
        }
    }
}

static void test_known_values(void **state)
{
    (void)state;
    assert_int_equal(gnp_reward_q12(near_wall, (gnp_wheels_t){.right = 10, .left = 10}), 4096); /* straight, full speed: 1 */
    assert_int_equal(gnp_reward_q12(near_wall, (gnp_wheels_t){.right = -10, .left = -10}), -4096);
    assert_int_equal(gnp_reward_q12(near_wall, (gnp_wheels_t){.right = 10, .left = -10}), 0); /* turning in place */
    assert_int_equal(gnp_reward_q12(near_wall, (gnp_wheels_t){.right = 5, .left = 5}), 2048);
    assert_int_equal(gnp_reward_q12(near_wall, (gnp_wheels_t){.right = 0, .left = 0}), 0);
    /* out-of-range speeds clamp to 10 */
    assert_int_equal(gnp_reward_q12(near_wall, (gnp_wheels_t){.right = 50, .left = 10}), 4096);
    assert_int_equal(gnp_reward_q12(near_wall, (gnp_wheels_t){.right = INT8_MAX, .left = INT8_MAX}), 4096);
    assert_int_equal(gnp_reward_q12(near_wall, (gnp_wheels_t){.right = INT8_MIN, .left = -10}), -4096);
    /* the one clamp every user of a speed goes through */
    assert_int_equal(gnp_sat_speed(11), 10);
    assert_int_equal(gnp_sat_speed(-11), -10);
    assert_int_equal(gnp_sat_speed(INT32_MIN), -10);
    assert_int_equal(gnp_sat_speed(-10), -10);
    assert_int_equal(gnp_sat_speed(7), 7);
}

static void test_condition_c(void **state)
{
    uint16_t s[GNP_SENSORS] = {0};
    (void)state;
    assert_false(gnp_reward_near_wall(s)); /* nothing above 100 */
    s[3] = 100;
    assert_false(gnp_reward_near_wall(s)); /* "more than 100" is strict */
    s[3] = 101;
    assert_true(gnp_reward_near_wall(s));
    s[0] = 999;
    assert_true(gnp_reward_near_wall(s));
    s[0] = 1000; /* "less than 1000" for every sensor */
    assert_false(gnp_reward_near_wall(s));
    assert_int_equal(gnp_reward_q12(s, (gnp_wheels_t){.right = 10, .left = 10}), 0);
    s[0] = 0;
    s[7] = 1023;
    assert_false(gnp_reward_near_wall(s));
}

static void test_median3_filter(void **state)
{
    gnp_median3_t f;
    uint16_t in[GNP_SENSORS] = {0}, out[GNP_SENSORS];
    static const uint16_t seq[] = {500, 100, 900, 300, 300, 1023, 0, 1000};
    uint16_t hist[8];
    unsigned t, k;
    (void)state;
    gnp_median3_init(&f);
    for (t = 0; t < sizeof seq / sizeof seq[0]; t++) {
        for (k = 0; k < GNP_SENSORS; k++) {
            in[k] = (uint16_t)(seq[t] + k); /* each sensor its own series */
        }
        hist[t] = seq[t];
        gnp_median3_push(&f, in, out);
        for (k = 0; k < GNP_SENSORS; k++) {
            unsigned want;
            if (t == 0) {
                want = hist[0];
            } else if (t == 1) {
                want = hist[0] < hist[1] ? hist[0] : hist[1];
            } else {
                unsigned a = hist[t - 2], b = hist[t - 1], c = hist[t];
                /* the middle one of three: sum minus min minus max */
                unsigned lo = a < b ? (a < c ? a : c) : (b < c ? b : c);
                unsigned hi = a > b ? (a > c ? a : c) : (b > c ? b : c);
                want = a + b + c - lo - hi;
            }
            assert_int_equal(out[k], want + k);
        }
        /* The state the header documents: readings so far, up to 2. */
        assert_int_equal(f.count, t < 2 ? t + 1 : 2);
    }
    /* A single outlier never gets through once two readings agree. */
    gnp_median3_init(&f);
    memset(in, 0, sizeof in);
    gnp_median3_push(&f, in, out);
    gnp_median3_push(&f, in, out);
    in[4] = 1023;
    gnp_median3_push(&f, in, out);
    assert_int_equal(out[4], 0);
    assert_false(gnp_reward_near_wall(out));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_speed_pair_is_correctly_rounded),
        cmocka_unit_test(test_known_values),
        cmocka_unit_test(test_condition_c),
        cmocka_unit_test(test_median3_filter),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
