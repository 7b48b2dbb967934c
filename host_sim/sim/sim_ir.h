/*
 * sim_ir.h - the Khepera IR proximity sensor model: response tables, cone of
 * rays, noise and quantisation.
 *
 * Response to a white wall, distance from the sensor in mm -> value,
 * linearly interpolated between the points (docs/simulator.md, "IR
 * response", gives the sources and why Khepera I is the default):
 *
 *   khepera1 (default): the Khepera I, whose simulators (Michel's Khepera
 *   Simulator, KiKS) cast their rays 50 mm.  The Khepera II points below
 *   at half the distance up to 40 mm, then a linear fade to 0 at 50 mm:
 *
 *     <=4 1023    5 1000   10 450   15 275   20 190   25 150
 *      30 125    35  110   40 100   45  50   50   0   beyond: 0
 *
 *   so the paper's thresholds of C (one sensor above 100, none at 1000)
 *   mean "a sensor 5 to 40 mm from a wall".
 *
 *   khepera2: the table first used, read as the Khepera II manual's:
 *
 *     <=8 1023   10 1000   20 450   30 275   40 190   50 150
 *      60 125    70  110   80 100   90  90  100  80   beyond 100 mm: 0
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

#include "gnp/gnp_config.h"
#include "sim/sim_rng.h"

#ifndef SIM_IR_RAYS
#define SIM_IR_RAYS 3
#endif
#define SIM_IR_HALF_CONE (20.0 * 3.14159265358979323846 / 180.0) /* rad */
#define SIM_IR_WEIGHT_SIGMA (15.0 * 3.14159265358979323846 / 180.0) /* rad */

/* The response tables (the numbers above). */
typedef enum { SIM_IR_KHEPERA1 = 0, SIM_IR_KHEPERA2 = 1 } sim_ir_model_t;
#define SIM_IR_DEFAULT SIM_IR_KHEPERA1
#define SIM_IR_MODELS "khepera1 or khepera2"

/* The names settings and flags use, by value; NULL-terminated. */
extern const char *const sim_ir_model_names[];

/* By name as settings and flags spell them ("khepera1", "khepera2"):
 * 0, or -1 for an unknown name (*model untouched). */
int sim_ir_model_by_name(const char *name, sim_ir_model_t *model);
const char *sim_ir_model_name(sim_ir_model_t model);

/* Beyond this distance from the sensor the model reads 0 (mm). */
double sim_ir_reach_mm(sim_ir_model_t model);

#if SIM_IR_RAYS < 1 || SIM_IR_RAYS > 15
#error "SIM_IR_RAYS must be 1..15"
#endif

/* The response of model at distance d (mm from the sensor along its axis):
 * 1023 at and below the table's first point (also for d < 0: the sensor
 * touches or is pressed into a wall), 0 beyond sim_ir_reach_mm(). */
double sim_ir_response(sim_ir_model_t model, double distance_mm);

/* A table: value[k - 1] at distance k * step_mm for k = 1 .. n, 1023 up
 * to saturate_mm, linear from 1023 to value[0] in between, 0 beyond
 * n * step_mm.  (The arithmetic is the first model's, so khepera2 gives
 * exactly the values it gave.)  Public so that the rays can read it
 * inline; sim_ir_response() is sim_ir_table_response(sim_ir_table(m), d). */
typedef struct {
    double saturate_mm, step_mm;
    int n;
    double reach_mm;  /* n * step_mm, kept so that no read converts n */
    double value[11]; /* value[n] = value[n - 1]: d = reach reads it */
} sim_ir_table_t;

const sim_ir_table_t *sim_ir_table(sim_ir_model_t model);

static inline double sim_ir_table_response(const sim_ir_table_t *t, double d)
{
    double f;
    int i;
    if (!(d > t->saturate_mm)) { /* also NaN: treat as touching */
        return 1023.0;
    }
    if (d < t->step_mm) {
        return 1023.0 + (t->value[0] - 1023.0) * (d - t->saturate_mm) / (t->step_mm - t->saturate_mm);
    }
    if (d > t->reach_mm) {
        return 0.0;
    }
    /* Divisions, not multiplications by the reciprocal: those round
     * differently, and the values must stay the ones every result was
     * made with.  d <= reach = n step gives f <= n (the division rounds
     * monotonically and n step / step is n), and at f = n the padding
     * entry reads value[n - 1] + 0 * 0, the last point. */
    f = d / t->step_mm;
    i = (int)f; /* 1 .. n */
    f -= (double)i;
    return t->value[i - 1] + (t->value[i] - t->value[i - 1]) * f;
}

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

/* A whole reading: out[i] = sim_ir_quantise(value[i], sigma, rng) for
 * i = 0 .. 7 in that order (the same draws, the 8 deviates made at once by
 * sim_rng_gauss_fill), and clean (may be NULL) the same values quantised
 * with sigma 0. */
void sim_ir_quantise_all(const double value[GNP_SENSORS], double sigma, sim_rng_t *rng,
                         uint16_t out[GNP_SENSORS], uint16_t clean[GNP_SENSORS]);

#endif /* SIM_IR_H */
