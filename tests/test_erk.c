/* test_erk.c - the explicit Runge-Kutta step type (solver.method = erk, solver_erk.c) and
 * solver.method = auto (methodpick.c), docs/solvers.md.
 *
 * 1. The linear paper case on ERK (order 8) against the exact closed form of every modal
 *    equation (solver.method = exact): every column within 1e-8 of its peak at rtol 1e-10;
 *    orders 6 and 4 converge too.
 * 2. The statistics: RHS evaluations per step as the table says (13: 12 new stages and
 *    the derivative at the new point), re-inits at the base stop accumulated like CVODE's.
 * 3. A solver failure names the ERKStep flag, the time reached and the key to change.
 * 4. The delayed model (Fig. 8 case, 2 s) on ERK against the same model on BDF at tight
 *    tolerances (closer than BDF at a looser one) (the DDE oracles are in test_history.c, the coupled model's energy
 *    balance on ERK in test_coupled.c).
 * 5. The highest frequency from the Jacobian (power iteration on J^2) against the modal
 *    frequencies; the stability limit on the imaginary axis of each pair.
 * 6. auto: the run equals the explicit run of the method the rule chose, and a damped
 *    many-mode case (damping ratio 0.2, the stiff case: bdf 2.7x faster) goes to bdf.
 * 7. A recycled ERK solver (sweep workers) gives the same rows as a new one.
 * 8. The auto rule (bp_method_choose) on synthetic inputs whose answer follows from its
 *    tables by hand: erk, bdf, stiff, auto's own pair 4 or 8, the step cap.
 * 9. The excitation behind the rule's w_max factor: the free oscillation of the linear
 *    40-mode case's top modes, a share of their velocity falling as 1 / w. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/case.h"
#include "ode/erktable.h"
#include "ode/methodpick.h"
#include "models/model.h"
#include "run/run.h"
#include "support/check.h"
#include "support/paper_case.h"

static int run_case(const bp_case *c, bp_run_result *r, char *err, size_t errlen)
{
    bp_model *m;
    if (bp_model_create(c, &m, err, errlen)) {
        printf("model: %s\n", err);
        return -1;
    }
    int rc = bp_run(c, m, r, err, errlen);
    bp_model_free(m);
    return rc;
}

/* max over the columns of max_i |a - b| / max_i |b| (columns whose peak is 0 skipped) */
static double worst_rel(const bp_table *a, const bp_table *b, int *col)
{
    double w = 0.0;
    for (int k = 1; k < b->ncols; ++k) {
        double e = 0.0, s = 0.0;
        for (long i = 0; i < a->nrows && i < b->nrows; ++i) {
            e = fmax(e, fabs(bp_table_at(a, i, k) - bp_table_at(b, i, k)));
            s = fmax(s, fabs(bp_table_at(b, i, k)));
        }
        if (s > 0 && e / s > w) {
            w = e / s;
            if (col) *col = k;
        }
    }
    return a->nrows == b->nrows ? w : INFINITY;
}

static void test_linear_exact(void)
{
    printf("1. linear paper case on erk against the exact closed form\n");
    char err[512];
    bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    c.method = BP_METHOD_EXACT;
    bp_run_result ex;
    if (run_case(&c, &ex, err, sizeof err)) {
        CHECK("exact run", 0);
        return;
    }
    c.method = BP_METHOD_ERK;
    c.atol = 1e-14;
    int orders[3] = {8, 6, 4};
    for (int o = 0; o < 3; ++o) {
        double e[2] = {INFINITY, INFINITY};
        for (int k = 0; k < 2; ++k) {
            c.erk_order = orders[o];
            c.rtol = k ? 1e-10 : 1e-7;
            bp_run_result r;
            int col = 0;
            if (run_case(&c, &r, err, sizeof err) == 0) {
                e[k] = worst_rel(&r.history, &ex.history, &col);
                printf("     order %d rtol %.0e: worst column %s, |err| / peak %.2e, %ld steps, "
                       "%ld RHS\n", orders[o], c.rtol, r.history.names[col], e[k],
                       r.stats.steps, r.stats.rhs_evals);
            } else {
                printf("     run: %s\n", err);
            }
            bp_run_result_free(&r);
        }
        char what[128];
        if (orders[o] == 8) {
            CHECK_ABS("order 8, rtol 1e-10: every column within 1e-8 of its peak", e[1], 0.0,
                      1e-8);
            CHECK_ABS("order 8, rtol 1e-7: every column within 1e-5 of its peak", e[0], 0.0,
                      1e-5);
        }
        snprintf(what, sizeof what, "order %d: rtol 1e-7 -> 1e-10 cuts the error >= 10x",
                 orders[o]);
        CHECK(what, e[1] * 10.0 <= e[0]);
    }
    bp_run_result_free(&ex);
}

static void test_stats_and_failure(void)
{
    printf("2./3. statistics, re-init at the base stop, failure message\n");
    char err[512];
    bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    c.method = BP_METHOD_ERK;
    c.t_end_s = 4.0;
    c.duration_s = 1.25;            /* base stop: one breakpoint */
    bp_test_validate(&c);
    bp_run_result r;
    int rc = run_case(&c, &r, err, sizeof err);
    CHECK("erk run with a base stop", rc == 0);
    if (rc == 0) {
        double per = (double)r.stats.rhs_evals / (double)(r.stats.steps + r.stats.err_test_fails);
        printf("     %ld steps, %ld RHS, %ld error-test failures, %ld re-inits: %.2f RHS per "
               "attempt\n", r.stats.steps, r.stats.rhs_evals, r.stats.err_test_fails,
               r.stats.reinits, per);
        CHECK("one re-init (the base stop), statistics accumulated across it",
              r.stats.reinits == 1 && r.stats.steps > 100);
        /* Prince-Dormand 8(7): 12 new stages per attempt and the derivative at the new point
         * (the next step's first stage and the dense output's end slope, erktable.c
         * force_end_slope; ARKODE 6.4 alone reused the last stage's: 12); plus one
         * evaluation per (re)start */
        CHECK_ABS("RHS evaluations per attempt = 13 (+ restarts)", per, 13.0, 0.2);
        CHECK("no linear solver", !strcmp(r.stats.linear_solver, "none"));
        bp_run_result_free(&r);
    }
    c.max_steps = 3;
    rc = run_case(&c, &r, err, sizeof err);
    printf("     max_steps = 3: %s\n", err);
    CHECK("max_steps exhausted: exit status 3", rc == 3);
    CHECK("the message names the flag, the time reached and the key",
          strstr(err, "ERKStep failed with ARK_TOO_MUCH_WORK at t = ") &&
          strstr(err, "solver.max_steps") && strstr(err, "solver.method = bdf"));
    bp_run_result_free(&r);
}

static void test_delayed(void)
{
    printf("4. delayed model (Fig. 8 case, 2 s, delay 1 ms) on erk against bdf\n");
    char err[512];
    bp_case c = bp_test_paper_case(BP_MODEL_DELAYED, 0.10);
    c.delay_s = 1e-3;
    c.t_end_s = 2.0;
    c.atol = 1e-15;
    bp_test_validate(&c);
    /* bdf at 1e-12 is the reference; bdf's own error there is ~2e-6 of the peak of the
     * small difference columns (dwL_m: 1e-11 vs 1e-12), erk's (1e-9 vs 1e-11) 2e-9 */
    struct { bp_method m; double rtol; } v[3] = {
        {BP_METHOD_BDF, 1e-12}, {BP_METHOD_ERK, 1e-10}, {BP_METHOD_BDF, 1e-9}};
    bp_run_result r[3];
    int ok = 1;
    for (int k = 0; k < 3 && ok; ++k) {
        c.method = v[k].m;
        c.rtol = v[k].rtol;
        ok = run_case(&c, &r[k], err, sizeof err) == 0;
    }
    CHECK("three runs", ok);
    if (!ok)
        return;
    int col = 0;
    double e = worst_rel(&r[1].history, &r[0].history, &col);
    double eb = worst_rel(&r[2].history, &r[0].history, NULL);
    printf("     erk rtol 1e-10 vs bdf 1e-12: worst column %s, |diff| / peak %.2e (%ld vs %ld "
           "steps); bdf 1e-9 vs 1e-12: %.2e\n", r[1].history.names[col], e, r[1].stats.steps,
           r[0].stats.steps, eb);
    CHECK_ABS("erk = bdf within 1e-5 of every column's peak", e, 0.0, 1e-5);
    CHECK("erk at 1e-10 is closer to the reference than bdf at 1e-9, by >= 3x", 3.0 * e < eb);
    CHECK("erk: step capped at the delay (>= 2000 steps in 2 s)", r[1].stats.steps >= 2000);
    for (int k = 0; k < 3; ++k)
        bp_run_result_free(&r[k]);
}

static void test_frequency_and_stability(void)
{
    printf("5. highest frequency from the Jacobian, stability limits\n");
    char err[512];
    bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    bp_model *m;
    if (bp_model_create(&c, &m, err, sizeof err)) {
        CHECK("model", 0);
        return;
    }
    double w = 0.0;
    CHECK("power iteration", bp_model_omega_max(m, 0.0, m->y0, &w) == 0);
    double wtop = m->flex->omega_rad_s[m->flex->n - 1];
    printf("     %.6g rad/s from J, top modal frequency %.6g rad/s\n", w, wtop);
    CHECK_REL("w_max(J) = the highest modal frequency", w, wtop, 1e-4);
    bp_model_free(m);
    double beta[3];
    int stages[3], orders[3] = {4, 6, 8};
    for (int k = 0; k < 3; ++k) {
        CHECK("stability limit computed",
              bp_erk_pair_limit(orders[k], BP_ERK8_PRINCE_DORMAND, &beta[k], &stages[k]) == 0);
        printf("     order %d: %d stages, |R(i y)| <= 1 up to y = %.3f\n", orders[k], stages[k],
               beta[k]);
    }
    /* any explicit s-stage method: |R(iy)| grows like |y|^s / s!-ish, so beta is finite,
     * and an order >= 4 method is stable on a stretch of the imaginary axis
     * (R = e^z + O(z^5): |R(iy)| = 1 - c y^6 + ...); every pair here has 0 < beta < s */
    CHECK("0 < beta < stages for every pair", beta[0] > 0 && beta[0] < stages[0] &&
          beta[1] > 0 && beta[1] < stages[1] && beta[2] > 0 && beta[2] < stages[2]);
    CHECK("stage counts 5, 8, 13", stages[0] == 5 && stages[1] == 8 && stages[2] == 13);
    CHECK("no order 5", bp_erk_pair_limit(5, BP_ERK8_PRINCE_DORMAND, &beta[0], &stages[0]) != 0);
}

static void test_auto(void)
{
    printf("6. auto\n");
    char err[512];
    struct { const char *name; double zeta; int modes; double rtol, dt, t_end; } v[] = {
        {"paper, 1 output/s, rtol 1e-10", 0.0, 10, 1e-10, 1.0, 20.0},
        {"paper, 0.01 s outputs, rtol 1e-8", 0.0, 10, 1e-8, 0.01, 20.0},
        {"40 modes, damping 0.2 (stiff)", 0.2, 40, 1e-8, 0.01, 2.0}};
    for (int k = 0; k < 3; ++k) {
        bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
        c.damping_ratio = v[k].zeta;
        c.flex_modes = v[k].modes;
        c.rtol = v[k].rtol;
        c.dt_s = v[k].dt;
        c.t_end_s = v[k].t_end;
        c.method = BP_METHOD_AUTO;
        bp_test_validate(&c);
        bp_model *m;
        if (bp_model_create(&c, &m, err, sizeof err)) {
            CHECK("model", 0);
            continue;
        }
        bp_method_estimate me;
        CHECK("estimate", bp_method_estimate_run(&c, m, &me) == 0);
        bp_run_result ra, rx;
        int ok = bp_run(&c, m, &ra, err, sizeof err) == 0;
        bp_model_free(m);
        printf("     %s: w_max %.4g rad/s, %.4g active rad; erk %.3g steps (cost %.3g), bdf "
               "%.3g (cost %.3g) -> %s\n", v[k].name, me.omega_max_rad_s, me.active_rad,
               me.erk_steps, me.erk_cost, me.bdf_steps, me.bdf_cost,
               bp_method_name(me.choice));
        c.method = me.choice;
        ok = ok && run_case(&c, &rx, err, sizeof err) == 0;
        CHECK("auto and explicit runs", ok);
        if (!ok)
            continue;
        CHECK("auto ran the chosen method", ra.method == me.choice);
        CHECK("auto = the explicit run of that method, every row",
              ra.history.nrows == rx.history.nrows &&
              !memcmp(ra.history.data, rx.history.data,
                      (size_t)ra.history.nrows * (size_t)ra.history.ncols * sizeof(double)));
        if (v[k].zeta > 0)
            CHECK("the damped 40-mode case goes to bdf", me.choice == BP_METHOD_BDF);
        if (v[k].dt >= 1.0)
            CHECK("few outputs at rtol 1e-10: erk", me.choice == BP_METHOD_ERK);
        bp_run_result_free(&ra);
        bp_run_result_free(&rx);
    }
}

static void test_reuse(void)
{
    printf("7. a recycled erk solver\n");
    char err[512];
    bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    c.method = BP_METHOD_ERK;
    c.t_end_s = 3.0;
    bp_test_validate(&c);
    bp_solver_slot slot = {0};
    bp_run_result r[3];
    int ok = 1;
    for (int k = 0; k < 3; ++k) {
        bp_case ck = c;
        ck.mass_kg = k == 1 ? 0.09 : 0.07;      /* another point in between */
        bp_model *m;
        ok = ok && bp_model_create(&ck, &m, err, sizeof err) == 0;
        if (!ok)
            break;
        ok = bp_run_reuse(&ck, m, &slot, &r[k], err, sizeof err) == 0;
        bp_model_free(m);
    }
    CHECK("three runs", ok);
    if (ok) {
        CHECK("one solver created, recycled twice", slot.created == 1 && slot.reused == 2);
        CHECK("the recycled run = the first, every row and every statistic",
              r[0].history.nrows == r[2].history.nrows &&
              !memcmp(r[0].history.data, r[2].history.data,
                      (size_t)r[0].history.nrows * (size_t)r[0].history.ncols *
                          sizeof(double)) &&
              r[0].stats.steps == r[2].stats.steps &&
              r[0].stats.rhs_evals == r[2].stats.rhs_evals);
        for (int k = 0; k < 3; ++k)
            bp_run_result_free(&r[k]);
    }
    bp_solver_slot_clear(&slot);
}

/* The rule on synthetic inputs whose answer follows from the tables by hand
 * (methodpick.c): steps per radian at the reference frequency 258.3 rad/s, where the
 * excitation factor is 1. */
static void test_rule(void)
{
    printf("8. the auto rule on synthetic inputs\n");
    bp_method_estimate e;
    /* undamped, few outputs, rtol 1e-10: erk (Prince-Dormand) 1.25 steps/rad x R + 2 x 21
     * outputs, at 1.73 BDF steps each (2.16 R + 73) against bdf 7.57 R: erk */
    bp_method_inputs und = {.omega_max_rad_s = 258.3, .active_rad = 258.3 * 20, .run_s = 20,
                            .rtol = 1e-10, .outputs = 21, .hcap_s = INFINITY, .erk_order = 8};
    CHECK("undamped, rtol 1e-10, 21 outputs: erk",
          bp_method_choose(&und, &e) == 0 && e.choice == BP_METHOD_ERK);
    CHECK_REL("its erk steps = 1.25 R + 42", e.erk_steps, 1.25 * 258.3 * 20 + 42, 1e-12);
    CHECK_REL("its bdf steps = 7.57 R", e.bdf_steps, 7.57 * 258.3 * 20, 1e-12);
    /* damped: 100 active radians of 5000 rad/s x 5 s; erk is held by its stability limit
     * (w T / (0.9 x 2.365) = 11 700 steps), bdf needs ~ 6.9 x 100 x 0.3: bdf, stiff */
    bp_method_inputs st = {.omega_max_rad_s = 5000, .active_rad = 100, .run_s = 5,
                           .rtol = 1e-8, .outputs = 501, .hcap_s = INFINITY, .erk_order = 8};
    CHECK("damped, 5000 rad/s: bdf and stiff",
          bp_method_choose(&st, &e) == 0 && e.choice == BP_METHOD_BDF && e.stiff);
    CHECK("its erk count is the stability bound",
          e.erk_stab_steps > e.erk_acc_steps && e.erk_steps >= e.erk_stab_steps);
    /* a damped run in pieces: 5000 rad/s active for 0.1 s, then 100 rad/s for 4.9 s; each
     * piece weighted by its own excitation factor, (5000 / 258.3)^(0.61 - 1) for the
     * first, 1 for the second (below the reference): bdf 6.90 x (500 x that + 490) */
    const double pw[2] = {5000.0, 100.0}, ps[2] = {0.1, 4.9};
    bp_method_inputs pc = st;
    pc.active_rad = 5000.0 * 0.1 + 100.0 * 4.9;
    pc.piece_omega_rad_s = pw;
    pc.piece_s = ps;
    pc.n_pieces = 2;
    CHECK("pieces: estimate made", bp_method_choose(&pc, &e) == 0);
    CHECK_REL("pieces: bdf steps = 6.90 (500 (5000 / 258.3)^-0.39 + 490)", e.bdf_steps,
              6.90 * (500.0 * pow(5000.0 / 258.3, 0.61 - 1.0) + 490.0), 1e-12);
    /* many outputs: 2000 output landings (4000 steps) against bdf's 6.9 x 160 rad: bdf */
    bp_method_inputs out = {.omega_max_rad_s = 8.0, .active_rad = 160, .run_s = 20,
                            .rtol = 1e-8, .outputs = 2001, .hcap_s = INFINITY, .erk_order = 8};
    CHECK("3 slow modes, 2000 outputs: bdf",
          bp_method_choose(&out, &e) == 0 && e.choice == BP_METHOD_BDF);
    /* auto's own pair, in RHS evaluations per radian: at rtol 1e-8 order 8 costs
     * 1.05 x 13 = 13.7, order 6 2.96 x 8 = 23.7, order 4 15.2 x 5 = 76: order 8 */
    bp_method_inputs au = und;
    au.erk_order = 0;
    au.outputs = 0;
    au.rtol = 1e-8;
    CHECK("auto's pair at rtol 1e-8: order 8", bp_method_choose(&au, &e) == 0 && e.erk_order == 8);
    /* a 1 ms cap (a delay) over 20 s holds every pair whose own step is longer: 20 000
     * steps for order 8 (1.05 R = 5 420) and order 6 (2.96 R = 15 290), 78 500 for order 4
     * (15.2 R): order 6 with 8 stages against 13; at rtol 1e-4 order 4 (1.82 R = 9 400)
     * is held too, with 5 stages */
    au.hcap_s = 1e-3;
    CHECK("capped at 1 ms, rtol 1e-8: order 6",
          bp_method_choose(&au, &e) == 0 && e.erk_order == 6 && fabs(e.erk_steps - 2e4) < 1);
    au.rtol = 1e-4;
    CHECK("capped at 1 ms, rtol 1e-4: order 4", bp_method_choose(&au, &e) == 0 && e.erk_order == 4);
    /* a step cap below both methods' own step: both take T / h_cap steps */
    bp_method_inputs cap = und;
    cap.hcap_s = 1e-4;
    cap.outputs = 0;
    CHECK("capped at 0.1 ms: both 200 000 steps",
          bp_method_choose(&cap, &e) == 0 && fabs(e.erk_steps - 2e5) < 1 &&
              fabs(e.bdf_steps - 2e5) < 1);
    CHECK("an unknown order is refused", (cap.erk_order = 5, bp_method_choose(&cap, &e) == -1));
    /* the excitation factor: 1 at and below the reference, (w / 258.3)^(g - 1) above */
    CHECK_REL("excitation factor at the reference", bp_method_excitation_scale(258.3, 0.61),
              1.0, 1e-15);
    CHECK_REL("excitation factor below it", bp_method_excitation_scale(10.0, 0.61), 1.0, 1e-15);
    CHECK_REL("excitation factor at 20.5 x", bp_method_excitation_scale(20.5 * 258.3, 0.61),
              pow(20.5, -0.39), 1e-12);
    CHECK_REL("g = 1: no factor", bp_method_excitation_scale(5000.0, 1.0), 1.0, 1e-15);
}

/* The excitation the factor stands for: in the linear model's exact solution the free
 * oscillation of mode j is a share of its velocity falling as 1 / w_j (methodpick.c).
 * Measured as the largest second difference at the step h = 0.5 / w_j (the oscillation
 * at w_j is amplified by 2 (1 - cos 0.5) / h^2 over the slow part's w_b^2 h^2 / h^2). */
static double velocity_share(bp_model *m, int j, double T)
{
    int v = bp_v(&m->layout, BP_BLK_FLEX, j), n = m->layout.n;
    double w = m->block_omega_rad_s[BP_BLK_FLEX][j], h = 0.5 / w;
    double y0[128], y1[128], y2[128], osc = 0.0, vmax = 0.0;
    if (n > 128)
        return NAN;
    for (int i = 1; i < 1000; ++i) {
        double t = T * i / 1000.0;
        if (m->exact_state(m, t - h, y0) || m->exact_state(m, t, y1) ||
            m->exact_state(m, t + h, y2))
            return NAN;
        osc = fmax(osc, fabs(y2[v] - 2 * y1[v] + y0[v]) / (2 * (1 - cos(0.5))));
        vmax = fmax(vmax, fabs(y1[v]));
    }
    return osc / vmax;
}

static void test_excitation(void)
{
    printf("9. the top modes' free oscillation falls as 1 / w (linear, 40 modes)\n");
    char err[512];
    bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    c.flex_modes = 40;
    c.t_end_s = 2.0;
    bp_test_validate(&c);
    bp_model *m;
    if (bp_model_create(&c, &m, err, sizeof err) || !m->exact_state) {
        CHECK("model with a closed form", 0);
        return;
    }
    const double *w = m->block_omega_rad_s[BP_BLK_FLEX];
    double e10 = velocity_share(m, 9, 2.0), e20 = velocity_share(m, 19, 2.0),
           e40 = velocity_share(m, 39, 2.0);
    printf("     shares: mode 10 %.3g, 20 %.3g, 40 %.3g\n", e10, e20, e40);
    CHECK_REL("share(10) / share(40) = w_40 / w_10", e10 / e40, w[39] / w[9], 0.25);
    CHECK_REL("share(20) / share(40) = w_40 / w_20", e20 / e40, w[39] / w[19], 0.25);
    CHECK("the top mode's share is small (< 1e-3)", e40 < 1e-3);
    bp_model_free(m);
}

int main(void)
{
    bp_check_begin("erk");
    test_linear_exact();
    test_stats_and_failure();
    test_delayed();
    test_frequency_and_stability();
    test_auto();
    test_reuse();
    test_rule();
    test_excitation();
    return bp_check_end();
}
