/* cmd_bench.c - `gnp bench`: robot steps per second of the paper's training
 * workload (one agent, 8 noisy sensors, 1000-step episodes), single
 * threaded, then the same episodes through the thread pool on 1 thread and
 * on all cores, with a check that the results equal the sequential ones and
 * the efficiency of the scaling.  `make bench` also runs it under
 * callgrind for instructions per robot step (bench_measured_episodes() is
 * the function it counts). */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cli_args.h"
#include "cli/cli_data.h"
#include "ga/ga_config.h"
#include "ga/ga_ops.h"
#include "ga/ga_rand.h"
#include "io/io_genome.h"
#include "io/io_progress.h"
#include "sim/sim_batch.h"
#include "sim/sim_episode.h"
#include "sim/sim_rng.h"

static const cli_option_t options[] = {
    {CLI_F_ARENA, "arena file or shipped arena name (default: training)"},
    {CLI_F_GENOME, "run this genome file instead of random genomes"},
    {CLI_F_EPISODES, "episodes (default 200)"},
    {CLI_F_STEPS, "steps per episode (default 1000)"},
    {CLI_F_THREADS, "threads of the second batch run, 0..256 (default 0 = all cores)"},
    {CLI_F_SIGMA, "sensor noise sigma (default 50)"},
    {CLI_F_SEED, "seed of the genomes and episodes (default 1)"},
    {CLI_F_SINGLE_ONLY, "skip the batch runs (for callgrind)"},
    {CLI_F_IR_MODEL, "IR response of the robot: khepera1 (default) or khepera2"},
    {CLI_F_IR_SWEEP, "instead: write the noise-free front sensor (s2) value\n"
                     "against its distance to a wall, at incidence 0, 30\n"
                     "and 60 degrees, for every IR model (for\n"
                     "analysis/sensor_response.py)"},
    {CLI_F_COUNT, NULL},
};

/* -s was the sigma here and -t the threads; -s is the seed everywhere else. */
static const cli_alias_t aliases[] = {
    {"-s", CLI_F_SIGMA, NULL, NULL},
    {"-t", CLI_F_THREADS, NULL, NULL},
    {NULL, CLI_F_COUNT, NULL, NULL},
};

const cli_spec_t cmd_bench_spec = {
    .name = "bench",
    .summary = "robot steps per second of the training workload, 1 thread and all",
    .usage = "[options]",
    .about = "Run E episodes of the training workload and print robot steps per second,\n"
             "single threaded, then through the thread pool on 1 and on T threads with\n"
             "the scaling efficiency (results must equal the sequential run, or the exit\n"
             "status is 1).  Genomes: random genomes of the paper's shape (61 nodes:\n"
             "40 judgment, 20 processing), as the GA's first generation, or one genome\n"
             "file for every episode.",
    .options = options,
    .aliases = aliases,
    .after = "Exit status: 0 done, 1 a batch run differed from the sequential one (or I/O), 2 bad input.",
    .max_operands = 0,
};

typedef struct {
    char arena_path[PATH_MAX];
    const char *genome_path, *ir_sweep;
    uint64_t episodes, steps, seed;
    unsigned threads;
    double sigma;
    sim_ir_model_t ir;
    bool single_only;
} bench_opts_t;

static int on_flag(void *ctx, cli_flag_t flag, const char *value)
{
    bench_opts_t *o = ctx;
    switch (flag) {
    case CLI_F_ARENA: return cli_data_arena("bench", value, o->arena_path, sizeof o->arena_path);
    case CLI_F_GENOME: o->genome_path = value; return 0;
    case CLI_F_EPISODES: return cli_arg_u64("bench", flag, value, 1, 1000000, "a count", &o->episodes);
    case CLI_F_STEPS: return cli_arg_u64("bench", flag, value, 1, 10000000, "a count", &o->steps);
    case CLI_F_THREADS: return cli_arg_threads("bench", value, &o->threads);
    case CLI_F_SIGMA: return cli_arg_real("bench", flag, value, 0.0, CLI_SIGMA_MAX, &o->sigma);
    case CLI_F_SEED: return cli_arg_u64("bench", flag, value, 0, UINT64_MAX, "a seed", &o->seed);
    case CLI_F_SINGLE_ONLY: o->single_only = true; return 0;
    case CLI_F_IR_SWEEP: o->ir_sweep = value; return 0;
    case CLI_F_IR_MODEL:
        return sim_ir_model_by_name(value, &o->ir) == 0 ? 0 : cli_arg_bad("bench", flag, value, SIM_IR_MODELS);
    default: return cli_arg_bad("bench", flag, value != NULL ? value : "", "a bench flag");
    }
}

/* The measured loop (callgrind counts this function and its callees). */
__attribute__((noinline)) void bench_measured_episodes(sim_world_t *w, sim_job_t *jobs, size_t n);
__attribute__((noinline)) void bench_measured_episodes(sim_world_t *w, sim_job_t *jobs, size_t n)
{
    size_t k;
    for (k = 0; k < n; k++) {
        jobs[k].status = sim_episode_run(w, &jobs[k].episode, NULL, NULL, &jobs[k].result,
                                         &jobs[k].fault);
    }
}

/* The IR models measured in the simulator: s2 facing a long wall, the robot
 * turned by 0, 30 and 60 degrees, the sensor's mount 0.5 .. 130 mm from the
 * wall (perpendicular distance). */
static int ir_sweep(const char *path)
{
    static const char room[] = "gnp-arena 1\nboundary 0 0 4000 0 4000 2000 0 2000\nstart c 2000 1000 90\n";
    static sim_arena_t arena;
    const double pi = 3.14159265358979323846;
    const sim_mount_t *m = &sim_khepera_sensors[2];
    char err[256];
    sim_world_t *w = NULL;
    FILE *f;
    int a, k, ir;
    if (sim_arena_parse(&arena, room, sizeof room - 1, "ir-sweep room", err, sizeof err) != 0) {
        fprintf(stderr, "gnp bench: %s\n", err);
        return CLI_FAILED;
    }
    f = fopen(path, "w");
    if (f == NULL) {
        fprintf(stderr, "gnp bench: %s: cannot write\n", path);
        return CLI_FAILED;
    }
    fprintf(f, "# gnp bench --ir-sweep: noise-free s2 value, robot turned by angle_deg from facing the wall\n");
    fprintf(f, "model,angle_deg,distance_mm,value\n");
    for (ir = 0; sim_ir_model_names[ir] != NULL; ir++) {
    sim_world_destroy(w);
    w = sim_world_create(&arena, (sim_ir_model_t)ir);
    if (w == NULL) {
        fprintf(stderr, "gnp bench: out of memory\n");
        fclose(f);
        return CLI_FAILED;
    }
    for (a = 0; a <= 60; a += 30) {
        for (k = 1; k <= 260; k++) {
            double d = 0.5 * k, v[GNP_SENSORS];
            sim_pose_t p;
            p.heading = pi / 2 + a * pi / 180;
            p.x = 2000;
            /* The wall is y = 2000: put s2's mount d below it. */
            p.y = 2000 - d - (sin(p.heading) * m->x + cos(p.heading) * m->y);
            if (sim_world_reset(w, p) != 0) {
                continue; /* the body would overlap the wall */
            }
            sim_world_sense(w, v);
            fprintf(f, "%s,%d,%.1f,%.6f\n", sim_ir_model_names[ir], a, d, v[2]);
        }
    }
    }
    sim_world_destroy(w);
    if (fclose(f) != 0) {
        fprintf(stderr, "gnp bench: %s: write failed\n", path);
        return CLI_FAILED;
    }
    return CLI_OK;
}

/* The batch on 1 thread and on threads (0: all cores) through the pool, each
 * checked against the sequential results, and the efficiency of the
 * second: its rate over threads times the 1-thread rate.  Times are wall
 * clock: on a shared machine they are noisy (the instruction counts of
 * make bench are not). */
static int bench_threads(const sim_arena_t *arena, sim_ir_model_t ir, const sim_job_t *jobs, sim_job_t *batch,
                         size_t episodes, unsigned threads, uint64_t total_steps)
{
    double rate[2] = {0.0, 0.0};
    unsigned used[2] = {1, threads};
    int run, rc = CLI_OK;
    for (run = 0; run < 2; run++) {
        sim_pool_t *pool = sim_pool_create(arena, ir, used[run]);
        double t0, t1;
        int same = 1;
        size_t k;
        if (pool == NULL) {
            fprintf(stderr, "gnp bench: cannot start the thread pool\n");
            return CLI_FAILED;
        }
        used[run] = sim_pool_threads(pool);
        if (run == 1 && used[1] == 1) {
            sim_pool_destroy(pool);
            break; /* one core: nothing more to measure */
        }
        for (k = 0; k < episodes; k++) {
            memset(&batch[k].result, 0, sizeof batch[k].result);
        }
        t0 = io_progress_now();
        sim_pool_run(pool, batch, episodes);
        t1 = io_progress_now();
        sim_pool_destroy(pool);
        for (k = 0; k < episodes; k++) {
            same &= batch[k].status == SIM_EPISODE_OK &&
                    batch[k].result.reward_sum_q12 == jobs[k].result.reward_sum_q12 &&
                    memcmp(&batch[k].result.end, &jobs[k].result.end, /* NOLINT(bugprone-suspicious-memory-comparison,cert-exp42-c,cert-flp37-c): bit for bit is the point */
                            sizeof batch[k].result.end) == 0;
        }
        rate[run] = (double)total_steps / (t1 - t0);
        printf("batch: %zu episodes on %u thread%s in %.3f s = %.0f robot-steps/s; "
               "results identical to the sequential run: %s\n",
               episodes, used[run], used[run] == 1 ? "" : "s", t1 - t0, rate[run], same ? "yes" : "NO");
        if (!same) {
            rc = CLI_FAILED;
        }
    }
    if (rate[1] > 0.0) {
        printf("scaling: %u threads give %.2fx the 1-thread rate, efficiency %.0f %% (wall clock: noisy "
               "on a shared machine)\n",
               used[1], rate[1] / rate[0], 100.0 * rate[1] / (rate[0] * (double)used[1]));
    }
    return rc;
}

/* The genomes (one file, or the GA's own first generation: the paper's
 * initialisation) and an episode for each, twice: jobs for the sequential
 * run, batch for the pool's. */
static int make_jobs(const bench_opts_t *o, const sim_arena_t *arena, gnp_genome_t *genomes, sim_job_t *jobs,
                     sim_job_t *batch)
{
    size_t k;
    if (o->genome_path != NULL) {
        io_genome_meta_t meta;
        char err[512];
        int rc;
        io_genome_meta_init(&meta);
        rc = io_genome_load(o->genome_path, &genomes[0], &meta, err, sizeof err);
        io_genome_meta_free(&meta);
        if (rc != 0) {
            fprintf(stderr, "gnp bench: %s\n", err);
            return CLI_BAD_INPUT;
        }
    } else {
        ga_config_t cfg;
        ga_ops_params_t ops;
        ga_rng_t rng;
        ga_config_default(&cfg);
        ops = ga_ops_params(&cfg);
        ga_rng_seed(&rng, o->seed);
        for (k = 0; k < o->episodes; k++) {
            ga_genome_random(&genomes[k], &ops, ga_rng_rand(&rng));
        }
    }
    for (k = 0; k < o->episodes; k++) {
        sim_episode_t ep = sim_episode_default();
        ep.genome = &genomes[o->genome_path != NULL ? 0 : k];
        ep.steps = (uint32_t)o->steps;
        ep.noise_sigma = o->sigma;
        ep.seed = sim_seed_derive(o->seed, 1000u + k);
        ep.start = sim_episode_pick_start(arena, ep.seed)->pose;
        jobs[k].episode = ep;
        batch[k].episode = ep;
    }
    return CLI_OK;
}

/* The sequential run, timed; its totals on stdout.  Sets *total_steps. */
static int single_thread(const bench_opts_t *o, const sim_arena_t *arena, sim_job_t *jobs, uint64_t *total_steps)
{
    uint64_t box2d = 0, contact = 0;
    double t0, t1, c0, c1, fit_sum = 0.0;
    sim_world_t *w = sim_world_create(arena, o->ir);
    size_t k;
    if (w == NULL) {
        fprintf(stderr, "gnp bench: out of memory\n");
        return CLI_FAILED;
    }
    t0 = io_progress_now();
    c0 = io_progress_thread_cpu();
    bench_measured_episodes(w, jobs, o->episodes);
    c1 = io_progress_thread_cpu();
    t1 = io_progress_now();
    sim_world_destroy(w);
    *total_steps = 0;
    for (k = 0; k < o->episodes; k++) {
        if (jobs[k].status != SIM_EPISODE_OK) {
            fprintf(stderr, "gnp bench: episode %zu failed (status %d)\n", k, (int)jobs[k].status);
            return CLI_FAILED;
        }
        *total_steps += jobs[k].result.steps;
        box2d += jobs[k].result.box2d_steps;
        contact += jobs[k].result.contact_steps;
        fit_sum += jobs[k].result.fitness;
    }
    printf("single thread: %llu robot steps in %.3f s = %.0f robot-steps/s (CPU %.3f s: %.0f per CPU second)\n",
           (unsigned long long)*total_steps, t1 - t0, (double)*total_steps / (t1 - t0), c1 - c0,
           (double)*total_steps / (c1 - c0));
    printf("  steps through Box2D %.1f %%, steps where a wall changed the motion %.1f %%, mean fitness %.4f\n",
           100.0 * (double)box2d / (double)*total_steps, 100.0 * (double)contact / (double)*total_steps,
           fit_sum / (double)o->episodes);
    return CLI_OK;
}

int cmd_bench(int argc, char **argv)
{
    static sim_arena_t arena;
    bench_opts_t o;
    gnp_genome_t *genomes;
    sim_job_t *jobs, *batch;
    uint64_t total_steps;
    char err[512];
    int first, rc;

    memset(&o, 0, sizeof o);
    o.episodes = 200;
    o.steps = 1000;
    o.seed = 1;
    o.sigma = 50.0;
    o.ir = SIM_IR_DEFAULT;
    rc = cli_parse(&cmd_bench_spec, argc, argv, on_flag, &o, &first);
    if (rc != CLI_CONTINUE) {
        return rc;
    }
    if (o.ir_sweep != NULL) {
        return ir_sweep(o.ir_sweep);
    }
    if (o.arena_path[0] == '\0' && cli_data_arena("bench", "training", o.arena_path, sizeof o.arena_path) != 0) {
        return CLI_BAD_INPUT;
    }
    if (sim_arena_load(&arena, o.arena_path, err, sizeof err) != 0) {
        fprintf(stderr, "gnp bench: %s\n", err);
        return CLI_BAD_INPUT;
    }
    genomes = calloc(o.genome_path != NULL ? 1 : o.episodes, sizeof *genomes);
    jobs = calloc(o.episodes, sizeof *jobs);
    batch = calloc(o.episodes, sizeof *batch);
    if (genomes == NULL || jobs == NULL || batch == NULL) {
        fprintf(stderr, "gnp bench: out of memory\n");
        rc = CLI_FAILED;
    } else if ((rc = make_jobs(&o, &arena, genomes, jobs, batch)) == CLI_OK) {
        printf("bench: arena %s (%s), %s, %llu episodes x %llu steps, sigma %g, IR %s, learning eps 0.01 alpha "
               "0.10\n",
               arena.name, o.arena_path, o.genome_path != NULL ? o.genome_path : "random paper-shaped genomes",
               (unsigned long long)o.episodes, (unsigned long long)o.steps, o.sigma, sim_ir_model_name(o.ir));
        rc = single_thread(&o, &arena, jobs, &total_steps);
        if (rc == CLI_OK && !o.single_only) {
            rc = bench_threads(&arena, o.ir, jobs, batch, o.episodes, o.threads, total_steps);
        }
    }
    free(genomes);
    free(jobs);
    free(batch);
    return rc;
}
