/* test_rng.c - the core's xorshift32: known answers, seeding, bounded draws. */
#include "gnp_test_util.h"

#include <stdbool.h>
#include <string.h>

#include "gnp/gnp_rng.h"

static void test_known_answers(void **state)
{
    /* Marsaglia's xorshift32 (13, 17, 5) from state 1; the published
     * sequence starts 270369, 67634689, 2647435461. */
    static const uint32_t expect[] = {270369u, 67634689u, 2647435461u, 307599695u, 2398689233u};
    gnp_rng_t r = {1u};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof expect / sizeof expect[0]; k++) {
        assert_int_equal(gnp_rng_next(&r), expect[k]);
    }
}

static void test_seed_scrambles(void **state)
{
    /* fmix32(42) = 0x087fcd5c (computed independently in Python), then the
     * first outputs from that state. */
    static const uint32_t expect[] = {3411182454u, 4240298984u, 2665406856u};
    gnp_rng_t r;
    size_t k;
    (void)state;
    gnp_rng_seed(&r, 42u);
    assert_int_equal(r.state, 0x087fcd5cu);
    for (k = 0; k < 3; k++) {
        assert_int_equal(gnp_rng_next(&r), expect[k]);
    }
    gnp_rng_seed(&r, 0u); /* fmix32(0) = 0 must not become a dead state */
    assert_int_not_equal(r.state, 0u);
    assert_int_not_equal(gnp_rng_next(&r), 0u);
}

static void test_u15_range_and_mean(void **state)
{
    gnp_rng_t r;
    double sum = 0;
    int k;
    uint16_t lo = 0xffff, hi = 0;
    (void)state;
    gnp_rng_seed(&r, 5u);
    for (k = 0; k < 200000; k++) {
        uint16_t u = gnp_rng_u15(&r);
        lo = u < lo ? u : lo;
        hi = u > hi ? u : hi;
        sum += u;
    }
    assert_true(hi <= 32767);
    assert_true(lo < 10 && hi > 32757);
    /* mean 16383.5, sd of the mean 9459 / sqrt(2e5) = 21: allow 5 sd. */
    assert_true(sum / 200000.0 > 16383.5 - 106 && sum / 200000.0 < 16383.5 + 106);
}

/* gnp_rng_below(n) needs n >= 1: 0 is a programming error (gnp_assert.h). */
static void test_below_zero_asserts(void **state)
{
    gnp_rng_t r;
    (void)state;
    gnp_rng_seed(&r, 1u);
    expect_assert_failure(gnp_rng_below(&r, 0));
    expect_assert_failure(gnp_rng_below(NULL, 2));
    assert_int_equal(gnp_rng_below(&r, 1), 0);
}

/* The draws gnp_rng_below(r, n) would make without its cap, counted up to
 * limit on a copy of r: the first draw and each redraw of a surplus value. */
static unsigned uncapped_draws(gnp_rng_t r, uint32_t n, unsigned limit)
{
    unsigned draws = 0;
    bool surplus = true;
    while (surplus && draws < limit) {
        draws++;
        if (n <= 0x10000u) {
            uint32_t m = (gnp_rng_next(&r) >> 16) * n;
            surplus = (m & 0xFFFFu) < (0x10000u - n) % n;
        } else {
            uint64_t m = (uint64_t)gnp_rng_next(&r) * n;
            surplus = (uint32_t)m < (0u - n) % n;
        }
    }
    return draws;
}

/* After GNP_RNG_MAX_REDRAWS redraws the last draw is kept, surplus or not:
 * the work stays bounded.  n just above half of each range (16 and 32
 * bits) makes about every other draw a surplus one, so a call that reaches
 * the cap comes within a few thousand. */
static void test_below_redraws_are_capped(void **state)
{
    static const uint32_t ns[] = {0x8001u, 0x80000001u};
    unsigned t;
    (void)state;
    for (t = 0; t < sizeof ns / sizeof ns[0]; t++) {
        uint32_t n = ns[t];
        unsigned calls;
        bool capped = false;
        gnp_rng_t r;
        gnp_rng_seed(&r, 7u);
        for (calls = 0; calls < 100000u && !capped; calls++) {
            if (uncapped_draws(r, n, GNP_RNG_MAX_REDRAWS + 2u) == GNP_RNG_MAX_REDRAWS + 2u) {
                gnp_rng_t ref = r;
                uint32_t x = 0;
                uint32_t expect;
                unsigned k;
                for (k = 0; k <= GNP_RNG_MAX_REDRAWS; k++) {
                    x = gnp_rng_next(&ref);
                }
                expect = n <= 0x10000u ? ((x >> 16) * n) >> 16 : (uint32_t)(((uint64_t)x * n) >> 32);
                assert_int_equal(gnp_rng_below(&r, n), expect);
                assert_int_equal(r.state, ref.state); /* 1 + GNP_RNG_MAX_REDRAWS draws, no more */
                assert_true(expect < n);
                capped = true;
            } else {
                assert_true(gnp_rng_below(&r, n) < n);
            }
        }
        assert_true(capped);
    }
}

static void test_below_is_uniform(void **state)
{
    /* Chi-square over n = 2, 3, 7 buckets; 99.9 % critical values. */
    static const uint32_t ns[] = {2, 3, 7};
    static const double crit[] = {10.83, 13.82, 22.46};
    gnp_rng_t r;
    size_t t;
    (void)state;
    gnp_rng_seed(&r, 99u);
    for (t = 0; t < 3; t++) {
        unsigned count[7] = {0};
        const int draws = 70000;
        double chi = 0, expect = (double)draws / ns[t];
        int k;
        uint32_t b;
        for (k = 0; k < draws; k++) {
            uint32_t v = gnp_rng_below(&r, ns[t]);
            assert_true(v < ns[t]);
            count[v]++;
        }
        for (b = 0; b < ns[t]; b++) {
            chi += (count[b] - expect) * (count[b] - expect) / expect;
        }
        assert_true(chi < crit[t]);
    }
    assert_int_equal(gnp_rng_below(&r, 1u), 0u);
}

static void test_below_small_range_uses_the_top_16_bits(void **state)
{
    /* For n <= 2^16 the result is (top 16 bits * n) >> 16 unless that lands
     * in the surplus; with n = 3 the surplus is low halves below 2^16 mod 3
     * = 1, i.e. exactly a low half of 0. */
    gnp_rng_t r, ref;
    int k;
    (void)state;
    gnp_rng_seed(&r, 77u);
    ref = r;
    for (k = 0; k < 10000; k++) {
        uint32_t x = gnp_rng_next(&ref), m = (x >> 16) * 3u;
        if ((m & 0xFFFFu) == 0u) {
            m = (gnp_rng_next(&ref) >> 16) * 3u; /* rare: redraw */
        }
        assert_int_equal(gnp_rng_below(&r, 3u), m >> 16);
    }
    /* n = 2^16 is the largest small range: every value reachable. */
    assert_true(gnp_rng_below(&r, 0x10000u) < 0x10000u);
}

static void test_below_small_range_rejects_the_surplus(void **state)
{
    /* n = 40000: 2^16 mod n = 25536, so a low half below that is redrawn.
     * Find a state whose first draw lands there and whose second does not. */
    gnp_rng_t r, probe;
    uint32_t n = 40000u, s;
    (void)state;
    for (s = 1; s < 100000u; s++) {
        uint32_t m1, m2;
        probe.state = s;
        m1 = (gnp_rng_next(&probe) >> 16) * n;
        m2 = (gnp_rng_next(&probe) >> 16) * n;
        if ((m1 & 0xFFFFu) < 25536u && (m2 & 0xFFFFu) >= 25536u) {
            r.state = s;
            assert_int_equal(gnp_rng_below(&r, n), m2 >> 16);
            return;
        }
    }
    fail_msg("no probe state found");
}

static void test_below_rejects_the_surplus(void **state)
{
    /* With n = 3 * 2^30, a draw x maps to (x * n) >> 32; the low words below
     * 2^32 mod n = 2^30 are the biased ones and must be redrawn.  Find a state
     * whose next output lands there and check the result is a redraw. */
    gnp_rng_t r, probe;
    uint32_t n = 3u << 30, s;
    (void)state;
    for (s = 1; s < 100000u; s++) {
        uint64_t m;
        probe.state = s;
        m = (uint64_t)gnp_rng_next(&probe) * n;
        if ((uint32_t)m < (1u << 30)) {
            uint64_t m2;
            r.state = s;
            m2 = (uint64_t)gnp_rng_next(&probe) * n; /* the redraw */
            if ((uint32_t)m2 >= (1u << 30)) {
                assert_int_equal(gnp_rng_below(&r, n), (uint32_t)(m2 >> 32));
                return;
            }
        }
    }
    fail_msg("no probe state found");
}

/* The state whose next output is x: xorshift32 is a bijection, undone
 * step by step (each y = x ^ (x << k) is solved for x by repeating
 * x = y ^ (x << k), which fixes k more bits each time). */
static uint32_t unshift_left(uint32_t y, unsigned k)
{
    uint32_t x = y;
    unsigned i;
    for (i = 0; i < 32u / k; i++) {
        x = y ^ (x << k);
    }
    return x;
}

static uint32_t unshift_right(uint32_t y, unsigned k)
{
    uint32_t x = y;
    unsigned i;
    for (i = 0; i < 32u / k; i++) {
        x = y ^ (x >> k);
    }
    return x;
}

static uint32_t state_before(uint32_t x)
{
    return unshift_left(unshift_right(unshift_left(x, 5), 17), 13);
}

static void test_below_accepts_exactly_the_unbiased_draws(void **state)
{
    /* Every top half t of a first draw, for several n: the draw is kept
     * (one step of the generator) for exactly 2^16 - (2^16 mod n) values of
     * t, and those give each result exactly floor(2^16 / n) times: Lemire's
     * rejection is exact, not approximately uniform. */
    static const uint32_t ns[] = {2u, 3u, 1000u, 32769u, 40000u, 65535u};
    static uint32_t counts[65536];
    size_t i;
    (void)state;
    for (i = 0; i < sizeof ns / sizeof ns[0]; i++) {
        uint32_t n = ns[i], t, kept = 0, v;
        memset(counts, 0, sizeof counts);
        for (t = 0; t < 65536u; t++) {
            uint32_t x = (t << 16) | 0x5a5au;
            gnp_rng_t r;
            r.state = state_before(x);
            assert_int_equal(gnp_rng_next(&r), x); /* the inverse is right */
            r.state = state_before(x);
            v = gnp_rng_below(&r, n);
            if (r.state == x) { /* one draw: the first was kept */
                assert_int_equal(v, (t * n) >> 16);
                counts[v]++;
                kept++;
            }
        }
        assert_int_equal(kept, 65536u - 65536u % n);
        for (v = 0; v < n; v++) {
            assert_int_equal(counts[v], 65536u / n);
        }
    }
}

static void test_below_redraws_at_most_eight_times(void **state)
{
    /* n = 32769 rejects about half of all draws, so runs of 9 rejections
     * are common in 200,000 calls: the header's bound (at most 8 redraws,
     * leaving a bias below (n / 2^16)^8) must be reached and never passed. */
    unsigned most = 0;
    uint32_t k;
    (void)state;
    for (k = 0; k < 200000u; k++) {
        gnp_rng_t r, step;
        unsigned draws = 0;
        gnp_rng_seed(&r, k);
        step = r;
        (void)gnp_rng_below(&r, 32769u);
        while (step.state != r.state && draws < 100u) {
            (void)gnp_rng_next(&step);
            draws++;
        }
        most = draws > most ? draws : most;
    }
    assert_int_equal(most, 1 + 8);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_answers),
        cmocka_unit_test(test_seed_scrambles),
        cmocka_unit_test(test_u15_range_and_mean),
        cmocka_unit_test(test_below_zero_asserts),
        cmocka_unit_test(test_below_redraws_are_capped),
        cmocka_unit_test(test_below_is_uniform),
        cmocka_unit_test(test_below_small_range_uses_the_top_16_bits),
        cmocka_unit_test(test_below_small_range_rejects_the_surplus),
        cmocka_unit_test(test_below_rejects_the_surplus),
        cmocka_unit_test(test_below_accepts_exactly_the_unbiased_draws),
        cmocka_unit_test(test_below_redraws_at_most_eight_times),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
