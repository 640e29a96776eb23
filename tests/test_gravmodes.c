/* test_gravmodes.c - the numerical eigensolver of the beam under its own weight
 * (gravmodes.h, docs/gravity.md §3) against independent results:
 *   1. T = 0: the closed-form eigenset of flexmodes.c (frequencies, shapes and their
 *      derivatives, N_jj, N_bj, Y_j), paper beam, lone beam and nondimensional points;
 *   2. convergence: the first 20 modes at the default basis against a much larger one;
 *   3. the hanging chain (EI -> 0, no pendulum): omega_n -> (j_{0,n}/2) sqrt(g/lb), the
 *      Bessel zeros tabulated in Abramowitz & Stegun Table 9.5, by extrapolation in
 *      gamma^(-1/2) (the clamp's bending layer);
 *   4. standing self-weight buckling at gamma = (9/4) j_{-1/3,1}^2 = 7.8373 (Greenhill),
 *      j_{-1/3,1} found here from the power series of J_{-1/3}; Euler's tip load pi^2/4;
 *   5. mass orthogonality and the Rayleigh quotient of each shape by composite Gauss
 *      quadrature of the shapes themselves (independent of the Ritz matrices);
 *   6. the natural end conditions the Ritz method only approaches: psi''(lb) = 0 and the
 *      end shear EI psi'''(lb) - T(lb) psi'(lb) = -mp omega^2 Y. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "modes/flexmodes.h"
#include "modes/gravmodes.h"
#include "support/check.h"
#include "support/quad.h"

static const bp_flex_params PAPER = {57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 1, BP_GRAVITY_NONE, 0};

static bp_flex_params with(bp_flex_params p, int pendulum, int gravity)
{
    p.pendulum = pendulum;
    p.gravity = gravity;
    return p;
}

/* 1. the numerical solver with T = 0 against the closed form */
static void check_vs_closed_form(const bp_flex_params *p, const char *what)
{
    const int n = 10;
    bp_flexmodes *c = NULL, *g = NULL;
    CHECK(what, bp_flexmodes_create(p, n, &c) == 0 && bp_gravmodes_create(p, n, 0, &g) == 0);
    if (!c || !g)
        return;
    double ew = 0, en = 0, eb = 0, ep = 0, ey = 0, es = 0, e3 = 0;
    for (int j = 0; j < n; ++j) {
        ew = fmax(ew, fabs(g->omega_rad_s[j] / c->omega_rad_s[j] - 1.0));
        en = fmax(en, fabs(g->Njj_kg[j] / c->Njj_kg[j] - 1.0));
        eb = fmax(eb, fabs(g->Nbj_kg[j] - c->Nbj_kg[j]) / sqrt(c->Njj_kg[j] * p->length_m *
                                                               p->mass_per_length_kg_m));
        ep = fmax(ep, fabs(g->Nbj_paper_kg[j] - c->Nbj_paper_kg[j]) /
                          sqrt(c->Njj_kg[j] * p->length_m * p->mass_per_length_kg_m));
        /* Y against the closed form's psi(lb)/(1 - w~^2) away from w~ = 1 (its own Y, from
         * the third derivative at the tip, loses ~1e-10 on the tiny Y of high modes) */
        double wt = c->w_tilde[j], yc = c->psi_tip[j] / (1.0 - wt * wt);
        if (p->pendulum && j < 6 && fabs(1.0 - wt * wt) > 0.1)
            ey = fmax(ey, fabs(g->Y_m[j] / yc - 1.0));
        if (p->pendulum && j < 3)
            ey = fmax(ey, fabs(g->Y_m[j] / c->Y_m[j] - 1.0));
        for (int k = 0; k < 4; ++k) {
            /* derivative k scaled by its natural size (kappa_j / lb)^k */
            double sc = pow(c->kappa[j] / p->length_m, k);
            for (int i = 0; i <= 16; ++i) {
                double x = p->length_m * i / 16.0;
                double d = fabs(bp_flexmodes_psi(g, j, x, k) - bp_flexmodes_psi(c, j, x, k));
                if (k < 3)
                    es = fmax(es, d / sc);
                else
                    e3 = fmax(e3, d / sc);
            }
        }
    }
    printf("  (%s)\n", what);
    CHECK_ABS("T = 0: omega_j numerical vs closed form, 10 modes (rel)", ew, 0.0, 1e-10);
    CHECK_ABS("T = 0: N_jj (rel)", en, 0.0, 1e-10);
    CHECK_ABS("T = 0: N_bj corrected (rel to sqrt(N_jj mb lb))", eb, 0.0, 1e-10);
    CHECK_ABS("T = 0: N_bj paper form", ep, 0.0, 1e-10);
    CHECK_ABS("T = 0: Y_j, modes 1-6 (rel)", ey, 0.0, 1e-10);
    CHECK_ABS("T = 0: psi^(k), k = 0..2, 17 points (rel to (kappa/lb)^k)", es, 0.0, 1e-10);
    /* the third derivative differentiates the series once more: round-off grows ~ N^2 */
    CHECK_ABS("T = 0: psi''', 17 points (rel to (kappa/lb)^3)", e3, 0.0, 2e-9);
    bp_flexmodes_free(c);
    bp_flexmodes_free(g);
}

/* 2. the default basis against one 60 terms larger, 20 modes */
static void check_convergence(const bp_flex_params *p, const char *what)
{
    const int n = 20;
    int nb = bp_gravmodes_basis_size(p, n);
    bp_flexmodes *a = NULL, *b = NULL;
    CHECK(what, nb > 0 && bp_gravmodes_create(p, n, nb, &a) == 0 &&
                    bp_gravmodes_create(p, n, nb + 60, &b) == 0);
    if (!a || !b)
        return;
    double e = 0, es = 0;
    for (int j = 0; j < n; ++j) {
        e = fmax(e, fabs(a->omega_rad_s[j] / b->omega_rad_s[j] - 1.0));
        es = fmax(es, fabs(bp_flexmodes_psi(a, j, 0.61 * p->length_m, 0) -
                           bp_flexmodes_psi(b, j, 0.61 * p->length_m, 0)));
    }
    printf("  (%s: basis %d vs %d, gamma = %.4g, tip load %.4g)\n", what, nb, nb + 60,
           a->gamma, a->tip_load);
    CHECK_ABS("first 20 omega_j converged (rel)", e, 0.0, 1e-9);
    CHECK_ABS("first 20 psi_j(0.61 lb) converged", es, 0.0, 1e-8);
    bp_flexmodes_free(a);
    bp_flexmodes_free(b);
}

/* 3. hanging chain */
static void check_hanging_chain(void)
{
    static const double j0[3] = {2.404825557695773, 5.520078110286311, 8.653727912911012};
    static const double tol[3] = {1e-7, 1e-6, 2e-5};
    const double gam[3] = {1e6, 1e7, 1e8};
    double w[3][3] = {{0}}, raw[3] = {0};
    for (int i = 0; i < 3; ++i) {
        /* lb = mb = g = 1, EI = 1/gamma */
        bp_flex_params p = {1.0 / gam[i], 1.0, 1.0, 0.0, 1.0, 1.0, 0, BP_GRAVITY_HANGING, 0};
        bp_flexmodes *m = NULL;
        CHECK("hanging chain modes", bp_flexmodes_create(&p, 3, &m) == 0);
        for (int j = 0; m && j < 3; ++j)
            w[i][j] = m->omega_rad_s[j];
        raw[i] = m ? m->omega_rad_s[0] / (j0[0] / 2.0) - 1.0 : NAN;
        bp_flexmodes_free(m);
    }
    CHECK("chain: omega_1 error falls like gamma^(-1/2) (ratio ~ sqrt 10)",
          raw[0] > 0 && raw[1] > 0 && fabs(raw[0] / raw[1] - sqrt(10.0)) < 0.1 &&
              fabs(raw[1] / raw[2] - sqrt(10.0)) < 0.1);
    for (int j = 0; j < 3; ++j) {
        /* quadratic extrapolation in x = gamma^(-1/2) to x = 0 (Lagrange) */
        double e = 0;
        for (int i = 0; i < 3; ++i) {
            double l = 1;
            for (int k = 0; k < 3; ++k)
                if (k != i)
                    l *= -pow(gam[k], -0.5) / (pow(gam[i], -0.5) - pow(gam[k], -0.5));
            e += l * w[i][j];
        }
        CHECK_REL("hanging chain omega_n = (j0n/2) sqrt(g/lb) (extrapolated)", e,
                  j0[j] / 2.0, tol[j]);
    }
}

/* J_nu(x) by its power series (x < 4 here: 40 terms are plenty). */
static double bessel_j(double nu, double x)
{
    double s = 0.0;
    for (int m = 0; m < 40; ++m)
        s += (m % 2 ? -1.0 : 1.0) * pow(0.5 * x, 2.0 * m + nu) / (tgamma(m + 1.0) *
                                                                   tgamma(m + nu + 1.0));
    return s;
}

/* 4. buckling: Greenhill and Euler */
static void check_buckling(void)
{
    double a = 1.0, b = 2.5;           /* J_{-1/3}: first zero ~ 1.8663 */
    for (int it = 0; it < 100; ++it) {
        double m = 0.5 * (a + b);
        if ((bessel_j(-1.0 / 3.0, a) > 0) == (bessel_j(-1.0 / 3.0, m) > 0))
            a = m;
        else
            b = m;
    }
    double gamma_c = 2.25 * a * a;
    CHECK_REL("Greenhill constant (9/4) j^2 = 7.8373", gamma_c, 7.8373, 1e-5);
    bp_flex_params p = with(PAPER, 0, BP_GRAVITY_STANDING);
    double EIc;
    CHECK("critical EI", bp_gravmodes_critical_EI(&p, &EIc) == 0);
    CHECK_REL("standing lone beam buckles at gamma = (9/4) j_{-1/3,1}^2",
              p.mass_per_length_kg_m * p.g_m_s2 * pow(p.length_m, 3) / EIc, gamma_c, 1e-9);
    /* a weightless beam with the tip load only: Euler, P_c = pi^2 EI / (4 lb^2) */
    bp_flex_params q = with(PAPER, 1, BP_GRAVITY_STANDING);
    q.mass_per_length_kg_m = 1e-9;
    CHECK("critical EI (tip load)", bp_gravmodes_critical_EI(&q, &EIc) == 0);
    CHECK_REL("tip load only: Euler EI_c = 4 mp g lb^2 / pi^2", EIc,
              4.0 * q.mass_kg * q.g_m_s2 * q.length_m * q.length_m / (M_PI * M_PI), 1e-6);
    /* above / below the critical EI: refused / accepted with a soft first mode */
    bp_flexmodes *m = NULL;
    p.EI_Nm2 = EIc = 0.0;
    bp_flex_params r = with(PAPER, 1, BP_GRAVITY_STANDING);
    CHECK("critical EI (paper, standing)", bp_gravmodes_critical_EI(&r, &EIc) == 0 &&
                                               EIc > r.EI_Nm2);
    printf("  paper beam standing: EI = %.4g N m^2 < critical %.6g N m^2\n", r.EI_Nm2, EIc);
    CHECK("the standing paper beam is refused (buckled)", bp_flexmodes_create(&r, 3, &m) == -2);
    r.EI_Nm2 = EIc * 0.999;
    CHECK("0.999 EI_c refused", bp_flexmodes_create(&r, 3, &m) == -2);
    r.EI_Nm2 = EIc * 1.001;
    CHECK("1.001 EI_c accepted", bp_flexmodes_create(&r, 3, &m) == 0);
    bp_flexmodes *h = NULL;
    r.gravity = BP_GRAVITY_NONE;
    bp_flexmodes_create(&r, 3, &h);
    if (m && h) {
        int soft = 0;                 /* a beam mode far below its weightless value */
        for (int j = 0; j < 3; ++j)
            soft |= m->omega_rad_s[j] < 0.1 * h->omega_rad_s[1];
        CHECK("near buckling one mode goes soft", soft);
    }
    bp_flexmodes_free(m);
    bp_flexmodes_free(h);
}

/* 5 + 6: orthogonality, Rayleigh quotient and natural end conditions by quadrature */
static void check_energy(const bp_flex_params *p, const char *what)
{
    const int n = 8, panels = 40, nq = panels * QUAD_GL_N;
    bp_flexmodes *m = NULL;
    CHECK(what, bp_flexmodes_create(p, n, &m) == 0);
    if (!m)
        return;
    double *r = malloc(nq * sizeof(double)), *w = malloc(nq * sizeof(double));
    quad_composite(p->length_m, panels, r, w);
    const double L = p->length_m, mb = p->mass_per_length_kg_m, g = p->g_m_s2;
    const double mp = p->pendulum ? p->mass_kg : 0.0, sg = p->gravity == BP_GRAVITY_STANDING
                                                                ? -1.0 : 1.0;
    const double mt = p->pendulum || p->tip_weight ? p->mass_kg : 0.0;   /* tip load */
    double orth = 0, rq = 0, njj = 0, m2 = 0, shear = 0;
    for (int i = 0; i < n; ++i) {
        double Kii = 0;
        for (int j = 0; j <= i; ++j) {
            double Mij = mp * m->Y_m[i] * m->Y_m[j];
            for (int q = 0; q < nq; ++q)
                Mij += w[q] * mb * bp_flexmodes_psi(m, i, r[q], 0) *
                       bp_flexmodes_psi(m, j, r[q], 0);
            if (j < i)
                orth = fmax(orth, fabs(Mij) / sqrt(m->Njj_kg[i] * m->Njj_kg[j]));
            else
                njj = fmax(njj, fabs(Mij / m->Njj_kg[i] - 1.0));
        }
        for (int q = 0; q < nq; ++q) {
            double T = sg * (mt * g + mb * g * (L - r[q]));
            double d1 = bp_flexmodes_psi(m, i, r[q], 1), d2 = bp_flexmodes_psi(m, i, r[q], 2);
            Kii += w[q] * (p->EI_Nm2 * d2 * d2 + T * d1 * d1);
        }
        double gap = m->Y_m[i] - m->psi_tip[i];
        Kii += p->pendulum ? mp * g / p->cable_length_m * gap * gap : 0.0;
        double w2 = m->omega_rad_s[i] * m->omega_rad_s[i];
        rq = fmax(rq, fabs(Kii / (w2 * m->Njj_kg[i]) - 1.0));
        if (i < 3) {
            /* natural conditions, scaled by the size of their terms */
            double b = sqrt(m->omega_rad_s[i] * sqrt(mb / p->EI_Nm2));
            m2 = fmax(m2, fabs(bp_flexmodes_psi(m, i, L, 2)) / (b * b));
            double TL = sg * mt * g;
            double s3 = p->EI_Nm2 * bp_flexmodes_psi(m, i, L, 3) -
                        TL * bp_flexmodes_psi(m, i, L, 1);
            double ref = p->EI_Nm2 * b * b * b;
            shear = fmax(shear, fabs(s3 + mp * w2 * m->Y_m[i]) / ref);
        }
    }
    printf("  (%s, gamma = %.4g, tip load %.4g)\n", what, m->gamma, m->tip_load);
    CHECK_ABS("mass orthogonality mb int psi_i psi_j + mp Y_i Y_j (8 modes)", orth, 0, 1e-11);
    CHECK_ABS("N_jj by quadrature (rel)", njj, 0, 1e-11);
    CHECK_ABS("Rayleigh quotient (EI psi''^2 + T psi'^2 + spring)/N_jj = omega^2", rq, 0,
              1e-11);
    CHECK_ABS("natural condition psi''(lb) = 0 (modes 1-3, rel b^2)", m2, 0, 1e-8);
    CHECK_ABS("end shear EI psi''' - T psi' = -mp omega^2 Y (modes 1-3)", shear, 0, 1e-7);
    free(r);
    free(w);
    bp_flexmodes_free(m);
}

int main(void)
{
    bp_check_begin("gravmodes");
    bp_flex_params nd;
    check_vs_closed_form(&PAPER, "paper beam-pendulum");
    check_vs_closed_form(&(bp_flex_params){57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 0, 0, 0}, "lone beam");
    bp_flex_params_nd(0.5, 5.0, &nd);
    check_vs_closed_form(&nd, "kappa_o = 0.5, mu_r = 5");
    bp_flex_params_nd(6.0, 50.0, &nd);
    check_vs_closed_form(&nd, "kappa_o = 6, mu_r = 50");

    check_convergence(&(bp_flex_params){57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 1, BP_GRAVITY_HANGING, 0},
                      "paper hanging");
    check_convergence(&(bp_flex_params){57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 0, BP_GRAVITY_HANGING, 0},
                      "lone hanging");
    check_convergence(&(bp_flex_params){200.0, 5.0, 0.7, 0.07, 5.0, 9.81, 1,
                                        BP_GRAVITY_STANDING, 0}, "standing, EI 200");
    bp_flex_params_nd_gravity(10.0, 50.0, 1.0, BP_GRAVITY_HANGING, &nd);
    check_convergence(&nd, "kappa_o = 10, mu_r = 50 hanging");
    bp_flex_params_nd_gravity(20.0, 5.0, 0.5, BP_GRAVITY_HANGING, &nd);
    check_convergence(&nd, "kappa_o = 20, mu_r = 5, lc = lb/2 hanging");

    check_hanging_chain();
    check_buckling();

    check_energy(&(bp_flex_params){57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 1, BP_GRAVITY_HANGING, 0},
                 "paper hanging");
    check_energy(&(bp_flex_params){57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 0, BP_GRAVITY_HANGING, 0},
                 "lone hanging");
    check_energy(&(bp_flex_params){200.0, 5.0, 0.7, 0.07, 5.0, 9.81, 1, BP_GRAVITY_STANDING, 0},
                 "standing, EI 200");
    /* the coupled model's beam: no pendulum unknown, its weight still at the tip */
    check_energy(&(bp_flex_params){57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 0, BP_GRAVITY_HANGING, 1},
                 "lone hanging with the tip weight");
    return bp_check_end();
}
