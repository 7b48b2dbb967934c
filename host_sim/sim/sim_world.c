/* sim_world.c - the robot in its arena: grid of near walls, motion through
 * the free path or Box2D, IR rays (see sim_world.h). */
#include "sim/sim_world.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim_box2d.h"
#include "sim/sim_ir.h"

/* Rays start this far behind the sensor, inside the body, so that a sensor
 * at or just past a wall (s2 and s3 sit 0.5 mm outside the 27.5 mm body)
 * still sees that wall at distance <= 0 (1023). */
#define RAY_BACK_MM 10.0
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
/* An approach shorter than this changes nothing Box2D would report. */
#define APPROACH_IGNORED_MM 1.0e-4

typedef struct {
    double ax, ay, ex, ey; /* start and direction (b - a) */
} seg_t;

/* A segment as one sensor sees it: a - m (m the sensor's mount), its
 * direction e, and (a - m) x e. */
typedef struct {
    double wx, wy, ex, ey, we;
} seen_t;

typedef struct {
    double dx, dy;   /* unit direction in the robot frame; origin RAY_BACK_MM behind the mount */
    double cosa;     /* cos of the angle off the sensor axis */
    double weight;
    double tmax;     /* beyond this the ray reads 0 */
} ray_t;

struct sim_world {
    const sim_arena_t *arena;
    sim_ir_model_t ir;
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
    double mount[GNP_SENSORS][4]; /* x, y, axis cos, axis sin in the robot frame */
    double fan_reach;             /* farthest a ray reads from its sensor's mount */
    double sense_reach;           /* farthest a ray reads from the robot's centre */
    sim_motion_t motion[2 * GNP_SPEED_MAX + 1][2 * GNP_SPEED_MAX + 1];
    sim_pose_t pose;
    double ch, sh; /* cos and sin of pose.heading */
    sim_world_stats_t stats;
    bool force_box2d;
};

static double seg_point_distance(const seg_t *s, double x, double y)
{
    double wx = x - s->ax, wy = y - s->ay;
    double len2 = s->ex * s->ex + s->ey * s->ey;
    double t = (wx * s->ex + wy * s->ey) / len2;
    double dx, dy;
    t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    dx = wx - t * s->ex;
    dy = wy - t * s->ey;
    return sqrt(dx * dx + dy * dy);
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
        double cy = w->gy0 + ((double)(c / (size_t)w->gw) + 0.5) * SIM_WORLD_CELL_MM;
        w->cell_first[c] = (uint32_t)total;
        for (k = 0; k < w->n_seg; k++) {
            total += seg_point_distance(&w->seg[k], cx, cy) <= reach + half_diag;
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
        double cy = w->gy0 + ((double)(c / (size_t)w->gw) + 0.5) * SIM_WORLD_CELL_MM;
        for (k = 0; k < w->n_seg; k++) {
            if (seg_point_distance(&w->seg[k], cx, cy) <= reach + half_diag) {
                w->items[total++] = (uint16_t)k;
            }
        }
    }
    return 0;
}

/* The segments near (x, y): *n of them. */
static const uint16_t *near_segments(const sim_world_t *w, double x, double y, uint32_t *n)
{
    double fx = floor((x - w->gx0) / SIM_WORLD_CELL_MM);
    double fy = floor((y - w->gy0) / SIM_WORLD_CELL_MM);
    if (fx >= 0.0 && fy >= 0.0 && fx < (double)w->gw && fy < (double)w->gh) {
        size_t c = (size_t)fy * (size_t)w->gw + (size_t)fx;
        *n = w->cell_first[c + 1] - w->cell_first[c];
        return w->items + w->cell_first[c];
    }
    *n = w->n_seg;
    return w->all;
}

static void build_rays(sim_world_t *w, double *reach)
{
    sim_ir_ray_t rays[SIM_IR_RAYS];
    int i, j;
    sim_ir_rays(rays);
    *reach = BOX2D_RADIUS_MM + SIM_STEP_MAX_MM + SIM_WORLD_CLEARANCE_MM;
    w->fan_reach = 0.0;
    for (i = 0; i < GNP_SENSORS; i++) {
        const sim_mount_t *m = &sim_khepera_sensors[i];
        w->mount[i][0] = m->x;
        w->mount[i][1] = m->y;
        w->mount[i][2] = cos(m->angle);
        w->mount[i][3] = sin(m->angle);
        for (j = 0; j < SIM_IR_RAYS; j++) {
            ray_t *r = &w->ray[i][j];
            double a = m->angle + rays[j].angle;
            r->dx = cos(a);
            r->dy = sin(a);
            r->cosa = cos(rays[j].angle);
            r->weight = rays[j].weight;
            r->tmax = RAY_BACK_MM + sim_ir_reach_mm(w->ir) / r->cosa;
            w->fan_reach = fmax(w->fan_reach, r->tmax - RAY_BACK_MM);
            w->sense_reach = fmax(w->sense_reach, hypot(m->x, m->y) + r->tmax - RAY_BACK_MM);
        }
    }
    /* A ray reads at most fan_reach from its mount, so nothing farther
     * than |mount| + fan_reach from the centre (1 mm margin for rounding). */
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
        w->all[k] = (uint16_t)k;
    }
    build_rays(w, &reach);
    for (l = -GNP_SPEED_MAX; l <= GNP_SPEED_MAX; l++) {
        for (r = -GNP_SPEED_MAX; r <= GNP_SPEED_MAX; r++) {
            w->motion[l + GNP_SPEED_MAX][r + GNP_SPEED_MAX] = sim_robot_motion(l, r);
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
 * within the step, so without it the disc would end inside that wall. */
static int needs_box2d(const sim_world_t *w, double px, double py, double qx, double qy, double len)
{
    const double touch = BOX2D_RADIUS_MM + SIM_WORLD_CLEARANCE_MM;
    uint32_t n, k;
    int need = 0;
    const uint16_t *near = near_segments(w, px, py, &n);
    for (k = 0; k < n; k++) {
        const seg_t *s = &w->seg[near[k]];
        double d0 = seg_point_distance(s, px, py);
        double dmin;
        if (d0 > touch + len) {
            continue;
        }
        if (d0 < BOX2D_RADIUS_MM - BOX2D_SLOP_MM - BOX2D_PUSH_IGNORED_MM) {
            need = need > 1 ? need : 1;
        }
        dmin = swept_distance(s, px, py, qx, qy);
        if (dmin < touch && dmin < d0 - APPROACH_IGNORED_MM) {
            if (d0 > BOX2D_RADIUS_MM) {
                return 2;
            }
            need = 1;
        }
    }
    return need;
}

bool sim_world_step(sim_world_t *w, int left, int right)
{
    int l = left > GNP_SPEED_MAX ? GNP_SPEED_MAX : (left < -GNP_SPEED_MAX ? -GNP_SPEED_MAX : left);
    int r = right > GNP_SPEED_MAX ? GNP_SPEED_MAX : (right < -GNP_SPEED_MAX ? -GNP_SPEED_MAX : right);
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
    return contact;
}

void sim_world_sense(const sim_world_t *w, double value[GNP_SENSORS])
{
    double x = w->pose.x, y = w->pose.y, ch = w->ch, sh = w->sh;
    const double fan = w->fan_reach + 1.0;
    uint32_t n, k;
    const uint16_t *near = near_segments(w, x, y, &n);
    const seg_t *vis[SIM_ARENA_MAX_SEGMENTS];
    uint32_t n_vis = 0;
    int i, j;
    /* The grid's lists hold for any heading and any point of a cell; keep
     * the segments really within sensing range of this pose. */
    for (k = 0; k < n; k++) {
        const seg_t *s = &w->seg[near[k]];
        if (seg_point_distance(s, x, y) <= w->sense_reach) {
            vis[n_vis++] = s;
        }
    }
    for (i = 0; i < GNP_SENSORS && n_vis > 0; i++) {
        const double *mt = w->mount[i];
        double mx = x + ch * mt[0] - sh * mt[1];
        double my = y + sh * mt[0] + ch * mt[1];
        double axx = ch * mt[2] - sh * mt[3];
        double axy = sh * mt[2] + ch * mt[3];
        seen_t sel[SIM_ARENA_MAX_SEGMENTS];
        uint32_t n_sel = 0;
        double v = 0.0;
        /* The segments this sensor can see: not wholly behind its rays'
         * origins (RAY_BACK_MM behind the mount) and within the fan's reach
         * of the mount.  Usually none or one. */
        for (k = 0; k < n_vis; k++) {
            const seg_t *s = vis[k];
            double da = (s->ax - mx) * axx + (s->ay - my) * axy;
            double db = da + s->ex * axx + s->ey * axy;
            seen_t *e;
            if ((da < -RAY_BACK_MM && db < -RAY_BACK_MM) || seg_point_distance(s, mx, my) > fan) {
                continue;
            }
            e = &sel[n_sel++];
            e->wx = s->ax - mx;
            e->wy = s->ay - my;
            e->ex = s->ex;
            e->ey = s->ey;
            e->we = e->wx * s->ey - e->wy * s->ex;
        }
        if (n_sel == 0) {
            value[i] = 0.0;
            continue;
        }
        for (j = 0; j < SIM_IR_RAYS; j++) {
            const ray_t *ray = &w->ray[i][j];
            double dx = ch * ray->dx - sh * ray->dy;
            double dy = sh * ray->dx + ch * ray->dy;
            double best = ray->tmax;
            for (k = 0; k < n_sel; k++) {
                const seen_t *e = &sel[k];
                /* The ray o + t d, o = m - b d (b = RAY_BACK_MM), meets the
                 * segment a + u e where t = (w x e) / (d x e) and
                 * u = (w x d) / (d x e), w = a - o = (a - m) + b d, so
                 * w x e = (a - m) x e + b (d x e) and w x d = (a - m) x d.
                 * A hit needs 0 <= t < best and 0 <= u <= 1, tested on the
                 * numerators so that only a hit divides. */
                double den = dx * e->ey - dy * e->ex;
                double tn = e->we + RAY_BACK_MM * den;
                double un = e->wx * dy - e->wy * dx;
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
            if (best < ray->tmax) {
                v += ray->weight * sim_ir_response(w->ir, (best - RAY_BACK_MM) * ray->cosa);
            }
        }
        value[i] = v;
    }
    for (; i < GNP_SENSORS; i++) {
        value[i] = 0.0;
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
