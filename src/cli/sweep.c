/* sweep.c - `bpsim sweep` (docs/batch.md, docs/cli.md): the plan / shard / point /
 * resume logic around the store, the choice between the fork pool and the MPI farm, the
 * final assembly of sweep.csv, the summary line and the exit status. */
#include "batch/sweep.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"


typedef struct {
    const char *dir, *shard;
    int n_vary, n_set;
    const char *vary[BP_SWEEP_MAX_AXES];
    const char *set[BP_MAX_SET];
    int jobs, resume, retry_failed, keep_histories, modes_only, plan_only, do_fsync;
    int shard_k, shard_n, progress;  /* progress: -1 auto */
    long point;
} sweep_args;

static const cli_opt sweep_opts[] = {
    CLI_LIST("vary", 0, sweep_args, vary, n_vary, BP_SWEEP_MAX_AXES, "S.K=SPEC",
             "a swept key (repeatable: a Cartesian product, the first varies slowest)"),
    CLI_SET(sweep_args, set, n_set),
    CLI_INT("jobs", 'j', sweep_args, jobs, "N", 1, 4096,
            "worker processes (default: the number of cores)"),
    CLI_OUTPUT(sweep_args, dir, "output directory (default out/<case name>-sweep): "
               "DIR/sweep.csv, DIR/plan.csv (the manifest), DIR/points/"),
    CLI_FLAG("resume", 0, sweep_args, resume, 1,
             "keep the points already stored in DIR and compute the rest"),
    CLI_FLAG("retry-failed", 0, sweep_args, retry_failed, 1,
             "with --resume: compute again the stored points that failed"),
    CLI_FLAG("keep-histories", 0, sweep_args, keep_histories, 1,
             "also write DIR/histories/pNNNNNNNN/{history.csv,summary.json}"),
    CLI_FLAG("modes-only", 0, sweep_args, modes_only, 1,
             "each point computes the eigenset only (like bpsim modes)"),
    CLI_FLAG("plan", 0, sweep_args, plan_only, 1, "write DIR/plan.csv and DIR/plan.txt and stop"),
    CLI_STR("shard", 0, sweep_args, shard, "K/N",
            "compute the points i with i % N == K-1 (K = 1..N); join with bpsim merge"),
    CLI_LONG("point", 0, sweep_args, point, "I", 0, BP_SWEEP_MAX_POINTS - 1,
             "compute point I only (0-based, as in plan.csv)"),
    CLI_FLAG("fsync", 0, sweep_args, do_fsync, 1,
             "fsync every point file (survives a power cut, not only a kill)"),
    CLI_FLAG("progress", 0, sweep_args, progress, 1, "progress bar on stderr"),
    CLI_FLAG("no-progress", 0, sweep_args, progress, 0,
             "no progress bar (default: a bar when stderr is a terminal)"),
    CLI_HELP_OPT,
    CLI_END
};

static void sweep_init(void *args)
{
    sweep_args *a = args;
    a->point = -1;
    a->progress = -1;
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    a->jobs = ncpu > 0 ? (int)ncpu : 1;
}

static int parse_long(const char *s, long lo, long hi, long *v)
{
    char *end;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (end == s || *end || errno || x < lo || x > hi) return -1;
    *v = x;
    return 0;
}

/* --shard K/N into a->shard_k, a->shard_n; returns 0 or -1 */
static int parse_shard(sweep_args *a)
{
    const char *val = a->shard, *slash = strchr(val, '/');
    long k, n;
    char kbuf[32];
    if (!slash || (size_t)(slash - val) >= sizeof kbuf) return -1;
    snprintf(kbuf, sizeof kbuf, "%.*s", (int)(slash - val), val);
    if (parse_long(kbuf, 1, 1000000, &k) || parse_long(slash + 1, 1, 1000000, &n) || k > n)
        return -1;
    a->shard_k = (int)k;
    a->shard_n = (int)n;
    return 0;
}

/* the checks between options; returns 0 or -1 (message printed when loud) */
static int check_sweep_args(sweep_args *a, int loud)
{
    if (a->retry_failed) a->resume = 1;
    if (a->shard && parse_shard(a)) {
        if (loud) fprintf(stderr, "bpsim sweep: --shard %s: expected K/N with 1 <= K <= N "
                          "(shard K of N)\n", a->shard);
        return -1;
    }
    if ((a->shard_n > 0) + (a->point >= 0) + a->plan_only > 1) {
        if (loud) fprintf(stderr, "bpsim sweep: give at most one of --plan, --shard, --point\n");
        return -1;
    }
    return 0;
}

/* --plan: lock DIR (shared), write its plan and say so (rank 0 only).  Returns 0 or the
 * store's status (message printed). */
static int write_plan_only(const bp_sweep_plan *p, const char *dir, int rank)
{
    if (rank != 0)
        return 0;
    char err[2048] = "";
    int rc = bp_sweep_store_lock(dir, 1, err, sizeof err);
    if (!rc) rc = bp_sweep_store_open(dir, p, err, sizeof err);
    if (rc) {
        fprintf(stderr, "bpsim sweep: %s\n", err);
    } else {
        cli_note_written(dir);
        printf("bpsim: sweep plan: %ld %s (fingerprint %s) -> %s/plan.csv\n", p->n_points,
               CLI_PL(p->n_points, "point"), p->fingerprint, dir);
    }
    return rc;
}

/* Rank 0 before computing: lock DIR (a whole sweep owns it; shards and single points may
 * share it), open or check the store, clean orphans and list the points to compute into
 * *todo (malloc'ed, the caller frees it) with the counts in st.  A full sweep without
 * --resume refuses a DIR that holds points of it.  Returns 0 or an exit status (message
 * printed). */
static int open_store(const sweep_args *a, const bp_sweep_plan *p, const bp_sweep_opts *o,
                      long **todo, long *n_todo, bp_sweep_stats *st)
{
    char err[2048] = "";
    int rc = bp_sweep_store_lock(o->dir, a->shard_n > 0 || a->point >= 0, err, sizeof err);
    if (!rc) rc = bp_sweep_store_open(o->dir, p, err, sizeof err);
    if (!rc) {
        bp_sweep_store_clean(o->dir);
        *todo = bp_sweep_todo(p, o, n_todo, st);
        if (!*todo) {
            snprintf(err, sizeof err, "out of memory listing the points");
            rc = CLI_EXIT_NOMEM;
        } else if (!a->resume && st->stored_before > 0 && a->shard_n == 0 && a->point < 0) {
            snprintf(err, sizeof err, "%s already holds %ld stored points of this sweep: add "
                     "--resume to continue it (--retry-failed also recomputes the failed "
                     "ones), or use another -o DIR", o->dir, st->stored_before);
            rc = CLI_EXIT_BADINPUT;
        }
    }
    if (rc) fprintf(stderr, "bpsim sweep: %s\n", err);
    return rc;
}

/* Rank 0 after computing: a full sweep assembles DIR/sweep.csv; then the one summary
 * line (full sweep, shard or point).  workers / size: the compute processes and the MPI
 * size, for the line.  Returns 0, 3 (some point failed) or 4 (sweep.csv not written). */
static int finish_sweep(const sweep_args *a, const bp_sweep_plan *p, const char *dir,
                        const bp_sweep_stats *st, int workers, int size)
{
    long failed = st->failed + st->skipped_failed;
    double rate = st->wall_s > 0 ? st->run / st->wall_s : 0.0;
    if (a->shard_n == 0 && a->point < 0) {
        const char *dirs[1] = {dir};
        long n_ok, n_failed, n_missing;
        char err[2048] = "";
        int arc = bp_sweep_assemble(1, dirs, dir, 0, &n_ok, &n_failed, &n_missing, err,
                                    sizeof err);
        if (arc) {
            fprintf(stderr, "bpsim sweep: %s\n", err);
            return CLI_EXIT_IO;
        }
        cli_note_written(dir);
        failed = n_failed;
        fprintf(stderr, "bpsim: sweep %s: %ld %s (%ld resumed, %ld run, %ld failed) in "
                "%.3g s, %.4g points/s on %d %s%s -> %s/sweep.csv\n", p->case_name,
                st->selected, CLI_PL(st->selected, "point"),
                st->skipped, st->run, failed, st->wall_s, rate, workers,
                size > 1 ? "MPI compute rank" : "worker", workers == 1 ? "" : "s", dir);
    } else if (a->shard_n) {
        fprintf(stderr, "bpsim: sweep %s shard %d/%d: %ld %s (%ld resumed, %ld run, %ld "
                "failed) in %.3g s -> %s/points/ (join the shards with bpsim merge)\n",
                p->case_name, a->shard_k, a->shard_n, st->selected,
                CLI_PL(st->selected, "point"), st->skipped, st->run, failed,
                st->wall_s, dir);
    } else {
        fprintf(stderr, "bpsim: sweep %s point %ld: %s%s -> %s/points/p%08ld.csv\n",
                p->case_name, a->point, failed ? "failed" : "ok",
                st->skipped ? " (already stored)" : "", dir, a->point);
    }
    return failed ? CLI_EXIT_SOLVER : 0;
}

/* Open the store, compute the todo points on the fork pool or the MPI farm, then (rank
 * 0) report an interruption or an error, or finish the sweep.  Returns the exit status. */
static int compute_sweep(const sweep_args *a, const bp_sweep_plan *p, const bp_sweep_opts *o,
                         int rank, int size)
{
    bp_sweep_stats st;
    memset(&st, 0, sizeof st);
    long n_todo = 0, *todo = NULL;
    int rc = rank == 0 ? open_store(a, p, o, &todo, &n_todo, &st) : 0;
    bp_sweep_mpi_bcast(&rc);
    if (rc) {
        free(todo);
        return rc;
    }
    char err[2048] = "";
    int workers = size > 1 ? size - 1 : (o->jobs < n_todo ? o->jobs : (int)(n_todo ? n_todo : 1));
    rc = size > 1 ? bp_sweep_mpi_farm(p, o, todo, n_todo, &st, err, sizeof err)
                  : bp_sweep_run_pool(p, o, todo, n_todo, &st, err, sizeof err);
    free(todo);
    if (rank != 0)
        return rc;
    if (rc >= 128) {
        fprintf(stderr, "bpsim: sweep %s interrupted by signal %d (%s): %ld of %ld %s "
                "stored in %s/points; run the same command with --resume to continue\n",
                p->case_name, rc - 128, strsignal(rc - 128), st.skipped + st.run, st.selected,
                st.selected == 1 ? "point is" : "points are", o->dir);
        return rc;
    }
    if (rc) {
        fprintf(stderr, "bpsim sweep: %s\n", err);
        return rc;
    }
    return finish_sweep(a, p, o->dir, &st, workers, size);
}

static int sweep_main(const cli_command *cmd, int npos, char **pos, void *args)
{
    (void)cmd;
    (void)npos;
    int rank = bp_sweep_mpi_rank(), size = bp_sweep_mpi_size(), loud = rank == 0;
    sweep_args a = *(const sweep_args *)args;
    if (check_sweep_args(&a, loud))
        return CLI_EXIT_BADINPUT;
    char err[2048] = "";
    bp_sweep_plan p;
    if (bp_sweep_plan_init(&p, pos[0], a.n_set, a.set, a.n_vary, a.vary, a.modes_only,
                           err, sizeof err)) {
        if (loud) fprintf(stderr, "bpsim sweep: %s\n", err);
        return CLI_EXIT_BADINPUT;
    }
    char dflt[sizeof p.case_name + 16];
    snprintf(dflt, sizeof dflt, "out/%s-sweep", p.case_name);
    const char *dir = a.dir ? a.dir : dflt;   /* any length: never truncated */
    bp_sweep_opts o = {.dir = dir, .jobs = a.jobs, .resume = a.resume,
                       .retry_failed = a.retry_failed, .keep_histories = a.keep_histories,
                       .do_fsync = a.do_fsync, .shard_k = a.shard_k, .shard_n = a.shard_n,
                       .only_point = a.point,
                       .progress = a.progress >= 0 ? a.progress : isatty(STDERR_FILENO)};
    int rc;
    if (a.point >= p.n_points) {
        if (loud) fprintf(stderr, "bpsim sweep: --point %ld: the sweep has %ld %s (0 to %ld)\n",
                          a.point, p.n_points, CLI_PL(p.n_points, "point"), p.n_points - 1);
        rc = CLI_EXIT_BADINPUT;
    } else if (a.plan_only) {
        rc = write_plan_only(&p, dir, rank);
    } else {
        rc = compute_sweep(&a, &p, &o, rank, size);
    }
    bp_sweep_plan_free(&p);
    return rc;
}

static int sweep_begin(void)
{
    bp_sweep_mpi_init();
    return bp_sweep_mpi_rank() == 0;
}

const cli_command cli_cmd_sweep = {
    .name = "sweep",
    .synopsis = "CASE --vary S.K=SPEC... [-j N] [-o DIR] [--resume] [--plan|--shard K/N|--point I]",
    .summary = "parameter sweep on N workers (resumable; docs/batch.md); DIR/sweep.csv",
    .notes = "SPEC: a:b:n (n values from a to b), log:a:b:n (geometric), a,b,c (a list of any\n"
             "values).  Derived keys beam.kappa_o (sets EI_Nm2) and beam.mu_r (sets\n"
             "pendulum.mass_kg) may be varied like any key (--set semantics).  A record suite:\n"
             "--vary base.record_file=a.at2,b.at2 (relative to the case file; the sweep's\n"
             "fingerprint covers the records' bytes) and --vary base.record_scale=0.5,1\n"
             "(docs/base-motion.md, section 5).\n"
             "exit status: 0 every point ok; 2 bad input; 3 some point failed (its row says why;\n"
             "sweep.csv is still written); 4 an output not written (or only standard output\n"
             "failed: the message says which); 128+signal interrupted (the points stored so\n"
             "far are kept: rerun with --resume)\n",
    .opts = sweep_opts,
    .min_pos = 1, .max_pos = 1, .pos_name = "a case file",
    .run = sweep_main,
    .args_size = sizeof(sweep_args),
    .init = sweep_init,
    .begin = sweep_begin,
    .end = bp_sweep_mpi_finalize,
};
