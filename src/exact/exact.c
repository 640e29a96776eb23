/* exact.c - closed-form response of q'' + 2 z w q' + w^2 q = c0 f + c1 f' (exact.h).
 *
 * With s = -zeta_b + i omega_b, f = Im(a e^{st}) and f' = Im(a s e^{st}), so the forcing is
 * Im(a (c0 + c1 s) e^{st}) and a particular solution is q_p = Im(P e^{st}) with
 * P = a (c0 + c1 s) / (s^2 + 2 zeta w s + w^2).  The homogeneous part
 * e^{-zeta w t}(A cos w_d t + B sin w_d t), w_d = w sqrt(1 - zeta^2), matches q(0), q'(0).
 * After t_s the forcing is zero and the oscillator decays freely from its state at t_s. */
#include "exact/exact.h"

#include <complex.h>
#include <math.h>

static void forced_eval(const bp_exact_osc *o, double t, double *q, double *v)
{
    double complex s = -o->base.decay_1_s + I * o->base.omega_b_rad_s;
    double complex P = o->pr + I * o->pi;
    double complex e = cexp(s * t);
    double w = o->omega_rad_s, z = o->zeta, wd = w * sqrt(1.0 - z * z);
    double h = exp(-z * w * t), c = cos(wd * t), sn = sin(wd * t);
    double qh = h * (o->A * c + o->B * sn);
    double vh = h * ((-z * w * o->A + wd * o->B) * c + (-z * w * o->B - wd * o->A) * sn);
    if (q) *q = cimag(P * e) + qh;
    if (v) *v = cimag(P * s * e) + vh;
}

int bp_exact_init(bp_exact_osc *o, const bp_base *base, double omega_rad_s, double zeta,
                  double c0, double c1, double q0, double v0)
{
    if (!(zeta >= 0.0 && zeta < 1.0) || !(omega_rad_s > 0.0))
        return -1;
    o->omega_rad_s = omega_rad_s;
    o->zeta = zeta;
    o->c0 = c0;
    o->c1 = c1;
    o->q0 = q0;
    o->v0 = v0;
    o->base = *base;
    double complex s = -base->decay_1_s + I * base->omega_b_rad_s;
    double complex den = s * s + 2.0 * zeta * omega_rad_s * s + omega_rad_s * omega_rad_s;
    /* near resonance the particular and homogeneous parts cancel catastrophically: refuse
     * (the caller falls back to CVODE) well before the closed form loses its digits */
    if (!(cabs(den) > 1e-7 * (omega_rad_s * omega_rad_s + cabs(s) * cabs(s))))
        return -1;
    double complex P = base->amplitude_m * (c0 + c1 * s) / den;
    o->pr = creal(P);
    o->pi = cimag(P);
    double wd = omega_rad_s * sqrt(1.0 - zeta * zeta);
    o->A = q0 - cimag(P);
    o->B = (v0 - cimag(P * s) + zeta * omega_rad_s * o->A) / wd;
    o->As = o->Bs = 0.0;
    if (isfinite(base->duration_s)) {
        double qs, vs, ts = base->duration_s;
        forced_eval(o, ts, &qs, &vs);
        o->As = qs;
        o->Bs = (vs + zeta * omega_rad_s * qs) / wd;
    }
    return 0;
}

void bp_exact_eval(const bp_exact_osc *o, double t_s, double *q, double *v)
{
    double ts = o->base.duration_s;
    if (!(t_s >= ts)) {
        forced_eval(o, t_s, q, v);
        return;
    }
    double w = o->omega_rad_s, z = o->zeta, wd = w * sqrt(1.0 - z * z), t = t_s - ts;
    double h = exp(-z * w * t), c = cos(wd * t), sn = sin(wd * t);
    if (q) *q = h * (o->As * c + o->Bs * sn);
    if (v) *v = h * ((-z * w * o->As + wd * o->Bs) * c + (-z * w * o->Bs - wd * o->As) * sn);
}

void bp_exact_cursor_start(const bp_exact_osc *o, double t_s, double dt_s, bp_exact_cursor *c)
{
    double w = o->omega_rad_s, z = o->zeta, wd = w * sqrt(1.0 - z * z);
    double complex lam = -z * w + I * wd, s = -o->base.decay_1_s + I * o->base.omega_b_rad_s;
    c->t = t_s;
    c->dt = dt_s;
    c->after = t_s >= o->base.duration_s;
    double tau = c->after ? t_s - o->base.duration_s : t_s;
    double complex W = c->after ? 0.0 : cexp(s * t_s), U = cexp(lam * tau);
    double complex E = cexp(s * dt_s), R = cexp(lam * dt_s);
    c->wr = creal(W); c->wi = cimag(W);
    c->ur = creal(U); c->ui = cimag(U);
    c->er = creal(E); c->ei = cimag(E);
    c->rr = creal(R); c->ri = cimag(R);
}

void bp_exact_cursor_eval(const bp_exact_osc *o, const bp_exact_cursor *c, double *q, double *v)
{
    double w = o->omega_rad_s, z = o->zeta, wd = w * sqrt(1.0 - z * z);
    double complex lam = -z * w + I * wd, s = -o->base.decay_1_s + I * o->base.omega_b_rad_s;
    double complex W = c->wr + I * c->wi, U = c->ur + I * c->ui;
    double complex C = c->after ? o->As - I * o->Bs : o->A - I * o->B;
    double complex P = c->after ? 0.0 : o->pr + I * o->pi;
    if (q) *q = cimag(P * W) + creal(C * U);
    if (v) *v = cimag(P * s * W) + creal(C * lam * U);
}

void bp_exact_cursor_next(bp_exact_cursor *c)
{
    double wr = c->wr * c->er - c->wi * c->ei, wi = c->wr * c->ei + c->wi * c->er;
    double ur = c->ur * c->rr - c->ui * c->ri, ui = c->ur * c->ri + c->ui * c->rr;
    c->wr = wr; c->wi = wi; c->ur = ur; c->ui = ui;
    c->t += c->dt;
}
