/*
 * sim_batch.h - many episodes on many threads: the evaluator shared by the
 * trainer, the implementation-phase experiments and the benchmark.
 *
 * A pool owns T worlds of one arena, one per thread (the calling thread is
 * worker 0, T - 1 pthreads wait for work), created once and reused by every
 * sim_pool_run().  Jobs are handed out one at a time from a shared counter,
 * so which thread runs a job varies from run to run, but a job's result is
 * a pure function of its own inputs (sim_episode.h): results are identical
 * to a sequential run whatever T.  A test checks it.
 */
#ifndef SIM_BATCH_H
#define SIM_BATCH_H

#include <stddef.h>

#include "sim/sim_arena.h"
#include "sim/sim_episode.h"

typedef struct {
    sim_episode_t episode;        /* in */
    gnp_agent_t *agent;           /* in: NULL, or receives the agent after the episode */
    sim_trace_row_t *trace;       /* in: NULL, or episode.steps rows */
    sim_episode_result_t result;  /* out */
    gnp_fault_t fault;            /* out */
    sim_episode_status_t status;  /* out */
} sim_job_t;

typedef struct sim_pool sim_pool_t;

/* threads = 0: one per online CPU.  The arena must outlive the pool.
 * NULL when out of memory or a thread cannot be started. */
sim_pool_t *sim_pool_create(const sim_arena_t *arena, sim_ir_model_t ir, unsigned threads);

unsigned sim_pool_threads(const sim_pool_t *pool);

/* Run jobs[0..n) and return when all are done.  One call at a time per
 * pool (it is not reentrant); jobs' outputs are written, nothing else. */
void sim_pool_run(sim_pool_t *pool, sim_job_t *jobs, size_t n);

void sim_pool_destroy(sim_pool_t *pool);

/* One-shot: create a pool, run, destroy.  0, or -1 when out of memory. */
int sim_batch_run(const sim_arena_t *arena, sim_ir_model_t ir, sim_job_t *jobs, size_t n, unsigned threads);

#endif /* SIM_BATCH_H */
