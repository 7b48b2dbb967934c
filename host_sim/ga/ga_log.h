/*
 * ga_log.h - log.csv, one row per generation, ready to plot (DEAP's
 * logbook; analysis/fig8.py reads the columns by name):
 *
 *   gen,evaluations,best,mean,std,seconds,evals_per_s,steps_per_s
 *
 *   gen          generation, from 0
 *   evaluations  trials run since the start of the run (cumulative)
 *   best, mean, std   fitness of the generation's population (std divides
 *                by the population size); the elite is not re-evaluated
 *   seconds      wall time since the start of the run (resumes add up)
 *   evals_per_s, steps_per_s   this generation's evaluation throughput:
 *                trials and robot steps per wall-clock second
 *
 * The first five columns are deterministic (the same for any thread count
 * and after a resume); the last three are measurements of the machine.
 */
#ifndef GA_LOG_H
#define GA_LOG_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "ga/ga_population.h"

#define GA_LOG_HEADER "gen,evaluations,best,mean,std,seconds,evals_per_s,steps_per_s\n"

typedef struct {
    FILE *f;
} ga_log_t;

typedef struct {
    uint32_t gen;
    uint64_t evaluations;
    ga_stats_t stats;
    double seconds;
    double evals_per_s;
    double steps_per_s;
} ga_log_row_t;

/* Create path with the header row (the file must not exist: a run never
 * overwrites a log).  Returns 0 or -1 with err. */
int ga_log_create(ga_log_t *log, const char *path, char *err, size_t err_len);

/* Reopen an existing log for a resumed run, cut to `bytes` (the length
 * recorded by the checkpoint).  Returns 0 or -1 with err. */
int ga_log_resume(ga_log_t *log, const char *path, uint64_t bytes, char *err, size_t err_len);

/* Append one row and flush it.  Returns 0 or -1 with err. */
int ga_log_row(ga_log_t *log, const ga_log_row_t *row, char *err, size_t err_len);

/* Bytes written so far (what a checkpoint records). */
uint64_t ga_log_bytes(const ga_log_t *log);

int ga_log_close(ga_log_t *log);

#endif /* GA_LOG_H */
