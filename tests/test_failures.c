/* test_failures.c - failure handling through the library entry points: what
 * the command line cannot reach or cannot observe.  tests/test_failures.sh covers the CLI
 * side (exit codes, messages, files left behind, unwritable outputs, signals).
 *
 *   - a NaN from the right-hand side (a model's rhs wrapped to write NaN, or to return a
 *     fatal error, from t = 0.35 s on; BDF and Adams): bp_run returns 3, the message names
 *     the CVODE flag, the time reached (where it happened) and a hint;
 *   - CV_TOO_MUCH_ACC: unreachable from a case file (rtol >= 1e-14 keeps CVODE's tolsf =
 *     uround/rtol <= 0.022 < 1; a 20-mode run at rtol = 1e-14, atol = 1e-300 succeeds),
 *     so the message and hint are checked on the driver itself with rtol = 1e-20;
 *   - max_steps too small, for every model type that exists;
 *   - degenerate physics: kappa_o exactly at a coalescence point (a cantilever root), a
 *     mode exactly at w~ = 1 (the pole of the pendulum's equivalent tip mass, kappa_o =
 *     a clamped-pinned root), the base driven exactly at omega_o, the base driven exactly
 *     at a flexural resonance and within two ulps of it: each is computed correctly
 *     (BDF at rtol 1e-10 against the closed form) or refused with a clear message.
 *   - a NaN from the right-hand side stops BDF and Adams at once (< 2000 steps), naming
 *     the time of the first non-finite value (the breaker of solver.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/case.h"
#include "modes/flexmodes.h"
#include "models/model.h"
#include "run/run.h"
#include "ode/solver.h"
#include "support/check.h"

static const char base_ini[] =
    "[beam]\nEI_Nm2 = 57.4\nlength_m = 5\nmass_per_length_kg_m = 0.7\n"
    "[pendulum]\nmass_kg = 0.07\nlength_m = 5\ng_m_s2 = 9.81\n"
    "[cable]\nEA_N = 44.5\ndensity_kg_m3 = 1100\narea_m2 = 7.0686e-6\nmodes = 6\n"
    "[axial]\nmodes = 6\n"
    "[base]\namplitude_m = 0.01\nfrequency_hz = 0.4\ndecay_1_s = 0.3\n"
    "[model]\ntype = linear\nflex_modes = 6\ndelay_s = 0.001\n"
    "[solver]\nrtol = 1e-8\natol = 1e-12\nt_end_s = 1\n"
    "[output]\ndt_s = 0.1\n";

static char base_path[512];
static void write_base(void)
{
    const char *dir = getenv("TMPDIR");
    snprintf(base_path, sizeof base_path, "%s/bpsim-failures-XXXXXX", dir && *dir ? dir : "/tmp");
    int fd = mkstemp(base_path);
    if (fd < 0 || write(fd, base_ini, sizeof base_ini - 1) != (ssize_t)(sizeof base_ini - 1)) {
        perror("bpsim test_failures: temporary case file");
        exit(2);
    }
    close(fd);
}

/* Load the base case with overrides; returns 0 or prints the error. */
static int load(bp_case *c, int n, const char *const *set)
{
    bp_case_error err;
    if (bp_case_load(base_path, n, set, 0, c, &err)) {
        printf("  (load: ");
        bp_case_error_print(&err, stdout);
        printf(")\n");
        return -1;
    }
    return 0;
}

/* ---- a NaN from the right-hand side -------------------------------------------------- */

static struct {
    bp_rhs_fn rhs;
    void *user;
    double t_bad;
    int mode;          /* 0: write NaN and return 0; -1: return -1 (fatal)          */
    double first_bad;  /* first time the wrapper misbehaved                          */
} wrap;

static int nan_rhs(double t, const double *y, double *ydot, void *user)
{
    (void)user;
    int rc = wrap.rhs(t, y, ydot, wrap.user);
    if (rc || t < wrap.t_bad)
        return rc;
    if (!(wrap.first_bad <= t))
        wrap.first_bad = t;
    if (wrap.mode == 0) {
        ydot[0] = NAN;
        return 0;
    }
    return wrap.mode;
}

static double time_in_message(const char *msg)
{
    const char *p = strstr(msg, " at t = ");
    double t;
    return p && sscanf(p, " at t = %lf", &t) == 1 ? t : NAN;
}

/* The NaN runs are given max_steps = 20000 per output interval: with a RHS that returns
 * NaN from t = 0.35 on, CVODE otherwise creeps towards 0.35 with ever smaller steps
 * ("t + h = t") and burns the default 1e8 steps per interval before it gives up. */
static void test_rhs_nan(const char *method, int mode, const char *want_flag,
                         const char *want_hint)
{
    char m_set[64];
    snprintf(m_set, sizeof m_set, "solver.method=%s", method);
    const char *set[] = {m_set, "solver.max_steps=20000"};
    bp_case c;
    bp_model *m = NULL;
    char err[1024] = "", what[200];
    const char *kind = mode == 0 ? "NaN" : "fatal error";
    if (load(&c, 2, set) || bp_model_create(&c, &m, err, sizeof err)) {
        CHECK("NaN-RHS case builds", 0);
        return;
    }
    wrap.rhs = m->ode.rhs;
    wrap.user = m->ode.user;
    wrap.t_bad = 0.35;
    wrap.mode = mode;
    wrap.first_bad = NAN;
    m->ode.rhs = nan_rhs;
    bp_run_result r;
    int rc = bp_run(&c, m, &r, err, sizeof err);
    printf("  %s, RHS %s from t = 0.35 s: rc %d after %ld steps: %s\n", method, kind, rc,
           r.stats.steps, err);
    snprintf(what, sizeof what, "%s, RHS %s: exit status 3", method, kind);
    CHECK(what, rc == 3);
    snprintf(what, sizeof what, "%s, RHS %s: message names a CVODE flag (%s)", method, kind,
             want_flag);
    CHECK(what, strstr(err, "CVODE failed with ") && strstr(err, want_flag));
    double t = time_in_message(err);
    snprintf(what, sizeof what, "%s, RHS %s: time reached %.6g s in [0.3, 0.35]", method, kind,
             t);
    CHECK(what, t >= 0.3 && t <= 0.35 + 1e-9);
    snprintf(what, sizeof what, "%s, RHS %s: a hint", method, kind);
    CHECK(what, strstr(err, "hint: ") != NULL);
    if (mode == 0) {
        snprintf(what, sizeof what, "%s, RHS NaN: fails at once (< 2000 steps) with the hint "
                 "'%s'", method, want_hint);
        CHECK(what, rc == 3 && r.stats.steps < 2000 && strstr(err, want_hint));
        double t_nan = 0.0;
        const char *p = strstr(err, "non-finite value at t = ");
        snprintf(what, sizeof what, "%s, RHS NaN: the message names when the first non-finite "
                 "value appeared (>= 0.35 s)", method);
        CHECK(what, p && sscanf(p, "non-finite value at t = %lf", &t_nan) == 1 &&
                        t_nan >= 0.35 && t_nan < 0.4);
    } else {
        snprintf(what, sizeof what, "%s, RHS %s: hint '%s'", method, kind, want_hint);
        CHECK(what, strstr(err, want_hint) != NULL);
    }
    bp_run_result_free(&r);
    bp_model_free(m);
}

/* ---- CV_TOO_MUCH_ACC ---------------------------------------------------------------- */

static void test_too_much_acc(void)
{
    /* from a case file: refused below the floor, and at the floor it just works */
    bp_case c;
    bp_case_error e;
    bp_case_defaults(&c);
    int rc = bp_case_set(&c, "solver.rtol=9e-15", &e);
    CHECK("solver.rtol = 9e-15 refused (floor 1e-14)", rc == 2 && strstr(e.message, "[1e-14, 1]"));
    const char *set[] = {"solver.rtol=1e-14", "solver.atol=1e-300", "solver.t_end_s=2",
                         "model.flex_modes=10"};
    bp_model *m = NULL;
    char err[1024] = "";
    if (!load(&c, 4, set) && !bp_model_create(&c, &m, err, sizeof err)) {
        bp_run_result r;
        rc = bp_run(&c, m, &r, err, sizeof err);
        printf("  rtol 1e-14, atol 1e-300, 10 modes, 2 s: rc %d %s (%ld steps)\n", rc, err,
               r.stats.steps);
        CHECK("rtol = 1e-14 with atol = 1e-300 runs (CV_TOO_MUCH_ACC unreachable from a case)",
              rc == 0);
        bp_run_result_free(&r);
    }
    /* on the driver itself: message and hint of CV_TOO_MUCH_ACC */
    if (m) {
        bp_solver_opts o = bp_solver_opts_from_case(&c);
        o.rtol = 1e-20;
        o.atol = 1e-300;
        bp_solver *s = NULL;
        double t = 0.0, *y = calloc((size_t)m->layout.n, sizeof(double));
        rc = bp_solver_create(&m->ode, &o, 0.0, m->y0, &s, err, sizeof err);
        CHECK("driver accepts rtol = 1e-20 (CVODE checks it while stepping)", rc == 0);
        if (!rc) {
            rc = bp_solver_advance(s, 0.5, 0, &t, y, err, sizeof err);
            printf("  driver, rtol 1e-20: rc %d: %s\n", rc, err);
            CHECK("rtol = 1e-20: CV_TOO_MUCH_ACC with the time reached",
                  rc < 0 && strstr(err, "CV_TOO_MUCH_ACC at t = "));
            CHECK("rtol = 1e-20: hint to raise the tolerances",
                  strstr(err, "hint: the tolerances are below what double precision allows") != NULL);
        }
        bp_solver_free(s);
        free(y);
        bp_model_free(m);
    }
}

/* ---- max_steps too small, every model ------------------------------------------------ */

static void test_max_steps(const char *type)
{
    char t_set[64];
    snprintf(t_set, sizeof t_set, "model.type=%s", type);
    const char *set[] = {t_set, "solver.max_steps=3"};
    bp_case c;
    bp_model *m = NULL;
    char err[1024] = "", what[160];
    if (load(&c, 2, set)) {
        CHECK("max_steps case loads", 0);
        return;
    }
    int rc = bp_model_create(&c, &m, err, sizeof err);
    if (rc == 2 && strstr(err, "not available")) {
        printf("  model %s: not available in this build (%s)\n", type, err);
        return;
    }
    if (rc) {
        CHECK("max_steps model builds", 0);
        return;
    }
    bp_run_result r;
    rc = bp_run(&c, m, &r, err, sizeof err);
    printf("  %s, max_steps = 3: rc %d: %s [%ld steps]\n", type, rc, err, r.stats.steps);
    int ok = rc == 3 && strstr(err, "CV_TOO_MUCH_WORK at t = ") &&
             strstr(err, "hint: raise solver.max_steps");
    snprintf(what, sizeof what, "%s model, max_steps = 3: exit 3, CV_TOO_MUCH_WORK, time, hint",
             type);
    CHECK(what, ok);
    bp_run_result_free(&r);
    bp_model_free(m);
}

/* ---- degenerate physics --------------------------------------------------------------- */

/* Run the case with BDF (rtol 1e-10) and with the closed form; return max |wL| of each and
 * the largest difference, or -1 if either fails. */
static int bdf_vs_exact(int n, const char *const *set, double *peak, double *diff,
                        char *err_exact, size_t errlen)
{
    const char *s[32];
    memcpy(s, set, (size_t)n * sizeof *s);
    bp_run_result r[2];
    int rc[2];
    for (int k = 0; k < 2; ++k) {
        int nk = n;
        s[nk++] = k ? "solver.method=exact" : "solver.method=bdf";
        s[nk++] = "solver.rtol=1e-10";
        s[nk++] = "solver.atol=1e-14";
        bp_case c;
        bp_model *m = NULL;
        char err[1024] = "";
        if (load(&c, nk, s) || bp_model_create(&c, &m, err, sizeof err)) {
            printf("  (build: %s)\n", err);
            if (k) bp_run_result_free(&r[0]);
            return -1;
        }
        rc[k] = bp_run(&c, m, &r[k], err, sizeof err);
        if (k && err_exact)
            snprintf(err_exact, errlen, "%s", err);
        if (rc[k] && !k)
            printf("  (bdf: %s)\n", err);
        bp_model_free(m);
    }
    int ret = -1;
    if (!rc[0] && !rc[1] && r[0].history.nrows == r[1].history.nrows) {
        double d = 0.0, p = 0.0;
        for (long i = 0; i < r[0].history.nrows; ++i) {
            double a = bp_table_at(&r[0].history, i, 2), b = bp_table_at(&r[1].history, i, 2);
            d = fmax(d, fabs(a - b));
            p = fmax(p, fabs(a));
            if (!isfinite(a) || !isfinite(b))
                d = INFINITY;
        }
        *peak = p;
        *diff = d;
        ret = 0;
    } else if (!rc[0] && rc[1]) {
        ret = 1;   /* BDF ran, the closed form refused */
    }
    bp_run_result_free(&r[0]);
    bp_run_result_free(&r[1]);
    return ret;
}

static void test_degenerate_modes(void)
{
    /* kappa_o exactly at the first cantilever root: the bracket of interlacing ends at
     * w~ = 1 exactly; mu_r = 50 and mu_r = 1e9 (nearly decoupled: roots at 1 -+ 1e-5) */
    double kc = bp_cantilever_root(1);
    CHECK_REL("cantilever root 1 = 1.875104068711961", kc, 1.875104068711961, 1e-15);
    static const double mus[] = {50.0, 1e9};
    for (int k = 0; k < 2; ++k) {
        bp_flexmodes *m = NULL;
        int rc = bp_flexmodes_create_nd(kc, mus[k], 4, &m);
        char what[160];
        snprintf(what, sizeof what, "kappa_o at the coalescence point, mu_r = %g: eigenset", mus[k]);
        CHECK(what, rc == 0 && m);
        if (rc)
            continue;
        printf("  kappa_o = %.16g, mu_r = %g: w~ = %.15g, %.15g, %.15g\n", kc, mus[k],
               m->w_tilde[0], m->w_tilde[1], m->w_tilde[2]);
        snprintf(what, sizeof what, "mu_r = %g: w~_1 < 1 < w~_2, finite Y, N", mus[k]);
        int ok = m->w_tilde[0] < 1.0 && m->w_tilde[1] > 1.0 && m->w_tilde[1] < m->w_tilde[2];
        for (int j = 0; j < 4; ++j)
            ok = ok && isfinite(m->Y_m[j]) && isfinite(m->Njj_kg[j]) && m->Njj_kg[j] > 0 &&
                 isfinite(m->Nbj_kg[j]);
        CHECK(what, ok);
        bp_flexmodes_free(m);
    }
    /* kappa_o at the first clamped-pinned root (tan k = tanh k): G(1) = 0, a mode sits
     * exactly at the pendulum frequency, the tip is a node of it */
    double kp = 3.926602312047919;
    bp_flexmodes *m = NULL;
    int rc = bp_flexmodes_create_nd(kp, 50.0, 4, &m);
    CHECK("kappa_o = clamped-pinned root: eigenset", rc == 0);
    if (!rc) {
        int j1 = -1;
        for (int j = 0; j < 4; ++j)
            if (fabs(m->w_tilde[j] - 1.0) < 1e-9)
                j1 = j;
        printf("  kappa_o = %.16g: w~ = %.15g, %.15g, %.15g; tip of the w~ = 1 mode %.3g\n",
               kp, m->w_tilde[0], m->w_tilde[1], m->w_tilde[2], j1 >= 0 ? m->psi_tip[j1] : NAN);
        CHECK("a mode at w~ = 1 (1e-9) with a tip node (|psi(lb)| < 1e-6) and finite Y, N",
              j1 >= 0 && fabs(m->psi_tip[j1]) < 1e-6 && isfinite(m->Y_m[j1]) &&
                  m->Njj_kg[j1] > 0 && isfinite(m->Nbj_kg[j1]));
        bp_flexmodes_free(m);
    }
}

static void test_degenerate_runs(void)
{
    char k_set[64], f_set[64], err[1024];
    double peak, diff;
    struct {
        const char *what;
        const char *s[4];
        int n;
    } cases[] = {
        {"kappa_o at the coalescence point (1.875104068711961)",
         {"beam.kappa_o=1.875104068711961", "solver.t_end_s=5"}, 2},
        {"kappa_o at the coalescence point, mu_r = 1e9",
         {"beam.kappa_o=1.875104068711961", "beam.mu_r=1e9", "solver.t_end_s=5"}, 3},
        {"a mode at w~ = 1 (kappa_o = 3.926602312047919)",
         {"beam.kappa_o=3.926602312047919", "solver.t_end_s=5"}, 2},
        {"a mode at w~ = 1, base stops at 0.5 s, damped",
         {"beam.kappa_o=3.926602312047919", "base.duration_s=0.5", "beam.damping_ratio=0.02",
          "solver.t_end_s=5"}, 4},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        int rc = bdf_vs_exact(cases[i].n, cases[i].s, &peak, &diff, err, sizeof err);
        char what[200];
        snprintf(what, sizeof what, "%s: BDF = closed form (%.2g of max |wL| = %.3g m)",
                 cases[i].what, rc ? NAN : diff / peak, rc ? NAN : peak);
        CHECK(what, rc == 0 && diff <= 1e-6 * peak && peak > 0);
    }
    (void)k_set;

    /* the base driven exactly at omega_o (the pole of the equivalent tip mass) */
    bp_case c;
    if (load(&c, 0, NULL))
        return;
    snprintf(f_set, sizeof f_set, "base.frequency_hz=%.17g", bp_case_omega_o(&c) / (2 * M_PI));
    const char *s1[] = {f_set, "base.decay_1_s=0", "solver.t_end_s=5"};
    int rc = bdf_vs_exact(3, s1, &peak, &diff, err, sizeof err);
    char what[200];
    snprintf(what, sizeof what, "base driven at omega_o: BDF = closed form (%.2g of %.3g m)",
             rc ? NAN : diff / peak, rc ? NAN : peak);
    CHECK(what, rc == 0 && diff <= 1e-6 * peak);

    /* the base driven exactly at the first flexural resonance, undamped, no decay */
    bp_flex_params fp;
    bp_case_flex_params(&c, 1, 0, &fp);
    bp_flexmodes *m;
    if (bp_flexmodes_create(&fp, c.flex_modes, &m)) {
        CHECK("eigenset of the base case", 0);
        return;
    }
    double f_res = m->omega_rad_s[0] / (2 * M_PI);
    bp_flexmodes_free(m);
    snprintf(f_set, sizeof f_set, "base.frequency_hz=%.17g", f_res);
    const char *s2[] = {f_set, "base.decay_1_s=0", "solver.t_end_s=5"};
    rc = bdf_vs_exact(3, s2, &peak, &diff, err, sizeof err);
    printf("  exactly at resonance: %s\n", rc == 1 ? err : rc == 0 ? "closed form ran" : "?");
    CHECK("exactly at resonance: the closed form is refused with a clear message, BDF runs",
          (rc == 1 && strstr(err, "resonant") && strstr(err, "use solver.method = bdf")) ||
              (rc == 0 && diff <= 1e-6 * peak));
    /* two ulps away: the closed form must be right or refused */
    snprintf(f_set, sizeof f_set, "base.frequency_hz=%.17g", nextafter(nextafter(f_res, 1), 1));
    rc = bdf_vs_exact(3, s2, &peak, &diff, err, sizeof err);
    printf("  two ulps from resonance: rc %d, max |wL| %.6g m, closed form off by %.3g m\n", rc,
           rc ? NAN : peak, rc ? NAN : diff);
    CHECK("two ulps from resonance: closed form = BDF (1e-6) or refused",
          rc == 1 || (rc == 0 && diff <= 1e-6 * peak));
}

int main(void)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    bp_check_begin("failures");
    write_base();

    printf("# a NaN from the right-hand side\n");
    test_rhs_nan("bdf", 0, "CV_", "right-hand side");
    test_rhs_nan("adams", 0, "CV_", "right-hand side");
    test_rhs_nan("bdf", -1, "RHSFUNC", "right-hand side failed");

    printf("# impossible tolerances\n");
    test_too_much_acc();

    printf("# max_steps too small\n");
    test_max_steps("linear");
    test_max_steps("cable");
    test_max_steps("axial");
    test_max_steps("delayed");

    printf("# degenerate physics\n");
    test_degenerate_modes();
    test_degenerate_runs();

    unlink(base_path);
    return bp_check_end();
}
