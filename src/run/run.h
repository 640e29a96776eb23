/* run.h - the shared run loop: integrate a model over the output grid with CVODE (or
 * evaluate its exact closed form), stopping and re-initialising at every breakpoint, and
 * write history.csv, snapshots.csv and summary.json atomically. */
#ifndef BPSIM_RUN_H
#define BPSIM_RUN_H

#include <stddef.h>

#include "io/case.h"
#include "models/model.h"
#include "ode/solver.h"
#include "io/table.h"

#define BP_RUN_MAX_WARNINGS 8

typedef struct {
    bp_table history;      /* model columns at every output.dt_s                    */
    bp_table snapshots;    /* x_m, then w(x) at each output.snapshots_s             */
    bp_solver_stats stats;
    double wall_s;
    int exact;             /* 1: evaluated by the closed form, no CVODE             */
    bp_method method;      /* the method that ran (auto resolved to erk or bdf)     */
    int erk_order;         /* the ERK pair that ran (4, 6, 8; 0: not erk)           */
    int n_warnings;        /* caveats about this run (dropped snapshots, the model's) */
    char warnings[BP_RUN_MAX_WARNINGS][512];
} bp_run_result;

/* Run the model.  Snapshot times after solver.t_end_s are not taken (bp_case_validate
 * refuses a list with none inside the run); that, and the model's own caveat
 * (bp_model.warning), are reported in r->warnings, each once, for the caller to print;
 * bp_run_write puts them in summary.json.  Returns 0, 3 on a solver failure (err: CVODE
 * flag, time reached, hint), or -1 on no memory. */
int bp_run(const bp_case *c, bp_model *m, bp_run_result *r, char *err, size_t errlen);
/* The same, taking the CVODE solver from slot and leaving it there for the next run when
 * this one succeeded (bp_solver_acquire: recycled when the ODE's size, method, linear
 * solver and pattern match; results and statistics identical to bp_run's).  slot NULL:
 * bp_run.  The delay models' DDE driver (dde.c) always builds its own solver. */
int bp_run_reuse(const bp_case *c, bp_model *m, bp_solver_slot *slot, bp_run_result *r,
                 char *err, size_t errlen);
void bp_run_result_free(bp_run_result *r);

/* Peak |value| of column `col` of the history and its time. */
void bp_run_peak(const bp_table *t, int col, double *max_abs, double *t_at);

/* Write history.csv, snapshots.csv (if any) and summary.json into dir, atomically.
 * Returns 0 or -1 (err filled). */
int bp_run_write(const bp_case *c, const bp_model *m, const bp_run_result *r,
                 const char *dir, char *err, size_t errlen);
/* The same into dir/sub, where every component of sub is a directory bpsim owns (created,
 * never followed through a symbolic link: the variants of compare, a sweep's
 * histories/pNNNNNNNN). */
int bp_run_write_in(const bp_case *c, const bp_model *m, const bp_run_result *r,
                    const char *dir, const char *sub, char *err, size_t errlen);

#endif
