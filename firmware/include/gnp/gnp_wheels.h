/*
 * gnp_wheels.h - the two wheel speeds as one value, everywhere they travel:
 * the agent returns them, the reward scores them, a board drives them and
 * the simulator moves the robot by them.
 *
 * A pair and never two integers: the core follows the paper's (vR, vL),
 * the simulator's kinematics read (L, R), and two int arguments in the
 * wrong order compile and mirror the robot.  A gnp_wheels_t's fields are
 * named, so a swap cannot compile unnoticed.  Fill one with designated
 * initializers: (gnp_wheels_t){.right = r, .left = l}.
 *
 * Speeds are integers in -GNP_SPEED_MAX..GNP_SPEED_MAX speed units (1 unit
 * = 8 mm/s, DESIGN.md); whoever uses a pair from outside the core (a
 * trace, a test) saturates each speed with gnp_sat_speed(), the one clamp.
 */
#ifndef GNP_WHEELS_H
#define GNP_WHEELS_H

#include <stdint.h>

#include "gnp/gnp_config.h"

typedef struct {
    int8_t right; /* the paper's vR, P0 */
    int8_t left;  /* the paper's vL, P1 */
} gnp_wheels_t;

/* v saturated into -GNP_SPEED_MAX..GNP_SPEED_MAX. */
static inline int gnp_sat_speed(int v)
{
    return (v > GNP_SPEED_MAX) ? GNP_SPEED_MAX : ((v < -GNP_SPEED_MAX) ? -GNP_SPEED_MAX : v);
}

#endif /* GNP_WHEELS_H */
