/* sim_ir.c - see sim_ir.h. */
#include "sim/sim_ir.h"

#include <math.h>
#include <string.h>

#include "gnp/gnp_config.h"

static const sim_ir_table_t tables[] = {
    [SIM_IR_KHEPERA1] = {4.0, 5.0, 10, {1000, 450, 275, 190, 150, 125, 110, 100, 50, 0}},
    [SIM_IR_KHEPERA2] = {8.0, 10.0, 10, {1000, 450, 275, 190, 150, 125, 110, 100, 90, 80}},
};

const char *const sim_ir_model_names[] = {[SIM_IR_KHEPERA1] = "khepera1", [SIM_IR_KHEPERA2] = "khepera2", NULL};

int sim_ir_model_by_name(const char *name, sim_ir_model_t *model)
{
    size_t k;
    for (k = 0; sim_ir_model_names[k] != NULL; k++) {
        if (strcmp(name, sim_ir_model_names[k]) == 0) {
            *model = (sim_ir_model_t)k;
            return 0;
        }
    }
    return -1;
}

const char *sim_ir_model_name(sim_ir_model_t model)
{
    return (unsigned)model < sizeof tables / sizeof tables[0] ? sim_ir_model_names[model] : "?";
}

const sim_ir_table_t *sim_ir_table(sim_ir_model_t model)
{
    return &tables[model];
}

double sim_ir_reach_mm(sim_ir_model_t model)
{
    const sim_ir_table_t *t = &tables[model];
    return (double)t->n * t->step_mm;
}

double sim_ir_response(sim_ir_model_t model, double d)
{
    return sim_ir_table_response(&tables[model], d);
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

/* Clamp to 0..1023 and round to nearest, halves up (NaN reads 0). */
static uint16_t ir_round(double v)
{
    if (!(v > 0.0)) {
        return 0;
    }
    if (v >= (double)GNP_SENSOR_MAX) {
        return GNP_SENSOR_MAX;
    }
    return (uint16_t)(v + 0.5); /* v > 0: truncation is floor */
}

uint16_t sim_ir_quantise(double value, double sigma, sim_rng_t *rng)
{
    double v = value;
    if (sigma > 0.0) {
        v += sigma * sim_rng_gauss(rng);
    }
    return ir_round(v);
}

void sim_ir_quantise_all(const double value[GNP_SENSORS], double sigma, sim_rng_t *rng,
                         uint16_t out[GNP_SENSORS], uint16_t clean[GNP_SENSORS])
{
    double g[GNP_SENSORS];
    int i;
    if (!(sigma > 0.0)) {
        for (i = 0; i < GNP_SENSORS; i++) {
            out[i] = ir_round(value[i]);
        }
        if (clean != NULL) {
            memcpy(clean, out, GNP_SENSORS * sizeof out[0]);
        }
        return;
    }
    sim_rng_gauss_fill(rng, g, GNP_SENSORS);
    for (i = 0; i < GNP_SENSORS; i++) {
        out[i] = ir_round(value[i] + sigma * g[i]);
    }
    if (clean != NULL) {
        for (i = 0; i < GNP_SENSORS; i++) {
            clean[i] = ir_round(value[i]);
        }
    }
}
