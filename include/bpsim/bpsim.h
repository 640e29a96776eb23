/* bpsim.h - the public C interface of libbpsim (docs/api.md).
 *
 * This is the one installed header: the other headers under include/bpsim/ are the
 * library's internals and may change without notice.  Every function returns a named
 * status and writes its results through pointers; on failure it fills the caller's
 * bpsim_error (which may be NULL) with the message `bpsim` prints for the same input
 * (after "bpsim CMD: ").  Nothing here exits the process or keeps global state:
 * different cases may be loaded, run and queried from different threads at the same time
 * (one object must not be used by two threads at once).  bpsim_sweep is the exception: it forks worker processes and
 * handles SIGINT / SIGTERM / SIGHUP while it runs, so call it from one thread. */
#ifndef BPSIM_BPSIM_H
#define BPSIM_BPSIM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The version of bpsim: the only place it is written (the Makefile, bpsim.pc, the
 * shared library's name and summary.json read it from here). */
#define BPSIM_VERSION_MAJOR 0
#define BPSIM_VERSION_MINOR 1
#define BPSIM_VERSION "0.1"

/* The statuses; the values are the command line's exit statuses where there is one. */
typedef enum {
    BPSIM_OK = 0,
    BPSIM_ERR_INPUT = 2,   /* bad case file, override, key or argument value           */
    BPSIM_ERR_SOLVER = 3,  /* the integrator or an eigenvalue search failed            */
    BPSIM_ERR_IO = 4,      /* an output could not be written (nothing was)             */
    BPSIM_ERR_NOMEM = 5,   /* out of memory                                            */
    BPSIM_ERR_USAGE = 6    /* the API was misused: NULL object, index out of range     */
} bpsim_status;

/* Where a failed call explains itself: the message `bpsim CMD` prints after "bpsim CMD: ". */
typedef struct {
    bpsim_status status;
    char message[2048];
} bpsim_error;

/* "OK", "ERR_INPUT", ... */
const char *bpsim_status_name(bpsim_status s);
/* BPSIM_VERSION of the library actually loaded. */
const char *bpsim_version(void);
/* The versions of the libraries in use: "bpsim 0.1; SUNDIALS 6.4.1; KLU 1.3.9; OpenBLAS
 * 0.3.21 ..." (SUNDIALS and OpenBLAS as reported at run time, KLU as compiled). */
bpsim_status bpsim_version_info(char *buf, size_t len);

/* --- cases ---------------------------------------------------------------------- */

/* A case: the case file's text (read once, when loaded) and the overrides applied to it,
 * in order.  It is parsed and validated again by each run, exactly like
 * `bpsim run CASE --set ...`, so its messages name the file, line, key and value. */
typedef struct bpsim_case bpsim_case;

/* Read the case file at path and check its syntax, keys and values. */
bpsim_status bpsim_case_load(const char *path, bpsim_case **out, bpsim_error *err);
/* The same for a case file's text; name stands for the file's path in messages and
 * gives the case's name (its basename without extension), e.g. "study.ini". */
bpsim_status bpsim_case_from_string(const char *text, const char *name, bpsim_case **out,
                                    bpsim_error *err);
/* Apply the override "section.key=value" (as `--set`); checked at once. */
bpsim_status bpsim_case_set(bpsim_case *c, const char *assignment, bpsim_error *err);
/* An independent copy (e.g. one per thread, each with its own overrides). */
bpsim_status bpsim_case_copy(const bpsim_case *c, bpsim_case **out, bpsim_error *err);
/* The case's name (the basename of its path without the extension, as in summary.json's
 * case_name and bpsim run's default out/<name>) and its path (as given). */
const char *bpsim_case_name(const bpsim_case *c);
const char *bpsim_case_path(const bpsim_case *c);
void bpsim_case_free(bpsim_case *c);

/* --- tables ----------------------------------------------------------------------- */

/* A numeric table with named columns; every name carries its unit ("wL_m", "Q_N").  The
 * tables of a result belong to it; the tables of bpsim_modes belong to the caller. */
typedef struct bpsim_table bpsim_table;

int bpsim_table_ncols(const bpsim_table *t);
long bpsim_table_nrows(const bpsim_table *t);
/* Column col's name (NULL when out of range) and its unit: "m", "rad", "N", "m/s^2",
 * "s", "kg", "rad/s", ... or "1" for a dimensionless column. */
const char *bpsim_table_name(const bpsim_table *t, int col);
const char *bpsim_table_unit(const bpsim_table *t, int col);
/* The unit a column name carries ("uc_tip_acc_m_s2" -> "m/s^2"; "1" for none): the rule of
 * bpsim_table_unit for the tables of runs and of sweep.csv. */
const char *bpsim_unit(const char *column_name);
/* The index of the column named name, or -1. */
int bpsim_table_find(const bpsim_table *t, const char *name);
/* Copy column col (nrows values) into out. */
bpsim_status bpsim_table_column(const bpsim_table *t, int col, double *out);
/* The values, row-major (nrows x ncols), valid while the table lives. */
const double *bpsim_table_data(const bpsim_table *t);
/* Free a table returned by bpsim_modes (a result's tables are freed with it). */
void bpsim_table_free(bpsim_table *t);

/* --- runs ------------------------------------------------------------------------- */

typedef struct bpsim_result bpsim_result;

/* Integrate the case's model (any model; `solver.method = exact` for the closed form). */
bpsim_status bpsim_run(const bpsim_case *c, bpsim_result **out, bpsim_error *err);
/* history.csv: t_s, then the model's columns at every output.dt_s */
const bpsim_table *bpsim_result_history(const bpsim_result *r);
/* snapshots.csv: x_m, then w(x) at each output.snapshots_s (0 columns when none) */
const bpsim_table *bpsim_result_snapshots(const bpsim_result *r);
/* The model that ran: "linear", "cable", "axial", "delayed" or "coupled". */
const char *bpsim_result_model(const bpsim_result *r);
/* max |column| over the history and its time (summary.json "peaks"). */
bpsim_status bpsim_result_peak(const bpsim_result *r, int col, double *max_abs,
                               double *t_s);

/* The run's caveats, each once (summary.json "warnings"; `bpsim run` prints them on
 * stderr): snapshot times after solver.t_end_s that were dropped, and the coupled model's
 * rigid cable at a jump of the base velocity.  Their number, and warning i (NULL when i
 * is out of range or r is NULL). */
int bpsim_result_warnings(const bpsim_result *r);
const char *bpsim_result_warning(const bpsim_result *r, int i);

/* The integrator's statistics (summary.json "solver"). */
typedef struct {
    char method[16];          /* bdf, adams, exact or erk: the method that ran (auto
                                 resolved to erk or bdf)                               */
    char linear_solver[16];   /* dense, klu or none                                    */
    int states;
    long steps, rhs_evals, jac_evals, lin_setups, nonlin_iters, nonlin_conv_fails,
        err_test_fails, reinits;
    double wall_s;            /* wall time of the run, s                               */
} bpsim_stats;
bpsim_status bpsim_result_stats(const bpsim_result *r, bpsim_stats *st);

/* Write dir/history.csv, snapshots.csv and summary.json atomically (as bpsim run -o). */
bpsim_status bpsim_result_write(const bpsim_result *r, const char *dir, bpsim_error *err);
void bpsim_result_free(bpsim_result *r);

/* --- modes ------------------------------------------------------------------------ */

typedef enum {
    BPSIM_MODES_FLEX,    /* beam-pendulum modes: the columns of bpsim modes' modes.csv     */
    BPSIM_MODES_SHAPES,  /* their shapes: shapes.csv (x_m, psi_1..; last row the mass)    */
    BPSIM_MODES_CABLE,   /* cable + tip-mass modes: cable_modes.csv (bpsim modes --cable) */
    BPSIM_MODES_AXIAL    /* coupled extensional modes: axial_modes.csv (--axial)          */
} bpsim_modes_kind;

/* The eigenset of the case (as `bpsim modes CASE [--modes n]`); n_modes 0: the case's
 * model.flex_modes, cable.modes or axial.modes.  The caller frees *out. */
bpsim_status bpsim_modes(const bpsim_case *c, bpsim_modes_kind kind, int n_modes,
                         bpsim_table **out, bpsim_error *err);

/* --- sweeps ----------------------------------------------------------------------- */

typedef struct {
    int jobs;             /* worker processes (0: the number of cores)                 */
    int resume;           /* keep the points already stored in dir                     */
    int modes_only;       /* each point computes the eigenset only                     */
    int keep_histories;   /* also dir/histories/pNNNNNNNN/                              */
    int progress;         /* progress bar on stderr                                    */
} bpsim_sweep_opts;

/* `bpsim sweep` on the same fork pool: the case file at case_path with the overrides
 * set[0..n_set), the axes vary[0..n_vary) ("section.key=SPEC"), into dir (dir/sweep.csv;
 * NULL: out/<case>-sweep).  Returns BPSIM_OK when every point succeeded, BPSIM_ERR_SOLVER
 * when some failed (their rows say why; sweep.csv is complete), or the error. */
bpsim_status bpsim_sweep(const char *case_path, int n_set, const char *const *set,
                         int n_vary, const char *const *vary, const bpsim_sweep_opts *o,
                         const char *dir, bpsim_error *err);

#ifdef __cplusplus
}
#endif

#endif
