/* cli_args.c - the number parsers every subcommand's flags go through
 * (see cli.h). */
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli/cli.h"

int cli_parse_u64(const char *text, uint64_t max, uint64_t *out)
{
    char *end;
    unsigned long long v;
    /* Digits only: no sign, no space, no 0x / leading-0 base guessing. */
    if (!isdigit((unsigned char)text[0])) {
        return -1;
    }
    errno = 0;
    v = strtoull(text, &end, 10);
    if (errno != 0 || *end != '\0' || v > max) {
        return -1;
    }
    *out = (uint64_t)v;
    return 0;
}

int cli_parse_real(const char *text, double lo, double hi, double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(text, &end);
    /* !(lo <= v <= hi) also refuses NaN; the range refuses infinities. */
    if (errno != 0 || end == text || *end != '\0' || !(v >= lo && v <= hi)) {
        return -1;
    }
    *out = v;
    return 0;
}

int cli_parse_threads(const char *cmd, const char *flag, const char *text, unsigned *out)
{
    uint64_t v;
    if (cli_parse_u64(text, CLI_THREADS_MAX, &v) != 0) {
        fprintf(stderr, "gnp %s: %s: '%s' is not a thread count in 0..%d (0 = all cores)\n", cmd, flag, text,
                CLI_THREADS_MAX);
        return -1;
    }
    *out = (unsigned)v;
    return 0;
}
