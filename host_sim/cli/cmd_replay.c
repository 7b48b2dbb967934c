/*
 * cmd_replay.c - `gnp replay`: replay a recorded trace on the host through
 * the same code the emulator images run (firmware/port/gnp_replay.c), and
 * write the result file (per-step wheel speeds, final Q tables) that
 * `make emu-test` compares byte for byte with QEMU's.
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "gnp_replay.h"
#include "io/io_file.h"
#include "io/io_genome.h"
#include "io/io_trace.h"

typedef struct {
    const uint8_t *in;
    size_t in_len;
    size_t in_pos;
    uint8_t *out;
    size_t out_len;
    size_t out_cap;
} mem_io_t;

static int mem_read(void *ctx, uint8_t *buf, uint32_t n)
{
    mem_io_t *m = ctx;
    if (m->in_len - m->in_pos < n) {
        return -1;
    }
    memcpy(buf, m->in + m->in_pos, n);
    m->in_pos += n;
    return 0;
}

static int mem_write(void *ctx, const uint8_t *buf, uint32_t n)
{
    mem_io_t *m = ctx;
    if (m->out_cap - m->out_len < n) {
        size_t cap = m->out_cap == 0 ? 4096 : m->out_cap;
        uint8_t *p;
        while (cap - m->out_len < n) {
            cap *= 2;
        }
        p = realloc(m->out, cap);
        if (p == NULL) {
            return -1;
        }
        m->out = p;
        m->out_cap = cap;
    }
    memcpy(m->out + m->out_len, buf, n);
    m->out_len += n;
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: gnp replay --genome FILE -o RESULT TRACE\n"
               "  Replay TRACE (written by gnp record) through the control step with the\n"
               "  trace's seed and learning settings, and write RESULT: per step the wheel\n"
               "  speeds, then the final Q tables (format: docs/firmware.md).\n"
               "  -g, --genome FILE   genome file the trace was recorded with (JSON)\n"
               "  -o, --output FILE   result file to write\n"
               "  -h, --help          this text\n");
}

int cmd_replay(int argc, char **argv)
{
    static const struct option opts[] = {{"genome", required_argument, NULL, 'g'},
                                         {"output", required_argument, NULL, 'o'},
                                         {"help", no_argument, NULL, 'h'},
                                         {NULL, 0, NULL, 0}};
    const char *genome_path = NULL, *out_path = NULL, *trace_path;
    char err[512];
    gnp_genome_t *genome;
    io_genome_meta_t meta;
    io_trace_t trace;
    mem_io_t m;
    gnp_replay_io_t rio;
    gnp_control_t *ctl;
    gnp_replay_status_t st;
    uint8_t *bytes;
    size_t n_bytes;
    int c, rc = CLI_OK;

    optind = 1;
    while ((c = getopt_long(argc, argv, "g:o:h", opts, NULL)) != -1) {
        switch (c) {
        case 'g': genome_path = optarg; break;
        case 'o': out_path = optarg; break;
        case 'h': usage(stdout); return CLI_OK;
        default: usage(stderr); return CLI_BAD_INPUT;
        }
    }
    if (genome_path == NULL || out_path == NULL || optind != argc - 1) {
        fprintf(stderr, "gnp replay: need --genome, --output and one TRACE\n");
        usage(stderr);
        return CLI_BAD_INPUT;
    }
    trace_path = argv[optind];

    genome = calloc(1, sizeof *genome);
    ctl = calloc(1, sizeof *ctl);
    if (genome == NULL || ctl == NULL) {
        fprintf(stderr, "gnp replay: out of memory\n");
        free(genome);
        free(ctl);
        return CLI_FAILED;
    }
    io_genome_meta_init(&meta);
    if (io_genome_load(genome_path, genome, &meta, err, sizeof err) != 0) {
        fprintf(stderr, "gnp replay: %s\n", err);
        free(genome);
        free(ctl);
        return CLI_BAD_INPUT;
    }
    io_genome_meta_free(&meta);
    if (io_trace_load(trace_path, &trace, err, sizeof err) != 0) {
        fprintf(stderr, "gnp replay: %s\n", err);
        free(genome);
        free(ctl);
        return CLI_BAD_INPUT;
    }
    if (trace.header.genome_checksum != genome->checksum) {
        fprintf(stderr,
                "gnp replay: %s: genome checksum 0x%08x, but %s has 0x%08x (recorded with "
                "another genome)\n",
                trace_path, (unsigned)trace.header.genome_checksum, genome_path,
                (unsigned)genome->checksum);
        io_trace_free(&trace);
        free(genome);
        free(ctl);
        return CLI_BAD_INPUT;
    }
    /* Feed the shared replay the trace's bytes, as the emulator reads them. */
    if (io_trace_encode(&trace, &bytes, &n_bytes, err, sizeof err) != 0) {
        fprintf(stderr, "gnp replay: %s\n", err);
        io_trace_free(&trace);
        free(genome);
        free(ctl);
        return CLI_FAILED;
    }
    io_trace_free(&trace);
    memset(&m, 0, sizeof m);
    m.in = bytes;
    m.in_len = n_bytes;
    rio.read = mem_read;
    rio.write = mem_write;
    rio.ctx = &m;
    rio.trace_bytes = (int32_t)n_bytes;
    st = gnp_replay_run(genome, &rio, ctl, NULL, NULL, NULL);
    if (st != GNP_REPLAY_OK) {
        /* Everything was checked above, so this is the core refusing. */
        fprintf(stderr, "gnp replay: %s: %s\n", trace_path, gnp_replay_status_name(st));
        rc = st == GNP_REPLAY_ERR_IO ? CLI_FAILED : CLI_BAD_INPUT;
    } else if (io_file_write_atomic(out_path, m.out, m.out_len, err, sizeof err) != 0) {
        fprintf(stderr, "gnp replay: %s\n", err);
        rc = CLI_FAILED;
    }
    free(bytes);
    free(m.out);
    free(genome);
    free(ctl);
    return rc;
}
