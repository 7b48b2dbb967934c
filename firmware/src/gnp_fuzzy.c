/* gnp_fuzzy.c - membership value of a fuzzy judgment (see gnp_fuzzy.h). */
#include "gnp/gnp_fuzzy.h"

gnp_p15_t gnp_fuzzy_mu(uint16_t x, uint16_t beta, uint16_t alpha)
{
    uint16_t xc = (x > GNP_SENSOR_MAX) ? (uint16_t)GNP_SENSOR_MAX : x;
    gnp_p15_t mu;
    if (xc <= beta) {
        mu = 0;
    } else if (xc >= alpha) {
        mu = (gnp_p15_t)GNP_P15_ONE;
    } else {
        /* beta < xc < alpha: both differences are positive. */
        uint32_t num = ((uint32_t)xc - (uint32_t)beta) << GNP_P15_FRAC_BITS;
        uint32_t den = (uint32_t)alpha - (uint32_t)beta;
        mu = (gnp_p15_t)((num + den - 1u) / den); /* ceil: see the header */
    }
    return mu;
}
