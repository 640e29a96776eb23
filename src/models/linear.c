/* linear.c - the linear base-excited beam-pendulum (docs/models.md §2-3, paper Eqs. 10-20).
 *
 * Static-dynamic superposition: w(x,t) = f(t) + sum_j a_j(t) psi_j(x) and, for the
 * pendulum mass, yp = f + sum_j a_j Y_j (the static solution translates beam AND mass
 * rigidly), with
 *
 *     a_j'' + 2 zeta w_j a_j' + w_j^2 a_j = -(N_bj/N_jj) f''(t).
 *
 * CVODE integrates the displacement form b_j = a_j + (N_bj/N_jj) f (docs/models.md §4), which
 * needs only f and f' and is continuous through the stop of the base at t_s:
 *
 *     b_j'' + 2 zeta w_j b_j' + w_j^2 b_j = (N_bj/N_jj)(w_j^2 f + 2 zeta w_j f').
 *
 * Outputs recover a_j = b_j - (N_bj/N_jj) f, i.e. the static correction.  Initial state:
 * comoving a_j = a_j' = 0 (b_j(0) = 0, b_j'(0) = (N_bj/N_jj) f'(0)); rest, Eq. (18):
 * w = w' = 0, i.e. b_j(0) = b_j'(0) = 0.  The tip shear is Q = mp yp'' = mp omega_o^2
 * (wL - yp) (paper Eq. A.7 with the linear pendulum Eq. 1d). */
#include <math.h>
#include "io/status.h"
#include <stdio.h>
#include <stdlib.h>

#include "excite/base.h"
#include "exact/exact.h"
#include "ode/modalblock.h"
#include "models/model.h"
#include "exact/pwexact.h"

/* The flexural block's initial state b_j(0), b_j'(0) (docs/models.md §3), shared with the
 * delayed model: the base state (comoving: a_j = a_j' = 0, so b_j'(0) = N~_j f'(0); rest:
 * b_j = b_j' = 0), plus an initial swing (model.initial_angle_rad / initial_rate_rad_s):
 * the mass displaced by lc sin(theta0) and moving at lc cos(theta0) theta0' relative to the
 * undeformed beam (the geometry the coupled model starts from), in the modes by their mass
 * orthogonality (bp_flexmodes_swing_state).  Also fills nb_over_njj (N_bj/N_jj, corrected
 * or as printed).  f(0) = 0 for every base motion (base.h), so b_j(0) = a_j(0). */
int bp_linear_initial_state(const bp_case *c, const bp_flexmodes *modes, double *nb_over_njj,
                            double fd0, const bp_layout *lay, double *y0)
{
    int n = modes->n;
    for (int j = 0; j < n; ++j) {
        double nb = c->paper_nb ? modes->Nbj_paper_kg[j] : modes->Nbj_kg[j];
        nb_over_njj[j] = nb / modes->Njj_kg[j];
        y0[bp_q(lay, BP_BLK_FLEX, j)] = 0.0;
        y0[bp_v(lay, BP_BLK_FLEX, j)] =
            c->initial_state == BP_INIT_COMOVING ? nb_over_njj[j] * fd0 : 0.0;
    }
    if (c->initial_angle_rad == 0.0 && c->initial_rate_rad_s == 0.0)
        return 0;
    double *a0 = malloc(2 * (size_t)n * sizeof(double));
    if (!a0)
        return -1;
    double th = c->initial_angle_rad, lc = c->cable_length_m;
    int rc = bp_flexmodes_swing_state(modes, c->enabled ? c->mass_kg : 0.0, lc * sin(th),
                                      lc * cos(th) * c->initial_rate_rad_s, a0, a0 + n);
    for (int j = 0; j < n && !rc; ++j) {
        y0[bp_q(lay, BP_BLK_FLEX, j)] += a0[j];
        y0[bp_v(lay, BP_BLK_FLEX, j)] += a0[n + j];
    }
    free(a0);
    return rc;
}

static const char *const linear_cols[] = {"t_s",   "base_m",  "wL_m",       "wL_rel_m",
                                          "yp_m",  "phi_rad", "dwL_dt_m_s", "Q_N",
                                          "base_vel_m_s", "base_acc_m_s2"};

typedef struct {
    bp_flexmodes *modes;
    bp_base base;          /* the active base motion (amplitude 0 after t_s)           */
    double zeta;
    double *nb_over_njj;   /* N_bj/N_jj (corrected, or Eq. 16 as printed)               */
    double mp_kg, lc_m, omega_o;
    int pendulum;
    bp_exact_osc *exact;   /* closed form of each mode (NULL if not available)          */
    bp_exact_cursor *cur;  /* per-mode marching cursors on the output grid               */
    bp_pwexact *nj;        /* base.motion = record | move: per-mode Nigam-Jennings      */
    double cur_t_prev;     /* time of the previous exact_state call (NAN: none)          */
    int cur_ok;            /* the cursors sit at the previous call's time              */
    bp_modalblock flex;    /* the flexural block of the state vector                  */
} linear_impl;

static int linear_rhs(double t, const double *y, double *ydot, void *user)
{
    bp_model *m = user;
    linear_impl *L = m->impl;
    double f, fd;
    bp_base_eval(&L->base, t, &f, &fd, NULL);
    bp_modalblock_rhs(&L->flex, y, f, fd, ydot);
    return 0;
}

static int linear_jac(double t, const double *y, double *slot, void *user)
{
    (void)t; (void)y;
    bp_model *m = user;
    linear_impl *L = m->impl;
    for (int s = 0; s < m->pattern.nslots; ++s)
        slot[s] = 0.0;                          /* explicit diagonal */
    bp_modalblock_jac(&L->flex, slot);
    return 0;
}

static int linear_output(bp_model *m, double t, const double *y, double *row)
{
    linear_impl *L = m->impl;
    const bp_flexmodes *fm = L->modes;
    double f, fd, fdd;
    bp_base_eval(&L->base, t, &f, &fd, &fdd);
    double wL = f, yp = L->pendulum ? f : 0.0, dwL = fd;
    for (int j = 0; j < fm->n; ++j) {
        double a, ad;
        bp_modalblock_rel(&L->flex, y, j, f, fd, &a, &ad);
        wL += a * fm->psi_tip[j];
        dwL += ad * fm->psi_tip[j];
        if (L->pendulum)
            yp += a * fm->Y_m[j];
    }
    row[0] = t;
    row[1] = f;
    row[2] = wL;
    row[3] = wL - f;
    row[4] = yp;
    row[5] = L->pendulum ? yp / L->lc_m : 0.0;
    row[6] = dwL;
    row[7] = L->pendulum ? L->mp_kg * L->omega_o * L->omega_o * (wL - yp) : 0.0;
    row[8] = fd;
    row[9] = fdd;
    return 0;
}

static int linear_shape(bp_model *m, double t, const double *y, int nx, const double *x_m,
                        double *w_m, double *yp_m)
{
    linear_impl *L = m->impl;
    double f;
    bp_base_eval(&L->base, t, &f, NULL, NULL);
    for (int i = 0; i < nx; ++i)
        w_m[i] = f;
    *yp_m = L->pendulum ? f : 0.0;
    for (int j = 0; j < L->modes->n; ++j) {
        double a;
        bp_modalblock_rel(&L->flex, y, j, f, 0.0, &a, NULL);
        for (int i = 0; i < nx; ++i)
            w_m[i] += a * bp_flexmodes_psi(L->modes, j, x_m[i], 0);
        if (L->pendulum)
            *yp_m += a * L->modes->Y_m[j];
    }
    return 0;
}

static int linear_at_break(bp_model *m, int k, double t, double *y)
{
    (void)k; (void)t; (void)y;
    linear_impl *L = m->impl;
    if (!L->base.motion)
        L->base.amplitude_m = 0.0; /* the base stops at t_s; b, b' are continuous */
    return 0;                      /* a motion's kinks: f, f' continuous, nothing to do */
}

/* The closed form at t.  Successive calls on a uniform grid (the run loop's output grid)
 * march the cursors of exact.h; any other time (a snapshot off the grid, the stop at t_s,
 * the first calls) restarts them from the direct evaluation. */
/* A record or a move: the relative coordinate a_j by the Nigam-Jennings recurrence
 * (pwexact.h), then the displacement form b_j = a_j + N~_j f. */
static int linear_exact_motion(bp_model *m, double t, double *y)
{
    linear_impl *L = m->impl;
    double f, fd;
    bp_base_eval(&L->base, t, &f, &fd, NULL);
    for (int j = 0; j < L->modes->n; ++j) {
        double a, ad, *q = &y[L->flex.off + 2 * j];
        bp_pwexact_eval(&L->nj[j], L->base.motion, t, &a, &ad);
        q[0] = a + L->nb_over_njj[j] * f;
        q[1] = ad + L->nb_over_njj[j] * fd;
    }
    return 0;
}

static int linear_exact(bp_model *m, double t, double *y)
{
    linear_impl *L = m->impl;
    if (L->nj)
        return linear_exact_motion(m, t, y);
    if (!L->exact)
        return -1;
    int n = L->modes->n;
    double ts = L->exact[0].base.duration_s;
    const bp_exact_cursor *c0 = &L->cur[0];
    int march = L->cur_ok && fabs(t - (c0->t + c0->dt)) <= 1e-9 * fmax(1.0, fabs(t)) &&
                ((t >= ts) == c0->after) && c0->dt > 0.0;
    for (int j = 0; j < n; ++j) {
        double *q = &y[L->flex.off + 2 * j], *v = q + 1;
        if (march) {
            bp_exact_cursor_next(&L->cur[j]);
            L->cur[j].t = t;
            bp_exact_cursor_eval(&L->exact[j], &L->cur[j], q, v);
        } else {
            bp_exact_eval(&L->exact[j], t, q, v);
            if (isfinite(L->cur_t_prev) && t > L->cur_t_prev)
                bp_exact_cursor_start(&L->exact[j], t, t - L->cur_t_prev, &L->cur[j]);
        }
    }
    L->cur_ok = march || (isfinite(L->cur_t_prev) && t > L->cur_t_prev);
    L->cur_t_prev = t;
    return 0;
}

/* The Nigam-Jennings oscillators of a record or move, from the initial state y0 in the
 * relative coordinates a_j(0) = b_j(0) - N~_j f(0), a_j'(0) = b_j'(0) - N~_j f'(0).  None
 * (L->nj NULL, exact path refused) when a mode is not underdamped.  -1: no memory. */
static int linear_motion_exact(linear_impl *L, bp_model *m)
{
    int n = L->modes->n;
    free(L->exact);
    L->exact = NULL;
    L->nj = calloc((size_t)n, sizeof(bp_pwexact));
    if (!L->nj)
        return -1;
    double f0, fd0;
    bp_base_eval(&L->base, 0.0, &f0, &fd0, NULL);
    for (int j = 0; j < n; ++j) {
        double g = L->nb_over_njj[j];
        if (bp_pwexact_init(&L->nj[j], L->modes->omega_rad_s[j], L->zeta, g,
                            m->y0[bp_q(&m->layout, BP_BLK_FLEX, j)] - g * f0,
                            m->y0[bp_v(&m->layout, BP_BLK_FLEX, j)] - g * fd0)) {
            free(L->nj);
            L->nj = NULL;
            return 0;
        }
    }
    return 0;
}

static void linear_destroy(bp_model *m)
{
    linear_impl *L = m->impl;
    if (!L)
        return;
    bp_flexmodes_free(L->modes);
    bp_modalblock_free(&L->flex);
    free(L->nb_over_njj);
    free(L->exact);
    free(L->cur);
    free(L->nj);
    free(L);
}

/* The beam-pendulum modes, the layout, the case's scalars and the base; 0, or 2 / the
 * base's code with the message in err. */
static int linear_modes(bp_model *m, linear_impl *L, const bp_case *c, bp_modecache *mc,
                        char *err, size_t errlen)
{
    bp_flex_params fp;
    bp_case_flex_params(c, 1, 0, &fp);
    int n = c->flex_modes;
    if (bp_modecache_flex(mc, &fp, n, &L->modes)) {
        snprintf(err, errlen, "could not compute %d beam-pendulum modes for this case", n);
        return BP_ERR_INPUT;
    }
    m->flex = L->modes;
    m->block_omega_rad_s[BP_BLK_FLEX] = L->modes->omega_rad_s;
    bp_layout_init(&m->layout, n, 0, 0, 0, 0);
    L->pendulum = c->enabled;
    L->mp_kg = c->enabled ? c->mass_kg : 0.0;
    L->lc_m = c->cable_length_m;
    L->omega_o = L->modes->omega_o_rad_s;
    L->zeta = c->damping_ratio;
    return bp_base_from_case(c, &L->base, &m->motion, err, errlen);
}

/* y0 (comoving / rest, plus an initial swing) and the closed forms of the modal
 * responses: under base motion (linear_motion_exact), else per mode (bp_exact_init;
 * L->exact = NULL when one mode has none); 0 or -1. */
static int linear_exact_forms(bp_model *m, linear_impl *L, const bp_case *c)
{
    int n = c->flex_modes;
    L->nb_over_njj = calloc((size_t)n, sizeof(double));
    m->y0 = calloc((size_t)2 * n, sizeof(double));
    L->exact = calloc((size_t)n, sizeof(bp_exact_osc));
    L->cur = calloc((size_t)n, sizeof(bp_exact_cursor));
    L->cur_t_prev = NAN;
    if (!L->nb_over_njj || !m->y0 || !L->exact || !L->cur)
        return -1;
    double fd0;
    bp_base_eval(&L->base, 0.0, NULL, &fd0, NULL);
    bp_base true_base = L->base;
    true_base.duration_s = c->duration_s;
    if (bp_linear_initial_state(c, L->modes, L->nb_over_njj, fd0, &m->layout, m->y0))
        return -1;
    if (m->motion && linear_motion_exact(L, m))
        return -1;
    for (int j = 0; j < n && !m->motion; ++j) {
        double w = L->modes->omega_rad_s[j];
        if (!L->exact ||
            bp_exact_init(&L->exact[j], &true_base, w, L->zeta, L->nb_over_njj[j] * w * w,
                          2.0 * L->zeta * w * L->nb_over_njj[j],
                          m->y0[bp_q(&m->layout, BP_BLK_FLEX, j)],
                          m->y0[bp_v(&m->layout, BP_BLK_FLEX, j)])) {
            free(L->exact);
            L->exact = NULL;
        }
    }
    return 0;
}

/* The modal block, the Jacobian pattern, the ODE, the output columns, the callbacks and
 * the base's breaking points; 0 or -1. */
static int linear_finish(bp_model *m, linear_impl *L, const bp_case *c)
{
    if (bp_modalblock_init(&L->flex, &m->layout, BP_BLK_FLEX, L->modes->omega_rad_s,
                           L->nb_over_njj, L->zeta) ||
        bp_jacpattern_init(&m->pattern, m->layout.n) ||
        bp_modalblock_pattern(&L->flex, &m->pattern) || bp_jacpattern_finalize(&m->pattern))
        return -1;
    m->ode = (bp_ode){.n = m->layout.n, .rhs = linear_rhs, .jac = linear_jac,
                      .pattern = &m->pattern, .user = m};
    m->ncols = (int)(sizeof linear_cols / sizeof linear_cols[0]);
    m->cols = linear_cols;
    m->output = linear_output;
    m->shape = linear_shape;
    m->at_break = linear_at_break;
    m->exact_state = linear_exact;
    return bp_base_breaks(c, m->motion, &m->breaks_s, &m->n_breaks) ? -1 : 0;
}

static int linear_create(const bp_model_ctx *ctx, bp_model **out)
{
    const bp_case *c = ctx->c;
    *out = NULL;
    bp_model *m = calloc(1, sizeof *m);
    linear_impl *L = calloc(1, sizeof *L);
    if (!m || !L) {
        free(m);
        free(L);
        return -1;
    }
    m->impl = L;
    m->name = "linear";
    m->destroy = linear_destroy;
    int rc;
    if ((rc = linear_modes(m, L, c, ctx->cache, ctx->err, ctx->errlen)) ||
        (rc = linear_exact_forms(m, L, c)) || (rc = linear_finish(m, L, c))) {
        bp_model_free(m);
        return rc;
    }
    *out = m;
    return 0;
}

const bp_model_desc bp_model_linear = {BP_MODEL_LINEAR, "linear", linear_create};
