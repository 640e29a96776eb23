/* floor_delayed.c - the floor of bpsim's delayed model for `make bench`: a minimal CVODE
 * driver of the paper's delayed cable coupling (Eqs. 30-32) on the Fig. 8 case
 * (cases/coupling-fig8.ini: 10 flexural + 25 cable modes, a_b = 10 cm, Dt = 1 ms), the
 * equations of src/models/delayed.c hard-coded (model.delayed_angle = theta, no axial block):
 *
 *   a_j = b_j - N~_j f,  theta = sum_j a_j (Y_j - psi_j(lb))/lc,  rate = theta',
 *   Fc = mp lc rate^2,  dTc(0) = EcAc sum_k (c_k - N~_ck Fc) k_k + Fc,  dQ = dTc(0) theta,
 *   b_j'' + w_j^2 b_j = N~_j w_j^2 f + psi_j(lb)/N_jj P,   c_k'' + w_ck^2 c_k = N~_ck w_ck^2 Fc,
 *   P(t) = dQ(t - Dt) (dQ = 0 before t = 0), or P = dQ(t) when Dt = 0.
 *
 * No bpsim machinery (libbpsim only computes the modes).  The delay, as minimal as it gets
 * with the same strategy as src/ode/dde.c: CV_ONE_STEP, every accepted step's (t, dQ, dQ')
 * stored (dQ' from CVodeGetDky(t, 1)), cubic Hermite between them, the step capped at Dt,
 * stops and re-inits on the breaking points k Dt (k = 1..5), outputs by CVodeGetDky.
 * With Dt = 0 it is a plain ODE run (CV_NORMAL to each output, as bpsim).  BDF + Newton with
 * the analytic Jacobian (block diagonals, dFc/dv in the cable rows, dP/dy in the flexural
 * rows when Dt = 0) in KLU or dense, same tolerances, stop time t_end.
 *
 * --method erk: ERKStep (Fehlberg 13-7-8, the cubic Hermite interpolant) with the same
 * history, cap and breaking points, and every output time a stop as well (bpsim's erk
 * lands on its outputs, docs/solvers.md).
 *
 *   floor_delayed [--ls klu|dense] [--method bdf|erk] [--rtol R] [--atol A] [--t-end T]
 *                 [--dt DT] [--delay D] [--flex N] [--cable M] [--reps K] [--csv FILE]  */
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

#include "modes/cablemodes.h"
#include "modes/flexmodes.h"
#include "ode/nvfast.h"
#include "benchcsv.h"
#include "floor_erk.h"

typedef struct {
    int nf, nc, n;
    double *wf2, *ntf, *tipN, *cpos, *psit;   /* flexural */
    double *wc2, *ntc, *kc;                   /* cable    */
    double a, wb, zb, mp, lc, EA, delay, static_sum;
    /* history of dQ: accepted steps */
    double *ht, *hz, *hzd;
    long hlo, hn, hcap;
    /* Jacobian pattern (CSC) and a dense scratch */
    int nnz, *colptr, *rowind;
    double *Jd;
    int klu;
} prob;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void base(const prob *p, double t, double *f, double *fd, double *fdd)
{
    double e = p->a * exp(-p->zb * t), s = sin(p->wb * t), c = cos(p->wb * t);
    double w = p->wb, z = p->zb;
    *f = e * s;
    *fd = e * (w * c - z * s);
    if (fdd) *fdd = e * ((z * z - w * w) * s - 2.0 * z * w * c);
}

/* theta and its rate */
static void angle(const prob *p, double t, const double *y, double *th, double *rate)
{
    double f, fd;
    base(p, t, &f, &fd, NULL);
    double a = 0, ad = 0;
    for (int j = 0; j < p->nf; ++j) {
        a += (y[2 * j] - p->ntf[j] * f) * p->cpos[j];
        ad += (y[2 * j + 1] - p->ntf[j] * fd) * p->cpos[j];
    }
    *th = a;
    *rate = ad;
}

static double tension(const prob *p, const double *y, double Fc)
{
    const double *c = y + 2 * p->nf;
    double s = 0;
    for (int k = 0; k < p->nc; ++k)
        s += (c[2 * k] - p->ntc[k] * Fc) * p->kc[k];
    return p->EA * s + Fc;
}

static double hist_eval(const prob *p, double s)
{
    if (s <= 0.0 || p->hn == 0)
        return 0.0;
    long lo = p->hlo, hi = p->hn - 1;
    if (s >= p->ht[hi])          /* s = t_n up to round-off (h = Dt) */
        return p->hz[hi];
    while (hi - lo > 1) {
        long mid = (lo + hi) / 2;
        if (p->ht[mid] <= s) lo = mid; else hi = mid;
    }
    double h = p->ht[hi] - p->ht[lo], x = (s - p->ht[lo]) / h;
    double h00 = (1 + 2 * x) * (1 - x) * (1 - x), h10 = x * (1 - x) * (1 - x);
    double h01 = x * x * (3 - 2 * x), h11 = x * x * (x - 1);
    return h00 * p->hz[lo] + h10 * h * p->hzd[lo] + h01 * p->hz[hi] + h11 * h * p->hzd[hi];
}

static void hist_push(prob *p, double t, double z, double zd)
{
    if (p->hn == p->hcap) {      /* drop what the delay can no longer read, or grow */
        long keep = p->hlo > 0 ? p->hlo - 1 : 0;
        if (keep > p->hcap / 2) {
            memmove(p->ht, p->ht + keep, (size_t)(p->hn - keep) * sizeof(double));
            memmove(p->hz, p->hz + keep, (size_t)(p->hn - keep) * sizeof(double));
            memmove(p->hzd, p->hzd + keep, (size_t)(p->hn - keep) * sizeof(double));
            p->hn -= keep;
            p->hlo -= keep;
        } else {
            p->hcap *= 2;
            p->ht = realloc(p->ht, (size_t)p->hcap * sizeof(double));
            p->hz = realloc(p->hz, (size_t)p->hcap * sizeof(double));
            p->hzd = realloc(p->hzd, (size_t)p->hcap * sizeof(double));
        }
    }
    p->ht[p->hn] = t;
    p->hz[p->hn] = z;
    p->hzd[p->hn] = zd;
    p->hn++;
    while (p->hlo + 1 < p->hn && p->ht[p->hlo + 1] < t - 2.0 * p->delay)
        p->hlo++;
}

static int rhs(realtype t, N_Vector Y, N_Vector Yd, void *u)
{
    const prob *p = u;
    const double *y = N_VGetArrayPointer(Y);
    double *yd = N_VGetArrayPointer(Yd), f, fd, fdd, th, rate;
    base(p, t, &f, &fd, &fdd);
    angle(p, t, y, &th, &rate);
    double Fc = p->mp * p->lc * rate * rate;
    double P = p->delay > 0 ? hist_eval(p, t - p->delay) : tension(p, y, Fc) * th;
    for (int j = 0; j < p->nf; ++j) {
        yd[2 * j] = y[2 * j + 1];
        yd[2 * j + 1] = -p->wf2[j] * y[2 * j] + p->ntf[j] * p->wf2[j] * f + p->tipN[j] * P;
    }
    const double *c = y + 2 * p->nf;
    double *cd = yd + 2 * p->nf;
    for (int k = 0; k < p->nc; ++k) {   /* undamped cable: Fc' is not needed */
        cd[2 * k] = c[2 * k + 1];
        cd[2 * k + 1] = -p->wc2[k] * c[2 * k] + p->ntc[k] * p->wc2[k] * Fc;
    }
    return 0;
}

#define JD(r, c) p->Jd[(size_t)(c) * p->n + (r)]

/* the Jacobian into the dense scratch Jd (column-major) */
static void jac_fill(const prob *p, double t, const double *y)
{
    int nf = p->nf, nc = p->nc, of = 2 * nf;
    memset(p->Jd, 0, (size_t)p->n * p->n * sizeof(double));
    for (int j = 0; j < nf; ++j) {
        JD(2 * j, 2 * j + 1) = 1.0;
        JD(2 * j + 1, 2 * j) = -p->wf2[j];
    }
    for (int k = 0; k < nc; ++k) {
        JD(of + 2 * k, of + 2 * k + 1) = 1.0;
        JD(of + 2 * k + 1, of + 2 * k) = -p->wc2[k];
    }
    double th, rate;
    angle(p, t, y, &th, &rate);
    for (int k = 0; k < nc; ++k)
        for (int j = 0; j < nf; ++j)
            JD(of + 2 * k + 1, 2 * j + 1) +=
                p->wc2[k] * p->ntc[k] * 2.0 * p->mp * p->lc * rate * p->cpos[j];
    if (p->delay == 0.0) {
        double Fc = p->mp * p->lc * rate * rate, T = tension(p, y, Fc);
        for (int j = 0; j < nf; ++j) {
            double g = p->tipN[j];
            for (int i = 0; i < nf; ++i) {
                JD(2 * j + 1, 2 * i) += g * T * p->cpos[i];
                JD(2 * j + 1, 2 * i + 1) +=
                    g * th * p->static_sum * 2.0 * p->mp * p->lc * rate * p->cpos[i];
            }
            for (int k = 0; k < nc; ++k)
                JD(2 * j + 1, of + 2 * k) += g * th * p->EA * p->kc[k];
        }
    }
}

static int jac(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *u, N_Vector t1,
               N_Vector t2, N_Vector t3)
{
    (void)fy; (void)t1; (void)t2; (void)t3;
    prob *p = u;
    jac_fill(p, t, N_VGetArrayPointer(y));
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

/* structural pattern: the fill of jac_fill at a state with every coupling non-zero */
static void pattern(prob *p)
{
    int n = p->n, nf = p->nf, nc = p->nc, of = 2 * nf;
    char *m = calloc((size_t)n * n, 1);
#define MK(r, c) m[(size_t)(c) * n + (r)] = 1
    for (int j = 0; j < nf; ++j) { MK(2 * j, 2 * j + 1); MK(2 * j + 1, 2 * j); MK(2 * j + 1, 2 * j + 1); }
    for (int k = 0; k < nc; ++k) {
        MK(of + 2 * k, of + 2 * k + 1); MK(of + 2 * k + 1, of + 2 * k); MK(of + 2 * k + 1, of + 2 * k + 1);
        for (int j = 0; j < nf; ++j) MK(of + 2 * k + 1, 2 * j + 1);
    }
    if (p->delay == 0.0)
        for (int j = 0; j < nf; ++j) {
            for (int i = 0; i < nf; ++i) { MK(2 * j + 1, 2 * i); MK(2 * j + 1, 2 * i + 1); }
            for (int k = 0; k < nc; ++k) MK(2 * j + 1, of + 2 * k);
        }
    p->colptr = calloc((size_t)n + 1, sizeof(int));
    p->nnz = 0;
    for (size_t i = 0; i < (size_t)n * n; ++i) p->nnz += m[i];
    p->rowind = calloc((size_t)p->nnz, sizeof(int));
    int k = 0;
    for (int c = 0; c < n; ++c) {
        p->colptr[c] = k;
        for (int r = 0; r < n; ++r)
            if (m[(size_t)c * n + r]) p->rowind[k++] = r;
    }
    p->colptr[n] = k;
    free(m);
#undef MK
}

static int build(prob *p, int nf, int nc, double delay)
{
    memset(p, 0, sizeof *p);
    bp_flex_params fp = {.EI_Nm2 = 57.4, .length_m = 5, .mass_per_length_kg_m = 0.7,
                         .mass_kg = 0.07, .cable_length_m = 5, .g_m_s2 = 9.81, .pendulum = 1};
    bp_cable_params cp = {.EA_N = 44.5, .density_kg_m3 = 1100, .area_m2 = 7.0686e-6,
                          .length_m = 5, .mass_kg = 0.07, .paper_projection = 0};
    bp_flexmodes *fm;
    bp_cablemodes *cm;
    if (bp_flexmodes_create(&fp, nf, &fm) || bp_cablemodes_create(&cp, nc, &cm))
        return -1;
    p->nf = nf; p->nc = nc; p->n = 2 * (nf + nc);
    p->a = 0.10; p->wb = 2.0 * M_PI * 0.4; p->zb = 0.3;
    p->mp = 0.07; p->lc = 5; p->EA = 44.5; p->delay = delay;
    p->wf2 = calloc(nf, sizeof(double)); p->ntf = calloc(nf, sizeof(double));
    p->tipN = calloc(nf, sizeof(double)); p->cpos = calloc(nf, sizeof(double));
    p->psit = calloc(nf, sizeof(double));
    p->wc2 = calloc(nc, sizeof(double)); p->ntc = calloc(nc, sizeof(double));
    p->kc = calloc(nc, sizeof(double));
    for (int j = 0; j < nf; ++j) {
        p->wf2[j] = fm->omega_rad_s[j] * fm->omega_rad_s[j];
        p->ntf[j] = fm->Nbj_kg[j] / fm->Njj_kg[j];
        p->tipN[j] = fm->psi_tip[j] / fm->Njj_kg[j];
        p->cpos[j] = (fm->Y_m[j] - fm->psi_tip[j]) / p->lc;
        p->psit[j] = fm->psi_tip[j];
    }
    p->static_sum = 1.0;
    for (int k = 0; k < nc; ++k) {
        p->wc2[k] = cm->omega_rad_s[k] * cm->omega_rad_s[k];
        p->ntc[k] = cm->Nbj_over_Njj_m_N[k];
        p->kc[k] = cm->k_rad_m[k];
        p->static_sum -= p->EA * p->ntc[k] * p->kc[k];
    }
    p->hcap = 1024;
    p->ht = malloc(p->hcap * sizeof(double));
    p->hz = malloc(p->hcap * sizeof(double));
    p->hzd = malloc(p->hcap * sizeof(double));
    p->Jd = calloc((size_t)p->n * p->n, sizeof(double));
    pattern(p);
    return 0;
}

/* dQ and dQ' at (t, y, ydot) */
static void dq_of(const prob *p, double t, const double *y, const double *yd, double *z,
                  double *zd)
{
    double th, rate;
    angle(p, t, y, &th, &rate);
    double f, fd, fdd;
    base(p, t, &f, &fd, &fdd);
    double rd = 0;
    for (int j = 0; j < p->nf; ++j)
        rd += (yd[2 * j + 1] - p->ntf[j] * fdd) * p->cpos[j];
    double Fc = p->mp * p->lc * rate * rate, Fcd = 2.0 * p->mp * p->lc * rate * rd;
    double T = tension(p, y, Fc), Td = Fcd;
    const double *cd = yd + 2 * p->nf;
    for (int k = 0; k < p->nc; ++k)
        Td += p->EA * (cd[2 * k] - p->ntc[k] * Fcd) * p->kc[k];
    *z = T * th;
    if (zd) *zd = Td * th + T * rate;
}

static void output(const prob *p, double t, const double *y, double *row)
{
    double f, fd, wL;
    base(p, t, &f, &fd, NULL);
    wL = f;
    for (int j = 0; j < p->nf; ++j)
        wL += (y[2 * j] - p->ntf[j] * f) * p->psit[j];
    double th, rate;
    angle(p, t, y, &th, &rate);
    double Fc = p->mp * p->lc * rate * rate, T = tension(p, y, Fc);
    row[0] = wL;
    row[1] = T * th;
    row[2] = T;
}

#define CK(x) do { if ((x) < 0) { fprintf(stderr, "floor_delayed: %s failed\n", #x); exit(3); } } while (0)

/* The ERK run: as the BDF one, one step at a time with the step capped at the delay, the
 * history pushed from each step's end (slope from the interpolant), stops on the breaking
 * points k Dt (k <= 5, re-init there) and on every output time. */
static double run_erk(prob *p, SUNContext ctx, N_Vector y, N_Vector yd, double rtol,
                      double atol, double tend, double dt, double delay, long nout,
                      double *rows, long *steps, long *nrhs, long *reinits)
{
    int N = p->n;
    double *yv = N_VGetArrayPointer(y), *ydv = N_VGetArrayPointer(yd);
    void *ark = floor_erk_create(rhs, y, ctx, p, rtol, atol);
    CK(ark ? 0 : -1);
    if (delay > 0)
        CK(ERKStepSetMaxStep(ark, delay));
    output(p, 0.0, yv, rows);
    double z, zd;
    rhs(0.0, y, yd, p);
    dq_of(p, 0.0, yv, ydv, &z, &zd);
    hist_push(p, 0.0, z, zd);
    long io = 1;
    int kb = 1;
    double t = 0.0, tol = 1e-12 * tend;
    *reinits = 0;
    while (t < tend) {
        double brk = (delay > 0 && kb <= 5 && kb * delay < tend) ? kb * delay : tend;
        double stop = (io < nout && io * dt < brk - tol) ? io * dt : brk, tn;
        CK(ERKStepSetStopTime(ark, stop));
        CK(ERKStepEvolve(ark, stop, y, &tn, delay > 0 ? ARK_ONE_STEP : ARK_NORMAL));
        if (delay > 0) {
            N_Vector vd = N_VMake_Serial(N, ydv, ctx);
            CK(ERKStepGetDky(ark, tn, 1, vd));
            N_VDestroy(vd);
            dq_of(p, tn, yv, ydv, &z, &zd);
            hist_push(p, tn, z, zd);
        }
        for (; io < nout && io * dt <= tn + tol; ++io)
            output(p, io * dt, yv, rows + 3 * io);
        t = tn;
        if (tn == brk && tn < tend) {
            CK(ERKStepReInit(ark, rhs, tn, y));
            ++*reinits;
            ++kb;
        }
    }
    long v = 0;
    ERKStepGetNumSteps(ark, &v);
    *steps = v;
    ERKStepGetNumRhsEvals(ark, &v);
    *nrhs = v;
    ERKStepFree(&ark);
    return 0.0;
}

int main(int argc, char **argv)
{
    const char *ls = "klu", *csv = NULL, *method = "bdf";
    double rtol = 1e-8, atol = 1e-12, tend = 20, dt = 0.01, delay = 0.001;
    int nf = 10, nc = 25, reps = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
        const char *k = argv[i], *v = argv[i + 1];
        if (!strcmp(k, "--ls")) ls = v;
        else if (!strcmp(k, "--method")) method = v;
        else if (!strcmp(k, "--rtol")) rtol = atof(v);
        else if (!strcmp(k, "--atol")) atol = atof(v);
        else if (!strcmp(k, "--t-end")) tend = atof(v);
        else if (!strcmp(k, "--dt")) dt = atof(v);
        else if (!strcmp(k, "--delay")) delay = atof(v);
        else if (!strcmp(k, "--flex")) nf = atoi(v);
        else if (!strcmp(k, "--cable")) nc = atoi(v);
        else if (!strcmp(k, "--reps")) reps = atoi(v);
        else if (!strcmp(k, "--csv")) csv = v;
        else { fprintf(stderr, "floor_delayed: unknown option %s\n", k); return 2; }
    }
    prob p;
    if (build(&p, nf, nc, delay)) {
        fprintf(stderr, "floor_delayed: mode computation failed\n");
        return 3;
    }
    p.klu = !strcmp(ls, "klu");
    int N = p.n;
    long nout = (long)floor(tend / dt + 1e-9) + 1;
    double *rows = malloc((size_t)nout * 3 * sizeof(double));
    double *yw = malloc((size_t)N * sizeof(double)), *ydw = malloc((size_t)N * sizeof(double));
    double best = INFINITY;
    long st_steps = 0, st_rhs = 0, st_setups = 0, st_lrhs = 0, reinits = 0;
    for (int r = 0; r < reps; ++r) {
        p.hn = p.hlo = 0;
        SUNContext ctx;
        double t0 = now();
        CK(SUNContext_Create(NULL, &ctx));
        N_Vector y = N_VNew_Serial(N, ctx), yd = N_VNew_Serial(N, ctx);
        /* bpsim's compiled vector operations (nvfast.h), for every method */
        CK(bp_nvector_fast_ops(y) || bp_nvector_fast_ops(yd) ? -1 : 0);
        double *yv = N_VGetArrayPointer(y), f0, fd0;
        memset(yv, 0, (size_t)N * sizeof(double));
        base(&p, 0.0, &f0, &fd0, NULL);
        for (int j = 0; j < nf; ++j)
            yv[2 * j + 1] = p.ntf[j] * fd0;           /* comoving */
        if (!strcmp(method, "erk")) {
            double el = run_erk(&p, ctx, y, yd, rtol, atol, tend, dt, delay, nout, rows,
                                &st_steps, &st_rhs, &reinits);
            st_setups = st_lrhs = 0;
            el = now() - t0;
            N_VDestroy(y);
            N_VDestroy(yd);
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
        output(&p, 0.0, yv, rows);
        long io = 1;
        reinits = 0;
        if (delay > 0) {
            CK(CVodeSetMaxStep(cv, delay));
            double z, zd;
            rhs(0.0, y, yd, &p);
            dq_of(&p, 0.0, yv, N_VGetArrayPointer(yd), &z, &zd);
            hist_push(&p, 0.0, z, zd);
            int kb = 1;
            double t = 0.0, stop = (kb <= 5 && kb * delay < tend) ? kb * delay : tend;
            CK(CVodeSetStopTime(cv, stop));
            N_Vector vw = N_VMake_Serial(N, yw, ctx), vdw = N_VMake_Serial(N, ydw, ctx);
            while (t < tend) {
                double tn;
                CK(CVode(cv, stop, y, &tn, CV_ONE_STEP));
                CK(CVodeGetDky(cv, tn, 1, vdw));
                dq_of(&p, tn, yv, ydw, &z, &zd);
                hist_push(&p, tn, z, zd);
                for (; io < nout && io * dt <= tn + 1e-12 * tend; ++io) {
                    double to = fmin(io * dt, tn);
                    CK(CVodeGetDky(cv, to, 0, vw));
                    output(&p, to, yw, rows + 3 * io);
                }
                t = tn;
                if (tn == stop && tn < tend) {
                    CK(CVodeReInit(cv, tn, y));
                    reinits++;
                    ++kb;
                    stop = (kb <= 5 && kb * delay < tend) ? kb * delay : tend;
                    CK(CVodeSetStopTime(cv, stop));
                }
            }
            N_VDestroy(vw);
            N_VDestroy(vdw);
        } else {
            CK(CVodeSetStopTime(cv, tend));
            for (; io < nout; ++io) {
                double t;
                CK(CVode(cv, io * dt, y, &t, CV_NORMAL));
                output(&p, io * dt, yv, rows + 3 * io);
            }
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
        N_VDestroy(yd);
        SUNContext_Free(&ctx);
        if (el < best)
            best = el;
    }
    if (csv) {
        bench_csv out;
        FILE *f = bench_csv_open(&out);
        if (!f) { perror(csv); return 4; }
        fprintf(f, "t_s,wL_m,dQ_N,dTc_pivot_N\n");
        for (long i = 0; i < nout; ++i)
            fprintf(f, "%.10g,%.17g,%.17g,%.17g\n", i * dt, rows[3 * i], rows[3 * i + 1],
                    rows[3 * i + 2]);
        if (bench_csv_close(&out, csv)) return 4;
    }
    int erk = !strcmp(method, "erk");
    printf("{\"driver\": \"floor_delayed\", \"states\": %d, \"delay_s\": %g, \"method\": \"%s\", "
           "\"linear_solver\": \"%s\", \"rtol\": %g, \"atol\": %g, \"t_end_s\": %g, "
           "\"steps\": %ld, \"rhs_evals\": %ld, \"lin_setups\": %ld, \"reinits\": %ld, "
           "\"reps\": %d, \"wall_time_s\": %.9g}\n",
           N, delay, erk ? "erk" : "bdf", erk ? "none" : ls, rtol, atol, tend, st_steps,
           st_rhs + st_lrhs, st_setups, reinits, reps, best);
    return 0;
}
