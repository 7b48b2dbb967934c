/*
 * gnp_trace.h - the byte layout of a recorded sensor trace and of a replay
 * result, shared by the host (gnp record / gnp replay) and the firmware
 * replay images, so both sides read and write the same bytes by the same
 * code.  Pure C99: no I/O, no allocation; the caller moves the bytes.
 *
 * Every integer is little-endian; there is no padding.  docs/firmware.md
 * has the same tables with examples.
 *
 * Trace file = header (64 bytes) + n_steps step records (18 bytes each):
 *
 *   off size  field
 *     0   8   magic "GNPTRACE"
 *     8   2   format version (GNP_TRACE_VERSION)
 *    10   2   header size in bytes (64)
 *    12   4   genome checksum (gnp_genome_t.checksum of the genome it is for)
 *    16   4   seed given to gnp_agent_init()
 *    20   2   epsilon  P1.15 (0..32768)
 *    22   2   alpha    P1.15
 *    24   2   gamma    P1.15
 *    26   1   learning: 1 on, 0 off
 *    27   1   fixed stages (gnp_learning_t.fixed_stages, GNP_FIX_* bits; 0 = GNP-TSRL)
 *    28   4   n_steps
 *    32  32   genome name, NUL-terminated, NUL-padded (at most 31 chars)
 *   step: 8 x u16 sensor values s0..s7, then i16 reward r(t-1) in Q3.12,
 *         exactly the arguments of one gnp_agent_step() call.
 *
 * Result file = header (24 bytes) + n_steps wheel records (2 bytes each)
 * + (status ok only) the final Q tables and agent state:
 *
 *   off size  field
 *     0   8   magic "GNPRESLT"
 *     8   2   format version (GNP_TRACE_VERSION)
 *    10   2   boot status (gnp_status_t of gnp_genome_verify; 0 = ok)
 *    12   4   genome checksum (from the trace)
 *    16   4   n_steps
 *    20   2   n_nodes (0 when the genome was rejected)
 *    22   1   GNP_SUBNODES
 *    23   1   GNP_CONNECTIONS
 *   step: i8 right wheel, i8 left wheel (both 0 when the genome was rejected)
 *   then, for each node i = 0..n_nodes-1:
 *         QSS(i, 0..m-1) as i16, then QBS(i, ip, q, r) as i16 in
 *         (ip, q, r) order, r fastest: (m + m*u*w) * 2 bytes a node
 *   then u32 PRNG state, u32 steps taken (GNP_TRACE_TAIL_BYTES).
 */
#ifndef GNP_TRACE_H
#define GNP_TRACE_H

#include <stdint.h>

#include "gnp/gnp_agent.h"
#include "gnp/gnp_config.h"
#include "gnp/gnp_fixed.h"

#define GNP_TRACE_VERSION 1
#define GNP_TRACE_HEADER_BYTES 64
#define GNP_TRACE_STEP_BYTES ((2 * GNP_SENSORS) + 2)
#define GNP_TRACE_NAME_BYTES 32
#define GNP_RESULT_HEADER_BYTES 24
#define GNP_RESULT_STEP_BYTES 2
#define GNP_RESULT_NODE_BYTES \
    (2 * (GNP_SUBNODES + (GNP_SUBNODES * GNP_BRANCHES * GNP_CONNECTIONS)))
#define GNP_RESULT_TAIL_BYTES 8

typedef struct {
    uint32_t genome_checksum;
    uint32_t seed;
    uint32_t n_steps;
    gnp_learning_t learn;
    char genome_name[GNP_TRACE_NAME_BYTES]; /* always NUL-terminated */
} gnp_trace_header_t;

typedef struct {
    uint16_t sensors[GNP_SENSORS];
    gnp_q12_t reward; /* r(t-1), passed as gnp_agent_step()'s reward_prev */
} gnp_trace_step_t;

/* Why a trace header was rejected.  ORDER TRACE ERR: gnp_trace_error_name(). */
typedef enum {
    GNP_TRACE_OK = 0,
    GNP_TRACE_ERR_MAGIC,       /* not a trace file */
    GNP_TRACE_ERR_VERSION,     /* another format version */
    GNP_TRACE_ERR_HEADER_SIZE, /* header size field is not 64 */
    GNP_TRACE_ERR_PARAM,       /* epsilon / alpha / gamma above 1.0 */
    GNP_TRACE_ERR_LEARNING,    /* learning flag neither 0 nor 1 */
    GNP_TRACE_ERR_FIXED,       /* unknown fixed_stages bit */
    GNP_TRACE_ERR_NAME,        /* genome name not NUL-terminated and NUL-padded */
    GNP_TRACE_ERR_COUNT
} gnp_trace_error_t;

/* The field a trace error concerns, e.g. "epsilon/alpha/gamma above 1.0". */
const char *gnp_trace_error_name(gnp_trace_error_t err);

void gnp_trace_encode_header(const gnp_trace_header_t *h, uint8_t out[GNP_TRACE_HEADER_BYTES]);
gnp_trace_error_t gnp_trace_decode_header(const uint8_t in[GNP_TRACE_HEADER_BYTES],
                                          gnp_trace_header_t *h);

void gnp_trace_encode_step(const gnp_trace_step_t *s, uint8_t out[GNP_TRACE_STEP_BYTES]);
void gnp_trace_decode_step(const uint8_t in[GNP_TRACE_STEP_BYTES], gnp_trace_step_t *s);

void gnp_result_encode_header(uint8_t out[GNP_RESULT_HEADER_BYTES], gnp_status_t status,
                              uint32_t genome_checksum, uint32_t n_steps, uint16_t n_nodes);
void gnp_result_encode_wheels(uint8_t out[GNP_RESULT_STEP_BYTES], gnp_wheels_t w);
gnp_wheels_t gnp_result_decode_wheels(const uint8_t in[GNP_RESULT_STEP_BYTES]);
/* Node i's Q values as the agent holds them now. */
void gnp_result_encode_node(uint8_t out[GNP_RESULT_NODE_BYTES], const gnp_agent_t *agent,
                            unsigned node);
void gnp_result_encode_tail(uint8_t out[GNP_RESULT_TAIL_BYTES], const gnp_agent_t *agent);

/* Little-endian helpers (also used by the readers of these files). */
void gnp_put_u16(uint8_t *p, uint16_t v);
void gnp_put_u32(uint8_t *p, uint32_t v);
uint16_t gnp_get_u16(const uint8_t *p);
uint32_t gnp_get_u32(const uint8_t *p);

#endif /* GNP_TRACE_H */
