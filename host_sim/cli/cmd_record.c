/*
 * cmd_record.c - `gnp record`: write a sensor trace for `gnp replay` and
 * the emulator images.
 *
 * --arena runs one simulated episode (sim_episode_run, the same runner as
 * training and evaluation) and records, per step, the sensors and reward
 * the agent was fed; the trace's seed is the episode's agent seed, so a
 * replay reproduces the episode's wheel speeds exactly (checked here before
 * the trace is written).
 *
 * --synthetic draws the sensors and rewards from a seeded generator instead
 * of a simulated episode.  That is a harder test of bit-identity than a
 * real episode: it visits every sensor value, the fuzzy thresholds' edges,
 * values above 1023 (which the core clamps) and rewards up to the Q3.12
 * limits, which a robot near a wall rarely produces.
 */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "gnp/gnp_reward.h"
#include "gnp/gnp_rng.h"
#include "io/io_genome.h"
#include "io/io_trace.h"
#include "sim/sim_arena.h"
#include "sim/sim_episode.h"
#include "sim/sim_world.h"

/* Sensor values where the core's arithmetic changes behaviour: zero, the
 * reward's near-wall limits, the top of the range and beyond it. */
static const uint16_t edge_values[] = {0, 1, 99, 100, 101, 999, 1000, 1001, 1022, 1023, 1024, 65535};
#define N_EDGES (sizeof edge_values / sizeof edge_values[0])

static void synth_step(gnp_rng_t *rng, gnp_trace_step_t *s)
{
    unsigned k;
    uint32_t mode;
    for (k = 0; k < GNP_SENSORS; k++) {
        s->sensors[k] = gnp_rng_below(rng, 8) == 0
                            ? edge_values[gnp_rng_below(rng, N_EDGES)]
                            : (uint16_t)gnp_rng_below(rng, GNP_SENSOR_MAX + 1);
    }
    /* Mostly the reward a robot would compute for some wheel speeds; now
     * and then any Q3.12 value, the extremes included, to drive the Sarsa
     * updates into saturation. */
    mode = gnp_rng_below(rng, 16);
    if (mode == 0) {
        s->reward = (gnp_q12_t)((int32_t)gnp_rng_below(rng, 65536) - 32768);
    } else if (mode == 1) {
        s->reward = gnp_rng_below(rng, 2) != 0 ? GNP_Q12_MAX : GNP_Q12_MIN;
    } else {
        int right = (int)gnp_rng_below(rng, 2 * GNP_SPEED_MAX + 1) - GNP_SPEED_MAX;
        int left = (int)gnp_rng_below(rng, 2 * GNP_SPEED_MAX + 1) - GNP_SPEED_MAX;
        s->reward = gnp_reward_q12(s->sensors, right, left);
    }
}

static int parse_u32(const char *flag, const char *text, uint32_t *out)
{
    uint64_t v;
    if (cli_parse_u64(text, UINT32_MAX, &v) != 0) {
        fprintf(stderr, "gnp record: %s: '%s' is not an integer 0..4294967295\n", flag, text);
        return -1;
    }
    *out = (uint32_t)v;
    return 0;
}

static int parse_rate(const char *flag, const char *text, gnp_p15_t *out)
{
    double v;
    if (cli_parse_real(text, 0.0, 1.0, &v) != 0) {
        fprintf(stderr, "gnp record: %s: '%s' is not a number in [0, 1]\n", flag, text);
        return -1;
    }
    *out = sim_p15_from_real(v);
    return 0;
}

/*
 * One simulated episode into *trace (initialised here).  The replay check:
 * a fresh agent fed the recorded rows must return the episode's own wheel
 * speeds, or the trace would not be the episode.
 */
static int record_episode(const char *arena_path, const char *start_name, double sigma,
                          const gnp_genome_t *genome, const char *name,
                          const gnp_learning_t *learn, uint32_t steps, uint32_t seed,
                          io_trace_t *trace)
{
    sim_arena_t *arena = malloc(sizeof *arena);
    sim_trace_row_t *rows = malloc((size_t)(steps ? steps : 1u) * sizeof *rows);
    gnp_agent_t *check = malloc(sizeof *check);
    sim_world_t *world = NULL;
    const sim_start_t *start;
    sim_episode_t ep = sim_episode_default();
    sim_episode_status_t st;
    gnp_fault_t fault;
    char err[512];
    uint32_t k;
    int rc = CLI_FAILED;

    if (arena == NULL || rows == NULL || check == NULL) {
        fprintf(stderr, "gnp record: out of memory\n");
        goto done;
    }
    if (sim_arena_load(arena, arena_path, err, sizeof err) != 0) {
        fprintf(stderr, "gnp record: %s\n", err);
        rc = CLI_BAD_INPUT;
        goto done;
    }
    start = start_name != NULL ? sim_arena_find_start(arena, start_name)
                               : (arena->n_starts > 0 ? &arena->start[0] : NULL);
    if (start == NULL) {
        fprintf(stderr, "gnp record: %s: no start pose%s%s\n", arena_path,
                start_name != NULL ? " named " : "", start_name != NULL ? start_name : "");
        rc = CLI_BAD_INPUT;
        goto done;
    }
    world = sim_world_create(arena, SIM_IR_DEFAULT);
    if (world == NULL) {
        fprintf(stderr, "gnp record: out of memory for the world\n");
        goto done;
    }
    ep.genome = genome;
    ep.learn = *learn;
    ep.start = start->pose;
    ep.steps = steps;
    ep.noise_sigma = sigma;
    ep.seed = seed;
    st = sim_episode_run(world, &ep, NULL, rows, NULL, &fault);
    if (st != SIM_EPISODE_OK) {
        fprintf(stderr, "gnp record: %s: the episode did not run (%s)\n", arena_path,
                st == SIM_EPISODE_BAD_START ? "start pose over a wall or outside"
                                            : gnp_status_name(fault.status));
        rc = CLI_BAD_INPUT;
        goto done;
    }
    io_trace_init(trace, name, genome->checksum, sim_episode_agent_seed(seed), learn);
    if (gnp_agent_init(check, genome, learn, trace->header.seed, &fault) != GNP_OK) {
        fprintf(stderr, "gnp record: genome rejected: %s\n", gnp_status_name(fault.status));
        goto done;
    }
    for (k = 0; k < steps; k++) {
        gnp_trace_step_t s;
        gnp_wheels_t w;
        memcpy(s.sensors, rows[k].sensors, sizeof s.sensors);
        s.reward = rows[k].reward_in_q12;
        w = gnp_agent_step(check, s.sensors, s.reward);
        if (w.left != rows[k].left || w.right != rows[k].right) {
            fprintf(stderr, "gnp record: step %u: replay gives (%d, %d), the episode (%d, %d)\n",
                    (unsigned)k, w.left, w.right, rows[k].left, rows[k].right);
            io_trace_free(trace);
            goto done;
        }
        if (io_trace_append(trace, &s, err, sizeof err) != 0) {
            fprintf(stderr, "gnp record: %s\n", err);
            io_trace_free(trace);
            goto done;
        }
    }
    rc = CLI_OK;
done:
    sim_world_destroy(world);
    free(check);
    free(rows);
    free(arena);
    return rc;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: gnp record --genome FILE (--arena FILE | --synthetic) [options] -o TRACE\n"
               "  Write a sensor trace (format: docs/firmware.md) for gnp replay and the\n"
               "  emulator images.\n"
               "  -g, --genome FILE     genome the trace is for (its name and checksum)\n"
               "  -a, --arena FILE      record a simulated episode in this arena\n"
               "      --start NAME      the arena's start pose (default: its first)\n"
               "      --sigma X         sensor noise of the episode (default 50)\n"
               "      --synthetic       random sensors and rewards from --trace-seed\n"
               "  -n, --steps N         control steps (default 1000)\n"
               "  -s, --seed N          synthetic: the agent's seed; episode: the episode\n"
               "                        seed (noise and agent seeds derive from it) (default 1)\n"
               "      --trace-seed N    seed of the synthetic data (default: --seed)\n"
               "      --learning on|off learning during the replay (default on)\n"
               "      --epsilon X       exploration, 0..1 (default 0.01)\n"
               "      --alpha X         learning rate, 0..1 (default 0.10)\n"
               "      --gamma X         discount, 0..1 (default 0.9)\n"
               "      --fixed-stages N  GNP_FIX_* bits for ablations, 0..3 (default 0)\n"
               "  -o, --output TRACE    trace file to write\n"
               "  -h, --help            this text\n");
}

enum { OPT_SYNTH = 256, OPT_TSEED, OPT_LEARN, OPT_EPS, OPT_ALPHA, OPT_GAMMA, OPT_FIXED, OPT_START,
       OPT_SIGMA };

int cmd_record(int argc, char **argv)
{
    static const struct option opts[] = {
        {"genome", required_argument, NULL, 'g'},   {"synthetic", no_argument, NULL, OPT_SYNTH},
        {"steps", required_argument, NULL, 'n'},    {"seed", required_argument, NULL, 's'},
        {"trace-seed", required_argument, NULL, OPT_TSEED},
        {"learning", required_argument, NULL, OPT_LEARN},
        {"epsilon", required_argument, NULL, OPT_EPS},
        {"alpha", required_argument, NULL, OPT_ALPHA},
        {"gamma", required_argument, NULL, OPT_GAMMA},
        {"fixed-stages", required_argument, NULL, OPT_FIXED},
        {"arena", required_argument, NULL, 'a'},    {"start", required_argument, NULL, OPT_START},
        {"sigma", required_argument, NULL, OPT_SIGMA},
        {"output", required_argument, NULL, 'o'},   {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0}};
    const char *genome_path = NULL, *out_path = NULL, *arena_path = NULL, *start_name = NULL;
    double sigma = 50.0;
    uint32_t steps = 1000, seed = 1, trace_seed = 0, fixed = 0, k;
    int synthetic = 0, have_tseed = 0, c;
    gnp_learning_t learn;
    gnp_genome_t *genome;
    io_genome_meta_t meta;
    io_trace_t trace;
    gnp_rng_t rng;
    char err[512];

    memset(&learn, 0, sizeof learn);
    learn.epsilon = GNP_P15_RATIO(1, 100);
    learn.alpha = GNP_P15_RATIO(10, 100);
    learn.gamma = GNP_P15_RATIO(9, 10);
    learn.learning = true;
    optind = 1;
    while ((c = getopt_long(argc, argv, "g:a:n:s:o:h", opts, NULL)) != -1) {
        int bad = 0;
        switch (c) {
        case 'g': genome_path = optarg; break;
        case 'o': out_path = optarg; break;
        case OPT_SYNTH: synthetic = 1; break;
        case 'a': arena_path = optarg; break;
        case OPT_START: start_name = optarg; break;
        case OPT_SIGMA: {
            if (cli_parse_real(optarg, 0.0, 1000.0, &sigma) != 0) {
                fprintf(stderr, "gnp record: --sigma: '%s' is not a number in [0, 1000]\n", optarg);
                bad = -1;
            }
            break;
        }
        case 'n': bad = parse_u32("--steps", optarg, &steps); break;
        case 's': bad = parse_u32("--seed", optarg, &seed); break;
        case OPT_TSEED:
            bad = parse_u32("--trace-seed", optarg, &trace_seed);
            have_tseed = 1;
            break;
        case OPT_LEARN:
            if (strcmp(optarg, "on") == 0 || strcmp(optarg, "off") == 0) {
                learn.learning = strcmp(optarg, "on") == 0;
            } else {
                fprintf(stderr, "gnp record: --learning: '%s' is not on or off\n", optarg);
                bad = -1;
            }
            break;
        case OPT_EPS: bad = parse_rate("--epsilon", optarg, &learn.epsilon); break;
        case OPT_ALPHA: bad = parse_rate("--alpha", optarg, &learn.alpha); break;
        case OPT_GAMMA: bad = parse_rate("--gamma", optarg, &learn.gamma); break;
        case OPT_FIXED:
            bad = parse_u32("--fixed-stages", optarg, &fixed);
            if (bad == 0 && fixed > (GNP_FIX_SUBNODE | GNP_FIX_CONNECTION)) {
                fprintf(stderr, "gnp record: --fixed-stages: %u is not 0..3\n", (unsigned)fixed);
                bad = -1;
            }
            learn.fixed_stages = (uint8_t)fixed;
            break;
        case 'h': usage(stdout); return CLI_OK;
        default: usage(stderr); return CLI_BAD_INPUT;
        }
        if (bad != 0) {
            return CLI_BAD_INPUT;
        }
    }
    if (genome_path == NULL || out_path == NULL || optind != argc) {
        fprintf(stderr, "gnp record: need --genome and --output, and no other arguments\n");
        usage(stderr);
        return CLI_BAD_INPUT;
    }
    if (synthetic == (arena_path != NULL)) {
        fprintf(stderr, "gnp record: give exactly one of --arena FILE and --synthetic\n");
        return CLI_BAD_INPUT;
    }
    if (synthetic && (start_name != NULL || sigma != 50.0)) {
        fprintf(stderr, "gnp record: --start and --sigma need --arena\n");
        return CLI_BAD_INPUT;
    }
    if (steps > IO_TRACE_MAX_STEPS) {
        fprintf(stderr, "gnp record: --steps: at most %u\n", (unsigned)IO_TRACE_MAX_STEPS);
        return CLI_BAD_INPUT;
    }

    genome = calloc(1, sizeof *genome);
    if (genome == NULL) {
        fprintf(stderr, "gnp record: out of memory\n");
        return CLI_FAILED;
    }
    io_genome_meta_init(&meta);
    if (io_genome_load(genome_path, genome, &meta, err, sizeof err) != 0) {
        fprintf(stderr, "gnp record: %s\n", err);
        free(genome);
        return CLI_BAD_INPUT;
    }
    if (arena_path != NULL) {
        int rc = record_episode(arena_path, start_name, sigma, genome, meta.name, &learn, steps,
                                seed, &trace);
        io_genome_meta_free(&meta);
        free(genome);
        if (rc != CLI_OK) {
            return rc;
        }
    } else {
        io_trace_init(&trace, meta.name, genome->checksum, seed, &learn);
        io_genome_meta_free(&meta);
        free(genome);
        gnp_rng_seed(&rng, have_tseed ? trace_seed : seed);
        for (k = 0; k < steps; k++) {
            gnp_trace_step_t s;
            synth_step(&rng, &s);
            if (io_trace_append(&trace, &s, err, sizeof err) != 0) {
                fprintf(stderr, "gnp record: %s\n", err);
                io_trace_free(&trace);
                return CLI_FAILED;
            }
        }
    }
    if (io_trace_save(out_path, &trace, err, sizeof err) != 0) {
        fprintf(stderr, "gnp record: %s\n", err);
        io_trace_free(&trace);
        return CLI_FAILED;
    }
    io_trace_free(&trace);
    return CLI_OK;
}
