/*
 * ga_eval.h - evaluating a generation: each unevaluated individual runs
 * cfg->trials trials of cfg->steps robot steps in the training arena,
 * learning on-line with the run's learning parameters, with Gaussian
 * sensor noise.  Trial t of individual k in generation g uses the seed
 * ga_seed_mix(run seed, g, k, t) (ga_rand.h) for the episode (agent PRNG,
 * noise, start pose as the simulator derives them from it), so the result
 * is the same whatever the number of threads.
 *
 * Each trial starts from the individual's born genome; fitness is the mean
 * over its trials of the mean score per step (paper, eq. 8); the learned
 * genome is the born one with the Q values the agent ended trial 0 with
 * (gnp_agent_store_q).  With ga.elite_reeval the elite (carried over,
 * already evaluated) runs its next trial too (ga_population.h).
 *
 * Jobs run on the simulator's batch evaluator (host_sim/sim), T threads,
 * or through a runner that spreads them over several processes
 * (ga_runner_t; dist_mpi.h): the same jobs, folded into fitness here in
 * the same order, so the result is the same either way.
 */
#ifndef GA_EVAL_H
#define GA_EVAL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "ga/ga_config.h"
#include "ga/ga_population.h"
#include "gnp/gnp_genome.h"
#include "sim/sim_arena.h"
#include "sim/sim_batch.h"

typedef struct ga_evaluator ga_evaluator_t;

/*
 * Another way to run a batch of episodes (dist_mpi.h is the one there is):
 *   start  once, with the evaluator's arena (as parsed) and IR model and
 *          its pool's thread count; 0 or -1 with err;
 *   run    run jobs[0..n) (pool: this process's share) and fill each job's
 *          status, fault and result; a job with learned[j] != NULL gets
 *          its agent's Q values stored into *learned[j], a copy of its
 *          genome (gnp_agent_store_q); 0 or -1 with err.
 */
typedef struct {
    int (*start)(void *ctx, const sim_arena_t *arena, sim_ir_model_t ir, unsigned threads, char *err,
                 size_t err_len);
    int (*run)(void *ctx, sim_pool_t *pool, sim_job_t *jobs, gnp_genome_t *const *learned, size_t n,
               char *err, size_t err_len);
    void *ctx;
} ga_runner_t;

/* Load the arena and set up threads (0 = all online cores).  Returns NULL
 * with err naming the arena file or the problem; *bad_input (if not NULL)
 * then tells a bad arena or start name (true) from a lack of memory or
 * threads (false). */
ga_evaluator_t *ga_evaluator_new(const ga_config_t *cfg, uint32_t threads, bool *bad_input,
                                 char *err, size_t err_len);
void ga_evaluator_free(ga_evaluator_t *ev);

/* From now on run every batch through runner (copied; NULL: this
 * process's pool again), after runner->start.  0, or -1 with err. */
int ga_evaluator_set_runner(ga_evaluator_t *ev, const ga_runner_t *runner, char *err, size_t err_len);

/* Threads actually used (this process's). */
uint32_t ga_evaluator_threads(const ga_evaluator_t *ev);

/*
 * Evaluate every individual of pop with evaluated == 0 as generation gen;
 * sets fitness, learned, evaluated, eval_gen, eval_index.  *trials and
 * *steps receive the trials and robot steps run.  Returns 0 or -1 with err.
 */
int ga_evaluate_population(ga_evaluator_t *ev, ga_population_t *pop, uint32_t gen,
                           uint64_t *trials, uint64_t *steps, char *err, size_t err_len);

/* Re-run one individual's trials 0 .. trials-1 with its recorded seeds
 * (eval_gen, eval_index) from its born genome: the fitness it was given,
 * exactly. */
int ga_remeasure(ga_evaluator_t *ev, const ga_individual_t *ind, double *fitness, char *err,
                 size_t err_len);

/*
 * The validation of ga.validate: the learned genomes of the count fittest
 * individuals of the evaluated pop each run ga.validate_trials episodes of
 * ga.validate_steps steps (0: episode.steps) from every start of the arena
 * (start s, trial t: the seed ga_seed_mix(run seed, GA_VALIDATION_GEN,
 * index, s + n_starts * t)).  A candidate's score is its mean over all of
 * them; its contact is its largest share of steps in wall contact from any
 * one start (over that start's trials).  It qualifies when its contact is
 * at most ga.validate_contact.  The choice:
 *
 *   some qualify   the best score among them
 *   none does      the least contact (then the best score)
 *
 * and among equals the fitter one (the earlier in fitness order).  With the
 * defaults (1 trial, episode.steps, no contact limit) this is the best
 * mean score.  count is clamped to 1 .. pop->size.  Returns 0 or -1 with
 * err.
 */
#define GA_VALIDATION_GEN 0xffffffffu

typedef struct {
    uint32_t chosen;     /* index in pop */
    double score;        /* its mean score over every validation episode */
    double contact;      /* its largest contact share from one start */
    bool qualified;      /* contact <= ga.validate_contact */
    uint32_t candidates; /* how many ran (count, clamped) */
    uint32_t qualifying; /* how many of them qualified */
} ga_validation_t;

int ga_validate(ga_evaluator_t *ev, const ga_population_t *pop, uint32_t count,
                ga_validation_t *out, char *err, size_t err_len);

#endif /* GA_EVAL_H */
