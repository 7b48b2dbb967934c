/* test_sim_arena.c - the arena files shipped load; every malformed file is
 * rejected with its line number and a message that says what is wrong. */
#include "gnp_test_util.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim/sim_arena.h"

static sim_arena_t arena; /* 30 KB: not on the stack */

static void test_training_arena_loads(void **state)
{
    char err[512] = "";
    (void)state;
    assert_int_equal(sim_arena_load(&arena, SIM_ARENA_DIR "/training.arena", err, sizeof err), 0);
    assert_string_equal(arena.name, "training");
    assert_true(arena.n_starts >= 1);
    assert_int_equal(arena.n_polys, 2);
    /* boundary of 8 vertices + a box */
    assert_int_equal(arena.n_segments, 12);
    assert_true(fabs(arena.max_x - 1000.0) < 1e-12 && fabs(arena.max_y - 600.0) < 1e-12);
    assert_non_null(sim_arena_find_start(&arena, "south_east"));
    assert_null(sim_arena_find_start(&arena, "nowhere"));
}

static void test_implementation_arena_has_ten_starts(void **state)
{
    char err[512] = "";
    unsigned k;
    (void)state;
    assert_int_equal(sim_arena_load(&arena, SIM_ARENA_DIR "/implementation.arena", err, sizeof err), 0);
    assert_string_equal(arena.name, "implementation");
    assert_int_equal(arena.n_starts, 10);
    for (k = 0; k < arena.n_starts; k++) {
        assert_true(sim_arena_contains(&arena, arena.start[k].pose.x, arena.start[k].pose.y));
    }
}

typedef struct {
    const char *file;
    unsigned line;
    const char *says; /* a substring of the message */
} bad_case_t;

static const bad_case_t bad_cases[] = {
    {"bad_version.arena", 2, "unsupported format"},
    {"no_header.arena", 1, "expected 'gnp-arena 1' first"},
    {"unknown_item.arena", 4, "unknown item 'wal'"},
    {"odd_coords.arena", 2, "odd number of coordinates"},
    {"few_vertices.arena", 4, "needs at least 3"},
    {"bad_number.arena", 3, "'12abc' is not a number"},
    {"nan.arena", 3, "'nan' is not a number"},
    {"huge.arena", 3, "'1e999' is not a number"},
    {"short_segment.arena", 3, "0 mm long"},
    {"crossing.arena", 4, "crosses or overlaps a segment of line 2"},
    {"bowtie.arena", 4, "crosses or overlaps a segment of line 4"},
    {"dup_start.arena", 5, "name 'a' already used on line 3"},
    {"start_on_wall.arena", 5, "start 'b': the robot (radius 27.5 mm) would overlap the wall of line 3"},
    {"start_outside.arena", 3, "outside the boundary"},
    {"start_in_obstacle.arena", 5, "inside an obstacle"},
    {"no_boundary.arena", 4, "no boundary"},
    {"no_start.arena", 2, "no start pose"},
    {"two_boundaries.arena", 4, "second boundary (the first is on line 2)"},
    {"start_fields.arena", 3, "expected 'start NAME x y heading_deg'"},
    {"bad_name.arena", 3, "bad name 'a/b'"},
    {"comment_only.arena", 1, "empty"},
    {"bad_heading.arena", 3, "heading 'east' is not a number"},
    {"overlap.arena", 4, "crosses or overlaps a segment of line 3"},
    {"dup_name.arena", 4, "name given twice"},
    {"nul_byte.arena", 3, "NUL byte"},
    {"trailing_field.arena", 1, "unsupported format"},
    {"too_wide.arena", 4, "the walls span 20000 x 500 mm; at most 10000 mm each way"},
};

static void test_bad_files_name_their_line(void **state)
{
    size_t k;
    (void)state;
    for (k = 0; k < sizeof bad_cases / sizeof bad_cases[0]; k++) {
        char path[256], prefix[300], err[512] = "";
        const bad_case_t *c = &bad_cases[k];
        snprintf(path, sizeof path, "%s/%s", SIM_BAD_ARENA_DIR, c->file);
        snprintf(prefix, sizeof prefix, "%s:%u: ", path, c->line);
        memset(&arena, 0x5a, sizeof arena);
        if (sim_arena_load(&arena, path, err, sizeof err) == 0) {
            fail_msg("%s loaded but must be rejected", path);
        }
        if (strncmp(err, prefix, strlen(prefix)) != 0 || strstr(err, c->says) == NULL) {
            fail_msg("%s: got \"%s\", want \"%s...%s\"", c->file, err, prefix, c->says);
        }
        /* Never half-loaded. */
        assert_int_equal(arena.n_segments, 0);
        assert_int_equal(arena.n_starts, 0);
        assert_int_equal(arena.n_polys, 0);
    }
}

static void test_missing_file(void **state)
{
    char err[512] = "";
    (void)state;
    assert_int_equal(sim_arena_load(&arena, "no/such/file.arena", err, sizeof err), -1);
    assert_non_null(strstr(err, "no/such/file.arena: cannot open"));
}

static void test_parse_text_and_limits(void **state)
{
    static char text[SIM_ARENA_LINE_MAX * 2];
    char err[512] = "";
    const char *ok = "gnp-arena 1  # trailing comments are fine\r\n"
                     "boundary 0 0 400 0 400 400 0 400\r\n"
                     "wall 200 0 200 150\r\n" /* touching the boundary is allowed */
                     "start a 100 100 -90\r\n";
    size_t n;
    (void)state;
    assert_int_equal(sim_arena_parse(&arena, ok, strlen(ok), "mem", err, sizeof err), 0);
    assert_int_equal(arena.n_segments, 5);
    assert_true(fabs(arena.start[0].pose.heading + 3.14159265358979323846 / 2) < 1e-12);
    /* A line one byte too long. */
    n = (size_t)snprintf(text, sizeof text, "gnp-arena 1\n#");
    memset(text + n, 'x', SIM_ARENA_LINE_MAX);
    n += SIM_ARENA_LINE_MAX;
    text[n++] = '\n';
    assert_int_equal(sim_arena_parse(&arena, text, n, "long", err, sizeof err), -1);
    assert_non_null(strstr(err, "long:2: line longer than"));
    /* A tiny error buffer is never overrun. */
    assert_int_equal(sim_arena_parse(&arena, "boundary", 8, "x", err, 4), -1);
    assert_int_equal(strlen(err), 3);
    /* A start inside the boundary but against the wall. */
    {
        const char *t = "gnp-arena 1\nboundary 0 0 400 0 400 400 0 400\nstart s 20 200 0\n";
        assert_int_equal(sim_arena_parse(&arena, t, strlen(t), "m", err, sizeof err), -1);
        assert_non_null(strstr(err, "m:3: start 's': the robot"));
    }
}

static void test_contains(void **state)
{
    char err[512] = "";
    (void)state;
    assert_int_equal(sim_arena_load(&arena, SIM_ARENA_DIR "/training.arena", err, sizeof err), 0);
    assert_true(sim_arena_contains(&arena, 50, 50));
    assert_false(sim_arena_contains(&arena, 275, 200)); /* inside the box */
    assert_false(sim_arena_contains(&arena, 510, 500)); /* inside the notch's wall */
    assert_false(sim_arena_contains(&arena, -5, 50));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_training_arena_loads),
        cmocka_unit_test(test_implementation_arena_has_ten_starts),
        cmocka_unit_test(test_bad_files_name_their_line),
        cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_parse_text_and_limits),
        cmocka_unit_test(test_contains),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
