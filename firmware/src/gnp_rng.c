/* gnp_rng.c - xorshift32 seeding and unbiased bounded draws (see gnp_rng.h). */
#include "gnp/gnp_rng.h"

#include <stddef.h>

#include "gnp/gnp_assert.h"

void gnp_rng_seed(gnp_rng_t *rng, uint32_t seed)
{
    /* murmur3 fmix32: a bijection, so distinct seeds give distinct states. */
    uint32_t h = seed;
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    /* fmix32(0) = 0, the one state xorshift cannot leave. */
    rng->state = (h != 0u) ? h : 0x6d2b79f5u;
}

uint32_t gnp_rng_below(gnp_rng_t *rng, uint32_t n)
{
    GNP_ASSERT(rng != NULL && n >= 1u);
    if (n <= 0x10000u) {
        /* Lemire on the top 16 bits: the product fits in 32 bits, so small
         * ranges (the agent's m and w) need no 64-bit multiply, which is a
         * libgcc call on a Cortex-M0. */
        uint32_t m = (gnp_rng_next(rng) >> 16) * n;
        if ((m & 0xFFFFu) < n) {
            /* 2^16 mod n: low halves below it are the surplus. */
            uint32_t threshold = (0x10000u - n) % n;
            unsigned redraws = 0;
            while (((m & 0xFFFFu) < threshold) && (redraws < GNP_RNG_MAX_REDRAWS)) {
                m = (gnp_rng_next(rng) >> 16) * n;
                redraws++;
            }
        }
        return m >> 16;
    }
    {
        uint64_t m = (uint64_t)gnp_rng_next(rng) * n;
        if ((uint32_t)m < n) {
            /* 2^32 mod n: products whose low word is below it are the surplus. */
            uint32_t threshold = (0u - n) % n;
            unsigned redraws = 0;
            while (((uint32_t)m < threshold) && (redraws < GNP_RNG_MAX_REDRAWS)) {
                m = (uint64_t)gnp_rng_next(rng) * n;
                redraws++;
            }
        }
        return (uint32_t)(m >> 32);
    }
}
