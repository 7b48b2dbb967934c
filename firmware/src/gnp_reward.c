/* gnp_reward.c - eq. (7) in fixed point (see gnp_reward.h). */
#include "gnp/gnp_reward.h"

bool gnp_reward_near_wall(const uint16_t sensors[GNP_SENSORS])
{
    bool some_near = false;
    unsigned k;
    for (k = 0; k < GNP_SENSORS; k++) {
        if (sensors[k] >= GNP_REWARD_NEAR_MAX) {
            return false;
        }
        if (sensors[k] > GNP_REWARD_NEAR_MIN) {
            some_near = true;
        }
    }
    return some_near;
}

gnp_q12_t gnp_reward_q12(const uint16_t sensors[GNP_SENSORS], gnp_wheels_t wheels)
{
    /* (1 - sqrt(d / 20)) / 20 in Q.24 for d = |vR - vL| = 0..20, rounded.
     * Made by: round((1 - sqrt(d/20)) / 20 * 2**24). */
    static const int32_t straightness_q24[(2 * GNP_SPEED_MAX) + 1] = {
        838861, 651286, 573590, 513971, 463711, 419430, 379398, 342584, 308319, 276136, 245697,
        216745, 189082, 162550, 137020, 112386, 88561,  65469,  43048,  21240,  0,
    };
    int r = gnp_sat_speed(wheels.right);
    int l = gnp_sat_speed(wheels.left);
    int sum = r + l;
    int diff = (r > l) ? (r - l) : (l - r);
    if (!gnp_reward_near_wall(sensors)) {
        return 0;
    }
    /* |sum| <= 20 and the entry <= 2^24 / 20: the product fits in 2^24. */
    return gnp_sat_q12(gnp_round_shift((int32_t)sum * straightness_q24[diff], 24 - GNP_Q12_FRAC_BITS));
}

void gnp_median3_init(gnp_median3_t *f)
{
    unsigned k;
    for (k = 0; k < GNP_SENSORS; k++) {
        f->older[k] = 0;
        f->old[k] = 0;
    }
    f->count = 0;
}

static uint16_t median3(uint16_t a, uint16_t b, uint16_t c)
{
    uint16_t lo = (a < b) ? a : b;
    uint16_t hi = (a < b) ? b : a;
    return (c <= lo) ? lo : ((c >= hi) ? hi : c);
}

void gnp_median3_push(gnp_median3_t *f, const uint16_t in[GNP_SENSORS], uint16_t out[GNP_SENSORS])
{
    unsigned k;
    for (k = 0; k < GNP_SENSORS; k++) {
        uint16_t x = in[k];
        if (f->count >= 2u) {
            out[k] = median3(f->older[k], f->old[k], x);
        } else if (f->count == 1u) {
            out[k] = (x < f->old[k]) ? x : f->old[k];
        } else {
            out[k] = x;
        }
        f->older[k] = f->old[k];
        f->old[k] = x;
    }
    if (f->count < 2u) {
        f->count++;
    }
}
