/*
 * io_genome.h - genome files: one whole individual (the gnp_genome_t and the
 * metadata of the run that made it) as versioned, human-readable JSON.
 *
 * The format is docs/genome-format.md.  In short:
 *
 *   {
 *     "format": "gnp-tsrl-genome",  "format_version": 1,
 *     "name": "...", "case": "A", "seed": 1, "generation": 50, "fitness": 0.41,
 *     "config": { ...free JSON object: the run's settings... },
 *     "subnodes": 2, "connections": 2, "q_scale": 4096, "n_nodes": 61,
 *     "checksum": "0x1a2b3c4d",
 *     "nodes": [ {"id": 0, "kind": "start", "next": 5}, ... ]
 *   }
 *
 * Q values are the Q3.12 raw integers (value = q / 4096): a file holds them
 * exactly, and load(save(g)) == g bit for bit.  save(load(f)) of a file that
 * save wrote gives the same bytes (the canonical layout).
 *
 * Loading parses with cJSON (Debian's libcjson, through io_json.h), checks
 * every field's type and C range, then runs the core's gnp_genome_validate(): a bad file gives
 * -1 and a message naming the file and the node / field, e.g.
 *   "g.json: node 12 sub 1: beta >= alpha (beta 300, alpha 200)"
 *   "g.json: node 3: missing field \"kind\""
 * never a crash and never a partly filled genome that passes as good.
 *
 * Errors: functions take err / err_len (err may be NULL) and return 0 on
 * success, -1 with the message in err.  Thread safety: these functions
 * keep no state of their own and may run in parallel on different objects;
 * cJSON itself records the position of its last parse error in a global, so
 * two threads failing to parse at the same moment race on that word (the
 * results are unaffected: the position used here comes from the call's own
 * return value, but ThreadSanitizer reports it).
 */
#ifndef IO_GENOME_H
#define IO_GENOME_H

#include <stddef.h>
#include <stdint.h>

#include "gnp/gnp_genome.h"

/* cJSON's own type (cjson/cJSON.h); declared here so that users of the
 * metadata need not include cJSON unless they touch the config. */
struct cJSON;

/* The file format's name, its first field. */
#define IO_GENOME_FORMAT_NAME "gnp-tsrl-genome"

/* Genome files larger than this are refused unread (a 61-node genome is
 * about 15 KB; the cap leaves room for a large config). */
#define IO_GENOME_MAX_FILE_BYTES ((size_t)16 * 1024 * 1024)

/* name: 1..63 characters of [A-Za-z0-9_-]: it becomes a file name
 * (genomes/<name>.h) and a C string in exported headers.
 * case_name: 0..15 characters of the same set ("A", "B", "" if none). */
#define IO_GENOME_NAME_MAX 64
#define IO_GENOME_CASE_MAX 16

typedef struct {
    char name[IO_GENOME_NAME_MAX];
    char case_name[IO_GENOME_CASE_MAX];
    uint64_t seed;       /* the run's seed (values above 2^53 are written as a string) */
    uint32_t generation; /* generation the individual comes from */
    double fitness;      /* fitness as measured by the run; NaN = not measured (null) */
    /* The run's configuration: a cJSON object owned by this struct (freed by
     * io_genome_meta_free), NULL = none (written as {}).  Any JSON object;
     * the GA puts its effective settings here. */
    struct cJSON *config;
} io_genome_meta_t;

/* Defaults: name "genome", case "", seed 0, generation 0, fitness NaN, no
 * config.  Call before first use; call io_genome_meta_free() when done. */
void io_genome_meta_init(io_genome_meta_t *meta);

/* Free the config and reset meta to the defaults. */
void io_genome_meta_free(io_genome_meta_t *meta);

/* Deep copy (dst is overwritten; free it first if it held a config). */
int io_genome_meta_copy(io_genome_meta_t *dst, const io_genome_meta_t *src, char *err,
                        size_t err_len);

/* Replace meta->config by the parsed JSON text, which must be an object. */
int io_genome_meta_set_config_json(io_genome_meta_t *meta, const char *json, char *err,
                                   size_t err_len);

/* Check name / case_name / fitness are writable (the rules above). */
int io_genome_meta_check(const io_genome_meta_t *meta, char *err, size_t err_len);

/* What a writer of g with meta may use: meta, or (meta NULL) the defaults,
 * put in *defaults; NULL when g fails gnp_genome_validate() or the metadata
 * io_genome_meta_check(), with "invalid genome, not <done>: <why>" in err
 * (done is the writer's verb: "written", "exported"). */
const io_genome_meta_t *io_genome_writable(const gnp_genome_t *g, const io_genome_meta_t *meta,
                                           io_genome_meta_t *defaults, const char *done, char *err,
                                           size_t err_len);

/*
 * Load a genome file: g receives the genome with its checksum computed
 * (gnp_genome_checksum()); meta (may be NULL) receives the metadata and owns
 * the config afterwards (io_genome_meta_free).  meta must have been
 * initialised; its old config is freed.  On failure g is zeroed and meta is
 * left at the defaults.  If the file has a "checksum" it must match the
 * contents (a hand-edited file: delete the field to accept the edit).
 */
int io_genome_load(const char *path, gnp_genome_t *g, io_genome_meta_t *meta, char *err,
                   size_t err_len);

/*
 * Save g (which must pass gnp_genome_validate()) with meta (NULL = the
 * defaults) to path, atomically: a temporary file in the same directory,
 * renamed over path when complete.  The checksum written is computed here;
 * g->checksum is not read.  Nothing is written if g or meta is invalid.
 */
int io_genome_save(const char *path, const gnp_genome_t *g, const io_genome_meta_t *meta,
                   char *err, size_t err_len);

/* In-memory variants, e.g. for checkpoints.  to_json returns the canonical
 * text (exactly what save writes; free() it) or NULL with err set.
 * from_json parses len bytes of text; source names it in messages
 * ("checkpoint.json: individual 7"). */
char *io_genome_to_json(const gnp_genome_t *g, const io_genome_meta_t *meta, char *err,
                        size_t err_len);
int io_genome_from_json(const char *text, size_t len, const char *source, gnp_genome_t *g,
                        io_genome_meta_t *meta, char *err, size_t err_len);

/* The same as a cJSON tree, to embed a genome in a larger JSON document.
 * to_cjson returns a new object (cJSON_Delete it) or NULL: the tree that
 * parsing to_json's text would give, built directly.  from_cjson reads such
 * an object (it is not modified or taken over). */
struct cJSON *io_genome_to_cjson(const gnp_genome_t *g, const io_genome_meta_t *meta, char *err,
                                 size_t err_len);
int io_genome_from_cjson(const struct cJSON *root, const char *source, gnp_genome_t *g,
                         io_genome_meta_t *meta, char *err, size_t err_len);

/* A validate() fault as text with its location and the offending values,
 * e.g. "node 12 sub 1: beta >= alpha (beta 300, alpha 200)". */
void io_genome_fault_text(const gnp_genome_t *g, const gnp_fault_t *fault, char *out,
                          size_t out_len);

#endif /* IO_GENOME_H */
