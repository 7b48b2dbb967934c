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

#define GNP_REWARD_NEAR_MAX 1000 /* every sensor must be below this */
#define GNP_REWARD_NEAR_MIN 100  /* and one above this */

/* The paper's C: true when the robot is near a wall without touching it. */
bool gnp_reward_near_wall(const uint16_t sensors[GNP_SENSORS]);

/* r(t) in Q3.12, in [-1, 1].  Speeds outside -10..10 are clamped. */
gnp_q12_t gnp_reward_q12(const uint16_t sensors[GNP_SENSORS], int right, int left);

#endif /* GNP_REWARD_H */
