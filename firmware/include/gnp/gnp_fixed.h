/*
 * gnp_fixed.h - saturating fixed-point arithmetic of the GNP-TSRL core.
 *
 * Formats (see gnp_config.h for why these):
 *
 *   gnp_q12_t  int16_t  Q3.12   value = raw / 4096    [-8, 8 - 2^-12]
 *   gnp_p15_t  uint16_t P1.15   value = raw / 32768   [0, 1], 1.0 = 32768
 *
 * Every operation here is total: results outside the format saturate to its
 * MIN / MAX, nothing overflows a signed type and no negative value is shifted
 * (rounding divides the magnitude, then restores the sign).  Products round to
 * nearest, halves away from zero, so results are symmetric: f(-a) = -f(a).
 *
 * All functions are static inline: they sit in the control loop.
 */
#ifndef GNP_FIXED_H
#define GNP_FIXED_H

#include <stdint.h>

#include "gnp/gnp_config.h"

typedef int16_t gnp_q12_t;
typedef uint16_t gnp_p15_t;

/* A probability or rate num/den, rounded: GNP_P15_RATIO(15, 100) = 4915
 * (0.15).  Integer arithmetic only; for constants. */
#define GNP_P15_RATIO(num, den) ((gnp_p15_t)((((num) * 32768L) + ((den) / 2)) / (den)))

#define GNP_Q12_MAX ((gnp_q12_t)INT16_MAX)
#define GNP_Q12_MIN ((gnp_q12_t)INT16_MIN)

/* Clamp a wide Q.12 value into gnp_q12_t. */
static inline gnp_q12_t gnp_sat_q12(int32_t x)
{
    if (x > INT16_MAX) {
        return GNP_Q12_MAX;
    }
    if (x < INT16_MIN) {
        return GNP_Q12_MIN;
    }
    return (gnp_q12_t)x;
}

/*
 * x / 2^shift rounded to nearest, halves away from zero, for 1 <= shift <= 30
 * and |x| <= INT32_MAX - 2^(shift-1) (callers bound their operands so).
 * Works on the magnitude so that no negative value is ever shifted.
 */
static inline int32_t gnp_round_shift(int32_t x, unsigned shift)
{
    uint32_t half = (uint32_t)1 << (shift - 1u);
    if (x >= 0) {
        return (int32_t)(((uint32_t)x + half) >> shift);
    }
    /* The magnitude, negated in unsigned arithmetic (defined for any x). */
    return -(int32_t)(((0u - (uint32_t)x) + half) >> shift);
}

static inline gnp_q12_t gnp_add_sat_q12(gnp_q12_t a, gnp_q12_t b)
{
    return gnp_sat_q12((int32_t)a + (int32_t)b);
}

static inline gnp_q12_t gnp_sub_sat_q12(gnp_q12_t a, gnp_q12_t b)
{
    return gnp_sat_q12((int32_t)a - (int32_t)b);
}

/* a * b in Q3.12, rounded, saturated.  |a*b| <= 2^30, no overflow. */
static inline gnp_q12_t gnp_mul_sat_q12(gnp_q12_t a, gnp_q12_t b)
{
    return gnp_sat_q12(gnp_round_shift((int32_t)a * (int32_t)b, GNP_Q12_FRAC_BITS));
}

/* Clamp a probability into 0..1.0. */
static inline gnp_p15_t gnp_sat_p15(uint32_t p)
{
    return (gnp_p15_t)((p > GNP_P15_ONE) ? GNP_P15_ONE : p);
}

/*
 * x * p rounded, for a Q.12 value x with |x| <= 65535 (a difference of two
 * gnp_q12_t, e.g. a TD error) and a probability p.  The result keeps x's
 * width (|result| <= |x|) and is not saturated: the caller adds it to a
 * gnp_q12_t and saturates the sum.  The bound keeps |x * p| <= 65535 * 32768
 * < INT32_MAX - 2^14; arguments beyond it are clamped so the function stays
 * total, and the core never passes them.
 */
static inline int32_t gnp_scale_p15(int32_t x, gnp_p15_t p)
{
    int32_t xc = (x > 65535) ? 65535 : ((x < -65535) ? -65535 : x);
    uint32_t pc = (p > GNP_P15_ONE) ? GNP_P15_ONE : p;
    return gnp_round_shift(xc * (int32_t)pc, GNP_P15_FRAC_BITS);
}

#endif /* GNP_FIXED_H */
