/*
 * gnp_genome.h - a GNP-TSRL individual as plain, const-able data, and the
 * checks that make it safe to interpret.
 *
 * A genome is arrays of indices, never pointers, so the same bytes mean the
 * same thing in flash, in a C header and in a file.  Layout of node i
 * (paper, Figure 3):
 *
 *   node i: kind (start / judgment / processing)
 *     sub node ip = 0..m-1:  function ID, param[2], QSS(i, ip)
 *       branch q = 0..u-1:                  (processing: branch 0 only)
 *         connection r = 0..w-1:  target node, QBS(B_ip(q), b_ip(qr))
 *
 *   judgment   function = sensor 0..7, param = {beta, alpha}, 0 <= beta < alpha <= 1023
 *   processing function = 0 right wheel / 1 left wheel, param = {speed, 0}, -10..10
 *   start      (node 0 only) one connection: sub[0].branch[0].target[0]
 *
 * Every slot the interpreter does not read (the start node's other slots, a
 * processing sub node's second branch, a processing param[1]) must be zero,
 * so that a genome has one canonical form and one checksum.  Connections may
 * point to any node but the start node.
 */
#ifndef GNP_GENOME_H
#define GNP_GENOME_H

#include <stdint.h>

#include "gnp/gnp_config.h"
#include "gnp/gnp_fixed.h"
#include "gnp/gnp_rom.h"

/* Bumped whenever the meaning or layout of gnp_genome_t changes; genome files
 * and generated headers carry it and consumers check it. */
#define GNP_GENOME_FORMAT_VERSION 1

/* Node kinds, the paper's NT_i (their delays: GNP_DELAY_* in gnp_config.h). */
typedef enum {
    GNP_NODE_START = 0,
    GNP_NODE_JUDGMENT = 1,
    GNP_NODE_PROCESSING = 2,
    GNP_NODE_KINDS
} gnp_node_kind_t;

/* Processing function IDs (the paper's P0 and P1). */
#define GNP_WHEEL_RIGHT 0
#define GNP_WHEEL_LEFT 1

/* Indices into gnp_subnode_t.param. */
#define GNP_PARAM_BETA 0
#define GNP_PARAM_ALPHA 1
#define GNP_PARAM_SPEED 0

typedef struct {
    uint8_t target[GNP_CONNECTIONS]; /* next node, 1..n_nodes-1 */
    gnp_q12_t q[GNP_CONNECTIONS];    /* QBS of each connection */
} gnp_branch_t;

typedef struct {
    uint8_t function;  /* sensor (judgment) or wheel (processing) */
    int16_t param[2];  /* {beta, alpha} or {speed, 0} */
    gnp_q12_t q;       /* QSS of choosing this sub node */
    gnp_branch_t branch[GNP_BRANCHES];
} gnp_subnode_t;

typedef struct {
    uint8_t kind; /* gnp_node_kind_t */
    gnp_subnode_t sub[GNP_SUBNODES];
} gnp_node_t;

typedef struct {
    uint16_t format_version; /* GNP_GENOME_FORMAT_VERSION */
    uint8_t n_subnodes;      /* must equal GNP_SUBNODES */
    uint8_t n_connections;   /* must equal GNP_CONNECTIONS */
    uint16_t n_nodes;        /* 2..GNP_MAX_NODES, start node included */
    uint32_t checksum;       /* gnp_genome_checksum(), 0 if not computed */
    gnp_node_t node[GNP_MAX_NODES];
} gnp_genome_t;

/* Reading a const genome: the core reads every const gnp_genome_t through
 * gnp_rom.h (its scalars with gnp_rom_u8/u16/u32, its nodes with this), so
 * the same code runs where the genome lives in program memory (AVR);
 * elsewhere these are plain loads and cost nothing. */
/* Node i (< GNP_MAX_NODES): a pointer into the genome, or to *copy filled
 * from program memory (valid until *copy is reused). */
static inline const gnp_node_t *gnp_genome_node(const gnp_genome_t *g, unsigned i, gnp_node_t *copy)
{
#if GNP_ROM_SEPARATE
    gnp_rom_copy(copy, &g->node[i], sizeof *copy);
    return copy;
#else
    (void)copy;
    return &g->node[i];
#endif
}

/* Why a genome (or a learning setting) was rejected.  ORDER STATUS:
 * gnp_status_name() follows. */
typedef enum {
    GNP_OK = 0,
    GNP_ERR_NULL,              /* a required pointer is NULL */
    GNP_ERR_FORMAT_VERSION,    /* format_version is not GNP_GENOME_FORMAT_VERSION */
    GNP_ERR_SHAPE,             /* n_subnodes / n_connections differ from the build */
    GNP_ERR_NODE_COUNT,        /* n_nodes outside 2..GNP_MAX_NODES */
    GNP_ERR_START_NODE,        /* node 0 is not the start node */
    GNP_ERR_NODE_KIND,         /* unknown kind, or a start node after node 0 */
    GNP_ERR_FUNCTION,          /* function ID out of range for the node kind */
    GNP_ERR_PARAM_RANGE,       /* beta/alpha outside 0..1023 or speed outside -10..10 */
    GNP_ERR_FUZZY_ORDER,       /* beta >= alpha */
    GNP_ERR_CONNECTION_RANGE,  /* target >= n_nodes */
    GNP_ERR_CONNECTION_START,  /* target is the start node */
    GNP_ERR_UNUSED_NONZERO,    /* a slot the interpreter never reads is not 0 */
    GNP_ERR_CHECKSUM,          /* stored checksum differs from the contents */
    GNP_ERR_LEARNING_PARAM,    /* epsilon / alpha / gamma above 1.0, unknown fixed_stages bit */
    GNP_STATUS_COUNT
} gnp_status_t;

/* Where a check failed: the status and the node / sub node / branch /
 * connection it concerns (0 where not applicable). */
typedef struct {
    gnp_status_t status;
    uint16_t node;
    uint8_t sub;
    uint8_t branch;
    uint8_t conn;
} gnp_fault_t;

/* A short constant description of a status, e.g. "beta >= alpha". */
const char *gnp_status_name(gnp_status_t status);

/* Branches a sub node of this kind uses: 2 for judgment, 1 otherwise. */
uint8_t gnp_node_branches(gnp_node_kind_t kind);

/*
 * Check everything the interpreter relies on.  Returns GNP_OK or the first
 * problem found (nodes in order); if fault is not NULL it receives the
 * status and location.  Does not check the checksum (see below).
 * Cost: O(n_nodes * m * u * w), a few thousand instructions for 61 nodes.
 */
gnp_status_t gnp_genome_validate(const gnp_genome_t *genome, gnp_fault_t *fault);

/*
 * CRC-32 (IEEE 802.3, reflected, as zlib's crc32()) of the genome's contents
 * serialised field by field in little-endian order (so padding never counts
 * and the value is the same on every target), checksum field excluded, nodes
 * 0..n_nodes-1 only.  n_nodes is clamped to GNP_MAX_NODES.
 */
uint32_t gnp_genome_checksum(const gnp_genome_t *genome);

/* validate(), then compare the stored checksum: what a robot runs at boot. */
gnp_status_t gnp_genome_verify(const gnp_genome_t *genome, gnp_fault_t *fault);

#endif /* GNP_GENOME_H */
