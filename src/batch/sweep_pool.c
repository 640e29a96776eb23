/* sweep_pool.c - running sweep points on forked workers (sweep.h).
 *
 * The parent forks `jobs` workers once.  Each worker reads point indices from its own
 * task pipe, computes the point, stores its row file itself (sweep_store.c) and reports
 * {point, ok} on the one result pipe shared by all workers (messages shorter than
 * PIPE_BUF, so writes never interleave).  The parent keeps two points queued per worker,
 * so workers never wait for it.  A worker that dies while computing a point (a crash in
 * a model, the OOM killer) gets that point stored as failed by the parent, and is
 * replaced; a point queued behind it is handed out again.  SIGINT / SIGTERM / SIGHUP set
 * bp_sweep_stop_signal: the parent stops dispatching, terminates the workers and returns
 * 128 + signal; every finished point is already stored, so --resume loses nothing. */
#include "run/blasthreads.h"
#include "io/status.h"
#include "batch/sweep.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#ifdef __GLIBC__
#include <malloc.h>
#endif

#define QUEUE_DEPTH 2

volatile sig_atomic_t bp_sweep_stop_signal = 0;

double bp_sweep_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

long *bp_sweep_todo(const bp_sweep_plan *p, const bp_sweep_opts *o, long *n,
                    bp_sweep_stats *st)
{
    long *todo = malloc((size_t)(p->n_points > 0 ? p->n_points : 1) * sizeof(long));
    *n = 0;
    if (!todo) return NULL;
    char *line = malloc(BP_SWEEP_LINE_MAX), *prow = malloc(BP_SWEEP_LINE_MAX);
    if (!line || !prow) { free(todo); free(line); free(prow); return NULL; }
    int pfd = bp_sweep_store_points(o->dir), ncols = bp_sweep_ncols(p);
    long n_bad = 0;
    for (long i = 0; i < p->n_points; ++i) {
        if (!bp_sweep_selected(p, o, i)) continue;
        st->selected++;
        int ok = 0;
        char why[300];
        int g = bp_sweep_store_get_at(pfd, p->fingerprint, i, &ok, line, BP_SWEEP_LINE_MAX,
                                      why, sizeof why);
        if (g == 1 && (bp_sweep_plan_row(p, i, prow, BP_SWEEP_LINE_MAX) ||
                       bp_sweep_row_check(line, ncols, prow, ok, why, sizeof why)))
            g = -1;
        if (g < 0 && ++n_bad <= 10)
            fprintf(stderr, "bpsim sweep: point %ld: the stored %s/points/p%08ld.csv %s: "
                    "computing it again\n", i, o->dir, i, why);
        if (g == 1) {
            st->stored_before++;
            if (o->resume && (ok || !o->retry_failed)) {
                st->skipped++;
                if (!ok) st->skipped_failed++;
                continue;
            }
        }
        todo[(*n)++] = i;
    }
    if (n_bad > 10)
        fprintf(stderr, "bpsim sweep: %ld damaged point files in all: computing them again\n",
                n_bad);
    if (pfd >= 0) close(pfd);
    free(line);
    free(prow);
    return todo;
}

/* --- progress ------------------------------------------------------------------- */

void bp_sweep_progress_start(bp_sweep_progress *pr, long total, long skipped,
                             long skipped_failed, long todo, int tty)
{
    memset(pr, 0, sizeof *pr);
    pr->total = total;
    pr->done = skipped;
    pr->failed = skipped_failed;
    pr->todo = todo;
    pr->tty = tty;
    pr->t0_s = bp_sweep_now_s();
    pr->last_s = -1e9;
}

void bp_sweep_progress_point(bp_sweep_progress *pr, int ok)
{
    pr->done++;
    pr->ran++;
    if (!ok) pr->failed++;
    bp_sweep_progress_draw(pr, 0);
}

static void clock_text(double s, char *buf, size_t len)
{
    long t = (long)(s + 0.5);
    if (t >= 3600) snprintf(buf, len, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    else snprintf(buf, len, "%ld:%02ld", t / 60, t % 60);
}

void bp_sweep_progress_draw(bp_sweep_progress *pr, int final)
{
    if (!pr->tty) return;
    double now = bp_sweep_now_s();
    if (!final && now - pr->last_s < 0.2) return;
    pr->last_s = now;
    enum { W = 28 };
    char bar[W + 1];
    long filled = pr->total ? (long)((double)W * pr->done / pr->total) : W;
    for (int i = 0; i < W; ++i) bar[i] = i < filled ? '#' : '-';
    bar[W] = 0;
    char el[32], eta[32] = "--:--";
    double elapsed = now - pr->t0_s;
    clock_text(elapsed, el, sizeof el);
    if (pr->ran > 0) clock_text(elapsed / pr->ran * (double)(pr->todo - pr->ran), eta, sizeof eta);
    fprintf(stderr, "\r[%s] %ld/%ld points, %ld failed, %s elapsed, ETA %s  ", bar, pr->done,
            pr->total, pr->failed, el, eta);
    if (final) fputc('\n', stderr);
    fflush(stderr);
}

/* --- workers -------------------------------------------------------------------- */

typedef struct {
    long point;
    int ok;        /* 1 ok, 0 failed                          */
    int io;        /* 1: the row could not be stored           */
} result_msg;

typedef struct {
    pid_t pid;
    int task_fd;                 /* write end; -1 when closed */
    long queue[QUEUE_DEPTH];     /* points handed out, oldest first */
    int queued;
} worker;

static int write_all(int fd, const void *buf, size_t n)
{
    const char *s = buf;
    while (n) {
        ssize_t w = write(fd, s, n);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return -1;
        s += w;
        n -= (size_t)w;
    }
    return 0;
}

void bp_sweep_worker_memory(void)
{
#ifdef __GLIBC__
    /* every point allocates and frees the same large history tables: keep the memory
     * (no heap trimming, no mmap per table) instead of faulting it in again per point;
     * this cut the kernel time of exact-path points ~6x (docs/batch.md, throughput) */
    mallopt(M_TRIM_THRESHOLD, 256 << 20);
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
#endif
}

static void worker_main(const bp_sweep_plan *p, const bp_sweep_opts *o, int task_fd,
                        int res_fd, pid_t parent)
{
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGHUP, SIG_DFL);
    signal(SIGPIPE, SIG_DFL);
#ifdef __linux__
    prctl(PR_SET_PDEATHSIG, SIGTERM);   /* no orphan keeps computing if the parent dies */
#endif
    if (getppid() != parent) _exit(0);
    bp_sweep_worker_memory();
    bp_blas_single_thread();            /* small dense LAPACK calls: no BLAS threads */
    bp_sweep_cache *k = bp_sweep_cache_new();
    char *line = malloc(BP_SWEEP_LINE_MAX);
    char err[1024];
    if (!k || !line) _exit(70);
    for (;;) {
        long i;
        ssize_t r = read(task_fd, &i, sizeof i);
        if (r < 0 && errno == EINTR) continue;
        if (r != (ssize_t)sizeof i || i < 0) break;
        int ok = bp_sweep_run_point(p, i, k, o->keep_histories ? o->dir : NULL, line,
                                    BP_SWEEP_LINE_MAX);
        if (ok < 0) {
            ok = 0;
            bp_sweep_failed_row(p, i, "internal: the result row is longer than "
                                "BP_SWEEP_LINE_MAX (shorten the --vary values)", line,
                                BP_SWEEP_LINE_MAX);
        }
        result_msg m = {i, ok, 0};
        if (bp_sweep_store_put(o->dir, p->fingerprint, i, ok, line, o->do_fsync, err, sizeof err)) {
            fprintf(stderr, "bpsim: %s\n", err);
            m.io = 1;
        }
        if (write_all(res_fd, &m, sizeof m)) break;
    }
    free(line);
    bp_sweep_cache_free(k);
    _exit(0);
}

static int spawn(worker *w, int slot, worker *all, int n_all, int res_pipe[2],
                 const bp_sweep_plan *p, const bp_sweep_opts *o)
{
    int tp[2];
    if (pipe(tp)) return -1;
    fflush(stdout);
    fflush(stderr);
    pid_t parent = getpid();
    pid_t pid = fork();
    if (pid < 0) {
        close(tp[0]);
        close(tp[1]);
        return -1;
    }
    if (pid == 0) {
        close(tp[1]);
        close(res_pipe[0]);
        for (int j = 0; j < n_all; ++j)
            if (j != slot && all[j].task_fd >= 0) close(all[j].task_fd);
        worker_main(p, o, tp[0], res_pipe[1], parent);
    }
    close(tp[0]);
    fcntl(tp[1], F_SETFD, FD_CLOEXEC);
    w->pid = pid;
    w->task_fd = tp[1];
    w->queued = 0;
    return 0;
}

static void on_stop(int sig) { bp_sweep_stop_signal = sig; }

/* Remove point `i` from the front of worker w's queue. */
static void pop_front(worker *w)
{
    for (int q = 1; q < w->queued; ++q) w->queue[q - 1] = w->queue[q];
    if (w->queued) w->queued--;
}

/* The state of one bp_sweep_run_pool call: the plan and options it was given (borrowed),
 * its workers, the points handed out and the counts; w, requeue, line and the result pipe
 * are owned by that call and released by it. */
typedef struct {
    const bp_sweep_plan *p;
    const bp_sweep_opts *o;
    const long *todo;
    long n_todo;
    long next;              /* todo[next] is the next point never handed out           */
    long finished;          /* points whose result arrived (or that crashed)           */
    worker *w;
    int nw;
    long *requeue;          /* points queued behind a crashed one: handed out first    */
    int n_requeue;
    int res_pipe[2];
    int io_error;           /* a row could not be stored                               */
    char *line;             /* scratch row of a crashed point                          */
    bp_sweep_progress pr;
    bp_sweep_stats *st;
} pool;

/* SIGINT, SIGTERM, SIGHUP set bp_sweep_stop_signal and SIGPIPE is ignored while the pool
 * runs; the previous actions go to old[0..3] for restore_signals. */
static void catch_signals(struct sigaction old[4])
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;        /* no SA_RESTART: poll() returns EINTR at once */
    sigemptyset(&sa.sa_mask);
    bp_sweep_stop_signal = 0;
    sigaction(SIGINT, &sa, &old[0]);
    sigaction(SIGTERM, &sa, &old[1]);
    sigaction(SIGHUP, &sa, &old[2]);
    struct sigaction ign;
    memset(&ign, 0, sizeof ign);
    ign.sa_handler = SIG_IGN;       /* a dead worker's task pipe gives EPIPE, not death */
    sigaction(SIGPIPE, &ign, &old[3]);
}

static void restore_signals(const struct sigaction old[4])
{
    sigaction(SIGINT, &old[0], NULL);
    sigaction(SIGTERM, &old[1], NULL);
    sigaction(SIGHUP, &old[2], NULL);
    sigaction(SIGPIPE, &old[3], NULL);
}

/* Fill every live worker's queue up to QUEUE_DEPTH: requeued points first, then the next
 * todo points.  A worker whose pipe is dead keeps its queue (it is reaped later). */
static void dispatch(pool *pl)
{
    for (int j = 0; j < pl->nw; ++j) {
        worker *w = &pl->w[j];
        while (w->task_fd >= 0 && w->queued < QUEUE_DEPTH &&
               (pl->n_requeue || pl->next < pl->n_todo)) {
            long i = pl->n_requeue ? pl->requeue[pl->n_requeue - 1] : pl->todo[pl->next];
            if (write_all(w->task_fd, &i, sizeof i)) break;   /* dead: reaped below */
            if (pl->n_requeue) pl->n_requeue--; else pl->next++;
            w->queue[w->queued++] = i;
        }
    }
}

/* Read every result waiting on the result pipe: each takes its point off the front of
 * the queue that holds it and is counted (ok / failed, run, progress, I/O error). */
static void drain_results(pool *pl)
{
    result_msg m;
    while (read(pl->res_pipe[0], &m, sizeof m) == (ssize_t)sizeof m) {
        for (int j = 0; j < pl->nw; ++j)
            if (pl->w[j].queued && pl->w[j].queue[0] == m.point) { pop_front(&pl->w[j]); break; }
        pl->finished++;
        m.ok ? pl->st->ok++ : pl->st->failed++;
        pl->st->run++;
        if (m.io) pl->io_error = 1;
        bp_sweep_progress_point(&pl->pr, m.ok);
    }
}

/* Worker j died with status while computing the front of its queue: store that point as
 * crashed (why: the signal or exit status) and requeue the points behind it.  A store
 * error sets pl->io_error with its message in err. */
static void store_crashed(pool *pl, int j, int status, char *err, size_t errlen)
{
    worker *w = &pl->w[j];
    int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    char why[256];
    if (sig)
        snprintf(why, sizeof why, "crashed: the worker computing this point "
                 "died of signal %d (%s)", sig, strsignal(sig));
    else
        snprintf(why, sizeof why, "crashed: the worker computing this point "
                 "exited with status %d",
                 WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    long bad = w->queue[0];
    bp_sweep_failed_row(pl->p, bad, why, pl->line, BP_SWEEP_LINE_MAX);
    if (bp_sweep_store_put(pl->o->dir, pl->p->fingerprint, bad, 0, pl->line,
                           pl->o->do_fsync, err, errlen))
        pl->io_error = 1;
    pl->finished++;
    pl->st->failed++;
    pl->st->run++;
    bp_sweep_progress_point(&pl->pr, 0);
    for (int q = 1; q < w->queued; ++q) pl->requeue[pl->n_requeue++] = w->queue[q];
    w->queued = 0;
}

/* Reap the workers that exited: their last results are counted first; one killed by
 * SIGINT / SIGTERM / SIGHUP from outside stops the sweep; one that died on a point has
 * it stored as crashed and is replaced while points remain.  Returns 0, or 4 when a
 * worker could not be restarted (err says so). */
static int reap_workers(pool *pl, char *err, size_t errlen)
{
    int rc = 0, status;
    pid_t pid;
    while ((pid = waitpid(-1, &status, WNOHANG)) > 0) {
        int j = 0;
        while (j < pl->nw && pl->w[j].pid != pid) ++j;
        if (j == pl->nw) continue;
        pl->w[j].pid = 0;
        if (pl->w[j].task_fd >= 0) close(pl->w[j].task_fd);
        pl->w[j].task_fd = -1;
        drain_results(pl);   /* first: it may have reported its last point before dying */
        int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
        if (sig == SIGINT || sig == SIGTERM || sig == SIGHUP) {
            /* killed from outside (Ctrl-C reaches the whole process group) */
            if (!bp_sweep_stop_signal) bp_sweep_stop_signal = sig;
            continue;
        }
        if (pl->w[j].queued)
            store_crashed(pl, j, status, err, errlen);
        if ((pl->n_requeue || pl->next < pl->n_todo) && !bp_sweep_stop_signal &&
            spawn(&pl->w[j], j, pl->w, pl->nw, pl->res_pipe, pl->p, pl->o)) {
            snprintf(err, errlen, "cannot restart a worker: %s", strerror(errno));
            rc = 4;
        }
    }
    return rc;
}

/* Start the workers and run until every todo point is finished, a signal asks to stop,
 * a row cannot be stored or a worker cannot be (re)started.  Returns 0 or 4 (err). */
static int run_workers(pool *pl, char *err, size_t errlen)
{
    int rc = 0;
    for (int j = 0; j < pl->nw; ++j)
        if (spawn(&pl->w[j], j, pl->w, pl->nw, pl->res_pipe, pl->p, pl->o)) {
            snprintf(err, errlen, "cannot start worker %d: %s (lower -j)", j + 1, strerror(errno));
            rc = 4;
            break;
        }
    pl->line = malloc(BP_SWEEP_LINE_MAX);
    if (!pl->line) { rc = 4; snprintf(err, errlen, "out of memory"); }
    while (!rc && pl->finished < pl->n_todo && !bp_sweep_stop_signal && !pl->io_error) {
        dispatch(pl);
        struct pollfd pfd = {pl->res_pipe[0], POLLIN, 0};
        poll(&pfd, 1, 200);
        /* results, then dead workers, then results again (a worker may report and exit) */
        drain_results(pl);
        rc = reap_workers(pl, err, errlen);
        drain_results(pl);
    }
    free(pl->line);
    pl->line = NULL;
    if (pl->io_error && !rc) {
        if (!err[0]) snprintf(err, errlen, "a point's row could not be stored (disk full?)");
        rc = 4;
    }
    return rc;
}

/* Stop the workers: EOF on every task pipe ends idle ones, SIGTERM busy ones when the
 * sweep was interrupted or failed (rc != 0); wait for all of them, then count the results
 * that arrived meanwhile (those points are stored). */
static void stop_workers(pool *pl, int rc)
{
    for (int j = 0; j < pl->nw; ++j) {
        worker *w = &pl->w[j];
        if (w->task_fd >= 0) close(w->task_fd);
        w->task_fd = -1;
        if (w->pid > 0 && (bp_sweep_stop_signal || rc)) kill(w->pid, SIGTERM);
    }
    for (int j = 0; j < pl->nw; ++j)
        if (pl->w[j].pid > 0) {
            int status;
            while (waitpid(pl->w[j].pid, &status, 0) < 0 && errno == EINTR) {}
        }
    result_msg m;
    while (read(pl->res_pipe[0], &m, sizeof m) == (ssize_t)sizeof m) {
        m.ok ? pl->st->ok++ : pl->st->failed++;
        pl->st->run++;
        bp_sweep_progress_point(&pl->pr, m.ok);
    }
}

int bp_sweep_run_pool(const bp_sweep_plan *p, const bp_sweep_opts *o, const long *todo,
                      long n_todo, bp_sweep_stats *st, char *err, size_t errlen)
{
    double t0 = bp_sweep_now_s();
    pool pl = {.p = p, .o = o, .todo = todo, .n_todo = n_todo, .st = st,
               .res_pipe = {-1, -1}};
    bp_sweep_progress_start(&pl.pr, st->selected, st->skipped, st->skipped_failed, n_todo,
                            o->progress);
    if (n_todo == 0) {
        st->wall_s = 0.0;
        return 0;
    }
    pl.nw = o->jobs < 1 ? 1 : o->jobs;
    if (pl.nw > n_todo) pl.nw = (int)n_todo;
    pl.w = calloc((size_t)pl.nw, sizeof *pl.w);
    pl.requeue = malloc((size_t)pl.nw * QUEUE_DEPTH * sizeof(long));
    if (!pl.w || !pl.requeue) {
        free(pl.w);
        free(pl.requeue);
        snprintf(err, errlen, "out of memory");
        return BP_ERR_IO;
    }
    for (int j = 0; j < pl.nw; ++j) pl.w[j].task_fd = -1;
    struct sigaction old[4];
    catch_signals(old);
    int rc = 0;
    if (pipe(pl.res_pipe)) {
        snprintf(err, errlen, "cannot create a pipe: %s", strerror(errno));
        rc = 4;
    } else {
        fcntl(pl.res_pipe[0], F_SETFL, O_NONBLOCK);
        fcntl(pl.res_pipe[0], F_SETFD, FD_CLOEXEC);
        rc = run_workers(&pl, err, errlen);
        stop_workers(&pl, rc);
        if (bp_sweep_stop_signal && !rc) {
            st->interrupted = bp_sweep_stop_signal;
            rc = 128 + bp_sweep_stop_signal;
        }
        bp_sweep_progress_draw(&pl.pr, 1);
    }
    if (pl.res_pipe[0] >= 0) close(pl.res_pipe[0]);
    if (pl.res_pipe[1] >= 0) close(pl.res_pipe[1]);
    restore_signals(old);
    free(pl.w);
    free(pl.requeue);
    st->wall_s = bp_sweep_now_s() - t0;
    return rc;
}
