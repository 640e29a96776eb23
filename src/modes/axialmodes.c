/* axialmodes.c - coupled beam-cable extensional modes (paper Sec. 3.2, docs/models.md §5).
 *
 * Problem (Eq. 33 with Fc = 0): EbAb u_b'' = rho_b Ab u_b,tt on (0, lb), u_b(0) = 0;
 * EcAc u_c'' = rho_c Ac u_c,tt on (0, lc); u_b(lb) = u_c(0); EbAb u_b'(lb) = EcAc u_c'(0);
 * EcAc u_c'(lc) + mp u_c,tt(lc) = 0.
 *
 * Mode shape.  u_b = sin(kb x); u_c = C3 sin(kc r) + C4 cos(kc r).  Displacement continuity
 * gives C4 = sin(kb lb) = sb, force continuity EbAb kb cb = EcAc kc C3 gives C3 = beta cb,
 * beta = EbAb kb/(EcAc kc) = EbAb cc/(EcAc cb): a constant (Eq. 34 prints the two labels
 * swapped).  The tip condition EcAc u_c'(lc) = mp w^2 u_c(lc) then reads
 *     EcAc kc (beta cb cc - sb sc) - mp w^2 (beta cb sc + sb cc) = 0,
 * which divided by mp w^2 is Eq. (35) with alpha = EcAc kc/(mp w^2) (correct as printed once
 * C3/C4 are fixed).  We divide by EcAc kc instead, D = (beta cb cc - sb sc) - q (beta cb sc +
 * sb cc), q = 1/alpha = mp w cc/EcAc, which stays finite for mp = 0 and has no poles.
 *
 * Why a grid of D is not enough, and what we do instead.  D has no poles, but two roots can
 * be arbitrarily close (a stiff bar mode, ~1.6e3 (2m-1) rad/s here, veering past the dense
 * cable modes spaced ~47 rad/s); a sign-change scan can then step over a pair.  We therefore
 * count.  The Wittrick-Williams theorem: for a structure assembled from members whose exact
 * dynamic stiffness is known, the number of natural frequencies below w is
 *     J(w) = J0(w) + s{K(w)},
 * s{K} = number of negative eigenvalues of the assembled dynamic stiffness matrix K(w) on the
 * node degrees of freedom, J0 = sum over members of their natural frequencies below w with
 * the member's nodes clamped.  Nodes here: the junction (1) and the mass (2).  Member
 * stiffnesses (axial bar: EA k / sin(kL) [[cos kL, -1], [-1, cos kL]]):
 *     K11 = EbAb kb cot(kb lb) + EcAc kc cot(kc lc),  K12 = -EcAc kc / sin(kc lc),
 *     K22 = EcAc kc cot(kc lc) - mp w^2,
 *     J0  = floor(kb lb / pi) + floor(kc lc / pi)   (clamped-clamped bars: kL = n pi).
 * One finds det K = D (EcAc kc)^2 / (sb sc), so s{K} follows from the signs of D, sb, sc and
 * K11 (LDL^T pivots K11, det/K11).  J(w) is exact integer arithmetic on signs; to keep those
 * signs mutually consistent near the member poles (kL near n pi) every phase is reduced as
 * theta = n pi + t, 0 <= t < pi, with a three-part pi (Cody-Waite), and sin, cos, floor are all
 * taken from the same (n, t).
 *
 * Root isolation.  Start from [0, W] with J(W) >= n (W doubled until it is), and bisect
 * recursively, evaluating J at midpoints, until every interval holds exactly one frequency
 * (J(b) - J(a) = 1); the recursion ends because the frequencies are distinct (simple roots of
 * a Sturm-Liouville problem with a positive eigenvalue-dependent end condition).  Nothing is
 * assumed about spacing, so no root can be missed or counted twice.  Each isolated root is
 * then the only zero of D in [a, b) and a simple one, so D changes sign there; Brent's method
 * finds it to machine precision, and a Newton step or two in t, theta_c = n pi + t, resolves
 * sin(theta_c) to full relative accuracy (see polish()).  (If D(a) D(b) < 0 were ever
 * violated numerically, bisection on J itself is used: slower, equally sure.)
 *
 * Verified in tests/test_axialmodes.c: at the midpoint of every gap of the computed spectrum
 * below 1e5 rad/s (2136 modes, 32 of them bar-dominated) the eigenvalue count of an
 * independent finite-element model equals the modal count. */
#include "modes/axialmodes.h"
#include "exact/series.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define PI_2 1.57079632679489661923

/* pi = P1 + P2 + P3 (+ 1.7e-31), P1 and P2 with 33 significant bits so that n*P1, n*P2 are
 * exact for n < 2^20 (the fdlibm split of pi/2, doubled). */
#define PI_P1 3.14159265346825122833e+00
#define PI_P2 1.21542010126079319532e-10
#define PI_P3 4.04453249742233291160e-21

typedef struct {
    double EbAb, rhoAb, lb, cb;     /* bar: stiffness, mass/length, length, wave speed    */
    double EcAc, rhoAc, lc, cc;     /* cable                                               */
    double mp, beta;
} axctx;

typedef struct {
    double thb, thc;                /* phases kb lb, kc lc                                 */
    double nb, nc;                  /* theta = n pi + t (n as a double, exact integer)     */
    double tb, tc;
    double sinb, cosb, sinc, cosc;
} phase;

static void reduce_pi(double th, double *n_out, double *t_out)
{
    double n = floor(th / M_PI);
    double t = ((th - n * PI_P1) - n * PI_P2) - n * PI_P3;
    if (t < 0.0) { n -= 1.0; t = ((th - n * PI_P1) - n * PI_P2) - n * PI_P3; }
    else if (t >= M_PI) { n += 1.0; t = ((th - n * PI_P1) - n * PI_P2) - n * PI_P3; }
    if (t < 0.0) t = 0.0;           /* th within rounding of n pi: take it as n pi */
    *n_out = n;
    *t_out = t;
}

static void phases(const axctx *c, double w, phase *ph)
{
    ph->thb = w * c->lb / c->cb;
    ph->thc = w * c->lc / c->cc;
    reduce_pi(ph->thb, &ph->nb, &ph->tb);
    reduce_pi(ph->thc, &ph->nc, &ph->tc);
    double sgb = (fmod(ph->nb, 2.0) == 0.0) ? 1.0 : -1.0;
    double sgc = (fmod(ph->nc, 2.0) == 0.0) ? 1.0 : -1.0;
    ph->sinb = sgb * sin(ph->tb);
    ph->cosb = sgb * cos(ph->tb);
    ph->sinc = sgc * sin(ph->tc);
    ph->cosc = sgc * cos(ph->tc);
}

/* 1 - cos(theta) from the reduced phase, without cancellation near theta = 2 m pi. */
static double one_minus_cos(double n, double t)
{
    double h = sin(0.5 * t);
    if (fmod(n, 2.0) == 0.0) return 2.0 * h * h;          /* 1 - cos t */
    double g = cos(0.5 * t);
    return 2.0 * g * g;                                     /* 1 + cos t */
}

static int finite_pos(double v) { return isfinite(v) && v > 0.0; }

static int make_ctx(const bp_axial_params *p, axctx *c)
{
    if (!p || !finite_pos(p->bar_E_Pa) || !finite_pos(p->bar_density_kg_m3) ||
        !finite_pos(p->bar_mass_per_length_kg_m) || !finite_pos(p->bar_length_m) ||
        !finite_pos(p->cable_EA_N) || !finite_pos(p->cable_density_kg_m3) ||
        !finite_pos(p->cable_area_m2) || !finite_pos(p->cable_length_m) ||
        !isfinite(p->mass_kg) || p->mass_kg < 0.0)
        return -1;
    double Ab = p->bar_mass_per_length_kg_m / p->bar_density_kg_m3;   /* docs/models.md §1 */
    c->EbAb = p->bar_E_Pa * Ab;
    c->rhoAb = p->bar_mass_per_length_kg_m;
    c->lb = p->bar_length_m;
    c->cb = sqrt(p->bar_E_Pa / p->bar_density_kg_m3);
    c->EcAc = p->cable_EA_N;
    c->rhoAc = p->cable_density_kg_m3 * p->cable_area_m2;
    c->lc = p->cable_length_m;
    c->cc = sqrt(c->EcAc / c->rhoAc);
    c->mp = p->mass_kg;
    c->beta = c->EbAb * c->cc / (c->EcAc * c->cb);
    if (!finite_pos(c->EbAb) || !finite_pos(c->beta) || !finite_pos(c->cc)) return -1;
    return 0;
}

static double freq_fn(const axctx *c, double w, const phase *ph)
{
    double q = c->mp * w * c->cc / c->EcAc;
    return (c->beta * ph->cosb * ph->cosc - ph->sinb * ph->sinc)
         - q * (c->beta * ph->cosb * ph->sinc + ph->sinb * ph->cosc);
}

static int sgn(double v) { return (v > 0.0) - (v < 0.0); }

/* Wittrick-Williams J(w), see the file comment. */
static int ww_count(const axctx *c, double w)
{
    phase ph;
    phases(c, w, &ph);
    for (int i = 0; i < 8 && (ph.sinb == 0.0 || ph.sinc == 0.0); i++) {
        /* exactly on a member pole: J is continuous there unless w is also a natural
         * frequency; move off it by a few ulp. */
        w *= 1.0 + 4.0 * DBL_EPSILON;
        phases(c, w, &ph);
    }
    double kb = w / c->cb, kc = w / c->cc;
    /* member pole counts: only counts up to a few thousand modes matter; clamp in double
     * so that extreme (in-range) properties cannot overflow the conversion */
    int J0 = (int)fmin(ph.nb, 1e8) + (int)fmin(ph.nc, 1e8);
    int s_bc = sgn(ph.sinb) * sgn(ph.sinc);
    int s_det = sgn(freq_fn(c, w, &ph)) * s_bc;                 /* det K = D (EcAc kc)^2/(sb sc) */
    int s_k11 = sgn(c->EbAb * kb * ph.cosb * ph.sinc + c->EcAc * kc * ph.cosc * ph.sinb) * s_bc;
    int s_k22 = sgn(c->EcAc * kc * ph.cosc - c->mp * w * w * ph.sinc) * sgn(ph.sinc);
    int neg;
    if (s_det < 0) neg = 1;                                     /* eigenvalues of both signs */
    else if (s_det > 0) neg = ((s_k11 ? s_k11 : s_k22) < 0) ? 2 : 0;
    else neg = (s_k11 + s_k22 < 0) ? 1 : 0;                     /* singular: count the other */
    return J0 + neg;
}

int bp_axial_freq_fn(const bp_axial_params *p, double omega_rad_s, double *D)
{
    axctx c;
    if (!D || make_ctx(p, &c) != 0 || !(omega_rad_s >= 0.0) || !isfinite(omega_rad_s)) return -1;
    phase ph;
    phases(&c, omega_rad_s, &ph);
    *D = freq_fn(&c, omega_rad_s, &ph);
    return 0;
}

int bp_axial_count_below(const bp_axial_params *p, double omega_rad_s, int *count)
{
    axctx c;
    if (!count || make_ctx(p, &c) != 0 || !(omega_rad_s > 0.0) || !isfinite(omega_rad_s))
        return -1;
    *count = ww_count(&c, omega_rad_s);
    return 0;
}

/* Recursive isolation: record [a, b) for every root index in [Ja, Jb) below n. */
static int isolate(const axctx *c, double a, int Ja, double b, int Jb, int n,
                   double *lo, double *hi)
{
    if (Ja >= n || Jb <= Ja) return 0;
    if (Jb - Ja == 1) { lo[Ja] = a; hi[Ja] = b; return 0; }
    if (b - a <= 8.0 * DBL_EPSILON * b) return -2;          /* inseparable: not expected */
    double m = 0.5 * (a + b);
    int Jm = ww_count(c, m);
    if (Jm < Ja || Jm > Jb) return -2;                      /* count not monotone: numerics */
    int rc = isolate(c, a, Ja, m, Jm, n, lo, hi);
    if (rc) return rc;
    return isolate(c, m, Jm, b, Jb, n, lo, hi);
}

static double D_at(const axctx *c, double w)
{
    phase ph;
    phases(c, w, &ph);
    return freq_fn(c, w, &ph);
}

/* Brent's method (zeroin) for the sign change of D on [a, b]. */
static double brent(const axctx *c, double a, double b, double fa, double fb)
{
    double cpt = a, fc = fa, d = b - a, e = d;
    for (int it = 0; it < 200; it++) {
        if ((fb > 0.0) == (fc > 0.0)) { cpt = a; fc = fa; d = b - a; e = d; }
        if (fabs(fc) < fabs(fb)) { a = b; b = cpt; cpt = a; fa = fb; fb = fc; fc = fa; }
        double tol = 2.0 * DBL_EPSILON * fabs(b) + DBL_MIN, xm = 0.5 * (cpt - b);
        if (fabs(xm) <= tol || fb == 0.0) return b;
        if (fabs(e) >= tol && fabs(fa) > fabs(fb)) {
            double s = fb / fa, pp, qq;
            if (a == cpt) { pp = 2.0 * xm * s; qq = 1.0 - s; }
            else {
                double qa = fa / fc, r = fb / fc;
                pp = s * (2.0 * xm * qa * (qa - r) - (b - a) * (r - 1.0));
                qq = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (pp > 0.0) qq = -qq; else pp = -pp;
            if (2.0 * pp < fmin(3.0 * xm * qq - fabs(tol * qq), fabs(e * qq))) {
                e = d;                                      /* interpolation accepted */
                d = pp / qq;
            } else { d = xm; e = d; }                       /* bisection */
        } else { d = xm; e = d; }
        a = b; fa = fb;
        b += (fabs(d) > tol) ? d : (xm > 0.0 ? tol : -tol);
        fb = D_at(c, b);
    }
    return b;
}

/* Root j (0-based) in [a, b) where J(a) = j, J(b) = j + 1. */
static double refine(const axctx *c, int j, double a, double b)
{
    double fa = D_at(c, a), fb = D_at(c, b);
    if (fa == 0.0) return a;
    if (fa * fb < 0.0) return brent(c, a, b, fa, fb);
    /* fallback: bisection on the exact count */
    while (b - a > 2.0 * DBL_EPSILON * b) {
        double m = 0.5 * (a + b);
        if (m <= a || m >= b) break;
        if (ww_count(c, m) > j) b = m; else a = m;
    }
    return 0.5 * (a + b);
}

/* Phases from a cable phase given as theta_c = n pi + t (|t| <= pi/2): sin and cos of theta_c
 * come from t, so that psi_ec(lc), which is small when the tip is near a node (heavy mass),
 * keeps full relative accuracy instead of the eps * theta_c absolute error of a rounded
 * theta_c; the bar phase theta_b = theta_c (lb cc)/(lc cb) is reduced as usual. */
static double phases_from_tc(const axctx *c, double n, double t, phase *ph)
{
    double sg = (fmod(n, 2.0) == 0.0) ? 1.0 : -1.0;
    ph->thc = n * M_PI + t;
    ph->nc = n;
    ph->tc = t;
    ph->sinc = sg * sin(t);
    ph->cosc = sg * cos(t);
    ph->thb = ph->thc * (c->lb * c->cc) / (c->lc * c->cb);
    reduce_pi(ph->thb, &ph->nb, &ph->tb);
    double sgb = (fmod(ph->nb, 2.0) == 0.0) ? 1.0 : -1.0;
    ph->sinb = sgb * sin(ph->tb);
    ph->cosb = sgb * cos(ph->tb);
    return ph->thc * c->cc / c->lc;                          /* omega */
}

/* Newton polish of a root w (already accurate to ~1 ulp in omega) in the variable t of
 * theta_c = n pi + t, n = nearest integer to theta_c/pi.  D as a function of theta_c:
 * theta_b = rho theta_c, q = kappa theta_c (rho = lb cc/(lc cb), kappa = mp cc^2/(EcAc lc)).
 * The result is kept only if it stays inside the isolating bracket [a, b]. */
static double polish(const axctx *c, double w, double a, double b, phase *ph)
{
    double thc = w * c->lc / c->cc, n = nearbyint(thc / M_PI);
    double t = ((thc - n * PI_P1) - n * PI_P2) - n * PI_P3;
    const double rho = (c->lb * c->cc) / (c->lc * c->cb);
    const double kappa = c->mp * c->cc * c->cc / (c->EcAc * c->lc);
    for (int it = 0; it < 6; it++) {
        double wt = phases_from_tc(c, n, t, ph), q = kappa * ph->thc;
        double Sb = ph->sinb, Cb = ph->cosb, Sc = ph->sinc, Cc = ph->cosc, B = c->beta;
        double G = freq_fn(c, wt, ph);
        double dG = B * (-rho * Sb * Cc - Cb * Sc) - (rho * Cb * Sc + Sb * Cc)
                  - kappa * (B * Cb * Sc + Sb * Cc)
                  - q * (B * (-rho * Sb * Sc + Cb * Cc) + (rho * Cb * Cc - Sb * Sc));
        if (G == 0.0 || dG == 0.0) break;
        double dt = G / dG;
        if (fabs(dt) > 1e-6 * (1.0 + fabs(ph->thc))) break;  /* not a polish: keep as is */
        t -= dt;
        if (fabs(dt) <= DBL_EPSILON * fabs(t)) break;
    }
    double wp = phases_from_tc(c, n, t, ph);
    if (!(wp >= a && wp <= b)) {                             /* never leave the bracket */
        phases(c, w, ph);
        return w;
    }
    return wp;
}

void bp_axialmodes_free(bp_axialmodes *m)
{
    if (!m) return;
    if (m->refs > 1) { --m->refs; return; }
    free(m->omega_rad_s); free(m->kb_rad_m); free(m->kc_rad_m); free(m->kb_lb); free(m->kc_lc);
    free(m->C1); free(m->C3); free(m->C4);
    free(m->sin_kb_lb); free(m->cos_kb_lb); free(m->sin_kc_lc); free(m->cos_kc_lc);
    free(m->psi_junction); free(m->psi_tip); free(m->dpsi_tip_1_m); free(m->bar_mass_fraction);
    free(m->Njj_kg); free(m->Nbj_corrected_s2); free(m->Nbj_paper_s2); free(m->Nbj_s2);
    free(m->Nbj_over_Njj_m_N);
    free(m);
}

bp_axialmodes *bp_axialmodes_ref(bp_axialmodes *m)
{
    if (m) m->refs = m->refs < 1 ? 2 : m->refs + 1;
    return m;
}

/* The per-mode arrays of m (n entries each); 0 or -3. */
static int alloc_arrays(bp_axialmodes *m, int n)
{
    double **arr[] = { &m->omega_rad_s, &m->kb_rad_m, &m->kc_rad_m, &m->kb_lb, &m->kc_lc,
                       &m->C1, &m->C3, &m->C4, &m->sin_kb_lb, &m->cos_kb_lb, &m->sin_kc_lc,
                       &m->cos_kc_lc, &m->psi_junction, &m->psi_tip, &m->dpsi_tip_1_m,
                       &m->bar_mass_fraction, &m->Njj_kg, &m->Nbj_corrected_s2,
                       &m->Nbj_paper_s2, &m->Nbj_s2, &m->Nbj_over_Njj_m_N };
    int rc = 0;
    for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) {
        *arr[i] = malloc((size_t)n * sizeof(double));
        if (!*arr[i]) rc = -3;
    }
    return rc;
}

/* Brackets [lo_j, hi_j] of the first n roots: an upper bound W with J(W) >= n, then every
 * root below it isolated; 0, or -2 / isolate's code. */
static int bracket_roots(const axctx *c, int n, double *lo, double *hi)
{
    double W = c->cc / c->lc;
    int JW = ww_count(c, W);
    while (JW < n) {
        W *= 2.0;
        if (!isfinite(W)) return -2;
        JW = ww_count(c, W);
    }
    return isolate(c, 0.0, 0, W, JW, n, lo, hi);
}

/* Mode j's shape from its root w and phases: wave numbers, coefficients scaled to
 * max |psi| = 1 on bar and cable, psi and psi' at the tip. */
static void mode_shape(bp_axialmodes *m, const axctx *c, int j, double w, const phase *ph)
{
    double kb = w / c->cb, kc = w / c->cc, thb = ph->thb, thc = ph->thc;
    /* unscaled coefficients, C1 = 1 */
    double C3 = c->beta * ph->cosb, C4 = ph->sinb;
    /* max |psi|: bar sin(kb x) on [0, lb]; cable A sin(kc r + phi) on [0, lc] */
    double maxb = (thb >= PI_2) ? 1.0 : fabs(ph->sinb);
    double A = hypot(C3, C4), phi = atan2(C4, C3), maxc;
    double mm = ceil((phi - PI_2) / M_PI);
    double utip0 = C3 * ph->sinc + C4 * ph->cosc;
    if (thc >= M_PI || PI_2 + mm * M_PI <= phi + thc) maxc = A;
    else maxc = fmax(fabs(C4), fabs(utip0));
    double s = 1.0 / fmax(maxb, maxc);
    double C1s = s, C3s = s * C3, C4s = s * C4;
    double ptip = C3s * ph->sinc + C4s * ph->cosc;
    double dptip = kc * (C3s * ph->cosc - C4s * ph->sinc);

    m->omega_rad_s[j] = w;
    m->kb_rad_m[j] = kb;  m->kc_rad_m[j] = kc;
    m->kb_lb[j] = thb;    m->kc_lc[j] = thc;
    m->C1[j] = C1s; m->C3[j] = C3s; m->C4[j] = C4s;
    m->sin_kb_lb[j] = ph->sinb; m->cos_kb_lb[j] = ph->cosb;
    m->sin_kc_lc[j] = ph->sinc; m->cos_kc_lc[j] = ph->cosc;
    m->psi_junction[j] = C4s;
    m->psi_tip[j] = ptip;
    m->dpsi_tip_1_m[j] = dptip;
}

/* Mode j's projections from its stored shape: N_jj, the bar's mass fraction and N_bj
 * printed and corrected (docs/models.md §5), the one used (paper: printed). */
static void mode_projections(bp_axialmodes *m, const axctx *c, int j, const phase *ph,
                             int paper)
{
    const double u_tip = c->lb / c->EbAb + c->lc / c->EcAc;     /* u_cs(lc), Eq. (36) */
    double w = m->omega_rad_s[j], w2 = w * w, thb = m->kb_lb[j], thc = m->kc_lc[j];
    double C1s = m->C1[j], C3s = m->C3[j], C4s = m->C4[j];
    double ptip = m->psi_tip[j], dptip = m->dpsi_tip_1_m[j];
    /* N_ejj (Eq. 37 with the mass term at r = lc, docs/models.md §5), closed-form integrals:
     * int sin^2 = (l/2)(1 - sin 2th/(2th)), int cos^2 = (l/2)(1 + sin 2th/(2th)),
     * int 2 sin cos = l sin^2 th / th. */
    double omsb = bp_one_minus_sinc(2.0 * thb, 2.0 * ph->sinb * ph->cosb);
    double omsc = bp_one_minus_sinc(2.0 * thc, 2.0 * ph->sinc * ph->cosc);
    double Nb = c->rhoAb * C1s * C1s * 0.5 * c->lb * omsb;
    double Nc = c->rhoAc * (C3s * C3s * 0.5 * c->lc * omsc + C4s * C4s * 0.5 * c->lc * (2.0 - omsc)
                           + C3s * C4s * c->lc * ph->sinc * ph->sinc / thc);
    m->Njj_kg[j] = Nb + Nc + c->mp * ptip * ptip;
    m->bar_mass_fraction[j] = Nb / m->Njj_kg[j];

    /* Printed N_ebj (Eq. 37): rho_b Ab int (x/EbAb) psi_eb + rho_c Ac int u_cs psi_ec, with
     * int_0^l r sin(kr) = l^2 bp_sin_minus_xcos_over_x2, int_0^l r cos(kr) =
     * l^2 bp_xsin_minus_omc_over_x2 (series.h), int_0^l sin(kr) = l (1 - cos th)/th,
     * int_0^l cos(kr) = l sin th / th. */
    double omcc = one_minus_cos(ph->nc, ph->tc);
    double Ib = C1s * c->lb * c->lb * bp_sin_minus_xcos_over_x2(thb, ph->sinb, ph->cosb);
    double Ic0 = C3s * c->lc * omcc / thc + C4s * c->lc * ph->sinc / thc;
    double Ic1 = C3s * c->lc * c->lc * bp_sin_minus_xcos_over_x2(thc, ph->sinc, ph->cosc)
               + C4s * c->lc * c->lc * bp_xsin_minus_omc_over_x2(thc, ph->sinc, omcc);
    m->Nbj_paper_s2[j] = c->rhoAb / c->EbAb * Ib
                       + c->rhoAc * (c->lb / c->EbAb * Ic0 + Ic1 / c->EcAc);
    /* Corrected N_ebj (docs/models.md §5): + mp u_cs(lc) psi_ec(lc).  Integrating by parts
     * over bar and cable (the shape satisfies both ODEs and both junction conditions
     * exactly by construction) the whole sum equals
     *     w^2 N_ebj = psi_ec(lc) - u_cs(lc) R,   R = EcAc psi_ec'(lc) - mp w^2 psi_ec(lc),
     * R the residual of the tip condition (0 at an exact root).  Evaluated this way
     * because the printed part and the mass term cancel to a small remainder for the
     * higher modes. */
    double R = c->EcAc * dptip - c->mp * w2 * ptip;
    m->Nbj_corrected_s2[j] = (ptip - u_tip * R) / w2;
    m->Nbj_s2[j] = paper ? m->Nbj_paper_s2[j] : m->Nbj_corrected_s2[j];
    m->Nbj_over_Njj_m_N[j] = m->Nbj_s2[j] / m->Njj_kg[j];
}

int bp_axialmodes_create(const bp_axial_params *p, int n, bp_axialmodes **out)
{
    axctx c;
    if (!out) return -1;
    *out = NULL;
    if (n < 1 || make_ctx(p, &c) != 0) return -1;
    bp_axialmodes *m = calloc(1, sizeof *m);
    double *lo = malloc((size_t)n * sizeof(double)), *hi = malloc((size_t)n * sizeof(double));
    if (!m || !lo || !hi) { free(m); free(lo); free(hi); return -3; }
    m->n = n;
    m->p = *p;
    int rc = alloc_arrays(m, n);
    if (rc) goto fail;
    m->bar_area_m2 = p->bar_mass_per_length_kg_m / p->bar_density_kg_m3;
    m->bar_EA_N = c.EbAb;
    m->bar_wave_speed_m_s = c.cb;
    m->cable_wave_speed_m_s = c.cc;
    m->beta_e = c.beta;
    rc = bracket_roots(&c, n, lo, hi);
    if (rc) goto fail;
    for (int j = 0; j < n; j++) {
        phase ph;
        double w = polish(&c, refine(&c, j, lo[j], hi[j]), lo[j], hi[j], &ph);
        mode_shape(m, &c, j, w, &ph);
        mode_projections(m, &c, j, &ph, p->paper_projection);
    }
    free(lo); free(hi);
    m->refs = 1;
    *out = m;
    return 0;
fail:
    free(lo); free(hi);
    bp_axialmodes_free(m);
    return rc;
}

int bp_axialmodes_psi_b(const bp_axialmodes *m, int j, double x_m, int deriv, double *value)
{
    if (!m || !value || j < 0 || j >= m->n || deriv < 0 || deriv > 2) return -1;
    if (!(x_m >= 0.0 && x_m <= m->p.bar_length_m)) return -1;
    double k = m->kb_rad_m[j], s, c;
    if (x_m == m->p.bar_length_m) { s = m->sin_kb_lb[j]; c = m->cos_kb_lb[j]; }
    else { s = sin(k * x_m); c = cos(k * x_m); }
    double C1 = m->C1[j];
    *value = (deriv == 0) ? C1 * s : (deriv == 1) ? C1 * k * c : -C1 * k * k * s;
    return 0;
}

int bp_axialmodes_psi_c(const bp_axialmodes *m, int j, double r_m, int deriv, double *value)
{
    if (!m || !value || j < 0 || j >= m->n || deriv < 0 || deriv > 2) return -1;
    if (!(r_m >= 0.0 && r_m <= m->p.cable_length_m)) return -1;
    double k = m->kc_rad_m[j], s, c;
    if (r_m == m->p.cable_length_m) { s = m->sin_kc_lc[j]; c = m->cos_kc_lc[j]; }
    else { s = sin(k * r_m); c = cos(k * r_m); }
    double u = m->C3[j] * s + m->C4[j] * c, du = k * (m->C3[j] * c - m->C4[j] * s);
    *value = (deriv == 0) ? u : (deriv == 1) ? du : -k * k * u;
    return 0;
}

int bp_axialmodes_static_b(const bp_axialmodes *m, double x_m, double *u_m_N)
{
    if (!m || !u_m_N || !(x_m >= 0.0 && x_m <= m->p.bar_length_m)) return -1;
    *u_m_N = x_m / m->bar_EA_N;
    return 0;
}

int bp_axialmodes_static_c(const bp_axialmodes *m, double r_m, double *u_m_N)
{
    if (!m || !u_m_N || !(r_m >= 0.0 && r_m <= m->p.cable_length_m)) return -1;
    *u_m_N = m->p.bar_length_m / m->bar_EA_N + r_m / m->p.cable_EA_N;
    return 0;
}
