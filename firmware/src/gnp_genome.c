/* gnp_genome.c - genome checks and checksum (see gnp_genome.h). */
#include "gnp/gnp_genome.h"

#include <stdbool.h>
#include <stddef.h>

const char *gnp_status_name(gnp_status_t status)
{
    /* ORDER STATUS.  An array of arrays, not of pointers, so it is read-only
     * data on every target (no relocations). */
    static const char status_names[GNP_STATUS_COUNT][56] = {
        "ok",
        "required pointer is NULL",
        "unsupported genome format version",
        "sub node / connection count differs from this build",
        "node count outside 2..GNP_MAX_NODES",
        "node 0 is not the start node",
        "bad node kind (or a second start node)",
        "function ID out of range for the node kind",
        "parameter out of range",
        "beta >= alpha",
        "connection target beyond the last node",
        "connection to the start node",
        "unused slot is not zero",
        "checksum mismatch",
        "learning parameter out of range",
    };
    if ((unsigned)status >= (unsigned)GNP_STATUS_COUNT) {
        return "unknown status";
    }
    return status_names[status];
}

uint8_t gnp_node_branches(gnp_node_kind_t kind)
{
    return (kind == GNP_NODE_JUDGMENT) ? (uint8_t)GNP_BRANCHES : (uint8_t)1;
}

static gnp_status_t fail(gnp_fault_t *fault, gnp_status_t status, unsigned node, unsigned sub,
                         unsigned branch, unsigned conn)
{
    if (fault != NULL) {
        fault->status = status;
        fault->node = (uint16_t)node;
        fault->sub = (uint8_t)sub;
        fault->branch = (uint8_t)branch;
        fault->conn = (uint8_t)conn;
    }
    return status;
}

static bool branch_is_zero(const gnp_branch_t *b)
{
    unsigned r;
    for (r = 0; r < GNP_CONNECTIONS; r++) {
        if ((b->target[r] != 0u) || (b->q[r] != 0)) {
            return false;
        }
    }
    return true;
}

static gnp_status_t check_start_node(const gnp_genome_t *g, gnp_fault_t *fault)
{
    gnp_node_t copy; /* a node read from program memory (gnp_rom.h) */
    const gnp_node_t *start = gnp_genome_node(g, 0, &copy);
    unsigned ip;
    unsigned q;
    unsigned r;
    if (start->kind != (uint8_t)GNP_NODE_START) {
        return fail(fault, GNP_ERR_START_NODE, 0, 0, 0, 0);
    }
    if (start->sub[0].branch[0].target[0] == 0u) {
        return fail(fault, GNP_ERR_CONNECTION_START, 0, 0, 0, 0);
    }
    if (start->sub[0].branch[0].target[0] >= gnp_rom_u16(&g->n_nodes)) {
        return fail(fault, GNP_ERR_CONNECTION_RANGE, 0, 0, 0, 0);
    }
    /* Everything but that one connection must be zero. */
    for (ip = 0; ip < GNP_SUBNODES; ip++) {
        const gnp_subnode_t *s = &start->sub[ip];
        if ((s->function != 0u) || (s->param[0] != 0) || (s->param[1] != 0) || (s->q != 0)) {
            return fail(fault, GNP_ERR_UNUSED_NONZERO, 0, ip, 0, 0);
        }
        for (q = 0; q < GNP_BRANCHES; q++) {
            for (r = 0; r < GNP_CONNECTIONS; r++) {
                bool the_one = (ip == 0u) && (q == 0u) && (r == 0u);
                if (!the_one && ((s->branch[q].target[r] != 0u) || (s->branch[q].q[r] != 0))) {
                    return fail(fault, GNP_ERR_UNUSED_NONZERO, 0, ip, q, r);
                }
            }
        }
    }
    return GNP_OK;
}

static gnp_status_t check_subnode(const gnp_genome_t *g, unsigned i, unsigned ip,
                                  gnp_fault_t *fault)
{
    gnp_node_t copy; /* a node read from program memory (gnp_rom.h) */
    const gnp_node_t *node = gnp_genome_node(g, i, &copy);
    const gnp_subnode_t *s = &node->sub[ip];
    unsigned branches = gnp_node_branches((gnp_node_kind_t)node->kind);
    unsigned q;
    unsigned r;

    if (node->kind == (uint8_t)GNP_NODE_JUDGMENT) {
        int beta = s->param[GNP_PARAM_BETA];
        int alpha = s->param[GNP_PARAM_ALPHA];
        if (s->function >= GNP_SENSORS) {
            return fail(fault, GNP_ERR_FUNCTION, i, ip, 0, 0);
        }
        if ((beta < 0) || (beta > GNP_SENSOR_MAX) || (alpha < 0) || (alpha > GNP_SENSOR_MAX)) {
            return fail(fault, GNP_ERR_PARAM_RANGE, i, ip, 0, 0);
        }
        if (beta >= alpha) {
            return fail(fault, GNP_ERR_FUZZY_ORDER, i, ip, 0, 0);
        }
    } else {
        int speed = s->param[GNP_PARAM_SPEED];
        if (s->function >= GNP_WHEELS) {
            return fail(fault, GNP_ERR_FUNCTION, i, ip, 0, 0);
        }
        if ((speed < -GNP_SPEED_MAX) || (speed > GNP_SPEED_MAX)) {
            return fail(fault, GNP_ERR_PARAM_RANGE, i, ip, 0, 0);
        }
        if (s->param[1] != 0) {
            return fail(fault, GNP_ERR_UNUSED_NONZERO, i, ip, 0, 0);
        }
    }
    for (q = 0; q < GNP_BRANCHES; q++) {
        if (q >= branches) {
            if (!branch_is_zero(&s->branch[q])) {
                return fail(fault, GNP_ERR_UNUSED_NONZERO, i, ip, q, 0);
            }
            continue;
        }
        for (r = 0; r < GNP_CONNECTIONS; r++) {
            uint8_t t = s->branch[q].target[r];
            if (t == 0u) {
                return fail(fault, GNP_ERR_CONNECTION_START, i, ip, q, r);
            }
            if (t >= gnp_rom_u16(&g->n_nodes)) {
                return fail(fault, GNP_ERR_CONNECTION_RANGE, i, ip, q, r);
            }
        }
    }
    return GNP_OK;
}

gnp_status_t gnp_genome_validate(const gnp_genome_t *g, gnp_fault_t *fault)
{
    gnp_node_t copy; /* a node read from program memory (gnp_rom.h) */
    unsigned i;
    unsigned ip;
    gnp_status_t st;

    if (g == NULL) {
        return fail(fault, GNP_ERR_NULL, 0, 0, 0, 0);
    }
    if (gnp_rom_u16(&g->format_version) != GNP_GENOME_FORMAT_VERSION) {
        return fail(fault, GNP_ERR_FORMAT_VERSION, 0, 0, 0, 0);
    }
    if ((gnp_rom_u8(&g->n_subnodes) != GNP_SUBNODES) || (gnp_rom_u8(&g->n_connections) != GNP_CONNECTIONS)) {
        return fail(fault, GNP_ERR_SHAPE, 0, 0, 0, 0);
    }
    if ((gnp_rom_u16(&g->n_nodes) < 2u) || (gnp_rom_u16(&g->n_nodes) > GNP_MAX_NODES)) {
        return fail(fault, GNP_ERR_NODE_COUNT, 0, 0, 0, 0);
    }
    st = check_start_node(g, fault);
    if (st != GNP_OK) {
        return st;
    }
    for (i = 1; i < gnp_rom_u16(&g->n_nodes); i++) {
        uint8_t kind = gnp_genome_node(g, i, &copy)->kind;
        if ((kind != (uint8_t)GNP_NODE_JUDGMENT) && (kind != (uint8_t)GNP_NODE_PROCESSING)) {
            return fail(fault, GNP_ERR_NODE_KIND, i, 0, 0, 0);
        }
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            st = check_subnode(g, i, ip, fault);
            if (st != GNP_OK) {
                return st;
            }
        }
    }
    if (fault != NULL) {
        fault->status = GNP_OK;
        fault->node = 0;
        fault->sub = 0;
        fault->branch = 0;
        fault->conn = 0;
    }
    return GNP_OK;
}

/* ---- checksum: CRC-32, reflected polynomial 0xEDB88320 --------------------
 * Four bits at a time from a 16-entry table (64 bytes of flash): about four
 * times faster than bit by bit, which the trainer feels (it checksums every
 * offspring) and a robot's boot check too. */
static uint32_t crc_byte(uint32_t crc_in, uint8_t byte)
{
    /* Entry n is the CRC register after shifting the nibble n through four
     * steps of the bitwise loop. */
    static const uint32_t crc_nibble[16] = {
        0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu, 0x76DC4190u, 0x6B6B51F4u,
        0x4DB26158u, 0x5005713Cu, 0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
        0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu,
    };
    uint32_t crc = crc_in ^ byte;
    crc = (crc >> 4) ^ crc_nibble[crc & 0xFu];
    return (crc >> 4) ^ crc_nibble[crc & 0xFu];
}

static uint32_t crc_u16(uint32_t crc, uint16_t v)
{
    return crc_byte(crc_byte(crc, (uint8_t)(v & 0xFFu)), (uint8_t)(v >> 8));
}

uint32_t gnp_genome_checksum(const gnp_genome_t *g)
{
    gnp_node_t copy; /* a node read from program memory (gnp_rom.h) */
    uint32_t crc = 0xFFFFFFFFu;
    uint16_t n_nodes = gnp_rom_u16(&g->n_nodes);
    unsigned n = (n_nodes > GNP_MAX_NODES) ? (unsigned)GNP_MAX_NODES : (unsigned)n_nodes;
    unsigned i;
    unsigned ip;
    unsigned q;
    unsigned r;

    crc = crc_u16(crc, gnp_rom_u16(&g->format_version));
    crc = crc_byte(crc, gnp_rom_u8(&g->n_subnodes));
    crc = crc_byte(crc, gnp_rom_u8(&g->n_connections));
    crc = crc_u16(crc, n_nodes);
    for (i = 0; i < n; i++) {
        const gnp_node_t *node = gnp_genome_node(g, i, &copy);
        crc = crc_byte(crc, node->kind);
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            const gnp_subnode_t *s = &node->sub[ip];
            crc = crc_byte(crc, s->function);
            crc = crc_u16(crc, (uint16_t)s->param[0]);
            crc = crc_u16(crc, (uint16_t)s->param[1]);
            crc = crc_u16(crc, (uint16_t)s->q);
            for (q = 0; q < GNP_BRANCHES; q++) {
                for (r = 0; r < GNP_CONNECTIONS; r++) {
                    crc = crc_byte(crc, s->branch[q].target[r]);
                    crc = crc_u16(crc, (uint16_t)s->branch[q].q[r]);
                }
            }
        }
    }
    return crc ^ 0xFFFFFFFFu;
}

gnp_status_t gnp_genome_verify(const gnp_genome_t *g, gnp_fault_t *fault)
{
    gnp_status_t st = gnp_genome_validate(g, fault);
    if (st != GNP_OK) {
        return st;
    }
    if (gnp_genome_checksum(g) != gnp_rom_u32(&g->checksum)) {
        return fail(fault, GNP_ERR_CHECKSUM, 0, 0, 0, 0);
    }
    return GNP_OK;
}
