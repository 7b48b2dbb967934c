/*
 * emu_main.c - the emulator replay image (QEMU microbit, mps2-an385,
 * netduinoplus2, RV32 virt; simavr's ATmega1284P, through
 * firmware/tools/simavr_semihost.c):
 * replays a recorded trace through the same control step the robot runs
 * and writes the result file, over semihosting.
 *
 *   qemu-system-arm -M microbit ... -semihosting-config \
 *       enable=on,target=native,arg=emu_replay,arg=TRACE,arg=RESULT -kernel fw.elf
 *
 * The exit status is gnp_replay_status_t (0 ok, 1 I/O, 2 bad trace,
 * 3 trace for another genome, 4 genome rejected at boot), GNP_EXIT_USAGE
 * for a bad command line and GNP_EXIT_FAULT for a CPU exception.
 *
 * Built with GNP_EMU_BENCH, it also meters every control step (run QEMU
 * with -icount shift=10,align=off,sleep=off): with SysTick on Cortex-M,
 * with the minstret counter on RV32, with the cycles simavr_semihost
 * counts on AVR, and prints one line:
 *   bench: steps N sum_ticks S max_ticks M min_ticks m overhead_ticks O
 * which `make firmware-bench` turns into instructions.
 */
#include <stddef.h>
#include <stdint.h>

#include "gnp_genome_select.h"
#include "gnp_port.h"
#include "gnp_replay.h"
#include "gnp_semihost.h"

#define GNP_EXIT_USAGE 10u
#define GNP_EXIT_FAULT 11u

#define OUT_BUFFER_BYTES 256u

typedef struct {
    int32_t in;
    int32_t out;
    uint32_t fill;
    int failed;
    uint8_t buf[OUT_BUFFER_BYTES];
} emu_io_t;

static int emu_read(void *ctx, uint8_t *buf, uint32_t n)
{
    emu_io_t *io = ctx;
    return gnp_sh_read(io->in, buf, n);
}

static int emu_flush(emu_io_t *io)
{
    if ((io->fill != 0u) && (gnp_sh_write(io->out, io->buf, io->fill) != 0)) {
        io->failed = 1;
    }
    io->fill = 0;
    return io->failed ? -1 : 0;
}

/* Semihosting calls are slow traps: gather the small records first. */
static int emu_write(void *ctx, const uint8_t *buf, uint32_t n)
{
    emu_io_t *io = ctx;
    uint32_t k;
    for (k = 0; k < n; k++) {
        if ((io->fill == OUT_BUFFER_BYTES) && (emu_flush(io) != 0)) {
            return -1;
        }
        io->buf[io->fill++] = buf[k];
    }
    return 0;
}

#ifdef GNP_EMU_BENCH
#if defined(__riscv)
/* The machine-mode instructions-retired counter (RISC-V privileged spec,
 * 3.1.11), which QEMU derives from its instruction count under -icount. */
#define BENCH_MASK 0xFFFFFFFFu

static void bench_clock_start(void)
{
}

static uint32_t bench_clock(void)
{
    uint32_t v;
    __asm__ volatile(".option push\n"
                     ".option arch, +zicsr\n"
                     "csrr %0, minstret\n"
                     ".option pop\n"
                     : "=r"(v));
    return v;
}
#elif defined(__AVR__)
/* The AVR has no cycle counter to read: the runner's (SYS_ELAPSED,
 * firmware/tools/simavr_semihost.c), which counts simavr's cycles. */
#define BENCH_MASK 0xFFFFFFFFu

static void bench_clock_start(void)
{
}

static uint32_t bench_clock(void)
{
    return gnp_sh_elapsed();
}
#else
/* SysTick, the one timer every Cortex-M has (ARMv6-M / ARMv7-M ARM, B3.3). */
#define SYST_CSR (*(volatile uint32_t *)0xE000E010u)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014u)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018u)
#define BENCH_MASK 0x00FFFFFFu

static void bench_clock_start(void)
{
    SYST_RVR = BENCH_MASK;
    SYST_CVR = 0u;
    SYST_CSR = 5u; /* enable, processor clock, no interrupt */
}

/* SysTick counts down; the meter wants an up-counter. */
static uint32_t bench_clock(void)
{
    return BENCH_MASK - (SYST_CVR & BENCH_MASK);
}
#endif

static char *put_u32(char *p, uint32_t v)
{
    char digits[10];
    unsigned n = 0;
    do {
        digits[n++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v != 0u);
    while (n > 0u) {
        *p++ = digits[--n];
    }
    return p;
}

static char *put_field(char *p, const char *name, uint32_t v)
{
    while (*name != '\0') {
        *p++ = *name++;
    }
    return put_u32(p, v);
}

static void bench_report(const gnp_replay_meter_t *m)
{
    char line[160];
    char *p = line;
    p = put_field(p, "bench: steps ", m->steps);
    /* The sum is printed in two 32-bit halves to need no 64-bit division. */
    p = put_field(p, " sum_ticks_hi ", (uint32_t)(m->sum >> 32));
    p = put_field(p, " sum_ticks_lo ", (uint32_t)(m->sum & 0xFFFFFFFFu));
    p = put_field(p, " max_ticks ", m->max);
    p = put_field(p, " min_ticks ", m->min);
    p = put_field(p, " overhead_ticks ", m->overhead);
    *p++ = '\n';
    *p = '\0';
    gnp_sh_puts(line);
}
#endif

void gnp_fault_handler(void)
{
    gnp_sh_exit(GNP_EXIT_FAULT);
}

int main(void)
{
    static char cmdline[256];
    static emu_io_t io;
    static gnp_control_t ctl;
    char *words[4];
    gnp_replay_io_t rio;
    gnp_replay_meter_t *meter = NULL;
    gnp_replay_status_t st;
#ifdef GNP_EMU_BENCH
    static gnp_replay_meter_t bench;
    uint32_t t0;
    bench_clock_start();
    bench.clock = bench_clock;
    bench.mask = BENCH_MASK;
    /* An empty measurement: what two clock reads cost on their own. */
    t0 = bench_clock();
    bench.overhead = (bench_clock() - t0) & BENCH_MASK;
    meter = &bench;
#endif

    /* argv[0] is the program name, then the trace and the result paths. */
    if ((gnp_sh_cmdline(cmdline, sizeof cmdline) != 0) || (gnp_sh_split_words(cmdline, words, 4) != 3u)) {
        gnp_sh_puts("usage: emu_replay TRACE RESULT (via -semihosting-config arg=...)\n");
        gnp_sh_exit(GNP_EXIT_USAGE);
    }
    io.in = gnp_sh_open(words[1], GNP_SH_MODE_RB);
    io.out = gnp_sh_open(words[2], GNP_SH_MODE_WB);
    if ((io.in < 0) || (io.out < 0)) {
        gnp_sh_puts("emu_replay: cannot open the trace or the result file\n");
        gnp_sh_exit((uint32_t)GNP_REPLAY_ERR_IO);
    }
    rio.read = emu_read;
    rio.write = emu_write;
    rio.ctx = &io;
    rio.trace_bytes = gnp_sh_flen(io.in);
    st = gnp_replay_run(&GNP_GENOME, &rio, &ctl, meter, NULL, NULL);
    if ((emu_flush(&io) != 0) && (st == GNP_REPLAY_OK)) {
        st = GNP_REPLAY_ERR_IO;
    }
    (void)gnp_sh_close(io.in);
    (void)gnp_sh_close(io.out);
#ifdef GNP_EMU_BENCH
    bench_report(&bench);
#endif
    if (st != GNP_REPLAY_OK) {
        gnp_sh_puts("emu_replay: ");
        gnp_sh_puts(gnp_replay_status_name(st));
        gnp_sh_puts("\n");
    }
    gnp_sh_exit((uint32_t)st);
}
