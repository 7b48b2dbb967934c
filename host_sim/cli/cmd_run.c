/* cmd_run.c - `gnp run`: one genome, one arena, one episode; writes the
 * per-step trajectory CSV (docs/simulator.md) that analysis/
 * plot_trajectory.py draws over the arena's walls. */
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cli_model.h"
#include "io/io_file.h"
#include "ga/ga_ops.h"
#include "io/io_genome.h"
#include "sim/sim_episode.h"
#include "sim/sim_world.h"

#define PI 3.14159265358979323846

static void usage(FILE *out)
{
    fprintf(out,
            "usage: gnp run -g GENOME.json -o TRAJECTORY.csv [options]\n"
            "\n"
            "Run the genome's agent (learning on-line) in an arena for N steps and write\n"
            "one CSV row per step: pose, the 8 sensor values and reward it was fed, the\n"
            "wheel speeds it chose, the score it earned and the learning signal.  Prints\n"
            "the fitness (mean score, the paper's eq. 8) and the behaviour metrics (steps\n"
            "5-40 mm from a wall, mean distance, wall length passed along, laps of the\n"
            "outer wall, contacts; docs/experiments.md) on stdout.\n"
            "\n"
            "  -g, --genome FILE   genome file (docs/genome-format.md)\n"
            "  -o, --output FILE   trajectory CSV to write\n"
            "  -a, --arena FILE    arena (default host_sim/arenas/training.arena)\n"
            "      --start NAME    named start pose of the arena (default: its first)\n"
            "      --pose X,Y,DEG  start pose in mm and degrees instead\n"
            "  -n, --steps N       robot steps of 100 ms (default 1000)\n"
            "  -s, --sigma S       sensor noise sigma (default 50, the paper's)\n"
            "      --seed S        episode seed: noise and the agent's PRNG (default 1)\n"
            "      --case A|B      learning of the paper's case A (eps 0.01, alpha 0.10,\n"
            "                      the default) or B (eps 0.15, alpha 0.70); gamma 0.9\n"
            "      --epsilon E, --alpha A, --gamma G   override one rate (0..1)\n"
            "      --no-learning   run the genome's Q values without updating them\n"
            "      --reset-q       start from Q = 0, not the genome's Q values\n"
            "      --method M      tsrl (default), rl (single-stage: connection 0 always)\n"
            "                      or gnp (plain GNP: sub node 0, connection 0, no learning)\n"
            CLI_MODEL_HELP
            "  -h, --help          this text\n"
            "\n"
            "Exit status: 0 done, 1 the output could not be written, 2 bad input.\n");
}

static int bad(const char *flag, const char *value, const char *want)
{
    fprintf(stderr, "gnp run: %s: '%s' is not %s\n", flag, value, want);
    return CLI_BAD_INPUT;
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
    enum { OPT_START = 256, OPT_POSE, OPT_SEED, OPT_CASE, OPT_EPS, OPT_ALPHA, OPT_GAMMA, OPT_NOLEARN, OPT_METHOD,
           OPT_IR, OPT_SCORE, OPT_SIGNAL, OPT_RESET_Q };
    static const struct option opts[] = {
        {"genome", required_argument, NULL, 'g'}, {"output", required_argument, NULL, 'o'},
        {"arena", required_argument, NULL, 'a'},  {"start", required_argument, NULL, OPT_START},
        {"pose", required_argument, NULL, OPT_POSE}, {"steps", required_argument, NULL, 'n'},
        {"sigma", required_argument, NULL, 's'},  {"seed", required_argument, NULL, OPT_SEED},
        {"case", required_argument, NULL, OPT_CASE}, {"epsilon", required_argument, NULL, OPT_EPS},
        {"alpha", required_argument, NULL, OPT_ALPHA}, {"gamma", required_argument, NULL, OPT_GAMMA},
        {"no-learning", no_argument, NULL, OPT_NOLEARN}, {"method", required_argument, NULL, OPT_METHOD},
        {"ir-model", required_argument, NULL, OPT_IR}, {"score", required_argument, NULL, OPT_SCORE},
        {"signal", required_argument, NULL, OPT_SIGNAL}, {"reset-q", no_argument, NULL, OPT_RESET_Q},
        {"help", no_argument, NULL, 'h'},
        {NULL, 0, NULL, 0},
    };
    const char *genome_path = NULL, *out_path = NULL, *arena_path = "host_sim/arenas/training.arena";
    const char *start_name = NULL, *pose_text = NULL;
    double eps = -1, alpha = -1, gamma = -1, sigma = 50.0, v;
    uint64_t steps = 1000, seed = 1;
    char case_name = 'A';
    int learning = 1, reset_q = 0, c, rc;
    const char *method = "tsrl";
    gnp_learning_t method_learn;
    cli_model_t flags, model;
    static sim_arena_t arena;
    static gnp_genome_t genome;
    io_genome_meta_t meta;
    sim_episode_t ep;
    sim_episode_result_t res;
    sim_trace_row_t *trace;
    sim_world_t *world;
    gnp_fault_t fault;
    char err[1024], start_label[64];
    sim_episode_status_t st;

    cli_model_init(&flags);
    optind = 1;
    opterr = 0;
    while ((c = getopt_long(argc, argv, "g:o:a:n:s:h", opts, NULL)) != -1) {
        switch (c) {
        case 'g': genome_path = optarg; break;
        case 'o': out_path = optarg; break;
        case 'a': arena_path = optarg; break;
        case OPT_START: start_name = optarg; break;
        case OPT_POSE: pose_text = optarg; break;
        case 'n':
            if (cli_parse_u64(optarg, 10000000, &steps) != 0 || steps == 0) {
                return bad("--steps", optarg, "a count in 1..10000000");
            }
            break;
        case 's':
            if (cli_parse_real(optarg, 0, 1023, &sigma) != 0) {
                return bad("--sigma", optarg, "a number in 0..1023");
            }
            break;
        case OPT_SEED:
            if (cli_parse_u64(optarg, UINT64_MAX, &seed) != 0) {
                return bad("--seed", optarg, "an unsigned 64-bit integer");
            }
            break;
        case OPT_CASE:
            if (strcmp(optarg, "A") != 0 && strcmp(optarg, "B") != 0) {
                return bad("--case", optarg, "A or B");
            }
            case_name = optarg[0];
            break;
        case OPT_EPS:
        case OPT_ALPHA:
        case OPT_GAMMA:
            if (cli_parse_real(optarg, 0, 1, &v) != 0) {
                return bad(c == OPT_EPS ? "--epsilon" : c == OPT_ALPHA ? "--alpha" : "--gamma", optarg,
                           "a number in 0..1");
            }
            *(c == OPT_EPS ? &eps : c == OPT_ALPHA ? &alpha : &gamma) = v;
            break;
        case OPT_NOLEARN: learning = 0; break;
        case OPT_RESET_Q: reset_q = 1; break;
        case OPT_METHOD:
            if (sim_learning_method(optarg, &method_learn) != 0) {
                return bad("--method", optarg, SIM_METHODS);
            }
            method = optarg;
            break;
        case OPT_IR:
        case OPT_SCORE:
        case OPT_SIGNAL:
            if (cli_model_flag(&flags, "run", c == OPT_IR ? "--ir-model" : c == OPT_SCORE ? "--score" : "--signal",
                               optarg) != 0) {
                return CLI_BAD_INPUT;
            }
            break;
        case 'h': usage(stdout); return CLI_OK;
        default:
            fprintf(stderr, "gnp run: unknown option or missing value: '%s'\n", argv[optind - 1]);
            usage(stderr);
            return CLI_BAD_INPUT;
        }
    }
    if (optind < argc) {
        fprintf(stderr, "gnp run: unexpected argument '%s'\n", argv[optind]);
        return CLI_BAD_INPUT;
    }
    if (genome_path == NULL || out_path == NULL) {
        fprintf(stderr, "gnp run: --genome and --output are required (gnp run --help)\n");
        return CLI_BAD_INPUT;
    }
    if (start_name != NULL && pose_text != NULL) {
        fprintf(stderr, "gnp run: --start and --pose exclude each other\n");
        return CLI_BAD_INPUT;
    }
    if (io_file_check_writable(out_path, err, sizeof err) != 0) {
        fprintf(stderr, "gnp run: --output: %s\n", err);
        return CLI_BAD_INPUT;
    }
    if (io_file_same(out_path, genome_path) || io_file_same(out_path, arena_path)) {
        fprintf(stderr, "gnp run: --output %s is one of its inputs: refusing to overwrite it\n", out_path);
        return CLI_BAD_INPUT;
    }
    if (sim_arena_load(&arena, arena_path, err, sizeof err) != 0) {
        fprintf(stderr, "gnp run: %s\n", err);
        return CLI_BAD_INPUT;
    }
    ep = sim_episode_default();
    if (pose_text != NULL) {
        double deg;
        char tail;
        /* The same bounds as an arena file's numbers (sim_arena.h), and a
         * heading within +-3600 degrees: beyond that a double no longer
         * holds the angle to the degree. */
        if (sscanf(pose_text, "%lf,%lf,%lf%c", &ep.start.x, &ep.start.y, &deg, &tail) != 3 ||
            !(fabs(ep.start.x) <= SIM_ARENA_COORD_MAX) || !(fabs(ep.start.y) <= SIM_ARENA_COORD_MAX) ||
            !(fabs(deg) <= 3600.0)) {
            return bad("--pose", pose_text, "X,Y,DEG (mm, mm, degrees; |X|, |Y| <= 1e6, |DEG| <= 3600)");
        }
        ep.start.heading = sim_wrap_angle(deg * PI / 180.0);
        snprintf(start_label, sizeof start_label, "pose");
    } else {
        const sim_start_t *s = start_name != NULL ? sim_arena_find_start(&arena, start_name) : &arena.start[0];
        if (s == NULL) {
            fprintf(stderr, "gnp run: --start: arena %s has no start pose '%s'\n", arena_path, start_name);
            return CLI_BAD_INPUT;
        }
        ep.start = s->pose;
        snprintf(start_label, sizeof start_label, "%s", s->name);
    }
    io_genome_meta_init(&meta);
    if (io_genome_load(genome_path, &genome, &meta, err, sizeof err) != 0) {
        fprintf(stderr, "gnp run: %s\n", err);
        io_genome_meta_free(&meta);
        return CLI_BAD_INPUT;
    }
    if (reset_q) {
        ga_genome_clear_q(&genome);
    }
    rc = cli_model_for(&flags, meta.config, "run", genome_path, &model);
    io_genome_meta_free(&meta);
    if (rc != 0) {
        return CLI_BAD_INPUT;
    }
    if (case_name == 'B') {
        ep.learn.epsilon = GNP_P15_RATIO(15, 100);
        ep.learn.alpha = GNP_P15_RATIO(70, 100);
    }
    if (eps >= 0) {
        ep.learn.epsilon = sim_p15_from_real(eps);
    }
    if (alpha >= 0) {
        ep.learn.alpha = sim_p15_from_real(alpha);
    }
    if (gamma >= 0) {
        ep.learn.gamma = sim_p15_from_real(gamma);
    }
    (void)sim_learning_method(method, &ep.learn); /* checked when parsed */
    ep.learn.learning = ep.learn.learning && learning != 0;
    ep.genome = &genome;
    ep.steps = (uint32_t)steps;
    ep.noise_sigma = sigma;
    ep.seed = seed;
    ep.signal = model.signal;
    ep.score = model.score;
    ep.behaviour = true;

    world = sim_world_create(&arena, model.ir);
    trace = calloc((size_t)steps, sizeof *trace);
    if (world == NULL || trace == NULL) {
        fprintf(stderr, "gnp run: out of memory\n");
        sim_world_destroy(world);
        free(trace);
        return CLI_FAILED;
    }
    st = sim_episode_run(world, &ep, NULL, trace, &res, &fault);
    sim_world_destroy(world);
    if (st == SIM_EPISODE_BAD_START) {
        fprintf(stderr, "gnp run: start pose (%g, %g) puts the robot over a wall or outside arena %s\n",
                ep.start.x, ep.start.y, arena_path);
        free(trace);
        return CLI_BAD_INPUT;
    }
    if (st != SIM_EPISODE_OK) {
        io_genome_fault_text(&genome, &fault, err, sizeof err);
        fprintf(stderr, "gnp run: %s: %s\n", genome_path, err);
        free(trace);
        return CLI_BAD_INPUT;
    }
    rc = write_csv(out_path, genome_path, arena_path, start_label, &ep, model.ir, trace, &res) == 0 ? CLI_OK
                                                                                                 : CLI_FAILED;
    if (rc == CLI_OK) {
        const sim_behaviour_t *b = &res.behaviour;
        printf("fitness %.6f over %u steps (arena %s, start %s, seed %llu); %u steps against a wall; "
               "wrote %s\n",
               res.fitness, res.steps, arena.name, start_label, (unsigned long long)seed,
               res.contact_steps, out_path);
        printf("behaviour: %.1f %% of steps 5-40 mm from a wall, mean distance %.1f mm, %.1f %% of the "
               "wall length passed along, %.2f laps of the outer wall, contact in %.2f %% of steps\n",
               100.0 * b->band_share, b->mean_wall_mm, 100.0 * b->wall_passed_share, b->outer_laps,
               100.0 * b->contact_share);
        printf("model: ir %s, score %s, signal %s\n", sim_ir_model_name(model.ir), sim_score_name(ep.score),
               sim_signal_name(ep.signal));
    }
    free(trace);
    return rc;
}
