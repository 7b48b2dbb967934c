/*
 * io_trace.h - sensor trace files on the host: built in memory while an
 * episode is recorded, saved atomically, loaded whole with every field
 * checked.
 *
 * The byte layout is the firmware's (firmware/trace/gnp_trace.h, shared with
 * the emulator images, documented in docs/firmware.md): a 64-byte header
 * with the genome id (name + checksum), seed and learning parameters, then
 * one 18-byte record per control step with the 8 sensor values and the
 * reward r(t-1), exactly the arguments of one gnp_agent_step() call.
 *
 * Errors: functions return 0 on success, -1 with a message in err that
 * names the file and the field ("t.trace: header: learning flag (must be 0
 * or 1)").  No shared state: separate traces may be used in parallel.
 */
#ifndef IO_TRACE_H
#define IO_TRACE_H

#include <stddef.h>
#include <stdint.h>

#include "gnp_replay.h"
#include "gnp_trace.h"

/* Traces larger than this are refused unread (a million steps is 18 MB). */
#define IO_TRACE_MAX_FILE_BYTES ((size_t)64 * 1024 * 1024)
#define IO_TRACE_MAX_STEPS \
    ((IO_TRACE_MAX_FILE_BYTES - GNP_TRACE_HEADER_BYTES) / GNP_TRACE_STEP_BYTES)

typedef struct {
    gnp_trace_header_t header; /* header.n_steps follows n_steps on save */
    gnp_trace_step_t *steps;   /* owned; io_trace_free() releases it */
    uint32_t n_steps;
    uint32_t capacity;
} io_trace_t;

/* An empty trace for genome name / checksum, seed and learning settings.
 * The name is cut to GNP_TRACE_NAME_BYTES - 1 characters. */
void io_trace_init(io_trace_t *t, const char *genome_name, uint32_t genome_checksum,
                   uint32_t seed, const gnp_learning_t *learn);

/* Append one step (fails only when out of memory or at IO_TRACE_MAX_STEPS). */
int io_trace_append(io_trace_t *t, const gnp_trace_step_t *step, char *err, size_t err_len);

/* Encode the whole trace (header + steps) into a new buffer (free() it). */
int io_trace_encode(const io_trace_t *t, uint8_t **data, size_t *len, char *err, size_t err_len);

/* Write the trace to path atomically (io_file_write_atomic). */
int io_trace_save(const char *path, const io_trace_t *t, char *err, size_t err_len);

/* Read and check a trace file: magic, version, every header field, and a
 * size of exactly header + n_steps records.  t is overwritten (not freed
 * first); on failure it is left empty. */
int io_trace_load(const char *path, io_trace_t *t, char *err, size_t err_len);

void io_trace_free(io_trace_t *t);

/* A trace's bytes in memory replayed into a result in memory: the byte
 * movers of gnp_replay_run() on the host (gnp replay, the tests), where the
 * emulator images move the same bytes over semihosting.  The result grows
 * as it is written; out may be NULL while out_len is 0. */
typedef struct {
    const uint8_t *in;
    size_t in_len, in_pos;
    uint8_t *out; /* owned: io_mem_free() */
    size_t out_len, out_cap;
} io_mem_t;

/* m reads in[0..in_len) and has written nothing (any earlier output is
 * freed first, so call io_mem_free() or start from {0}); returns the
 * gnp_replay_io_t over it, trace_bytes as that struct says. */
gnp_replay_io_t io_mem_replay_io(io_mem_t *m, const uint8_t *in, size_t in_len,
                                 int32_t trace_bytes);

void io_mem_free(io_mem_t *m);

#endif /* IO_TRACE_H */
