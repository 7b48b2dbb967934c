/*
 * gnp_reward.h - the wall-following reward of the paper's eq. (7), on board.
 *
 *   r(t) = (vR + vL) / 20 * (1 - sqrt(|vR - vL| / 20)) * C
 *
 *   C = 1 when every sensor reads below 1000 and at least one above 100
 *       (near a wall but not touching it), else 0.
 *
 * Wheel speeds are integers in -10..10, so s = vR + vL and d = |vR - vL| take
 * 41 x 21 values.  The core keeps (1 - sqrt(d/20)) / 20 for d = 0..20 in Q.24
 * (a 21-entry table, no sqrt at run time) and returns s times it rounded to
 * Q3.12: the correctly rounded value of r for every pair of speeds (a test
 * compares all 441 pairs with a double computation).  The simulator credits
 * this same function, so it rewards exactly what a robot would compute.
 */
#ifndef GNP_REWARD_H
#define GNP_REWARD_H

#include <stdbool.h>
#include <stdint.h>

#include "gnp/gnp_config.h"
#include "gnp/gnp_fixed.h"
#include "gnp/gnp_wheels.h"

#define GNP_REWARD_NEAR_MAX 1000 /* every sensor must be below this */
#define GNP_REWARD_NEAR_MIN 100  /* and one above this */

/* The paper's C: true when the robot is near a wall without touching it. */
bool gnp_reward_near_wall(const uint16_t sensors[GNP_SENSORS]);

/* r(t) in Q3.12, in [-1, 1], of the wheel speeds of a step and the
 * sensors read after it.  Speeds outside -10..10 are clamped. */
gnp_q12_t gnp_reward_q12(const uint16_t sensors[GNP_SENSORS], gnp_wheels_t wheels);

/*
 * An on-board filter for the readings C is judged on: each sensor's median
 * of its last three readings.  With Gaussian noise of sigma 50 on 8 sensors
 * and no wall in range, one raw reading above 100 (C = 1 by noise alone)
 * happens in about 17 % of steps; the median of three has a spread of
 * about 0.67 sigma and lets that happen in about 1 % (docs/algorithm.md).
 * It costs 32 bytes of state and a few comparisons per sensor, and lags a
 * true change by one step (the robot moves at most 8 mm in a step).
 *
 * The caller owns the state: gnp_median3_init(), then once per step
 * gnp_median3_push() with the step's readings; out receives the medians
 * (the readings themselves for the first push, the lower of two for the
 * second).
 */
typedef struct {
    uint16_t older[GNP_SENSORS];
    uint16_t old[GNP_SENSORS];
    uint8_t count; /* readings pushed so far, up to 2 */
} gnp_median3_t;

void gnp_median3_init(gnp_median3_t *f);
void gnp_median3_push(gnp_median3_t *f, const uint16_t in[GNP_SENSORS], uint16_t out[GNP_SENSORS]);

#endif /* GNP_REWARD_H */
