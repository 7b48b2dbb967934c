/*
 * ga_config.h - every setting of a training run, by name.
 *
 * One table (ga_config.c, "ORDER SETTING") describes each setting: INI
 * section and key, type, range, default and meaning.  Loading, overriding
 * from the command line, validating and writing the effective configuration
 * all walk that table, so a setting cannot be read but not written, or
 * written but not checked.  Defaults are the paper's Table 2, case A.
 *
 * File format: INI (parsed by Debian's libinih), e.g. configs/case_a.ini:
 *
 *   [ga]
 *   population = 300
 *   pc = 0.1
 *
 * Unknown sections or keys, values out of range or of the wrong type are
 * errors naming file:line and the key.  A [derived] section (written by the
 * trainer into a run directory: the exact integers the run used) is
 * ignored when read back.
 */
#ifndef GA_CONFIG_H
#define GA_CONFIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "gnp/gnp_agent.h"
#include "sim/sim_episode.h"
#include "sim/sim_ir.h"

/* What offspring inherit of their parents' Q values. */
typedef enum {
    GA_Q_LAMARCKIAN = 0, /* the Q values learned in the parent's trial */
    GA_Q_RESET = 1       /* none: every individual starts its trial at Q = 0 */
} ga_q_inherit_t;

/* How sub nodes get their function IDs at initialisation. */
typedef enum {
    GA_INIT_PER_NODE = 0, /* every sub node of a node has the node's function:
                             node j of the J judgment nodes judges sensor
                             8j/J (5 nodes per sensor), processing node k of
                             P sets wheel 2k/P (10 per wheel) */
    GA_INIT_RANDOM = 1    /* each sub node draws its function uniformly */
} ga_init_function_t;

#define GA_PATH_MAX 512
/* Room for every setting's origin (ga_config_t.origin). */
#define GA_CONFIG_MAX_SETTINGS 64
#define GA_ORIGIN_LEN 160

/* The paper's training arena as the simulator ships it. */
#ifndef GA_DEFAULT_ARENA
#define GA_DEFAULT_ARENA "host_sim/arenas/training.arena"
#endif

typedef struct {
    /* [run] */
    uint64_t seed;             /* run seed: every random draw derives from it */
    uint32_t generations;      /* generations evaluated (0 .. generations-1) */
    uint32_t checkpoint_every; /* checkpoint after every this many generations */
    char name[64];             /* genome name: [A-Za-z0-9_-], 1..63 characters */
    char case_name[16];        /* the paper's case, "A" or "B" ("" for none) */
    /* [network] (paper: 40 judgment + 20 processing + start = 61 nodes) */
    uint32_t judgment_nodes;
    uint32_t processing_nodes;
    uint32_t subnodes;    /* must equal the build's GNP_SUBNODES */
    uint32_t connections; /* must equal the build's GNP_CONNECTIONS */
    /* [ga] */
    uint32_t population;
    uint32_t elite;     /* counts for `population`; another population */
    uint32_t crossover; /* keeps their proportions (ga_config_counts) */
    uint32_t mutation;
    uint32_t tournament;
    double pc; /* per node: exchange it between the two parents */
    double pm; /* per gene: connection, function, parameter */
    ga_q_inherit_t q_inherit;
    ga_init_function_t init_function;
    bool mutate_function; /* may mutation change a sub node's function ID */
    bool elite_reeval;    /* the elite runs one more trial every generation */
    uint32_t validate;    /* at the end, the saved best is the best of this many
                             fittest on every start of the arena (0: off) */
    uint32_t validate_steps;  /* robot steps of each validation episode (0: episode.steps) */
    uint32_t validate_trials; /* validation episodes per start, each its own seed */
    double validate_contact;  /* the largest share of steps in wall contact, from any
                                 start, that a candidate may have (1: no limit) */
    /* [learning] (training phase) */
    sim_method_t method;      /* which learning the agents do (sim_episode.h) */
    double epsilon;
    double alpha;
    double gamma;
    sim_signal_t signal; /* what the agent learns from (sim_episode.h) */
    /* [episode] */
    uint32_t steps;      /* robot steps per trial (paper: 1000) */
    uint32_t trials;     /* trials per evaluation; fitness is their mean */
    double sensor_noise; /* Gaussian sigma added to each IR value */
    sim_ir_model_t ir_model; /* the IR response table (sim_ir.h) */
    sim_score_t score;   /* what the fitness's C is computed from */
    char arena[GA_PATH_MAX];
    char start[32];      /* a start pose of the arena by name, "first" (the
                            arena's first), or "random" (drawn per trial) */
    /* [implementation] (Table 2's implementation phase; recorded for gnp
     * eval and the reproduce pipeline, not used by training) */
    double impl_epsilon;
    double impl_alpha;
    uint32_t impl_steps;
    /* Where each setting's value came from, so that a message blames the
     * file line or the flag that set it: "" for the built-in default,
     * "FILE:LINE", or the flag ("--set ga.crossover=121", "--generations").
     * Indexed like ga_config_setting_name(); not part of the configuration
     * (never written, not in the fingerprint). */
    char origin[GA_CONFIG_MAX_SETTINGS][GA_ORIGIN_LEN];
} ga_config_t;

/* Offspring counts actually used for cfg->population. */
typedef struct {
    uint32_t elite;
    uint32_t crossover; /* even: children come in pairs */
    uint32_t mutation;
} ga_counts_t;

/* A diagnostic: "file:line: key: what is wrong" fits easily. */
#define GA_ERR_LEN 512

/* The paper's Table 2, case A, with the project's defaults elsewhere. */
void ga_config_default(ga_config_t *cfg);

/*
 * Read an INI file over cfg (settings it does not name keep their values).
 * Returns 0, or -1 with err = "path:line: [section] key: reason" (the first
 * error).  A [derived] section (what ga_config_write appends) is checked
 * against the settings of the file: an unknown key or a value the settings
 * do not give is refused, so a hand edit of derived values cannot slip
 * into a resumed run.  Does not call ga_config_check (overrides may
 * follow).
 */
int ga_config_load(ga_config_t *cfg, const char *path, char *err, size_t err_len);

/* Set one setting from "section.key=value" or ("section.key", "value"),
 * as the command line does.  Returns 0 or -1 with a message naming it. */
int ga_config_set(ga_config_t *cfg, const char *dotted_key, const char *value, char *err,
                  size_t err_len);
int ga_config_set_assignment(ga_config_t *cfg, const char *assignment, char *err,
                             size_t err_len);
/* ga_config_set, with the origin recorded for later messages (a flag such
 * as "--generations"); ga_config_set records "--set KEY=VALUE". */
int ga_config_set_from(ga_config_t *cfg, const char *dotted_key, const char *value,
                       const char *origin, char *err, size_t err_len);

/* Check the combination (node counts against the build, tournament <=
 * population, counts, ...).  Returns 0 or -1 with a message that starts
 * with where the offending value came from ("FILE:LINE: ", "--set ...: ")
 * and names the key. */
int ga_config_check(const ga_config_t *cfg, char *err, size_t err_len);

/* Offspring counts for cfg->population, keeping the proportions of
 * elite : crossover : mutation (see docs/training.md, "Population"). */
ga_counts_t ga_config_counts(const ga_config_t *cfg);

/* Learning parameters of the training phase, converted to the core's
 * integers: p15 = round(x * 32768), the same rounding as GNP_P15_RATIO. */
gnp_learning_t ga_config_learning(const ga_config_t *cfg);

/* Total nodes including the start node. */
static inline uint32_t ga_config_nodes(const ga_config_t *cfg)
{
    return 1u + cfg->judgment_nodes + cfg->processing_nodes;
}

/* Write the full effective configuration as INI (every setting, with its
 * meaning as a comment) and a [derived] section with the integers the run
 * uses.  Returns 0 or -1 (errno set). */
int ga_config_write(const ga_config_t *cfg, FILE *out);

/* The same as a JSON object {section: {key: value}, "derived": {...}} for
 * the genome file's metadata (a new cJSON object; NULL if out of memory). */
struct cJSON;
struct cJSON *ga_config_to_cjson(const ga_config_t *cfg);

/* Number of settings, and the "section.key" of the k-th (for --help). */
size_t ga_config_setting_count(void);
const char *ga_config_setting_name(size_t k, char *buf, size_t len);
const char *ga_config_setting_help(size_t k);

#endif /* GA_CONFIG_H */
