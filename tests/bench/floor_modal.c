/* floor_modal.c - the floor of bpsim's linear and cable models for `make bench`: a minimal
 * CVODE driver with the displacement-form modal equations hard-coded (no case files, no
 * model/solver/run machinery of bpsim; libbpsim only computes the modes):
 *
 *     b_j'' + 2 zeta w_j b_j' + w_j^2 b_j = N~_j (w_j^2 s + 2 zeta w_j s'),
 *
 * linear (cases/paper.ini, paper Fig. 4): s = f = a e^(-zb t) sin(wb t), the beam-pendulum
 *   modes, comoving start; outputs wL, yp, wL', Q at every dt;
 * cable  (cases/cable-fig7.ini, paper Fig. 7): s = Fc = mp lc phi' ^2 of the prescribed swing
 *   phi = phi_mx sin(w_o t), the cable + tip-mass modes, start at rest; outputs the tip
 *   stretch and the pivot and tip tensions (static correction) at every dt.
 *
 * Same settings as bpsim: BDF + Newton with the analytic Jacobian (3 entries per mode, the
 * same pattern) in a dense or KLU (AMD) solver, or Adams + fixed point; SStolerances;
 * stop time t_end; CV_NORMAL to each output time.  --method erk: ARKODE ERKStep with the
 * Fehlberg 13-7-8 table, the cubic Hermite interpolant, and each output time as the stop
 * time (bpsim's erk lands on its outputs, docs/solvers.md).  The timed loop is what bpsim's
 * summary.json wall_time_s covers: CVODE set-up, the integration, the outputs.
 *
 *   floor_modal linear|cable [--ls dense|klu] [--method bdf|adams|erk] [--rtol R] [--atol A]
 *               [--t-end T] [--dt DT] [--modes N] [--reps K] [--csv FILE]
 * prints one JSON line (best loop time of K repetitions, CVODE statistics). */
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
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#include <time.h>

#include "modes/cablemodes.h"
#include "modes/flexmodes.h"
#include "ode/nvfast.h"
#include "benchcsv.h"
#include "floor_erk.h"

typedef struct {
    int cable, n;
    double *w2, *cz, *g1, *g2;       /* w^2, 2 zeta w, N~ w^2, N~ 2 zeta w            */
    double *nt, *c1, *c2, *c3;       /* N~ and the output weights                     */
    /* linear: base */
    double a, wb, zb, mp, wo2, lc;
    /* cable: swing */
    double sw_a, sw_w, EA, static_tip;
} prob;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void load(const prob *p, double t, double *s, double *sd)
{
    if (p->cable) {
        double c = cos(p->sw_w * t);
        *s = p->sw_a * p->sw_w * p->sw_w * c * c;
        *sd = -p->sw_a * p->sw_w * p->sw_w * p->sw_w * sin(2.0 * p->sw_w * t);
    } else {
        double e = p->a * exp(-p->zb * t), sn = sin(p->wb * t), cs = cos(p->wb * t);
        *s = e * sn;
        *sd = e * (p->wb * cs - p->zb * sn);
    }
}

static int rhs(realtype t, N_Vector Y, N_Vector Yd, void *u)
{
    const prob *p = u;
    const double *y = N_VGetArrayPointer(Y);
    double *yd = N_VGetArrayPointer(Yd), s, sd;
    load(p, t, &s, &sd);
    for (int j = 0; j < p->n; ++j) {
        yd[2 * j] = y[2 * j + 1];
        yd[2 * j + 1] = -p->w2[j] * y[2 * j] - p->cz[j] * y[2 * j + 1] + p->g1[j] * s +
                        p->g2[j] * sd;
    }
    return 0;
}

static int jac_dense(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *u, N_Vector t1,
                     N_Vector t2, N_Vector t3)
{
    (void)t; (void)y; (void)fy; (void)t1; (void)t2; (void)t3;
    const prob *p = u;
    for (int j = 0; j < p->n; ++j) {
        SM_ELEMENT_D(J, 2 * j, 2 * j + 1) = 1.0;
        SM_ELEMENT_D(J, 2 * j + 1, 2 * j) = -p->w2[j];
        SM_ELEMENT_D(J, 2 * j + 1, 2 * j + 1) = -p->cz[j];
    }
    return 0;
}

static int jac_klu(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *u, N_Vector t1,
                   N_Vector t2, N_Vector t3)
{
    (void)t; (void)y; (void)fy; (void)t1; (void)t2; (void)t3;
    const prob *p = u;
    sunindextype *cp = SUNSparseMatrix_IndexPointers(J), *ri = SUNSparseMatrix_IndexValues(J);
    double *v = SUNSparseMatrix_Data(J);
    int k = 0;
    for (int j = 0; j < p->n; ++j) {
        cp[2 * j] = k;                       /* column q_j: row v_j */
        ri[k] = 2 * j + 1; v[k++] = -p->w2[j];
        cp[2 * j + 1] = k;                   /* column v_j: rows q_j, v_j */
        ri[k] = 2 * j; v[k++] = 1.0;
        ri[k] = 2 * j + 1; v[k++] = -p->cz[j];
    }
    cp[2 * p->n] = k;
    return 0;
}

static int build(prob *p, int cable, int n)
{
    memset(p, 0, sizeof *p);
    p->cable = cable;
    p->n = n;
    p->w2 = calloc(n, sizeof(double)); p->cz = calloc(n, sizeof(double));
    p->g1 = calloc(n, sizeof(double)); p->g2 = calloc(n, sizeof(double));
    p->nt = calloc(n, sizeof(double)); p->c1 = calloc(n, sizeof(double));
    p->c2 = calloc(n, sizeof(double)); p->c3 = calloc(n, sizeof(double));
    double zeta = 0.0;   /* beam.damping_ratio = cable.damping_ratio = 0 in both cases */
    const double *w;
    if (!cable) {        /* cases/paper.ini */
        bp_flex_params fp = {.EI_Nm2 = 57.4, .length_m = 5, .mass_per_length_kg_m = 0.7,
                             .mass_kg = 0.07, .cable_length_m = 5, .g_m_s2 = 9.81,
                             .pendulum = 1};
        bp_flexmodes *m;
        if (bp_flexmodes_create(&fp, n, &m))
            return -1;
        p->a = 0.01; p->wb = 2.0 * M_PI * 0.4; p->zb = 0.3;
        p->mp = 0.07; p->lc = 5; p->wo2 = 9.81 / 5;
        w = m->omega_rad_s;
        for (int j = 0; j < n; ++j) {
            p->nt[j] = m->Nbj_kg[j] / m->Njj_kg[j];
            p->c1[j] = m->psi_tip[j];
            p->c2[j] = m->Y_m[j];
        }
        for (int j = 0; j < n; ++j) {
            p->w2[j] = w[j] * w[j]; p->cz[j] = 2 * zeta * w[j];
            p->g1[j] = p->nt[j] * p->w2[j]; p->g2[j] = p->nt[j] * p->cz[j];
        }
        /* the modes are not freed: the process ends after the run */
    } else {             /* cases/cable-fig7.ini */
        bp_cable_params cp = {.EA_N = 44.5, .density_kg_m3 = 1100, .area_m2 = 7.0686e-6,
                              .length_m = 5, .mass_kg = 0.07, .paper_projection = 0};
        bp_cablemodes *m;
        if (bp_cablemodes_create(&cp, n, &m))
            return -1;
        double wo = sqrt(9.81 / 5), phi = 1.0;
        p->sw_w = wo; p->sw_a = 0.07 * 5 * phi * phi;
        p->EA = 44.5; p->static_tip = 5 / 44.5; p->mp = 0.07;
        w = m->omega_rad_s;
        for (int j = 0; j < n; ++j) {
            p->nt[j] = m->Nbj_over_Njj_m_N[j];
            p->c1[j] = m->sin_klc[j];          /* psi at the mass    */
            p->c2[j] = m->k_rad_m[j];          /* psi' at the pivot  */
            p->c3[j] = m->dpsi_tip_1_m[j];     /* psi' at the mass   */
            p->w2[j] = w[j] * w[j]; p->cz[j] = 2 * zeta * w[j];
            p->g1[j] = p->nt[j] * p->w2[j]; p->g2[j] = p->nt[j] * p->cz[j];
        }
    }
    return 0;
}

/* outputs at t into row[4] */
static void output(const prob *p, double t, const double *y, double *row)
{
    double s, sd;
    load(p, t, &s, &sd);
    double s1 = 0, s2 = 0, s3 = 0, sv = 0;
    for (int j = 0; j < p->n; ++j) {
        double a = y[2 * j] - p->nt[j] * s;
        s1 += a * p->c1[j];
        s2 += a * p->c2[j];
        if (p->cable)
            s3 += a * p->c3[j];
        else
            sv += (y[2 * j + 1] - p->nt[j] * sd) * p->c1[j];
    }
    if (p->cable) {
        row[0] = s1 + p->static_tip * s;            /* uc(lc)        */
        row[1] = p->EA * s2 + s;                    /* dTc(0)        */
        row[2] = (s - (p->EA * s3 + s)) / p->mp;    /* uc''(lc)      */
        row[3] = s;
    } else {
        double wL = s + s1, yp = s + s2;
        row[0] = wL;
        row[1] = yp;
        row[2] = sd + sv;
        row[3] = p->mp * p->wo2 * (wL - yp);
    }
}

#define CK(x) do { if ((x) < 0) { fprintf(stderr, "floor_modal: %s failed\n", #x); exit(3); } } while (0)

int main(int argc, char **argv)
{
    if (argc < 2 || (strcmp(argv[1], "linear") && strcmp(argv[1], "cable"))) {
        fprintf(stderr, "usage: floor_modal linear|cable [options]\n");
        return 2;
    }
    int cable = !strcmp(argv[1], "cable");
    const char *ls = "klu", *method = "bdf", *csv = NULL;
    double rtol = 1e-8, atol = cable ? 1e-14 : 1e-12, tend = cable ? 5 : 20;
    double dt = cable ? 0.001 : 0.01;
    int n = cable ? 25 : 10, reps = 3;
    for (int i = 2; i + 1 < argc; i += 2) {
        const char *k = argv[i], *v = argv[i + 1];
        if (!strcmp(k, "--ls")) ls = v;
        else if (!strcmp(k, "--method")) method = v;
        else if (!strcmp(k, "--rtol")) rtol = atof(v);
        else if (!strcmp(k, "--atol")) atol = atof(v);
        else if (!strcmp(k, "--t-end")) tend = atof(v);
        else if (!strcmp(k, "--dt")) dt = atof(v);
        else if (!strcmp(k, "--modes")) n = atoi(v);
        else if (!strcmp(k, "--reps")) reps = atoi(v);
        else if (!strcmp(k, "--csv")) csv = v;
        else { fprintf(stderr, "floor_modal: unknown option %s\n", k); return 2; }
    }
    prob p;
    if (build(&p, cable, n)) {
        fprintf(stderr, "floor_modal: mode computation failed\n");
        return 3;
    }
    int N = 2 * n, adams = !strcmp(method, "adams"), klu = !strcmp(ls, "klu");
    int erk = !strcmp(method, "erk");
    long nout = (long)floor(tend / dt + 1e-9) + 1;
    double *rows = malloc((size_t)nout * 4 * sizeof(double));
    double best = INFINITY;
    long st_steps = 0, st_rhs = 0, st_setups = 0, st_jac = 0, st_lrhs = 0;
    for (int r = 0; r < reps; ++r) {
        SUNContext ctx;
        double t0 = now();
        CK(SUNContext_Create(NULL, &ctx));
        N_Vector y = N_VNew_Serial(N, ctx);
        /* bpsim's compiled vector operations (nvfast.h), for every method */
        CK(bp_nvector_fast_ops(y));
        double *yv = N_VGetArrayPointer(y), s0, sd0;
        memset(yv, 0, (size_t)N * sizeof(double));
        if (!cable) {                 /* comoving: b_j(0) = 0, b_j'(0) = N~_j f'(0) */
            load(&p, 0.0, &s0, &sd0);
            for (int j = 0; j < n; ++j)
                yv[2 * j + 1] = p.nt[j] * sd0;
        }
        if (erk) {
            void *ark = floor_erk_create(rhs, y, ctx, &p, rtol, atol);
            CK(ark ? 0 : -1);
            output(&p, 0.0, yv, rows);
            for (long i = 1; i < nout; ++i) {
                double tout = i * dt, t;
                CK(ERKStepSetStopTime(ark, tout));
                CK(ERKStepEvolve(ark, tout, y, &t, ARK_NORMAL));
                output(&p, tout, yv, rows + 4 * i);
            }
            double el = now() - t0;
            ERKStepGetNumSteps(ark, &st_steps);
            ERKStepGetNumRhsEvals(ark, &st_rhs);
            ERKStepFree(&ark);
            N_VDestroy(y);
            SUNContext_Free(&ctx);
            if (el < best)
                best = el;
            continue;
        }
        void *cv = CVodeCreate(adams ? CV_ADAMS : CV_BDF, ctx);
        CK(CVodeInit(cv, rhs, 0.0, y));
        CK(CVodeSetUserData(cv, &p));
        CK(CVodeSStolerances(cv, rtol, atol));
        CK(CVodeSetMaxNumSteps(cv, 100000000L));
        SUNMatrix A = NULL;
        SUNLinearSolver LS = NULL;
        SUNNonlinearSolver NLS = NULL;
        if (adams) {
            NLS = SUNNonlinSol_FixedPoint(y, 0, ctx);
            CK(CVodeSetNonlinearSolver(cv, NLS));
        } else if (klu) {
            A = SUNSparseMatrix(N, N, 3 * n, CSC_MAT, ctx);
            LS = SUNLinSol_KLU(y, A, ctx);
            SUNLinSol_KLUSetOrdering(LS, 0);
            CK(CVodeSetLinearSolver(cv, LS, A));
            CK(CVodeSetJacFn(cv, jac_klu));
        } else {
            A = SUNDenseMatrix(N, N, ctx);
            LS = SUNLinSol_Dense(y, A, ctx);
            CK(CVodeSetLinearSolver(cv, LS, A));
            CK(CVodeSetJacFn(cv, jac_dense));
        }
        CK(CVodeSetStopTime(cv, tend));
        output(&p, 0.0, yv, rows);
        for (long i = 1; i < nout; ++i) {
            double tout = i * dt, t;
            CK(CVode(cv, tout, y, &t, CV_NORMAL));
            output(&p, tout, yv, rows + 4 * i);
        }
        double el = now() - t0;
        CVodeGetNumSteps(cv, &st_steps);
        CVodeGetNumRhsEvals(cv, &st_rhs);
        if (!adams) {
            CVodeGetNumLinSolvSetups(cv, &st_setups);
            CVodeGetNumJacEvals(cv, &st_jac);
            CVodeGetNumLinRhsEvals(cv, &st_lrhs);
        }
        CVodeFree(&cv);
        if (LS) SUNLinSolFree(LS);
        if (NLS) SUNNonlinSolFree(NLS);
        if (A) SUNMatDestroy(A);
        N_VDestroy(y);
        SUNContext_Free(&ctx);
        if (el < best)
            best = el;
    }
    if (csv) {
        bench_csv out;
        FILE *f = bench_csv_open(&out);
        if (!f) { perror(csv); return 4; }
        fprintf(f, cable ? "t_s,uc_tip_m,dTc_pivot_N,uc_tip_acc_m_s2,Fc_N\n"
                         : "t_s,wL_m,yp_m,dwL_dt_m_s,Q_N\n");
        for (long i = 0; i < nout; ++i)
            fprintf(f, "%.10g,%.17g,%.17g,%.17g,%.17g\n", i * dt, rows[4 * i], rows[4 * i + 1],
                    rows[4 * i + 2], rows[4 * i + 3]);
        if (bench_csv_close(&out, csv)) return 4;
    }
    printf("{\"driver\": \"floor_modal\", \"model\": \"%s\", \"states\": %d, \"method\": \"%s\", "
           "\"linear_solver\": \"%s\", \"rtol\": %g, \"atol\": %g, \"t_end_s\": %g, "
           "\"steps\": %ld, \"rhs_evals\": %ld, \"lin_setups\": %ld, \"jac_evals\": %ld, "
           "\"reps\": %d, \"wall_time_s\": %.9g}\n",
           argv[1], N, method, adams || erk ? "none" : ls, rtol, atol, tend, st_steps,
           st_rhs + st_lrhs, st_setups, st_jac, reps, best);
    free(rows);
    return 0;
}
