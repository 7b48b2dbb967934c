/*
 * ga_train.h - a whole training run: the generation loop, the run
 * directory, checkpoints, resume and progress (docs/training.md).
 *
 * Run directory (nothing outside it is written, except the optional
 * exports at the very end of a successful run):
 *
 *   config.ini      the full effective configuration (ga_config_write)
 *   log.csv         one row per generation (ga_log.h)
 *   checkpoint.bin  the state after every run.checkpoint_every generations
 *                   and after the last one (ga_checkpoint.h)
 *   best.json       the best individual of the last checkpointed (or final)
 *                   generation, with its learned Q values (io_genome.h)
 *   best.h          the same exported as a C header (io_export.h)
 *
 * Generation g: evaluate the unevaluated individuals (ga_eval.h), log the
 * statistics, save best.* if a checkpoint is due, make generation g+1
 * (ga_population_next), save the checkpoint if due.  The last generation
 * is followed by a checkpoint too, so that a finished run can be extended
 * (--resume with more generations) to exactly the longer run.
 */
#ifndef GA_TRAIN_H
#define GA_TRAIN_H

#include <signal.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ga/ga_config.h"
#include "ga/ga_eval.h"

/* Status codes: the CLI's exit statuses (cli.h). */
#define GA_TRAIN_OK 0
#define GA_TRAIN_FAILED 1    /* I/O error, out of memory */
#define GA_TRAIN_BAD_INPUT 2 /* bad arena, run directory in the way, mismatched resume */
#define GA_TRAIN_INTERRUPTED 3 /* *stop was set: checkpoint written, resumable */

typedef struct {
    const char *run_dir;
    uint32_t threads;          /* 0: all online cores */
    bool resume;               /* continue from run_dir/checkpoint.bin */
    bool force;                /* start afresh in a non-empty run_dir */
    bool progress;             /* a progress line on stderr */
    const char *export_json;   /* at the end, also save the best genome here */
    const char *export_header; /* and its header here (NULL: not) */
    /* Set (by a signal handler, say) to stop at the next generation
     * boundary: the run writes a checkpoint of that boundary and returns
     * GA_TRAIN_INTERRUPTED; --resume continues to the same result.  NULL:
     * never stop early. */
    volatile sig_atomic_t *stop;
    /* The file to load for cfg->arena, when the caller found it elsewhere
     * than cfg->arena says from the current directory (NULL: cfg->arena).
     * cfg->arena is what the run directory records. */
    const char *arena_file;
    const ga_runner_t *runner; /* NULL: evaluate on this process's threads; else through
                                  it (several processes: dist_mpi.h), same results */
} ga_train_options_t;

typedef struct {
    uint32_t generations;  /* generations evaluated by this invocation */
    uint32_t last_gen;     /* the last generation of the run */
    double best;           /* best fitness of the last generation */
    uint64_t evaluations;  /* trials run by this invocation */
    uint64_t robot_steps;
    double eval_seconds;   /* wall time spent evaluating */
    uint32_t threads;
    /* ga.validate: set when this invocation chose the run's best by it */
    bool validated;
    ga_validation_t validation; /* the choice (index in the last generation), ga_eval.h */
    double validated_fitness;   /* its training fitness */
    uint32_t stopped_at;       /* GA_TRAIN_INTERRUPTED: the generation a resume starts with */
} ga_train_result_t;

/* The default options: run_dir NULL (must be set), all cores, no resume. */
void ga_train_options_default(ga_train_options_t *opt);

/*
 * Train with cfg (already checked with ga_config_check; for a resume, the
 * configuration read from run_dir/config.ini with any new run.generations).
 * Returns a GA_TRAIN_* status; err says what went wrong.
 */
int ga_train(const ga_config_t *cfg, const ga_train_options_t *opt, ga_train_result_t *result,
             char *err, size_t err_len);

#endif /* GA_TRAIN_H */
