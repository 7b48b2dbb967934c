/* sim_ir.c - see sim_ir.h. */
#include "sim/sim_ir.h"

#include <math.h>
#include <string.h>

#include "gnp/gnp_config.h"

/* SSE2 (every x86-64) for the rounding; SIM_NO_SIMD builds the portable
 * code instead, which gives the same integers (the -O0 determinism test
 * is built so). */
#if defined(__SSE2__) && !defined(SIM_NO_SIMD)
#define SIM_IR_SSE2 1
#include <emmintrin.h>
#else
#define SIM_IR_SSE2 0
#endif

static const sim_ir_table_t tables[] = {
    [SIM_IR_KHEPERA1] = {4.0, 5.0, 10, 10 * 5.0, {1000, 450, 275, 190, 150, 125, 110, 100, 50, 0, 0}},
    [SIM_IR_KHEPERA2] = {8.0, 10.0, 10, 10 * 10.0, {1000, 450, 275, 190, 150, 125, 110, 100, 90, 80, 80}},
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
    return tables[model].reach_mm;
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

/* The 8 values of a reading, value[i] + sigma * g[i] (or value[i] alone
 * when g is NULL), rounded as ir_round() does.  With SSE2 (every x86-64)
 * two at a time and without a branch: maxpd and minpd are exactly
 * "v > 0 ? v : 0" and "v < 1023 ? v : 1023" (a NaN first operand gives the
 * second), and the clamped ends then truncate to 0 and 1023 as ir_round()'s
 * early returns give them; the product and the sum round as the scalar
 * ones do.  GCC turns the scalar selects back into branches (a quarter of
 * the cost of a reading went to them). */
#if SIM_IR_SSE2 && GNP_SENSORS == 8
static inline __m128i round_pair(const double *value, const double *g, __m128d sigma)
{
    __m128d x = _mm_loadu_pd(value);
    if (g != NULL) {
        x = _mm_add_pd(x, _mm_mul_pd(sigma, _mm_loadu_pd(g)));
    }
    x = _mm_min_pd(_mm_max_pd(x, _mm_setzero_pd()), _mm_set1_pd((double)GNP_SENSOR_MAX));
    return _mm_cvttpd_epi32(_mm_add_pd(x, _mm_set1_pd(0.5))); /* 2 int32 in the low half */
}

static inline void round_reading(const double value[GNP_SENSORS], const double *g, double sigma,
                                 uint16_t out[GNP_SENSORS])
{
    const __m128d s = _mm_set1_pd(sigma);
    __m128i q01 = _mm_unpacklo_epi64(round_pair(value, g, s), round_pair(value + 2, g == NULL ? NULL : g + 2, s));
    __m128i q23 = _mm_unpacklo_epi64(round_pair(value + 4, g == NULL ? NULL : g + 4, s),
                                     round_pair(value + 6, g == NULL ? NULL : g + 6, s));
    _mm_storeu_si128((__m128i *)(void *)out, _mm_packs_epi32(q01, q23));
}
#else
static void round_reading(const double value[GNP_SENSORS], const double *g, double sigma,
                          uint16_t out[GNP_SENSORS])
{
    int i;
    for (i = 0; i < GNP_SENSORS; i++) {
        out[i] = ir_round(g != NULL ? value[i] + sigma * g[i] : value[i]);
    }
}
#endif

void sim_ir_quantise_all(const double value[GNP_SENSORS], double sigma, sim_rng_t *rng,
                         uint16_t out[GNP_SENSORS], uint16_t clean[GNP_SENSORS])
{
    double g[GNP_SENSORS];
    if (!(sigma > 0.0)) {
        round_reading(value, NULL, 0.0, out);
        if (clean != NULL) {
            memcpy(clean, out, GNP_SENSORS * sizeof out[0]);
        }
        return;
    }
    sim_rng_gauss_fill(rng, g, GNP_SENSORS);
    round_reading(value, g, sigma, out);
    if (clean != NULL) {
        round_reading(value, NULL, 0.0, clean);
    }
}
