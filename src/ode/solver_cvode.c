/* solver_cvode.c - the CVODE step type of the solver layer (steptype.h, solver.h).
 *
 * Follows the SUNDIALS examples' sequence: context -> vector -> CVodeCreate/Init ->
 * tolerances -> matrix + linear solver (or fixed-point nonlinear solver for Adams) ->
 * Jacobian -> loop -> statistics -> free, with every call checked by check_flag().
 * The model writes its Jacobian once per slot of its bp_jacpattern; jac_adapter scatters
 * the slots into a SUNDenseMatrix or into the CSC arrays of a SUNSparseMatrix for KLU
 * (AMD ordering, whole pattern rewritten on every call, docs/models.md §8). */
#include "ode/steptype.h"

#include "ode/errweight.h"
#include "ode/nvfast.h"
#include "ode/sunutil.h"

#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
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

typedef struct {
    SUNContext ctx;
    void *cvode;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver LS;
    SUNNonlinearSolver NLS;
    bp_ode ode;
    double *slot_vals;
    int nslots_alloc;              /* size of slot_vals                                 */
    int use_klu, adams;
    bp_linsolver ls_requested;     /* linear_solver asked for (auto resolved into use_klu) */
    /* the Jacobian pattern this solver was built for (BDF), to recognise a problem it
     * can be recycled for (bp_solver_acquire) */
    int pat_n, pat_nnz;
    long *pat_colptr, *pat_rowind;
    int advanced;                  /* CVode called since the last (re)init              */
    bp_solver_stats acc;           /* statistics of finished segments (before re-inits) */
    /* non-finite derivatives seen since the solver last got past one (rhs_adapter) */
    long nonfinite_count;
    double nonfinite_t0_s;         /* earliest time of those evaluations                */
    int poisoned;                  /* the breaker tripped: every evaluation now fails    */
    double max_step_s;             /* the step limit set (0: none), for the hints        */
    long max_steps;
    bp_errweight *ew;              /* error_norm = response (NULL: CVODE's own weights);
                                      its maxima survive CVodeReInit within a run        */
} cv_solver;

static void flag_name(int flag, char *buf, size_t len)
{
    bp_sun_flag_name(CVodeGetReturnFlagName, flag, buf, len);
}

static int check_flag(int flag, const char *call, char *err, size_t errlen)
{
    return bp_sun_check_flag(CVodeGetReturnFlagName, flag, call, err, errlen);
}

static int check_ptr(const void *p, const char *call, char *err, size_t errlen)
{
    if (p)
        return 0;
    if (err)
        snprintf(err, errlen, "%s returned NULL (out of memory?)", call);
    return -1;
}

/* A non-finite derivative is reported to CVODE as an unrecoverable RHS failure.  BDF with
 * Newton stops at once; CVODE's fixed-point path (Adams) treats a failed evaluation inside
 * the nonlinear iteration as a convergence failure instead, shrinks the step and creeps
 * towards the singular time with ever smaller steps until max_steps runs out.
 * The breaker: after BP_NONFINITE_TRIP non-finite evaluations without one finite
 * evaluation at or beyond the earliest of them (i.e. the solver never got past it), every
 * later evaluation fails too, so the next step fails its MXNCF retries and CVODE returns
 * within a few attempts; bp_solver_advance then names the time of the first non-finite
 * value.  A trial step that overshoots into a bad region and recovers (it gets past the
 * point with finite values) resets the count. */
#define BP_NONFINITE_TRIP 20

static int rhs_adapter(realtype t, N_Vector y, N_Vector ydot, void *user)
{
    cv_solver *s = user;
    if (s->poisoned)
        return -1;
    double *yd = N_VGetArrayPointer(ydot);
    int rc = s->ode.rhs(t, N_VGetArrayPointer(y), yd, s->ode.user);
    if (rc)
        return rc;
    if (bp_sun_any_nonfinite(yd, s->ode.n)) {
        if (s->nonfinite_count++ == 0 || t < s->nonfinite_t0_s)
            s->nonfinite_t0_s = t;
        if (s->nonfinite_count >= BP_NONFINITE_TRIP)
            s->poisoned = 1;
        return -1;
    }
    if (s->nonfinite_count && t >= s->nonfinite_t0_s)
        s->nonfinite_count = 0;
    return 0;
}

static int jac_adapter(realtype t, N_Vector y, N_Vector fy, SUNMatrix J, void *user,
                       N_Vector t1, N_Vector t2, N_Vector t3)
{
    (void)fy; (void)t1; (void)t2; (void)t3;
    cv_solver *s = user;
    const bp_jacpattern *p = s->ode.pattern;
    int rc = s->ode.jac(t, N_VGetArrayPointer(y), s->slot_vals, s->ode.user);
    if (rc)
        return rc;
    if (s->use_klu) {
        sunindextype *cp = SUNSparseMatrix_IndexPointers(J);
        sunindextype *ri = SUNSparseMatrix_IndexValues(J);
        for (int c = 0; c <= p->n; ++c) cp[c] = (sunindextype)p->colptr[c];
        for (int k = 0; k < p->nnz; ++k) ri[k] = (sunindextype)p->rowind[k];
        bp_jacpattern_to_csc(p, s->slot_vals, SUNSparseMatrix_Data(J));
    } else {
        bp_jacpattern_to_dense(p, s->slot_vals, SUNDenseMatrix_Data(J), p->n);
    }
    return 0;
}

int bp_solver_auto_klu(const bp_jacpattern *p)
{
    return p->n > BP_AUTO_DENSE_MAX;     /* the density does not change it: solver.h */
}

/* CVEwtFn for error_norm = response (errweight.h); CVODE passes the user data. */
static int ewt_adapter(N_Vector y, N_Vector ewt, void *user)
{
    cv_solver *s = user;
    return bp_errweight_eval(s->ew, N_VGetArrayPointer(y), N_VGetArrayPointer(ewt));
}

/* The tolerances of o: CVODE's scalar ones, or the response weights (maxima zero). */
static int set_tolerances(cv_solver *s, const bp_solver_opts *o, char *err, size_t errlen)
{
    if (bp_errweight_prepare(&s->ew, o->error_norm, o->layout, s->ode.n, o->rtol, o->atol,
                             err, errlen))
        return -1;
    if (s->ew)
        return check_flag(CVodeWFtolerances(s->cvode, ewt_adapter), "CVodeWFtolerances", err,
                          errlen);
    return check_flag(CVodeSStolerances(s->cvode, o->rtol, o->atol), "CVodeSStolerances", err,
                      errlen);
}

static int resolve_klu(bp_linsolver ls, const bp_jacpattern *p)
{
    return ls == BP_LS_KLU || (ls == BP_LS_AUTO && bp_solver_auto_klu(p));
}

static void cv_free(void *impl);

static int cv_create(const bp_ode *ode, const bp_solver_opts *o, double t0, const double *y0,
                     void **out, char *err, size_t errlen)
{
    *out = NULL;
    cv_solver *s = calloc(1, sizeof *s);
    if (check_ptr(s, "calloc", err, errlen))
        return -1;
    s->ode = *ode;
    s->adams = (o->method == BP_METHOD_ADAMS);
    int n = ode->n, rc = 0;
    if (!s->adams && (!ode->jac || !ode->pattern)) {
        snprintf(err, errlen, "BDF needs the model's Jacobian");
        free(s);
        return -1;
    }
    if (SUNContext_Create(NULL, &s->ctx) != 0) {
        snprintf(err, errlen, "SUNContext_Create failed");
        free(s);
        return -1;
    }
    s->y = N_VNew_Serial(n, s->ctx);
    if ((rc = check_ptr(s->y, "N_VNew_Serial", err, errlen)))
        goto fail;
    /* compiled vector operations (nvfast.h), bitwise the library's: CVODE's clones of y
     * (its history array, the error weights, the Newton vectors) inherit them */
    if (bp_nvector_fast_ops(s->y)) {
        snprintf(err, errlen, "bp_nvector_fast_ops: not a serial vector");
        rc = -1;
        goto fail;
    }
    memcpy(N_VGetArrayPointer(s->y), y0, (size_t)n * sizeof(double));
    s->cvode = CVodeCreate(s->adams ? CV_ADAMS : CV_BDF, s->ctx);
    if ((rc = check_ptr(s->cvode, "CVodeCreate", err, errlen)))
        goto fail;
    if ((rc = check_flag(CVodeSetErrHandlerFn(s->cvode, bp_sun_quiet_errors, NULL),
                         "CVodeSetErrHandlerFn", err, errlen)))
        goto fail;
    if ((rc = check_flag(CVodeInit(s->cvode, rhs_adapter, t0, s->y), "CVodeInit", err,
                         errlen)))
        goto fail;
    if ((rc = check_flag(CVodeSetUserData(s->cvode, s), "CVodeSetUserData", err, errlen)))
        goto fail;
    if ((rc = set_tolerances(s, o, err, errlen)))
        goto fail;
    if ((rc = check_flag(CVodeSetMaxNumSteps(s->cvode, o->max_steps), "CVodeSetMaxNumSteps",
                         err, errlen)))
        goto fail;
    if (o->max_step_s > 0 &&
        (rc = check_flag(CVodeSetMaxStep(s->cvode, o->max_step_s), "CVodeSetMaxStep", err,
                         errlen)))
        goto fail;
    s->max_step_s = o->max_step_s > 0 ? o->max_step_s : 0.0;
    s->max_steps = o->max_steps;
    if (s->adams) {
        s->NLS = SUNNonlinSol_FixedPoint(s->y, 0, s->ctx);
        if ((rc = check_ptr(s->NLS, "SUNNonlinSol_FixedPoint", err, errlen)))
            goto fail;
        if ((rc = check_flag(CVodeSetNonlinearSolver(s->cvode, s->NLS),
                             "CVodeSetNonlinearSolver", err, errlen)))
            goto fail;
        s->acc.linear_solver = "none";
    } else {
        const bp_jacpattern *p = ode->pattern;
        s->use_klu = resolve_klu(o->linear_solver, p);
        s->ls_requested = o->linear_solver;
        s->slot_vals = calloc((size_t)(p->nslots > 0 ? p->nslots : 1), sizeof(double));
        if ((rc = check_ptr(s->slot_vals, "calloc", err, errlen)))
            goto fail;
        s->nslots_alloc = p->nslots;
        s->pat_n = p->n;
        s->pat_nnz = p->nnz;
        s->pat_colptr = malloc((size_t)(p->n + 1) * sizeof(long));
        s->pat_rowind = malloc((size_t)(p->nnz > 0 ? p->nnz : 1) * sizeof(long));
        if ((rc = check_ptr(s->pat_colptr && s->pat_rowind ? s : NULL, "malloc", err, errlen)))
            goto fail;
        memcpy(s->pat_colptr, p->colptr, (size_t)(p->n + 1) * sizeof(long));
        memcpy(s->pat_rowind, p->rowind, (size_t)p->nnz * sizeof(long));
        if (s->use_klu) {
            s->A = SUNSparseMatrix(n, n, p->nnz, CSC_MAT, s->ctx);
            if ((rc = check_ptr(s->A, "SUNSparseMatrix", err, errlen)))
                goto fail;
            s->LS = SUNLinSol_KLU(s->y, s->A, s->ctx);
            if ((rc = check_ptr(s->LS, "SUNLinSol_KLU", err, errlen)))
                goto fail;
            if (SUNLinSol_KLUSetOrdering(s->LS, 0) != 0) {   /* AMD */
                snprintf(err, errlen, "SUNLinSol_KLUSetOrdering failed");
                rc = -1;
                goto fail;
            }
            s->acc.linear_solver = "klu";
        } else {
            s->A = SUNDenseMatrix(n, n, s->ctx);
            if ((rc = check_ptr(s->A, "SUNDenseMatrix", err, errlen)))
                goto fail;
            s->LS = SUNLinSol_Dense(s->y, s->A, s->ctx);
            if ((rc = check_ptr(s->LS, "SUNLinSol_Dense", err, errlen)))
                goto fail;
            s->acc.linear_solver = "dense";
        }
        if ((rc = check_flag(CVodeSetLinearSolver(s->cvode, s->LS, s->A),
                             "CVodeSetLinearSolver", err, errlen)))
            goto fail;
        if ((rc = check_flag(CVodeSetJacFn(s->cvode, jac_adapter), "CVodeSetJacFn", err,
                             errlen)))
            goto fail;
    }
    *out = s;
    return 0;
fail:
    cv_free(s);
    return rc ? rc : -1;
}

/* Add the counters of the current CVODE segment to `st`. */
static void segment_stats(const cv_solver *s, bp_solver_stats *st)
{
    long v;
    if (CVodeGetNumSteps(s->cvode, &v) == CV_SUCCESS) st->steps += v;
    if (CVodeGetNumRhsEvals(s->cvode, &v) == CV_SUCCESS) st->rhs_evals += v;
    if (CVodeGetNumErrTestFails(s->cvode, &v) == CV_SUCCESS) st->err_test_fails += v;
    if (CVodeGetNumNonlinSolvIters(s->cvode, &v) == CV_SUCCESS) st->nonlin_iters += v;
    if (CVodeGetNumNonlinSolvConvFails(s->cvode, &v) == CV_SUCCESS) st->nonlin_conv_fails += v;
    /* CVODE resets its own counters in CVodeReInit, the linear solver interface its
     * counters only when the next CVode call initialises it: before that they still hold
     * the previous segment's (or, recycled, the previous run's) counts */
    if (!s->adams && s->advanced) {
        if (CVodeGetNumJacEvals(s->cvode, &v) == CV_SUCCESS) st->jac_evals += v;
        if (CVodeGetNumLinSolvSetups(s->cvode, &v) == CV_SUCCESS) st->lin_setups += v;
        if (CVodeGetNumLinRhsEvals(s->cvode, &v) == CV_SUCCESS) st->rhs_evals += v;
    }
    double h;
    if (CVodeGetLastStep(s->cvode, &h) == CV_SUCCESS) st->last_step_s = h;
}

static int cv_reinit(void *impl, double t0, const double *y0)
{
    cv_solver *s = impl;
    segment_stats(s, &s->acc);
    s->acc.reinits++;
    s->advanced = 0;
    memcpy(N_VGetArrayPointer(s->y), y0, (size_t)s->ode.n * sizeof(double));
    return CVodeReInit(s->cvode, t0, s->y);
}

static int cv_set_stop(void *impl, double tstop)
{
    cv_solver *s = impl;
    return CVodeSetStopTime(s->cvode, tstop);
}

/* What to change after a failure with flag (adams: the Adams method, else BDF: BDF is
 * only suggested to Adams runs). */
static const char *failure_hint(int flag, int adams)
{
    switch (flag) {
    case CV_TOO_MUCH_WORK:
        return "raise solver.max_steps, add modal damping (beam.damping_ratio), or use "
               "fewer modes";
    case CV_TOO_MUCH_ACC:
        return "the tolerances are below what double precision allows: raise solver.rtol "
               "or solver.atol";
    case CV_ERR_FAILURE:
    case CV_CONV_FAILURE:
        return adams ? "the solution may be unbounded or the step size collapsed: check the "
                       "case parameters, try solver.method = bdf, or loosen solver.rtol"
                     : "the solution may be unbounded or the step size collapsed: check the "
                       "case parameters, loosen solver.rtol or raise solver.atol";
    case CV_RHSFUNC_FAIL:
    case CV_UNREC_RHSFUNC_ERR:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
        return "the model's right-hand side failed (a non-finite value?): check the case "
               "parameters";
    default:
        return "check the case parameters and the solver settings";
    }
}

/* CV_TOO_MUCH_WORK came from the step limit, not from a stiff or oscillatory solution:
 * the steps are as long as solver.max_step_s allows, or the rest of the interval (tcur to
 * tout) needs more than max_steps steps of that length. */
static int held_at_step_limit(cv_solver *s, double tcur, double tout)
{
    realtype h = 0.0;
    if (!(s->max_step_s > 0))
        return 0;
    if ((tout - tcur) / s->max_step_s > (double)s->max_steps)
        return 1;
    return CVodeGetCurrentStep(s->cvode, &h) == CV_SUCCESS && fabs(h) >= 0.999 * s->max_step_s;
}

static int cv_advance(void *impl, double tout, int one_step, double *t_reached, double *y,
                      char *err, size_t errlen)
{
    cv_solver *s = impl;
    realtype t = 0.0;
    s->advanced = 1;
    int flag = CVode(s->cvode, tout, s->y, &t, one_step ? CV_ONE_STEP : CV_NORMAL);
    *t_reached = t;
    if (flag < 0) {
        double tcur = t;
        CVodeGetCurrentTime(s->cvode, &tcur);
        if (err) {
            char name[64];
            flag_name(flag, name, sizeof name);
            if (s->nonfinite_count)
                snprintf(err, errlen, "CVODE failed with %s at t = %.9g s (aiming for %.9g s): "
                         "the model's right-hand side gave a non-finite value at t = %.9g s; "
                         "hint: %s", name, tcur, tout, s->nonfinite_t0_s,
                         failure_hint(CV_RHSFUNC_FAIL, s->adams));
            else if (flag == CV_TOO_MUCH_WORK && held_at_step_limit(s, tcur, tout))
                /* the key that caused it is the step limit, not the step count */
                snprintf(err, errlen, "CVODE failed with %s at t = %.9g s (aiming for %.9g s): "
                         "the step limit solver.max_step_s = %.6g s holds the steps back (%.6g s "
                         "of the interval remain, solver.max_steps = %ld); hint: raise "
                         "solver.max_step_s (0 = no limit) or solver.max_steps", name, tcur,
                         tout, s->max_step_s, tout - tcur, s->max_steps);
            else
                snprintf(err, errlen, "CVODE failed with %s at t = %.9g s (aiming for %.9g s); "
                         "hint: %s", name, tcur, tout, failure_hint(flag, s->adams));
        }
        return flag;
    }
    memcpy(y, N_VGetArrayPointer(s->y), (size_t)s->ode.n * sizeof(double));
    return 0;
}

static int cv_dky(void *impl, double t, int k, double *out)
{
    cv_solver *s = impl;
    N_Vector v = N_VMake_Serial(s->ode.n, out, s->ctx);
    if (!v || bp_nvector_fast_ops(v)) {
        if (v)
            N_VDestroy(v);
        return -1;
    }
    int flag = CVodeGetDky(s->cvode, t, k, v);
    N_VDestroy(v);
    return flag;
}

static int cv_error_weights(void *impl, double *w)
{
    cv_solver *s = impl;
    N_Vector v = N_VMake_Serial(s->ode.n, w, s->ctx);
    if (!v)
        return -1;
    int flag = CVodeGetErrWeights(s->cvode, v);
    N_VDestroy(v);
    return flag;
}

static void cv_get_stats(const void *impl, bp_solver_stats *st)
{
    const cv_solver *s = impl;
    *st = s->acc;
    segment_stats(s, st);
}

static void cv_free(void *impl)
{
    cv_solver *s = impl;
    if (!s)
        return;
    if (s->cvode) CVodeFree(&s->cvode);
    if (s->LS) SUNLinSolFree(s->LS);
    if (s->NLS) SUNNonlinSolFree(s->NLS);
    if (s->A) SUNMatDestroy(s->A);
    if (s->y) N_VDestroy(s->y);
    if (s->ctx) SUNContext_Free(&s->ctx);
    bp_errweight_free(s->ew);
    free(s->slot_vals);
    free(s->pat_colptr);
    free(s->pat_rowind);
    free(s);
}

/* --- reuse across runs ------------------------------------------------------------- */

/* 1 when s was built for a problem of ode's size, method, linear solver and pattern. */
static int compatible(const cv_solver *s, const bp_ode *ode, const bp_solver_opts *o)
{
    int adams = o->method == BP_METHOD_ADAMS;
    if (s->ode.n != ode->n || s->adams != adams)
        return 0;
    if (adams)
        return 1;
    const bp_jacpattern *p = ode->pattern;
    if (!ode->jac || !p || p->n != s->pat_n || p->nnz != s->pat_nnz ||
        memcmp(p->colptr, s->pat_colptr, (size_t)(p->n + 1) * sizeof(long)) ||
        memcmp(p->rowind, s->pat_rowind, (size_t)p->nnz * sizeof(long)))
        return 0;
    /* the same pattern and request resolve alike (no second symbolic analysis) */
    return o->linear_solver == s->ls_requested ||
           s->use_klu == resolve_klu(o->linear_solver, p);
}

/* Put a compatible solver in the state bp_solver_create leaves a new one in, for the new
 * problem (ode: its RHS, Jacobian and user data; o: its tolerances and limits) at
 * (t0, y0).  CVodeReInit resets the step, order, history and CVODE's counters; the
 * options it keeps are set again; the linear solver interface resets its counters and
 * the linear solver (SUNLinSolInitialize: KLU redoes its symbolic analysis, dense
 * nothing) at the first CVode call, as after CVodeInit. */
static int cv_reset(cv_solver *s, const bp_ode *ode, const bp_solver_opts *o, double t0,
                    const double *y0, char *err, size_t errlen)
{
    s->ode = *ode;
    if (!s->adams) {
        int ns = ode->pattern->nslots;
        if (ns > s->nslots_alloc) {
            double *v = realloc(s->slot_vals, (size_t)ns * sizeof(double));
            if (check_ptr(v, "realloc", err, errlen))
                return -1;
            s->slot_vals = v;
            s->nslots_alloc = ns;
        }
        memset(s->slot_vals, 0, (size_t)s->nslots_alloc * sizeof(double));
    }
    s->nonfinite_count = 0;
    s->nonfinite_t0_s = 0.0;
    s->poisoned = 0;
    s->advanced = 0;
    const char *ls = s->acc.linear_solver;
    memset(&s->acc, 0, sizeof s->acc);
    s->acc.linear_solver = ls;
    memcpy(N_VGetArrayPointer(s->y), y0, (size_t)ode->n * sizeof(double));
    int rc;
    if ((rc = check_flag(CVodeReInit(s->cvode, t0, s->y), "CVodeReInit", err, errlen)) ||
        (rc = set_tolerances(s, o, err, errlen)) ||
        (rc = check_flag(CVodeSetMaxNumSteps(s->cvode, o->max_steps), "CVodeSetMaxNumSteps",
                         err, errlen)) ||
        /* 0 restores the default (no limit) */
        (rc = check_flag(CVodeSetMaxStep(s->cvode, o->max_step_s > 0 ? o->max_step_s : 0.0),
                         "CVodeSetMaxStep", err, errlen)))
        return rc;
    s->max_step_s = o->max_step_s > 0 ? o->max_step_s : 0.0;
    s->max_steps = o->max_steps;
    return 0;
}

static int cv_recycle(void *impl, const bp_ode *ode, const bp_solver_opts *o, double t0,
                      const double *y0)
{
    cv_solver *s = impl;
    return !compatible(s, ode, o) || cv_reset(s, ode, o, t0, y0, NULL, 0);
}

const bp_step_type bp_step_cvode = {
    .name = "cvode",
    .lands_on_outputs = 0,
    .create = cv_create,
    .reinit = cv_reinit,
    .set_stop = cv_set_stop,
    .advance = cv_advance,
    .dky = cv_dky,
    .error_weights = cv_error_weights,
    .get_stats = cv_get_stats,
    .recycle = cv_recycle,
    .destroy = cv_free,
};
