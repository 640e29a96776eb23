/* solver_erk.c - the ERK step type of the solver layer (steptype.h, solver.h): ARKODE's
 * explicit Runge-Kutta stepper ERKStep with an embedded pair of order 8 (Prince-Dormand
 * 8(7)13M or Fehlberg 13-7-8), 6 (Verner 8-5-6) or 4 (Zonneveld 5-3-4), erktable.h, for
 * the non-stiff runs (docs/solvers.md).
 *
 * The systems bpsim integrates are undamped oscillators: BDF (order <= 5, not stable
 * near the imaginary axis) needs tens of steps per period of the highest mode at the
 * default tolerance, the order-8 pair about six.  ERKStep's dense output is a Hermite
 * interpolant of degree <= 5, below the order of the steps, so in normal mode advance()
 * makes tout a stop time and lands on it (bp_solver_lands_on_outputs: the DDE driver does
 * the same with its output times); the history of the delay models takes each step's end
 * values and slopes, as with CVODE. */
#include "ode/steptype.h"

#include "ode/erktable.h"
#include "ode/errweight.h"
#include "ode/nvfast.h"
#include "ode/sunutil.h"

#include <arkode/arkode.h>
#include <arkode/arkode_erkstep.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_context.h>

/* The fraction of the stability limit a step may take: below 1 for the slightly damped
 * modes (their eigenvalues leave the imaginary axis) and the estimate's few per cent. */
#define ERK_STABLE_FRACTION 0.9
/* Error-test failures allowed in one step (ARKODE's default 7): the order-6 pair at
 * rtol = 1e-4 on the paper case ran out of them at t = 7.2 s, its estimate is erratic
 * near the edge of its stability region */
#define ERK_MAX_ERR_FAILS 20

typedef struct {
    SUNContext ctx;
    void *ark;
    N_Vector y;
    bp_ode ode;
    int order;
    bp_erk_pair8 pair8;            /* the order-8 pair (erktable.h)                     */
    double h_stab_s;               /* stability limit of the step (INFINITY: none)     */
    double stop_s;                 /* the stop time the driver set (INFINITY: none)    */
    bp_solver_stats acc;           /* statistics of finished segments (before re-inits) */
    long nonfinite;                /* non-finite derivatives seen (rhs_adapter)         */
    double nonfinite_t0_s;         /* the earliest of them                              */
    bp_errweight *ew;              /* error_norm = response (NULL: ARKODE's own weights);
                                      its maxima survive ERKStepReInit within a run      */
} erk_solver;

static void flag_name(int flag, char *buf, size_t len)
{
    bp_sun_flag_name(ERKStepGetReturnFlagName, flag, buf, len);
}

static int check_flag(int flag, const char *call, char *err, size_t errlen)
{
    return bp_sun_check_flag(ERKStepGetReturnFlagName, flag, call, err, errlen);
}

/* A non-finite derivative ends the integration at once (an unrecoverable RHS failure,
 * as CVODE's BDF path does): an explicit step that carried it on would accept NaN. */
static int rhs_adapter(realtype t, N_Vector y, N_Vector ydot, void *user)
{
    erk_solver *s = user;
    double *yd = N_VGetArrayPointer(ydot);
    int rc = s->ode.rhs(t, N_VGetArrayPointer(y), yd, s->ode.user);
    if (rc)
        return rc;
    if (bp_sun_any_nonfinite(yd, s->ode.n)) {
        if (s->nonfinite++ == 0 || t < s->nonfinite_t0_s)
            s->nonfinite_t0_s = t;
        return -1;
    }
    return 0;
}

/* The largest stable step (ARKExpStabFn): beta / omega_max for the undamped oscillators
 * (docs/solvers.md).  Without it the step of a loose tolerance grows to the edge of the
 * stability region, where the embedded estimate is unreliable: rtol = 1e-4 on the paper
 * case failed with ARK_ERR_FAILURE at t = 15.65 s. */
static int stable_step(N_Vector y, realtype t, realtype *h_stab, void *user)
{
    (void)y; (void)t;
    const erk_solver *s = user;
    *h_stab = s->h_stab_s;
    return 0;
}

/* ARKEwtFn for error_norm = response (errweight.h); ARKODE passes the user data. */
static int ewt_adapter(N_Vector y, N_Vector ewt, void *user)
{
    erk_solver *s = user;
    return bp_errweight_eval(s->ew, N_VGetArrayPointer(y), N_VGetArrayPointer(ewt));
}

/* The tolerances of o: ARKODE's scalar ones, or the response weights (maxima zero). */
static int set_tolerances(erk_solver *s, const bp_solver_opts *o, char *err, size_t errlen)
{
    if (bp_errweight_prepare(&s->ew, o->error_norm, o->layout, s->ode.n, o->rtol, o->atol,
                             err, errlen))
        return -1;
    if (s->ew)
        return check_flag(ERKStepWFtolerances(s->ark, ewt_adapter), "ERKStepWFtolerances",
                          err, errlen);
    return check_flag(ERKStepSStolerances(s->ark, o->rtol, o->atol), "ERKStepSStolerances",
                      err, errlen);
}

/* The pair of o (erktable.h) into ERKStep, which copies it, and its stability limit
 * beta / omega_max into s->h_stab_s (INFINITY without omega_max). */
static int set_table(erk_solver *s, const bp_solver_opts *o, char *err, size_t errlen)
{
    ARKodeButcherTable B = NULL;
    if (bp_erk_table_create(o->erk_order, o->erk_pair8, &B)) {
        if (err)
            snprintf(err, errlen, "solver.erk_order = %d: allowed 4, 6 or 8 (and at 8 "
                     "solver.erk_pair8 = prince-dormand | fehlberg)", o->erk_order);
        return -1;
    }
    s->order = o->erk_order;
    s->pair8 = o->erk_pair8;
    double beta = 0.0;
    int stages = 0;
    s->h_stab_s = o->omega_max_rad_s > 0.0 &&
                          bp_erk_pair_limit(o->erk_order, o->erk_pair8, &beta, &stages) == 0
                      ? beta / o->omega_max_rad_s
                      : INFINITY;
    int rc = check_flag(ERKStepSetTable(s->ark, B), "ERKStepSetTable", err, errlen);
    ARKodeButcherTable_Free(B);
    return rc;
}

/* Tolerances, limits and the table: set at creation and again when recycled. */
static int set_options(erk_solver *s, const bp_solver_opts *o, char *err, size_t errlen)
{
    int rc;
    if ((rc = set_table(s, o, err, errlen)) ||
        (rc = set_tolerances(s, o, err, errlen)) ||
        (rc = check_flag(ERKStepSetMaxNumSteps(s->ark, o->max_steps), "ERKStepSetMaxNumSteps",
                         err, errlen)) ||
        (rc = check_flag(ERKStepSetMaxErrTestFails(s->ark, ERK_MAX_ERR_FAILS),
                         "ERKStepSetMaxErrTestFails", err, errlen)) ||
        /* 0 is ARKODE's "no limit" */
        (rc = check_flag(ERKStepSetMaxStep(s->ark, o->max_step_s > 0 ? o->max_step_s : 0.0),
                         "ERKStepSetMaxStep", err, errlen)))
        return rc;
    if (isfinite(s->h_stab_s) &&
        ((rc = check_flag(ERKStepSetStabilityFn(s->ark, stable_step, s),
                          "ERKStepSetStabilityFn", err, errlen)) ||
         (rc = check_flag(ERKStepSetCFLFraction(s->ark, ERK_STABLE_FRACTION),
                          "ERKStepSetCFLFraction", err, errlen))))
        return rc;
    return 0;
}

static void erk_free(void *impl)
{
    erk_solver *s = impl;
    if (!s)
        return;
    bp_errweight_free(s->ew);
    if (s->ark) ERKStepFree(&s->ark);
    if (s->y) N_VDestroy(s->y);
    if (s->ctx) SUNContext_Free(&s->ctx);
    free(s);
}

static int erk_create(const bp_ode *ode, const bp_solver_opts *o, double t0, const double *y0,
                      void **out, char *err, size_t errlen)
{
    *out = NULL;
    erk_solver *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "calloc returned NULL (out of memory?)");
        return -1;
    }
    s->ode = *ode;
    s->stop_s = INFINITY;
    s->acc.linear_solver = "none";
    int rc = -1;
    if (SUNContext_Create(NULL, &s->ctx) != 0) {
        snprintf(err, errlen, "SUNContext_Create failed");
        goto fail;
    }
    s->y = N_VNew_Serial(ode->n, s->ctx);
    if (!s->y) {
        snprintf(err, errlen, "N_VNew_Serial returned NULL (out of memory?)");
        goto fail;
    }
    memcpy(N_VGetArrayPointer(s->y), y0, (size_t)ode->n * sizeof(double));
    /* compiled vector operations (nvfast.h): ERKStep's clones of y inherit them */
    if (bp_nvector_fast_ops(s->y)) {
        snprintf(err, errlen, "bp_nvector_fast_ops: not a serial vector");
        goto fail;
    }
    s->ark = ERKStepCreate(rhs_adapter, t0, s->y, s->ctx);
    if (!s->ark) {
        snprintf(err, errlen, "ERKStepCreate returned NULL (out of memory?)");
        goto fail;
    }
    if ((rc = check_flag(ERKStepSetErrHandlerFn(s->ark, bp_sun_quiet_errors, NULL),
                         "ERKStepSetErrHandlerFn", err, errlen)) ||
        (rc = check_flag(ERKStepSetUserData(s->ark, s), "ERKStepSetUserData", err, errlen)) ||
        /* the cubic Hermite on (y, f) at both ends of the step: the end slope is f at the
         * new point, which the next step reuses as its first stage; degrees 4 and 5 cost
         * extra RHS evaluations on every step the dense output is asked for */
        (rc = check_flag(ERKStepSetInterpolantDegree(s->ark, 3), "ERKStepSetInterpolantDegree",
                         err, errlen)) ||
        (rc = set_options(s, o, err, errlen)))
        goto fail;
    *out = s;
    return 0;
fail:
    erk_free(s);
    return rc ? rc : -1;
}

/* Add the counters of the current ERKStep segment to st. */
static void segment_stats(const erk_solver *s, bp_solver_stats *st)
{
    long v;
    if (ERKStepGetNumSteps(s->ark, &v) == ARK_SUCCESS) st->steps += v;
    if (ERKStepGetNumRhsEvals(s->ark, &v) == ARK_SUCCESS) st->rhs_evals += v;
    if (ERKStepGetNumErrTestFails(s->ark, &v) == ARK_SUCCESS) st->err_test_fails += v;
    double h;
    if (ERKStepGetLastStep(s->ark, &h) == ARK_SUCCESS && h != 0.0) st->last_step_s = h;
}

static int erk_reinit(void *impl, double t0, const double *y0)
{
    erk_solver *s = impl;
    segment_stats(s, &s->acc);
    s->acc.reinits++;
    memcpy(N_VGetArrayPointer(s->y), y0, (size_t)s->ode.n * sizeof(double));
    return ERKStepReInit(s->ark, rhs_adapter, t0, s->y);
}

static int erk_set_stop(void *impl, double tstop)
{
    erk_solver *s = impl;
    s->stop_s = tstop;
    return 0;             /* applied in erk_advance, together with tout */
}

static const char *failure_hint(int flag)
{
    switch (flag) {
    case ARK_TOO_MUCH_WORK:
        return "raise solver.max_steps; a stiff case (bpsim warns on stderr) runs faster "
               "with solver.method = bdf";
    case ARK_TOO_MUCH_ACC:
        return "the tolerances are below what double precision allows: raise solver.rtol "
               "or solver.atol";
    case ARK_ERR_FAILURE:
        return "the solution may be unbounded or the step size collapsed: check the case "
               "parameters, try solver.method = bdf, or loosen solver.rtol";
    case ARK_RHSFUNC_FAIL:
    case ARK_UNREC_RHSFUNC_ERR:
    case ARK_FIRST_RHSFUNC_ERR:
    case ARK_REPTD_RHSFUNC_ERR:
        return "the model's right-hand side failed (a non-finite value?): check the case "
               "parameters";
    default:
        return "check the case parameters and the solver settings";
    }
}

static void failure_message(const erk_solver *s, int flag, double tout, char *err,
                            size_t errlen)
{
    double tcur = 0.0;
    ERKStepGetCurrentTime(s->ark, &tcur);
    char name[64];
    flag_name(flag, name, sizeof name);
    if (s->nonfinite)
        snprintf(err, errlen, "ERKStep failed with %s at t = %.9g s (aiming for %.9g s): the "
                 "model's right-hand side gave a non-finite value at t = %.9g s; hint: %s",
                 name, tcur, tout, s->nonfinite_t0_s, failure_hint(ARK_RHSFUNC_FAIL));
    else
        snprintf(err, errlen, "ERKStep failed with %s at t = %.9g s (aiming for %.9g s); "
                 "hint: %s", name, tcur, tout, failure_hint(flag));
}

static int erk_advance(void *impl, double tout, int one_step, double *t_reached, double *y,
                       char *err, size_t errlen)
{
    erk_solver *s = impl;
    /* normal mode lands on tout: ERKStep's interpolant is of lower order than its steps */
    double stop = one_step ? s->stop_s : fmin(s->stop_s, tout);
    int flag = isfinite(stop) ? ERKStepSetStopTime(s->ark, stop) : ARK_SUCCESS;
    realtype t = 0.0;
    if (flag >= 0)
        flag = ERKStepEvolve(s->ark, tout, s->y, &t, one_step ? ARK_ONE_STEP : ARK_NORMAL);
    *t_reached = t;
    if (flag < 0) {
        if (err)
            failure_message(s, flag, tout, err, errlen);
        return flag;
    }
    memcpy(y, N_VGetArrayPointer(s->y), (size_t)s->ode.n * sizeof(double));
    return 0;
}

static int erk_dky(void *impl, double t, int k, double *out)
{
    erk_solver *s = impl;
    N_Vector v = N_VMake_Serial(s->ode.n, out, s->ctx);
    if (!v || bp_nvector_fast_ops(v)) {
        if (v)
            N_VDestroy(v);
        return -1;
    }
    int flag = ERKStepGetDky(s->ark, t, k, v);
    N_VDestroy(v);
    return flag;
}

static int erk_error_weights(void *impl, double *w)
{
    erk_solver *s = impl;
    N_Vector v = N_VMake_Serial(s->ode.n, w, s->ctx);
    if (!v)
        return -1;
    int flag = ERKStepGetErrWeights(s->ark, v);
    N_VDestroy(v);
    return flag;
}

static void erk_get_stats(const void *impl, bp_solver_stats *st)
{
    const erk_solver *s = impl;
    *st = s->acc;
    segment_stats(s, st);
}

/* The same size and order: ERKStepReInit (resets the step, the counters and the
 * interpolant, keeps the options), then the tolerances and limits set again. */
static int erk_recycle(void *impl, const bp_ode *ode, const bp_solver_opts *o, double t0,
                       const double *y0)
{
    erk_solver *s = impl;
    if (s->ode.n != ode->n || s->order != o->erk_order || s->pair8 != o->erk_pair8)
        return 1;
    s->ode = *ode;
    s->stop_s = INFINITY;
    s->nonfinite = 0;
    s->nonfinite_t0_s = 0.0;
    memset(&s->acc, 0, sizeof s->acc);
    s->acc.linear_solver = "none";
    memcpy(N_VGetArrayPointer(s->y), y0, (size_t)ode->n * sizeof(double));
    if (ERKStepReInit(s->ark, rhs_adapter, t0, s->y) != ARK_SUCCESS)
        return 1;
    return set_options(s, o, NULL, 0) != 0;
}

const bp_step_type bp_step_erk = {
    .name = "erk",
    .lands_on_outputs = 1,
    .create = erk_create,
    .reinit = erk_reinit,
    .set_stop = erk_set_stop,
    .advance = erk_advance,
    .dky = erk_dky,
    .error_weights = erk_error_weights,
    .get_stats = erk_get_stats,
    .recycle = erk_recycle,
    .destroy = erk_free,
};

