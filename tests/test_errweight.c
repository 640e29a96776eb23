/* test_errweight.c - solver.error_norm = response (src/ode/errweight.h, docs/solvers.md
 * "The error norm") against independent answers.
 *
 * 1. The groups of hand-built layouts (linear, delayed, coupled rigid, coupled elastic):
 *    every state in a group of its own block and kind, displacement-like and velocity-like
 *    coordinates never together, the chain's nodes grouped by direction; layouts the rules
 *    do not cover are refused.
 * 2. The weights of a hand-built state: 1 / (rtol max(|y_i|, S_g) + atol) with the group
 *    maxima computed here from the layout; the maxima never fall (a smaller state keeps
 *    them), rise with a larger one, and reset to zero; a non-finite state fails.
 * 3. Through the solver layer (CVODE BDF and Adams, ERKStep): on y0' = -y0, y1' = -2 y1 from
 *    (1, 0.5) the weights after a re-init at t = 3 are those of the initial maxima (1, 0.5),
 *    not of the decayed state: re-initialisation keeps the running maxima; a new solver
 *    recycled for the next run starts them afresh.
 * 4. CVODE with error_norm = response on the synthetic record, and on a trapezoidal and an
 *    S-curve move, against the exact Nigam-Jennings path (solver.method = exact): the wL
 *    and yp errors below 20 rtol max|response| at three rtols, falling as rtol falls; ERK
 *    once on the record.
 * 5. The delayed and coupled models (their cable, axial, mass and chain groups): a response
 *    run at rtol 1e-10 agrees with a component run at rtol 1e-12 to 200 rtol max|response|
 *    (test_linear.c's bound; measured 60-100 rtol: the flexural group's maximum holds the
 *    base's rigid translation, larger than the pivot's elastic motion). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/case.h"
#include "models/model.h"
#include "ode/errweight.h"
#include "ode/layout.h"
#include "ode/solver.h"
#include "run/run.h"
#include "support/check.h"
#include "support/paper_case.h"
#include "support/tablediff.h"

/* --- 1. groups --------------------------------------------------------------------- */

/* The test's own reading of the layout: kind 0 displacement-like, 1 velocity-like, and
 * the physical family (block, and for nodes the direction). */
static void classify(const bp_layout *L, int i, int *kind, int *family)
{
    for (int b = 0; b < BP_BLK_COUNT; ++b) {
        int k = i - L->off[b];
        if (k < 0 || k >= L->len[b])
            continue;
        if (b == BP_BLK_MASS && L->len[b] == 2) {
            *kind = k;
            *family = 10;
        } else if (b == BP_BLK_MASS || b == BP_BLK_CHAIN) {
            *kind = (k % 4) >= 2;
            *family = 20 + (k % 2);          /* x or z, mass node and chain alike */
        } else {
            *kind = k % 2;
            *family = b;
        }
        return;
    }
    *kind = *family = -1;
}

static void check_groups(const char *what, int nf, int nc, int na, int nm, int nch,
                         int want_groups)
{
    bp_layout L;
    bp_layout_init(&L, nf, nc, na, nm, nch);
    int *g = malloc((size_t)L.n * sizeof(int)), ng = -1, ok = 1;
    if (!g || bp_errweight_groups(&L, g, &ng)) {
        CHECK(what, 0);
        free(g);
        return;
    }
    for (int i = 0; i < L.n; ++i)
        for (int j = 0; j < L.n; ++j) {
            int ki, fi, kj, fj;
            classify(&L, i, &ki, &fi);
            classify(&L, j, &kj, &fj);
            int same_kind = ki == kj && fi == fj;
            ok &= g[i] >= 0 && g[i] < ng && (g[i] == g[j]) == same_kind;
        }
    char msg[200];
    snprintf(msg, sizeof msg, "%s: %d groups, one per block and kind", what, ng);
    CHECK(msg, ok && ng == want_groups && ng <= BP_ERRW_MAX_GROUPS);
    free(g);
}

static void test_groups(void)
{
    check_groups("linear (10 flexural modes)", 10, 0, 0, 0, 0, 2);
    check_groups("delayed (flex 3, cable 2, axial 2)", 3, 2, 2, 0, 0, 6);
    check_groups("coupled rigid (flex 3, axial 2, theta)", 3, 0, 2, 2, 0, 6);
    check_groups("coupled elastic (flex 2, axial 1, 4 nodes)", 2, 0, 1, 4, 12, 8);
    check_groups("coupled spring (flex 4, 1 node)", 4, 0, 0, 4, 0, 6);
    bp_layout L;
    int g[16], ng;
    bp_layout_init(&L, 1, 0, 0, 3, 0);
    CHECK("a 3-state mass block is refused", bp_errweight_groups(&L, g, &ng) == -1);
    bp_layout_init(&L, 1, 0, 0, 4, 6);
    CHECK("a chain not of 4 states per node is refused", bp_errweight_groups(&L, g, &ng) == -1);
    bp_layout_init(&L, 1, 0, 0, 2, 4);
    CHECK("a chain beside a rigid-cable mass is refused", bp_errweight_groups(&L, g, &ng) == -1);
}

/* --- 2. weights -------------------------------------------------------------------- */

/* The weights expected from y and the group maxima S (by the test's classification). */
static double weights_error(const bp_layout *L, const double *S, const double *y,
                            const double *w, double rtol, double atol)
{
    double e = 0.0;
    for (int i = 0; i < L->n; ++i) {
        int k, f;
        classify(L, i, &k, &f);
        double want = 1.0 / (rtol * fmax(fabs(y[i]), S[2 * (f + 1) + k]) + atol);
        e = fmax(e, fabs(w[i] - want) / want);
    }
    return e;
}

/* Raise the test's maxima S (indexed 2 (family + 1) + kind) with y. */
static void raise(const bp_layout *L, double *S, const double *y)
{
    for (int i = 0; i < L->n; ++i) {
        int k, f;
        classify(L, i, &k, &f);
        S[2 * (f + 1) + k] = fmax(S[2 * (f + 1) + k], fabs(y[i]));
    }
}

static void test_eval(void)
{
    bp_layout L;
    bp_layout_init(&L, 3, 0, 2, 4, 4);           /* flex, axial, mass node, one chain node */
    const double rtol = 1e-4, atol = 1e-9;
    bp_errweight *w = NULL;
    if (bp_errweight_create(&L, rtol, atol, &w)) {
        CHECK("bp_errweight_create", 0);
        return;
    }
    double y[32], ewt[32], S[64] = {0};
    for (int i = 0; i < L.n; ++i)
        y[i] = (i % 3 - 1) * pow(10.0, -(double)(i % 7)) * (1.0 + 0.1 * i);
    raise(&L, S, y);
    int rc = bp_errweight_eval(w, y, ewt);
    CHECK_ABS("weights = 1/(rtol max(|y_i|, S_g) + atol), first state", rc ? 1.0 :
              weights_error(&L, S, y, ewt, rtol, atol), 0.0, 1e-14);
    double small[32];
    for (int i = 0; i < L.n; ++i)
        small[i] = 1e-3 * y[(i + 1) % L.n];
    rc = bp_errweight_eval(w, small, ewt);
    raise(&L, S, small);                         /* leaves S as it was */
    CHECK_ABS("a smaller state keeps the maxima", rc ? 1.0 :
              weights_error(&L, S, small, ewt, rtol, atol), 0.0, 1e-14);
    double big[32];
    for (int i = 0; i < L.n; ++i)
        big[i] = (i % 2 ? -5.0 : 3.0) * (1 + i);
    rc = bp_errweight_eval(w, big, ewt);
    raise(&L, S, big);
    CHECK_ABS("a larger state raises them", rc ? 1.0 :
              weights_error(&L, S, big, ewt, rtol, atol), 0.0, 1e-14);
    bp_errweight_reset(w);
    memset(S, 0, sizeof S);
    rc = bp_errweight_eval(w, small, ewt);
    raise(&L, S, small);
    CHECK_ABS("reset: the maxima start again from the state given", rc ? 1.0 :
              weights_error(&L, S, small, ewt, rtol, atol), 0.0, 1e-14);
    small[2] = NAN;
    CHECK("a non-finite state fails", bp_errweight_eval(w, small, ewt) == -1);
    bp_errweight_free(w);
    bp_errweight *none = NULL;
    CHECK("atol = 0 is refused", bp_errweight_create(&L, rtol, 0.0, &none) == -1 && !none);
}

/* --- 3. through the solver: re-init keeps the maxima --------------------------------- */

static int decay_rhs(double t, const double *y, double *ydot, void *user)
{
    (void)t; (void)user;
    ydot[0] = -y[0];
    ydot[1] = -2.0 * y[1];
    return 0;
}

static int decay_jac(double t, const double *y, double *slot_vals, void *user)
{
    (void)t; (void)y; (void)user;
    slot_vals[0] = -1.0;
    slot_vals[1] = -2.0;
    return 0;
}

/* After advancing to t = 3, re-initialising there and taking one step, the weights are
 * 1 / (rtol S_g + atol) with S = (1, 0.5), the initial state's. */
static void reinit_keeps(bp_method method, bp_solver_slot *slot)
{
    bp_layout L;
    bp_layout_init(&L, 1, 0, 0, 0, 0);
    bp_jacpattern p;
    bp_jacpattern_init(&p, 2);
    bp_jacpattern_add(&p, 0, 0);
    bp_jacpattern_add(&p, 1, 1);
    bp_jacpattern_finalize(&p);
    bp_ode ode = {.n = 2, .rhs = decay_rhs, .jac = decay_jac, .pattern = &p, .user = NULL};
    bp_solver_opts o = {.method = method, .erk_order = 8, .linear_solver = BP_LS_DENSE,
                        .rtol = 1e-6, .atol = 1e-12, .error_norm = BP_ERRNORM_RESPONSE,
                        .layout = &L, .max_steps = 100000};
    const double y0[2] = {1.0, 0.5};
    double y[2] = {0.0, 0.0}, w[2], t = 0.0;
    char err[512] = "", msg[800];
    bp_solver *s = NULL;
    for (int run = 0; run < 2; ++run) {    /* the second run recycles the first's solver */
        double e = 1.0;
        if (!bp_solver_acquire(slot, &ode, &o, 0.0, y0, &s, err, sizeof err) &&
            !bp_solver_set_stop(s, 10.0) &&
            !bp_solver_advance(s, 3.0, 0, &t, y, err, sizeof err) &&
            !bp_solver_reinit(s, t, y) && !bp_solver_set_stop(s, 10.0) &&
            !bp_solver_advance(s, 10.0, 1, &t, y, err, sizeof err) &&
            !bp_solver_error_weights(s, w))
            e = fmax(fabs(w[0] * (1e-6 * 1.0 + 1e-12) - 1.0),
                     fabs(w[1] * (1e-6 * 0.5 + 1e-12) - 1.0));
        snprintf(msg, sizeof msg, "%s, run %d: the weights after a re-init at t = 3 s keep the "
                 "maxima of t = 0 (y(3) = %.3g, %.3g)%s%.300s", bp_method_name(method), run + 1,
                 y[0], y[1], err[0] ? ": " : "", err);
        CHECK_ABS(msg, e, 0.0, 1e-13);
        bp_solver_release(slot, s, 1);
        s = NULL;
    }
    bp_jacpattern_free(&p);
}

static void test_reinit(void)
{
    bp_method m[3] = {BP_METHOD_BDF, BP_METHOD_ADAMS, BP_METHOD_ERK};
    for (int i = 0; i < 3; ++i) {
        bp_solver_slot slot = {0};
        reinit_keeps(m[i], &slot);
        bp_solver_slot_clear(&slot);
    }
}

/* --- 4. CVODE (and ERK) against the exact path -------------------------------------- */

static int run_case(bp_case *c, bp_run_result *r)
{
    bp_model *m = NULL;
    char err[1024] = "";
    int rc = bp_test_validate(c) ? -1 : bp_model_create(c, &m, err, sizeof err);
    if (!rc)
        rc = bp_run(c, m, r, err, sizeof err);
    if (rc)
        printf("  run failed (%d): %s\n", rc, err);
    bp_model_free(m);
    return rc ? -1 : 0;
}

/* The wL and yp errors of case c (method, rtol set) relative to the reference ref, in
 * units of rtol: the larger of the two; INFINITY when the run fails. */
static double error_in_rtol(bp_case c, const bp_run_result *ref, long *steps)
{
    bp_run_result r;
    if (run_case(&c, &r))
        return INFINITY;
    double e = fmax(bp_test_column_rel_diff(&r.history, &ref->history, "wL_m"),
                    bp_test_column_rel_diff(&r.history, &ref->history, "yp_m"));
    *steps = r.stats.steps;
    bp_run_result_free(&r);
    return e / c.rtol;
}

static void against_exact(const char *what, bp_case c)
{
    bp_case x = c;
    x.method = BP_METHOD_EXACT;
    bp_run_result ex;
    if (run_case(&x, &ex)) {
        CHECK(what, 0);
        return;
    }
    c.error_norm = BP_ERRNORM_RESPONSE;
    double prev_abs = INFINITY;
    int falls = 1;
    char msg[240];
    for (double rtol = 1e-7; rtol > 0.5e-9; rtol /= 10.0) {
        c.method = BP_METHOD_BDF;
        c.rtol = rtol;
        long steps = 0;
        double e = error_in_rtol(c, &ex, &steps);
        snprintf(msg, sizeof msg, "%s, bdf, error_norm = response, rtol %g: max |wL, yp - "
                 "exact| / max|.| = %.2f rtol (%ld steps) <= 20 rtol", what, rtol, e, steps);
        CHECK(msg, e <= 20.0);
        falls &= e * rtol < 0.5 * prev_abs;
        prev_abs = e * rtol;
    }
    snprintf(msg, sizeof msg, "%s: the error falls at least 2x per decade of rtol", what);
    CHECK(msg, falls);
    bp_run_result_free(&ex);
}

static bp_case record_case(void)
{
    static char path[400];
    const char *slash = strrchr(__FILE__, '/');
    snprintf(path, sizeof path, "%.*s/../cases/records/synthetic.at2",
             slash ? (int)(slash - __FILE__) : 1, slash ? __FILE__ : ".");
    bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    c.motion = BP_BASE_RECORD;
    snprintf(c.record_file, sizeof c.record_file, "%.399s", path);
    c.baseline = 2;
    c.damping_ratio = 0.02;
    c.t_end_s = 20.0;
    return c;
}

static bp_case move_case(double jerk)
{
    bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    c.motion = BP_BASE_MOVE;
    c.move_distance_m = 2.0;
    c.move_max_speed_m_s = 0.4;
    c.move_max_accel_m_s2 = 0.1;
    c.move_max_jerk_m_s3 = jerk;
    c.move_start_s = 1.0;
    c.damping_ratio = 0.01;
    c.t_end_s = 30.0;
    return c;
}

static void test_against_exact(void)
{
    against_exact("synthetic record (20 s)", record_case());
    against_exact("trapezoidal move", move_case(0.0));
    against_exact("S-curve move", move_case(0.05));
    /* ERK on the same weights */
    bp_case c = record_case(), x = c;
    x.method = BP_METHOD_EXACT;
    bp_run_result ex;
    long steps = 0;
    double e = INFINITY;
    c.method = BP_METHOD_ERK;
    c.error_norm = BP_ERRNORM_RESPONSE;
    if (!run_case(&x, &ex)) {
        e = error_in_rtol(c, &ex, &steps);
        bp_run_result_free(&ex);
    }
    char msg[200];
    snprintf(msg, sizeof msg, "synthetic record, erk, error_norm = response, rtol 1e-8: "
             "%.2f rtol (%ld steps) <= 20 rtol", e, steps);
    CHECK(msg, e <= 20.0);
}

/* --- 5. the other models' groups ---------------------------------------------------- */

static void response_vs_component(const char *what, bp_case c)
{
    c.rtol = 1e-12;
    c.atol = 1e-16;
    bp_run_result ref;
    if (run_case(&c, &ref)) {
        CHECK(what, 0);
        return;
    }
    c.rtol = 1e-10;
    c.atol = 1e-14;
    c.error_norm = BP_ERRNORM_RESPONSE;
    long steps = 0;
    double e = error_in_rtol(c, &ref, &steps);
    char msg[240];
    snprintf(msg, sizeof msg, "%s: response (rtol 1e-10) = component (rtol 1e-12) to %.1f "
             "rtol (%ld steps, <= 200 rtol)", what, e, steps);
    CHECK(msg, e <= 200.0);
    bp_run_result_free(&ref);
}

static void test_other_models(void)
{
    bp_case c = bp_test_paper_case(BP_MODEL_DELAYED, 0.01);
    c.t_end_s = 2.0;
    response_vs_component("delayed (flex, cable, axial groups)", c);
    c = bp_test_paper_case(BP_MODEL_COUPLED, 0.01);
    c.t_end_s = 2.0;
    response_vs_component("coupled rigid cable (theta, theta' groups)", c);
    c.cable_model = BP_CABLE_DISTRIBUTED;
    c.segments = 3;
    response_vs_component("coupled distributed cable (node groups)", c);
}

int main(void)
{
    bp_check_begin("errweight");
    test_groups();
    test_eval();
    test_reinit();
    test_against_exact();
    test_other_models();
    return bp_check_end();
}
