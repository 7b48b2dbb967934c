/*
 * gnp_config.h - every capacity and every number format of the GNP-TSRL core.
 *
 * Each limit can be overridden before this header is included (or with -D on
 * the compiler line); bad combinations fail the build.  The RAM cost of each
 * limit is given for the agent state (gnp_agent_t), which is what lives in RAM
 * on the robot; the genome itself is const data and lives in flash.
 *
 * Defaults are the paper's network (Sendari et al. 2019, Table 2): 61 nodes =
 * 1 start + 40 fuzzy judgment + 20 processing, m = 2 sub nodes per node,
 * u = 2 branches per judgment sub node, w = 2 connections per branch, 8 IR
 * sensors.
 */
#ifndef GNP_CONFIG_H
#define GNP_CONFIG_H

/* ---- capacities ------------------------------------------------------- */

/* Nodes in a genome, the start node included.  Node indices are uint8_t in
 * the genome, so at most 255.  RAM: 2 * (M + M*U*W) bytes per node for the
 * Q tables (20 bytes per node with the defaults, 1220 bytes for 61 nodes). */
#ifndef GNP_MAX_NODES
#define GNP_MAX_NODES 61
#endif

/* m: sub nodes per judgment / processing node (stage 1 chooses among them). */
#ifndef GNP_SUBNODES
#define GNP_SUBNODES 2
#endif

/* u: branches of a judgment sub node ("near" and "far" for the fuzzy
 * judgment).  A processing sub node uses branch 0 only.  Fixed at 2 by the
 * fuzzy judgment's two outcomes; kept as a name so the tables read clearly. */
#define GNP_BRANCHES 2

/* w: connections per branch (stage 2 chooses among them). */
#ifndef GNP_CONNECTIONS
#define GNP_CONNECTIONS 2
#endif

/* IR proximity sensors of a Khepera robot, and their value range. */
#define GNP_SENSORS 8
#define GNP_SENSOR_MAX 1023

/* Processing functions: one per wheel (the paper's P0 = right, P1 = left). */
#define GNP_WHEELS 2
#define GNP_SPEED_MAX 10 /* wheel speeds are integers in -10..+10 */

/* ---- time ------------------------------------------------------------- */

/* Delays in time units (paper, section 2.1).  One control step ends when the
 * node transitions of the step have used at least GNP_STEP_TIME_UNITS. */
#define GNP_DELAY_START 0
#define GNP_DELAY_JUDGMENT 1
#define GNP_DELAY_PROCESSING 5
#define GNP_STEP_TIME_UNITS 10

/* Worst-case work per control step: every executed node other than the start
 * node costs at least one time unit, so a step executes at most
 * GNP_STEP_TIME_UNITS nodes, plus the start node on the very first step. */
#define GNP_MAX_NODES_PER_STEP (GNP_STEP_TIME_UNITS + 1)

/* ---- number formats --------------------------------------------------- */

/*
 * Q values and rewards: gnp_q12_t, int16_t in Q3.12 (value = raw / 4096),
 * range [-8, +8 - 1/4096], LSB 2.44e-4.  Rewards lie in [-1, 1] and are
 * credited once per control step, and a step makes at least two transitions
 * (two processing nodes use 10 units), so with gamma = 0.9 the Q values are
 * bounded by 1 / (1 - 0.9^2) = 5.26 < 8.  Larger gammas saturate at the
 * format's limits instead of wrapping.  16 bits halve the agent's RAM against
 * Q16.16; docs/algorithm.md gives the measured error against double.
 *
 * Probabilities and rates (epsilon, alpha, gamma, fuzzy membership):
 * gnp_p15_t, uint16_t with 32768 = 1.0 (so 1.0 is exact), range 0..32768.
 * Random draws for them are 15-bit uniforms u in 0..32767, and "u < p" has
 * probability exactly p / 32768.
 */
#define GNP_Q12_FRAC_BITS 12
#define GNP_Q12_ONE 4096
#define GNP_P15_FRAC_BITS 15
#define GNP_P15_ONE 32768u

/* ---- checks ----------------------------------------------------------- */

#if GNP_MAX_NODES < 2 || GNP_MAX_NODES > 255
#error "GNP_MAX_NODES must be 2..255 (node indices are uint8_t; node 0 is the start node)"
#endif
#if GNP_SUBNODES < 1 || GNP_SUBNODES > 16
#error "GNP_SUBNODES must be 1..16"
#endif
#if GNP_CONNECTIONS < 1 || GNP_CONNECTIONS > 16
#error "GNP_CONNECTIONS must be 1..16"
#endif
#if GNP_STEP_TIME_UNITS < GNP_DELAY_PROCESSING
#error "a control step must be able to hold one processing node"
#endif
#if GNP_DELAY_JUDGMENT < 1 || GNP_DELAY_PROCESSING < 1
#error "judgment and processing delays must be >= 1 or a step's work is unbounded"
#endif

#endif /* GNP_CONFIG_H */
