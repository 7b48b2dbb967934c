/* test_genome.c - validate() rejects every kind of bad genome, with the
 * right status and location; the checksum covers every field. */
#include "gnp_test_util.h"

#include <string.h>

#include "gnp/gnp_genome.h"

#define N GNP_MAX_NODES
#define LAST_SUB (GNP_SUBNODES - 1)
#define LAST_CONN (GNP_CONNECTIONS - 1)

static gnp_genome_t good;

static int setup(void **state)
{
    test_rng_t r = {1234};
    (void)state;
    test_genome_random(&good, N, &r, 4096);
    /* Make node 2 a judgment and node 3 a processing node, whatever the draw. */
    good.node[2].kind = GNP_NODE_JUDGMENT;
    {
        unsigned ip, r2;
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            gnp_subnode_t *s = &good.node[2].sub[ip];
            s->function = 1;
            s->param[GNP_PARAM_BETA] = 100;
            s->param[GNP_PARAM_ALPHA] = 300;
            for (r2 = 0; r2 < GNP_CONNECTIONS; r2++) {
                s->branch[1].target[r2] = 2;
            }
            s = &good.node[3].sub[ip];
            memset(s, 0, sizeof *s);
            s->function = GNP_WHEEL_LEFT;
            s->param[GNP_PARAM_SPEED] = -4;
            for (r2 = 0; r2 < GNP_CONNECTIONS; r2++) {
                s->branch[0].target[r2] = 1;
            }
        }
        good.node[3].kind = GNP_NODE_PROCESSING;
    }
    good.checksum = gnp_genome_checksum(&good);
    return 0;
}

/* Expect validate(g) to fail with st at the given place. */
static void expect_fault(const gnp_genome_t *g, gnp_status_t st, unsigned node, unsigned sub,
                         unsigned branch, unsigned conn)
{
    gnp_fault_t f;
    memset(&f, 0xff, sizeof f);
    assert_int_equal(gnp_genome_validate(g, &f), st);
    assert_int_equal(f.status, st);
    assert_int_equal(f.node, node);
    assert_int_equal(f.sub, sub);
    assert_int_equal(f.branch, branch);
    assert_int_equal(f.conn, conn);
}

static void test_good_genomes_validate(void **state)
{
    test_rng_t r = {99};
    gnp_genome_t g;
    gnp_fault_t f;
    int k;
    (void)state;
    assert_int_equal(gnp_genome_validate(&good, &f), GNP_OK);
    assert_int_equal(gnp_genome_verify(&good, NULL), GNP_OK);
    for (k = 0; k < 200; k++) {
        test_genome_random(&g, (unsigned)test_rng_int(&r, 2, N), &r, 32767);
        assert_int_equal(gnp_genome_verify(&g, &f), GNP_OK);
    }
    test_genome_blank(&g, 2); /* the smallest genome */
    assert_int_equal(gnp_genome_validate(&g, NULL), GNP_OK);
}

static void test_rejects_header_faults(void **state)
{
    gnp_genome_t g;
    (void)state;
    assert_int_equal(gnp_genome_validate(NULL, NULL), GNP_ERR_NULL);
    g = good;
    g.format_version = GNP_GENOME_FORMAT_VERSION + 1;
    expect_fault(&g, GNP_ERR_FORMAT_VERSION, 0, 0, 0, 0);
    g = good;
    g.n_subnodes = GNP_SUBNODES + 1;
    expect_fault(&g, GNP_ERR_SHAPE, 0, 0, 0, 0);
    g = good;
    g.n_connections = GNP_CONNECTIONS + 1;
    expect_fault(&g, GNP_ERR_SHAPE, 0, 0, 0, 0);
    g = good;
    g.n_nodes = 1;
    expect_fault(&g, GNP_ERR_NODE_COUNT, 0, 0, 0, 0);
    g.n_nodes = GNP_MAX_NODES + 1;
    expect_fault(&g, GNP_ERR_NODE_COUNT, 0, 0, 0, 0);
}

static void test_rejects_node_faults(void **state)
{
    gnp_genome_t g;
    (void)state;
    g = good;
    g.node[0].kind = GNP_NODE_PROCESSING;
    expect_fault(&g, GNP_ERR_START_NODE, 0, 0, 0, 0);
    g = good;
    g.node[3].kind = 7;
    expect_fault(&g, GNP_ERR_NODE_KIND, 3, 0, 0, 0);
    g = good;
    g.node[3].kind = GNP_NODE_START; /* a second start node */
    expect_fault(&g, GNP_ERR_NODE_KIND, 3, 0, 0, 0);
}

static void test_rejects_function_and_parameter_faults(void **state)
{
    gnp_genome_t g;
    (void)state;
    g = good;
    g.node[2].sub[LAST_SUB].function = GNP_SENSORS; /* sensor 8 does not exist */
    expect_fault(&g, GNP_ERR_FUNCTION, 2, LAST_SUB, 0, 0);
    g = good;
    g.node[3].sub[0].function = GNP_WHEELS;
    expect_fault(&g, GNP_ERR_FUNCTION, 3, 0, 0, 0);
    g = good;
    g.node[2].sub[0].param[GNP_PARAM_BETA] = -1;
    expect_fault(&g, GNP_ERR_PARAM_RANGE, 2, 0, 0, 0);
    g = good;
    g.node[2].sub[0].param[GNP_PARAM_ALPHA] = GNP_SENSOR_MAX + 1;
    expect_fault(&g, GNP_ERR_PARAM_RANGE, 2, 0, 0, 0);
    g = good;
    g.node[2].sub[0].param[GNP_PARAM_BETA] = GNP_SENSOR_MAX + 1;
    expect_fault(&g, GNP_ERR_PARAM_RANGE, 2, 0, 0, 0);
    g = good;
    g.node[2].sub[0].param[GNP_PARAM_ALPHA] = -1;
    expect_fault(&g, GNP_ERR_PARAM_RANGE, 2, 0, 0, 0);
    g = good;
    g.node[3].sub[LAST_SUB].param[GNP_PARAM_SPEED] = GNP_SPEED_MAX + 1;
    expect_fault(&g, GNP_ERR_PARAM_RANGE, 3, LAST_SUB, 0, 0);
    g = good;
    g.node[3].sub[0].param[GNP_PARAM_SPEED] = -GNP_SPEED_MAX - 1;
    expect_fault(&g, GNP_ERR_PARAM_RANGE, 3, 0, 0, 0);
    g = good;
    g.node[2].sub[0].param[GNP_PARAM_ALPHA] = 100; /* beta == alpha */
    expect_fault(&g, GNP_ERR_FUZZY_ORDER, 2, 0, 0, 0);
    g.node[2].sub[0].param[GNP_PARAM_ALPHA] = 50; /* beta > alpha */
    expect_fault(&g, GNP_ERR_FUZZY_ORDER, 2, 0, 0, 0);
}

static void test_rejects_connection_faults(void **state)
{
    gnp_genome_t g;
    (void)state;
    g = good;
    g.node[2].sub[LAST_SUB].branch[1].target[LAST_CONN] = (uint8_t)N; /* one past the end */
    expect_fault(&g, GNP_ERR_CONNECTION_RANGE, 2, LAST_SUB, 1, LAST_CONN);
    g = good;
    g.n_nodes = 3; /* node 2 (judgment) is now the last one; its targets still fit */
    g.node[1].kind = GNP_NODE_PROCESSING;
    memcpy(g.node[1].sub, good.node[3].sub, sizeof g.node[1].sub);
    g.node[0].sub[0].branch[0].target[0] = 1;
    g.node[2].sub[0].branch[0].target[0] = 3; /* beyond the shortened genome */
    expect_fault(&g, GNP_ERR_CONNECTION_RANGE, 2, 0, 0, 0);
    g = good;
    g.node[2].sub[0].branch[1].target[0] = 0;
    expect_fault(&g, GNP_ERR_CONNECTION_START, 2, 0, 1, 0);
    g = good;
    g.node[0].sub[0].branch[0].target[0] = 0;
    expect_fault(&g, GNP_ERR_CONNECTION_START, 0, 0, 0, 0);
    g = good;
    g.node[0].sub[0].branch[0].target[0] = (uint8_t)N;
    expect_fault(&g, GNP_ERR_CONNECTION_RANGE, 0, 0, 0, 0);
}

static void test_rejects_nonzero_unused_slots(void **state)
{
    gnp_genome_t g;
    (void)state;
    g = good;
    g.node[3].sub[0].param[1] = 5; /* processing nodes have one parameter */
    expect_fault(&g, GNP_ERR_UNUSED_NONZERO, 3, 0, 0, 0);
    g = good;
    g.node[3].sub[LAST_SUB].branch[1].target[0] = 1; /* processing: one branch */
    expect_fault(&g, GNP_ERR_UNUSED_NONZERO, 3, LAST_SUB, 1, 0);
    g = good;
    g.node[3].sub[0].branch[1].q[LAST_CONN] = 1;
    expect_fault(&g, GNP_ERR_UNUSED_NONZERO, 3, 0, 1, 0);
    g = good;
    g.node[0].sub[0].q = 1; /* the start node has no Q values */
    expect_fault(&g, GNP_ERR_UNUSED_NONZERO, 0, 0, 0, 0);
    g = good;
    g.node[0].sub[0].function = 1; /* nor a function or parameters */
    expect_fault(&g, GNP_ERR_UNUSED_NONZERO, 0, 0, 0, 0);
    g = good;
    g.node[0].sub[0].param[0] = 1;
    expect_fault(&g, GNP_ERR_UNUSED_NONZERO, 0, 0, 0, 0);
    g = good;
    g.node[0].sub[0].param[1] = 1;
    expect_fault(&g, GNP_ERR_UNUSED_NONZERO, 0, 0, 0, 0);
    g = good;
    g.node[0].sub[0].branch[1].q[0] = 1; /* an unused connection's Q */
    expect_fault(&g, GNP_ERR_UNUSED_NONZERO, 0, 0, 1, 0);
    g = good;
    g.node[0].sub[0].branch[1].target[LAST_CONN] = 1;
    expect_fault(&g, GNP_ERR_UNUSED_NONZERO, 0, 0, 1, LAST_CONN);
}

static void test_checksum_covers_every_field(void **state)
{
    gnp_genome_t g;
    gnp_fault_t f;
    uint32_t base = gnp_genome_checksum(&good);
    (void)state;
    /* The value is the stored one, and every content change moves it. */
    assert_int_equal(base, good.checksum);
    g = good;
    g.checksum ^= 1u;
    assert_int_equal(gnp_genome_verify(&g, &f), GNP_ERR_CHECKSUM);
    assert_int_equal(gnp_genome_checksum(&g), base); /* the stored field is excluded */
    g = good;
    g.node[N - 1].sub[LAST_SUB].branch[0].q[LAST_CONN] ^= 1;
    assert_int_not_equal(gnp_genome_checksum(&g), base);
    g = good;
    g.node[2].sub[0].param[GNP_PARAM_ALPHA]++;
    assert_int_not_equal(gnp_genome_checksum(&g), base);
    g = good;
    g.node[1].sub[0].q ^= (gnp_q12_t)0x100;
    assert_int_not_equal(gnp_genome_checksum(&g), base);
    g = good;
    g.node[2].sub[0].function ^= 1u;
    assert_int_not_equal(gnp_genome_checksum(&g), base);
    /* Padding and nodes beyond n_nodes do not count. */
    g = good;
    g.n_nodes = 4;
    base = gnp_genome_checksum(&g);
    g.node[5 < N ? 5 : N - 1].sub[0].q ^= 7;
    assert_int_equal(gnp_genome_checksum(&g), base);
}

static void test_checksum_known_value(void **state)
{
    /* The blank 2-node genome serialises to these bytes (little-endian):
     * 01 00 | m | w | 02 00 | node 0 | node 1; the CRC-32 of that byte
     * string, computed here with an independent table-free loop over the
     * same bytes built by hand, must equal the core's. */
    gnp_genome_t g;
    unsigned char bytes[4096];
    size_t len = 0;
    unsigned i, ip, q, r, bit;
    uint32_t crc = 0xFFFFFFFFu;
    (void)state;
    test_genome_blank(&g, 2);
    bytes[len++] = GNP_GENOME_FORMAT_VERSION;
    bytes[len++] = 0;
    bytes[len++] = GNP_SUBNODES;
    bytes[len++] = GNP_CONNECTIONS;
    bytes[len++] = 2;
    bytes[len++] = 0;
    for (i = 0; i < 2; i++) {
        bytes[len++] = g.node[i].kind;
        for (ip = 0; ip < GNP_SUBNODES; ip++) {
            bytes[len++] = 0; /* function */
            for (q = 0; q < 6; q++) {
                bytes[len++] = 0; /* param[0], param[1], q */
            }
            for (q = 0; q < GNP_BRANCHES; q++) {
                for (r = 0; r < GNP_CONNECTIONS; r++) {
                    bytes[len++] = g.node[i].sub[ip].branch[q].target[r];
                    bytes[len++] = 0;
                    bytes[len++] = 0;
                }
            }
        }
    }
    for (i = 0; i < len; i++) {
        crc ^= bytes[i];
        for (bit = 0; bit < 8; bit++) {
            crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
        }
    }
    assert_int_equal(gnp_genome_checksum(&g), crc ^ 0xFFFFFFFFu);
}

static void test_status_names(void **state)
{
    int s, t;
    (void)state;
    for (s = 0; s < GNP_STATUS_COUNT; s++) {
        assert_non_null(gnp_status_name((gnp_status_t)s));
        for (t = 0; t < s; t++) {
            assert_string_not_equal(gnp_status_name((gnp_status_t)s), gnp_status_name((gnp_status_t)t));
        }
    }
    assert_string_equal(gnp_status_name(GNP_ERR_FUZZY_ORDER), "beta >= alpha");
    assert_string_equal(gnp_status_name(GNP_STATUS_COUNT), "unknown status");
}

static void test_node_tables(void **state)
{
    (void)state;
    assert_int_equal(gnp_node_branches(GNP_NODE_JUDGMENT), 2);
    assert_int_equal(gnp_node_branches(GNP_NODE_PROCESSING), 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_good_genomes_validate),
        cmocka_unit_test(test_rejects_header_faults),
        cmocka_unit_test(test_rejects_node_faults),
        cmocka_unit_test(test_rejects_function_and_parameter_faults),
        cmocka_unit_test(test_rejects_connection_faults),
        cmocka_unit_test(test_rejects_nonzero_unused_slots),
        cmocka_unit_test(test_checksum_covers_every_field),
        cmocka_unit_test(test_checksum_known_value),
        cmocka_unit_test(test_status_names),
        cmocka_unit_test(test_node_tables),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
