/* exact.h - closed-form solution of one damped modal oscillator driven by the base motion
 * of base.h:  q'' + 2 zeta w q' + w^2 q = c0 f(t) + c1 f'(t).  The oracle of the tests and
 * the `solver.method = exact` fast path for linear cases. */
#ifndef BPSIM_EXACT_H
#define BPSIM_EXACT_H

#include "bpsim/base.h"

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

#endif
