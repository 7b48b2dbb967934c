/* ga_rand.c - xoshiro256** and the seed mixing function (see ga_rand.h). */
#include "ga/ga_rand.h"

#include <stddef.h>

#define GOLDEN 0x9e3779b97f4a7c15ull

uint64_t ga_mix64(uint64_t x)
{
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

uint64_t ga_rng_next(ga_rng_t *rng)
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

/* Lemire (2019): the high word of x * n is uniform in 0..n-1 once the low
 * words below 2^64 mod n are rejected. */
static uint32_t rng_below(ga_rand_t *r, uint32_t n)
{
    ga_rng_t *rng = (ga_rng_t *)r;
    uint64_t threshold = (0u - (uint64_t)n) % n;
    for (;;) {
        unsigned __int128 m = (unsigned __int128)ga_rng_next(rng) * n;
        if ((uint64_t)m >= threshold) {
            return (uint32_t)(m >> 64);
        }
    }
}

static double rng_unit(ga_rand_t *r)
{
    return (double)(ga_rng_next((ga_rng_t *)r) >> 11) * 0x1p-53;
}

static void set_interface(ga_rng_t *rng)
{
    rng->base.below = rng_below;
    rng->base.unit = rng_unit;
}

void ga_rng_seed(ga_rng_t *rng, uint64_t seed)
{
    size_t k;
    uint64_t x = seed;
    set_interface(rng);
    for (k = 0; k < 4; k++) {
        x += GOLDEN;
        rng->s[k] = ga_mix64(x);
    }
    /* splitmix64 is a bijection of a counter, so four consecutive outputs
     * are never all zero. */
}

int ga_rng_restore(ga_rng_t *rng, const uint64_t state[4])
{
    size_t k;
    if ((state[0] | state[1] | state[2] | state[3]) == 0) {
        return -1;
    }
    set_interface(rng);
    for (k = 0; k < 4; k++) {
        rng->s[k] = state[k];
    }
    return 0;
}

uint64_t ga_seed_mix(uint64_t run_seed, uint32_t generation, uint32_t individual,
                     uint32_t trial)
{
    uint64_t h = ga_mix64(run_seed + GOLDEN);
    h = ga_mix64(h ^ ((uint64_t)generation * 0xd6e8feb86659fd93ull));
    h = ga_mix64(h ^ ((uint64_t)individual * 0xa0761d6478bd642full));
    h = ga_mix64(h ^ ((uint64_t)trial * 0xe7037ed1a0b428dbull));
    return h;
}
