/* solver.h - the one CVODE driver every bpsim model runs on: BDF (Newton; dense or KLU
 * with the model's analytic Jacobian) or Adams (fixed point), every SUNDIALS call checked
 * by one helper, stop times for breakpoints, statistics accumulated across re-inits. */
#ifndef BPSIM_SOLVER_H
#define BPSIM_SOLVER_H

#include <stddef.h>

#include "bpsim/case.h"
#include "bpsim/jacpattern.h"

/* dy/dt = rhs(t, y); returns 0, > 0 for a recoverable error, < 0 for a fatal one. */
typedef int (*bp_rhs_fn)(double t, const double *y, double *ydot, void *user);
/* Jacobian values, one per slot of the model's bp_jacpattern, at (t, y). */
typedef int (*bp_jac_fn)(double t, const double *y, double *slot_vals, void *user);

typedef struct {
    int n;
    bp_rhs_fn rhs;
    bp_jac_fn jac;                 /* may be NULL only with Adams                  */
    const bp_jacpattern *pattern;  /* owned by the model                           */
    void *user;
} bp_ode;

typedef struct {
    bp_method method;              /* BDF or ADAMS (EXACT never reaches the solver) */
    bp_linsolver linear_solver;    /* AUTO picks by size                            */
    double rtol, atol;
    long max_steps;
    double max_step_s;             /* 0: no limit                                   */
} bp_solver_opts;

typedef struct {
    long steps, rhs_evals, jac_evals, lin_setups, nonlin_iters, nonlin_conv_fails,
         err_test_fails, reinits;
    double last_step_s;
    const char *linear_solver;     /* "dense", "klu" or "none" (Adams)              */
} bp_solver_stats;

typedef struct bp_solver bp_solver;

/* States up to this count use the dense solver when linear_solver = auto.  Measured by
 * make bench (docs/bench.md): dense is > 5 % faster only at <= 4 states, KLU > 5 % faster
 * from 10 states on; the fitted crossover is at 5-6 states. */
#define BP_AUTO_DENSE_MAX 6

bp_solver_opts bp_solver_opts_from_case(const bp_case *c);

/* Create and initialise CVODE at (t0, y0).  On failure returns a non-zero status and
 * writes a message into err (size errlen). */
int bp_solver_create(const bp_ode *ode, const bp_solver_opts *o, double t0, const double *y0,
                     bp_solver **out, char *err, size_t errlen);
/* Restart at (t0, y0) after a discontinuity (CVodeReInit; statistics are kept). */
int bp_solver_reinit(bp_solver *s, double t0, const double *y0);
/* Never step past tstop (must be set again after each stop in SUNDIALS 6.4). */
int bp_solver_set_stop(bp_solver *s, double tstop);
/* Integrate to tout (CV_NORMAL) or one internal step (one_step = 1).  Writes the time
 * reached and y there.  Returns 0 or the (negative) CVODE flag; on failure err holds the
 * flag name, the time reached and a hint. */
int bp_solver_advance(bp_solver *s, double tout, int one_step, double *t_reached, double *y,
                      char *err, size_t errlen);
/* Interpolated y (k = 0) or its k-th derivative at t within the last step (CVodeGetDky). */
int bp_solver_dky(bp_solver *s, double t, int k, double *out);
void bp_solver_get_stats(const bp_solver *s, bp_solver_stats *st);
void bp_solver_free(bp_solver *s);

#endif
