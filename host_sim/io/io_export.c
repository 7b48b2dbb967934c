/* io_export.c - genome -> generated C header (see io_export.h). */
#include "io/io_export.h"

#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/io_file.h"

/* A growing string; after an allocation failure oom stays set and the
 * writes stop, so callers check once at the end. */
typedef struct {
    char *buf;
    size_t len;
    size_t cap;
    bool oom;
} out_t;

static void out_printf(out_t *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void out_printf(out_t *o, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (o->oom) {
        return;
    }
    for (;;) {
        size_t room = o->cap - o->len;
        va_start(ap, fmt);
        n = vsnprintf(o->buf != NULL ? o->buf + o->len : NULL, room, fmt, ap);
        va_end(ap);
        if (n < 0) {
            o->oom = true;
            return;
        }
        if ((size_t)n < room) {
            o->len += (size_t)n;
            return;
        }
        {
            size_t ncap = o->cap == 0 ? 16384 : o->cap * 2;
            char *nbuf;
            while (ncap - o->len <= (size_t)n) {
                ncap *= 2;
            }
            nbuf = realloc(o->buf, ncap);
            if (nbuf == NULL) {
                o->oom = true;
                return;
            }
            o->buf = nbuf;
            o->cap = ncap;
        }
    }
}

/* Characters safe inside a C comment and a string literal. */
static void sanitize(char *dst, size_t dst_len, const char *src)
{
    size_t k = 0;
    for (; *src != '\0' && k + 1 < dst_len; src++) {
        char c = *src;
        bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '_' || c == '-' || c == '.' || c == '/';
        /* No '*' is kept, so the text can never close the comment. */
        dst[k++] = ok ? c : '?';
    }
    dst[k] = '\0';
}

static const char *kind_macro(unsigned kind)
{
    switch (kind) {
    case GNP_NODE_START:
        return "GNP_NODE_START";
    case GNP_NODE_JUDGMENT:
        return "GNP_NODE_JUDGMENT";
    default:
        return "GNP_NODE_PROCESSING";
    }
}

static void print_list_u8(out_t *o, const uint8_t *v, unsigned n)
{
    unsigned k;
    out_printf(o, "{");
    for (k = 0; k < n; k++) {
        out_printf(o, "%s%u", k == 0 ? "" : ", ", v[k]);
    }
    out_printf(o, "}");
}

static void print_list_q(out_t *o, const gnp_q12_t *v, unsigned n)
{
    unsigned k;
    out_printf(o, "{");
    for (k = 0; k < n; k++) {
        out_printf(o, "%s%d", k == 0 ? "" : ", ", v[k]);
    }
    out_printf(o, "}");
}

static void print_node(out_t *o, const gnp_genome_t *g, unsigned i)
{
    const gnp_node_t *node = &g->node[i];
    unsigned ip, q;
    if (node->kind == GNP_NODE_START) {
        out_printf(o, "        [%u] = {.kind = GNP_NODE_START, .sub = {{.branch = {{.target = {%u}}}}}}",
                   i, node->sub[0].branch[0].target[0]);
        return;
    }
    out_printf(o, "        [%u] = {.kind = %s, .sub = {\n", i, kind_macro(node->kind));
    for (ip = 0; ip < GNP_SUBNODES; ip++) {
        const gnp_subnode_t *s = &node->sub[ip];
        unsigned branches = gnp_node_branches((gnp_node_kind_t)node->kind);
        out_printf(o, "            {.function = %u, .param = {%d, %d}, .q = %d, .branch = {",
                   s->function, s->param[0], s->param[1], s->q);
        for (q = 0; q < branches; q++) {
            out_printf(o, "%s{.target = ", q == 0 ? "" : ", ");
            print_list_u8(o, s->branch[q].target, GNP_CONNECTIONS);
            out_printf(o, ", .q = ");
            print_list_q(o, s->branch[q].q, GNP_CONNECTIONS);
            out_printf(o, "}");
        }
        out_printf(o, "}}%s\n", ip + 1 < GNP_SUBNODES ? "," : "");
    }
    out_printf(o, "        }}");
}

char *io_export_header_text(const gnp_genome_t *g, const io_genome_meta_t *meta_in,
                            const char *source, char *err, size_t err_len)
{
    io_genome_meta_t defaults;
    const io_genome_meta_t *meta = meta_in;
    gnp_fault_t fault;
    char why[200], src[160], guard[IO_GENOME_NAME_MAX];
    uint32_t checksum;
    long long ppm = 0;
    bool has_fitness;
    out_t o = {0};
    size_t k;
    unsigned i;

    if (meta == NULL) {
        io_genome_meta_init(&defaults);
        meta = &defaults;
    }
    if (g == NULL) {
        io_set_err(err, err_len, "no genome");
        return NULL;
    }
    if (gnp_genome_validate(g, &fault) != GNP_OK) {
        io_genome_fault_text(g, &fault, why, sizeof why);
        io_set_err(err, err_len, "invalid genome, not exported: %s", why);
        return NULL;
    }
    if (io_genome_meta_check(meta, why, sizeof why) != 0) {
        io_set_err(err, err_len, "invalid metadata, not exported: %s", why);
        return NULL;
    }
    has_fitness = !isnan(meta->fitness);
    if (has_fitness) {
        double scaled = meta->fitness * 1e6;
        if (!(fabs(scaled) <= 2147483647.0)) {
            io_set_err(err, err_len, "fitness %g does not fit GNP_EXPORTED_FITNESS_PPM (int32, ppm)",
                     meta->fitness);
            return NULL;
        }
        ppm = llround(scaled);
    }
    for (k = 0; meta->name[k] != '\0'; k++) {
        char c = meta->name[k];
        guard[k] = c == '-' ? '_' : (c >= 'a' && c <= 'z') ? (char)(c - 'a' + 'A') : c;
    }
    guard[k] = '\0';
    sanitize(src, sizeof src, source != NULL ? source : "(memory)");
    checksum = gnp_genome_checksum(g);

    out_printf(&o,
               "/* GENERATED by gnp export from %s - do not edit. genome format %d, name \"%s\", "
               "seed %llu, generation %lu, fitness ",
               src, GNP_GENOME_FORMAT_VERSION, meta->name, (unsigned long long)meta->seed,
               (unsigned long)meta->generation);
    if (has_fitness) {
        out_printf(&o, "%.6f", meta->fitness);
    } else {
        out_printf(&o, "not measured");
    }
    out_printf(&o, ", case \"%s\", checksum 0x%08lx */\n", meta->case_name,
               (unsigned long)checksum);
    out_printf(&o,
               "/*\n"
               " * Include this header in exactly one C file of the firmware: it defines\n"
               " * %s (const data, in flash).  Another file of the same firmware\n"
               " * may include it after #define GNP_EXPORTED_GENOME_DECLARE_ONLY.\n"
               " * Check it at boot: gnp_genome_verify(&%s, &fault) == GNP_OK.\n"
               " * Remake it with: gnp export GENOME.json (docs/genome-format.md).\n"
               " */\n",
               IO_EXPORT_SYMBOL, IO_EXPORT_SYMBOL);
    out_printf(&o, "#ifndef GNP_EXPORTED_GENOME_%s_H\n#define GNP_EXPORTED_GENOME_%s_H\n\n", guard,
               guard);
    out_printf(&o,
               "#ifdef GNP_EXPORTED_NAME\n"
               "#error \"a second exported genome header: include exactly one genomes/*.h\"\n"
               "#endif\n\n"
               "#include \"gnp/gnp_genome.h\"\n\n");
    out_printf(&o, "/* The build must lay genomes out as this file does. */\n");
    out_printf(&o,
               "#if !defined(GNP_GENOME_FORMAT_VERSION) || GNP_GENOME_FORMAT_VERSION != %d\n"
               "#error \"genome %s is genome format %d: re-export it with this build's gnp\"\n"
               "#endif\n",
               GNP_GENOME_FORMAT_VERSION, meta->name, GNP_GENOME_FORMAT_VERSION);
    out_printf(&o,
               "#if GNP_SUBNODES != %d\n"
               "#error \"genome %s has %d sub nodes per node: build with GNP_SUBNODES=%d\"\n"
               "#endif\n",
               GNP_SUBNODES, meta->name, GNP_SUBNODES, GNP_SUBNODES);
    out_printf(&o,
               "#if GNP_CONNECTIONS != %d\n"
               "#error \"genome %s has %d connections per branch: build with GNP_CONNECTIONS=%d\"\n"
               "#endif\n",
               GNP_CONNECTIONS, meta->name, GNP_CONNECTIONS, GNP_CONNECTIONS);
    out_printf(&o,
               "#if GNP_BRANCHES != %d\n"
               "#error \"genome %s has %d branches per judgment sub node, this build has another GNP_BRANCHES\"\n"
               "#endif\n",
               GNP_BRANCHES, meta->name, GNP_BRANCHES);
    out_printf(&o,
               "#if GNP_MAX_NODES < %u\n"
               "#error \"genome %s has %u nodes: build with GNP_MAX_NODES >= %u\"\n"
               "#endif\n\n",
               g->n_nodes, meta->name, g->n_nodes, g->n_nodes);
    out_printf(&o, "#define GNP_EXPORTED_FORMAT_VERSION %d\n", GNP_GENOME_FORMAT_VERSION);
    out_printf(&o, "#define GNP_EXPORTED_NAME \"%s\"\n", meta->name);
    out_printf(&o, "#define GNP_EXPORTED_CASE \"%s\"\n", meta->case_name);
    out_printf(&o, "#define GNP_EXPORTED_SEED UINT64_C(%llu)\n", (unsigned long long)meta->seed);
    out_printf(&o, "#define GNP_EXPORTED_GENERATION UINT32_C(%lu)\n",
               (unsigned long)meta->generation);
    out_printf(&o, "#define GNP_EXPORTED_HAS_FITNESS %d\n", has_fitness ? 1 : 0);
    out_printf(&o, "/* fitness x 10^6, rounded (0 when not measured) */\n");
    out_printf(&o, "#define GNP_EXPORTED_FITNESS_PPM INT32_C(%lld)\n", ppm);
    out_printf(&o, "#define GNP_EXPORTED_N_NODES %u\n", g->n_nodes);
    out_printf(&o, "#define GNP_EXPORTED_CHECKSUM UINT32_C(0x%08lx)\n\n", (unsigned long)checksum);
    out_printf(&o, "extern const gnp_genome_t %s;\n\n", IO_EXPORT_SYMBOL);
    out_printf(&o, "#ifndef GNP_EXPORTED_GENOME_DECLARE_ONLY\n");
    out_printf(&o, "/* Q values are Q3.12 raw (value = q / 4096). */\n");
    out_printf(&o, "const gnp_genome_t %s = {\n", IO_EXPORT_SYMBOL);
    out_printf(&o, "    .format_version = %u,\n", g->format_version);
    out_printf(&o, "    .n_subnodes = %u,\n", g->n_subnodes);
    out_printf(&o, "    .n_connections = %u,\n", g->n_connections);
    out_printf(&o, "    .n_nodes = %u,\n", g->n_nodes);
    out_printf(&o, "    .checksum = UINT32_C(0x%08lx),\n", (unsigned long)checksum);
    out_printf(&o, "    .node = {\n");
    for (i = 0; i < g->n_nodes; i++) {
        print_node(&o, g, i);
        out_printf(&o, "%s\n", i + 1 < g->n_nodes ? "," : "");
    }
    out_printf(&o, "    }\n};\n");
    out_printf(&o, "#endif /* GNP_EXPORTED_GENOME_DECLARE_ONLY */\n\n");
    out_printf(&o, "#endif /* GNP_EXPORTED_GENOME_%s_H */\n", guard);
    if (o.oom) {
        free(o.buf);
        io_set_err(err, err_len, "out of memory");
        return NULL;
    }
    return o.buf;
}

int io_export_header(const char *path, const gnp_genome_t *g, const io_genome_meta_t *meta,
                     const char *source, char *err, size_t err_len)
{
    char why[256];
    char *text = io_export_header_text(g, meta, source, why, sizeof why);
    int rc;
    if (text == NULL) {
        io_set_err(err, err_len, "%s: %s", path, why);
        return -1;
    }
    rc = io_file_write_atomic(path, text, strlen(text), err, err_len);
    free(text);
    return rc;
}
