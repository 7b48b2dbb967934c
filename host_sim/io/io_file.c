/* io_file.c - whole-file reads and atomic writes (see io_file.h). */
/* realpath() is XSI: ask for it beside the POSIX the build selects. */
#define _XOPEN_SOURCE 700 /* NOLINT(bugprone-reserved-identifier,cert-dcl37-c,cert-dcl51-cpp): POSIX's feature-test macro, the application's to define */
#include "io/io_file.h"

#include <errno.h>
#include <stdarg.h>
#include <dirent.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int fail_errno(char *err, size_t err_len, const char *path, const char *what, int e)
{
    if (err != NULL && err_len > 0) {
        snprintf(err, err_len, "%s: %s: %s", path, what, strerror(e));
    }
    return -1;
}

void io_set_err(char *err, size_t err_len, const char *fmt, ...)
{
    va_list ap;
    if (err == NULL || err_len == 0) {
        return;
    }
    va_start(ap, fmt);
    vsnprintf(err, err_len, fmt, ap);
    va_end(ap);
}

/* Room for n more bytes and the terminator; false once out of memory. */
static bool strbuf_reserve(io_strbuf_t *sb, size_t n)
{
    if (sb->oom) {
        return false;
    }
    if (sb->len + n + 1 > sb->cap) {
        size_t ncap = sb->cap == 0 ? 4096 : sb->cap;
        char *nbuf;
        while (sb->len + n + 1 > ncap) {
            ncap *= 2;
        }
        nbuf = realloc(sb->buf, ncap);
        if (nbuf == NULL) {
            sb->oom = true;
            return false;
        }
        sb->buf = nbuf;
        sb->cap = ncap;
    }
    return true;
}

void io_strbuf_putn(io_strbuf_t *sb, const char *s, size_t n)
{
    if (!strbuf_reserve(sb, n)) {
        return;
    }
    memcpy(sb->buf + sb->len, s, n);
    sb->len += n;
    sb->buf[sb->len] = '\0';
}

void io_strbuf_puts(io_strbuf_t *sb, const char *s)
{
    io_strbuf_putn(sb, s, strlen(s));
}

void io_strbuf_printf(io_strbuf_t *sb, const char *fmt, ...)
{
    va_list ap;
    int n;
    va_start(ap, fmt);
    n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (n < 0) {
        sb->oom = true;
    }
    if (sb->oom || !strbuf_reserve(sb, (size_t)n)) {
        return;
    }
    va_start(ap, fmt);
    vsnprintf(sb->buf + sb->len, (size_t)n + 1, fmt, ap);
    va_end(ap);
    sb->len += (size_t)n;
}

/* Open an input file for reading, refusing anything but a regular file
 * before reading a byte: a FIFO would block forever (open itself blocks
 * until a writer comes, hence O_NONBLOCK), a device could stream without
 * end, and a directory reads as an error far from its cause. */
static FILE *open_regular(const char *path, char *err, size_t err_len)
{
    struct stat st;
    FILE *f;
    int flags, fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        fail_errno(err, err_len, path, "cannot open", errno);
        return NULL;
    }
    if (fstat(fd, &st) != 0) {
        fail_errno(err, err_len, path, "cannot open", errno);
        close(fd);
        return NULL;
    }
    if (!S_ISREG(st.st_mode)) {
        io_set_err(err, err_len, "%s: cannot read: %s, not a regular file", path,
                   S_ISDIR(st.st_mode) ? "a directory" : S_ISFIFO(st.st_mode) ? "a FIFO"
                   : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device" : "a special file");
        close(fd);
        return NULL;
    }
    flags = fcntl(fd, F_GETFL);
    if (flags < 0 || fcntl(fd, F_SETFL, flags & ~O_NONBLOCK) != 0 || (f = fdopen(fd, "rb")) == NULL) {
        fail_errno(err, err_len, path, "cannot open", errno);
        close(fd);
        return NULL;
    }
    return f;
}

int io_file_read(const char *path, size_t max_len, char **data, size_t *len, char *err,
                 size_t err_len)
{
    FILE *f;
    char *buf = NULL;
    size_t cap = 0, n = 0;

    *data = NULL;
    *len = 0;
    f = open_regular(path, err, err_len);
    if (f == NULL) {
        return -1;
    }
    for (;;) {
        size_t got;
        if (cap - n < 4096) {
            size_t ncap = cap == 0 ? 16384 : cap * 2;
            char *nbuf;
            if (n > max_len) {
                fclose(f);
                free(buf);
                if (err != NULL && err_len > 0) {
                    snprintf(err, err_len, "%s: larger than %zu bytes, not a data file of ours",
                             path, max_len);
                }
                return -1;
            }
            nbuf = realloc(buf, ncap + 1);
            if (nbuf == NULL) {
                fclose(f);
                free(buf);
                return fail_errno(err, err_len, path, "cannot read", ENOMEM);
            }
            buf = nbuf;
            cap = ncap;
        }
        got = fread(buf + n, 1, cap - n, f);
        n += got;
        if (got == 0) {
            break;
        }
    }
    if (ferror(f)) {
        int e = errno;
        fclose(f);
        free(buf);
        return fail_errno(err, err_len, path, "cannot read", e);
    }
    fclose(f);
    if (n > max_len) {
        free(buf);
        if (err != NULL && err_len > 0) {
            snprintf(err, err_len, "%s: larger than %zu bytes, not a data file of ours", path,
                     max_len);
        }
        return -1;
    }
    buf[n] = '\0';
    *data = buf;
    *len = n;
    return 0;
}

/* "dir/name" -> "dir/.name.tmp.XXXXXX" (mkstemp's template). */
#define TEMP_SUFFIX ".tmp."
#define TEMP_RANDOM 6 /* mkstemp's XXXXXX */
static char *temp_template(const char *path)
{
    const char *slash = strrchr(path, '/');
    size_t dir_len = slash == NULL ? 0 : (size_t)(slash - path) + 1;
    const char *base = path + dir_len;
    size_t n = strlen(path) + 16;
    char *t = malloc(n);
    if (t != NULL) {
        snprintf(t, n, "%.*s.%s" TEMP_SUFFIX "XXXXXX", (int)dir_len, path, base);
    }
    return t;
}

int io_file_remove_stale_temps(const char *path, char *err, size_t err_len)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash == NULL ? path : slash + 1;
    size_t base_len = strlen(base), dir_len = slash == NULL ? 0 : (size_t)(slash - path) + 1;
    char dir[4096], victim[4096 + 256];
    struct dirent *e;
    DIR *d;
    int removed = 0;
    if (dir_len >= sizeof dir) {
        io_set_err(err, err_len, "%s: path too long", path);
        return -1;
    }
    snprintf(dir, sizeof dir, "%.*s", (int)dir_len, dir_len == 0 ? "." : path);
    d = opendir(dir);
    if (d == NULL) {
        return fail_errno(err, err_len, dir, "cannot list", errno);
    }
    while ((e = readdir(d)) != NULL) {
        const char *n = e->d_name;
        size_t len = strlen(n);
        if (len != 1 + base_len + strlen(TEMP_SUFFIX) + TEMP_RANDOM || n[0] != '.' ||
            strncmp(n + 1, base, base_len) != 0 ||
            strncmp(n + 1 + base_len, TEMP_SUFFIX, strlen(TEMP_SUFFIX)) != 0) {
            continue;
        }
        snprintf(victim, sizeof victim, "%s%s", dir_len == 0 ? "" : dir, n);
        if (unlink(victim) != 0 && errno != ENOENT) {
            int e2 = errno;
            closedir(d);
            return fail_errno(err, err_len, victim, "cannot remove", e2);
        }
        removed++;
    }
    closedir(d);
    return removed;
}

/* Make the rename durable: fsync the directory that holds path.  Best
 * effort: some file systems refuse to fsync a directory. */
static void sync_parent_dir(const char *path)
{
    const char *slash = strrchr(path, '/');
    char *dir;
    int fd;
    if (slash == NULL) {
        dir = strdup(".");
    } else if (slash == path) {
        dir = strdup("/");
    } else {
        dir = strndup(path, (size_t)(slash - path));
    }
    if (dir == NULL) {
        return;
    }
    fd = open(dir, O_RDONLY);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
    free(dir);
}

/* Write all of data to fd (EINTR retried).  0, or -1 with errno set. */
static int write_all(int fd, const char *p, size_t len)
{
    size_t done = 0;
    while (done < len) {
        ssize_t w = write(fd, p + done, len - done);
        if (w < 0) {
            if (errno == EINTR) {
                continue;
            }
            return -1;
        }
        done += (size_t)w;
    }
    return 0;
}

/* "-", a character device, a FIFO or a socket: written in place, streaming
 * (there is nothing to replace atomically, and renaming over /dev/null
 * would destroy it). */
static int write_in_place(const char *path, const void *data, size_t len, char *err, size_t err_len)
{
    int fd = strcmp(path, "-") == 0 ? STDOUT_FILENO : open(path, O_WRONLY | O_CLOEXEC);
    int e;
    if (fd < 0) {
        return fail_errno(err, err_len, path, "cannot open", errno);
    }
    if (write_all(fd, data, len) != 0 || (fd == STDOUT_FILENO ? 0 : close(fd)) != 0) {
        e = errno;
        if (fd != STDOUT_FILENO) {
            close(fd);
        }
        return fail_errno(err, err_len, path, "cannot write", e);
    }
    return 0;
}

int io_file_write_atomic(const char *path, const void *data, size_t len, char *err,
                         size_t err_len)
{
    char *tmp, *resolved = NULL;
    int fd, e, rc;
    struct stat st;

    if (strcmp(path, "-") == 0) {
        return write_in_place(path, data, len, err, err_len);
    }
    /* A symlink is followed: its target is what gets replaced. */
    if (lstat(path, &st) == 0 && S_ISLNK(st.st_mode)) {
        resolved = realpath(path, NULL);
        if (resolved == NULL) {
            return fail_errno(err, err_len, path, "cannot follow the symlink", errno);
        }
    }
    if (stat(resolved != NULL ? resolved : path, &st) == 0 && !S_ISREG(st.st_mode)) {
        if (S_ISDIR(st.st_mode)) {
            free(resolved);
            return fail_errno(err, err_len, path, "cannot write", EISDIR);
        }
        rc = write_in_place(resolved != NULL ? resolved : path, data, len, err, err_len);
        free(resolved);
        return rc;
    }
    if (resolved != NULL) {
        rc = io_file_write_atomic(resolved, data, len, err, err_len);
        free(resolved);
        return rc;
    }
    tmp = temp_template(path);
    if (tmp == NULL) {
        return fail_errno(err, err_len, path, "cannot write", ENOMEM);
    }
    fd = mkstemp(tmp);
    if (fd < 0) {
        e = errno;
        free(tmp);
        return fail_errno(err, err_len, path, "cannot create a temporary file beside it", e);
    }
    if (write_all(fd, data, len) != 0) {
        goto fail;
    }
    if (fchmod(fd, 0644) != 0 || fsync(fd) != 0) {
        goto fail;
    }
    if (close(fd) != 0) {
        fd = -1;
        goto fail;
    }
    fd = -1;
    if (rename(tmp, path) != 0) {
        goto fail;
    }
    free(tmp);
    sync_parent_dir(path);
    return 0;

fail:
    e = errno;
    if (fd >= 0) {
        close(fd);
    }
    unlink(tmp);
    free(tmp);
    return fail_errno(err, err_len, path, "cannot write", e);
}

int io_file_check_writable(const char *path, char *err, size_t err_len)
{
    const char *slash;
    char *dir;
    struct stat st;
    int ok;
    if (path == NULL || path[0] == '\0') {
        io_set_err(err, err_len, "an empty output path");
        return -1;
    }
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        io_set_err(err, err_len, "%s: is a directory, not a file to write", path);
        return -1;
    }
    slash = strrchr(path, '/');
    dir = slash == NULL ? strdup(".") : (slash == path ? strdup("/") : strndup(path, (size_t)(slash - path)));
    if (dir == NULL) {
        io_set_err(err, err_len, "%s: out of memory", path);
        return -1;
    }
    if (stat(dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
        io_set_err(err, err_len, "%s: cannot write: directory %s does not exist", path, dir);
        free(dir);
        return -1;
    }
    ok = access(dir, W_OK | X_OK) == 0;
    if (!ok) {
        io_set_err(err, err_len, "%s: cannot write: directory %s is not writable", path, dir);
    }
    free(dir);
    return ok ? 0 : -1;
}

/* The directory part of path ("." for a bare name) and its last name. */
static int split_path(const char *path, struct stat *dir, const char **base)
{
    const char *slash = strrchr(path, '/');
    char *d;
    int rc;
    *base = slash == NULL ? path : slash + 1;
    d = slash == NULL ? strdup(".") : (slash == path ? strdup("/") : strndup(path, (size_t)(slash - path)));
    if (d == NULL) {
        return -1;
    }
    rc = stat(d, dir);
    free(d);
    return rc;
}

int io_file_same(const char *a, const char *b)
{
    struct stat sa, sb;
    const char *base_a, *base_b;
    int exists_a, exists_b;
    if (a == NULL || b == NULL) {
        return 0;
    }
    exists_a = stat(a, &sa) == 0;
    exists_b = stat(b, &sb) == 0;
    if (exists_a && exists_b) {
        return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    }
    if (exists_a || exists_b) {
        return 0;
    }
    /* Two outputs not written yet: the same name in the same directory. */
    if (split_path(a, &sa, &base_a) != 0 || split_path(b, &sb, &base_b) != 0) {
        return 0;
    }
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino && strcmp(base_a, base_b) == 0 &&
           base_a[0] != '\0';
}
