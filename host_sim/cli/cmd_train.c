/* cmd_train.c - `gnp train`: evolve GNP-TSRL genomes (docs/training.md).
 *
 * The flags become a configuration (a preset, a file or a run directory's
 * own, then --generations / --population / --seed, then each --set), the
 * training arena is found (train_arena), and ga_train does the rest.  A
 * new flag: its row in cli_flags.c, a line in options[] below, a case in
 * on_flag, and a field of train_opts_t or ga_train_options_t.
 *
 * Started by an MPI launcher (dist_mpi.h), rank 0 is this program as on
 * one machine with its evaluations spread over the ranks; every other rank
 * only serves them (dist_serve) and reads no flag, no file. */
/* realpath() is XSI. */
#define _XOPEN_SOURCE 700 /* NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp): POSIX's feature-test macro, the application's to define */

#include <inttypes.h>
#include <libgen.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli/cli.h"
#include "cli/cli_args.h"
#include "cli/cli_data.h"
#include "dist/dist_mpi.h"
#include "ga/ga_config.h"
#include "ga/ga_train.h"
#include "io/io_file.h"
#include "io/io_progress.h"
/* GNP_GIT_DESCRIPTION: the build, which every rank of an MPI run must share. */
#include "gnp_version.h"

#define MAX_SETS 64

static void settings_help(FILE *out)
{
    size_t k;
    char name[64];
    fprintf(out, "\nSettings (INI [section] key; defaults are the paper's Table 2, case A):\n");
    for (k = 0; k < ga_config_setting_count(); k++) {
        fprintf(out, "  %-28s %s\n", ga_config_setting_name(k, name, sizeof name), ga_config_setting_help(k));
    }
}

static const cli_option_t options[] = {
    {CLI_F_PRESET, "configs/NAME.ini of the data directory (default: default)"},
    {CLI_F_CONFIG, "a configuration file instead of a preset"},
    {CLI_F_RUN, "the run directory (default: runs/<preset>-s<seed>)"},
    {CLI_F_GENERATIONS, "run.generations"},
    {CLI_F_POPULATION, "ga.population (offspring counts keep their proportions)"},
    {CLI_F_SEED, "run.seed"},
    {CLI_F_THREADS, "evaluation threads, 0..256, 0 = all cores (default); results do\nnot depend on it; "
                    "under MPI, per rank"},
    {CLI_F_SET, "any setting (repeatable; listed below)"},
    {CLI_F_RESUME, "continue the run in --run from its checkpoint; only\n--generations, --threads and "
                   "run.checkpoint_every may change"},
    {CLI_F_FORCE, NULL},
    {CLI_F_EXPORT_JSON, "at the end, also save the best genome to FILE"},
    {CLI_F_EXPORT_HEADER, "and its C header to FILE"},
    {CLI_F_QUIET, NULL},
    {CLI_F_COUNT, NULL},
};

const cli_spec_t cmd_train_spec = {
    .name = "train",
    .summary = "evolve GNP-TSRL genomes: run directory with log, checkpoints, best genome",
    .usage = "[--preset NAME | --config FILE] [--run DIR] [options]\n--resume --run DIR [--generations N] [--threads N]\n"
             "(under mpirun -np N or srun: the same, evaluated on N processes)",
    .about = "Evolves GNP-TSRL genomes in the training arena and writes a run directory:\n"
             "config.ini, log.csv, checkpoint.bin, best.json, best.h (docs/training.md).\n"
             "A relative episode.arena names a file of the data directory (gnp help --man,\n"
             "FILES), or, from --config FILE, one beside FILE; from --set, one relative to\n"
             "the current directory.  The run directory records it so that --resume works\n"
             "from any directory.\n"
             "Started by an MPI launcher (mpirun, srun), rank 0 runs the GA and writes the\n"
             "run directory; every rank evaluates a share of each generation with --threads\n"
             "threads; the results are those of one process, byte for byte (docs/cluster.md).",
    .options = options,
    .after = "SIGINT (Ctrl-C) or SIGTERM stops the run at the next generation boundary with a\n"
             "checkpoint, resumable with --resume; a second one stops it at once.\n"
             "\n"
             "Exit status: 0 done, 1 failed (I/O), 2 bad input (flags, config, arena, run dir),\n"
             "130 interrupted (checkpoint written).",
    .more = settings_help,
    .max_operands = 0,
};

typedef struct {
    const char *preset, *config, *run;
    const char *generations, *population, *seed; /* as typed: ga_config_set checks them */
    const char *sets[MAX_SETS];
    size_t n_sets;
    bool quiet;
    ga_train_options_t train;
} train_opts_t;

static int on_flag(void *ctx, cli_flag_t flag, const char *value)
{
    train_opts_t *o = ctx;
    switch (flag) {
    case CLI_F_PRESET: o->preset = value; return 0;
    case CLI_F_CONFIG: o->config = value; return 0;
    case CLI_F_RUN: o->run = value; return 0;
    case CLI_F_GENERATIONS: o->generations = value; return 0;
    case CLI_F_POPULATION: o->population = value; return 0;
    case CLI_F_SEED: o->seed = value; return 0;
    case CLI_F_THREADS: return cli_arg_threads("train", value, &o->train.threads);
    case CLI_F_RESUME: o->train.resume = true; return 0;
    case CLI_F_FORCE: o->train.force = true; return 0;
    case CLI_F_EXPORT_JSON: o->train.export_json = value; return 0;
    case CLI_F_EXPORT_HEADER: o->train.export_header = value; return 0;
    case CLI_F_QUIET: o->quiet = true; return 0;
    case CLI_F_SET:
        if (o->n_sets == MAX_SETS) {
            fprintf(stderr, "gnp train: more than %d --set\n", MAX_SETS);
            return CLI_BAD_INPUT;
        }
        o->sets[o->n_sets++] = value;
        return 0;
    default:
        return cli_arg_bad("train", flag, value != NULL ? value : "", "a train flag");
    }
}

/* What --resume may not be given: the run's own settings come from its
 * config.ini, and only these may change. */
static int check_resume(const train_opts_t *o)
{
    size_t k;
    if (o->run == NULL) {
        fprintf(stderr, "gnp train: --resume needs --run DIR\n");
        return CLI_BAD_INPUT;
    }
    if (o->preset != NULL || o->config != NULL || o->population != NULL || o->seed != NULL) {
        fprintf(stderr, "gnp train: --resume takes the settings from %s/config.ini; --preset, --config, "
                        "--population and --seed would change the run\n",
                o->run);
        return CLI_BAD_INPUT;
    }
    for (k = 0; k < o->n_sets; k++) {
        if (strncmp(o->sets[k], "run.generations=", 16) != 0 && strncmp(o->sets[k], "run.checkpoint_every=", 21) != 0) {
            fprintf(stderr, "gnp train: --resume: --set %s would change the run (only run.generations and "
                            "run.checkpoint_every may change)\n",
                    o->sets[k]);
            return CLI_BAD_INPUT;
        }
    }
    return CLI_CONTINUE;
}

static int parse(int argc, char **argv, train_opts_t *o)
{
    char err[GA_ERR_LEN];
    int first, rc;
    memset(o, 0, sizeof *o);
    ga_train_options_default(&o->train);
    rc = cli_parse(&cmd_train_spec, argc, argv, on_flag, o, &first);
    if (rc != CLI_CONTINUE) {
        return rc;
    }
    if (o->preset != NULL && o->config != NULL) {
        fprintf(stderr, "gnp train: give --preset or --config, not both\n");
        return CLI_BAD_INPUT;
    }
    if (o->train.resume && o->train.force) {
        fprintf(stderr, "gnp train: --resume and --force contradict each other\n");
        return CLI_BAD_INPUT;
    }
    /* The exports are written at the very end: refuse a path they cannot
     * go to now, not after the training. */
    if ((o->train.export_json != NULL && io_file_check_writable(o->train.export_json, err, sizeof err) != 0) ||
        (o->train.export_header != NULL && io_file_check_writable(o->train.export_header, err, sizeof err) != 0)) {
        fprintf(stderr, "gnp train: %s\n", err);
        return CLI_BAD_INPUT;
    }
    return o->train.resume ? check_resume(o) : CLI_CONTINUE;
}

/* The configuration file the flags name: the run's own, --config's, or the
 * preset's in the data directory. */
static int config_path(train_opts_t *o, char *path, size_t len)
{
    if (o->train.resume) {
        if ((size_t)snprintf(path, len, "%s/config.ini", o->run) >= len) {
            fprintf(stderr, "gnp train: --run: path too long\n");
            return CLI_BAD_INPUT;
        }
        return 0;
    }
    if (o->config != NULL) {
        snprintf(path, len, "%s", o->config);
        return 0;
    }
    if (o->preset == NULL) {
        o->preset = "default";
    }
    if (strchr(o->preset, '/') != NULL || strchr(o->preset, '.') != NULL) {
        fprintf(stderr, "gnp train: --preset %s: a name from configs/ (use --config for a file)\n", o->preset);
        return CLI_BAD_INPUT;
    }
    {
        char rel[GA_PATH_MAX];
        snprintf(rel, sizeof rel, "configs/%s.ini", o->preset);
        return cli_data_path("train", rel, path, len);
    }
}

/* The configuration: the file (its episode.arena into file_arena), then
 * --generations, --population, --seed (each on its own, so the message
 * names the flag), then every --set. */
static int load_config(const train_opts_t *o, const char *path, ga_config_t *cfg, char *file_arena, size_t len)
{
    static const char *const keys[] = {"run.generations", "ga.population", "run.seed"};
    static const cli_flag_t flags[] = {CLI_F_GENERATIONS, CLI_F_POPULATION, CLI_F_SEED};
    const char *values[] = {o->generations, o->population, o->seed};
    char err[GA_ERR_LEN];
    size_t k;
    ga_config_default(cfg);
    if (ga_config_load(cfg, path, err, sizeof err) != 0) {
        fprintf(stderr, "gnp train: %s\n", err);
        return CLI_BAD_INPUT;
    }
    snprintf(file_arena, len, "%s", cfg->arena);
    for (k = 0; k < 3; k++) {
        char origin[64];
        /* The origin names the flag in ga_config_check's messages too. */
        snprintf(origin, sizeof origin, "%s %s", cli_flag_name(flags[k]), values[k] != NULL ? values[k] : "");
        if (values[k] != NULL && ga_config_set_from(cfg, keys[k], values[k], origin, err, sizeof err) != 0) {
            fprintf(stderr, "gnp train: %s: %s\n", cli_flag_name(flags[k]), err);
            return CLI_BAD_INPUT;
        }
    }
    for (k = 0; k < o->n_sets; k++) {
        if (ga_config_set_assignment(cfg, o->sets[k], err, sizeof err) != 0) {
            fprintf(stderr, "gnp train: --set %s\n", err);
            return CLI_BAD_INPUT;
        }
    }
    return 0;
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* The absolute form of an existing path into cfg->arena (recorded so). */
static int record_absolute(ga_config_t *cfg, const char *path)
{
    char *real = realpath(path, NULL);
    int ok = real != NULL && strlen(real) < sizeof cfg->arena;
    if (ok) {
        snprintf(cfg->arena, sizeof cfg->arena, "%s", real);
    }
    free(real);
    return ok ? 0 : -1;
}

/*
 * Where the training arena is, into load (what ga_train opens); cfg->arena
 * is what the run directory records.  Absolute: itself.  Relative, from
 * --set: the current directory's file, recorded absolute.  Relative, from
 * a file: the one beside that file, recorded absolute; else the data
 * directory's, recorded as written (the same on every machine: presets and
 * the committed genomes name host_sim/arenas/training.arena).  So a run
 * directory resumes from any directory.
 */
static int train_arena(ga_config_t *cfg, const char *file, bool from_set, char *load, size_t len)
{
    char beside[PATH_MAX + GA_PATH_MAX + 2], dir[PATH_MAX], *copy;
    if (cfg->arena[0] == '/' || (from_set && exists(cfg->arena) && record_absolute(cfg, cfg->arena) == 0)) {
        snprintf(load, len, "%s", cfg->arena);
        return 0;
    }
    copy = strdup(file);
    if (copy == NULL) {
        fprintf(stderr, "gnp train: out of memory\n");
        return CLI_FAILED;
    }
    snprintf(dir, sizeof dir, "%s", dirname(copy));
    free(copy);
    snprintf(beside, sizeof beside, "%s/%s", dir, cfg->arena);
    if (!from_set && exists(beside) && record_absolute(cfg, beside) == 0) {
        snprintf(load, len, "%s", cfg->arena);
        return 0;
    }
    if (cli_data_path("train", cfg->arena, load, len) != 0) {
        return CLI_BAD_INPUT;
    }
    if (!exists(load)) {
        if (from_set) {
            fprintf(stderr, "gnp train: --set episode.arena=%s: no such file\n", cfg->arena);
        } else {
            fprintf(stderr, "gnp train: %s: episode.arena = %s: no such file beside it, nor %s\n", file,
                    cfg->arena, load);
        }
        return CLI_BAD_INPUT;
    }
    return 0;
}

/* Set by SIGINT / SIGTERM; the trainer polls it between generations.  The
 * handler is reset by its first signal (SA_RESETHAND), so a second Ctrl-C
 * kills at once: the way out when a generation is slow. */
static volatile sig_atomic_t stop_requested;

static void request_stop(int sig)
{
    (void)sig;
    stop_requested = 1;
}

static void catch_stop_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = request_stop;
    sa.sa_flags = SA_RESETHAND;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

static void report(const char *run, const ga_config_t *cfg, const ga_train_result_t *res)
{
    if (res->generations == 0) {
        printf("gnp train: %s already has its %u generations; nothing to do\n", run, cfg->generations);
        return;
    }
    printf("gnp train: %s: generations %u..%u, best fitness %.6f (generation %u)\n", run,
           res->last_gen + 1 - res->generations, res->last_gen, res->best, res->last_gen);
    if (res->validated) {
        const ga_validation_t *v = &res->validation;
        printf("validation (ga.validate): saved individual %u, training fitness %.6f, mean %.6f from every "
               "start of the training arena\n",
               v->chosen, res->validated_fitness, v->score);
        if (cfg->validate_contact < 1.0) {
            printf("validation (ga.validate_contact = %g): %u of %u candidates qualified; the saved one's "
                   "wall contact is %.2f %% of steps at most from one start%s\n",
                   cfg->validate_contact, v->qualifying, v->candidates, 100.0 * v->contact,
                   v->qualified ? "" : " (none qualified: the least contact)");
        }
    }
    printf("throughput: %" PRIu64 " evaluations, %" PRIu64 " robot steps in %.2f s of evaluation on %u threads: "
           "%.1f evaluations/s, %.0f robot-steps/s\n",
           res->evaluations, res->robot_steps, res->eval_seconds, res->threads,
           res->eval_seconds > 0 ? (double)res->evaluations / res->eval_seconds : 0.0,
           res->eval_seconds > 0 ? (double)res->robot_steps / res->eval_seconds : 0.0);
}

/* The GA's view of distributed evaluation (ga_runner_t over dist_mpi.h). */
typedef struct {
    dist_t *dist;
    unsigned threads; /* --threads: what every worker runs */
} dist_runner_t;

static int runner_start(void *ctx, const sim_arena_t *arena, sim_ir_model_t ir, unsigned threads,
                        char *err, size_t err_len)
{
    dist_runner_t *r = ctx;
    return dist_start(r->dist, arena, ir, r->threads, threads, err, err_len);
}

static int runner_run(void *ctx, sim_pool_t *pool, sim_job_t *jobs, gnp_genome_t *const *learned,
                      size_t n, char *err, size_t err_len)
{
    dist_runner_t *r = ctx;
    return dist_run(r->dist, pool, jobs, learned, n, err, err_len);
}

static void report_dist(const dist_t *d, uint32_t generations, double eval_seconds)
{
    dist_stats_t st = dist_stats(d);
    double g = generations > 0 ? (double)generations : 1.0;
    printf("mpi: %u ranks on %u host%s, %u threads in all; per generation %.1f kB sent, %.1f kB "
           "received, synchronisation %.2f ms, imbalance %.2f ms (%.1f %% and %.1f %% of "
           "evaluation)\n",
           st.ranks, st.hosts, st.hosts == 1 ? "" : "s", st.threads_total, (double)st.bytes_sent / g / 1e3,
           (double)st.bytes_received / g / 1e3, (st.wall_s - st.slowest_s) / g * 1e3,
           (st.slowest_s - st.mean_s) / g * 1e3,
           eval_seconds > 0 ? 100.0 * (st.wall_s - st.slowest_s) / eval_seconds : 0.0,
           eval_seconds > 0 ? 100.0 * (st.slowest_s - st.mean_s) / eval_seconds : 0.0);
}

static int train_main(int argc, char **argv, dist_t *dist);

/* Under an MPI launcher every rank but 0 serves rank 0's evaluations and
 * reads nothing itself: a run directory need not be visible to it. */
int cmd_train(int argc, char **argv)
{
    dist_t *dist;
    char err[GA_ERR_LEN];
    int rc;
    if (!dist_launched()) {
        return train_main(argc, argv, NULL);
    }
    dist = dist_init(GNP_PROGRAM_VERSION " " GNP_GIT_DESCRIPTION, err, sizeof err);
    if (dist == NULL) {
        fprintf(stderr, "gnp train: %s\n", err);
        return CLI_FAILED;
    }
    rc = dist_rank(dist) == 0 ? train_main(argc, argv, dist) : dist_serve(dist);
    dist_finish(dist, rc);
    return rc;
}

static int train_main(int argc, char **argv, dist_t *dist)
{
    train_opts_t o;
    char path[PATH_MAX], run_buf[GA_PATH_MAX], arena[PATH_MAX], err[GA_ERR_LEN], file_arena[GA_PATH_MAX];
    ga_config_t cfg;
    ga_train_result_t res;
    dist_runner_t dist_ctx;
    ga_runner_t runner;
    int rc = parse(argc, argv, &o);

    if (rc != CLI_CONTINUE) {
        return rc;
    }
    if (config_path(&o, path, sizeof path) != 0) {
        return CLI_BAD_INPUT;
    }
    if (load_config(&o, path, &cfg, file_arena, sizeof file_arena) != 0) {
        return CLI_BAD_INPUT;
    }
    rc = train_arena(&cfg, path, strcmp(file_arena, cfg.arena) != 0, arena, sizeof arena);
    if (rc != 0) {
        return rc;
    }
    if (ga_config_check(&cfg, err, sizeof err) != 0) {
        fprintf(stderr, "gnp train: %s\n", err); /* it names the file:line or flag that set the value */
        return CLI_BAD_INPUT;
    }
    if (o.run == NULL) {
        snprintf(run_buf, sizeof run_buf, "runs/%s-s%" PRIu64, o.preset != NULL ? o.preset : cfg.name, cfg.seed);
        o.run = run_buf;
    }
    o.train.run_dir = o.run;
    o.train.arena_file = arena;
    o.train.progress = io_progress_wanted(o.quiet);
    o.train.stop = &stop_requested;
    if (dist != NULL) {
        dist_ctx.dist = dist;
        dist_ctx.threads = o.train.threads;
        runner.start = runner_start;
        runner.run = runner_run;
        runner.ctx = &dist_ctx;
        o.train.runner = &runner;
    }
    catch_stop_signals();
    rc = ga_train(&cfg, &o.train, &res, err, sizeof err);
    if (rc == GA_TRAIN_INTERRUPTED) {
        fprintf(stderr, "gnp train: %s: interrupted before generation %u; checkpoint written; resume with: gnp "
                        "train --resume --run %s\n",
                o.run, res.stopped_at, o.run);
        return CLI_INTERRUPTED;
    }
    if (rc != GA_TRAIN_OK) {
        fprintf(stderr, "gnp train: %s\n", err);
        return rc == GA_TRAIN_BAD_INPUT ? CLI_BAD_INPUT : CLI_FAILED;
    }
    report(o.run, &cfg, &res);
    if (dist != NULL && res.generations > 0) {
        report_dist(dist, res.generations, res.eval_seconds);
    }
    return CLI_OK;
}
