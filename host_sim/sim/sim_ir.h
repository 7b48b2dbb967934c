/*
 * sim_ir.h - the Khepera IR proximity sensor model: response table, cone of
 * rays, noise and quantisation.
 *
 * Response to a white wall (Khepera II manual, DESIGN.md), distance from the
 * sensor in mm -> value, linearly interpolated between the points:
 *
 *   <=8 1023   10 1000   20 450   30 275   40 190   50 150
 *    60 125    70 110    80 100   90  90  100  80   beyond 100 mm: 0
 *
 * A sensor is SIM_IR_RAYS rays spread evenly over +-SIM_IR_HALF_CONE around
 * its axis, with Gaussian weights (sigma = SIM_IR_WEIGHT_SIGMA, normalised to
 * sum 1).  A ray that hits a wall at distance t from the sensor, at angle a
 * off the axis, contributes table(t cos a): the distance projected on the
 * axis, so that a flat wall facing the sensor at distance d reads exactly
 * table(d) whatever the number of rays, while a wall at an angle, an edge or
 * a corner that only some rays see reads less.  A ray that hits nothing
 * within reach contributes 0.  The value is the weighted sum (a real number
 * in [0, 1023]); sim_ir_quantise() adds the noise and makes the integer the
 * controller reads.
 */
#ifndef SIM_IR_H
#define SIM_IR_H

#include <stdint.h>

#include "sim/sim_rng.h"

#ifndef SIM_IR_RAYS
#define SIM_IR_RAYS 3
#endif
#define SIM_IR_HALF_CONE (20.0 * 3.14159265358979323846 / 180.0) /* rad */
#define SIM_IR_WEIGHT_SIGMA (15.0 * 3.14159265358979323846 / 180.0) /* rad */
#define SIM_IR_REACH_MM 100.0

#if SIM_IR_RAYS < 1 || SIM_IR_RAYS > 15
#error "SIM_IR_RAYS must be 1..15"
#endif

/* The response table at distance d (mm from the sensor along its axis);
 * d <= 8 gives 1023 (also for d < 0: the sensor touches or is pressed into
 * a wall), d > SIM_IR_REACH_MM gives 0. */
double sim_ir_response(double distance_mm);

/* The rays of one sensor: angle off the axis (rad) and weight (sum 1). */
typedef struct {
    double angle;
    double weight;
} sim_ir_ray_t;

void sim_ir_rays(sim_ir_ray_t rays[SIM_IR_RAYS]);

/*
 * The integer the controller reads: value + sigma * N(0,1), clamped to
 * 0..1023 and rounded to nearest (halves up).  sigma = 0 draws nothing from
 * rng (which may then be NULL), so noise-free runs do not depend on it.
 */
uint16_t sim_ir_quantise(double value, double sigma, sim_rng_t *rng);

#endif /* SIM_IR_H */
