/*
 * sim_world.h - one simulated Khepera in one arena: place it, step it with
 * two wheel speeds, read its 8 IR sensors.
 *
 * A world is made once from an arena (the arena must outlive it) and reused
 * for any number of episodes: sim_world_reset() puts the robot at a pose and
 * forgets everything earlier (Box2D included), so an episode's result never
 * depends on what the world ran before.  Worlds share nothing: use one per
 * thread.
 *
 * Work per robot step, and why it is cheap (docs/simulator.md):
 *
 *   - walls near the robot come from a uniform grid built at creation: each
 *     25 mm cell lists the segments within sensing range of any point in it
 *     (a few, however big the arena);
 *   - motion: the centre moves along the chord of the wheels' arc
 *     (sim_robot.h).  When the disc swept along that chord stays more than
 *     SIM_WORLD_CLEARANCE_MM from every wall, no contact is possible and the
 *     chord's end is taken as is.  Otherwise Box2D makes one step of 100 ms
 *     (the robot moves at most 8 mm, under a third of its radius, and
 *     continuous collision is on, so nothing tunnels) and decides where the
 *     walls let it end.  When Box2D's end point equals the free end point to
 *     within SIM_WORLD_FREE_TOL_MM (float rounding and negligible pushes), the
 *     free one is kept, so the trajectory depends on which path ran only in
 *     rare steps by corners, where Box2D's result depends on its own history
 *     (docs/simulator.md, "Only when needed");
 *   - sensors: rays cast against the near segments directly (IR light is not
 *     a collision; Box2D's ray cast costs about 930 instructions a ray).
 */
#ifndef SIM_WORLD_H
#define SIM_WORLD_H

#include <stdbool.h>
#include <stdint.h>

#include "gnp/gnp_config.h"
#include "sim/sim_arena.h"
#include "sim/sim_ir.h"
#include "sim/sim_rng.h"
#include "sim/sim_robot.h"

#define SIM_WORLD_CELL_MM 25.0
/* A step whose disc comes within this distance of touching a wall (Box2D's
 * disc, 1.5 mm larger than the robot, see sim_world.c) goes through Box2D. */
#define SIM_WORLD_CLEARANCE_MM 0.5
#define SIM_WORLD_FREE_TOL_MM 5.0e-3
/* A sensor's rays start this far behind it, inside the body, so that a
 * sensor at or just past a wall (s2 and s3 sit 0.5 mm outside the 27.5 mm
 * body) still sees that wall at distance <= 0 (1023). */
#define SIM_WORLD_RAY_BACK_MM 10.0

typedef struct sim_world sim_world_t;

/* Counters since the last reset (for tests and the benchmark). */
typedef struct {
    uint64_t steps;        /* robot steps */
    uint64_t box2d_steps;  /* steps that went through Box2D */
    uint64_t contact_steps; /* steps where a wall changed the motion */
    uint64_t toi_steps;    /* Box2D steps with its time of impact on */
} sim_world_stats_t;

/* A world of arena whose robot's IR sensors respond as ir (sim_ir.h).
 * NULL when out of memory. */
sim_world_t *sim_world_create(const sim_arena_t *arena, sim_ir_model_t ir);
void sim_world_destroy(sim_world_t *world);

const sim_arena_t *sim_world_arena(const sim_world_t *world);

/* Put the robot at pose and clear all history.  0, or -1 when the pose puts
 * the robot's disc over a wall or outside the arena (the world is then
 * unchanged), or when out of memory. */
int sim_world_reset(sim_world_t *world, sim_pose_t pose);

sim_pose_t sim_world_pose(const sim_world_t *world);

/* One robot step of SIM_STEP_S with the wheel speeds (speed units,
 * clamped to -10..10).  Returns true when a wall changed the motion. */
bool sim_world_step(sim_world_t *world, gnp_wheels_t wheels);

/* The 8 noise-free sensor values (real, 0..1023) at the current pose. */
void sim_world_sense(const sim_world_t *world, double value[GNP_SENSORS]);

/* The 8 integers the controller reads: sim_world_sense(), then
 * sim_ir_quantise() with sigma and rng, sensor 0 first.  clean (may be
 * NULL) receives the same values quantised without noise: where the robot
 * really is, for the score (sim_episode.h). */
void sim_world_read_ir(const sim_world_t *world, double sigma, sim_rng_t *rng,
                       uint16_t out[GNP_SENSORS], uint16_t clean[GNP_SENSORS]);

sim_world_stats_t sim_world_stats(const sim_world_t *world);

/* Test hook: when on, every step goes through Box2D (to check that both
 * paths give the same trajectory).  Off after create; kept across resets. */
void sim_world_force_box2d(sim_world_t *world, bool on);

/* Test hook: when on, Box2D's time of impact is on in every step that
 * approaches a wall not touched at the start, also where it provably
 * cannot act (to check that leaving it off there changes nothing).  Off
 * after create; kept across resets. */
void sim_world_force_toi(sim_world_t *world, bool on);

#endif /* SIM_WORLD_H */
