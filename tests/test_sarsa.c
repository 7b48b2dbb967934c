/* test_sarsa.c - the Sarsa update and epsilon-greedy selection.
 *
 * The fixed-point update is compared with a double-precision implementation
 * of the same equation written here, over long runs of updates on a table
 * shaped like the agent's chains (rewards every few transitions, as at step
 * boundaries).  The stated bound: during 20000 updates no Q value is ever
 * more than 0.01 (41 LSB of Q3.12) from the double reference, for the paper's
 * case A (alpha 0.10) and case B (alpha 0.70) with gamma 0.9. */
#include "gnp_test_util.h"

#include <math.h>
#include <stdio.h>

#include "gnp/gnp_sarsa.h"

#define STATES 32
#define MAX_ERR 0.01

static double ref_update(double q, double r, double q_next, double alpha, double gamma)
{
    return q + alpha * (r + gamma * q_next - q);
}

/* Runs n updates with fixed and double tables side by side; returns the
 * largest |fixed - double| seen at any update of the run, and the final
 * mean |Q|. */
static double run_chain(gnp_p15_t alpha, gnp_p15_t gamma, int n, unsigned seed, double *mean_abs)
{
    gnp_q12_t qf[STATES] = {0};
    double qd[STATES] = {0};
    test_rng_t r = {seed};
    double a = alpha / 32768.0, g = gamma / 32768.0, worst = 0, sum = 0;
    int s = 0, k;
    for (k = 0; k < n; k++) {
        int s_next = test_rng_int(&r, 0, STATES - 1);
        /* a reward every 2..10 transitions, of the sizes eq. (7) gives */
        gnp_q12_t rew = 0;
        if (test_rng_int(&r, 0, 3) == 0) {
            rew = (gnp_q12_t)test_rng_int(&r, -1000, 4096);
        }
        qf[s] = gnp_sarsa_update(qf[s], rew, qf[s_next], alpha, gamma);
        qd[s] = ref_update(qd[s], rew / 4096.0, qd[s_next], a, g);
        {
            /* the error of the value just updated, at every step of the run */
            double e = fabs(qf[s] / 4096.0 - qd[s]);
            worst = e > worst ? e : worst;
        }
        s = s_next;
    }
    for (k = 0; k < STATES; k++) {
        sum += fabs(qd[k]);
    }
    *mean_abs = sum / STATES;
    return worst;
}

static void test_matches_double_case_a(void **state)
{
    double mean, worst = 0;
    unsigned seed;
    (void)state;
    for (seed = 1; seed <= 5; seed++) {
        double e = run_chain(GNP_P15_RATIO(1, 10), GNP_P15_RATIO(9, 10), 20000, seed, &mean);
        worst = e > worst ? e : worst;
    }
    printf("    case A (alpha 0.10): max |Q12 - double| = %.5f (%.1f LSB), mean |Q| = %.3f\n",
           worst, worst * 4096, mean);
    assert_true(worst < MAX_ERR);
}

static void test_matches_double_case_b(void **state)
{
    double mean, worst = 0;
    unsigned seed;
    (void)state;
    for (seed = 1; seed <= 5; seed++) {
        double e = run_chain(GNP_P15_RATIO(7, 10), GNP_P15_RATIO(9, 10), 20000, seed, &mean);
        worst = e > worst ? e : worst;
    }
    printf("    case B (alpha 0.70): max |Q12 - double| = %.5f (%.1f LSB), mean |Q| = %.3f\n",
           worst, worst * 4096, mean);
    assert_true(worst < MAX_ERR);
}

static void test_update_edges(void **state)
{
    (void)state;
    /* alpha = 0: nothing moves; alpha = 1: Q becomes the target. */
    assert_int_equal(gnp_sarsa_update(1234, 4096, 4096, 0, 29491), 1234);
    assert_int_equal(gnp_sarsa_update(1234, 4096, 0, 32768, 29491), 4096);
    /* one hand-worked step: Q=0.5, r=1, Q'=1, alpha .5, gamma .5 -> 0.5 + .5(1.5 - .5) = 1 */
    assert_int_equal(gnp_sarsa_update(2048, 4096, 4096, 16384, 16384), 4096);
    /* The target saturates: Q stays in range at every extreme. */
    assert_int_equal(gnp_sarsa_update(GNP_Q12_MAX, GNP_Q12_MAX, GNP_Q12_MAX, 32768, 32768), GNP_Q12_MAX);
    assert_int_equal(gnp_sarsa_update(GNP_Q12_MIN, GNP_Q12_MIN, GNP_Q12_MIN, 32768, 32768), GNP_Q12_MIN);
    assert_int_equal(gnp_sarsa_update(GNP_Q12_MIN, GNP_Q12_MAX, GNP_Q12_MAX, 32768, 32768), GNP_Q12_MAX);
    assert_int_equal(gnp_sarsa_update(GNP_Q12_MAX, GNP_Q12_MIN, GNP_Q12_MIN, 32768, 32768), GNP_Q12_MIN);
    /* Half way between the extremes, alpha 0.5: no overflow in the step. */
    assert_int_equal(gnp_sarsa_update(GNP_Q12_MIN, GNP_Q12_MAX, 0, 16384, 0), 0);
    /* A parameter above 1.0 is clamped to 1.0. */
    assert_int_equal(gnp_sarsa_update(0, 4096, 0, 65535, 0), 4096);
}

static void test_argmax_ties_take_the_lowest(void **state)
{
    static const gnp_q12_t q1[] = {5, 9, 9, 2};
    static const gnp_q12_t q2[] = {-3, -3};
    static const gnp_q12_t q3[] = {GNP_Q12_MIN, GNP_Q12_MAX, GNP_Q12_MAX};
    (void)state;
    assert_int_equal(gnp_argmax_q12(q1, 4), 1);
    assert_int_equal(gnp_argmax_q12(q2, 2), 0);
    assert_int_equal(gnp_argmax_q12(q3, 3), 1);
    assert_int_equal(gnp_argmax_q12(q3, 1), 0);
}

static void test_epsilon_greedy_frequencies(void **state)
{
    /* eps = 0: always greedy.  eps = 1: uniform.  eps = 0.15, 2 actions:
     * the non-greedy one with probability 0.075 (within 5 sd at N = 1e5). */
    static const gnp_q12_t q[] = {100, 400, 200};
    gnp_rng_t rng;
    int counts[3] = {0}, k;
    const int n = 100000;
    (void)state;
    gnp_rng_seed(&rng, 11u);
    for (k = 0; k < 1000; k++) {
        assert_int_equal(gnp_select_epsilon_greedy(q, 3, 0, &rng), 1);
    }
    for (k = 0; k < n; k++) {
        counts[gnp_select_epsilon_greedy(q, 3, 32768, &rng)]++;
    }
    for (k = 0; k < 3; k++) {
        assert_true(fabs(counts[k] / (double)n - 1.0 / 3.0) < 5 * sqrt(2.0 / 9.0 / n));
    }
    counts[0] = counts[1] = 0;
    for (k = 0; k < n; k++) {
        counts[gnp_select_epsilon_greedy(q, 2, GNP_P15_RATIO(15, 100), &rng)]++;
    }
    assert_true(fabs(counts[0] / (double)n - 0.075) < 5 * sqrt(0.075 * 0.925 / n));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_matches_double_case_a),
        cmocka_unit_test(test_matches_double_case_b),
        cmocka_unit_test(test_update_edges),
        cmocka_unit_test(test_argmax_ties_take_the_lowest),
        cmocka_unit_test(test_epsilon_greedy_frequencies),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
