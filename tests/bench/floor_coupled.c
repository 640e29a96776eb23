/* floor_coupled.c - the floor of bpsim's fully coupled model for `make bench`: a minimal
 * CVODE driver of the spring-cable coupled model (docs/coupled-model.md Eqs. 1-4, 9, 10;
 * cable.model = spring, no beam extension) on the Fig. 8 case (cases/coupling-fig8.ini:
 * 10 lone-cantilever modes, a_b = 10 cm, EA = 44.5 N, mp = 0.07 kg, lc = 5 m), hard-coded:
 *
 *   b_j'' + w_j^2 b_j = N~_j w_j^2 f + psi_j(lb)/N_jj Gx,    wL = f + sum (b_j - N~_j f) psi_j(lb)
 *   d = (x - wL, Zs + z),  l = |d|,  T = (EA/L0)(l - L0)_+,  F = T d/l,  (Gx, Gz) = F
 *   mp x'' = -F_x,  mp z'' = mp g - F_z,   L0 = lc EA/(EA + mp g),  Zs = L0 (1 + mp g/EA)
 *
 * No bpsim machinery (libbpsim only computes the lone-beam modes).  BDF + Newton with the
 * analytic Jacobian (dF/dd = (T/l) I + (k' - T/l) n n^T) in KLU or dense, same tolerances,
 * stop time t_end, CV_NORMAL to each output time; --method erk: ERKStep (Fehlberg 13-7-8,
 * each output time a stop time, as bpsim's erk).
 *
 *   floor_coupled [--ls klu|dense] [--method bdf|erk] [--rtol R] [--atol A] [--t-end T]
 *                 [--dt DT] [--flex N] [--reps K] [--csv FILE]                          */
#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>
#include <time.h>

#include "modes/flexmodes.h"
#include "ode/nvfast.h"
#include "benchcsv.h"
#include "floor_erk.h"

typedef struct {
    int nf, n, klu, nnz, *colptr, *rowind;
    double *w2, *nt, *tipN, *psi, *Jd;
    double a, wb, zb, mp, g, lc, EA, L0, k, Zs;
} prob;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void base(const prob *p, double t, double *f, double *fd)
{
    double e = p->a * exp(-p->zb * t), s = sin(p->wb * t), c = cos(p->wb * t);
    *f = e * s;
    *fd = e * (p->wb * c - p->zb * s);
}

static double tip(const prob *p, double t, const double *y)
{
    double f, fd, w;
    base(p, t, &f, &fd);
    w = f;
    for (int j = 0; j < p->nf; ++j)
        w += (y[2 * j] - p->nt[j] * f) * p->psi[j];
    return w;
}

/* segment force F and (optionally) K = dF/dd (xx, xz, zx, zz) */
static double spring(const prob *p, double dx, double dz, double F[2], double K[4])
{
    double l = hypot(dx, dz), T = l > p->L0 ? p->k * (l - p->L0) : 0.0;
    double nx = dx / l, nz = dz / l;
    F[0] = T * nx;
    F[1] = T * nz;
    if (K) {
        double a = T / l, kp = l > p->L0 ? p->k : 0.0;
        K[0] = a + (kp - a) * nx * nx;
        K[1] = K[2] = (kp - a) * nx * nz;
        K[3] = a + (kp - a) * nz * nz;
    }
    return T;
}

static int rhs(realtype t, N_Vector Y, N_Vector Yd, void *u)
{
    const prob *p = u;
    const double *y = N_VGetArrayPointer(Y);
    double *yd = N_VGetArrayPointer(Yd), f, fd, F[2];
    base(p, t, &f, &fd);
    int m = 2 * p->nf;
    spring(p, y[m] - tip(p, t, y), p->Zs + y[m + 1], F, NULL);
    for (int j = 0; j < p->nf; ++j) {
        yd[2 * j] = y[2 * j + 1];
        yd[2 * j + 1] = -p->w2[j] * y[2 * j] + p->nt[j] * p->w2[j] * f + p->tipN[j] * F[0];
    }
    yd[m] = y[m + 2];
    yd[m + 1] = y[m + 3];
    yd[m + 2] = -F[0] / p->mp;
    yd[m + 3] = p->g - F[1] / p->mp;
    return 0;
}

#define JD(r, c) p->Jd[(size_t)(c) * p->n + (r)]

static int jac(realtype t, N_Vector Y, N_Vector fy, SUNMatrix J, void *u, N_Vector t1,
               N_Vector t2, N_Vector t3)
{
    (void)fy; (void)t1; (void)t2; (void)t3;
    prob *p = u;
    const double *y = N_VGetArrayPointer(Y);
    int nf = p->nf, m = 2 * nf;
    double F[2], K[4];
    spring(p, y[m] - tip(p, t, y), p->Zs + y[m + 1], F, K);
    memset(p->Jd, 0, (size_t)p->n * p->n * sizeof(double));
    for (int j = 0; j < nf; ++j) {
        JD(2 * j, 2 * j + 1) = 1.0;
        JD(2 * j + 1, 2 * j) = -p->w2[j];
        JD(2 * j + 1, m) = p->tipN[j] * K[0];
        JD(2 * j + 1, m + 1) = p->tipN[j] * K[1];
        for (int k = 0; k < nf; ++k)
            JD(2 * j + 1, 2 * k) -= p->tipN[j] * K[0] * p->psi[k];
    }
    JD(m, m + 2) = 1.0;
    JD(m + 1, m + 3) = 1.0;
    JD(m + 2, m) = -K[0] / p->mp;
    JD(m + 2, m + 1) = -K[1] / p->mp;
    JD(m + 3, m) = -K[2] / p->mp;
    JD(m + 3, m + 1) = -K[3] / p->mp;
    for (int k = 0; k < nf; ++k) {
        JD(m + 2, 2 * k) = K[0] * p->psi[k] / p->mp;
        JD(m + 3, 2 * k) = K[2] * p->psi[k] / p->mp;
    }
    if (p->klu) {
        sunindextype *cp = SUNSparseMatrix_IndexPointers(J);
        sunindextype *ri = SUNSparseMatrix_IndexValues(J);
        double *v = SUNSparseMatrix_Data(J);
        for (int c = 0; c <= p->n; ++c) cp[c] = p->colptr[c];
        for (int c = 0; c < p->n; ++c)
            for (int k = p->colptr[c]; k < p->colptr[c + 1]; ++k) {
                ri[k] = p->rowind[k];
                v[k] = JD(p->rowind[k], c);
            }
    } else {
        memcpy(SUNDenseMatrix_Data(J), p->Jd, (size_t)p->n * p->n * sizeof(double));
    }
    return 0;
}

static void pattern(prob *p)
{
    int n = p->n, nf = p->nf, m = 2 * nf;
    char *s = calloc((size_t)n * n, 1);
#define MK(r, c) s[(size_t)(c) * n + (r)] = 1
    for (int j = 0; j < nf; ++j) {
        MK(2 * j, 2 * j + 1);
        MK(2 * j + 1, m); MK(2 * j + 1, m + 1);
        for (int k = 0; k < nf; ++k) MK(2 * j + 1, 2 * k);
    }
    MK(m, m + 2); MK(m + 1, m + 3);
    for (int r = m + 2; r < m + 4; ++r) {
        MK(r, m); MK(r, m + 1);
        for (int k = 0; k < nf; ++k) MK(r, 2 * k);
    }
    p->colptr = calloc((size_t)n + 1, sizeof(int));
    p->nnz = 0;
    for (size_t i = 0; i < (size_t)n * n; ++i) p->nnz += s[i];
    p->rowind = calloc((size_t)p->nnz, sizeof(int));
    int k = 0;
    for (int c = 0; c < n; ++c) {
        p->colptr[c] = k;
        for (int r = 0; r < n; ++r)
            if (s[(size_t)c * n + r]) p->rowind[k++] = r;
    }
    p->colptr[n] = k;
    free(s);
#undef MK
}

static int build(prob *p, int nf)
{
    memset(p, 0, sizeof *p);
    bp_flex_params fp = {.EI_Nm2 = 57.4, .length_m = 5, .mass_per_length_kg_m = 0.7,
                         .mass_kg = 0.07, .cable_length_m = 5, .g_m_s2 = 9.81, .pendulum = 0};
    bp_flexmodes *fm;
    if (bp_flexmodes_create(&fp, nf, &fm))
        return -1;
    p->nf = nf;
    p->n = 2 * nf + 4;
    p->a = 0.10; p->wb = 2.0 * M_PI * 0.4; p->zb = 0.3;
    p->mp = 0.07; p->g = 9.81; p->lc = 5; p->EA = 44.5;
    double W = p->mp * p->g;
    p->L0 = p->lc / (1.0 + W / p->EA);
    p->k = p->EA / p->L0;
    p->Zs = p->L0 * (1.0 + W / p->EA);
    p->w2 = calloc(nf, sizeof(double)); p->nt = calloc(nf, sizeof(double));
    p->tipN = calloc(nf, sizeof(double)); p->psi = calloc(nf, sizeof(double));
    for (int j = 0; j < nf; ++j) {
        p->w2[j] = fm->omega_rad_s[j] * fm->omega_rad_s[j];
        p->nt[j] = fm->Nbj_kg[j] / fm->Njj_kg[j];
        p->psi[j] = fm->psi_tip[j];
        p->tipN[j] = fm->psi_tip[j] / fm->Njj_kg[j];
    }
    p->Jd = calloc((size_t)p->n * p->n, sizeof(double));
    pattern(p);
    return 0;
}

static void output(const prob *p, double t, const double *y, double *row)
{
    int m = 2 * p->nf;
    double wL = tip(p, t, y), F[2];
    spring(p, y[m] - wL, p->Zs + y[m + 1], F, NULL);
    row[0] = wL;
    row[1] = y[m];
    row[2] = F[0] - p->mp * p->g / p->lc * (y[m] - wL);
}

#define CK(x) do { if ((x) < 0) { fprintf(stderr, "floor_coupled: %s failed\n", #x); exit(3); } } while (0)

int main(int argc, char **argv)
{
    const char *ls = "klu", *csv = NULL, *method = "bdf";
    double rtol = 1e-8, atol = 1e-12, tend = 20, dt = 0.01;
    int nf = 10, reps = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
        const char *k = argv[i], *v = argv[i + 1];
        if (!strcmp(k, "--ls")) ls = v;
        else if (!strcmp(k, "--method")) method = v;
        else if (!strcmp(k, "--rtol")) rtol = atof(v);
        else if (!strcmp(k, "--atol")) atol = atof(v);
        else if (!strcmp(k, "--t-end")) tend = atof(v);
        else if (!strcmp(k, "--dt")) dt = atof(v);
        else if (!strcmp(k, "--flex")) nf = atoi(v);
        else if (!strcmp(k, "--reps")) reps = atoi(v);
        else if (!strcmp(k, "--csv")) csv = v;
        else { fprintf(stderr, "floor_coupled: unknown option %s\n", k); return 2; }
    }
    prob p;
    if (build(&p, nf)) {
        fprintf(stderr, "floor_coupled: mode computation failed\n");
        return 3;
    }
    p.klu = !strcmp(ls, "klu");
    int N = p.n;
    long nout = (long)floor(tend / dt + 1e-9) + 1;
    double *rows = malloc((size_t)nout * 3 * sizeof(double)), best = INFINITY;
    long st_steps = 0, st_rhs = 0, st_setups = 0, st_lrhs = 0;
    for (int r = 0; r < reps; ++r) {
        SUNContext ctx;
        double t0 = now();
        CK(SUNContext_Create(NULL, &ctx));
        N_Vector y = N_VNew_Serial(N, ctx);
        /* bpsim's compiled vector operations (nvfast.h), for every method */
        CK(bp_nvector_fast_ops(y));
        double *yv = N_VGetArrayPointer(y), f0, fd0;
        memset(yv, 0, (size_t)N * sizeof(double));
        base(&p, 0.0, &f0, &fd0);           /* comoving: everything moves with the base */
        for (int j = 0; j < nf; ++j) {
            yv[2 * j] = p.nt[j] * f0;
            yv[2 * j + 1] = p.nt[j] * fd0;
        }
        yv[2 * nf] = f0;
        yv[2 * nf + 2] = fd0;
        if (!strcmp(method, "erk")) {     /* ERKStep, order 8, landing on every output */
            void *ark = floor_erk_create(rhs, y, ctx, &p, rtol, atol);
            CK(ark ? 0 : -1);
            output(&p, 0.0, yv, rows);
            for (long io = 1; io < nout; ++io) {
                double t;
                CK(ERKStepSetStopTime(ark, io * dt));
                CK(ERKStepEvolve(ark, io * dt, y, &t, ARK_NORMAL));
                output(&p, io * dt, yv, rows + 3 * io);
            }
            double el = now() - t0;
            ERKStepGetNumSteps(ark, &st_steps);
            ERKStepGetNumRhsEvals(ark, &st_rhs);
            st_setups = st_lrhs = 0;
            ERKStepFree(&ark);
            N_VDestroy(y);
            SUNContext_Free(&ctx);
            if (el < best)
                best = el;
            continue;
        }
        void *cv = CVodeCreate(CV_BDF, ctx);
        CK(CVodeInit(cv, rhs, 0.0, y));
        CK(CVodeSetUserData(cv, &p));
        CK(CVodeSStolerances(cv, rtol, atol));
        CK(CVodeSetMaxNumSteps(cv, 100000000L));
        SUNMatrix A;
        SUNLinearSolver LS;
        if (p.klu) {
            A = SUNSparseMatrix(N, N, p.nnz, CSC_MAT, ctx);
            LS = SUNLinSol_KLU(y, A, ctx);
            SUNLinSol_KLUSetOrdering(LS, 0);
        } else {
            A = SUNDenseMatrix(N, N, ctx);
            LS = SUNLinSol_Dense(y, A, ctx);
        }
        CK(CVodeSetLinearSolver(cv, LS, A));
        CK(CVodeSetJacFn(cv, jac));
        CK(CVodeSetStopTime(cv, tend));
        output(&p, 0.0, yv, rows);
        for (long io = 1; io < nout; ++io) {
            double t;
            CK(CVode(cv, io * dt, y, &t, CV_NORMAL));
            output(&p, io * dt, yv, rows + 3 * io);
        }
        double el = now() - t0;
        long v = 0;
        CVodeGetNumSteps(cv, &v); st_steps = v;
        CVodeGetNumRhsEvals(cv, &v); st_rhs = v;
        CVodeGetNumLinSolvSetups(cv, &v); st_setups = v;
        CVodeGetNumLinRhsEvals(cv, &v); st_lrhs = v;
        CVodeFree(&cv);
        SUNLinSolFree(LS);
        SUNMatDestroy(A);
        N_VDestroy(y);
        SUNContext_Free(&ctx);
        if (el < best)
            best = el;
    }
    if (csv) {
        bench_csv out;
        FILE *f = bench_csv_open(&out);
        if (!f) { perror(csv); return 4; }
        fprintf(f, "t_s,wL_m,yp_m,dQ_N\n");
        for (long i = 0; i < nout; ++i)
            fprintf(f, "%.10g,%.17g,%.17g,%.17g\n", i * dt, rows[3 * i], rows[3 * i + 1],
                    rows[3 * i + 2]);
        if (bench_csv_close(&out, csv)) return 4;
    }
    int erk = !strcmp(method, "erk");
    printf("{\"driver\": \"floor_coupled\", \"states\": %d, \"method\": \"%s\", "
           "\"linear_solver\": \"%s\", \"rtol\": %g, \"atol\": %g, \"t_end_s\": %g, "
           "\"steps\": %ld, \"rhs_evals\": %ld, \"lin_setups\": %ld, \"reps\": %d, "
           "\"wall_time_s\": %.9g}\n",
           N, erk ? "erk" : "bdf", erk ? "none" : ls, rtol, atol, tend, st_steps,
           st_rhs + st_lrhs, st_setups, reps, best);
    return 0;
}
