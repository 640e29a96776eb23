/* sweep_mpi.c - the MPI task farm of `bpsim sweep` (sweep.h), compiled in with
 * -DBPSIM_MPI (`make MPI=1`, mpicc).  Without it only stubs remain (MPI never active).
 *
 * Rank 0 owns the store: it hands out one point index at a time (tag TASK; -1 = stop),
 * receives "<ok>\n<row>" (tag RESULT) and writes the point file, so the compute ranks
 * need no shared file system (except for --keep-histories, which they write
 * themselves).  Rank 0 polls with MPI_Iprobe so that SIGINT / SIGTERM can stop it; it
 * then aborts the job, and every row received so far is stored for --resume. */
#include "run/blasthreads.h"
#include "io/status.h"
#include "batch/sweep.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef BPSIM_MPI
#include <mpi.h>
#include <signal.h>
#include <time.h>

#define TAG_TASK 1
#define TAG_RESULT 2

/* Launched by an MPI starter?  (a plain `bpsim sweep` of an MPI build stays serial) */
static int launched_by_mpi(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK",
                                       "PMI_SIZE", "MPI_LOCALNRANKS", "MV2_COMM_WORLD_SIZE"};
    for (size_t i = 0; i < sizeof vars / sizeof vars[0]; ++i)
        if (getenv(vars[i])) return 1;
    return 0;
}

static int mpi_on(void)
{
    int init = 0, fin = 0;
    MPI_Initialized(&init);
    MPI_Finalized(&fin);
    return init && !fin;
}

void bp_sweep_mpi_init(void)
{
    if (launched_by_mpi() && !mpi_on()) MPI_Init(NULL, NULL);
}

void bp_sweep_mpi_finalize(void)
{
    if (mpi_on()) MPI_Finalize();
}

int bp_sweep_mpi_size(void)
{
    int n = 1;
    if (mpi_on()) MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
}

int bp_sweep_mpi_rank(void)
{
    int r = 0;
    if (mpi_on()) MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}

void bp_sweep_mpi_bcast(int *value)
{
    if (mpi_on()) MPI_Bcast(value, 1, MPI_INT, 0, MPI_COMM_WORLD);
}

static void on_stop(int sig) { bp_sweep_stop_signal = sig; }

static int compute_rank(const bp_sweep_plan *p, const bp_sweep_opts *o)
{
    bp_sweep_worker_memory();
    bp_blas_single_thread();            /* small dense LAPACK calls: no BLAS threads */
    bp_sweep_cache *k = bp_sweep_cache_new();
    char *msg = malloc(BP_SWEEP_LINE_MAX + 4);
    if (!k || !msg) MPI_Abort(MPI_COMM_WORLD, 70);
    for (;;) {
        long i;
        MPI_Recv(&i, 1, MPI_LONG, 0, TAG_TASK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (i < 0) break;
        int ok = bp_sweep_run_point(p, i, k, o->keep_histories ? o->dir : NULL, msg + 2,
                                    BP_SWEEP_LINE_MAX);
        if (ok < 0) {
            ok = 0;
            bp_sweep_failed_row(p, i, "internal: the result row is longer than "
                                "BP_SWEEP_LINE_MAX (shorten the --vary values)", msg + 2,
                                BP_SWEEP_LINE_MAX);
        }
        msg[0] = ok ? '1' : '0';
        msg[1] = '\n';
        MPI_Send(msg, (int)strlen(msg) + 1, MPI_CHAR, 0, TAG_RESULT, MPI_COMM_WORLD);
    }
    free(msg);
    bp_sweep_cache_free(k);
    return 0;
}

int bp_sweep_mpi_farm(const bp_sweep_plan *p, const bp_sweep_opts *o, const long *todo,
                      long n_todo, bp_sweep_stats *st, char *err, size_t errlen)
{
    int size = bp_sweep_mpi_size();
    if (bp_sweep_mpi_rank() != 0)
        return compute_rank(p, o);
    double t0 = bp_sweep_now_s();
    bp_sweep_progress pr;
    bp_sweep_progress_start(&pr, st->selected, st->skipped, st->skipped_failed, n_todo,
                            o->progress);
    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    bp_sweep_stop_signal = 0;
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    long next = 0, busy = 0;
    int rc = 0;
    char *msg = malloc(BP_SWEEP_LINE_MAX + 4);
    if (!msg) MPI_Abort(MPI_COMM_WORLD, 70);
    for (int r = 1; r < size; ++r) {      /* first point for every compute rank */
        long i = next < n_todo ? todo[next++] : -1;
        if (i >= 0) busy++;
        MPI_Send(&i, 1, MPI_LONG, r, TAG_TASK, MPI_COMM_WORLD);
    }
    while (busy > 0) {
        int flag = 0;
        MPI_Status status;
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, MPI_COMM_WORLD, &flag, &status);
        if (!flag) {
            if (bp_sweep_stop_signal) break;
            struct timespec ts = {0, 200000};   /* 0.2 ms */
            nanosleep(&ts, NULL);
            bp_sweep_progress_draw(&pr, 0);
            continue;
        }
        int len = 0;
        MPI_Get_count(&status, MPI_CHAR, &len);
        if (len > BP_SWEEP_LINE_MAX + 4) MPI_Abort(MPI_COMM_WORLD, 70);
        MPI_Recv(msg, len, MPI_CHAR, status.MPI_SOURCE, TAG_RESULT, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        busy--;
        int ok = msg[0] == '1';
        const char *row = msg + 2;
        long i = strtol(row, NULL, 10);
        if (bp_sweep_store_put(o->dir, p->fingerprint, i, ok, row, o->do_fsync, err, errlen))
            rc = 4;
        st->run++;
        ok ? st->ok++ : st->failed++;
        bp_sweep_progress_point(&pr, ok);
        long nxt = (!rc && !bp_sweep_stop_signal && next < n_todo) ? todo[next++] : -1;
        if (nxt >= 0) busy++;
        MPI_Send(&nxt, 1, MPI_LONG, status.MPI_SOURCE, TAG_TASK, MPI_COMM_WORLD);
    }
    free(msg);
    bp_sweep_progress_draw(&pr, 1);
    st->wall_s = bp_sweep_now_s() - t0;
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    if (bp_sweep_stop_signal) {
        st->interrupted = bp_sweep_stop_signal;
        fprintf(stderr, "bpsim: sweep interrupted by signal %d: %ld points stored in %s/points; "
                "run the same command with --resume to continue\n", (int)bp_sweep_stop_signal,
                st->run + st->skipped, o->dir);
        fflush(stderr);
        MPI_Abort(MPI_COMM_WORLD, 128 + bp_sweep_stop_signal);
    }
    return rc;
}

#else /* !BPSIM_MPI: serial build, MPI never active */

void bp_sweep_mpi_init(void) {}
void bp_sweep_mpi_finalize(void) {}
int bp_sweep_mpi_size(void) { return 1; }
int bp_sweep_mpi_rank(void) { return 0; }
void bp_sweep_mpi_bcast(int *value) { (void)value; }

int bp_sweep_mpi_farm(const bp_sweep_plan *p, const bp_sweep_opts *o, const long *todo,
                      long n_todo, bp_sweep_stats *st, char *err, size_t errlen)
{
    (void)p; (void)o; (void)todo; (void)n_todo; (void)st;
    snprintf(err, errlen, "this bpsim was built without MPI (build with `make MPI=1`)");
    return BP_ERR_INPUT;
}

#endif
