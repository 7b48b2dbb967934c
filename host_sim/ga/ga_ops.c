/* ga_ops.c - initialisation, crossover, mutation, tournament (see ga_ops.h). */
#include "ga/ga_ops.h"

#include <string.h>

ga_ops_params_t ga_ops_params(const ga_config_t *cfg)
{
    ga_ops_params_t p;
    p.judgment_nodes = cfg->judgment_nodes;
    p.processing_nodes = cfg->processing_nodes;
    p.init_function = cfg->init_function;
    p.mutate_function = cfg->mutate_function;
    p.pc = cfg->pc;
    p.pm = cfg->pm;
    return p;
}

/* A valid target other than the start node: 1..n-1. */
static uint8_t random_target(uint32_t n, ga_rand_t *r)
{
    return (uint8_t)(1u + ga_below(r, n - 1u));
}

/* Uniform in lo..hi without `current` (lo <= current <= hi, hi > lo). */
static int32_t redraw_other(int32_t lo, int32_t hi, int32_t current, ga_rand_t *r)
{
    int32_t v = lo + (int32_t)ga_below(r, (uint32_t)(hi - lo));
    return v >= current ? v + 1 : v;
}

void ga_genome_random(gnp_genome_t *g, const ga_ops_params_t *p, ga_rand_t *r)
{
    uint32_t n = 1u + p->judgment_nodes + p->processing_nodes;
    uint32_t i, ip, q, c;
    memset(g, 0, sizeof *g);
    g->format_version = GNP_GENOME_FORMAT_VERSION;
    g->n_subnodes = GNP_SUBNODES;
    g->n_connections = GNP_CONNECTIONS;
    g->n_nodes = (uint16_t)n;
    g->node[0].kind = GNP_NODE_START;
    g->node[0].sub[0].branch[0].target[0] = random_target(n, r);
    for (i = 1; i < n; i++) {
        gnp_node_t *node = &g->node[i];
        bool judgment = i <= p->judgment_nodes;
        node->kind = judgment ? GNP_NODE_JUDGMENT : GNP_NODE_PROCESSING;
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            gnp_subnode_t *s = &node->sub[ip];
            if (judgment) {
                uint32_t j = i - 1u;
                int32_t a, b;
                s->function = p->init_function == GA_INIT_PER_NODE
                                  ? (uint8_t)(j * GNP_SENSORS / p->judgment_nodes)
                                  : (uint8_t)ga_below(r, GNP_SENSORS);
                /* Two distinct values of 0..1023, uniform among pairs. */
                a = (int32_t)ga_below(r, GNP_SENSOR_MAX + 1);
                b = redraw_other(0, GNP_SENSOR_MAX, a, r);
                s->param[GNP_PARAM_BETA] = (int16_t)(a < b ? a : b);
                s->param[GNP_PARAM_ALPHA] = (int16_t)(a < b ? b : a);
            } else {
                uint32_t k = i - 1u - p->judgment_nodes;
                s->function = p->init_function == GA_INIT_PER_NODE
                                  ? (uint8_t)(k * GNP_WHEELS / p->processing_nodes)
                                  : (uint8_t)ga_below(r, GNP_WHEELS);
                s->param[GNP_PARAM_SPEED] =
                    (int16_t)ga_range(r, -GNP_SPEED_MAX, GNP_SPEED_MAX);
            }
            for (q = 0; q < gnp_node_branches((gnp_node_kind_t)node->kind); q++) {
                for (c = 0; c < GNP_CONNECTIONS; c++) {
                    s->branch[q].target[c] = random_target(n, r);
                }
            }
        }
    }
    g->checksum = gnp_genome_checksum(g);
}

void ga_crossover(const gnp_genome_t *a, const gnp_genome_t *b, double pc, ga_rand_t *r,
                  gnp_genome_t *child_a, gnp_genome_t *child_b)
{
    uint32_t i;
    *child_a = *a;
    *child_b = *b;
    for (i = 0; i < a->n_nodes; i++) {
        if (ga_chance(r, pc)) {
            child_a->node[i] = b->node[i];
            child_b->node[i] = a->node[i];
        }
    }
    child_a->checksum = gnp_genome_checksum(child_a);
    child_b->checksum = gnp_genome_checksum(child_b);
}

/* One connection gene: redraw among the other targets 1..n-1. */
static uint32_t mutate_target(uint8_t *target, gnp_q12_t *q, uint32_t n, double pm,
                              ga_rand_t *r)
{
    if (!ga_chance(r, pm) || n < 3) {
        return 0;
    }
    *target = (uint8_t)redraw_other(1, (int32_t)n - 1, *target, r);
    *q = 0;
    return 1;
}

uint32_t ga_mutate(gnp_genome_t *g, const ga_ops_params_t *p, ga_rand_t *r)
{
    uint32_t n = g->n_nodes;
    uint32_t changed = 0;
    uint32_t i, ip, q, c;
    gnp_q12_t start_q = 0; /* the start node has no Q value to reset */
    changed += mutate_target(&g->node[0].sub[0].branch[0].target[0], &start_q, n, p->pm, r);
    for (i = 1; i < n; i++) {
        gnp_node_t *node = &g->node[i];
        bool judgment = node->kind == GNP_NODE_JUDGMENT;
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            gnp_subnode_t *s = &node->sub[ip];
            int16_t *beta = &s->param[GNP_PARAM_BETA];
            int16_t *alpha = &s->param[GNP_PARAM_ALPHA];
            if (p->mutate_function && ga_chance(r, p->pm)) {
                int32_t kinds = judgment ? GNP_SENSORS : GNP_WHEELS;
                s->function = (uint8_t)redraw_other(0, kinds - 1, s->function, r);
                s->q = 0;
                changed++;
            }
            if (judgment) {
                /* beta in 0..alpha-1, then alpha in beta+1..1023: each move
                 * keeps beta < alpha. */
                if (ga_chance(r, p->pm) && *alpha >= 2) {
                    *beta = (int16_t)redraw_other(0, *alpha - 1, *beta, r);
                    s->q = 0;
                    changed++;
                }
                if (ga_chance(r, p->pm) && *beta <= GNP_SENSOR_MAX - 2) {
                    *alpha = (int16_t)redraw_other(*beta + 1, GNP_SENSOR_MAX, *alpha, r);
                    s->q = 0;
                    changed++;
                }
            } else if (ga_chance(r, p->pm)) {
                s->param[GNP_PARAM_SPEED] = (int16_t)redraw_other(
                    -GNP_SPEED_MAX, GNP_SPEED_MAX, s->param[GNP_PARAM_SPEED], r);
                s->q = 0;
                changed++;
            }
            for (q = 0; q < gnp_node_branches((gnp_node_kind_t)node->kind); q++) {
                for (c = 0; c < GNP_CONNECTIONS; c++) {
                    changed += mutate_target(&s->branch[q].target[c], &s->branch[q].q[c], n,
                                             p->pm, r);
                }
            }
        }
    }
    g->checksum = gnp_genome_checksum(g);
    return changed;
}

uint32_t ga_tournament(const double *fitness, uint32_t n, uint32_t size, ga_rand_t *r)
{
    uint32_t best = ga_below(r, n);
    uint32_t k;
    for (k = 1; k < size; k++) {
        uint32_t i = ga_below(r, n);
        if (fitness[i] > fitness[best]) {
            best = i;
        }
    }
    return best;
}

void ga_genome_clear_q(gnp_genome_t *g)
{
    uint32_t i, ip, q, c;
    for (i = 0; i < GNP_MAX_NODES; i++) {
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            gnp_subnode_t *s = &g->node[i].sub[ip];
            s->q = 0;
            for (q = 0; q < GNP_BRANCHES; q++) {
                for (c = 0; c < GNP_CONNECTIONS; c++) {
                    s->branch[q].q[c] = 0;
                }
            }
        }
    }
    g->checksum = gnp_genome_checksum(g);
}
