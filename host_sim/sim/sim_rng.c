/* sim_rng.c - see sim_rng.h. */
#include "sim/sim_rng.h"

#include <math.h>
#include <pthread.h>

#define GOLDEN_GAMMA 0x9e3779b97f4a7c15ull

uint64_t sim_mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

uint64_t sim_seed_derive(uint64_t seed, uint64_t stream)
{
    return sim_mix64(seed + (stream + 1u) * GOLDEN_GAMMA);
}

static void zig_init(void);
static pthread_once_t zig_once = PTHREAD_ONCE_INIT;

void sim_rng_seed(sim_rng_t *rng, uint64_t seed)
{
    unsigned k;
    /* Every generator is seeded before its first deviate: the place to make
     * sure the ziggurat's table exists, off the per-deviate path. */
    pthread_once(&zig_once, zig_init);
    for (k = 0; k < 4; k++) {
        seed += GOLDEN_GAMMA;
        rng->s[k] = sim_mix64(seed);
    }
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

uint64_t sim_rng_next(sim_rng_t *rng)
{
    uint64_t *s = rng->s;
    uint64_t result = rotl(s[1] * 5u, 7) * 9u;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double sim_rng_unit(sim_rng_t *rng)
{
    return (double)(sim_rng_next(rng) >> 11) * (1.0 / 9007199254740992.0);
}

/* Ziggurat of 128 layers of equal area V under f(x) = exp(-x^2 / 2), the
 * base layer including the tail beyond R (Marsaglia & Tsang 2000). */
#define ZIG_LAYERS 128
#define ZIG_R 3.442619855899
#define ZIG_V 9.91256303526217e-3

static double zig_x[ZIG_LAYERS + 1];  /* right edge of layer i; x[0] = V / f(R) */
static double zig_ratio[ZIG_LAYERS];  /* x[i+1] / x[i]: the part of layer i under f */

static void zig_init(void)
{
    double f = exp(-0.5 * ZIG_R * ZIG_R);
    int i;
    zig_x[0] = ZIG_V / f;
    zig_x[1] = ZIG_R;
    zig_x[ZIG_LAYERS] = 0.0;
    for (i = 2; i < ZIG_LAYERS; i++) {
        zig_x[i] = sqrt(-2.0 * log(ZIG_V / zig_x[i - 1] + f));
        f = exp(-0.5 * zig_x[i] * zig_x[i]);
    }
    for (i = 0; i < ZIG_LAYERS; i++) {
        zig_ratio[i] = zig_x[i + 1] / zig_x[i];
    }
}

/* |x| > R from the tail (Marsaglia 1964), with the sign of negative. */
static double zig_tail(sim_rng_t *rng, int negative)
{
    double x, y;
    do {
        x = log(1.0 - sim_rng_unit(rng)) / ZIG_R; /* 1 - u in (0, 1]: no log(0) */
        y = log(1.0 - sim_rng_unit(rng));
    } while (-2.0 * y < x * x);
    return negative ? x - ZIG_R : ZIG_R - x;
}

/* Layer i's draw u fell outside its rectangle: the wedge or the tail, and
 * new draws until one is accepted (about 1 % of deviates come here). */
static double zig_slow(sim_rng_t *rng, unsigned i, double u)
{
    for (;;) {
        uint64_t bits;
        double x, f0, f1;
        if (i == 0) {
            return zig_tail(rng, u < 0.0);
        }
        /* In the wedge between the rectangle and f: accept under f. */
        x = u * zig_x[i];
        f0 = exp(-0.5 * (zig_x[i] * zig_x[i] - x * x));
        f1 = exp(-0.5 * (zig_x[i + 1] * zig_x[i + 1] - x * x));
        if (f1 + sim_rng_unit(rng) * (f0 - f1) < 1.0) {
            return x;
        }
        bits = sim_rng_next(rng);
        i = (unsigned)(bits & (ZIG_LAYERS - 1));
        u = 2.0 * ((double)(bits >> 11) * (1.0 / 9007199254740992.0)) - 1.0;
        if (fabs(u) < zig_ratio[i]) {
            return u * zig_x[i];
        }
    }
}

double sim_rng_gauss(sim_rng_t *rng)
{
    uint64_t bits = sim_rng_next(rng);
    unsigned i = (unsigned)(bits & (ZIG_LAYERS - 1));                           /* low 7 bits: layer */
    double u = 2.0 * ((double)(bits >> 11) * (1.0 / 9007199254740992.0)) - 1.0; /* high 53 bits */
    if (fabs(u) < zig_ratio[i]) {
        return u * zig_x[i]; /* inside the layer's rectangle, under f */
    }
    return zig_slow(rng, i, u);
}
