/*
 * test_trace_genome.c - writes the genome files the trace and emulator
 * tests replay (make emu-test, make firmware-bench), so they need no trained
 * genome:
 *
 *   test_trace_genome random SEED FILE   a random valid 61-node genome
 *   test_trace_genome worst FILE         the worst case of gnp_agent.h: only
 *                                        judgment nodes, so every step runs
 *                                        GNP_MAX_NODES_PER_STEP - 1 of them
 *
 * Exit 0, or 2 with a message on bad arguments.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gnp_test_util.h"
#include "io/io_genome.h"

static void worst_case(gnp_genome_t *g, test_rng_t *rng)
{
    unsigned i, ip, r;
    /* Start from a random genome for the connections and Q values, then
     * make every node a judgment over the widest ramp: every sensor value
     * between 1 and 1022 needs the fuzzy draw's comparison. */
    test_genome_random(g, GNP_MAX_NODES, rng, 4096);
    for (i = 1; i < GNP_MAX_NODES; i++) {
        g->node[i].kind = GNP_NODE_JUDGMENT;
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            gnp_subnode_t *s = &g->node[i].sub[ip];
            s->function = (uint8_t)((i + ip) % GNP_SENSORS);
            s->param[GNP_PARAM_BETA] = 0;
            s->param[GNP_PARAM_ALPHA] = GNP_SENSOR_MAX;
            for (r = 0; r < GNP_CONNECTIONS; r++) {
                s->branch[1].target[r] = (uint8_t)test_rng_int(rng, 1, GNP_MAX_NODES - 1);
                s->branch[1].q[r] = (gnp_q12_t)test_rng_int(rng, -4096, 4096);
            }
        }
    }
    g->checksum = gnp_genome_checksum(g);
}

int main(int argc, char **argv)
{
    gnp_genome_t g;
    io_genome_meta_t meta;
    test_rng_t rng = {12345};
    const char *path;
    char err[512];
    int rc;

    io_genome_meta_init(&meta);
    if (argc == 4 && strcmp(argv[1], "random") == 0) {
        char *end;
        unsigned long seed;
        errno = 0;
        seed = strtoul(argv[2], &end, 10);
        if (errno != 0 || *end != '\0' || end == argv[2]) {
            fprintf(stderr, "test_trace_genome: SEED '%s' is not an integer\n", argv[2]);
            return 2;
        }
        rng.s = seed;
        test_genome_random(&g, GNP_MAX_NODES, &rng, 4096);
        snprintf(meta.name, sizeof meta.name, "emu-random-%lu", seed);
        meta.seed = seed;
        path = argv[3];
    } else if (argc == 3 && strcmp(argv[1], "worst") == 0) {
        worst_case(&g, &rng);
        snprintf(meta.name, sizeof meta.name, "emu-worst-case");
        path = argv[2];
    } else {
        fprintf(stderr, "usage: test_trace_genome random SEED FILE | worst FILE\n");
        return 2;
    }
    rc = io_genome_save(path, &g, &meta, err, sizeof err);
    if (rc != 0) {
        fprintf(stderr, "test_trace_genome: %s\n", err);
    }
    io_genome_meta_free(&meta);
    return rc == 0 ? 0 : 1;
}
