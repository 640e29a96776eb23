/* test_fe_vs_modal.c - the modal beam-pendulum model against the independent finite-
 * element model of tests/support/fe_beam.c (Hermite cubics, consistent mass, pendulum
 * spring mp g/lc, Newmark + Richardson in time, no modal superposition).
 *
 * 1. Frequencies: FE with 120 elements against the closed-form roots, 1e-5 relative
 *    (Hermite cubics converge like h^4; measured errors are ~1e-9).
 * 2. The N_bj question of docs/models.md §3, decided by the FE transient (paper case, comoving
 *    start, 0-20 s).  Measured on this machine (max over t of |modal - FE| / max|FE|):
 *        corrected N_bj = mb int psi + mp Y_j :  wL 1.9e-5,  yp 6.0e-7
 *        Eq. (16) as printed (mb int psi)     :  wL 1.7e-1,  yp 2.0e-1
 *    The printed projection treats the pendulum mass as if it did not move with the base:
 *    it misses 17-20 % of the response.  The test asserts the corrected form
 *    within 1e-3 (10 modes + static correction) and the printed one off by more than 10%.
 * 3. The impulsive "rest" start (Eq. 18) against the time-exact FE solution: the pendulum
 *    (dominated by the first dyad) within 1e-3 (measured 1.3e-5); the tip, where the
 *    impulsive start leaves every mode ringing, within 1e-2 (measured 2.1e-3).
 * 4. A free swing (model.initial_angle_rad = 0.05 rad, no base motion, released from rest
 *    with the beam undeformed) against the FE model's own free vibration from the same
 *    physical state, exact in time by superposing all FE modes (u(t) = sum_k phi_k
 *    phi_k^T M u0 cos(w_k t); nothing shared with the continuum modes but the physics):
 *    by the closed form and by BDF (20 modes, 40 elements), yp within 1e-6 and wL within
 *    1e-3 of their maxima (measured 3.9e-8 and 2.9e-5; the tip carries the truncated
 *    point-load response of the modes beyond the 20 kept).  Projecting lc theta0 instead
 *    of lc sin(theta0) would be off by theta0^2/6 = 4e-4 in yp.
 * 5. The beam's own weight (docs/gravity.md): the FE model with the geometric stiffness of
 *    T(x) = +-(mp g + mb g (lb - x)) against the numerical eigenset (frequencies of the
 *    paper beam hanging, the lone beam hanging and a standing beam, 1e-5) and the paper
 *    case hanging against the FE transient (Newmark + Richardson): wL and yp within 1e-3,
 *    while the weightless modal run misses it by far more. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "io/case.h"
#include "modes/flexmodes.h"
#include "models/model.h"
#include "run/run.h"
#include "support/check.h"
#include "support/fe_beam.h"
#include "support/paper_case.h"

#define NT 201   /* every 0.1 s over 0..20 s */

/* the paper case (support/paper_case.h), time-exact, output every 0.1 s */
static bp_case paper_case(int paper_nb, bp_initial_state init)
{
    bp_case c = bp_test_paper_case(BP_MODEL_LINEAR, 0.01);
    c.dt_s = 0.1;
    c.method = BP_METHOD_EXACT;
    c.paper_nb = paper_nb;
    c.initial_state = init;
    return c;
}

/* max |modal - fe| / max |fe| for wL (col 2) and yp (col 4) */
static void compare(const bp_case *c, const double *wl_fe, const double *yp_fe, double *e_wl,
                    double *e_yp)
{
    bp_model *m;
    bp_run_result r;
    char err[256];
    *e_wl = *e_yp = INFINITY;
    if (bp_model_create(c, &m, err, sizeof err) || bp_run(c, m, &r, err, sizeof err)) {
        printf("  modal run failed: %s\n", err);
        return;
    }
    double ew = 0, ey = 0, sw = 0, sy = 0;
    for (int i = 0; i < NT && i < r.history.nrows; ++i) {
        ew = fmax(ew, fabs(bp_table_at(&r.history, i, 2) - wl_fe[i]));
        ey = fmax(ey, fabs(bp_table_at(&r.history, i, 4) - yp_fe[i]));
        sw = fmax(sw, fabs(wl_fe[i]));
        sy = fmax(sy, fabs(yp_fe[i]));
    }
    *e_wl = ew / sw;
    *e_yp = ey / sy;
    bp_run_result_free(&r);
    bp_model_free(m);
}

int main(void)
{
    bp_check_begin("fe_vs_modal");
    const double wb = 2 * M_PI * 0.4;

    /* 1. frequencies */
    {
        fe_beam_params fp = {57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 1, 120, 0};
        fe_beam *fe;
        double w_fe[6];
        CHECK("fe create", fe_beam_create(&fp, &fe) == 0);
        CHECK("fe modes", fe_beam_modes(fe, 6, w_fe, NULL) == 0);
        bp_flex_params p = {57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 1, BP_GRAVITY_NONE, 0};
        bp_flexmodes *m;
        bp_flexmodes_create(&p, 6, &m);
        for (int j = 0; j < 6; ++j)
            CHECK_REL("FE frequency = closed-form root", w_fe[j], m->omega_rad_s[j], 1e-5);
        bp_flexmodes_free(m);
        fe_beam_free(fe);
        fp.pendulum = 0;
        fe_beam_create(&fp, &fe);
        fe_beam_modes(fe, 4, w_fe, NULL);
        p.pendulum = 0;
        bp_flexmodes_create(&p, 4, &m);
        for (int j = 0; j < 4; ++j)
            CHECK_REL("FE lone-beam frequency = cantilever root", w_fe[j], m->omega_rad_s[j],
                      1e-5);
        bp_flexmodes_free(m);
        fe_beam_free(fe);
    }

    double t[NT], wl[NT], yp[NT];
    for (int i = 0; i < NT; ++i)
        t[i] = 0.1 * i;

    /* 2. N_bj decided by the FE transient (comoving) */
    {
        fe_beam_params fp = {57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 1, 20, 0};
        fe_beam *fe;
        fe_beam_create(&fp, &fe);
        CHECK("fe transient (Newmark + Richardson)",
              fe_beam_base_transient(fe, 0.01, wb, 0.3, 0, 1e-3, NT, t, wl, yp) == 0);
        fe_beam_free(fe);
        double ew, ey, pw, py;
        bp_case c = paper_case(0, BP_INIT_COMOVING);
        compare(&c, wl, yp, &ew, &ey);
        c = paper_case(1, BP_INIT_COMOVING);
        compare(&c, wl, yp, &pw, &py);
        printf("  corrected N_bj: wL %.2e yp %.2e | printed Eq. (16): wL %.2e yp %.2e\n", ew, ey,
               pw, py);
        CHECK_ABS("corrected N_bj: wL matches FE (rel)", ew, 0.0, 1e-3);
        CHECK_ABS("corrected N_bj: yp matches FE (rel)", ey, 0.0, 1e-3);
        CHECK("printed Eq. (16) N_bj misses the FE response by > 10%", pw > 0.1 && py > 0.1);
    }

    /* 3. rest start against the time-exact FE solution */
    {
        fe_beam_params fp = {57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 1, 40, 0};
        fe_beam *fe;
        fe_beam_create(&fp, &fe);
        CHECK("fe transient (modal, exact in time)",
              fe_beam_base_transient_modal(fe, 0.01, wb, 0.3, 1, NT, t, wl, yp) == 0);
        fe_beam_free(fe);
        double ew, ey;
        bp_case c = paper_case(0, BP_INIT_REST);
        compare(&c, wl, yp, &ew, &ey);
        printf("  rest start: wL %.2e yp %.2e\n", ew, ey);
        CHECK_ABS("rest start: yp matches FE (rel)", ey, 0.0, 1e-3);
        CHECK_ABS("rest start: wL matches FE (rel, high modes ring)", ew, 0.0, 1e-2);
    }

    /* 4. free swing from an initial angle against the FE free vibration */
    {
        const double th0 = 0.05, lc = 5.0;
        fe_beam_params fp = {57.4, 5.0, 0.7, 0.07, lc, 9.81, 1, 40, 0};
        fe_beam *fe;
        CHECK("fe create (free swing)", fe_beam_create(&fp, &fe) == 0);
        int nd = fe_beam_ndof(fe);
        double *w = malloc((size_t)nd * sizeof(double)), *V = malloc((size_t)nd * nd * sizeof(double));
        CHECK("fe all modes", w && V && fe_beam_modes(fe, nd, w, V) == 0);
        /* u0: the mass displaced by lc sin(th0), the beam undeformed; modal amplitudes
         * c_k = phi_k^T M u0 = M(:, pend) . phi_k lc sin(th0) */
        for (int i = 0; i < NT; ++i)
            wl[i] = yp[i] = 0.0;
        for (int k = 0; k < nd && w && V; ++k) {
            const double *phi = V + (size_t)k * nd;
            double ck = 0.0;
            for (int r = 0; r < nd; ++r)
                ck += fe->M[(size_t)fe->pend * nd + r] * phi[r];
            ck *= lc * sin(th0);
            for (int i = 0; i < NT; ++i) {
                double cs = cos(w[k] * t[i]);
                wl[i] += ck * phi[fe->tip] * cs;
                yp[i] += ck * phi[fe->pend] * cs;
            }
        }
        free(w);
        free(V);
        fe_beam_free(fe);
        for (int method = 0; method < 2; ++method) {
            bp_case c = paper_case(0, BP_INIT_COMOVING);
            c.amplitude_m = 0.0;
            c.flex_modes = 20;
            c.initial_angle_rad = th0;
            if (method) {
                c.method = BP_METHOD_BDF;
                c.rtol = 1e-10;
                c.atol = 1e-14;
            }
            double ew, ey;
            compare(&c, wl, yp, &ew, &ey);
            printf("  free swing from %g rad (%s): wL %.2e yp %.2e\n", th0,
                   method ? "BDF" : "closed form", ew, ey);
            CHECK_ABS(method ? "free swing (BDF): yp matches the FE free vibration (rel)"
                             : "free swing (closed form): yp matches the FE free vibration (rel)",
                      ey, 0.0, 1e-6);
            CHECK_ABS(method ? "free swing (BDF): wL matches the FE free vibration (rel)"
                             : "free swing (closed form): wL matches the FE free vibration (rel)",
                      ew, 0.0, 1e-3);
        }
    }
    /* 5. gravity */
    {
        struct { const char *what; double EI; int pend, grav; } v[] = {
            {"paper beam hanging", 57.4, 1, 1}, {"lone beam hanging", 57.4, 0, 1},
            {"standing beam, EI 200 N m^2", 200.0, 1, 2}};
        for (int k = 0; k < 3; ++k) {
            fe_beam_params fp = {v[k].EI, 5.0, 0.7, 0.07, 5.0, 9.81, v[k].pend, 120, v[k].grav};
            bp_flex_params p = {v[k].EI, 5.0, 0.7, 0.07, 5.0, 9.81, v[k].pend, v[k].grav, 0};
            fe_beam *fe = NULL;
            bp_flexmodes *m = NULL;
            double w_fe[6], e = 0.0;
            int ok = fe_beam_create(&fp, &fe) == 0 && fe_beam_modes(fe, 6, w_fe, NULL) == 0 &&
                     bp_flexmodes_create(&p, 6, &m) == 0;
            for (int j = 0; ok && j < 6; ++j)
                e = fmax(e, fabs(w_fe[j] / m->omega_rad_s[j] - 1.0));
            char what[128];
            snprintf(what, sizeof what, "%s: FE (geometric stiffness) = gravmodes, 6 modes",
                     v[k].what);
            CHECK_ABS(what, ok ? e : NAN, 0.0, 1e-5);
            bp_flexmodes_free(m);
            fe_beam_free(fe);
        }
        fe_beam_params fp = {57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 1, 40, 1};
        fe_beam *fe;
        fe_beam_create(&fp, &fe);
        CHECK("fe transient with gravity (Newmark + Richardson)",
              fe_beam_base_transient(fe, 0.01, wb, 0.3, 0, 1e-3, NT, t, wl, yp) == 0);
        fe_beam_free(fe);
        double ew, ey, nw, ny;
        bp_case c = paper_case(0, BP_INIT_COMOVING);
        c.gravity = BP_GRAVITY_HANGING;
        compare(&c, wl, yp, &ew, &ey);
        c.gravity = BP_GRAVITY_NONE;
        compare(&c, wl, yp, &nw, &ny);
        printf("  hanging paper case against the FE transient: wL %.2e yp %.2e "
               "(the weightless modes: wL %.2e yp %.2e)\n", ew, ey, nw, ny);
        CHECK_ABS("hanging: wL matches the FE transient with geometric stiffness (rel)", ew,
                  0.0, 1e-3);
        CHECK_ABS("hanging: yp matches the FE transient with geometric stiffness (rel)", ey,
                  0.0, 1e-3);
        CHECK("the weightless modes miss the hanging FE response by > 10%", nw > 0.1 && ny > 0.1);
    }
    return bp_check_end();
}
