/* sim_ir.c - see sim_ir.h. */
#include "sim/sim_ir.h"

#include <math.h>
#include <string.h>

#include "gnp/gnp_config.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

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

/* The 8 values of a reading rounded as ir_round() does.  With SSE2 (every
 * x86-64) two at a time and without a branch: maxpd and minpd are exactly
 * "v > 0 ? v : 0" and "v < 1023 ? v : 1023" (a NaN first operand gives the
 * second), and the clamped ends then truncate to 0 and 1023 as ir_round()'s
 * early returns give them.  GCC turns the scalar selects back into
 * branches (a quarter of the cost of a reading went to them). */
static void round_reading(const double v[GNP_SENSORS], uint16_t out[GNP_SENSORS])
{
#if defined(__SSE2__) && GNP_SENSORS == 8
    const __m128d zero = _mm_setzero_pd(), top = _mm_set1_pd((double)GNP_SENSOR_MAX), half = _mm_set1_pd(0.5);
    __m128i q[4];
    int k;
    for (k = 0; k < 4; k++) {
        __m128d x = _mm_min_pd(_mm_max_pd(_mm_loadu_pd(v + 2 * k), zero), top);
        q[k] = _mm_cvttpd_epi32(_mm_add_pd(x, half)); /* 2 int32 in the low half */
    }
    _mm_storeu_si128((__m128i *)(void *)out,
                     _mm_packs_epi32(_mm_unpacklo_epi64(q[0], q[1]), _mm_unpacklo_epi64(q[2], q[3])));
#else
    int i;
    for (i = 0; i < GNP_SENSORS; i++) {
        out[i] = ir_round(v[i]);
    }
#endif
}

void sim_ir_quantise_all(const double value[GNP_SENSORS], double sigma, sim_rng_t *rng,
                         uint16_t out[GNP_SENSORS], uint16_t clean[GNP_SENSORS])
{
    double noisy[GNP_SENSORS];
    int i;
    if (!(sigma > 0.0)) {
        round_reading(value, out);
        if (clean != NULL) {
            memcpy(clean, out, GNP_SENSORS * sizeof out[0]);
        }
        return;
    }
    sim_rng_gauss_fill(rng, noisy, GNP_SENSORS);
    for (i = 0; i < GNP_SENSORS; i++) {
        noisy[i] = value[i] + sigma * noisy[i];
    }
    round_reading(noisy, out);
    if (clean != NULL) {
        round_reading(value, clean);
    }
}
