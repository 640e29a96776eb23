/* pwexact.h - the exact response of one damped modal oscillator to a base motion whose
 * acceleration is piecewise linear (motion.h):
 *     q'' + 2 zeta w q' + w^2 q = -g f''(t),
 * by the Nigam-Jennings recurrence: one exact step per interval of the motion (the
 * closed form of a linear forcing over the interval), then a partial step to the time
 * asked (docs/base-motion.md §2.4).  The solver.method = exact path of the linear model
 * for base.motion = record | move, and the oracle of the tests. */
#ifndef BPSIM_PWEXACT_H
#define BPSIM_PWEXACT_H

#include "excite/motion.h"

typedef struct {
    double w, z, wd, g;        /* oscillator and forcing coefficient                 */
    double q0, v0;             /* state at t = 0                                     */
    long k;                    /* the cursor: state (q, v) at knot k                 */
    double q, v;
    double h, e, c, s;         /* the last full step and e^{-zwh}, cos, sin(w_d h)    */
} bp_pwexact;

/* Returns 0, or -1 when zeta >= 1 or w <= 0 (no underdamped closed form). */
int bp_pwexact_init(bp_pwexact *o, double omega_rad_s, double zeta, double g, double q0,
                    double v0);
/* q(t), q'(t) (either may be NULL).  Marches the cursor forward from its knot (times
 * asked in increasing order cost one step per interval in all); an earlier time restarts
 * it from t = 0. */
void bp_pwexact_eval(bp_pwexact *o, const bp_motion *m, double t_s, double *q, double *v);

#endif
