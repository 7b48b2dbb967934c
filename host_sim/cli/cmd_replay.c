/*
 * cmd_replay.c - `gnp replay`: replay a recorded trace on the host through
 * the same code the emulator images run (firmware/trace/gnp_replay.c), and
 * write the result file (per-step wheel speeds, final Q tables) that
 * `make emu-test` compares byte for byte with QEMU's.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cli_args.h"
#include "gnp_replay.h"
#include "io/io_file.h"
#include "io/io_genome.h"
#include "io/io_trace.h"

static const cli_option_t options[] = {
    {CLI_F_GENOME, "genome file the trace was recorded with (JSON)"},
    {CLI_F_OUTPUT, "result file to write"},
    {CLI_F_COUNT, NULL},
};

const cli_spec_t cmd_replay_spec = {
    .name = "replay",
    .summary = "replay a trace through the control step, write wheels and Q tables",
    .usage = "--genome FILE -o RESULT TRACE",
    .about = "Replay TRACE (written by gnp record) through the control step with the\n"
             "trace's seed and learning settings, and write RESULT: per step the wheel\n"
             "speeds, then the final Q tables (format: docs/firmware.md).",
    .options = options,
    .after = "Exit status: 0 written, 1 failed (I/O), 2 bad input (genome, trace, or a trace of another genome).",
    .min_operands = 1,
    .max_operands = 1,
    .operand = "TRACE",
};

typedef struct {
    const char *genome_path, *out_path;
} replay_opts_t;

static int on_flag(void *ctx, cli_flag_t flag, const char *value)
{
    replay_opts_t *o = ctx;
    if (flag == CLI_F_GENOME) {
        o->genome_path = value;
    } else {
        o->out_path = value;
    }
    return 0;
}

/* The genome and the trace, checked to belong together; the trace as the
 * bytes the emulator reads. */
static int load(const replay_opts_t *o, const char *trace_path, gnp_genome_t *genome, uint8_t **bytes,
                size_t *n_bytes)
{
    io_genome_meta_t meta;
    io_trace_t trace;
    char err[512];
    int rc;
    io_genome_meta_init(&meta);
    rc = io_genome_load(o->genome_path, genome, &meta, err, sizeof err);
    io_genome_meta_free(&meta);
    if (rc != 0 || io_trace_load(trace_path, &trace, err, sizeof err) != 0) {
        fprintf(stderr, "gnp replay: %s\n", err);
        return CLI_BAD_INPUT;
    }
    if (trace.header.genome_checksum != genome->checksum) {
        fprintf(stderr, "gnp replay: %s: genome checksum 0x%08x, but %s has 0x%08x (recorded with another genome)\n",
                trace_path, (unsigned)trace.header.genome_checksum, o->genome_path, (unsigned)genome->checksum);
        io_trace_free(&trace);
        return CLI_BAD_INPUT;
    }
    rc = io_trace_encode(&trace, bytes, n_bytes, err, sizeof err) == 0 ? CLI_OK : CLI_FAILED;
    if (rc != CLI_OK) {
        fprintf(stderr, "gnp replay: %s\n", err);
    }
    io_trace_free(&trace);
    return rc;
}

int cmd_replay(int argc, char **argv)
{
    replay_opts_t o = {NULL, NULL};
    const char *trace_path;
    char err[512];
    gnp_genome_t *genome;
    io_mem_t m = {0};
    gnp_replay_io_t rio;
    gnp_control_t *ctl;
    gnp_replay_status_t st;
    uint8_t *bytes = NULL;
    size_t n_bytes;
    int first, rc = cli_parse(&cmd_replay_spec, argc, argv, on_flag, &o, &first);

    if (rc != CLI_CONTINUE) {
        return rc;
    }
    if (o.genome_path == NULL || o.out_path == NULL) {
        fprintf(stderr, "gnp replay: need --genome and --output (gnp replay --help)\n");
        return CLI_BAD_INPUT;
    }
    trace_path = argv[first];
    {
        const char *inputs[] = {o.genome_path, trace_path};
        if (cli_check_output("replay", o.out_path, inputs, 2) != 0) {
            return CLI_BAD_INPUT;
        }
    }
    genome = calloc(1, sizeof *genome);
    ctl = calloc(1, sizeof *ctl);
    if (genome == NULL || ctl == NULL) {
        fprintf(stderr, "gnp replay: out of memory\n");
        rc = CLI_FAILED;
    } else if ((rc = load(&o, trace_path, genome, &bytes, &n_bytes)) == CLI_OK) {
        /* Feed the shared replay the trace's bytes, as the emulator reads them. */
        rio = io_mem_replay_io(&m, bytes, n_bytes, (int32_t)n_bytes);
        st = gnp_replay_run(genome, &rio, ctl, NULL, NULL, NULL);
        if (st != GNP_REPLAY_OK) {
            /* Everything was checked above, so this is the core refusing. */
            fprintf(stderr, "gnp replay: %s: %s\n", trace_path, gnp_replay_status_name(st));
            rc = st == GNP_REPLAY_ERR_IO ? CLI_FAILED : CLI_BAD_INPUT;
        } else if (io_file_write_atomic(o.out_path, m.out, m.out_len, err, sizeof err) != 0) {
            fprintf(stderr, "gnp replay: %s\n", err);
            rc = CLI_FAILED;
        }
    }
    free(bytes);
    io_mem_free(&m);
    free(genome);
    free(ctl);
    return rc;
}
