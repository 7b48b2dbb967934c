/* ga_population.c - generations (see ga_population.h). */
#include "ga/ga_population.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int ga_population_alloc(ga_population_t *pop, uint32_t size)
{
    pop->size = 0;
    pop->ind = calloc(size, sizeof *pop->ind);
    if (pop->ind == NULL) {
        return -1;
    }
    pop->size = size;
    return 0;
}

void ga_population_free(ga_population_t *pop)
{
    free(pop->ind);
    pop->ind = NULL;
    pop->size = 0;
}

void ga_population_random(ga_population_t *pop, const ga_ops_params_t *p, ga_rand_t *r)
{
    uint32_t k;
    for (k = 0; k < pop->size; k++) {
        ga_individual_t *ind = &pop->ind[k];
        memset(ind, 0, sizeof *ind);
        ga_genome_random(&ind->genome, p, r);
        ind->learned = ind->genome;
        ind->origin = GA_ORIGIN_RANDOM;
    }
}

ga_stats_t ga_population_stats(const ga_population_t *pop)
{
    ga_stats_t s;
    double sum = 0.0, sq = 0.0;
    uint32_t k;
    s.best_index = 0;
    s.best = pop->ind[0].fitness;
    for (k = 0; k < pop->size; k++) {
        double f = pop->ind[k].fitness;
        sum += f;
        if (f > s.best) {
            s.best = f;
            s.best_index = k;
        }
    }
    s.mean = sum / pop->size;
    /* Two passes: the variance of values near each other stays exact. */
    for (k = 0; k < pop->size; k++) {
        double d = pop->ind[k].fitness - s.mean;
        sq += d * d;
    }
    s.std = sqrt(sq / pop->size);
    return s;
}

/* Indices of cur sorted by fitness, best first, lower index first among
 * equals (insertion sort: stable, and only the first `count` are needed). */
void ga_population_best(const ga_population_t *cur, uint32_t *order, uint32_t count)
{
    uint32_t filled = 0, k, j;
    for (k = 0; k < cur->size; k++) {
        double f = cur->ind[k].fitness;
        if (filled == count && !(f > cur->ind[order[count - 1]].fitness)) {
            continue;
        }
        j = filled < count ? filled++ : count - 1;
        while (j > 0 && f > cur->ind[order[j - 1]].fitness) {
            order[j] = order[j - 1];
            j--;
        }
        order[j] = k;
    }
}

/* The genome a parent passes on. */
static const gnp_genome_t *parent_genome(const ga_individual_t *ind, ga_q_inherit_t inherit)
{
    return inherit == GA_Q_LAMARCKIAN ? &ind->learned : &ind->genome;
}

static void newborn(ga_individual_t *ind, ga_origin_t origin)
{
    ind->fitness = 0.0;
    ind->fitness_sum = 0.0;
    ind->trials = 0;
    ind->evaluated = 0;
    ind->origin = origin;
    ind->eval_gen = 0;
    ind->eval_index = 0;
}

int ga_population_next(const ga_population_t *cur, ga_population_t *next,
                       const ga_counts_t *counts, uint32_t tournament, ga_q_inherit_t inherit,
                       const ga_ops_params_t *p, ga_rand_t *r)
{
    double *fitness = malloc(cur->size * sizeof *fitness);
    uint32_t *order = calloc(counts->elite ? counts->elite : 1, sizeof *order);
    uint32_t k, out = 0;
    /* More elites than individuals: ga_population_best() could not rank them. */
    if (fitness == NULL || order == NULL || counts->elite > cur->size) {
        free(fitness);
        free(order);
        return -1;
    }
    for (k = 0; k < cur->size; k++) {
        fitness[k] = cur->ind[k].fitness;
    }
    if (counts->elite > 0) {
        ga_population_best(cur, order, counts->elite);
    }
    for (k = 0; k < counts->elite; k++) {
        next->ind[out] = cur->ind[order[k]];
        next->ind[out].origin = GA_ORIGIN_ELITE;
        out++;
    }
    for (k = 0; k < counts->crossover / 2; k++) {
        uint32_t a = ga_tournament(fitness, cur->size, tournament, r);
        uint32_t b = ga_tournament(fitness, cur->size, tournament, r);
        ga_individual_t *ca = &next->ind[out++];
        ga_individual_t *cb = &next->ind[out++];
        ga_crossover(parent_genome(&cur->ind[a], inherit), parent_genome(&cur->ind[b], inherit),
                     p->pc, r, &ca->genome, &cb->genome);
        if (inherit == GA_Q_RESET) {
            ga_genome_clear_q(&ca->genome);
            ga_genome_clear_q(&cb->genome);
        }
        newborn(ca, GA_ORIGIN_CROSSOVER);
        newborn(cb, GA_ORIGIN_CROSSOVER);
        ca->learned = ca->genome;
        cb->learned = cb->genome;
    }
    for (k = 0; k < counts->mutation; k++) {
        uint32_t a = ga_tournament(fitness, cur->size, tournament, r);
        ga_individual_t *m = &next->ind[out++];
        m->genome = *parent_genome(&cur->ind[a], inherit);
        ga_mutate(&m->genome, p, r);
        if (inherit == GA_Q_RESET) {
            ga_genome_clear_q(&m->genome);
        }
        newborn(m, GA_ORIGIN_MUTATION);
        m->learned = m->genome;
    }
    free(fitness);
    free(order);
    return 0;
}
