/* gnp_trace.c - trace and replay-result byte layouts (see gnp_trace.h). */
#include "gnp_trace.h"

#include <stdbool.h>

static const uint8_t trace_magic[8] = {'G', 'N', 'P', 'T', 'R', 'A', 'C', 'E'};
static const uint8_t result_magic[8] = {'G', 'N', 'P', 'R', 'E', 'S', 'L', 'T'};

const char *gnp_trace_error_name(gnp_trace_error_t err)
{
    /* ORDER TRACE ERR.  Arrays, not pointers: read-only data on every target. */
    static const char trace_error_names[GNP_TRACE_ERR_COUNT][40] = {
        "ok",
        "magic (not a GNP trace)",
        "version",
        "header size",
        "epsilon/alpha/gamma above 1.0",
        "learning flag (must be 0 or 1)",
        "fixed stages (unknown bit)",
        "genome name (unterminated or unpadded)",
    };
    if ((unsigned)err >= (unsigned)GNP_TRACE_ERR_COUNT) {
        return "unknown trace error";
    }
    return trace_error_names[err];
}

void gnp_put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

void gnp_put_u32(uint8_t *p, uint32_t v)
{
    gnp_put_u16(p, (uint16_t)(v & 0xFFFFu));
    gnp_put_u16(&p[2], (uint16_t)(v >> 16));
}

uint16_t gnp_get_u16(const uint8_t *p)
{
    /* In unsigned arithmetic: with a 16-bit int (AVR), p[1] << 8 as an int
     * overflows for p[1] >= 128. */
    return (uint16_t)((unsigned)p[0] | ((unsigned)p[1] << 8));
}

uint32_t gnp_get_u32(const uint8_t *p)
{
    return (uint32_t)gnp_get_u16(p) | ((uint32_t)gnp_get_u16(&p[2]) << 16);
}

/* Two's complement by value, so no implementation-defined conversion. */
static uint16_t q12_bits(gnp_q12_t v)
{
    return (uint16_t)((v < 0) ? (65536L + v) : v);
}

static gnp_q12_t q12_from_bits(uint16_t b)
{
    return (gnp_q12_t)((b >= 32768u) ? ((long)b - 65536L) : (long)b);
}

static uint8_t i8_bits(int8_t v)
{
    return (uint8_t)((v < 0) ? (256 + v) : v);
}

void gnp_trace_encode_header(const gnp_trace_header_t *h, uint8_t out[GNP_TRACE_HEADER_BYTES])
{
    unsigned k;
    bool ended = false;
    for (k = 0; k < 8u; k++) {
        out[k] = trace_magic[k];
    }
    gnp_put_u16(&out[8], GNP_TRACE_VERSION);
    gnp_put_u16(&out[10], GNP_TRACE_HEADER_BYTES);
    gnp_put_u32(&out[12], h->genome_checksum);
    gnp_put_u32(&out[16], h->seed);
    gnp_put_u16(&out[20], h->learn.epsilon);
    gnp_put_u16(&out[22], h->learn.alpha);
    gnp_put_u16(&out[24], h->learn.gamma);
    out[26] = h->learn.learning ? 1u : 0u;
    out[27] = h->learn.fixed_stages;
    gnp_put_u32(&out[28], h->n_steps);
    /* The name is always terminated: the last byte is written as 0. */
    for (k = 0; k < GNP_TRACE_NAME_BYTES; k++) {
        char c = (ended || (k == (GNP_TRACE_NAME_BYTES - 1u))) ? '\0' : h->genome_name[k];
        ended = ended || (c == '\0');
        out[32u + k] = (uint8_t)c;
    }
}

gnp_trace_error_t gnp_trace_decode_header(const uint8_t in[GNP_TRACE_HEADER_BYTES],
                                          gnp_trace_header_t *h)
{
    unsigned k;
    bool terminated = false;
    for (k = 0; k < 8u; k++) {
        if (in[k] != trace_magic[k]) {
            return GNP_TRACE_ERR_MAGIC;
        }
    }
    if (gnp_get_u16(&in[8]) != GNP_TRACE_VERSION) {
        return GNP_TRACE_ERR_VERSION;
    }
    if (gnp_get_u16(&in[10]) != GNP_TRACE_HEADER_BYTES) {
        return GNP_TRACE_ERR_HEADER_SIZE;
    }
    h->genome_checksum = gnp_get_u32(&in[12]);
    h->seed = gnp_get_u32(&in[16]);
    h->learn.epsilon = gnp_get_u16(&in[20]);
    h->learn.alpha = gnp_get_u16(&in[22]);
    h->learn.gamma = gnp_get_u16(&in[24]);
    if ((h->learn.epsilon > GNP_P15_ONE) || (h->learn.alpha > GNP_P15_ONE) ||
        (h->learn.gamma > GNP_P15_ONE)) {
        return GNP_TRACE_ERR_PARAM;
    }
    if (in[26] > 1u) {
        return GNP_TRACE_ERR_LEARNING;
    }
    h->learn.learning = in[26] == 1u;
    if ((in[27] & ~(unsigned)(GNP_FIX_SUBNODE | GNP_FIX_CONNECTION)) != 0u) {
        return GNP_TRACE_ERR_FIXED;
    }
    h->learn.fixed_stages = in[27];
    h->n_steps = gnp_get_u32(&in[28]);
    /* After its terminator the name is all NUL: no byte of the header is
     * ignored, so two different files never replay as the same trace. */
    for (k = 0; k < GNP_TRACE_NAME_BYTES; k++) {
        h->genome_name[k] = (char)in[32u + k];
        if (terminated && (in[32u + k] != 0u)) {
            h->genome_name[GNP_TRACE_NAME_BYTES - 1u] = '\0';
            return GNP_TRACE_ERR_NAME;
        }
        terminated = terminated || (in[32u + k] == 0u);
    }
    if (!terminated) {
        h->genome_name[GNP_TRACE_NAME_BYTES - 1u] = '\0';
        return GNP_TRACE_ERR_NAME;
    }
    return GNP_TRACE_OK;
}

void gnp_trace_encode_step(const gnp_trace_step_t *s, uint8_t out[GNP_TRACE_STEP_BYTES])
{
    unsigned k;
    for (k = 0; k < GNP_SENSORS; k++) {
        gnp_put_u16(&out[2u * k], s->sensors[k]);
    }
    gnp_put_u16(&out[2u * GNP_SENSORS], q12_bits(s->reward));
}

void gnp_trace_decode_step(const uint8_t in[GNP_TRACE_STEP_BYTES], gnp_trace_step_t *s)
{
    unsigned k;
    for (k = 0; k < GNP_SENSORS; k++) {
        s->sensors[k] = gnp_get_u16(&in[2u * k]);
    }
    s->reward = q12_from_bits(gnp_get_u16(&in[2u * GNP_SENSORS]));
}

void gnp_result_encode_header(uint8_t out[GNP_RESULT_HEADER_BYTES], gnp_status_t status,
                              uint32_t genome_checksum, uint32_t n_steps, uint16_t n_nodes)
{
    unsigned k;
    for (k = 0; k < 8u; k++) {
        out[k] = result_magic[k];
    }
    gnp_put_u16(&out[8], GNP_TRACE_VERSION);
    gnp_put_u16(&out[10], (uint16_t)status);
    gnp_put_u32(&out[12], genome_checksum);
    gnp_put_u32(&out[16], n_steps);
    gnp_put_u16(&out[20], n_nodes);
    out[22] = GNP_SUBNODES;
    out[23] = GNP_CONNECTIONS;
}

void gnp_result_encode_wheels(uint8_t out[GNP_RESULT_STEP_BYTES], gnp_wheels_t w)
{
    out[0] = i8_bits(w.right);
    out[1] = i8_bits(w.left);
}

gnp_wheels_t gnp_result_decode_wheels(const uint8_t in[GNP_RESULT_STEP_BYTES])
{
    gnp_wheels_t w;
    w.right = (int8_t)((in[0] >= 128u) ? ((int)in[0] - 256) : (int)in[0]);
    w.left = (int8_t)((in[1] >= 128u) ? ((int)in[1] - 256) : (int)in[1]);
    return w;
}

void gnp_result_encode_node(uint8_t out[GNP_RESULT_NODE_BYTES], const gnp_agent_t *agent,
                            unsigned node)
{
    unsigned ip;
    unsigned q;
    unsigned r;
    unsigned k = 0;
    for (ip = 0; ip < GNP_SUBNODES; ip++) {
        gnp_put_u16(&out[k], q12_bits(agent->q_sub[node][ip]));
        k += 2u;
    }
    for (ip = 0; ip < GNP_SUBNODES; ip++) {
        for (q = 0; q < GNP_BRANCHES; q++) {
            for (r = 0; r < GNP_CONNECTIONS; r++) {
                gnp_put_u16(&out[k], q12_bits(agent->q_conn[node][ip][q][r]));
                k += 2u;
            }
        }
    }
}

void gnp_result_encode_tail(uint8_t out[GNP_RESULT_TAIL_BYTES], const gnp_agent_t *agent)
{
    gnp_put_u32(out, agent->rng.state);
    gnp_put_u32(&out[4], agent->steps);
}
