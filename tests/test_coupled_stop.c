/* test_coupled_stop.c - the coupled model at the base stop t_s, where the base velocity
 * jumps (docs/coupled-model.md (18)).  Paper parameters (support/paper_case.h) unless
 * stated.
 *
 * 1. Momentum: across at_break the generalised momenta of the truncated system, computed
 *    here from their definition p = dT/dq' (q = a_j, theta, e_k, the cable nodes; T the
 *    absolute kinetic energy, a_j' = b_j' - N~_j f', X', Z' of the mass), are conserved
 *    to round-off for the rigid cable (with and without the axial bar), the spring and
 *    the distributed cable (whose pivot node rides on the tip), at a swinging state; the
 *    positions do not move.  The former rule (b', theta' continuous) misses p_a by
 *    mp psi_j(lb) kappa f'(t_s-), 3e-3 of N_bj f'.
 * 2. Convergence in the mode count: rigid cable, a_b = 0.3 m, 0.25 Hz, stop at t_s = 2 s
 *    (f = 0, f' = -0.46 m/s); the largest difference of yp and wL after the stop from a
 *    40-mode run, with 10 and 20 modes.  Measured 5.5e-5, 1.7e-5 (yp) and 2.9e-4, 4.7e-5
 *    (wL) of their peaks; the former rule gives 3.9e-3, 1.3e-3 and 1.6e-3, 5.1e-4, every
 *    one above its bound.
 * 3. The warning: a coupled run with cable.model = rigid and a base-velocity jump says
 *    so once (the jump in m/s); not the spring or distributed cable, not a stop after the
 *    base has come to rest, not a stop after t_end. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "excite/base.h"
#include "io/case.h"
#include "models/coupled.h"
#include "models/model.h"
#include "run/run.h"
#include "support/check.h"
#include "support/paper_case.h"

static bp_model *create(bp_case *c)
{
    char err[512];
    bp_model *m = NULL;
    if (bp_test_validate(c) || bp_model_create(c, &m, err, sizeof err)) {
        printf("create: %s\n", err);
        return NULL;
    }
    return m;
}

/* The stop case: paper beam and cable, base a_b at freq_hz, stop at ts_s. */
static bp_case stop_case(bp_cable_model cm, double ab, double freq_hz, double ts_s,
                         double t_end_s)
{
    bp_case c = bp_test_paper_case(BP_MODEL_COUPLED, ab);
    c.cable_model = cm;
    c.frequency_hz = freq_hz;
    c.duration_s = ts_s;
    c.t_end_s = t_end_s;
    return c;
}

/* ---- 1. generalised momenta across the jump --------------------------------------- */

typedef struct {
    int n;
    double p[128];
} momenta;

/* p = dT/dq' of the truncated system at (t, y), from the definitions (docs (14a), (18)):
 * beam T = 1/2 mb lb f'^2 + f' sum N_bj a_j' + 1/2 sum N_jj a_j'^2, the rigid rod's mass
 * at X = wL + lc sin(theta), Z = zt + lc cos(theta), the pivot node m0 at (wL, zt), the
 * bar 1/2 sum N_k e_k'^2 with zt = sum phi_k e_k, cable nodes m_i r_i'. */
static void momenta_of(const bp_case *c, bp_model *m, double t, const double *y,
                       double fd, momenta *P)
{
    const bp_flexmodes *fm = m->flex;
    const bp_layout *L = &m->layout;
    double X, Z, Xd, Zd;
    bp_coupled_mass_state(m, t, y, &X, &Z, &Xd, &Zd, NULL);
    int rigid = c->cable_model == BP_CABLE_RIGID;
    int N = c->cable_model == BP_CABLE_SPRING ? 1 : c->segments;
    double mc = c->cable_model == BP_CABLE_DISTRIBUTED
                    ? c->cable_density_kg_m3 * c->area_m2 * c->cable_length_m : 0.0;
    double m0 = mc / (2.0 * N);
    double wLd = fd, ztd = 0.0;
    int na = c->axial_on ? c->axial_modes : 0;
    for (int j = 0; j < fm->n; ++j)
        wLd += fm->psi_tip[j] * (y[bp_v(L, BP_BLK_FLEX, j)] - fm->Nbj_kg[j] / fm->Njj_kg[j] * fd);
    for (int k = 0; k < na; ++k)
        ztd += (k % 2 ? -1.0 : 1.0) * y[bp_v(L, BP_BLK_AXIAL, k)];
    P->n = 0;
    for (int j = 0; j < fm->n; ++j) {
        double ad = y[bp_v(L, BP_BLK_FLEX, j)] - fm->Nbj_kg[j] / fm->Njj_kg[j] * fd;
        double tip = rigid ? c->mass_kg * Xd : m0 * wLd;
        P->p[P->n++] = fm->Nbj_kg[j] * fd + fm->Njj_kg[j] * ad + fm->psi_tip[j] * tip;
    }
    for (int k = 0; k < na; ++k) {
        double phi = k % 2 ? -1.0 : 1.0, Nk = 0.5 * c->mass_per_length_kg_m * c->length_m;
        double tip = rigid ? c->mass_kg * Zd : m0 * ztd;
        P->p[P->n++] = Nk * y[bp_v(L, BP_BLK_AXIAL, k)] + phi * tip;
    }
    int mo = L->off[BP_BLK_MASS];
    if (rigid) {
        double th = y[mo], lc = c->cable_length_m;
        P->p[P->n++] = c->mass_kg * lc * (cos(th) * Xd - sin(th) * Zd);
    } else {
        /* the cable nodes are coordinates of their own, p_i = m_i r_i': their states
         * (MASS then CHAIN, x, z, x', z' each) must not change */
        for (int i = mo; i < L->n && P->n < 128; ++i)
            P->p[P->n++] = y[i];
    }
}

static void test_momentum(void)
{
    struct { const char *name; bp_cable_model cm; int axial; } v[] = {
        {"rigid", BP_CABLE_RIGID, 0},
        {"rigid + bar", BP_CABLE_RIGID, 1},
        {"spring", BP_CABLE_SPRING, 0},
        {"distributed (6)", BP_CABLE_DISTRIBUTED, 0},
    };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i) {
        bp_case c = stop_case(v[i].cm, 0.3, 0.25, 2.0, 4.0);
        c.segments = 6;
        c.axial_on = v[i].axial;
        c.axial_modes = 2;
        bp_model *m = create(&c);
        if (!m) {
            CHECK(v[i].name, 0);
            continue;
        }
        int n = m->layout.n;
        double *y = malloc((size_t)n * sizeof(double)), *y1 = malloc((size_t)n * sizeof(double));
        /* a swinging, deformed state: the cable at 0.3 rad turning at 0.2 rad/s, every
         * flexural mode displaced and moving */
        bp_coupled_set_swing(m, 0.3, 0.2);
        memcpy(y, m->y0, (size_t)n * sizeof(double));
        for (int j = 0; j < c.flex_modes; ++j) {
            y[bp_q(&m->layout, BP_BLK_FLEX, j)] += 0.01 / (j + 1);
            y[bp_v(&m->layout, BP_BLK_FLEX, j)] += 0.02 * (j % 2 ? -1.0 : 1.0) / (j + 1);
        }
        memcpy(y1, y, (size_t)n * sizeof(double));
        double ts = c.duration_s, fd;
        bp_base b = {.amplitude_m = c.amplitude_m, .omega_b_rad_s = 2.0 * M_PI * c.frequency_hz,
                     .decay_1_s = c.decay_1_s, .duration_s = INFINITY};
        bp_base_eval(&b, ts, NULL, &fd, NULL);
        momenta p0, p1;
        momenta_of(&c, m, ts, y, fd, &p0);
        m->at_break(m, 0, ts, y1);
        momenta_of(&c, m, ts, y1, 0.0, &p1);
        /* scale: the clamp's impulse on the first mode */
        double scale = fabs(m->flex->Nbj_kg[0] * fd), err = 0.0, dpos = 0.0;
        for (int k = 0; k < p0.n; ++k)
            err = fmax(err, fabs(p1.p[k] - p0.p[k]));
        for (int j = 0; j < c.flex_modes; ++j)
            dpos = fmax(dpos, fabs(y1[bp_q(&m->layout, BP_BLK_FLEX, j)] -
                                   y[bp_q(&m->layout, BP_BLK_FLEX, j)]));
        int mo = m->layout.off[BP_BLK_MASS];
        dpos = fmax(dpos, fabs(y1[mo] - y[mo]));
        char what[160];
        snprintf(what, sizeof what, "%s: generalised momenta across the stop (%d), / |N_b1 "
                 "f'(t_s-)|", v[i].name, p0.n);
        CHECK_ABS(what, err / scale, 0.0, 1e-12);
        snprintf(what, sizeof what, "%s: positions continuous across the stop", v[i].name);
        CHECK_ABS(what, dpos, 0.0, 0.0);
        free(y);
        free(y1);
        bp_model_free(m);
    }
}

/* ---- 2. convergence in the mode count --------------------------------------------- */

static int run_modes(int modes, bp_run_result *r)
{
    bp_case c = stop_case(BP_CABLE_RIGID, 0.3, 0.25, 2.0, 5.0);
    c.flex_modes = modes;
    c.rtol = 1e-9;
    c.dt_s = 0.01;
    bp_model *m = create(&c);
    char err[512];
    int rc = m ? bp_run(&c, m, r, err, sizeof err) : -1;
    if (rc)
        printf("run (%d modes): %s\n", modes, m ? err : "create failed");
    bp_model_free(m);
    return rc;
}

/* max over t > ts of |a - ref| / max |ref| in column name */
static double err_after(const bp_table *a, const bp_table *ref, const char *name, double ts)
{
    int k = bp_table_col(ref, name);
    double e = 0.0, s = 0.0;
    for (long i = 0; i < ref->nrows && i < a->nrows; ++i) {
        double t = bp_table_at(ref, i, 0), v = bp_table_at(ref, i, k);
        s = fmax(s, fabs(v));
        if (t > ts)
            e = fmax(e, fabs(bp_table_at(a, i, k) - v));
    }
    return e / s;
}

static void test_convergence(void)
{
    int modes[3] = {10, 20, 40};
    bp_run_result r[3];
    int ok = 1;
    for (int i = 0; i < 3; ++i)
        ok = !run_modes(modes[i], &r[i]) && ok;
    CHECK("rigid-cable stop runs (10, 20, 40 modes)", ok);
    if (ok) {
        double y10 = err_after(&r[0].history, &r[2].history, "yp_m", 2.0);
        double y20 = err_after(&r[1].history, &r[2].history, "yp_m", 2.0);
        double w10 = err_after(&r[0].history, &r[2].history, "wL_m", 2.0);
        double w20 = err_after(&r[1].history, &r[2].history, "wL_m", 2.0);
        printf("  after the stop, of max |.|: yp %.3g (10 modes), %.3g (20); wL %.3g, %.3g\n",
               y10, y20, w10, w20);
        CHECK_ABS("yp after the stop, 10 modes vs 40, of max |yp|", y10, 0.0, 2e-4);
        CHECK_ABS("yp after the stop, 20 modes vs 40, of max |yp|", y20, 0.0, 6e-5);
        CHECK_ABS("wL after the stop, 10 modes vs 40, of max |wL|", w10, 0.0, 6e-4);
        CHECK_ABS("wL after the stop, 20 modes vs 40, of max |wL|", w20, 0.0, 1.5e-4);
    }
    for (int i = 0; i < 3; ++i)
        bp_run_result_free(&r[i]);
}

/* ---- 3. the warning ------------------------------------------------------------------ */

static void test_warning(void)
{
    struct { const char *name; bp_cable_model cm; double decay, ts, t_end; int warn; } v[] = {
        {"rigid, velocity jump", BP_CABLE_RIGID, 0.3, 2.0, 3.0, 1},
        {"spring, velocity jump", BP_CABLE_SPRING, 0.3, 2.0, 3.0, 0},
        {"distributed, velocity jump", BP_CABLE_DISTRIBUTED, 0.3, 2.0, 3.0, 0},
        {"rigid, stop after the base came to rest (f' = 3.8e-11 a_b w_b)", BP_CABLE_RIGID, 3.0,
         8.0, 9.0, 0},
        {"rigid, stop after t_end", BP_CABLE_RIGID, 0.3, 4.0, 3.0, 0},
        {"rigid, no stop", BP_CABLE_RIGID, 0.3, INFINITY, 3.0, 0},
    };
    for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i) {
        bp_case c = stop_case(v[i].cm, 0.3, 0.25, v[i].ts, v[i].t_end);
        c.decay_1_s = v[i].decay;
        c.segments = 4;
        c.dt_s = 0.1;
        c.rtol = 1e-6;
        bp_model *m = create(&c);
        bp_run_result r;
        char err[512], what[200];
        int rc = m ? bp_run(&c, m, &r, err, sizeof err) : -1;
        int n = 0, named = 0;
        for (int k = 0; !rc && k < r.n_warnings; ++k)
            if (strstr(r.warnings[k], "cable.model = rigid")) {
                ++n;
                double fd;
                bp_base b = {.amplitude_m = c.amplitude_m,
                             .omega_b_rad_s = 2.0 * M_PI * c.frequency_hz,
                             .decay_1_s = c.decay_1_s, .duration_s = INFINITY};
                bp_base_eval(&b, c.duration_s, NULL, &fd, NULL);
                char jump[64];
                snprintf(jump, sizeof jump, "jumps by %.4g m/s", -fd);
                named = strstr(r.warnings[k], jump) != NULL;
            }
        snprintf(what, sizeof what, "%s: %s", v[i].name,
                 v[i].warn ? "warned once, naming the jump in m/s" : "no warning");
        CHECK(what, rc == 0 && (v[i].warn ? n == 1 && named : n == 0));
        if (!rc)
            bp_run_result_free(&r);
        bp_model_free(m);
    }
}

int main(void)
{
    bp_check_begin("coupled model at the base stop");
    test_momentum();
    test_warning();
    test_convergence();
    return bp_check_end();
}
