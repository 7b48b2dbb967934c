/*
 * gnp_sarsa.h - the two building blocks of each learning stage:
 * epsilon-greedy selection over a row of Q values, and the Sarsa update.
 *
 *   Sarsa (paper eq. 1 with its primes restored):
 *     Q(s,a) <- Q(s,a) + alpha * (r + gamma * Q(s',a') - Q(s,a))
 *
 * In fixed point: the target r + gamma*Q' is saturated to Q3.12 first, so
 * |target - Q| < 16 and the step alpha*(target - Q) cannot overflow; the new
 * Q lies between Q and the target.  Products round to nearest (halves away
 * from zero).  Rounding makes a step of less than half an LSB (2^-13) vanish:
 * with alpha = 0.1 the update stops moving Q once |target - Q| < 2^-13 / 0.1
 * = 1.2e-3.  docs/algorithm.md has the measured drift against double.
 *
 * All three are static inline: they run up to four times per node in the
 * control loop, and a call across files costs a Cortex-M0 more than the work.
 */
#ifndef GNP_SARSA_H
#define GNP_SARSA_H

#include <stdint.h>

#include "gnp/gnp_fixed.h"
#include "gnp/gnp_rng.h"

/* One Sarsa update; returns the new Q(s,a). */
static inline gnp_q12_t gnp_sarsa_update(gnp_q12_t q, gnp_q12_t reward, gnp_q12_t q_next,
                                         gnp_p15_t alpha, gnp_p15_t gamma)
{
    /* gamma * Q' is at most |Q'|: no saturation needed before the sum. */
    int32_t discounted = gnp_round_shift((int32_t)q_next * (int32_t)gnp_sat_p15(gamma),
                                         GNP_P15_FRAC_BITS);
    gnp_q12_t target = gnp_sat_q12((int32_t)reward + discounted);
    int32_t delta = (int32_t)target - (int32_t)q; /* |delta| <= 65535 */
    return gnp_sat_q12((int32_t)q + gnp_scale_p15(delta, alpha));
}

/* Index of the largest of q[0..n-1], the lowest index on ties.  n >= 1. */
static inline uint8_t gnp_argmax_q12(const gnp_q12_t *q, uint8_t n)
{
    uint8_t best = 0;
    uint8_t k;
    for (k = 1; k < n; k++) {
        if (q[k] > q[best]) {
            best = k;
        }
    }
    return best;
}

/*
 * Epsilon-greedy choice among q[0..n-1]: one draw u; if u < epsilon a uniform
 * index (a second draw), otherwise the greedy one.  The uniform choice may
 * pick the greedy action too (the textbook form).
 */
static inline uint8_t gnp_select_epsilon_greedy(const gnp_q12_t *q, uint8_t n, gnp_p15_t epsilon,
                                                gnp_rng_t *rng)
{
    if (gnp_rng_u15(rng) < epsilon) {
        return (uint8_t)gnp_rng_below(rng, n);
    }
    return gnp_argmax_q12(q, n);
}

#endif /* GNP_SARSA_H */
