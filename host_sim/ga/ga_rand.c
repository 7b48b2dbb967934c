/* ga_rand.c - xoshiro256** and the seed mixing function (see ga_rand.h). */
#include "ga/ga_rand.h"

#include <stddef.h>

#define GOLDEN 0x9e3779b97f4a7c15ull

uint64_t ga_rng_next(ga_rng_t *rng)
{
    return sim_rng_next(&rng->rng);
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
    return sim_rng_unit(&((ga_rng_t *)r)->rng);
}

static void set_interface(ga_rng_t *rng)
{
    rng->base.below = rng_below;
    rng->base.unit = rng_unit;
}

void ga_rng_seed(ga_rng_t *rng, uint64_t seed)
{
    set_interface(rng);
    sim_rng_seed(&rng->rng, seed);
}

int ga_rng_restore(ga_rng_t *rng, const uint64_t state[4])
{
    size_t k;
    if ((state[0] | state[1] | state[2] | state[3]) == 0) {
        return -1;
    }
    set_interface(rng);
    sim_rng_seed(&rng->rng, 0); /* then overwrite its state */
    for (k = 0; k < 4; k++) {
        rng->rng.s[k] = state[k];
    }
    return 0;
}

uint64_t ga_seed_mix(uint64_t run_seed, uint32_t generation, uint32_t individual,
                     uint32_t trial)
{
    uint64_t h = sim_mix64(run_seed + GOLDEN);
    h = sim_mix64(h ^ ((uint64_t)generation * 0xd6e8feb86659fd93ull));
    h = sim_mix64(h ^ ((uint64_t)individual * 0xa0761d6478bd642full));
    h = sim_mix64(h ^ ((uint64_t)trial * 0xe7037ed1a0b428dbull));
    return h;
}
