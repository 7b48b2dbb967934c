/* cli_parse.c - see cli_parse.h. */
#include "cli/cli_parse.h"

#include <assert.h>
#include <getopt.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cli_help.h"

/* Options of one command: its own, -h, -V and its aliases. */
#define MAX_ENTRIES 80

typedef struct {
    cli_flag_t flag;
    const cli_alias_t *alias; /* NULL: the flag's own spelling */
    int has_arg;
} entry_t;

typedef struct {
    entry_t entry[MAX_ENTRIES];
    struct option longopts[MAX_ENTRIES + 1]; /* val: 256 + the entry's index */
    char shortopts[2 * MAX_ENTRIES + 2];
    int by_char[128]; /* entry of a short option, -1 none */
    int n, n_long;
} table_t;

static const cli_alias_t *alias_of_short(const cli_spec_t *spec, char c)
{
    const cli_alias_t *a;
    for (a = spec->aliases; a != NULL && a->spelling != NULL; a++) {
        if (a->spelling[1] == c && a->spelling[2] == '\0') {
            return a;
        }
    }
    return NULL;
}

int cli_spec_short_shown(const cli_spec_t *spec, cli_flag_t flag)
{
    char c = cli_flag_info(flag)->short_name;
    return c != 0 && alias_of_short(spec, c) == NULL;
}

/* Entry t->n, for a short option: the letter c (its spelling "-c"). */
static void add_short(table_t *t, cli_flag_t flag, const cli_alias_t *alias, char letter, int has_arg)
{
    entry_t *e = &t->entry[t->n];
    size_t len = strlen(t->shortopts);
    unsigned char c = (unsigned char)letter;
    assert(t->n < MAX_ENTRIES);
    assert(c < 128 && t->by_char[c] < 0); /* one meaning per letter */
    e->flag = flag;
    e->alias = alias;
    e->has_arg = has_arg;
    t->shortopts[len] = (char)c;
    if (has_arg) {
        t->shortopts[len + 1] = ':';
    }
    t->by_char[c] = t->n;
    t->n++;
}

/* Entry t->n, for a spelling "--name" (kept: getopt_long reads it later)
 * or "-c". */
static void add(table_t *t, cli_flag_t flag, const cli_alias_t *alias, const char *spelling, int has_arg)
{
    entry_t *e = &t->entry[t->n];
    struct option *o = &t->longopts[t->n_long];
    int k;
    if (spelling[1] != '-') {
        add_short(t, flag, alias, spelling[1], has_arg);
        return;
    }
    assert(t->n < MAX_ENTRIES);
    e->flag = flag;
    e->alias = alias;
    e->has_arg = has_arg;
    for (k = 0; k < t->n_long; k++) {
        assert(strcmp(t->longopts[k].name, spelling + 2) != 0); /* one meaning per spelling */
    }
    t->n_long++;
    o->name = spelling + 2;
    o->has_arg = has_arg ? required_argument : no_argument;
    o->flag = NULL;
    o->val = 256 + t->n;
    t->n++;
}

static void add_flag(table_t *t, const cli_spec_t *spec, cli_flag_t flag)
{
    const cli_flag_info_t *f = cli_flag_info(flag);
    add(t, flag, NULL, f->long_name, f->arg != NULL);
    if (cli_spec_short_shown(spec, flag)) {
        add_short(t, flag, NULL, f->short_name, f->arg != NULL);
    }
}

static void build(table_t *t, const cli_spec_t *spec)
{
    const cli_option_t *o;
    const cli_alias_t *a;
    memset(t, 0, sizeof *t);
    memset(t->by_char, -1, sizeof t->by_char);
    t->shortopts[0] = ':'; /* a missing value returns ':', not '?' */
    for (o = spec->options; o->flag != CLI_F_COUNT; o++) {
        add_flag(t, spec, o->flag);
    }
    add_flag(t, spec, CLI_F_HELP);
    add_flag(t, spec, CLI_F_VERSION);
    for (a = spec->aliases; a != NULL && a->spelling != NULL; a++) {
        add(t, a->flag, a, a->spelling, a->arg != NULL || cli_flag_info(a->flag)->arg != NULL);
    }
}

/* The entry getopt_long returned c for (or reported in optopt), or NULL. */
static const entry_t *entry_of(const table_t *t, int c)
{
    if (c >= 256 && c < 256 + t->n) {
        return &t->entry[c - 256];
    }
    if (c > 0 && c < 128 && t->by_char[c] >= 0) {
        return &t->entry[t->by_char[c]];
    }
    return NULL;
}

static void deprecated(const cli_spec_t *spec, const entry_t *e)
{
    const char *now = e->alias->instead != NULL ? e->alias->instead : cli_flag_name(e->flag);
    cli_flag_t later = cli_flag_by_spelling(e->alias->spelling);
    if (later != CLI_F_COUNT && later != e->flag) {
        fprintf(stderr,
                "gnp %s: %s for %s is an old spelling, kept until gnp %s, when %s becomes %s as in the "
                "other commands: write %s\n",
                spec->name, e->alias->spelling, cli_flag_name(e->flag), CLI_ALIASES_UNTIL, e->alias->spelling,
                cli_flag_name(later), now);
    } else {
        fprintf(stderr, "gnp %s: %s is an old spelling, kept until gnp %s: write %s\n", spec->name,
                e->alias->spelling, CLI_ALIASES_UNTIL, now);
    }
}

/* Whether long option k (not an old spelling) begins with the len
 * characters of name. */
static int prefix_of(const table_t *t, int k, const char *name, size_t len)
{
    return t->entry[t->longopts[k].val - 256].alias == NULL && strncmp(t->longopts[k].name, name, len) == 0;
}

/* getopt_long's '?': an unknown flag, an abbreviation of several, or a
 * value given to a flag that takes none. */
static int unknown(const cli_spec_t *spec, const table_t *t, const char *text)
{
    const entry_t *e = entry_of(t, optopt);
    char name[64];
    size_t len;
    int k, matches = 0;
    if (e != NULL) {
        fprintf(stderr, "gnp %s: %s takes no value\n", spec->name, cli_flag_name(e->flag));
        return CLI_BAD_INPUT;
    }
    if (optopt != 0) {
        fprintf(stderr, "gnp %s: unknown option '-%c' (gnp %s --help lists the options)\n", spec->name, optopt,
                spec->name);
        return CLI_BAD_INPUT;
    }
    /* A long option, "--name" or "--name=value": the name. */
    len = strcspn(text, "=");
    snprintf(name, sizeof name, "%.*s", (int)(len < sizeof name ? len : sizeof name - 1), text);
    len = strlen(name);
    for (k = 0; len > 2 && k < t->n_long; k++) {
        matches += prefix_of(t, k, name + 2, len - 2);
    }
    if (matches > 1) {
        int shown = 0;
        fprintf(stderr, "gnp %s: '%s' is ambiguous: it could be", spec->name, name);
        for (k = 0; k < t->n_long; k++) {
            if (prefix_of(t, k, name + 2, len - 2)) {
                shown++;
                fprintf(stderr, "%s --%s", shown == 1 ? "" : shown == matches ? " or" : ",", t->longopts[k].name);
            }
        }
        fputc('\n', stderr);
    } else {
        fprintf(stderr, "gnp %s: unknown option '%s' (gnp %s --help lists the options)\n", spec->name, name,
                spec->name);
    }
    return CLI_BAD_INPUT;
}

static int operands(const cli_spec_t *spec, int argc, char **argv, int first)
{
    int n = argc - first;
    if (spec->max_operands == 0 && n > 0) {
        fprintf(stderr, "gnp %s: unexpected argument '%s'\n", spec->name, argv[first]);
        return CLI_BAD_INPUT;
    }
    if (n < spec->min_operands || (spec->max_operands >= 0 && n > spec->max_operands)) {
        if (n == 0) {
            fprintf(stderr, "gnp %s: no %s given (gnp %s --help)\n", spec->name, spec->operand, spec->name);
        } else if (spec->min_operands == spec->max_operands) {
            fprintf(stderr, "gnp %s: expected %d %s, got %d\n", spec->name, spec->min_operands, spec->operand, n);
        } else {
            fprintf(stderr, "gnp %s: expected at least %d %s, got %d\n", spec->name, spec->min_operands,
                    spec->operand, n);
        }
        return CLI_BAD_INPUT;
    }
    return CLI_CONTINUE;
}

int cli_parse(const cli_spec_t *spec, int argc, char **argv, cli_flag_fn fn, void *ctx, int *first_operand)
{
    table_t t;
    int c;
    build(&t, spec);
    opterr = 0;
    optind = 0; /* glibc: start afresh, permutation state included */
    while ((c = getopt_long(argc, argv, t.shortopts, t.longopts, NULL)) != -1) {
        const entry_t *e = entry_of(&t, c);
        if (c == '?') {
            return unknown(spec, &t, argv[optind - 1]);
        }
        if (c == ':') {
            e = entry_of(&t, optopt);
            fprintf(stderr, "gnp %s: %s needs a value (%s)\n", spec->name,
                    e != NULL ? cli_flag_name(e->flag) : argv[optind - 1],
                    e == NULL ? "?" : e->alias != NULL && e->alias->arg != NULL ? e->alias->arg
                                                                              : cli_flag_info(e->flag)->arg);
            return CLI_BAD_INPUT;
        }
        assert(e != NULL);
        if (e->alias != NULL) {
            deprecated(spec, e);
        }
        if (e->flag == CLI_F_HELP) {
            cli_help_print(spec, stdout);
            return CLI_OK;
        }
        if (e->flag == CLI_F_VERSION) {
            cli_help_version(stdout);
            return CLI_OK;
        }
        /* No flag takes an empty value: -o '' is a slip in a script (an
         * unset variable), not a file name; say so before any work. */
        if (e->has_arg && optarg[0] == '\0') {
            fprintf(stderr, "gnp %s: %s: an empty value (%s)\n", spec->name, cli_flag_name(e->flag),
                    e->alias != NULL && e->alias->arg != NULL ? e->alias->arg : cli_flag_info(e->flag)->arg);
            return CLI_BAD_INPUT;
        }
        if (fn(ctx, e->flag, e->has_arg ? optarg : NULL) != 0) {
            return CLI_BAD_INPUT;
        }
    }
    *first_operand = optind;
    return operands(spec, argc, argv, optind);
}
