/* io_genome.c - genome files as JSON (see io_genome.h, docs/genome-format.md).
 *
 * The genome schema only: parsing, typed getters and the config's printer
 * are io_json.h's.  Reading goes through cJSON's tree; the text is written
 * here field by field, because the layout is part of the format: one line
 * per start node and per sub node, so that a person can read a 61-node
 * genome and a diff of two genomes shows which nodes changed.  The same
 * fields as a cJSON tree (io_genome_to_cjson) are built directly, without
 * the text. */
#include "io/io_genome.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/io_file.h"
#include "io/io_json.h"
#include "io/io_name.h"

/* Seeds above 2^53 (IO_JSON_EXACT_INT_MAX) are written as decimal strings. */
#define SEED_EXACT_MAX ((uint64_t)1 << 53)

/* ---- metadata ----------------------------------------------------------- */

void io_genome_meta_init(io_genome_meta_t *meta)
{
    memset(meta, 0, sizeof *meta);
    snprintf(meta->name, sizeof meta->name, "genome");
    meta->fitness = NAN;
}

void io_genome_meta_free(io_genome_meta_t *meta)
{
    cJSON_Delete(meta->config);
    io_genome_meta_init(meta);
}

int io_genome_meta_copy(io_genome_meta_t *dst, const io_genome_meta_t *src, char *err,
                        size_t err_len)
{
    *dst = *src;
    dst->config = NULL;
    if (src->config != NULL) {
        dst->config = cJSON_Duplicate(src->config, 1);
        if (dst->config == NULL) {
            io_set_err(err, err_len, "out of memory copying the config");
            return -1;
        }
    }
    return 0;
}

int io_genome_meta_set_config_json(io_genome_meta_t *meta, const char *json, char *err,
                                   size_t err_len)
{
    const char *end = NULL;
    cJSON *c = cJSON_ParseWithOpts(json, &end, 1);
    if (c == NULL) {
        io_set_err(err, err_len, "config: not valid JSON at offset %ld",
                end != NULL ? (long)(end - json) : 0L);
        return -1;
    }
    if (!cJSON_IsObject(c)) {
        cJSON_Delete(c);
        io_set_err(err, err_len, "config: must be a JSON object");
        return -1;
    }
    cJSON_Delete(meta->config);
    meta->config = c;
    return 0;
}

int io_genome_meta_check(const io_genome_meta_t *meta, char *err, size_t err_len)
{
    const char *why = io_name_problem(meta->name, sizeof meta->name, 1);
    if (why != NULL) {
        io_set_err(err, err_len, "name \"%.*s\": %s (1..%d characters)", (int)(sizeof meta->name - 1),
                meta->name, why, IO_GENOME_NAME_MAX - 1);
        return -1;
    }
    why = io_name_problem(meta->case_name, sizeof meta->case_name, 0);
    if (why != NULL) {
        io_set_err(err, err_len, "case \"%.*s\": %s (0..%d characters)",
                (int)(sizeof meta->case_name - 1), meta->case_name, why, IO_GENOME_CASE_MAX - 1);
        return -1;
    }
    if (isinf(meta->fitness)) {
        io_set_err(err, err_len, "fitness is infinite (use NaN for \"not measured\")");
        return -1;
    }
    if (meta->config != NULL && !cJSON_IsObject(meta->config)) {
        io_set_err(err, err_len, "config must be a JSON object");
        return -1;
    }
    return 0;
}

/* ---- fault messages ------------------------------------------------------ */

static const char *kind_name(unsigned kind)
{
    switch (kind) {
    case GNP_NODE_START:
        return "start";
    case GNP_NODE_JUDGMENT:
        return "judgment";
    case GNP_NODE_PROCESSING:
        return "processing";
    default:
        return "unknown";
    }
}

/* The file's name of branch q of a sub node of this kind. */
static const char *branch_name(unsigned kind, unsigned q)
{
    if (kind == GNP_NODE_JUDGMENT) {
        return q == 0 ? "near" : "far";
    }
    return q == 0 ? "next" : "unused branch";
}

void io_genome_fault_text(const gnp_genome_t *g, const gnp_fault_t *f, char *out, size_t out_len)
{
    unsigned i = f->node, ip = f->sub, q = f->branch, r = f->conn;
    const gnp_node_t *node = (g != NULL && i < GNP_MAX_NODES) ? &g->node[i] : NULL;
    const gnp_subnode_t *s = node != NULL && ip < GNP_SUBNODES ? &node->sub[ip] : NULL;
    const char *bname = node != NULL ? branch_name(node->kind, q) : "branch";
    unsigned target = 0;

    if (s != NULL && q < GNP_BRANCHES && r < GNP_CONNECTIONS) {
        target = s->branch[q].target[r];
    }
    if (g == NULL || f->status == GNP_ERR_NULL) {
        snprintf(out, out_len, "%s", gnp_status_name(GNP_ERR_NULL));
        return;
    }
    if (node == NULL || s == NULL) {
        /* Not a record gnp_genome_validate() writes: its node or sub node
         * is beyond this build's arrays, so there is nothing to quote. */
        snprintf(out, out_len, "%s (node %u sub %u, beyond this build's %d x %d)",
                 gnp_status_name(f->status), i, ip, GNP_MAX_NODES, GNP_SUBNODES);
        return;
    }
    switch (f->status) {
    case GNP_ERR_FORMAT_VERSION:
        snprintf(out, out_len, "format_version %u, this build reads %d", g->format_version,
                 GNP_GENOME_FORMAT_VERSION);
        break;
    case GNP_ERR_SHAPE:
        snprintf(out, out_len, "subnodes %u / connections %u, this build has %d / %d",
                 g->n_subnodes, g->n_connections, GNP_SUBNODES, GNP_CONNECTIONS);
        break;
    case GNP_ERR_NODE_COUNT:
        snprintf(out, out_len, "n_nodes %u outside 2..%d (GNP_MAX_NODES of this build)",
                 g->n_nodes, GNP_MAX_NODES);
        break;
    case GNP_ERR_START_NODE:
        snprintf(out, out_len, "node 0: kind must be \"start\", not \"%s\"",
                 kind_name(node->kind));
        break;
    case GNP_ERR_NODE_KIND:
        snprintf(out, out_len, "node %u: kind \"%s\" not allowed here (only node 0 is the start node)",
                 i, kind_name(node->kind));
        break;
    case GNP_ERR_FUNCTION:
        if (node->kind == GNP_NODE_JUDGMENT) {
            snprintf(out, out_len, "node %u sub %u: sensor %u out of range 0..%d", i, ip,
                     s->function, GNP_SENSORS - 1);
        } else {
            snprintf(out, out_len, "node %u sub %u: wheel %u out of range 0..%d", i, ip,
                     s->function, GNP_WHEELS - 1);
        }
        break;
    case GNP_ERR_PARAM_RANGE:
        if (node->kind == GNP_NODE_JUDGMENT) {
            snprintf(out, out_len, "node %u sub %u: beta/alpha out of range 0..%d (beta %d, alpha %d)",
                     i, ip, GNP_SENSOR_MAX, s->param[GNP_PARAM_BETA], s->param[GNP_PARAM_ALPHA]);
        } else {
            snprintf(out, out_len, "node %u sub %u: speed %d out of range -%d..%d", i, ip,
                     s->param[GNP_PARAM_SPEED], GNP_SPEED_MAX, GNP_SPEED_MAX);
        }
        break;
    case GNP_ERR_FUZZY_ORDER:
        snprintf(out, out_len, "node %u sub %u: beta >= alpha (beta %d, alpha %d)", i, ip,
                 s->param[GNP_PARAM_BETA], s->param[GNP_PARAM_ALPHA]);
        break;
    case GNP_ERR_CONNECTION_RANGE:
        if (i == 0) {
            snprintf(out, out_len, "node 0: next %u beyond the last node (n_nodes %u)", target,
                     g->n_nodes);
        } else {
            snprintf(out, out_len, "node %u sub %u %s conn %u: target %u beyond the last node (n_nodes %u)",
                     i, ip, bname, r, target, g->n_nodes);
        }
        break;
    case GNP_ERR_CONNECTION_START:
        if (i == 0) {
            snprintf(out, out_len, "node 0: next is 0, the start node itself");
        } else {
            snprintf(out, out_len, "node %u sub %u %s conn %u: connection to the start node (to 0)",
                     i, ip, bname, r);
        }
        break;
    case GNP_ERR_UNUSED_NONZERO:
        snprintf(out, out_len, "node %u sub %u %s conn %u: unused slot is not zero", i, ip, bname,
                 r);
        break;
    case GNP_ERR_CHECKSUM:
        snprintf(out, out_len, "stored checksum 0x%08lx differs from the contents (0x%08lx)",
                 (unsigned long)g->checksum, (unsigned long)gnp_genome_checksum(g));
        break;
    default:
        snprintf(out, out_len, "node %u sub %u: %s", i, ip, gnp_status_name(f->status));
        break;
    }
}

/* ---- writing ------------------------------------------------------------- */

static void print_connections(io_strbuf_t *sb, const char *key, const gnp_branch_t *b)
{
    unsigned r;
    io_strbuf_printf(sb, "\"%s\": [", key);
    for (r = 0; r < GNP_CONNECTIONS; r++) {
        io_strbuf_printf(sb, "%s{\"to\": %u, \"q\": %d}", r == 0 ? "" : ", ", b->target[r], b->q[r]);
    }
    io_strbuf_puts(sb, "]");
}

static void print_node(io_strbuf_t *sb, const gnp_genome_t *g, unsigned i)
{
    const gnp_node_t *node = &g->node[i];
    unsigned ip;
    if (node->kind == GNP_NODE_START) {
        io_strbuf_printf(sb, "    {\"id\": %u, \"kind\": \"start\", \"next\": %u}", i,
                  node->sub[0].branch[0].target[0]);
        return;
    }
    io_strbuf_printf(sb, "    {\"id\": %u, \"kind\": \"%s\", \"sub\": [\n", i, kind_name(node->kind));
    for (ip = 0; ip < GNP_SUBNODES; ip++) {
        const gnp_subnode_t *s = &node->sub[ip];
        if (node->kind == GNP_NODE_JUDGMENT) {
            io_strbuf_printf(sb, "      {\"sensor\": %u, \"beta\": %d, \"alpha\": %d, \"q\": %d, ",
                      s->function, s->param[GNP_PARAM_BETA], s->param[GNP_PARAM_ALPHA], s->q);
            print_connections(sb, "near", &s->branch[0]);
            io_strbuf_puts(sb, ", ");
            print_connections(sb, "far", &s->branch[1]);
        } else {
            io_strbuf_printf(sb, "      {\"wheel\": \"%s\", \"speed\": %d, \"q\": %d, ",
                      s->function == GNP_WHEEL_RIGHT ? "right" : "left",
                      s->param[GNP_PARAM_SPEED], s->q);
            print_connections(sb, "next", &s->branch[0]);
        }
        io_strbuf_puts(sb, ip + 1 < GNP_SUBNODES ? "},\n" : "}\n");
    }
    io_strbuf_puts(sb, "    ]}");
}

const io_genome_meta_t *io_genome_writable(const gnp_genome_t *g, const io_genome_meta_t *meta,
                                           io_genome_meta_t *defaults, const char *done, char *err,
                                           size_t err_len)
{
    gnp_fault_t fault;
    char why[160];
    if (meta == NULL) {
        io_genome_meta_init(defaults);
        meta = defaults;
    }
    if (g == NULL) {
        io_set_err(err, err_len, "no genome");
        return NULL;
    }
    if (gnp_genome_validate(g, &fault) != GNP_OK) {
        io_genome_fault_text(g, &fault, why, sizeof why);
        io_set_err(err, err_len, "invalid genome, not %s: %s", done, why);
        return NULL;
    }
    if (io_genome_meta_check(meta, why, sizeof why) != 0) {
        io_set_err(err, err_len, "invalid metadata, not %s: %s", done, why);
        return NULL;
    }
    return meta;
}

char *io_genome_to_json(const gnp_genome_t *g, const io_genome_meta_t *meta_in, char *err,
                        size_t err_len)
{
    io_genome_meta_t defaults;
    const io_genome_meta_t *meta = io_genome_writable(g, meta_in, &defaults, "written", err, err_len);
    io_strbuf_t sb = {0};
    unsigned i;

    if (meta == NULL) {
        return NULL;
    }
    io_strbuf_puts(&sb, "{\n");
    io_strbuf_printf(&sb, "  \"format\": \"%s\",\n", IO_GENOME_FORMAT_NAME);
    io_strbuf_printf(&sb, "  \"format_version\": %d,\n", GNP_GENOME_FORMAT_VERSION);
    io_strbuf_printf(&sb, "  \"name\": \"%s\",\n", meta->name);
    io_strbuf_printf(&sb, "  \"case\": \"%s\",\n", meta->case_name);
    if (meta->seed <= SEED_EXACT_MAX) {
        io_strbuf_printf(&sb, "  \"seed\": %llu,\n", (unsigned long long)meta->seed);
    } else {
        io_strbuf_printf(&sb, "  \"seed\": \"%llu\",\n", (unsigned long long)meta->seed);
    }
    io_strbuf_printf(&sb, "  \"generation\": %lu,\n", (unsigned long)meta->generation);
    io_strbuf_puts(&sb, "  \"fitness\": ");
    io_json_put_number(&sb, meta->fitness);
    io_strbuf_puts(&sb, ",\n  \"config\": ");
    if (meta->config == NULL) {
        io_strbuf_puts(&sb, "{}");
    } else {
        io_json_put_value(&sb, meta->config, 2, 12);
    }
    io_strbuf_puts(&sb, ",\n");
    io_strbuf_printf(&sb, "  \"subnodes\": %d,\n", GNP_SUBNODES);
    io_strbuf_printf(&sb, "  \"connections\": %d,\n", GNP_CONNECTIONS);
    io_strbuf_printf(&sb, "  \"q_scale\": %d,\n", GNP_Q12_ONE);
    io_strbuf_printf(&sb, "  \"n_nodes\": %u,\n", g->n_nodes);
    io_strbuf_printf(&sb, "  \"checksum\": \"0x%08lx\",\n", (unsigned long)gnp_genome_checksum(g));
    io_strbuf_puts(&sb, "  \"nodes\": [\n");
    for (i = 0; i < g->n_nodes; i++) {
        print_node(&sb, g, i);
        io_strbuf_puts(&sb, i + 1 < g->n_nodes ? ",\n" : "\n");
    }
    io_strbuf_puts(&sb, "  ]\n}\n");
    if (sb.oom) {
        free(sb.buf);
        io_set_err(err, err_len, "out of memory");
        return NULL;
    }
    return sb.buf;
}

int io_genome_save(const char *path, const gnp_genome_t *g, const io_genome_meta_t *meta,
                   char *err, size_t err_len)
{
    char why[256];
    char *text = io_genome_to_json(g, meta, why, sizeof why);
    int rc;
    if (text == NULL) {
        io_set_err(err, err_len, "%s: %s", path, why);
        return -1;
    }
    rc = io_file_write_atomic(path, text, strlen(text), err, err_len);
    free(text);
    return rc;
}

/* ---- the same as a cJSON tree ---------------------------------------------- */

/* obj[key] = item (or, key NULL, append item to the array obj).  false,
 * with item freed, when either is NULL (an earlier allocation failed) or
 * this one fails: callers chain ok = put(...) && ok and check once. */
static bool put(cJSON *obj, const char *key, cJSON *item)
{
    bool ok = obj != NULL && item != NULL &&
              (key != NULL ? cJSON_AddItemToObject(obj, key, item) : cJSON_AddItemToArray(obj, item));
    if (!ok) {
        cJSON_Delete(item);
    }
    return ok;
}

static cJSON *connections_cjson(const gnp_branch_t *b)
{
    cJSON *arr = cJSON_CreateArray();
    bool ok = arr != NULL;
    unsigned r;
    for (r = 0; r < GNP_CONNECTIONS; r++) {
        cJSON *conn = cJSON_CreateObject();
        ok = put(conn, "to", cJSON_CreateNumber(b->target[r])) && ok;
        ok = put(conn, "q", cJSON_CreateNumber(b->q[r])) && ok;
        ok = put(arr, NULL, conn) && ok;
    }
    if (!ok) {
        cJSON_Delete(arr);
        return NULL;
    }
    return arr;
}

/* The members print_node() writes, in its order. */
static cJSON *subnode_cjson(const gnp_node_t *node, const gnp_subnode_t *s)
{
    cJSON *o = cJSON_CreateObject();
    bool ok = o != NULL;
    if (node->kind == GNP_NODE_JUDGMENT) {
        ok = put(o, "sensor", cJSON_CreateNumber(s->function)) && ok;
        ok = put(o, "beta", cJSON_CreateNumber(s->param[GNP_PARAM_BETA])) && ok;
        ok = put(o, "alpha", cJSON_CreateNumber(s->param[GNP_PARAM_ALPHA])) && ok;
        ok = put(o, "q", cJSON_CreateNumber(s->q)) && ok;
        ok = put(o, "near", connections_cjson(&s->branch[0])) && ok;
        ok = put(o, "far", connections_cjson(&s->branch[1])) && ok;
    } else {
        ok = put(o, "wheel", cJSON_CreateString(s->function == GNP_WHEEL_RIGHT ? "right" : "left")) && ok;
        ok = put(o, "speed", cJSON_CreateNumber(s->param[GNP_PARAM_SPEED])) && ok;
        ok = put(o, "q", cJSON_CreateNumber(s->q)) && ok;
        ok = put(o, "next", connections_cjson(&s->branch[0])) && ok;
    }
    if (!ok) {
        cJSON_Delete(o);
        return NULL;
    }
    return o;
}

static cJSON *node_cjson(const gnp_genome_t *g, unsigned i)
{
    const gnp_node_t *node = &g->node[i];
    cJSON *o = cJSON_CreateObject();
    bool ok = put(o, "id", cJSON_CreateNumber(i));
    ok = put(o, "kind", cJSON_CreateString(kind_name(node->kind))) && ok;
    if (node->kind == GNP_NODE_START) {
        ok = put(o, "next", cJSON_CreateNumber(node->sub[0].branch[0].target[0])) && ok;
    } else {
        cJSON *subs = cJSON_CreateArray();
        unsigned ip;
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            ok = put(subs, NULL, subnode_cjson(node, &node->sub[ip])) && ok;
        }
        ok = put(o, "sub", subs) && ok;
    }
    if (!ok) {
        cJSON_Delete(o);
        return NULL;
    }
    return o;
}

/* The tree that parsing io_genome_to_json()'s text gives, member for
 * member (tests/test_io_genome.c compares the two). */
struct cJSON *io_genome_to_cjson(const gnp_genome_t *g, const io_genome_meta_t *meta_in, char *err,
                                 size_t err_len)
{
    io_genome_meta_t defaults;
    const io_genome_meta_t *meta = io_genome_writable(g, meta_in, &defaults, "written", err, err_len);
    cJSON *root, *nodes;
    char text[32];
    bool ok;
    unsigned i;

    if (meta == NULL) {
        return NULL;
    }
    root = cJSON_CreateObject();
    ok = put(root, "format", cJSON_CreateString(IO_GENOME_FORMAT_NAME));
    ok = put(root, "format_version", cJSON_CreateNumber(GNP_GENOME_FORMAT_VERSION)) && ok;
    ok = put(root, "name", cJSON_CreateString(meta->name)) && ok;
    ok = put(root, "case", cJSON_CreateString(meta->case_name)) && ok;
    if (meta->seed <= SEED_EXACT_MAX) {
        ok = put(root, "seed", cJSON_CreateNumber((double)meta->seed)) && ok;
    } else {
        snprintf(text, sizeof text, "%llu", (unsigned long long)meta->seed);
        ok = put(root, "seed", cJSON_CreateString(text)) && ok;
    }
    ok = put(root, "generation", cJSON_CreateNumber(meta->generation)) && ok;
    ok = put(root, "fitness", isfinite(meta->fitness) ? cJSON_CreateNumber(meta->fitness) : cJSON_CreateNull()) &&
         ok;
    ok = put(root, "config",
             meta->config != NULL ? cJSON_Duplicate(meta->config, 1) : cJSON_CreateObject()) && ok;
    ok = put(root, "subnodes", cJSON_CreateNumber(GNP_SUBNODES)) && ok;
    ok = put(root, "connections", cJSON_CreateNumber(GNP_CONNECTIONS)) && ok;
    ok = put(root, "q_scale", cJSON_CreateNumber(GNP_Q12_ONE)) && ok;
    ok = put(root, "n_nodes", cJSON_CreateNumber(g->n_nodes)) && ok;
    snprintf(text, sizeof text, "0x%08lx", (unsigned long)gnp_genome_checksum(g));
    ok = put(root, "checksum", cJSON_CreateString(text)) && ok;
    nodes = cJSON_CreateArray();
    for (i = 0; i < g->n_nodes; i++) {
        ok = put(nodes, NULL, node_cjson(g, i)) && ok;
    }
    ok = put(root, "nodes", nodes) && ok;
    if (!ok) {
        cJSON_Delete(root);
        io_set_err(err, err_len, "out of memory");
        return NULL;
    }
    return root;
}

/* ---- reading ------------------------------------------------------------- */

static int parse_connections(const io_json_ctx_t *c, const char *where, const cJSON *sub,
                             const char *key, gnp_branch_t *b)
{
    static const char *const keys[] = {"to", "q"};
    const cJSON *arr = io_json_array(c, where, sub, key, GNP_CONNECTIONS, "connections",
                                 "GNP_CONNECTIONS");
    const cJSON *conn;
    unsigned r = 0;
    if (arr == NULL) {
        return -1;
    }
    cJSON_ArrayForEach(conn, arr)
    {
        char here[96];
        snprintf(here, sizeof here, "%s %s conn %u", where, key, r);
        if (io_json_need_object(c, here, conn) != 0 || io_json_check_keys(c, here, conn, keys, 2) != 0 ||
            io_json_u8(c, here, conn, "to", &b->target[r]) != 0 ||
            io_json_i16(c, here, conn, "q", &b->q[r]) != 0) {
            return -1;
        }
        r++;
    }
    return 0;
}

static int parse_subnode(const io_json_ctx_t *c, const char *where, const cJSON *sub, uint8_t kind,
                         gnp_subnode_t *s)
{
    static const char *const jkeys[] = {"sensor", "beta", "alpha", "q", "near", "far"};
    static const char *const pkeys[] = {"wheel", "speed", "q", "next"};

    if (io_json_need_object(c, where, sub) != 0) {
        return -1;
    }
    if (kind == GNP_NODE_JUDGMENT) {
        if (io_json_check_keys(c, where, sub, jkeys, 6) != 0 ||
            io_json_u8(c, where, sub, "sensor", &s->function) != 0 ||
            io_json_i16(c, where, sub, "beta", &s->param[GNP_PARAM_BETA]) != 0 ||
            io_json_i16(c, where, sub, "alpha", &s->param[GNP_PARAM_ALPHA]) != 0 ||
            io_json_i16(c, where, sub, "q", &s->q) != 0 ||
            parse_connections(c, where, sub, "near", &s->branch[0]) != 0 ||
            parse_connections(c, where, sub, "far", &s->branch[1]) != 0) {
            return -1;
        }
    } else {
        const char *wheel;
        if (io_json_check_keys(c, where, sub, pkeys, 4) != 0) {
            return -1;
        }
        wheel = io_json_string(c, where, sub, "wheel");
        if (wheel == NULL) {
            return -1;
        }
        if (strcmp(wheel, "right") == 0) {
            s->function = GNP_WHEEL_RIGHT;
        } else if (strcmp(wheel, "left") == 0) {
            s->function = GNP_WHEEL_LEFT;
        } else {
            return io_json_fail(c, where, "\"wheel\" must be \"right\" or \"left\", not \"%.20s\"", wheel);
        }
        if (io_json_i16(c, where, sub, "speed", &s->param[GNP_PARAM_SPEED]) != 0 ||
            io_json_i16(c, where, sub, "q", &s->q) != 0 ||
            parse_connections(c, where, sub, "next", &s->branch[0]) != 0) {
            return -1;
        }
    }
    return 0;
}

static int parse_node(const io_json_ctx_t *c, const cJSON *jn, unsigned i, gnp_node_t *node)
{
    static const char *const start_keys[] = {"id", "kind", "next"};
    static const char *const keys[] = {"id", "kind", "sub"};
    char where[32];
    const char *kind;
    double id;

    snprintf(where, sizeof where, "node %u", i);
    if (io_json_need_object(c, where, jn) != 0 || io_json_int(c, where, jn, "id", 0, 65535, &id) != 0) {
        return -1;
    }
    if (id != (double)i) {
        return io_json_fail(c, where, "\"id\" is %.0f: nodes must be listed in order, this is node %u", id,
                    i);
    }
    kind = io_json_string(c, where, jn, "kind");
    if (kind == NULL) {
        return -1;
    }
    if (strcmp(kind, "start") == 0) {
        node->kind = GNP_NODE_START;
        return io_json_check_keys(c, where, jn, start_keys, 3) != 0 ||
                       io_json_u8(c, where, jn, "next", &node->sub[0].branch[0].target[0]) != 0
                   ? -1
                   : 0;
    }
    if (strcmp(kind, "judgment") == 0) {
        node->kind = GNP_NODE_JUDGMENT;
    } else if (strcmp(kind, "processing") == 0) {
        node->kind = GNP_NODE_PROCESSING;
    } else {
        return io_json_fail(c, where, "unknown kind \"%.20s\" (start, judgment or processing)", kind);
    }
    if (io_json_check_keys(c, where, jn, keys, 3) != 0) {
        return -1;
    }
    {
        const cJSON *subs =
            io_json_array(c, where, jn, "sub", GNP_SUBNODES, "sub nodes", "GNP_SUBNODES");
        const cJSON *sub;
        unsigned ip = 0;
        if (subs == NULL) {
            return -1;
        }
        cJSON_ArrayForEach(sub, subs)
        {
            char here[48];
            snprintf(here, sizeof here, "node %u sub %u", i, ip);
            if (parse_subnode(c, here, sub, node->kind, &node->sub[ip]) != 0) {
                return -1;
            }
            ip++;
        }
    }
    return 0;
}

/* Exactly as io_genome writes it and docs/genome-format.md defines it:
 * "0x" and 8 lowercase hex digits.  One spelling, so a checksum line can be
 * compared, grepped and diffed as text. */
static int parse_checksum(const io_json_ctx_t *c, const cJSON *v, uint32_t *out)
{
    const char *s = cJSON_IsString(v) ? v->valuestring : NULL;
    uint32_t x = 0;
    size_t k;
    if (s == NULL || strncmp(s, "0x", 2) != 0 || strlen(s) != 10) {
        return io_json_fail(c, "checksum", "must be a string \"0x\" and 8 lowercase hex digits");
    }
    for (k = 2; k < 10; k++) {
        char h = s[k];
        unsigned d;
        if (h >= '0' && h <= '9') {
            d = (unsigned)(h - '0');
        } else if (h >= 'a' && h <= 'f') {
            d = (unsigned)(h - 'a') + 10u;
        } else {
            return io_json_fail(c, "checksum", "must be a string \"0x\" and 8 lowercase hex digits");
        }
        x = (x << 4) | d;
    }
    *out = x;
    return 0;
}

static int parse_seed(const io_json_ctx_t *c, const cJSON *root, uint64_t *out)
{
    const cJSON *v = io_json_field(c, "", root, "seed");
    if (v == NULL) {
        return -1;
    }
    if (cJSON_IsString(v) && v->valuestring != NULL) {
        /* Large seeds: decimal digits only, no sign, no overflow. */
        const char *s = v->valuestring;
        uint64_t x = 0;
        if (*s == '\0' || strlen(s) > 20) {
            return io_json_fail(c, "", "\"seed\" string must be 1..20 decimal digits");
        }
        for (; *s != '\0'; s++) {
            unsigned d = (unsigned)(*s - '0');
            if (*s < '0' || *s > '9' || x > (UINT64_MAX - d) / 10u) {
                return io_json_fail(c, "", "\"seed\" string must be a decimal integer below 2^64");
            }
            x = x * 10u + d;
        }
        *out = x;
        return 0;
    }
    {
        double d;
        if (io_json_int(c, "", root, "seed", 0, IO_JSON_EXACT_INT_MAX, &d) != 0) {
            return -1;
        }
        *out = (uint64_t)d;
    }
    return 0;
}

static int parse_meta(const io_json_ctx_t *c, const cJSON *root, io_genome_meta_t *meta)
{
    const char *s;
    const cJSON *v;
    double d;
    char why[160];

    s = io_json_string(c, "", root, "name");
    if (s == NULL) {
        return -1;
    }
    if (strlen(s) >= sizeof meta->name) {
        return io_json_fail(c, "", "\"name\" longer than %d characters", IO_GENOME_NAME_MAX - 1);
    }
    memcpy(meta->name, s, strlen(s) + 1); /* fits: checked above */
    s = io_json_string(c, "", root, "case");
    if (s == NULL) {
        return -1;
    }
    if (strlen(s) >= sizeof meta->case_name) {
        return io_json_fail(c, "", "\"case\" longer than %d characters", IO_GENOME_CASE_MAX - 1);
    }
    memcpy(meta->case_name, s, strlen(s) + 1); /* fits: checked above */
    if (parse_seed(c, root, &meta->seed) != 0 ||
        io_json_int(c, "", root, "generation", 0, UINT32_MAX, &d) != 0) {
        return -1;
    }
    meta->generation = (uint32_t)d;
    v = io_json_field(c, "", root, "fitness");
    if (v == NULL) {
        return -1;
    }
    if (cJSON_IsNull(v)) {
        meta->fitness = NAN;
    } else if (cJSON_IsNumber(v) && isfinite(v->valuedouble)) {
        meta->fitness = v->valuedouble;
    } else {
        return io_json_fail(c, "", "\"fitness\" must be a number or null, not %s", io_json_type_name(v));
    }
    v = io_json_field(c, "", root, "config");
    if (v == NULL) {
        return -1;
    }
    if (!cJSON_IsObject(v)) {
        return io_json_fail(c, "", "\"config\" must be an object, not %s", io_json_type_name(v));
    }
    meta->config = cJSON_Duplicate(v, 1);
    if (meta->config == NULL) {
        return io_json_fail(c, "", "out of memory");
    }
    if (io_genome_meta_check(meta, why, sizeof why) != 0) {
        return io_json_fail(c, "", "%s", why);
    }
    return 0;
}

/* Everything but the metadata: shape, nodes, validate(), checksum. */
static int parse_genome(const io_json_ctx_t *c, const cJSON *root, gnp_genome_t *g)
{
    const cJSON *nodes, *jn, *v;
    gnp_fault_t fault;
    double d;
    unsigned i = 0;
    int size;

    if (io_json_int(c, "", root, "subnodes", 0, 255, &d) != 0) {
        return -1;
    }
    if (d != GNP_SUBNODES) {
        return io_json_fail(c, "", "\"subnodes\" is %.0f, this build has GNP_SUBNODES = %d", d,
                    GNP_SUBNODES);
    }
    if (io_json_int(c, "", root, "connections", 0, 255, &d) != 0) {
        return -1;
    }
    if (d != GNP_CONNECTIONS) {
        return io_json_fail(c, "", "\"connections\" is %.0f, this build has GNP_CONNECTIONS = %d", d,
                    GNP_CONNECTIONS);
    }
    if (io_json_int(c, "", root, "q_scale", 0, 1e9, &d) != 0) {
        return -1;
    }
    if (d != GNP_Q12_ONE) {
        return io_json_fail(c, "", "\"q_scale\" is %.0f: Q values are Q3.12 raw integers, q_scale %d",
                    d, GNP_Q12_ONE);
    }
    if (io_json_int(c, "", root, "n_nodes", 0, 65535, &d) != 0) {
        return -1;
    }
    if (d < 2 || d > GNP_MAX_NODES) {
        return io_json_fail(c, "", "\"n_nodes\" = %.0f outside 2..%d (GNP_MAX_NODES of this build)", d,
                    GNP_MAX_NODES);
    }
    g->format_version = GNP_GENOME_FORMAT_VERSION;
    g->n_subnodes = GNP_SUBNODES;
    g->n_connections = GNP_CONNECTIONS;
    g->n_nodes = (uint16_t)d;

    nodes = io_json_field(c, "", root, "nodes");
    if (nodes == NULL) {
        return -1;
    }
    if (!cJSON_IsArray(nodes)) {
        return io_json_fail(c, "", "\"nodes\" must be an array, not %s", io_json_type_name(nodes));
    }
    size = cJSON_GetArraySize(nodes);
    if (size != (int)g->n_nodes) {
        return io_json_fail(c, "", "\"nodes\" has %d entries but \"n_nodes\" is %u", size, g->n_nodes);
    }
    cJSON_ArrayForEach(jn, nodes)
    {
        if (parse_node(c, jn, i, &g->node[i]) != 0) {
            return -1;
        }
        i++;
    }
    if (gnp_genome_validate(g, &fault) != GNP_OK) {
        char why[200];
        io_genome_fault_text(g, &fault, why, sizeof why);
        return io_json_fail(c, "", "%s", why);
    }
    g->checksum = gnp_genome_checksum(g);
    v = cJSON_GetObjectItemCaseSensitive(root, "checksum");
    if (v != NULL) {
        uint32_t stored = 0;
        if (parse_checksum(c, v, &stored) != 0) {
            return -1;
        }
        if (stored != g->checksum) {
            return io_json_fail(c, "checksum",
                        "0x%08lx in the file, but the contents give 0x%08lx (changed by hand? "
                        "delete the \"checksum\" field to accept the change)",
                        (unsigned long)stored, (unsigned long)g->checksum);
        }
    }
    return 0;
}

int io_genome_from_cjson(const struct cJSON *root, const char *source, gnp_genome_t *g,
                         io_genome_meta_t *meta, char *err, size_t err_len)
{
    static const char *const keys[] = {"format",   "format_version", "name",    "case",
                                       "seed",     "generation",     "fitness", "config",
                                       "subnodes", "connections",    "q_scale", "n_nodes",
                                       "checksum", "nodes"};
    io_json_ctx_t c = {source != NULL ? source : "genome", err, err_len};
    io_genome_meta_t m;
    const char *format;
    double version;

    memset(g, 0, sizeof *g);
    io_genome_meta_init(&m);
    if (meta != NULL) {
        io_genome_meta_free(meta);
    }
    if (root == NULL || !cJSON_IsObject(root)) {
        return io_json_fail(&c, "", "not a genome file (the document is not a JSON object)");
    }
    /* Format and version first, so that a file of another version is
     * reported as such rather than by its first unfamiliar field. */
    format = io_json_string(&c, "", root, "format");
    if (format == NULL) {
        return -1;
    }
    if (strcmp(format, IO_GENOME_FORMAT_NAME) != 0) {
        return io_json_fail(&c, "", "\"format\" is \"%.40s\", not \"%s\"", format, IO_GENOME_FORMAT_NAME);
    }
    if (io_json_int(&c, "", root, "format_version", 0, 65535, &version) != 0) {
        return -1;
    }
    if (version != GNP_GENOME_FORMAT_VERSION) {
        return io_json_fail(&c, "", "format_version %.0f, but this build reads version %d only", version,
                    GNP_GENOME_FORMAT_VERSION);
    }
    if (io_json_check_keys(&c, "", root, keys, sizeof keys / sizeof keys[0]) != 0 ||
        parse_meta(&c, root, &m) != 0 || parse_genome(&c, root, g) != 0) {
        io_genome_meta_free(&m);
        memset(g, 0, sizeof *g);
        return -1;
    }
    if (meta != NULL) {
        *meta = m;
    } else {
        io_genome_meta_free(&m);
    }
    return 0;
}

int io_genome_from_json(const char *text, size_t len, const char *source, gnp_genome_t *g,
                        io_genome_meta_t *meta, char *err, size_t err_len)
{
    const char *src = source != NULL ? source : "genome";
    cJSON *root;
    int rc;

    memset(g, 0, sizeof *g);
    if (meta != NULL) {
        io_genome_meta_free(meta);
    }
    root = io_json_parse(text, len, src, "a genome", err, err_len);
    if (root == NULL) {
        return -1;
    }
    rc = io_genome_from_cjson(root, src, g, meta, err, err_len);
    cJSON_Delete(root);
    return rc;
}

int io_genome_load(const char *path, gnp_genome_t *g, io_genome_meta_t *meta, char *err,
                   size_t err_len)
{
    char *text;
    size_t len;
    int rc;
    memset(g, 0, sizeof *g);
    if (meta != NULL) {
        io_genome_meta_free(meta);
    }
    if (io_file_read(path, IO_GENOME_MAX_FILE_BYTES, &text, &len, err, err_len) != 0) {
        return -1;
    }
    rc = io_genome_from_json(text, len, path, g, meta, err, err_len);
    free(text);
    return rc;
}
