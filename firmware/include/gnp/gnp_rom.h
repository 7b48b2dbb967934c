/*
 * gnp_rom.h - the one way the core reads const data that may live in
 * program memory: the compiled-in genome.
 *
 * On a von Neumann target (Cortex-M, RISC-V, the host) flash is part of the
 * data address space, so a const object in flash is read with ordinary
 * loads: gnp_rom_read() returns its argument and compiles to nothing.
 *
 * On a Harvard target (AVR) program memory is a second address space that
 * only LPM reads; ordinary loads at a flash object's address read RAM.  An
 * object placed there with GNP_ROM must be copied into RAM before use:
 * gnp_rom_read() copies the n bytes into the caller's buffer with
 * gnp_rom_copy(), which the port defines (firmware/port/gnp_rom_avr.c), and
 * returns the buffer.  So on AVR every const gnp_genome_t the core is given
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

/* The n bytes at src, readable with ordinary loads: src itself, or *copy
 * (at least n bytes) filled from program memory. */
static inline const void *gnp_rom_read(const void *src, void *copy, size_t n)
{
#if GNP_ROM_SEPARATE
    gnp_rom_copy(copy, src, n);
    return copy;
#else
    (void)copy;
    (void)n;
    return src;
#endif
}

/* Scalars: the value at p, read the same way. */
static inline uint8_t gnp_rom_u8(const uint8_t *p)
{
    uint8_t copy;
    return *(const uint8_t *)gnp_rom_read(p, &copy, sizeof copy);
}

static inline uint16_t gnp_rom_u16(const uint16_t *p)
{
    uint16_t copy;
    return *(const uint16_t *)gnp_rom_read(p, &copy, sizeof copy);
}

static inline uint32_t gnp_rom_u32(const uint32_t *p)
{
    uint32_t copy;
    return *(const uint32_t *)gnp_rom_read(p, &copy, sizeof copy);
}

#endif /* GNP_ROM_H */
