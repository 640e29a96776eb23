/* flexmodes.c - beam-pendulum flexural eigenset (docs/models.md §2).
 *
 * A linear pendulum (mass mp, length lc) hung from the tip of a cantilever acts, for
 * harmonic motion at w~ = omega/omega_o, as a tip mass mp/(1 - w~^2).  With
 * k = beta lb = kappa_o sqrt(w~) the frequency equation of a cantilever with a tip mass,
 * multiplied by (1 - w~^2) so that it has no pole, is
 *
 *     G(w~) = (1 - w~^2)(1 + cos k cosh k) + (k/mu_r)(cos k sinh k - sin k cosh k) = 0.
 *
 * Root bracketing: the pendulum is a positive rank-one stiffness (spring mp g/lc) joining
 * the beam tip to a free mass, whose own spectrum is {0} U {cantilever}.  The eigenvalues
 * of the joined system therefore interlace strictly with 0 < c_1 < c_2 < ..., c_j =
 * (k_j^cant / kappa_o)^2, because every cantilever mode moves the tip: root j lies in
 * (c_{j-1}, c_j) and each bracket holds exactly one root, whatever kappa_o and mu_r.
 *
 * Shapes: psi = C(bx) - sigma S(bx), C = cosh - cos, S = sinh - sin, sigma from
 * psi''(lb) = 0.  cosh u - sigma sinh u is evaluated as ((1-sigma) e^u + (1+sigma) e^-u)/2
 * with 1 - sigma computed directly, so high modes do not lose digits to cancellation.
 * The pendulum amplitude Y = -EI psi'''(lb)/(mp omega^2) comes from the tip shear
 * condition EI w'''(lb) = mp yp'' (paper Eq. 1c); unlike psi(lb)/(1 - w~^2) it stays
 * well conditioned when w~ -> 1.
 */
#include "modes/flexmodes.h"
#include "modes/gravmodes.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define GAUSS_N 8
static const double gauss_x[GAUSS_N] = {
    -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
    0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
static const double gauss_w[GAUSS_N] = {
    0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
    0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

double bp_flex_freq_fn(double w_tilde, double kappa_o, double mu_r)
{
    double k = kappa_o * sqrt(w_tilde);
    double base = 1.0 / cosh(k) + cos(k);
    if (!isfinite(mu_r))
        return base;
    return (1.0 - w_tilde * w_tilde) * base + (k / mu_r) * (cos(k) * tanh(k) - sin(k));
}

double bp_cantilever_root(int n)
{
    /* Newton on h(k) = cos k + 1/cosh k from the asymptote (n - 1/2) pi; h' = -sin k -
     * tanh k / cosh k.  The asymptote is within 0.06 of the root for n = 1 and
     * exponentially close after, so Newton converges to the bracketed root. */
    double k = (n - 0.5) * M_PI;
    if (n == 1)
        k = 1.8751;
    for (int it = 0; it < 50; ++it) {
        double h = cos(k) + 1.0 / cosh(k);
        double dh = -sin(k) - tanh(k) / cosh(k);
        double dk = h / dh;
        k -= dk;
        if (fabs(dk) < 1e-16 * k)
            break;
    }
    return k;
}

/* Brent's method on [a, b] with f(a) f(b) < 0. */
static double brent_root(double a, double b, double fa, double fb, double kappa_o,
                         double mu_r)
{
    double c = a, fc = fa, d = b - a, e = d;
    for (int it = 0; it < 200; ++it) {
        if ((fb > 0) == (fc > 0)) {
            c = a;
            fc = fa;
            d = e = b - a;
        }
        if (fabs(fc) < fabs(fb)) {
            a = b; b = c; c = a;
            fa = fb; fb = fc; fc = fa;
        }
        double tol = 2.0 * 2.2e-16 * fabs(b) + 1e-300;
        double m = 0.5 * (c - b);
        if (fabs(m) <= tol || fb == 0.0)
            return b;
        if (fabs(e) >= tol && fabs(fa) > fabs(fb)) {
            double s = fb / fa, p, q;
            if (a == c) {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                double qq = fa / fc, r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0) q = -q; else p = -p;
            if (2.0 * p < fmin(3.0 * m * q - fabs(tol * q), fabs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += (fabs(d) > tol) ? d : (m > 0 ? tol : -tol);
        fb = bp_flex_freq_fn(b, kappa_o, mu_r);
    }
    return b;
}

int bp_flex_roots(double kappa_o, double mu_r, int n, double *w_tilde)
{
    if (!(kappa_o > 0) || !(mu_r > 0) || n < 1 || !w_tilde)
        return -1;
    double lo = 0.0;
    for (int j = 1; j <= n; ++j) {
        double kc = bp_cantilever_root(j);
        double hi = (kc / kappa_o) * (kc / kappa_o);
        if (!isfinite(mu_r)) {           /* lone beam: the bracket end is the root */
            w_tilde[j - 1] = hi;
            lo = hi;
            continue;
        }
        double flo = bp_flex_freq_fn(lo, kappa_o, mu_r);
        double fhi = bp_flex_freq_fn(hi, kappa_o, mu_r);
        if (flo == 0.0 && lo > 0.0) {
            w_tilde[j - 1] = lo;
        } else if ((flo > 0) == (fhi > 0)) {
            return -1; /* interlacing violated: cannot happen for mp > 0 */
        } else {
            w_tilde[j - 1] = brent_root(lo, hi, flo, fhi, kappa_o, mu_r);
        }
        lo = hi;
    }
    return 0;
}

/* Raw (unscaled) shape value or derivative: psi = C(u) - sigma S(u), u = b x. */
static double raw_psi(double b, double sig, double oms, double x, int k)
{
    double u = b * x, eu = exp(u), emu = exp(-u);
    /* cosh-part: ((1-s) e^u + (1+s) e^-u)/2 for even derivatives (cosh - s sinh), its
     * derivative (sinh - s cosh) = ((1-s) e^u - (1+s) e^-u)/2 for odd ones. */
    double hyp_even = 0.5 * (oms * eu + (1.0 + sig) * emu);
    double hyp_odd = 0.5 * (oms * eu - (1.0 + sig) * emu);
    double c = cos(u), s = sin(u), trig;
    switch (k) {
    case 0: trig = -c + sig * s; return hyp_even + trig;
    case 1: trig = s + sig * c;  return b * (hyp_odd + trig);
    case 2: trig = c - sig * s;  return b * b * (hyp_even + trig);
    default: trig = -s - sig * c; return b * b * b * (hyp_odd + trig);
    }
}

double bp_flexmodes_psi(const bp_flexmodes *m, int j, double x_m, int k)
{
    if (m->leg)
        return bp_gravmodes_psi(m, j, x_m, k);
    double b = m->kappa[j] / m->p.length_m;
    return m->scale[j] * raw_psi(b, m->sigma[j], m->one_m_sigma[j], x_m, k);
}

/* max |psi| on [0, L]: dense sampling then Newton on psi' = 0 around the best sample. */
static double max_abs_raw(double b, double sig, double oms, double L)
{
    int ns = 400 + (int)(20.0 * b * L);
    double best = 0.0, xb = 0.0;
    for (int i = 0; i <= ns; ++i) {
        double x = L * i / ns, v = fabs(raw_psi(b, sig, oms, x, 0));
        if (v > best) { best = v; xb = x; }
    }
    if (xb > 0.0 && xb < L) {
        double x = xb;
        for (int it = 0; it < 20; ++it) {
            double d1 = raw_psi(b, sig, oms, x, 1), d2 = raw_psi(b, sig, oms, x, 2);
            if (d2 == 0.0) break;
            double dx = d1 / d2;
            if (fabs(dx) > L / ns) break;
            x -= dx;
            if (fabs(dx) < 1e-15 * L) break;
        }
        if (x >= 0.0 && x <= L)
            best = fmax(best, fabs(raw_psi(b, sig, oms, x, 0)));
    }
    return best;
}

static int alloc_modes(bp_flexmodes *m, int n)
{
    double **fields[] = {&m->w_tilde, &m->omega_rad_s, &m->kappa, &m->sigma,
                         &m->one_m_sigma, &m->scale, &m->psi_tip, &m->Y_m,
                         &m->Njj_kg, &m->Nbj_kg, &m->Nbj_paper_kg};
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; ++i) {
        *fields[i] = calloc((size_t)n, sizeof(double));
        if (!*fields[i])
            return -1;
    }
    return 0;
}

void bp_flexmodes_free(bp_flexmodes *m)
{
    if (!m)
        return;
    if (m->refs > 1) {
        --m->refs;
        return;
    }
    free(m->w_tilde); free(m->omega_rad_s); free(m->kappa); free(m->sigma);
    free(m->one_m_sigma); free(m->scale); free(m->psi_tip); free(m->Y_m);
    free(m->Njj_kg); free(m->Nbj_kg); free(m->Nbj_paper_kg); free(m->leg);
    free(m);
}

bp_flexmodes *bp_flexmodes_alloc(int n)
{
    bp_flexmodes *m = n >= 1 ? calloc(1, sizeof *m) : NULL;
    if (m && alloc_modes(m, n)) {
        bp_flexmodes_free(m);
        return NULL;
    }
    if (m) {
        m->n = n;
        m->refs = 1;
    }
    return m;
}

int bp_flexmodes_create(const bp_flex_params *p, int n, bp_flexmodes **out)
{
    *out = NULL;
    if (!p || n < 1 || !(p->EI_Nm2 > 0) || !(p->length_m > 0) ||
        !(p->mass_per_length_kg_m > 0) || !(p->cable_length_m > 0) || !(p->g_m_s2 > 0) ||
        (p->pendulum && !(p->mass_kg > 0)))
        return -1;
    if (p->gravity != BP_GRAVITY_NONE)                /* docs/gravity.md §3 */
        return bp_gravmodes_create(p, n, 0, out);
    bp_flexmodes *m = bp_flexmodes_alloc(n);
    if (!m)
        return -1;
    m->p = *p;
    const double L = p->length_m, mb = p->mass_per_length_kg_m, EI = p->EI_Nm2;
    const double mp = p->pendulum ? p->mass_kg : 0.0;
    m->gamma = mb * p->g_m_s2 * L * L * L / EI;
    m->tip_load = mp * p->g_m_s2 * L * L / EI;
    m->omega_o_rad_s = sqrt(p->g_m_s2 / p->cable_length_m);
    m->kappa_o = L * pow(mb * m->omega_o_rad_s * m->omega_o_rad_s / EI, 0.25);
    m->mu_r = p->pendulum ? mb * L / mp : INFINITY;
    if (bp_flex_roots(m->kappa_o, m->mu_r, n, m->w_tilde)) {
        bp_flexmodes_free(m);
        return -1;
    }
    for (int j = 0; j < n; ++j) {
        double k = m->kappa_o * sqrt(m->w_tilde[j]);
        if (!isfinite(m->mu_r))
            k = bp_cantilever_root(j + 1);     /* exact, no round trip through w~ */
        double b = k / L;
        /* extreme (in-range) inputs can push k = beta lb or beta out of what the shape
         * sampling and quadrature below can take (k is ~ 3 j for real beams; a 1e-300 m
         * beam gave beta = inf, and (int) of an infinite sample count is undefined) */
        if (!(k > 0.0 && k < 1e6) || !(b > 0.0 && isfinite(b))) {
            bp_flexmodes_free(m);
            return -1;
        }
        m->kappa[j] = k;
        m->omega_rad_s[j] = b * b * sqrt(EI / mb);
        m->w_tilde[j] = m->omega_rad_s[j] / m->omega_o_rad_s;
        /* sigma = (cosh k + cos k)/(sinh k + sin k); 1 - sigma without cancellation:
         * sinh k - cosh k = -e^-k. */
        double den = sinh(k) + sin(k);
        m->sigma[j] = (cosh(k) + cos(k)) / den;
        m->one_m_sigma[j] = (-exp(-k) + sin(k) - cos(k)) / den;
        m->scale[j] = 1.0 / max_abs_raw(b, m->sigma[j], m->one_m_sigma[j], L);
        m->psi_tip[j] = bp_flexmodes_psi(m, j, L, 0);
        double w = m->omega_rad_s[j];
        m->Y_m[j] = p->pendulum ? -EI * bp_flexmodes_psi(m, j, L, 3) / (mp * w * w) : 0.0;
        /* Composite Gauss-Legendre, panels fine enough for the shape's wavelength. */
        int np = 16 + (int)(2.0 * k);
        double i1 = 0.0, i2 = 0.0, h = L / np;
        for (int e = 0; e < np; ++e)
            for (int g = 0; g < GAUSS_N; ++g) {
                double x = h * (e + 0.5 * (1.0 + gauss_x[g]));
                double v = bp_flexmodes_psi(m, j, x, 0);
                i1 += 0.5 * h * gauss_w[g] * v;
                i2 += 0.5 * h * gauss_w[g] * v * v;
            }
        m->Njj_kg[j] = mb * i2 + mp * m->Y_m[j] * m->Y_m[j];
        m->Nbj_kg[j] = mb * i1 + mp * m->Y_m[j];
        m->Nbj_paper_kg[j] = mb * i1;
        /* extreme (in-range) inputs can underflow omega^2: refuse rather than print NaN */
        if (!isfinite(m->omega_rad_s[j]) || !(m->omega_rad_s[j] > 0) ||
            !isfinite(m->Njj_kg[j]) || !(m->Njj_kg[j] > 0) || !isfinite(m->Nbj_kg[j]) ||
            !isfinite(m->Y_m[j]) || !isfinite(m->scale[j])) {
            bp_flexmodes_free(m);
            return -1;
        }
    }
    m->refs = 1;
    *out = m;
    return 0;
}

bp_flexmodes *bp_flexmodes_ref(bp_flexmodes *m)
{
    if (m)
        m->refs = m->refs < 1 ? 2 : m->refs + 1;
    return m;
}

int bp_flex_params_nd(double kappa_o, double mu_r, bp_flex_params *p)
{
    /* lb = 1, mb = 1, omega_o = 1 (g = lc = 1): EI = mb omega_o^2 lb^4 / kappa_o^4. */
    *p = (bp_flex_params){.EI_Nm2 = 1.0 / pow(kappa_o, 4.0), .length_m = 1.0,
                          .mass_per_length_kg_m = 1.0, .mass_kg = 1.0 / mu_r,
                          .cable_length_m = 1.0, .g_m_s2 = 1.0, .pendulum = isfinite(mu_r)};
    return (kappa_o > 0 && mu_r > 0) ? 0 : -1;
}

int bp_flex_params_nd_gravity(double kappa_o, double mu_r, double lc_over_lb, int gravity,
                              bp_flex_params *p)
{
    int rc = bp_flex_params_nd(kappa_o, mu_r, p);
    if (!(lc_over_lb > 0) || !isfinite(lc_over_lb) || gravity < BP_GRAVITY_NONE ||
        gravity > BP_GRAVITY_STANDING)
        rc = -1;
    /* omega_o^2 = g/lc = 1 with lc = lc_over_lb (lb = 1) */
    p->cable_length_m = p->g_m_s2 = lc_over_lb;
    p->gravity = gravity;
    return rc;
}

int bp_flexmodes_create_nd(double kappa_o, double mu_r, int n, bp_flexmodes **out)
{
    bp_flex_params p;
    if (bp_flex_params_nd(kappa_o, mu_r, &p)) {
        *out = NULL;
        return -1;
    }
    return bp_flexmodes_create(&p, n, out);
}

int bp_flex_det4(double w_tilde, double kappa_o, double mu_r, double *det, double null_vec[4])
{
    /* Unknowns: coefficients of {cos u, sin u, cosh u/cosh k, sinh u/cosh k}, u = b x.
     * Rows (derivatives scaled by b^-n): w(0) = 0; w'(0) = 0; w''(lb) = 0;
     * (1 - w~^2) w'''(lb) + (k/mu_r) w(lb) = 0 (tip shear with the pendulum, docs/models.md §2). */
    double k = kappa_o * sqrt(w_tilde), ch = cosh(k);
    double c = cos(k), s = sin(k), hc = 1.0, hs = tanh(k);   /* cosh k/ch, sinh k/ch */
    double a = 1.0 - w_tilde * w_tilde, r = isfinite(mu_r) ? k / mu_r : 0.0;
    double M[16] = {/* column-major */
        1.0, 0.0, -c, a * s + r * c,
        0.0, 1.0, -s, -a * c + r * s,
        1.0 / ch, 0.0, hc, a * hs + r * hc,
        0.0, 1.0 / ch, hs, a * hc + r * hs};
    double A[16];
    memcpy(A, M, sizeof A);
    lapack_int ipiv[4];
    lapack_int info = LAPACKE_dgetrf(LAPACK_COL_MAJOR, 4, 4, A, 4, ipiv);
    if (info < 0)
        return (int)info;
    double d = 1.0;
    for (int i = 0; i < 4; ++i)
        d *= (ipiv[i] != i + 1) ? -A[i + 4 * i] : A[i + 4 * i];
    *det = d;
    if (null_vec) {
        double sv[4], u[16], vt[16], superb[3];
        memcpy(A, M, sizeof A);
        info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'A', 4, 4, A, 4, sv, u, 4, vt, 4,
                              superb);
        if (info != 0)
            return (int)info;
        for (int i = 0; i < 4; ++i)
            null_vec[i] = vt[3 + 4 * i];    /* last row of V^T */
    }
    return 0;
}

int bp_flexmodes_swing_state(const bp_flexmodes *m, double mass_kg, double dX_m,
                             double dXd_m_s, double *a0, double *ad0)
{
    if (!m->Y_m || !(mass_kg > 0))
        return -1;
    for (int j = 0; j < m->n; ++j) {
        double w = mass_kg * m->Y_m[j] / m->Njj_kg[j];
        a0[j] = w * dX_m;
        ad0[j] = w * dXd_m_s;
    }
    return 0;
}
