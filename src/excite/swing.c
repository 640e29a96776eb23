/* swing.c - prescribed swing (swing.h): phi' = phi_mx w cos(w t), so
 * Fc = mp lc phi_mx^2 w^2 cos^2(w t) and Fc' = -mp lc phi_mx^2 w^3 sin(2 w t). */
#include "excite/swing.h"

#include <math.h>

void bp_swing_force(const bp_swing *s, double t_s, double *Fc_N, double *Fc_dot_N_s)
{
    double w = s->omega_o_rad_s, a = s->mass_kg * s->length_m * s->phi_mx_rad * s->phi_mx_rad;
    double c = cos(w * t_s);
    if (Fc_N) *Fc_N = a * w * w * c * c;
    if (Fc_dot_N_s) *Fc_dot_N_s = -a * w * w * w * sin(2.0 * w * t_s);
}
