/* gnp_agent.c - the GNP-TSRL interpreter with two-stage Sarsa (see gnp_agent.h). */
#include "gnp/gnp_agent.h"

#include <stddef.h>

#include "gnp/gnp_assert.h"
#include "gnp/gnp_fuzzy.h"
#include "gnp/gnp_sarsa.h"

static gnp_status_t check_learning(const gnp_learning_t *learn)
{
    if (learn == NULL) {
        return GNP_ERR_NULL;
    }
    if ((learn->epsilon > GNP_P15_ONE) || (learn->alpha > GNP_P15_ONE) || (learn->gamma > GNP_P15_ONE) ||
        (learn->fixed_stages & ~(GNP_FIX_SUBNODE | GNP_FIX_CONNECTION)) != 0u) {
        return GNP_ERR_LEARNING_PARAM;
    }
    return GNP_OK;
}

gnp_status_t gnp_agent_init(gnp_agent_t *agent, const gnp_genome_t *genome,
                            const gnp_learning_t *learn, uint32_t seed, gnp_fault_t *fault)
{
    gnp_status_t st;
    gnp_node_t copy; /* a node read from program memory (gnp_rom.h) */
    unsigned n_nodes;
    unsigned i;
    unsigned ip;
    unsigned q;
    unsigned r;

    if (agent == NULL) {
        return GNP_ERR_NULL;
    }
    agent->genome = NULL;
    agent->wheels.right = 0;
    agent->wheels.left = 0;
    st = gnp_genome_validate(genome, fault);
    if (st != GNP_OK) {
        return st;
    }
    st = check_learning(learn);
    if (st != GNP_OK) {
        if (fault != NULL) {
            fault->status = st;
        }
        return st;
    }
    agent->genome = genome;
    agent->learn = *learn;
    gnp_rng_seed(&agent->rng, seed);
    n_nodes = gnp_rom_u16(&genome->n_nodes);
    for (i = 0; i < GNP_MAX_NODES; i++) {
        const gnp_node_t *node = gnp_genome_node(genome, i, &copy);
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            const gnp_subnode_t *s = &node->sub[ip];
            bool used = i < n_nodes;
            agent->q_sub[i][ip] = (gnp_q12_t)(used ? s->q : 0);
            for (q = 0; q < GNP_BRANCHES; q++) {
                for (r = 0; r < GNP_CONNECTIONS; r++) {
                    agent->q_conn[i][ip][q][r] = (gnp_q12_t)(used ? s->branch[q].q[r] : 0);
                }
            }
        }
    }
    agent->pending.node = 0;
    agent->pending.sub = 0;
    agent->pending.branch = 0;
    agent->pending.conn = 0;
    agent->has_pending = false;
    agent->current = 0;
    agent->last_nodes = 0;
    agent->last_units = 0;
    agent->steps = 0;
    agent->observer = NULL;
    agent->observer_ctx = NULL;
    return GNP_OK;
}

void gnp_agent_observe(gnp_agent_t *agent, gnp_observer_fn fn, void *ctx)
{
    GNP_ASSERT(agent != NULL);
    agent->observer = fn;
    agent->observer_ctx = ctx;
}

gnp_status_t gnp_agent_set_learning(gnp_agent_t *agent, const gnp_learning_t *learn)
{
    gnp_status_t st = check_learning(learn);
    GNP_ASSERT(agent != NULL);
    if (st == GNP_OK) {
        agent->learn = *learn;
    }
    return st;
}

/* Run sub node s of a judgment or processing node; returns its branch and
 * adds its delay to *units. */
static uint8_t run_subnode(gnp_agent_t *agent, uint8_t kind, const gnp_subnode_t *s,
                           const uint16_t sensors[GNP_SENSORS], unsigned *units)
{
    if (kind == (uint8_t)GNP_NODE_JUDGMENT) {
        /* A value above 1023 needs no clamp: alpha <= 1023 (validated), so it
         * is "near" exactly as 1023 would be. */
        bool near = gnp_fuzzy_near(sensors[s->function], (uint16_t)s->param[GNP_PARAM_BETA],
                                   (uint16_t)s->param[GNP_PARAM_ALPHA], gnp_rng_u15(&agent->rng));
        *units += GNP_DELAY_JUDGMENT;
        return near ? (uint8_t)GNP_BRANCH_NEAR : (uint8_t)GNP_BRANCH_FAR;
    }
    if (s->function == GNP_WHEEL_RIGHT) {
        agent->wheels.right = (int8_t)s->param[GNP_PARAM_SPEED];
    } else {
        agent->wheels.left = (int8_t)s->param[GNP_PARAM_SPEED];
    }
    *units += GNP_DELAY_PROCESSING;
    return 0;
}

gnp_wheels_t gnp_agent_step(gnp_agent_t *agent, const uint16_t sensors[GNP_SENSORS],
                            gnp_q12_t reward_prev)
{
    const gnp_genome_t *g;
    const gnp_learning_t *L;
    bool learn;
    bool fix_sub;
    bool fix_conn;
    gnp_q12_t reward = reward_prev; /* credited to the first update of each stage */
    unsigned units = 0;
    unsigned nodes = 0;

    GNP_ASSERT(agent != NULL && sensors != NULL);
    /* gnp_agent_init() leaves genome NULL when it fails: no step then. */
    GNP_ASSERT(agent->genome != NULL);
    g = agent->genome;
    L = &agent->learn;
    learn = L->learning && agent->has_pending;
    fix_sub = (L->fixed_stages & GNP_FIX_SUBNODE) != 0u;
    fix_conn = (L->fixed_stages & GNP_FIX_CONNECTION) != 0u;

    while (units < GNP_STEP_TIME_UNITS) {
        uint8_t i = agent->current;
        gnp_node_t copy; /* node i read from program memory (gnp_rom.h) */
        const gnp_node_t *node = gnp_genome_node(g, i, &copy);
        gnp_pending_t next;

        nodes++;
        if (node->kind == (uint8_t)GNP_NODE_START) {
            agent->current = node->sub[0].branch[0].target[0];
            continue;
        }
        /* Stage 1: choose the sub node, then update the previous stage-1 pair. */
        next.node = i;
        if (fix_sub) {
            next.sub = 0;
        } else {
            next.sub = gnp_select_epsilon_greedy(agent->q_sub[i], GNP_SUBNODES, L->epsilon, &agent->rng);
            if (learn) {
                gnp_q12_t *q = &agent->q_sub[agent->pending.node][agent->pending.sub];
                *q = gnp_sarsa_update(*q, reward, agent->q_sub[i][next.sub], L->alpha, L->gamma);
            }
        }
        next.branch = run_subnode(agent, node->kind, &node->sub[next.sub], sensors, &units);

        /* Stage 2: choose the connection, then update the previous stage-2 pair. */
        if (fix_conn) {
            next.conn = 0;
        } else {
            gnp_q12_t *q_branch = agent->q_conn[i][next.sub][next.branch];
            next.conn = gnp_select_epsilon_greedy(q_branch, GNP_CONNECTIONS, L->epsilon, &agent->rng);
            if (learn) {
                const gnp_pending_t *p = &agent->pending;
                gnp_q12_t *q = &agent->q_conn[p->node][p->sub][p->branch][p->conn];
                *q = gnp_sarsa_update(*q, reward, q_branch[next.conn], L->alpha, L->gamma);
            }
        }
        if (agent->observer != NULL) {
            agent->observer(agent->observer_ctx, i, next.sub, next.branch, next.conn);
        }
        agent->pending = next;
        agent->has_pending = true;
        learn = L->learning;
        reward = 0;
        agent->current = node->sub[next.sub].branch[next.branch].target[next.conn];
    }
    agent->last_nodes = (uint8_t)nodes;
    agent->last_units = (uint8_t)units;
    agent->steps++;
    return agent->wheels;
}

void gnp_agent_store_q(const gnp_agent_t *agent, gnp_genome_t *out)
{
    unsigned n;
    unsigned i;
    unsigned ip;
    unsigned q;
    unsigned r;
    GNP_ASSERT(agent != NULL && out != NULL);
    n = (out->n_nodes > GNP_MAX_NODES) ? GNP_MAX_NODES : out->n_nodes;
    for (i = 0; i < n; i++) {
        if (out->node[i].kind == (uint8_t)GNP_NODE_START) {
            continue; /* the start node has no Q values; its slots stay zero */
        }
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            gnp_subnode_t *s = &out->node[i].sub[ip];
            unsigned branches = gnp_node_branches((gnp_node_kind_t)out->node[i].kind);
            s->q = agent->q_sub[i][ip];
            for (q = 0; q < branches; q++) {
                for (r = 0; r < GNP_CONNECTIONS; r++) {
                    s->branch[q].q[r] = agent->q_conn[i][ip][q][r];
                }
            }
        }
    }
}
