/* sim_rng.c - see sim_rng.h. */
#include "sim/sim_rng.h"

#include <math.h>

#include "sim/sim_zig_table.h"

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

void sim_rng_seed(sim_rng_t *rng, uint64_t seed)
{
    unsigned k;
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

/* The ziggurat's layers are const data (sim_zig_table.h), made by
 * sim_zig_gen.c, whose comment gives the equations and the fast path's
 * integer test. */
#define TWO52 4503599627370496.0 /* 2^52 */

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
        x = u * sim_zig_x[i];
        f0 = exp(-0.5 * (sim_zig_x[i] * sim_zig_x[i] - x * x));
        f1 = exp(-0.5 * (sim_zig_x[i + 1] * sim_zig_x[i + 1] - x * x));
        if (f1 + sim_rng_unit(rng) * (f0 - f1) < 1.0) {
            return x;
        }
        bits = sim_rng_next(rng);
        i = (unsigned)(bits & (ZIG_LAYERS - 1));
        u = 2.0 * ((double)(bits >> 11) * (1.0 / 9007199254740992.0)) - 1.0;
        if (fabs(u) < sim_zig_ratio[i]) {
            return u * sim_zig_x[i];
        }
    }
}

/* A draw that missed its layer's rectangle (bits >> 11 = j): the slow
 * path, out of line so that the fast loop keeps its registers. */
__attribute__((noinline)) static double zig_missed(sim_rng_t *rng, unsigned i, uint64_t j)
{
    return zig_slow(rng, i, 2.0 * ((double)j * (1.0 / 9007199254740992.0)) - 1.0);
}

/* Deviates into out[0..n), the state in registers: each is one 64-bit
 * draw (low 7 bits: the layer i, high 53 bits: j), and about 99 % end in
 * the layer's rectangle, |u| < ratio[i] with u = 2 j / 2^53 - 1, where the
 * deviate is u x[i].  That test and product are done exactly in the
 * integer form of sim_zig_gen.c, so the stream is the one the floating
 * form gave. */
void sim_rng_gauss_fill(sim_rng_t *rng, double *out, size_t n)
{
    uint64_t s0 = rng->s[0], s1 = rng->s[1], s2 = rng->s[2], s3 = rng->s[3];
    double *end = out + n;
    for (; out != end; out++) {
        /* sim_rng_next(), inline */
        uint64_t bits = rotl(s1 * 5u, 7) * 9u;
        uint64_t t = s1 << 17;
        size_t i = (size_t)(bits & (ZIG_LAYERS - 1));
        uint64_t j = bits >> 11;
        s2 ^= s0;
        s3 ^= s1;
        s1 ^= s2;
        s0 ^= s3;
        s2 ^= t;
        s3 = rotl(s3, 45);
        if (j - sim_zig_lo[i] < sim_zig_width[i]) {
            /* m = j - 2^52, exact in double as in int64 */
            *out = ((double)j - TWO52) * sim_zig_xs[i];
            continue;
        }
        rng->s[0] = s0;
        rng->s[1] = s1;
        rng->s[2] = s2;
        rng->s[3] = s3;
        *out = zig_missed(rng, (unsigned)i, j);
        s0 = rng->s[0];
        s1 = rng->s[1];
        s2 = rng->s[2];
        s3 = rng->s[3];
    }
    rng->s[0] = s0;
    rng->s[1] = s1;
    rng->s[2] = s2;
    rng->s[3] = s3;
}

double sim_rng_gauss(sim_rng_t *rng)
{
    double g;
    sim_rng_gauss_fill(rng, &g, 1);
    return g;
}
