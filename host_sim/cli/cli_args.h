/*
 * cli_args.h - flag values: numbers, counts, seeds, thread counts, with the
 * one message format for a bad one:
 *
 *   gnp CMD: --FLAG: 'TEXT' is not WHAT
 *
 * Each returns 0, or CLI_BAD_INPUT after that message (the command returns
 * it: exit status 2).
 */
#ifndef GNP_CLI_ARGS_H
#define GNP_CLI_ARGS_H

#include <stdint.h>

#include "cli/cli_flags.h"

/* Decimal digits only (no sign, no space, no 0x or leading-0 base
 * guessing), in lo..hi; what names the kind in the message ("a count",
 * "a seed"). */
int cli_arg_u64(const char *cmd, cli_flag_t flag, const char *text, uint64_t lo, uint64_t hi, const char *what,
                uint64_t *out);
int cli_arg_u32(const char *cmd, cli_flag_t flag, const char *text, uint32_t lo, uint32_t hi, const char *what,
                uint32_t *out);

/* A finite number in [lo, hi] (NaN and infinities refused). */
int cli_arg_real(const char *cmd, cli_flag_t flag, const char *text, double lo, double hi, double *out);

/* Threads, one bound for every command that takes them (0 = all online
 * cores): a count beyond it is a typo, and each thread costs a world and a
 * stack. */
#define CLI_THREADS_MAX 256
int cli_arg_threads(const char *cmd, const char *text, unsigned *out);

/* An output file checked before any work: writable (io_file_check_writable)
 * and none of the command's inputs (io_file_same; NULL entries skipped):
 *
 *   gnp CMD: --output: PATH: cannot write: directory D does not exist
 *   gnp CMD: --output PATH is one of its inputs: refusing to overwrite it
 */
int cli_check_output(const char *cmd, const char *path, const char *const *inputs, int n_inputs);

/* The message for any other bad value: "... 'TEXT' is not WANT". */
int cli_arg_bad(const char *cmd, cli_flag_t flag, const char *text, const char *want);

/* The sensor noise sigma of every command (and of episode.sensor_noise):
 * 0..1023, the sensors' own range. */
#define CLI_SIGMA_MAX 1023.0

#endif /* GNP_CLI_ARGS_H */
