/* gnp_sarsa.c - epsilon-greedy selection and the Sarsa update (see gnp_sarsa.h). */
#include "gnp/gnp_sarsa.h"

gnp_q12_t gnp_sarsa_update(gnp_q12_t q, gnp_q12_t reward, gnp_q12_t q_next, gnp_p15_t alpha,
                           gnp_p15_t gamma)
{
    /* gamma * Q' is at most |Q'|: no saturation needed before the sum. */
    int32_t discounted = gnp_round_shift((int32_t)q_next * (int32_t)gnp_sat_p15(gamma),
                                         GNP_P15_FRAC_BITS);
    gnp_q12_t target = gnp_sat_q12((int32_t)reward + discounted);
    int32_t delta = (int32_t)target - (int32_t)q; /* |delta| <= 65535 */
    return gnp_sat_q12((int32_t)q + gnp_scale_p15(delta, alpha));
}

uint8_t gnp_argmax_q12(const gnp_q12_t *q, uint8_t n)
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

uint8_t gnp_select_epsilon_greedy(const gnp_q12_t *q, uint8_t n, gnp_p15_t epsilon,
                                  gnp_rng_t *rng)
{
    if (gnp_rng_u15(rng) < epsilon) {
        return (uint8_t)gnp_rng_below(rng, n);
    }
    return gnp_argmax_q12(q, n);
}
