/* delayed.c - `[model] type = delayed`: the paper's time-delayed cable coupling (paper
 * Eqs. 30b-32, docs/models.md §6) on one CVODE state vector.
 *
 * Blocks (layout.h): FLEX, the linear beam-pendulum modes driven by the base (as linear.c)
 * plus the pivot load P(t) at the beam tip; CABLE, the cable + tip-mass modes driven by the
 * centrifugal force Fc (as swingmodels.c); optionally AXIAL, the coupled beam-cable
 * extension driven by the same Fc.  With c_j the modal weights of the chosen angle,
 *
 *     angle  = sum_j a_j c_j / lc (+ f/lc for phi),   rate = d(angle)/dt,
 *     Fc     = mp lc rate^2,                                              (Eq. 21)
 *     dTc(0) = EcAc sum_k (b_ck - N~_ck Fc) psi_ck'(0) + Fc,              (Eq. 30a)
 *     dQ(t)  = dTc(0, t) angle(t),                                        (Eq. 30b)
 *     P(t)   = dQ(t - Dt)  (P = dQ(t) when Dt = 0),                       (Eq. 31)
 *     b_j'' + 2 zeta w_j b_j' + w_j^2 b_j = N~_bj (w_j^2 f + 2 zeta w_j f') + psi_j(lb) P / N_jj.
 *
 * The angle: `model.delayed_angle = theta` (default) uses the cable's own angle from the
 * vertical, theta = (yp - wL)/lc, along which the tension acts and about which the mass
 * swings (c_j = Y_j - psi_j(lb)); `phi` uses the paper's phi = yp/lc (Eq. 30b as printed,
 * c_j = Y_j), which also counts the pivot's own motion as swing.
 *
 * The delayed load comes from the history buffer (history.h) filled by the DDE driver
 * (dde.h) at every accepted step with z = dQ and z' = dQ' (from the state and its
 * derivative); the step is capped at Dt, and the driver lands on the breaking points
 * k Dt and t_s + k Dt.  Incremental responses against the linear model of the same case
 * (dwL, dQ_xxL; the paper's Fig. 8 layout) use the linear model's exact closed form. */
#include <math.h>
#include "io/status.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "modes/axialmodes.h"
#include "excite/base.h"
#include "modes/cablemodes.h"
#include "ode/history.h"
#include "ode/modalblock.h"
#include "models/model.h"

#define N_COLS_BASE 13

typedef struct {
    bp_flexmodes *flex;
    bp_cablemodes *cable;
    bp_axialmodes *axial;
    bp_modalblock fb, cb, ab;
    bp_base base;
    double *nb_flex, *nb_cable, *nb_axial;
    double *c_pos;          /* angle weights on a_j (per m): c_j / lc                    */
    double *tip_over_njj;   /* psi_j(lb) / N_jj                                          */
    double *dpsi_c0;        /* cable psi_ck'(0) = k                                      */
    double *dpsi_ab_tip;    /* axial psi_eb'(lb)                                         */
    double mp, lc, omega_o, EA_c, EA_b, delay_s, static_sum_c; /* 1 - EA sum N~ psi'(0)  */
    int use_phi, axial_on;
    /* one slot index per coupling entry */
    int slot_cf, slot_af, slot_pf;
    /* linear reference */
    bp_model *lin;
    double *ylin, *rowlin;
    int lin_broken;
    const char *cols[N_COLS_BASE + 3];
} delayed_impl;

static const char *const delayed_cols[N_COLS_BASE + 1] = {
    "t_s", "base_m", "wL_m", "wL_rel_m", "yp_m", "phi_rad", "dwL_dt_m_s", "Q_N",
    "Fc_N", "dTc_pivot_N", "dQ_N", "dwL_m", "dQ_xxL_N", "Tb_tip_N"};

/* Kinematics of the linear pendulum from the flexural block; fdd is the base
 * acceleration at the same time (bp_base_eval computes all three at once, so one call
 * per RHS serves rate_dot as well). */
typedef struct {
    double f, fd, fdd, wL, wLd, yp, ypd, angle, rate;
} kin;

static void kinematics(const delayed_impl *D, double t, const double *y, kin *k)
{
    bp_base_eval(&D->base, t, &k->f, &k->fd, &k->fdd);
    double wL = k->f, wLd = k->fd, yp = k->f, ypd = k->fd;
    const double *psi = D->flex->psi_tip, *Y = D->flex->Y_m;
    for (int j = 0; j < D->fb.n; ++j) {
        double a, ad;
        bp_modalblock_rel(&D->fb, y, j, k->f, k->fd, &a, &ad);
        wL += a * psi[j];
        wLd += ad * psi[j];
        yp += a * Y[j];
        ypd += ad * Y[j];
    }
    k->wL = wL;
    k->wLd = wLd;
    k->yp = yp;
    k->ypd = ypd;
    if (D->use_phi) {
        k->angle = k->yp / D->lc;
        k->rate = k->ypd / D->lc;
    } else {
        k->angle = (k->yp - k->wL) / D->lc;
        k->rate = (k->ypd - k->wLd) / D->lc;
    }
}

static double pivot_tension(const delayed_impl *D, const double *y, double Fc)
{
    return D->EA_c * bp_modalblock_sum(&D->cb, y, Fc, D->dpsi_c0) + Fc;
}

/* rate' from the flexural accelerations ydot and the base acceleration fdd (for
 * Fc' = 2 mp lc rate rate'). */
static double rate_dot(const delayed_impl *D, double fdd, const double *ydot)
{
    double wLdd = fdd, ypdd = fdd;
    const double *psi = D->flex->psi_tip, *Y = D->flex->Y_m, *nb = D->nb_flex;
    const double *acc = ydot + D->fb.off + 1;
    for (int j = 0; j < D->fb.n; ++j) {
        double add = acc[2 * j] - nb[j] * fdd;
        wLdd += add * psi[j];
        ypdd += add * Y[j];
    }
    return D->use_phi ? ypdd / D->lc : (ypdd - wLdd) / D->lc;
}

static int delayed_rhs(double t, const double *y, double *ydot, void *user)
{
    bp_model *m = user;
    delayed_impl *D = m->impl;
    kin k;
    kinematics(D, t, y, &k);
    double Fc = D->mp * D->lc * k.rate * k.rate;
    double P;
    if (D->delay_s > 0.0) {
        int rc = bp_history_eval(m->delay->hist, t - D->delay_s, &P, NULL);
        if (rc)
            return 1;   /* recoverable: CVODE retries with a smaller step */
    } else {
        P = pivot_tension(D, y, Fc) * k.angle;
    }
    bp_modalblock_rhs(&D->fb, y, k.f, k.fd, ydot);
    for (int j = 0; j < D->fb.n; ++j)
        ydot[D->fb.off + 2 * j + 1] += D->tip_over_njj[j] * P;
    double Fcd = 2.0 * D->mp * D->lc * k.rate * rate_dot(D, k.fdd, ydot);
    bp_modalblock_rhs(&D->cb, y, Fc, Fcd, ydot);
    if (D->axial_on)
        bp_modalblock_rhs(&D->ab, y, Fc, Fcd, ydot);
    return 0;
}

/* Jacobian: the three 2x2 block diagonals; the dependence of Fc on the flexural
 * velocities (cable and axial rows); with Dt = 0 the dependence of P on every state
 * (flexural rows).  The history term of Dt > 0 does not depend on the current state. */
static int delayed_jac(double t, const double *y, double *slot, void *user)
{
    bp_model *m = user;
    delayed_impl *D = m->impl;
    for (int s = 0; s < m->pattern.nslots; ++s)
        slot[s] = 0.0;
    bp_modalblock_jac(&D->fb, slot);
    bp_modalblock_jac(&D->cb, slot);
    if (D->axial_on)
        bp_modalblock_jac(&D->ab, slot);
    kin k;
    kinematics(D, t, y, &k);
    int nf = D->fb.n, nc = D->cb.n, na = D->axial_on ? D->ab.n : 0;
    /* dFc/dv_j = 2 mp lc rate c_j/lc */
    int s = D->slot_cf;
    for (int kk = 0; kk < nc; ++kk)
        for (int j = 0; j < nf; ++j) {
            double w = D->cable->omega_rad_s[kk];
            slot[s++] = w * w * D->nb_cable[kk] * 2.0 * D->mp * D->lc * k.rate * D->c_pos[j];
        }
    s = D->slot_af;
    for (int kk = 0; kk < na; ++kk)
        for (int j = 0; j < nf; ++j) {
            double w = D->axial->omega_rad_s[kk];
            slot[s++] = w * w * D->nb_axial[kk] * 2.0 * D->mp * D->lc * k.rate * D->c_pos[j];
        }
    if (D->delay_s == 0.0) {
        double Fc = D->mp * D->lc * k.rate * k.rate;
        double T = pivot_tension(D, y, Fc);
        s = D->slot_pf;
        for (int j = 0; j < nf; ++j) {
            double g = D->tip_over_njj[j];
            for (int i = 0; i < nf; ++i) {
                slot[s++] = g * T * D->c_pos[i];                           /* d/dq_i */
                slot[s++] = g * k.angle * D->static_sum_c * 2.0 * D->mp * D->lc *
                            k.rate * D->c_pos[i];                           /* d/dv_i */
            }
            for (int kk = 0; kk < nc; ++kk)
                slot[s++] = g * k.angle * D->EA_c * D->dpsi_c0[kk];        /* d/db_k */
        }
    }
    return 0;
}

static int delayed_store(double t, const double *y, const double *ydot, double *z,
                         double *zdot, void *user)
{
    bp_model *m = user;
    delayed_impl *D = m->impl;
    kin k;
    kinematics(D, t, y, &k);
    double Fc = D->mp * D->lc * k.rate * k.rate;
    double rd = rate_dot(D, k.fdd, ydot);
    double Fcd = 2.0 * D->mp * D->lc * k.rate * rd;
    double T = pivot_tension(D, y, Fc);
    double Td = Fcd;
    for (int kk = 0; kk < D->cb.n; ++kk)
        Td += D->EA_c * (ydot[D->cb.off + 2 * kk] - D->nb_cable[kk] * Fcd) * D->dpsi_c0[kk];
    z[0] = T * k.angle;
    zdot[0] = Td * k.angle + T * k.rate;
    return 0;
}

static int delayed_output(bp_model *m, double t, const double *y, double *row)
{
    delayed_impl *D = m->impl;
    kin k;
    kinematics(D, t, y, &k);
    double Fc = D->mp * D->lc * k.rate * k.rate, T = pivot_tension(D, y, Fc);
    row[0] = t;
    row[1] = k.f;
    row[2] = k.wL;
    row[3] = k.wL - k.f;
    row[4] = k.yp;
    row[5] = k.yp / D->lc;
    row[6] = k.wLd;
    row[7] = D->mp * D->omega_o * D->omega_o * (k.wL - k.yp);
    row[8] = Fc;
    row[9] = T;
    row[10] = T * k.angle;
    /* the linear reference at the same time (exact closed form) */
    if (!D->lin_broken && m->n_breaks && t >= m->breaks_s[0]) {
        D->lin->at_break(D->lin, 0, m->breaks_s[0], D->ylin);
        D->lin_broken = 1;
    }
    D->lin->exact_state(D->lin, t, D->ylin);
    D->lin->output(D->lin, t, D->ylin, D->rowlin);
    row[11] = k.wL - D->rowlin[2];
    row[12] = row[7] - D->rowlin[7];
    int col = N_COLS_BASE;
    if (D->axial_on)
        row[col++] = D->EA_b * bp_modalblock_sum(&D->ab, y, Fc, D->dpsi_ab_tip) + Fc;
    row[col] = k.fd;
    row[col + 1] = k.fdd;
    return 0;
}

static int delayed_shape(bp_model *m, double t, const double *y, int nx, const double *x_m,
                         double *w_m, double *yp_m)
{
    delayed_impl *D = m->impl;
    kin k;
    kinematics(D, t, y, &k);
    for (int i = 0; i < nx; ++i) {
        w_m[i] = k.f;
        for (int j = 0; j < D->fb.n; ++j) {
            double a;
            bp_modalblock_rel(&D->fb, y, j, k.f, 0.0, &a, NULL);
            w_m[i] += a * bp_flexmodes_psi(D->flex, j, x_m[i], 0);
        }
    }
    *yp_m = k.yp;
    return 0;
}

static int delayed_at_break(bp_model *m, int kb, double t, double *y)
{
    (void)kb; (void)t; (void)y;
    delayed_impl *D = m->impl;
    if (!D->base.motion)
        D->base.amplitude_m = 0.0;    /* the sine stops at t_s */
    return 0;
}

static void delayed_destroy(bp_model *m)
{
    delayed_impl *D = m->impl;
    if (!D)
        return;
    bp_flexmodes_free(D->flex);
    bp_cablemodes_free(D->cable);
    bp_axialmodes_free(D->axial);
    bp_modalblock_free(&D->fb);
    bp_modalblock_free(&D->cb);
    bp_modalblock_free(&D->ab);
    free(D->nb_flex); free(D->nb_cable); free(D->nb_axial);
    free(D->c_pos); free(D->tip_over_njj); free(D->dpsi_c0); free(D->dpsi_ab_tip);
    bp_model_free(D->lin);
    free(D->ylin); free(D->rowlin);
    free(D);
}

static int zero_history(double t_s, double *z, double *zdot, void *user)
{
    (void)t_s; (void)user;
    z[0] = 0.0;       /* before t = 0 nothing moves relative to the static state */
    zdot[0] = 0.0;
    return 0;
}

/* Mode counts of the three blocks (na = 0 without model.axial). */
typedef struct {
    int nf, nc, na;
} delayed_sizes;

/* The flexural, cable and (with model.axial) extensional mode sets and the base;
 * 0, or 2 / the base's code with the message in err. */
static int mode_sets(bp_model *m, delayed_impl *D, const bp_case *c, bp_modecache *mc,
                     delayed_sizes n, char *err, size_t errlen)
{
    bp_flex_params fp;
    bp_case_flex_params(c, 1, 0, &fp);
    bp_cable_params cp;
    bp_case_cable_params(c, &cp);
    if (bp_modecache_flex(mc, &fp, n.nf, &D->flex) ||
        bp_modecache_cable(mc, &cp, n.nc, &D->cable)) {
        snprintf(err, errlen, "could not compute the flexural or cable modes of this case");
        return BP_ERR_INPUT;
    }
    if (n.na) {
        bp_axial_params ap;
        bp_case_axial_params(c, &ap);
        if (bp_modecache_axial(mc, &ap, n.na, &D->axial)) {
            snprintf(err, errlen, "could not compute the extensional modes of this case");
            return BP_ERR_INPUT;
        }
        D->EA_b = D->axial->bar_EA_N;
    }
    D->omega_o = D->flex->omega_o_rad_s;
    m->flex = D->flex;
    return bp_base_from_case(c, &D->base, &m->motion, err, errlen);
}

/* The per-mode coupling coefficients (N~, angle weights c_j/lc, psi_j(lb)/N_jj, cable
 * psi'(0), axial psi'(lb)) and static_sum_c; 0 or -1. */
static int coefficients(delayed_impl *D, const bp_case *c, delayed_sizes n)
{
    int nf = n.nf, nc = n.nc, na = n.na;
    D->nb_flex = calloc((size_t)nf, sizeof(double));
    D->c_pos = calloc((size_t)nf, sizeof(double));
    D->tip_over_njj = calloc((size_t)nf, sizeof(double));
    D->nb_cable = calloc((size_t)nc, sizeof(double));
    D->dpsi_c0 = calloc((size_t)nc, sizeof(double));
    D->nb_axial = calloc((size_t)(na ? na : 1), sizeof(double));
    D->dpsi_ab_tip = calloc((size_t)(na ? na : 1), sizeof(double));
    if (!D->nb_flex || !D->c_pos || !D->tip_over_njj || !D->nb_cable || !D->dpsi_c0 ||
        !D->nb_axial || !D->dpsi_ab_tip)
        return -1;
    for (int j = 0; j < nf; ++j) {
        double nb = c->paper_nb ? D->flex->Nbj_paper_kg[j] : D->flex->Nbj_kg[j];
        D->nb_flex[j] = nb / D->flex->Njj_kg[j];
        D->tip_over_njj[j] = D->flex->psi_tip[j] / D->flex->Njj_kg[j];
        D->c_pos[j] = (D->use_phi ? D->flex->Y_m[j] : D->flex->Y_m[j] - D->flex->psi_tip[j]) /
                      D->lc;
    }
    D->static_sum_c = 1.0;
    for (int kk = 0; kk < nc; ++kk) {
        D->nb_cable[kk] = D->cable->Nbj_over_Njj_m_N[kk];
        D->dpsi_c0[kk] = D->cable->k_rad_m[kk];
        D->static_sum_c -= D->EA_c * D->nb_cable[kk] * D->dpsi_c0[kk];
    }
    for (int kk = 0; kk < na; ++kk) {
        D->nb_axial[kk] = D->axial->Nbj_over_Njj_m_N[kk];
        bp_axialmodes_psi_b(D->axial, kk, c->length_m, 1, &D->dpsi_ab_tip[kk]);
    }
    return 0;
}

/* The state layout (FLEX, CABLE, AXIAL) and the modal blocks on it; 0 or -1. */
static int blocks(bp_model *m, delayed_impl *D, const bp_case *c, delayed_sizes n)
{
    if (bp_layout_init(&m->layout, n.nf, n.nc, n.na, 0, 0))
        return -1;
    if (bp_modalblock_init(&D->fb, &m->layout, BP_BLK_FLEX, D->flex->omega_rad_s, D->nb_flex,
                           c->damping_ratio) ||
        bp_modalblock_init(&D->cb, &m->layout, BP_BLK_CABLE, D->cable->omega_rad_s,
                           D->nb_cable, c->cable_damping_ratio))
        return -1;
    m->block_omega_rad_s[BP_BLK_FLEX] = D->flex->omega_rad_s;
    m->block_omega_rad_s[BP_BLK_CABLE] = D->cable->omega_rad_s;
    if (n.na) {
        if (bp_modalblock_init(&D->ab, &m->layout, BP_BLK_AXIAL, D->axial->omega_rad_s,
                               D->nb_axial, c->axial_damping_ratio))
            return -1;
        m->block_omega_rad_s[BP_BLK_AXIAL] = D->axial->omega_rad_s;
    }
    return 0;
}

/* The Jacobian pattern: the modal blocks, the Fc coupling of the cable and axial velocity
 * rows to the flexural velocities and, without delay, the pivot load's rows; 0 or -1. */
static int pattern(bp_model *m, delayed_impl *D, delayed_sizes n)
{
    bp_jacpattern *p = &m->pattern;
    const bp_layout *L = &m->layout;
    if (bp_jacpattern_init(p, L->n) || bp_modalblock_pattern(&D->fb, p) ||
        bp_modalblock_pattern(&D->cb, p) || (n.na && bp_modalblock_pattern(&D->ab, p)))
        return -1;
    D->slot_cf = p->nslots;
    for (int kk = 0; kk < n.nc; ++kk)
        for (int j = 0; j < n.nf; ++j)
            if (bp_jacpattern_add(p, bp_v(L, BP_BLK_CABLE, kk), bp_v(L, BP_BLK_FLEX, j)) < 0)
                return -1;
    D->slot_af = p->nslots;
    for (int kk = 0; kk < n.na; ++kk)
        for (int j = 0; j < n.nf; ++j)
            if (bp_jacpattern_add(p, bp_v(L, BP_BLK_AXIAL, kk), bp_v(L, BP_BLK_FLEX, j)) < 0)
                return -1;
    D->slot_pf = p->nslots;
    if (D->delay_s == 0.0)
        for (int j = 0; j < n.nf; ++j) {
            int row = bp_v(L, BP_BLK_FLEX, j);
            for (int i = 0; i < n.nf; ++i)
                if (bp_jacpattern_add(p, row, bp_q(L, BP_BLK_FLEX, i)) < 0 ||
                    bp_jacpattern_add(p, row, bp_v(L, BP_BLK_FLEX, i)) < 0)
                    return -1;
            for (int kk = 0; kk < n.nc; ++kk)
                if (bp_jacpattern_add(p, row, bp_q(L, BP_BLK_CABLE, kk)) < 0)
                    return -1;
        }
    return bp_jacpattern_finalize(p) ? -1 : 0;
}

/* y0: the flexural block as the linear model (comoving / rest, plus an initial swing), the
 * cable and the extension at rest and unstretched; 0 or -1. */
static int initial_state(bp_model *m, delayed_impl *D, const bp_case *c)
{
    m->y0 = calloc((size_t)m->layout.n, sizeof(double));
    if (!m->y0)
        return -1;
    double fd0;
    bp_base_eval(&D->base, 0.0, NULL, &fd0, NULL);
    /* (also rewrites D->nb_flex, with the same values as above) */
    if (bp_linear_initial_state(c, D->flex, D->nb_flex, fd0, &m->layout, m->y0))
        return -1;
    return 0;
}

/* The linear reference for dwL, dQ_xxL (the same initial swing, if any), which must have
 * an exact closed form; 0, 2 or -1 (message in err). */
static int linear_reference(delayed_impl *D, const bp_case *c, char *err, size_t errlen)
{
    bp_case lc = *c;
    lc.type = BP_MODEL_LINEAR;
    bp_model_ctx lctx = {.c = &lc, .cache = NULL, .err = err, .errlen = errlen};
    int rc = bp_model_linear.create(&lctx, &D->lin);
    if (rc || !D->lin->exact_state)
        return rc ? rc : 2;
    D->ylin = calloc((size_t)D->lin->layout.n, sizeof(double));
    D->rowlin = calloc((size_t)D->lin->ncols, sizeof(double));
    if (!D->ylin || !D->rowlin)
        return -1;
    return 0;
}

/* With a delay Dt > 0, the model's delay part: one delayed quantity dQ, a zero history
 * before t = 0 (history.h); 0 or -1. */
static int delay_part(bp_model *m, const delayed_impl *D)
{
    if (!(D->delay_s > 0.0))
        return 0;
    m->delay = calloc(1, sizeof *m->delay);
    if (!m->delay || bp_history_create(1, D->delay_s, zero_history, NULL, &m->delay->hist))
        return -1;
    m->delay->n_delays = 1;
    m->delay->delays_s[0] = D->delay_s;
    m->delay->store = delayed_store;
    return 0;
}

/* The ODE, the output columns, the model's callbacks and the base's breaking points;
 * 0 or -1. */
static int finish(bp_model *m, delayed_impl *D, const bp_case *c, delayed_sizes n)
{
    m->ode = (bp_ode){.n = m->layout.n, .rhs = delayed_rhs, .jac = delayed_jac,
                      .pattern = &m->pattern, .user = m};
    int ncol = 0;
    for (; ncol < N_COLS_BASE + (n.na ? 1 : 0); ++ncol)
        D->cols[ncol] = delayed_cols[ncol];
    D->cols[ncol++] = "base_vel_m_s";
    D->cols[ncol++] = "base_acc_m_s2";
    m->ncols = ncol;
    m->cols = D->cols;
    m->output = delayed_output;
    m->shape = delayed_shape;
    m->at_break = delayed_at_break;
    return bp_base_breaks(c, m->motion, &m->breaks_s, &m->n_breaks) ? -1 : 0;
}

/* Sweep workers pass their mode cache (modecache.h): the sets are shared references,
 * dropped by delayed_destroy's usual free calls. */
static int delayed_create(const bp_model_ctx *ctx, bp_model **out)
{
    const bp_case *c = ctx->c;
    *out = NULL;
    bp_model *m = calloc(1, sizeof *m);
    delayed_impl *D = calloc(1, sizeof *D);
    if (!m || !D) {
        free(m);
        free(D);
        return -1;
    }
    m->impl = D;
    m->name = "delayed";
    m->destroy = delayed_destroy;
    delayed_sizes n = {c->flex_modes, c->cable_modes, c->axial_on ? c->axial_modes : 0};
    D->axial_on = c->axial_on;
    D->use_phi = c->delayed_angle == BP_ANGLE_PHI;
    D->mp = c->mass_kg;
    D->lc = c->cable_length_m;
    D->delay_s = c->delay_s;
    D->EA_c = c->EA_N;
    int rc;
    if ((rc = mode_sets(m, D, c, ctx->cache, n, ctx->err, ctx->errlen)) ||
        (rc = coefficients(D, c, n)) || (rc = blocks(m, D, c, n)) || (rc = pattern(m, D, n)) ||
        (rc = initial_state(m, D, c)) || (rc = linear_reference(D, c, ctx->err, ctx->errlen)) ||
        (rc = delay_part(m, D)) || (rc = finish(m, D, c, n))) {
        bp_model_free(m);      /* the one cleanup path: delayed_destroy frees what exists */
        return rc;
    }
    *out = m;
    return 0;
}

const bp_model_desc bp_model_delayed = {BP_MODEL_DELAYED, "delayed", delayed_create};
