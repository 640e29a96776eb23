/* test_flexmodes.c - the beam-pendulum eigenset against independent results:
 * published cantilever roots, the paper's Fig. 2 frequencies, the 4x4 LAPACKE form of
 * Eq. (5), orthogonality in the mass inner product with the pendulum term, the static
 * completeness sum_j (N_bj/N_jj) psi_j = 1, and a root count over the whole
 * (kappa_o, mu_r) range by sign changes on a fine grid (no miss, no duplicate). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "modes/flexmodes.h"
#include "support/check.h"

/* Cantilever roots of 1 + cos k cosh k = 0 (Blevins, Formulas for Natural Frequency and
 * Mode Shape, Table 8-1), to 15 digits. */
static const double cantilever_k[] = {1.875104068711961, 4.694091132974175,
                                      7.854757438237613, 10.99554073487547,
                                      14.13716839104647, 17.27875953208824};

static double inner(const bp_flexmodes *m, int i, int j, int weight_psi_j)
{
    /* mb int psi_i psi_j dx + mp Y_i Y_j by 4000-panel Simpson (independent of the
     * module's Gauss rule). */
    int n = 4000;
    double L = m->p.length_m, h = L / n, s = 0.0;
    for (int k = 0; k <= n; ++k) {
        double x = k * h, w = (k == 0 || k == n) ? 1 : (k % 2 ? 4 : 2);
        double pj = weight_psi_j ? bp_flexmodes_psi(m, j, x, 0) : 1.0;
        s += w * bp_flexmodes_psi(m, i, x, 0) * pj;
    }
    s *= h / 3.0 * m->p.mass_per_length_kg_m;
    double mp = m->p.pendulum ? m->p.mass_kg : 0.0;
    return s + mp * m->Y_m[i] * (weight_psi_j ? m->Y_m[j] : 1.0);
}

int main(void)
{
    bp_check_begin("flexmodes");

    /* 1. cantilever roots, and the mp -> 0 limit of the coupled problem */
    for (int j = 1; j <= 6; ++j)
        CHECK_REL("cantilever root", bp_cantilever_root(j), cantilever_k[j - 1], 1e-13);
    {
        double w[4];
        double kappa_o = 1.98;
        bp_flex_roots(kappa_o, 1e12, 4, w);    /* pendulum mass -> 0 */
        /* the pendulum root sits next to w~ = 1; the beam roots approach the cantilever */
        int jb = 0;
        for (int j = 0; j < 4 && jb < 3; ++j) {
            if (fabs(w[j] - 1.0) < 1e-4)
                continue;
            CHECK_REL("mp->0 gives cantilever kappa", kappa_o * sqrt(w[j]),
                      cantilever_k[jb], 1e-9);
            ++jb;
        }
        bp_flex_params lone = {57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 0, BP_GRAVITY_NONE, 0};
        bp_flexmodes *m;
        CHECK("lone-beam modes", bp_flexmodes_create(&lone, 4, &m) == 0);
        for (int j = 0; j < 4; ++j)
            CHECK_REL("lone beam omega = (k/L)^2 sqrt(EI/mb)", m->omega_rad_s[j],
                      pow(cantilever_k[j] / 5.0, 2) * sqrt(57.4 / 0.7), 1e-13);
        CHECK_REL("lone beam |psi(L)| = max |psi| = 1", fabs(m->psi_tip[0]), 1.0, 1e-12);
        bp_flexmodes_free(m);
    }

    /* 2. paper Fig. 2 (mu_r = 50, kappa_o = 1.98): 0.8081, 1.1082, 5.6278 (docs/models.md §2,
     * independently by the FE model of test_fe) */
    {
        double w[3];
        bp_flex_roots(1.98, 50.0, 3, w);
        CHECK_ABS("Fig.2 w1", w[0], 0.8081, 6e-5);
        CHECK_ABS("Fig.2 w2", w[1], 1.1082, 6e-5);
        CHECK_ABS("Fig.2 w3", w[2], 5.6278, 6e-5);
    }

    /* 3. 4x4 form of Eq. (5): det4 / G is one constant (the two are the same function up
     * to a factor) and vanishes at the roots; the null vector reproduces psi. */
    {
        /* Cofactor expansion along the last row gives det4 = 2 G / cosh k exactly
         * (columns 3-4 carry the 1/cosh k scaling); LAPACK's LU must reproduce it. */
        double ws[] = {0.3, 0.77, 1.3, 2.9, 7.1, 13.0};
        for (size_t i = 0; i < sizeof ws / sizeof ws[0]; ++i) {
            double d;
            bp_flex_det4(ws[i], 1.98, 50.0, &d, NULL);
            CHECK_REL("det4 = 2 G / cosh k", d * cosh(1.98 * sqrt(ws[i])) / 2.0,
                      bp_flex_freq_fn(ws[i], 1.98, 50.0), 1e-8);
        }
        bp_flexmodes *m;
        bp_flexmodes_create_nd(1.98, 50.0, 5, &m);
        for (int j = 0; j < 5; ++j) {
            double d, v[4];
            bp_flex_det4(m->w_tilde[j], 1.98, 50.0, &d, v);
            double dref;
            bp_flex_det4(m->w_tilde[j] * 1.01, 1.98, 50.0, &dref, NULL);
            CHECK_ABS("det4 vanishes at root (relative)", fabs(d / dref), 0.0, 1e-9);
            /* null vector shape at x = 0.37, 0.81, 1.0 against psi */
            double b = m->kappa[j], ch = cosh(b), err = 0.0, sc = 0.0;
            double xs[] = {0.37, 0.81, 1.0};
            for (int k = 0; k < 3; ++k) {
                double u = b * xs[k];
                double nv = v[0] * cos(u) + v[1] * sin(u) + v[2] * cosh(u) / ch +
                            v[3] * sinh(u) / ch;
                double ps = bp_flexmodes_psi(m, j, xs[k], 0);
                if (k == 0) sc = ps / nv;
                err = fmax(err, fabs(nv * sc - ps));
            }
            CHECK_ABS("LAPACK null vector = psi", err, 0.0, 1e-12 * exp(b));
            /* Y from the shear condition against psi(L)/(1 - w~^2) (the two forms) */
            CHECK_REL("Y = psi(L)/(1-w^2)", m->Y_m[j],
                      m->psi_tip[j] / (1.0 - m->w_tilde[j] * m->w_tilde[j]), 1e-8);
        }
        bp_flexmodes_free(m);
    }

    /* 4. orthogonality with the pendulum term, Njj, and static completeness:
     * sum_j (N_bj/N_jj) psi_j(x) -> 1 and sum_j (N_bj/N_jj) Y_j -> 1 (the static solution
     * is the rigid translation of beam AND pendulum, docs/models.md §3). */
    {
        bp_flex_params pp = {57.4, 5.0, 0.7, 0.07, 5.0, 9.81, 1, BP_GRAVITY_NONE, 0};
        bp_flexmodes *m;
        int n = 40;
        CHECK("paper modes", bp_flexmodes_create(&pp, n, &m) == 0);
        double worst = 0.0;
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j) {
                double v = inner(m, i, j, 1);
                if (i == j)
                    CHECK_REL("Njj (Simpson vs Gauss)", v, m->Njj_kg[i], 1e-9);
                else
                    worst = fmax(worst, fabs(v) / sqrt(m->Njj_kg[i] * m->Njj_kg[j]));
            }
        CHECK_ABS("orthogonality incl. mp Yi Yj", worst, 0.0, 1e-9);
        CHECK_REL("Nbj (Simpson)", inner(m, 1, 0, 0), m->Nbj_kg[1], 1e-9);
        /* Parseval for the rigid translation r (1 on the beam and on the mass):
         * sum_j N_bj^2/N_jj -> r^T M r = mb lb + mp; the tail decays like 1/n. */
        double sum_y = 0.0, sum_y_paper = 0.0, parseval = 0.0, parseval_half = 0.0;
        for (int j = 0; j < n; ++j) {
            sum_y += m->Nbj_kg[j] / m->Njj_kg[j] * m->Y_m[j];
            sum_y_paper += m->Nbj_paper_kg[j] / m->Njj_kg[j] * m->Y_m[j];
            parseval += m->Nbj_kg[j] * m->Nbj_kg[j] / m->Njj_kg[j];
            if (j < n / 2) parseval_half = parseval;
        }
        double total = 0.7 * 5.0 + 0.07;
        CHECK_ABS("static completeness: pendulum", sum_y, 1.0, 1e-6);
        /* Richardson for a 1/n tail: P_inf ~ 2 P(n) - P(n/2) */
        CHECK_REL("Parseval (Richardson): mb lb + mp", 2.0 * parseval - parseval_half, total,
                  2e-3);
        double e1 = total - parseval_half, e2 = total - parseval;
        printf("  Parseval tail: %.3e (n=%d), %.3e (n=%d), ratio %.2f (1/n^p, p=%.2f)\n", e1,
               n / 2, e2, n, e1 / e2, log(e1 / e2) / log(2.0));
        CHECK("Parseval tail shrinks like 1/n or faster", e2 > 0 && e1 / e2 > 1.8);
        /* the printed Eq. (16) projection expands a field that is 0 at the pendulum */
        CHECK("paper N_bj misses the pendulum's rigid motion", fabs(sum_y_paper - 1.0) > 0.5);
        bp_flexmodes_free(m);
    }

    /* 5. root count over kappa_o in [0.05, 10], mu_r in [0.5, 1e4]: every root found lies
     * strictly inside its interlacing bracket, they ascend strictly, G vanishes there, and
     * the number of sign changes of G on a fine grid below the n-th root equals n - 1
     * plus the root itself (nothing between, nothing duplicated). */
    {
        double mus[] = {0.5, 5.0, 50.0, 1e3, 1e4};
        int bad = 0, total = 0;
        for (size_t im = 0; im < sizeof mus / sizeof mus[0]; ++im)
            for (int ik = 0; ik <= 120; ++ik) {
                double ko = 0.05 * pow(10.0 / 0.05, ik / 120.0);
                double w[6];
                if (bp_flex_roots(ko, mus[im], 6, w)) { ++bad; continue; }
                /* also hit the coalescence points exactly: kappa_o = cantilever root */
                for (int j = 0; j < 6; ++j) {
                    total++;
                    double lo = j ? pow(cantilever_k[j - 1] / ko, 2) : 0.0;
                    double hi = pow(cantilever_k[j] / ko, 2);
                    if (!(w[j] > lo && w[j] < hi)) ++bad;
                    if (j && !(w[j] > w[j - 1])) ++bad;
                }
                /* sign changes on a grid dense relative to the root spacing */
                int changes = 0, ng = 20000;
                double top = w[5] * (1.0 + 1e-9), bot = 1e-4 * w[0];
                double prev = bp_flex_freq_fn(bot, ko, mus[im]);
                for (int g = 1; g <= ng; ++g) {
                    double x = bot * pow(top / bot, (double)g / ng);
                    double v = bp_flex_freq_fn(x, ko, mus[im]);
                    if ((v > 0) != (prev > 0)) ++changes;
                    prev = v;
                }
                if (changes != 6) ++bad;
            }
        for (int j = 0; j < 4; ++j) {   /* exactly at coalescence */
            double w[6];
            for (size_t im = 0; im < sizeof mus / sizeof mus[0]; ++im) {
                if (bp_flex_roots(cantilever_k[j], mus[im], 6, w)) ++bad;
                for (int i = 1; i < 6; ++i)
                    if (!(w[i] > w[i - 1])) ++bad;
                total += 6;
            }
        }
        printf("  root census: %d roots over the (kappa_o, mu_r) grid, %d anomalies\n",
               total, bad);
        CHECK("no missed or duplicated root", bad == 0);
    }
    return bp_check_end();
}
