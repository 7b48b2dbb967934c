/*
 * port_semihost.c - gnp_port.h for an emulated robot board (QEMU microbit):
 * the robot firmware (robot_main.c, unchanged) drives it, the IR sensors
 * are the records of a trace recorded in the simulator, and the wheel
 * speeds go to a file.  It is the one-file board port of gnp_port.h run for
 * real: the emulator tests compare its wheel speeds with the host's replay,
 * which checks the robot loop's own timing (the reward it computes on board
 * from s(t) and the previous speeds must be the one the simulator credited).
 *
 *   -semihosting-config enable=on,target=native,arg=robot,arg=TRACE,arg=WHEELS
 *
 * One tick = one trace record; when the trace ends the board exits with 0.
 * WHEELS holds i8 right, i8 left per tick.  Exit status: 0 ok, 1 I/O,
 * 2 bad trace, 4 genome rejected at boot (gnp_port_fault), 10 bad command
 * line, 11 CPU fault.  The robot's learning settings (robot_main.c) must
 * be the trace's: the seed is taken from the trace.
 *
 * The board's state is file-scope here because a port has no context
 * argument: on a real board that state is the hardware's registers.
 */
#include <stddef.h>
#include <stdint.h>

#include "gnp_port.h"
#include "gnp_semihost.h"
#include "gnp_trace.h"

#define EXIT_IO 1u
#define EXIT_TRACE 2u
#define EXIT_REJECTED 4u
#define EXIT_USAGE 10u
#define EXIT_FAULT 11u
#define OUT_BYTES 256u

static struct {
    int32_t in;
    int32_t out;
    uint32_t steps_left;
    uint32_t seed;
    uint32_t fill;
    uint8_t buf[OUT_BYTES];
} board;

static void flush(void)
{
    if (board.fill != 0u && gnp_sh_write(board.out, board.buf, board.fill) != 0) {
        gnp_sh_exit(EXIT_IO);
    }
    board.fill = 0;
}

static void stop(uint32_t code, const char *why) __attribute__((noreturn));
static void stop(uint32_t code, const char *why)
{
    flush();
    if (why != NULL) {
        gnp_sh_puts(why);
    }
    gnp_sh_exit(code);
}

void gnp_port_init(void)
{
    static char cmdline[256];
    char *words[4];
    uint8_t header[GNP_TRACE_HEADER_BYTES];
    gnp_trace_header_t h;
    int32_t len;

    if (gnp_sh_cmdline(cmdline, sizeof cmdline) != 0 || gnp_sh_split_words(cmdline, words, 4) != 3u) {
        stop(EXIT_USAGE, "usage: robot TRACE WHEELS (via -semihosting-config arg=...)\n");
    }
    board.in = gnp_sh_open(words[1], GNP_SH_MODE_RB);
    board.out = gnp_sh_open(words[2], GNP_SH_MODE_WB);
    if (board.in < 0 || board.out < 0) {
        stop(EXIT_IO, "robot: cannot open the trace or the wheel file\n");
    }
    len = gnp_sh_flen(board.in);
    if (gnp_sh_read(board.in, header, sizeof header) != 0 ||
        gnp_trace_decode_header(header, &h) != GNP_TRACE_OK || len < 0 ||
        h.n_steps > (uint32_t)(INT32_MAX / GNP_TRACE_STEP_BYTES) ||
        (uint32_t)len != GNP_TRACE_HEADER_BYTES + h.n_steps * GNP_TRACE_STEP_BYTES) {
        stop(EXIT_TRACE, "robot: invalid trace\n");
    }
    board.steps_left = h.n_steps;
    board.seed = h.seed;
}

uint32_t gnp_port_seed(void)
{
    return board.seed;
}

void gnp_port_wait_tick(void)
{
    /* Emulated time: the next trace record is the next tick. */
}

void gnp_port_read_sensors(uint16_t sensors[GNP_SENSORS])
{
    uint8_t rec[GNP_TRACE_STEP_BYTES];
    gnp_trace_step_t s;
    unsigned k;
    if (board.steps_left == 0u) {
        stop(0u, NULL);
    }
    if (gnp_sh_read(board.in, rec, sizeof rec) != 0) {
        stop(EXIT_IO, "robot: trace read failed\n");
    }
    board.steps_left--;
    /* The recorded reward is not used: the robot computes its own. */
    gnp_trace_decode_step(rec, &s);
    for (k = 0; k < GNP_SENSORS; k++) {
        sensors[k] = s.sensors[k];
    }
}

void gnp_port_set_wheels(gnp_wheels_t wheels)
{
    if (board.fill + GNP_RESULT_STEP_BYTES > OUT_BYTES) {
        flush();
    }
    gnp_result_encode_wheels(board.buf + board.fill, wheels);
    board.fill += GNP_RESULT_STEP_BYTES;
}

void gnp_port_fault(const gnp_fault_t *fault)
{
    if (fault == NULL) {
        stop(EXIT_FAULT, "robot: CPU fault\n");
    }
    gnp_sh_puts("robot: genome rejected at boot: ");
    gnp_sh_puts(gnp_status_name(fault->status));
    stop(EXIT_REJECTED, "\n");
}
