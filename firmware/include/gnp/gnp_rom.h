/*
 * gnp_rom.h - the one way the core reads const data that may live in
 * program memory: the compiled-in genome.
 *
 * On a von Neumann target (Cortex-M, RISC-V, the host) flash is part of the
 * data address space, so a const object in flash is read with ordinary
 * loads: the readers below are those loads.
 *
 * On a Harvard target (AVR) program memory is a second address space that
 * only LPM reads; ordinary loads at a flash object's address read RAM.  An
 * object placed there with GNP_ROM must be copied into RAM before use, by
 * gnp_rom_copy(), which the port defines (firmware/port/gnp_rom_avr.c), and
 * which the readers call.  So on AVR every const gnp_genome_t the core is given
 * is in program memory (the exported genome is defined with GNP_ROM); a
 * genome the core writes (gnp_agent_store_q) is ordinary RAM.
 *
 *   uint16_t n = gnp_rom_u16(&genome->n_nodes);
 *   const gnp_node_t *node = gnp_genome_node(genome, i, &copy);  (gnp_genome.h)
 *
 * GNP_ROM_SEPARATE (0 or 1) may be set on the compiler line; by default it
 * is 1 on AVR only.
 */
#ifndef GNP_ROM_H
#define GNP_ROM_H

#include <stddef.h>
#include <stdint.h>

#ifndef GNP_ROM_SEPARATE
#if defined(__AVR__)
#define GNP_ROM_SEPARATE 1
#else
#define GNP_ROM_SEPARATE 0
#endif
#endif

#if GNP_ROM_SEPARATE
/* avr-gcc's attribute for program memory (what avr-libc's PROGMEM names);
 * another Harvard part's build defines its own. */
#ifndef GNP_ROM
#define GNP_ROM __attribute__((__progmem__))
#endif
/* Copy n bytes from program memory at src to RAM at dst. */
void gnp_rom_copy(void *dst, const void *src, size_t n);
#else
#define GNP_ROM
#endif

/* The value at p.  Where the genome is ordinary data, a plain load. */
static inline uint8_t gnp_rom_u8(const uint8_t *p)
{
#if GNP_ROM_SEPARATE
    uint8_t v;
    gnp_rom_copy(&v, p, sizeof v);
    return v;
#else
    return *p;
#endif
}

static inline uint16_t gnp_rom_u16(const uint16_t *p)
{
#if GNP_ROM_SEPARATE
    uint16_t v;
    gnp_rom_copy(&v, p, sizeof v);
    return v;
#else
    return *p;
#endif
}

static inline uint32_t gnp_rom_u32(const uint32_t *p)
{
#if GNP_ROM_SEPARATE
    uint32_t v;
    gnp_rom_copy(&v, p, sizeof v);
    return v;
#else
    return *p;
#endif
}

#endif /* GNP_ROM_H */
