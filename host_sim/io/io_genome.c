/* io_genome.c - genome files as JSON (see io_genome.h, docs/genome-format.md).
 *
 * Reading goes through cJSON's tree; writing is done here by hand, field by
 * field, because the layout is part of the format: one line per start node
 * and per sub node, so that a person can read a 61-node genome and a diff of
 * two genomes shows which nodes changed.  The config object is printed by a
 * small generic printer (print_json_value) with the same "inline when it fits"
 * rule, so any config prints the same way every time. */
#include "io/io_genome.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/io_file.h"

/* 2^53: the largest range of integers a double (cJSON's number) holds
 * exactly.  Seeds above it are written as decimal strings. */
#define EXACT_INT_MAX 9007199254740992.0

/* Width under which a config object or array is printed on one line. */
#define INLINE_WIDTH 96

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

static bool name_char_ok(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           c == '_' || c == '-';
}

/* NULL if s is a valid name of 1..max-1 (or 0.. if allow_empty) characters,
 * else why not. */
static const char *name_problem(const char *s, size_t max, bool allow_empty)
{
    size_t n = strnlen(s, max);
    size_t k;
    if (n >= max) {
        return "too long";
    }
    if (n == 0 && !allow_empty) {
        return "empty";
    }
    for (k = 0; k < n; k++) {
        if (!name_char_ok(s[k])) {
            return "may only hold letters, digits, '_' and '-'";
        }
    }
    return NULL;
}

int io_genome_meta_check(const io_genome_meta_t *meta, char *err, size_t err_len)
{
    const char *why = name_problem(meta->name, sizeof meta->name, false);
    if (why != NULL) {
        io_set_err(err, err_len, "name \"%.*s\": %s (1..%d characters)", (int)(sizeof meta->name - 1),
                meta->name, why, IO_GENOME_NAME_MAX - 1);
        return -1;
    }
    why = name_problem(meta->case_name, sizeof meta->case_name, true);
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

static void sb_indent(io_strbuf_t *sb, int n)
{
    static const char spaces[] = "                                ";
    while (n > 0) {
        int k = n < 32 ? n : 32;
        io_strbuf_putn(sb, spaces, (size_t)k);
        n -= k;
    }
}

/* JSON string: quotes, backslashes and control characters escaped, other
 * bytes (UTF-8 included) as they are. */
static void sb_json_string(io_strbuf_t *sb, const char *s)
{
    io_strbuf_putn(sb, "\"", 1);
    for (; *s != '\0'; s++) {
        unsigned char c = (unsigned char)*s;
        switch (c) {
        case '"':
            io_strbuf_puts(sb, "\\\"");
            break;
        case '\\':
            io_strbuf_puts(sb, "\\\\");
            break;
        case '\n':
            io_strbuf_puts(sb, "\\n");
            break;
        case '\t':
            io_strbuf_puts(sb, "\\t");
            break;
        case '\r':
            io_strbuf_puts(sb, "\\r");
            break;
        default:
            if (c < 0x20) {
                io_strbuf_printf(sb, "\\u%04x", c);
            } else {
                io_strbuf_putn(sb, s, 1);
            }
            break;
        }
    }
    io_strbuf_putn(sb, "\"", 1);
}

/* The shortest decimal form that reads back as the same double; integers
 * without a fraction.  Non-finite values have no JSON form: null. */
static void sb_json_number(io_strbuf_t *sb, double v)
{
    char tmp[40];
    int prec;
    if (!isfinite(v)) {
        io_strbuf_puts(sb, "null");
        return;
    }
    if (v == floor(v) && fabs(v) < 1e15) {
        snprintf(tmp, sizeof tmp, "%.0f", v);
        io_strbuf_puts(sb, tmp);
        return;
    }
    for (prec = 15; prec < 17; prec++) {
        snprintf(tmp, sizeof tmp, "%.*g", prec, v);
        if (strtod(tmp, NULL) == v) {
            break;
        }
    }
    if (prec == 17) {
        snprintf(tmp, sizeof tmp, "%.17g", v);
    }
    io_strbuf_puts(sb, tmp);
}

static void print_json_inline(io_strbuf_t *sb, const cJSON *v, size_t limit);

static void print_json_children_inline(io_strbuf_t *sb, const cJSON *v, size_t limit)
{
    const cJSON *c;
    bool obj = cJSON_IsObject(v);
    io_strbuf_puts(sb, obj ? "{" : "[");
    for (c = v->child; c != NULL && sb->len <= limit; c = c->next) {
        if (c != v->child) {
            io_strbuf_puts(sb, ", ");
        }
        if (obj) {
            sb_json_string(sb, c->string != NULL ? c->string : "");
            io_strbuf_puts(sb, ": ");
        }
        print_json_inline(sb, c, limit);
    }
    io_strbuf_puts(sb, obj ? "}" : "]");
}

/* v on one line.  Stops early (output incomplete) once sb->len > limit: the
 * caller only wants to know whether it fits. */
static void print_json_inline(io_strbuf_t *sb, const cJSON *v, size_t limit)
{
    if (cJSON_IsObject(v) || cJSON_IsArray(v)) {
        print_json_children_inline(sb, v, limit);
    } else if (cJSON_IsString(v)) {
        sb_json_string(sb, v->valuestring != NULL ? v->valuestring : "");
    } else if (cJSON_IsNumber(v)) {
        sb_json_number(sb, v->valuedouble);
    } else if (cJSON_IsTrue(v)) {
        io_strbuf_puts(sb, "true");
    } else if (cJSON_IsFalse(v)) {
        io_strbuf_puts(sb, "false");
    } else {
        io_strbuf_puts(sb, "null"); /* null, and cJSON_Raw / invalid items, which a parse never makes */
    }
}

/* v at column col with the given indent: on one line if that fits in
 * INLINE_WIDTH columns, else one member per line. */
static void print_json_value(io_strbuf_t *sb, const cJSON *v, int indent, int col)
{
    const cJSON *c;
    bool obj = cJSON_IsObject(v);
    io_strbuf_t one = {0};

    print_json_inline(&one, v, INLINE_WIDTH);
    if (one.oom) {
        sb->oom = true;
        free(one.buf);
        return;
    }
    if ((!obj && !cJSON_IsArray(v)) || v->child == NULL || (size_t)col + one.len <= INLINE_WIDTH) {
        if (one.len > 0) {
            io_strbuf_putn(sb, one.buf, one.len);
        }
        free(one.buf);
        return;
    }
    free(one.buf);
    io_strbuf_puts(sb, obj ? "{\n" : "[\n");
    for (c = v->child; c != NULL; c = c->next) {
        size_t start = sb->len;
        sb_indent(sb, indent + 2);
        if (obj) {
            sb_json_string(sb, c->string != NULL ? c->string : "");
            io_strbuf_puts(sb, ": ");
        }
        print_json_value(sb, c, indent + 2, (int)(sb->len - start));
        io_strbuf_puts(sb, c->next != NULL ? ",\n" : "\n");
    }
    sb_indent(sb, indent);
    io_strbuf_puts(sb, obj ? "}" : "]");
}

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

char *io_genome_to_json(const gnp_genome_t *g, const io_genome_meta_t *meta_in, char *err,
                        size_t err_len)
{
    io_genome_meta_t defaults;
    const io_genome_meta_t *meta = meta_in;
    gnp_fault_t fault;
    char why[160];
    io_strbuf_t sb = {0};
    unsigned i;

    if (meta == NULL) {
        io_genome_meta_init(&defaults);
        meta = &defaults;
    }
    if (g == NULL || gnp_genome_validate(g, &fault) != GNP_OK) {
        if (g == NULL) {
            io_set_err(err, err_len, "no genome");
        } else {
            io_genome_fault_text(g, &fault, why, sizeof why);
            io_set_err(err, err_len, "invalid genome, not written: %s", why);
        }
        return NULL;
    }
    if (io_genome_meta_check(meta, why, sizeof why) != 0) {
        io_set_err(err, err_len, "invalid metadata, not written: %s", why);
        return NULL;
    }

    io_strbuf_puts(&sb, "{\n");
    io_strbuf_printf(&sb, "  \"format\": \"%s\",\n", IO_GENOME_FORMAT_NAME);
    io_strbuf_printf(&sb, "  \"format_version\": %d,\n", GNP_GENOME_FORMAT_VERSION);
    io_strbuf_printf(&sb, "  \"name\": \"%s\",\n", meta->name);
    io_strbuf_printf(&sb, "  \"case\": \"%s\",\n", meta->case_name);
    if (meta->seed <= ((uint64_t)1 << 53)) {
        io_strbuf_printf(&sb, "  \"seed\": %llu,\n", (unsigned long long)meta->seed);
    } else {
        io_strbuf_printf(&sb, "  \"seed\": \"%llu\",\n", (unsigned long long)meta->seed);
    }
    io_strbuf_printf(&sb, "  \"generation\": %lu,\n", (unsigned long)meta->generation);
    io_strbuf_puts(&sb, "  \"fitness\": ");
    sb_json_number(&sb, meta->fitness);
    io_strbuf_puts(&sb, ",\n  \"config\": ");
    if (meta->config == NULL) {
        io_strbuf_puts(&sb, "{}");
    } else {
        print_json_value(&sb, meta->config, 2, 12);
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

struct cJSON *io_genome_to_cjson(const gnp_genome_t *g, const io_genome_meta_t *meta, char *err,
                                 size_t err_len)
{
    char *text = io_genome_to_json(g, meta, err, err_len);
    cJSON *root;
    if (text == NULL) {
        return NULL;
    }
    root = cJSON_Parse(text);
    free(text);
    if (root == NULL) {
        io_set_err(err, err_len, "out of memory");
    }
    return root;
}

/* ---- reading ------------------------------------------------------------- */

typedef struct {
    const char *source; /* file name or label, first in every message */
    char *err;
    size_t err_len;
} ctx_t;

/* "<source>: <where>: <message>" (where may be empty). */
static int perr(const ctx_t *c, const char *where, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int perr(const ctx_t *c, const char *where, const char *fmt, ...)
{
    char msg[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    if (where[0] != '\0') {
        io_set_err(c->err, c->err_len, "%s: %s: %s", c->source, where, msg);
    } else {
        io_set_err(c->err, c->err_len, "%s: %s", c->source, msg);
    }
    return -1;
}

static const char *type_name(const cJSON *v)
{
    if (cJSON_IsNumber(v)) {
        return "a number";
    }
    if (cJSON_IsString(v)) {
        return "a string";
    }
    if (cJSON_IsObject(v)) {
        return "an object";
    }
    if (cJSON_IsArray(v)) {
        return "an array";
    }
    if (cJSON_IsBool(v)) {
        return "a boolean";
    }
    if (cJSON_IsNull(v)) {
        return "null";
    }
    return "an invalid value";
}

/* Every member of obj must be one of the allowed keys, each at most once:
 * a misspelt field is an error, not silently ignored. */
static int check_keys(const ctx_t *c, const char *where, const cJSON *obj,
                      const char *const *allowed, size_t n_allowed)
{
    const cJSON *m;
    for (m = obj->child; m != NULL; m = m->next) {
        const cJSON *prev;
        size_t k;
        bool known = false;
        for (k = 0; k < n_allowed; k++) {
            if (m->string != NULL && strcmp(m->string, allowed[k]) == 0) {
                known = true;
                break;
            }
        }
        if (!known) {
            return perr(c, where, "unknown field \"%.40s\"", m->string != NULL ? m->string : "");
        }
        for (prev = obj->child; prev != m; prev = prev->next) {
            if (strcmp(prev->string, m->string) == 0) {
                return perr(c, where, "field \"%s\" appears twice", m->string);
            }
        }
    }
    return 0;
}

static const cJSON *get_field(const ctx_t *c, const char *where, const cJSON *obj,
                              const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(obj, key);
    if (v == NULL) {
        perr(c, where, "missing field \"%s\"", key);
    }
    return v;
}

/* An integral number in lo..hi (both within +-2^53). */
static int get_int(const ctx_t *c, const char *where, const cJSON *obj, const char *key,
                   double lo, double hi, double *out)
{
    const cJSON *v = get_field(c, where, obj, key);
    double d;
    if (v == NULL) {
        return -1;
    }
    if (!cJSON_IsNumber(v)) {
        return perr(c, where, "\"%s\" must be an integer, not %s", key, type_name(v));
    }
    d = v->valuedouble;
    if (isinf(d)) {
        return perr(c, where, "\"%s\" out of range %.0f..%.0f", key, lo, hi);
    }
    if (isnan(d) || d != floor(d)) {
        return perr(c, where, "\"%s\" must be an integer, not %.17g", key, d);
    }
    if (d < lo || d > hi) {
        return perr(c, where, "\"%s\" = %.17g out of range %.0f..%.0f", key, d, lo, hi);
    }
    *out = d;
    return 0;
}

static int get_u8(const ctx_t *c, const char *where, const cJSON *obj, const char *key,
                  uint8_t *out)
{
    double d;
    if (get_int(c, where, obj, key, 0, UINT8_MAX, &d) != 0) {
        return -1;
    }
    *out = (uint8_t)d;
    return 0;
}

static int get_i16(const ctx_t *c, const char *where, const cJSON *obj, const char *key,
                   int16_t *out)
{
    double d;
    if (get_int(c, where, obj, key, INT16_MIN, INT16_MAX, &d) != 0) {
        return -1;
    }
    *out = (int16_t)d;
    return 0;
}

static const char *get_string(const ctx_t *c, const char *where, const cJSON *obj,
                              const char *key)
{
    const cJSON *v = get_field(c, where, obj, key);
    if (v == NULL) {
        return NULL;
    }
    if (!cJSON_IsString(v) || v->valuestring == NULL) {
        perr(c, where, "\"%s\" must be a string, not %s", key, type_name(v));
        return NULL;
    }
    return v->valuestring;
}

/* An array of exactly n items. */
static const cJSON *get_array(const ctx_t *c, const char *where, const cJSON *obj,
                              const char *key, int n, const char *what, const char *limit_name)
{
    const cJSON *v = get_field(c, where, obj, key);
    int size;
    if (v == NULL) {
        return NULL;
    }
    if (!cJSON_IsArray(v)) {
        perr(c, where, "\"%s\" must be an array, not %s", key, type_name(v));
        return NULL;
    }
    size = cJSON_GetArraySize(v);
    if (size != n) {
        perr(c, where, "\"%s\" has %d %s, this build has %s = %d", key, size, what, limit_name, n);
        return NULL;
    }
    return v;
}

static int need_object(const ctx_t *c, const char *where, const cJSON *v)
{
    if (!cJSON_IsObject(v)) {
        return perr(c, where, "must be an object, not %s", type_name(v));
    }
    return 0;
}

static int parse_connections(const ctx_t *c, const char *where, const cJSON *sub,
                             const char *key, gnp_branch_t *b)
{
    static const char *const keys[] = {"to", "q"};
    const cJSON *arr = get_array(c, where, sub, key, GNP_CONNECTIONS, "connections",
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
        if (need_object(c, here, conn) != 0 || check_keys(c, here, conn, keys, 2) != 0 ||
            get_u8(c, here, conn, "to", &b->target[r]) != 0 ||
            get_i16(c, here, conn, "q", &b->q[r]) != 0) {
            return -1;
        }
        r++;
    }
    return 0;
}

static int parse_subnode(const ctx_t *c, const char *where, const cJSON *sub, uint8_t kind,
                         gnp_subnode_t *s)
{
    static const char *const jkeys[] = {"sensor", "beta", "alpha", "q", "near", "far"};
    static const char *const pkeys[] = {"wheel", "speed", "q", "next"};

    if (need_object(c, where, sub) != 0) {
        return -1;
    }
    if (kind == GNP_NODE_JUDGMENT) {
        if (check_keys(c, where, sub, jkeys, 6) != 0 ||
            get_u8(c, where, sub, "sensor", &s->function) != 0 ||
            get_i16(c, where, sub, "beta", &s->param[GNP_PARAM_BETA]) != 0 ||
            get_i16(c, where, sub, "alpha", &s->param[GNP_PARAM_ALPHA]) != 0 ||
            get_i16(c, where, sub, "q", &s->q) != 0 ||
            parse_connections(c, where, sub, "near", &s->branch[0]) != 0 ||
            parse_connections(c, where, sub, "far", &s->branch[1]) != 0) {
            return -1;
        }
    } else {
        const char *wheel;
        if (check_keys(c, where, sub, pkeys, 4) != 0) {
            return -1;
        }
        wheel = get_string(c, where, sub, "wheel");
        if (wheel == NULL) {
            return -1;
        }
        if (strcmp(wheel, "right") == 0) {
            s->function = GNP_WHEEL_RIGHT;
        } else if (strcmp(wheel, "left") == 0) {
            s->function = GNP_WHEEL_LEFT;
        } else {
            return perr(c, where, "\"wheel\" must be \"right\" or \"left\", not \"%.20s\"", wheel);
        }
        if (get_i16(c, where, sub, "speed", &s->param[GNP_PARAM_SPEED]) != 0 ||
            get_i16(c, where, sub, "q", &s->q) != 0 ||
            parse_connections(c, where, sub, "next", &s->branch[0]) != 0) {
            return -1;
        }
    }
    return 0;
}

static int parse_node(const ctx_t *c, const cJSON *jn, unsigned i, gnp_node_t *node)
{
    static const char *const start_keys[] = {"id", "kind", "next"};
    static const char *const keys[] = {"id", "kind", "sub"};
    char where[32];
    const char *kind;
    double id;

    snprintf(where, sizeof where, "node %u", i);
    if (need_object(c, where, jn) != 0 || get_int(c, where, jn, "id", 0, 65535, &id) != 0) {
        return -1;
    }
    if (id != (double)i) {
        return perr(c, where, "\"id\" is %.0f: nodes must be listed in order, this is node %u", id,
                    i);
    }
    kind = get_string(c, where, jn, "kind");
    if (kind == NULL) {
        return -1;
    }
    if (strcmp(kind, "start") == 0) {
        node->kind = GNP_NODE_START;
        return check_keys(c, where, jn, start_keys, 3) != 0 ||
                       get_u8(c, where, jn, "next", &node->sub[0].branch[0].target[0]) != 0
                   ? -1
                   : 0;
    }
    if (strcmp(kind, "judgment") == 0) {
        node->kind = GNP_NODE_JUDGMENT;
    } else if (strcmp(kind, "processing") == 0) {
        node->kind = GNP_NODE_PROCESSING;
    } else {
        return perr(c, where, "unknown kind \"%.20s\" (start, judgment or processing)", kind);
    }
    if (check_keys(c, where, jn, keys, 3) != 0) {
        return -1;
    }
    {
        const cJSON *subs =
            get_array(c, where, jn, "sub", GNP_SUBNODES, "sub nodes", "GNP_SUBNODES");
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

/* "0x" and 1..8 hex digits. */
static int parse_checksum(const ctx_t *c, const cJSON *v, uint32_t *out)
{
    const char *s = cJSON_IsString(v) ? v->valuestring : NULL;
    uint32_t x = 0;
    size_t k, n;
    if (s == NULL || s[0] != '0' || (s[1] != 'x' && s[1] != 'X')) {
        return perr(c, "checksum", "must be a string \"0x\" and 8 hex digits");
    }
    n = strlen(s + 2);
    if (n < 1 || n > 8) {
        return perr(c, "checksum", "must be a string \"0x\" and 8 hex digits");
    }
    for (k = 0; k < n; k++) {
        char h = s[2 + k];
        unsigned d;
        if (h >= '0' && h <= '9') {
            d = (unsigned)(h - '0');
        } else if (h >= 'a' && h <= 'f') {
            d = (unsigned)(h - 'a') + 10u;
        } else if (h >= 'A' && h <= 'F') {
            d = (unsigned)(h - 'A') + 10u;
        } else {
            return perr(c, "checksum", "must be a string \"0x\" and 8 hex digits");
        }
        x = (x << 4) | d;
    }
    *out = x;
    return 0;
}

static int parse_seed(const ctx_t *c, const cJSON *root, uint64_t *out)
{
    const cJSON *v = get_field(c, "", root, "seed");
    if (v == NULL) {
        return -1;
    }
    if (cJSON_IsString(v) && v->valuestring != NULL) {
        /* Large seeds: decimal digits only, no sign, no overflow. */
        const char *s = v->valuestring;
        uint64_t x = 0;
        if (*s == '\0' || strlen(s) > 20) {
            return perr(c, "", "\"seed\" string must be 1..20 decimal digits");
        }
        for (; *s != '\0'; s++) {
            unsigned d = (unsigned)(*s - '0');
            if (*s < '0' || *s > '9' || x > (UINT64_MAX - d) / 10u) {
                return perr(c, "", "\"seed\" string must be a decimal integer below 2^64");
            }
            x = x * 10u + d;
        }
        *out = x;
        return 0;
    }
    {
        double d;
        if (get_int(c, "", root, "seed", 0, EXACT_INT_MAX, &d) != 0) {
            return -1;
        }
        *out = (uint64_t)d;
    }
    return 0;
}

static int parse_meta(const ctx_t *c, const cJSON *root, io_genome_meta_t *meta)
{
    const char *s;
    const cJSON *v;
    double d;
    char why[160];

    s = get_string(c, "", root, "name");
    if (s == NULL) {
        return -1;
    }
    if (strlen(s) >= sizeof meta->name) {
        return perr(c, "", "\"name\" longer than %d characters", IO_GENOME_NAME_MAX - 1);
    }
    strcpy(meta->name, s);
    s = get_string(c, "", root, "case");
    if (s == NULL) {
        return -1;
    }
    if (strlen(s) >= sizeof meta->case_name) {
        return perr(c, "", "\"case\" longer than %d characters", IO_GENOME_CASE_MAX - 1);
    }
    strcpy(meta->case_name, s);
    if (parse_seed(c, root, &meta->seed) != 0 ||
        get_int(c, "", root, "generation", 0, UINT32_MAX, &d) != 0) {
        return -1;
    }
    meta->generation = (uint32_t)d;
    v = get_field(c, "", root, "fitness");
    if (v == NULL) {
        return -1;
    }
    if (cJSON_IsNull(v)) {
        meta->fitness = NAN;
    } else if (cJSON_IsNumber(v) && isfinite(v->valuedouble)) {
        meta->fitness = v->valuedouble;
    } else {
        return perr(c, "", "\"fitness\" must be a number or null, not %s", type_name(v));
    }
    v = get_field(c, "", root, "config");
    if (v == NULL) {
        return -1;
    }
    if (!cJSON_IsObject(v)) {
        return perr(c, "", "\"config\" must be an object, not %s", type_name(v));
    }
    meta->config = cJSON_Duplicate(v, 1);
    if (meta->config == NULL) {
        return perr(c, "", "out of memory");
    }
    if (io_genome_meta_check(meta, why, sizeof why) != 0) {
        return perr(c, "", "%s", why);
    }
    return 0;
}

/* Everything but the metadata: shape, nodes, validate(), checksum. */
static int parse_genome(const ctx_t *c, const cJSON *root, gnp_genome_t *g)
{
    const cJSON *nodes, *jn, *v;
    gnp_fault_t fault;
    double d;
    unsigned i = 0;
    int size;

    if (get_int(c, "", root, "subnodes", 0, 255, &d) != 0) {
        return -1;
    }
    if (d != GNP_SUBNODES) {
        return perr(c, "", "\"subnodes\" is %.0f, this build has GNP_SUBNODES = %d", d,
                    GNP_SUBNODES);
    }
    if (get_int(c, "", root, "connections", 0, 255, &d) != 0) {
        return -1;
    }
    if (d != GNP_CONNECTIONS) {
        return perr(c, "", "\"connections\" is %.0f, this build has GNP_CONNECTIONS = %d", d,
                    GNP_CONNECTIONS);
    }
    if (get_int(c, "", root, "q_scale", 0, 1e9, &d) != 0) {
        return -1;
    }
    if (d != GNP_Q12_ONE) {
        return perr(c, "", "\"q_scale\" is %.0f: Q values are Q3.12 raw integers, q_scale %d",
                    d, GNP_Q12_ONE);
    }
    if (get_int(c, "", root, "n_nodes", 0, 65535, &d) != 0) {
        return -1;
    }
    if (d < 2 || d > GNP_MAX_NODES) {
        return perr(c, "", "\"n_nodes\" = %.0f outside 2..%d (GNP_MAX_NODES of this build)", d,
                    GNP_MAX_NODES);
    }
    g->format_version = GNP_GENOME_FORMAT_VERSION;
    g->n_subnodes = GNP_SUBNODES;
    g->n_connections = GNP_CONNECTIONS;
    g->n_nodes = (uint16_t)d;

    nodes = get_field(c, "", root, "nodes");
    if (nodes == NULL) {
        return -1;
    }
    if (!cJSON_IsArray(nodes)) {
        return perr(c, "", "\"nodes\" must be an array, not %s", type_name(nodes));
    }
    size = cJSON_GetArraySize(nodes);
    if (size != (int)g->n_nodes) {
        return perr(c, "", "\"nodes\" has %d entries but \"n_nodes\" is %u", size, g->n_nodes);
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
        return perr(c, "", "%s", why);
    }
    g->checksum = gnp_genome_checksum(g);
    v = cJSON_GetObjectItemCaseSensitive(root, "checksum");
    if (v != NULL) {
        uint32_t stored = 0;
        if (parse_checksum(c, v, &stored) != 0) {
            return -1;
        }
        if (stored != g->checksum) {
            return perr(c, "checksum",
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
    ctx_t c = {source != NULL ? source : "genome", err, err_len};
    io_genome_meta_t m;
    const char *format;
    double version;

    memset(g, 0, sizeof *g);
    io_genome_meta_init(&m);
    if (meta != NULL) {
        io_genome_meta_free(meta);
    }
    if (root == NULL || !cJSON_IsObject(root)) {
        return perr(&c, "", "not a genome file (the document is not a JSON object)");
    }
    /* Format and version first, so that a file of another version is
     * reported as such rather than by its first unfamiliar field. */
    format = get_string(&c, "", root, "format");
    if (format == NULL) {
        return -1;
    }
    if (strcmp(format, IO_GENOME_FORMAT_NAME) != 0) {
        return perr(&c, "", "\"format\" is \"%.40s\", not \"%s\"", format, IO_GENOME_FORMAT_NAME);
    }
    if (get_int(&c, "", root, "format_version", 0, 65535, &version) != 0) {
        return -1;
    }
    if (version != GNP_GENOME_FORMAT_VERSION) {
        return perr(&c, "", "format_version %.0f, but this build reads version %d only", version,
                    GNP_GENOME_FORMAT_VERSION);
    }
    if (check_keys(&c, "", root, keys, sizeof keys / sizeof keys[0]) != 0 ||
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

/* True if the text ends inside a string or an open object / array: the
 * likely story of a parse error is then a truncated file, whatever token
 * cJSON stopped at. */
static bool ends_inside_document(const char *text, size_t len)
{
    size_t k;
    long depth = 0;
    bool in_string = false;
    for (k = 0; k < len; k++) {
        char ch = text[k];
        if (in_string) {
            if (ch == '\\') {
                k++;
            } else if (ch == '"') {
                in_string = false;
            }
        } else if (ch == '"') {
            in_string = true;
        } else if (ch == '{' || ch == '[') {
            depth++;
        } else if (ch == '}' || ch == ']') {
            depth--;
        }
    }
    return in_string || depth > 0;
}

/* line:column (both from 1) of byte offset pos. */
static void line_col(const char *text, size_t pos, unsigned long *line, unsigned long *col)
{
    size_t k;
    *line = 1;
    *col = 1;
    for (k = 0; k < pos; k++) {
        if (text[k] == '\n') {
            (*line)++;
            *col = 1;
        } else {
            (*col)++;
        }
    }
}

int io_genome_from_json(const char *text, size_t len, const char *source, gnp_genome_t *g,
                        io_genome_meta_t *meta, char *err, size_t err_len)
{
    const char *src = source != NULL ? source : "genome";
    const char *end = NULL;
    char *copy;
    cJSON *root;
    size_t k;
    int rc;

    memset(g, 0, sizeof *g);
    if (meta != NULL) {
        io_genome_meta_free(meta);
    }
    /* cJSON reads C strings: a NUL inside would silently end the text. */
    k = strnlen(text, len);
    if (k < len) {
        unsigned long line, col;
        line_col(text, k, &line, &col);
        io_set_err(err, err_len, "%s:%lu:%lu: NUL byte: not a text file", src, line, col);
        return -1;
    }
    for (k = 0; k < len && (text[k] == ' ' || text[k] == '\n' || text[k] == '\r' || text[k] == '\t');
         k++) {
    }
    if (k == len) {
        io_set_err(err, err_len, "%s: empty file, not a genome", src);
        return -1;
    }
    copy = malloc(len + 1);
    if (copy == NULL) {
        io_set_err(err, err_len, "%s: out of memory", src);
        return -1;
    }
    memcpy(copy, text, len);
    copy[len] = '\0';
    /* Length len + 1 and require_null_terminated: text after the document
     * is an error too. */
    root = cJSON_ParseWithLengthOpts(copy, len + 1, &end, 1);
    if (root == NULL) {
        size_t pos = end != NULL && end >= copy ? (size_t)(end - copy) : 0;
        unsigned long line, col;
        if (pos > len) {
            pos = len;
        }
        if (ends_inside_document(copy, len)) {
            pos = len;
        }
        line_col(copy, pos, &line, &col);
        if (pos >= len) {
            io_set_err(err, err_len, "%s:%lu:%lu: not valid JSON: unexpected end of file (truncated?)",
                    src, line, col);
        } else {
            char near[24];
            size_t n;
            for (n = 0; n + 1 < sizeof near && pos + n < len && copy[pos + n] != '\n'; n++) {
                unsigned char ch = (unsigned char)copy[pos + n];
                near[n] = (ch >= 0x20 && ch < 0x7f) ? (char)ch : '?';
            }
            near[n] = '\0';
            io_set_err(err, err_len, "%s:%lu:%lu: not valid JSON near \"%s\"", src, line, col, near);
        }
        free(copy);
        return -1;
    }
    free(copy);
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
