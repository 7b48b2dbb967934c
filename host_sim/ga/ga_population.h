/*
 * ga_population.h - a generation of individuals, its statistics, and the
 * making of the next generation (paper, section 3.3):
 *
 *   next = elite (the best, copied with their fitness: not re-evaluated)
 *        + crossover children (pairs; each parent by tournament)
 *        + mutants (each parent by tournament)
 *
 * in that order, e.g. 1 + 120 + 179 = 300.  Parents give their genome with
 * the Q values learned in their trial (ga.q_inherit = lamarckian) or with
 * Q = 0 (reset).
 *
 * Noisy fitness and the elite: an individual is evaluated in the generation
 * it is born, episode.trials trials, trial t with the seed ga_seed_mix(run
 * seed, that generation, its index then, t).  By default (the paper's) the
 * elite carries that fitness into the next generation and is not
 * re-evaluated, so the best fitness in the log never decreases.  With
 * ga.elite_reeval, each generation the elite runs one more trial, t = the
 * trials it has run so far (a fresh seed of the same family), and its
 * fitness becomes the mean of all its trials: a lucky draw is averaged
 * away.  Either way re-running the born genome's trials 0 .. trials-1
 * gives the recorded fitness exactly (tests/test_ga_train.c checks).
 */
#ifndef GA_POPULATION_H
#define GA_POPULATION_H

#include <stdint.h>

#include "ga/ga_config.h"
#include "ga/ga_ops.h"
#include "ga/ga_rand.h"
#include "gnp/gnp_genome.h"

/* How an individual came to be. */
typedef enum {
    GA_ORIGIN_RANDOM = 0,
    GA_ORIGIN_ELITE = 1,
    GA_ORIGIN_CROSSOVER = 2,
    GA_ORIGIN_MUTATION = 3
} ga_origin_t;

typedef struct {
    gnp_genome_t genome;  /* as born: what its trial starts from */
    gnp_genome_t learned; /* after its trial: the genome with the learned Q values */
    double fitness;       /* mean reward of its trial(s), valid if evaluated */
    double fitness_sum;   /* sum over its trials (fitness = fitness_sum / trials) */
    uint32_t trials;      /* trials run so far */
    uint32_t evaluated;   /* 1 once fitness and learned are set */
    uint32_t origin;      /* ga_origin_t */
    uint32_t eval_gen;    /* generation and index it was evaluated at: */
    uint32_t eval_index;  /* its seeds are ga_seed_mix(seed, eval_gen, eval_index, t) */
} ga_individual_t;

typedef struct {
    uint32_t size;
    ga_individual_t *ind; /* size entries, owned */
} ga_population_t;

typedef struct {
    uint32_t best_index; /* highest fitness, lowest index among equals */
    double best;
    double mean;
    double std; /* population standard deviation (divides by size) */
} ga_stats_t;

/* Allocate size individuals (zeroed).  Returns 0 or -1 (out of memory). */
int ga_population_alloc(ga_population_t *pop, uint32_t size);
void ga_population_free(ga_population_t *pop);

/* Every individual random (ga_genome_random), unevaluated. */
void ga_population_random(ga_population_t *pop, const ga_ops_params_t *p, ga_rand_t *r);

/* The indices of the count fittest individuals of an evaluated population,
 * best first (the lower index first among equals); count <= pop->size. */
void ga_population_best(const ga_population_t *pop, uint32_t *order, uint32_t count);

/* Statistics over an evaluated population. */
ga_stats_t ga_population_stats(const ga_population_t *pop);

/*
 * Fill next (same size as cur, distinct) from the evaluated cur.  Counts
 * must sum to cur->size, crossover even, tournament >= 1.  Draws, in order:
 * for each crossover pair two tournaments then the crossover's draws; for
 * each mutant one tournament then the mutation's draws.  Returns 0, or -1
 * if scratch memory could not be allocated (next is then incomplete).
 */
int ga_population_next(const ga_population_t *cur, ga_population_t *next,
                       const ga_counts_t *counts, uint32_t tournament, ga_q_inherit_t inherit,
                       const ga_ops_params_t *p, ga_rand_t *r);

#endif /* GA_POPULATION_H */
