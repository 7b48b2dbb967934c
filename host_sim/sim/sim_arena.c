/* sim_arena.c - the arena file parser and its geometric checks (sim_arena.h). */
#include "sim/sim_arena.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/io_file.h"
#include "io/io_name.h"

#define PI 3.14159265358979323846
#define MAX_FILE_BYTES (4u << 20)
#define MAX_TOKENS (2 * SIM_ARENA_MAX_SEGMENTS + 2)

typedef struct {
    const char *source;
    char *err;
    size_t err_len;
} ctx_t;

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static int fail(const ctx_t *c, uint32_t line, const char *fmt, ...)
{
    va_list ap;
    int n;
    if (c->err == NULL || c->err_len == 0) {
        return -1;
    }
    n = snprintf(c->err, c->err_len, "%s:%u: ", c->source, (unsigned)line);
    if (n >= 0 && (size_t)n < c->err_len) {
        va_start(ap, fmt);
        vsnprintf(c->err + n, c->err_len - (size_t)n, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* A number token: only [0-9+-.eE] (so no nan, inf or hex), all of it used
 * by strtod, finite and within the coordinate limit. */
static int parse_number(const char *tok, double *out)
{
    char *end;
    const char *p;
    double v;
    for (p = tok; *p != '\0'; p++) {
        if (strchr("0123456789+-.eE", *p) == NULL) {
            return -1;
        }
    }
    errno = 0;
    v = strtod(tok, &end);
    if (end == tok || *end != '\0' || errno == ERANGE || !isfinite(v) ||
        fabs(v) > SIM_ARENA_COORD_MAX) {
        return -1;
    }
    *out = v;
    return 0;
}

double sim_segment_nearest(const sim_segment_t *s, double x, double y, double *along)
{
    return sim_point_segment_distance(s->ax, s->ay, s->bx - s->ax, s->by - s->ay, x, y, along);
}

double sim_segment_distance(const sim_segment_t *s, double x, double y)
{
    return sim_segment_nearest(s, x, y, NULL);
}

static double orient(double ax, double ay, double bx, double by, double cx, double cy)
{
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

/* 1 when the segments cross at a point interior to both, or overlap along a
 * common line by more than a point; touching at an end point is allowed
 * (polygon corners, a wall standing against another). */
static int segments_conflict(const sim_segment_t *p, const sim_segment_t *q)
{
    double o1 = orient(p->ax, p->ay, p->bx, p->by, q->ax, q->ay);
    double o2 = orient(p->ax, p->ay, p->bx, p->by, q->bx, q->by);
    double o3 = orient(q->ax, q->ay, q->bx, q->by, p->ax, p->ay);
    double o4 = orient(q->ax, q->ay, q->bx, q->by, p->bx, p->by);
    if (((o1 < 0 && o2 > 0) || (o1 > 0 && o2 < 0)) && ((o3 < 0 && o4 > 0) || (o3 > 0 && o4 < 0))) {
        return 1;
    }
    if (o1 == 0 && o2 == 0) {
        /* Collinear: project on p's direction and compare the intervals. */
        double ex = p->bx - p->ax, ey = p->by - p->ay;
        double len2 = ex * ex + ey * ey;
        double t0 = ((q->ax - p->ax) * ex + (q->ay - p->ay) * ey) / len2;
        double t1 = ((q->bx - p->ax) * ex + (q->by - p->ay) * ey) / len2;
        double lo = t0 < t1 ? t0 : t1, hi = t0 < t1 ? t1 : t0;
        return (hi < 1.0 ? hi : 1.0) - (lo > 0.0 ? lo : 0.0) > 0.0;
    }
    return 0;
}

/* Crossing-number test against one polygon. */
static int poly_contains(const sim_arena_t *a, const sim_poly_t *poly, double x, double y)
{
    int inside = 0;
    uint32_t k;
    for (k = 0; k < poly->count; k++) {
        const sim_segment_t *s = &a->segment[poly->first + k];
        if ((s->ay > y) != (s->by > y)) {
            double xc = s->ax + (y - s->ay) * (s->bx - s->ax) / (s->by - s->ay);
            if (x < xc) {
                inside = !inside;
            }
        }
    }
    return inside;
}

int sim_arena_contains(const sim_arena_t *a, double x, double y)
{
    int in_boundary = 0;
    uint32_t k;
    for (k = 0; k < a->n_polys; k++) {
        const sim_poly_t *p = &a->poly[k];
        if (p->kind == SIM_POLY_BOUNDARY) {
            in_boundary = poly_contains(a, p, x, y);
        } else if (p->kind == SIM_POLY_OBSTACLE && poly_contains(a, p, x, y)) {
            return 0;
        }
    }
    return in_boundary;
}

const sim_start_t *sim_arena_find_start(const sim_arena_t *a, const char *name)
{
    uint32_t k;
    for (k = 0; k < a->n_starts; k++) {
        if (strcmp(a->start[k].name, name) == 0) {
            return &a->start[k];
        }
    }
    return NULL;
}

/* Split line (modified in place) into tokens at blanks; '#' ends it. */
static int tokenize(char *line, char **tok, int max)
{
    int n = 0;
    char *p = line;
    char *hash = strchr(line, '#');
    if (hash != NULL) {
        *hash = '\0';
    }
    for (;;) {
        while (*p == ' ' || *p == '\t') {
            p++;
        }
        if (*p == '\0') {
            return n;
        }
        if (n == max) {
            return -1;
        }
        tok[n++] = p;
        while (*p != '\0' && *p != ' ' && *p != '\t') {
            p++;
        }
        if (*p != '\0') {
            *p++ = '\0';
        }
    }
}

/* Append a polygon or polyline of nv vertices (v holds x y pairs) as
 * segments; `what` names the item in messages. */
static int add_poly(sim_arena_t *a, const ctx_t *c, uint32_t line, sim_poly_kind_t kind,
                    const char *what, const double *v, int nv)
{
    int closed = kind != SIM_POLY_WALL;
    int k;
    sim_poly_t *poly;
    if (a->n_polys == SIM_ARENA_MAX_POLYS) {
        return fail(c, line, "too many polygons and walls (at most %d)", SIM_ARENA_MAX_POLYS);
    }
    if ((uint32_t)(closed ? nv : nv - 1) > SIM_ARENA_MAX_SEGMENTS - a->n_segments) {
        return fail(c, line, "too many wall segments (at most %d in an arena)",
                    SIM_ARENA_MAX_SEGMENTS);
    }
    poly = &a->poly[a->n_polys++];
    poly->kind = kind;
    poly->first = a->n_segments;
    poly->count = 0;
    poly->line = line;
    for (k = 0; k < (closed ? nv : nv - 1); k++) {
        int n = (k + 1) % nv;
        sim_segment_t *s = &a->segment[a->n_segments];
        double len;
        s->ax = v[2 * (size_t)k];
        s->ay = v[2 * (size_t)k + 1];
        s->bx = v[2 * (size_t)n];
        s->by = v[2 * (size_t)n + 1];
        s->line = line;
        len = hypot(s->bx - s->ax, s->by - s->ay);
        if (!(len >= SIM_ARENA_MIN_SEGMENT_MM)) {
            return fail(c, line, "%s: segment from vertex %d to vertex %d is %.3g mm long (at least %g)",
                        what, k + 1, n + 1, len, SIM_ARENA_MIN_SEGMENT_MM);
        }
        a->n_segments++;
        poly->count++;
    }
    return 0;
}

static int parse_poly(sim_arena_t *a, const ctx_t *c, uint32_t line, sim_poly_kind_t kind,
                      char **tok, int ntok)
{
    static const char *const kind_name[] = {"boundary", "obstacle", "wall"};
    int closed = kind != SIM_POLY_WALL;
    int nv, k;
    double v[2 * SIM_ARENA_MAX_SEGMENTS + 2];
    assert(ntok <= MAX_TOKENS); /* the tokenizer's bound: v holds every coordinate */
    if ((ntok - 1) % 2 != 0) {
        return fail(c, line, "%s: odd number of coordinates (%d): expected x y pairs",
                    kind_name[kind], ntok - 1);
    }
    nv = (ntok - 1) / 2;
    if (nv < (closed ? 3 : 2)) {
        return fail(c, line, "%s: %d vertices, needs at least %d", kind_name[kind], nv,
                    closed ? 3 : 2);
    }
    /* Vertex k is coordinates 2k + 1 and 2k + 2: tok[1..ntok) in pairs. */
    for (k = 0; k < nv; k++) {
        int t;
        for (t = 2 * k + 1; t <= 2 * k + 2; t++) {
            if (parse_number(tok[t], &v[t - 1]) != 0) {
                return fail(c, line, "%s: coordinate %d '%s' is not a number in -1e6..1e6",
                            kind_name[kind], t, tok[t]);
            }
        }
    }
    return add_poly(a, c, line, kind, kind_name[kind], v, nv);
}

/* circle x y r [n]: an obstacle, the regular n-gon inscribed in the circle
 * (sim_arena.h), vertex k at angle 2 pi k / n. */
static int parse_circle(sim_arena_t *a, const ctx_t *c, uint32_t line, char **tok, int ntok)
{
    double x, y, r, nd = SIM_ARENA_CIRCLE_SEGMENTS;
    double v[2 * SIM_ARENA_CIRCLE_MAX_SEGMENTS];
    double side;
    int n, k;
    if (ntok != 4 && ntok != 5) {
        return fail(c, line, "circle: expected 'circle x y r [n]', got %d fields", ntok - 1);
    }
    if (parse_number(tok[1], &x) != 0 || parse_number(tok[2], &y) != 0) {
        return fail(c, line, "circle: centre x and y must be numbers in -1e6..1e6");
    }
    if (parse_number(tok[3], &r) != 0 || !(r > 0.0)) {
        return fail(c, line, "circle: radius '%s' is not a number above 0", tok[3]);
    }
    if (ntok == 5 && (parse_number(tok[4], &nd) != 0 || nd != floor(nd) ||
                      nd < SIM_ARENA_CIRCLE_MIN_SEGMENTS || nd > SIM_ARENA_CIRCLE_MAX_SEGMENTS)) {
        return fail(c, line, "circle: segment count '%s' is not a whole number in %d..%d", tok[4],
                    SIM_ARENA_CIRCLE_MIN_SEGMENTS, SIM_ARENA_CIRCLE_MAX_SEGMENTS);
    }
    n = (int)nd;
    if (fabs(x) + r > SIM_ARENA_COORD_MAX || fabs(y) + r > SIM_ARENA_COORD_MAX) {
        return fail(c, line, "circle: reaches beyond the coordinate limit of -1e6..1e6");
    }
    side = 2.0 * r * sin(PI / n);
    if (!(side >= SIM_ARENA_MIN_SEGMENT_MM)) {
        return fail(c, line, "circle: radius %g mm with %d segments gives sides of %.3g mm (at least %g)",
                    r, n, side, SIM_ARENA_MIN_SEGMENT_MM);
    }
    for (k = 0; k < n; k++) {
        double t = 2.0 * PI * k / n;
        v[2 * (size_t)k] = x + r * cos(t);
        v[2 * (size_t)k + 1] = y + r * sin(t);
    }
    return add_poly(a, c, line, SIM_POLY_OBSTACLE, "circle", v, n);
}

static int parse_start(sim_arena_t *a, const ctx_t *c, uint32_t line, char **tok, int ntok)
{
    sim_start_t *s;
    double x, y, h;
    if (ntok != 5) {
        return fail(c, line, "start: expected 'start NAME x y heading_deg', got %d fields", ntok - 1);
    }
    if (io_name_problem(tok[1], SIM_ARENA_NAME_MAX, 1) != NULL) {
        return fail(c, line, "start: bad name '%s' (1..%d of " IO_NAME_CHARS ")", tok[1],
                    SIM_ARENA_NAME_MAX - 1);
    }
    if (sim_arena_find_start(a, tok[1]) != NULL) {
        return fail(c, line, "start: name '%s' already used on line %u", tok[1],
                    (unsigned)sim_arena_find_start(a, tok[1])->line);
    }
    if (parse_number(tok[2], &x) != 0 || parse_number(tok[3], &y) != 0) {
        return fail(c, line, "start '%s': x and y must be numbers in -1e6..1e6", tok[1]);
    }
    if (parse_number(tok[4], &h) != 0) {
        return fail(c, line, "start '%s': heading '%s' is not a number", tok[1], tok[4]);
    }
    if (a->n_starts == SIM_ARENA_MAX_STARTS) {
        return fail(c, line, "too many start poses (at most %d)", SIM_ARENA_MAX_STARTS);
    }
    s = &a->start[a->n_starts++];
    memcpy(s->name, tok[1], strlen(tok[1]) + 1);
    s->pose.x = x;
    s->pose.y = y;
    s->pose.heading = sim_wrap_angle(h * PI / 180.0);
    s->line = line;
    return 0;
}

static int parse_line(sim_arena_t *a, const ctx_t *c, uint32_t line, char *text, int *seen_format)
{
    char *tok[MAX_TOKENS];
    int ntok = tokenize(text, tok, MAX_TOKENS);
    if (ntok < 0) {
        return fail(c, line, "too many fields (at most %d)", MAX_TOKENS);
    }
    if (ntok == 0) {
        return 0;
    }
    if (!*seen_format) {
        if (strcmp(tok[0], "gnp-arena") != 0) {
            return fail(c, line, "expected 'gnp-arena %d' first, got '%s'", SIM_ARENA_FORMAT_VERSION,
                        tok[0]);
        }
        if (ntok != 2 || strcmp(tok[1], "1") != 0) {
            return fail(c, line, "unsupported format: this build reads 'gnp-arena %d'",
                        SIM_ARENA_FORMAT_VERSION);
        }
        *seen_format = 1;
        return 0;
    }
    if (strcmp(tok[0], "name") == 0) {
        if (ntok != 2 || io_name_problem(tok[1], SIM_ARENA_NAME_MAX, 1) != NULL) {
            return fail(c, line, "name: expected one name of 1..%d of " IO_NAME_CHARS,
                        SIM_ARENA_NAME_MAX - 1);
        }
        if (a->name[0] != '\0') {
            return fail(c, line, "name given twice");
        }
        memcpy(a->name, tok[1], strlen(tok[1]) + 1);
        return 0;
    }
    if (strcmp(tok[0], "boundary") == 0) {
        uint32_t k;
        for (k = 0; k < a->n_polys; k++) {
            if (a->poly[k].kind == SIM_POLY_BOUNDARY) {
                return fail(c, line, "second boundary (the first is on line %u)",
                            (unsigned)a->poly[k].line);
            }
        }
        return parse_poly(a, c, line, SIM_POLY_BOUNDARY, tok, ntok);
    }
    if (strcmp(tok[0], "obstacle") == 0) {
        return parse_poly(a, c, line, SIM_POLY_OBSTACLE, tok, ntok);
    }
    if (strcmp(tok[0], "wall") == 0) {
        return parse_poly(a, c, line, SIM_POLY_WALL, tok, ntok);
    }
    if (strcmp(tok[0], "circle") == 0) {
        return parse_circle(a, c, line, tok, ntok);
    }
    if (strcmp(tok[0], "start") == 0) {
        return parse_start(a, c, line, tok, ntok);
    }
    if (strcmp(tok[0], "gnp-arena") == 0) {
        return fail(c, line, "'gnp-arena' given twice");
    }
    return fail(c, line, "unknown item '%s' (expected name, boundary, obstacle, circle, wall or start)",
                tok[0]);
}

/* Every obstacle, circle and wall lies inside the boundary.  Segments do
 * not cross (checked before), so each item is wholly inside or wholly
 * outside, touching aside; a segment's midpoint decides unless it lies on
 * the boundary itself. */
static int check_inside_boundary(const sim_arena_t *a, const ctx_t *c)
{
    const sim_poly_t *boundary = NULL;
    uint32_t i, j, k;
    for (k = 0; k < a->n_polys; k++) {
        if (a->poly[k].kind == SIM_POLY_BOUNDARY) {
            boundary = &a->poly[k];
        }
    }
    for (k = 0; k < a->n_polys; k++) {
        const sim_poly_t *p = &a->poly[k];
        if (p == boundary) {
            continue;
        }
        for (i = p->first; i < p->first + p->count; i++) {
            const sim_segment_t *s = &a->segment[i];
            double mx = 0.5 * (s->ax + s->bx), my = 0.5 * (s->ay + s->by);
            double d = INFINITY;
            for (j = boundary->first; j < boundary->first + boundary->count; j++) {
                d = fmin(d, sim_segment_distance(&a->segment[j], mx, my));
            }
            if (d > 1e-6 && !poly_contains(a, boundary, mx, my)) {
                return fail(c, p->line, "%s lies outside the boundary of line %u",
                            p->kind == SIM_POLY_WALL ? "wall" : "obstacle or circle",
                            (unsigned)boundary->line);
            }
        }
    }
    return 0;
}

/* Whole-arena checks, once every line is read. */
static int check_arena(sim_arena_t *a, const ctx_t *c, uint32_t last_line)
{
    uint32_t i, j, k;
    int have_boundary = 0;
    for (k = 0; k < a->n_polys; k++) {
        have_boundary |= a->poly[k].kind == SIM_POLY_BOUNDARY;
    }
    if (!have_boundary) {
        return fail(c, last_line, "end of file: no boundary");
    }
    if (a->n_starts == 0) {
        return fail(c, last_line, "end of file: no start pose");
    }
    for (i = 0; i < a->n_segments; i++) {
        for (j = i + 1; j < a->n_segments; j++) {
            if (segments_conflict(&a->segment[i], &a->segment[j])) {
                const sim_segment_t *s = &a->segment[j];
                return fail(c, s->line,
                            "segment (%g, %g)-(%g, %g) crosses or overlaps a segment of line %u",
                            s->ax, s->ay, s->bx, s->by, (unsigned)a->segment[i].line);
            }
        }
    }
    if (check_inside_boundary(a, c) != 0) {
        return -1;
    }
    for (k = 0; k < a->n_starts; k++) {
        const sim_start_t *s = &a->start[k];
        if (!sim_arena_contains(a, s->pose.x, s->pose.y)) {
            return fail(c, s->line, "start '%s' (%g, %g) is outside the boundary or inside an obstacle",
                        s->name, s->pose.x, s->pose.y);
        }
        for (i = 0; i < a->n_segments; i++) {
            double d = sim_segment_distance(&a->segment[i], s->pose.x, s->pose.y);
            if (d < SIM_ROBOT_RADIUS_MM) {
                return fail(c, s->line,
                            "start '%s': the robot (radius %g mm) would overlap the wall of line %u "
                            "(%.1f mm from its centre)",
                            s->name, SIM_ROBOT_RADIUS_MM, (unsigned)a->segment[i].line, d);
            }
        }
    }
    a->min_x = a->max_x = a->segment[0].ax;
    a->min_y = a->max_y = a->segment[0].ay;
    for (i = 0; i < a->n_segments; i++) {
        const sim_segment_t *s = &a->segment[i];
        a->min_x = fmin(a->min_x, fmin(s->ax, s->bx));
        a->max_x = fmax(a->max_x, fmax(s->ax, s->bx));
        a->min_y = fmin(a->min_y, fmin(s->ay, s->by));
        a->max_y = fmax(a->max_y, fmax(s->ay, s->by));
    }
    /* The simulator's collision grid covers the bounding box: a bounded
     * extent keeps a world's set-up small (a 1 km arena would need gigabytes). */
    if (a->max_x - a->min_x > SIM_ARENA_EXTENT_MAX_MM || a->max_y - a->min_y > SIM_ARENA_EXTENT_MAX_MM) {
        return fail(c, last_line, "end of file: the walls span %g x %g mm; at most %g mm each way",
                    a->max_x - a->min_x, a->max_y - a->min_y, SIM_ARENA_EXTENT_MAX_MM);
    }
    return 0;
}

static int parse_text(sim_arena_t *a, const char *text, size_t len, const ctx_t *c)
{
    char buf[SIM_ARENA_LINE_MAX + 1];
    size_t pos = 0;
    uint32_t line = 0;
    int seen_format = 0;
    while (pos < len) {
        size_t end = pos;
        size_t n;
        line++;
        while (end < len && text[end] != '\n') {
            if (text[end] == '\0') {
                return fail(c, line, "NUL byte: not a text file");
            }
            end++;
        }
        n = end - pos;
        if (n > 0 && text[end - 1] == '\r') {
            n--;
        }
        if (n > SIM_ARENA_LINE_MAX) {
            return fail(c, line, "line longer than %d bytes", SIM_ARENA_LINE_MAX);
        }
        memcpy(buf, text + pos, n);
        buf[n] = '\0';
        if (parse_line(a, c, line, buf, &seen_format) != 0) {
            return -1;
        }
        pos = end + 1;
    }
    if (!seen_format) {
        return fail(c, line, "empty: expected 'gnp-arena %d'", SIM_ARENA_FORMAT_VERSION);
    }
    return check_arena(a, c, line);
}

int sim_arena_parse(sim_arena_t *arena, const char *text, size_t len, const char *source, char *err,
                    size_t err_len)
{
    ctx_t c;
    c.source = source;
    c.err = err;
    c.err_len = err_len;
    memset(arena, 0, sizeof *arena);
    if (parse_text(arena, text, len, &c) != 0) {
        memset(arena, 0, sizeof *arena);
        return -1;
    }
    return 0;
}

int sim_arena_load(sim_arena_t *arena, const char *path, char *err, size_t err_len)
{
    char *text;
    size_t len;
    int rc;
    memset(arena, 0, sizeof *arena);
    if (io_file_read(path, MAX_FILE_BYTES, &text, &len, err, err_len) != 0) {
        return -1;
    }
    rc = sim_arena_parse(arena, text, len, path, err, err_len);
    free(text);
    return rc;
}
