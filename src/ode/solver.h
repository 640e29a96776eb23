/* solver.h - the one solver interface every bpsim model runs on: CVODE's BDF (Newton;
 * dense or KLU with the model's analytic Jacobian) or Adams (fixed point), or ARKODE's
 * explicit Runge-Kutta ERKStep (order 4, 6 or 8) for the non-stiff runs; each is a step
 * type behind the same calls (steptype.h, docs/solvers.md), every SUNDIALS call checked,
 * stop times for breakpoints, statistics accumulated across re-inits. */
#ifndef BPSIM_SOLVER_H
#define BPSIM_SOLVER_H

#include <stddef.h>

#include "io/case.h"
#include "ode/jacpattern.h"
#include "ode/layout.h"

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
    bp_method method;              /* BDF, ADAMS or ERK (EXACT and AUTO never reach it) */
    int erk_order;                 /* ERK: 4, 6 or 8 (solver.erk_order)             */
    bp_erk_pair8 erk_pair8;        /* ERK at order 8: the pair (solver.erk_pair8)   */
    double omega_max_rad_s;        /* ERK: highest frequency of the system; the step is
                                      kept inside the pair's stability limit on the
                                      imaginary axis, beta / omega (0: no limit)       */
    bp_linsolver linear_solver;    /* AUTO picks by size                            */
    double rtol, atol;
    bp_error_norm error_norm;      /* COMPONENT: the integrators' standard weights;
                                      RESPONSE: relative to the response, errweight.h */
    const bp_layout *layout;       /* the model's state layout (owned by the model):
                                      the groups of error_norm = response            */
    long max_steps;
    double max_step_s;             /* 0: no limit                                   */
} bp_solver_opts;

typedef struct {
    long steps, rhs_evals, jac_evals, lin_setups, nonlin_iters, nonlin_conv_fails,
         err_test_fails, reinits;
    double last_step_s;
    const char *linear_solver;     /* "dense", "klu" or "none" (Adams, ERK)         */
} bp_solver_stats;

typedef struct bp_solver bp_solver;

/* States up to this count use the dense solver when linear_solver = auto: the measured
 * dense/KLU crossover lies at 5-6 states and the Jacobian's density does not move it, so
 * auto decides by size alone (docs/bench.md, "Dense vs KLU: the measurements behind
 * BP_AUTO_DENSE_MAX"). */
#define BP_AUTO_DENSE_MAX 6

/* 1 when linear_solver = auto uses KLU for this Jacobian pattern (by its size, above). */
int bp_solver_auto_klu(const bp_jacpattern *p);

bp_solver_opts bp_solver_opts_from_case(const bp_case *c);

/* Create and initialise the integrator of o->method at (t0, y0).  On failure returns a non-zero status and
 * writes a message into err (size errlen). */
int bp_solver_create(const bp_ode *ode, const bp_solver_opts *o, double t0, const double *y0,
                     bp_solver **out, char *err, size_t errlen);
/* Restart at (t0, y0) after a discontinuity (CVodeReInit, ERKStepReInit; statistics are
 * kept). */
int bp_solver_reinit(bp_solver *s, double t0, const double *y0);
/* Never step past tstop (must be set again after each stop in SUNDIALS 6.4). */
int bp_solver_set_stop(bp_solver *s, double tstop);
/* Integrate to tout (normal mode) or one internal step (one_step = 1).  Writes the time
 * reached and y there.  Returns 0 or the (negative) SUNDIALS flag; on failure err holds
 * the flag name, the time reached and a hint.  In normal mode ERK lands on tout exactly
 * (its dense output is of lower order than its steps); CVODE interpolates. */
int bp_solver_advance(bp_solver *s, double tout, int one_step, double *t_reached, double *y,
                      char *err, size_t errlen);
/* Interpolated y (k = 0) or its k-th derivative at t within the last step (CVodeGetDky,
 * ERKStepGetDky). */
int bp_solver_dky(bp_solver *s, double t, int k, double *out);
/* The n error weights the integrator used for its last step, w_i = 1 / (rtol |y_i| +
 * atol) or those of solver.error_norm = response (errweight.h); 0 or a SUNDIALS flag. */
int bp_solver_error_weights(bp_solver *s, double *w);
void bp_solver_get_stats(const bp_solver *s, bp_solver_stats *st);
void bp_solver_free(bp_solver *s);
/* 1 when the solver's dense output is of lower order than its steps, so a driver that
 * wants full accuracy at its output times must stop there (ERK); 0 for CVODE. */
int bp_solver_lands_on_outputs(const bp_solver *s);
/* "cvode" or "erk". */
const char *bp_solver_type_name(const bp_solver *s);

/* Reuse of the integrator memory across runs (a sweep worker's consecutive points): a slot
 * keeps the solver of the last run.  bp_solver_acquire recycles it when the new problem
 * has the same size, method, resolved linear solver (dense / KLU) and Jacobian pattern
 * (n, colptr, rowind equal): CVodeReInit, then the tolerances, max_steps and max_step
 * set again (CVODE keeps options across a re-init; error_norm = response: new weights,
 * maxima zero), the statistics and the non-finite breaker reset; the matrix, the linear and nonlinear solvers and the vectors are kept.
 * The result is identical to a new solver's: CVodeReInit resets exactly what CVodeInit
 * initialises, and the first CVode call re-initialises the linear solver interface
 * (counters) and the linear solver (KLU: a new symbolic analysis and full factorization,
 * as for a new solver; SUNDIALS 6.4 does this on every re-init, also at breakpoints).
 * A stop time is never cleared (SUNDIALS 6.4 has no CVodeClearStopTime): set one before
 * advancing, as bp_run does.  Otherwise (slot NULL, empty or incompatible) it is
 * bp_solver_create.  Statistics are per acquisition. */
typedef struct {
    bp_solver *idle;      /* the solver kept for the next run (NULL: none)              */
    long created, reused; /* acquisitions that built a new solver / recycled the idle one */
} bp_solver_slot;
int bp_solver_acquire(bp_solver_slot *slot, const bp_ode *ode, const bp_solver_opts *o,
                      double t0, const double *y0, bp_solver **out, char *err, size_t errlen);
/* Give s back: kept in the slot when reusable (the run succeeded), freed otherwise or
 * when slot is NULL. */
void bp_solver_release(bp_solver_slot *slot, bp_solver *s, int reusable);
/* Free the kept solver. */
void bp_solver_slot_clear(bp_solver_slot *slot);

#endif
