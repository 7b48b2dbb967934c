/* cli_help.c - see cli_help.h. */
#include "cli/cli_help.h"

#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cli_data.h"
#include "gnp/gnp_config.h"
#include "gnp/gnp_genome.h"
/* GNP_GIT_DESCRIPTION: `git describe --always --dirty` when the program was
 * built, written by the Makefile into the build directory. */
#include "gnp_version.h"

/* The column where an option's help starts. */
#define HELP_COLUMN 24

static const char help_help[] = "this text";
static const char version_help[] = "the program's version, genome format and commit";

/* The help text of an option: the command's own words, else the
 * vocabulary's meaning. */
static const char *option_help(const cli_option_t *o)
{
    return o->help != NULL ? o->help : cli_flag_info(o->flag)->meaning;
}

/* text with every line after the first indented by indent spaces. */
static void indented(FILE *out, const char *text, int indent)
{
    for (; *text != '\0'; text++) {
        fputc(*text, out);
        if (*text == '\n' && text[1] != '\0') {
            fprintf(out, "%*s", indent, "");
        }
    }
}

static void print_option(FILE *out, const cli_spec_t *spec, cli_flag_t flag, const char *help)
{
    char spelling[64];
    int n;
    cli_flag_spelling(flag, cli_spec_short_shown(spec, flag), spelling, sizeof spelling);
    n = fprintf(out, "  %s", spelling);
    if (n >= HELP_COLUMN) {
        fprintf(out, "\n%*s", HELP_COLUMN, "");
    } else {
        fprintf(out, "%*s", HELP_COLUMN - n, "");
    }
    indented(out, help, HELP_COLUMN);
    fputc('\n', out);
}

/* "usage: gnp NAME form" for each line of spec->usage. */
static void print_usage(const cli_spec_t *spec, FILE *out)
{
    const char *line = spec->usage;
    const char *lead = "usage:";
    while (*line != '\0') {
        size_t len = strcspn(line, "\n");
        fprintf(out, "%s gnp %s%s%.*s\n", lead, spec->name, len > 0 ? " " : "", (int)len, line);
        lead = "      ";
        line += len + (line[len] == '\n');
    }
}

void cli_help_print(const cli_spec_t *spec, FILE *out)
{
    const cli_option_t *o;
    print_usage(spec, out);
    fprintf(out, "\n%s\n\n", spec->about);
    for (o = spec->options; o->flag != CLI_F_COUNT; o++) {
        print_option(out, spec, o->flag, option_help(o));
    }
    print_option(out, spec, CLI_F_HELP, help_help);
    print_option(out, spec, CLI_F_VERSION, version_help);
    if (spec->after != NULL) {
        fprintf(out, "\n%s\n", spec->after);
    }
    if (spec->more != NULL) {
        spec->more(out);
    }
}

void cli_help_version(FILE *out)
{
    fprintf(out, "gnp (GNP-TSRL) %s, built from %s\n", GNP_PROGRAM_VERSION, GNP_GIT_DESCRIPTION);
    fprintf(out, "genome format %d, %d nodes max, m=%d, w=%d\n", GNP_GENOME_FORMAT_VERSION, GNP_MAX_NODES,
            GNP_SUBNODES, GNP_CONNECTIONS);
}

void cli_help_commands(const cli_spec_t *const *specs, size_t n, FILE *out)
{
    size_t k;
    fprintf(out, "usage: gnp <command> [options]   (gnp <command> --help, or gnp help <command>)\n"
                 "       gnp --version | -V\n\n");
    for (k = 0; k < n; k++) {
        fprintf(out, "  %-10s %s\n", specs[k]->name, specs[k]->summary);
    }
    fprintf(out, "\nEvery command spells a flag the same way: gnp help --flags lists them all.\n"
                 "The manual page: man gnp (gnp help --man writes it).\n");
}

/* Whether spec takes flag. */
static int takes(const cli_spec_t *spec, cli_flag_t flag)
{
    const cli_option_t *o;
    if (flag == CLI_F_HELP || flag == CLI_F_VERSION) {
        return 1;
    }
    for (o = spec->options; o->flag != CLI_F_COUNT; o++) {
        if (o->flag == flag) {
            return 1;
        }
    }
    return 0;
}

/* text in a Markdown table cell: a '|' escaped, or it would end the cell. */
static void cell(FILE *out, const char *text)
{
    for (; *text != '\0'; text++) {
        if (*text == '|') {
            fputc('\\', out);
        }
        fputc(*text, out);
    }
}

void cli_help_flags(const cli_spec_t *const *specs, size_t n, FILE *out)
{
    unsigned f;
    size_t k;
    fprintf(out, "| flag | meaning | commands |\n|---|---|---|\n");
    for (f = 0; f < CLI_F_COUNT; f++) {
        const cli_flag_info_t *info = cli_flag_info((cli_flag_t)f);
        const char *sep = "";
        char spelling[64];
        int any = 0;
        for (k = 0; k < n; k++) {
            any |= takes(specs[k], (cli_flag_t)f);
        }
        if (!any) {
            continue;
        }
        cli_flag_spelling((cli_flag_t)f, 1, spelling, sizeof spelling);
        /* "    --start NAME" -> "--start NAME": the table has no columns to align. */
        fputs("| `", out);
        cell(out, spelling + strspn(spelling, " "));
        fputs("` | ", out);
        cell(out, info->meaning);
        fputs(" | ", out);
        for (k = 0; k < n; k++) {
            if (takes(specs[k], (cli_flag_t)f)) {
                fprintf(out, "%s%s%s", sep, specs[k]->name,
                        info->short_name != 0 && !cli_spec_short_shown(specs[k], (cli_flag_t)f) ? " (long only)"
                                                                                              : "");
                sep = ", ";
            }
        }
        fprintf(out, " |\n");
    }
    fprintf(out, "\nOld spellings, accepted with a message on stderr until gnp %s:\n\n"
                 "| command | old | write |\n|---|---|---|\n",
            CLI_ALIASES_UNTIL);
    for (k = 0; k < n; k++) {
        const cli_alias_t *a;
        for (a = specs[k]->aliases; a != NULL && a->spelling != NULL; a++) {
            fprintf(out, "| %s | `%s%s", specs[k]->name, a->spelling, a->arg != NULL ? " " : "");
            cell(out, a->arg != NULL ? a->arg : "");
            fputs("` | ", out);
            cell(out, a->instead != NULL ? a->instead : cli_flag_name(a->flag));
            fputs(" |\n", out);
        }
    }
}

/* ---- the manual page ------------------------------------------------------------ */

/* text as roff: backslashes and minus signs escaped, a line that would
 * start with a control character guarded, a blank line a new paragraph. */
static void roff(FILE *out, const char *text)
{
    int bol = 1;
    for (; *text != '\0'; text++) {
        if (bol && *text == '\n') {
            fputs(".PP\n", out);
            continue;
        }
        if (bol && (*text == '.' || *text == '\'')) {
            fputs("\\&", out);
        }
        bol = *text == '\n';
        if (*text == '\\') {
            fputs("\\e", out);
        } else if (*text == '-') {
            fputs("\\-", out);
        } else {
            fputc(*text, out);
        }
    }
    if (!bol) {
        fputc('\n', out);
    }
}

static void man_option(FILE *out, const cli_spec_t *spec, cli_flag_t flag, const char *help)
{
    char spelling[64];
    cli_flag_spelling(flag, cli_spec_short_shown(spec, flag), spelling, sizeof spelling);
    fputs(".TP\n.B ", out);
    roff(out, spelling + strspn(spelling, " "));
    roff(out, help);
}

/* spec->more's text, verbatim in a no-fill block. */
static void man_more(FILE *out, const cli_spec_t *spec)
{
    char *text = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&text, &len);
    if (mem == NULL) {
        return;
    }
    spec->more(mem);
    if (fclose(mem) == 0 && text != NULL) {
        fputs(".PP\n.nf\n", out);
        roff(out, text);
        fputs(".fi\n", out);
    }
    free(text);
}

static void man_command(FILE *out, const cli_spec_t *spec)
{
    const cli_option_t *o;
    const char *line = spec->usage;
    fputs(".SS ", out);
    roff(out, spec->name);
    while (*line != '\0') {
        size_t len = strcspn(line, "\n");
        char form[512];
        snprintf(form, sizeof form, "gnp %s%s%.*s", spec->name, len > 0 ? " " : "", (int)len, line);
        fputs(".br\n.B ", out);
        roff(out, form);
        line += len + (line[len] == '\n');
    }
    fputs(".PP\n", out);
    roff(out, spec->about);
    for (o = spec->options; o->flag != CLI_F_COUNT; o++) {
        man_option(out, spec, o->flag, option_help(o));
    }
    man_option(out, spec, CLI_F_HELP, help_help);
    man_option(out, spec, CLI_F_VERSION, version_help);
    if (spec->after != NULL) {
        fputs(".PP\n", out);
        roff(out, spec->after);
    }
    if (spec->more != NULL) {
        man_more(out, spec);
    }
}

void cli_help_man(const cli_spec_t *const *specs, size_t n, FILE *out)
{
    size_t k;
    fprintf(out, ".\\\" GENERATED by gnp help --man from the commands' --help texts - do not edit.\n");
    fprintf(out, ".TH GNP 1 \"\" \"gnp %s\" \"GNP-TSRL\"\n", GNP_PROGRAM_VERSION);
    fputs(".SH NAME\ngnp \\- train, run and study GNP\\-TSRL controllers of a Khepera robot\n"
          ".SH SYNOPSIS\n.B gnp\n.I command\n.RI [ options ]\n.br\n.B gnp \\-\\-version\n"
          ".SH DESCRIPTION\n",
          out);
    roff(out, "GNP-TSRL is an embedded reinforcement-learning controller: a Genetic Network Programming "
              "graph whose choices two-stage Sarsa refines on-line. gnp is its host tool: a Khepera "
              "simulator on Box2D, the genetic-algorithm trainer, the implementation phase, genome export "
              "for the firmware, and sensor traces for the firmware's bit-identity checks.\n\n"
              "Every command spells a flag the same way; FLAGS lists them. Summaries go to standard "
              "output, diagnostics and progress to standard error.");
    fputs(".SH COMMANDS\n", out);
    for (k = 0; k < n; k++) {
        man_command(out, specs[k]);
    }
    fputs(".SH FLAGS\n", out);
    roff(out, "The same flag means the same in every command that takes it:");
    {
        unsigned f;
        for (f = 0; f < CLI_F_COUNT; f++) {
            char spelling[64];
            int any = 0;
            for (k = 0; k < n; k++) {
                any |= takes(specs[k], (cli_flag_t)f);
            }
            if (any) {
                cli_flag_spelling((cli_flag_t)f, 1, spelling, sizeof spelling);
                fputs(".TP\n.B ", out);
                roff(out, spelling + strspn(spelling, " "));
                roff(out, cli_flag_info((cli_flag_t)f)->meaning);
            }
        }
    }
    fputs(".SH FILES\n", out);
    roff(out, CLI_DATA_HELP);
    fputs(".SH ENVIRONMENT\n.TP\n.B GNP_DATA_DIR\n", out);
    roff(out, "the data directory, instead of the one gnp finds by itself (FILES).");
    fputs(".TP\n.B GNP_MPI_TIMEOUT\n", out);
    roff(out, "under mpirun: seconds rank 0 waits for a worker's answer before it stops the run naming "
              "that rank (default 600, or ten times the longest batch so far if longer; 0 waits for "
              "ever).");
    fputs(".SH EXIT STATUS\n", out);
    roff(out, "0 done; 1 the work failed (an I/O error, out of memory); 2 bad input (a flag, a "
              "configuration, genome or arena file, a run directory in the way): a message on standard "
              "error names the file, line, field or flag, and nothing is overwritten; 130 gnp train "
              "interrupted by SIGINT or SIGTERM, a checkpoint written. Every kind of bad input: "
              "docs/errors.md.");
    fputs(".SH SEE ALSO\n", out);
    roff(out, "The project's documentation, installed with it or in its source tree: docs/cli.md (this "
              "program), docs/install.md, docs/training.md, docs/simulator.md, docs/experiments.md, "
              "docs/firmware.md, docs/genome-format.md.");
}
