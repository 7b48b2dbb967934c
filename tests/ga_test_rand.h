/*
 * ga_test_rand.h - scripted random sources for the GA's tests.
 *
 * A script is a list of expected calls with the value each returns:
 * SCRIPT_BELOW(v) answers one ga_below() call (and checks v < n),
 * SCRIPT_UNIT(x) one unit() call.  A call of the wrong kind, or beyond the
 * end of the script, fails the test: so a test also pins the order and the
 * number of decisions an operator makes.  The "constant" source answers
 * every unit() with one value (0.0: every chance happens) and below() from
 * a splitmix64 stream, for operators that make too many draws to script.
 */
#ifndef GA_TEST_RAND_H
#define GA_TEST_RAND_H

#include "gnp_test_util.h"

#include "ga/ga_rand.h"

typedef struct {
    char kind; /* 'b' below, 'u' unit */
    double value;
} script_item_t;

#define SCRIPT_BELOW(v) {'b', (double)(v)}
#define SCRIPT_UNIT(x) {'u', (x)}

typedef struct {
    ga_rand_t base;
    const script_item_t *items;
    size_t n, pos;
    /* constant mode (items == NULL) */
    double unit_value;
    test_rng_t stream;
    size_t calls;
} script_rand_t;

static uint32_t script_below(ga_rand_t *r, uint32_t n)
{
    script_rand_t *s = (script_rand_t *)r;
    s->calls++;
    if (s->items == NULL) {
        return (uint32_t)(test_rng_next(&s->stream) % n);
    }
    if (s->pos >= s->n) {
        fail_msg("script exhausted: below(%u) at call %zu", n, s->pos);
    }
    if (s->items[s->pos].kind != 'b') {
        fail_msg("script item %zu is unit(), the operator called below(%u)", s->pos, n);
    }
    if ((uint32_t)s->items[s->pos].value >= n) {
        fail_msg("script item %zu: below(%u) cannot return %u", s->pos, n,
                 (unsigned)s->items[s->pos].value);
    }
    return (uint32_t)s->items[s->pos++].value;
}

static double script_unit(ga_rand_t *r)
{
    script_rand_t *s = (script_rand_t *)r;
    s->calls++;
    if (s->items == NULL) {
        return s->unit_value;
    }
    if (s->pos >= s->n) {
        fail_msg("script exhausted: unit() at call %zu", s->pos);
    }
    if (s->items[s->pos].kind != 'u') {
        fail_msg("script item %zu is below(), the operator called unit()", s->pos);
    }
    return s->items[s->pos++].value;
}

static inline void script_init(script_rand_t *s, const script_item_t *items, size_t n)
{
    s->base.below = script_below;
    s->base.unit = script_unit;
    s->items = items;
    s->n = n;
    s->pos = 0;
    s->unit_value = 0.0;
    s->stream.s = 1;
    s->calls = 0;
}

static inline void script_constant(script_rand_t *s, double unit_value, uint64_t seed)
{
    script_init(s, NULL, 0);
    s->unit_value = unit_value;
    s->stream.s = seed;
}

#endif /* GA_TEST_RAND_H */
