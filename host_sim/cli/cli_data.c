/* cli_data.c - see cli_data.h. */
/* realpath() is XSI. */
#define _XOPEN_SOURCE 700 /* NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp): POSIX's feature-test macro, the application's to define */

#include "cli/cli_data.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/cli.h"

/* The install layout's data directory, relative to the executable's
 * directory (PREFIX/bin -> PREFIX/share/gnp-tsrl). */
#define INSTALLED_DATA "../share/gnp-tsrl"

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

/* The running executable's directory, resolved (symlinks followed), or -1. */
static int exe_dir(char *out, size_t len)
{
    char buf[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    char *slash;
    if (n <= 0) {
        return -1;
    }
    buf[n] = '\0';
    slash = strrchr(buf, '/');
    if (slash == NULL || (size_t)(slash - buf) >= len) {
        return -1;
    }
    *slash = '\0';
    snprintf(out, len, "%s", slash == buf ? "/" : buf);
    return 0;
}

/* Whether two paths name the same existing directory. */
static int same_dir(const char *a, const char *b)
{
    struct stat sa, sb;
    return stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

static int found(const char *path, char *out, size_t len)
{
    char *real = realpath(path, NULL);
    int ok = real != NULL && strlen(real) < len;
    if (ok) {
        snprintf(out, len, "%s", real);
    }
    free(real);
    return ok;
}

int cli_data_dir(const char *cmd, char *out, size_t len)
{
    const char *env = getenv("GNP_DATA_DIR");
    char dir[PATH_MAX], installed[PATH_MAX + sizeof INSTALLED_DATA + 1];
    if (env != NULL && env[0] != '\0') {
        if (!is_dir(env) || !found(env, out, len)) {
            fprintf(stderr, "gnp %s: GNP_DATA_DIR=%s: not a directory\n", cmd, env);
            return CLI_BAD_INPUT;
        }
        return 0;
    }
    if (exe_dir(dir, sizeof dir) != 0) {
        fprintf(stderr, "gnp %s: cannot tell where the gnp executable is (/proc/self/exe) to find its data: "
                        "set GNP_DATA_DIR (docs/install.md)\n",
                cmd);
        return CLI_BAD_INPUT;
    }
    snprintf(installed, sizeof installed, "%s/%s", dir, INSTALLED_DATA);
    if (is_dir(installed) && found(installed, out, len)) {
        return 0;
    }
#if defined(GNP_BUILD_DIR) && defined(GNP_SOURCE_DIR)
    /* The build tree: the executable in the directory it was built in. */
    if (same_dir(dir, GNP_BUILD_DIR) && is_dir(GNP_SOURCE_DIR) && found(GNP_SOURCE_DIR, out, len)) {
        return 0;
    }
#else
    (void)same_dir;
#endif
    fprintf(stderr, "gnp %s: cannot find the data directory (arenas, presets): GNP_DATA_DIR is not set, "
                    "there is no %s, and %s is not the build directory of a source tree; set GNP_DATA_DIR or "
                    "run make install (docs/install.md)\n",
            cmd, installed, dir);
    return CLI_BAD_INPUT;
}

int cli_data_path(const char *cmd, const char *rel, char *out, size_t len)
{
    char dir[PATH_MAX];
    if (cli_data_dir(cmd, dir, sizeof dir) != 0) {
        return CLI_BAD_INPUT;
    }
    if ((size_t)snprintf(out, len, "%s/%s", dir, rel) >= len) {
        fprintf(stderr, "gnp %s: %s/%s: path too long\n", cmd, dir, rel);
        return CLI_BAD_INPUT;
    }
    return 0;
}

/* The names of dir's *.arena files, on stderr. */
/* The shipped arenas' names, sorted (readdir's order is the file
 * system's, so the message would differ between machines). */
static int is_arena(const struct dirent *e)
{
    size_t n = strlen(e->d_name);
    return n > 6 && strcmp(e->d_name + n - 6, ".arena") == 0;
}

static void list_arenas(const char *dir)
{
    struct dirent **list;
    int k, n = scandir(dir, &list, is_arena, alphasort);
    for (k = 0; k < n; k++) {
        fprintf(stderr, " %.*s", (int)(strlen(list[k]->d_name) - 6), list[k]->d_name);
        free(list[k]);
    }
    if (n >= 0) {
        free(list);
    }
}

int cli_data_arena(const char *cmd, const char *value, char *out, size_t len)
{
    char rel[NAME_MAX + sizeof CLI_DATA_ARENAS + 8], dir[PATH_MAX + sizeof CLI_DATA_ARENAS + 1];
    struct stat st;
    if (strchr(value, '/') != NULL || strchr(value, '.') != NULL || value[0] == '\0') {
        if (strlen(value) >= len) {
            fprintf(stderr, "gnp %s: --arena: path too long\n", cmd);
            return CLI_BAD_INPUT;
        }
        snprintf(out, len, "%s", value);
        return 0;
    }
    if (strlen(value) > NAME_MAX - 6) {
        fprintf(stderr, "gnp %s: --arena: name too long\n", cmd);
        return CLI_BAD_INPUT;
    }
    snprintf(rel, sizeof rel, CLI_DATA_ARENAS "/%s.arena", value);
    if (cli_data_path(cmd, rel, out, len) != 0) {
        return CLI_BAD_INPUT;
    }
    if (stat(out, &st) != 0) {
        snprintf(dir, sizeof dir, "%.*s", (int)(strlen(out) - strlen(value) - 7), out);
        fprintf(stderr, "gnp %s: --arena %s: no shipped arena of that name in %s (there are:", cmd, value, dir);
        list_arenas(dir);
        fprintf(stderr, ")\n");
        return CLI_BAD_INPUT;
    }
    return 0;
}
