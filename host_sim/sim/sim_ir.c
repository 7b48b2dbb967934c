/* sim_ir.c - see sim_ir.h. */
#include "sim/sim_ir.h"

#include <math.h>

#include "gnp/gnp_config.h"

/* Table points from 10 mm to 100 mm, every 10 mm. */
static const double response_10mm[10] = {1000, 450, 275, 190, 150, 125, 110, 100, 90, 80};

double sim_ir_response(double d)
{
    double f;
    int i;
    if (!(d > 8.0)) { /* also NaN: treat as touching */
        return 1023.0;
    }
    if (d < 10.0) {
        return 1023.0 + (1000.0 - 1023.0) * (d - 8.0) / 2.0;
    }
    if (d > SIM_IR_REACH_MM) {
        return 0.0;
    }
    f = d / 10.0;
    i = (int)f; /* 1..10 */
    if (i >= 10) {
        return response_10mm[9];
    }
    f -= (double)i;
    return response_10mm[i - 1] + (response_10mm[i] - response_10mm[i - 1]) * f;
}

void sim_ir_rays(sim_ir_ray_t rays[SIM_IR_RAYS])
{
    double total = 0.0;
    int j;
    for (j = 0; j < SIM_IR_RAYS; j++) {
        double a = SIM_IR_RAYS == 1 ? 0.0
                                    : SIM_IR_HALF_CONE * (2.0 * j / (SIM_IR_RAYS - 1) - 1.0);
        rays[j].angle = a;
        rays[j].weight = exp(-0.5 * (a / SIM_IR_WEIGHT_SIGMA) * (a / SIM_IR_WEIGHT_SIGMA));
        total += rays[j].weight;
    }
    for (j = 0; j < SIM_IR_RAYS; j++) {
        rays[j].weight /= total;
    }
}

uint16_t sim_ir_quantise(double value, double sigma, sim_rng_t *rng)
{
    double v = value;
    if (sigma > 0.0) {
        v += sigma * sim_rng_gauss(rng);
    }
    if (!(v > 0.0)) {
        return 0;
    }
    if (v >= (double)GNP_SENSOR_MAX) {
        return GNP_SENSOR_MAX;
    }
    return (uint16_t)(v + 0.5); /* v > 0: truncation is floor */
}
