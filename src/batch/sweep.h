/* sweep.h - parameter sweeps (`bpsim sweep`, `bpsim merge`, docs/batch.md): the plan of
 * --vary axes, one result row per point, per-point row files that make sweeps resumable
 * and shardable, the fork worker pool and (under BPSIM_MPI) the MPI task farm. */
#ifndef BPSIM_SWEEP_H
#define BPSIM_SWEEP_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

#include "io/case.h"
#include "modes/modecache.h"

#define BP_SWEEP_MAX_AXES 8
#define BP_SWEEP_MAX_POINTS 10000000L    /* points of one sweep                      */
#define BP_SWEEP_LINE_MAX 8192           /* longest result row                       */
#define BP_SWEEP_FULL_CHECK 20000L       /* plans up to this size validate every point */

/* One --vary axis: the key and its values as text (exactly what bp_case_set receives). */
typedef struct {
    char key[128];          /* section.key                                         */
    char spec[512];         /* the SPEC as given: a:b:n, log:a:b:n or a,b,c          */
    int n;
    char **values;
} bp_sweep_axis;

/* A record file the sweep's points read (docs/batch.md): base.record_file as the case,
 * --set or a --vary value gives it, the path the points resolve it to (beside the case
 * file) and the FNV-1a of its bytes when the sweep started ("unreadable" when they could
 * not be read: the points that need it fail on their own). */
typedef struct {
    char *value;            /* base.record_file as given                             */
    char *path;             /* resolved against the case file's directory            */
    char hash[17];
} bp_sweep_record;

/* The sweep: the case (path + --set overrides), the axes, what each point computes.
 * Point i has axis indices in row-major order: the first --vary varies slowest. */
typedef struct {
    char case_path[1024];
    char case_name[256];
    int n_set;
    char **set;             /* the user's --set overrides, applied before the axes   */
    int n_axes;
    bp_sweep_axis axes[BP_SWEEP_MAX_AXES];
    long n_points;
    int modes_only;         /* 1: each point computes the eigenset only (no run)    */
    char *case_text;        /* the case file's bytes, read once: every point is parsed
                               from them, never from the file again                  */
    size_t case_len;
    uint64_t case_hash;     /* FNV-1a of case_text                                  */
    int n_records;          /* the record files the points read, each once            */
    bp_sweep_record *records;
    char fingerprint[17];   /* hex FNV-1a of everything above: the sweep's identity */
} bp_sweep_plan;

/* Parse SPEC (`a:b:n` linear, `log:a:b:n` geometric, or a list `a,b,c`) into ax.
 * Returns 0, or 2 with a message in err. */
int bp_sweep_parse_spec(const char *key, const char *spec, bp_sweep_axis *ax, char *err,
                        size_t errlen);

/* Build the plan from "KEY=SPEC" strings and validate its points (every point for plans
 * of up to BP_SWEEP_FULL_CHECK points, otherwise each axis value with the others at their
 * first value).  Returns 0, or 2 with a message naming the point, key and value. */
int bp_sweep_plan_init(bp_sweep_plan *p, const char *case_path, int n_set,
                       const char *const *set, int n_vary, const char *const *vary,
                       int modes_only, char *err, size_t errlen);
void bp_sweep_plan_free(bp_sweep_plan *p);

/* The per-axis value indices of point i. */
void bp_sweep_point_index(const bp_sweep_plan *p, long i, int idx[BP_SWEEP_MAX_AXES]);

/* The case of point i: the case file (its bytes as read by bp_sweep_plan_init), the
 * --set overrides, then the axis values, then
 * validation (--set semantics: derived keys beam.kappa_o / beam.mu_r recompute EI / mp).
 * A varied key that validation overrides (e.g. beam.EI_Nm2 when the file gives
 * beam.kappa_o) is an error.  Returns 0 or 2 (err filled). */
int bp_sweep_point_case(const bp_sweep_plan *p, long i, bp_case *c, bp_case_error *err);

/* Point i's row of plan.csv: "I,V1,...,Vk" (the varied values as given).  0 or -1 when
 * it does not fit in len. */
int bp_sweep_plan_row(const bp_sweep_plan *p, long i, char *row, size_t len);

/* The header of sweep.csv (and of plan.csv with columns = 0: point + varied keys). */
int bp_sweep_header(const bp_sweep_plan *p, int full, char *buf, size_t len);
/* Number of columns of a result row. */
int bp_sweep_ncols(const bp_sweep_plan *p);

/* What one worker keeps between the points it computes (docs/batch.md, throughput): a
 * mode cache (modecache.h: the eigensets of its models, of --modes-only points and of the
 * w~ columns, keyed by their exact parameters) and the CVODE solver of the last run,
 * recycled when the next point's ODE has the same shape (bp_solver_acquire).  Both leave
 * every row byte-identical.  BPSIM_SWEEP_REUSE=0 (or none, modes, solver) turns them off
 * for comparisons (the eigensets of the w~ columns and --modes-only stay cached);
 * BPSIM_SWEEP_STATS=1 makes bp_sweep_cache_free print the counts on stderr. */
typedef struct bp_sweep_cache bp_sweep_cache;
typedef struct {
    bp_modecache_stats modes;
    long solvers_created, solvers_reused, points;
    int reuse_modes, reuse_solver;
} bp_sweep_cache_stats;
bp_sweep_cache *bp_sweep_cache_new(void);
void bp_sweep_cache_free(bp_sweep_cache *k);
void bp_sweep_cache_get_stats(const bp_sweep_cache *k, bp_sweep_cache_stats *st);

/* Compute point i and format its result row (no trailing newline) into line.  A point
 * that fails still gives a row: NaN results and status "<class>: <reason>".  hist_dir:
 * when not NULL (the sweep directory), the run's history.csv / summary.json go to
 * hist_dir/histories/pNNNNNNNN/ (directories bpsim owns: never followed as links).
 * Returns 1 when the point's status is ok, 0 when it failed, -1 if line is too short. */
int bp_sweep_run_point(const bp_sweep_plan *p, long i, bp_sweep_cache *k,
                       const char *hist_dir, char *line, size_t len);
/* The row of a point that could not be computed at all (worker crash): NaN results and
 * the given status. */
int bp_sweep_failed_row(const bp_sweep_plan *p, long i, const char *status, char *line,
                        size_t len);

/* Deepest dip of the wL envelope (docs/batch.md): E(t) = max |col| over the centred
 * window [t - window_s/2, t + window_s/2]; the dip is min E(t) / min(max E before t,
 * max E after t) over the times whose window lies inside the record, clamped to 1.
 * Returns the ratio (NaN when the record is shorter than one window), its time in t_dip. */
double bp_sweep_envelope_dip(const double *t_s, const double *v, long n, double window_s,
                             double *t_dip_s);

/* --- the store: DIR/plan.txt, DIR/plan.csv, DIR/points/pNNNNNNNN.csv -------------- */

/* The identity of a stored sweep, as read back from DIR/plan.txt. */
typedef struct {
    char fingerprint[17];
    long n_points;
    char columns[BP_SWEEP_LINE_MAX];
} bp_sweep_id;

/* Create DIR and DIR/points and write the plan (or, when DIR already holds one, check
 * that it is this sweep).  Returns 0, 2 (another sweep: err says so) or 4 (I/O). */
int bp_sweep_store_open(const char *dir, const bp_sweep_plan *p, char *err, size_t errlen);
/* Read DIR/plan.txt.  Returns 0, 2 (missing or malformed) with err. */
int bp_sweep_store_id(const char *dir, bp_sweep_id *id, char *err, size_t errlen);
/* Store the row of point i atomically (temporary name, optional fsync, rename).
 * ok: the point's status.  Returns 0 or 4 with err. */
int bp_sweep_store_put(const char *dir, const char *fingerprint, long i, int ok,
                       const char *line, int do_fsync, char *err, size_t errlen);
/* Read the row of point i: returns 1 (stored, *ok set), 0 (absent), -1 (damaged or
 * of another sweep: ignored, it will be recomputed). */
int bp_sweep_store_get(const char *dir, const char *fingerprint, long i, int *ok,
                       char *line, size_t len);
/* The descriptor of DIR/points (not through a link) or -1; for bp_sweep_store_get_at. */
int bp_sweep_store_points(const char *dir);
/* bp_sweep_store_get on the descriptor of DIR/points (pfd < 0: nothing stored); why
 * (may be NULL) says what is wrong with a damaged file. */
int bp_sweep_store_get_at(int pfd, const char *fingerprint, long i, int *ok, char *line,
                          size_t len, char *why, size_t whylen);
/* Check a stored row against the sweep (docs/reliability.md §7): ncols CSV fields (the
 * quoted status may hold commas), the point index and varied values exactly as plan_row
 * (the point's row of plan.csv: "I,V1,...") lists them, numbers in the numeric fields,
 * and a status that agrees with the point file's header (ok: "ok").  Returns 0, or -1
 * with the reason in why. */
int bp_sweep_row_check(const char *line, int ncols, const char *plan_row, int ok, char *why,
                       size_t len);
/* Remove the temporaries of killed writers older than a minute: only files whose whole
 * name is a bpsim temporary (safefs.h) of a name bpsim writes there (plan.csv, plan.txt,
 * sweep.csv; points/pNNNNNNNN.csv; histories/pNNNNNNNN/{history.csv,snapshots.csv,
 * summary.json}). */
void bp_sweep_store_clean(const char *dir);
/* Create DIR and lock DIR/.bpsim-sweep.lock with flock for the rest of the process:
 * exclusively for a whole sweep, shared (shared != 0) for --shard, --point and --plan,
 * which may run side by side.  Returns 0, 2 ("another bpsim sweep (pid N) is using DIR")
 * or 4 (I/O). */
int bp_sweep_store_lock(const char *dir, int shared, char *err, size_t errlen);
/* bp_sweep_store_lock with the lock's descriptor in *lock_fd: closing it releases the
 * lock (for callers that outlive it: bpsim_sweep).  create = 0: a DIR that does not exist
 * is neither created nor locked (returns 0 with *lock_fd = -1; `bpsim merge` into a new
 * OUT). */
int bp_sweep_store_lock_fd(const char *dir, int shared, int create, int *lock_fd, char *err,
                           size_t errlen);

/* Join the points of one sweep stored in n_dirs directories (same fingerprint) into
 * out_dir/sweep.csv in point order, atomically; out_dir also receives the plan and, when
 * it is not one of the sources, the point files.  Missing points: error unless partial.
 * Reports counts in *n_ok, *n_failed, *n_missing.  Returns 0, 2 (mismatch / missing),
 * 4 (I/O). */
int bp_sweep_assemble(int n_dirs, const char *const *dirs, const char *out_dir, int partial,
                      long *n_ok, long *n_failed, long *n_missing, char *err, size_t errlen);

/* --- running ---------------------------------------------------------------------- */

/* Which points to run and how. */
typedef struct {
    const char *dir;
    int jobs;               /* worker processes                                       */
    int resume;             /* skip stored points                                     */
    int retry_failed;       /* with resume: recompute stored points whose status != ok */
    int keep_histories;
    int do_fsync;
    int shard_k, shard_n;   /* 1-based shard K of N (round-robin: i % N == K - 1)       */
    long only_point;        /* >= 0: this point only                                   */
    int progress;           /* 1: progress bar on stderr, 0: one summary line          */
} bp_sweep_opts;

/* Counts of one invocation. */
typedef struct {
    long selected;          /* points this invocation owns (all, a shard, one point)   */
    long skipped;           /* of those, already stored (--resume)                     */
    long skipped_failed;    /* of the skipped, stored with a failure status            */
    long stored_before;     /* of those, stored before this invocation (any status)    */
    long run, ok, failed;   /* computed now                                            */
    double wall_s;
    int interrupted;        /* the signal that stopped the sweep, 0 if none            */
} bp_sweep_stats;

/* Selected = the points this invocation owns (shard / single point / all). */
int bp_sweep_selected(const bp_sweep_plan *p, const bp_sweep_opts *o, long i);

/* The points still to compute, in point order (malloc'ed; *n may be 0), with the
 * selected / skipped / stored_before counts filled in st.  NULL when out of memory. */
long *bp_sweep_todo(const bp_sweep_plan *p, const bp_sweep_opts *o, long *n,
                    bp_sweep_stats *st);

/* The signal (SIGINT, SIGTERM, SIGHUP) that asked the running sweep to stop; 0 while
 * none has.  Written only by the signal handler, read by the dispatch loops: the one
 * global of the batch modules. */
extern volatile sig_atomic_t bp_sweep_stop_signal;

/* Progress on stderr: a bar redrawn in place on a terminal, nothing otherwise (the caller
 * prints one summary line at the end). */
typedef struct {
    long total, done, failed;   /* done includes the points skipped by --resume       */
    long ran, todo;             /* computed now, of todo                              */
    double t0_s, last_s;
    int tty;
} bp_sweep_progress;
void bp_sweep_progress_start(bp_sweep_progress *pr, long total, long skipped,
                             long skipped_failed, long todo, int tty);
void bp_sweep_progress_point(bp_sweep_progress *pr, int ok);   /* one point finished */
void bp_sweep_progress_draw(bp_sweep_progress *pr, int final);
double bp_sweep_now_s(void);

/* Run the todo points on opts->jobs forked workers: each worker is forked once and takes
 * many points (two queued at a time); a point that crashes its worker is stored as failed
 * and the worker replaced.  Returns 0 when every todo point is stored, 4 on an I/O
 * error, 128 + signal when interrupted (every finished point is stored). */
int bp_sweep_run_pool(const bp_sweep_plan *p, const bp_sweep_opts *o, const long *todo,
                      long n_todo, bp_sweep_stats *st, char *err, size_t errlen);

/* Memory policy of a process that computes many points (workers, MPI compute ranks):
 * keep freed memory for the next point rather than returning it to the kernel. */
void bp_sweep_worker_memory(void);

/* MPI task farm (sweep_mpi.c; everything but the stubs needs BPSIM_MPI).  An MPI launch
 * is recognised by the launcher's environment (mpirun, srun); then rank 0 plans, hands
 * out points one at a time and stores the rows it receives (no shared file system is
 * needed), ranks 1..P-1 compute. */
void bp_sweep_mpi_init(void);      /* MPI_Init when this is an MPI launch             */
void bp_sweep_mpi_finalize(void);
int bp_sweep_mpi_size(void);       /* 1 when MPI is not active                        */
int bp_sweep_mpi_rank(void);       /* 0 when MPI is not active                        */
void bp_sweep_mpi_bcast(int *value);   /* rank 0's value to every rank                */
/* Rank 0: hand out todo, store the rows, progress; others: compute until told to stop.
 * Returns as bp_sweep_run_pool (on the other ranks 0). */
int bp_sweep_mpi_farm(const bp_sweep_plan *p, const bp_sweep_opts *o, const long *todo,
                      long n_todo, bp_sweep_stats *st, char *err, size_t errlen);

#endif
