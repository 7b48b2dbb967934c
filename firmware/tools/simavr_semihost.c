/*
 * simavr_semihost.c - run an AVR firmware image under simavr (Debian's
 * libsimavr) with the semihosting calls the emulator images make, as QEMU
 * serves them on ARM and RISC-V (docs/firmware.md, "AVR").
 *
 *   simavr_semihost [--mcu NAME] [--max-cycles N] IMAGE.elf [ARG...]
 *
 * The image's command line (SYS_GET_CMDLINE) is ARG... joined by spaces,
 * like QEMU's -semihosting-config arg=...; paths are relative to the
 * working directory.  The exit status is the image's (SYS_EXIT_EXTENDED).
 *
 * simavr has no semihosting.  The image's half (firmware/port/gnp_semihost.c)
 * puts the address of a two-word call block {operation, argument} in GPIOR1
 * (low byte) and GPIOR2, then writes GPIOR0: that write is the trap
 * (firmware/port/gnp_semihost_ops.h, which both sides include).  This
 * program then performs the operation on the image's RAM, with the argument
 * blocks of the ARM semihosting specification (32-bit little-endian words),
 * and writes the result into the block's first word before the next
 * instruction runs.  SYS_ELAPSED returns simavr's cycle count, the clock
 * of make firmware-bench on AVR: these are cycles, not instructions.
 *
 * Exit 11 (the images' fault status) when the image does something a
 * correct one cannot: a crash simavr detects, a jump to the reset vector,
 * stopping without SYS_EXIT_EXTENDED, a call block or buffer outside RAM,
 * an unknown operation; 124 when --max-cycles (default 2^36) runs out,
 * 125 when the image cannot be loaded or the arguments are bad.
 */
#include <errno.h>
#include <inttypes.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <sim_avr.h>
#include <sim_elf.h>
#include <sim_io.h>

#include "gnp_semihost_ops.h"

#define EXIT_FAULT 11
#define EXIT_CYCLES 124
#define EXIT_RUNNER 125
#define MAX_FILES 8

typedef struct {
    const char *cmdline;
    FILE *files[MAX_FILES];
    int exited;    /* the image called SYS_EXIT_EXTENDED */
    int exit_code;
    const char *fault; /* set: stop, exit EXIT_FAULT with this message */
} runner_t;

/* The image's RAM from addr, n bytes, or NULL (a fault) outside it. */
static uint8_t *ram(avr_t *avr, runner_t *r, uint32_t addr, uint32_t n)
{
    if ((addr > avr->ramend) || (n > (uint32_t)avr->ramend + 1u - addr)) {
        r->fault = "a semihosting call names memory outside the AVR's RAM";
        return NULL;
    }
    return &avr->data[addr];
}

static uint32_t get_word(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static void put_word(uint8_t *p, uint32_t v)
{
    for (int k = 0; k < 4; k++) {
        p[k] = (uint8_t)(v >> (8 * k));
    }
}

/* The block's word k (0 when the block is outside RAM: r->fault is set). */
static uint32_t arg_word(avr_t *avr, runner_t *r, uint32_t block, unsigned k)
{
    const uint8_t *p = ram(avr, r, block + 4u * k, 4u);
    return (p != NULL) ? get_word(p) : 0u;
}

static FILE *file_of(runner_t *r, uint32_t fd)
{
    return (fd < MAX_FILES) ? r->files[fd] : NULL;
}

static uint32_t sys_open(avr_t *avr, runner_t *r, uint32_t block)
{
    /* ISO C fopen modes by index (ARM semihosting SYS_OPEN). */
    static const char *const modes[12] = {"r", "rb", "r+", "r+b", "w", "wb",
                                          "w+", "w+b", "a", "ab", "a+", "a+b"};
    uint32_t len = arg_word(avr, r, block, 2);
    uint32_t mode = arg_word(avr, r, block, 1);
    const uint8_t *name = ram(avr, r, arg_word(avr, r, block, 0), len + 1u);
    char path[256];
    if ((name == NULL) || (mode >= 12u) || (len >= sizeof path)) {
        return UINT32_MAX;
    }
    memcpy(path, name, len);
    path[len] = '\0';
    for (uint32_t fd = 0; fd < MAX_FILES; fd++) {
        if (r->files[fd] == NULL) {
            r->files[fd] = fopen(path, modes[mode]);
            return (r->files[fd] != NULL) ? fd : UINT32_MAX;
        }
    }
    return UINT32_MAX;
}

/* SYS_READ / SYS_WRITE: the count not transferred. */
static uint32_t sys_transfer(avr_t *avr, runner_t *r, uint32_t block, int writing)
{
    FILE *f = file_of(r, arg_word(avr, r, block, 0));
    uint32_t n = arg_word(avr, r, block, 2);
    uint8_t *buf = ram(avr, r, arg_word(avr, r, block, 1), n);
    size_t done;
    if ((f == NULL) || (buf == NULL)) {
        return n;
    }
    done = writing ? fwrite(buf, 1, n, f) : fread(buf, 1, n, f);
    return n - (uint32_t)done;
}

static uint32_t sys_flen(avr_t *avr, runner_t *r, uint32_t block)
{
    FILE *f = file_of(r, arg_word(avr, r, block, 0));
    long here;
    long end;
    if ((f == NULL) || ((here = ftell(f)) < 0) || (fseek(f, 0, SEEK_END) != 0) || ((end = ftell(f)) < 0) ||
        (fseek(f, here, SEEK_SET) != 0)) {
        return UINT32_MAX;
    }
    return (uint32_t)end;
}

static uint32_t sys_cmdline(avr_t *avr, runner_t *r, uint32_t block)
{
    uint32_t size = arg_word(avr, r, block, 1);
    uint32_t len = (uint32_t)strlen(r->cmdline);
    uint8_t *buf = ram(avr, r, arg_word(avr, r, block, 0), size);
    uint8_t *size_word = ram(avr, r, block + 4u, 4u);
    if ((buf == NULL) || (size_word == NULL) || (len + 1u > size)) {
        return UINT32_MAX;
    }
    memcpy(buf, r->cmdline, len + 1u);
    put_word(size_word, len);
    return 0;
}

static uint32_t sys_write0(avr_t *avr, runner_t *r, uint32_t addr)
{
    uint32_t n = 0;
    const uint8_t *s;
    while ((s = ram(avr, r, addr + n, 1u)) != NULL && *s != 0u) {
        n++;
    }
    if (s != NULL) {
        fwrite(&avr->data[addr], 1, n, stdout);
        fflush(stdout);
    }
    return 0;
}

static uint32_t sys_exit(avr_t *avr, runner_t *r, uint32_t block)
{
    uint32_t reason = arg_word(avr, r, block, 0);
    uint32_t code = arg_word(avr, r, block, 1);
    r->exited = 1;
    r->exit_code = (reason == GNP_ADP_STOPPED_APPLICATION_EXIT) ? (int)(code & 0xFFu) : 1;
    return 0;
}

static uint32_t sys_elapsed(avr_t *avr, runner_t *r, uint32_t block)
{
    uint8_t *p = ram(avr, r, block, 8u);
    if (p != NULL) {
        put_word(p, (uint32_t)avr->cycle);
        put_word(&p[4], (uint32_t)(avr->cycle >> 32));
    }
    return 0;
}

/* The trap: GPIOR0 written. */
static void on_trap(avr_t *avr, avr_io_addr_t addr, uint8_t v, void *param)
{
    runner_t *r = param;
    uint32_t call = (uint32_t)avr->data[GNP_AVR_TRAP_GPIOR1] |
                    ((uint32_t)avr->data[GNP_AVR_TRAP_GPIOR2] << 8);
    uint8_t *block = ram(avr, r, call, 8u);
    uint32_t op;
    uint32_t arg;
    uint32_t result;
    avr->data[addr] = v;
    if (block == NULL) {
        return;
    }
    op = get_word(block);
    arg = get_word(&block[4]);
    switch (op) {
    case GNP_SYS_OPEN:
        result = sys_open(avr, r, arg);
        break;
    case GNP_SYS_CLOSE: {
        uint32_t fd = arg_word(avr, r, arg, 0);
        FILE *f = file_of(r, fd);
        result = ((f != NULL) && (fclose(f) == 0)) ? 0u : UINT32_MAX;
        if (f != NULL) {
            r->files[fd] = NULL;
        }
        break;
    }
    case GNP_SYS_WRITE0:
        result = sys_write0(avr, r, arg);
        break;
    case GNP_SYS_WRITE:
        result = sys_transfer(avr, r, arg, 1);
        break;
    case GNP_SYS_READ:
        result = sys_transfer(avr, r, arg, 0);
        break;
    case GNP_SYS_FLEN:
        result = sys_flen(avr, r, arg);
        break;
    case GNP_SYS_GET_CMDLINE:
        result = sys_cmdline(avr, r, arg);
        break;
    case GNP_SYS_EXIT_EXTENDED:
        result = sys_exit(avr, r, arg);
        break;
    case GNP_SYS_ELAPSED:
        result = sys_elapsed(avr, r, arg);
        break;
    default:
        r->fault = "unknown semihosting operation";
        return;
    }
    put_word(block, result);
}

/* simavr's messages: its errors and warnings to stderr, not its notes
 * (each section it loads), which would mix with the image's output. */
static void logger(avr_t *avr, const int level, const char *format, va_list ap)
{
    (void)avr;
    if ((level == LOG_ERROR) || (level == LOG_WARNING)) {
        fputs("simavr: ", stderr);
        vfprintf(stderr, format, ap);
    }
}

static int usage(void)
{
    fprintf(stderr, "usage: simavr_semihost [--mcu NAME] [--max-cycles N] IMAGE.elf [ARG...]\n");
    return EXIT_RUNNER;
}

/* ARG... joined by single spaces (malloc'd). */
static char *join(int argc, char **argv)
{
    size_t len = 1;
    char *s;
    for (int k = 0; k < argc; k++) {
        len += strlen(argv[k]) + 1u;
    }
    s = calloc(len, 1);
    if (s == NULL) {
        return NULL;
    }
    for (int k = 0; k < argc; k++) {
        if (k > 0) {
            strcat(s, " ");
        }
        strcat(s, argv[k]);
    }
    return s;
}

/* The options before IMAGE.elf; returns IMAGE's index in argv, or -1. */
static int parse_options(int argc, char **argv, const char **mcu, uint64_t *max_cycles)
{
    int k;
    for (k = 1; (k < argc) && (strncmp(argv[k], "--", 2) == 0); k++) {
        if ((strcmp(argv[k], "--mcu") == 0) && (k + 1 < argc)) {
            *mcu = argv[++k];
        } else if ((strcmp(argv[k], "--max-cycles") == 0) && (k + 1 < argc)) {
            char *end;
            errno = 0;
            *max_cycles = strtoull(argv[++k], &end, 10);
            if ((errno != 0) || (*end != '\0') || (*max_cycles == 0u)) {
                return -1;
            }
        } else {
            return -1;
        }
    }
    return (k < argc) ? k : -1;
}

/* Run until the image exits or faults; 0, or EXIT_CYCLES. */
static int run(avr_t *avr, runner_t *r, uint64_t max_cycles)
{
    while (!r->exited && (r->fault == NULL)) {
        int state = avr_run(avr);
        if ((state == cpu_Done) || (state == cpu_Crashed)) {
            r->fault = (state == cpu_Crashed) ? "simavr reports a crash"
                                              : "the image stopped without SYS_EXIT_EXTENDED";
        } else if (avr->pc == 0u) {
            r->fault = "the image jumped to the reset vector (an unused interrupt, or a bad pointer)";
        } else if (avr->cycle >= max_cycles) {
            return EXIT_CYCLES;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *mcu = "atmega1284p";
    uint64_t max_cycles = (uint64_t)1 << 36;
    int k = parse_options(argc, argv, &mcu, &max_cycles);
    runner_t r;
    elf_firmware_t fw;
    avr_t *avr;

    if (k < 0) {
        return usage();
    }
    avr_global_logger_set(logger);
    memset(&r, 0, sizeof r);
    memset(&fw, 0, sizeof fw);
    r.cmdline = join(argc - (k + 1), &argv[k + 1]);
    if ((r.cmdline == NULL) || (elf_read_firmware(argv[k], &fw) != 0)) {
        fprintf(stderr, "simavr_semihost: cannot load %s\n", argv[k]);
        return EXIT_RUNNER;
    }
    avr = avr_make_mcu_by_name(mcu);
    if ((avr == NULL) || (avr_init(avr) != 0)) {
        fprintf(stderr, "simavr_semihost: simavr has no MCU %s\n", mcu);
        return EXIT_RUNNER;
    }
    avr_load_firmware(avr, &fw);
    avr_register_io_write(avr, GNP_AVR_TRAP_GPIOR0, on_trap, &r);
    if (run(avr, &r, max_cycles) == EXIT_CYCLES) {
        fprintf(stderr, "simavr_semihost: %s: no exit after %" PRIu64 " cycles\n", argv[k], max_cycles);
        return EXIT_CYCLES;
    }
    if (r.fault != NULL) {
        fprintf(stderr, "simavr_semihost: %s: fault at pc 0x%05" PRIx32 ", cycle %" PRIu64 ": %s\n", argv[k],
                (uint32_t)avr->pc, (uint64_t)avr->cycle, r.fault);
        return EXIT_FAULT;
    }
    for (unsigned fd = 0; fd < MAX_FILES; fd++) {
        if ((r.files[fd] != NULL) && (fclose(r.files[fd]) != 0)) {
            fprintf(stderr, "simavr_semihost: cannot write a file the image wrote\n");
            return EXIT_RUNNER;
        }
    }
    return r.exit_code;
}
