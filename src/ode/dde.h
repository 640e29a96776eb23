/* dde.h - the driver loop for delay-differential models on the one CVODE driver (solver.h):
 * one internal step at a time, every accepted step pushed into the history buffer
 * (history.h), stops exactly on the breaking points t0 + sum_i k_i Dt_i, re-initialisation
 * at the RHS's own discontinuities, output at requested times by CVodeGetDky.
 *
 * Strategy (docs/models.md §6):
 * - Short delays: the step is capped at the smallest positive delay (max_step_s), as RETARD
 *   and DelayDiffEq's constrained mode do, so the RHS at t_n + h reads z(t_n + h - Dt) with
 *   t_n + h - Dt <= t_n: always in the stored past, never an extrapolation, never the
 *   previous step's Nordsieck polynomial.  (The alternative, iterating the step on its own
 *   interpolant as dde23 does, is not implemented.)  The cap costs steps only when the delay
 *   is shorter than the step CVODE would take.
 * - Interpolation accuracy: after each accepted step the history's interpolant at the
 *   step's midpoint is compared with CVODE's own dense output there (CVodeGetDky, valid on
 *   the last step); where they differ by more than the tolerance, interior points from the
 *   dense output are inserted (halving, left to right, at most hist_max_halvings times).
 *   So the history matches the integrator's own interpolant whatever its order: CVODE's
 *   Adams goes up to order 12 and takes steps of 0.84 on y' = -y(t-1) at rtol 1e-8, where
 *   the quintic alone is 4.5e4 rtol off (1.9 rtol with the check, 14 points added over
 *   150 steps).  For BDF (order <= 5) the quintic passes the check almost always (3
 *   points in 559 steps at rtol 1e-10); the cubic needs 923.
 * - Breaking points: a jump of z' at t0 (history and solution slopes differ) or at a source
 *   s (an RHS discontinuity, e.g. the base stop t_s) reappears one derivative higher at
 *   s + Dt, s + 2 Dt, ...; with several delays at s + sum_i k_i Dt_i (e.g. 1/3 + 1/5).  The
 *   driver stops on every such time with sum_i k_i <= order (default 5, BDF's top order:
 *   beyond, the jump is in z^(7) or higher) and sets the stop time again
 *   after each one, as SUNDIALS 6.4 requires, and marks the point in the history (no
 *   interpolation stencil crosses it).  It also re-inits CVODE there: the Nordsieck history
 *   of a multistep method spans the jump (measured: y' = -y(t-1) at rtol 1e-10 without the
 *   re-init stepped from the exactly linear piece on [0, 1] into the quadratic one with a
 *   large step and stopped with CV_ERR_FAILURE at t = 1); the restart costs a few small
 *   steps per point.  At a source it first calls at_source, and pushes the right limit of
 *   z' after the re-init (the left limit comes from CVodeGetDky(t, 1)). */
#ifndef BPSIM_DDE_H
#define BPSIM_DDE_H

#include <stddef.h>

#include "ode/history.h"
#include "ode/solver.h"

#define BP_DDE_DEFAULT_ORDER 5
#define BP_DDE_DEFAULT_HALVINGS 6

/* The stored quantities of state y at t: z (hist->m values) and z' = dz/dy ydot + dz/dt.
 * Returns 0 or non-zero on failure. */
typedef int (*bp_dde_store_fn)(double t, const double *y, const double *ydot, double *z,
                               double *zdot, void *user);
/* Called at source k (time t, s) once CVODE has landed there, before the re-init; may change
 * y and must switch the RHS to its right-side form (the step landing on t used the left
 * one, as in bp_model.at_break).  Returns 0 or non-zero on failure. */
typedef int (*bp_dde_source_fn)(int k, double t, double *y, void *user);
/* Called with the state at each requested output time t (s). */
typedef int (*bp_dde_output_fn)(double t, const double *y, void *user);

typedef struct {
    const bp_ode *ode;             /* its RHS reads z(t - Dt_i) from hist (bp_history_eval) */
    bp_history *hist;              /* filled here; hist->max_delay_s >= every delay        */
    bp_dde_store_fn store;         /* NULL: z = y (hist->m == ode->n)                      */
    void *store_user;
    int n_delays;
    const double *delays_s;        /* Dt_i (s); zero delays are ignored (undelayed)        */
    int order;                     /* breaking-point order; 0: BP_DDE_DEFAULT_ORDER        */
    int n_sources;                 /* RHS discontinuities in (t0, t_end), increasing       */
    const double *sources_s;
    bp_dde_source_fn at_source;    /* may be NULL                                          */
    void *source_user;
    bp_dde_output_fn output;       /* may be NULL                                          */
    void *output_user;
    int slope_from_dky;            /* 0: z' from the RHS at each accepted point (one more
                                      RHS call per step); 1: from CVodeGetDky(t_n, 1)       */
    int no_reinit_at_breaks;       /* 1: re-init only at sources, not at the propagated
                                      breaking points (measured: fails, see below)          */
    int no_step_cap;               /* 1: do NOT cap the step at the delay (only to show the
                                      extrapolation it avoids, tests)                       */
    /* interpolation check (see the top of this file): |z_hist - z_cvode| at each step's
     * midpoint must be <= hist_rtol |z| + hist_atol (units of z) */
    double hist_rtol;              /* 0: the solver's rtol                                  */
    double hist_atol;              /* 0: the solver's atol when z = y; with a store
                                      function hist_rtol x the largest |z_i| so far          */
    int hist_max_halvings;         /* 0: BP_DDE_DEFAULT_HALVINGS; < 0: no check            */
} bp_dde;

typedef struct {
    bp_solver_stats solver;        /* CVODE statistics over all segments                   */
    long steps;                    /* accepted CVODE steps                                 */
    long breaks_hit, reinits;      /* breaking points landed on exactly; CVODE re-inits     */
    long slope_rhs_evals;          /* RHS calls made by the driver for z'                  */
    double max_step_s;             /* largest accepted step (s)                            */
    double step_cap_s;             /* cap used (s); 0 when none                            */
    long hist_checks, hist_points; /* interpolation checks made; interior points added     */
} bp_dde_stats;

/* Breaking points in (t0, t_end) (t_end is always the last stop): the sources, plus t0 and every source shifted by
 * sum_i k_i Dt_i with 1 <= sum_i k_i <= order, sorted, merged within BP_HISTORY_TIME_TOL.
 * *times (and *source_of: index of the source a point coincides with, or -1) are malloc'ed
 * arrays of *n entries (NULL when *n = 0).  Returns 0 or -1 (no memory, bad argument). */
int bp_dde_breakpoints(double t0, double t_end, int n_delays, const double *delays_s, int order,
                       int n_sources, const double *sources_s, double **times, int **source_of,
                       int *n);

/* Integrate y' = f(t, y, z(t - Dt_i)) from (t0, y0) to t_end with solver options o (the
 * step cap is added to o->max_step_s, never loosened).  Pushes (t0, z(y0), z'(t0+)) first
 * (the RHS at t0 reads the initial function), then every accepted step.  Writes the state
 * at each of the n_out non-decreasing times t_out in [t0, t_end] to y_out (n_out x n, row
 * major; may be NULL) and passes it to d->output.  The RHS should return 1 (recoverable)
 * when bp_history_eval fails with BP_HISTORY_ETOO_NEW (CVODE then retries a shorter
 * step; with the cap it does not happen).  st may be NULL.  Returns 0, a negative
 * CVODE flag (err: flag, time reached, hint), or -1 for another failure (err says which). */
int bp_dde_integrate(const bp_dde *d, const bp_solver_opts *o, double t0, const double *y0,
                     double t_end, int n_out, const double *t_out, double *y_out,
                     bp_dde_stats *st, char *err, size_t errlen);

#endif
