/* test_cablemodes.c - checks of the cable/tip-mass modal math (src/modes/cablemodes.c) against
 * results obtained independently: asymptotic limits derived by hand, a long-double bisection
 * of the dispersion relation, Gauss-Legendre quadrature of the defining integrals, and a
 * finite-element model (linear 2-node bar elements, consistent mass) solved with
 * LAPACKE_dsygv and by Sturm (LDL^T inertia) counts.  One line per check; exit status 1 if
 * any check fails. */
#include "modes/cablemodes.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "support/fe_bar.h"
#include "support/quad.h"
#include "support/tally.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Paper / docs/models.md §1 parameters. */
#define EA_N  44.5
#define RHO_C 1100.0
#define AREA  7.0686e-6
#define LC    5.0
#define MP    0.07

static tally checks; /* this test's count of checks and failures */

static void check(const char *name, double err, double tol)
{
    tally_err(&checks, name, err, tol);
}

static void check_int(const char *name, long got, long want)
{
    tally_int(&checks, name, got, want);
}

static bp_cable_params params(double mp)
{
    bp_cable_params p = {EA_N, RHO_C, AREA, LC, mp, 0};
    return p;
}

/* mp that gives the mass ratio gamma = rho_c Ac lc / mp */
static double mp_for_ratio(double gamma) { return RHO_C * AREA * LC / gamma; }

/* ---------------------------------------------------------------- FE chain ------------- */
/* Fixed at node 0, nel uniform 2-node elements, point mass mp at the last node: the chain of
 * support/fe_bar.h without the bar. */
static fe_bar_chain fe_cable(double mp, int nel)
{
    fe_bar_chain f = {0.0, 0.0, 0.0, EA_N, RHO_C * AREA, LC, mp, 0, nel};
    return f;
}

/* ---------------------------------------------------------------- reference root ------- */
/* Root of x tan x = gamma on branch j in long double by plain bisection on t = x - (j-1) pi
 * of F(t) = (a + t) sin t - gamma cos t (increasing on (0, pi/2)), to full long-double
 * precision.  Independent of the library's Newton iteration and double arithmetic. */
static long double ref_root_t(long double gamma, int j)
{
    const long double PI_L = 3.141592653589793238462643383279502884L;
    long double a = (long double) (j - 1) * PI_L, lo = 0.0L, hi = PI_L / 2.0L;
    if (isinf(gamma)) return hi;
    for (int it = 0; it < 400; it++) {
        long double mid = 0.5L * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        long double F = (a + mid) * sinl(mid) - gamma * cosl(mid);
        if (F < 0.0L)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5L * (lo + hi);
}

/* ---------------------------------------------------------------- tests ---------------- */
static void test_roots_reference(void)
{
    printf("roots vs long-double bisection, n = 1000 modes, mass ratios 1e-6 .. 1e6:\n");
    const double gammas[] = {1e-6, 1e-3, RHO_C * AREA * LC / MP, 1.0, 1e3, 1e6};
    const long double PI_L = 3.141592653589793238462643383279502884L;
    for (size_t g = 0; g < sizeof gammas / sizeof gammas[0]; g++) {
        bp_cable_params p = params(mp_for_ratio(gammas[g]));
        bp_cablemodes *m = NULL;
        int rc = bp_cablemodes_create(&p, 1000, &m);
        check_int("bp_cablemodes_create status", rc, 0);
        if (rc) continue;
        double ex = 0.0, es = 0.0, ec = 0.0;
        int in_branch = 1;
        for (int j = 1; j <= 1000; j++) {
            long double t = ref_root_t((long double) m->mass_ratio, j);
            long double x = (long double) (j - 1) * PI_L + t, sg = ((j - 1) % 2) ? -1.0L : 1.0L;
            /* cos from the dispersion relation, cos x = x sin x / gamma: cosl(t) of a t near
             * pi/2 would only be accurate to 1e-19 absolute */
            long double s = sg * sinl(t), c = x * s / (long double) m->mass_ratio;
            ex = fmax(ex, (double) fabsl((m->k_lc[j - 1] - x) / x));
            es = fmax(es, (double) fabsl((m->sin_klc[j - 1] - s) / s));
            ec = fmax(ec, (double) fabsl((m->cos_klc[j - 1] - c) / c));
            if (!(m->k_lc[j - 1] > (j - 1) * M_PI - 1e-12 &&
                  m->k_lc[j - 1] < (j - 0.5) * M_PI + 1e-12))
                in_branch = 0;
        }
        char name[128];
        snprintf(name, sizeof name, "gamma = %.3g: max rel err of k_j lc", m->mass_ratio);
        check(name, ex, 4.0 * DBL_EPSILON);
        snprintf(name, sizeof name, "gamma = %.3g: max rel err of psi_j(lc) = sin(k lc)",
                 m->mass_ratio);
        check(name, es, 64.0 * DBL_EPSILON);
        snprintf(name, sizeof name, "gamma = %.3g: max rel err of cos(k lc)", m->mass_ratio);
        check(name, ec, 64.0 * DBL_EPSILON);
        snprintf(name, sizeof name, "gamma = %.3g: every root in its branch ((j-1)pi, (j-1/2)pi)",
                 m->mass_ratio);
        check_int(name, in_branch, 1);
        bp_cablemodes_free(m);
    }
}

static void test_limits(void)
{
    printf("limits:\n");
    /* Light cable.  x tan x = gamma -> x^2 (1 + x^2/3 + 2x^4/15 + ...) = gamma, whence
     * x = sqrt(gamma) (1 - gamma/6 + 11 gamma^2/360 + O(gamma^3)) and
     * omega_c1 = x c / lc = sqrt(EcAc/(mp lc)) (1 - gamma/6 + 11 gamma^2/360 + ...). */
    const double gl[] = {1e-2, 1e-4, 1e-6};
    for (int i = 0; i < 3; i++) {
        double g = gl[i], mp = mp_for_ratio(g);
        bp_cable_params p = params(mp);
        bp_cablemodes *m = NULL;
        if (bp_cablemodes_create(&p, 3, &m) != 0) {
            check("create", 1, 0);
            continue;
        }
        double ws = sqrt(EA_N / (mp * LC)), ratio = m->omega_rad_s[0] / ws;
        char name[128];
        snprintf(name, sizeof name, "gamma = %.0e: |omega_c1/sqrt(EcAc/(mp lc)) - 1| (-> gamma/6)",
                 g);
        check(name, fabs(ratio - 1.0), 1.01 * g / 6.0);
        snprintf(name, sizeof name, "gamma = %.0e: omega_c1 vs 3-term light-cable series", g);
        check(name, fabs(ratio - (1.0 - g / 6.0 + 11.0 * g * g / 360.0)), g * g * g + 4e-16);
        bp_cablemodes_free(m);
    }
    /* Massless tip: mp = 0 is the fixed-free string, k lc = (j - 1/2) pi exactly; for a light
     * tip x = X - d with x cot d = gamma, i.e. d = X/(gamma + 1) + O((X/gamma)^3). */
    {
        bp_cable_params p = params(0.0);
        bp_cablemodes *m = NULL;
        if (bp_cablemodes_create(&p, 25, &m) == 0) {
            double e = 0.0, et = 0.0;
            for (int j = 1; j <= 25; j++) {
                double X = (j - 0.5) * M_PI;
                e = fmax(e, fabs(m->k_lc[j - 1] - X) / X);
                et = fmax(et, fabs(fabs(m->sin_klc[j - 1]) - 1.0) + fabs(m->cos_klc[j - 1]));
            }
            check("mp = 0: k_j lc = (j - 1/2) pi, j = 1..25", e, 2.0 * DBL_EPSILON);
            check("mp = 0: |psi(lc)| = 1, cos(k lc) = 0", et, 2.0 * DBL_EPSILON);
            bp_cablemodes_free(m);
        } else
            check("create mp = 0", 1, 0);
        const double gh[] = {1e4, 1e6};
        for (int i = 0; i < 2; i++) {
            p = params(mp_for_ratio(gh[i]));
            if (bp_cablemodes_create(&p, 25, &m) != 0) {
                check("create", 1, 0);
                continue;
            }
            double e2 = 0.0, g = m->mass_ratio;
            for (int j = 1; j <= 25; j++) {
                double X = (j - 0.5) * M_PI, pred = X * g / (g + 1.0);
                e2 = fmax(e2, fabs(m->k_lc[j - 1] - pred) / X);
            }
            char name[128];
            snprintf(name, sizeof name, "gamma = %.0e: k lc vs (j-1/2)pi gamma/(gamma+1), j=1..25",
                     g);
            check(name, e2, 25.0 * 25.0 * M_PI * M_PI / (g * g * g) + 4.0 * DBL_EPSILON);
            bp_cablemodes_free(m);
        }
    }
}

/* Orthogonality and generalised masses by quadrature; projections and the identity
 * omega^2 N_cbj = psi(lc). */
static void test_integrals(double gamma, int n)
{
    bp_cable_params p = params(mp_for_ratio(gamma));
    bp_cablemodes *m = NULL;
    if (bp_cablemodes_create(&p, n, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    printf("integrals by Gauss-Legendre quadrature (200 panels x %d points), gamma = %.3g, %d "
           "modes:\n",
           QUAD_GL_N, m->mass_ratio, n);
    const int P = 200, Q = P * QUAD_GL_N;
    double *r = malloc(sizeof(double) * Q), *w = malloc(sizeof(double) * Q);
    double *psi = malloc(sizeof(double) * Q * n);
    quad_composite(LC, P, r, w);
    for (int j = 0; j < n; j++)
        for (int q = 0; q < Q; q++) psi[j * Q + q] = sin(m->k_rad_m[j] * r[q]); /* Eq. (25) */
    double rhoA = RHO_C * AREA, mp = p.mass_kg;
    /* The tip value psi_j(lc) is taken from m->sin_klc, verified against the long-double
     * reference above: sin() of the double k_j lc cannot resolve it when it is small
     * (x = k lc is known to eps x absolute, psi(lc) ~ gamma/x may be ~1e-8). */
    double *Mjj = malloc(sizeof(double) * n);
    for (int i = 0; i < n; i++) {
        double s = 0.0, ti = m->sin_klc[i];
        for (int q = 0; q < Q; q++) s += w[q] * psi[i * Q + q] * psi[i * Q + q];
        Mjj[i] = rhoA * s + mp * ti * ti;
    }
    double eorth = 0.0, eN = 0.0, eNb = 0.0, eNp = 0.0, eid = 0.0;
    for (int i = 0; i < n; i++) {
        double ti = m->sin_klc[i];
        for (int j = 0; j < i; j++) {
            double s = 0.0, tj = m->sin_klc[j];
            for (int q = 0; q < Q; q++) s += w[q] * psi[i * Q + q] * psi[j * Q + q];
            s = rhoA * s + mp * ti * tj;
            eorth = fmax(eorth, fabs(s) / sqrt(Mjj[i] * Mjj[j]));
        }
        eN = fmax(eN, fabs(Mjj[i] - m->Njj_kg[i]) / Mjj[i]);
        /* N_cbj = rho_c Ac int (r/EcAc) psi dr + mp (lc/EcAc) psi(lc).  Errors are measured
         * relative to the sum of the absolute values of everything summed (quadrature terms
         * and mass term): that is the round-off scale of the sum, which cancels to
         * O(gamma/x^2) of it for high modes. */
        double sp = 0.0, sa = 0.0;
        for (int q = 0; q < Q; q++) {
            sp += w[q] * r[q] / EA_N * psi[i * Q + q];
            sa += w[q] * r[q] / EA_N * fabs(psi[i * Q + q]);
        }
        double paper = rhoA * sp, mass = mp * LC / EA_N * ti, corr = paper + mass;
        double scale = rhoA * sa + fabs(mass);
        eNp = fmax(eNp, fabs(m->Nbj_paper_s2[i] - paper) / (rhoA * sa));
        eNb = fmax(eNb, fabs(m->Nbj_corrected_s2[i] - corr) / scale);
        double w2 = m->omega_rad_s[i] * m->omega_rad_s[i];
        eid = fmax(eid, fabs(w2 * corr - ti) / (w2 * scale));
    }
    check("orthogonality |rhoA int psi_i psi_j + mp psi_i psi_j(lc)|/sqrt(NiiNjj)", eorth, 1e-12);
    check("N_cjj closed form vs quadrature (rel)", eN, 1e-12);
    check("N_cbj printed (no mass term) vs quadrature (rel to |terms|)", eNp, 1e-13);
    check("N_cbj corrected vs quadrature (rel to |terms|)", eNb, 1e-13);
    check("omega^2 N_cbj(quadrature) = psi(lc) (rel to |terms|)", eid, 1e-13);
    free(r);
    free(w);
    free(psi);
    free(Mjj);
    bp_cablemodes_free(m);
}

/* Static correction completeness: sum_j (N_cbj/N_cjj) psi_j(r) -> u_cs(r) = r/EcAc. */
static void test_completeness(void)
{
    printf("static completeness sum_j (N_cbj/N_cjj) psi_j(r) -> r/EcAc (nominal):\n");
    bp_cable_params p = params(MP);
    bp_cablemodes *m = NULL;
    if (bp_cablemodes_create(&p, 1000, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    double g = m->mass_ratio, u_tip = LC / EA_N;
    const int ns[] = {5, 25, 100, 1000};
    double prev = INFINITY;
    int monotone = 1;
    for (int a = 0; a < 4; a++) {
        int n = ns[a];
        double emax = 0.0, tip_paper = 0.0;
        for (int i = 0; i <= 400; i++) {
            double r = LC * i / 400.0, S = 0.0, psi;
            for (int j = 0; j < n; j++) {
                bp_cablemodes_psi(m, j, r, 0, &psi);
                S += m->Nbj_corrected_s2[j] / m->Njj_kg[j] * psi;
                if (i == 400) tip_paper += m->Nbj_paper_s2[j] / m->Njj_kg[j] * psi;
            }
            emax = fmax(emax, fabs(S - r / EA_N) / u_tip);
        }
        /* A priori bound: c_j = psi_j(lc)/(omega_j^2 N_jj) with, for large j, psi_j(lc) ~
         * (-1)^(j-1) gamma/x_j, omega_j^2 N_jj ~ x_j^2 EcAc/(2 lc), x_j ~ (j-1) pi; so
         * |c_j|/u_cs(lc) ~ 2 gamma/x_j^3 and the tail sum_{j>n} <= gamma/(pi^3 (n-1/2)^2):
         * uniform convergence at rate n^-2.  Allow a factor 2 for the asymptotics. */
        char name[128];
        snprintf(name, sizeof name, "n = %4d: max_r |S_n - u_cs| / u_cs(lc)", n);
        double bound = (n >= 25) ? 2.0 * g / (M_PI * M_PI * M_PI * (n - 0.5) * (n - 0.5)) : 0.05;
        check(name, emax, bound);
        if (emax >= prev) monotone = 0;
        prev = emax;
        /* Printed projection: in the mass inner product it expands (u_cs on the cable, 0 at
         * the mass); its tip value tends to 0 instead of u_cs(lc), like
         * sum_{j>n} mp psi_j(lc)^2/N_jj ~ 2 gamma/(pi^2 n). */
        snprintf(name, sizeof name, "n = %4d: printed projection, S_n(lc)/u_cs(lc) -> 0 (not 1)",
                 n);
        check(name, fabs(tip_paper / u_tip), (n >= 25) ? 2.0 * 2.0 * g / (M_PI * M_PI * n) : 0.5);
    }
    check_int("corrected error decreases monotonically with n", monotone, 1);
    bp_cablemodes_free(m);
}

/* Finite elements with dsygv: nominal parameters, 25 modes. */
static void test_fe_dsygv(void)
{
    printf("finite elements (linear, consistent mass) with LAPACKE_dsygv, nominal, 25 modes:\n");
    bp_cable_params p = params(MP);
    bp_cablemodes *m = NULL;
    if (bp_cablemodes_create(&p, 26, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    fe_bar_chain f1 = fe_cable(MP, 200), f2 = fe_cable(MP, 400);
    double *w1 = malloc(sizeof(double) * 200), *w2 = malloc(sizeof(double) * 400);
    int info = fe_bar_dsygv(&f1, w1) | fe_bar_dsygv(&f2, w2);
    check_int("dsygv info", info, 0);
    double eraw = 0.0, emin = INFINITY, eR = 0.0, tolR = 0.0;
    double h1 = LC / 200.0, h2 = LC / 400.0;
    int raw_ok = 1;
    for (int j = 0; j < 25; j++) {
        double w = m->omega_rad_s[j], k = m->k_rad_m[j];
        double e = w2[j] / w - 1.0;
        /* Rayleigh-Ritz: conforming FE frequencies are upper bounds; the linear-element,
         * consistent-mass dispersion gives omega_h/omega = 1 + (kh)^2/24 + (kh)^4/1920 + ... */
        if (!(e >= -1e-12 && e <= 1.5 * (k * h2) * (k * h2) / 24.0)) raw_ok = 0;
        eraw = fmax(eraw, e);
        emin = fmin(emin, e);
        /* Richardson (h, h/2) removes the h^2 term; remainder ~ (kh)^4/7680 */
        double wR = (4.0 * w2[j] - w1[j]) / 3.0;
        eR = fmax(eR, fabs(wR / w - 1.0));
        tolR = fmax(tolR, pow(k * h1, 4) / 1000.0);
    }
    printf("    mesh 400 elements: FE - exact rel in [%.3e, %.3e]\n", emin, eraw);
    check_int("400 elements: 0 <= omega_FE/omega - 1 <= 1.5 (kh)^2/24, all 25 modes", raw_ok, 1);
    check("Richardson 200/400 elements vs modal omega (max rel, 25 modes)", eR, tolR + 1e-11);
    /* dsygv count below each gap midpoint equals the modal count */
    check_int("dsygv count below every gap midpoint = modal count (j = 0..25)",
              fe_bar_count_matches(m->omega_rad_s, 26, w2, 400), 1);
    /* the Sturm count used below agrees with dsygv on the same mesh, at all 399 gaps */
    check_int("Sturm LDL^T count = dsygv count at all 399 FE gaps (400 elements)",
              fe_bar_sturm_matches(&f2, w2), 1);
    free(w1);
    free(w2);
    bp_cablemodes_free(m);
}

/* FE frequencies by Sturm bisection for extreme mass ratios (dsygv loses the low end when mp
 * dominates M by 1e9), Richardson 200/400. */
static void test_fe_extreme(double gamma)
{
    bp_cable_params p = params(mp_for_ratio(gamma));
    bp_cablemodes *m = NULL;
    if (bp_cablemodes_create(&p, 12, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    fe_bar_chain f1 = fe_cable(p.mass_kg, 200), f2 = fe_cable(p.mass_kg, 400);
    double eR = 0.0, tolR = 0.0;
    for (int j = 0; j < 12; j++) {
        double w = m->omega_rad_s[j];
        double a = fe_bar_omega_bisect(&f1, j + 1, 2.0 * w),
               b = fe_bar_omega_bisect(&f2, j + 1, 2.0 * w);
        eR = fmax(eR, fabs((4.0 * b - a) / 3.0 / w - 1.0));
        tolR = fmax(tolR, pow(m->k_rad_m[j] * LC / 200.0, 4) / 1000.0);
    }
    char name[128];
    snprintf(name, sizeof name, "gamma = %.0e: FE (Sturm bisection, Richardson 200/400), 12 modes",
             gamma);
    check(name, eR, tolR + 1e-11);
    bp_cablemodes_free(m);
}

/* No missed roots: at the midpoint of every gap of the modal spectrum below w_max, the
 * number of FE eigenvalues below it (Sturm count on a mesh fine enough that the FE shift
 * (kh)^2/24 omega is under 1/8 of the gap) equals the modal count. */
static void test_count(double gamma, double w_max)
{
    bp_cable_params p = params(mp_for_ratio(gamma));
    double c = sqrt(EA_N / (RHO_C * AREA));
    int n = (int) (w_max * LC / (M_PI * c)) + 3; /* spacing of the roots is pi c/lc at most */
    bp_cablemodes *m = NULL;
    if (bp_cablemodes_create(&p, n, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    int J = 0;
    while (J < n && m->omega_rad_s[J] < w_max) J++;
    if (J >= n - 1) {
        check("enough modes for the count", 1, 0);
        bp_cablemodes_free(m);
        return;
    }
    int bad = 0, maxnel = 0;
    fe_bar_chain f = fe_cable(p.mass_kg, 50);
    long c0 = fe_bar_sturm(&f, 0.25 * m->omega_rad_s[0] * m->omega_rad_s[0]);
    for (int j = 1; j <= J; j++) {
        double lo = m->omega_rad_s[j - 1], hi = m->omega_rad_s[j], mid = 0.5 * (lo + hi);
        double kh = sqrt(3.0 * (hi - lo) / mid), k = mid / c;
        f.n_cable = (int) fmax(50.0, ceil(LC * k / kh));
        if (f.n_cable > maxnel) maxnel = f.n_cable;
        if (fe_bar_sturm(&f, mid * mid) != j) bad++;
    }
    char name[160];
    snprintf(name, sizeof name, "gamma = %.3g: FE count below omega_1/2", m->mass_ratio);
    check_int(name, c0, 0);
    snprintf(name, sizeof name,
             "gamma = %.3g: FE count != modal count at %d gap midpoints < %.0e rad/s",
             m->mass_ratio, J, w_max);
    check_int(name, bad, 0);
    printf("    (largest mesh %d elements; modal count below %.0e rad/s = %d)\n", maxnel, w_max, J);
    bp_cablemodes_free(m);
}

static void test_api(void)
{
    printf("API and identities:\n");
    bp_cable_params p = params(MP);
    bp_cablemodes *m = NULL;
    check_int("create rejects n = 0", bp_cablemodes_create(&p, 0, &m), -1);
    p.mass_kg = -1.0;
    check_int("create rejects mp < 0", bp_cablemodes_create(&p, 5, &m), -1);
    p = params(MP);
    p.paper_projection = 1;
    if (bp_cablemodes_create(&p, 25, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    double e = 0.0, ed = 0.0, eid = 0.0;
    for (int j = 0; j < 25; j++) {
        e = fmax(e, fabs(m->Nbj_s2[j] - m->Nbj_paper_s2[j]));
        e = fmax(e, fabs(m->Nbj_over_Njj_m_N[j] - m->Nbj_paper_s2[j] / m->Njj_kg[j]));
        /* psi' against a central difference of psi */
        double r = 0.37 * LC, hh = 1e-5, a, b, d;
        bp_cablemodes_psi(m, j, r + hh, 0, &a);
        bp_cablemodes_psi(m, j, r - hh, 0, &b);
        bp_cablemodes_psi(m, j, r, 1, &d);
        ed = fmax(ed, fabs((a - b) / (2 * hh) - d) / m->k_rad_m[j]);
        double w2 = m->omega_rad_s[j] * m->omega_rad_s[j];
        /* relative to |psi(lc)| + |k lc cos(k lc)|, the size of the terms that cancel */
        eid = fmax(eid,
                   fabs(w2 * m->Nbj_corrected_s2[j] - m->sin_klc[j]) /
                       (fabs(m->sin_klc[j]) + fabs(m->k_lc[j] * m->cos_klc[j])));
    }
    check("paper_projection = 1 selects the printed N_cbj", e, 0.0);
    check("psi'(r) vs central difference of psi (rel to k)", ed, 1e-7);
    check("omega^2 N_cbj = psi(lc) from the stored N_cbj (rel to |terms|)", eid, 1e-14);
    double v;
    check_int("psi rejects r > lc", bp_cablemodes_psi(m, 0, 1.01 * LC, 0, &v), -1);
    printf("    first 5 omega_cj (rad/s): %.6f %.6f %.6f %.6f %.6f; k_j lc: %.6f %.6f %.6f %.6f "
           "%.6f\n",
           m->omega_rad_s[0], m->omega_rad_s[1], m->omega_rad_s[2], m->omega_rad_s[3],
           m->omega_rad_s[4], m->k_lc[0], m->k_lc[1], m->k_lc[2], m->k_lc[3], m->k_lc[4]);
    bp_cablemodes_free(m);
}

int main(void)
{
    printf("test_cablemodes: EcAc = %g N, rho_c = %g kg/m^3, Ac = %g m^2, lc = %g m, mp = %g kg\n",
           EA_N, RHO_C, AREA, LC, MP);
    test_api();
    test_roots_reference();
    test_limits();
    test_integrals(RHO_C * AREA * LC / MP, 25);
    test_integrals(1e-6, 25);
    test_integrals(1e6, 25);
    test_completeness();
    test_fe_dsygv();
    test_fe_extreme(1e-6);
    test_fe_extreme(1e6);
    test_count(RHO_C * AREA * LC / MP, 1e5);
    test_count(1e-6, 2e4);
    test_count(1e6, 2e4);
    return tally_end(&checks, "test_cablemodes");
}
