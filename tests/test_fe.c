/* test_fe.c - self-test of the finite-element oracle tests/support/fe_beam.[ch].
 * Every check prints one line with its measured error and tolerance; the exit status is the
 * number of failed checks (capped at 1).  References used here are independent of the FE
 * code: the closed-form cantilever roots, the continuum frequency equation of docs/models.md §2
 * (solved here by bisection), exact static solutions, the rigid-body limit and, for the
 * Newmark integrator, fe_beam_base_transient_modal: the closed-form solution of the same FE
 * equations by full modal superposition (all ndof modes, exact for the damped-sine base,
 * written with complex exponentials so that it does not share f'' with the integrator). */
#include "support/fe_beam.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define IDX(i, j, n) ((size_t)(j) * (size_t)(n) + (size_t)(i))

static int n_fail = 0, n_check = 0;

static void check(const char *what, double err, double tol)
{
    const int ok = isfinite(err) && err <= tol;
    n_check++;
    if (!ok)
        n_fail++;
    printf("%s  %-66s err = %.3e  (tol %.1e)\n", ok ? "PASS" : "FAIL", what, err, tol);
}

static void require(const char *what, int rc)
{
    if (rc != 0) {
        printf("FAIL  %s returned %d\n", what, rc);
        n_fail++;
        n_check++;
    }
}

static const double K_CANT[4] = { 1.875104068711961, 4.694091132974175, 7.854757438237613,
                                  10.99554073487547 };

/* The paper's example (docs/models.md §1). */
static fe_beam_params paper_params(int n_elem)
{
    fe_beam_params p = { 57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 1, n_elem, 0 };
    return p;
}
static const double AB = 0.01, WB = 2.0 * 3.14159265358979323846 * 0.4, ZB = 0.3;

/* Continuum frequency function of docs/models.md §2 (divided by cosh k); independent of FE. */
static double freq_fn(double w, double kappa_o, double mu_r)
{
    const double k = kappa_o * sqrt(w);
    return (1.0 - w * w) * (1.0 / cosh(k) + cos(k)) + (k / mu_r) * (cos(k) * tanh(k) - sin(k));
}

/* First n roots of freq_fn by scanning + bisection. */
static int freq_roots(double kappa_o, double mu_r, int n, double *w)
{
    int found = 0;
    double a = 1e-6, fa = freq_fn(a, kappa_o, mu_r);
    const double dw = 1e-3;
    while (found < n && a < 1e3) {
        double b = a + dw, fb = freq_fn(b, kappa_o, mu_r);
        if (fa * fb < 0.0) {
            double lo = a, hi = b, flo = fa;
            for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; it++) {
                double mid = 0.5 * (lo + hi), fm = freq_fn(mid, kappa_o, mu_r);
                if (flo * fm <= 0.0)
                    hi = mid;
                else {
                    lo = mid;
                    flo = fm;
                }
            }
            w[found++] = 0.5 * (lo + hi);
        }
        a = b;
        fa = fb;
    }
    return found == n ? 0 : -1;
}

static double max_abs_diff(int n, const double *x, const double *y)
{
    double e = 0.0;
    for (int i = 0; i < n; i++)
        if (fabs(x[i] - y[i]) > e || !isfinite(x[i] - y[i]))
            e = isfinite(x[i] - y[i]) ? fabs(x[i] - y[i]) : INFINITY;
    return e;
}

/* ---- (1) lone cantilever: convergence to the closed-form roots ------------------------- */
static void test_cantilever(void)
{
    const double EI = 57.4, lb = 5.0, mb = 0.7;
    double exact[4];
    for (int j = 0; j < 4; j++)
        exact[j] = pow(K_CANT[j] / lb, 2) * sqrt(EI / mb);

    double err_prev = 0.0, ratio[4] = { 0 };
    int nr = 0;
    for (int ne = 1; ne <= 16; ne *= 2) {
        fe_beam_params p = { EI, lb, mb, 0, 0, 0, 0, ne, 0 };
        fe_beam *fe = NULL;
        double w[2];
        require("fe_beam_create", fe_beam_create(&p, &fe));
        require("fe_beam_modes", fe_beam_modes(fe, 1, w, NULL));
        const double err = (w[0] - exact[0]) / exact[0];
        printf("      cantilever mode 1, n_elem = %2d: rel err %.4e%s", ne, err,
               ne > 1 ? "" : "\n");
        if (ne > 1) {
            ratio[nr] = err_prev / err;
            printf(", ratio to n_elem/2 %.3f\n", ratio[nr]);
            nr++;
        }
        if (!(err > 0.0))
            check("cantilever mode 1 error positive (Rayleigh-Ritz upper bound)", fabs(err), 0.0);
        err_prev = err;
        fe_beam_free(fe);
    }
    /* h^4: ratios -> 16 (pre-asymptotic at 1 element). */
    check("cantilever mode 1: h^4 rate, |ratio(4->8) - 16|", fabs(ratio[2] - 16.0), 0.3);
    check("cantilever mode 1: h^4 rate, |ratio(8->16) - 16|", fabs(ratio[3] - 16.0), 0.3);

    fe_beam_params p = { EI, lb, mb, 0, 0, 0, 0, 200, 0 };
    fe_beam *fe = NULL;
    double w[4];
    require("fe_beam_create", fe_beam_create(&p, &fe));
    require("fe_beam_modes", fe_beam_modes(fe, 4, w, NULL));
    for (int j = 0; j < 4; j++) {
        char buf[96];
        snprintf(buf, sizeof buf, "cantilever mode %d (200 elem) vs (k_n/lb)^2 sqrt(EI/mb), rel", j + 1);
        check(buf, fabs(w[j] - exact[j]) / exact[j], 1e-8);
    }
    fe_beam_free(fe);
}

/* ---- (2) static and structural checks ------------------------------------------------- */
static void test_static(void)
{
    fe_beam_params p = paper_params(8);
    fe_beam *fe = NULL;
    require("fe_beam_create", fe_beam_create(&p, &fe));
    if (!fe)
        return;
    const int n = fe->ndof, nf = fe->nfull, ne = p.n_elem;
    check("ndof = 2 n_elem + 1 (pendulum)", fabs((double)(fe_beam_ndof(fe) - (2 * ne + 1))), 0.0);

    double asym = 0.0, kmax = 0.0, mmax = 0.0;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            asym = fmax(asym, fabs(fe->K[IDX(i, j, n)] - fe->K[IDX(j, i, n)]) +
                                  fabs(fe->M[IDX(i, j, n)] - fe->M[IDX(j, i, n)]));
            kmax = fmax(kmax, fabs(fe->K[IDX(i, j, n)]));
            mmax = fmax(mmax, fabs(fe->M[IDX(i, j, n)]));
        }
    check("K, M symmetric: max |A - A^T|", asym, 0.0);

    /* Rigid translation and rotation of the unconstrained model are stress-free. */
    double *rt = calloc((size_t)nf, sizeof(double)), *rr = calloc((size_t)nf, sizeof(double));
    double kt = 0.0, kr = 0.0, mass = 0.0;
    const double h = p.length_m / ne;
    for (int i = 0; i <= ne; i++) {
        rt[2 * i] = 1.0;
        rr[2 * i] = i * h;
        rr[2 * i + 1] = 1.0;
    }
    rt[nf - 1] = 1.0;           /* pendulum mass translates with the beam */
    rr[nf - 1] = p.length_m;    /* and sits at the tip deflection under a rotation */
    for (int i = 0; i < nf; i++) {
        double a = 0.0, b = 0.0;
        for (int j = 0; j < nf; j++) {
            a += fe->K_full[IDX(i, j, nf)] * rt[j];
            b += fe->K_full[IDX(i, j, nf)] * rr[j];
            mass += rt[i] * fe->M_full[IDX(i, j, nf)] * rt[j];
        }
        kt = fmax(kt, fabs(a));
        kr = fmax(kr, fabs(b));
    }
    check("unconstrained K r_translation = 0, rel to max|K|", kt / kmax, 1e-13);
    check("unconstrained K r_rotation = 0, rel to max|K|", kr / kmax, 1e-13);
    const double mtot = p.mass_per_length_kg_m * p.length_m + p.mass_kg;
    check("total mass r^T M_full r = mb lb + mp, rel", fabs(mass - mtot) / mtot, 1e-14);
    double mrsum = 0.0, rsum = 0.0;   /* inertia load: free part + clamp-node part = total */
    for (int i = 0; i < n; i++)
        mrsum += fe->r[i] * fe->Mr[i];
    for (int i = 0; i < nf; i++)
        rsum += fe->M_full[IDX(0, i, nf)] * rt[i];
    check("r^T Mr + (M_full r)_clamp = mb lb + mp, rel", fabs(mrsum + rsum - mtot) / mtot, 1e-14);

    /* Exact statics: tip load P on the beam and load Q on the pendulum mass.
     * Hermite cubics reproduce the exact nodal solution of a point-loaded beam. */
    double *S = malloc((size_t)n * (size_t)n * sizeof(double)), *b = calloc((size_t)n, sizeof(double));
    memcpy(S, fe->K, (size_t)n * (size_t)n * sizeof(double));
    const double P = 0.3, Q = 0.02, EI = p.EI_Nm2, L = p.length_m;
    const double kp = p.mass_kg * p.g_m_s2 / p.cable_length_m;
    b[fe->tip] = P;
    b[fe->pend] = Q;
    require("dpotrf(K)", LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', n, S, n));
    require("dpotrs(K)", LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', n, 1, S, n, b, n));
    const double wt = (P + Q) * L * L * L / (3.0 * EI), th = (P + Q) * L * L / (2.0 * EI);
    const double xm = 4.0 * L / ne; /* node 4 (index 6): w = F x^2 (3L - x)/(6EI) */
    const double wm = (P + Q) * xm * xm * (3.0 * L - xm) / (6.0 * EI);
    double es = fabs(b[fe->tip] - wt) / wt;
    es = fmax(es, fabs(b[fe->tip + 1] - th) / th);
    es = fmax(es, fabs(b[2 * 3] - wm) / wm);
    check("static tip + pendulum loads: w(lb), w'(lb), w(lb/2) exact, rel", es, 1e-12);
    check("static pendulum spring: yp - wL = Q/(mp g/lc), rel",
          fabs((b[fe->pend] - b[fe->tip]) - Q / kp) / (Q / kp), 1e-10);
    /* Inertia load Mr (unit base acceleration): the consistent load of the uniform line load
     * mb plus the point load mp at the tip, so K u = Mr must give the exact nodal deflection
     * w(x) = mb x^2 (6L^2 - 4Lx + x^2)/(24EI) + mp x^2 (3L - x)/(6EI) at every node (this
     * needs the clamp-coupling rows of node 1; M r alone misses them). */
    memcpy(b, fe->Mr, (size_t)n * sizeof(double));
    require("dpotrs(K)", LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', n, 1, S, n, b, n));
    double eq = 0.0;
    for (int i = 1; i <= ne; i++) {
        const double x = i * h, mb = p.mass_per_length_kg_m;
        const double wx = mb * x * x * (6.0 * L * L - 4.0 * L * x + x * x) / (24.0 * EI)
                          + p.mass_kg * x * x * (3.0 * L - x) / (6.0 * EI);
        eq = fmax(eq, fabs(b[2 * (i - 1)] - wx) / wx);
    }
    check("K u = Mr: exact nodal deflection under uniform mb + tip mp, rel", eq, 1e-12);
    free(S);
    free(b);
    free(rt);
    free(rr);

    /* Mass-normalised eigenvectors: Phi^T M Phi = I, Phi^T K Phi = diag(omega^2). */
    const int nm = 5;
    double w[5], *V = malloc((size_t)n * nm * sizeof(double)), eo = 0.0;
    require("fe_beam_modes(vecs)", fe_beam_modes(fe, nm, w, V));
    for (int a = 0; a < nm; a++)
        for (int c = 0; c < nm; c++) {
            double m_ac = 0.0, k_ac = 0.0;
            for (int i = 0; i < n; i++)
                for (int j = 0; j < n; j++) {
                    m_ac += V[IDX(i, a, n)] * fe->M[IDX(i, j, n)] * V[IDX(j, c, n)];
                    k_ac += V[IDX(i, a, n)] * fe->K[IDX(i, j, n)] * V[IDX(j, c, n)];
                }
            eo = fmax(eo, fabs(m_ac - (a == c)));
            eo = fmax(eo, fabs(k_ac - (a == c ? w[a] * w[a] : 0.0)) / (w[nm - 1] * w[nm - 1]));
        }
    check("eigenvectors: Phi^T M Phi = I, Phi^T K Phi = diag(w^2)", eo, 1e-12);
    int signs_ok = 1;
    for (int a = 0; a < nm; a++)
        signs_ok &= V[IDX(fe->tip, a, n)] > 0.0;
    check("eigenvector sign convention: tip translation > 0", signs_ok ? 0.0 : 1.0, 0.0);
    free(V);
    fe_beam_free(fe);

    /* Argument checking. */
    fe_beam *bad = NULL;
    fe_beam_params q = paper_params(0);
    int rc_bad = fe_beam_create(&q, &bad);
    q = paper_params(4);
    q.EI_Nm2 = -1.0;
    rc_bad = rc_bad == -1 && fe_beam_create(&q, &bad) == -1 && bad == NULL;
    check("bad parameters rejected with -1", rc_bad ? 0.0 : 1.0, 0.0);
}

/* ---- (3) pendulum: stiff-beam limit and the paper's frequencies ------------------------ */
static void test_pendulum(void)
{
    fe_beam_params p = paper_params(8);
    p.EI_Nm2 = 57.4e6;
    fe_beam *fe = NULL;
    double w[3];
    require("fe_beam_create", fe_beam_create(&p, &fe));
    require("fe_beam_modes", fe_beam_modes(fe, 1, w, NULL));
    const double wo = sqrt(p.g_m_s2 / p.cable_length_m);
    /* Series spring beam tip (3EI/lb^3) + pendulum: shift ~ k_p lb^3/(6 EI) ~ 5e-8. */
    check("stiff beam (EI x 1e6): omega_1 / sqrt(g/lc) - 1", fabs(w[0] / wo - 1.0), 1e-6);
    check("stiff beam: omega_1 below sqrt(g/lc) (spring in series)", w[0] < wo ? 0.0 : 1.0, 0.0);
    fe_beam_free(fe);

    /* Paper case vs the continuum frequency equation (independent root finder). */
    p = paper_params(100);
    const double kappa_o = p.length_m * pow(p.mass_per_length_kg_m * wo * wo / p.EI_Nm2, 0.25);
    const double mu_r = p.mass_per_length_kg_m * p.length_m / p.mass_kg;
    double wc[3];
    require("fe_beam_create", fe_beam_create(&p, &fe));
    require("fe_beam_modes", fe_beam_modes(fe, 3, w, NULL));
    require("freq_roots", freq_roots(kappa_o, mu_r, 3, wc));
    printf("      paper case (g = 9.81, kappa_o = %.4f, mu_r = %.0f), 100 elements:\n"
           "      omega/sqrt(g/lc) FE = %.6f %.6f %.6f ; frequency equation = %.6f %.6f %.6f\n",
           kappa_o, mu_r, w[0] / wo, w[1] / wo, w[2] / wo, wc[0], wc[1], wc[2]);
    double e = 0.0;
    for (int j = 0; j < 3; j++)
        e = fmax(e, fabs(w[j] / wo - wc[j]) / wc[j]);
    check("paper case (g=9.81), 3 modes FE vs continuum frequency eqn, rel", e, 1e-8);
    fe_beam_free(fe);

    /* The the values of docs/models.md §1 0.8081, 1.1082, 5.6278 are the roots for kappa_o = 1.98 (the
     * paper's quoted kappa_o); with g = 9.81, kappa_o = 1.9665 and they differ by up to
     * 1.4%.  Reproduce them with g chosen so that kappa_o = 1.98 (g = lc EI/mb (1.98/lb)^4). */
    p = paper_params(40);
    p.g_m_s2 = p.cable_length_m * p.EI_Nm2 / p.mass_per_length_kg_m * pow(1.98 / p.length_m, 4);
    const double wo2 = sqrt(p.g_m_s2 / p.cable_length_m);
    const double ref[3] = { 0.8081, 1.1082, 5.6278 };
    require("fe_beam_create", fe_beam_create(&p, &fe));
    require("fe_beam_modes", fe_beam_modes(fe, 3, w, NULL));
    printf("      kappa_o = 1.98 (g = %.4f), 40 elements: omega/sqrt(g/lc) = %.6f %.6f %.6f\n",
           p.g_m_s2, w[0] / wo2, w[1] / wo2, w[2] / wo2);
    e = 0.0;
    for (int j = 0; j < 3; j++)
        e = fmax(e, fabs(w[j] / wo2 - ref[j]) / ref[j]);
    check("kappa_o=1.98, mu_r=50: FE vs 0.8081 1.1082 5.6278, rel", e, 1e-4);
    fe_beam_free(fe);
}

static double max_err2(int n, const double *w1, const double *w2, const double *y1, const double *y2)
{
    return fmax(max_abs_diff(n, w1, w2), max_abs_diff(n, y1, y2));
}

/* ---- (4) transient --------------------------------------------------------------------- */
static void test_transient(void)
{
    enum { NO = 401, NS = 201 };
    double t[NO], wL[NO], yp[NO], wr[NO], yr[NO], f[NO];
    char buf[128];
    for (int j = 0; j < NO; j++)
        t[j] = 20.0 * j / (NO - 1);

    /* f', f'' against centred differences of f (this catches the sign of Eq. 20c). */
    double ed = 0.0;
    for (int j = 1; j < 40; j++) {
        const double tt = 0.37 * j, hh = 1e-3;
        const double fp = fe_base_motion(AB, WB, ZB, tt + hh, 0), fm = fe_base_motion(AB, WB, ZB, tt - hh, 0);
        const double f0 = fe_base_motion(AB, WB, ZB, tt, 0);
        ed = fmax(ed, fabs((fp - 2.0 * f0 + fm) / (hh * hh) - fe_base_motion(AB, WB, ZB, tt, 2)) / (AB * WB * WB));
        ed = fmax(ed, fabs((fp - fm) / (2.0 * hh) - fe_base_motion(AB, WB, ZB, tt, 1)) / (AB * WB));
    }
    check("f', f'' vs central differences (h = 1e-3), rel to a_b wb^k", ed, 1e-6);

    /* Rigid beam: the absolute tip follows f up to the quasi-static deflection
     * mb lb^4 |f''|/(8 EI) (comoving), or up to the free vibration f'(0)/omega_1 (rest). */
    fe_beam_params p = { 57.4e8, 5.0, 0.7, 0, 0, 0, 0, 8, 0 };
    fe_beam *fe = NULL;
    double w1, f2max = 0.0;
    for (int j = 0; j < NO; j++) {
        f[j] = fe_base_motion(AB, WB, ZB, t[j], 0);
        f2max = fmax(f2max, fabs(fe_base_motion(AB, WB, ZB, t[j], 2)));
    }
    require("fe_beam_create", fe_beam_create(&p, &fe));
    require("fe_beam_modes", fe_beam_modes(fe, 1, &w1, NULL));
    require("transient", fe_beam_base_transient(fe, AB, WB, ZB, 0, 2e-3, NO, t, wL, yp));
    const double qs = p.mass_per_length_kg_m * pow(p.length_m, 4) * f2max / (8.0 * p.EI_Nm2);
    const double e_rig = max_abs_diff(NO, wL, f);
    printf("      rigid beam: max |wL_abs - f| = %.3e m, static bound mb lb^4 max|f''|/(8EI) = %.3e m\n", e_rig, qs);
    check("rigid beam (EI x 1e8), comoving: max |wL_abs - f| / a_b", e_rig / AB, 1e-7);
    check("rigid beam, comoving: max |wL_abs - f| / (1.5 x static deflection)", e_rig / (1.5 * qs), 1.0);
    double yz = 0.0;
    for (int j = 0; j < NO; j++)
        yz = fmax(yz, fabs(yp[j]));
    check("no pendulum: yp_abs = 0", yz, 0.0);
    /* plain Newmark here: Richardson weights (up to 85/45 for 3 levels) may enlarge the
     * unresolved vibration (omega_1 dt = 25) by up to 1.9x */
    require("transient", fe_beam_base_transient_levels(fe, AB, WB, ZB, 1, 2e-3, 1, NO, t, wL, yp));
    const double lag = fe_base_motion(AB, WB, ZB, 0.0, 1) / w1;
    check("rigid beam, rest: max |wL_abs - f| / (2 f'(0)/omega_1)", max_abs_diff(NO, wL, f) / (2.0 * lag), 1.0);
    fe_beam_free(fe);

    /* Step convergence where every FE mode is resolved (4 elements, omega_max = 345 rad/s,
     * 0..2 s, off-grid output times so that the variable-substep path is exercised):
     * plain Newmark order 2 (4x per halving), 2 Richardson levels order 4, 3 levels order 6. */
    double ts[NS], ws[NS], ys[NS], wsr[NS], ysr[NS];
    for (int j = 0; j < NS; j++)
        ts[j] = 2.0 * j / (NS - 1) + (j % 7) * 1.3e-4 * (j < NS - 1);
    p = paper_params(4);
    require("fe_beam_create", fe_beam_create(&p, &fe));
    for (int init = 0; init <= 1; init++) {
        require("modal", fe_beam_base_transient_modal(fe, AB, WB, ZB, init, NS, ts, wsr, ysr));
        const struct { int lev; double dt, target, tol; } oc[3] = {
            { 1, 2e-4, 2.0, 0.05 }, { 2, 2e-4, 4.0, 0.15 }, { 3, 4e-4, 6.0, 0.4 } };
        for (int k = 0; k < 3; k++) {
            double e[2];
            for (int hlv = 0; hlv < 2; hlv++) {
                require("transient", fe_beam_base_transient_levels(fe, AB, WB, ZB, init, oc[k].dt / (1 + hlv),
                                                                   oc[k].lev, NS, ts, ws, ys));
                e[hlv] = max_err2(NS, ws, wsr, ys, ysr);
            }
            printf("      4 elements, %s, %d level(s): max error %.3e m (dt = %.0e), %.3e m (dt/2)\n",
                   init ? "rest" : "comoving", oc[k].lev, e[0], oc[k].dt, e[1]);
            snprintf(buf, sizeof buf, "%s: %d level(s), |log2(err ratio per dt halving) - %.0f|",
                     init ? "rest" : "comoving", oc[k].lev, oc[k].target);
            check(buf, fabs(log2(e[0] / e[1]) - oc[k].target), oc[k].tol);
        }
    }
    fe_beam_free(fe);

    /* Paper case, 20 elements, 0..20 s: fe_beam_base_transient (3 levels) against the
     * time-exact modal solution of the same FE equations.  Not in the asymptotic range:
     * modes with omega dt >~ 0.3 (omega_max = 8.7e3 rad/s) carry their right amplitude with
     * the wrong phase; their tip amplitude ~ 4 f'(0)/(k omega) (rest) sets the floor. */
    p = paper_params(20);
    require("fe_beam_create", fe_beam_create(&p, &fe));
    for (int init = 0; init <= 1; init++) {
        require("modal", fe_beam_base_transient_modal(fe, AB, WB, ZB, init, NO, t, wr, yr));
        double amp = 0.0, ampy = 0.0;
        for (int j = 0; j < NO; j++) {
            amp = fmax(amp, fabs(wr[j]));
            ampy = fmax(ampy, fabs(yr[j]));
        }
        printf("      paper case, %s, 20 elements: max |wL_abs| = %.5f m (%.2f a_b), max |yp_abs| = %.5f m\n",
               init ? "rest" : "comoving", amp, amp / AB, ampy);
        for (int k = 0; k < 3; k++) {
            const double dt = 4e-3 / (1 << k);
            require("transient", fe_beam_base_transient_levels(fe, AB, WB, ZB, init, dt, 1, NO, t, wL, yp));
            printf("      plain Newmark dt = %.0e: max error %.3e m\n", dt, max_err2(NO, wL, wr, yp, yr));
        }
        require("transient", fe_beam_base_transient(fe, AB, WB, ZB, init, 1e-3, NO, t, wL, yp));
        snprintf(buf, sizeof buf, "%s: fe_beam_base_transient dt=1e-3 vs exact, max error (m)",
                 init ? "rest" : "comoving");
        check(buf, max_err2(NO, wL, wr, yp, yr), init ? 2e-4 : 5e-7);
        check(init ? "rest: wL_abs(0) = 0, exact solution" : "comoving: wL_abs(0) = 0, exact solution",
              fabs(wr[0]) + fabs(yr[0]), 1e-15);
    }
    fe_beam_free(fe);

    /* Mesh convergence of the (time-exact) transient, comoving: yp ~ h^4. */
    double W[3][NO], Y[3][NO];
    for (int k = 0; k < 3; k++) {
        p = paper_params(10 << k);
        require("fe_beam_create", fe_beam_create(&p, &fe));
        require("modal", fe_beam_base_transient_modal(fe, AB, WB, ZB, 0, NO, t, W[k], Y[k]));
        fe_beam_free(fe);
    }
    const double d1 = max_abs_diff(NO, Y[0], Y[1]), d2 = max_abs_diff(NO, Y[1], Y[2]);
    printf("      mesh 10/20/40 elements, comoving: max |dyp| %.3e, %.3e m; max |dwL| %.3e, %.3e m\n",
           d1, d2, max_abs_diff(NO, W[0], W[1]), max_abs_diff(NO, W[1], W[2]));
    check("comoving transient yp: mesh h^4 rate, |ratio(10->20->40) - 16|", fabs(d1 / d2 - 16.0), 4.0);

    /* Argument checking. */
    p = paper_params(4);
    require("fe_beam_create", fe_beam_create(&p, &fe));
    const double tb[2] = { 1.0, 0.5 };
    int bad = fe_beam_base_transient(fe, AB, WB, ZB, 0, 1e-3, 2, tb, wL, yp) == -1
              && fe_beam_base_transient(fe, AB, WB, ZB, 2, 1e-3, 1, tb, wL, yp) == -1
              && fe_beam_base_transient(fe, AB, WB, ZB, 0, 0.0, 1, tb, wL, yp) == -1;
    check("transient: bad arguments rejected with -1", bad ? 0.0 : 1.0, 0.0);
    fe_beam_free(fe);
}

/* The geometric stiffness of the axial force (docs/gravity.md §2) against two published
 * stability limits: a standing lone cantilever buckles under its own weight at Greenhill's
 * gamma = mb g lb^3/EI = 7.837347 (Timoshenko & Gere, Theory of Elastic Stability, §2.10),
 * and a weightless one under a dead tip load at Euler's P lb^2/EI = pi^2/4; below either the
 * stiffness is positive definite (fe_beam_modes succeeds), above it is not (-3). */
static void test_geometric(void)
{
    const double lb = 5.0, mb = 0.7, g = 9.81, gamma_c = 7.837347;
    for (int k = 0; k < 2; ++k) {
        double f = k ? 1.001 : 0.999;
        fe_beam_params p = { mb * g * lb * lb * lb / (gamma_c * f), lb, mb, 0, 0, g, 0, 60, 2 };
        fe_beam *fe = NULL;
        double w1;
        int rc = fe_beam_create(&p, &fe) == 0 ? fe_beam_modes(fe, 1, &w1, NULL) : -9;
        printf("%s  standing lone cantilever at %.3f x Greenhill's gamma: %s\n",
               (rc == 0) == (f < 1) ? "PASS" : "FAIL", f,
               rc == 0 ? "stable" : "K not positive definite (buckled)");
        n_check++;
        n_fail += (rc == 0) != (f < 1);
        fe_beam_free(fe);
    }
    /* Euler: tip load only (mb tiny, so its weight is negligible): P_c = pi^2 EI/(4 lb^2) */
    for (int k = 0; k < 2; ++k) {
        double f = k ? 1.001 : 0.999, mp = 0.07, EI = 4.0 * mp * g * lb * lb / (M_PI * M_PI) / f;
        fe_beam_params p = { EI, lb, 1e-9, mp, 5.0, g, 1, 60, 2 };
        fe_beam *fe = NULL;
        double w1;
        int rc = fe_beam_create(&p, &fe) == 0 ? fe_beam_modes(fe, 1, &w1, NULL) : -9;
        printf("%s  tip-loaded cantilever at %.3f x Euler's load: %s\n",
               (rc == 0) == (f < 1) ? "PASS" : "FAIL", f,
               rc == 0 ? "stable" : "K not positive definite (buckled)");
        n_check++;
        n_fail += (rc == 0) != (f < 1);
        fe_beam_free(fe);
    }
}

int main(void)
{
    const clock_t c0 = clock();
    test_geometric();
    test_cantilever();
    test_static();
    test_pendulum();
    test_transient();
    printf("test_fe: %d checks, %d failed, %.2f s CPU\n", n_check, n_fail,
           (double)(clock() - c0) / CLOCKS_PER_SEC);
    return n_fail ? 1 : 0;
}
