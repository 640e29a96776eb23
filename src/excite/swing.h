/* swing.h - the prescribed pendulum swing of paper Eq. (38), phi(t) = phi_mx sin(omega_o t),
 * and the centrifugal force it puts on the cable, Fc = mp lc phi'^2 (Eq. 21), with Fc'. */
#ifndef BPSIM_SWING_H
#define BPSIM_SWING_H

typedef struct {
    double phi_mx_rad, omega_o_rad_s, mass_kg, length_m;
} bp_swing;

/* Fc (N) and dFc/dt (N/s) at t (s); either pointer may be NULL. */
void bp_swing_force(const bp_swing *s, double t_s, double *Fc_N, double *Fc_dot_N_s);

#endif
