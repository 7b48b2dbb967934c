/* cmd_run.c - `gnp run`: one genome, one arena, one episode; writes the
 * per-step trajectory CSV (docs/simulator.md) that analysis/
 * plot_trajectory.py draws over the arena's walls. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cli_args.h"
#include "cli/cli_data.h"
#include "cli/cli_learning.h"
#include "cli/cli_model.h"
#include "ga/ga_ops.h"
#include "io/io_file.h"
#include "io/io_firmware.h"
#include "io/io_genome.h"
#include "io/io_trace.h"
#include "sim/sim_episode.h"
#include "sim/sim_world.h"

#define PI 3.14159265358979323846

static const cli_option_t options[] = {
    {CLI_F_GENOME, "genome file (docs/genome-format.md)"},
    {CLI_F_OUTPUT, "trajectory CSV to write"},
    {CLI_F_ARENA, "arena file or shipped arena name (default: training)"},
    {CLI_F_START, "named start pose of the arena (default: its first)"},
    {CLI_F_POSE, "start pose in mm and degrees instead"},
    {CLI_F_STEPS, "robot steps of 100 ms (default 1000)"},
    {CLI_F_SIGMA, "sensor noise sigma (default 50, the paper's)"},
    {CLI_F_SEED, "episode seed: noise and the agent's PRNG (default 1)"},
    {CLI_F_CASE, "learning of the paper's case A (eps 0.01, alpha 0.10,\nthe default) or B (eps 0.15, "
                 "alpha 0.70); gamma 0.9"},
    {CLI_F_EPSILON, "exploration, 0..1 (overrides the case's)"},
    {CLI_F_ALPHA, "learning rate, 0..1 (overrides the case's)"},
    {CLI_F_GAMMA, "discount rate, 0..1 (default 0.9)"},
    {CLI_F_NO_LEARNING, NULL},
    {CLI_F_RESET_Q, NULL},
    {CLI_F_METHOD, "tsrl (default), rl (single-stage: connection 0 always)\nor gnp (plain GNP: sub node 0, "
                   "connection 0, no learning)"},
    CLI_MODEL_OPTIONS,
    {CLI_F_FIRMWARE, "closed loop: the robot firmware image (robot_main.c on\n"
                     "port_semihost.c, built with this genome: make closed-loop)\n"
                     "chooses the wheel speeds under QEMU; the CSV equals the\n"
                     "host run's byte for byte (docs/firmware.md)"},
    {CLI_F_MACHINE, "QEMU machine for --firmware: " IO_FIRMWARE_MACHINES ", the default"},
    {CLI_F_COUNT, NULL},
};

/* -s was the sigma here; it is the seed in every other command. */
static const cli_alias_t aliases[] = {{"-s", CLI_F_SIGMA, NULL, NULL}, {NULL, CLI_F_COUNT, NULL, NULL}};

const cli_spec_t cmd_run_spec = {
    .name = "run",
    .summary = "run a genome in an arena for N steps, write the trajectory CSV",
    .usage = "-g GENOME.json -o TRAJECTORY.csv [options]",
    .about = "Run the genome's agent (learning on-line) in an arena for N steps and write\n"
             "one CSV row per step: pose, the 8 sensor values and reward it was fed, the\n"
             "wheel speeds it chose, the score it earned and the learning signal.  Prints\n"
             "the fitness (mean score, the paper's eq. 8) and the behaviour metrics (steps\n"
             "5-40 mm from a wall, mean distance, wall length passed along, laps of the\n"
             "outer wall, contacts; docs/experiments.md) on stdout.",
    .options = options,
    .aliases = aliases,
    .after = "Exit status: 0 done, 1 the output could not be written, 2 bad input.",
    .min_operands = 0,
    .max_operands = 0,
};

typedef struct {
    const char *genome_path, *out_path, *start_name, *pose_text, *firmware, *machine;
    char arena_path[PATH_MAX];
    uint64_t steps, seed;
    double sigma;
    bool reset_q;
    cli_learning_t learning;
    cli_model_t model; /* the flags' part */
} run_opts_t;

static int on_flag(void *ctx, cli_flag_t flag, const char *value)
{
    run_opts_t *o = ctx;
    switch (flag) {
    case CLI_F_GENOME: o->genome_path = value; return 0;
    case CLI_F_OUTPUT: o->out_path = value; return 0;
    case CLI_F_ARENA: return cli_data_arena("run", value, o->arena_path, sizeof o->arena_path);
    case CLI_F_START: o->start_name = value; return 0;
    case CLI_F_POSE: o->pose_text = value; return 0;
    case CLI_F_STEPS: return cli_arg_u64("run", flag, value, 1, 10000000, "a count", &o->steps);
    case CLI_F_SIGMA: return cli_arg_real("run", flag, value, 0, CLI_SIGMA_MAX, &o->sigma);
    case CLI_F_SEED: return cli_arg_u64("run", flag, value, 0, UINT64_MAX, "a seed", &o->seed);
    case CLI_F_RESET_Q: o->reset_q = true; return 0;
    case CLI_F_FIRMWARE: o->firmware = value; return 0;
    case CLI_F_MACHINE: o->machine = value; return 0;
    default:
        if (cli_learning_takes(flag)) {
            return cli_learning_flag(&o->learning, "run", flag, value);
        }
        return cli_model_flag(&o->model, "run", flag, value);
    }
}

/* Flags, then what they must say together; the outputs checked before any work. */
static int parse(int argc, char **argv, run_opts_t *o)
{
    int first, rc;
    memset(o, 0, sizeof *o);
    o->steps = 1000;
    o->seed = 1;
    o->sigma = 50.0;
    cli_learning_init(&o->learning);
    cli_model_init(&o->model);
    rc = cli_parse(&cmd_run_spec, argc, argv, on_flag, o, &first);
    if (rc != CLI_CONTINUE) {
        return rc;
    }
    if (o->genome_path == NULL || o->out_path == NULL) {
        fprintf(stderr, "gnp run: --genome and --output are required (gnp run --help)\n");
        return CLI_BAD_INPUT;
    }
    if (o->arena_path[0] == '\0' && cli_data_arena("run", "training", o->arena_path, sizeof o->arena_path) != 0) {
        return CLI_BAD_INPUT;
    }
    if (o->start_name != NULL && o->pose_text != NULL) {
        fprintf(stderr, "gnp run: --start and --pose exclude each other\n");
        return CLI_BAD_INPUT;
    }
    if (o->machine != NULL && o->firmware == NULL) {
        fprintf(stderr, "gnp run: --machine is for --firmware\n");
        return CLI_BAD_INPUT;
    }
    if (o->firmware != NULL && o->reset_q) {
        fprintf(stderr, "gnp run: --firmware and --reset-q exclude each other: the image's genome keeps its Q values\n");
        return CLI_BAD_INPUT;
    }
    {
        const char *inputs[] = {o->genome_path, o->arena_path, o->firmware};
        return cli_check_output("run", o->out_path, inputs, 3) != 0 ? CLI_BAD_INPUT : CLI_CONTINUE;
    }
}

/* The start: --pose, else the arena's --start (default its first). */
static int start_pose(const run_opts_t *o, const sim_arena_t *arena, sim_pose_t *pose, char *label, size_t len)
{
    if (o->pose_text != NULL) {
        double deg;
        char tail;
        /* The same bounds as an arena file's numbers (sim_arena.h), and a
         * heading within +-3600 degrees: beyond that a double no longer
         * holds the angle to the degree.  An unconvertible number fails the
         * count, trailing text the %c, an overflow (+-HUGE_VAL) the bounds. */
        if (sscanf( /* NOLINT(cert-err34-c): conversion errors are caught, see above */
                   o->pose_text, "%lf,%lf,%lf%c", &pose->x, &pose->y, &deg, &tail) != 3 ||
            !(fabs(pose->x) <= SIM_ARENA_COORD_MAX) || !(fabs(pose->y) <= SIM_ARENA_COORD_MAX) ||
            !(fabs(deg) <= 3600.0)) {
            return cli_arg_bad("run", CLI_F_POSE, o->pose_text,
                               "X,Y,DEG (mm, mm, degrees; |X|, |Y| <= 1e6, |DEG| <= 3600)");
        }
        pose->heading = sim_wrap_angle(deg * PI / 180.0);
        snprintf(label, len, "pose");
    } else {
        const sim_start_t *s = o->start_name != NULL ? sim_arena_find_start(arena, o->start_name) : &arena->start[0];
        if (s == NULL) {
            fprintf(stderr, "gnp run: --start: arena %s has no start pose '%s'\n", o->arena_path, o->start_name);
            return CLI_BAD_INPUT;
        }
        *pose = s->pose;
        snprintf(label, len, "%s", s->name);
    }
    return 0;
}

/* The episode the flags describe, with the genome they name (loaded into
 * *genome, its name into *name) and the model it runs under. */
static int setup(const run_opts_t *o, const sim_arena_t *arena, gnp_genome_t *genome, sim_episode_t *ep,
                 cli_model_t *model, char *label, size_t len, char *name, size_t name_len)
{
    io_genome_meta_t meta;
    char err[1024];
    int rc;
    *ep = sim_episode_default();
    if (start_pose(o, arena, &ep->start, label, len) != 0) {
        return CLI_BAD_INPUT;
    }
    io_genome_meta_init(&meta);
    if (io_genome_load(o->genome_path, genome, &meta, err, sizeof err) != 0) {
        fprintf(stderr, "gnp run: %s\n", err);
        io_genome_meta_free(&meta);
        return CLI_BAD_INPUT;
    }
    if (o->reset_q) {
        ga_genome_clear_q(genome);
    }
    rc = cli_model_for(&o->model, meta.config, "run", o->genome_path, model);
    snprintf(name, name_len, "%s", meta.name);
    io_genome_meta_free(&meta);
    if (rc != 0) {
        return CLI_BAD_INPUT;
    }
    cli_learning_apply(&o->learning, &ep->learn);
    ep->genome = genome;
    ep->steps = (uint32_t)o->steps;
    ep->noise_sigma = o->sigma;
    ep->seed = o->seed;
    ep->signal = model->signal;
    ep->score = model->score;
    ep->behaviour = true;
    if (o->firmware != NULL && ep->signal == SIM_SIGNAL_CLEAN) {
        fprintf(stderr, "gnp run: --firmware: the robot firmware learns from the readings it gets "
                        "(--signal noisy or median3), not from noise-free values (clean)\n");
        return CLI_BAD_INPUT;
    }
    return 0;
}

/* The closed loop: the image named by --firmware as the episode's
 * controller, told the episode's genome, seed, learning and signal, which
 * it checks against its own. */
static int start_firmware(const run_opts_t *o, const char *name, sim_episode_t *ep, io_firmware_t **fw)
{
    io_trace_t link;
    char err[1024];
    io_trace_init(&link, name, ep->genome->checksum, sim_episode_agent_seed(ep->seed), &ep->learn);
    link.header.n_steps = ep->steps;
    *fw = io_firmware_start(o->firmware, o->machine != NULL ? o->machine : "microbit", sim_signal_name(ep->signal),
                            &link.header, err, sizeof err);
    if (*fw == NULL) {
        fprintf(stderr, "gnp run: --firmware: %s\n", err);
        return CLI_BAD_INPUT;
    }
    ep->controller = io_firmware_step;
    ep->controller_ctx = *fw;
    return 0;
}

/* The summary on stdout. */
static void report(const run_opts_t *o, const sim_arena_t *arena, const char *label, const sim_episode_t *ep,
                   sim_ir_model_t ir, const sim_episode_result_t *res)
{
    const sim_behaviour_t *b = &res->behaviour;
    printf("fitness %.6f over %u steps (arena %s, start %s, seed %llu); %u steps against a wall; wrote %s\n",
           res->fitness, res->steps, arena->name, label, (unsigned long long)o->seed, res->contact_steps,
           o->out_path);
    printf("behaviour: %.1f %% of steps 5-40 mm from a wall, mean distance %.1f mm, %.1f %% of the wall length "
           "passed along, %.2f laps of the outer wall, contact in %.2f %% of steps\n",
           100.0 * b->band_share, b->mean_wall_mm, 100.0 * b->wall_passed_share, b->outer_laps,
           100.0 * b->contact_share);
    printf("model: ir %s, score %s, signal %s\n", sim_ir_model_name(ir), sim_score_name(ep->score),
           sim_signal_name(ep->signal));
    if (o->firmware != NULL) {
        printf("controller: firmware %s under QEMU -M %s, %u steps in closed loop\n", o->firmware,
               o->machine != NULL ? o->machine : "microbit", res->steps);
    }
}

static int write_csv(const char *path, const char *genome_path, const char *arena_path,
                     const char *start_name, const sim_episode_t *ep, sim_ir_model_t ir,
                     const sim_trace_row_t *trace, const sim_episode_result_t *res)
{
    char *text = NULL, err[1024];
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    uint32_t t;
    int k, ok;
    if (f == NULL) {
        fprintf(stderr, "gnp run: out of memory\n");
        return -1;
    }
    fprintf(f, "# gnp run trajectory (docs/simulator.md): one row per 100 ms robot step\n");
    fprintf(f, "# genome: %s\n# arena: %s\n# start: %s %.6f %.6f %.6f\n", genome_path, arena_path,
            start_name, ep->start.x, ep->start.y, ep->start.heading * 180.0 / PI);
    fprintf(f, "# steps: %u\n# sigma: %g\n# seed: %llu\n", ep->steps, ep->noise_sigma,
            (unsigned long long)ep->seed);
    fprintf(f, "# learning: epsilon %.6f alpha %.6f gamma %.6f %s, fixed stages %u\n",
            (double)ep->learn.epsilon / GNP_P15_ONE, (double)ep->learn.alpha / GNP_P15_ONE,
            (double)ep->learn.gamma / GNP_P15_ONE, ep->learn.learning ? "on" : "off",
            (unsigned)ep->learn.fixed_stages);
    fprintf(f, "# model: ir %s, score %s, signal %s\n", sim_ir_model_name(ir), sim_score_name(ep->score),
            sim_signal_name(ep->signal));
    fprintf(f, "# fitness: %.9f\n", res->fitness);
    fprintf(f, "# behaviour: band_share %.6f mean_wall_mm %.3f wall_passed %.6f outer_laps %.4f "
               "contact_share %.6f\n",
            res->behaviour.band_share, res->behaviour.mean_wall_mm, res->behaviour.wall_passed_share,
            res->behaviour.outer_laps, res->behaviour.contact_share);
    fprintf(f, "step,x_mm,y_mm,heading_rad,s0,s1,s2,s3,s4,s5,s6,s7,reward_in_q12,vL,vR,contact,"
               "reward_q12,reward,signal_q12\n");
    for (t = 0; t < ep->steps; t++) {
        const sim_trace_row_t *r = &trace[t];
        fprintf(f, "%u,%.6f,%.6f,%.9f", r->step, r->x, r->y, r->heading);
        for (k = 0; k < GNP_SENSORS; k++) {
            fprintf(f, ",%u", r->sensors[k]);
        }
        fprintf(f, ",%d,%d,%d,%u,%d,%.9f,%d\n", r->reward_in_q12, r->left, r->right, r->contact,
                r->reward_q12, r->reward, r->signal_q12);
    }
    ok = !ferror(f);
    ok &= fclose(f) == 0;
    if (!ok) {
        fprintf(stderr, "gnp run: out of memory formatting %s\n", path);
        free(text);
        return -1;
    }
    /* Atomic for a regular file; in place for a device, FIFO or "-". */
    ok = io_file_write_atomic(path, text, len, err, sizeof err) == 0;
    free(text);
    if (!ok) {
        fprintf(stderr, "gnp run: %s\n", err);
        return -1;
    }
    return 0;
}

int cmd_run(int argc, char **argv)
{
    static sim_arena_t arena;
    static gnp_genome_t genome;
    run_opts_t o;
    sim_episode_t ep;
    sim_episode_result_t res;
    sim_trace_row_t *trace;
    sim_world_t *world;
    cli_model_t model;
    gnp_fault_t fault;
    io_firmware_t *fw = NULL;
    char err[1024], label[64], name[128];
    sim_episode_status_t st;
    int rc = parse(argc, argv, &o);

    if (rc != CLI_CONTINUE) {
        return rc;
    }
    if (sim_arena_load(&arena, o.arena_path, err, sizeof err) != 0) {
        fprintf(stderr, "gnp run: %s\n", err);
        return CLI_BAD_INPUT;
    }
    if (setup(&o, &arena, &genome, &ep, &model, label, sizeof label, name, sizeof name) != 0) {
        return CLI_BAD_INPUT;
    }
    world = sim_world_create(&arena, model.ir);
    trace = calloc((size_t)o.steps, sizeof *trace);
    if (world == NULL || trace == NULL) {
        fprintf(stderr, "gnp run: out of memory\n");
        sim_world_destroy(world);
        free(trace);
        return CLI_FAILED;
    }
    if (o.firmware != NULL && start_firmware(&o, name, &ep, &fw) != 0) {
        sim_world_destroy(world);
        free(trace);
        return CLI_BAD_INPUT;
    }
    st = sim_episode_run(world, &ep, NULL, trace, &res, &fault);
    sim_world_destroy(world);
    rc = CLI_BAD_INPUT;
    if (fw != NULL) {
        int bad_input;
        /* The image's own verdict first: it may have refused the episode. */
        if (io_firmware_finish(fw, &bad_input, err, sizeof err) != 0 &&
            (st == SIM_EPISODE_OK || st == SIM_EPISODE_CONTROLLER_FAILED)) {
            fprintf(stderr, "gnp run: %s\n", err);
            free(trace);
            return bad_input ? CLI_BAD_INPUT : CLI_FAILED;
        }
    }
    if (st == SIM_EPISODE_BAD_START) {
        fprintf(stderr, "gnp run: start pose (%g, %g) puts the robot over a wall or outside arena %s\n",
                ep.start.x, ep.start.y, o.arena_path);
    } else if (st != SIM_EPISODE_OK) {
        io_genome_fault_text(&genome, &fault, err, sizeof err);
        fprintf(stderr, "gnp run: %s: %s\n", o.genome_path, err);
    } else if (write_csv(o.out_path, o.genome_path, o.arena_path, label, &ep, model.ir, trace, &res) != 0) {
        rc = CLI_FAILED;
    } else {
        report(&o, &arena, label, &ep, model.ir, &res);
        rc = CLI_OK;
    }
    free(trace);
    return rc;
}
