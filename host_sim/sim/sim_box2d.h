/*
 * sim_box2d.h - the only door to Box2D 2.4.1: a C API over one b2World
 * holding the arena's walls and the robot's disc.  No Box2D type crosses it.
 *
 * Box2D is the collision engine: it stops the disc at walls and lets it
 * slide along them.  It does not drive the robot: the caller asks for a
 * displacement over one step (the chord of the wheels' arc, sim_robot.h)
 * and gets back where the walls let the disc end.  Heading is not Box2D's
 * business (the disc has fixed rotation and no friction, so a wall cannot
 * turn it; the caller keeps the heading).
 *
 * Scale: Box2D's tolerances are tuned for objects of 0.1..10 units, so the
 * bridge works in units of 100 mm (robot radius 0.275): its linear slop
 * (0.005 units) is 0.5 mm and walls are made skinless (edge radius 0), so
 * the disc stops within 0.5 mm of a wall instead of 8.5 mm off it.
 *
 * Settings, for history independence: warm starting off (no impulse carried
 * from one step to the next) and continuous collision on (no tunnelling).
 * sim_b2_reset() rebuilds the b2World so that an episode never depends on
 * what ran before it in the same world.
 *
 * Threads: each sim_b2_t is independent; Box2D's one global table (contact
 * functions, filled at the first contact ever) is filled once under
 * pthread_once by sim_b2_create, so worlds may then run in parallel.
 */
#ifndef SIM_BOX2D_H
#define SIM_BOX2D_H

#include <stddef.h>

#include "sim/sim_arena.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sim_b2 sim_b2_t;

/* A world with the segments as two-sided static edges and a disc of the given
 * radius (mm).  The segments are copied.  NULL when out of memory. */
sim_b2_t *sim_b2_create(const sim_segment_t *segments, size_t n_segments, double radius_mm);

void sim_b2_destroy(sim_b2_t *b2);

/* Rebuild the b2World from scratch (same walls and disc). 0, or -1 when out
 * of memory (the old world is then kept). */
int sim_b2_reset(sim_b2_t *b2);

/* Put the disc at (x, y) mm, ask for a displacement (dx, dy) mm over one
 * Box2D step of dt seconds, and return where it ended (mm).  continuous:
 * run Box2D's time of impact, which a step needs when it may reach a wall
 * the disc does not already touch (walls it touches are held off by the
 * contact solver; the TOI is a third of the cost of a step). */
void sim_b2_move(sim_b2_t *b2, double x, double y, double dx, double dy, double dt, int continuous,
                 double *x_out, double *y_out);

#ifdef __cplusplus
}
#endif

#endif /* SIM_BOX2D_H */
