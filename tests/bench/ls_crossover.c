/* ls_crossover.c - make bench: where the dense linear solver beats KLU, as a function of
 * the size n and the density of the Jacobian (docs/bench.md; the table next to
 * BP_AUTO_DENSE_MAX in src/ode/solver.h).  Each point integrates a synthetic linear stiff ODE y' = J y with
 * bp_solver (BDF, rtol 1e-6) twice, dense and KLU, and reports the best of R wall times.
 *
 * Two families of Jacobian pattern:
 *   random  J = -diag(lambda) + R, lambda log-spaced in [1, 1e4], R an unsymmetric random
 *           pattern of the given density (row sums bounded by lambda/2: Gershgorin-stable).
 *           Random patterns fill in almost completely in LU: the worst case for KLU.
 *   modal   n/2 damped oscillators (w log-spaced in [1, 100] rad/s, zeta 0.02), the
 *           accelerations of every oscillator coupled to the displacements and velocities
 *           of the first k (a rank-one positive coupling): the structure of bpsim's delayed
 *           model at delay 0 (density up to 50 %), whose LU only fills a k x k block.
 * For each pattern the KLU symbolic analysis (klu_l_analyze, AMD, BTF: what
 * SUNLinSol_KLU does) gives its fill estimate (lnz + unz + nzoff) / n^2; `auto` is what
 * linear_solver = auto picks (bp_solver_auto_klu).
 *
 *   ls_crossover [--reps R] [--quick] [--csv FILE]
 * CSV columns: family,n,nnz,density,fill_est,dense_s,klu_s,dense_over_klu,steps,auto */
#include <klu.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ode/jacpattern.h"
#include "ode/solver.h"
#include "benchcsv.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* xorshift: reproducible patterns and values */
static unsigned long long rng_state = 88172645463325252ULL;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) / 9007199254740992.0;
}

typedef struct {
    bp_jacpattern pat;
    double *slot;      /* J by slot                                    */
    double *csc;       /* J in CSC order (RHS: y' = J y)                */
} lin_ode;

static int lin_rhs(double t, const double *y, double *ydot, void *user)
{
    (void)t;
    const lin_ode *L = user;
    const bp_jacpattern *p = &L->pat;
    memset(ydot, 0, (size_t)p->n * sizeof(double));
    for (int c = 0; c < p->n; ++c)
        for (long k = p->colptr[c]; k < p->colptr[c + 1]; ++k)
            ydot[p->rowind[k]] += L->csc[k] * y[c];
    return 0;
}

static int lin_jac(double t, const double *y, double *slot, void *user)
{
    (void)t; (void)y;
    const lin_ode *L = user;
    memcpy(slot, L->slot, (size_t)L->pat.nslots * sizeof(double));
    return 0;
}

/* Build the pattern and values of one family at size n and parameter d (random: the
 * off-diagonal density; modal: k / (n/2), the share of oscillators in the coupling). */
static int build(lin_ode *L, const char *family, int n, double d)
{
    memset(L, 0, sizeof *L);
    bp_jacpattern *p = &L->pat;
    if (bp_jacpattern_init(p, n))
        return -1;
    double *val = NULL;
    int cap = 0, ns = 0;
#define ADD(r, c, v) do { \
        if (ns == cap) { cap = cap ? 2 * cap : 1024; val = realloc(val, (size_t)cap * sizeof(double)); \
                         if (!val) return -1; } \
        if (bp_jacpattern_add(p, (r), (c)) < 0) return -1; \
        val[ns++] = (v); } while (0)
    if (!strcmp(family, "random")) {
        double *lam = malloc((size_t)n * sizeof(double));
        for (int i = 0; i < n; ++i)
            lam[i] = pow(1e4, n > 1 ? (double)i / (n - 1) : 0.0);
        for (int i = 0; i < n; ++i) {
            int cnt = 0;
            int *cols = malloc((size_t)n * sizeof(int));
            for (int j = 0; j < n; ++j)
                if (j != i && urand() < d)
                    cols[cnt++] = j;
            for (int q = 0; q < cnt; ++q)
                ADD(i, cols[q], 0.5 * lam[i] * (2.0 * urand() - 1.0) / cnt);
            ADD(i, i, -lam[i]);
            free(cols);
        }
        free(lam);
    } else {
        int m = n / 2, k = (int)lround(d * m);
        double *w = malloc((size_t)m * sizeof(double)), *u = malloc((size_t)m * sizeof(double));
        for (int i = 0; i < m; ++i) {
            w[i] = pow(100.0, m > 1 ? (double)i / (m - 1) : 0.0);
            u[i] = (0.5 + 0.5 * urand()) * w[i] / sqrt((double)(k > 0 ? k : 1));
        }
        for (int i = 0; i < m; ++i) {
            int q = 2 * i, v = 2 * i + 1;
            ADD(q, v, 1.0);
            double g = i < k ? 0.3 * u[i] * u[i] : 0.0, c = i < k ? 0.01 * u[i] * u[i] / w[i] : 0.0;
            ADD(v, q, -w[i] * w[i] - g);
            ADD(v, v, -0.04 * w[i] - c);
            if (i < k)
                for (int j = 0; j < k; ++j)
                    if (j != i) {
                        ADD(v, 2 * j, -0.3 * u[i] * u[j]);
                        ADD(v, 2 * j + 1, -0.01 * u[i] * u[j] / sqrt(w[i] * w[j]));
                    }
        }
        free(w);
        free(u);
    }
#undef ADD
    int user = ns;
    if (bp_jacpattern_finalize(p))
        return -1;
    L->slot = calloc((size_t)p->nslots, sizeof(double));
    L->csc = calloc((size_t)p->nnz, sizeof(double));
    if (!L->slot || !L->csc)
        return -1;
    memcpy(L->slot, val, (size_t)user * sizeof(double));    /* finalize's diagonal: 0 */
    free(val);
    bp_jacpattern_to_csc(p, L->slot, L->csc);
    return 0;
}

static void lin_free(lin_ode *L)
{
    bp_jacpattern_free(&L->pat);
    free(L->slot);
    free(L->csc);
}

/* KLU's fill estimate (lnz + unz + nzoff) / n^2 of the pattern, as SUNLinSol_KLU sees it. */
static double klu_fill(const bp_jacpattern *p)
{
    klu_l_common common;
    klu_l_defaults(&common);
    common.ordering = 0;   /* AMD, as bp_solver sets */
    klu_l_symbolic *sym = klu_l_analyze(p->n, p->colptr, p->rowind, &common);
    if (!sym)
        return NAN;
    double f = (sym->lnz + sym->unz + (double)sym->nzoff) / ((double)p->n * p->n);
    klu_l_free_symbolic(&sym, &common);
    return f;
}

static double run_once(lin_ode *L, bp_linsolver ls, long *steps, double t_end)
{
    int n = L->pat.n;
    double *y = malloc((size_t)n * sizeof(double));
    for (int i = 0; i < n; ++i)
        y[i] = 1.0;
    bp_ode ode = {.n = n, .rhs = lin_rhs, .jac = lin_jac, .pattern = &L->pat, .user = L};
    bp_solver_opts o = {.method = BP_METHOD_BDF, .linear_solver = ls, .rtol = 1e-6,
                        .atol = 1e-10, .max_steps = 100000, .max_step_s = 0};
    char err[512];
    bp_solver *s = NULL;
    double t0 = now_s(), t = 0.0;
    if (bp_solver_create(&ode, &o, 0.0, y, &s, err, sizeof err) ||
        bp_solver_set_stop(s, t_end) ||
        bp_solver_advance(s, t_end, 0, &t, y, err, sizeof err)) {
        fprintf(stderr, "ls_crossover: %s\n", err);
        bp_solver_free(s);
        free(y);
        return NAN;
    }
    double dt = now_s() - t0;
    bp_solver_stats st;
    bp_solver_get_stats(s, &st);
    *steps = st.steps;
    bp_solver_free(s);
    free(y);
    return dt;
}

int main(int argc, char **argv)
{
    int reps = 3, quick = 0, user_sizes[64], n_user = 0;
    const char *csv = NULL;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--quick")) quick = 1;
        else if (!strcmp(argv[i], "--csv") && i + 1 < argc) csv = argv[++i];
        else if (!strcmp(argv[i], "--sizes") && i + 1 < argc) {
            for (char *t = strtok(argv[++i], ","); t && n_user < 64; t = strtok(NULL, ","))
                user_sizes[n_user++] = atoi(t);
        } else {
            fprintf(stderr, "usage: ls_crossover [--reps R] [--quick] [--sizes N,N,...] "
                    "[--csv FILE]\n");
            return 2;
        }
    }
    static const int sizes_full[] = {8, 10, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256, 384};
    static const int sizes_quick[] = {8, 12, 16, 32, 64, 128, 256};
    static const double dens_random[] = {0.0, 0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0};
    static const double dens_modal[] = {0.0, 0.25, 0.5, 0.75, 1.0};
    const int *sizes = n_user ? user_sizes : quick ? sizes_quick : sizes_full;
    int n_sizes = n_user ? n_user : quick ? 7 : 13;
    bench_csv file;
    FILE *out = csv ? bench_csv_open(&file) : stdout;
    if (!out) {
        perror(csv);
        return 4;
    }
    fprintf(out, "family,n,nnz,density,fill_est,dense_s,klu_s,dense_over_klu,steps,auto\n");
    for (int fam = 0; fam < 2; ++fam) {
        const char *family = fam ? "modal" : "random";
        const double *dens = fam ? dens_modal : dens_random;
        int n_dens = fam ? 5 : 9;
        for (int a = 0; a < n_sizes; ++a)
            for (int b = 0; b < n_dens; ++b) {
                lin_ode L;
                rng_state = 88172645463325252ULL + 7919ULL * (unsigned)(sizes[a] * 100 + b);
                if (build(&L, family, sizes[a], dens[b])) {
                    fprintf(stderr, "ls_crossover: out of memory\n");
                    return 1;
                }
                double t_end = fam ? 2.0 : 1.0, td = INFINITY, tk = INFINITY;
                long sd = 0, sk = 0;
                for (int r = 0; r < reps; ++r) {   /* interleaved: best of reps each */
                    td = fmin(td, run_once(&L, BP_LS_DENSE, &sd, t_end));
                    tk = fmin(tk, run_once(&L, BP_LS_KLU, &sk, t_end));
                }
                int n = L.pat.n;
                double dn = (double)L.pat.nnz / ((double)n * n);
                fprintf(out, "%s,%d,%d,%.4f,%.4f,%.6g,%.6g,%.4f,%ld,%s\n", family, n, L.pat.nnz,
                        dn, klu_fill(&L.pat), td, tk, td / tk, sk,
                        bp_solver_auto_klu(&L.pat) ? "klu" : "dense");
                fflush(out);
                lin_free(&L);
            }
    }
    return csv ? bench_csv_close(&file, csv) : 0;
}
