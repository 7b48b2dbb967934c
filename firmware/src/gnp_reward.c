/* gnp_reward.c - eq. (7) in fixed point (see gnp_reward.h). */
#include "gnp/gnp_reward.h"

/* (1 - sqrt(d / 20)) / 20 in Q.24 for d = |vR - vL| = 0..20, rounded.
 * Made by: round((1 - sqrt(d/20)) / 20 * 2**24). */
static const int32_t straightness_q24[2 * GNP_SPEED_MAX + 1] = {
    838861, 651286, 573590, 513971, 463711, 419430, 379398, 342584, 308319, 276136, 245697,
    216745, 189082, 162550, 137020, 112386, 88561,  65469,  43048,  21240,  0,
};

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

static int clamp_speed(int v)
{
    return v > GNP_SPEED_MAX ? GNP_SPEED_MAX : (v < -GNP_SPEED_MAX ? -GNP_SPEED_MAX : v);
}

gnp_q12_t gnp_reward_q12(const uint16_t sensors[GNP_SENSORS], int right, int left)
{
    int r = clamp_speed(right);
    int l = clamp_speed(left);
    int sum = r + l;
    int diff = r > l ? r - l : l - r;
    if (!gnp_reward_near_wall(sensors)) {
        return 0;
    }
    /* |sum| <= 20 and the entry <= 2^24 / 20: the product fits in 2^24. */
    return gnp_sat_q12(gnp_round_shift((int32_t)sum * straightness_q24[diff], 24 - GNP_Q12_FRAC_BITS));
}
