/* sim_rng.c - see sim_rng.h. */
#include "sim/sim_rng.h"

#include <math.h>

#define GOLDEN_GAMMA 0x9e3779b97f4a7c15ull

static uint64_t splitmix64_mix(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

uint64_t sim_seed_derive(uint64_t seed, uint64_t stream)
{
    return splitmix64_mix(seed + (stream + 1u) * GOLDEN_GAMMA);
}

void sim_rng_seed(sim_rng_t *rng, uint64_t seed)
{
    unsigned k;
    for (k = 0; k < 4; k++) {
        seed += GOLDEN_GAMMA;
        rng->s[k] = splitmix64_mix(seed);
    }
    rng->spare = 0.0;
    rng->has_spare = false;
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

double sim_rng_gauss(sim_rng_t *rng)
{
    double u, v, s, f;
    if (rng->has_spare) {
        rng->has_spare = false;
        return rng->spare;
    }
    /* Accepts with probability pi/4; s > 0 excludes log(0). */
    do {
        u = 2.0 * sim_rng_unit(rng) - 1.0;
        v = 2.0 * sim_rng_unit(rng) - 1.0;
        s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    f = sqrt(-2.0 * log(s) / s);
    rng->spare = v * f;
    rng->has_spare = true;
    return u * f;
}
