/*
 * sim_behaviour.h - what a robot did in an episode, beside the reward it
 * earned: is it following walls?  A controller can earn eq. (7)'s reward
 * without following a wall (looping near one, or feeding on sensor noise),
 * so every report puts these next to the reward (docs/experiments.md).
 *
 * Measured at the pose after every step, from the arena's walls (not from
 * the sensors), with d = distance from the robot's body (its 27.5 mm disc)
 * to the nearest wall:
 *
 *   band_share         steps with SIM_BAND_NEAR_MM <= d <= SIM_BAND_FAR_MM
 *                      (5..40 mm: near a wall, not touching it) / steps
 *   mean_wall_mm       mean d
 *   wall_passed_share  the share of the arena's wall length (boundary,
 *                      obstacles and thin walls) that was the nearest wall
 *                      within SIM_BAND_FAR_MM at some step, in cells of
 *                      about SIM_BEHAVIOUR_CELL_MM
 *   outer_laps         net laps along the outer wall (boundary): the
 *                      progress of the nearest boundary point, summed over
 *                      consecutive steps that are both within
 *                      SIM_BAND_FAR_MM of the boundary, over its perimeter
 *                      (either direction; going back undoes progress)
 *   contact_share      steps in which a wall changed the motion / steps
 */
#ifndef SIM_BEHAVIOUR_H
#define SIM_BEHAVIOUR_H

#include <stdbool.h>
#include <stdint.h>

#include "sim/sim_arena.h"

#define SIM_BAND_NEAR_MM 5.0
#define SIM_BAND_FAR_MM 40.0
#define SIM_BEHAVIOUR_CELL_MM 10.0
/* Cells of wall length at most; a longer total makes the cells longer. */
#define SIM_BEHAVIOUR_MAX_CELLS 8192

typedef struct {
    uint32_t steps;
    double band_share;
    double mean_wall_mm;
    double wall_passed_share;
    double outer_laps;
    double contact_share;
} sim_behaviour_t;

/* The running measurement of one episode (caller-owned; about 10 KB). */
typedef struct {
    const sim_arena_t *arena;
    double cell_mm;
    uint32_t first_cell[SIM_ARENA_MAX_SEGMENTS + 1];
    uint8_t passed[SIM_BEHAVIOUR_MAX_CELLS];
    double perimeter;          /* of the boundary */
    double length[SIM_ARENA_MAX_SEGMENTS];      /* of each segment */
    double along_start[SIM_ARENA_MAX_SEGMENTS]; /* boundary arc length at each boundary segment */
    bool on_boundary[SIM_ARENA_MAX_SEGMENTS];
    uint32_t steps, band_steps, contact_steps;
    double wall_sum;
    double progress, last_along;
    bool last_on_boundary;
} sim_behaviour_acc_t;

void sim_behaviour_begin(sim_behaviour_acc_t *acc, const sim_arena_t *arena);
/* The robot's centre after a step, and whether a wall changed its motion. */
void sim_behaviour_add(sim_behaviour_acc_t *acc, double x, double y, bool contact);
sim_behaviour_t sim_behaviour_end(const sim_behaviour_acc_t *acc);

#endif /* SIM_BEHAVIOUR_H */
