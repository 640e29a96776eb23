/* steptype.h - a time integrator as a pluggable step type of the solver layer (in the
 * spirit of GSL's gsl_odeiv2_step_type): a const descriptor of function pointers behind
 * the one bp_solver interface (solver.h), so the run loop (run.c) and the DDE driver
 * (dde.c) drive CVODE and ARKODE's ERKStep through the same calls.  docs/solvers.md. */
#ifndef BPSIM_STEPTYPE_H
#define BPSIM_STEPTYPE_H

#include <stddef.h>

#include "ode/solver.h"

typedef struct {
    const char *name;      /* "cvode", "erk"                                          */
    /* 1: the dense output (dky) is of lower order than the step, so the drivers land on
     * every output time instead of interpolating (advance() does it in normal mode; the
     * DDE driver adds the output times to its stops) */
    int lands_on_outputs;
    int (*create)(const bp_ode *ode, const bp_solver_opts *o, double t0, const double *y0,
                  void **impl, char *err, size_t errlen);
    int (*reinit)(void *impl, double t0, const double *y0);
    int (*set_stop)(void *impl, double tstop);
    int (*advance)(void *impl, double tout, int one_step, double *t_reached, double *y,
                   char *err, size_t errlen);
    int (*dky)(void *impl, double t, int k, double *out);
    /* the error weights of the last step (CVodeGetErrWeights, ERKStepGetErrWeights) */
    int (*error_weights)(void *impl, double *w);
    void (*get_stats)(const void *impl, bp_solver_stats *st);
    /* put impl in the state create() leaves a new one in, for the new problem at
     * (t0, y0); 0 when done, non-zero when impl cannot serve it (then it is freed) */
    int (*recycle)(void *impl, const bp_ode *ode, const bp_solver_opts *o, double t0,
                   const double *y0);
    void (*destroy)(void *impl);
} bp_step_type;

extern const bp_step_type bp_step_cvode;   /* BDF (Newton) or Adams (fixed point): solver_cvode.c */
extern const bp_step_type bp_step_erk;     /* ARKODE ERKStep, order 4, 6 or 8: solver_erk.c     */

/* The step type a solver method runs on (BDF, ADAMS: CVODE; ERK: ERKStep). */
const bp_step_type *bp_step_type_for(bp_method method);

#endif
