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

int sim_learning_method(const char *name, gnp_learning_t *learn)
{
    if (strcmp(name, "tsrl") == 0) {
        learn->learning = true;
        learn->fixed_stages = 0;
    } else if (strcmp(name, "rl") == 0) {
        learn->learning = true;
        learn->fixed_stages = GNP_FIX_CONNECTION;
    } else if (strcmp(name, "gnp") == 0) {
        learn->learning = false;
        learn->fixed_stages = GNP_FIX_SUBNODE | GNP_FIX_CONNECTION;
    } else {
        return -1;
    }
    return 0;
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
    uint16_t s[GNP_SENSORS];
    gnp_q12_t r_prev = 0;
    int64_t sum = 0;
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
    sim_rng_seed(&noise, sim_episode_noise_seed(ep->seed));
    sim_world_read_ir(world, ep->noise_sigma, &noise, s);
    for (t = 0; t < ep->steps; t++) {
        sim_pose_t p = sim_world_pose(world);
        gnp_wheels_t wh = gnp_agent_step(agent, s, r_prev);
        bool contact = sim_world_step(world, wh.left, wh.right);
        gnp_q12_t r;
        if (trace != NULL) {
            sim_trace_row_t *row = &trace[t];
            row->step = t;
            row->x = p.x;
            row->y = p.y;
            row->heading = p.heading;
            memcpy(row->sensors, s, sizeof s);
            row->reward_in_q12 = r_prev;
            row->left = wh.left;
            row->right = wh.right;
            row->contact = contact ? 1u : 0u;
        }
        sim_world_read_ir(world, ep->noise_sigma, &noise, s);
        r = gnp_reward_q12(s, wh.right, wh.left);
        sum += r;
        if (trace != NULL) {
            trace[t].reward_q12 = r;
            trace[t].reward = (double)r / GNP_Q12_ONE;
        }
        r_prev = r;
    }
    stats = sim_world_stats(world);
    if (result != NULL) {
        result->reward_sum_q12 = sum;
        result->steps = ep->steps;
        result->fitness = ep->steps > 0 ? (double)sum / GNP_Q12_ONE / (double)ep->steps : 0.0;
        result->contact_steps = (uint32_t)stats.contact_steps;
        result->box2d_steps = (uint32_t)stats.box2d_steps;
        result->end = sim_world_pose(world);
    }
    return SIM_EPISODE_OK;
}
