/* base.h - the prescribed base motion of paper Eq. (20) with the sign of f'' corrected
 * (docs/models.md §3): f(t) = a_b exp(-zeta_b t) sin(omega_b t) for 0 <= t < t_s, 0 after. */
#ifndef BPSIM_BASE_H
#define BPSIM_BASE_H

typedef struct {
    double amplitude_m, omega_b_rad_s, decay_1_s, duration_s;
} bp_base;

/* f (m), f' (m/s), f'' (m/s^2) at t (s); any pointer may be NULL.  For t >= t_s all are 0
 * (the base has stopped); at t exactly t_s the value after the stop is returned, so
 * integrators must stop at t_s (the caller's contract). */
void bp_base_eval(const bp_base *b, double t_s, double *f, double *fd, double *fdd);

#endif
