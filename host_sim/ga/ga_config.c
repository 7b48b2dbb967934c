/* ga_config.c - the settings table and what walks it (see ga_config.h). */
#include "ga/ga_config.h"
#include "io/io_file.h"
#include "io/io_name.h"
#include "sim/sim_episode.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>
#include <ini.h>

typedef enum { T_U32, T_U64, T_REAL, T_BOOL, T_ENUM, T_STRING } setting_type_t;

typedef struct {
    const char *section;
    const char *key;
    setting_type_t type;
    size_t offset;
    size_t size;       /* T_STRING: buffer size */
    double min, max;   /* T_U32, T_U64 (up to 2^53), T_REAL: inclusive range */
    const char *const *names; /* T_ENUM: value k is names[k]; NULL-terminated */
    const char *help;
} setting_t;

static const char *const q_inherit_names[] = {"lamarckian", "reset", NULL};
static const char *const init_function_names[] = {"per_node", "random", NULL};

/* Enum settings are stored through an int pointer. */
_Static_assert(sizeof(ga_q_inherit_t) == sizeof(int) && sizeof(ga_init_function_t) == sizeof(int) &&
                   sizeof(sim_method_t) == sizeof(int) && sizeof(sim_signal_t) == sizeof(int) &&
                   sizeof(sim_ir_model_t) == sizeof(int) && sizeof(sim_score_t) == sizeof(int),
               "enum settings must be int-sized");

#define OFF(field) offsetof(ga_config_t, field), sizeof(((ga_config_t *)0)->field)

/* ORDER SETTING: the order in which the effective configuration is written. */
static const setting_t settings[] = {
    {"run", "seed", T_U64, OFF(seed), 0, 9007199254740992.0, NULL,
     "run seed; every random draw of the run derives from it"},
    {"run", "generations", T_U32, OFF(generations), 1, 1e7, NULL,
     "generations to evaluate (the paper does not state its number)"},
    {"run", "checkpoint_every", T_U32, OFF(checkpoint_every), 1, 1e7, NULL,
     "write a checkpoint after every this many generations (and after the last)"},
    {"run", "name", T_STRING, OFF(name), 0, 0, NULL,
     "name of the best genome (metadata, exported header's GNP_EXPORTED_NAME)"},
    {"run", "case", T_STRING, OFF(case_name), 0, 0, NULL,
     "the paper's case this run follows, A or B (metadata only)"},
    {"network", "judgment_nodes", T_U32, OFF(judgment_nodes), 1, GNP_MAX_NODES - 2, NULL,
     "fuzzy judgment nodes (paper: 40, 5 per sensor)"},
    {"network", "processing_nodes", T_U32, OFF(processing_nodes), 1, GNP_MAX_NODES - 2, NULL,
     "processing nodes (paper: 20, 10 per wheel)"},
    {"network", "subnodes", T_U32, OFF(subnodes), 1, 16, NULL,
     "sub nodes per node, m (paper: 2; must equal the build's GNP_SUBNODES)"},
    {"network", "connections", T_U32, OFF(connections), 1, 16, NULL,
     "connections per branch, w (paper: 2; must equal the build's GNP_CONNECTIONS)"},
    {"ga", "population", T_U32, OFF(population), 2, 100000, NULL, "individuals (paper: 300)"},
    {"ga", "elite", T_U32, OFF(elite), 0, 100000, NULL,
     "elite count for the paper's population (paper: 1); scaled for another population"},
    {"ga", "crossover", T_U32, OFF(crossover), 0, 100000, NULL,
     "offspring by crossover (paper: 120); scaled for another population"},
    {"ga", "mutation", T_U32, OFF(mutation), 0, 100000, NULL,
     "offspring by mutation (paper: 179); scaled for another population"},
    {"ga", "tournament", T_U32, OFF(tournament), 1, 100000, NULL,
     "tournament size (paper: 7); drawn with replacement, so it may exceed the population"},
    {"ga", "pc", T_REAL, OFF(pc), 0, 1, NULL,
     "crossover: probability that each node is exchanged (paper: 0.1)"},
    {"ga", "pm", T_REAL, OFF(pm), 0, 1, NULL,
     "mutation: probability that each connection, function, parameter changes (paper: 0.01)"},
    {"ga", "q_inherit", T_ENUM, OFF(q_inherit), 0, 0, q_inherit_names,
     "lamarckian: offspring inherit the Q values learned in the parent's trial; reset: Q = 0"},
    {"ga", "init_function", T_ENUM, OFF(init_function), 0, 0, init_function_names,
     "per_node: both sub nodes get the node's function (5 nodes per sensor, 10 per wheel); "
     "random: each sub node draws one"},
    {"ga", "mutate_function", T_BOOL, OFF(mutate_function), 0, 0, NULL,
     "may mutation change a sub node's function ID (within its node kind)"},
    {"ga", "elite_reeval", T_BOOL, OFF(elite_reeval), 0, 0, NULL,
     "re-evaluate the elite every generation with a fresh seed, its fitness the mean of its "
     "trials so far (paper: no, the elite keeps its first fitness)"},
    {"ga", "validate", T_U32, OFF(validate), 0, 100000, NULL,
     "at the end, save as the run's best one of this many fittest of the last generation, "
     "judged from every start of the arena by ga.validate_* (0: off, as the paper)"},
    {"ga", "validate_steps", T_U32, OFF(validate_steps), 0, 10000000, NULL,
     "robot steps of each validation episode (0: episode.steps; the implementation phase "
     "runs 3000)"},
    {"ga", "validate_trials", T_U32, OFF(validate_trials), 1, 1000, NULL,
     "validation episodes per start, each with its own seed; a candidate's score is the mean "
     "of all"},
    {"ga", "validate_contact", T_REAL, OFF(validate_contact), 0, 1, NULL,
     "a candidate qualifies when its share of steps in wall contact is at most this from every "
     "start: the best mean among those qualifying, else the least contact (1: no limit)"},
    {"learning", "method", T_ENUM, OFF(method), 0, 0, sim_method_names,
     "tsrl: two-stage Sarsa; rl: sub nodes only (GNP-RL); gnp: no learning"},
    {"learning", "epsilon", T_REAL, OFF(epsilon), 0, 1, NULL,
     "exploration probability (case A: 0.01, case B: 0.15)"},
    {"learning", "alpha", T_REAL, OFF(alpha), 0, 1, NULL,
     "learning rate (case A: 0.10, case B: 0.70)"},
    {"learning", "gamma", T_REAL, OFF(gamma), 0, 1, NULL, "discount rate (paper: 0.9)"},
    {"learning", "signal", T_ENUM, OFF(signal), 0, 0, sim_signal_names,
     "what the agent learns from: noisy (eq. 7 on its noisy readings, on board), clean (C from "
     "the noise-free values) or median3 (C on each sensor's median of 3 readings, on board)"},
    {"episode", "steps", T_U32, OFF(steps), 1, 10000000, NULL,
     "robot steps of 100 ms per trial (paper: 1000)"},
    {"episode", "trials", T_U32, OFF(trials), 1, 1000, NULL,
     "trials per evaluation, each from the individual's own Q values; fitness = their mean "
     "(paper: 1)"},
    {"episode", "sensor_noise", T_REAL, OFF(sensor_noise), 0, 1023, NULL,
     "sigma of the Gaussian noise added to each IR value (paper: 50)"},
    {"episode", "ir_model", T_ENUM, OFF(ir_model), 0, 0, sim_ir_model_names,
     "IR response to a wall: khepera1 (fades out by 50 mm) or khepera2 (the first model's, "
     "100 mm); docs/simulator.md"},
    {"episode", "score", T_ENUM, OFF(score), 0, 0, sim_score_names,
     "what the fitness's C comes from: clean (noise-free values: where the robot is) or noisy "
     "(the first model's)"},
    {"episode", "arena", T_STRING, OFF(arena), 0, 0, NULL, "training arena file"},
    {"episode", "start", T_STRING, OFF(start), 0, 0, NULL,
     "start pose: a name from the arena, first (its first), or random (one per trial, from "
     "the trial's seed)"},
    {"implementation", "epsilon", T_REAL, OFF(impl_epsilon), 0, 1, NULL,
     "implementation phase epsilon (paper: 0.01; not used by training)"},
    {"implementation", "alpha", T_REAL, OFF(impl_alpha), 0, 1, NULL,
     "implementation phase alpha (paper: 0.10; not used by training)"},
    {"implementation", "steps", T_U32, OFF(impl_steps), 1, 10000000, NULL,
     "implementation phase steps (paper: 3000; not used by training)"},
};

#define N_SETTINGS (sizeof settings / sizeof settings[0])
_Static_assert(N_SETTINGS <= GA_CONFIG_MAX_SETTINGS, "raise GA_CONFIG_MAX_SETTINGS");

/* The [derived] section: computed from the settings, written after them,
 * and on reading compared with what the settings give. */
static const char *const derived_keys[] = {
    "nodes", "elite", "crossover", "mutation", "epsilon_p15", "alpha_p15", "gamma_p15",
    "learning", "fixed_stages", "subnodes_build", "connections_build", "max_nodes_build",
};
#define N_DERIVED (sizeof derived_keys / sizeof derived_keys[0])
#define DERIVED_LEN 24

static void derived_values(const ga_config_t *cfg, char out[N_DERIVED][DERIVED_LEN])
{
    ga_counts_t c = ga_config_counts(cfg);
    gnp_learning_t l = ga_config_learning(cfg);
    const unsigned v[N_DERIVED] = {
        ga_config_nodes(cfg), c.elite, c.crossover, c.mutation, l.epsilon, l.alpha, l.gamma,
        l.learning ? 1u : 0u, l.fixed_stages, GNP_SUBNODES, GNP_CONNECTIONS, GNP_MAX_NODES,
    };
    size_t k;
    for (k = 0; k < N_DERIVED; k++) {
        if (strcmp(derived_keys[k], "learning") == 0) {
            snprintf(out[k], DERIVED_LEN, "%s", v[k] ? "true" : "false");
        } else {
            snprintf(out[k], DERIVED_LEN, "%u", v[k]);
        }
    }
}

void ga_config_default(ga_config_t *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->seed = 1;
    cfg->generations = 100;
    cfg->checkpoint_every = 10;
    snprintf(cfg->name, sizeof cfg->name, "%s", "case_a");
    snprintf(cfg->case_name, sizeof cfg->case_name, "%s", "A");
    cfg->judgment_nodes = 40;
    cfg->processing_nodes = 20;
    cfg->subnodes = GNP_SUBNODES;
    cfg->connections = GNP_CONNECTIONS;
    cfg->population = 300;
    cfg->elite = 1;
    cfg->crossover = 120;
    cfg->mutation = 179;
    cfg->tournament = 7;
    cfg->pc = 0.1;
    cfg->pm = 0.01;
    cfg->q_inherit = GA_Q_LAMARCKIAN;
    cfg->init_function = GA_INIT_PER_NODE;
    cfg->mutate_function = true;
    cfg->elite_reeval = false;
    cfg->validate = 0;
    cfg->validate_steps = 0;
    cfg->validate_trials = 1;
    cfg->validate_contact = 1.0;
    cfg->method = SIM_METHOD_TSRL;
    cfg->epsilon = 0.01;
    cfg->alpha = 0.10;
    cfg->gamma = 0.9;
    cfg->steps = 1000;
    cfg->trials = 1;
    cfg->sensor_noise = 50.0;
    cfg->ir_model = SIM_IR_DEFAULT;
    cfg->score = SIM_SCORE_CLEAN;
    cfg->signal = SIM_SIGNAL_NOISY;
    snprintf(cfg->arena, sizeof cfg->arena, "%s", GA_DEFAULT_ARENA);
    snprintf(cfg->start, sizeof cfg->start, "%s", "first");
    cfg->impl_epsilon = 0.01;
    cfg->impl_alpha = 0.10;
    cfg->impl_steps = 3000;
}

static const setting_t *find_setting(const char *section, const char *key)
{
    size_t k;
    for (k = 0; k < N_SETTINGS; k++) {
        if (strcmp(settings[k].section, section) == 0 && strcmp(settings[k].key, key) == 0) {
            return &settings[k];
        }
    }
    return NULL;
}

static bool section_known(const char *section)
{
    size_t k;
    for (k = 0; k < N_SETTINGS; k++) {
        if (strcmp(settings[k].section, section) == 0) {
            return true;
        }
    }
    return false;
}

/* Parse value into the setting; on error write the reason (no location). */
static int apply(ga_config_t *cfg, const setting_t *s, const char *value, char *why, size_t len)
{
    char *p = (char *)cfg + s->offset;
    char *end = NULL;
    size_t k;
    switch (s->type) {
    case T_U32:
    case T_U64: {
        unsigned long long v;
        if (*value == '\0' || *value == '-' || *value == '+') {
            io_set_err(why, len, "'%s' is not a non-negative integer", value);
            return -1;
        }
        errno = 0;
        v = strtoull(value, &end, 10);
        if (errno != 0 || *end != '\0') {
            io_set_err(why, len, "'%s' is not a non-negative integer", value);
            return -1;
        }
        if ((double)v < s->min || (double)v > s->max) {
            io_set_err(why, len, "%s is outside %.0f..%.0f", value, s->min, s->max);
            return -1;
        }
        if (s->type == T_U32) {
            *(uint32_t *)(void *)p = (uint32_t)v;
        } else {
            *(uint64_t *)(void *)p = (uint64_t)v;
        }
        return 0;
    }
    case T_REAL: {
        double v;
        errno = 0;
        v = strtod(value, &end);
        if (*value == '\0' || errno != 0 || *end != '\0' || !isfinite(v)) {
            io_set_err(why, len, "'%s' is not a number", value);
            return -1;
        }
        if (v < s->min || v > s->max) {
            io_set_err(why, len, "%s is outside %g..%g", value, s->min, s->max);
            return -1;
        }
        *(double *)(void *)p = v;
        return 0;
    }
    case T_BOOL:
        if (strcmp(value, "true") == 0 || strcmp(value, "1") == 0 || strcmp(value, "yes") == 0) {
            *(bool *)(void *)p = true;
            return 0;
        }
        if (strcmp(value, "false") == 0 || strcmp(value, "0") == 0 || strcmp(value, "no") == 0) {
            *(bool *)(void *)p = false;
            return 0;
        }
        io_set_err(why, len, "'%s' is not true or false", value);
        return -1;
    case T_ENUM:
        for (k = 0; s->names[k] != NULL; k++) {
            if (strcmp(value, s->names[k]) == 0) {
                /* Every enum setting is stored as its C enum, int-sized. */
                *(int *)(void *)p = (int)k;
                return 0;
            }
        }
        {
            char choices[128] = "";
            for (k = 0; s->names[k] != NULL; k++) {
                strncat(choices, k ? ", " : "", sizeof choices - strlen(choices) - 1);
                strncat(choices, s->names[k], sizeof choices - strlen(choices) - 1);
            }
            io_set_err(why, len, "'%s' is not one of %s", value, choices);
        }
        return -1;
    case T_STRING:
        if (strlen(value) >= s->size) {
            io_set_err(why, len, "longer than %zu characters", s->size - 1);
            return -1;
        }
        memcpy(p, value, strlen(value) + 1);
        return 0;
    }
    io_set_err(why, len, "unknown setting type");
    return -1;
}

typedef struct {
    ga_config_t *cfg;
    const char *path;
    char *err;
    size_t err_len;
    int failed;
    int line;              /* of the setting being read (inih does not say) */
    bool seen[N_SETTINGS]; /* a key given twice is an error, not "last wins" */
    char derived[N_DERIVED][DERIVED_LEN]; /* the file's [derived] values */
    int derived_line[N_DERIVED];          /* 0: not in the file */
} load_ctx_t;

static int on_setting(void *user, const char *section, const char *name, const char *value)
{
    load_ctx_t *ctx = user;
    const setting_t *s;
    char why[GA_ERR_LEN / 2];
    if (ctx->failed) {
        return 0;
    }
    if (strcmp(section, "derived") == 0) {
        size_t k;
        for (k = 0; k < N_DERIVED && strcmp(derived_keys[k], name) != 0; k++) {
        }
        if (k == N_DERIVED) {
            io_set_err(ctx->err, ctx->err_len, "unknown key '%s' in [derived]", name);
            ctx->failed = 1;
            return 0;
        }
        if (ctx->derived_line[k] != 0) {
            io_set_err(ctx->err, ctx->err_len, "[derived] %s: set twice in this file", name);
            ctx->failed = 1;
            return 0;
        }
        snprintf(ctx->derived[k], DERIVED_LEN, "%s", value);
        ctx->derived_line[k] = ctx->line;
        return 1;
    }
    s = find_setting(section, name);
    if (s == NULL) {
        if (!section_known(section)) {
            snprintf(why, sizeof why, "unknown section [%s]", section);
        } else {
            snprintf(why, sizeof why, "unknown key '%s' in [%s]", name, section);
        }
        io_set_err(ctx->err, ctx->err_len, "%s", why);
        ctx->failed = 1;
        return 0;
    }
    if (ctx->seen[s - settings]) {
        io_set_err(ctx->err, ctx->err_len, "[%s] %s: set twice in this file (which one is meant?)",
                   section, name);
        ctx->failed = 1;
        return 0;
    }
    ctx->seen[s - settings] = true;
    if (apply(ctx->cfg, s, value, why, sizeof why) != 0) {
        io_set_err(ctx->err, ctx->err_len, "[%s] %s: %s", section, name, why);
        ctx->failed = 1;
        return 0;
    }
    snprintf(ctx->cfg->origin[s - settings], GA_ORIGIN_LEN, "%s:%d", ctx->path, ctx->line);
    return 1;
}

/* Refuse what inih would misread before it reads a line: a line longer
 * than it reads in one piece, a NUL byte (which would silently end the
 * line there), a section header without its ']'. */
static int prescan(const char *text, size_t len, const char *path, char *err, size_t err_len)
{
    size_t at = 0;
    int line = 1;
    while (at < len) {
        const char *nl = memchr(text + at, '\n', len - at);
        size_t n = nl == NULL ? len - at : (size_t)(nl - (text + at));
        const char *p = text + at, *nul = memchr(p, '\0', n);
        size_t lead = 0;
        if (nul != NULL) {
            io_set_err(err, err_len, "%s:%d: NUL byte in column %zu (not a text file?)", path, line,
                       (size_t)(nul - p) + 1);
            return -1;
        }
        if (n >= INI_MAX_LINE - 1) {
            io_set_err(err, err_len, "%s:%d: line longer than %d characters", path, line,
                       INI_MAX_LINE - 2);
            return -1;
        }
        while (lead < n && (p[lead] == ' ' || p[lead] == '\t')) {
            lead++;
        }
        if (lead < n && p[lead] == '[' && memchr(p + lead, ']', n - lead) == NULL) {
            io_set_err(err, err_len, "%s:%d: section header '%.*s' has no closing ']'", path, line,
                       (int)(n - lead > 40 ? 40 : n - lead), p + lead);
            return -1;
        }
        at += n + 1;
        line++;
    }
    return 0;
}

/* inih's line reader over the file's text, counting lines for messages
 * (the prescan keeps every line within one read). */
typedef struct {
    const char *text;
    size_t len, at;
    int *line;
} text_reader_t;

static char *read_line(char *str, int num, void *stream)
{
    text_reader_t *r = stream;
    size_t n = 0;
    if (r->at >= r->len) {
        return NULL;
    }
    while (r->at < r->len && n + 1 < (size_t)num) {
        char ch = r->text[r->at++];
        str[n++] = ch;
        if (ch == '\n') {
            break;
        }
    }
    str[n] = '\0';
    (*r->line)++;
    return str;
}

/* The file's [derived] values must be what its settings give. */
static int check_derived(const load_ctx_t *ctx, char *err, size_t err_len)
{
    char want[N_DERIVED][DERIVED_LEN];
    size_t k;
    derived_values(ctx->cfg, want);
    for (k = 0; k < N_DERIVED; k++) {
        if (ctx->derived_line[k] != 0 && strcmp(ctx->derived[k], want[k]) != 0) {
            io_set_err(err, err_len,
                       "%s:%d: [derived] %s = %s, but the settings give %s ([derived] is "
                       "written by gnp train: to change a run, change its settings)",
                       ctx->path, ctx->derived_line[k], derived_keys[k], ctx->derived[k], want[k]);
            return -1;
        }
    }
    return 0;
}

/* Config files are small; a cap keeps a wrong path from eating memory. */
#define CONFIG_MAX_FILE_BYTES (1u << 20)

int ga_config_load(ga_config_t *cfg, const char *path, char *err, size_t err_len)
{
    load_ctx_t *ctx;
    char msg[GA_ERR_LEN];
    char *text;
    size_t len;
    text_reader_t reader;
    int rc;
    if (io_file_read(path, CONFIG_MAX_FILE_BYTES, &text, &len, err, err_len) != 0) {
        return -1;
    }
    if (prescan(text, len, path, err, err_len) != 0) {
        free(text);
        return -1;
    }
    ctx = calloc(1, sizeof *ctx);
    if (ctx == NULL) {
        free(text);
        io_set_err(err, err_len, "%s: out of memory", path);
        return -1;
    }
    ctx->cfg = cfg;
    ctx->path = path;
    msg[0] = '\0';
    ctx->err = msg;
    ctx->err_len = sizeof msg;
    reader.text = text;
    reader.len = len;
    reader.at = 0;
    reader.line = &ctx->line;
    rc = ini_parse_stream(read_line, &reader, on_setting, ctx);
    free(text);
    if (rc == 0) {
        rc = check_derived(ctx, err, err_len);
        free(ctx);
        return rc;
    }
    if (rc < 0) {
        io_set_err(err, err_len, "%s: cannot read", path);
    } else if (ctx->failed) {
        /* inih returns the line of the first line its handler rejected. */
        io_set_err(err, err_len, "%s:%d: %s", path, rc, msg);
    } else {
        io_set_err(err, err_len, "%s:%d: syntax error (expected [section] or key = value)", path,
                   rc);
    }
    free(ctx);
    return -1;
}

int ga_config_set(ga_config_t *cfg, const char *dotted_key, const char *value, char *err,
                  size_t err_len)
{
    return ga_config_set_from(cfg, dotted_key, value, NULL, err, err_len);
}

int ga_config_set_from(ga_config_t *cfg, const char *dotted_key, const char *value,
                       const char *origin, char *err, size_t err_len)
{
    char section[64];
    const char *dot = strchr(dotted_key, '.');
    const setting_t *s;
    char why[GA_ERR_LEN / 2];
    size_t n;
    if (dot == NULL || (n = (size_t)(dot - dotted_key)) == 0 || n >= sizeof section) {
        io_set_err(err, err_len, "'%s': expected section.key (e.g. ga.population)", dotted_key);
        return -1;
    }
    memcpy(section, dotted_key, n);
    section[n] = '\0';
    s = find_setting(section, dot + 1);
    if (s == NULL) {
        io_set_err(err, err_len, "'%s': unknown setting (gnp train --help lists them)", dotted_key);
        return -1;
    }
    if (apply(cfg, s, value, why, sizeof why) != 0) {
        io_set_err(err, err_len, "%s: %s", dotted_key, why);
        return -1;
    }
    if (origin != NULL) {
        snprintf(cfg->origin[s - settings], GA_ORIGIN_LEN, "%s", origin);
    } else {
        snprintf(cfg->origin[s - settings], GA_ORIGIN_LEN, "--set %s=%s", dotted_key, value);
    }
    return 0;
}

int ga_config_set_assignment(ga_config_t *cfg, const char *assignment, char *err,
                             size_t err_len)
{
    char key[128];
    const char *eq = strchr(assignment, '=');
    size_t n;
    if (eq == NULL || (n = (size_t)(eq - assignment)) == 0 || n >= sizeof key) {
        io_set_err(err, err_len, "'%s': expected section.key=value", assignment);
        return -1;
    }
    memcpy(key, assignment, n);
    key[n] = '\0';
    return ga_config_set(cfg, key, eq + 1, err, err_len);
}

ga_counts_t ga_config_counts(const ga_config_t *cfg)
{
    ga_counts_t c;
    uint64_t p = cfg->population;
    uint64_t sum = (uint64_t)cfg->elite + cfg->crossover + cfg->mutation;
    if (sum == p || sum == 0) {
        c.elite = cfg->elite;
        c.crossover = cfg->crossover;
        c.mutation = cfg->mutation;
        return c;
    }
    /* Integer rounding (no floating point, so every platform agrees):
     * elite = round(p e / sum), at least 1 if the base has one;
     * crossover = 2 round(p c / 2 sum), even; mutation = the rest. */
    c.elite = (uint32_t)((2 * p * cfg->elite + sum) / (2 * sum));
    if (cfg->elite > 0 && c.elite == 0) {
        c.elite = 1;
    }
    c.crossover = (uint32_t)(2 * ((p * cfg->crossover + sum) / (2 * sum)));
    if ((uint64_t)c.elite + c.crossover > p) {
        c.crossover = (uint32_t)((p - c.elite) & ~(uint64_t)1);
    }
    c.mutation = (uint32_t)(p - c.elite - c.crossover);
    return c;
}

/* A ga_config_check message, led by where key's value came from. */
static void refuse(const ga_config_t *cfg, const char *key, char *err, size_t err_len,
                   const char *fmt, ...) __attribute__((format(printf, 5, 6)));
static void refuse(const ga_config_t *cfg, const char *key, char *err, size_t err_len,
                   const char *fmt, ...)
{
    char what[GA_ERR_LEN];
    const char *origin = "";
    size_t k;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    for (k = 0; k < N_SETTINGS; k++) {
        char name[96];
        snprintf(name, sizeof name, "%s.%s", settings[k].section, settings[k].key);
        if (strcmp(name, key) == 0) {
            origin = cfg->origin[k];
        }
    }
    if (origin[0] != '\0') {
        io_set_err(err, err_len, "%s: %s", origin, what);
    } else {
        io_set_err(err, err_len, "%s (the built-in default of %s)", what, key);
    }
}

int ga_config_check(const ga_config_t *cfg, char *err, size_t err_len)
{
    uint32_t nodes = ga_config_nodes(cfg);
    uint64_t sum = (uint64_t)cfg->elite + cfg->crossover + cfg->mutation;
    ga_counts_t c;
    if (cfg->subnodes != GNP_SUBNODES) {
        refuse(cfg, "network.subnodes", err, err_len,
               "network.subnodes = %u, but this build has GNP_SUBNODES = %d", cfg->subnodes,
               GNP_SUBNODES);
        return -1;
    }
    if (cfg->connections != GNP_CONNECTIONS) {
        refuse(cfg, "network.connections", err, err_len,
               "network.connections = %u, but this build has GNP_CONNECTIONS = %d",
               cfg->connections, GNP_CONNECTIONS);
        return -1;
    }
    if (nodes > GNP_MAX_NODES) {
        refuse(cfg, "network.judgment_nodes", err, err_len,
               "network.judgment_nodes + network.processing_nodes + 1 = %u is more than the "
               "build's GNP_MAX_NODES = %d",
               nodes, GNP_MAX_NODES);
        return -1;
    }
    if (sum == 0) {
        refuse(cfg, "ga.elite", err, err_len, "ga.elite + ga.crossover + ga.mutation is 0");
        return -1;
    }
    if (sum == cfg->population && cfg->crossover % 2 != 0) {
        refuse(cfg, "ga.crossover", err, err_len,
               "ga.crossover = %u must be even (children come in pairs)", cfg->crossover);
        return -1;
    }
    c = ga_config_counts(cfg);
    if (c.elite + c.crossover + c.mutation != cfg->population) {
        refuse(cfg, "ga.elite", err, err_len,
               "ga.elite/crossover/mutation do not fit ga.population = %u", cfg->population);
        return -1;
    }
    if (c.elite >= cfg->population) {
        refuse(cfg, "ga.elite", err, err_len, "ga.elite leaves no offspring in a population of %u",
               cfg->population);
        return -1;
    }
    if (io_name_problem(cfg->name, sizeof cfg->name, 1) != NULL) {
        refuse(cfg, "run.name", err, err_len, "run.name = '%s': use 1..%zu of " IO_NAME_CHARS,
               cfg->name, sizeof cfg->name - 1);
        return -1;
    }
    if (io_name_problem(cfg->case_name, sizeof cfg->case_name, 0) != NULL) {
        refuse(cfg, "run.case", err, err_len, "run.case = '%s': use 0..%zu of " IO_NAME_CHARS,
               cfg->case_name, sizeof cfg->case_name - 1);
        return -1;
    }
    if (cfg->arena[0] == '\0') {
        refuse(cfg, "episode.arena", err, err_len, "episode.arena is empty");
        return -1;
    }
    /* The effective configuration must read back (INI lines <= 198). */
    if (strlen(cfg->arena) > 180) {
        refuse(cfg, "episode.arena", err, err_len,
               "episode.arena: path longer than 180 characters");
        return -1;
    }
    if (cfg->start[0] == '\0') {
        refuse(cfg, "episode.start", err, err_len, "episode.start is empty");
        return -1;
    }
    return 0;
}

gnp_learning_t ga_config_learning(const ga_config_t *cfg)
{
    gnp_learning_t l;
    memset(&l, 0, sizeof l);
    l.epsilon = sim_p15_from_real(cfg->epsilon);
    l.alpha = sim_p15_from_real(cfg->alpha);
    l.gamma = sim_p15_from_real(cfg->gamma);
    sim_method_learning(cfg->method, &l);
    return l;
}

/* %.17g round-trips every double; shorter forms are used when exact. */
static void format_real(char *buf, size_t len, double v)
{
    int prec;
    for (prec = 1; prec <= 17; prec++) {
        snprintf(buf, len, "%.*g", prec, v);
        if (strtod(buf, NULL) == v) {
            return;
        }
    }
}

int ga_config_write(const ga_config_t *cfg, FILE *out)
{
    const char *section = "";
    size_t k;
    char derived[N_DERIVED][DERIVED_LEN];
    fprintf(out, "; Effective configuration of a gnp train run (every setting; comments say "
                 "what each means).\n");
    for (k = 0; k < N_SETTINGS; k++) {
        const setting_t *s = &settings[k];
        const char *p = (const char *)cfg + s->offset;
        char value[GA_PATH_MAX + 32];
        if (strcmp(section, s->section) != 0) {
            section = s->section;
            fprintf(out, "\n[%s]\n", section);
        }
        switch (s->type) {
        case T_U32:
            snprintf(value, sizeof value, "%" PRIu32, *(const uint32_t *)(const void *)p);
            break;
        case T_U64:
            snprintf(value, sizeof value, "%" PRIu64, *(const uint64_t *)(const void *)p);
            break;
        case T_REAL:
            format_real(value, sizeof value, *(const double *)(const void *)p);
            break;
        case T_BOOL:
            snprintf(value, sizeof value, "%s", *(const bool *)(const void *)p ? "true" : "false");
            break;
        case T_ENUM:
            snprintf(value, sizeof value, "%s", s->names[*(const int *)(const void *)p]);
            break;
        case T_STRING:
            snprintf(value, sizeof value, "%s", p);
            break;
        }
        fprintf(out, "; %s\n%s = %s\n", s->help, s->key, value);
    }
    derived_values(cfg, derived);
    fprintf(out, "\n; Computed from the settings above, and checked against them when this file\n"
                 "; is read back; *_p15 are the core's fixed-point rates, round(x * 32768).\n"
                 "[derived]\n");
    for (k = 0; k < N_DERIVED; k++) {
        fprintf(out, "%s = %s\n", derived_keys[k], derived[k]);
    }
    return ferror(out) ? -1 : 0;
}

size_t ga_config_setting_count(void)
{
    return N_SETTINGS;
}

const char *ga_config_setting_name(size_t k, char *buf, size_t len)
{
    if (k >= N_SETTINGS) {
        return NULL;
    }
    snprintf(buf, len, "%s.%s", settings[k].section, settings[k].key);
    return buf;
}

const char *ga_config_setting_help(size_t k)
{
    return k < N_SETTINGS ? settings[k].help : NULL;
}

cJSON *ga_config_to_cjson(const ga_config_t *cfg)
{
    cJSON *root = cJSON_CreateObject();
    cJSON *sec = NULL, *derived;
    const char *section = "";
    size_t k;
    ga_counts_t c = ga_config_counts(cfg);
    gnp_learning_t l = ga_config_learning(cfg);
    if (root == NULL) {
        return NULL;
    }
    for (k = 0; k < N_SETTINGS; k++) {
        const setting_t *s = &settings[k];
        const char *p = (const char *)cfg + s->offset;
        cJSON *v = NULL;
        if (strcmp(section, s->section) != 0) {
            section = s->section;
            sec = cJSON_AddObjectToObject(root, section);
            if (sec == NULL) {
                cJSON_Delete(root);
                return NULL;
            }
        }
        switch (s->type) {
        case T_U32:
            v = cJSON_CreateNumber(*(const uint32_t *)(const void *)p);
            break;
        case T_U64: {
            /* Exact in a double up to 2^53, the setting's range. */
            v = cJSON_CreateNumber((double)*(const uint64_t *)(const void *)p);
            break;
        }
        case T_REAL:
            v = cJSON_CreateNumber(*(const double *)(const void *)p);
            break;
        case T_BOOL:
            v = cJSON_CreateBool(*(const bool *)(const void *)p);
            break;
        case T_ENUM:
            v = cJSON_CreateString(s->names[*(const int *)(const void *)p]);
            break;
        case T_STRING:
            v = cJSON_CreateString(p);
            break;
        }
        if (v == NULL || !cJSON_AddItemToObject(sec, s->key, v)) {
            cJSON_Delete(v);
            cJSON_Delete(root);
            return NULL;
        }
    }
    derived = cJSON_AddObjectToObject(root, "derived");
    if (derived == NULL || cJSON_AddNumberToObject(derived, "nodes", ga_config_nodes(cfg)) == NULL ||
        cJSON_AddNumberToObject(derived, "elite", c.elite) == NULL ||
        cJSON_AddNumberToObject(derived, "crossover", c.crossover) == NULL ||
        cJSON_AddNumberToObject(derived, "mutation", c.mutation) == NULL ||
        cJSON_AddNumberToObject(derived, "epsilon_p15", l.epsilon) == NULL ||
        cJSON_AddNumberToObject(derived, "alpha_p15", l.alpha) == NULL ||
        cJSON_AddNumberToObject(derived, "gamma_p15", l.gamma) == NULL ||
        cJSON_AddBoolToObject(derived, "learning", l.learning) == NULL ||
        cJSON_AddNumberToObject(derived, "fixed_stages", l.fixed_stages) == NULL) {
        cJSON_Delete(root);
        return NULL;
    }
    return root;
}
