/*
 * port_semihost.c - gnp_port.h for an emulated robot board (QEMU): the
 * robot firmware (robot_main.c, unchanged) drives it, the IR sensors come
 * from a trace, and the wheel speeds go to a file.  It is the one-file
 * board port of gnp_port.h run for real: the emulator tests compare its
 * wheel speeds with the host's replay, which checks the robot loop's own
 * timing (the reward it computes on board from s(t) and the previous speeds
 * must be the one the simulator credited).
 *
 *   -semihosting-config enable=on,target=native,arg=robot,arg=TRACE,arg=WHEELS
 *   -semihosting-config enable=on,target=native,arg=robot,arg=--live,arg=SIGNAL,arg=IN,arg=OUT
 *
 * The input is a trace (gnp_trace.h): its header, then one step record per
 * tick; WHEELS gets i8 right, i8 left per tick.  From a file, the trace is
 * checked to be complete before the first tick and the wheel records are
 * gathered.  --live is the closed loop (`gnp run --firmware`,
 * host_sim/io/io_firmware.h): IN and OUT are pipes to the simulator, which
 * writes each step record only after it has read the previous tick's wheel
 * speeds and moved the robot with them, so the length is not known in
 * advance and every tick's speeds are written at once; SIGNAL is the
 * simulator's learning signal (noisy or median3), which must be the one the
 * image computes (GNP_ROBOT_MEDIAN3).  The recorded reward is not used
 * either way: the robot computes its own.
 *
 * The trace must be for this image: the genome's checksum and the learning
 * settings in its header must be the image's (gnp_robot.h), the seed is
 * taken from it.  When the n_steps records are done the board exits with 0.
 * Exit status (gnp_replay_status_t where one applies): 0 ok, 1 I/O (the
 * other side closed early), 2 invalid trace, other learning settings or another signal,
 * 3 trace for another genome, 4 genome rejected at boot (gnp_port_fault),
 * 10 bad command line, 11 CPU fault.
 *
 * The board's state is file-scope here because a port has no context
 * argument: on a real board that state is the hardware's registers.
 */
#include <stddef.h>
#include <stdint.h>

#include "gnp_port.h"
#include "gnp_replay.h"
#include "gnp_robot.h"
#include "gnp_semihost.h"
#include "gnp_trace.h"

#define EXIT_USAGE 10u
#define EXIT_FAULT 11u
#define OUT_BYTES 256u

static struct {
    int32_t in;
    int32_t out;
    uint32_t steps_left;
    uint32_t seed;
    uint32_t fill;
    int live;
    uint8_t buf[OUT_BYTES];
} board;

static void flush(void)
{
    if ((board.fill != 0u) && (gnp_sh_write(board.out, board.buf, board.fill) != 0)) {
        gnp_sh_exit((uint32_t)GNP_REPLAY_ERR_IO);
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

static int same_learning(const gnp_learning_t *a, const gnp_learning_t *b)
{
    return (a->epsilon == b->epsilon) && (a->alpha == b->alpha) && (a->gamma == b->gamma) &&
           (a->learning == b->learning) && (a->fixed_stages == b->fixed_stages);
}

static int is_word(const char *s, const char *word)
{
    while ((*s != '\0') && (*s == *word)) {
        s++;
        word++;
    }
    return (*s == '\0') && (*word == '\0');
}

void gnp_port_init(void)
{
    static char cmdline[256];
    char *words[6];
    uint8_t header[GNP_TRACE_HEADER_BYTES];
    const gnp_learning_t robot = GNP_ROBOT_LEARNING;
    gnp_trace_header_t h;
    unsigned n_words;
    unsigned first;

    if (gnp_sh_cmdline(cmdline, sizeof cmdline) != 0) {
        n_words = 0;
    } else {
        n_words = gnp_sh_split_words(cmdline, words, 6);
    }
    board.live = (n_words == 5u) && is_word(words[1], "--live");
    first = board.live ? 3u : 1u;
    if ((n_words != (first + 2u)) ||
        (board.live && !is_word(words[2], "noisy") && !is_word(words[2], "median3"))) {
        stop(EXIT_USAGE, "usage: robot [--live noisy|median3] TRACE WHEELS (via -semihosting-config arg=...)\n");
    }
    if (board.live && is_word(words[2], "median3") != (gnp_robot_median3 != 0u)) {
        stop((uint32_t)GNP_REPLAY_ERR_TRACE, (gnp_robot_median3 != 0u)
                                                 ? "robot: this image learns from median3, not noisy\n"
                                                 : "robot: this image learns from noisy, not median3\n");
    }
    board.in = gnp_sh_open(words[first], GNP_SH_MODE_RB);
    board.out = gnp_sh_open(words[first + 1u], GNP_SH_MODE_WB);
    if ((board.in < 0) || (board.out < 0)) {
        stop((uint32_t)GNP_REPLAY_ERR_IO, "robot: cannot open the trace or the wheel file\n");
    }
    if (gnp_sh_read(board.in, header, sizeof header) != 0) {
        stop((uint32_t)GNP_REPLAY_ERR_IO, "robot: no trace header\n");
    }
    if (gnp_trace_decode_header(header, &h) != GNP_TRACE_OK) {
        stop((uint32_t)GNP_REPLAY_ERR_TRACE, "robot: invalid trace header\n");
    }
    if (!board.live) {
        int32_t len = gnp_sh_flen(board.in);
        if ((len < 0) || (h.n_steps > (uint32_t)(INT32_MAX / GNP_TRACE_STEP_BYTES)) ||
            ((uint32_t)len != (GNP_TRACE_HEADER_BYTES + (h.n_steps * GNP_TRACE_STEP_BYTES)))) {
            stop((uint32_t)GNP_REPLAY_ERR_TRACE, "robot: trace length is not its header's step count\n");
        }
    }
    if (h.genome_checksum != gnp_rom_u32(&gnp_exported_genome.checksum)) {
        stop((uint32_t)GNP_REPLAY_ERR_GENOME_ID, "robot: the trace is for another genome than the image's\n");
    }
    if (!same_learning(&h.learn, &robot)) {
        stop((uint32_t)GNP_REPLAY_ERR_TRACE,
             "robot: the trace's learning settings are not the robot's (gnp_robot.h)\n");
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
        stop((uint32_t)GNP_REPLAY_ERR_IO, "robot: trace read failed\n");
    }
    board.steps_left--;
    gnp_trace_decode_step(rec, &s);
    for (k = 0; k < GNP_SENSORS; k++) {
        sensors[k] = s.sensors[k];
    }
}

void gnp_port_set_wheels(gnp_wheels_t wheels)
{
    if ((board.fill + GNP_RESULT_STEP_BYTES) > OUT_BYTES) {
        flush();
    }
    gnp_result_encode_wheels(board.buf + board.fill, wheels);
    board.fill += GNP_RESULT_STEP_BYTES;
    if (board.live != 0) {
        flush();
    }
}

void gnp_port_fault(const gnp_fault_t *fault)
{
    if (fault == NULL) {
        stop(EXIT_FAULT, "robot: CPU fault\n");
    }
    gnp_sh_puts("robot: genome rejected at boot: ");
    gnp_sh_puts(gnp_status_name(fault->status));
    stop((uint32_t)GNP_REPLAY_GENOME_REJECTED, "\n");
}
