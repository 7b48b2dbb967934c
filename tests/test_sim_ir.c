/* test_sim_ir.c - the IR model: the response table, the cone of rays
 * against walls at several distances and angles (compared with the table
 * applied to the analytic geometry), noise and quantisation. */
#include "gnp_test_util.h"

#include <math.h>
#include <string.h>

#include "sim/sim_arena.h"
#include "sim/sim_ir.h"
#include "sim/sim_world.h"

#define PI 3.14159265358979323846

static sim_arena_t arena;

static void test_table_points(void **state)
{
    /* The two tables of sim_ir.h, point by point. */
    static const double d2[] = {0, 5, 8, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100};
    static const double v2[] = {1023, 1023, 1023, 1000, 450, 275, 190, 150, 125, 110, 100, 90, 80};
    static const double d1[] = {0, 2, 4, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50};
    static const double v1[] = {1023, 1023, 1023, 1000, 450, 275, 190, 150, 125, 110, 100, 50, 0};
    size_t k;
    (void)state;
    for (k = 0; k < sizeof d2 / sizeof d2[0]; k++) {
        assert_true(sim_ir_response(SIM_IR_KHEPERA2, d2[k]) == v2[k]);
        assert_true(sim_ir_response(SIM_IR_KHEPERA1, d1[k]) == v1[k]);
    }
    /* Linear in between, 0 beyond reach, 1023 when pressed into a wall. */
    assert_true(fabs(sim_ir_response(SIM_IR_KHEPERA2, 9.0) - 1011.5) < 1e-12);
    assert_true(fabs(sim_ir_response(SIM_IR_KHEPERA2, 15.0) - 725.0) < 1e-12);
    assert_true(fabs(sim_ir_response(SIM_IR_KHEPERA2, 47.5) - 160.0) < 1e-12);
    assert_true(fabs(sim_ir_response(SIM_IR_KHEPERA2, 95.0) - 85.0) < 1e-12);
    assert_true(sim_ir_response(SIM_IR_KHEPERA2, 100.001) == 0.0);
    assert_true(sim_ir_response(SIM_IR_KHEPERA2, 1e9) == 0.0);
    assert_true(sim_ir_response(SIM_IR_KHEPERA2, -3.0) == 1023.0);
    assert_true(fabs(sim_ir_response(SIM_IR_KHEPERA1, 4.5) - 1011.5) < 1e-12);
    assert_true(fabs(sim_ir_response(SIM_IR_KHEPERA1, 7.5) - 725.0) < 1e-12);
    assert_true(fabs(sim_ir_response(SIM_IR_KHEPERA1, 42.5) - 75.0) < 1e-12);
    assert_true(sim_ir_response(SIM_IR_KHEPERA1, 50.001) == 0.0);
    assert_true(sim_ir_response(SIM_IR_KHEPERA1, -3.0) == 1023.0);
    assert_true(sim_ir_response(SIM_IR_KHEPERA1, NAN) == 1023.0);
    assert_true(sim_ir_reach_mm(SIM_IR_KHEPERA1) == 50.0 && sim_ir_reach_mm(SIM_IR_KHEPERA2) == 100.0);
    /* The stored reach is the table's last point, as the reads assume. */
    for (k = 0; k < 2; k++) {
        const sim_ir_table_t *t = sim_ir_table(k == 0 ? SIM_IR_KHEPERA1 : SIM_IR_KHEPERA2);
        assert_true(t->reach_mm == (double)t->n * t->step_mm);
        assert_true(t->value[t->n] == t->value[t->n - 1]);
        assert_true(sim_ir_table_response(t, t->reach_mm) == t->value[t->n - 1]);
    }
}

/* The names settings use, both ways. */
static void test_model_names(void **state)
{
    sim_ir_model_t m = SIM_IR_KHEPERA2;
    (void)state;
    assert_int_equal(sim_ir_model_by_name("khepera1", &m), 0);
    assert_int_equal(m, SIM_IR_KHEPERA1);
    assert_int_equal(sim_ir_model_by_name("khepera2", &m), 0);
    assert_int_equal(m, SIM_IR_KHEPERA2);
    assert_int_equal(sim_ir_model_by_name("khepera3", &m), -1);
    assert_int_equal(m, SIM_IR_KHEPERA2);
    assert_string_equal(sim_ir_model_name(SIM_IR_KHEPERA1), "khepera1");
    assert_int_equal(SIM_IR_DEFAULT, SIM_IR_KHEPERA1);
}

static void test_rays_are_a_symmetric_weighting(void **state)
{
    sim_ir_ray_t r[SIM_IR_RAYS];
    double total = 0.0;
    int j;
    (void)state;
    sim_ir_rays(r);
    for (j = 0; j < SIM_IR_RAYS; j++) {
        total += r[j].weight;
        assert_true(fabs(r[j].angle + r[SIM_IR_RAYS - 1 - j].angle) < 1e-15);
        assert_true(fabs(r[j].weight - r[SIM_IR_RAYS - 1 - j].weight) < 1e-15);
        assert_true(fabs(r[j].angle) <= SIM_IR_HALF_CONE + 1e-15);
    }
    assert_true(fabs(total - 1.0) < 1e-12);
}

/* A 4 x 2 m room: the robot sits near the middle of its north wall
 * (y = 2000), every other wall beyond sensing range. */
static sim_world_t *room(sim_ir_model_t ir)
{
    const char *text = "gnp-arena 1\nboundary 0 0 4000 0 4000 2000 0 2000\nstart c 2000 1000 0\n";
    char err[256] = "";
    sim_world_t *w;
    if (sim_arena_parse(&arena, text, strlen(text), "room", err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    w = sim_world_create(&arena, ir);
    assert_non_null(w);
    return w;
}

/* What sensor k should read with the robot at (x, y, h) below the wall
 * y = wall_y: each ray from the sensor's mount at angle h + mount + a_j
 * meets the wall at t = (wall_y - my) / sin(angle); it reads
 * table(t cos a_j), weighted. */
static double expected(sim_ir_model_t ir, int k, double x, double y, double h, double wall_y)
{
    const sim_mount_t *m = &sim_khepera_sensors[k];
    sim_ir_ray_t r[SIM_IR_RAYS];
    double mx = x + cos(h) * m->x - sin(h) * m->y;
    double my = y + sin(h) * m->x + cos(h) * m->y;
    double v = 0.0;
    int j;
    (void)mx;
    sim_ir_rays(r);
    for (j = 0; j < SIM_IR_RAYS; j++) {
        double s = sin(h + m->angle + r[j].angle);
        if (s > 1e-9) {
            double t = (wall_y - my) / s;
            v += r[j].weight * sim_ir_response(ir, t * cos(r[j].angle));
        }
    }
    return v;
}

static void facing_a_wall_reads_the_table(sim_ir_model_t ir)
{
    static const double dist[] = {1, 5, 8, 9, 10, 15, 20, 25, 35, 45, 50, 65, 80, 95, 99.5};
    sim_world_t *w = room(ir);
    double value[GNP_SENSORS];
    size_t k;
    for (k = 0; k < sizeof dist / sizeof dist[0]; k++) {
        /* Facing north: the front sensors s2, s3 (27 mm forward) at dist. */
        sim_pose_t p;
        p.x = 2000;
        p.y = 2000 - 27 - dist[k];
        p.heading = PI / 2;
        assert_int_equal(sim_world_reset(w, p), 0);
        sim_world_sense(w, value);
        assert_true(fabs(value[2] - sim_ir_response(ir, dist[k])) < 1e-9);
        assert_true(fabs(value[3] - sim_ir_response(ir, dist[k])) < 1e-9);
        /* The back sensors see nothing. */
        assert_true(value[6] == 0.0 && value[7] == 0.0);
    }
    sim_world_destroy(w);
}

static void test_facing_a_wall_reads_the_table(void **state)
{
    (void)state;
    facing_a_wall_reads_the_table(SIM_IR_KHEPERA1);
    facing_a_wall_reads_the_table(SIM_IR_KHEPERA2);
}

static void wall_at_angles_and_distances(sim_ir_model_t ir)
{
    static const double gap[] = {5, 12, 20, 40, 70, 90};
    static const double turn_deg[] = {-60, -45, -30, -15, 0, 10, 25, 40, 60, 80};
    sim_world_t *w = room(ir);
    double value[GNP_SENSORS];
    size_t a, g;
    int k;
    for (a = 0; a < sizeof turn_deg / sizeof turn_deg[0]; a++) {
        for (g = 0; g < sizeof gap / sizeof gap[0]; g++) {
            /* Every sensor, with the body's nearest point gap mm from the
             * wall and the robot turned by turn_deg from facing it. */
            sim_pose_t p;
            p.x = 2000;
            p.y = 2000 - SIM_ROBOT_RADIUS_MM - gap[g];
            p.heading = PI / 2 + turn_deg[a] * PI / 180;
            assert_int_equal(sim_world_reset(w, p), 0);
            sim_world_sense(w, value);
            for (k = 0; k < GNP_SENSORS; k++) {
                double e = expected(ir, k, p.x, p.y, p.heading, 2000);
                if (fabs(value[k] - e) > 1e-6) {
                    fail_msg("%s: sensor %d, turn %g deg, gap %g mm: %.9f, expected %.9f",
                             sim_ir_model_name(ir), k, turn_deg[a], gap[g], value[k], e);
                }
            }
        }
    }
    sim_world_destroy(w);
}

static void test_wall_at_angles_and_distances(void **state)
{
    (void)state;
    wall_at_angles_and_distances(SIM_IR_KHEPERA1);
    wall_at_angles_and_distances(SIM_IR_KHEPERA2);
}

static void test_side_sensor_reads_less_at_an_angle(void **state)
{
    /* s0 looks left (85 deg): with the wall on the left at 30 mm (15 mm for
     * the shorter Khepera I), the reading falls as the robot turns away, and
     * reaches 0 out of reach. */
    int ir;
    (void)state;
    for (ir = SIM_IR_KHEPERA1; ir <= SIM_IR_KHEPERA2; ir++) {
        sim_world_t *w = room((sim_ir_model_t)ir);
        double value[GNP_SENSORS], last = 2000;
        int deg;
        for (deg = 0; deg <= 90; deg += 10) {
            sim_pose_t p;
            p.x = 2000;
            p.y = 2000 - 24.5 - (ir == SIM_IR_KHEPERA1 ? 15 : 30);
            p.heading = -(double)deg * PI / 180;
            assert_int_equal(sim_world_reset(w, p), 0);
            sim_world_sense(w, value);
            assert_true(last == 0.0 ? value[0] == 0.0 : value[0] < last);
            last = value[0];
        }
        assert_true(last == 0.0);
        sim_world_destroy(w);
    }
}

static void test_quantise(void **state)
{
    sim_rng_t rng;
    double sum = 0, sum2 = 0;
    int k, zeros = 0, n = 20000;
    (void)state;
    assert_int_equal(sim_ir_quantise(10.5, 0, NULL), 11);
    assert_int_equal(sim_ir_quantise(10.499, 0, NULL), 10);
    assert_int_equal(sim_ir_quantise(-4, 0, NULL), 0);
    assert_int_equal(sim_ir_quantise(1022.6, 0, NULL), 1023);
    assert_int_equal(sim_ir_quantise(5000, 0, NULL), 1023);
    assert_int_equal(sim_ir_quantise(NAN, 0, NULL), 0);
    sim_rng_seed(&rng, 7);
    for (k = 0; k < n; k++) {
        double v = sim_ir_quantise(500.0, 50.0, &rng);
        sum += v;
        sum2 += v * v;
    }
    /* mean 500 +- 4 standard errors (0.35), sd 50 +- 1.5 */
    assert_true(fabs(sum / n - 500.0) < 1.5);
    assert_true(fabs(sqrt(sum2 / n - (sum / n) * (sum / n)) - 50.0) < 1.5);
    for (k = 0; k < n; k++) {
        zeros += sim_ir_quantise(0.0, 50.0, &rng) == 0;
    }
    /* Clamped at 0: P(N < 0.5 / 50) = 0.504 */
    assert_true(fabs((double)zeros / n - 0.504) < 0.015);
}

/* A whole reading is the 8 values quantised one by one, in sensor order,
 * from the same stream; clean is the same without noise. */
static void test_quantise_all(void **state)
{
    static const double v[GNP_SENSORS] = {0.0, 3.2, 99.5, 500.0, 1022.6, 1023.0, -7.0, 40.25};
    sim_rng_t a, b;
    int round, i;
    (void)state;
    sim_rng_seed(&a, 99);
    sim_rng_seed(&b, 99);
    for (round = 0; round < 2000; round++) {
        uint16_t out[GNP_SENSORS], clean[GNP_SENSORS];
        double sigma = round % 3 == 0 ? 0.0 : 50.0;
        sim_ir_quantise_all(v, sigma, &a, out, round % 2 ? clean : NULL);
        for (i = 0; i < GNP_SENSORS; i++) {
            assert_int_equal(out[i], sim_ir_quantise(v[i], sigma, &b));
            if (round % 2) {
                assert_int_equal(clean[i], sim_ir_quantise(v[i], 0.0, NULL));
            }
        }
        assert_memory_equal(&a, &b, sizeof a);
    }
}

/* The whole-reading rounding (branch-free on SSE2) gives what
 * sim_ir_quantise() gives at the edges: NaN, the infinities, -0, both
 * ends, the halves, the smallest values, and noisy values near them. */
static void test_quantise_all_edges(void **state)
{
    static const double edge[] = {NAN, -NAN, INFINITY, -INFINITY, -0.0, 0.0, 4.9e-324, 1e-300,
                                  0.49999999999999994, 0.5, 0.5000000000000001, 1.5, 2.5, -0.5,
                                  -1e300, 1022.4999999999999, 1022.5, 1022.5000000000001,
                                  1022.9999999999999, 1023.0, 1023.0000000000001, 1023.4999999999999,
                                  1023.5, 1024.0, 65535.5, 65536.0, 4294967296.0, 1e300};
    const size_t n_edge = sizeof edge / sizeof edge[0];
    sim_rng_t a, b;
    size_t k;
    int i;
    (void)state;
    sim_rng_seed(&a, 5);
    sim_rng_seed(&b, 5);
    for (k = 0; k < 4000; k++) {
        double v[GNP_SENSORS];
        uint16_t out[GNP_SENSORS], clean[GNP_SENSORS];
        double sigma = k % 2 ? 50.0 : 0.0;
        for (i = 0; i < GNP_SENSORS; i++) {
            v[i] = edge[(k + (size_t)i * 7u) % n_edge];
        }
        sim_ir_quantise_all(v, sigma, &a, out, clean);
        for (i = 0; i < GNP_SENSORS; i++) {
            assert_int_equal(out[i], sim_ir_quantise(v[i], sigma, &b));
            assert_int_equal(clean[i], sim_ir_quantise(v[i], 0.0, NULL));
        }
    }
    assert_int_equal(sim_ir_quantise(-0.0, 0, NULL), 0);
    assert_int_equal(sim_ir_quantise(0.5, 0, NULL), 1);
    assert_int_equal(sim_ir_quantise(1022.5, 0, NULL), 1023);
    assert_int_equal(sim_ir_quantise(INFINITY, 0, NULL), 1023);
    assert_int_equal(sim_ir_quantise(-INFINITY, 0, NULL), 0);
}

static void test_gauss_moments(void **state)
{
    sim_rng_t rng;
    double sum = 0, sum2 = 0, sum4 = 0;
    int k, n = 100000;
    (void)state;
    sim_rng_seed(&rng, 12345);
    for (k = 0; k < n; k++) {
        double g = sim_rng_gauss(&rng);
        sum += g;
        sum2 += g * g;
        sum4 += g * g * g * g;
    }
    assert_true(fabs(sum / n) < 0.015);
    assert_true(fabs(sum2 / n - 1.0) < 0.02);
    assert_true(fabs(sum4 / n - 3.0) < 0.1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_points),
        cmocka_unit_test(test_model_names),
        cmocka_unit_test(test_rays_are_a_symmetric_weighting),
        cmocka_unit_test(test_facing_a_wall_reads_the_table),
        cmocka_unit_test(test_wall_at_angles_and_distances),
        cmocka_unit_test(test_side_sensor_reads_less_at_an_angle),
        cmocka_unit_test(test_quantise),
        cmocka_unit_test(test_quantise_all),
        cmocka_unit_test(test_quantise_all_edges),
        cmocka_unit_test(test_gauss_moments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
