/*
 * cmd_eval.c - `gnp eval`: the paper's implementation phase.
 *
 * Trained genomes (with the Q values they learned in training) go into an
 * arena they have never seen and keep learning on-line (eps 0.01, alpha
 * 0.10, gamma 0.9 by default, Table 2) for 3000 steps, from each of the
 * arena's start positions, several repetitions each.  One CSV row per
 * simulation; the analysis (analysis/analyze.py) reads only that file.
 *
 * Seeds: simulation (genome k, start s, repetition r) uses the episode seed
 *   sim_seed_derive(sim_seed_derive(sim_seed_derive(base, k), s), r)
 * written in its row, so `gnp run --seed` reproduces any one of them, and
 * the results do not depend on the thread count.
 */
#include <assert.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "cli/cli.h"
#include "cli/cli_args.h"
#include "cli/cli_data.h"
#include "cli/cli_learning.h"
#include "cli/cli_model.h"
#include "ga/ga_ops.h"
#include "io/io_file.h"
#include "io/io_genome.h"
#include "io/io_progress.h"
#include "sim/sim_arena.h"
#include "sim/sim_batch.h"
#include "sim/sim_rng.h"

#define EVAL_MAX_GENOMES 256

static const cli_option_t options[] = {
    {CLI_F_OUTPUT, "per-simulation CSV (required): case, run, genome, method,\n"
                   "start, rep, seed, steps, avg_reward (the mean score per\n"
                   "step, eq. 8), contact_steps, avg_signal (the learning\n"
                   "signal), node_executions, reward_per_node, and the\n"
                   "behaviour metrics band_share, mean_wall_mm, wall_passed,\n"
                   "outer_laps, contact_share (docs/experiments.md), ir_model,\n"
                   "score, signal"},
    {CLI_F_ARENA, "arena file or shipped arena name (default: implementation)"},
    {CLI_F_REPS, "repetitions per start position (default 30: with 10\n"
                 "starts, the paper's 300 simulations per individual)"},
    {CLI_F_STEPS, "steps per simulation"},
    {CLI_F_EPSILON, "exploration"},
    {CLI_F_ALPHA, "learning rate"},
    {CLI_F_GAMMA, "discount rate\n(defaults: the genome's [implementation] settings,\n"
                  "else Table 2: 3000 steps, eps 0.01, alpha 0.10, gamma 0.9)"},
    {CLI_F_NO_LEARNING, NULL},
    {CLI_F_SIGMA, "Gaussian sensor noise (default 50, as in training)"},
    {CLI_F_METHOD, "tsrl, rl (single stage) or gnp (no learning); default:\nthe genome's training method, "
                   "else tsrl"},
    {CLI_F_LABEL, "the case column of every row (default: each genome's\nrun.case)"},
    {CLI_F_RESET_Q, "start from Q = 0, not the Q values learned in training"},
    CLI_MODEL_OPTIONS,
    {CLI_F_SEED, "base seed (default 1)"},
    {CLI_F_THREADS, "worker threads, 0..256 (default 0: all cores)"},
    {CLI_F_VISITS, "also count node/connection visits (repetition 0 of each\n"
                   "start) into FILE: run, genome, node, sub, branch, conn, count"},
    {CLI_F_QUIET, NULL},
    {CLI_F_COUNT, NULL},
};

/* --case was the rows' label here; in gnp run it chooses the learning rates. */
static const cli_alias_t aliases[] = {
    {"--out", CLI_F_OUTPUT, NULL, NULL},
    {"--noise", CLI_F_SIGMA, NULL, NULL},
    {"--case", CLI_F_LABEL, NULL, NULL},
    {NULL, CLI_F_COUNT, NULL, NULL},
};

const cli_spec_t cmd_eval_spec = {
    .name = "eval",
    .summary = "implementation phase: trained genomes learn on-line in an unseen arena",
    .usage = "[options] -o TABLE.csv GENOME.json...",
    .about = "The implementation phase: each genome, with its learned Q values, learns on-line\n"
             "in an arena it was not trained in, from every start position of the arena,\n"
             "--reps times each.  Genome k on the command line is training run k (1-based).\n"
             "The model flags choose one IR model for all genomes of a call.",
    .options = options,
    .aliases = aliases,
    .after = "Exit status: 0 done, 1 I/O failure, 2 bad input.",
    .min_operands = 1,
    .max_operands = EVAL_MAX_GENOMES,
    .operand = "GENOME.json",
};

typedef struct {
    char arena_path[PATH_MAX];
    const char *out_path;
    const char *visits_path;
    const char *label; /* NULL: each genome's own case */
    uint64_t reps;
    uint64_t steps; /* 0: the genome's config.implementation.steps, else 3000 */
    double sigma;
    uint64_t seed;
    unsigned threads;
    bool quiet;
    cli_learning_t learning; /* the flags' part; the rest is each genome's */
    cli_model_t model;       /* the flags' part of the model */
    bool reset_q;            /* start from Q = 0 instead of the learned values */
} eval_opts_t;

typedef struct {
    const char *path;
    gnp_genome_t genome;
    io_genome_meta_t meta;
    gnp_learning_t learn;
    char case_name[IO_GENOME_CASE_MAX];
    char method[8];
    unsigned steps;
    cli_model_t model;
} eval_genome_t;

/* The training method recorded in a genome's config ({"learning":
 * {"method": ...}}), or "" when there is none. */
static const char *genome_method(const io_genome_meta_t *meta)
{
    const cJSON *learning = cJSON_GetObjectItemCaseSensitive(meta->config, "learning");
    const cJSON *method = cJSON_GetObjectItemCaseSensitive(learning, "method");
    return cJSON_IsString(method) ? method->valuestring : "";
}

/* A number of the genome's config.implementation (the trainer records the
 * implementation phase's settings there), or fallback. */
static double genome_impl(const io_genome_meta_t *meta, const char *key, double fallback)
{
    const cJSON *impl = cJSON_GetObjectItemCaseSensitive(meta->config, "implementation");
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(impl, key);
    return cJSON_IsNumber(v) ? v->valuedouble : fallback;
}

static uint64_t run_seed(uint64_t base, unsigned genome, unsigned start, unsigned rep)
{
    return sim_seed_derive(sim_seed_derive(sim_seed_derive(base, genome), start), rep);
}

static int on_flag(void *ctx, cli_flag_t flag, const char *value)
{
    eval_opts_t *o = ctx;
    switch (flag) {
    case CLI_F_OUTPUT: o->out_path = value; return 0;
    case CLI_F_ARENA: return cli_data_arena("eval", value, o->arena_path, sizeof o->arena_path);
    case CLI_F_REPS: return cli_arg_u64("eval", flag, value, 1, 100000, "a count", &o->reps);
    case CLI_F_STEPS: return cli_arg_u64("eval", flag, value, 1, 10000000, "a count", &o->steps);
    case CLI_F_SIGMA: return cli_arg_real("eval", flag, value, 0.0, CLI_SIGMA_MAX, &o->sigma);
    case CLI_F_SEED: return cli_arg_u64("eval", flag, value, 0, UINT64_MAX, "a seed", &o->seed);
    case CLI_F_THREADS: return cli_arg_threads("eval", value, &o->threads);
    case CLI_F_LABEL: o->label = value; return 0;
    case CLI_F_VISITS: o->visits_path = value; return 0;
    case CLI_F_RESET_Q: o->reset_q = true; return 0;
    case CLI_F_QUIET: o->quiet = true; return 0;
    default:
        if (cli_learning_takes(flag)) {
            return cli_learning_flag(&o->learning, "eval", flag, value);
        }
        return cli_model_flag(&o->model, "eval", flag, value);
    }
}

/* The outputs: writable, and none of them an input. */
static int check_outputs(const eval_opts_t *o, char **genomes, int n)
{
    char err[1024];
    int k;
    if (io_file_check_writable(o->out_path, err, sizeof err) != 0 ||
        (o->visits_path != NULL && io_file_check_writable(o->visits_path, err, sizeof err) != 0)) {
        fprintf(stderr, "gnp eval: %s\n", err);
        return CLI_BAD_INPUT;
    }
    for (k = 0; k < n; k++) {
        if (io_file_same(o->out_path, genomes[k]) || io_file_same(o->visits_path, genomes[k])) {
            fprintf(stderr, "gnp eval: an output is the input genome file %s: refusing to overwrite it\n",
                    genomes[k]);
            return CLI_BAD_INPUT;
        }
    }
    if (io_file_same(o->out_path, o->arena_path) || io_file_same(o->visits_path, o->arena_path) ||
        io_file_same(o->out_path, o->visits_path)) {
        fprintf(stderr, "gnp eval: --output, --visits and --arena must be different files\n");
        return CLI_BAD_INPUT;
    }
    return CLI_CONTINUE;
}

static int parse_args(int argc, char **argv, eval_opts_t *o, int *first_genome)
{
    int rc;
    memset(o, 0, sizeof *o);
    o->reps = 30;
    o->sigma = 50.0;
    o->seed = 1;
    cli_learning_init(&o->learning);
    cli_model_init(&o->model);
    rc = cli_parse(&cmd_eval_spec, argc, argv, on_flag, o, first_genome);
    if (rc != CLI_CONTINUE) {
        return rc;
    }
    if (o->out_path == NULL) {
        fprintf(stderr, "gnp eval: --output FILE is required\n");
        return CLI_BAD_INPUT;
    }
    if (o->arena_path[0] == '\0' &&
        cli_data_arena("eval", "implementation", o->arena_path, sizeof o->arena_path) != 0) {
        return CLI_BAD_INPUT;
    }
    return check_outputs(o, argv + *first_genome, argc - *first_genome);
}

/* Genome k's learning: its training method and [implementation] rates
 * (else Table 2's), then what the flags say. */
static int genome_learning(const eval_opts_t *o, eval_genome_t *g)
{
    const gnp_learning_t table2 = GNP_LEARNING_IMPLEMENTATION;
    const char *method = o->learning.method != NULL ? o->learning.method : genome_method(&g->meta);
    double steps = genome_impl(&g->meta, "steps", 3000.0);
    if (*method == '\0') {
        method = "tsrl";
    }
    if (sim_learning_method(method, &g->learn) != 0) {
        fprintf(stderr, "gnp eval: %s: config.learning.method: unknown method '%s'\n", g->path, method);
        return -1;
    }
    snprintf(g->method, sizeof g->method, "%s", method);
    g->learn.epsilon = sim_p15_from_real(genome_impl(&g->meta, "epsilon", table2.epsilon / 32768.0));
    g->learn.alpha = sim_p15_from_real(genome_impl(&g->meta, "alpha", table2.alpha / 32768.0));
    g->learn.gamma = table2.gamma;
    cli_learning_apply(&o->learning, &g->learn);
    g->steps = o->steps != 0 ? (unsigned)o->steps : (steps >= 1.0 && steps <= 10000000.0 ? (unsigned)steps : 3000u);
    return 0;
}

static int load_genomes(const eval_opts_t *o, char **paths, unsigned n, eval_genome_t *g)
{
    char err[512];
    unsigned k;
    for (k = 0; k < n; k++) {
        g[k].path = paths[k];
        io_genome_meta_init(&g[k].meta);
        if (io_genome_load(paths[k], &g[k].genome, &g[k].meta, err, sizeof err) != 0) {
            fprintf(stderr, "gnp eval: %s\n", err);
            return -1;
        }
        if (o->reset_q) {
            ga_genome_clear_q(&g[k].genome);
        }
        if (genome_learning(o, &g[k]) != 0 ||
            cli_model_for(&o->model, g[k].meta.config, "eval", paths[k], &g[k].model) != 0) {
            return -1;
        }
        /* One pool, one world model: the genomes must agree on it. */
        if (k > 0 && g[k].model.ir != g[0].model.ir) {
            fprintf(stderr,
                    "gnp eval: %s was trained with IR model %s, %s with %s: choose one with --ir-model\n",
                    paths[0], sim_ir_model_name(g[0].model.ir), paths[k], sim_ir_model_name(g[k].model.ir));
            return -1;
        }
        snprintf(g[k].case_name, sizeof g[k].case_name, "%s",
                 o->label != NULL ? o->label : (g[k].meta.case_name[0] != '\0' ? g[k].meta.case_name : "?"));
    }
    return 0;
}

/* Node/connection visit counts of one genome: [node][sub][branch][conn]. */
typedef struct {
    uint64_t count[GNP_MAX_NODES][GNP_SUBNODES][GNP_BRANCHES][GNP_CONNECTIONS];
} eval_visits_t;

static void count_visit(void *ctx, uint8_t node, uint8_t sub, uint8_t branch, uint8_t conn)
{
    eval_visits_t *v = ctx;
    v->count[node][sub][branch][conn]++;
}

/* Writes what f accumulated (an open_memstream) to path atomically: a
 * failed run never leaves a half-written table behind. */
static int finish_table(FILE *f, char **text, size_t *len, const char *path)
{
    char err[1024];
    int bad = ferror(f);
    if (fclose(f) != 0 || bad) {
        fprintf(stderr, "gnp eval: %s: out of memory formatting the table\n", path);
        return -1;
    }
    if (io_file_write_atomic(path, *text, *len, err, sizeof err) != 0) {
        fprintf(stderr, "gnp eval: %s\n", err);
        return -1;
    }
    return 0;
}

/* visits[k * n_starts + s]: genome k from start s, repetition 0. */
static int write_visits(const eval_opts_t *o, const eval_genome_t *g, unsigned n_genomes,
                        unsigned n_starts, const eval_visits_t *visits)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    unsigned k, s, i, ip, q, r;
    int rc;
    if (f == NULL) {
        fprintf(stderr, "gnp eval: out of memory\n");
        return -1;
    }
    fprintf(f, "run,genome,node,sub,branch,conn,count\n");
    for (k = 0; k < n_genomes; k++) {
        for (i = 1; i < g[k].genome.n_nodes; i++) {
            for (ip = 0; ip < GNP_SUBNODES; ip++) {
                for (q = 0; q < GNP_BRANCHES; q++) {
                    for (r = 0; r < GNP_CONNECTIONS; r++) {
                        uint64_t c = 0;
                        for (s = 0; s < n_starts; s++) {
                            c += visits[(size_t)k * n_starts + s].count[i][ip][q][r];
                        }
                        if (c != 0) {
                            fprintf(f, "%u,%s,%u,%u,%u,%u,%llu\n", k + 1, g[k].path, i, ip, q, r,
                                    (unsigned long long)c);
                        }
                    }
                }
            }
        }
    }
    rc = finish_table(f, &text, &len, o->visits_path);
    free(text);
    return rc;
}

/* Why the simulator refused an episode, in words. */
static void explain_rejection(const eval_genome_t *g, const sim_job_t *job, const char *start)
{
    char why[512];
    switch (job->status) {
    case SIM_EPISODE_BAD_START:
        fprintf(stderr, "gnp eval: %s: start %s puts the robot over a wall or outside the arena\n",
                g->path, start);
        break;
    case SIM_EPISODE_BAD_GENOME:
        io_genome_fault_text(&g->genome, &job->fault, why, sizeof why);
        fprintf(stderr, "gnp eval: %s: rejected by the core: %s\n", g->path, why);
        break;
    default:
        fprintf(stderr, "gnp eval: %s from start %s: the episode could not run\n", g->path, start);
        break;
    }
}

static int write_rows(const eval_opts_t *o, const eval_genome_t *genomes, unsigned n_genomes,
                      const sim_arena_t *arena, const sim_job_t *jobs)
{
    char *text = NULL;
    size_t len = 0, j = 0;
    FILE *f = open_memstream(&text, &len);
    unsigned k, s, r;
    int rc;
    if (f == NULL) {
        fprintf(stderr, "gnp eval: out of memory\n");
        return -1;
    }
    fprintf(f, "case,run,genome,method,start,rep,seed,steps,avg_reward,contact_steps,avg_signal,"
               "node_executions,reward_per_node,band_share,mean_wall_mm,wall_passed,outer_laps,"
               "contact_share,ir_model,score,signal\n");
    for (k = 0; k < n_genomes; k++) {
        for (s = 0; s < arena->n_starts; s++) {
            for (r = 0; r < o->reps; r++, j++) {
                const sim_episode_result_t *res = &jobs[j].result;
                const sim_behaviour_t *b = &res->behaviour;
                double steps = res->steps > 0 ? (double)res->steps : 1.0;
                double nodes = res->node_executions > 0 ? (double)res->node_executions : 1.0;
                fprintf(f, "%s,%u,%s,%s,%s,%u,%llu,%u,%.17g,%u,%.17g,%llu,%.17g,%.6f,%.3f,%.6f,%.4f,%.6f,%s,%s,%s\n",
                        genomes[k].case_name, k + 1, genomes[k].path, genomes[k].method,
                        arena->start[s].name, r, (unsigned long long)jobs[j].episode.seed, res->steps,
                        res->fitness, res->contact_steps, (double)res->signal_sum_q12 / GNP_Q12_ONE / steps,
                        (unsigned long long)res->node_executions,
                        (double)res->reward_sum_q12 / GNP_Q12_ONE / nodes, b->band_share, b->mean_wall_mm,
                        b->wall_passed_share, b->outer_laps, b->contact_share,
                        sim_ir_model_name(genomes[k].model.ir), sim_score_name(jobs[j].episode.score),
                        sim_signal_name(jobs[j].episode.signal));
            }
        }
    }
    rc = finish_table(f, &text, &len, o->out_path);
    free(text);
    return rc;
}

/* One call's work: the options, the arena, the genomes and their jobs. */
typedef struct {
    eval_opts_t o;
    sim_arena_t *arena;
    eval_genome_t *genomes;
    unsigned n_genomes;
    sim_job_t *jobs; /* genome-major, then start, then repetition */
    size_t n_jobs;
    eval_visits_t *visits; /* [genome][start], or NULL */
    uint64_t total_steps;
    double t0; /* io_progress_now() when the simulations started */
} eval_t;

/* Job (genome k, start s, repetition r) for every k, s, r. */
static int make_jobs(eval_t *e)
{
    unsigned n_starts = e->arena->n_starts, k, s, r;
    size_t j = 0;
    e->n_jobs = (size_t)e->n_genomes * n_starts * e->o.reps;
    e->jobs = calloc(e->n_jobs, sizeof *e->jobs);
    /* One visit table per (genome, start), filled by repetition 0's agent:
     * each job writes only its own table, so threads never share one. */
    e->visits = e->o.visits_path != NULL ? calloc((size_t)e->n_genomes * n_starts, sizeof *e->visits) : NULL;
    if (e->jobs == NULL || (e->o.visits_path != NULL && e->visits == NULL)) {
        fprintf(stderr, "gnp eval: out of memory for %zu simulations\n", e->n_jobs);
        return -1;
    }
    for (k = 0; k < e->n_genomes; k++) {
        for (s = 0; s < n_starts; s++) {
            for (r = 0; r < e->o.reps; r++, j++) {
                sim_episode_t *ep = &e->jobs[j].episode;
                *ep = sim_episode_default();
                ep->genome = &e->genomes[k].genome;
                ep->learn = e->genomes[k].learn;
                ep->start = e->arena->start[s].pose;
                ep->steps = e->genomes[k].steps;
                ep->noise_sigma = e->o.sigma;
                ep->score = e->genomes[k].model.score;
                ep->signal = e->genomes[k].model.signal;
                ep->behaviour = true;
                ep->seed = run_seed(e->o.seed, k + 1, s, r);
                if (e->visits != NULL && r == 0) {
                    ep->observer = count_visit;
                    ep->observer_ctx = &e->visits[(size_t)k * n_starts + s];
                }
                e->total_steps += ep->steps;
            }
        }
    }
    return 0;
}

/* Every job through the pool, a few per thread at a time for the progress
 * line.  CLI_OK, or the status to exit with after a message. */
static int run_jobs(eval_t *e)
{
    sim_pool_t *pool = sim_pool_create(e->arena, e->genomes[0].model.ir, e->o.threads);
    size_t done, chunk, j;
    io_progress_t bar;
    if (pool == NULL) {
        fprintf(stderr, "gnp eval: cannot start the worker threads\n");
        return CLI_FAILED;
    }
    io_progress_start(&bar, io_progress_wanted(e->o.quiet));
    e->t0 = bar.start;
    chunk = (size_t)sim_pool_threads(pool) * 8u;
    for (done = 0; done < e->n_jobs; done += chunk) {
        size_t n = e->n_jobs - done < chunk ? e->n_jobs - done : chunk;
        double dt;
        sim_pool_run(pool, e->jobs + done, n);
        dt = io_progress_now() - bar.start;
        io_progress_show(&bar, (double)(done + n), (double)e->n_jobs, "gnp eval: %zu/%zu simulations, %.1f/s",
                         done + n, e->n_jobs, (double)(done + n) / (dt > 0 ? dt : 1e-9));
    }
    io_progress_end(&bar);
    sim_pool_destroy(pool);
    for (j = 0; j < e->n_jobs; j++) {
        if (e->jobs[j].status != SIM_EPISODE_OK) {
            size_t per_genome = (size_t)e->arena->n_starts * e->o.reps;
            assert(e->arena->n_starts > 0 && e->o.reps > 0); /* n_jobs is genomes x starts x reps */
            explain_rejection(&e->genomes[j / per_genome], &e->jobs[j],
                              e->arena->start[j / e->o.reps % e->arena->n_starts].name);
            return CLI_BAD_INPUT;
        }
    }
    return CLI_OK;
}

static void eval_free(eval_t *e)
{
    unsigned k;
    if (e->genomes != NULL) {
        for (k = 0; k < e->n_genomes; k++) {
            io_genome_meta_free(&e->genomes[k].meta);
        }
    }
    free(e->genomes);
    free(e->visits);
    free(e->jobs);
    free(e->arena);
}

int cmd_eval(int argc, char **argv)
{
    eval_t e;
    char err[1024];
    int first, rc;
    double dt;

    memset(&e, 0, sizeof e);
    rc = parse_args(argc, argv, &e.o, &first);
    if (rc != CLI_CONTINUE) {
        return rc;
    }
    e.n_genomes = (unsigned)(argc - first);
    e.arena = malloc(sizeof *e.arena);
    e.genomes = calloc(e.n_genomes, sizeof *e.genomes);
    rc = CLI_FAILED;
    if (e.arena == NULL || e.genomes == NULL) {
        fprintf(stderr, "gnp eval: out of memory\n");
    } else if (sim_arena_load(e.arena, e.o.arena_path, err, sizeof err) != 0) {
        fprintf(stderr, "gnp eval: %s\n", err);
        rc = CLI_BAD_INPUT;
    } else if (load_genomes(&e.o, argv + first, e.n_genomes, e.genomes) != 0) {
        rc = CLI_BAD_INPUT;
    } else if (make_jobs(&e) == 0 && (rc = run_jobs(&e)) == CLI_OK) {
        /* The visits first: a run killed between the two files then leaves
         * no table without its visits (make reproduce looks for both). */
        rc = CLI_FAILED;
        if ((e.visits == NULL || write_visits(&e.o, e.genomes, e.n_genomes, e.arena->n_starts, e.visits) == 0) &&
            write_rows(&e.o, e.genomes, e.n_genomes, e.arena, e.jobs) == 0) {
            dt = io_progress_now() - e.t0;
            printf("gnp eval: %zu simulations, %llu robot steps in %.1f s (%.0f robot-steps/s) -> %s\n", e.n_jobs,
                   (unsigned long long)e.total_steps, dt, (double)e.total_steps / (dt > 0 ? dt : 1e-9),
                   e.o.out_path);
            rc = CLI_OK;
        }
    }
    eval_free(&e);
    return rc;
}
