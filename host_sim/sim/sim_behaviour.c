/* sim_behaviour.c - see sim_behaviour.h. */
#include "sim/sim_behaviour.h"

#include <math.h>
#include <string.h>

#include "sim/sim_robot.h"

static double segment_length(const sim_segment_t *s)
{
    return hypot(s->bx - s->ax, s->by - s->ay);
}

void sim_behaviour_begin(sim_behaviour_acc_t *acc, const sim_arena_t *arena)
{
    double total = 0.0;
    uint32_t k, cells = 0;
    memset(acc, 0, sizeof *acc);
    acc->arena = arena;
    for (k = 0; k < arena->n_segments; k++) {
        acc->length[k] = segment_length(&arena->segment[k]);
        total += acc->length[k];
    }
    /* Cells of SIM_BEHAVIOUR_CELL_MM, longer if the walls need more cells
     * than there are (each segment rounds its count up: one more each). */
    acc->cell_mm = fmax(SIM_BEHAVIOUR_CELL_MM,
                        total / (double)(SIM_BEHAVIOUR_MAX_CELLS - arena->n_segments));
    for (k = 0; k < arena->n_segments; k++) {
        uint32_t n = (uint32_t)ceil(acc->length[k] / acc->cell_mm);
        acc->first_cell[k] = cells;
        cells += n > 0 ? n : 1;
    }
    acc->first_cell[arena->n_segments] = cells;
    for (k = 0; k < arena->n_polys; k++) {
        const sim_poly_t *p = &arena->poly[k];
        uint32_t j;
        if (p->kind != SIM_POLY_BOUNDARY) {
            continue;
        }
        for (j = p->first; j < p->first + p->count; j++) {
            acc->along_start[j] = acc->perimeter;
            acc->perimeter += acc->length[j];
            acc->on_boundary[j] = true;
        }
    }
}

void sim_behaviour_add(sim_behaviour_acc_t *acc, double x, double y, bool contact)
{
    const sim_arena_t *a = acc->arena;
    double best = INFINITY, best_along = 0.0, bound = INFINITY, bound_along = 0.0;
    uint32_t k, at = 0;
    /* One pass: the nearest wall of all, and the nearest point of the
     * boundary (its segments are one run of indices, so the first minimum
     * is the same as walking the boundary alone). */
    for (k = 0; k < a->n_segments; k++) {
        double u, d = sim_segment_nearest(&a->segment[k], x, y, &u);
        if (d < best) {
            best = d;
            best_along = u;
            at = k;
        }
        if (acc->on_boundary[k] && d < bound) {
            bound = d;
            bound_along = acc->along_start[k] + u * acc->length[k];
        }
    }
    best -= SIM_ROBOT_RADIUS_MM;
    bound -= SIM_ROBOT_RADIUS_MM;
    acc->steps++;
    acc->wall_sum += best;
    acc->contact_steps += contact ? 1u : 0u;
    if (best >= SIM_BAND_NEAR_MM && best <= SIM_BAND_FAR_MM) {
        acc->band_steps++;
    }
    if (best <= SIM_BAND_FAR_MM && a->n_segments > 0) {
        uint32_t n = acc->first_cell[at + 1] - acc->first_cell[at];
        uint32_t c = (uint32_t)(best_along * (double)n);
        acc->passed[acc->first_cell[at] + (c < n ? c : n - 1)] = 1;
    }
    if (bound <= SIM_BAND_FAR_MM && acc->perimeter > 0.0) {
        if (acc->last_on_boundary) {
            /* The nearest point moves at most a few mm a step; a jump of
             * about a perimeter is the wrap where the loop closes. */
            double delta = bound_along - acc->last_along;
            if (delta > 0.5 * acc->perimeter) {
                delta -= acc->perimeter;
            } else if (delta < -0.5 * acc->perimeter) {
                delta += acc->perimeter;
            }
            acc->progress += delta;
        }
        acc->last_along = bound_along;
        acc->last_on_boundary = true;
    } else {
        acc->last_on_boundary = false;
    }
}

sim_behaviour_t sim_behaviour_end(const sim_behaviour_acc_t *acc)
{
    sim_behaviour_t b;
    const sim_arena_t *a = acc->arena;
    double total = 0.0, passed = 0.0;
    uint32_t k;
    memset(&b, 0, sizeof b);
    b.steps = acc->steps;
    if (acc->steps == 0) {
        return b;
    }
    for (k = 0; k < a->n_segments; k++) {
        double len = acc->length[k];
        uint32_t n = acc->first_cell[k + 1] - acc->first_cell[k], c, hit = 0;
        for (c = 0; c < n; c++) {
            hit += acc->passed[acc->first_cell[k] + c];
        }
        total += len;
        passed += len * (double)hit / (double)n;
    }
    b.band_share = (double)acc->band_steps / (double)acc->steps;
    b.mean_wall_mm = acc->wall_sum / (double)acc->steps;
    b.wall_passed_share = total > 0.0 ? passed / total : 0.0;
    b.outer_laps = acc->perimeter > 0.0 ? fabs(acc->progress) / acc->perimeter : 0.0;
    b.contact_share = (double)acc->contact_steps / (double)acc->steps;
    return b;
}
