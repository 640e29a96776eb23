/* test_linear.c - the linear base-excited model on CVODE against exact solutions.
 *
 * 1. exact.c (the closed form of one damped modal oscillator under the damped-sine base)
 *    against a direct quadrature of its Duhamel integral, with and without damping,
 *    across the stop of the base at t_s.
 * 2. CVODE (bdf+dense, bdf+klu, adams) against that closed form for the paper case, with
 *    an error bound tied to rtol: max |wL - wL_exact| <= C rtol max|wL|, C = 200 (global
 *    error of an adaptive method is a modest multiple of the local tolerance over the
 *    ~25 periods of the first modes); tightening rtol 1000x must cut the error >= 30x.
 * 3. dense and KLU agree; the run stops exactly at t_s (base stop) and stays accurate.
 * 4. The initial states: comoving starts with wL' = f'(0) (rigid motion with the base),
 *    rest with wL' = 0. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "excite/base.h"
#include "io/case.h"
#include "exact/exact.h"
#include "models/model.h"
#include "run/run.h"
#include "support/check.h"
#include "support/paper_case.h"

/* Duhamel by composite Gauss-Legendre: q(t) = hom(t) + int_0^t h(t - s) F(s) ds, with
 * h the damped impulse response and F = c0 f + c1 f'. */
static double duhamel(const bp_base *b, double w, double z, double c0, double c1, double q0,
                      double v0, double t)
{
    static const double gx[5] = {-0.9061798459386640, -0.5384693101056831, 0.0,
                                 0.5384693101056831, 0.9061798459386640};
    static const double gw[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                 0.4786286704993665, 0.2369268850561891};
    double wd = w * sqrt(1 - z * z);
    double hom = exp(-z * w * t) * (q0 * cos(wd * t) + (v0 + z * w * q0) / wd * sin(wd * t));
    double tmax = fmin(t, b->duration_s);
    int np = 4000;
    double h = tmax / np, s = 0.0;
    for (int i = 0; i < np; ++i)
        for (int g = 0; g < 5; ++g) {
            double tau = h * (i + 0.5 * (1 + gx[g])), f, fd;
            bp_base_eval(b, tau, &f, &fd, NULL);
            double imp = exp(-z * w * (t - tau)) * sin(wd * (t - tau)) / wd;
            s += 0.5 * h * gw[g] * imp * (c0 * f + c1 * fd);
        }
    return hom + s;
}

static double max_err_col(const bp_table *a, const bp_table *b, int col, double *scale)
{
    double e = 0.0, m = 0.0;
    for (long i = 0; i < a->nrows; ++i) {
        e = fmax(e, fabs(bp_table_at(a, i, col) - bp_table_at(b, i, col)));
        m = fmax(m, fabs(bp_table_at(b, i, col)));
    }
    *scale = m;
    return e;
}

static int run_case(const bp_case *c, bp_run_result *r)
{
    bp_model *m;
    char err[512];
    if (bp_model_create(c, &m, err, sizeof err)) {
        printf("model: %s\n", err);
        return -1;
    }
    int rc = bp_run(c, m, r, err, sizeof err);
    if (rc)
        printf("run: %s\n", err);
    bp_model_free(m);
    return rc;
}

int main(void)
{
    bp_check_begin("linear");

    /* 1. closed form vs quadrature */
    {
        bp_base b = {0.01, 2 * M_PI * 0.4, 0.3, 7.3, NULL};
        double cases[][4] = {{1.14, 0.0, 1.3, 0.0}, {7.99, 0.02, 63.0, 0.3}, {1.56, 0.05, 2.4, 0.25}};
        for (int k = 0; k < 3; ++k) {
            bp_exact_osc o;
            double w = cases[k][0], z = cases[k][1], c0 = cases[k][2], c1 = cases[k][3];
            CHECK("exact init", bp_exact_init(&o, &b, w, z, c0, c1, 0.001, 0.02) == 0);
            double worst = 0.0, scale = 0.0;
            double ts[] = {0.37, 3.1, 7.29, 7.31, 12.0, 19.5};
            for (int i = 0; i < 6; ++i) {
                double q;
                bp_exact_eval(&o, ts[i], &q, NULL);
                double qd = duhamel(&b, w, z, c0, c1, 0.001, 0.02, ts[i]);
                worst = fmax(worst, fabs(q - qd));
                scale = fmax(scale, fabs(qd));
            }
            CHECK_ABS("closed form = Duhamel quadrature (rel)", worst / scale, 0.0, 1e-10);
            /* the velocity is the derivative of the displacement (central difference) */
            double q1, q2, v;
            bp_exact_eval(&o, 2.0 - 1e-5, &q1, NULL);
            bp_exact_eval(&o, 2.0 + 1e-5, &q2, NULL);
            bp_exact_eval(&o, 2.0, NULL, &v);
            CHECK_REL("closed-form velocity = dq/dt", v, (q2 - q1) / 2e-5, 1e-7);
        }
    }

    /* 2-3. CVODE vs the closed form on the paper case */
    bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    c.method = BP_METHOD_EXACT;
    bp_run_result ex;
    CHECK("exact run", run_case(&c, &ex) == 0);
    struct { bp_method m; bp_linsolver ls; const char *name; } variants[] = {
        {BP_METHOD_BDF, BP_LS_DENSE, "bdf+dense"},
        {BP_METHOD_BDF, BP_LS_KLU, "bdf+klu"},
        {BP_METHOD_ADAMS, BP_LS_AUTO, "adams"}};
    bp_run_result keep[2];
    for (int v = 0; v < 3; ++v) {
        double err_loose = 0.0;
        for (int k = 0; k < 2; ++k) {
            c.method = variants[v].m;
            c.linear_solver = variants[v].ls;
            c.rtol = k == 0 ? 1e-6 : 1e-9;
            c.atol = c.rtol * 1e-4;
            bp_run_result r;
            if (run_case(&c, &r)) {
                CHECK(variants[v].name, 0);
                continue;
            }
            double scale, e = max_err_col(&r.history, &ex.history, 2, &scale);
            char what[96];
            snprintf(what, sizeof what, "%s rtol %.0e: |wL err|/max|wL| <= 200 rtol",
                     variants[v].name, c.rtol);
            CHECK_ABS(what, e / scale / c.rtol, 0.0, 200.0);
            double s2, e2 = max_err_col(&r.history, &ex.history, 4, &s2);
            snprintf(what, sizeof what, "%s rtol %.0e: |yp err|/max|yp| <= 200 rtol",
                     variants[v].name, c.rtol);
            CHECK_ABS(what, e2 / s2 / c.rtol, 0.0, 200.0);
            if (k == 0) {
                err_loose = e;
            } else {
                printf("  %s: error ratio for rtol 1e-6 -> 1e-9: %.1f\n", variants[v].name,
                       err_loose / e);
                CHECK("tighter rtol, smaller error (>= 30x for 1000x)", err_loose / e >= 30.0);
            }
            if (v < 2 && k == 1)
                keep[v] = r;
            else
                bp_run_result_free(&r);
        }
    }
    {
        double scale, e = max_err_col(&keep[0].history, &keep[1].history, 2, &scale);
        CHECK_ABS("dense and klu agree (rel, rtol 1e-9)", e / scale, 0.0, 1e-7);
        bp_run_result_free(&keep[0]);
        bp_run_result_free(&keep[1]);
    }
    bp_run_result_free(&ex);

    /* base stop at t_s = 7.3 s and modal damping: the re-initialised integration against
     * the closed form, which continues b, b' through t_s and decays freely after */
    {
        bp_case d = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
        d.duration_s = 7.3;
        d.damping_ratio = 0.01;
        d.method = BP_METHOD_EXACT;
        bp_run_result e1, e2;
        CHECK("exact run (t_s)", run_case(&d, &e1) == 0);
        d.method = BP_METHOD_BDF;
        d.rtol = 1e-9;
        d.atol = 1e-13;
        CHECK("bdf run (t_s)", run_case(&d, &e2) == 0);
        double scale, e = max_err_col(&e2.history, &e1.history, 2, &scale);
        CHECK_ABS("t_s + damping: |wL err|/max|wL| <= 200 rtol", e / scale / d.rtol, 0.0, 200.0);
        CHECK("one re-init at t_s", e2.stats.reinits == 1);
        /* after t_s the base column is zero */
        CHECK_ABS("base stopped after t_s", bp_table_at(&e2.history, 800, 1), 0.0, 0.0);
        bp_run_result_free(&e1);
        bp_run_result_free(&e2);
    }

    /* the marching evaluation of the run loop's exact path (exact.h cursors) against the
     * direct closed form, over 20 s on the output grid and across a base stop */
    {
        bp_case d = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
        d.duration_s = 7.305;
        d.damping_ratio = 0.01;
        d.method = BP_METHOD_EXACT;
        bp_model *m;
        char err[256];
        bp_model_create(&d, &m, err, sizeof err);
        const bp_base base = {d.amplitude_m, 2 * M_PI * d.frequency_hz, d.decay_1_s, d.duration_s,
                              NULL};
        double *y = calloc((size_t)m->layout.n, sizeof(double)), worst = 0.0, scale = 0.0;
        for (int i = 0; i <= 2000; ++i) {
            double t = 0.01 * i;
            m->exact_state(m, t, y);
            for (int j = 0; j < m->flex->n; ++j) {
                double w = m->flex->omega_rad_s[j], nb = m->flex->Nbj_kg[j] / m->flex->Njj_kg[j];
                bp_exact_osc o;
                bp_exact_init(&o, &base, w, 0.01, nb * w * w, 2 * 0.01 * w * nb, 0.0,
                              nb * 0.01 * 2 * M_PI * 0.4);
                double q, v;
                bp_exact_eval(&o, t, &q, &v);
                worst = fmax(worst, fabs(q - y[2 * j]));
                scale = fmax(scale, fabs(q));
            }
        }
        CHECK_ABS("marching closed form = direct closed form (rel)", worst / scale, 0.0, 1e-11);
        free(y);
        bp_model_free(m);
    }

    /* 4. initial states */
    {
        bp_case d = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
        d.method = BP_METHOD_EXACT;
        bp_run_result r;
        run_case(&d, &r);
        double fd0 = 0.01 * 2 * M_PI * 0.4;
        CHECK_REL("comoving: wL'(0) = f'(0) (static completeness)", bp_table_at(&r.history, 0, 6),
                  fd0, 2e-2);
        CHECK_ABS("comoving: wL(0) = 0", bp_table_at(&r.history, 0, 2), 0.0, 1e-15);
        bp_run_result_free(&r);
        /* rest (Eq. 18): absolute modal velocities b_j'(0) = 0, so the reconstructed tip
         * velocity is f'(0)(1 - sum_j (N_bj/N_jj) psi_j(lb)): zero up to the truncation
         * of the static expansion, which the model must report as it is */
        d.initial_state = BP_INIT_REST;
        bp_model *m;
        char err[256];
        bp_model_create(&d, &m, err, sizeof err);
        double resid = 1.0;
        for (int j = 0; j < m->flex->n; ++j)
            resid -= m->flex->Nbj_kg[j] / m->flex->Njj_kg[j] * m->flex->psi_tip[j];
        bp_run(&d, m, &r, err, sizeof err);
        CHECK_REL("rest: wL'(0) = f'(0)(1 - sum Nbj/Njj psi_j(lb))",
                  bp_table_at(&r.history, 0, 6), fd0 * resid, 1e-12);
        CHECK("rest: that residual is a truncation effect (< 10%)", fabs(resid) < 0.1);
        bp_run_result_free(&r);
        bp_model_free(m);
    }
    return bp_check_end();
}
