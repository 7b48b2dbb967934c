/* cmd_export.c - `gnp export GENOME.json [-o OUT.h] [--name NAME]`: a genome
 * file as a generated C header for the firmware (io_export.h). */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <string.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli.h"
#include "io/io_export.h"
#include "io/io_file.h"
#include "io/io_genome.h"

/* Where exported headers go unless -o says otherwise (DESIGN.md layout). */
#define EXPORT_DEFAULT_DIR "genomes"

static void usage(FILE *out)
{
    fprintf(out,
            "usage: gnp export GENOME.json [-o OUT.h] [--name NAME]\n"
            "\n"
            "Write the genome as a C header the firmware compiles in as const data\n"
            "(gnp_exported_genome; docs/genome-format.md).\n"
            "\n"
            "  -o, --output OUT.h  the header to write (default " EXPORT_DEFAULT_DIR
            "/<name>.h)\n"
            "  -n, --name NAME     the genome's name in the header (default: the file's)\n"
            "  -h, --help          this text\n"
            "\n"
            "Exit status: 0 written, 1 cannot write, 2 bad genome or flags (nothing written).\n");
}

int cmd_export(int argc, char **argv)
{
    static const struct option opts[] = {
        {"output", required_argument, NULL, 'o'},
        {"name", required_argument, NULL, 'n'},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    const char *out_path = NULL, *name = NULL, *in_path;
    char default_path[sizeof EXPORT_DEFAULT_DIR + IO_GENOME_NAME_MAX + 4];
    char err[512];
    io_genome_meta_t meta;
    gnp_genome_t g;
    char *text;
    int c, rc;

    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "o:n:h", opts, NULL)) != -1) {
        switch (c) {
        case 'o':
            out_path = optarg;
            break;
        case 'n':
            name = optarg;
            break;
        case 'h':
            usage(stdout);
            return CLI_OK;
        default:
            fprintf(stderr, "gnp export: bad option '%s'\n", argv[optind - 1]);
            usage(stderr);
            return CLI_BAD_INPUT;
        }
    }
    if (argc - optind != 1) {
        fprintf(stderr, "gnp export: expected one genome file, got %d\n", argc - optind);
        usage(stderr);
        return CLI_BAD_INPUT;
    }
    in_path = argv[optind];

    io_genome_meta_init(&meta);
    if (io_genome_load(in_path, &g, &meta, err, sizeof err) != 0) {
        fprintf(stderr, "gnp export: %s\n", err);
        io_genome_meta_free(&meta);
        return CLI_BAD_INPUT;
    }
    if (name != NULL) {
        if (strlen(name) >= sizeof meta.name) {
            fprintf(stderr, "gnp export: --name: longer than %d characters\n",
                    IO_GENOME_NAME_MAX - 1);
            io_genome_meta_free(&meta);
            return CLI_BAD_INPUT;
        }
        strcpy(meta.name, name);
        if (io_genome_meta_check(&meta, err, sizeof err) != 0) {
            fprintf(stderr, "gnp export: --name: %s\n", err);
            io_genome_meta_free(&meta);
            return CLI_BAD_INPUT;
        }
    }
    if (out_path == NULL) {
        /* The default directory is part of the layout: make it if missing. */
        if (mkdir(EXPORT_DEFAULT_DIR, 0755) != 0 && errno != EEXIST) {
            fprintf(stderr, "gnp export: cannot create %s/: %s\n", EXPORT_DEFAULT_DIR,
                    strerror(errno));
            io_genome_meta_free(&meta);
            return CLI_FAILED;
        }
        snprintf(default_path, sizeof default_path, "%s/%s.h", EXPORT_DEFAULT_DIR, meta.name);
        out_path = default_path;
    }
    if (io_file_same(in_path, out_path)) {
        fprintf(stderr, "gnp export: -o %s is the input genome file itself: refusing to overwrite it\n",
                out_path);
        return CLI_BAD_INPUT;
    }
    /* Header generation can still reject the metadata (a fitness too large
     * for the ppm macro): that is bad input, not an I/O error. */
    text = io_export_header_text(&g, &meta, in_path, err, sizeof err);
    io_genome_meta_free(&meta);
    if (text == NULL) {
        fprintf(stderr, "gnp export: %s: %s\n", in_path, err);
        return CLI_BAD_INPUT;
    }
    rc = io_file_write_atomic(out_path, text, strlen(text), err, sizeof err);
    free(text);
    if (rc != 0) {
        fprintf(stderr, "gnp export: %s\n", err);
        return CLI_FAILED;
    }
    if (isatty(fileno(stderr))) {
        fprintf(stderr, "gnp export: wrote %s\n", out_path);
    }
    return CLI_OK;
}
