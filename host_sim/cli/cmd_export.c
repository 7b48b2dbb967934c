/* cmd_export.c - `gnp export GENOME.json [-o OUT.h] [--name NAME]`: a genome
 * file as a generated C header for the firmware (io_export.h).  Without -o
 * the header goes to genomes/<name>.h under the current directory: an
 * output, where the user runs the command (the project's own layout when
 * that is the source tree). */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli.h"
#include "cli/cli_args.h"
#include "io/io_export.h"
#include "io/io_file.h"
#include "io/io_genome.h"

/* Where exported headers go unless -o says otherwise (DESIGN.md layout). */
#define EXPORT_DEFAULT_DIR "genomes"

static const cli_option_t options[] = {
    {CLI_F_OUTPUT, "the header to write (default " EXPORT_DEFAULT_DIR "/<name>.h)"},
    {CLI_F_NAME, "the genome's name in the header (default: the file's)"},
    {CLI_F_COUNT, NULL},
};

/* -n was the name here; it is the steps in every other command. */
static const cli_alias_t aliases[] = {{"-n", CLI_F_NAME, NULL, NULL}, {NULL, CLI_F_COUNT, NULL, NULL}};

const cli_spec_t cmd_export_spec = {
    .name = "export",
    .summary = "genome file -> C header for the firmware (genomes/<name>.h)",
    .usage = "GENOME.json [-o OUT.h] [--name NAME]",
    .about = "Write the genome as a C header the firmware compiles in as const data\n"
             "(gnp_exported_genome; docs/genome-format.md).",
    .options = options,
    .aliases = aliases,
    .after = "Exit status: 0 written, 1 cannot write, 2 bad genome or flags (nothing written).",
    .min_operands = 1,
    .max_operands = 1,
    .operand = "GENOME.json",
};

typedef struct {
    const char *out_path, *name;
} export_opts_t;

static int on_flag(void *ctx, cli_flag_t flag, const char *value)
{
    export_opts_t *o = ctx;
    if (flag == CLI_F_OUTPUT) {
        o->out_path = value;
    } else {
        o->name = value;
    }
    return 0;
}

/* The genome, with --name's name if given (checked by the name rule). */
static int load(const char *path, const char *name, gnp_genome_t *g, io_genome_meta_t *meta)
{
    char err[512];
    if (io_genome_load(path, g, meta, err, sizeof err) != 0) {
        fprintf(stderr, "gnp export: %s\n", err);
        return CLI_BAD_INPUT;
    }
    if (name == NULL) {
        return 0;
    }
    if (strlen(name) >= sizeof meta->name) {
        fprintf(stderr, "gnp export: --name: longer than %d characters\n", IO_GENOME_NAME_MAX - 1);
        return CLI_BAD_INPUT;
    }
    memcpy(meta->name, name, strlen(name) + 1); /* fits: checked above */
    if (io_genome_meta_check(meta, err, sizeof err) != 0) {
        fprintf(stderr, "gnp export: --name: %s\n", err);
        return CLI_BAD_INPUT;
    }
    return 0;
}

/* The header's path: -o's, else genomes/<name>.h (the directory made if
 * missing: it is part of the layout). */
static int header_path(const char *out_path, const char *name, char *buf, size_t len, const char **path)
{
    if (out_path != NULL) {
        *path = out_path;
        return 0;
    }
    if (mkdir(EXPORT_DEFAULT_DIR, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "gnp export: cannot create %s/: %s\n", EXPORT_DEFAULT_DIR, strerror(errno));
        return CLI_FAILED;
    }
    snprintf(buf, len, "%s/%s.h", EXPORT_DEFAULT_DIR, name);
    *path = buf;
    return 0;
}

int cmd_export(int argc, char **argv)
{
    export_opts_t o = {NULL, NULL};
    char default_path[sizeof EXPORT_DEFAULT_DIR + IO_GENOME_NAME_MAX + 4];
    const char *in_path, *out_path;
    char err[512];
    io_genome_meta_t meta;
    gnp_genome_t g;
    char *text = NULL;
    int first, rc = cli_parse(&cmd_export_spec, argc, argv, on_flag, &o, &first);

    if (rc != CLI_CONTINUE) {
        return rc;
    }
    in_path = argv[first];
    io_genome_meta_init(&meta);
    rc = load(in_path, o.name, &g, &meta);
    if (rc == 0) {
        rc = header_path(o.out_path, meta.name, default_path, sizeof default_path, &out_path);
    }
    /* An explicit -o is checked whole; the default genomes/<name>.h only
     * against the input (its directory is made below if missing). */
    if (rc == 0 && o.out_path != NULL && cli_check_output("export", out_path, &in_path, 1) != 0) {
        rc = CLI_BAD_INPUT;
    } else if (rc == 0 && o.out_path == NULL && io_file_same(out_path, in_path)) {
        fprintf(stderr, "gnp export: --output %s is one of its inputs: refusing to overwrite it\n", out_path);
        rc = CLI_BAD_INPUT;
    }
    if (rc == 0) {
        /* Header generation can still reject the metadata (a fitness too
         * large for the ppm macro): that is bad input, not an I/O error. */
        text = io_export_header_text(&g, &meta, in_path, err, sizeof err);
        if (text == NULL) {
            fprintf(stderr, "gnp export: %s: %s\n", in_path, err);
            rc = CLI_BAD_INPUT;
        } else if (io_file_write_atomic(out_path, text, strlen(text), err, sizeof err) != 0) {
            fprintf(stderr, "gnp export: %s\n", err);
            rc = CLI_FAILED;
        } else {
            printf("gnp export: wrote %s\n", out_path);
        }
    }
    io_genome_meta_free(&meta);
    free(text);
    return rc;
}
