/*
 * gnp_rom_avr.c - gnp_rom_copy() for AVR (gnp/gnp_rom.h): the core's one
 * way into program memory, where the exported genome lives (GNP_ROM).
 * Program memory is read by LPM, which avr-libc's pgm_read_byte() emits;
 * nothing of avr-libc is linked (the macro is inline assembly).
 */
#include <avr/pgmspace.h>

#include "gnp/gnp_rom.h"

void gnp_rom_copy(void *dst, const void *src, size_t n)
{
    uint8_t *d = dst;
    const uint8_t *s = src;
    size_t k;
    for (k = 0; k < n; k++) {
        d[k] = pgm_read_byte(&s[k]);
    }
}
