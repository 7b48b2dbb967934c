/*
 * io_file.h - whole-file reads and atomic writes for the host's data files
 * (genome files, exported headers).
 *
 * An atomic write goes to a temporary file in the target's own directory
 * (same file system, so rename() is atomic), is flushed to disk, then renamed
 * over the target: a reader sees the old file or the new one, never half a
 * file, and a failed write leaves the old file untouched.
 *
 * Errors: every function returns 0 on success and -1 on failure with a
 * message in err that names the path ("<path>: <what>: <strerror>").
 */
#ifndef IO_FILE_H
#define IO_FILE_H

#include <stdbool.h>
#include <stddef.h>

/* printf into a caller's error buffer (nothing when err is NULL or
 * err_len 0): the one way host modules fill their `err` arguments. */
void io_set_err(char *err, size_t err_len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

/* A growing NUL-terminated string for writing files in memory before
 * io_file_write_atomic().  Start from {0}; after an allocation failure oom
 * stays set and every call is a no-op, so callers check once at the end
 * (then free buf, which may be NULL). */
typedef struct {
    char *buf;
    size_t len;
    size_t cap;
    bool oom;
} io_strbuf_t;

void io_strbuf_putn(io_strbuf_t *sb, const char *s, size_t n);
void io_strbuf_puts(io_strbuf_t *sb, const char *s);
void io_strbuf_printf(io_strbuf_t *sb, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Read the whole file into a new NUL-terminated buffer (free() it).
 * Only a regular file is read (a FIFO would block, a device stream without
 * end); files longer than max_len bytes are refused: data files are small,
 * and a cap keeps a wrong path (a log) from eating memory. */
int io_file_read(const char *path, size_t max_len, char **data, size_t *len, char *err,
                 size_t err_len);

/* Replace path with exactly len bytes of data, atomically (see above).  The
 * new file gets mode 0644.  Only a regular file (or a missing path) is
 * replaced: "-" is standard output, and a character device, FIFO or socket
 * is written in place (streaming; /dev/null stays /dev/null).  A symlink is
 * followed and its target replaced.  Any write error (ENOSPC on /dev/full,
 * say) is reported. */
int io_file_write_atomic(const char *path, const void *data, size_t len, char *err,
                         size_t err_len);

/* Remove the temporary files io_file_write_atomic(path, ...) leaves when
 * it is killed between creating and renaming one (kill -9): the caller
 * must know that no other writer of path is running (gnp train holds its
 * run directory's lock).  Returns the number removed, or -1 with err. */
int io_file_remove_stale_temps(const char *path, char *err, size_t err_len);

/* Whether io_file_write_atomic(path, ...) can succeed, checked before any
 * work so that a long run does not fail at its end: path is not empty and
 * not a directory, and its directory exists and is writable.  0, or -1
 * with "path: why" in err. */
int io_file_check_writable(const char *path, char *err, size_t err_len);

/* 1 when a and b name the same existing file (same device and inode,
 * whatever the spelling or links), or, when neither exists yet, the same
 * name in the same directory; else 0.  An output that would replace one of
 * the command's own inputs or another of its outputs is refused before
 * anything runs. */
int io_file_same(const char *a, const char *b);

#endif /* IO_FILE_H */
