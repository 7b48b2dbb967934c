/*
 * gnp_fuzzy.h - fuzzy membership of a judgment sub node, and its branch.
 *
 * A judgment sub node reads one sensor value x (0..1023) and has parameters
 * beta < alpha.  Its membership to "near" is
 *
 *        mu(x)
 *      1 |            ________
 *        |           /
 *        |          /
 *      0 |_________/
 *        +--------+---+-------> x
 *               beta  alpha
 *
 *   mu = 0 for x <= beta, 1 for x >= alpha, (x - beta) / (alpha - beta) between.
 *
 * Branch 0 ("near") is taken with probability mu, branch 1 ("far")
 * otherwise.  The control loop decides the branch by comparing products, so it
 * needs no division: with u uniform in 0..32767, "near" iff
 * u * (alpha - beta) < (x - beta) * 32768, which holds for exactly
 * ceil(32768 (x - beta) / (alpha - beta)) values of u.  gnp_fuzzy_mu() returns
 * that same count, so P(near) = gnp_fuzzy_mu() / 32768 exactly.
 */
#ifndef GNP_FUZZY_H
#define GNP_FUZZY_H

#include <stdbool.h>
#include <stdint.h>

#include "gnp/gnp_fixed.h"

/* Branch indices of a judgment sub node. */
#define GNP_BRANCH_NEAR 0
#define GNP_BRANCH_FAR 1

/* mu(x) as a probability (ceil-rounded to 1/32768, see above).  Requires
 * beta < alpha; x above GNP_SENSOR_MAX behaves as GNP_SENSOR_MAX.  Uses a
 * division: for analysis and tests, not for the control loop. */
gnp_p15_t gnp_fuzzy_mu(uint16_t x, uint16_t beta, uint16_t alpha);

/* true ("near") with probability mu(x), given u uniform in 0..32767. */
static inline bool gnp_fuzzy_near(uint16_t x, uint16_t beta, uint16_t alpha, uint16_t u15)
{
    if (x <= beta) {
        return false;
    }
    if (x >= alpha) {
        return true;
    }
    /* (x - beta) < 1024 and u15 < 2^15: both products fit in 2^25. */
    return (uint32_t)u15 * (uint32_t)(alpha - beta) < ((uint32_t)(x - beta) << 15);
}

#endif /* GNP_FUZZY_H */
