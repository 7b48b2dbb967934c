/*
 * ga_ops.h - the genetic operators on GNP-TSRL genomes, as small functions
 * that draw every random decision through a ga_rand_t (tests script them).
 *
 * Node layout (fixed for a run, never changed by an operator):
 *
 *   node 0                     start: one connection
 *   nodes 1 .. J               fuzzy judgment (J = network.judgment_nodes)
 *   nodes J+1 .. J+P           processing     (P = network.processing_nodes)
 *
 * Because every individual has the same kind at the same index, exchanging
 * node i between two parents, or redrawing a gene within its range, always
 * gives a genome that passes gnp_genome_validate().  Connections go to any
 * node but the start node, the node itself included.
 *
 * Genes, in the order mutation visits (and draws for) them:
 *   start node:       its connection
 *   each sub node:    function ID (only if mutate_function), then its
 *                     parameters (judgment: beta, then alpha; processing:
 *                     speed), then each used branch's connections
 * A mutated gene takes a new value drawn uniformly among the valid values
 * other than its current one, so Pm = 1 changes every gene that has another
 * valid value (beta cannot move when alpha = 1, nor alpha when beta = 1022).
 * The Q value tied to a mutated gene is reset to 0 (a connection's QBS, the
 * sub node's QSS for a function or parameter): what it estimated no longer
 * exists.  Crossover moves whole nodes, Q values included.
 */
#ifndef GA_OPS_H
#define GA_OPS_H

#include <stdbool.h>
#include <stdint.h>

#include "ga/ga_config.h"
#include "ga/ga_rand.h"
#include "gnp/gnp_genome.h"

/* What the operators need of the configuration. */
typedef struct {
    uint32_t judgment_nodes;
    uint32_t processing_nodes;
    ga_init_function_t init_function;
    bool mutate_function;
    double pc;
    double pm;
} ga_ops_params_t;

ga_ops_params_t ga_ops_params(const ga_config_t *cfg);

/*
 * A random individual (paper, section 3.3): random connections; judgment sub
 * nodes judge their node's sensor (init_function per_node) or a random one,
 * with integer parameters 0 <= beta < alpha <= 1023 drawn uniformly among
 * such pairs; processing sub nodes set their node's wheel (or a random one)
 * to a uniform speed in -10..10; every Q value 0.  The checksum is set.
 */
void ga_genome_random(gnp_genome_t *g, const ga_ops_params_t *p, ga_rand_t *r);

/*
 * Crossover: the children start as copies of a and b; each node i
 * (0..n-1, the start node included) is exchanged between them with
 * probability pc, one draw per node in index order.  Checksums are set.
 */
void ga_crossover(const gnp_genome_t *a, const gnp_genome_t *b, double pc, ga_rand_t *r,
                  gnp_genome_t *child_a, gnp_genome_t *child_b);

/* Mutation in place, each gene with probability p->pm (see above).
 * Returns the number of genes changed.  The checksum is set. */
uint32_t ga_mutate(gnp_genome_t *g, const ga_ops_params_t *p, ga_rand_t *r);

/*
 * Tournament selection: draw `size` indices uniformly, with replacement,
 * among 0..n-1 and return the one with the highest fitness (the first drawn
 * among equals).  size >= 1, n >= 1.
 */
uint32_t ga_tournament(const double *fitness, uint32_t n, uint32_t size, ga_rand_t *r);

/* Set every Q value of g to 0 (and the checksum). */
void ga_genome_clear_q(gnp_genome_t *g);

#endif /* GA_OPS_H */
