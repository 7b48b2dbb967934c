/* sim_batch.c - the thread pool of sim_batch.h. */
#include "sim/sim_batch.h"

#include <pthread.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <unistd.h>

typedef struct {
    sim_pool_t *pool;
    unsigned index;
} worker_arg_t;

struct sim_pool {
    const sim_arena_t *arena;
    unsigned threads;
    sim_world_t **worlds;
    pthread_t *tids;
    worker_arg_t *args;
    unsigned started; /* worker threads running */
    pthread_mutex_t mu;
    pthread_cond_t start_cv, done_cv;
    uint64_t generation; /* bumped by every run */
    unsigned busy;       /* worker threads still on this generation */
    bool quit;
    sim_job_t *jobs;
    size_t n_jobs;
    atomic_size_t next;
};

static void work(sim_pool_t *pool, sim_world_t *world)
{
    size_t i;
    while ((i = atomic_fetch_add(&pool->next, 1)) < pool->n_jobs) {
        sim_job_t *job = &pool->jobs[i];
        job->status = sim_episode_run(world, &job->episode, job->agent, job->trace, &job->result,
                                      &job->fault);
    }
}

static void *worker_main(void *p)
{
    worker_arg_t *arg = p;
    sim_pool_t *pool = arg->pool;
    uint64_t seen = 0;
    pthread_mutex_lock(&pool->mu);
    for (;;) {
        while (!pool->quit && pool->generation == seen) {
            pthread_cond_wait(&pool->start_cv, &pool->mu);
        }
        if (pool->quit) {
            break;
        }
        seen = pool->generation;
        pthread_mutex_unlock(&pool->mu);
        work(pool, pool->worlds[arg->index]);
        pthread_mutex_lock(&pool->mu);
        if (--pool->busy == 0) {
            pthread_cond_signal(&pool->done_cv);
        }
    }
    pthread_mutex_unlock(&pool->mu);
    return NULL;
}

sim_pool_t *sim_pool_create(const sim_arena_t *arena, sim_ir_model_t ir, unsigned threads)
{
    sim_pool_t *pool;
    unsigned k;
    if (threads == 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        threads = n > 0 ? (unsigned)n : 1u;
    }
    pool = calloc(1, sizeof *pool);
    if (pool == NULL) {
        return NULL;
    }
    pool->arena = arena;
    pool->threads = threads;
    atomic_init(&pool->next, 0);
    pthread_mutex_init(&pool->mu, NULL);
    pthread_cond_init(&pool->start_cv, NULL);
    pthread_cond_init(&pool->done_cv, NULL);
    pool->worlds = calloc(threads, sizeof *pool->worlds); /* NOLINT(bugprone-sizeof-expression): an array of pointers */
    pool->tids = calloc(threads, sizeof *pool->tids);
    pool->args = calloc(threads, sizeof *pool->args);
    if (pool->worlds == NULL || pool->tids == NULL || pool->args == NULL) {
        sim_pool_destroy(pool);
        return NULL;
    }
    /* Worlds first, on this thread: sim_world_create fills Box2D's global
     * table before any worker runs. */
    for (k = 0; k < threads; k++) {
        pool->worlds[k] = sim_world_create(arena, ir);
        if (pool->worlds[k] == NULL) {
            sim_pool_destroy(pool);
            return NULL;
        }
    }
    for (k = 1; k < threads; k++) {
        pool->args[k].pool = pool;
        pool->args[k].index = k;
        if (pthread_create(&pool->tids[k], NULL, worker_main, &pool->args[k]) != 0) {
            sim_pool_destroy(pool);
            return NULL;
        }
        pool->started++;
    }
    return pool;
}

unsigned sim_pool_threads(const sim_pool_t *pool)
{
    return pool->threads;
}

void sim_pool_run(sim_pool_t *pool, sim_job_t *jobs, size_t n)
{
    pthread_mutex_lock(&pool->mu);
    pool->jobs = jobs;
    pool->n_jobs = n;
    atomic_store(&pool->next, 0);
    pool->busy = pool->started;
    pool->generation++;
    pthread_cond_broadcast(&pool->start_cv);
    pthread_mutex_unlock(&pool->mu);
    work(pool, pool->worlds[0]);
    pthread_mutex_lock(&pool->mu);
    while (pool->busy > 0) {
        pthread_cond_wait(&pool->done_cv, &pool->mu);
    }
    pool->jobs = NULL;
    pool->n_jobs = 0;
    pthread_mutex_unlock(&pool->mu);
}

void sim_pool_destroy(sim_pool_t *pool)
{
    unsigned k;
    if (pool == NULL) {
        return;
    }
    pthread_mutex_lock(&pool->mu);
    pool->quit = true;
    pthread_cond_broadcast(&pool->start_cv);
    pthread_mutex_unlock(&pool->mu);
    for (k = 1; k <= pool->started; k++) {
        pthread_join(pool->tids[k], NULL);
    }
    if (pool->worlds != NULL) {
        for (k = 0; k < pool->threads; k++) {
            sim_world_destroy(pool->worlds[k]);
        }
    }
    pthread_mutex_destroy(&pool->mu);
    pthread_cond_destroy(&pool->start_cv);
    pthread_cond_destroy(&pool->done_cv);
    free(pool->worlds);
    free(pool->tids);
    free(pool->args);
    free(pool);
}

int sim_batch_run(const sim_arena_t *arena, sim_ir_model_t ir, sim_job_t *jobs, size_t n, unsigned threads)
{
    sim_pool_t *pool = sim_pool_create(arena, ir, threads);
    if (pool == NULL) {
        return -1;
    }
    sim_pool_run(pool, jobs, n);
    sim_pool_destroy(pool);
    return 0;
}
