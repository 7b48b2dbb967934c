/* test_agent.c - the interpreter on genomes worked out by hand, two-stage
 * Sarsa step by step, and a golden hash of a long scripted run. */
#include "gnp_test_util.h"

#include <stdio.h>
#include <string.h>

#include "gnp/gnp_agent.h"
#include "gnp/gnp_reward.h"

static const gnp_learning_t frozen = {0, 0, 0, false, 0};

static void set_processing(gnp_genome_t *g, unsigned i, unsigned ip, uint8_t wheel, int speed,
                           uint8_t to)
{
    gnp_subnode_t *s = &g->node[i].sub[ip];
    unsigned r;
    g->node[i].kind = GNP_NODE_PROCESSING;
    memset(s, 0, sizeof *s);
    s->function = wheel;
    s->param[GNP_PARAM_SPEED] = (int16_t)speed;
    for (r = 0; r < GNP_CONNECTIONS; r++) {
        s->branch[0].target[r] = to;
    }
}

static void set_judgment(gnp_genome_t *g, unsigned i, unsigned ip, uint8_t sensor, int beta,
                         int alpha, uint8_t near_to, uint8_t far_to)
{
    gnp_subnode_t *s = &g->node[i].sub[ip];
    unsigned r;
    g->node[i].kind = GNP_NODE_JUDGMENT;
    memset(s, 0, sizeof *s);
    s->function = sensor;
    s->param[GNP_PARAM_BETA] = (int16_t)beta;
    s->param[GNP_PARAM_ALPHA] = (int16_t)alpha;
    for (r = 0; r < GNP_CONNECTIONS; r++) {
        s->branch[0].target[r] = near_to;
        s->branch[1].target[r] = far_to;
    }
}

/*   0 start -> 1
 *   1 P right = 5        -> 2
 *   2 P left = -3        -> 3
 *   3 J sensor 2 (100, 200): near -> 1, far -> 4
 *   4 P right = -7       -> 2
 * Every sub node of a node is the same, so the choice does not matter. */
static void build_hand_genome(gnp_genome_t *g)
{
    unsigned ip;
    test_genome_blank(g, 5);
    for (ip = 0; ip < GNP_SUBNODES; ip++) {
        set_processing(g, 1, ip, GNP_WHEEL_RIGHT, 5, 2);
        set_processing(g, 2, ip, GNP_WHEEL_LEFT, -3, 3);
        set_judgment(g, 3, ip, 2, 100, 200, 1, 4);
        set_processing(g, 4, ip, GNP_WHEEL_RIGHT, -7, 2);
    }
}

static void test_hand_genome_speeds_and_time(void **state)
{
    gnp_genome_t g;
    gnp_agent_t a;
    uint16_t near[GNP_SENSORS] = {0, 0, 1023, 0, 0, 0, 0, 0};
    uint16_t far[GNP_SENSORS] = {0};
    gnp_wheels_t w;
    (void)state;
    build_hand_genome(&g);
    assert_int_equal(gnp_agent_init(&a, &g, &frozen, 1u, NULL), GNP_OK);

    /* step 1: start (0 units) -> P1 (5) -> P2 (10): ends. */
    w = gnp_agent_step(&a, far, 0);
    assert_int_equal(w.right, 5);
    assert_int_equal(w.left, -3);
    assert_int_equal(a.last_nodes, 3);
    assert_int_equal(a.last_units, 10);
    assert_int_equal(a.current, 3);

    /* step 2: J3 near (1) -> P1 (6) -> P2 (11): ends, 1 unit dropped. */
    w = gnp_agent_step(&a, near, 0);
    assert_int_equal(w.right, 5);
    assert_int_equal(w.left, -3);
    assert_int_equal(a.last_nodes, 3);
    assert_int_equal(a.last_units, 11);

    /* step 3: J3 far (1) -> P4 right -7 (6) -> P2 (11). */
    w = gnp_agent_step(&a, far, 0);
    assert_int_equal(w.right, -7);
    assert_int_equal(w.left, -3);
    assert_int_equal(a.last_units, 11);
    assert_int_equal(a.steps, 3);

    /* Sensor values above 1023 read as 1023 ("near"). */
    {
        uint16_t over[GNP_SENSORS] = {0, 0, 60000, 0, 0, 0, 0, 0};
        w = gnp_agent_step(&a, over, 0);
        assert_int_equal(w.right, 5);
    }
}

static void test_worst_case_step_is_bounded(void **state)
{
    /* All judgments, each looping to itself: a step runs exactly 10 of
     * them (plus the start node on the first step) and then ends. */
    gnp_genome_t g;
    gnp_agent_t a;
    uint16_t s[GNP_SENSORS] = {0};
    unsigned ip;
    int k;
    (void)state;
    test_genome_blank(&g, 2);
    for (ip = 0; ip < GNP_SUBNODES; ip++) {
        set_judgment(&g, 1, ip, 0, 0, 1023, 1, 1);
    }
    assert_int_equal(gnp_agent_init(&a, &g, &frozen, 1u, NULL), GNP_OK);
    gnp_agent_step(&a, s, 0);
    assert_int_equal(a.last_nodes, GNP_MAX_NODES_PER_STEP);
    assert_int_equal(a.last_units, GNP_STEP_TIME_UNITS);
    for (k = 0; k < 5; k++) {
        gnp_wheels_t w = gnp_agent_step(&a, s, 0);
        assert_int_equal(a.last_nodes, GNP_STEP_TIME_UNITS / GNP_DELAY_JUDGMENT);
        assert_int_equal(w.right, 0); /* wheels never set: still stopped */
        assert_int_equal(w.left, 0);
    }
}

/*   0 start -> 1
 *   1 P: sub 0 right = 10 (QSS 0.5), sub 1 right = -10 (QSS 0); both -> 2,
 *        QBS of sub 0's connections (0.25, 0, ...)
 *   2 P: sub 0 left = 10 (QSS 0.5), sub 1 left = -10 (QSS 0); both -> 1,
 *        QBS of sub 0's connections (0.25, 0, ...)
 * eps = 0, alpha = gamma = 0.5: every update can be worked out on paper. */
static void build_learning_genome(gnp_genome_t *g)
{
    unsigned ip;
    test_genome_blank(g, 3);
    for (ip = 0; ip < GNP_SUBNODES; ip++) {
        int speed = ip == 0 ? 10 : -10;
        set_processing(g, 1, ip, GNP_WHEEL_RIGHT, speed, 2);
        set_processing(g, 2, ip, GNP_WHEEL_LEFT, speed, 1);
    }
    g->node[1].sub[0].q = 2048;
    g->node[2].sub[0].q = 2048;
    g->node[1].sub[0].branch[0].q[0] = 1024;
    g->node[2].sub[0].branch[0].q[0] = 1024;
}

static void test_two_stage_sarsa_by_hand(void **state)
{
    gnp_genome_t g;
    gnp_agent_t a;
    gnp_learning_t L = {0, 16384, 16384, true, 0};
    uint16_t s[GNP_SENSORS] = {0};
    gnp_wheels_t w;
    (void)state;
    build_learning_genome(&g);
    assert_int_equal(gnp_agent_init(&a, &g, &L, 1u, NULL), GNP_OK);

    /* Step 1: start -> node 1 (sub 0, conn 0; nothing pending yet) -> node 2:
     *   QSS(1,0) = .5 + .5 (0 + .5 * .5 - .5)   = .375  (1536)
     *   QBS(1,0,0,0) = .25 + .5 (0 + .5 * .25 - .25) = .1875 (768) */
    w = gnp_agent_step(&a, s, 0);
    assert_int_equal(w.right, 10);
    assert_int_equal(w.left, 10);
    assert_int_equal(a.q_sub[1][0], 1536);
    assert_int_equal(a.q_conn[1][0][0][0], 768);
    assert_int_equal(a.q_sub[2][0], 2048);

    /* Step 2, r(1) = 1.0 credited to the pairs chosen last in step 1
     * (node 2's), then node 1 -> node 2 again with r = 0:
     *   QSS(2,0) = .5 + .5 (1 + .5 * .375 - .5)      = .84375 (3456)
     *   QBS(2,0,0,0) = .25 + .5 (1 + .5 * .1875 - .25) = .671875 (2752)
     *   QSS(1,0) = .375 + .5 (0 + .5 * .84375 - .375) = .3984375 (1632)
     *   QBS(1,0,0,0) = .1875 + .5 (0 + .5 * .671875 - .1875) = .26171875 (1072) */
    gnp_agent_step(&a, s, 4096);
    assert_int_equal(a.q_sub[2][0], 3456);
    assert_int_equal(a.q_conn[2][0][0][0], 2752);
    assert_int_equal(a.q_sub[1][0], 1632);
    assert_int_equal(a.q_conn[1][0][0][0], 1072);
    /* The unchosen sub nodes never move. */
    assert_int_equal(a.q_sub[1][GNP_SUBNODES - 1], GNP_SUBNODES > 1 ? 0 : 1632);

    /* Store the learned values into a copy of the genome: still valid, and
     * an agent started from it starts from the learned tables. */
    {
        gnp_genome_t learned = g;
        gnp_agent_t b;
        gnp_agent_store_q(&a, &learned);
        assert_int_equal(learned.node[2].sub[0].q, 3456);
        assert_int_equal(learned.node[1].sub[0].branch[0].q[0], 1072);
        assert_int_equal(learned.node[0].sub[0].q, 0);
        assert_int_equal(gnp_agent_init(&b, &learned, &L, 1u, NULL), GNP_OK);
        assert_memory_equal(b.q_sub, a.q_sub, sizeof a.q_sub);
        assert_memory_equal(b.q_conn, a.q_conn, sizeof a.q_conn);
    }
}

static void test_learning_off_freezes_q(void **state)
{
    gnp_genome_t g;
    gnp_agent_t a;
    test_rng_t r = {5};
    gnp_learning_t L = {GNP_P15_RATIO(15, 100), 22938, 29491, false, 0};
    uint16_t s[GNP_SENSORS];
    int k, j;
    (void)state;
    test_genome_random(&g, GNP_MAX_NODES, &r, 8000);
    assert_int_equal(gnp_agent_init(&a, &g, &L, 9u, NULL), GNP_OK);
    for (k = 0; k < 500; k++) {
        for (j = 0; j < GNP_SENSORS; j++) {
            s[j] = (uint16_t)test_rng_int(&r, 0, 1023);
        }
        gnp_agent_step(&a, s, 4096);
    }
    {
        gnp_genome_t after = g;
        gnp_agent_store_q(&a, &after);
        assert_memory_equal(&after, &g, sizeof g);
    }
    /* Switching learning on between steps makes the tables move. */
    L.learning = true;
    assert_int_equal(gnp_agent_set_learning(&a, &L), GNP_OK);
    for (k = 0; k < 50; k++) {
        gnp_agent_step(&a, s, 4096);
    }
    {
        gnp_genome_t after = g;
        gnp_agent_store_q(&a, &after);
        assert_memory_not_equal(&after, &g, sizeof g);
    }
}

static void test_init_rejects_bad_input(void **state)
{
    gnp_genome_t g;
    gnp_agent_t a;
    gnp_fault_t f;
    gnp_learning_t bad = {32769, 0, 0, true, 0};
    (void)state;
    build_hand_genome(&g);
    g.node[3].sub[0].param[GNP_PARAM_ALPHA] = 100; /* beta == alpha */
    a.wheels.right = 3;
    assert_int_equal(gnp_agent_init(&a, &g, &frozen, 1u, &f), GNP_ERR_FUZZY_ORDER);
    assert_int_equal(f.node, 3);
    assert_int_equal(a.wheels.right, 0); /* stopped, not running a bad genome */
    assert_null(a.genome);
    build_hand_genome(&g);
    assert_int_equal(gnp_agent_init(&a, &g, &bad, 1u, &f), GNP_ERR_LEARNING_PARAM);
    assert_int_equal(f.status, GNP_ERR_LEARNING_PARAM);
    assert_int_equal(gnp_agent_init(&a, &g, NULL, 1u, NULL), GNP_ERR_NULL);
    assert_int_equal(gnp_agent_init(NULL, &g, &frozen, 1u, NULL), GNP_ERR_NULL);
    assert_int_equal(gnp_agent_init(&a, &g, &frozen, 1u, NULL), GNP_OK);
    assert_int_equal(gnp_agent_set_learning(&a, &bad), GNP_ERR_LEARNING_PARAM);
    assert_int_equal(a.learn.epsilon, 0);
    bad.epsilon = 0;
    bad.fixed_stages = 4; /* no such stage */
    assert_int_equal(gnp_agent_set_learning(&a, &bad), GNP_ERR_LEARNING_PARAM);
    bad.fixed_stages = 0;
    bad.alpha = GNP_P15_ONE + 1;
    assert_int_equal(gnp_agent_set_learning(&a, &bad), GNP_ERR_LEARNING_PARAM);
    bad.alpha = 0;
    bad.gamma = GNP_P15_ONE + 1;
    assert_int_equal(gnp_agent_set_learning(&a, &bad), GNP_ERR_LEARNING_PARAM);
    bad.gamma = GNP_P15_ONE; /* 1.0 itself is allowed */
    assert_int_equal(gnp_agent_set_learning(&a, &bad), GNP_OK);
    {
        /* Each rate: 1.0 accepted, one step above it (2^-15) rejected. */
        gnp_p15_t *rates[3];
        gnp_learning_t L = frozen;
        int k;
        rates[0] = &L.epsilon;
        rates[1] = &L.alpha;
        rates[2] = &L.gamma;
        for (k = 0; k < 3; k++) {
            L = frozen;
            *rates[k] = (gnp_p15_t)GNP_P15_ONE;
            assert_int_equal(gnp_agent_set_learning(&a, &L), GNP_OK);
            *rates[k] = (gnp_p15_t)(GNP_P15_ONE + 1u);
            assert_int_equal(gnp_agent_set_learning(&a, &L), GNP_ERR_LEARNING_PARAM);
            assert_int_equal(gnp_agent_init(&a, &g, &L, 1u, &f), GNP_ERR_LEARNING_PARAM);
        }
    }
}

/* gnp_agent_store_q() writes at most GNP_MAX_NODES nodes whatever the
 * genome it is given says (the sanitizers would see a write past node[]). */
static void test_store_q_clamps_the_node_count(void **state)
{
    gnp_genome_t g;
    gnp_genome_t out;
    gnp_agent_t a;
    (void)state;
    build_hand_genome(&g);
    assert_int_equal(gnp_agent_init(&a, &g, &frozen, 1u, NULL), GNP_OK);
    a.q_sub[1][0] = 77;
    a.q_conn[GNP_MAX_NODES - 1][0][0][0] = 55;
    memset(&out, 0, sizeof out);
    out.n_nodes = GNP_MAX_NODES + 1;
    out.node[GNP_MAX_NODES - 1].kind = GNP_NODE_PROCESSING;
    out.node[1].kind = GNP_NODE_PROCESSING;
    gnp_agent_store_q(&a, &out);
    assert_int_equal(out.node[1].sub[0].q, 77);
    assert_int_equal(out.node[GNP_MAX_NODES - 1].sub[0].branch[0].q[0], 55);
}

/* store_q writes Q values only: the start node has none, so whatever its
 * slots hold in the destination stays (header: "Only the Q values are
 * written"). */
static void test_store_q_leaves_the_start_node(void **state)
{
    gnp_genome_t g, out;
    gnp_agent_t a;
    gnp_learning_t L = {32768, 32768, 32768, true, 0};
    uint16_t s[GNP_SENSORS] = {400, 0, 900, 0, 100, 0, 700, 0};
    unsigned ip, q, r;
    int k;
    (void)state;
    build_hand_genome(&g);
    assert_int_equal(gnp_agent_init(&a, &g, &L, 3u, NULL), GNP_OK);
    for (k = 0; k < 50; k++) {
        gnp_agent_step(&a, s, 4096);
    }
    out = g;
    for (ip = 0; ip < GNP_SUBNODES; ip++) {
        out.node[0].sub[ip].q = 1234;
        for (q = 0; q < GNP_BRANCHES; q++) {
            for (r = 0; r < GNP_CONNECTIONS; r++) {
                out.node[0].sub[ip].branch[q].q[r] = -1234;
            }
        }
    }
    gnp_agent_store_q(&a, &out);
    for (ip = 0; ip < GNP_SUBNODES; ip++) {
        assert_int_equal(out.node[0].sub[ip].q, 1234);
        for (q = 0; q < GNP_BRANCHES; q++) {
            for (r = 0; r < GNP_CONNECTIONS; r++) {
                assert_int_equal(out.node[0].sub[ip].branch[q].q[r], -1234);
            }
        }
    }
    assert_memory_not_equal(&out.node[1], &g.node[1], sizeof g.node[1]); /* the rest did learn */
}

/* Programming errors are GNP_ASSERT failures in this build (gnp_assert.h):
 * a NULL agent or sensors, a step after a failed init, a NULL genome to
 * store into.  Bad data stays a returned status (the test above). */
static void test_programming_errors_assert(void **state)
{
    static gnp_genome_t g;
    static gnp_agent_t a;
    uint16_t s[GNP_SENSORS] = {0};
    (void)state;
    build_hand_genome(&g);
    expect_assert_failure(gnp_agent_step(NULL, s, 0));
    assert_int_equal(gnp_agent_init(&a, &g, &frozen, 1u, NULL), GNP_OK);
    expect_assert_failure(gnp_agent_step(&a, NULL, 0));
    expect_assert_failure(gnp_agent_store_q(&a, NULL));
    expect_assert_failure(gnp_agent_store_q(NULL, &g));
    expect_assert_failure(gnp_agent_observe(NULL, NULL, NULL));
    expect_assert_failure(gnp_agent_set_learning(NULL, &frozen));
    gnp_agent_step(&a, s, 0); /* a good agent steps */
    g.node[3].sub[0].param[GNP_PARAM_ALPHA] = 100; /* beta == alpha: init fails */
    assert_int_equal(gnp_agent_init(&a, &g, &frozen, 1u, NULL), GNP_ERR_FUZZY_ORDER);
    expect_assert_failure(gnp_agent_step(&a, s, 0));
}

/* Observer: records what the agent reports, and checks the fixed stages. */
typedef struct {
    unsigned calls;
    unsigned nonzero_sub;
    unsigned nonzero_conn;
} visits_t;

static void count_visit(void *ctx, uint8_t node, uint8_t sub, uint8_t branch, uint8_t conn)
{
    visits_t *v = ctx;
    (void)branch;
    assert_true(node >= 1 && node < GNP_MAX_NODES);
    v->calls++;
    v->nonzero_sub += sub != 0 ? 1u : 0u;
    v->nonzero_conn += conn != 0 ? 1u : 0u;
}

static void run_fixed(uint8_t fixed, visits_t *v, gnp_genome_t *after, const gnp_genome_t *g)
{
    gnp_agent_t a;
    gnp_learning_t L = {32768, 22938, 29491, true, fixed}; /* eps = 1: always explore */
    uint16_t s[GNP_SENSORS] = {400, 0, 900, 0, 100, 0, 700, 0};
    int k;
    memset(v, 0, sizeof *v);
    assert_int_equal(gnp_agent_init(&a, g, &L, 5u, NULL), GNP_OK);
    gnp_agent_observe(&a, count_visit, v);
    for (k = 0; k < 300; k++) {
        gnp_agent_step(&a, s, 2000);
    }
    *after = *g;
    gnp_agent_store_q(&a, after);
}

static void test_fixed_stages_for_ablations(void **state)
{
    gnp_genome_t g, after;
    test_rng_t r = {21};
    visits_t v;
    unsigned i, ip;
    (void)state;
    test_genome_random(&g, GNP_MAX_NODES, &r, 0);

    /* Full TSRL with eps = 1 explores both stages (when they have a choice). */
    run_fixed(0, &v, &after, &g);
    assert_true(v.calls >= 300u * 2u);
    assert_true(GNP_SUBNODES == 1 || v.nonzero_sub > 0);
    assert_true(GNP_CONNECTIONS == 1 || v.nonzero_conn > 0);

    /* Single-stage GNP-RL: connection 0 always, QBS untouched, QSS learns. */
    run_fixed(GNP_FIX_CONNECTION, &v, &after, &g);
    assert_int_equal(v.nonzero_conn, 0);
    assert_true(GNP_SUBNODES == 1 || v.nonzero_sub > 0);
    for (i = 1; i < g.n_nodes; i++) {
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            assert_memory_equal(after.node[i].sub[ip].branch, g.node[i].sub[ip].branch,
                                sizeof g.node[i].sub[ip].branch);
        }
    }
    assert_memory_not_equal(&after, &g, sizeof g);

    /* Plain GNP: sub node 0 and connection 0 always; no Q value moves. */
    run_fixed(GNP_FIX_SUBNODE | GNP_FIX_CONNECTION, &v, &after, &g);
    assert_int_equal(v.nonzero_sub, 0);
    assert_int_equal(v.nonzero_conn, 0);
    assert_memory_equal(&after, &g, sizeof g);
}

/* Runs a scripted episode; returns the FNV-1a hash of every step's wheel
 * speeds and the final Q tables. */
static uint64_t scripted_run(uint32_t agent_seed, gnp_p15_t eps, gnp_p15_t alpha, int steps)
{
    gnp_genome_t g;
    gnp_agent_t a;
    test_rng_t r = {77};
    gnp_learning_t L = {eps, alpha, GNP_P15_RATIO(9, 10), true, 0};
    uint16_t s[GNP_SENSORS];
    gnp_q12_t reward = 0;
    uint64_t h = IO_FNV1A64_INIT;
    int k, j;
    test_genome_random(&g, GNP_MAX_NODES, &r, 0);
    assert_int_equal(gnp_agent_init(&a, &g, &L, agent_seed, NULL), GNP_OK);
    for (k = 0; k < steps; k++) {
        gnp_wheels_t w;
        for (j = 0; j < GNP_SENSORS; j++) {
            s[j] = (uint16_t)test_rng_int(&r, 0, 1023);
        }
        w = gnp_agent_step(&a, s, reward);
        reward = gnp_reward_q12(s, w);
        h = io_fnv1a64(h, &w.right, 1);
        h = io_fnv1a64(h, &w.left, 1);
    }
    h = io_fnv1a64(h, a.q_sub, sizeof a.q_sub);
    return io_fnv1a64(h, a.q_conn, sizeof a.q_conn);
}

static void test_deterministic_and_seed_dependent(void **state)
{
    (void)state;
    assert_true(scripted_run(3u, 4915, 22938, 2000) == scripted_run(3u, 4915, 22938, 2000));
    assert_true(scripted_run(3u, 4915, 22938, 2000) != scripted_run(4u, 4915, 22938, 2000));
}

#define PAPER_SHAPE (GNP_MAX_NODES == 61 && GNP_SUBNODES == 2 && GNP_CONNECTIONS == 2)
#if PAPER_SHAPE
static void test_golden_hash(void **state)
{
    /* Guards the exact behaviour of the paper's configuration: any change to
     * selection, draws, branching, timing or updates moves this hash.  If a
     * change is intended, say so in the commit and update the value. */
    uint64_t h = scripted_run(2019u, GNP_P15_RATIO(15, 100), GNP_P15_RATIO(7, 10), 5000);
    (void)state;
    if (h != 0x16b4ecd00b36ebf7ull) {
        fail_msg("golden hash moved: %016llx", (unsigned long long)h);
    }
}
#endif

static void test_saturation_stress(void **state)
{
    /* gamma = alpha = 1, rewards at the format's limits: Q values pin at the
     * limits, nothing wraps (the sanitizers watch for overflow). */
    gnp_genome_t g;
    gnp_agent_t a;
    test_rng_t r = {8};
    gnp_learning_t L = {GNP_P15_RATIO(1, 2), 32768, 32768, true, 0};
    uint16_t s[GNP_SENSORS] = {500, 500, 500, 500, 500, 500, 500, 500};
    int k;
    (void)state;
    test_genome_random(&g, GNP_MAX_NODES, &r, 32767);
    assert_int_equal(gnp_agent_init(&a, &g, &L, 1u, NULL), GNP_OK);
    for (k = 0; k < 3000; k++) {
        gnp_agent_step(&a, s, (k / 100) % 2 ? GNP_Q12_MAX : GNP_Q12_MIN);
    }
    assert_true(a.steps == 3000u);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_genome_speeds_and_time),
        cmocka_unit_test(test_worst_case_step_is_bounded),
        cmocka_unit_test(test_two_stage_sarsa_by_hand),
        cmocka_unit_test(test_learning_off_freezes_q),
        cmocka_unit_test(test_init_rejects_bad_input),
        cmocka_unit_test(test_store_q_clamps_the_node_count),
        cmocka_unit_test(test_store_q_leaves_the_start_node),
        cmocka_unit_test(test_programming_errors_assert),
        cmocka_unit_test(test_deterministic_and_seed_dependent),
        cmocka_unit_test(test_fixed_stages_for_ablations),
#if PAPER_SHAPE /* the hash is of the paper's sizes; the small build has others */
        cmocka_unit_test(test_golden_hash),
#endif
        cmocka_unit_test(test_saturation_stress),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
