/* pwexact.c - the Nigam-Jennings recurrence for a piecewise-linear base acceleration
 * (pwexact.h, docs/base-motion.md §2.4).
 *
 * On an interval with forcing p(tau) = p0 + r tau (p = -g f''), a particular solution is
 * P(tau) = (p0 + r tau)/w^2 - 2 zeta r / w^3 (P' = r/w^2), and the homogeneous part
 * e^{-zeta w tau}(C1 cos w_d tau + C2 sin w_d tau) matches q, q' at the interval's start:
 * C1 = q - P(0), C2 = (q' - r/w^2 + zeta w C1)/w_d.  Exact for any step length; the
 * exponential and the sine are computed once per distinct step (a uniform record: once). */
#include "exact/pwexact.h"

#include <math.h>

int bp_pwexact_init(bp_pwexact *o, double omega_rad_s, double zeta, double g, double q0,
                    double v0)
{
    if (!(zeta >= 0.0 && zeta < 1.0) || !(omega_rad_s > 0.0) || !isfinite(omega_rad_s))
        return -1;
    o->w = omega_rad_s;
    o->z = zeta;
    o->wd = omega_rad_s * sqrt(1.0 - zeta * zeta);
    o->g = g;
    o->q0 = o->q = q0;
    o->v0 = o->v = v0;
    o->k = 0;
    o->h = -1.0;
    return 0;
}

/* Advance (q, v) by tau over the interval starting at knot k, with e, c, s of tau. */
static void step(const bp_pwexact *o, const bp_motion *m, long k, double e, double c,
                 double s, double tau, double *q, double *v)
{
    double w2 = o->w * o->w, zw = o->z * o->w;
    double p0 = -o->g * m->a_m_s2[k], r = -o->g * m->j_m_s3[k];
    double P0 = p0 / w2 - 2.0 * o->z * r / (w2 * o->w);
    double C1 = *q - P0, C2 = (*v - r / w2 + zw * C1) / o->wd;
    *q = P0 + r * tau / w2 + e * (C1 * c + C2 * s);
    *v = r / w2 + e * ((o->wd * C2 - zw * C1) * c - (o->wd * C1 + zw * C2) * s);
}

static void coefficients(const bp_pwexact *o, double tau, double *e, double *c, double *s)
{
    *e = exp(-o->z * o->w * tau);
    *c = cos(o->wd * tau);
    *s = sin(o->wd * tau);
}

void bp_pwexact_eval(bp_pwexact *o, const bp_motion *m, double t_s, double *q, double *v)
{
    if (t_s < m->t_s[o->k]) {            /* behind the cursor: from the start again */
        o->k = 0;
        o->q = o->q0;
        o->v = o->v0;
    }
    while (o->k + 1 < m->n && m->t_s[o->k + 1] <= t_s) {
        double h = m->t_s[o->k + 1] - m->t_s[o->k];
        /* the same step to 1e-12 (a uniform record's t_k = k dt differ in the last bits) */
        if (!(fabs(h - o->h) <= 1e-12 * h)) {
            o->h = h;
            coefficients(o, h, &o->e, &o->c, &o->s);
        }
        step(o, m, o->k, o->e, o->c, o->s, h, &o->q, &o->v);
        o->k++;
    }
    double tau = t_s - m->t_s[o->k], qq = o->q, vv = o->v;
    if (tau > 0.0) {
        double e, c, s;
        coefficients(o, tau, &e, &c, &s);
        step(o, m, o->k, e, c, s, tau, &qq, &vv);
    }
    if (q) *q = qq;
    if (v) *v = vv;
}
