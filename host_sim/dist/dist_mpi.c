/* dist_mpi.c - distributed evaluation over MPI (see dist_mpi.h). */
#include "dist/dist_mpi.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <mpi.h>

#include "dist/dist_wire.h"
#include "gnp/gnp_agent.h"

enum { TAG_SETUP = 1, TAG_READY, TAG_BATCH, TAG_REPLY, TAG_STOP };

#define HOST_MAX 256
#define DIST_TIMEOUT_DEFAULT_S 600.0
#define DIST_TIMEOUT_FACTOR 10.0
#define BUILD_MAX 256

struct dist {
    int rank, size;
    char build[BUILD_MAX];
    char host[HOST_MAX];
    unsigned *threads;       /* per rank, after dist_start */
    char (*hosts)[HOST_MAX]; /* per rank */
    bool started, stopped;
    bool broken;             /* a batch is half exchanged: only MPI_Abort ends it cleanly */
    uint32_t batch;
    dist_stats_t stats;
    /* Rank 0 gives up on a worker that has not answered a batch within
     * max(timeout_s, DIST_TIMEOUT_FACTOR x the longest batch so far): a
     * stopped or hung process would otherwise hold the run for ever. */
    double timeout_s;        /* GNP_MPI_TIMEOUT, 0 = wait for ever */
    double longest_batch_s;
    /* rank 0's scratch, grown as batches need */
    int *owner;              /* per job */
    sim_job_t *share;        /* rank 0's own jobs */
    size_t *share_index;
    gnp_genome_t **share_learned;
    gnp_agent_t *agents;
    size_t jobs_cap, agents_cap;
};

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

bool dist_launched(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"};
    size_t k;
    for (k = 0; k < sizeof vars / sizeof vars[0]; k++) {
        const char *v = getenv(vars[k]);
        if (v != NULL && v[0] != '\0') {
            return true;
        }
    }
    return false;
}

static void mpi_message(int code, char *out, size_t len)
{
    char text[MPI_MAX_ERROR_STRING];
    int n = 0;
    if (MPI_Error_string(code, text, &n) != MPI_SUCCESS) {
        snprintf(text, sizeof text, "MPI error %d", code);
    }
    snprintf(out, len, "%s", text);
}

dist_t *dist_init(const char *build, char *err, size_t err_len)
{
    dist_t *d;
    int provided = 0, rc;
    rc = MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
    if (rc != MPI_SUCCESS) {
        char m[MPI_MAX_ERROR_STRING];
        mpi_message(rc, m, sizeof m);
        snprintf(err, err_len, "MPI_Init: %s", m);
        return NULL;
    }
    d = calloc(1, sizeof *d);
    if (d == NULL) {
        snprintf(err, err_len, "out of memory");
        MPI_Abort(MPI_COMM_WORLD, 1);
        return NULL;
    }
    /* Errors come back as codes, so that messages can name the rank. */
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    MPI_Comm_rank(MPI_COMM_WORLD, &d->rank);
    MPI_Comm_size(MPI_COMM_WORLD, &d->size);
    snprintf(d->build, sizeof d->build, "%s", build);
    if (gethostname(d->host, sizeof d->host) != 0) {
        snprintf(d->host, sizeof d->host, "?");
    }
    d->host[sizeof d->host - 1] = '\0';
    d->stats.ranks = (uint32_t)d->size;
    d->timeout_s = DIST_TIMEOUT_DEFAULT_S;
    {
        const char *v = getenv("GNP_MPI_TIMEOUT");
        char *end = NULL;
        double t = v != NULL ? strtod(v, &end) : 0.0;
        if (v != NULL && (v[0] == '\0' || *end != '\0' || !(t >= 0.0 && t <= 1e7))) {
            snprintf(err, err_len, "GNP_MPI_TIMEOUT: '%s' is not a number of seconds in 0..1e7 (0: wait for ever)",
                     v);
            free(d); /* the caller exits: mpirun then stops the other ranks */
            return NULL;
        }
        if (v != NULL) {
            d->timeout_s = t;
        }
    }
    return d;
}

int dist_rank(const dist_t *d)
{
    return d->rank;
}

int dist_size(const dist_t *d)
{
    return d->size;
}

dist_stats_t dist_stats(const dist_t *d)
{
    return d->stats;
}

/* "rank 2 (node7)", or "rank 2" before its host is known. */
static const char *who(const dist_t *d, int rank, char *buf, size_t len)
{
    if (d->hosts != NULL && d->hosts[rank][0] != '\0') {
        snprintf(buf, len, "rank %d (%s)", rank, d->hosts[rank]);
    } else {
        snprintf(buf, len, "rank %d", rank);
    }
    return buf;
}

/* How long rank 0 waits for a worker to take a batch or answer it (0: for
 * ever). */
static double dist_wait_limit(const dist_t *d)
{
    double adaptive = DIST_TIMEOUT_FACTOR * d->longest_batch_s;
    if (d->timeout_s <= 0.0) {
        return 0.0;
    }
    return adaptive > d->timeout_s ? adaptive : d->timeout_s;
}

static double deadline_after(const dist_t *d, double t0)
{
    double limit = dist_wait_limit(d);
    return limit > 0.0 ? t0 + limit : 0.0;
}

/* Sleep between polls: from 10 us, doubling, to 1 ms. */
static void nap(long *ns)
{
    struct timespec ts;
    ts.tv_sec = 0;
    ts.tv_nsec = *ns;
    nanosleep(&ts, NULL);
    *ns = *ns < 500000 ? *ns * 2 : 1000000;
}

static void no_answer(dist_t *d, int rank, char *err, size_t err_len)
{
    char name[HOST_MAX + 32];
    snprintf(err, err_len,
             "%s: no answer in %.0f s (the longest batch so far took %.1f s): stopped or hung? "
             "The run stops; its last checkpoint is intact (GNP_MPI_TIMEOUT sets the limit)",
             who(d, rank, name, sizeof name), dist_wait_limit(d), d->longest_batch_s);
    d->broken = true; /* the worker may still answer: only an abort ends that cleanly */
}

/* Send b to dest, by the monotonic clock's deadline (0: for ever): a
 * large message waits for its receiver, so a stopped worker would hold a
 * blocking send for ever. */
static int send_buf(dist_t *d, const dist_buf_t *b, int dest, int tag, double deadline, char *err,
                    size_t err_len)
{
    int rc, done = 0;
    long ns = 10000;
    MPI_Request req;
    char name[HOST_MAX + 32];
    if (b->failed) {
        snprintf(err, err_len, "out of memory for a message to %s", who(d, dest, name, sizeof name));
        return -1;
    }
    if (b->len > (size_t)INT_MAX) {
        snprintf(err, err_len, "a message to %s of %zu bytes is larger than MPI can send at once",
                 who(d, dest, name, sizeof name), b->len);
        return -1;
    }
    rc = MPI_Isend(b->data, (int)b->len, MPI_BYTE, dest, tag, MPI_COMM_WORLD, &req);
    while (rc == MPI_SUCCESS && !done) {
        rc = MPI_Test(&req, &done, MPI_STATUS_IGNORE);
        if (rc == MPI_SUCCESS && !done) {
            if (deadline > 0.0 && now_s() > deadline) {
                /* The send stays pending: its receiver is stopped, and the
                 * broken run ends in MPI_Abort (no_answer). */
                no_answer(d, dest, err, err_len); /* NOLINT(clang-analyzer-optin.mpi.MPI-Checker): see above */
                return -1;
            }
            nap(&ns);
        }
    }
    if (rc != MPI_SUCCESS) { /* NOLINT(clang-analyzer-optin.mpi.MPI-Checker): a failed request has nothing to wait for */
        char m[MPI_MAX_ERROR_STRING];
        mpi_message(rc, m, sizeof m);
        snprintf(err, err_len, "%s: lost: sending to it failed: %s", who(d, dest, name, sizeof name), m);
        return -1;
    }
    if (d->rank == 0) {
        d->stats.bytes_sent += b->len;
    }
    return 0;
}

/* Wait for a message from src with tag, without spinning: MPI_Probe busy-
 * polls, which takes a core from whatever else runs there (the ranks' own
 * threads, another job) for as long as a worker waits for rank 0's GA or
 * rank 0 for the slowest worker.  Polling with sleeps that grow from 10 us
 * to 1 ms costs at most a millisecond of latency per message. */
static int probe_politely(int src, int tag, MPI_Status *st, double deadline, bool *timed_out)
{
    long ns = 10000;
    *timed_out = false;
    for (;;) {
        int flag = 0, rc = MPI_Iprobe(src, tag, MPI_COMM_WORLD, &flag, st);
        if (rc != MPI_SUCCESS || flag) {
            return rc;
        }
        if (deadline > 0.0 && now_s() > deadline) {
            *timed_out = true;
            return MPI_SUCCESS;
        }
        nap(&ns);
    }
}

/* Receive one message from src with tag (MPI_ANY_TAG: any; *tag_out gets
 * it) into a new buffer, waiting until the monotonic clock's deadline (0:
 * for ever).  0, or -1 with err. */
static int recv_msg(dist_t *d, int src, int tag, int *tag_out, unsigned char **data, size_t *len,
                    double deadline, char *err, size_t err_len)
{
    MPI_Status st;
    int count = 0, rc;
    bool timed_out;
    char name[HOST_MAX + 32];
    *data = NULL;
    *len = 0;
    rc = probe_politely(src, tag, &st, deadline, &timed_out);
    if (rc == MPI_SUCCESS && timed_out) {
        no_answer(d, src, err, err_len);
        return -1;
    }
    if (rc == MPI_SUCCESS) {
        rc = MPI_Get_count(&st, MPI_BYTE, &count);
    }
    if (rc == MPI_SUCCESS) {
        *data = malloc(count > 0 ? (size_t)count : 1);
        if (*data == NULL) {
            snprintf(err, err_len, "out of memory for a message of %d bytes from %s", count,
                     who(d, src, name, sizeof name));
            return -1;
        }
        rc = MPI_Recv(*data, count, MPI_BYTE, src, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    if (rc != MPI_SUCCESS) {
        char m[MPI_MAX_ERROR_STRING];
        mpi_message(rc, m, sizeof m);
        free(*data);
        *data = NULL;
        snprintf(err, err_len, "%s: lost: receiving from it failed: %s", who(d, src, name, sizeof name), m);
        return -1;
    }
    if (tag_out != NULL) {
        *tag_out = st.MPI_TAG;
    }
    *len = (size_t)count;
    if (d->rank == 0) {
        d->stats.bytes_received += (uint64_t)count;
    }
    return 0;
}

/* Run jobs[0..n) on pool; the jobs with learned[k] != NULL get their
 * agent's Q values stored there, as one process does (ga_eval.c). */
static int run_on_pool(dist_t *d, sim_pool_t *pool, sim_job_t *jobs, gnp_genome_t *const *learned,
                       size_t n)
{
    size_t k, want = 0, a = 0;
    for (k = 0; k < n; k++) {
        want += learned[k] != NULL;
    }
    if (want > d->agents_cap) {
        gnp_agent_t *p = realloc(d->agents, want * sizeof *p);
        if (p == NULL) {
            return -1;
        }
        d->agents = p;
        d->agents_cap = want;
    }
    for (k = 0; k < n; k++) {
        jobs[k].agent = learned[k] != NULL ? &d->agents[a++] : NULL;
    }
    sim_pool_run(pool, jobs, n);
    for (k = 0; k < n; k++) {
        if (learned[k] != NULL && jobs[k].status == SIM_EPISODE_OK) {
            gnp_agent_store_q(jobs[k].agent, learned[k]);
        }
        jobs[k].agent = NULL;
    }
    return 0;
}

/* ---- rank 0 ------------------------------------------------------------------------- */

int dist_start(dist_t *d, const sim_arena_t *arena, sim_ir_model_t ir, unsigned worker_threads,
               unsigned local_threads, char *err, size_t err_len)
{
    dist_buf_t b = {0};
    int r;
    double t0 = now_s();
    char name[HOST_MAX + 32];
    d->threads = calloc((size_t)d->size, sizeof *d->threads);
    d->hosts = calloc((size_t)d->size, sizeof *d->hosts);
    if (d->threads == NULL || d->hosts == NULL) {
        snprintf(err, err_len, "out of memory");
        return -1;
    }
    d->threads[0] = local_threads;
    snprintf(d->hosts[0], HOST_MAX, "%s", d->host);
    dist_put_u32(&b, DIST_MAGIC_SETUP);
    dist_put_u32(&b, DIST_PROTOCOL);
    dist_put_str(&b, d->build);
    dist_put_u32(&b, (uint32_t)ir);
    dist_put_u32(&b, worker_threads);
    dist_put_arena(&b, arena);
    d->broken = true; /* until every answer is in */
    for (r = 1; r < d->size; r++) {
        if (send_buf(d, &b, r, TAG_SETUP, deadline_after(d, t0), err, err_len) != 0) {
            dist_buf_free(&b);
            return -1;
        }
    }
    dist_buf_free(&b);
    d->stats.threads_total = local_threads;
    for (r = 1; r < d->size; r++) {
        unsigned char *data;
        size_t len;
        dist_reader_t rd;
        uint32_t magic, status, threads;
        char host[HOST_MAX], message[DIST_STR_MAX + 1];
        if (recv_msg(d, r, TAG_READY, NULL, &data, &len, deadline_after(d, t0), err, err_len) != 0) {
            return -1;
        }
        rd = dist_reader(data, len);
        magic = dist_get_u32(&rd);
        status = dist_get_u32(&rd);
        threads = dist_get_u32(&rd);
        dist_get_str(&rd, host, sizeof host);
        dist_get_str(&rd, message, sizeof message);
        free(data);
        if (magic != DIST_MAGIC_READY || !dist_reader_done(&rd)) {
            snprintf(err, err_len, "%s: a malformed answer to the setup", who(d, r, name, sizeof name));
            return -1;
        }
        snprintf(d->hosts[r], HOST_MAX, "%s", host);
        if (status != 0) {
            snprintf(err, err_len, "%s: %s", who(d, r, name, sizeof name), message);
            d->broken = false;
            return -1;
        }
        if (threads == 0) {
            snprintf(err, err_len, "%s: reports 0 threads", who(d, r, name, sizeof name));
            return -1;
        }
        d->threads[r] = threads;
        d->stats.threads_total += threads;
    }
    for (r = 0; r < d->size; r++) {
        int q = 0;
        while (q < r && strcmp(d->hosts[q], d->hosts[r]) != 0) {
            q++;
        }
        d->stats.hosts += q == r;
    }
    d->broken = false;
    d->started = true;
    return 0;
}

/* Grow rank 0's per-job scratch to n jobs. */
static int reserve(dist_t *d, size_t n)
{
    if (n <= d->jobs_cap) {
        return 0;
    }
    {
        int *owner = realloc(d->owner, n * sizeof *owner);
        sim_job_t *share = owner == NULL ? NULL : realloc(d->share, n * sizeof *share);
        size_t *index = share == NULL ? NULL : realloc(d->share_index, n * sizeof *index);
        gnp_genome_t **learned = index == NULL ? NULL : realloc(d->share_learned, n * sizeof *learned); /* NOLINT(bugprone-sizeof-expression): an array of pointers */
        if (owner != NULL) {
            d->owner = owner;
        }
        if (share != NULL) {
            d->share = share;
        }
        if (index != NULL) {
            d->share_index = index;
        }
        if (learned == NULL) {
            return -1;
        }
        d->share_learned = learned;
        d->jobs_cap = n;
    }
    return 0;
}

/* The weighted round robin of dist_mpi.h. */
static void assign(dist_t *d, size_t n)
{
    uint64_t total = d->stats.threads_total;
    size_t j;
    for (j = 0; j < n; j++) {
        uint64_t s = (uint64_t)j % total, acc = 0;
        int r = 0;
        while (s >= acc + d->threads[r]) {
            acc += d->threads[r];
            r++;
        }
        d->owner[j] = r;
    }
}

/* The batch message for worker r: its jobs in job order, then (the first
 * batch) rank 0's job `canary` as a check. */
static void pack_batch(dist_t *d, dist_buf_t *b, int r, const sim_job_t *jobs,
                       gnp_genome_t *const *learned, size_t n, size_t canary)
{
    size_t j, n_jobs = 0, n_genomes = 0, at_counts;
    const gnp_genome_t *last = NULL;
    dist_put_u32(b, DIST_MAGIC_BATCH);
    dist_put_u32(b, d->batch);
    at_counts = b->len;
    dist_put_u32(b, 0); /* n_genomes and n_jobs: filled in below */
    dist_put_u32(b, 0);
    /* Genomes first, each once per run of jobs that share it. */
    for (j = 0; j <= n; j++) {
        size_t k = j < n ? j : canary;
        if ((j < n && d->owner[j] != r) || (j == n && canary == (size_t)-1)) {
            continue;
        }
        if (jobs[k].episode.genome != last) {
            last = jobs[k].episode.genome;
            dist_put_genome(b, last);
            n_genomes++;
        }
    }
    last = NULL;
    n_genomes = 0;
    for (j = 0; j <= n; j++) {
        size_t k = j < n ? j : canary;
        if ((j < n && d->owner[j] != r) || (j == n && canary == (size_t)-1)) {
            continue;
        }
        if (jobs[k].episode.genome != last) {
            last = jobs[k].episode.genome;
            n_genomes++;
        }
        dist_put_u32(b, (uint32_t)k);
        dist_put_u32(b, (uint32_t)(n_genomes - 1));
        dist_put_u8(b, learned != NULL && learned[k] != NULL ? 1 : 0);
        dist_put_episode(b, &jobs[k].episode);
        n_jobs++;
    }
    if (!b->failed) {
        unsigned char *p = b->data + at_counts;
        uint32_t v[2] = {(uint32_t)n_genomes, (uint32_t)n_jobs};
        int i, k;
        for (i = 0; i < 2; i++) {
            for (k = 0; k < 4; k++) {
                p[4 * i + k] = (unsigned char)(v[i] >> (8 * k));
            }
        }
    }
}

/* Read worker r's reply into the jobs; the canary is compared with rank
 * 0's own outcome instead.  *compute_s: the worker's own time. */
static int unpack_reply(dist_t *d, int r, const unsigned char *data, size_t len, sim_job_t *jobs,
                        gnp_genome_t *const *learned, size_t n, size_t canary, double *compute_s,
                        char *err, size_t err_len)
{
    dist_reader_t rd = dist_reader(data, len);
    uint32_t magic, batch, status, n_jobs, k;
    char message[DIST_STR_MAX + 1], name[HOST_MAX + 32];
    size_t j = 0, expected = 0;
    magic = dist_get_u32(&rd);
    batch = dist_get_u32(&rd);
    status = dist_get_u32(&rd);
    *compute_s = dist_get_f64(&rd);
    dist_get_str(&rd, message, sizeof message);
    n_jobs = dist_get_u32(&rd);
    who(d, r, name, sizeof name);
    if (rd.failed || magic != DIST_MAGIC_REPLY || batch != d->batch) {
        snprintf(err, err_len, "%s: a malformed reply to batch %u", name, d->batch);
        return -1;
    }
    if (status != 0) {
        snprintf(err, err_len, "%s: %s", name, message);
        return -1;
    }
    for (k = 0; k < n; k++) {
        expected += d->owner[k] == r;
    }
    expected += canary != (size_t)-1;
    if (n_jobs != expected) {
        snprintf(err, err_len, "%s: replied with %u episodes, was given %zu", name, n_jobs, expected);
        return -1;
    }
    for (k = 0; k < n_jobs; k++) {
        uint32_t index = dist_get_u32(&rd);
        bool is_canary = k + 1 == n_jobs && canary != (size_t)-1;
        size_t want;
        if (is_canary) {
            want = canary;
        } else {
            while (j < n && d->owner[j] != r) {
                j++;
            }
            want = j++;
        }
        if (rd.failed || index != want) {
            snprintf(err, err_len, "%s: a malformed reply to batch %u (episode %u where %zu was due)",
                     name, d->batch, index, want);
            return -1;
        }
        if (is_canary) {
            /* The same episode on two ranks: the same bytes, or the
             * machines do not simulate alike. */
            size_t from = rd.pos;
            sim_job_t mine = jobs[index];
            gnp_genome_t copy;
            dist_buf_t own = {0};
            bool same;
            dist_get_outcome(&rd, &mine);
            if (!rd.failed && mine.status == SIM_EPISODE_OK && learned != NULL && learned[index] != NULL) {
                copy = *jobs[index].episode.genome;
                dist_get_q(&rd, &copy);
            }
            if (rd.failed) {
                snprintf(err, err_len, "%s: a malformed reply to batch %u (episode %u)", name,
                         d->batch, index);
                return -1;
            }
            dist_put_outcome(&own, &jobs[index]);
            if (jobs[index].status == SIM_EPISODE_OK && learned != NULL && learned[index] != NULL) {
                dist_put_q(&own, learned[index]);
            }
            same = !own.failed && own.len == rd.pos - from &&
                   memcmp(own.data, data + from, own.len) == 0;
            dist_buf_free(&own);
            if (!same) {
                snprintf(err, err_len,
                         "%s simulates differently from rank 0 (%s): the same episode gave another "
                         "outcome (another build, math library or CPU?); results would depend on "
                         "the machines, so the run stops",
                         name, d->host);
                return -1;
            }
            continue;
        }
        dist_get_outcome(&rd, &jobs[index]);
        if (!rd.failed && jobs[index].status == SIM_EPISODE_OK && learned != NULL &&
            learned[index] != NULL) {
            dist_get_q(&rd, learned[index]);
        }
        if (rd.failed) {
            snprintf(err, err_len, "%s: a malformed reply to batch %u (episode %u)", name, d->batch,
                     index);
            return -1;
        }
    }
    if (!dist_reader_done(&rd)) {
        snprintf(err, err_len, "%s: a malformed reply to batch %u (trailing bytes)", name, d->batch);
        return -1;
    }
    d->stats.jobs_remote += n_jobs - (canary != (size_t)-1);
    return 0;
}

int dist_run(dist_t *d, sim_pool_t *local, sim_job_t *jobs, gnp_genome_t *const *learned, size_t n,
             char *err, size_t err_len)
{
    double t0 = now_s(), own_s, slowest, sum;
    size_t j, mine = 0, canary = (size_t)-1;
    int r;
    if (!d->started || d->stopped) {
        snprintf(err, err_len, "distributed evaluation used before dist_start or after dist_stop");
        return -1;
    }
    for (j = 0; j < n; j++) {
        if (jobs[j].trace != NULL || jobs[j].episode.observer != NULL ||
            jobs[j].episode.controller != NULL || jobs[j].episode.genome == NULL) {
            snprintf(err, err_len, "episode %zu: traces, observers, controllers and missing genomes stay local",
                     j);
            return -1;
        }
    }
    if (n == 0) {
        return 0;
    }
    if (reserve(d, n) != 0) {
        snprintf(err, err_len, "out of memory for %zu episodes", n);
        return -1;
    }
    assign(d, n);
    if (d->batch == 0 && d->size > 1) {
        canary = 0; /* slot 0 is always rank 0's */
    }
    d->broken = true;
    for (r = 1; r < d->size; r++) {
        dist_buf_t b = {0};
        int rc;
        pack_batch(d, &b, r, jobs, learned, n, canary);
        rc = send_buf(d, &b, r, TAG_BATCH, deadline_after(d, t0), err, err_len);
        dist_buf_free(&b);
        if (rc != 0) {
            return -1;
        }
    }
    /* Rank 0's own share while the workers run theirs. */
    for (j = 0; j < n; j++) {
        if (d->owner[j] == 0) {
            d->share[mine] = jobs[j];
            d->share_index[mine] = j;
            d->share_learned[mine] = learned != NULL ? learned[j] : NULL;
            mine++;
        }
    }
    own_s = now_s();
    if (run_on_pool(d, local, d->share, d->share_learned, mine) != 0) {
        snprintf(err, err_len, "out of memory for %zu agents", mine);
        return -1;
    }
    own_s = now_s() - own_s;
    for (j = 0; j < mine; j++) {
        sim_job_t *job = &jobs[d->share_index[j]];
        job->result = d->share[j].result;
        job->fault = d->share[j].fault;
        job->status = d->share[j].status;
    }
    slowest = own_s;
    sum = own_s;
    for (r = 1; r < d->size; r++) {
        unsigned char *data;
        size_t len;
        double worker_s = 0.0;
        int rc;
        if (recv_msg(d, r, TAG_REPLY, NULL, &data, &len, deadline_after(d, t0), err, err_len) != 0) {
            return -1;
        }
        rc = unpack_reply(d, r, data, len, jobs, learned, n, canary, &worker_s, err, err_len);
        free(data);
        if (rc != 0) {
            /* The exchange is complete up to here; the other workers may
             * still be sending: only an abort ends that cleanly. */
            d->broken = r + 1 < d->size;
            return -1;
        }
        slowest = worker_s > slowest ? worker_s : slowest;
        sum += worker_s;
    }
    d->broken = false;
    d->batch++;
    d->stats.batches++;
    d->stats.wall_s += now_s() - t0;
    if (now_s() - t0 > d->longest_batch_s) {
        d->longest_batch_s = now_s() - t0;
    }
    d->stats.slowest_s += slowest;
    d->stats.mean_s += sum / d->size;
    return 0;
}

void dist_stop(dist_t *d)
{
    int r;
    dist_buf_t b = {0};
    char err[64];
    if (d == NULL || d->rank != 0 || d->stopped || d->broken) {
        return;
    }
    d->stopped = true;
    for (r = 1; r < d->size; r++) {
        if (send_buf(d, &b, r, TAG_STOP, deadline_after(d, now_s()), err, sizeof err) != 0) {
            d->broken = true;
            return;
        }
    }
}

/* ---- workers ------------------------------------------------------------------------ */

typedef struct {
    sim_arena_t *arena;
    sim_pool_t *pool;
    char refusal[DIST_STR_MAX + 1]; /* why this worker cannot serve, "" when it can */
} worker_t;

static int worker_setup(dist_t *d, worker_t *w, const unsigned char *data, size_t len)
{
    dist_reader_t rd = dist_reader(data, len);
    dist_buf_t b = {0};
    uint32_t magic, protocol, ir, threads;
    char build[BUILD_MAX + 1], err[128];
    int rc;
    magic = dist_get_u32(&rd);
    protocol = dist_get_u32(&rd);
    dist_get_str(&rd, build, sizeof build);
    ir = dist_get_u32(&rd);
    threads = dist_get_u32(&rd);
    if (w->arena == NULL) {
        w->arena = malloc(sizeof *w->arena);
    }
    if (w->arena == NULL) {
        snprintf(w->refusal, sizeof w->refusal, "out of memory");
    } else if (magic != DIST_MAGIC_SETUP || protocol != DIST_PROTOCOL) {
        snprintf(w->refusal, sizeof w->refusal,
                 "speaks protocol %u; rank 0 sent something else (protocol %u): another gnp?",
                 DIST_PROTOCOL, protocol);
    } else if (strcmp(build, d->build) != 0) {
        snprintf(w->refusal, sizeof w->refusal, "runs gnp %s, rank 0 runs gnp %s: give every rank the same build",
                 d->build, build);
    } else {
        dist_get_arena(&rd, w->arena);
        if (!dist_reader_done(&rd) || ir > (uint32_t)SIM_IR_KHEPERA2) {
            snprintf(w->refusal, sizeof w->refusal, "a malformed setup message");
        } else if (w->pool == NULL &&
                   (w->pool = sim_pool_create(w->arena, (sim_ir_model_t)ir, threads)) == NULL) {
            snprintf(w->refusal, sizeof w->refusal, "cannot start %u threads", threads);
        }
    }
    dist_put_u32(&b, DIST_MAGIC_READY);
    dist_put_u32(&b, w->refusal[0] != '\0');
    dist_put_u32(&b, w->pool != NULL ? sim_pool_threads(w->pool) : 0);
    dist_put_str(&b, d->host);
    dist_put_str(&b, w->refusal);
    rc = send_buf(d, &b, 0, TAG_READY, 0.0, err, sizeof err);
    dist_buf_free(&b);
    return rc;
}

static void reply_failure(dist_t *d, uint32_t batch, const char *message)
{
    dist_buf_t b = {0};
    char err[128];
    dist_put_u32(&b, DIST_MAGIC_REPLY);
    dist_put_u32(&b, batch);
    dist_put_u32(&b, 1);
    dist_put_f64(&b, 0.0);
    dist_put_str(&b, message);
    dist_put_u32(&b, 0);
    send_buf(d, &b, 0, TAG_REPLY, 0.0, err, sizeof err);
    dist_buf_free(&b);
}

static int worker_batch(dist_t *d, worker_t *w, const unsigned char *data, size_t len)
{
    dist_reader_t rd = dist_reader(data, len);
    uint32_t magic, batch, n_genomes, n_jobs, k;
    gnp_genome_t *genomes = NULL, *learned = NULL, **targets = NULL;
    sim_job_t *jobs = NULL;
    uint32_t *index = NULL;
    dist_buf_t b = {0};
    double t0;
    int rc = 0;
    char err[128];
    magic = dist_get_u32(&rd);
    batch = dist_get_u32(&rd);
    n_genomes = dist_get_u32(&rd);
    n_jobs = dist_get_u32(&rd);
    if (w->pool == NULL) {
        reply_failure(d, batch, w->refusal[0] ? w->refusal : "a batch before the setup");
        return 0;
    }
    /* Counts bounded by what the message can hold: a genome is at least 10
     * bytes, a job at least 9. */
    if (rd.failed || magic != DIST_MAGIC_BATCH || n_genomes > len / 10 || n_jobs > len / 9) {
        reply_failure(d, batch, "a malformed batch message");
        return 0;
    }
    genomes = calloc(n_genomes ? n_genomes : 1, sizeof *genomes);
    learned = calloc(n_jobs ? n_jobs : 1, sizeof *learned);
    targets = calloc(n_jobs ? n_jobs : 1, sizeof *targets); /* NOLINT(bugprone-sizeof-expression): an array of pointers */
    jobs = calloc(n_jobs ? n_jobs : 1, sizeof *jobs);
    index = calloc(n_jobs ? n_jobs : 1, sizeof *index);
    if (genomes == NULL || learned == NULL || targets == NULL || jobs == NULL || index == NULL) {
        reply_failure(d, batch, "out of memory for a batch");
        goto done;
    }
    for (k = 0; k < n_genomes; k++) {
        dist_get_genome(&rd, &genomes[k]);
    }
    for (k = 0; k < n_jobs && !rd.failed; k++) {
        uint32_t g;
        uint8_t want_q;
        index[k] = dist_get_u32(&rd);
        g = dist_get_u32(&rd);
        want_q = dist_get_u8(&rd);
        dist_get_episode(&rd, &jobs[k].episode);
        if (g >= n_genomes || want_q > 1) {
            rd.failed = true;
            break;
        }
        jobs[k].episode.genome = &genomes[g];
        if (want_q) {
            learned[k] = genomes[g];
            targets[k] = &learned[k];
        }
    }
    if (!dist_reader_done(&rd)) {
        reply_failure(d, batch, "a malformed batch message");
        goto done;
    }
    t0 = now_s();
    if (run_on_pool(d, w->pool, jobs, targets, n_jobs) != 0) {
        reply_failure(d, batch, "out of memory for the agents");
        goto done;
    }
    dist_put_u32(&b, DIST_MAGIC_REPLY);
    dist_put_u32(&b, batch);
    dist_put_u32(&b, 0);
    dist_put_f64(&b, now_s() - t0);
    dist_put_str(&b, "");
    dist_put_u32(&b, n_jobs);
    for (k = 0; k < n_jobs; k++) {
        dist_put_u32(&b, index[k]);
        dist_put_outcome(&b, &jobs[k]);
        if (targets[k] != NULL && jobs[k].status == SIM_EPISODE_OK) {
            dist_put_q(&b, targets[k]);
        }
    }
    if (b.failed) {
        reply_failure(d, batch, "out of memory for the reply");
    } else if (send_buf(d, &b, 0, TAG_REPLY, 0.0, err, sizeof err) != 0) {
        fprintf(stderr, "gnp train: rank %d (%s): %s\n", d->rank, d->host, err);
        rc = -1;
    }
done:
    dist_buf_free(&b);
    free(genomes);
    free(learned);
    free(targets);
    free(jobs);
    free(index);
    return rc;
}

int dist_serve(dist_t *d)
{
    worker_t w;
    int status = 1;
    char err[256];
    memset(&w, 0, sizeof w);
    for (;;) {
        unsigned char *data;
        size_t len;
        int tag = 0, rc;
        /* A worker waits for rank 0 for ever: rank 0's GA, checkpoints and
         * final validation take what they take, and a hung rank 0 shows on
         * its own progress line. */
        if (recv_msg(d, 0, MPI_ANY_TAG, &tag, &data, &len, 0.0, err, sizeof err) != 0) {
            fprintf(stderr, "gnp train: rank %d (%s): %s\n", d->rank, d->host, err);
            break;
        }
        if (tag == TAG_STOP) {
            free(data);
            status = 0;
            break;
        }
        if (tag == TAG_SETUP) {
            rc = worker_setup(d, &w, data, len);
        } else if (tag == TAG_BATCH) {
            rc = worker_batch(d, &w, data, len);
        } else {
            fprintf(stderr, "gnp train: rank %d (%s): an unknown message (tag %d) from rank 0\n", d->rank,
                    d->host, tag);
            rc = -1;
        }
        free(data);
        if (rc != 0) {
            break;
        }
    }
    if (w.pool != NULL) {
        sim_pool_destroy(w.pool);
    }
    free(w.arena);
    d->broken = status != 0;
    return status;
}

void dist_finish(dist_t *d, int status)
{
    if (d == NULL) {
        return;
    }
    if (d->broken) {
        /* Messages are in flight, or a peer is gone: MPI_Finalize could
         * wait for ever.  The launcher ends the other ranks. */
        MPI_Abort(MPI_COMM_WORLD, status != 0 ? status : 1);
    }
    dist_stop(d);
    MPI_Finalize();
    free(d->threads);
    free(d->hosts);
    free(d->owner);
    free(d->share);
    free(d->share_index);
    free(d->share_learned);
    free(d->agents);
    free(d);
}
