/* gnp_main.c - the gnp program: dispatches to its subcommands (see cli.h). */
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "gnp/gnp_config.h"
#include "gnp/gnp_genome.h"
/* GNP_GIT_DESCRIPTION: `git describe --always --dirty` when the program was
 * built, written by the Makefile into the build directory. */
#include "gnp_version.h"

int cmd_version(int argc, char **argv)
{
    (void)argc;
    (void)argv;
    printf("gnp (GNP-TSRL) %s, built from %s\n", GNP_PROGRAM_VERSION, GNP_GIT_DESCRIPTION);
    printf("genome format %d, %d nodes max, m=%d, w=%d\n", GNP_GENOME_FORMAT_VERSION, GNP_MAX_NODES,
           GNP_SUBNODES, GNP_CONNECTIONS);
    return CLI_OK;
}

/* Each subcommand adds its line here. */
static const cli_command_t commands[] = {
    {"version", cmd_version, "the program's version, its commit, the genome format and capacities"},
    {"eval", cmd_eval, "implementation phase: trained genomes learn on-line in an unseen arena"},
    {"train", cmd_train, "evolve GNP-TSRL genomes: run directory with log, checkpoints, best genome"},
    {"export", cmd_export, "genome file -> C header for the firmware (genomes/<name>.h)"},
    {"validate", cmd_validate, "load and check genome files, print a summary of each"},
    {"record", cmd_record, "write a sensor trace for replay on the host and in QEMU"},
    {"replay", cmd_replay, "replay a trace through the control step, write wheels and Q tables"},
    {"run", cmd_run, "run a genome in an arena for N steps, write the trajectory CSV"},
    {"bench", cmd_bench, "robot steps per second of the training workload, 1 thread and all"},
};

static void usage(FILE *out)
{
    size_t k;
    fprintf(out, "usage: gnp <command> [options]   (gnp <command> --help for its options)\n");
    fprintf(out, "       gnp --version | -V\n\n");
    for (k = 0; k < sizeof commands / sizeof commands[0]; k++) {
        fprintf(out, "  %-10s %s\n", commands[k].name, commands[k].summary);
    }
}

int main(int argc, char **argv)
{
    size_t k;
    if (argc < 2 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? CLI_BAD_INPUT : CLI_OK;
    }
    if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "-V") == 0) {
        return cmd_version(argc - 1, argv + 1);
    }
    for (k = 0; k < sizeof commands / sizeof commands[0]; k++) {
        if (strcmp(argv[1], commands[k].name) == 0) {
            return commands[k].run(argc - 1, argv + 1);
        }
    }
    fprintf(stderr, "gnp: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return CLI_BAD_INPUT;
}
