/* ga_eval.c - a generation's evaluations on the simulator's thread pool
 * (see ga_eval.h). */
#include "ga/ga_eval.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ga/ga_rand.h"
#include "sim/sim_arena.h"
#include "sim/sim_batch.h"
#include "sim/sim_episode.h"

struct ga_evaluator {
    ga_config_t cfg;
    gnp_learning_t learn;
    sim_arena_t *arena;
    int random_start;          /* draw a start per trial */
    sim_pose_t start;          /* otherwise this one */
    sim_pool_t *pool;
    sim_job_t *jobs;           /* capacity population * trials */
    gnp_agent_t *agents;       /* capacity population: trial 0's agents */
    gnp_genome_t **learned;    /* per job: where its learned genome goes, or NULL */
    uint32_t *job_individual;  /* which individual each job belongs to */
    size_t capacity;
    ga_runner_t runner;        /* run == NULL: the pool alone */
};

ga_evaluator_t *ga_evaluator_new(const ga_config_t *cfg, uint32_t threads, bool *bad_input,
                                 char *err, size_t err_len)
{
    ga_evaluator_t *ev = calloc(1, sizeof *ev);
    bool dummy;
    if (bad_input == NULL) {
        bad_input = &dummy;
    }
    *bad_input = false;
    if (ev == NULL) {
        snprintf(err, err_len, "out of memory");
        return NULL;
    }
    ev->cfg = *cfg;
    ev->learn = ga_config_learning(cfg);
    ev->arena = malloc(sizeof *ev->arena);
    if (ev->arena == NULL) {
        snprintf(err, err_len, "out of memory");
        ga_evaluator_free(ev);
        return NULL;
    }
    if (sim_arena_load(ev->arena, cfg->arena, err, err_len) != 0) {
        *bad_input = true;
        ga_evaluator_free(ev);
        return NULL;
    }
    if (strcmp(cfg->start, "random") == 0) {
        ev->random_start = 1;
    } else if (strcmp(cfg->start, "first") == 0) {
        ev->start = ev->arena->start[0].pose;
    } else {
        const sim_start_t *s = sim_arena_find_start(ev->arena, cfg->start);
        if (s == NULL) {
            snprintf(err, err_len, "episode.start = %s: %s has no start pose of that name",
                     cfg->start, cfg->arena);
            *bad_input = true;
            ga_evaluator_free(ev);
            return NULL;
        }
        ev->start = s->pose;
    }
    ev->capacity = (size_t)cfg->population * cfg->trials;
    ev->jobs = calloc(ev->capacity, sizeof *ev->jobs);
    ev->agents = calloc(cfg->population, sizeof *ev->agents);
    ev->learned = calloc(ev->capacity, sizeof *ev->learned); /* NOLINT(bugprone-sizeof-expression): an array of pointers */
    ev->job_individual = calloc(ev->capacity, sizeof *ev->job_individual);
    ev->pool = sim_pool_create(ev->arena, cfg->ir_model, threads);
    if (ev->jobs == NULL || ev->agents == NULL || ev->learned == NULL ||
        ev->job_individual == NULL || ev->pool == NULL) {
        snprintf(err, err_len, "out of memory or cannot start %u threads", threads);
        ga_evaluator_free(ev);
        return NULL;
    }
    return ev;
}

void ga_evaluator_free(ga_evaluator_t *ev)
{
    if (ev == NULL) {
        return;
    }
    if (ev->pool != NULL) {
        sim_pool_destroy(ev->pool);
    }
    free(ev->jobs);
    free(ev->agents);
    free(ev->learned);
    free(ev->job_individual);
    free(ev->arena);
    free(ev);
}

uint32_t ga_evaluator_threads(const ga_evaluator_t *ev)
{
    return sim_pool_threads(ev->pool);
}

int ga_evaluator_set_runner(ga_evaluator_t *ev, const ga_runner_t *runner, char *err, size_t err_len)
{
    memset(&ev->runner, 0, sizeof ev->runner);
    if (runner == NULL || runner->run == NULL) {
        return 0;
    }
    if (runner->start != NULL &&
        runner->start(runner->ctx, ev->arena, ev->cfg.ir_model, sim_pool_threads(ev->pool), err,
                      err_len) != 0) {
        return -1;
    }
    ev->runner = *runner;
    return 0;
}

/* Run jobs[0..n): through the runner, or on the pool with trial 0's
 * agents, whose Q values then go into *learned[j]. */
static int run_jobs(ga_evaluator_t *ev, sim_job_t *jobs, gnp_genome_t *const *learned, size_t n,
                    char *err, size_t err_len)
{
    size_t j, a = 0;
    if (ev->runner.run != NULL) {
        return ev->runner.run(ev->runner.ctx, ev->pool, jobs, learned, n, err, err_len);
    }
    for (j = 0; j < n; j++) {
        jobs[j].agent = learned != NULL && learned[j] != NULL ? &ev->agents[a++] : NULL;
    }
    sim_pool_run(ev->pool, jobs, n);
    for (j = 0; j < n; j++) {
        if (learned != NULL && jobs[j].agent != NULL && jobs[j].status == SIM_EPISODE_OK) {
            gnp_agent_store_q(jobs[j].agent, learned[j]);
        }
    }
    return 0;
}

/* The episode of trial t of the individual evaluated as (gen, index). */
static void make_episode(const ga_evaluator_t *ev, const gnp_genome_t *genome, uint32_t gen,
                         uint32_t index, uint32_t trial, sim_episode_t *ep)
{
    *ep = sim_episode_default();
    ep->genome = genome;
    ep->learn = ev->learn;
    ep->steps = ev->cfg.steps;
    ep->noise_sigma = ev->cfg.sensor_noise;
    ep->signal = ev->cfg.signal;
    ep->score = ev->cfg.score;
    ep->seed = ga_seed_mix(ev->cfg.seed, gen, index, trial);
    if (ev->random_start) {
        /* The simulator's own pick: a seed stream apart from noise and agent. */
        ep->start = sim_episode_pick_start(ev->arena, ep->seed)->pose;
    } else {
        ep->start = ev->start;
    }
}

static int job_error(const sim_job_t *job, uint32_t individual, char *err, size_t err_len)
{
    switch (job->status) {
    case SIM_EPISODE_OK:
        return 0;
    case SIM_EPISODE_BAD_GENOME:
        snprintf(err, err_len, "individual %u: genome rejected by the core: node %u sub %u: %s",
                 individual, job->fault.node, job->fault.sub, gnp_status_name(job->fault.status));
        break;
    case SIM_EPISODE_BAD_START:
        snprintf(err, err_len, "individual %u: the start pose is not free in the arena",
                 individual);
        break;
    default:
        snprintf(err, err_len, "individual %u: episode failed (status %d)", individual,
                 (int)job->status);
        break;
    }
    return -1;
}

int ga_evaluate_population(ga_evaluator_t *ev, ga_population_t *pop, uint32_t gen,
                           uint64_t *trials, uint64_t *steps, char *err, size_t err_len)
{
    size_t n = 0, j;
    uint32_t k, t;
    if ((size_t)pop->size * ev->cfg.trials > ev->capacity || pop->size > ev->cfg.population) {
        snprintf(err, err_len, "population of %u is larger than the evaluator's", pop->size);
        return -1;
    }
    for (k = 0; k < pop->size; k++) {
        ga_individual_t *ind = &pop->ind[k];
        if (ind->evaluated) {
            /* The elite's next trial, from its own seed family.  (The
             * capacity holds: an evaluated individual adds one job where a
             * newborn adds episode.trials.) */
            if (ev->cfg.elite_reeval && ind->origin == GA_ORIGIN_ELITE) {
                sim_job_t *job = &ev->jobs[n];
                memset(job, 0, sizeof *job);
                make_episode(ev, &ind->genome, ind->eval_gen, ind->eval_index, ind->trials, &job->episode);
                ev->learned[n] = NULL;
                ev->job_individual[n] = k;
                n++;
            }
            continue;
        }
        ind->eval_gen = gen;
        ind->eval_index = k;
        ind->trials = 0;
        ind->fitness_sum = 0.0;
        /* Trial 0's agent gives the learned genome: the born one with its Q. */
        ind->learned = ind->genome;
        for (t = 0; t < ev->cfg.trials; t++) {
            sim_job_t *job = &ev->jobs[n];
            memset(job, 0, sizeof *job);
            make_episode(ev, &ind->genome, gen, k, t, &job->episode);
            ev->learned[n] = t == 0 ? &ind->learned : NULL;
            ev->job_individual[n] = k;
            n++;
        }
    }
    if (run_jobs(ev, ev->jobs, ev->learned, n, err, err_len) != 0) {
        return -1;
    }
    *trials = n;
    *steps = 0;
    /* Fitness sums in job order (individual, then trial): the same order
     * whatever thread ran what. */
    for (j = 0; j < n; j++) {
        const sim_job_t *job = &ev->jobs[j];
        ga_individual_t *ind = &pop->ind[ev->job_individual[j]];
        if (job_error(job, ev->job_individual[j], err, err_len) != 0) {
            return -1;
        }
        *steps += job->result.steps;
        if (ev->learned[j] != NULL) {
            ind->learned.checksum = gnp_genome_checksum(&ind->learned);
        }
        ind->fitness_sum += job->result.fitness;
        ind->trials++;
        if (j + 1 == n || ev->job_individual[j + 1] != ev->job_individual[j]) {
            ind->fitness = ind->fitness_sum / (double)ind->trials;
            ind->evaluated = 1;
        }
    }
    return 0;
}

int ga_remeasure(ga_evaluator_t *ev, const ga_individual_t *ind, double *fitness, char *err,
                 size_t err_len)
{
    uint32_t t;
    double sum = 0.0;
    for (t = 0; t < ind->trials; t++) {
        sim_job_t job;
        memset(&job, 0, sizeof job);
        make_episode(ev, &ind->genome, ind->eval_gen, ind->eval_index, t, &job.episode);
        sim_pool_run(ev->pool, &job, 1);
        if (job_error(&job, ind->eval_index, err, err_len) != 0) {
            return -1;
        }
        sum += job.result.fitness;
    }
    *fitness = ind->trials > 0 ? sum / (double)ind->trials : 0.0;
    return 0;
}

/* One validation candidate's record (ga_validate). */
typedef struct {
    double score;   /* mean over its episodes */
    double contact; /* largest contact share from one start */
    bool qualified;
} candidate_t;

/* Is a a better choice than b (ga_eval.h: qualifying first, then the score
 * among the qualifying, the contact among the others)?  Strict: among
 * equals the one already chosen stays. */
static bool better_candidate(const candidate_t *a, const candidate_t *b)
{
    if (a->qualified != b->qualified) {
        return a->qualified;
    }
    if (!a->qualified && a->contact != b->contact) {
        return a->contact < b->contact;
    }
    return a->score > b->score;
}

/* A candidate's record from its n_starts * trials jobs (episode
 * s + n_starts * t: start s, trial t), or -1 with err for a failed one. */
static int score_candidate(const ga_evaluator_t *ev, const sim_job_t *jobs, uint32_t trials,
                           uint32_t individual, candidate_t *c, char *err, size_t err_len)
{
    const uint32_t n_starts = ev->arena->n_starts;
    double sum = 0.0;
    uint32_t s, t;
    c->contact = 0.0;
    for (s = 0; s < n_starts; s++) {
        uint64_t contact = 0, steps = 0;
        for (t = 0; t < trials; t++) {
            const sim_job_t *job = &jobs[s + (size_t)n_starts * t];
            if (job_error(job, individual, err, err_len) != 0) {
                return -1;
            }
            sum += job->result.fitness;
            contact += job->result.contact_steps;
            steps += job->result.steps;
        }
        if (steps > 0 && (double)contact / (double)steps > c->contact) {
            c->contact = (double)contact / (double)steps;
        }
    }
    c->score = sum / ((double)n_starts * trials);
    c->qualified = c->contact <= ev->cfg.validate_contact;
    return 0;
}

int ga_validate(ga_evaluator_t *ev, const ga_population_t *pop, uint32_t count,
                ga_validation_t *out, char *err, size_t err_len)
{
    const uint32_t n_starts = ev->arena->n_starts;
    const uint32_t trials = ev->cfg.validate_trials < 1 ? 1 : ev->cfg.validate_trials;
    const uint32_t per = n_starts * trials; /* jobs per candidate (<= 32 x 1000) */
    uint32_t *order, k, e;
    sim_job_t *jobs;
    candidate_t best = {0.0, 0.0, false};
    int rc;
    count = count < 1 ? 1 : (count > pop->size ? pop->size : count);
    order = malloc(count * sizeof *order);
    jobs = calloc((size_t)count * per, sizeof *jobs);
    if (order == NULL || jobs == NULL) {
        free(order);
        free(jobs);
        snprintf(err, err_len, "out of memory for %u validation candidates", count);
        return -1;
    }
    ga_population_best(pop, order, count);
    for (k = 0; k < count; k++) {
        for (e = 0; e < per; e++) {
            /* Episode e = s + n_starts * t: start s, trial t. */
            sim_episode_t *ep = &jobs[(size_t)k * per + e].episode;
            make_episode(ev, &pop->ind[order[k]].learned, GA_VALIDATION_GEN, order[k], e, ep);
            ep->start = ev->arena->start[e % n_starts].pose;
            if (ev->cfg.validate_steps > 0) {
                ep->steps = ev->cfg.validate_steps;
            }
        }
    }
    memset(out, 0, sizeof *out);
    out->candidates = count;
    rc = run_jobs(ev, jobs, NULL, (size_t)count * per, err, err_len);
    for (k = 0; rc == 0 && k < count; k++) {
        candidate_t c;
        rc = score_candidate(ev, &jobs[(size_t)k * per], trials, order[k], &c, err, err_len);
        if (rc == 0) {
            out->qualifying += c.qualified ? 1u : 0u;
            if (k == 0 || better_candidate(&c, &best)) {
                best = c;
                out->chosen = order[k];
                out->score = c.score;
                out->contact = c.contact;
                out->qualified = c.qualified;
            }
        }
    }
    free(order);
    free(jobs);
    return rc;
}
