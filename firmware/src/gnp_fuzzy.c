/* gnp_fuzzy.c - membership value of a fuzzy judgment (see gnp_fuzzy.h). */
#include "gnp/gnp_fuzzy.h"

gnp_p15_t gnp_fuzzy_mu(uint16_t x, uint16_t beta, uint16_t alpha)
{
    if (x > GNP_SENSOR_MAX) {
        x = GNP_SENSOR_MAX;
    }
    if (x <= beta) {
        return 0;
    }
    if (x >= alpha) {
        return (gnp_p15_t)GNP_P15_ONE;
    }
    {
        uint32_t num = (uint32_t)(x - beta) << GNP_P15_FRAC_BITS;
        uint32_t den = (uint32_t)(alpha - beta);
        return (gnp_p15_t)((num + den - 1u) / den); /* ceil: see the header */
    }
}
