/* base.c - prescribed base motion, paper Eq. (20) with Eq. (20c) corrected (docs/models.md §3):
 * f'' = a e^(-z t)[(z^2 - w^2) sin wt - 2 z w cos wt]. */
#include "bpsim/base.h"

#include <math.h>

void bp_base_eval(const bp_base *b, double t_s, double *f, double *fd, double *fdd)
{
    double v = 0.0, d = 0.0, dd = 0.0;
    if (t_s >= 0.0 && t_s < b->duration_s) {
        double a = b->amplitude_m * exp(-b->decay_1_s * t_s);
        double w = b->omega_b_rad_s, z = b->decay_1_s;
        double s = sin(w * t_s), c = cos(w * t_s);
        v = a * s;
        d = a * (w * c - z * s);
        dd = a * ((z * z - w * w) * s - 2.0 * z * w * c);
    }
    if (f) *f = v;
    if (fd) *fd = d;
    if (fdd) *fdd = dd;
}
