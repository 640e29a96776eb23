/* fe_bar.c - see fe_bar.h. */
#include "support/fe_bar.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

int fe_bar_ndof(const fe_bar_chain *f) { return f->n_bar + f->n_cable; }

/* Stiffness ke = EA/h and mass me = rhoA h/6 of element e (0-based along the chain). */
static void elem(const fe_bar_chain *f, int e, double *ke, double *me)
{
    if (e < f->n_bar) {
        double h = f->bar_length_m / f->n_bar;
        *ke = f->bar_EA_N / h;
        *me = f->bar_rhoA_kg_m * h / 6.0;
    } else {
        double h = f->cable_length_m / f->n_cable;
        *ke = f->cable_EA_N / h;
        *me = f->cable_rhoA_kg_m * h / 6.0;
    }
}

void fe_bar_assemble_dense(const fe_bar_chain *f, double *K, double *M)
{
    int n = fe_bar_ndof(f);
    for (int i = 0; i < n * n; i++) K[i] = M[i] = 0.0;
    for (int e = 0; e < n; e++) {
        double ke, me;
        elem(f, e, &ke, &me);
        int a = e - 1, b = e; /* dofs of nodes e, e+1 (node 0 is the clamp) */
        K[b * n + b] += ke;
        M[b * n + b] += 2.0 * me;
        if (a >= 0) {
            K[a * n + a] += ke;
            M[a * n + a] += 2.0 * me;
            K[a * n + b] -= ke;
            K[b * n + a] -= ke;
            M[a * n + b] += me;
            M[b * n + a] += me;
        }
    }
    M[(n - 1) * n + (n - 1)] += f->mass_kg;
}

long fe_bar_sturm(const fe_bar_chain *f, double lambda)
{
    int nb = f->n_bar, n = fe_bar_ndof(f);
    double kb = 0.0, mb = 0.0;
    if (nb > 0) {
        double hb = f->bar_length_m / nb;
        kb = f->bar_EA_N / hb;
        mb = f->bar_rhoA_kg_m * hb / 6.0;
    }
    double hc = f->cable_length_m / f->n_cable;
    double kc = f->cable_EA_N / hc, mc = f->cable_rhoA_kg_m * hc / 6.0;
    double ab = 2.0 * (kb - 2.0 * lambda * mb), ac = 2.0 * (kc - 2.0 * lambda * mc);
    double aj = (kb - 2.0 * lambda * mb) + (kc - 2.0 * lambda * mc);
    double aend = kc - 2.0 * lambda * mc - lambda * f->mass_kg;
    double bb = -kb - lambda * mb, bc = -kc - lambda * mc;
    double bb2 = bb * bb, bc2 = bc * bc, d = 0.0;
    long neg = 0;
    for (int i = 1; i <= n; i++) { /* node i; element i-1 on its left */
        double a = (i < nb) ? ab : (i == nb) ? aj : (i < n) ? ac : aend;
        double b2 = (i - 1 < nb) ? bb2 : bc2;
        d = (i == 1) ? a : a - b2 / d;
        if (d == 0.0) d = 1e-300;
        if (d < 0.0) neg++;
    }
    return neg;
}

double fe_bar_omega_bisect(const fe_bar_chain *f, int j, double w_hi)
{
    double lo = 0.0, hi = w_hi * w_hi;
    while (fe_bar_sturm(f, hi) < j) hi *= 2.0;
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; it++) {
        double mid = 0.5 * (lo + hi);
        if (fe_bar_sturm(f, mid) >= j)
            hi = mid;
        else
            lo = mid;
    }
    return sqrt(0.5 * (lo + hi));
}

int fe_bar_dsygv(const fe_bar_chain *f, double *w_out)
{
    int n = fe_bar_ndof(f);
    double *K = malloc(sizeof(double) * n * n), *M = malloc(sizeof(double) * n * n);
    double *ev = malloc(sizeof(double) * n);
    if (!K || !M || !ev) {
        free(K);
        free(M);
        free(ev);
        return -1;
    }
    fe_bar_assemble_dense(f, K, M);
    lapack_int info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, 'N', 'U', n, K, n, M, n, ev);
    for (int i = 0; i < n; i++) w_out[i] = sqrt(fmax(ev[i], 0.0));
    free(K);
    free(M);
    free(ev);
    return (int) info;
}

int fe_bar_sturm_matches(const fe_bar_chain *f, const double *w_fe)
{
    int ok = 1, n = fe_bar_ndof(f);
    for (int j = 0; j < n - 1; j++) {
        double thr = 0.5 * (w_fe[j] + w_fe[j + 1]);
        if (fe_bar_sturm(f, thr * thr) != j + 1) ok = 0;
    }
    return ok;
}

int fe_bar_count_matches(const double *omega, int n, const double *w_fe, int n_fe)
{
    int ok = 1;
    for (int j = 0; j < n; j++) {
        double thr = (j == 0) ? 0.5 * omega[0] : 0.5 * (omega[j - 1] + omega[j]);
        int c = 0;
        while (c < n_fe && w_fe[c] < thr) c++;
        if (c != j) ok = 0;
    }
    return ok;
}
