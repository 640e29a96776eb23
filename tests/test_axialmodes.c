/* test_axialmodes.c - checks of the coupled bar + cable + mass extensional modes
 * (src/modes/axialmodes.c) against independent results: the boundary conditions evaluated from the
 * shapes, the rigid-bar limit (the cable-alone spectrum of src/modes/cablemodes.c, itself checked in
 * test_cablemodes) and its first-order perturbation, quadrature of the defining integrals, and
 * a finite-element bar + cable + mass model (linear 2-node elements, consistent mass) solved
 * with LAPACKE_dsygv and by Sturm (LDL^T inertia) counts over 10 .. 1e5 rad/s.  One line per
 * check; exit status 1 if any check fails. */
#include "modes/axialmodes.h"
#include "modes/cablemodes.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "support/fe_bar.h"
#include "support/quad.h"
#include "support/tally.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* docs/models.md §1 parameters */
#define EB     2.0e11
#define RHO_B  7850.0
#define MB     0.7
#define LB     5.0
#define EA_C   44.5
#define RHO_C  1100.0
#define AREA_C 7.0686e-6
#define LC     5.0
#define MP     0.07

static tally checks; /* this test's count of checks and failures */

static void check(const char *name, double err, double tol)
{
    tally_err(&checks, name, err, tol);
}

static void check_int(const char *name, long got, long want)
{
    tally_int(&checks, name, got, want);
}

static bp_axial_params params(double mp)
{
    bp_axial_params p = {EB, RHO_B, MB, LB, EA_C, RHO_C, AREA_C, LC, mp, 0};
    return p;
}

static double mp_for_ratio(double gamma) { return RHO_C * AREA_C * LC / gamma; }

/* ---------------------------------------------------------------- FE chain ------------- */
/* Clamped at node 0; nb uniform bar elements on [0, lb], then nc uniform cable elements on
 * [0, lc] (junction node shared), point mass mp at the last node (support/fe_bar.h). */
static fe_bar_chain fe_make(double mp, int nb, int nc)
{
    fe_bar_chain f = {EB * MB / RHO_B, MB, LB, EA_C, RHO_C * AREA_C, LC, mp, nb, nc};
    return f;
}

/* ---------------------------------------------------------------- root accuracy ------- */
/* Tip residual R(w) = EcAc psi_c'(lc) - mp w^2 psi_c(lc) of the unnormalised shape of
 * docs/models.md §5 (C1 = 1, C4 = sin(kb lb), C3 = beta cos(kb lb)), which satisfies the ODEs, the
 * clamp and both junction conditions identically: R(w) = 0 is the frequency equation.
 * Evaluated in long double from the definitions, independently of the library. */
static long double tip_residual_ld(const bp_axial_params *p, long double w)
{
    long double Ab = (long double) p->bar_mass_per_length_kg_m / p->bar_density_kg_m3;
    long double EbAb = (long double) p->bar_E_Pa * Ab, EcAc = p->cable_EA_N;
    long double cb = sqrtl((long double) p->bar_E_Pa / p->bar_density_kg_m3);
    long double cc = sqrtl(EcAc / ((long double) p->cable_density_kg_m3 * p->cable_area_m2));
    long double kb = w / cb, kc = w / cc, beta = EbAb * kb / (EcAc * kc);
    long double C3 = beta * cosl(kb * p->bar_length_m), C4 = sinl(kb * p->bar_length_m);
    long double th = kc * p->cable_length_m;
    long double u = C3 * sinl(th) + C4 * cosl(th), du = kc * (C3 * cosl(th) - C4 * sinl(th));
    return EcAc * du - (long double) p->mass_kg * w * w * u;
}

/* w R'(w) by a long-double central difference (relative step 1e-9). */
static long double tip_residual_slope_ld(const bp_axial_params *p, long double w)
{
    long double h = 1e-9L * w;
    return w * (tip_residual_ld(p, w + h) - tip_residual_ld(p, w - h)) / (2.0L * h);
}

/* ---------------------------------------------------------------- tests ---------------- */
static void test_shapes(double mp, int n)
{
    bp_axial_params p = params(mp);
    bp_axialmodes *m = NULL;
    if (bp_axialmodes_create(&p, n, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    printf("shapes satisfy Eq. (33c-f), mp = %.3g kg, %d modes:\n", mp, n);
    double EAb = m->bar_EA_N, edisp = 0.0, eforce = 0.0, etip = 0.0, emax = 0.0, ode = 0.0;
    double eroot = 0.0;
    int ascending = 1;
    for (int j = 0; j < n; j++) {
        double w = m->omega_rad_s[j], ub0, ubL, dubL, uc0, duc0, ucL, ducL, d2;
        if (j > 0 && !(w > m->omega_rad_s[j - 1])) ascending = 0;
        bp_axialmodes_psi_b(m, j, 0.0, 0, &ub0);
        bp_axialmodes_psi_b(m, j, LB, 0, &ubL);
        bp_axialmodes_psi_b(m, j, LB, 1, &dubL);
        bp_axialmodes_psi_c(m, j, 0.0, 0, &uc0);
        bp_axialmodes_psi_c(m, j, 0.0, 1, &duc0);
        bp_axialmodes_psi_c(m, j, LC, 0, &ucL);
        bp_axialmodes_psi_c(m, j, LC, 1, &ducL);
        edisp = fmax(edisp, fabs(ub0) + fabs(ubL - uc0));
        eforce =
            fmax(eforce, fabs(EAb * dubL - EA_C * duc0) / (fabs(EAb * dubL) + fabs(EA_C * duc0)));
        /* Root accuracy: the long-double Newton correction |R/(w R')| relative to w. */
        long double Rl = tip_residual_ld(&p, w), Sl = tip_residual_slope_ld(&p, w);
        eroot = fmax(eroot, (double) fabsl(Rl / Sl));
        /* Eq. (33f) homogeneous, EcAc u_c'(lc) = mp w^2 u_c(lc), from the library's shapes:
         * its residual must be what a change of w by a few ulp produces, i.e. at most
         * 16 eps |w R'(w)| scaled by the shape normalisation C1. */
        double Rapi = EA_C * ducL - mp * w * w * ucL;
        etip = fmax(etip, fabs(Rapi) / (m->C1[j] * (double) fabsl(Sl)) / DBL_EPSILON);
        /* ODEs: EA psi'' + w^2 rhoA psi = 0 at an interior point */
        bp_axialmodes_psi_c(m, j, 0.3 * LC, 2, &d2);
        bp_axialmodes_psi_c(m, j, 0.3 * LC, 0, &uc0);
        ode =
            fmax(ode, fabs(EA_C * d2 + w * w * RHO_C * AREA_C * uc0) / (EA_C * fabs(d2) + 1e-300));
        /* normalisation: max |psi| over bar + cable = 1 (sampled, 4001 points each) */
        double mx = 0.0, v;
        for (int i = 0; i <= 4000; i++) {
            bp_axialmodes_psi_b(m, j, LB * i / 4000.0, 0, &v);
            mx = fmax(mx, fabs(v));
            bp_axialmodes_psi_c(m, j, LC * i / 4000.0, 0, &v);
            mx = fmax(mx, fabs(v));
        }
        /* samples kl/4000 apart in phase miss a peak by at most 1 - cos(kl/8000) */
        double kl = fmax(m->kb_lb[j], m->kc_lc[j]), miss = 0.5 * pow(kl / 4000.0, 2);
        emax = fmax(emax, fmax(mx - 1.0, 1.0 - mx - miss));
    }
    check_int("frequencies strictly ascending", ascending, 1);
    check("psi_eb(0) = 0 and psi_eb(lb) = psi_ec(0) (abs)", edisp, 1e-15);
    check("EbAb psi_eb'(lb) = EcAc psi_ec'(0) (rel)", eforce, 1e-14);
    check("roots: long-double Newton step |R/(w R')| (rel to omega)", eroot, 2.0 * DBL_EPSILON);
    check("tip EcAc psi'(lc) = mp w^2 psi(lc): |R|/(C1 |w R'|), in ulps of omega", etip, 16.0);
    check("cable ODE EcAc psi'' + w^2 rhoA psi = 0 (rel)", ode, 1e-13);
    check("max |psi| over bar + cable = 1 (sampled)", fmax(emax, 0.0), 1e-12);
    bp_axialmodes_free(m);
}

/* Rigid bar: the spectrum tends to the cable-alone spectrum.  First-order perturbation: the
 * bar acts on the cable's base as a support of dynamic stiffness Kb(w) = EbAb kb cot(kb lb);
 * making a rigid support compliant changes lambda = w^2 by d lambda = -F^2/(Kb N_c) with F =
 * EcAc psi_c'(0) the support force of the cable mode psi_c and N_c its generalised mass. */
static void test_rigid_bar(double mp, double Escale)
{
    bp_axial_params p = params(mp);
    p.bar_E_Pa *= Escale;
    bp_cable_params cp = {EA_C, RHO_C, AREA_C, LC, mp, 0};
    bp_axialmodes *a = NULL;
    bp_cablemodes *c = NULL;
    if (bp_axialmodes_create(&p, 25, &a) != 0 || bp_cablemodes_create(&cp, 25, &c) != 0) {
        check("create", 1, 0);
        bp_axialmodes_free(a);
        bp_cablemodes_free(c);
        return;
    }
    double e = 0.0, ep = 0.0, shift = 0.0;
    double EAb = a->bar_EA_N, cb = a->bar_wave_speed_m_s;
    int npert = 0;
    for (int j = 0; j < 25; j++) {
        double wc = c->omega_rad_s[j], wa = a->omega_rad_s[j];
        e = fmax(e, fabs(wa / wc - 1.0));
        double kb = wc / cb, Kb = EAb * kb / tan(kb * LB);
        if (kb * LB < 1.0) { /* well below the first bar resonance (pi/2) */
            double F = EA_C * c->k_rad_m[j], dl_pred = -F * F / (Kb * c->Njj_kg[j]);
            double dl = (wa - wc) * (wa + wc);
            ep = fmax(ep, fabs(dl / dl_pred - 1.0));
            shift = fmax(shift, fabs(dl_pred) / (wc * wc));
            npert++;
        }
    }
    char name[160];
    double g = RHO_C * AREA_C * LC / mp;
    if (Escale > 1.0) {
        snprintf(name, sizeof name, "Eb x %.0e, gamma = %.3g: 25 omega vs cable-alone (max rel)",
                 Escale, g);
        /* relative shift ~ (EcAc lb)/(EbAb lc) = 2.5e-6/Escale; allow 10x */
        check(name, e, 10.0 * 2.5e-6 / Escale + 1e-14);
    } else {
        printf("    nominal Eb: omega_axial/omega_cable - 1 up to %.3e (cable modes 1..25)\n", -e);
    }
    if (npert > 0 && Escale <= 1e3) { /* beyond, the shift itself is near round-off */
        snprintf(name, sizeof name,
                 "Eb x %.0e, gamma = %.3g: shift vs first-order -F^2/(Kb N) (%d modes)", Escale, g,
                 npert);
        /* the neglected second-order terms are O(shift) relative; the difference w_a - w_c
         * carries a round-off of ~eps/shift relative */
        check(name, ep, 10.0 * shift + 100.0 * DBL_EPSILON / fmax(shift, 1e-300));
    }
    bp_axialmodes_free(a);
    bp_cablemodes_free(c);
}

static void test_integrals(double mp, int n)
{
    bp_axial_params p = params(mp);
    bp_axialmodes *m = NULL;
    if (bp_axialmodes_create(&p, n, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    printf("integrals by Gauss-Legendre quadrature (bar 50, cable 300 panels x %d), mp = %.3g kg, "
           "%d modes:\n",
           QUAD_GL_N, mp, n);
    const int Pb = 50, Pc = 300, Qb = Pb * QUAD_GL_N, Qc = Pc * QUAD_GL_N;
    double *xb = malloc(sizeof(double) * Qb), *wb = malloc(sizeof(double) * Qb);
    double *rc = malloc(sizeof(double) * Qc), *wc = malloc(sizeof(double) * Qc);
    double *pb = malloc(sizeof(double) * Qb * n), *pc = malloc(sizeof(double) * Qc * n);
    double *tip = malloc(sizeof(double) * n), *Mjj = malloc(sizeof(double) * n);
    double *Rt = malloc(sizeof(double) * n);
    quad_composite(LB, Pb, xb, wb);
    quad_composite(LC, Pc, rc, wc);
    double rAb = MB, rAc = RHO_C * AREA_C, EAb = m->bar_EA_N;
    /* shapes evaluated from their definition (docs/models.md §5) and the stored coefficients */
    for (int j = 0; j < n; j++) {
        for (int q = 0; q < Qb; q++) pb[j * Qb + q] = m->C1[j] * sin(m->kb_rad_m[j] * xb[q]);
        for (int q = 0; q < Qc; q++)
            pc[j * Qc + q] =
                m->C3[j] * sin(m->kc_rad_m[j] * rc[q]) + m->C4[j] * cos(m->kc_rad_m[j] * rc[q]);
        double dtip;
        bp_axialmodes_psi_c(m, j, LC, 0, &tip[j]);
        bp_axialmodes_psi_c(m, j, LC, 1, &dtip);
        Rt[j] = EA_C * dtip - mp * m->omega_rad_s[j] * m->omega_rad_s[j] * tip[j];
        double sb = 0.0, sc = 0.0;
        for (int q = 0; q < Qb; q++) sb += wb[q] * pb[j * Qb + q] * pb[j * Qb + q];
        for (int q = 0; q < Qc; q++) sc += wc[q] * pc[j * Qc + q] * pc[j * Qc + q];
        Mjj[j] = rAb * sb + rAc * sc + mp * tip[j] * tip[j];
    }
    /* The shapes satisfy the ODEs, clamp and junction conditions exactly and the tip condition
     * up to R_j = EcAc psi_j'(lc) - mp w_j^2 psi_j(lc) (w_j is a double; R_j is at the ulp
     * level, checked above).  Green's identity for a(u, v) = int EA u'v' then gives exactly
     *     (w_i^2 - w_j^2) <psi_i, psi_j>_M = R_j psi_i(lc) - R_i psi_j(lc),
     * which with a heavy tip mass (mp ~ 4e4 kg) is ~1e-10 of sqrt(N_ii N_jj).  We check the
     * inner product against this prediction to 1e-12, and report the raw value. */
    double eorth = 0.0, eraw = 0.0, eN = 0.0, eNp = 0.0, eNb = 0.0, eid = 0.0, edes = 0.0;
    double u_tip = LB / EAb + LC / EA_C;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < i; j++) {
            double sb = 0.0, sc = 0.0;
            for (int q = 0; q < Qb; q++) sb += wb[q] * pb[i * Qb + q] * pb[j * Qb + q];
            for (int q = 0; q < Qc; q++) sc += wc[q] * pc[i * Qc + q] * pc[j * Qc + q];
            double s = rAb * sb + rAc * sc + mp * tip[i] * tip[j];
            double wi2 = m->omega_rad_s[i] * m->omega_rad_s[i],
                   wj2 = m->omega_rad_s[j] * m->omega_rad_s[j];
            double pred = (Rt[j] * tip[i] - Rt[i] * tip[j]) / (wi2 - wj2);
            eraw = fmax(eraw, fabs(s) / sqrt(Mjj[i] * Mjj[j]));
            eorth = fmax(eorth, fabs(s - pred) / sqrt(Mjj[i] * Mjj[j]));
        }
        eN = fmax(eN, fabs(Mjj[i] - m->Njj_kg[i]) / Mjj[i]);
        /* N_ebj with u_bs = x/EbAb, u_cs = lb/EbAb + r/EcAc (Eq. 36); errors relative to the
         * sum of absolute values of all terms (the round-off scale of the cancelling sum) */
        double sp = 0.0, sa = 0.0;
        for (int q = 0; q < Qb; q++) {
            double t = rAb * wb[q] * xb[q] / EAb * pb[i * Qb + q];
            sp += t;
            sa += fabs(t);
        }
        for (int q = 0; q < Qc; q++) {
            double t = rAc * wc[q] * (LB / EAb + rc[q] / EA_C) * pc[i * Qc + q];
            sp += t;
            sa += fabs(t);
        }
        double mass = mp * (LB / EAb + LC / EA_C) * tip[i], corr = sp + mass,
               scale = sa + fabs(mass);
        eNp = fmax(eNp, fabs(m->Nbj_paper_s2[i] - sp) / sa);
        eNb = fmax(eNb, fabs(m->Nbj_corrected_s2[i] - corr) / scale);
        /* integrating by parts, exactly: w^2 N_ebj = psi(lc) - u_cs(lc) R_j (docs/models.md §5's
         * w^2 N_ebj = psi(lc) at an exact root) */
        double w2 = m->omega_rad_s[i] * m->omega_rad_s[i];
        eid = fmax(eid, fabs(w2 * corr - (tip[i] - u_tip * Rt[i])) / (w2 * scale));
        edes = fmax(edes, fabs(w2 * corr - tip[i]) / (w2 * scale));
    }
    printf("    raw max |<psi_i, psi_j>|/sqrt(NiiNjj) = %.3e; max |w^2 N_ebj - psi(lc)|/(w^2 "
           "|terms|) = %.3e\n",
           eraw, edes);
    check("orthogonality (incl. mp) minus the Green's-identity ulp defect, /sqrt(NN)", eorth,
          1e-12);
    check("N_ejj closed form vs quadrature (rel)", eN, 1e-12);
    check("N_ebj printed (Eq. 37, no mass term) vs quadrature (rel to |terms|)", eNp, 1e-13);
    check("N_ebj corrected (+ mp u_cs(lc) psi(lc)) vs quadrature (rel to |terms|)", eNb, 1e-13);
    check("omega^2 N_ebj(quadrature) = psi_ec(lc) - u_cs(lc) R (rel to |terms|)", eid, 1e-13);
    free(xb);
    free(wb);
    free(rc);
    free(wc);
    free(pb);
    free(pc);
    free(tip);
    free(Mjj);
    free(Rt);
    bp_axialmodes_free(m);
}

/* Static completeness: sum_j (N_ebj/N_ejj) psi_j -> u_bs on the bar, u_cs on the cable. */
static void test_completeness(void)
{
    printf("static completeness sum_j (N_ebj/N_ejj) psi_j -> (u_bs, u_cs) (nominal):\n");
    bp_axial_params p = params(MP);
    bp_axialmodes *m = NULL;
    const int nmax = 1500;
    if (bp_axialmodes_create(&p, nmax, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    double ub_tip = LB / m->bar_EA_N, uc_tip = LB / m->bar_EA_N + LC / EA_C;
    const int ns[] = {25, 100, 400, 1500};
    double prevc = INFINITY, eb[4], ec[4];
    int mono = 1;
    for (int a = 0; a < 4; a++) {
        int n = ns[a];
        double emb = 0.0, emc = 0.0, v, u;
        for (int i = 0; i <= 200; i++) {
            double x = LB * i / 200.0, Sb = 0.0, r = LC * i / 200.0, Sc = 0.0;
            for (int j = 0; j < n; j++) {
                double c = m->Nbj_corrected_s2[j] / m->Njj_kg[j];
                bp_axialmodes_psi_b(m, j, x, 0, &v);
                Sb += c * v;
                bp_axialmodes_psi_c(m, j, r, 0, &v);
                Sc += c * v;
            }
            bp_axialmodes_static_b(m, x, &u);
            emb = fmax(emb, fabs(Sb - u) / ub_tip);
            bp_axialmodes_static_c(m, r, &u);
            emc = fmax(emc, fabs(Sc - u) / uc_tip);
        }
        eb[a] = emb;
        ec[a] = emc;
        if (emc >= prevc) mono = 0;
        prevc = emc;
        printf("    n = %4d: max|S - u_bs|/u_bs(lb) = %.3e, max|S - u_cs|/u_cs(lc) = %.3e\n", n,
               emb, emc);
    }
    check_int("cable error decreases monotonically with n", mono, 1);
    /* cable: as for the cable alone (test_cablemodes), tail <= gamma/(pi^3 (n-1/2)^2), x2 */
    double g = RHO_C * AREA_C * LC / MP;
    check("n = 1500: cable max|S - u_cs|/u_cs(lc) <= 2 gamma/(pi^3 n^2)", ec[3],
          2.0 * g / (M_PI * M_PI * M_PI * 1499.5 * 1499.5));
    /* bar: u_bs(lb) is 2.5e-6 of u_cs(lc).  The cable modes drag the bar quasi-statically
     * and give most of it; each bar-dominated mode (one per ~67 modes) adds a correction
     * whose size depends on its detuning from the nearest cable mode, so the bar error
     * decreases, but not monotonically (measured: 1.8e-4, 1.6e-5, 1e-7, 4e-6 at n = 25, 100,
     * 400, 1500).  Relative to the whole static field u_cs(lc) it is < 1e-11. */
    check("n = 1500: bar max|S - u_bs|/u_bs(lb)", eb[3], 1e-5);
    check("bar error e(1500)/e(25) (< 1/10)", eb[3] / eb[0], 0.1);
    check("n = 1500: bar max|S - u_bs| / u_cs(lc) (the static field scale)",
          eb[3] * ub_tip / uc_tip, 1e-10);
    bp_axialmodes_free(m);
}

/* FE with dsygv (nominal): bar 20/40, cable 400/800 elements; first 40 modes (to ~1.8e3 rad/s,
 * including the first bar-dominated mode near (pi/2) cb/lb = 1586 rad/s). */
static void test_fe_dsygv(void)
{
    printf("finite elements (linear, consistent mass) with LAPACKE_dsygv, nominal, 40 modes:\n");
    bp_axial_params p = params(MP);
    bp_axialmodes *m = NULL;
    const int NM = 40;
    if (bp_axialmodes_create(&p, NM + 1, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    fe_bar_chain f1 = fe_make(MP, 20, 400), f2 = fe_make(MP, 40, 800);
    int n1 = 420, n2 = 840;
    double *w1 = malloc(sizeof(double) * n1), *w2 = malloc(sizeof(double) * n2);
    int info = fe_bar_dsygv(&f1, w1) | fe_bar_dsygv(&f2, w2);
    check_int("dsygv info", info, 0);
    double hb1 = LB / 20.0, hc1 = LC / 400.0, hb2 = LB / 40.0, hc2 = LC / 800.0;
    double eR = 0.0, tolR = 0.0, emin = INFINITY, emax = 0.0;
    int raw_ok = 1, jbar = -1;
    for (int j = 0; j < NM; j++) {
        double w = m->omega_rad_s[j], kb = m->kb_rad_m[j], kc = m->kc_rad_m[j];
        double e = w2[j] / w - 1.0;
        double kh2 = fmax(kb * hb2, kc * hc2);
        if (!(e >= -1e-12 && e <= 1.5 * kh2 * kh2 / 24.0)) raw_ok = 0;
        emin = fmin(emin, e);
        emax = fmax(emax, e);
        double wR = (4.0 * w2[j] - w1[j]) / 3.0;
        eR = fmax(eR, fabs(wR / w - 1.0));
        tolR = fmax(tolR, pow(fmax(kb * hb1, kc * hc1), 4) / 1000.0);
        if (m->bar_mass_fraction[j] > 0.5) jbar = j;
    }
    printf(
        "    mesh 40+800: FE - exact rel in [%.3e, %.3e]; bar-dominated mode #%d at %.4f rad/s\n",
        emin, emax, jbar + 1, jbar >= 0 ? m->omega_rad_s[jbar] : 0.0);
    check_int("40+800 elements: 0 <= omega_FE/omega - 1 <= 1.5 (kh)^2/24, 40 modes", raw_ok, 1);
    check("Richardson (20+400, 40+800) vs modal omega, 40 modes (max rel)", eR, tolR + 1e-11);
    check_int("dsygv count below every gap midpoint = modal count (j = 0..40)",
              fe_bar_count_matches(m->omega_rad_s, NM + 1, w2, n2), 1);
    check_int("Sturm LDL^T count = dsygv count at all FE gaps (840 dofs)",
              fe_bar_sturm_matches(&f2, w2), 1);
    free(w1);
    free(w2);
    bp_axialmodes_free(m);
}

/* Extreme mass ratios: FE by Sturm bisection (dsygv loses the smallest eigenvalues when mp
 * dominates M), Richardson, first 12 modes. */
static void test_fe_extreme(double mp)
{
    bp_axial_params p = params(mp);
    bp_axialmodes *m = NULL;
    if (bp_axialmodes_create(&p, 12, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    fe_bar_chain f1 = fe_make(mp, 20, 200), f2 = fe_make(mp, 40, 400);
    double eR = 0.0, tolR = 0.0;
    for (int j = 0; j < 12; j++) {
        double w = m->omega_rad_s[j];
        double a = fe_bar_omega_bisect(&f1, j + 1, 2.0 * w),
               b = fe_bar_omega_bisect(&f2, j + 1, 2.0 * w);
        eR = fmax(eR, fabs((4.0 * b - a) / 3.0 / w - 1.0));
        tolR = fmax(tolR,
                    pow(fmax(m->kb_rad_m[j] * LB / 20.0, m->kc_rad_m[j] * LC / 200.0), 4) / 1000.0);
    }
    char name[128];
    snprintf(name, sizeof name, "mp = %.3g kg: FE (Sturm bisection, Richardson), 12 modes", mp);
    check(name, eR, tolR + 1e-11);
    bp_axialmodes_free(m);
}

/* No missed roots over (0, w_max): at the midpoint of every gap of the modal spectrum the
 * FE count (Sturm, mesh with FE shift (kh)^2/24 omega <= 1/8 of the gap in bar and cable)
 * equals the modal count; FE frequencies are upper bounds (Rayleigh-Ritz), so a missed modal
 * root shows up as FE count > modal count at every midpoint above it. */
static void test_count(double mp, double w_max)
{
    bp_axial_params p = params(mp);
    int n = 0;
    if (bp_axial_count_below(&p, w_max, &n) != 0) {
        check("count", 1, 0);
        return;
    }
    bp_axialmodes *m = NULL;
    if (bp_axialmodes_create(&p, n + 1, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    double cb = m->bar_wave_speed_m_s, cc = m->cable_wave_speed_m_s;
    int bad = 0, maxc = 0, maxb = 0, nbar = 0;
    double mingap = INFINITY;
    for (int j = 1; j <= n; j++) {
        double lo = m->omega_rad_s[j - 1], hi = m->omega_rad_s[j], mid = 0.5 * (lo + hi);
        double kh = sqrt(3.0 * (hi - lo) / mid);
        mingap = fmin(mingap, (hi - lo) / mid);
        fe_bar_chain f = fe_make(mp, (int) fmax(10.0, ceil(LB * mid / cb / kh)),
                             (int) fmax(50.0, ceil(LC * mid / cc / kh)));
        if (f.n_bar > maxb) maxb = f.n_bar;
        if (f.n_cable > maxc) maxc = f.n_cable;
        if (fe_bar_sturm(&f, mid * mid) != j) bad++;
    }
    for (int j = 0; j < n; j++) nbar += m->bar_mass_fraction[j] > 0.5;
    /* the lone clamped-free bar has (j - 1/2) pi cb/lb below w_max for
     * j <= w_max lb/(pi cb) + 1/2 */
    int nbar_free = (int) floor(w_max * LB / (M_PI * cb) + 0.5);
    char name[160];
    snprintf(name, sizeof name,
             "mp = %.3g kg: FE count != modal count at %d midpoints < %.0e rad/s", mp, n, w_max);
    check_int(name, bad, 0);
    fe_bar_chain f0 = fe_make(mp, 10, 50);
    snprintf(name, sizeof name, "mp = %.3g kg: FE count below min(omega_1/2, 10 rad/s)", mp);
    check_int(name, fe_bar_sturm(&f0, pow(fmin(0.5 * m->omega_rad_s[0], 10.0), 2)), 0);
    snprintf(name, sizeof name,
             "mp = %.3g kg: bar-dominated modes = clamped-free bar modes < w_max", mp);
    check_int(name, nbar, nbar_free);
    printf("    (meshes up to %d bar + %d cable elements; smallest relative gap %.2e)\n", maxb,
           maxc, mingap);
    bp_axialmodes_free(m);
}

static void test_api(void)
{
    printf("API:\n");
    bp_axial_params p = params(MP);
    bp_axialmodes *m = NULL;
    check_int("create rejects n = 0", bp_axialmodes_create(&p, 0, &m), -1);
    p.bar_E_Pa = -1.0;
    check_int("create rejects Eb < 0", bp_axialmodes_create(&p, 5, &m), -1);
    p = params(MP);
    p.paper_projection = 1;
    if (bp_axialmodes_create(&p, 20, &m) != 0) {
        check("create", 1, 0);
        return;
    }
    double e = 0.0, ed = 0.0, ecnt = 0.0, eD = 0.0;
    for (int j = 0; j < 20; j++) {
        e = fmax(e, fabs(m->Nbj_s2[j] - m->Nbj_paper_s2[j]));
        double hh = 1e-6, a, b, d;
        bp_axialmodes_psi_c(m, j, 0.4 * LC + hh, 0, &a);
        bp_axialmodes_psi_c(m, j, 0.4 * LC - hh, 0, &b);
        bp_axialmodes_psi_c(m, j, 0.4 * LC, 1, &d);
        ed = fmax(ed, fabs((a - b) / (2 * hh) - d) / (m->kc_rad_m[j] + 1.0));
        bp_axialmodes_psi_b(m, j, 0.4 * LB + hh, 0, &a);
        bp_axialmodes_psi_b(m, j, 0.4 * LB - hh, 0, &b);
        bp_axialmodes_psi_b(m, j, 0.4 * LB, 1, &d);
        ed = fmax(ed, fabs((a - b) / (2 * hh) - d) / (m->kb_rad_m[j] * m->C1[j]));
        int c1, c2;
        bp_axial_count_below(&p, m->omega_rad_s[j] * (1.0 - 1e-9), &c1);
        bp_axial_count_below(&p, m->omega_rad_s[j] * (1.0 + 1e-9), &c2);
        ecnt = fmax(ecnt, abs(c1 - j) + abs(c2 - j - 1));
        double D;
        bp_axial_freq_fn(&p, m->omega_rad_s[j], &D);
        eD = fmax(eD, fabs(D) / m->beta_e);
    }
    check("paper_projection = 1 selects the printed N_ebj", e, 0.0);
    check("psi' vs central difference of psi (rel to max |psi'|)", ed, 1e-6);
    check("count_below jumps by one at each omega_j (j = 1..20)", ecnt, 0.0);
    check("|D(omega_j)| / beta_e at the roots (Eq. 35, pole-free form)", eD, 1e-12);
    printf("    first 5 omega_j (rad/s): %.6f %.6f %.6f %.6f %.6f\n", m->omega_rad_s[0],
           m->omega_rad_s[1], m->omega_rad_s[2], m->omega_rad_s[3], m->omega_rad_s[4]);
    bp_axialmodes_free(m);
}

int main(void)
{
    printf(
        "test_axialmodes: Eb = %g Pa, rho_b = %g, mb = %g kg/m, lb = %g m; EcAc = %g N, rho_c = %g,"
        " Ac = %g m^2, lc = %g m, mp = %g kg\n",
        EB, RHO_B, MB, LB, EA_C, RHO_C, AREA_C, LC, MP);
    test_api();
    test_shapes(MP, 60);
    test_shapes(mp_for_ratio(1e-6), 60);
    test_shapes(mp_for_ratio(1e6), 60);
    test_shapes(0.0, 60);
    printf("rigid-bar limit and first-order perturbation:\n");
    test_rigid_bar(MP, 1.0);
    test_rigid_bar(MP, 1e2);
    test_rigid_bar(MP, 1e8);
    test_rigid_bar(mp_for_ratio(1e-6), 1e8);
    test_rigid_bar(mp_for_ratio(1e6), 1e8);
    test_integrals(MP, 40);
    test_integrals(mp_for_ratio(1e-6), 40);
    test_integrals(mp_for_ratio(1e6), 40);
    test_completeness();
    test_fe_dsygv();
    test_fe_extreme(mp_for_ratio(1e-6));
    test_fe_extreme(mp_for_ratio(1e6));
    test_fe_extreme(0.0);
    test_count(MP, 1e5);
    test_count(mp_for_ratio(1e-6), 2e4);
    test_count(mp_for_ratio(1e6), 2e4);
    test_count(0.0, 2e4);
    return tally_end(&checks, "test_axialmodes");
}
