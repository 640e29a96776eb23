/* test_motion.c - general base motion (docs/base-motion.md) against independent answers.
 *
 * 1. Move profiles: the trapezoid and the S-curve end at rest at the distance, within
 *    their limits, and last the textbook time D/V + V/A (+ A/J); short moves are
 *    triangular with peak speed sqrt(D A).
 * 2. A record made by sampling the paper's damped sine (its velocity, linear between
 *    samples; its displacement, the not-a-knot spline) reproduces the sine case's closed
 *    form (exact.c): the Nigam-Jennings path (pwexact.c) converges like dt^2 (velocity;
 *    dt^3 for the displacement's spline).  (An acceleration record starts the base from
 *    rest, so it cannot carry the sine's f'(0) = a_b omega_b.)
 * 3. CVODE against the exact path, for the synthetic record and for both moves, with the
 *    bound of test_linear.c (200 rtol max|wL|); and stopping at every sample against only
 *    at the kinks of f' (the measurement of docs/base-motion.md §2.2).
 * 4. A rigid move of a stiff beam leaves the base and the beam's tip displaced by D and
 *    the pendulum swinging with the closed-form residual amplitude of a pendulum under
 *    the profile's acceleration,
 *    R = (4A/w^2) |sin(w T1/2) sin(w D/(2V))| |sinc(w tj/2)|, T1 = V/A, tj = A/J.
 * 5. The delayed and coupled models run the same move: small-amplitude limits of the
 *    linear model's closed form. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "excite/base.h"
#include "io/case.h"
#include "models/model.h"
#include "excite/motion.h"
#include "run/run.h"
#include "support/check.h"
#include "support/paper_case.h"
#include "support/tablediff.h"

/* Run case c; returns 0 with the history in r, or -1 (printed). */
static int run_case(const bp_case *c, bp_run_result *r, int every_sample, long *steps)
{
    bp_model *m = NULL;
    char err[1024] = "";
    int rc = bp_model_create(c, &m, err, sizeof err);
    if (!rc && every_sample && m->motion) {   /* stop at every knot, not only at kinks */
        free(m->breaks_s);
        rc = bp_motion_breaks(m->motion, c->t_end_s, 0, &m->breaks_s, &m->n_breaks);
    }
    if (!rc)
        rc = bp_run(c, m, r, err, sizeof err);
    if (rc)
        printf("  run failed (%d): %s\n", rc, err);
    if (steps)
        *steps = r->stats.steps;
    bp_model_free(m);
    return rc ? -1 : 0;
}

static void test_moves(void)
{
    double D = 2.0, V = 0.5, A = 0.25, J = 0.5;
    for (int s = 0; s < 2; ++s) {
        bp_motion *m = NULL;
        CHECK("move created", bp_motion_move(D, V, A, s ? J : 0.0, 1.0, &m) == 0);
        if (!m) continue;
        double want_T = D / V + V / A + (s ? A / J : 0.0), f, v, a;
        CHECK_REL(s ? "S-curve duration D/V + V/A + A/J" : "trapezoid duration D/V + V/A",
                  m->end_s - 1.0, want_T, 1e-13);
        bp_motion_eval(m, m->end_s + 3.0, &f, &v, &a);
        CHECK_ABS("at rest at D after the move", f - D, 0.0, 1e-14);
        CHECK_ABS("speed 0 after the move", v, 0.0, 0.0);
        /* the profile's integral by the midpoint rule agrees with f (integration) */
        int n = 200000;
        double h = (m->end_s + 1.0) / n, vi = 0.0, fi = 0.0, pk_v = 0.0, pk_a = 0.0;
        for (int i = 0; i < n; ++i) {
            double am, vm;
            bp_motion_eval(m, (i + 0.5) * h, NULL, &vm, &am);
            fi += vm * h;
            vi += am * h;
            pk_v = fmax(pk_v, fabs(vm));
            pk_a = fmax(pk_a, fabs(am));
        }
        CHECK_ABS("int f'' dt = f'(end) = 0", vi, 0.0, 1e-9);
        CHECK_ABS("int f' dt = D", fi - D, 0.0, 1e-8);
        CHECK("peak speed <= V", pk_v <= V * (1 + 1e-12) && m->peak_v_m_s <= V * (1 + 1e-12));
        CHECK("peak acceleration <= A", pk_a <= A * (1 + 1e-12));
        bp_motion_free(m);
    }
    bp_motion *m = NULL;
    bp_motion_move(0.1, V, A, 0.0, 0.0, &m);          /* too short for V: a triangle */
    if (m) {
        CHECK_REL("short move: peak speed sqrt(D A)", m->peak_v_m_s, sqrt(0.1 * A), 1e-13);
        bp_motion_free(m);
    }
    CHECK("a zero speed limit is refused", bp_motion_move(1, 0, 1, 0, 0, &m) == 2);
}

/* A sampled record of the paper's damped sine (the case's sine), written as CSV. */
static int write_sine_record(const char *path, const bp_case *c, double dt, int quantity)
{
    FILE *fp = fopen(path, "w");
    if (!fp)
        return -1;
    bp_base b = {c->amplitude_m, 2 * M_PI * c->frequency_hz, c->decay_1_s, INFINITY, NULL};
    fprintf(fp, "time_s,value\n");
    long n = lround(c->t_end_s / dt);
    for (long i = 0; i <= n; ++i) {
        double f, fd;
        bp_base_eval(&b, i * dt, &f, &fd, NULL);
        fprintf(fp, "%.17g,%.17g\n", i * dt, quantity == 1 ? fd : f);
    }
    return fclose(fp);
}

static bp_case record_case(const char *file, int quantity)
{
    bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    c.t_end_s = 10.0;
    c.motion = BP_BASE_RECORD;
    snprintf(c.record_file, sizeof c.record_file, "%s", file);
    c.record_quantity = quantity;
    c.method = BP_METHOD_EXACT;
    return c;
}

static void test_sampled_sine(void)
{
    bp_case sine = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    sine.t_end_s = 10.0;
    sine.method = BP_METHOD_EXACT;
    bp_run_result ref;
    if (bp_test_validate(&sine) || run_case(&sine, &ref, 0, NULL)) {
        CHECK("sine reference", 0);
        return;
    }
    char path[64];
    snprintf(path, sizeof path, "/tmp/bpsim-test-motion-%d.csv", (int)getpid());
    static const char *const qname[3] = {"", "velocity", "displacement"};
    for (int q = 1; q <= 2; ++q) {
        double e[3], dts[3] = {0.02, 0.01, 0.005}, scale = 1.0;
        for (int k = 0; k < 3; ++k) {
            bp_case c = record_case(path, q);
            bp_run_result r;
            e[k] = INFINITY;
            if (write_sine_record(path, &sine, dts[k], q) || bp_test_validate(&c) ||
                run_case(&c, &r, 0, NULL))
                continue;
            e[k] = bp_test_column_diff(&r.history, &ref.history, "wL_m", &scale);
            bp_run_result_free(&r);
        }
        printf("  sampled-sine %s record: max |wL - wL_sine| = %.3e, %.3e, %.3e m at dt = "
               "0.02, 0.01, 0.005 s (max |wL| %.4f m); ratios %.2f, %.2f\n", qname[q], e[0],
               e[1], e[2], scale, e[0] / e[1], e[1] / e[2]);
        char what[128];
        /* velocity linear between samples: dt^2 exactly; the not-a-knot spline of the
         * displacement: at least dt^2 (dt^3 measured) */
        double hi = q == 1 ? 4.4 : 9.0;
        snprintf(what, sizeof what, "%s record: error ratio per halving of dt %s", qname[q],
                 q == 1 ? "~ 4 (dt^2)" : ">= 4 (dt^2 or better)");
        CHECK(what, e[0] / e[1] > 3.6 && e[0] / e[1] < hi && e[1] / e[2] > 3.6 &&
                    e[1] / e[2] < hi);
        snprintf(what, sizeof what, "%s record at dt = 0.005 s within 1e-4 of max |wL|", qname[q]);
        CHECK(what, e[2] < 1e-4 * scale);
    }
    unlink(path);
    bp_run_result_free(&ref);
}

/* The synthetic record shipped with the cases (scripts/synthetic-record.py). */
static const char *synthetic_record(void)
{
    static char path[400];
    const char *slash = strrchr(__FILE__, '/');
    snprintf(path, sizeof path, "%.*s/../cases/records/synthetic.at2",
             slash ? (int)(slash - __FILE__) : 1, slash ? __FILE__ : ".");
    return path;
}

static void cvode_vs_exact(const char *what, bp_case c, int every_sample_too)
{
    bp_case x = c;
    x.method = BP_METHOD_EXACT;
    bp_run_result ex, r;
    if (bp_test_validate(&x) || run_case(&x, &ex, 0, NULL)) {
        CHECK(what, 0);
        return;
    }
    for (int every = 0; every <= every_sample_too; ++every) {
        long steps = 0;
        c.method = BP_METHOD_BDF;
        if (bp_test_validate(&c) || run_case(&c, &r, every, &steps)) {
            CHECK(what, 0);
            continue;
        }
        double s, e = bp_test_column_diff(&r.history, &ex.history, "wL_m", &s), s2;
        double e2 = bp_test_column_diff(&r.history, &ex.history, "yp_m", &s2);
        printf("  %s, bdf rtol %g, stops %s: max |wL - exact| = %.3e m (%.2f rtol max|wL|), "
               "|yp - exact| %.3e m, %ld steps\n", what, c.rtol, every ? "at every sample" :
               "at kinks only", e, e / (c.rtol * s), e2, steps);
        char msg[200];
        snprintf(msg, sizeof msg, "%s: CVODE (stops %s) = exact to 200 rtol max|wL|", what,
                 every ? "at every sample" : "at kinks");
        CHECK(msg, e <= 200 * c.rtol * s && e2 <= 200 * c.rtol * s2);
        bp_run_result_free(&r);
    }
    bp_run_result_free(&ex);
}

static bp_case move_case(double jerk)
{
    bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    c.motion = BP_BASE_MOVE;
    c.move_distance_m = 2.0;
    c.move_max_speed_m_s = 0.5;
    c.move_max_accel_m_s2 = 0.25;
    c.move_max_jerk_m_s3 = jerk;
    c.move_start_s = 1.0;
    c.t_end_s = 20.0;
    return c;
}

static void test_cvode_vs_exact(void)
{
    bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    c.motion = BP_BASE_RECORD;
    snprintf(c.record_file, sizeof c.record_file, "%.400s", synthetic_record());
    c.baseline = 2;
    c.damping_ratio = 0.02;
    c.t_end_s = 20.0;
    c.rtol = 1e-9;
    cvode_vs_exact("synthetic record (20 s)", c, 1);
    c = move_case(0.0);
    c.rtol = 1e-9;
    cvode_vs_exact("trapezoidal move", c, 0);
    c = move_case(0.5);
    c.rtol = 1e-9;
    cvode_vs_exact("S-curve move", c, 0);
}

/* 4: the residual swing of a pendulum carried by a rigid support. */
static void test_residual_swing(void)
{
    for (int s = 0; s < 2; ++s) {
        double J = s ? 0.5 : 0.0;
        bp_case c = move_case(J);
        c.EI_Nm2 = 57.4e6;          /* the beam a million times stiffer: rigid */
        c.damping_ratio = 0.0;
        c.flex_modes = 4;
        c.dt_s = 0.001;
        c.t_end_s = 25.0;
        for (int m = 0; m < 2; ++m) {
            c.method = m ? BP_METHOD_BDF : BP_METHOD_EXACT;
            c.rtol = 1e-10;
            bp_run_result r;
            if (bp_test_validate(&c) || run_case(&c, &r, 0, NULL)) {
                CHECK("residual swing run", 0);
                continue;
            }
            double w = sqrt(c.g_m_s2 / c.cable_length_m), A = c.move_max_accel_m_s2;
            double V = c.move_max_speed_m_s, D = c.move_distance_m;
            double x = w * A / (2.0 * (J > 0 ? J : INFINITY));
            double sinc = x > 0 ? sin(x) / x : 1.0;
            double R = 4 * A / (w * w) * fabs(sin(w * V / (2 * A)) * sin(w * D / (2 * V))) *
                       fabs(sinc);
            double t_end_move = 1.0 + D / V + V / A + (J > 0 ? A / J : 0.0), pk = 0.0;
            int cb = bp_table_col(&r.history, "base_m"), cy = bp_table_col(&r.history, "yp_m");
            for (long i = 0; i < r.history.nrows; ++i)
                if (bp_table_at(&r.history, i, 0) >= t_end_move)
                    pk = fmax(pk, fabs(bp_table_at(&r.history, i, cy) -
                                       bp_table_at(&r.history, i, cb)));
            /* the support ends displaced by D and the stiff beam's tip with it, up to the
             * undamped ringing of its modes: each jump A of f'' leaves mode j ringing at
             * about |N~_j psi_j(lb)| A / w_j^2, the first cantilever mode dominant
             * (w_1 = 1.8751^2 sqrt(EI / (m lb^4)), tip participation ~1.57), so the
             * tip stays within 10 A / w_1^2 of D (1.5e-6 m here) */
            long last = r.history.nrows - 1;
            int cw = bp_table_col(&r.history, "wL_m");
            double w1 = 1.8751 * 1.8751 * sqrt(c.EI_Nm2 / (c.mass_per_length_kg_m *
                                                             pow(c.length_m, 4)));
            CHECK_ABS("rigid move: the base ends displaced by D",
                      bp_table_at(&r.history, last, cb) - D, 0.0, 1e-12 * fabs(D));
            CHECK_ABS("rigid move: the beam's tip ends within 10 A/w1^2 of D",
                      bp_table_at(&r.history, last, cw) - D, 0.0, 10 * A / (w1 * w1));
            printf("  rigid %s move (%s): residual |yp - f| = %.9f m, closed form %.9f m\n",
                   s ? "S-curve" : "trapezoidal", m ? "bdf" : "exact", pk, R);
            CHECK_REL(s ? "S-curve: residual swing = closed form"
                        : "trapezoid: residual swing = closed form", pk, R, 2e-5);
            bp_run_result_free(&r);
        }
    }
}

/* 5: the delayed and coupled models under the same small move. */
static void test_other_models(void)
{
    bp_case lin = move_case(0.5);
    lin.move_distance_m = 0.05;
    lin.t_end_s = 12.0;
    lin.method = BP_METHOD_EXACT;
    bp_run_result rl;
    if (bp_test_validate(&lin) || run_case(&lin, &rl, 0, NULL)) {
        CHECK("linear reference", 0);
        return;
    }
    for (int k = 0; k < 2; ++k) {
        bp_case c = lin;
        c.type = k ? BP_MODEL_COUPLED : BP_MODEL_DELAYED;
        c.method = BP_METHOD_BDF;
        c.cable_model = BP_CABLE_RIGID;
        c.cable_modes = 5;
        c.EA_N = 44.5;
        c.cable_density_kg_m3 = 1100;
        bp_run_result r;
        if (bp_test_validate(&c) || run_case(&c, &r, 0, NULL)) {
            CHECK(k ? "coupled move run" : "delayed move run", 0);
            continue;
        }
        double s, e = bp_test_column_diff(&r.history, &rl.history, "wL_rel_m", &s);
        double eb = bp_test_column_diff(&r.history, &rl.history, "base_acc_m_s2", NULL);
        printf("  %s model, 5 cm S-curve move: max |wL_rel - linear| = %.3e of max %.4e m\n",
               k ? "coupled" : "delayed", e, s);
        CHECK(k ? "coupled: small move = linear closed form to 2 %"
                : "delayed: small move = linear closed form to 2 %", e < 0.02 * s);
        CHECK("base_acc_m_s2 column = the profile", eb == 0.0);
        bp_run_result_free(&r);
    }
    bp_run_result_free(&rl);
}

int main(void)
{
    bp_check_begin("motion");
    test_moves();
    test_sampled_sine();
    test_cvode_vs_exact();
    test_residual_swing();
    test_other_models();
    return bp_check_end();
}
