/* test_swingmodels.c - the prescribed-swing cable and axial models (`type = cable`,
 * `type = axial`) against independent solutions.
 *
 * 1. Cable + tip mass against the exact wave (d'Alembert) solution.  With u(0,t) = 0,
 *    u = g(t - r/c) - g(t + r/c); the mass equation mp u_tt(lc) = Fc - EA u_r(lc) becomes,
 *    for h = g' and tau = lc/c, the neutral delay equation
 *        mp h'(s) + (EA/c) h(s) = mp h'(s - 2 tau) - (EA/c) h(s - 2 tau) - Fc(s - tau),
 *    h = 0 for s <= tau (at rest), and the pivot tension is dTc(0,t) = -2 EA h(t)/c.  It is
 *    integrated by the method of steps with Heun's rule on a grid of 2 tau/40000.
 *    Measured (0-2 s, phi_mx = 1): max |dTc_pivot - exact| / max |exact| = 1.0e-2, 4.8e-3,
 *    2.2e-3, 1.1e-3 for 6, 12, 25, 50 modes: the corrected form converges like 1/n (the
 *    exact pivot tension has kinks where the wave fronts from the impulsive start arrive,
 *    so its sine coefficients decay like 1/j^2); the printed projection diverges (error
 *    11 at 12 modes, 49 at 50 modes, relative).
 * 2. Without the static correction the tension at the mass, EA sum_j b_j psi_j'(lc),
 *    misses the quasi-static part by Fc (1 - EA sum_j N~_j psi_j'(lc)), a residual that
 *    decays only like 1/n (4.6e-3 at 25 modes, 1.1e-3 at 100, 2.8e-4 at 400); the
 *    static correction makes that part exact.
 * 3. The one-mode tension of a light cable equals the massless-spring response
 *    mp u'' + (EA/lc) u = Fc, T = (EA/lc) u (closed form).
 * 4. BDF + KLU, BDF + dense and Adams agree on a short window.
 * 5. Coupled bar + cable + mass against an independent finite-element model (2-node bar
 *    elements, consistent mass, LAPACKE_dsygv, all FE modes superposed exactly in time for
 *    Fc = A (1 + cos 2 w t)/2): T_b at lb and lb/2. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "modes/cablemodes.h"
#include "io/case.h"
#include "models/model.h"
#include "run/run.h"
#include "support/check.h"
#include "support/fe_bar.h"
#include "support/paper_case.h"

/* the paper case's cable and mass (support/paper_case.h), for the independent solutions */
static const double EA = 44.5, RHO = 1100.0, AREA = 7.0686e-6, LC = 5.0, MP = 0.07, G = 9.81;

/* the paper case; the prescribed swing has no base motion (a_b = 0), and of the beam only
 * lb and mb enter, as the bar of type = axial */
static bp_case swing_case(bp_model_type type, double phi_mx, double t_end)
{
    bp_case c = bp_test_paper_case(type, 0.0);
    c.swing_amplitude_rad = phi_mx;
    c.t_end_s = t_end;
    c.dt_s = 0.001;
    c.rtol = 1e-10;
    c.atol = 1e-15;
    return c;
}

static int run(const bp_case *c, bp_run_result *r)
{
    bp_model *m;
    char err[512];
    int rc = bp_model_create(c, &m, err, sizeof err);
    if (rc) {
        printf("  model: %s\n", err);
        return rc;
    }
    rc = bp_run(c, m, r, err, sizeof err);
    if (rc)
        printf("  run: %s\n", err);
    bp_model_free(m);
    return rc;
}

static double Fc_of(double phi_mx, double t)
{
    double w = sqrt(G / LC), cw = cos(w * t);
    return MP * LC * phi_mx * phi_mx * w * w * cw * cw;
}

/* Exact pivot tension on the grid t_k = k dt_out, k = 0..n-1 (method of steps). */
static void dalembert_pivot(double phi_mx, double ea, double rho, int n, double dt_out,
                            double *T)
{
    double c = sqrt(ea / (rho * AREA)), tau = LC / c;
    int K = 40000;                       /* grid points per 2 tau */
    double d = 2.0 * tau / K, t_end = (n - 1) * dt_out + tau;
    long N = (long)(t_end / d) + 3;
    double *h = calloc((size_t)N, sizeof(double)), *hp = calloc((size_t)N, sizeof(double));
    /* s_i = tau + i d; h(s_0) = 0 */
    double z = ea / c;
    for (long i = 0; i + 1 < N; ++i) {
        double s = tau + i * d;
        /* delayed terms: index i - K is s - 2 tau (zero before the start) */
        double Rd0 = i >= K ? MP * hp[i - K] - z * h[i - K] : 0.0;
        double Rd1 = i + 1 >= K ? MP * hp[i + 1 - K] - z * h[i + 1 - K] : 0.0;
        double f0 = (Rd0 - Fc_of(phi_mx, s - tau) - z * h[i]) / MP;
        hp[i] = f0;
        double hpred = h[i] + d * f0;
        double f1 = (Rd1 - Fc_of(phi_mx, s + d - tau) - z * hpred) / MP;
        h[i + 1] = h[i] + 0.5 * d * (f0 + f1);
        hp[i + 1] = (Rd1 - Fc_of(phi_mx, s + d - tau) - z * h[i + 1]) / MP;
    }
    for (int k = 0; k < n; ++k) {
        double t = k * dt_out;
        if (t <= tau) { T[k] = 0.0; continue; }
        double x = (t - tau) / d;
        long i = (long)x;
        double f = x - i;
        T[k] = -2.0 * ea / c * ((1 - f) * h[i] + f * h[i + 1]);
    }
    free(h);
    free(hp);
}

static double rel_err(const bp_table *t, int col, const double *ref, int n)
{
    double e = 0, s = 0;
    for (int k = 0; k < n && k < t->nrows; ++k) {
        e = fmax(e, fabs(bp_table_at(t, k, col) - ref[k]));
        s = fmax(s, fabs(ref[k]));
    }
    return e / s;
}

/* -------- 5. FE bar + cable + mass, exact in time -------- */
typedef struct { int n; double *K, *M; int tip_bar, mid_bar; } fe_axial;

static void fe_axial_build(fe_axial *fe, int nb, int nc, double EbAb, double mb, double lb)
{
    /* free nodes: bar 1..nb (node nb = junction), cable (support/fe_bar.h) */
    fe_bar_chain ch = {EbAb, mb, lb, EA, RHO * AREA, LC, MP, nb, nc};
    int nn = fe_bar_ndof(&ch);
    fe->n = nn;
    fe->K = malloc(sizeof(double) * nn * nn);
    fe->M = malloc(sizeof(double) * nn * nn);
    fe_bar_assemble_dense(&ch, fe->K, fe->M);
    fe->tip_bar = nb - 1;
    fe->mid_bar = nb / 2 - 1;      /* node at lb/2 (nb even) */
}

/* Bar force at lb (element nb, centred difference of the two bar elements around the
 * junction would mix media; use the last bar element's force, exact for the quasi-static
 * bar) and at lb/2 (mean of the two elements sharing the mid node), at times t. */
static int fe_axial_response(const fe_axial *fe, double EbAb, double lb, int nb, double phi_mx,
                             int nt, const double *t, double *Tb_tip, double *Tb_mid)
{
    int n = fe->n;
    double *K = malloc(sizeof(double) * n * n), *M = malloc(sizeof(double) * n * n);
    double *w2 = malloc(sizeof(double) * n);
    memcpy(K, fe->K, sizeof(double) * n * n);
    memcpy(M, fe->M, sizeof(double) * n * n);
    int info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'V', 'U', n, K, n, M, n, w2);
    if (info) return info;
    double w = sqrt(G / LC), A = MP * LC * phi_mx * phi_mx * w * w, h = lb / nb;
    for (int k = 0; k < nt; ++k) {
        double um1 = 0, u0 = 0, ump = 0, umm = 0;
        for (int j = 0; j < n; ++j) {
            double W2 = w2[j], W = sqrt(W2), phi_tip = K[(n - 1) + (size_t)n * j];
            /* q'' + W^2 q = phi_tip A (1 + cos 2wt)/2, q(0) = q'(0) = 0 */
            double F0 = 0.5 * A * phi_tip, F1 = 0.5 * A * phi_tip;
            double q = F0 / W2 * (1 - cos(W * t[k])) +
                       F1 / (W2 - 4 * w * w) * (cos(2 * w * t[k]) - cos(W * t[k]));
            const double *v = K + (size_t)n * j;
            um1 += q * v[fe->tip_bar];
            u0 += q * (fe->tip_bar >= 1 ? v[fe->tip_bar - 1] : 0.0);
            ump += q * v[fe->mid_bar + 1];
            umm += q * (fe->mid_bar >= 1 ? v[fe->mid_bar - 1] : 0.0);
        }
        Tb_tip[k] = EbAb * (um1 - u0) / h;
        Tb_mid[k] = EbAb * (ump - umm) / (2 * h);
    }
    free(K); free(M); free(w2);
    return 0;
}

int main(void)
{
    bp_check_begin("swingmodels");
    enum { NT = 2001 };
    static double Tex[NT];

    /* 1. cable vs d'Alembert */
    dalembert_pivot(1.0, EA, RHO, NT, 0.001, Tex);
    double prev = 0.0, e_mode[4] = {0};
    int nmodes[4] = {6, 12, 25, 50};
    for (int i = 0; i < 4; ++i) {
        bp_case c = swing_case(BP_MODEL_CABLE, 1.0, 2.0);
        c.cable_modes = nmodes[i];
        bp_run_result r;
        if (run(&c, &r)) { CHECK("cable run", 0); continue; }
        e_mode[i] = rel_err(&r.history, 4, Tex, NT);
        printf("  cable %2d modes: max|dTc_pivot - wave solution|/max = %.3e%s\n", nmodes[i],
               e_mode[i], i ? "" : "");
        if (i) printf("     ratio to %d modes: %.2f (rate n^-%.2f)\n", nmodes[i - 1],
                      prev / e_mode[i], log(prev / e_mode[i]) / log((double)nmodes[i] / nmodes[i - 1]));
        prev = e_mode[i];
        bp_run_result_free(&r);
    }
    CHECK_ABS("25 modes: pivot tension = wave solution (rel)", e_mode[2], 0.0, 2e-2);
    CHECK("pivot tension converges with modes (each doubling >= 1.8x)",
          e_mode[1] < e_mode[0] / 1.8 && e_mode[2] < e_mode[1] / 1.8 && e_mode[3] < e_mode[2] / 1.8);
    {
        bp_case c = swing_case(BP_MODEL_CABLE, 1.0, 2.0);
        c.paper_projection = 1;
        double ep[2];
        for (int i = 0; i < 2; ++i) {
            c.cable_modes = i ? 50 : 12;
            bp_run_result r;
            run(&c, &r);
            ep[i] = rel_err(&r.history, 4, Tex, NT);
            bp_run_result_free(&r);
        }
        printf("  printed projection: error %.3e (12 modes), %.3e (50 modes)\n", ep[0], ep[1]);
        CHECK("printed projection diverges as modes are added", ep[1] > 2.0 * ep[0] && ep[0] > 1.0);
    }

    /* 2. static part without the correction, at the mass: 1 - EA sum N~_j psi_j'(lc) */
    {
        bp_cable_params cp = {EA, RHO, AREA, LC, MP, 0};
        bp_cablemodes *m;
        bp_cablemodes_create(&cp, 400, &m);
        double s = 0, r25 = 0, r100 = 0, r400 = 0;
        for (int j = 0; j < 400; ++j) {
            s += EA * m->Nbj_over_Njj_m_N[j] * m->dpsi_tip_1_m[j];
            if (j == 24) r25 = 1 - s;
            if (j == 99) r100 = 1 - s;
        }
        r400 = 1 - s;
        printf("  without static correction, residual at the mass 1 - EA sum N~ psi'(lc): "
               "%.3e (25), %.3e (100), %.3e (400)\n", r25, r100, r400);
        CHECK("without static correction: residual ~ 1/n (> 1e-3 at 25 modes, 4x modes ~4x)",
              fabs(r25) > 1e-3 && fabs(r25 / r100) > 3.0 && fabs(r25 / r100) < 5.5 &&
              fabs(r100 / r400) > 3.0);
        bp_cablemodes_free(m);
    }

    /* 3. one-mode tension of a light cable = massless spring */
    {
        bp_case c = swing_case(BP_MODEL_CABLE, 1.0, 3.0);
        c.cable_density_kg_m3 = 1e-3;      /* cable mass 1e-6 of mp */
        c.cable_modes = 1;
        c.dt_s = 0.01;
        bp_run_result r;
        run(&c, &r);
        double K = EA / LC, Om2 = K / MP, w = sqrt(G / LC), A = MP * LC * w * w, err = 0, sc = 0;
        for (long k = 0; k < r.history.nrows; ++k) {
            double t = bp_table_at(&r.history, k, 0);
            double u = A / (2 * K) * (1 - cos(sqrt(Om2) * t)) +
                       A / 2 / (MP * (Om2 - 4 * w * w)) * (cos(2 * w * t) - cos(sqrt(Om2) * t));
            err = fmax(err, fabs(bp_table_at(&r.history, k, 5) - K * u));
            sc = fmax(sc, fabs(K * u));
        }
        CHECK_ABS("one-mode tension = massless spring (rel)", err / sc, 0.0, 1e-5);
        bp_run_result_free(&r);
    }

    /* 4. solver variants on a short window */
    {
        bp_case c = swing_case(BP_MODEL_CABLE, 1.0, 0.3);
        c.rtol = 1e-9;
        c.atol = 1e-14;
        bp_run_result ref, r;
        c.linear_solver = BP_LS_KLU;
        run(&c, &ref);
        struct { bp_method m; bp_linsolver l; const char *name; } v[] = {
            {BP_METHOD_BDF, BP_LS_DENSE, "bdf+dense vs bdf+klu"},
            {BP_METHOD_ADAMS, BP_LS_AUTO, "adams vs bdf+klu"}};
        for (int i = 0; i < 2; ++i) {
            c.method = v[i].m;
            c.linear_solver = v[i].l;
            run(&c, &r);
            double e = 0, s = 0;
            for (long k = 0; k < r.history.nrows; ++k) {
                e = fmax(e, fabs(bp_table_at(&r.history, k, 4) - bp_table_at(&ref.history, k, 4)));
                s = fmax(s, fabs(bp_table_at(&ref.history, k, 4)));
            }
            char what[80];
            snprintf(what, sizeof what, "%s: dTc_pivot (rel, rtol 1e-9)", v[i].name);
            CHECK_ABS(what, e / s, 0.0, 1e-5);
            bp_run_result_free(&r);
        }
        bp_run_result_free(&ref);
    }

    /* 5. bar + cable + mass against FE */
    {
        bp_case c = swing_case(BP_MODEL_AXIAL, 0.25, 1.0);
        c.axial_modes = 30;
        c.dt_s = 0.01;
        bp_run_result r;
        if (run(&c, &r) == 0) {
            double Ab = 0.7 / 7850.0, EbAb = 2.0e11 * Ab;
            fe_axial fe;
            int nb = 20, nc = 400;
            fe_axial_build(&fe, nb, nc, EbAb, 0.7, 5.0);
            int nt = (int)r.history.nrows;
            double *t = malloc(sizeof(double) * nt), *tip = malloc(sizeof(double) * nt),
                   *mid = malloc(sizeof(double) * nt);
            for (int k = 0; k < nt; ++k) t[k] = bp_table_at(&r.history, k, 0);
            CHECK("FE bar+cable+mass", fe_axial_response(&fe, EbAb, 5.0, nb, 0.25, nt, t, tip, mid) == 0);
            double e1 = rel_err(&r.history, 3, tip, nt), e2 = rel_err(&r.history, 4, mid, nt);
            printf("  axial vs FE (20 bar + 400 cable elements): T_b(lb) %.3e, T_b(lb/2) %.3e\n",
                   e1, e2);
            CHECK_ABS("T_b(lb) = FE (rel)", e1, 0.0, 2e-2);
            CHECK_ABS("T_b(lb/2) = FE (rel)", e2, 0.0, 2e-2);
            free(t); free(tip); free(mid);
            free(fe.K); free(fe.M);
            bp_run_result_free(&r);
        } else {
            CHECK("axial run", 0);
        }
    }
    return bp_check_end();
}
