/* exact.h - closed-form solution of one damped modal oscillator driven by the base motion
 * of base.h:  q'' + 2 zeta w q' + w^2 q = c0 f(t) + c1 f'(t).  The oracle of the tests and
 * the `solver.method = exact` fast path for linear cases. */
#ifndef BPSIM_EXACT_H
#define BPSIM_EXACT_H

#include "excite/base.h"

typedef struct {
    double omega_rad_s, zeta, c0, c1;   /* oscillator and forcing coefficients */
    double q0, v0;                      /* state at t = 0                      */
    /* derived by bp_exact_init: */
    double pr, pi;                      /* particular-solution complex amplitude */
    double A, B;                        /* homogeneous constants on [0, t_s)     */
    double As, Bs;                      /* free decay after t_s                  */
    bp_base base;
} bp_exact_osc;

/* Prepare the solution; returns 0, or -1 when zeta >= 1 or the forcing is exactly
 * resonant with the damped oscillator (no bounded closed form of this type). */
int bp_exact_init(bp_exact_osc *o, const bp_base *base, double omega_rad_s, double zeta,
                  double c0, double c1, double q0, double v0);
/* q(t) and q'(t) (either pointer may be NULL). */
void bp_exact_eval(const bp_exact_osc *o, double t_s, double *q, double *v);

/* Marching on a uniform grid t, t + dt, t + 2 dt, ... (the output grid of a run): with
 * W = e^{s t} and U = e^{lambda t}, lambda = -zeta w + i w_d, the solution is
 * q = Im(P W) + Re(C U), so each step is two complex multiplications instead of the
 * exponentials and sines of bp_exact_eval (17x faster; the rounding grows like n eps).
 * A cursor never marches across t_s: bp_exact_cursor_start again there. */
typedef struct {
    double t, dt;
    double wr, wi, ur, ui;     /* W and U at t                                        */
    double er, ei, rr, ri;     /* e^{s dt} and e^{lambda dt}                          */
    int after;                 /* 1: t >= t_s (free decay from the state at t_s)      */
} bp_exact_cursor;

/* Position the cursor at t with step dt. */
void bp_exact_cursor_start(const bp_exact_osc *o, double t_s, double dt_s, bp_exact_cursor *c);
/* q(t), q'(t) at the cursor. */
void bp_exact_cursor_eval(const bp_exact_osc *o, const bp_exact_cursor *c, double *q, double *v);
/* Advance the cursor by dt. */
void bp_exact_cursor_next(bp_exact_cursor *c);

#endif
