/* test_delayed.c - the delayed cable-coupling model (`type = delayed`) against independent
 * results.
 *
 * 1. The analytic Jacobian against central finite differences of the RHS (Dt = 0, where
 *    the pivot load couples every state, and Dt > 0).
 * 2. The load enters the beam as paper Eq. (32) says: the incremental tip response equals
 *    the Duhamel integral of the delayed pivot load over the beam-pendulum modes,
 *        dwL(t) = sum_j psi_j(lb)^2/(N_jj w_j) int_0^t sin w_j (t - s) dQ(s - Dt) ds,
 *    evaluated here by quadrature of the model's own dQ_N column (trapezoid on a 1 ms
 *    grid; measured agreement 2e-6, tolerance 1e-4).  Checked for Dt = 0 and Dt = 0.2 s (the shift matters).
 * 3. Scaling: dQ = dTc theta is cubic in the amplitude (dTc ~ Fc ~ a^2, theta ~ a), so
 *    dwL/wL ~ a^2: halving a_b divides it by 4 (to 5 %).
 * 4. A very stiff, light cable transmits the centrifugal force quasi-statically:
 *    dTc(0) -> Fc.
 * 5. Dt -> 0: the delayed run tends to the undelayed one linearly in Dt. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/case.h"
#include "models/model.h"
#include "run/run.h"
#include "support/check.h"
#include "support/paper_case.h"

enum { C_T, C_WL = 2, C_Q = 7, C_FC = 8, C_DTC = 9, C_DQ = 10, C_DWL = 11 };

/* paper Fig. 8: the paper case (support/paper_case.h) at a_b = 0.1 m, 0-10 s */
static bp_case fig8(double delay_s)
{
    bp_case c = bp_test_paper_case(BP_MODEL_DELAYED, 0.10);
    c.delay_s = delay_s;
    c.t_end_s = 10.0;
    c.dt_s = 0.001;
    c.rtol = 1e-9;
    c.atol = 1e-13;
    bp_test_validate(&c);
    return c;
}

static int run(const bp_case *c, bp_run_result *r)
{
    bp_model *m;
    char err[512];
    int rc = bp_model_create(c, &m, err, sizeof err);
    if (!rc) {
        rc = bp_run(c, m, r, err, sizeof err);
        bp_model_free(m);
    }
    if (rc)
        printf("  run failed: %s\n", err);
    return rc;
}

static double colmax(const bp_table *t, int col)
{
    double v, ts;
    bp_run_peak(t, col, &v, &ts);
    return v;
}

static void jacobian_check(double delay_s)
{
    bp_case c = fig8(delay_s);
    bp_model *m;
    char err[256];
    if (bp_model_create(&c, &m, err, sizeof err)) {
        CHECK("model", 0);
        return;
    }
    int n = m->layout.n;
    double *y = calloc((size_t)n, sizeof(double)), *f1 = calloc((size_t)n, sizeof(double)),
           *f2 = calloc((size_t)n, sizeof(double));
    double *slots = calloc((size_t)m->pattern.nslots, sizeof(double));
    double *J = calloc((size_t)n * n, sizeof(double));
    /* a generic state: moving pendulum, stretched cable */
    for (int i = 0; i < n; ++i)
        y[i] = 0.01 * sin(1.7 * i + 0.3) * (i < 2 * c.flex_modes ? 3.0 : 0.02);
    if (m->delay) {
        double z = 0.0, zd = 0.0;
        bp_history_push(m->delay->hist, 0.0, &z, &zd);
        bp_history_push(m->delay->hist, 2.0, &z, &zd);
    }
    double t = 1.0;
    m->ode.jac(t, y, slots, m);
    bp_jacpattern_to_dense(&m->pattern, slots, J, n);
    double worst = 0.0, scale = 0.0;
    for (int k = 0; k < n; ++k) {
        double h = 1e-6 * fmax(1e-3, fabs(y[k])), yk = y[k];
        y[k] = yk + h;
        m->ode.rhs(t, y, f1, m);
        y[k] = yk - h;
        m->ode.rhs(t, y, f2, m);
        y[k] = yk;
        for (int i = 0; i < n; ++i) {
            double fd = (f1[i] - f2[i]) / (2 * h);
            worst = fmax(worst, fabs(fd - J[i + (size_t)k * n]));
            scale = fmax(scale, fabs(fd));
        }
    }
    char what[80];
    snprintf(what, sizeof what, "Jacobian = finite differences (Dt = %g s, rel)", delay_s);
    CHECK_ABS(what, worst / scale, 0.0, 1e-6);
    free(y); free(f1); free(f2); free(slots); free(J);
    bp_model_free(m);
}

/* Eq. (32) by quadrature of the run's own dQ column */
static double duhamel_check(double delay_s)
{
    bp_case c = fig8(delay_s);
    bp_run_result r;
    if (run(&c, &r))
        return INFINITY;
    bp_model *m;
    char err[256];
    bp_model_create(&c, &m, err, sizeof err);
    const bp_flexmodes *fm = m->flex;
    long n = r.history.nrows;
    double dt = c.dt_s, worst = 0.0, scale = 0.0;
    long lag = lround(delay_s / dt);
    for (long k = 100; k < n; k += 97) {
        double t = bp_table_at(&r.history, k, C_T), dw = 0.0;
        for (int j = 0; j < fm->n; ++j) {
            double w = fm->omega_rad_s[j], g = fm->psi_tip[j] * fm->psi_tip[j] /
                                               (fm->Njj_kg[j] * w), s = 0.0;
            for (long i = 0; i <= k; ++i) {
                double P = i - lag >= 0 ? bp_table_at(&r.history, i - lag, C_DQ) : 0.0;
                double wt = (i == 0 || i == k) ? 0.5 : 1.0;
                s += wt * sin(w * (t - i * dt)) * P * dt;
            }
            dw += g * s;
        }
        worst = fmax(worst, fabs(dw - bp_table_at(&r.history, k, C_DWL)));
        scale = fmax(scale, fabs(bp_table_at(&r.history, k, C_DWL)));
    }
    bp_model_free(m);
    bp_run_result_free(&r);
    return worst / scale;
}

int main(void)
{
    bp_check_begin("delayed");

    jacobian_check(0.0);
    jacobian_check(0.05);

    {
        double e0 = duhamel_check(0.0), e1 = duhamel_check(0.2);
        CHECK_ABS("dwL = Duhamel of dQ(t) over the modes, Dt = 0 (rel)", e0, 0.0, 1e-4);
        CHECK_ABS("dwL = Duhamel of dQ(t - 0.2 s), Dt = 0.2 s (rel)", e1, 0.0, 1e-4);
    }

    {
        bp_case c = fig8(0.0);
        bp_run_result r1, r2;
        run(&c, &r1);
        c.amplitude_m = 0.05;
        run(&c, &r2);
        double q1 = colmax(&r1.history, C_DWL) / colmax(&r1.history, C_WL);
        double q2 = colmax(&r2.history, C_DWL) / colmax(&r2.history, C_WL);
        printf("  dwL/wL: %.4e (a_b = 0.10 m), %.4e (a_b = 0.05 m), ratio %.3f\n", q1, q2,
               q1 / q2);
        CHECK_REL("dwL/wL scales like a_b^2", q1 / q2, 4.0, 0.05);
        bp_run_result_free(&r1);
        bp_run_result_free(&r2);
    }

    {
        bp_case c = fig8(0.0);
        c.EA_N = 44.5e4;             /* omega_c1 ~ 1100 rad/s */
        c.cable_density_kg_m3 = 1.1; /* cable mass 5.6e-4 of mp */
        c.cable_modes = 5;
        bp_run_result r;
        run(&c, &r);
        double e = 0.0;
        for (long k = 0; k < r.history.nrows; ++k)
            e = fmax(e, fabs(bp_table_at(&r.history, k, C_DTC) - bp_table_at(&r.history, k, C_FC)));
        CHECK_ABS("stiff light cable: dTc(0) = Fc (rel to max Fc)", e / colmax(&r.history, C_FC),
                  0.0, 2e-3);
        bp_run_result_free(&r);
    }

    {
        bp_case c = fig8(0.0);
        bp_run_result r0, r1, r2;
        run(&c, &r0);
        c.delay_s = 0.02;
        run(&c, &r1);
        c.delay_s = 0.04;
        run(&c, &r2);
        double d1 = 0.0, d2 = 0.0;
        for (long k = 0; k < r0.history.nrows; ++k) {
            d1 = fmax(d1, fabs(bp_table_at(&r1.history, k, C_DWL) - bp_table_at(&r0.history, k, C_DWL)));
            d2 = fmax(d2, fabs(bp_table_at(&r2.history, k, C_DWL) - bp_table_at(&r0.history, k, C_DWL)));
        }
        printf("  |dwL(Dt) - dwL(0)|: %.3e (Dt = 0.02 s), %.3e (0.04 s), ratio %.2f\n", d1, d2,
               d2 / d1);
        CHECK("delay effect is first order in Dt (ratio 2 within 15 %)",
              d2 / d1 > 1.7 && d2 / d1 < 2.3);
        bp_run_result_free(&r0);
        bp_run_result_free(&r1);
        bp_run_result_free(&r2);
    }
    return bp_check_end();
}
