/* sim_world.c - the robot in its arena: grid of near walls, motion through
 * the free path or Box2D, IR rays (see sim_world.h). */
#include "sim/sim_world.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_box2d.h"
#include "sim/sim_ir.h"

/* SSE2 (every x86-64) where it helps; SIM_NO_SIMD builds the portable
 * code instead, which gives the same values (the -O0 determinism test is
 * built so, and reproduces the same golden hash). */
#if defined(__SSE2__) && !defined(SIM_NO_SIMD) && GNP_SENSORS % 2 == 0
#define SIM_WORLD_SSE2 1
#include <emmintrin.h>
#else
#define SIM_WORLD_SSE2 0
#endif

/* Box2D's disc is larger than the robot by a skin of 3 linear slops
 * (0.5 mm each at the bridge's scale), because of how Box2D 2.4.1 stops
 * things: its time of impact lets shapes overlap by 3 slops before the
 * contact solver takes over, and the solver lets them rest overlapping by
 * 1 slop.  With the skin, the robot's own disc reaches a wall but does not
 * enter it (to within the TOI tolerance, 0.125 mm), and at rest it stays
 * 1 mm off the wall. */
#define BOX2D_SLOP_MM 0.5
#define BOX2D_RADIUS_MM (SIM_ROBOT_RADIUS_MM + 3.0 * BOX2D_SLOP_MM)
/* Box2D pushes an overlap deeper than its slop out by 20 % of the excess
 * per step; an excess below this moves the disc by less than
 * SIM_WORLD_FREE_TOL_MM, so the free path may skip it. */
#define BOX2D_PUSH_IGNORED_MM 0.01
/* A cell lists the segments this much farther than any of its points
 * needs, so that rounding in finding a point's cell never drops one. */
#define GRID_MARGIN_MM 1.0
/* An approach shorter than this changes nothing Box2D would report. */
#define APPROACH_IGNORED_MM 1.0e-4
/* Box2D's time of impact (b2TimeOfImpact) stops a sweep where the shapes'
 * distance reaches its target, the radii less 3 slops, to within a
 * quarter slop: no centre farther than this from a wall is ever stopped
 * (0.1 mm over, for Box2D's float positions). */
#define TOI_REACH_MM (BOX2D_RADIUS_MM - 3.0 * BOX2D_SLOP_MM + 0.25 * BOX2D_SLOP_MM + 0.1)
/* Box2D sees a wall touched (a contact point) at its disc's radius, in
 * float: this much over covers the rounding. */
#define BOX2D_FLOAT_SLACK_MM 0.05

/* Out of line, so that make bench can count what the function owns. */
#if defined(__GNUC__)
#define SIM_NOINLINE __attribute__((noinline))
#else
#define SIM_NOINLINE
#endif

/* A wall segment: start a, direction e = b - a, and its line's frame for
 * the cheap bounds: unit direction t = (tx, ty) and normal n = (ty, -tx),
 * so that a point p lies h = n . p - c off the line (signed) and
 * a = t . p - t0 along it (0 at a, len at b).  A point within r of the
 * segment has |h| <= r and -r <= a <= len + r. */
typedef struct {
    double ax, ay, ex, ey;
    double tx, ty, c, t0, len;
} seg_t;

/* A segment as one sensor sees it: a - m (m the sensor's mount), its
 * direction e, and (a - m) x e. */
typedef struct {
    double wx, wy, ex, ey, we;
} seen_t;

/* A near segment at the current pose: the robot's centre lies h from its
 * line and at a along it. */
typedef struct {
    const seg_t *s;
    double h, a;
} near_t;

typedef struct {
    double dx, dy;   /* unit direction in the robot frame; origin SIM_WORLD_RAY_BACK_MM behind the mount */
    double cosa;     /* cos of the angle off the sensor axis */
    double weight;
    double tmax;     /* beyond this the ray reads 0 */
} ray_t;

struct sim_world {
    const sim_arena_t *arena;
    sim_ir_model_t ir;
    const sim_ir_table_t *table; /* ir's response table */
    sim_b2_t *b2;
    uint32_t n_seg;
    seg_t *seg;
    /* Uniform grid: cell c lists items[cell_first[c] .. cell_first[c+1]). */
    double gx0, gy0;
    int gw, gh;
    uint32_t *cell_first;
    uint16_t *items;
    uint16_t *all; /* every segment: for a point off the grid */
    ray_t ray[GNP_SENSORS][SIM_IR_RAYS];
    double mount[GNP_SENSORS][2]; /* x, y in the robot frame */
    /* Sensor i's fan of rays (every point any of its rays can hit) lies
     * in the circle of radius fan_r[i] about (fan_x[i], fan_y[i]) of the
     * robot frame. */
    double fan_x[GNP_SENSORS], fan_y[GNP_SENSORS], fan_r[GNP_SENSORS];
    double sense_reach;           /* farthest a ray reads from the robot's centre */
    sim_motion_t motion[2 * GNP_SPEED_MAX + 1][2 * GNP_SPEED_MAX + 1];
    sim_pose_t pose;
    double ch, sh; /* cos and sin of pose.heading */
    /* The grid cell's segments at the pose, and where the pose is from
     * each (locate()): shared by the sensors at this pose and the next
     * step's free-path test, which starts from it. */
    uint32_t n_near;
    near_t near[SIM_ARENA_MAX_SEGMENTS];
    sim_world_stats_t stats;
    bool force_box2d, force_toi;
};

static double seg_point_distance(const seg_t *s, double x, double y)
{
    return sim_point_segment_distance(s->ax, s->ay, s->ex, s->ey, x, y, NULL);
}

/* Distance from the chord p -> q to the wall segment s. */
static double swept_distance(const seg_t *s, double px, double py, double qx, double qy)
{
    seg_t chord;
    double bx = s->ax + s->ex, by = s->ay + s->ey;
    double d1 = (qx - px) * (s->ay - py) - (qy - py) * (s->ax - px);
    double d2 = (qx - px) * (by - py) - (qy - py) * (bx - px);
    double d3 = s->ex * (py - s->ay) - s->ey * (px - s->ax);
    double d4 = s->ex * (qy - s->ay) - s->ey * (qx - s->ax);
    double d;
    if (((d1 < 0) != (d2 < 0)) && ((d3 < 0) != (d4 < 0))) {
        return 0.0;
    }
    d = fmin(seg_point_distance(s, px, py), seg_point_distance(s, qx, qy));
    if (qx != px || qy != py) {
        chord.ax = px;
        chord.ay = py;
        chord.ex = qx - px;
        chord.ey = qy - py;
        d = fmin(d, fmin(seg_point_distance(&chord, s->ax, s->ay), seg_point_distance(&chord, bx, by)));
    }
    return d;
}

static void seg_frame(seg_t *s)
{
    s->len = hypot(s->ex, s->ey);
    if (s->len > 0.0) {
        s->tx = s->ex / s->len;
        s->ty = s->ey / s->len;
    } else { /* a point: any frame bounds it */
        s->tx = 1.0;
        s->ty = 0.0;
    }
    s->c = s->ty * s->ax - s->tx * s->ay; /* n . a */
    s->t0 = s->tx * s->ax + s->ty * s->ay;
}

static int build_grid(sim_world_t *w, double reach)
{
    const sim_arena_t *a = w->arena;
    double half_diag = SIM_WORLD_CELL_MM * 0.70710678118654757;
    size_t n_cells, total = 0, c;
    uint32_t k;
    w->gx0 = a->min_x;
    w->gy0 = a->min_y;
    w->gw = (int)ceil((a->max_x - a->min_x) / SIM_WORLD_CELL_MM) + 1;
    w->gh = (int)ceil((a->max_y - a->min_y) / SIM_WORLD_CELL_MM) + 1;
    n_cells = (size_t)w->gw * (size_t)w->gh;
    w->cell_first = calloc(n_cells + 1, sizeof *w->cell_first);
    if (w->cell_first == NULL) {
        return -1;
    }
    /* Two passes: count, then fill. */
    for (c = 0; c < n_cells; c++) {
        double cx = w->gx0 + ((double)(c % (size_t)w->gw) + 0.5) * SIM_WORLD_CELL_MM;
        double cy = w->gy0 + ((double)(c / (size_t)w->gw) + 0.5) * SIM_WORLD_CELL_MM; /* NOLINT(bugprone-integer-division): the cell's row */
        w->cell_first[c] = (uint32_t)total;
        for (k = 0; k < w->n_seg; k++) {
            total += seg_point_distance(&w->seg[k], cx, cy) <= reach + half_diag + GRID_MARGIN_MM;
        }
    }
    w->cell_first[n_cells] = (uint32_t)total;
    w->items = malloc((total > 0 ? total : 1) * sizeof *w->items);
    if (w->items == NULL) {
        return -1;
    }
    total = 0;
    for (c = 0; c < n_cells; c++) {
        double cx = w->gx0 + ((double)(c % (size_t)w->gw) + 0.5) * SIM_WORLD_CELL_MM;
        double cy = w->gy0 + ((double)(c / (size_t)w->gw) + 0.5) * SIM_WORLD_CELL_MM; /* NOLINT(bugprone-integer-division): the cell's row */
        for (k = 0; k < w->n_seg; k++) {
            if (seg_point_distance(&w->seg[k], cx, cy) <= reach + half_diag + GRID_MARGIN_MM) {
                w->items[total++] = (uint16_t)k;
            }
        }
    }
    return 0;
}

/* The segments near (x, y): *n of them, in increasing order (so every
 * cell's list and the whole list give the walls in the same order). */
static const uint16_t *near_segments(const sim_world_t *w, double x, double y, uint32_t *n)
{
    /* Cell (x - x0) / 25 mm by a multiply: a point within rounding of a
     * cell's edge may be given the next cell, whose list has the margin of
     * build_grid() to spare. */
    double fx = (x - w->gx0) * (1.0 / SIM_WORLD_CELL_MM);
    double fy = (y - w->gy0) * (1.0 / SIM_WORLD_CELL_MM);
    if (fx >= 0.0 && fy >= 0.0 && fx < (double)w->gw && fy < (double)w->gh) {
        size_t c = (size_t)fy * (size_t)w->gw + (size_t)fx;
        *n = w->cell_first[c + 1] - w->cell_first[c];
        return w->items + w->cell_first[c];
    }
    *n = w->n_seg;
    return w->all;
}

/* The near segments of the current pose, with where the centre is from
 * each: once per pose, for its sensors and the next step. */
static void locate(sim_world_t *w)
{
    double x = w->pose.x, y = w->pose.y;
    uint32_t n, k;
    const uint16_t *idx = near_segments(w, x, y, &n);
    for (k = 0; k < n; k++) {
        const seg_t *s = &w->seg[idx[k]];
        near_t *e = &w->near[k];
        e->s = s;
        e->h = s->ty * x - s->tx * y - s->c;
        e->a = s->tx * x + s->ty * y - s->t0;
    }
    w->n_near = n;
}

/* Whether the point at h, a of s's line frame can be within r of s. */
static bool may_be_within(const seg_t *s, double h, double a, double r)
{
    return fabs(h) <= r && a >= -r && a <= s->len + r;
}

static void build_rays(sim_world_t *w, double *reach)
{
    sim_ir_ray_t rays[SIM_IR_RAYS];
    int i, j;
    sim_ir_rays(rays);
    *reach = BOX2D_RADIUS_MM + SIM_STEP_MAX_MM + SIM_WORLD_CLEARANCE_MM;
    for (i = 0; i < GNP_SENSORS; i++) {
        const sim_mount_t *m = &sim_khepera_sensors[i];
        double px[2 * SIM_IR_RAYS], py[2 * SIM_IR_RAYS];
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, r2 = 0.0;
        w->mount[i][0] = m->x;
        w->mount[i][1] = m->y;
        for (j = 0; j < SIM_IR_RAYS; j++) {
            ray_t *r = &w->ray[i][j];
            double a = m->angle + rays[j].angle;
            r->dx = cos(a);
            r->dy = sin(a);
            r->cosa = cos(rays[j].angle);
            r->weight = rays[j].weight;
            r->tmax = SIM_WORLD_RAY_BACK_MM + sim_ir_reach_mm(w->ir) / r->cosa;
            w->sense_reach = fmax(w->sense_reach, hypot(m->x, m->y) + r->tmax - SIM_WORLD_RAY_BACK_MM);
            /* The ray runs from m - b d to m + (tmax - b) d. */
            /* NOLINTNEXTLINE(bugprone-implicit-widening-of-multiplication-result): j < SIM_IR_RAYS */
            px[2 * j] = m->x - SIM_WORLD_RAY_BACK_MM * r->dx;
            /* NOLINTNEXTLINE(bugprone-implicit-widening-of-multiplication-result): j < SIM_IR_RAYS */
            py[2 * j] = m->y - SIM_WORLD_RAY_BACK_MM * r->dy;
            px[2 * j + 1] = m->x + (r->tmax - SIM_WORLD_RAY_BACK_MM) * r->dx;
            py[2 * j + 1] = m->y + (r->tmax - SIM_WORLD_RAY_BACK_MM) * r->dy;
        }
        /* A circle about the rays' ends holds their convex hull, so every
         * point of every ray (1 mm margin for rounding). */
        for (j = 0; j < 2 * SIM_IR_RAYS; j++) {
            x0 = fmin(x0, px[j]);
            x1 = fmax(x1, px[j]);
            y0 = fmin(y0, py[j]);
            y1 = fmax(y1, py[j]);
        }
        w->fan_x[i] = 0.5 * (x0 + x1);
        w->fan_y[i] = 0.5 * (y0 + y1);
        for (j = 0; j < 2 * SIM_IR_RAYS; j++) {
            double ex = px[j] - w->fan_x[i], ey = py[j] - w->fan_y[i];
            r2 = fmax(r2, ex * ex + ey * ey);
        }
        w->fan_r[i] = sqrt(r2) + 1.0;
    }
    /* A ray reads at most tmax - b from its mount, so nothing farther
     * than |mount| + that from the centre (1 mm margin for rounding). */
    w->sense_reach += 1.0;
    *reach = fmax(*reach, w->sense_reach);
}

sim_world_t *sim_world_create(const sim_arena_t *arena, sim_ir_model_t ir)
{
    sim_world_t *w = calloc(1, sizeof *w);
    double reach;
    uint32_t k;
    int l, r;
    if (w == NULL) {
        return NULL;
    }
    w->arena = arena;
    w->ir = ir;
    w->table = sim_ir_table(ir);
    w->n_seg = arena->n_segments;
    w->seg = calloc(w->n_seg + 1u, sizeof *w->seg);
    w->all = calloc(w->n_seg + 1u, sizeof *w->all);
    if (w->seg == NULL || w->all == NULL) {
        sim_world_destroy(w);
        return NULL;
    }
    for (k = 0; k < w->n_seg; k++) {
        const sim_segment_t *s = &arena->segment[k];
        w->seg[k].ax = s->ax;
        w->seg[k].ay = s->ay;
        w->seg[k].ex = s->bx - s->ax;
        w->seg[k].ey = s->by - s->ay;
        seg_frame(&w->seg[k]);
        w->all[k] = (uint16_t)k;
    }
    build_rays(w, &reach);
    for (l = -GNP_SPEED_MAX; l <= GNP_SPEED_MAX; l++) {
        for (r = -GNP_SPEED_MAX; r <= GNP_SPEED_MAX; r++) {
            gnp_wheels_t wheels = {.right = (int8_t)r, .left = (int8_t)l};
            w->motion[l + GNP_SPEED_MAX][r + GNP_SPEED_MAX] = sim_robot_motion(wheels);
        }
    }
    if (build_grid(w, reach) != 0) {
        sim_world_destroy(w);
        return NULL;
    }
    w->b2 = sim_b2_create(arena->segment, arena->n_segments, BOX2D_RADIUS_MM);
    if (w->b2 == NULL || sim_world_reset(w, arena->start[0].pose) != 0) {
        sim_world_destroy(w);
        return NULL;
    }
    return w;
}

void sim_world_destroy(sim_world_t *w)
{
    if (w == NULL) {
        return;
    }
    sim_b2_destroy(w->b2);
    free(w->seg);
    free(w->all);
    free(w->cell_first);
    free(w->items);
    free(w);
}

const sim_arena_t *sim_world_arena(const sim_world_t *w)
{
    return w->arena;
}

int sim_world_reset(sim_world_t *w, sim_pose_t pose)
{
    uint32_t k;
    if (!isfinite(pose.x) || !isfinite(pose.y) || !isfinite(pose.heading) ||
        !sim_arena_contains(w->arena, pose.x, pose.y)) {
        return -1;
    }
    for (k = 0; k < w->n_seg; k++) {
        if (seg_point_distance(&w->seg[k], pose.x, pose.y) < SIM_ROBOT_RADIUS_MM) {
            return -1;
        }
    }
    if (sim_b2_reset(w->b2) != 0) {
        return -1;
    }
    w->pose = pose;
    w->pose.heading = sim_wrap_angle(pose.heading);
    w->ch = cos(w->pose.heading);
    w->sh = sin(w->pose.heading);
    locate(w);
    memset(&w->stats, 0, sizeof w->stats);
    return 0;
}

sim_pose_t sim_world_pose(const sim_world_t *w)
{
    return w->pose;
}

/* Whether moving the disc from p to q needs Box2D: 0 no, 1 yes, 2 yes with
 * its time of impact.  Yes when the chord comes within the clearance of a
 * wall and closer to it than the start, or the start overlaps a wall beyond
 * Box2D's slop (Box2D would push it out).  Moving away from or along a wall
 * the disc already rests on needs no contact solve: Box2D's velocity
 * constraint only stops approach.  The time of impact is needed when a wall
 * the chord approaches is not touched at the start: no contact holds it off
 * within the step, so without it the disc would end inside that wall.
 *
 * Box2D's time of impact only acts when the disc's centre comes within
 * TOI_REACH_MM of a wall along the sweep from the start to where the
 * discrete solve put it; otherwise it finds nothing and changes nothing.
 * When no wall is touched at the start the discrete solve has no contact
 * and puts the disc at the chord's end, so a chord that stays farther than
 * TOI_REACH_MM from every wall it approaches needs no time of impact: the
 * same step, computed without it. */
static int needs_box2d(const sim_world_t *w, double px, double py, double qx, double qy, double len)
{
    const double touch = BOX2D_RADIUS_MM + SIM_WORLD_CLEARANCE_MM;
    uint32_t k;
    int need = 0;
    bool touched = false, approached = false; /* approached: an untouched wall, beyond TOI_REACH_MM */
    /* p is the pose that locate() saw: its near list and line frames. */
    for (k = 0; k < w->n_near; k++) {
        const near_t *e = &w->near[k];
        const seg_t *s = e->s;
        double d0, dmin;
        /* The line frame's bound first (1 um over: its rounding), then the
         * exact distance, which decides. */
        if (!may_be_within(s, e->h, e->a, touch + len + 1e-3)) {
            continue;
        }
        d0 = seg_point_distance(s, px, py);
        if (d0 > touch + len) {
            continue;
        }
        if (d0 <= BOX2D_RADIUS_MM + BOX2D_FLOAT_SLACK_MM) {
            if (approached) {
                return 2;
            }
            touched = true;
        }
        if (d0 < BOX2D_RADIUS_MM - BOX2D_SLOP_MM - BOX2D_PUSH_IGNORED_MM) {
            need = 1;
        }
        dmin = swept_distance(s, px, py, qx, qy);
        if (dmin < touch && dmin < d0 - APPROACH_IGNORED_MM) {
            if (d0 > BOX2D_RADIUS_MM) {
                if (touched || dmin < TOI_REACH_MM || w->force_toi) {
                    return 2;
                }
                approached = true;
            }
            need = 1;
        }
    }
    return need;
}

bool sim_world_step(sim_world_t *w, gnp_wheels_t wheels)
{
    int l = gnp_sat_speed(wheels.left);
    int r = gnp_sat_speed(wheels.right);
    const sim_motion_t *m = &w->motion[l + GNP_SPEED_MAX][r + GNP_SPEED_MAX];
    double x = w->pose.x, y = w->pose.y;
    double dc = w->ch * m->half_cos - w->sh * m->half_sin;
    double ds = w->sh * m->half_cos + w->ch * m->half_sin;
    double tx = x + m->chord * dc;
    double ty = y + m->chord * ds;
    bool contact = false;
    int need;
    w->stats.steps++;
    need = needs_box2d(w, x, y, tx, ty, fabs(m->chord));
    if (need > 0 || w->force_box2d) {
        double bx, by;
        w->stats.box2d_steps++;
        w->stats.toi_steps += need == 2;
        sim_b2_move(w->b2, x, y, tx - x, ty - y, SIM_STEP_S, need == 2, &bx, &by);
        if (fabs(bx - tx) > SIM_WORLD_FREE_TOL_MM || fabs(by - ty) > SIM_WORLD_FREE_TOL_MM) {
            tx = bx;
            ty = by;
            contact = true;
            w->stats.contact_steps++;
        }
    }
    w->pose.x = tx;
    w->pose.y = ty;
    if (m->dtheta != 0.0) {
        w->pose.heading = sim_wrap_angle(w->pose.heading + m->dtheta);
        w->ch = cos(w->pose.heading);
        w->sh = sin(w->pose.heading);
    }
    locate(w);
    return contact;
}

/* A segment within sensing range of the pose, with the robot frame's view
 * of its line: the centre is h off it and at a along it, and the line's
 * direction in the robot frame is (ux, uy), so that a point q of the robot
 * frame is h + uy qx - ux qy off the line and at a + ux qx + uy qy along. */
typedef struct {
    const seg_t *s;
    double h, a, ux, uy;
} vis_t;

/* The rays of sensor i against the segments it may see, sel[0..n_sel) in
 * the arena's order: the nearest hit of each ray within its reach, the
 * table at that distance along the axis, weighted. */
/* The ray o + t d, o = m - b d (b = SIM_WORLD_RAY_BACK_MM), against the
 * segment e: best, or where the ray meets e if that is nearer.  The ray
 * meets the segment a + u e where t = (w x e) / (d x e) and
 * u = (w x d) / (d x e), w = a - o = (a - m) + b d, so
 * w x e = (a - m) x e + b (d x e) and w x d = (a - m) x d.  A hit needs
 * 0 <= t < best and 0 <= u <= 1, tested on the numerators so that only a
 * hit divides. */
static inline double ray_meets(const seen_t *e, double dx, double dy, double best)
{
    double den = dx * e->ey - dy * e->ex;
    double tn = e->we + SIM_WORLD_RAY_BACK_MM * den;
    double un = e->wx * dy - e->wy * dx;
    if (den > 0.0) {
        if (tn < 0.0 || tn >= best * den || un < 0.0 || un > den) {
            return best;
        }
    } else if (den < 0.0) {
        if (tn > 0.0 || tn <= best * den || un > 0.0 || un < den) {
            return best;
        }
    } else {
        return best;
    }
    return tn / den;
}

/* The rays of sensor i against the segments it may see, vis[sel[k]] for
 * k < n_sel in the arena's order: the nearest hit of each ray within its
 * reach, the table at that distance along the axis, weighted. */
static double sensor_value(const sim_world_t *w, int i, const vis_t *vis, const uint16_t *sel, uint32_t n_sel)
{
    const sim_ir_table_t *table = w->table;
    double x = w->pose.x, y = w->pose.y, ch = w->ch, sh = w->sh;
    const double *mt = w->mount[i];
    double mx = x + ch * mt[0] - sh * mt[1];
    double my = y + sh * mt[0] + ch * mt[1];
    seen_t seen[SIM_ARENA_MAX_SEGMENTS];
    double v = 0.0;
    uint32_t k;
    int j;
    /* seen[0] starts every ray: sim_world_sense() skips a sensor that sees
     * nothing.  Saying so costs no code here (an assert would, in the hot
     * loop), and the tests' UB sanitizer checks it. */
    if (n_sel == 0) {
        __builtin_unreachable();
    }
    for (k = 0; k < n_sel; k++) {
        const seg_t *s = vis[sel[k]].s;
        seen_t *e = &seen[k];
        e->wx = s->ax - mx;
        e->wy = s->ay - my;
        e->ex = s->ex;
        e->ey = s->ey;
        e->we = e->wx * s->ey - e->wy * s->ex;
    }
    for (j = 0; j < SIM_IR_RAYS; j++) {
        const ray_t *ray = &w->ray[i][j];
        double dx = ch * ray->dx - sh * ray->dy;
        double dy = sh * ray->dx + ch * ray->dy;
        double best = ray_meets(&seen[0], dx, dy, ray->tmax);
        for (k = 1; k < n_sel; k++) {
            best = ray_meets(&seen[k], dx, dy, best);
        }
        if (best < ray->tmax) {
            v += ray->weight * sim_ir_table_response(table, (best - SIM_WORLD_RAY_BACK_MM) * ray->cosa);
        }
    }
    return v;
}

/* The sensors whose fans may reach v's segment: bit i for sensor i.  Fan
 * i's circle meets the segment's line when its centre is within fan_r[i]
 * of it (off), and the segment itself when the centre's place along the
 * line (along) is within fan_r[i] of the segment's ends.  With SSE2 two
 * fans at a time with the same products and sums, so the same bits. */
static unsigned fans_reaching(const sim_world_t *w, const vis_t *v)
{
    unsigned mask = 0;
    int i;
#if SIM_WORLD_SSE2
    const __m128d h = _mm_set1_pd(v->h), a = _mm_set1_pd(v->a), ux = _mm_set1_pd(v->ux), uy = _mm_set1_pd(v->uy);
    const __m128d len = _mm_set1_pd(v->s->len), sign = _mm_set1_pd(-0.0);
    for (i = 0; i < GNP_SENSORS; i += 2) {
        __m128d fx = _mm_loadu_pd(w->fan_x + i), fy = _mm_loadu_pd(w->fan_y + i), r = _mm_loadu_pd(w->fan_r + i);
        __m128d off = _mm_sub_pd(_mm_add_pd(h, _mm_mul_pd(uy, fx)), _mm_mul_pd(ux, fy));
        __m128d along = _mm_add_pd(_mm_add_pd(a, _mm_mul_pd(ux, fx)), _mm_mul_pd(uy, fy));
        /* !(|off| > r), along >= -r, along <= len + r: the scalar tests */
        __m128d ok = _mm_and_pd(_mm_cmpngt_pd(_mm_andnot_pd(sign, off), r),
                                _mm_and_pd(_mm_cmpge_pd(along, _mm_xor_pd(r, sign)),
                                           _mm_cmple_pd(along, _mm_add_pd(len, r))));
        mask |= (unsigned)_mm_movemask_pd(ok) << i;
    }
#else
    for (i = 0; i < GNP_SENSORS; i++) {
        double r = w->fan_r[i], off, along;
        off = v->h + v->uy * w->fan_x[i] - v->ux * w->fan_y[i];
        if (fabs(off) > r) {
            continue;
        }
        along = v->a + v->ux * w->fan_x[i] + v->uy * w->fan_y[i];
        if (along >= -r && along <= v->s->len + r) {
            mask |= 1u << i;
        }
    }
#endif
    return mask;
}

/* The index of the lowest bit set in m (m != 0). */
static inline int lowest_bit(unsigned m)
{
#if defined(__GNUC__)
    return __builtin_ctz(m);
#else
    int i = 0;
    while ((m & 1u) == 0) {
        m >>= 1;
        i++;
    }
    return i;
#endif
}

SIM_NOINLINE void sim_world_sense(const sim_world_t *w, double value[GNP_SENSORS])
{
    const double ch = w->ch, sh = w->sh, reach = w->sense_reach;
    vis_t vis[SIM_ARENA_MAX_SEGMENTS];
    uint16_t sel[GNP_SENSORS][SIM_ARENA_MAX_SEGMENTS];
    uint32_t n_vis = 0, n_sel[GNP_SENSORS] = {0}, k;
    unsigned seeing = 0;
    int i;
    for (i = 0; i < GNP_SENSORS; i++) {
        value[i] = 0.0; /* what a sensor whose rays meet no wall reads */
    }
    /* The grid's lists hold for any heading and any point of a cell; keep
     * the segments that may be within sensing range of this pose. */
    for (k = 0; k < w->n_near; k++) {
        const near_t *e = &w->near[k];
        if (may_be_within(e->s, e->h, e->a, reach)) {
            vis_t *v = &vis[n_vis++];
            v->s = e->s;
            v->h = e->h;
            v->a = e->a;
            v->ux = ch * e->s->tx + sh * e->s->ty;
            v->uy = ch * e->s->ty - sh * e->s->tx;
        }
    }
    /* The segments each sensor's fan may reach (usually none or one): the
     * others cannot give a hit, so the rays' result is the same. */
    for (k = 0; k < n_vis; k++) {
        unsigned m = fans_reaching(w, &vis[k]);
        seeing |= m;
        while (m != 0) {
            i = lowest_bit(m);
            m &= m - 1u;
            sel[i][n_sel[i]++] = (uint16_t)k;
        }
    }
    while (seeing != 0) {
        i = lowest_bit(seeing);
        seeing &= seeing - 1u;
        value[i] = sensor_value(w, i, vis, sel[i], n_sel[i]);
    }
}


void sim_world_read_ir(const sim_world_t *w, double sigma, sim_rng_t *rng, uint16_t out[GNP_SENSORS],
                       uint16_t clean[GNP_SENSORS])
{
    double v[GNP_SENSORS];
    sim_world_sense(w, v);
    sim_ir_quantise_all(v, sigma, rng, out, clean);
}

sim_world_stats_t sim_world_stats(const sim_world_t *w)
{
    return w->stats;
}

void sim_world_force_box2d(sim_world_t *w, bool on)
{
    w->force_box2d = on;
}

void sim_world_force_toi(sim_world_t *w, bool on)
{
    w->force_toi = on;
}
