/* cablemodes.c - extensional modes of the cable with a tip mass (paper Sec. 3.1, docs/models.md §4).
 *
 * Derivation (Eq. 21 with Fc = 0).  EcAc u'' = rho_c Ac u_tt on 0 < r < lc, u(0) = 0 and
 * EcAc u'(lc) + mp u_tt(lc) = 0.  With u = sin(k r) e^{i w t}, w = k c, c^2 = Ec/rho_c the tip
 * condition reads EcAc k cos(k lc) = mp k^2 c^2 sin(k lc), i.e. (divide by EcAc k / lc and use
 * EcAc/c^2 = rho_c Ac)
 *
 *     x tan x = gamma,   x = k lc,   gamma = rho_c Ac lc / mp                (docs/models.md §4)
 *
 * (Eq. 23 as printed mixes a stiffness/mass ratio with w^2 and is not dimensionally right.)
 * x tan x increases monotonically from 0 to +inf on every branch ((j-1) pi, (j-1/2) pi) and
 * is negative on the other half-periods, so there is exactly one root per branch and no
 * other positive root.  We never evaluate tan: on branch j write x = a + t, a = (j-1) pi,
 * t in (0, pi/2); then sin x = (-1)^(j-1) sin t, cos x = (-1)^(j-1) cos t and the root solves
 * the pole-free, strictly increasing
 *
 *     g(t) = (a + t) sin t - gamma cos t,   g(0) = -gamma < 0,   g(pi/2) = a + pi/2 > 0.
 *
 * When the root lies in the upper half (t > pi/4, heavy cable / light mass) we solve instead
 * for s = pi/2 - t, h(s) = (a + pi/2 - s) cos s - gamma sin s, so that whichever of
 * sin x, cos x is small is obtained with full relative accuracy (these are psi(lc) and the
 * tip slope).  Both are solved by Newton's method safeguarded by bisection on the bracket
 * (it cannot leave the bracket and cannot fail to converge), to machine precision. */
#include "modes/cablemodes.h"
#include "exact/series.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define PI_2 1.57079632679489661923
#define PI_4 0.78539816339744830962

int bp_cable_freq_fn(double mass_ratio, double k_lc, double *f)
{
    if (!f || !(mass_ratio > 0.0) || isnan(k_lc)) return -1;
    if (isinf(mass_ratio)) { *f = -cos(k_lc); return 0; }
    *f = k_lc * sin(k_lc) - mass_ratio * cos(k_lc);
    return 0;
}

/* The two branch functions: which = 0 is g(t), increasing; which = 1 is h(s), decreasing. */
static double branch_fn(int which, double a, double gamma, double u, double *dfdu)
{
    double su = sin(u), cu = cos(u);
    if (which == 0) {          /* g(t) = (a+t) sin t - gamma cos t */
        *dfdu = su + (a + u) * cu + gamma * su;
        return (a + u) * su - gamma * cu;
    }
    /* h(s) = (a + pi/2 - s) cos s - gamma sin s */
    *dfdu = -cu - (a + PI_2 - u) * su - gamma * cu;
    return (a + PI_2 - u) * cu - gamma * su;
}

/* Newton's method safeguarded by bisection (Numerical Recipes' rtsafe logic) on the strictly
 * monotone branch function over [lo, hi], which brackets exactly one simple root.  A Newton
 * step that leaves the current bracket, or that does not at least halve the step before
 * last, is replaced by bisection; so the iteration converges like bisection at worst and
 * quadratically near the root.  Stops when the step or the bracket is below 2 ulp of the
 * root (relative, so tiny roots t ~ 1e-12 are also resolved to full precision). */
static int branch_solve(int which, double a, double gamma, double lo, double hi, double u0,
                        double *root)
{
    const int up = (which == 0);           /* F(lo) < 0 < F(hi) if up, reversed otherwise */
    double u = (u0 > lo && u0 < hi) ? u0 : 0.5 * (lo + hi);
    double dx_old = hi - lo, dx = dx_old;
    for (int it = 0; it < 400; it++) {
        double d, f = branch_fn(which, a, gamma, u, &d);
        if (f == 0.0) { *root = u; return 0; }
        if ((f < 0.0) == up) lo = u; else hi = u;
        double un = u - f / d;
        if (!(un > lo && un < hi) || fabs(un - u) > 0.5 * fabs(dx_old)) {
            un = 0.5 * (lo + hi);          /* bisection */
        }
        dx_old = dx;
        dx = un - u;
        u = un;
        if (fabs(dx) <= 2.0 * DBL_EPSILON * fabs(u) || hi - lo <= 2.0 * DBL_EPSILON * fabs(u)) {
            *root = u;
            return 0;
        }
    }
    *root = u;
    return -2;
}

int bp_cable_root(double mass_ratio, int j, double *k_lc, double *sin_klc, double *cos_klc)
{
    if (j < 1 || !(mass_ratio > 0.0)) return -1;
    double a = (double)(j - 1) * M_PI;
    double sgn = ((j - 1) % 2 == 0) ? 1.0 : -1.0;
    double x, st, ct;           /* x = a + t, st = sin t, ct = cos t */
    if (isinf(mass_ratio)) {    /* mp = 0: fixed-free string, x = (j - 1/2) pi exactly */
        x = a + PI_2; st = 1.0; ct = 0.0;
    } else if (a + PI_4 >= mass_ratio) {
        /* g(pi/4) = (a + pi/4 - gamma) / sqrt 2 >= 0: root t in (0, pi/4] */
        double t, t0;
        if (j == 1) t0 = sqrt(mass_ratio / (1.0 + mass_ratio / 3.0));   /* t tan t ~ t^2(1+t^2/3) */
        else t0 = atan(mass_ratio / (a + PI_4));
        if (branch_solve(0, a, mass_ratio, 0.0, PI_4, t0, &t) != 0) return -2;
        x = a + t; st = sin(t); ct = cos(t);
    } else {
        /* root s = pi/2 - t in (0, pi/4): tan s = (a + pi/2 - s)/gamma */
        double s, s0 = atan((a + PI_2) / mass_ratio);
        if (branch_solve(1, a, mass_ratio, 0.0, PI_4, s0, &s) != 0) return -2;
        x = a + (PI_2 - s); st = cos(s); ct = sin(s);
    }
    if (k_lc) *k_lc = x;
    if (sin_klc) *sin_klc = sgn * st;
    if (cos_klc) *cos_klc = sgn * ct;
    return 0;
}

void bp_cablemodes_free(bp_cablemodes *m)
{
    if (!m) return;
    if (m->refs > 1) { --m->refs; return; }
    free(m->k_lc); free(m->k_rad_m); free(m->omega_rad_s);
    free(m->sin_klc); free(m->cos_klc); free(m->dpsi_tip_1_m);
    free(m->Njj_kg); free(m->Nbj_corrected_s2); free(m->Nbj_paper_s2);
    free(m->Nbj_s2); free(m->Nbj_over_Njj_m_N);
    free(m);
}

static int finite_pos(double v) { return isfinite(v) && v > 0.0; }

int bp_cablemodes_create(const bp_cable_params *p, int n, bp_cablemodes **out)
{
    if (!out) return -1;
    *out = NULL;
    if (!p || n < 1 || !finite_pos(p->EA_N) || !finite_pos(p->density_kg_m3) ||
        !finite_pos(p->area_m2) || !finite_pos(p->length_m) || !isfinite(p->mass_kg) ||
        p->mass_kg < 0.0)
        return -1;
    bp_cablemodes *m = calloc(1, sizeof *m);
    if (!m) return -3;
    m->n = n;
    m->p = *p;
    size_t sz = (size_t)n * sizeof(double);
    double **arr[] = { &m->k_lc, &m->k_rad_m, &m->omega_rad_s, &m->sin_klc, &m->cos_klc,
                       &m->dpsi_tip_1_m, &m->Njj_kg, &m->Nbj_corrected_s2, &m->Nbj_paper_s2,
                       &m->Nbj_s2, &m->Nbj_over_Njj_m_N };
    for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) {
        *arr[i] = malloc(sz);
        if (!*arr[i]) { bp_cablemodes_free(m); return -3; }
    }
    const double EA = p->EA_N, rhoA = p->density_kg_m3 * p->area_m2, lc = p->length_m;
    const double mp = p->mass_kg;
    m->wave_speed_m_s = sqrt(EA / rhoA);                 /* c^2 = Ec/rho_c = EcAc/(rho_c Ac) */
    m->mass_ratio = (mp > 0.0) ? rhoA * lc / mp : INFINITY;
    if (m->mass_ratio == 0.0 || (mp > 0.0 && isinf(m->mass_ratio))) {
        bp_cablemodes_free(m);
        return -1;
    }
    const double u_tip = lc / EA;                        /* u_cs(lc), Eq. (24) */
    for (int j = 0; j < n; j++) {
        double x, sx, cx;
        if (bp_cable_root(m->mass_ratio, j + 1, &x, &sx, &cx) != 0) {
            bp_cablemodes_free(m);
            return -2;
        }
        double k = x / lc, w = k * m->wave_speed_m_s, w2 = w * w;
        m->k_lc[j] = x;
        m->k_rad_m[j] = k;
        m->omega_rad_s[j] = w;
        m->sin_klc[j] = sx;
        m->cos_klc[j] = cx;
        m->dpsi_tip_1_m[j] = k * cx;
        /* N_cjj (Eq. 26): int_0^lc sin^2(kr) dr = (lc/2)(1 - sin(2x)/(2x)), sin 2x = 2 sx cx. */
        m->Njj_kg[j] = rhoA * 0.5 * lc * bp_one_minus_sinc(2.0 * x, 2.0 * sx * cx) + mp * sx * sx;
        /* Printed projection (Eq. 26): rho_c Ac int_0^lc (r/EcAc) sin(kr) dr
         * = (rho_c Ac / EcAc)(sin x - x cos x)/k^2 = (sin x - x cos x)/w^2. */
        m->Nbj_paper_s2[j] = rhoA * lc * lc / EA * bp_sin_minus_xcos_over_x2(x, sx, cx);
        /* Corrected projection (docs/models.md §4): add mp u_cs(lc) psi(lc).  Integrating by parts
         * (EcAc psi'' = -w^2 rho_c Ac psi, psi(0) = 0, EcAc u_cs' = 1) gives the same sum as
         *     w^2 N_cbj = psi(lc) - u_cs(lc) R,   R = EcAc psi'(lc) - mp w^2 psi(lc),
         * R being the residual of the tip condition (zero at an exact root).  This form is
         * used because the two integrals cancel to O(gamma/x^2) for high modes, while
         * psi(lc) and R are obtained with full relative accuracy. */
        double R = EA * k * cx - mp * w2 * sx;
        m->Nbj_corrected_s2[j] = (sx - u_tip * R) / w2;
        m->Nbj_s2[j] = p->paper_projection ? m->Nbj_paper_s2[j] : m->Nbj_corrected_s2[j];
        m->Nbj_over_Njj_m_N[j] = m->Nbj_s2[j] / m->Njj_kg[j];
    }
    m->refs = 1;
    *out = m;
    return 0;
}

bp_cablemodes *bp_cablemodes_ref(bp_cablemodes *m)
{
    if (m) m->refs = m->refs < 1 ? 2 : m->refs + 1;
    return m;
}

int bp_cablemodes_psi(const bp_cablemodes *m, int j, double r_m, int deriv, double *value)
{
    if (!m || !value || j < 0 || j >= m->n || deriv < 0 || deriv > 2) return -1;
    const double lc = m->p.length_m;
    if (!(r_m >= 0.0 && r_m <= lc)) return -1;
    double k = m->k_rad_m[j], s, c;
    if (r_m == lc) { s = m->sin_klc[j]; c = m->cos_klc[j]; }
    else { s = sin(k * r_m); c = cos(k * r_m); }
    switch (deriv) {
    case 0: *value = s; break;
    case 1: *value = k * c; break;
    default: *value = -k * k * s; break;
    }
    return 0;
}

int bp_cablemodes_static(const bp_cablemodes *m, double r_m, double *u_m_N)
{
    if (!m || !u_m_N || !(r_m >= 0.0 && r_m <= m->p.length_m)) return -1;
    *u_m_N = r_m / m->p.EA_N;
    return 0;
}
