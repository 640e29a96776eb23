/* test_coupled.c - the fully coupled nonlinear model (coupled.h, docs/coupled-model.md)
 * against independent results.  Paper parameters (EI 57.4 N m^2, lb 5 m, mb 0.7 kg/m,
 * mp 0.07 kg, lc 5 m, EcAc 44.5 N, rho_c 1100 kg/m^3, Ac 7.0686e-6 m^2, 0.4 Hz, zeta_b 0.3/s,
 * comoving start) unless stated.
 *
 * 1. The analytic Jacobian equals central finite differences of the RHS (rigid, spring,
 *    distributed; with damping, the pivot node, the axial bar and a moving base).
 * 2. Small amplitude (a_b = 1e-4 m): rigid and stiff-spring cables reproduce the linear
 *    model's wL and yp.  The linear model uses beam-pendulum modes, this one lone-beam modes
 *    plus the mass, so the agreement is limited by modal truncation: the bound is 3x the
 *    linear model's own truncation error (10 vs 40 modes) plus the nonlinear O(theta^2)
 *    part; and the difference must shrink when modes are added (truncation, not a bug).
 *    Run weightless and hanging (beam.gravity; docs/gravity.md §5).
 * 3. Base stopped at t_s (at f = 0, so only f' jumps), no damping: total energy is conserved
 *    after t_s to a bound tied to rtol: <= 2000 rtol of the dynamic energy (BDF dissipates
 *    a little in each of its ~6e4 steps; measured 30-800 rtol, Adams ~30 rtol) and >= 30x
 *    smaller for 1000x tighter rtol; rigid, spring, distributed, and with the axial bar.
 * 4. A 1 rad swing: on an almost immovable (heavy) beam its period is the exact pendulum's,
 *    4 K(sin(theta0/2))/omega_o (7 % longer than the small-angle one); on the paper's beam
 *    it stays bounded and conserves energy.  A cable released above the horizontal is
 *    slack: the mass falls freely (T = 0) and energy is conserved through the snap.
 * 5. The distributed cable converges as segments are added (error ratio for N -> 2N) and
 *    tends to the spring cable as its density tends to 0.
 * 6. BDF + dense, BDF + KLU and Adams agree on a short window.
 * 7. The case keys model.initial_angle_rad / initial_rate_rad_s: the same initial state as
 *    bp_coupled_set_swing; from theta0 = 0.5 rad with the base at rest the period is the
 *    exact pendulum's 4 K(sin(theta0/2))/omega_o (K by the AGM, here) and energy is
 *    conserved; an elastic cable starts at its quasi-static tension mp (g cos theta0 +
 *    rho theta0'^2); a small swing matches the linear model started from the same swing
 *    (the dwL column); other model types refuse a nonzero value.
 * Also the Fig. 8 run time (a_b = 0.1 m, 10 modes, spring, 20 s, rtol 1e-8). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "excite/base.h"
#include "io/case.h"
#include "models/coupled.h"
#include "models/model.h"
#include "run/run.h"
#include "ode/solver.h"
#include "support/check.h"
#include "support/paper_case.h"

/* the paper case (support/paper_case.h) as type = coupled with cable model cm */

/* The coupled model of case c, whatever c->type says (its descriptor, model.h). */
static int coupled_create(const bp_case *c, bp_model **m, char *err, size_t errlen)
{
    bp_model_ctx ctx = {.c = c, .cache = NULL, .err = err, .errlen = errlen};
    return bp_model_coupled.create(&ctx, m);
}

static bp_case paper_case(double ab, bp_cable_model cm)
{
    bp_case c = bp_test_paper_case(BP_MODEL_COUPLED, ab);
    c.cable_model = cm;
    return c;
}

static bp_model *create(bp_case *c)
{
    char err[512];
    bp_model *m = NULL;
    if (bp_test_validate(c) || coupled_create(c, &m, err, sizeof err)) {
        printf("create: %s\n", err);
        return NULL;
    }
    return m;
}

static int run(bp_case *c, bp_model *m, bp_run_result *r)
{
    char err[512];
    int rc = bp_run(c, m, r, err, sizeof err);
    if (rc)
        printf("run: %s\n", err);
    return rc;
}

/* max |a - b| over the rows of column col of two tables, and max |b| */
static double max_diff(const bp_table *a, int ca, const bp_table *b, int cb, double *scale)
{
    double e = 0.0, s = 0.0;
    long n = a->nrows < b->nrows ? a->nrows : b->nrows;
    for (long i = 0; i < n; ++i) {
        e = fmax(e, fabs(bp_table_at(a, i, ca) - bp_table_at(b, i, cb)));
        s = fmax(s, fabs(bp_table_at(b, i, cb)));
    }
    if (scale)
        *scale = s;
    return e;
}

/* A run on the solver directly (as run.c does: stop at the breakpoint, at_break, re-init),
 * calling visit(t, y) on the grid k dt. */
typedef void (*visit_fn)(void *user, bp_model *m, double t, const double *y);

static int simulate(const bp_case *c, bp_model *m, double dt, visit_fn visit, void *user,
                    bp_solver_stats *st)
{
    bp_solver_opts o = bp_solver_opts_from_case(c);
    bp_solver *s = NULL;
    char err[512];
    int n = m->layout.n, rc = 0;
    double *y = malloc((size_t)n * sizeof(double));
    memcpy(y, m->y0, (size_t)n * sizeof(double));
    if (bp_solver_create(&m->ode, &o, 0.0, y, &s, err, sizeof err)) {
        printf("solver: %s\n", err);
        free(y);
        return -1;
    }
    int nb = 0;
    double t = 0.0;
    bp_solver_set_stop(s, nb < m->n_breaks ? m->breaks_s[0] : c->t_end_s);
    visit(user, m, 0.0, y);
    long nsteps = (long)floor(c->t_end_s / dt + 1e-9);
    for (long k = 1; k <= nsteps && !rc; ++k) {
        double target = k * dt;
        while (nb < m->n_breaks && m->breaks_s[nb] <= target) {
            double tb = m->breaks_s[nb];
            if (tb > t && bp_solver_advance(s, tb, 0, &t, y, err, sizeof err)) {
                rc = -1;
                break;
            }
            t = tb;
            m->at_break(m, nb, tb, y);
            bp_solver_reinit(s, tb, y);
            ++nb;
            bp_solver_set_stop(s, nb < m->n_breaks ? m->breaks_s[nb] : c->t_end_s);
        }
        if (!rc && target > t && bp_solver_advance(s, target, 0, &t, y, err, sizeof err))
            rc = -1;
        if (!rc)
            visit(user, m, target, y);
    }
    if (rc)
        printf("advance: %s\n", err);
    if (st)
        bp_solver_get_stats(s, st);
    bp_solver_free(s);
    free(y);
    return rc;
}

/* ---- 1. Jacobian ------------------------------------------------------------------- */

static double jac_error(bp_model *m, double t, const double *y)
{
    int n = m->layout.n;
    double *slot = calloc((size_t)m->pattern.nslots, sizeof(double));
    double *Ja = calloc((size_t)n * n, sizeof(double)), *yp = malloc((size_t)n * sizeof(double));
    double *f1 = malloc((size_t)n * sizeof(double)), *f2 = malloc((size_t)n * sizeof(double));
    m->ode.jac(t, y, slot, m->ode.user);
    bp_jacpattern_to_dense(&m->pattern, slot, Ja, n);
    double worst = 0.0;
    double *rowscale = calloc((size_t)n, sizeof(double));
    double *Jf = calloc((size_t)n * n, sizeof(double));
    for (int k = 0; k < n; ++k) {
        memcpy(yp, y, (size_t)n * sizeof(double));
        double h = 1e-6 * fmax(fabs(y[k]), 1e-3);
        yp[k] = y[k] + h;
        m->ode.rhs(t, yp, f1, m->ode.user);
        yp[k] = y[k] - h;
        m->ode.rhs(t, yp, f2, m->ode.user);
        for (int i = 0; i < n; ++i) {
            Jf[i + (size_t)k * n] = (f1[i] - f2[i]) / (2 * h);
            rowscale[i] = fmax(rowscale[i], fabs(Jf[i + (size_t)k * n]));
        }
    }
    for (int k = 0; k < n; ++k)
        for (int i = 0; i < n; ++i) {
            double e = fabs(Ja[i + (size_t)k * n] - Jf[i + (size_t)k * n]) /
                       fmax(rowscale[i], 1e-300);
            worst = fmax(worst, e);
        }
    free(slot); free(Ja); free(yp); free(f1); free(f2); free(rowscale); free(Jf);
    return worst;
}

static void test_jacobian(void)
{
    struct { const char *name; bp_cable_model cm; int segs, axial; } v[] = {
        {"rigid", BP_CABLE_RIGID, 1, 0},
        {"rigid + axial", BP_CABLE_RIGID, 1, 1},
        {"spring", BP_CABLE_SPRING, 1, 0},
        {"spring + axial", BP_CABLE_SPRING, 1, 1},
        {"distributed N=4", BP_CABLE_DISTRIBUTED, 4, 0},
        {"distributed N=5 + axial", BP_CABLE_DISTRIBUTED, 5, 1},
    };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i) {
        bp_case c = paper_case(0.1, v[i].cm);
        c.flex_modes = 6;
        c.damping_ratio = 0.03;
        c.axial_on = v[i].axial;
        c.axial_modes = 4;
        c.axial_damping_ratio = 0.01;
        c.segments = v[i].segs;
        bp_model *m = create(&c);
        if (!m) {
            CHECK(v[i].name, 0);
            continue;
        }
        bp_coupled_set_swing(m, 0.4, 0.3);
        int n = m->layout.n;
        double *y = malloc((size_t)n * sizeof(double));
        for (int k = 0; k < n; ++k) {   /* a generic state: every coupling active */
            double amp = k < m->layout.off[BP_BLK_AXIAL] ? 0.02
                         : k < m->layout.off[BP_BLK_MASS] ? 1e-9 : 0.003;
            y[k] = m->y0[k] + amp * sin(1.7 * k + 0.3);
        }
        char what[96];
        snprintf(what, sizeof what, "Jacobian = finite differences: %s", v[i].name);
        CHECK_ABS(what, jac_error(m, 0.7, y), 0.0, 2e-6);
        free(y);
        bp_model_free(m);
    }
}

/* ---- 2. small amplitude against the linear model ------------------------------------ */

static int run_linear(bp_case c, int modes, bp_run_result *r)
{
    c.type = BP_MODEL_LINEAR;
    c.method = BP_METHOD_EXACT;
    c.flex_modes = modes;
    char err[512];
    bp_model *m = NULL;
    if (bp_test_validate(&c) || bp_model_create(&c, &m, err, sizeof err))
        return -1;
    int rc = bp_run(&c, m, r, err, sizeof err);
    bp_model_free(m);
    return rc;
}

/* gravity = hanging as well: the coupled model's lone-beam modes carry the static tension
 * with the pendulum's weight, the cable's lateral force enters whole (docs/gravity.md §5);
 * counting the weight twice or missing it would move the result by tens of percent. */
static void test_small_amplitude(int gravity)
{
    printf("  (beam.gravity = %s)\n", bp_gravity_name(gravity));
    bp_case base = paper_case(1e-4, BP_CABLE_RIGID);
    base.gravity = gravity;
    base.t_end_s = 10.0;
    base.rtol = 1e-9;
    bp_run_result l10, l20, l40;
    if (run_linear(base, 10, &l10) || run_linear(base, 20, &l20) || run_linear(base, 40, &l40)) {
        CHECK("linear reference runs", 0);
        return;
    }
    double sw, sy;
    double tl_w = max_diff(&l10.history, 2, &l40.history, 2, &sw) / sw;
    double tl_y = max_diff(&l10.history, 4, &l40.history, 4, &sy) / sy;
    printf("  linear model's own truncation (10 vs 40 modes): wL %.2e, yp %.2e of max\n", tl_w,
           tl_y);
    struct { const char *name; bp_cable_model cm; double EA; } v[] = {
        {"rigid", BP_CABLE_RIGID, 44.5}, {"stiff spring (EA 1e5 N)", BP_CABLE_SPRING, 1e5}};
    for (int i = 0; i < 2; ++i) {
        bp_run_result r[2];
        int ok = 1, modes[2] = {10, 20};
        for (int k = 0; k < 2; ++k) {
            bp_case c = base;
            c.cable_model = v[i].cm;
            c.EA_N = v[i].EA;
            c.flex_modes = modes[k];
            bp_model *m = create(&c);
            ok &= m && run(&c, m, &r[k]) == 0;
            bp_model_free(m);
        }
        if (!ok) {
            CHECK(v[i].name, 0);
            continue;
        }
        /* this model's own truncation (10 vs 20 lone-beam modes) */
        double tc_w = max_diff(&r[0].history, 2, &r[1].history, 2, NULL) / sw;
        double tc_y = max_diff(&r[0].history, 4, &r[1].history, 4, NULL) / sy;
        double ew10 = max_diff(&r[0].history, 2, &l10.history, 2, NULL) / sw;
        double ey10 = max_diff(&r[0].history, 4, &l10.history, 4, NULL) / sy;
        double ew20 = max_diff(&r[1].history, 2, &l20.history, 2, NULL) / sw;
        double ey20 = max_diff(&r[1].history, 4, &l20.history, 4, NULL) / sy;
        printf("  %s: own truncation (10 vs 20 modes) wL %.2e yp %.2e\n", v[i].name, tc_w, tc_y);
        /* the bound: 3x the two truncation errors + 1e-6 for theta^2 ~ 1e-7 and rtol */
        double tol_w = 3.0 * (tc_w + tl_w) + 1e-6, tol_y = 3.0 * (tc_y + tl_y) + 1e-6;
        char what[128];
        snprintf(what, sizeof what, "%s, 10 modes: |wL - wL_lin|/max|wL|", v[i].name);
        CHECK_ABS(what, ew10, 0.0, tol_w);
        snprintf(what, sizeof what, "%s, 10 modes: |yp - yp_lin|/max|yp|", v[i].name);
        CHECK_ABS(what, ey10, 0.0, tol_y);
        snprintf(what, sizeof what, "%s, 20 modes: |wL - wL_lin|/max|wL|", v[i].name);
        CHECK_ABS(what, ew20, 0.0, tol_w);
        snprintf(what, sizeof what, "%s, 20 modes: |yp - yp_lin|/max|yp|", v[i].name);
        CHECK_ABS(what, ey20, 0.0, tol_y);
        snprintf(what, sizeof what, "%s: 20 modes >= 4x closer than 10 (truncation)", v[i].name);
        CHECK(what, ew20 * 4.0 < ew10 && ey20 * 4.0 < ey10);
        /* the dwL column is the same difference, from the internal linear model */
        double dmax;
        max_diff(&r[0].history, 11, &r[0].history, 11, &dmax);
        CHECK_REL("dwL column = max |wL - wL_linear|", dmax,
                  max_diff(&r[0].history, 2, &l10.history, 2, NULL), 1e-9);
        bp_run_result_free(&r[0]);
        bp_run_result_free(&r[1]);
    }
    bp_run_result_free(&l10);
    bp_run_result_free(&l20);
    bp_run_result_free(&l40);
}

/* ---- 3./4. energy ------------------------------------------------------------------- */

typedef struct {
    double t_from, E0, Edyn, drift, th_max, th_prev, t_prev;
    int have, n_up;
    double up[64];              /* upward zero crossings of theta */
} energy_watch;

static void watch_energy(void *user, bp_model *m, double t, const double *y)
{
    energy_watch *w = user;
    bp_coupled_energy e;
    bp_coupled_energy_of(m, t, y, &e);
    if (t >= w->t_from) {
        if (!w->have) {
            w->E0 = e.total_J;
            w->Edyn = e.above_static_J;
            w->have = 1;
        }
        w->drift = fmax(w->drift, fabs(e.total_J - w->E0));
    }
    /* theta from the output row (the cable chord angle, last column) */
    double row[32];
    m->output(m, t, y, row);
    double th = row[m->ncols - 3];
    w->th_max = fmax(w->th_max, fabs(th));
    if (t > 0 && w->th_prev < 0 && th >= 0 && w->n_up < 64)
        w->up[w->n_up++] = w->t_prev + (t - w->t_prev) * (-w->th_prev) / (th - w->th_prev);
    w->th_prev = th;
    w->t_prev = t;
}

static double energy_drift(bp_case c, double rtol, double *Edyn, double *th_max)
{
    c.rtol = rtol;
    bp_model *m = create(&c);
    if (!m)
        return NAN;
    energy_watch w = {.t_from = isfinite(c.duration_s) ? c.duration_s : 0.0};
    int rc = simulate(&c, m, 0.01, watch_energy, &w, NULL);
    bp_model_free(m);
    if (Edyn) *Edyn = w.Edyn;
    if (th_max) *th_max = w.th_max;
    return rc ? NAN : w.drift / w.Edyn;
}

static void test_energy(void)
{
    struct { const char *name; bp_cable_model cm; int segs, axial; } v[] = {
        {"rigid", BP_CABLE_RIGID, 1, 0}, {"spring", BP_CABLE_SPRING, 1, 0},
        {"distributed N=8", BP_CABLE_DISTRIBUTED, 8, 0},
        {"rigid + axial (2 bar modes)", BP_CABLE_RIGID, 1, 1},
        {"distributed N=4 + axial (2 bar modes)", BP_CABLE_DISTRIBUTED, 4, 1}};
    /* on BDF and on the order-8 explicit Runge-Kutta pair (solver.method = erk) */
    for (int k = 0; k < 10; ++k) {
        int i = k % 5;
        bp_method meth = k < 5 ? BP_METHOD_BDF : BP_METHOD_ERK;
        bp_case c = paper_case(0.1, v[i].cm);
        c.method = meth;
        c.segments = v[i].segs;
        c.axial_on = v[i].axial;
        c.axial_modes = 2;
        c.duration_s = 1.25;      /* base stopped at f = 0 (half period): f' jumps */
        c.t_end_s = 8.0;
        double Edyn, th;
        double d1 = energy_drift(c, 1e-6, &Edyn, &th), d2 = energy_drift(c, 1e-9, NULL, NULL);
        char what[160];
        const char *mn = bp_method_name(meth);
        printf("  %s, %s: E - E_static = %.4g J after t_s, max theta %.3f rad\n", v[i].name, mn,
               Edyn, th);
        snprintf(what, sizeof what, "%s, %s: energy drift after t_s / rtol (rtol 1e-6)",
                 v[i].name, mn);
        CHECK_ABS(what, d1 / 1e-6, 0.0, 2000.0);
        snprintf(what, sizeof what, "%s, %s: energy drift after t_s / rtol (rtol 1e-9)",
                 v[i].name, mn);
        CHECK_ABS(what, d2 / 1e-9, 0.0, 2000.0);
        printf("       (drift %.2e -> %.2e)\n", d1, d2);
        if (v[i].axial)   /* the step is set by resolving the bar (1.6e3, 4.8e3 rad/s), */
            continue;     /* not by rtol: both runs are already that accurate           */
        snprintf(what, sizeof what, "%s, %s: drift falls >= 30x for 1000x tighter rtol",
                 v[i].name, mn);
        CHECK(what, d2 * 30.0 <= d1);
    }
}

/* Complete elliptic integral of the first kind K(k) by the AGM. */
static double ellip_K(double k)
{
    double a = 1.0, b = sqrt(1.0 - k * k);
    for (int i = 0; i < 40 && fabs(a - b) > 1e-16 * a; ++i) {
        double an = 0.5 * (a + b);
        b = sqrt(a * b);
        a = an;
    }
    return M_PI / (2.0 * a);
}

/* A beam so heavy and stiff that the pivot moves by ~1e-7 of the swing: the pendulum swings
 * as if hung from a fixed point (20 s at rtol 1e-10); EA_N sets the cable's stiffness. */
static void heavy_stiff_beam(bp_case *c, double EA_N)
{
    c->mass_per_length_kg_m *= 1e4;
    c->EI_Nm2 *= 1e6;
    c->EA_N = EA_N;
    c->t_end_s = 20.0;
    c->rtol = 1e-10;
}

static void test_large_swing(void)
{
    /* (a) heavy, stiff beam (mb x 1e4, EI x 1e6: omega_1 = 12.7 rad/s, tip mass ratio 1e-5,
     * the pivot moves by ~1e-7 of the swing), no base motion */
    double wo = sqrt(9.81 / 5.0), th0 = 1.0;
    double T_exact = 4.0 * ellip_K(sin(0.5 * th0)) / wo, T_small = 2.0 * M_PI / wo;
    struct { const char *name; bp_cable_model cm; double EA; } v[] = {
        {"rigid", BP_CABLE_RIGID, 44.5}, {"stiff spring (EA 1e6 N)", BP_CABLE_SPRING, 1e6}};
    for (int i = 0; i < 2; ++i) {
        bp_case c = paper_case(0.0, v[i].cm);
        heavy_stiff_beam(&c, v[i].EA);
        bp_model *m = create(&c);
        if (!m) { CHECK(v[i].name, 0); continue; }
        bp_coupled_set_swing(m, -th0, 0.0);
        energy_watch w = {0};
        int rc = simulate(&c, m, 1e-3, watch_energy, &w, NULL);
        bp_model_free(m);
        double period = w.n_up >= 2 ? (w.up[w.n_up - 1] - w.up[0]) / (w.n_up - 1) : NAN;
        char what[128];
        printf("  %s, theta0 = 1 rad: period %.8f s, exact 4K/omega_o %.8f s, small-angle "
               "%.6f s\n", v[i].name, period, T_exact, T_small);
        snprintf(what, sizeof what, "heavy beam, %s: period = exact pendulum's (rel)", v[i].name);
        CHECK_REL(what, rc ? NAN : period, T_exact, 1e-6);
    }
    /* (b) the paper's beam, 1 rad swing at rest, no base, 10 s: bounded, energy conserved */
    struct { const char *name; bp_cable_model cm; int segs; } u[] = {
        {"rigid", BP_CABLE_RIGID, 1}, {"spring", BP_CABLE_SPRING, 1},
        {"distributed N=8", BP_CABLE_DISTRIBUTED, 8}};
    for (int i = 0; i < 3; ++i) {
        bp_case c = paper_case(0.0, u[i].cm);
        c.segments = u[i].segs;
        c.t_end_s = 10.0;
        c.rtol = 1e-9;
        bp_model *m = create(&c);
        if (!m) { CHECK(u[i].name, 0); continue; }
        bp_coupled_set_swing(m, 1.0, 0.0);
        energy_watch w = {0};
        int rc = simulate(&c, m, 0.01, watch_energy, &w, NULL);
        bp_model_free(m);
        char what[128];
        snprintf(what, sizeof what, "1 rad swing, %s: 10 s run completes", u[i].name);
        CHECK(what, rc == 0);
        snprintf(what, sizeof what, "1 rad swing, %s: max |theta| (rad) stays ~1", u[i].name);
        CHECK_ABS(what, w.th_max, 1.0, 0.1);
        snprintf(what, sizeof what, "1 rad swing, %s: energy drift / rtol", u[i].name);
        CHECK_ABS(what, w.drift / w.Edyn / c.rtol, 0.0, 100.0);
    }
}

/* ---- slack cable ---------------------------------------------------------------------- */

typedef struct {
    double X0, Z0, t_taut, err_fall, T_slack_max, drift, E0, Edyn;
    int have;
} slack_watch;

static void watch_slack(void *user, bp_model *m, double t, const double *y)
{
    slack_watch *w = user;
    double X, Z, T;
    bp_coupled_mass_state(m, t, y, &X, &Z, NULL, NULL, &T);
    bp_coupled_energy e;
    bp_coupled_energy_of(m, t, y, &e);
    if (!w->have) {
        w->X0 = X;
        w->Z0 = Z;
        w->E0 = e.total_J;
        w->Edyn = e.above_static_J;
        w->have = 1;
    }
    w->drift = fmax(w->drift, fabs(e.total_J - w->E0));
    if (t < w->t_taut) {     /* free fall: X = X0, Z = Z0 + g t^2/2, T = 0 */
        w->err_fall = fmax(w->err_fall, fmax(fabs(X - w->X0),
                                             fabs(Z - (w->Z0 + 0.5 * 9.81 * t * t))));
        w->T_slack_max = fmax(w->T_slack_max, fabs(T));
    }
}

static void test_slack(void)
{
    bp_case c = paper_case(0.0, BP_CABLE_SPRING);
    c.initial_state = BP_INIT_REST;
    c.t_end_s = 4.0;
    c.rtol = 1e-10;
    bp_model *m = create(&c);
    if (!m) { CHECK("slack model", 0); return; }
    double th0 = 2.5;
    bp_coupled_set_swing(m, th0, 0.0);
    /* released at rest above the horizontal: the cable is slack (l < l0) until the mass
     * has fallen to distance l0: Z0 + g t^2/2 = sqrt(l0^2 - X0^2) */
    double l0 = 5.0 * 44.5 / (44.5 + 0.07 * 9.81);
    double rho = l0 * (1.0 + 0.07 * 9.81 * cos(th0) / 44.5);
    double X0 = rho * sin(th0), Z0 = rho * cos(th0);
    double t_taut = sqrt(2.0 * (sqrt(l0 * l0 - X0 * X0) - Z0) / 9.81);
    slack_watch w = {.t_taut = t_taut - 0.01};
    int rc = simulate(&c, m, 0.005, watch_slack, &w, NULL);
    bp_model_free(m);
    printf("  slack: cable taut again at t = %.4f s (free-fall prediction)\n", t_taut);
    CHECK("slack cable run completes (snap included)", rc == 0);
    CHECK_ABS("slack: tension (N) while slack", w.T_slack_max, 0.0, 0.0);
    CHECK_ABS("slack: |mass - free fall| (m) while slack", w.err_fall, 0.0, 1e-7);
    CHECK_ABS("slack: energy drift through the snap / rtol", w.drift / w.Edyn / c.rtol, 0.0,
              300.0);
}

/* ---- 5. distributed cable ------------------------------------------------------------- */

static int run_hist(bp_case c, bp_run_result *r)
{
    bp_model *m = create(&c);
    if (!m)
        return -1;
    int rc = run(&c, m, r);
    bp_model_free(m);
    return rc;
}

static void test_distributed(void)
{
    bp_case c = paper_case(0.1, BP_CABLE_DISTRIBUTED);
    c.t_end_s = 6.0;
    c.dt_s = 0.02;
    c.rtol = 1e-9;
    int segs[4] = {4, 8, 16, 32};
    bp_run_result r[4];
    int ok = 1;
    for (int i = 0; i < 4; ++i) {
        c.segments = segs[i];
        ok &= run_hist(c, &r[i]) == 0;
    }
    CHECK("distributed runs (4, 8, 16, 32 segments)", ok);
    if (ok) {
        int cols[3] = {2, 4, 9};   /* wL, yp, dTc */
        for (int k = 0; k < 3; ++k) {
            double s, e[3];
            for (int i = 0; i < 3; ++i)
                e[i] = max_diff(&r[i].history, cols[k], &r[i + 1].history, cols[k], &s) / s;
            char what[128];
            printf("  %s: |N - 2N|/max for N = 4, 8, 16: %.2e %.2e %.2e\n",
                   r[0].history.names[cols[k]], e[0], e[1], e[2]);
            /* ~second order (lumped masses; trapezoidal lumping): ratio ~4 expected for wL,
             * yp; the pivot tension carries the cord's axial waves, whose discrete
             * dispersion converges more slowly (measured 2.7-3.1) */
            double need = k < 2 ? 3.0 : 2.0;
            snprintf(what, sizeof what, "distributed converges in N: %s e(8)/e(16) >= %g",
                     r[0].history.names[cols[k]], need);
            CHECK(what, e[1] >= need * e[2]);
            snprintf(what, sizeof what, "distributed converges in N: %s e(4)/e(8) >= %g",
                     r[0].history.names[cols[k]], need);
            CHECK(what, e[0] >= need * e[1]);
        }
        for (int i = 0; i < 4; ++i)
            bp_run_result_free(&r[i]);
    }
    /* density -> 0: tends to the spring (4 s, 4 segments) */
    bp_case sc = c;
    sc.t_end_s = 4.0;
    sc.cable_model = BP_CABLE_SPRING;
    bp_run_result rs;
    if (run_hist(sc, &rs)) {
        CHECK("spring run", 0);
        return;
    }
    double prev = NAN;
    for (int k = 0; k <= 2; ++k) {
        bp_case d = sc;
        d.cable_model = BP_CABLE_DISTRIBUTED;
        d.segments = 4;
        d.cable_density_kg_m3 = 1100.0 * pow(10.0, -2.0 * k);
        bp_run_result rd;
        if (run_hist(d, &rd)) {
            CHECK("light distributed run", 0);
            break;
        }
        double s1, s2;
        double ew = max_diff(&rd.history, 2, &rs.history, 2, &s1) / s1;
        double ey = max_diff(&rd.history, 4, &rs.history, 4, &s2) / s2;
        printf("  rho_c %g kg/m^3 (cable/mass %.1e): |wL - spring| %.2e, |yp - spring| %.2e "
               "of max\n", d.cable_density_kg_m3, d.cable_density_kg_m3 * d.area_m2 * 5.0 / 0.07,
               ew, ey);
        if (k > 0) {
            char what[128];
            snprintf(what, sizeof what, "rho_c %g -> %g: |yp - yp_spring| falls >= 30x",
                     d.cable_density_kg_m3 * 100.0, d.cable_density_kg_m3);
            CHECK(what, ey * 30.0 <= prev);
        } else {
            CHECK("the real cord (rho_c 1100) differs from the spring at order 1e-2+",
                  ey > 1e-2);
        }
        prev = ey;
        bp_run_result_free(&rd);
    }
    bp_run_result_free(&rs);
}

/* ---- 6. solvers -------------------------------------------------------------------- */

/* BDF's and Adams' global errors are a modest multiple of rtol for wL and yp (measured
 * against rtol 1e-13: <= 5 rtol); Q is an acceleration-level quantity (it contains
 * w_j^2 x the modal errors of the highest modes), measured <= 5e3 rtol. */
static void test_solvers(void)
{
    struct { const char *name; bp_cable_model cm; int segs; } v[] = {
        {"rigid", BP_CABLE_RIGID, 1}, {"spring", BP_CABLE_SPRING, 1},
        {"distributed N=6", BP_CABLE_DISTRIBUTED, 6}};
    for (int i = 0; i < 3; ++i) {
        bp_case c = paper_case(0.1, v[i].cm);
        c.segments = v[i].segs;
        c.t_end_s = 3.0;
        c.rtol = 1e-9;
        bp_run_result r[3];
        int ok = 1;
        struct { bp_method me; bp_linsolver ls; } s[3] = {{BP_METHOD_BDF, BP_LS_DENSE},
                                                           {BP_METHOD_BDF, BP_LS_KLU},
                                                           {BP_METHOD_ADAMS, BP_LS_AUTO}};
        for (int k = 0; k < 3; ++k) {
            c.method = s[k].me;
            c.linear_solver = s[k].ls;
            ok &= run_hist(c, &r[k]) == 0;
        }
        char what[128];
        snprintf(what, sizeof what, "%s: dense, klu and adams runs", v[i].name);
        CHECK(what, ok);
        if (!ok)
            continue;
        CHECK("solvers used: dense, klu", !strcmp(r[0].stats.linear_solver, "dense") &&
                                              !strcmp(r[1].stats.linear_solver, "klu"));
        double dk = 0.0, da = 0.0, sc;
        for (int col = 2; col <= 4; col += 2) {
            dk = fmax(dk, max_diff(&r[0].history, col, &r[1].history, col, &sc) / sc);
            da = fmax(da, max_diff(&r[0].history, col, &r[2].history, col, &sc) / sc);
        }
        double qa = max_diff(&r[0].history, 7, &r[2].history, 7, &sc) / sc;
        snprintf(what, sizeof what, "%s: BDF dense = BDF klu (wL, yp; / rtol)", v[i].name);
        CHECK_ABS(what, dk / c.rtol, 0.0, 1.0);
        snprintf(what, sizeof what, "%s: BDF = Adams (wL, yp; / rtol)", v[i].name);
        CHECK_ABS(what, da / c.rtol, 0.0, 200.0);
        snprintf(what, sizeof what, "%s: BDF = Adams (Q; / rtol)", v[i].name);
        CHECK_ABS(what, qa / c.rtol, 0.0, 2e4);
        for (int k = 0; k < 3; ++k)
            bp_run_result_free(&r[k]);
    }
}

/* ---- 7. initial swing from the case keys ------------------------------------------- */

/* the paper case as coupled, base at rest, with the initial swing given as case keys
 * (through the key table, as a case file or --set gives them) */
static bp_case swing_case(bp_cable_model cm, const char *angle, const char *rate)
{
    bp_case c = paper_case(0.0, cm);
    char a[96];
    bp_case_error e;
    snprintf(a, sizeof a, "model.initial_angle_rad=%s", angle);
    if (bp_case_set(&c, a, &e))
        printf("set: %s\n", e.message);
    snprintf(a, sizeof a, "model.initial_rate_rad_s=%s", rate);
    if (bp_case_set(&c, a, &e))
        printf("set: %s\n", e.message);
    return c;
}

static void test_initial_swing(void)
{
    double wo = sqrt(9.81 / 5.0), th0 = 0.5;
    double T_exact = 4.0 * ellip_K(sin(0.5 * th0)) / wo;
    /* (a) the keys give bp_coupled_set_swing's initial state, bit for bit */
    struct { const char *name; bp_cable_model cm; int segs; } v[] = {
        {"rigid", BP_CABLE_RIGID, 1}, {"spring", BP_CABLE_SPRING, 1},
        {"distributed N=6", BP_CABLE_DISTRIBUTED, 6}};
    for (int i = 0; i < 3; ++i) {
        bp_case c = swing_case(v[i].cm, "0.5", "0.2"), c0 = paper_case(0.0, v[i].cm);
        c.segments = c0.segments = v[i].segs;
        bp_model *m = create(&c), *m0 = create(&c0);
        char what[128];
        snprintf(what, sizeof what, "%s: initial swing keys = bp_coupled_set_swing(0.5, 0.2)",
                 v[i].name);
        int same = m && m0 && bp_coupled_set_swing(m0, 0.5, 0.2) == 0 &&
                   !memcmp(m->y0, m0->y0, (size_t)m->layout.n * sizeof(double));
        CHECK(what, same);
        if (m) {
            double row[32];
            m->output(m, 0.0, m->y0, row);
            snprintf(what, sizeof what, "%s: theta_rad(0) = model.initial_angle_rad", v[i].name);
            CHECK_ABS(what, row[m->ncols - 3], 0.5, 1e-12);
        }
        bp_model_free(m);
        bp_model_free(m0);
    }
    /* (b) theta0 = 0.5 rad, base at rest, heavy stiff beam (as test 4a): exact period */
    struct { const char *name; bp_cable_model cm; double EA; } u[] = {
        {"rigid", BP_CABLE_RIGID, 44.5}, {"stiff spring (EA 1e6 N)", BP_CABLE_SPRING, 1e6}};
    for (int i = 0; i < 2; ++i) {
        bp_case c = swing_case(u[i].cm, "0.5", "0");
        heavy_stiff_beam(&c, u[i].EA);
        bp_model *m = create(&c);
        if (!m) { CHECK(u[i].name, 0); continue; }
        energy_watch w = {0};
        int rc = simulate(&c, m, 1e-3, watch_energy, &w, NULL);
        bp_model_free(m);
        double period = w.n_up >= 2 ? (w.up[w.n_up - 1] - w.up[0]) / (w.n_up - 1) : NAN;
        char what[128];
        printf("  initial_angle_rad = 0.5, %s: period %.8f s, exact 4K(sin 0.25)/omega_o "
               "%.8f s (small-angle %.6f s), max theta %.6f, energy drift %.2e rtol\n",
               u[i].name, period, T_exact, 2.0 * M_PI / wo, w.th_max,
               w.drift / w.Edyn / c.rtol);
        snprintf(what, sizeof what, "theta0 = 0.5 rad, %s: period = exact pendulum's (rel)",
                 u[i].name);
        CHECK_REL(what, rc ? NAN : period, T_exact, 1e-6);
        snprintf(what, sizeof what, "theta0 = 0.5 rad, %s: max |theta| = theta0", u[i].name);
        CHECK_ABS(what, w.th_max, th0, 1e-4);
        snprintf(what, sizeof what, "theta0 = 0.5 rad, %s: energy drift / rtol", u[i].name);
        CHECK_ABS(what, w.drift / w.Edyn / c.rtol, 0.0, 100.0);
    }
    /* (c) the paper's beam, 10 s from theta0 = 0.5 rad, theta0' = 0.3 rad/s: energy */
    for (int i = 0; i < 3; ++i) {
        bp_case c = swing_case(v[i].cm, "0.5", "0.3");
        c.segments = v[i].segs == 6 ? 8 : v[i].segs;
        c.t_end_s = 10.0;
        c.rtol = 1e-9;
        bp_model *m = create(&c);
        if (!m) { CHECK(v[i].name, 0); continue; }
        energy_watch w = {0};
        int rc = simulate(&c, m, 0.01, watch_energy, &w, NULL);
        bp_model_free(m);
        char what[128];
        printf("  paper beam, theta0 = 0.5 rad, 0.3 rad/s, %s: E - E_static %.4g J, drift "
               "%.2e rtol\n", v[i].name, w.Edyn, w.drift / w.Edyn / c.rtol);
        snprintf(what, sizeof what, "paper beam, initial swing, %s: energy drift / rtol",
                 v[i].name);
        CHECK_ABS(what, rc ? NAN : w.drift / w.Edyn / c.rtol, 0.0, 100.0);
    }
    /* (d) an elastic cable starts at its quasi-static tension, centripetal part included:
     * T = mp (g cos theta0 + rho theta0'^2), rho = l0 (1 + T/EA) the stretched length */
    {
        bp_case c = swing_case(BP_CABLE_SPRING, "0.3", "0.8");
        bp_model *m = create(&c);
        if (m) {
            double X, Z, T;
            bp_coupled_mass_state(m, 0.0, m->y0, &X, &Z, NULL, NULL, &T);
            double rho = hypot(X, Z), l0 = 5.0 * 44.5 / (44.5 + 0.07 * 9.81);
            CHECK_REL("spring, theta0' = 0.8 rad/s: T(0) = mp (g cos theta0 + rho theta0'^2)",
                      T, 0.07 * (9.81 * cos(0.3) + rho * 0.64), 1e-12);
            CHECK_REL("spring: rho(0) = l0 (1 + T(0)/EA)", rho, l0 * (1.0 + T / 44.5), 1e-12);
            CHECK_ABS("spring: theta(0) (rad)", atan2(X, Z), 0.3, 1e-12);
        } else {
            CHECK("spring model with an initial rate", 0);
        }
        bp_model_free(m);
        bp_case f = swing_case(BP_CABLE_SPRING, "0.3", "20");   /* beyond sqrt(EA/(mp l0)) */
        char err[512];
        m = NULL;
        CHECK("spring, theta0' = 20 rad/s (> sqrt(EA/(mp l0)) = 11.3): refused",
              bp_test_validate(&f) == 0 && coupled_create(&f, &m, err, sizeof err) == 2);
        printf("       (%s)\n", err);
        bp_model_free(m);
    }
    /* (e) a small swing (1e-3 rad, base at rest) against the linear model started from the
     * same swing (the dwL column: the free response of its modes), paper beam, 10 s */
    {
        double e[2];
        int modes[2] = {10, 20};
        for (int k = 0; k < 2; ++k) {
            bp_case c = swing_case(BP_CABLE_RIGID, "1e-3", "0");
            c.flex_modes = modes[k];
            c.t_end_s = 10.0;
            c.rtol = 1e-10;
            c.atol = 1e-14;
            bp_model *m = create(&c);
            bp_run_result r;
            if (!m || run(&c, m, &r)) {
                CHECK("small swing run", 0);
                bp_model_free(m);
                return;
            }
            double sw;
            max_diff(&r.history, 2, &r.history, 2, &sw);
            double dmax;
            max_diff(&r.history, 11, &r.history, 11, &dmax);
            e[k] = dmax / sw;
            printf("  small swing (1e-3 rad), %d modes: max |dwL| %.3e m = %.2e of max |wL| "
                   "(%.3e m)\n", modes[k], dmax, e[k], sw);
            bp_run_result_free(&r);
            bp_model_free(m);
        }
        /* without the swing in the reference dwL would be wL itself (ratio ~1); with it
         * what is left is modal truncation (measured 2.3e-5, 2.3e-6) and O(theta0^2) */
        CHECK_ABS("small swing, 10 modes: |wL - wL_linear| / max |wL|", e[0], 0.0, 1e-4);
        CHECK_ABS("small swing, 20 modes: |wL - wL_linear| / max |wL|", e[1], 0.0, 1e-4);
        CHECK("small swing: 20 modes >= 4x closer than 10 (truncation)", 4.0 * e[1] < e[0]);
    }
    /* (f) the linear and delayed models take the swing too (projected on their modes,
     * tests/test_fe_vs_modal.c checks the linear one against an FE free vibration); the
     * cable and axial models, which prescribe the swing, refuse it */
    bp_model_type other[] = {BP_MODEL_LINEAR, BP_MODEL_DELAYED, BP_MODEL_CABLE, BP_MODEL_AXIAL};
    for (int i = 0; i < 4; ++i)
        for (int k = 0; k < 2; ++k) {
            bp_case c = swing_case(BP_CABLE_SPRING, k ? "0" : "0.5", k ? "0.1" : "0");
            c.type = other[i];
            bp_case_error e;
            int rc = bp_case_validate(&c, 0, &e), takes = i < 2;
            char what[160];
            snprintf(what, sizeof what, "model.type = %s: nonzero %s %s", bp_model_name(other[i]),
                     k ? "initial_rate_rad_s" : "initial_angle_rad",
                     takes ? "accepted" : "refused (exit 2)");
            CHECK(what, takes ? rc == 0
                              : rc == 2 && strstr(e.key, k ? "initial_rate_rad_s" : "initial_angle_rad") &&
                                    strstr(e.message, "model.type = linear, delayed or coupled"));
        }
    /* (g) one linear reading of the keys: with a rigid cable the coupled model's mass
     * starts at lc sin(theta0) exactly, so the linear model run from the same keys is the
     * coupled model's own reference, wL_linear = wL - dwL, to round-off */
    {
        bp_case cc = swing_case(BP_CABLE_RIGID, "0.05", "0.02"), cl = cc;
        cc.t_end_s = cl.t_end_s = 2.0;
        cl.type = BP_MODEL_LINEAR;
        cl.method = BP_METHOD_EXACT;
        bp_model *mc = create(&cc), *ml = NULL;
        bp_run_result rc_, rl;
        char err[512] = "model not created";
        if (bp_test_validate(&cl) || bp_model_create(&cl, &ml, err, sizeof err))
            ml = NULL;
        int ok = mc && ml && !bp_run(&cc, mc, &rc_, err, sizeof err) &&
                 !bp_run(&cl, ml, &rl, err, sizeof err);
        double d = INFINITY, sc = 0.0;
        if (ok) {
            int cdw = -1;
            for (int j = 0; j < rc_.history.ncols; ++j)
                if (!strcmp(rc_.history.names[j], "dwL_m"))
                    cdw = j;
            d = 0.0;
            for (long r = 0; r < rl.history.nrows && r < rc_.history.nrows && cdw >= 0; ++r) {
                double wl_ref = bp_table_at(&rc_.history, r, 2) - bp_table_at(&rc_.history, r, cdw);
                d = fmax(d, fabs(wl_ref - bp_table_at(&rl.history, r, 2)));
                sc = fmax(sc, fabs(bp_table_at(&rl.history, r, 2)));
            }
            if (cdw < 0)
                d = INFINITY;
            bp_run_result_free(&rc_);
            bp_run_result_free(&rl);
        }
        if (!ok)
            printf("  (run failed: %s)\n", err);
        printf("  rigid cable, theta0 0.05 rad, 0.02 rad/s: |(wL - dwL) - wL_linear| = %.3g m "
               "(max |wL_linear| %.3g m)\n", d, sc);
        CHECK("linear model from the swing keys = the coupled model's linear reference",
              ok && sc > 0 && d <= 1e-12 * sc + 1e-15);
        bp_model_free(mc);
        bp_model_free(ml);
    }
}

/* ---- interface ------------------------------------------------------------------------ */

static void test_interface(void)
{
    static const char *const want[] = {"t_s", "base_m", "wL_m", "wL_rel_m", "yp_m", "phi_rad",
                                       "dwL_dt_m_s", "Q_N", "Fc_N", "dTc_pivot_N", "dQ_N",
                                       "dwL_m", "dQ_xxL_N", "Tb_tip_N", "theta_rad",
                                       "base_vel_m_s", "base_acc_m_s2"};
    for (int axial = 0; axial <= 1; ++axial) {
        bp_case c = paper_case(0.1, BP_CABLE_RIGID);
        c.axial_on = axial;
        c.axial_modes = 5;
        c.t_end_s = 2.0;
        bp_model *m = create(&c);
        if (!m) { CHECK("create", 0); continue; }
        int ok = m->ncols == 16 + axial;
        for (int k = 0; ok && k < m->ncols; ++k) {
            const char *w = (!axial && k >= 13) ? want[k + 1] : want[k];
            ok = !strcmp(m->cols[k], w);
        }
        CHECK(axial ? "history columns (axial)" : "history columns", ok);
        bp_run_result r;
        if (!run(&c, m, &r)) {
            /* comoving start: the mass moves with the base, at rest relative to it */
            CHECK_ABS("comoving: theta(0) = 0", bp_table_at(&r.history, 0, m->ncols - 3), 0.0,
                      0.0);
            CHECK_REL("comoving: wL'(0) = f'(0)", bp_table_at(&r.history, 0, 6),
                      0.1 * (2 * M_PI * 0.4), 1e-12);
            /* the static tension: dTc(0) = 0 (rigid: T = mp (g + ...)), Q(0) = 0 */
            CHECK_ABS("static start: dTc(0) (N)", bp_table_at(&r.history, 0, 9), 0.0, 1e-12);
            if (axial) {   /* Tb_tip = T cos theta - mp g for the rigid cable */
                double worst = 0.0;
                for (long i = 0; i < r.history.nrows; ++i) {
                    double th = bp_table_at(&r.history, i, 14);
                    double T = bp_table_at(&r.history, i, 9) + 0.07 * 9.81;
                    worst = fmax(worst, fabs(bp_table_at(&r.history, i, 13) -
                                             (T * cos(th) - 0.07 * 9.81)));
                }
                CHECK_ABS("axial: Tb_tip = T cos(theta) - mp g (N)", worst, 0.0, 1e-12);
            }
            /* rigid: dQ = dTc sin(theta) exactly */
            double worst = 0.0;
            for (long i = 0; i < r.history.nrows; ++i)
                worst = fmax(worst, fabs(bp_table_at(&r.history, i, 10) -
                                         bp_table_at(&r.history, i, 9) *
                                             sin(bp_table_at(&r.history, i, m->ncols - 3))));
            CHECK_ABS("rigid: dQ = dTc sin(theta) (N)", worst, 0.0, 1e-12);
            /* shapes: w(lb) = wL, last point = yp */
            double x[2] = {0.0, 5.0}, w[2], yp;
            m->shape(m, 0.0, m->y0, 2, x, w, &yp);
            CHECK_ABS("shape: w(0) = f(0) at t = 0 (m)", w[0], 0.0, 1e-15);
            bp_run_result_free(&r);
        }
        bp_model_free(m);
    }
    bp_case c = paper_case(0.1, BP_CABLE_SPRING);
    c.enabled = 0;
    bp_model *m = NULL;
    char err[256];
    CHECK("pendulum.enabled = false is refused", coupled_create(&c, &m, err, sizeof err) == 2);
}

static void test_performance(void)
{
    bp_case c = paper_case(0.1, BP_CABLE_SPRING);
    bp_model *m = create(&c);
    bp_run_result r;
    if (!m || run(&c, m, &r)) {
        CHECK("Fig. 8 run", 0);
        bp_model_free(m);
        return;
    }
    int cphi = bp_table_col(&r.history, "phi_rad");
    double phi, t;
    bp_run_peak(&r.history, cphi, &phi, &t);
    printf("  Fig. 8 (a_b 0.1 m, spring, 10 modes, 20 s, rtol 1e-8): %.3f s, %ld steps, "
           "%ld RHS, %ld Jacobians (%s), max phi %.3f rad\n", r.wall_s, r.stats.steps,
           r.stats.rhs_evals, r.stats.jac_evals, r.stats.linear_solver, phi);
    /* the time is information only: speed targets live in make bench (docs/bench.md),
     * never in a timed unit test on a shared machine */
    CHECK("Fig. 8 spring run completes with a finite swing", isfinite(phi) && phi > 0.0);
    bp_run_result_free(&r);
    bp_model_free(m);
}

int main(void)
{
    bp_check_begin("coupled");
    test_jacobian();
    test_interface();
    test_small_amplitude(BP_GRAVITY_NONE);
    test_small_amplitude(BP_GRAVITY_HANGING);
    test_energy();
    test_large_swing();
    test_slack();
    test_distributed();
    test_solvers();
    test_initial_swing();
    test_performance();
    return bp_check_end();
}
