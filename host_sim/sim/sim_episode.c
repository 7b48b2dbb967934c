/* sim_episode.c - see sim_episode.h. */
#include "sim/sim_episode.h"

#include <math.h>
#include <string.h>

#include "gnp/gnp_reward.h"
#include "sim/sim_rng.h"

sim_episode_t sim_episode_default(void)
{
    sim_episode_t ep;
    const gnp_learning_t implementation = GNP_LEARNING_IMPLEMENTATION; /* = case A */
    memset(&ep, 0, sizeof ep);
    ep.learn = implementation;
    ep.steps = 1000;
    ep.noise_sigma = 50.0;
    return ep;
}

const char *const sim_method_names[] = {
    [SIM_METHOD_TSRL] = "tsrl", [SIM_METHOD_RL] = "rl", [SIM_METHOD_GNP] = "gnp", NULL};
const char *const sim_signal_names[] = {
    [SIM_SIGNAL_NOISY] = "noisy", [SIM_SIGNAL_CLEAN] = "clean", [SIM_SIGNAL_MEDIAN3] = "median3", NULL};
const char *const sim_score_names[] = {[SIM_SCORE_CLEAN] = "clean", [SIM_SCORE_NOISY] = "noisy", NULL};

static int by_name(const char *const *names, const char *name)
{
    int k;
    for (k = 0; names[k] != NULL; k++) {
        if (strcmp(name, names[k]) == 0) {
            return k;
        }
    }
    return -1;
}

int sim_method_by_name(const char *name, sim_method_t *out)
{
    int k = by_name(sim_method_names, name);
    if (k < 0) {
        return -1;
    }
    *out = (sim_method_t)k;
    return 0;
}

void sim_method_learning(sim_method_t method, gnp_learning_t *learn)
{
    switch (method) {
    case SIM_METHOD_RL:
        learn->learning = true;
        learn->fixed_stages = GNP_FIX_CONNECTION;
        break;
    case SIM_METHOD_GNP:
        learn->learning = false;
        learn->fixed_stages = GNP_FIX_SUBNODE | GNP_FIX_CONNECTION;
        break;
    case SIM_METHOD_TSRL:
    default:
        learn->learning = true;
        learn->fixed_stages = 0;
        break;
    }
}

int sim_learning_method(const char *name, gnp_learning_t *learn)
{
    sim_method_t m;
    if (sim_method_by_name(name, &m) != 0) {
        return -1;
    }
    sim_method_learning(m, learn);
    return 0;
}

int sim_signal_by_name(const char *name, sim_signal_t *out)
{
    int k = by_name(sim_signal_names, name);
    if (k < 0) {
        return -1;
    }
    *out = (sim_signal_t)k;
    return 0;
}

int sim_score_by_name(const char *name, sim_score_t *out)
{
    int k = by_name(sim_score_names, name);
    if (k < 0) {
        return -1;
    }
    *out = (sim_score_t)k;
    return 0;
}

const char *sim_method_name(sim_method_t method)
{
    return (unsigned)method <= (unsigned)SIM_METHOD_GNP ? sim_method_names[method] : "?";
}

const char *sim_signal_name(sim_signal_t signal)
{
    return (unsigned)signal <= (unsigned)SIM_SIGNAL_MEDIAN3 ? sim_signal_names[signal] : "?";
}

const char *sim_score_name(sim_score_t score)
{
    return (unsigned)score <= (unsigned)SIM_SCORE_NOISY ? sim_score_names[score] : "?";
}

gnp_p15_t sim_p15_from_real(double x)
{
    double r = floor(x * (double)GNP_P15_ONE + 0.5);
    return (gnp_p15_t)(r < 0.0 ? 0.0 : r > (double)GNP_P15_ONE ? (double)GNP_P15_ONE : r);
}

uint32_t sim_episode_agent_seed(uint64_t seed)
{
    return (uint32_t)(sim_seed_derive(seed, 1) >> 32);
}

uint64_t sim_episode_noise_seed(uint64_t seed)
{
    return sim_seed_derive(seed, 0);
}

const sim_start_t *sim_episode_pick_start(const sim_arena_t *arena, uint64_t seed)
{
    /* Multiply-shift: uniform over n_starts without a modulo. */
    uint64_t r = sim_seed_derive(seed, 2) >> 32;
    return &arena->start[(r * arena->n_starts) >> 32];
}

sim_episode_status_t sim_episode_run(sim_world_t *world, const sim_episode_t *ep, gnp_agent_t *agent_out,
                                     sim_trace_row_t *trace, sim_episode_result_t *result,
                                     gnp_fault_t *fault)
{
    gnp_agent_t local;
    gnp_agent_t *agent = agent_out != NULL ? agent_out : &local;
    sim_rng_t noise;
    uint16_t s[GNP_SENSORS], clean[GNP_SENSORS], filtered[GNP_SENSORS];
    gnp_median3_t median3;
    sim_behaviour_acc_t *acc = NULL, acc_storage;
    gnp_q12_t l_prev = 0;
    int64_t sum = 0, signal_sum = 0;
    uint64_t nodes = 0;
    uint32_t t;
    gnp_status_t st;
    sim_world_stats_t stats;
    if (fault != NULL) {
        memset(fault, 0, sizeof *fault);
    }
    if (world == NULL || ep == NULL || ep->genome == NULL) {
        return SIM_EPISODE_BAD_ARGUMENT;
    }
    st = gnp_agent_init(agent, ep->genome, &ep->learn, sim_episode_agent_seed(ep->seed), fault);
    if (st != GNP_OK) {
        return SIM_EPISODE_BAD_GENOME;
    }
    gnp_agent_observe(agent, ep->observer, ep->observer_ctx);
    if (sim_world_reset(world, ep->start) != 0) {
        return SIM_EPISODE_BAD_START;
    }
    if (ep->behaviour) {
        acc = &acc_storage;
        sim_behaviour_begin(acc, sim_world_arena(world));
    }
    sim_rng_seed(&noise, sim_episode_noise_seed(ep->seed));
    gnp_median3_init(&median3);
    sim_world_read_ir(world, ep->noise_sigma, &noise, s, clean);
    if (ep->signal == SIM_SIGNAL_MEDIAN3) {
        /* The robot's filter sees every reading, the first one too. */
        gnp_median3_push(&median3, s, filtered);
    }
    for (t = 0; t < ep->steps; t++) {
        sim_pose_t p = sim_world_pose(world);
        gnp_wheels_t wh;
        bool contact;
        const uint16_t *scored, *seen;
        gnp_q12_t r, l;
        if (ep->controller != NULL) {
            if (ep->controller(ep->controller_ctx, s, l_prev, &wh) != 0) {
                return SIM_EPISODE_CONTROLLER_FAILED;
            }
        } else {
            wh = gnp_agent_step(agent, s, l_prev);
            nodes += agent->last_nodes;
        }
        contact = sim_world_step(world, wh);
        if (trace != NULL) {
            sim_trace_row_t *row = &trace[t];
            row->step = t;
            row->x = p.x;
            row->y = p.y;
            row->heading = p.heading;
            memcpy(row->sensors, s, sizeof s);
            row->reward_in_q12 = l_prev;
            row->left = wh.left;
            row->right = wh.right;
            row->contact = contact ? 1u : 0u;
        }
        if (acc != NULL) {
            sim_pose_t q = sim_world_pose(world);
            sim_behaviour_add(acc, q.x, q.y, contact);
        }
        sim_world_read_ir(world, ep->noise_sigma, &noise, s, clean);
        scored = ep->score == SIM_SCORE_NOISY ? s : clean;
        r = gnp_reward_q12(scored, wh);
        switch (ep->signal) {
        case SIM_SIGNAL_CLEAN:
            seen = clean;
            break;
        case SIM_SIGNAL_MEDIAN3:
            gnp_median3_push(&median3, s, filtered);
            seen = filtered;
            break;
        default:
            seen = s;
            break;
        }
        /* The same readings give the same reward: computed once. */
        l = (gnp_q12_t)(seen == scored ? r : gnp_reward_q12(seen, wh));
        sum += r;
        signal_sum += l;
        if (trace != NULL) {
            trace[t].reward_q12 = r;
            trace[t].signal_q12 = l;
            trace[t].reward = (double)r / GNP_Q12_ONE;
        }
        l_prev = l;
    }
    stats = sim_world_stats(world);
    if (result != NULL) {
        memset(result, 0, sizeof *result);
        result->reward_sum_q12 = sum;
        result->signal_sum_q12 = signal_sum;
        result->node_executions = nodes;
        result->steps = ep->steps;
        result->fitness = ep->steps > 0 ? (double)sum / GNP_Q12_ONE / (double)ep->steps : 0.0;
        result->contact_steps = (uint32_t)stats.contact_steps;
        result->box2d_steps = (uint32_t)stats.box2d_steps;
        result->end = sim_world_pose(world);
        if (acc != NULL) {
            result->behaviour = sim_behaviour_end(acc);
        }
    }
    return SIM_EPISODE_OK;
}
