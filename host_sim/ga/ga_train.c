/* ga_train.c - the training run (see ga_train.h). */
#include "ga/ga_train.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "ga/ga_checkpoint.h"
#include "ga/ga_eval.h"
#include "ga/ga_log.h"
#include "ga/ga_ops.h"
#include "ga/ga_population.h"
#include "ga/ga_rand.h"
#include "io/io_export.h"
#include "io/io_file.h"
#include "io/io_genome.h"
#include "io/io_progress.h"

void ga_train_options_default(ga_train_options_t *opt)
{
    memset(opt, 0, sizeof *opt);
}

/* path = dir/name; -1 if it does not fit. */
static int join(char *out, size_t len, const char *dir, const char *name)
{
    int n = snprintf(out, len, "%s/%s", dir, name);
    return n < 0 || (size_t)n >= len ? -1 : 0;
}

/* mkdir -p */
static int make_dirs(const char *path, char *err, size_t err_len)
{
    char buf[GA_PATH_MAX];
    size_t k, n = strlen(path);
    if (n == 0 || n >= sizeof buf) {
        snprintf(err, err_len, "run directory '%s': bad path", path);
        return -1;
    }
    memcpy(buf, path, n + 1);
    for (k = 1; k <= n; k++) {
        if (buf[k] == '/' || buf[k] == '\0') {
            char c = buf[k];
            buf[k] = '\0';
            if (mkdir(buf, 0755) != 0 && errno != EEXIST) {
                snprintf(err, err_len, "%s: cannot create: %s", buf, strerror(errno));
                return -1;
            }
            buf[k] = c;
        }
    }
    return 0;
}

/* 1 if dir exists and holds anything, 0 if missing or empty, -1 if not a
 * directory. */
static int dir_state(const char *dir)
{
    struct stat st;
    DIR *d;
    struct dirent *e;
    int found = 0;
    if (stat(dir, &st) != 0) {
        return 0;
    }
    if (!S_ISDIR(st.st_mode)) {
        return -1;
    }
    d = opendir(dir);
    if (d == NULL) {
        return -1;
    }
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0) {
            found = 1;
            break;
        }
    }
    closedir(d);
    return found;
}

static const char *const run_files[] = {"config.ini", "log.csv", "checkpoint.bin", "best.json",
                                        "best.h"};

static int write_config(const char *path, const ga_config_t *cfg, char *err, size_t err_len)
{
    char *text = NULL;
    size_t len = 0;
    int rc;
    FILE *f = open_memstream(&text, &len);
    if (f == NULL) {
        snprintf(err, err_len, "out of memory");
        return -1;
    }
    ga_config_write(cfg, f);
    fclose(f);
    rc = io_file_write_atomic(path, text, len, err, err_len);
    free(text);
    return rc;
}

/* The metadata of a best genome: the run's settings plus where the
 * individual was measured, so its fitness can be re-measured. */
static int best_meta(io_genome_meta_t *meta, const ga_config_t *cfg, uint32_t gen,
                     const ga_individual_t *ind, char *err, size_t err_len)
{
    static const char *const origins[] = {"random", "elite", "crossover", "mutation"};
    cJSON *config, *where;
    io_genome_meta_init(meta);
    snprintf(meta->name, sizeof meta->name, "%s", cfg->name);
    snprintf(meta->case_name, sizeof meta->case_name, "%s", cfg->case_name);
    meta->seed = cfg->seed;
    meta->generation = gen;
    meta->fitness = ind->fitness;
    config = ga_config_to_cjson(cfg);
    where = config == NULL ? NULL : cJSON_AddObjectToObject(config, "individual");
    if (where == NULL || cJSON_AddNumberToObject(where, "eval_generation", ind->eval_gen) == NULL ||
        cJSON_AddNumberToObject(where, "eval_index", ind->eval_index) == NULL ||
        cJSON_AddStringToObject(where, "origin", origins[ind->origin & 3u]) == NULL ||
        cJSON_AddStringToObject(where, "q_values", "learned in its evaluation trial") == NULL) {
        cJSON_Delete(config);
        snprintf(err, err_len, "out of memory");
        return -1;
    }
    meta->config = config;
    return 0;
}

static int save_best(const char *json_path, const char *header_path, const ga_config_t *cfg,
                     uint32_t gen, const ga_individual_t *ind, char *err, size_t err_len)
{
    io_genome_meta_t meta;
    const char *slash;
    int rc;
    if (best_meta(&meta, cfg, gen, ind, err, err_len) != 0) {
        return -1;
    }
    slash = strrchr(json_path, '/');
    rc = io_genome_save(json_path, &ind->learned, &meta, err, err_len);
    if (rc == 0 && header_path != NULL) {
        rc = io_export_header(header_path, &ind->learned, &meta,
                              slash != NULL ? slash + 1 : json_path, err, err_len);
    }
    io_genome_meta_free(&meta);
    return rc;
}

/* Copy a finished run's best genome to the export paths. */
static int export_from_file(const char *best_json, const ga_train_options_t *opt, char *err,
                            size_t err_len)
{
    gnp_genome_t g;
    io_genome_meta_t meta;
    int rc = 0;
    const char *slash = strrchr(best_json, '/');
    if (opt->export_json == NULL && opt->export_header == NULL) {
        return 0;
    }
    io_genome_meta_init(&meta);
    if (io_genome_load(best_json, &g, &meta, err, err_len) != 0) {
        return -1;
    }
    if (opt->export_json != NULL) {
        rc = io_genome_save(opt->export_json, &g, &meta, err, err_len);
    }
    if (rc == 0 && opt->export_header != NULL) {
        rc = io_export_header(opt->export_header, &g, &meta,
                              slash != NULL ? slash + 1 : best_json, err, err_len);
    }
    io_genome_meta_free(&meta);
    return rc;
}

typedef struct {
    const ga_config_t *cfg;
    const ga_train_options_t *opt;
    char paths[5][GA_PATH_MAX]; /* run_files[] inside the run directory */
    ga_population_t cur, next;
    ga_rng_t rng;
    ga_checkpoint_info_t info;
    ga_evaluator_t *ev;
    ga_log_t log;
    io_progress_t progress; /* the progress line, when opt->progress */
    int lock_fd; /* the run directory, flock()ed while this run writes into it; -1 none */
} run_t;

enum { P_CONFIG, P_LOG, P_CHECKPOINT, P_BEST_JSON, P_BEST_H };

/* One writer per run directory: an exclusive flock() on the directory
 * itself (no lock file to leave behind), held until the process exits or
 * ga_train returns.  A second gnp train on the same directory, resumed or
 * forced, stops here before it writes anything. */
static int lock_run_dir(run_t *run, char *err, size_t err_len)
{
    const char *dir = run->opt->run_dir;
    if (run->lock_fd >= 0) {
        return GA_TRAIN_OK;
    }
    run->lock_fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (run->lock_fd < 0) {
        snprintf(err, err_len, "run directory %s: cannot open: %s", dir, strerror(errno));
        return GA_TRAIN_FAILED;
    }
    if (flock(run->lock_fd, LOCK_EX | LOCK_NB) != 0) {
        int e = errno;
        close(run->lock_fd);
        run->lock_fd = -1;
        snprintf(err, err_len,
                 e == EWOULDBLOCK ? "run directory %s is in use by another gnp train: nothing written"
                                  : "run directory %s: cannot lock: %s",
                 dir, strerror(e));
        return GA_TRAIN_FAILED;
    }
    return GA_TRAIN_OK;
}

/* A run killed (kill -9) while io_file_write_atomic was between its
 * temporary file and the rename leaves the temporary behind; under the
 * run's lock nothing else writes here, so they go. */
static int remove_stale_temps(const run_t *run, char *err, size_t err_len)
{
    size_t k;
    for (k = 0; k < sizeof run_files / sizeof run_files[0]; k++) {
        if (io_file_remove_stale_temps(run->paths[k], err, err_len) < 0) {
            return GA_TRAIN_FAILED;
        }
    }
    return GA_TRAIN_OK;
}

/* Set up a fresh run or restore a checkpoint.  Returns a GA_TRAIN_* code. */
static int start(run_t *run, char *err, size_t err_len)
{
    const ga_config_t *cfg = run->cfg;
    const ga_train_options_t *opt = run->opt;
    ga_ops_params_t ops = ga_ops_params(cfg);
    int state = dir_state(opt->run_dir);
    size_t k;
    int rc;
    if (state < 0) {
        snprintf(err, err_len, "run directory %s: not a readable directory", opt->run_dir);
        return GA_TRAIN_BAD_INPUT;
    }
    /* An existing directory is locked before anything in it is read. */
    if (access(opt->run_dir, F_OK) == 0 &&
        ((rc = lock_run_dir(run, err, err_len)) != GA_TRAIN_OK ||
         (rc = remove_stale_temps(run, err, err_len)) != GA_TRAIN_OK)) {
        return rc;
    }
    if (opt->resume && access(run->paths[P_CHECKPOINT], F_OK) == 0) {
        ga_checkpoint_info_t *info = &run->info;
        if (ga_checkpoint_load(run->paths[P_CHECKPOINT], info, &run->cur, err, err_len) != 0) {
            return GA_TRAIN_BAD_INPUT;
        }
        if (info->fingerprint != ga_config_fingerprint(cfg)) {
            snprintf(err, err_len,
                     "%s: the checkpoint was made with other settings than %s (only "
                     "run.generations and run.checkpoint_every may change on resume)",
                     run->paths[P_CHECKPOINT], run->paths[P_CONFIG]);
            return GA_TRAIN_BAD_INPUT;
        }
        if (run->cur.size != cfg->population) {
            snprintf(err, err_len, "%s: population %u, config says %u", run->paths[P_CHECKPOINT],
                     run->cur.size, cfg->population);
            return GA_TRAIN_BAD_INPUT;
        }
        if (info->next_gen > cfg->generations) {
            snprintf(err, err_len,
                     "%s: the run has already evaluated %u generations; run.generations = %u "
                     "cannot shorten it",
                     run->paths[P_CHECKPOINT], info->next_gen, cfg->generations);
            return GA_TRAIN_BAD_INPUT;
        }
        if (ga_rng_restore(&run->rng, info->rng) != 0) {
            snprintf(err, err_len, "%s: bad generator state", run->paths[P_CHECKPOINT]);
            return GA_TRAIN_BAD_INPUT;
        }
        if (ga_log_resume(&run->log, run->paths[P_LOG], info->log_bytes, err, err_len) != 0) {
            return GA_TRAIN_BAD_INPUT;
        }
        /* run.generations may have grown: the run directory says so. */
        if (write_config(run->paths[P_CONFIG], cfg, err, err_len) != 0) {
            return GA_TRAIN_FAILED;
        }
    } else {
        /* Fresh start (also a resume killed before its first checkpoint:
         * starting over gives the same run). */
        if (state > 0 && !opt->resume && !opt->force) {
            snprintf(err, err_len,
                     "run directory %s is not empty: use --resume to continue it, --force to "
                     "start it again, or another --run",
                     opt->run_dir);
            return GA_TRAIN_BAD_INPUT;
        }
        if (make_dirs(opt->run_dir, err, err_len) != 0) {
            return GA_TRAIN_FAILED;
        }
        if ((rc = lock_run_dir(run, err, err_len)) != GA_TRAIN_OK ||
            (rc = remove_stale_temps(run, err, err_len)) != GA_TRAIN_OK) {
            return rc;
        }
        for (k = 0; k < sizeof run_files / sizeof run_files[0]; k++) {
            if (unlink(run->paths[k]) != 0 && errno != ENOENT) {
                snprintf(err, err_len, "%s: cannot remove: %s", run->paths[k], strerror(errno));
                return GA_TRAIN_FAILED;
            }
        }
        if (write_config(run->paths[P_CONFIG], cfg, err, err_len) != 0) {
            return GA_TRAIN_FAILED;
        }
        if (ga_log_create(&run->log, run->paths[P_LOG], err, err_len) != 0) {
            return GA_TRAIN_FAILED;
        }
        memset(&run->info, 0, sizeof run->info);
        run->info.fingerprint = ga_config_fingerprint(cfg);
        if (ga_population_alloc(&run->cur, cfg->population) != 0) {
            snprintf(err, err_len, "out of memory for %u individuals", cfg->population);
            return GA_TRAIN_FAILED;
        }
        ga_rng_seed(&run->rng, cfg->seed);
        ga_population_random(&run->cur, &ops, ga_rng_rand(&run->rng));
    }
    if (ga_population_alloc(&run->next, cfg->population) != 0) {
        snprintf(err, err_len, "out of memory for %u individuals", cfg->population);
        return GA_TRAIN_FAILED;
    }
    return GA_TRAIN_OK;
}

/* The state between two generations: the population about to be
 * evaluated as generation next_gen, the GA generator, the log's length. */
static int save_checkpoint(run_t *run, uint32_t next_gen, double seconds, char *err,
                           size_t err_len)
{
    run->info.next_gen = next_gen;
    run->info.seconds = seconds;
    run->info.log_bytes = ga_log_bytes(&run->log);
    memcpy(run->info.rng, run->rng.rng.s, sizeof run->info.rng);
    if (ga_checkpoint_save(run->paths[P_CHECKPOINT], &run->info, &run->cur, err, err_len) != 0) {
        return GA_TRAIN_FAILED;
    }
    return GA_TRAIN_OK;
}

static int loop(run_t *run, ga_train_result_t *res, char *err, size_t err_len)
{
    const ga_config_t *cfg = run->cfg;
    const ga_train_options_t *opt = run->opt;
    ga_ops_params_t ops = ga_ops_params(cfg);
    ga_counts_t counts = ga_config_counts(cfg);
    uint32_t first = run->info.next_gen, gen;
    double session_start = io_progress_now();
    double base_seconds = run->info.seconds;
    for (gen = first; gen < cfg->generations; gen++) {
        ga_log_row_t row;
        ga_population_t tmp;
        uint64_t trials = 0, steps = 0;
        double t0 = io_progress_now(), dt;
        bool due = (gen + 1) % cfg->checkpoint_every == 0 || gen + 1 == cfg->generations;
        if (opt->stop != NULL && *opt->stop) {
            /* A boundary is a checkpoint like any other: resuming from it
             * gives the uninterrupted run.  (ga_train ends the progress line.) */
            res->stopped_at = gen;
            if (save_checkpoint(run, gen, base_seconds + (io_progress_now() - session_start), err,
                                err_len) != GA_TRAIN_OK) {
                return GA_TRAIN_FAILED;
            }
            snprintf(err, err_len, "interrupted before generation %u", gen);
            return GA_TRAIN_INTERRUPTED;
        }
        if (ga_evaluate_population(run->ev, &run->cur, gen, &trials, &steps, err, err_len) != 0) {
            return GA_TRAIN_FAILED;
        }
        dt = io_progress_now() - t0;
        run->info.evaluations += trials;
        run->info.robot_steps += steps;
        res->evaluations += trials;
        res->robot_steps += steps;
        res->eval_seconds += dt;
        res->generations++;
        res->last_gen = gen;
        memset(&row, 0, sizeof row);
        row.gen = gen;
        row.evaluations = run->info.evaluations;
        row.stats = ga_population_stats(&run->cur);
        row.seconds = base_seconds + (io_progress_now() - session_start);
        row.evals_per_s = dt > 0 ? (double)trials / dt : 0.0;
        row.steps_per_s = dt > 0 ? (double)steps / dt : 0.0;
        res->best = row.stats.best;
        if (ga_log_row(&run->log, &row, err, err_len) != 0) {
            return GA_TRAIN_FAILED;
        }
        io_progress_show(&run->progress, gen + 1 - first, cfg->generations - first,
                         "gen %u/%u  best %.4f  mean %.4f  %.0f evals/s  %.2fM steps/s", gen + 1,
                         cfg->generations, row.stats.best, row.stats.mean,
                         res->eval_seconds > 0 ? (double)res->evaluations / res->eval_seconds : 0.0,
                         res->eval_seconds > 0 ? (double)res->robot_steps / res->eval_seconds / 1e6 : 0.0);
        if (due) {
            uint32_t best = row.stats.best_index;
            /* The run's last best: the validated one when asked
             * (ga.validate), so that a lucky trial from one start is not
             * what the run hands on. */
            if (cfg->validate > 0 && gen + 1 == cfg->generations) {
                if (ga_validate(run->ev, &run->cur, cfg->validate, &res->validation, err, err_len) != 0) {
                    return GA_TRAIN_FAILED;
                }
                best = res->validation.chosen;
                res->validated = true;
                res->validated_fitness = run->cur.ind[best].fitness;
            }
            if (save_best(run->paths[P_BEST_JSON], run->paths[P_BEST_H], cfg, gen, &run->cur.ind[best], err,
                          err_len) != 0) {
                return GA_TRAIN_FAILED;
            }
        }
        if (ga_population_next(&run->cur, &run->next, &counts, cfg->tournament, cfg->q_inherit,
                               &ops, ga_rng_rand(&run->rng)) != 0) {
            snprintf(err, err_len, "out of memory");
            return GA_TRAIN_FAILED;
        }
        tmp = run->cur;
        run->cur = run->next;
        run->next = tmp;
        if (due && save_checkpoint(run, gen + 1, base_seconds + (io_progress_now() - session_start),
                                   err, err_len) != GA_TRAIN_OK) {
            return GA_TRAIN_FAILED;
        }
    }
    return GA_TRAIN_OK;
}

int ga_train(const ga_config_t *cfg, const ga_train_options_t *opt, ga_train_result_t *result,
             char *err, size_t err_len)
{
    run_t run;
    ga_train_result_t res;
    size_t k;
    int rc;
    memset(&run, 0, sizeof run);
    memset(&res, 0, sizeof res);
    run.lock_fd = -1;
    run.cfg = cfg;
    run.opt = opt;
    if (opt->run_dir == NULL || opt->run_dir[0] == '\0') {
        snprintf(err, err_len, "no run directory given");
        return GA_TRAIN_BAD_INPUT;
    }
    for (k = 0; k < sizeof run_files / sizeof run_files[0]; k++) {
        if (join(run.paths[k], sizeof run.paths[k], opt->run_dir, run_files[k]) != 0) {
            snprintf(err, err_len, "run directory '%s': path too long", opt->run_dir);
            return GA_TRAIN_BAD_INPUT;
        }
    }
    /* Everything that can reject the input comes before the first write. */
    {
        bool bad_input;
        ga_config_t found = *cfg; /* the arena from where the caller found it */
        if (opt->arena_file != NULL &&
            snprintf(found.arena, sizeof found.arena, "%s", opt->arena_file) >= (int)sizeof found.arena) {
            snprintf(err, err_len, "arena '%s': path too long", opt->arena_file);
            return GA_TRAIN_BAD_INPUT;
        }
        run.ev = ga_evaluator_new(&found, opt->threads, &bad_input, err, err_len);
        if (run.ev == NULL) {
            return bad_input ? GA_TRAIN_BAD_INPUT : GA_TRAIN_FAILED;
        }
    }
    if (ga_evaluator_set_runner(run.ev, opt->runner, err, err_len) != 0) {
        ga_evaluator_free(run.ev);
        return GA_TRAIN_FAILED;
    }
    res.threads = ga_evaluator_threads(run.ev);
    rc = start(&run, err, err_len);
    if (rc == GA_TRAIN_OK) {
        io_progress_start(&run.progress, opt->progress);
        rc = loop(&run, &res, err, err_len);
        io_progress_end(&run.progress); /* a message after it starts on its own line */
    }
    if (ga_log_close(&run.log) != 0 && rc == GA_TRAIN_OK) {
        snprintf(err, err_len, "%s: cannot write: %s", run.paths[P_LOG], strerror(errno));
        rc = GA_TRAIN_FAILED;
    }
    if (rc == GA_TRAIN_OK && export_from_file(run.paths[P_BEST_JSON], opt, err, err_len) != 0) {
        rc = GA_TRAIN_FAILED;
    }
    if (res.generations == 0 && rc == GA_TRAIN_OK) {
        res.last_gen = cfg->generations - 1;
    }
    ga_population_free(&run.cur);
    ga_population_free(&run.next);
    ga_evaluator_free(run.ev);
    if (run.lock_fd >= 0) {
        close(run.lock_fd); /* releases the lock */
    }
    if (result != NULL) {
        *result = res;
    }
    return rc;
}
