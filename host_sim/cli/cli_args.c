/* cli_args.c - flag values (see cli_args.h). */
#include "cli/cli_args.h"

#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli/cli.h"
#include "io/io_file.h"

/* Decimal digits only: no sign, no space, no 0x / leading-0 base guessing. */
static int digits(const char *text, uint64_t *out)
{
    char *end;
    unsigned long long v;
    if (!isdigit((unsigned char)text[0])) {
        return -1;
    }
    errno = 0;
    v = strtoull(text, &end, 10);
    if (errno != 0 || *end != '\0') {
        return -1;
    }
    *out = (uint64_t)v;
    return 0;
}

int cli_arg_bad(const char *cmd, cli_flag_t flag, const char *text, const char *want)
{
    fprintf(stderr, "gnp %s: %s: '%s' is not %s\n", cmd, cli_flag_name(flag), text, want);
    return CLI_BAD_INPUT;
}

int cli_arg_u64(const char *cmd, cli_flag_t flag, const char *text, uint64_t lo, uint64_t hi, const char *what,
                uint64_t *out)
{
    uint64_t v;
    if (digits(text, &v) != 0 || v < lo || v > hi) {
        fprintf(stderr, "gnp %s: %s: '%s' is not %s in %" PRIu64 "..%" PRIu64 "\n", cmd, cli_flag_name(flag),
                text, what, lo, hi);
        return CLI_BAD_INPUT;
    }
    *out = v;
    return 0;
}

int cli_arg_u32(const char *cmd, cli_flag_t flag, const char *text, uint32_t lo, uint32_t hi, const char *what,
                uint32_t *out)
{
    uint64_t v;
    if (cli_arg_u64(cmd, flag, text, lo, hi, what, &v) != 0) {
        return CLI_BAD_INPUT;
    }
    *out = (uint32_t)v;
    return 0;
}

int cli_arg_real(const char *cmd, cli_flag_t flag, const char *text, double lo, double hi, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(text, &end);
    /* !(lo <= v <= hi) also refuses NaN; the range refuses infinities. */
    if (errno != 0 || end == text || *end != '\0' || !(v >= lo && v <= hi)) {
        fprintf(stderr, "gnp %s: %s: '%s' is not a number in %g..%g\n", cmd, cli_flag_name(flag), text, lo, hi);
        return CLI_BAD_INPUT;
    }
    *out = v;
    return 0;
}

int cli_arg_threads(const char *cmd, const char *text, unsigned *out)
{
    uint64_t v;
    if (digits(text, &v) != 0 || v > CLI_THREADS_MAX) {
        fprintf(stderr, "gnp %s: --threads: '%s' is not a thread count in 0..%d (0 = all cores)\n", cmd, text,
                CLI_THREADS_MAX);
        return CLI_BAD_INPUT;
    }
    *out = (unsigned)v;
    return 0;
}

int cli_check_output(const char *cmd, const char *path, const char *const *inputs, int n_inputs)
{
    char err[1024];
    int k;
    if (io_file_check_writable(path, err, sizeof err) != 0) {
        fprintf(stderr, "gnp %s: --output: %s\n", cmd, err);
        return CLI_BAD_INPUT;
    }
    for (k = 0; k < n_inputs; k++) {
        if (io_file_same(path, inputs[k])) {
            fprintf(stderr, "gnp %s: --output %s is one of its inputs: refusing to overwrite it\n", cmd, path);
            return CLI_BAD_INPUT;
        }
    }
    return 0;
}
