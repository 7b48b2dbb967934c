/*
 * soak_agent.c - the agent for many steps under adversarial input (make
 * soak; make test runs a short pass under the sanitizers).
 *
 *   soak_agent [--steps N]     N control steps in all (default 1000000)
 *
 * The steps are shared out over every combination of
 *   sensors: all 0, all 1023, 0 and 1023 alternating step by step, a
 *            checkerboard of 0 and 1023 alternating, random 0..1023, random
 *            0..65535 (values above 1023 must read as 1023);
 *   rewards: eq. (7) computed on board from the sensors and the last wheel
 *            speeds (what a robot feeds itself), 0, the largest (+8 - 2^-12),
 *            the smallest (-8), the two extremes alternating, random raw
 *            Q3.12 values;
 *   learning: case A, case B, every rate at 1.0 (epsilon, alpha, gamma),
 *            alpha 0.5 with gamma 0 (exact halves, the reward as target),
 *            stage 2 fixed;
 * each on its own random 61-node genome with Q values over the whole range.
 *
 * Every step checks what gnp_agent.h and gnp_sarsa.h promise:
 *   - wheel speeds in -10..10, and equal to the last speed a processing
 *     node set on each wheel (0 before any);
 *   - time units: the step's nodes' delays (judgment 1, processing 5) add
 *     up to last_units, which is at least GNP_STEP_TIME_UNITS and below it
 *     plus the largest delay; last_nodes counts them (and the start node)
 *     and never exceeds GNP_MAX_NODES_PER_STEP;
 *   - Q: each Sarsa update (the pending pair of each stage, the step's
 *     reward on the first transition and 0 on the others) equals a double
 *     reference of gnp_sarsa.h's arithmetic (target r + gamma Q' rounded
 *     half away from zero and saturated, then Q + alpha (target - Q) the
 *     same), lies between Q and the target, and no other Q value moves;
 *     a fixed stage never changes its table.
 * It prints the totals: steps, transitions and updates checked, the range
 * of speeds, time units and Q values seen, and the updates that saturated.
 * Exit 0 when every check holds, 1 (naming the first failures) otherwise,
 * 2 on bad arguments.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "gnp_test_util.h"
#include "gnp/gnp_agent.h"
#include "gnp/gnp_reward.h"

enum { SENSOR_PATTERNS = 6, REWARD_PATTERNS = 6, SETTINGS = 5 };
static const char *const sensor_names[SENSOR_PATTERNS] = {"0", "1023", "0/1023 by step", "checkerboard",
                                                          "random 0..1023", "random 0..65535"};
static const char *const reward_names[REWARD_PATTERNS] = {"eq. 7 on board", "0", "max", "min",
                                                          "max/min", "random"};

/* What the observer sees of one run, and the totals of all. */
typedef struct {
    gnp_agent_t *agent;
    const gnp_genome_t *genome;
    gnp_q12_t q_sub[GNP_MAX_NODES][GNP_SUBNODES]; /* the tables as they must be */
    gnp_q12_t q_conn[GNP_MAX_NODES][GNP_SUBNODES][GNP_BRANCHES][GNP_CONNECTIONS];
    gnp_pending_t pending;
    int has_pending;
    gnp_q12_t reward;  /* credited to the next update of each stage */
    unsigned units;    /* this step's delays, as the observer counts them */
    unsigned nodes;
    int right, left;   /* the speeds processing nodes set */
    /* totals */
    unsigned long long transitions, updates, sat_top, sat_bottom, at_max, at_min;
    int q_lo, q_hi, units_lo, units_hi, nodes_lo, nodes_hi, speed_lo, speed_hi;
    unsigned long long units_sum, steps;
    unsigned long failures;
} soak_t;

static void failure(soak_t *s, const char *what, long long got, long long want)
{
    if (s->failures < 10) {
        fprintf(stderr, "soak: FAIL at step %llu: %s: %lld, expected %lld\n", s->steps, what, got, want);
    }
    s->failures++;
}

/* Round half away from zero, then clamp to Q3.12: the documented arithmetic. */
static double ref_round(double v)
{
    return v >= 0 ? floor(v + 0.5) : -floor(-v + 0.5);
}

static double ref_sat(double v)
{
    return v > 32767.0 ? 32767.0 : (v < -32768.0 ? -32768.0 : v);
}

/* Check one update of *actual (the agent's) against the reference from the
 * shadow value *shadow, then take it into the shadow. */
static void check_update(soak_t *s, gnp_q12_t *shadow, gnp_q12_t actual, gnp_q12_t q_next)
{
    const gnp_learning_t *L = &s->agent->learn;
    double q = *shadow;
    double target = ref_sat(s->reward + ref_round(q_next * (double)L->gamma / 32768.0));
    double want = ref_sat(q + ref_round((target - q) * (double)L->alpha / 32768.0));
    double lo = q < target ? q : target, hi = q < target ? target : q;
    s->updates++;
    if (actual != (gnp_q12_t)want) {
        failure(s, "Sarsa update (raw Q3.12)", actual, (long long)want);
    }
    if (actual < lo || actual > hi) {
        failure(s, "updated Q outside [Q, target]", actual, (long long)target);
    }
    if (target >= 32767.0 && s->reward + ref_round(q_next * (double)L->gamma / 32768.0) > 32767.0) {
        s->sat_top++;
    }
    if (target <= -32768.0 && s->reward + ref_round(q_next * (double)L->gamma / 32768.0) < -32768.0) {
        s->sat_bottom++;
    }
    *shadow = actual;
}

/* Called by the agent after each node's connection is chosen. */
static void observe(void *ctx, uint8_t node, uint8_t sub, uint8_t branch, uint8_t conn)
{
    soak_t *s = ctx;
    const gnp_agent_t *a = s->agent;
    const gnp_node_t *n = &s->genome->node[node];
    const gnp_learning_t *L = &a->learn;
    const gnp_pending_t *p = &s->pending;

    s->transitions++;
    s->nodes++;
    if (n->kind == (uint8_t)GNP_NODE_JUDGMENT) {
        s->units += GNP_DELAY_JUDGMENT;
    } else {
        int speed = n->sub[sub].param[GNP_PARAM_SPEED];
        s->units += GNP_DELAY_PROCESSING;
        if (n->sub[sub].function == GNP_WHEEL_RIGHT) {
            s->right = speed;
        } else {
            s->left = speed;
        }
    }
    if (L->learning && s->has_pending) {
        /* Q' is read before the update writes: take it from the shadow. */
        if ((L->fixed_stages & GNP_FIX_SUBNODE) == 0u) {
            gnp_q12_t next = s->q_sub[node][sub];
            check_update(s, &s->q_sub[p->node][p->sub], a->q_sub[p->node][p->sub], next);
        }
        if ((L->fixed_stages & GNP_FIX_CONNECTION) == 0u) {
            gnp_q12_t next = s->q_conn[node][sub][branch][conn];
            check_update(s, &s->q_conn[p->node][p->sub][p->branch][p->conn],
                         a->q_conn[p->node][p->sub][p->branch][p->conn], next);
        }
    }
    s->pending.node = node;
    s->pending.sub = (L->fixed_stages & GNP_FIX_SUBNODE) != 0u ? 0 : sub;
    s->pending.branch = branch;
    s->pending.conn = (L->fixed_stages & GNP_FIX_CONNECTION) != 0u ? 0 : conn;
    s->has_pending = 1;
    s->reward = 0;
}

static void sensors_for(int pattern, unsigned long step, test_rng_t *rng, uint16_t out[GNP_SENSORS])
{
    unsigned k;
    for (k = 0; k < GNP_SENSORS; k++) {
        switch (pattern) {
        case 0: out[k] = 0; break;
        case 1: out[k] = GNP_SENSOR_MAX; break;
        case 2: out[k] = (step & 1u) ? GNP_SENSOR_MAX : 0; break;
        case 3: out[k] = ((step + k) & 1u) ? GNP_SENSOR_MAX : 0; break;
        case 4: out[k] = (uint16_t)test_rng_int(rng, 0, GNP_SENSOR_MAX); break;
        default: out[k] = (uint16_t)test_rng_int(rng, 0, 65535); break;
        }
    }
}

static gnp_q12_t reward_for(int pattern, unsigned long step, test_rng_t *rng, const uint16_t sensors[GNP_SENSORS],
                            gnp_wheels_t wheels)
{
    switch (pattern) {
    case 0: return gnp_reward_q12(sensors, wheels);
    case 1: return 0;
    case 2: return GNP_Q12_MAX;
    case 3: return GNP_Q12_MIN;
    case 4: return (step & 1u) ? GNP_Q12_MIN : GNP_Q12_MAX;
    default: return (gnp_q12_t)test_rng_int(rng, -32768, 32767);
    }
}

static gnp_learning_t setting(int which)
{
    gnp_learning_t L = GNP_LEARNING_IMPLEMENTATION;
    switch (which) {
    case 0: break; /* case A: epsilon 0.01, alpha 0.1, gamma 0.9 */
    case 1: L.epsilon = GNP_P15_RATIO(15, 100); L.alpha = GNP_P15_RATIO(7, 10); break; /* case B */
    case 2: L.epsilon = L.alpha = L.gamma = (gnp_p15_t)GNP_P15_ONE; break;
    case 3: L.epsilon = GNP_P15_RATIO(15, 100); L.alpha = GNP_P15_RATIO(1, 2); L.gamma = 0; break;
    default: L.fixed_stages = GNP_FIX_CONNECTION; break;
    }
    return L;
}

static void minmax(int v, int *lo, int *hi)
{
    if (v < *lo) {
        *lo = v;
    }
    if (v > *hi) {
        *hi = v;
    }
}

/* One run: a fresh agent on its own genome for `steps` steps. */
static void soak_run(soak_t *s, int sp, int rp, int ls, unsigned long steps, uint64_t seed)
{
    static gnp_genome_t genome;
    static gnp_agent_t agent;
    test_rng_t rng = {seed};
    gnp_learning_t L = setting(ls);
    gnp_fault_t fault;
    gnp_wheels_t wheels = {0, 0};
    unsigned long t;
    unsigned i, ip, q, r;

    test_genome_random(&genome, GNP_MAX_NODES, &rng, 32767);
    if (gnp_agent_init(&agent, &genome, &L, (uint32_t)seed, &fault) != GNP_OK) {
        failure(s, "gnp_agent_init on a valid genome", fault.status, GNP_OK);
        return;
    }
    s->agent = &agent;
    s->genome = &genome;
    memcpy(s->q_sub, agent.q_sub, sizeof s->q_sub);
    memcpy(s->q_conn, agent.q_conn, sizeof s->q_conn);
    s->has_pending = 0;
    s->right = s->left = 0;
    gnp_agent_observe(&agent, observe, s);

    for (t = 0; t < steps; t++) {
        uint16_t sensors[GNP_SENSORS];
        int first = t == 0;
        gnp_q12_t reward;
        sensors_for(sp, t, &rng, sensors);
        reward = reward_for(rp, t, &rng, sensors, wheels);
        s->reward = reward;
        s->units = 0;
        s->nodes = first ? 1u : 0u; /* the start node runs once, at the first step */
        wheels = gnp_agent_step(&agent, sensors, reward);
        s->steps++;

        if (wheels.right != s->right) {
            failure(s, "right wheel against the last speed set", wheels.right, s->right);
        }
        if (wheels.left != s->left) {
            failure(s, "left wheel against the last speed set", wheels.left, s->left);
        }
        minmax(wheels.right, &s->speed_lo, &s->speed_hi);
        minmax(wheels.left, &s->speed_lo, &s->speed_hi);
        if (wheels.right < -GNP_SPEED_MAX || wheels.right > GNP_SPEED_MAX || wheels.left < -GNP_SPEED_MAX ||
            wheels.left > GNP_SPEED_MAX) {
            failure(s, "wheel speed out of range", wheels.right, wheels.left);
        }
        if (agent.last_units != s->units) {
            failure(s, "last_units against the nodes' delays", agent.last_units, s->units);
        }
        if (agent.last_units < GNP_STEP_TIME_UNITS || agent.last_units >= GNP_STEP_TIME_UNITS + GNP_DELAY_PROCESSING) {
            failure(s, "time units of a step", agent.last_units, GNP_STEP_TIME_UNITS);
        }
        if (agent.last_nodes != s->nodes || agent.last_nodes > GNP_MAX_NODES_PER_STEP) {
            failure(s, "nodes of a step", agent.last_nodes, s->nodes);
        }
        minmax(agent.last_units, &s->units_lo, &s->units_hi);
        minmax(agent.last_nodes, &s->nodes_lo, &s->nodes_hi);
        s->units_sum += agent.last_units;
        if (memcmp(s->q_sub, agent.q_sub, sizeof s->q_sub) != 0 ||
            memcmp(s->q_conn, agent.q_conn, sizeof s->q_conn) != 0) {
            failure(s, "a Q value that no update named changed (tables differ)", 1, 0);
            memcpy(s->q_sub, agent.q_sub, sizeof s->q_sub);
            memcpy(s->q_conn, agent.q_conn, sizeof s->q_conn);
        }
    }
    if (agent.steps != steps) {
        failure(s, "the agent's step count", agent.steps, (long long)steps);
    }
    for (i = 1; i < genome.n_nodes; i++) {
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            minmax(agent.q_sub[i][ip], &s->q_lo, &s->q_hi);
            s->at_max += agent.q_sub[i][ip] == GNP_Q12_MAX ? 1u : 0u;
            s->at_min += agent.q_sub[i][ip] == GNP_Q12_MIN ? 1u : 0u;
            for (q = 0; q < GNP_BRANCHES; q++) {
                for (r = 0; r < GNP_CONNECTIONS; r++) {
                    gnp_q12_t v = agent.q_conn[i][ip][q][r];
                    minmax(v, &s->q_lo, &s->q_hi);
                    s->at_max += v == GNP_Q12_MAX ? 1u : 0u;
                    s->at_min += v == GNP_Q12_MIN ? 1u : 0u;
                }
            }
        }
    }
}

int main(int argc, char **argv)
{
    static soak_t s;
    unsigned long total = 1000000, per_run;
    int runs = SENSOR_PATTERNS * REWARD_PATTERNS * SETTINGS;
    int sp, rp, ls;

    if (argc == 3 && strcmp(argv[1], "--steps") == 0) {
        char *end;
        total = strtoul(argv[2], &end, 10);
        if (*end != '\0' || total < (unsigned long)runs) {
            fprintf(stderr, "soak_agent: --steps '%s': an integer of at least %d expected\n", argv[2], runs);
            return 2;
        }
    } else if (argc != 1) {
        fprintf(stderr, "usage: soak_agent [--steps N]\n");
        return 2;
    }
    per_run = total / (unsigned long)runs;
    s.q_lo = s.units_lo = s.nodes_lo = s.speed_lo = 1 << 30;
    s.q_hi = s.units_hi = s.nodes_hi = s.speed_hi = -(1 << 30);
    for (sp = 0; sp < SENSOR_PATTERNS; sp++) {
        for (rp = 0; rp < REWARD_PATTERNS; rp++) {
            for (ls = 0; ls < SETTINGS; ls++) {
                unsigned long before = s.failures;
                unsigned long steps = per_run + ((sp == 0 && rp == 0 && ls == 0) ? total % (unsigned long)runs : 0);
                soak_run(&s, sp, rp, ls, steps, 1000u + (uint64_t)(sp * 100 + rp * 10 + ls));
                if (s.failures != before) {
                    fprintf(stderr, "soak: ... in the run: sensors %s, rewards %s, learning setting %d\n",
                            sensor_names[sp], reward_names[rp], ls);
                }
            }
        }
    }
    printf("soak: %llu steps in %d runs (%d sensor x %d reward patterns x %d learning settings, "
           "one random 61-node genome each)\n",
           s.steps, runs, SENSOR_PATTERNS, REWARD_PATTERNS, SETTINGS);
    printf("soak: %llu node transitions, %llu Sarsa updates checked against the double reference\n",
           s.transitions, s.updates);
    printf("soak: wheel speeds seen %d..%d; time units per step %d..%d (mean %.2f), nodes per step %d..%d\n",
           s.speed_lo, s.speed_hi, s.units_lo, s.units_hi, (double)s.units_sum / (double)s.steps, s.nodes_lo,
           s.nodes_hi);
    printf("soak: Q values at the end %d..%d (%llu at the top, %llu at the bottom); targets saturated "
           "%llu times at the top, %llu at the bottom\n",
           s.q_lo, s.q_hi, s.at_max, s.at_min, s.sat_top, s.sat_bottom);
    if (s.failures != 0) {
        printf("soak: %lu checks FAILED\n", s.failures);
        return 1;
    }
    if (s.sat_top == 0 || s.sat_bottom == 0 || s.at_max == 0 || s.at_min == 0) {
        printf("soak: FAIL: the extreme rewards never drove Q into saturation (the soak proves too little)\n");
        return 1;
    }
    printf("soak: ok\n");
    return 0;
}
