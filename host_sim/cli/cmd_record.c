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
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cli_args.h"
#include "cli/cli_data.h"
#include "cli/cli_learning.h"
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
        gnp_wheels_t w;
        w.right = (int8_t)((int)gnp_rng_below(rng, 2 * GNP_SPEED_MAX + 1) - GNP_SPEED_MAX);
        w.left = (int8_t)((int)gnp_rng_below(rng, 2 * GNP_SPEED_MAX + 1) - GNP_SPEED_MAX);
        s->reward = gnp_reward_q12(s->sensors, w);
    }
}

/* The episode's rows as trace steps, each checked by replaying it into a
 * fresh agent (check): it must choose the episode's own wheel speeds. */
static int trace_of_rows(const gnp_genome_t *genome, const gnp_learning_t *learn, const sim_trace_row_t *rows,
                         uint32_t steps, gnp_agent_t *check, io_trace_t *trace)
{
    gnp_fault_t fault;
    char err[512];
    uint32_t k;
    if (gnp_agent_init(check, genome, learn, trace->header.seed, &fault) != GNP_OK) {
        fprintf(stderr, "gnp record: genome rejected: %s\n", gnp_status_name(fault.status));
        return -1;
    }
    for (k = 0; k < steps; k++) {
        gnp_trace_step_t s;
        gnp_wheels_t w;
        memcpy(s.sensors, rows[k].sensors, sizeof s.sensors);
        s.reward = rows[k].reward_in_q12;
        w = gnp_agent_step(check, s.sensors, s.reward);
        if (w.left != rows[k].left || w.right != rows[k].right) {
            fprintf(stderr, "gnp record: step %u: replay gives (%d, %d), the episode (%d, %d)\n", (unsigned)k,
                    w.left, w.right, rows[k].left, rows[k].right);
            return -1;
        }
        if (io_trace_append(trace, &s, err, sizeof err) != 0) {
            fprintf(stderr, "gnp record: %s\n", err);
            return -1;
        }
    }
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
    if (trace_of_rows(genome, learn, rows, steps, check, trace) != 0) {
        io_trace_free(trace);
        goto done;
    }
    rc = CLI_OK;
done:
    sim_world_destroy(world);
    free(check);
    free(rows);
    free(arena);
    return rc;
}

static const cli_option_t options[] = {
    {CLI_F_GENOME, "genome the trace is for (its name and checksum)"},
    {CLI_F_ARENA, "record a simulated episode in this arena (file or shipped\nname)"},
    {CLI_F_START, "the arena's start pose (default: its first)"},
    {CLI_F_SIGMA, "sensor noise of the episode (default 50)"},
    {CLI_F_SYNTHETIC, "random sensors and rewards from --trace-seed"},
    {CLI_F_STEPS, "control steps (default 1000)"},
    {CLI_F_SEED, "synthetic: the agent's seed; episode: the episode\n"
                 "seed (noise and agent seeds derive from it) (default 1)"},
    {CLI_F_TRACE_SEED, "seed of the synthetic data (default: --seed)"},
    {CLI_F_METHOD, "tsrl (default), rl or gnp"},
    {CLI_F_CASE, "case A's rates (the default) or case B's"},
    {CLI_F_EPSILON, "exploration, 0..1 (default 0.01)"},
    {CLI_F_ALPHA, "learning rate, 0..1 (default 0.10)"},
    {CLI_F_GAMMA, "discount, 0..1 (default 0.9)"},
    {CLI_F_NO_LEARNING, "no learning during the replay"},
    {CLI_F_FIXED_STAGES, "GNP_FIX_* bits for ablations, 0..3 (default: the\nmethod's)"},
    {CLI_F_OUTPUT, "trace file to write"},
    {CLI_F_COUNT, NULL},
};

static const cli_alias_t aliases[] = {
    {"--learning", CLI_F_NO_LEARNING, "on|off", "--no-learning for off (on is the default)"},
    {NULL, CLI_F_COUNT, NULL, NULL},
};

const cli_spec_t cmd_record_spec = {
    .name = "record",
    .summary = "write a sensor trace for replay on the host and in QEMU",
    .usage = "--genome FILE (--arena FILE | --synthetic) [options] -o TRACE",
    .about = "Write a sensor trace (format: docs/firmware.md) for gnp replay and the\n"
             "emulator images.",
    .options = options,
    .aliases = aliases,
    .after = "Exit status: 0 written, 1 failed (I/O, or the replay check), 2 bad input.",
    .max_operands = 0,
};

typedef struct {
    const char *genome_path, *out_path, *start_name;
    char arena_path[PATH_MAX]; /* "": --synthetic */
    double sigma;
    bool sigma_set, synthetic, trace_seed_set, fixed_set;
    uint32_t steps, seed, trace_seed, fixed;
    cli_learning_t learning;
} record_opts_t;

static int on_flag(void *ctx, cli_flag_t flag, const char *value)
{
    record_opts_t *o = ctx;
    switch (flag) {
    case CLI_F_GENOME: o->genome_path = value; return 0;
    case CLI_F_OUTPUT: o->out_path = value; return 0;
    case CLI_F_SYNTHETIC: o->synthetic = true; return 0;
    case CLI_F_ARENA: return cli_data_arena("record", value, o->arena_path, sizeof o->arena_path);
    case CLI_F_START: o->start_name = value; return 0;
    case CLI_F_SIGMA:
        o->sigma_set = true;
        return cli_arg_real("record", flag, value, 0.0, CLI_SIGMA_MAX, &o->sigma);
    case CLI_F_STEPS: return cli_arg_u32("record", flag, value, 0, IO_TRACE_MAX_STEPS, "a count", &o->steps);
    case CLI_F_SEED: return cli_arg_u32("record", flag, value, 0, UINT32_MAX, "a seed", &o->seed);
    case CLI_F_TRACE_SEED:
        o->trace_seed_set = true;
        return cli_arg_u32("record", flag, value, 0, UINT32_MAX, "a seed", &o->trace_seed);
    case CLI_F_FIXED_STAGES:
        o->fixed_set = true;
        return cli_arg_u32("record", flag, value, 0, GNP_FIX_SUBNODE | GNP_FIX_CONNECTION, "a set of GNP_FIX_* bits",
                           &o->fixed);
    default: return cli_learning_flag(&o->learning, "record", flag, value);
    }
}

static int parse(int argc, char **argv, record_opts_t *o, gnp_learning_t *learn)
{
    const gnp_learning_t implementation = GNP_LEARNING_IMPLEMENTATION;
    int first, rc;
    memset(o, 0, sizeof *o);
    o->sigma = 50.0;
    o->steps = 1000;
    o->seed = 1;
    cli_learning_init(&o->learning);
    rc = cli_parse(&cmd_record_spec, argc, argv, on_flag, o, &first);
    if (rc != CLI_CONTINUE) {
        return rc;
    }
    if (o->genome_path == NULL || o->out_path == NULL) {
        fprintf(stderr, "gnp record: need --genome and --output (gnp record --help)\n");
        return CLI_BAD_INPUT;
    }
    if (o->synthetic == (o->arena_path[0] != '\0')) {
        fprintf(stderr, "gnp record: give exactly one of --arena FILE and --synthetic\n");
        return CLI_BAD_INPUT;
    }
    if (o->synthetic && (o->start_name != NULL || o->sigma_set)) {
        fprintf(stderr, "gnp record: --start and --sigma need --arena\n");
        return CLI_BAD_INPUT;
    }
    {
        const char *inputs[] = {o->genome_path, o->arena_path};
        if (cli_check_output("record", o->out_path, inputs, 2) != 0) {
            return CLI_BAD_INPUT;
        }
    }
    *learn = implementation;
    cli_learning_apply(&o->learning, learn);
    if (o->fixed_set) {
        learn->fixed_stages = (uint8_t)o->fixed;
    }
    return CLI_CONTINUE;
}

/* The synthetic trace: o->steps rows from the trace seed's generator. */
static int record_synthetic(const record_opts_t *o, const char *name, uint32_t checksum,
                            const gnp_learning_t *learn, io_trace_t *trace)
{
    gnp_rng_t rng;
    char err[512];
    uint32_t k;
    io_trace_init(trace, name, checksum, o->seed, learn);
    gnp_rng_seed(&rng, o->trace_seed_set ? o->trace_seed : o->seed);
    for (k = 0; k < o->steps; k++) {
        gnp_trace_step_t s;
        synth_step(&rng, &s);
        if (io_trace_append(trace, &s, err, sizeof err) != 0) {
            fprintf(stderr, "gnp record: %s\n", err);
            io_trace_free(trace);
            return CLI_FAILED;
        }
    }
    return CLI_OK;
}

int cmd_record(int argc, char **argv)
{
    record_opts_t o;
    gnp_learning_t learn;
    gnp_genome_t *genome;
    io_genome_meta_t meta;
    io_trace_t trace;
    char err[512];
    int rc = parse(argc, argv, &o, &learn);

    if (rc != CLI_CONTINUE) {
        return rc;
    }
    genome = calloc(1, sizeof *genome);
    if (genome == NULL) {
        fprintf(stderr, "gnp record: out of memory\n");
        return CLI_FAILED;
    }
    io_genome_meta_init(&meta);
    if (io_genome_load(o.genome_path, genome, &meta, err, sizeof err) != 0) {
        fprintf(stderr, "gnp record: %s\n", err);
        io_genome_meta_free(&meta);
        free(genome);
        return CLI_BAD_INPUT;
    }
    rc = o.synthetic ? record_synthetic(&o, meta.name, genome->checksum, &learn, &trace)
                     : record_episode(o.arena_path, o.start_name, o.sigma, genome, meta.name, &learn, o.steps,
                                      o.seed, &trace);
    io_genome_meta_free(&meta);
    free(genome);
    if (rc != CLI_OK) {
        return rc;
    }
    if (io_trace_save(o.out_path, &trace, err, sizeof err) != 0) {
        fprintf(stderr, "gnp record: %s\n", err);
        rc = CLI_FAILED;
    }
    io_trace_free(&trace);
    return rc;
}
