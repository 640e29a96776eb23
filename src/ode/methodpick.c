/* methodpick.c - solver.method = auto and the stiffness warning of erk (methodpick.h).
 * The rule and its measured constants are in bp_method_estimate_run; docs/solvers.md. */
#include "ode/methodpick.h"

#include "ode/erktable.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* y = J x for J in CSC (colptr, rowind, vals) of order n. */
static void csc_matvec(const bp_jacpattern *p, const double *vals, const double *x, double *y)
{
    memset(y, 0, (size_t)p->n * sizeof(double));
    for (int c = 0; c < p->n; ++c)
        for (long k = p->colptr[c]; k < p->colptr[c + 1]; ++k)
            y[p->rowind[k]] += vals[k] * x[c];
}

static double norm2(const double *x, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; ++i)
        s += x[i] * x[i];
    return sqrt(s);
}

/* Power iteration on J^2: |lambda_max(J^2)| = w_max^2; 200 iterations at most (fewer on a
 * large Jacobian), done when
 * the estimate moves by < 1e-6 relative (the top beam modes are well separated, the
 * cable's (j - 1/2) pi c / lc ladder is not: the estimate then lies between its two
 * highest frequencies, within 4 % at 25 modes). */
static double power_j2(const bp_jacpattern *p, const double *vals, double *v, double *w,
                       double *u)
{
    int n = p->n;
    for (int i = 0; i < n; ++i)
        v[i] = 1.0 + 0.5 * sin(1.0 + i);
    /* at most ~4e7 flops on a large Jacobian (20 iterations at the fewest) */
    int iters = (int)fmax(20.0, fmin(200.0, 1e7 / (p->nnz + 1.0)));
    double lam = 0.0, nv = norm2(v, n);
    for (int it = 0; it < iters && nv > 0.0; ++it) {
        for (int i = 0; i < n; ++i)
            v[i] /= nv;
        csc_matvec(p, vals, v, w);
        csc_matvec(p, vals, w, u);
        double nu = norm2(u, n), prev = lam;
        lam = nu;
        memcpy(v, u, (size_t)n * sizeof(double));
        nv = nu;
        if (!isfinite(nu) || (it > 10 && fabs(lam - prev) <= 1e-6 * lam))
            break;
    }
    return sqrt(lam);
}

int bp_model_omega_max(bp_model *m, double t, const double *y, double *omega_rad_s)
{
    const bp_jacpattern *p = m->ode.pattern;
    if (!m->ode.jac || !p || p->n != m->layout.n || p->n <= 0)
        return -1;
    int n = p->n;
    double *slots = calloc((size_t)(p->nslots > 0 ? p->nslots : 1), sizeof(double));
    double *vals = calloc((size_t)(p->nnz > 0 ? p->nnz : 1), sizeof(double));
    double *work = malloc(3 * (size_t)n * sizeof(double));
    int rc = -1;
    if (slots && vals && work && m->ode.jac(t, y, slots, m->ode.user) == 0) {
        bp_jacpattern_to_csc(p, slots, vals);
        double w = power_j2(p, vals, work, work + n, work + 2 * n);
        if (isfinite(w)) {
            *omega_rad_s = w;
            rc = 0;
        }
    }
    free(slots);
    free(vals);
    free(work);
    return rc;
}

/* The measured constants of the rule (paper case, 10 flexural modes, w_max = W_REF =
 * 258.3 rad/s, 20 s = 5166 rad; make bench, "erk vs bdf: the auto crossover",
 * docs/solvers.md): accepted steps per radian of the highest frequency at rtol = 1e-4 ...
 * 1e-12, atol 1e-12, one output per second.  BDF's count levels off from 1e-10 on: on
 * undamped oscillators its order is held down by stability, not by the tolerance. */
#define W_REF_RAD_S 258.3
static const double RTOL_LOG10[5] = {-4, -6, -8, -10, -12};
static const double BDF_STEPS_PER_RAD[5] = {1.82, 3.61, 6.90, 7.57, 7.50};
static const double ERK_STEPS_PER_RAD[4][5] = {
    {1.82, 7.13, 15.2, 18.9, 18.8},      /* order 4 */
    {1.13, 1.84, 2.96, 3.43, 3.41},      /* order 6 */
    {0.60, 0.87, 1.27, 1.41, 1.41},      /* order 8, Fehlberg */
    {0.44, 0.71, 1.05, 1.25, 1.27},      /* order 8, Prince-Dormand */
};
/* ERK lands on every output time: about two more steps each (the cut step and its
 * successor; 10513 -> 14542 steps for 2000 outputs) */
#define ERK_STEPS_PER_OUTPUT 2.0
/* Wall time of an order-8 ERK step (13 RHS evaluations: 12 new stages and the derivative
 * at the new point, erktable.c) over a BDF step of the same model, with the compiled
 * vector operations (nvfast.h): 1.6 (median of 1.29-2.04 on the linear, delayed and
 * coupled cases) measured at 12 evaluations per step, times 13 / 12; scaled by the
 * stages for the other orders. */
#define ERK8_STEP_COST_OVER_BDF 1.73
/* The warning's margin: erk's estimated cost over bdf's above which a case is called stiff
 * for erk.  On the 40-mode paper case the estimates give 1.41 at damping ratio 0.05 over
 * 3 s, where erk is the faster (50 against 69 ms), and 1.88 over 2 s, 3.8 over 3 s and
 * 8.5 over 3 s at 0.2, 0.2 and 0.5, where bdf is (13 against 34 ms, 12 against 33 ms,
 * 9 against 35 ms). */
#define STIFF_COST_MARGIN 1.5
/* The exponent g of BDF's step count in w_max (steps ~ w_max^g): measured 0.61 from 10 to
 * 40 flexural modes (35 529 steps in 20 s at w_max = 258 rad/s, 56 070 in 5 s at 5299
 * rad/s, rtol 1e-8); g = q / (q + 1) with BDF's effective order q ~ 1.6 on oscillators. */
#define BDF_WMAX_EXPONENT 0.61

/* Linear interpolation in log10(rtol), clamped at the ends of the table. */
static double per_rad(const double *tab, double rtol)
{
    double x = log10(rtol);
    if (x >= RTOL_LOG10[0])
        return tab[0];
    for (int k = 1; k < 5; ++k)
        if (x >= RTOL_LOG10[k]) {
            double f = (x - RTOL_LOG10[k - 1]) / (RTOL_LOG10[k] - RTOL_LOG10[k - 1]);
            return tab[k - 1] + f * (tab[k] - tab[k - 1]);
        }
    return tab[4];
}

/* Contract: the factor by which a method whose step count grows as w_max^g takes fewer
 * steps per radian of w_max than on the reference case (w_max = W_REF_RAD_S, where the
 * tables above were measured): (w_max / W_REF)^(g - 1) above W_REF, 1 below.
 * Why: the highest modes of a base-excited modal block carry little free oscillation.
 * In the linear 40-mode case's exact solution the oscillation left in mode j is a share
 * eps_j = 0.25 w_b / w_j of its velocity (w_b the base frequency; within 10 % over modes
 * 5-40, tests/test_erk.c checks the 1 / w_j fall-off), so a method of order q, whose local
 * error on mode j is C (h w_j)^(q+1) eps_j, meets the tolerance with h ~ w_j^(-q/(q+1)):
 * g = q / (q + 1) (8/9 for the order-8 pair, 0.61 measured for BDF).  A mode the method
 * must resolve to its own full amplitude (the tables' reference case) has g = 1. */
double bp_method_excitation_scale(double omega_max_rad_s, double g)
{
    if (!(omega_max_rad_s > W_REF_RAD_S))
        return 1.0;
    return pow(omega_max_rad_s / W_REF_RAD_S, g - 1.0);
}

typedef struct {
    double omega, active_s;   /* frequency (rad/s), time it stays above the tolerance (s) */
} mode_span;

static int by_omega_desc(const void *a, const void *b)
{
    double x = ((const mode_span *)a)->omega, y = ((const mode_span *)b)->omega;
    return (x < y) - (x > y);
}

/* The radians an integrator must resolve: the integral over the run of the highest
 * frequency still above the tolerance.  A mode of damping ratio zeta decays below rtol
 * after ln(1/rtol) / (zeta w) (docs/solvers.md); an undamped one stays all run.  The
 * states without modal frequencies (the coupled model's mass and chain) count with the
 * Jacobian's w_max for the whole run.  The pieces of the integral, (frequency, seconds
 * it is the highest active one), go to in->piece_* (malloc'ed; the caller frees
 * in->piece_omega_rad_s, which holds both). */
static double active_radians(const bp_case *c, const bp_model *m, double omega_jac,
                             bp_method_inputs *in, int *ok)
{
    double zeta[BP_BLK_COUNT] = {c->damping_ratio, c->cable_damping_ratio,
                                 c->axial_damping_ratio, 0.0, 0.0};
    int total = 1;
    for (int b = 0; b < BP_BLK_COUNT; ++b)
        if (m->block_omega_rad_s[b])
            total += bp_modes_in(&m->layout, (bp_block)b);
    mode_span *sp = malloc((size_t)total * sizeof *sp);
    *ok = sp != NULL;
    if (!sp)
        return 0.0;
    int k = 0;
    double T = c->t_end_s, decay = log(1.0 / fmin(c->rtol, 0.5));
    for (int b = 0; b < BP_BLK_COUNT; ++b)
        for (int j = 0; m->block_omega_rad_s[b] && j < bp_modes_in(&m->layout, (bp_block)b);
             ++j) {
            double w = m->block_omega_rad_s[b][j];
            sp[k++] = (mode_span){w, zeta[b] > 0 ? fmin(T, decay / (zeta[b] * w)) : T};
        }
    if (m->layout.len[BP_BLK_MASS] + m->layout.len[BP_BLK_CHAIN] > 0 || k == 0)
        sp[k++] = (mode_span){omega_jac, T};
    qsort(sp, (size_t)k, sizeof *sp, by_omega_desc);
    double *pieces = malloc(2 * (size_t)k * sizeof *pieces);
    *ok = pieces != NULL;
    double rad = 0.0, covered = 0.0;
    int np = 0;
    for (int i = 0; pieces && i < k; ++i)
        if (sp[i].active_s > covered) {
            rad += sp[i].omega * (sp[i].active_s - covered);
            pieces[np] = sp[i].omega;
            pieces[k + np++] = sp[i].active_s - covered;
            covered = sp[i].active_s;
        }
    free(sp);
    in->piece_omega_rad_s = pieces;
    in->piece_s = pieces ? pieces + k : NULL;
    in->n_pieces = np;
    return rad;
}

/* The active radians weighted by the excitation of their own frequency, for a method whose
 * steps grow as w^g (bp_method_excitation_scale): a damped run's late radians belong to
 * its low modes, which are excited in full, not like its top mode. */
static double resolved_radians(const bp_method_inputs *in, double g)
{
    if (in->n_pieces <= 0)
        return in->active_rad * bp_method_excitation_scale(in->omega_max_rad_s, g);
    double r = 0.0;
    for (int k = 0; k < in->n_pieces; ++k)
        r += in->piece_omega_rad_s[k] * in->piece_s[k] *
             bp_method_excitation_scale(in->piece_omega_rad_s[k], g);
    return r;
}

/* The ERK estimate of one pair (order 4, 6 or 8) into e; -1 for an unknown order. */
static int erk_estimate(const bp_method_inputs *in, int order, bp_method_estimate *e)
{
    int stages = 0;
    double beta = 0.0;
    if (bp_erk_pair_limit(order, in->erk_pair8, &beta, &stages))
        return -1;
    int row = order == 4 ? 0 : order == 6 ? 1 : in->erk_pair8 == BP_ERK8_FEHLBERG ? 2 : 3;
    double g = order / (order + 1.0);
    double acc = per_rad(ERK_STEPS_PER_RAD[row], in->rtol) * resolved_radians(in, g);
    /* every mode, damped or not, must stay inside the stability region all run */
    double stab = in->omega_max_rad_s * in->run_s / (0.9 * beta);
    double capped = isfinite(in->hcap_s) ? in->run_s / in->hcap_s : 0.0;
    e->erk_order = order;
    e->erk_beta = beta;
    e->erk_stab_steps = stab;
    e->erk_acc_steps = acc;
    e->erk_steps = fmax(fmax(acc, stab), capped) + ERK_STEPS_PER_OUTPUT * in->outputs;
    e->erk_cost = e->erk_steps * ERK8_STEP_COST_OVER_BDF * stages / 13.0;
    return 0;
}

int bp_method_choose(const bp_method_inputs *in, bp_method_estimate *e)
{
    memset(e, 0, sizeof *e);
    e->choice = BP_METHOD_BDF;
    e->run_s = in->run_s;
    e->omega_max_rad_s = in->omega_max_rad_s;
    e->active_rad = in->active_rad;
    if (in->erk_order) {
        if (erk_estimate(in, in->erk_order, e))
            return -1;
    } else {
        /* auto's own pair: the cheapest of 8, 6 and 4 (6, with 8 stages, where a step cap
         * holds the step: the delay models, docs/bench.md) */
        bp_method_estimate e6, e4;
        if (erk_estimate(in, 8, e) || erk_estimate(in, 6, &e6) || erk_estimate(in, 4, &e4))
            return -1;
        if (e6.erk_cost < e->erk_cost)
            *e = e6;
        if (e4.erk_cost < e->erk_cost)
            *e = e4;
        e->run_s = in->run_s;
        e->omega_max_rad_s = in->omega_max_rad_s;
        e->active_rad = in->active_rad;
    }
    double capped = isfinite(in->hcap_s) ? in->run_s / in->hcap_s : 0.0;
    e->bdf_steps = fmax(per_rad(BDF_STEPS_PER_RAD, in->rtol) *
                            resolved_radians(in, BDF_WMAX_EXPONENT),
                        capped);
    e->bdf_cost = e->bdf_steps;   /* cost in BDF-step units */
    e->choice = e->erk_cost < e->bdf_cost ? BP_METHOD_ERK : BP_METHOD_BDF;
    /* stiff: the explicit method is held by its stability limit, not by the accuracy */
    /* stiff: the explicit method is held by its stability limit, not by the accuracy, and
     * clearly the dearer (by STIFF_COST_MARGIN: on damped cases both estimates are low, by
     * factors of 2-8, docs/bench.md) */
    e->stiff = e->choice == BP_METHOD_BDF && e->erk_stab_steps > e->erk_acc_steps &&
               e->erk_cost > STIFF_COST_MARGIN * e->bdf_cost;
    return 0;
}

int bp_method_estimate_run(const bp_case *c, bp_model *m, bp_method_estimate *e)
{
    memset(e, 0, sizeof *e);
    e->choice = BP_METHOD_BDF;
    bp_method_inputs in = {.run_s = c->t_end_s, .rtol = c->rtol,
                           .outputs = c->t_end_s / c->dt_s + c->n_snapshots,
                           .hcap_s = c->max_step_s > 0 ? c->max_step_s : INFINITY,
                           .erk_order = c->method == BP_METHOD_AUTO ? 0 : c->erk_order,
                           .erk_pair8 = c->erk_pair8};
    if (bp_model_omega_max(m, 0.0, m->y0, &in.omega_max_rad_s))
        return -1;
    int ok = 0;
    in.active_rad = active_radians(c, m, in.omega_max_rad_s, &in, &ok);
    if (!ok) {
        free((double *)in.piece_omega_rad_s);
        return -1;
    }
    /* both methods are capped at solver.max_step_s and at the smallest delay (dde.c) */
    for (int i = 0; m->delay && i < m->delay->n_delays; ++i)
        if (m->delay->delays_s[i] > 0)
            in.hcap_s = fmin(in.hcap_s, m->delay->delays_s[i]);
    int rc = bp_method_choose(&in, e);
    free((double *)in.piece_omega_rad_s);
    return rc;
}

void bp_method_warn_stiff(const bp_method_estimate *e)
{
    static int warned;
    if (warned)
        return;
    warned = 1;
    fprintf(stderr, "bpsim: warning: this case is stiff for solver.method = erk: highest "
            "modal frequency %.4g rad/s x run length %.4g s = %.3g rad; the explicit "
            "method is stable only for steps below %.3g / %.4g rad/s, so expect about %.3g "
            "steps (bdf: about %.3g, it resolves only the %.3g rad the damping leaves "
            "above the tolerance): solver.method = bdf is the method for this case\n",
            e->omega_max_rad_s, e->run_s, e->omega_max_rad_s * e->run_s, e->erk_beta,
            e->omega_max_rad_s, e->erk_steps, e->bdf_steps, e->active_rad);
}
