/* ga_log.c - log.csv (see ga_log.h). */
#include "ga/ga_log.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int ga_log_create(ga_log_t *log, const char *path, char *err, size_t err_len)
{
    int fd = open(path, O_WRONLY | O_CREAT | O_EXCL, 0644);
    log->f = NULL;
    if (fd < 0 || (log->f = fdopen(fd, "w")) == NULL) {
        snprintf(err, err_len, "%s: cannot create: %s", path, strerror(errno));
        if (fd >= 0) {
            close(fd);
        }
        return -1;
    }
    if (fputs(GA_LOG_HEADER, log->f) == EOF || fflush(log->f) != 0) {
        snprintf(err, err_len, "%s: cannot write: %s", path, strerror(errno));
        fclose(log->f);
        log->f = NULL;
        return -1;
    }
    return 0;
}

int ga_log_resume(ga_log_t *log, const char *path, uint64_t bytes, char *err, size_t err_len)
{
    struct stat st;
    char head[sizeof GA_LOG_HEADER];
    size_t n;
    log->f = fopen(path, "r+");
    if (log->f == NULL) {
        snprintf(err, err_len, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    n = fread(head, 1, sizeof head - 1, log->f);
    head[n] = '\0';
    if (fstat(fileno(log->f), &st) != 0 || strcmp(head, GA_LOG_HEADER) != 0 ||
        (uint64_t)st.st_size < bytes || bytes < sizeof GA_LOG_HEADER - 1) {
        snprintf(err, err_len, "%s: does not match the checkpoint (expected at least %" PRIu64
                 " bytes starting with the header row)", path, bytes);
        fclose(log->f);
        log->f = NULL;
        return -1;
    }
    if (ftruncate(fileno(log->f), (off_t)bytes) != 0 || fseeko(log->f, (off_t)bytes, SEEK_SET) != 0) {
        snprintf(err, err_len, "%s: cannot truncate: %s", path, strerror(errno));
        fclose(log->f);
        log->f = NULL;
        return -1;
    }
    return 0;
}

int ga_log_row(ga_log_t *log, const ga_log_row_t *row, char *err, size_t err_len)
{
    int rc = fprintf(log->f, "%" PRIu32 ",%" PRIu64 ",%.8f,%.8f,%.8f,%.3f,%.1f,%.0f\n", row->gen,
                     row->evaluations, row->stats.best, row->stats.mean, row->stats.std,
                     row->seconds, row->evals_per_s, row->steps_per_s);
    if (rc < 0 || fflush(log->f) != 0) {
        snprintf(err, err_len, "log.csv: cannot write: %s", strerror(errno));
        return -1;
    }
    return 0;
}

uint64_t ga_log_bytes(const ga_log_t *log)
{
    off_t pos = ftello(log->f);
    return pos < 0 ? 0 : (uint64_t)pos;
}

int ga_log_close(ga_log_t *log)
{
    int rc = 0;
    if (log->f != NULL) {
        rc = fclose(log->f);
        log->f = NULL;
    }
    return rc;
}
