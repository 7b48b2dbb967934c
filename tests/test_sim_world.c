/* test_sim_world.c - property tests of the world: whatever the wheel
 * speeds, the robot never ends inside a wall or outside the arena and its
 * centre never crosses a wall; the free path and Box2D give the same
 * trajectory; a reset forgets the past; the culled sensors are the
 * brute-force ones. */
#include "gnp_test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim/sim_arena.h"
#include "sim/sim_ir.h"
#include "sim/sim_robot.h"
#include "sim/sim_world.h"

/* Box2D's time of impact stops the robot's disc within 0.125 mm of a wall
 * (a quarter of its linear slop): the deepest a robot may ever be in one. */
#define MAX_OVERLAP_MM 0.2

static sim_arena_t arenas[2];
static const char *const arena_files[2] = {SIM_ARENA_DIR "/training.arena",
                                           SIM_ARENA_DIR "/implementation.arena"};

static int setup(void **state)
{
    char err[512] = "";
    int k;
    (void)state;
    for (k = 0; k < 2; k++) {
        if (sim_arena_load(&arenas[k], arena_files[k], err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            return -1;
        }
    }
    return 0;
}

/* Proper crossing of p->q with segment s (touching does not count). */
static int crosses(const sim_segment_t *s, double px, double py, double qx, double qy)
{
    double d1 = (qx - px) * (s->ay - py) - (qy - py) * (s->ax - px);
    double d2 = (qx - px) * (s->by - py) - (qy - py) * (s->bx - px);
    double d3 = (s->bx - s->ax) * (py - s->ay) - (s->by - s->ay) * (px - s->ax);
    double d4 = (s->bx - s->ax) * (qy - s->ay) - (s->by - s->ay) * (qx - s->ax);
    return ((d1 < 0 && d2 > 0) || (d1 > 0 && d2 < 0)) && ((d3 < 0 && d4 > 0) || (d3 > 0 && d4 < 0));
}

/* Random episodes: speeds held for a random number of steps (so the robot
 * really drives into walls and along them, into corners, backwards), from
 * every start pose of both arenas. */
static void test_never_inside_a_wall(void **state)
{
    test_rng_t rng = {2026};
    double worst = 1e9;
    uint64_t contacts = 0;
    int a;
    (void)state;
    for (a = 0; a < 2; a++) {
        const sim_arena_t *ar = &arenas[a];
        sim_world_t *w = sim_world_create(ar, SIM_IR_DEFAULT);
        unsigned ep;
        assert_non_null(w);
        for (ep = 0; ep < 40; ep++) {
            int t, left = 0, right = 0, hold = 0;
            assert_int_equal(sim_world_reset(w, ar->start[ep % ar->n_starts].pose), 0);
            for (t = 0; t < 600; t++) {
                sim_pose_t p0 = sim_world_pose(w), p1;
                uint32_t k;
                if (hold-- <= 0) {
                    left = test_rng_int(&rng, -10, 10);
                    right = test_rng_int(&rng, -10, 10);
                    if (test_rng_int(&rng, 0, 3) == 0) {
                        right = left; /* straight runs hit walls head on */
                    }
                    hold = test_rng_int(&rng, 1, 40);
                }
                sim_world_step(w, (gnp_wheels_t){.right = (int8_t)right, .left = (int8_t)left});
                p1 = sim_world_pose(w);
                assert_true(sim_arena_contains(ar, p1.x, p1.y));
                for (k = 0; k < ar->n_segments; k++) {
                    double d = sim_segment_distance(&ar->segment[k], p1.x, p1.y);
                    worst = fmin(worst, d);
                    if (d < SIM_ROBOT_RADIUS_MM - MAX_OVERLAP_MM ||
                        crosses(&ar->segment[k], p0.x, p0.y, p1.x, p1.y)) {
                        fail_msg("arena %d episode %u step %d: centre %.3f mm from the wall of "
                                 "line %u",
                                 a, ep, t, d, (unsigned)ar->segment[k].line);
                    }
                }
            }
            contacts += sim_world_stats(w).contact_steps;
        }
        sim_world_destroy(w);
    }
    /* The property was exercised: many steps against walls. */
    assert_true(contacts > 2000);
    /* ... and the robot did reach walls (it rests 1 mm off them). */
    assert_true(worst < SIM_ROBOT_RADIUS_MM + 1.01);
}

/* Two worlds driven alike from start for n steps, with speeds held for a
 * random number of steps: fails at the first step where their poses differ
 * in any bit (a names the first world's way, b the second's). */
static void drive_alike(sim_world_t *wa, sim_world_t *wb, sim_pose_t start, int n, test_rng_t *rng,
                        const char *a, const char *b, int episode)
{
    int t, left = 0, right = 0, hold = 0;
    assert_int_equal(sim_world_reset(wa, start), 0);
    assert_int_equal(sim_world_reset(wb, start), 0);
    for (t = 0; t < n; t++) {
        sim_pose_t p, q;
        if (hold-- <= 0) {
            left = test_rng_int(rng, -10, 10);
            right = test_rng_int(rng, -10, 10);
            hold = test_rng_int(rng, 1, 30);
        }
        sim_world_step(wa, (gnp_wheels_t){.right = (int8_t)right, .left = (int8_t)left});
        sim_world_step(wb, (gnp_wheels_t){.right = (int8_t)right, .left = (int8_t)left});
        p = sim_world_pose(wa);
        q = sim_world_pose(wb);
        if (memcmp(&p, &q, sizeof p) != 0) {
            fail_msg("episode %d step %d: %s (%.9f, %.9f), %s (%.9f, %.9f)", episode, t, a, p.x, p.y, b, q.x,
                     q.y);
        }
    }
}

/* Forcing every step through Box2D gives the same trajectory, bit for bit,
 * in these episodes: the free path is an optimisation, not a different
 * model.  (Not in every step of every episode: by corners Box2D's result
 * depends on which earlier steps it ran, docs/simulator.md.) */
static void test_free_path_equals_box2d(void **state)
{
    test_rng_t rng = {99};
    sim_world_t *fast = sim_world_create(&arenas[0], SIM_IR_DEFAULT);
    sim_world_t *slow = sim_world_create(&arenas[0], SIM_IR_DEFAULT);
    int ep;
    (void)state;
    assert_non_null(fast);
    assert_non_null(slow);
    sim_world_force_box2d(slow, true);
    for (ep = 0; ep < 10; ep++) {
        drive_alike(fast, slow, arenas[0].start[(unsigned)ep % arenas[0].n_starts].pose, 400, &rng, "free path",
                    "Box2D", ep);
    }
    assert_true(sim_world_stats(slow).box2d_steps == 400);
    assert_true(sim_world_stats(fast).box2d_steps < 400);
    sim_world_destroy(fast);
    sim_world_destroy(slow);
}

/* Box2D's time of impact is left off where it cannot act (no wall touched
 * at the start, every approached one farther than its reach along the
 * chord): the same trajectories as with it on in every step that
 * approaches an untouched wall, bit for bit, in both arenas, and the rule
 * really left it off in some steps. */
static void test_time_of_impact_off_changes_nothing(void **state)
{
    test_rng_t rng = {7};
    uint64_t toi_default = 0, toi_forced = 0, box2d = 0;
    int a, ep;
    (void)state;
    for (a = 0; a < 2; a++) {
        sim_world_t *lean = sim_world_create(&arenas[a], SIM_IR_DEFAULT);
        sim_world_t *full = sim_world_create(&arenas[a], SIM_IR_DEFAULT);
        assert_non_null(lean);
        assert_non_null(full);
        sim_world_force_toi(full, true);
        for (ep = 0; ep < 20; ep++) {
            drive_alike(lean, full, arenas[a].start[(unsigned)ep % arenas[a].n_starts].pose, 500, &rng,
                        "without the time of impact", "with it", ep);
            toi_default += sim_world_stats(lean).toi_steps;
            toi_forced += sim_world_stats(full).toi_steps;
            box2d += sim_world_stats(full).box2d_steps;
            assert_true(sim_world_stats(lean).box2d_steps == sim_world_stats(full).box2d_steps);
        }
        sim_world_destroy(lean);
        sim_world_destroy(full);
    }
    print_message("time of impact in %llu of %llu Box2D steps (%llu when forced)\n",
                  (unsigned long long)toi_default, (unsigned long long)box2d, (unsigned long long)toi_forced);
    assert_true(toi_default > 0 && toi_default < toi_forced);
}

/* The sensors as the model defines them (sim_ir.h), with no culling: every
 * ray against every wall of the arena, in the arena's order, with the
 * arithmetic of sim_world.c.  Culling walls a sensor cannot see must not
 * change a bit: a wall the rays cannot reach never gives a hit, and the
 * walls that can are met in the same order. */
static void brute_force_sense(const sim_arena_t *ar, sim_ir_model_t ir, sim_pose_t p, double value[GNP_SENSORS])
{
    const double back = SIM_WORLD_RAY_BACK_MM;
    sim_ir_ray_t rays[SIM_IR_RAYS];
    double ch = cos(p.heading), sh = sin(p.heading);
    int i, j;
    uint32_t k;
    sim_ir_rays(rays);
    for (i = 0; i < GNP_SENSORS; i++) {
        const sim_mount_t *m = &sim_khepera_sensors[i];
        double mx = p.x + ch * m->x - sh * m->y;
        double my = p.y + sh * m->x + ch * m->y;
        double v = 0.0;
        for (j = 0; j < SIM_IR_RAYS; j++) {
            double rdx = cos(m->angle + rays[j].angle), rdy = sin(m->angle + rays[j].angle);
            double cosa = cos(rays[j].angle);
            double tmax = back + sim_ir_reach_mm(ir) / cosa;
            double dx = ch * rdx - sh * rdy;
            double dy = sh * rdx + ch * rdy;
            double best = tmax;
            for (k = 0; k < ar->n_segments; k++) {
                const sim_segment_t *s = &ar->segment[k];
                double ex = s->bx - s->ax, ey = s->by - s->ay;
                double wx = s->ax - mx, wy = s->ay - my;
                double we = wx * ey - wy * ex;
                double den = dx * ey - dy * ex;
                double tn = we + back * den;
                double un = wx * dy - wy * dx;
                if (den > 0.0) {
                    if (tn < 0.0 || tn >= best * den || un < 0.0 || un > den) {
                        continue;
                    }
                } else if (den < 0.0) {
                    if (tn > 0.0 || tn <= best * den || un > 0.0 || un < den) {
                        continue;
                    }
                } else {
                    continue;
                }
                best = tn / den;
            }
            if (best < tmax) {
                v += rays[j].weight * sim_ir_response(ir, (best - back) * cosa);
            }
        }
        value[i] = v;
    }
}

/* sim_world_sense() is that, bit for bit, at random poses of both arenas
 * and along trajectories that scrape walls and corners (where culling is
 * at its edges), for both IR models. */
static void test_sense_equals_brute_force(void **state)
{
    test_rng_t rng = {777};
    uint64_t seen_walls = 0;
    int a, ir;
    (void)state;
    for (a = 0; a < 2; a++) {
        const sim_arena_t *ar = &arenas[a];
        for (ir = 0; ir < 2; ir++) {
            sim_world_t *w = sim_world_create(ar, (sim_ir_model_t)ir);
            int n;
            assert_non_null(w);
            for (n = 0; n < 30000; n++) {
                double got[GNP_SENSORS], want[GNP_SENSORS];
                sim_pose_t p;
                if (n % 3 == 0) {
                    /* anywhere */
                    p.x = ar->min_x + (ar->max_x - ar->min_x) * test_rng_unit(&rng);
                    p.y = ar->min_y + (ar->max_y - ar->min_y) * test_rng_unit(&rng);
                    p.heading = (2.0 * test_rng_unit(&rng) - 1.0) * 3.14159265358979;
                    if (sim_world_reset(w, p) != 0) {
                        continue;
                    }
                } else {
                    /* driving on, mostly into walls */
                    int l = test_rng_int(&rng, -10, 10);
                    int r = n % 2 ? l : test_rng_int(&rng, -10, 10);
                    sim_world_step(w, (gnp_wheels_t){.right = (int8_t)r, .left = (int8_t)l});
                }
                p = sim_world_pose(w);
                sim_world_sense(w, got);
                brute_force_sense(ar, (sim_ir_model_t)ir, p, want);
                seen_walls += got[2] > 0.0;
                if (memcmp(got, want, sizeof got) != 0) {
                    fail_msg("arena %d ir %d pose (%.17g, %.17g, %.17g): culled sensing differs", a, ir,
                             p.x, p.y, p.heading);
                }
            }
            sim_world_destroy(w);
        }
    }
    assert_true(seen_walls > 10000);
}

/* The same speeds from the same pose give the same poses, whatever the
 * world ran before (Box2D's state is rebuilt by reset). */
static void test_reset_forgets_history(void **state)
{
    sim_world_t *w = sim_world_create(&arenas[1], SIM_IR_DEFAULT);
    sim_pose_t first[300];
    test_rng_t rng;
    int round, t;
    (void)state;
    assert_non_null(w);
    for (round = 0; round < 3; round++) {
        if (round == 1) {
            /* Something else in between: scrape along walls. */
            assert_int_equal(sim_world_reset(w, arenas[1].start[3].pose), 0);
            for (t = 0; t < 500; t++) {
                sim_world_step(w, (gnp_wheels_t){.right = 7, .left = 10});
            }
        }
        rng.s = 5;
        assert_int_equal(sim_world_reset(w, arenas[1].start[0].pose), 0);
        for (t = 0; t < 300; t++) {
            sim_pose_t p;
            int l = test_rng_int(&rng, -2, 10), r = test_rng_int(&rng, -2, 10);
            sim_world_step(w, (gnp_wheels_t){.right = (int8_t)r, .left = (int8_t)l});
            p = sim_world_pose(w);
            if (round == 0) {
                first[t] = p;
            } else if (memcmp(&p, &first[t], sizeof p) != 0) {
                fail_msg("round %d step %d differs after a reset", round, t);
            }
        }
    }
    sim_world_destroy(w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_never_inside_a_wall),
        cmocka_unit_test(test_free_path_equals_box2d),
        cmocka_unit_test(test_time_of_impact_off_changes_nothing),
        cmocka_unit_test(test_reset_forgets_history),
        cmocka_unit_test(test_sense_equals_brute_force),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
