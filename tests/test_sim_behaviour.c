/* test_sim_behaviour.c - the behaviour metrics on hand-made paths in a
 * 1000 x 600 mm room with one 100 x 100 mm box: along a wall, a full lap,
 * there and back, in the open, contacts, and an arena too long for the
 * cells. */
#include "gnp_test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim/sim_behaviour.h"
#include "sim/sim_robot.h"

static sim_arena_t room;
static sim_behaviour_acc_t acc;

#define BODY SIM_ROBOT_RADIUS_MM

static int setup(void **state)
{
    const char *text = "gnp-arena 1\nboundary 0 0 1000 0 1000 600 0 600\n"
                       "obstacle 450 250 550 250 550 350 450 350\nstart c 200 300 0\n";
    char err[256] = "";
    (void)state;
    if (sim_arena_parse(&room, text, strlen(text), "room", err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return -1;
    }
    return 0;
}

/* Along the south wall, body 20 mm off it, x = 100 .. 900 in 8 mm steps. */
static void test_along_a_wall(void **state)
{
    sim_behaviour_t b;
    int k;
    (void)state;
    sim_behaviour_begin(&acc, &room);
    for (k = 0; k <= 100; k++) {
        sim_behaviour_add(&acc, 100.0 + 8.0 * k, BODY + 20.0, k == 50);
    }
    b = sim_behaviour_end(&acc);
    assert_int_equal(b.steps, 101);
    assert_true(b.band_share == 1.0);
    assert_true(fabs(b.mean_wall_mm - 20.0) < 1e-9);
    /* 800 mm of the walls' 3600 (room 3200, box 400), to a cell (10 mm). */
    assert_true(fabs(b.wall_passed_share - 800.0 / 3600.0) <= 10.0 / 3600.0 + 1e-12);
    assert_true(fabs(b.outer_laps - 800.0 / 3200.0) < 1e-9);
    assert_true(fabs(b.contact_share - 1.0 / 101.0) < 1e-12);
}

/* Around the room 30 mm off its walls, one lap counter-clockwise. */
static void test_one_lap_and_back(void **state)
{
    const double o = BODY + 30.0;
    const double cx[5] = {o, 1000 - o, 1000 - o, o, o};
    const double cy[5] = {o, o, 600 - o, 600 - o, o};
    sim_behaviour_t b;
    int side, k;
    (void)state;
    sim_behaviour_begin(&acc, &room);
    for (side = 0; side < 4; side++) {
        for (k = 0; k < 100; k++) {
            double f = k / 100.0;
            sim_behaviour_add(&acc, cx[side] + f * (cx[side + 1] - cx[side]),
                              cy[side] + f * (cy[side + 1] - cy[side]), false);
        }
    }
    sim_behaviour_add(&acc, cx[0], cy[0], false);
    b = sim_behaviour_end(&acc);
    /* The nearest boundary point goes once round: at each corner it jumps
     * from one wall to the next (2 x 57.5 mm), as the robot turns. */
    assert_true(fabs(b.outer_laps - 1.0) < 1e-9);
    assert_true(b.band_share == 1.0);
    assert_true(b.wall_passed_share > (3200.0 - 8 * o - 40.0) / 3600.0);
    /* Back the same way: the progress is undone, the walls stay passed. */
    for (side = 3; side >= 0; side--) {
        for (k = 100; k > 0; k--) {
            double f = k / 100.0;
            sim_behaviour_add(&acc, cx[side] + f * (cx[side + 1] - cx[side]),
                              cy[side] + f * (cy[side + 1] - cy[side]), false);
        }
    }
    sim_behaviour_add(&acc, cx[0], cy[0], false);
    b = sim_behaviour_end(&acc);
    assert_true(b.outer_laps < 1e-9);
    assert_true(b.wall_passed_share > (3200.0 - 8 * o - 40.0) / 3600.0);
}

/* In the open (100 mm from the box, more from the walls), nothing
 * counts but the distance; following the box counts as passing it but not
 * as laps of the outer wall. */
static void test_open_space_and_obstacle(void **state)
{
    sim_behaviour_t b;
    int k;
    (void)state;
    sim_behaviour_begin(&acc, &room);
    for (k = 0; k < 10; k++) {
        sim_behaviour_add(&acc, 350.0 - BODY, 300.0, false);
    }
    b = sim_behaviour_end(&acc);
    assert_true(b.band_share == 0.0 && b.wall_passed_share == 0.0 && b.outer_laps == 0.0);
    assert_true(fabs(b.mean_wall_mm - 100.0) < 1e-9);
    sim_behaviour_begin(&acc, &room);
    for (k = 0; k <= 10; k++) { /* the box's south side, 10 mm off */
        sim_behaviour_add(&acc, 450.0 + 10.0 * k, 250.0 - BODY - 10.0, false);
    }
    b = sim_behaviour_end(&acc);
    assert_true(b.band_share == 1.0 && b.outer_laps == 0.0);
    assert_true(fabs(b.wall_passed_share - 100.0 / 3600.0) < 1e-9);
    /* Touching (d < 5 mm) is not in the band. */
    sim_behaviour_begin(&acc, &room);
    sim_behaviour_add(&acc, 500.0, BODY + 2.0, true);
    b = sim_behaviour_end(&acc);
    assert_true(b.band_share == 0.0 && b.contact_share == 1.0);
    /* No steps: all zero. */
    sim_behaviour_begin(&acc, &room);
    b = sim_behaviour_end(&acc);
    assert_int_equal(b.steps, 0);
    assert_true(b.mean_wall_mm == 0.0);
}

/* Walls longer than SIM_BEHAVIOUR_MAX_CELLS cells of 10 mm: the cells grow
 * and the total stays within the array (ASan checks the bound). */
static void test_long_walls_fit_the_cells(void **state)
{
    static sim_arena_t big;
    /* A 10 m room with 29 walls of 9 m: 301 m of wall, 30,100 cells of 10 mm. */
    char text[4096] = "gnp-arena 1\nboundary 0 0 10000 0 10000 10000 0 10000\nstart c 5000 150 0\n";
    char err[256] = "";
    sim_behaviour_t b;
    int k;
    (void)state;
    for (k = 1; k <= 29; k++) {
        snprintf(text + strlen(text), sizeof text - strlen(text), "wall 500 %d 9500 %d\n", 300 * k + 300,
                 300 * k + 300);
    }
    assert_int_equal(sim_arena_parse(&big, text, strlen(text), "big", err, sizeof err), 0);
    sim_behaviour_begin(&acc, &big);
    assert_true(acc.cell_mm > SIM_BEHAVIOUR_CELL_MM);
    assert_true(acc.first_cell[big.n_segments] <= SIM_BEHAVIOUR_MAX_CELLS);
    for (k = 0; k <= 1000; k++) {
        sim_behaviour_add(&acc, 10.0 * k, BODY + 10.0, false);
        sim_behaviour_add(&acc, 10000.0 - BODY - 10.0, 10.0 * k, false);
    }
    b = sim_behaviour_end(&acc);
    /* The south and east walls: 20 m of 301 m. */
    assert_true(fabs(b.wall_passed_share - 20000.0 / 301000.0) < 0.005);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_along_a_wall),
        cmocka_unit_test(test_one_lap_and_back),
        cmocka_unit_test(test_open_space_and_obstacle),
        cmocka_unit_test(test_long_walls_fit_the_cells),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
