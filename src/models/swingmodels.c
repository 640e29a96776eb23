/* swingmodels.c - the two axial subsystems driven by a prescribed pendulum swing
 * (paper Secs. 3.1-3.2, Figs. 7 and 9; docs/models.md §4-5): `[model] type = cable` (cable
 * fixed at the pivot, tip mass mp) and `type = axial` (clamped beam in extension joined to
 * the cable and the mass).  Both are one modal block driven by the centrifugal force Fc at
 * the mass, integrated in displacement form (no Fc'' anywhere):
 *
 *     b_j'' + 2 zeta w_j b_j' + w_j^2 b_j = N~_j (w_j^2 Fc + 2 zeta w_j Fc'),
 *     with w_j^2 N~_j = psi_j(at the mass)/N_jj for the corrected projection,
 *
 * b(0) = b'(0) = 0 (the structure at rest and unstretched at t = 0, Eq. 28).  Forces come
 * from the static correction (mode-acceleration form, Eq. 30a):
 *     T(r, t) = EA sum_j (b_j - N~_j Fc) psi_j'(r) + Fc,
 * which converges with the number of modes because the static part Fc is exact.
 * `cable.paper_projection = true` uses the printed N_cbj / N_ebj without the mass term. */
#include <math.h>
#include "io/status.h"
#include <stdio.h>
#include <stdlib.h>

#include "modes/axialmodes.h"
#include "modes/cablemodes.h"
#include "ode/modalblock.h"
#include "models/model.h"
#include "excite/swing.h"

static const char *const cable_cols[] = {"t_s", "Fc_N", "uc_tip_m", "uc_tip_acc_m_s2",
                                         "dTc_pivot_N", "dTc1_N"};
#define AXIAL_FIXED_COLS 5
#define MAX_STATIONS BP_MAX_LIST

typedef struct {
    bp_swing swing;
    bp_modalblock blk;
    int n;
    double *nb;            /* N~_j (m/N)                                              */
    double *dpsi_pivot;    /* psi_j' at the cable pivot, r = 0 (cable model)          */
    double *psi_tip;       /* psi_j at the mass                                       */
    double *dpsi_tip;      /* psi_j' at the mass (cable) / at the beam tip (axial)    */
    double *psi_bar_tip;   /* psi_eb(lb) (axial)                                      */
    double *dpsi_mid;      /* psi_eb'(lb/2) (axial)                                   */
    double *dpsi_st;       /* psi_eb'(x_s), n_st x n (axial)                          */
    int n_st;
    double EA_N, mass_kg, static_tip_m_N;
    bp_cablemodes *cable;
    bp_axialmodes *axial;
    char *colbuf;          /* storage for the axial station column names              */
    const char **cols;
} swing_impl;

static int swing_rhs(double t, const double *y, double *ydot, void *user)
{
    bp_model *m = user;
    swing_impl *S = m->impl;
    double Fc, Fcd;
    bp_swing_force(&S->swing, t, &Fc, &Fcd);
    bp_modalblock_rhs(&S->blk, y, Fc, Fcd, ydot);
    return 0;
}

static int swing_jac(double t, const double *y, double *slot, void *user)
{
    (void)t; (void)y;
    bp_model *m = user;
    swing_impl *S = m->impl;
    for (int s = 0; s < m->pattern.nslots; ++s)
        slot[s] = 0.0;
    bp_modalblock_jac(&S->blk, slot);
    return 0;
}

static int cable_output(bp_model *m, double t, const double *y, double *row)
{
    swing_impl *S = m->impl;
    double Fc;
    bp_swing_force(&S->swing, t, &Fc, NULL);
    double tip = bp_modalblock_sum(&S->blk, y, Fc, S->psi_tip) + S->static_tip_m_N * Fc;
    double T_pivot = S->EA_N * bp_modalblock_sum(&S->blk, y, Fc, S->dpsi_pivot) + Fc;
    double T_tip = S->EA_N * bp_modalblock_sum(&S->blk, y, Fc, S->dpsi_tip) + Fc;
    double a1;
    bp_modalblock_rel(&S->blk, y, 0, Fc, 0.0, &a1, NULL);
    row[0] = t;
    row[1] = Fc;
    row[2] = tip;
    row[3] = (Fc - T_tip) / S->mass_kg;   /* mass equilibrium: mp u'' = Fc - T(lc) */
    row[4] = T_pivot;
    row[5] = S->EA_N * a1 * S->dpsi_pivot[0] + Fc;   /* one-mode expansion */
    return 0;
}

static int axial_output(bp_model *m, double t, const double *y, double *row)
{
    swing_impl *S = m->impl;
    double Fc;
    bp_swing_force(&S->swing, t, &Fc, NULL);
    row[0] = t;
    row[1] = Fc;
    row[2] = bp_modalblock_sum(&S->blk, y, Fc, S->psi_bar_tip) + S->static_tip_m_N * Fc;
    row[3] = S->EA_N * bp_modalblock_sum(&S->blk, y, Fc, S->dpsi_tip) + Fc;
    row[4] = S->EA_N * bp_modalblock_sum(&S->blk, y, Fc, S->dpsi_mid) + Fc;
    for (int s = 0; s < S->n_st; ++s)
        row[AXIAL_FIXED_COLS + s] =
            S->EA_N * bp_modalblock_sum(&S->blk, y, Fc, S->dpsi_st + (size_t)s * S->n) + Fc;
    return 0;
}

static void swing_destroy(bp_model *m)
{
    swing_impl *S = m->impl;
    if (!S)
        return;
    bp_cablemodes_free(S->cable);
    bp_axialmodes_free(S->axial);
    bp_modalblock_free(&S->blk);
    free(S->nb);
    free(S->dpsi_pivot);
    free(S->psi_tip);
    free(S->dpsi_tip);
    free(S->psi_bar_tip);
    free(S->dpsi_mid);
    free(S->dpsi_st);
    free(S->colbuf);
    free(S->cols);
    free(S);
}

/* Common set-up once the eigenset is known: layout, block, pattern, ODE. */
static int finish(bp_model *m, swing_impl *S, const double *omega, double zeta)
{
    bp_block blk = m->name[0] == 'c' ? BP_BLK_CABLE : BP_BLK_AXIAL;
    bp_layout_init(&m->layout, 0, blk == BP_BLK_CABLE ? S->n : 0,
                   blk == BP_BLK_AXIAL ? S->n : 0, 0, 0);
    m->block_omega_rad_s[blk] = omega;
    m->y0 = calloc((size_t)m->layout.n, sizeof(double));
    if (bp_modalblock_init(&S->blk, &m->layout, blk, omega, S->nb, zeta) || !m->y0 ||
        bp_jacpattern_init(&m->pattern, m->layout.n) ||
        bp_modalblock_pattern(&S->blk, &m->pattern) || bp_jacpattern_finalize(&m->pattern))
        return -1;
    m->ode = (bp_ode){.n = m->layout.n, .rhs = swing_rhs, .jac = swing_jac,
                      .pattern = &m->pattern, .user = m};
    m->destroy = swing_destroy;
    return 0;
}

/* The model shell shared by both create functions: the model named `name` with its
 * swing_impl for n modes (swing, mass, zeroed per-mode arrays) attached and destroy set.
 * NULL when out of memory (nothing is left allocated). */
static bp_model *swing_model_new(const bp_case *c, int n, const char *name)
{
    bp_model *m = calloc(1, sizeof *m);
    swing_impl *S = m ? calloc(1, sizeof *S) : NULL;
    if (!S) {
        free(m);
        return NULL;
    }
    m->impl = S;
    m->name = name;
    m->destroy = swing_destroy;
    S->n = n;
    S->swing = (bp_swing){.phi_mx_rad = c->swing_amplitude_rad,
                          .omega_o_rad_s = sqrt(c->g_m_s2 / c->cable_length_m),
                          .mass_kg = c->mass_kg, .length_m = c->cable_length_m};
    S->mass_kg = c->mass_kg;
    S->nb = calloc((size_t)n, sizeof(double));
    S->dpsi_pivot = calloc((size_t)n, sizeof(double));
    S->psi_tip = calloc((size_t)n, sizeof(double));
    S->dpsi_tip = calloc((size_t)n, sizeof(double));
    S->psi_bar_tip = calloc((size_t)n, sizeof(double));
    S->dpsi_mid = calloc((size_t)n, sizeof(double));
    if (!S->nb || !S->dpsi_pivot || !S->psi_tip || !S->dpsi_tip || !S->psi_bar_tip ||
        !S->dpsi_mid) {
        bp_model_free(m);
        return NULL;
    }
    return m;
}

static int cable_create(const bp_model_ctx *ctx, bp_model **out)
{
    const bp_case *c = ctx->c;
    bp_modecache *mc = ctx->cache;
    char *err = ctx->err;
    size_t errlen = ctx->errlen;
    *out = NULL;
    int n = c->cable_modes;
    bp_model *m = swing_model_new(c, n, "cable");
    if (!m)
        return -1;
    swing_impl *S = m->impl;
    bp_cable_params cp;
    bp_case_cable_params(c, &cp);
    if (bp_modecache_cable(mc, &cp, n, &S->cable)) {
        snprintf(err, errlen, "could not compute %d cable modes for this case", n);
        bp_model_free(m);
        return BP_ERR_INPUT;
    }
    for (int j = 0; j < n; ++j) {
        S->nb[j] = S->cable->Nbj_over_Njj_m_N[j];
        S->dpsi_pivot[j] = S->cable->k_rad_m[j];          /* d/dr sin(k r) at r = 0 */
        S->psi_tip[j] = S->cable->sin_klc[j];
        S->dpsi_tip[j] = S->cable->dpsi_tip_1_m[j];
    }
    S->EA_N = c->EA_N;
    S->static_tip_m_N = c->cable_length_m / c->EA_N;     /* u_cs(lc), Eq. (24) */
    if (finish(m, S, S->cable->omega_rad_s, c->cable_damping_ratio)) {
        bp_model_free(m);
        return -1;
    }
    m->ncols = (int)(sizeof cable_cols / sizeof cable_cols[0]);
    m->cols = cable_cols;
    m->output = cable_output;
    *out = m;
    return 0;
}

static int axial_create(const bp_model_ctx *ctx, bp_model **out)
{
    const bp_case *c = ctx->c;
    bp_modecache *mc = ctx->cache;
    char *err = ctx->err;
    size_t errlen = ctx->errlen;
    *out = NULL;
    int n = c->axial_modes;
    bp_model *m = swing_model_new(c, n, "axial");
    if (!m)
        return -1;
    swing_impl *S = m->impl;
    bp_axial_params ap;
    bp_case_axial_params(c, &ap);
    if (bp_modecache_axial(mc, &ap, n, &S->axial)) {
        snprintf(err, errlen, "could not compute %d coupled extensional modes for this case",
                 n);
        bp_model_free(m);
        return BP_ERR_INPUT;
    }
    double lb = c->length_m;
    S->n_st = c->n_stations;
    S->dpsi_st = calloc((size_t)(S->n_st ? S->n_st : 1) * (size_t)n, sizeof(double));
    S->cols = calloc((size_t)AXIAL_FIXED_COLS + (size_t)S->n_st, sizeof(char *));
    S->colbuf = calloc((size_t)(S->n_st ? S->n_st : 1), 48);
    if (!S->dpsi_st || !S->cols || !S->colbuf) {
        bp_model_free(m);
        return -1;
    }
    for (int j = 0; j < n; ++j) {
        S->nb[j] = S->axial->Nbj_over_Njj_m_N[j];
        bp_axialmodes_psi_b(S->axial, j, lb, 0, &S->psi_bar_tip[j]);
        bp_axialmodes_psi_b(S->axial, j, lb, 1, &S->dpsi_tip[j]);
        bp_axialmodes_psi_b(S->axial, j, 0.5 * lb, 1, &S->dpsi_mid[j]);
        for (int s = 0; s < S->n_st; ++s)
            bp_axialmodes_psi_b(S->axial, j, c->stations_m[s], 1,
                                &S->dpsi_st[(size_t)s * n + j]);
    }
    S->EA_N = S->axial->bar_EA_N;
    S->static_tip_m_N = lb / S->axial->bar_EA_N;           /* u_bs(lb), Eq. (36) */
    if (finish(m, S, S->axial->omega_rad_s, c->axial_damping_ratio)) {
        bp_model_free(m);
        return -1;
    }
    static const char *const fixed[AXIAL_FIXED_COLS] = {"t_s", "Fc_N", "ub_tip_m",
                                                         "Tb_tip_N", "Tb_mid_N"};
    for (int i = 0; i < AXIAL_FIXED_COLS; ++i)
        S->cols[i] = fixed[i];
    for (int s = 0; s < S->n_st; ++s) {
        char *name = S->colbuf + 48 * s;
        snprintf(name, 48, "Tb_at_%gm_N", c->stations_m[s]);
        S->cols[AXIAL_FIXED_COLS + s] = name;
    }
    m->ncols = AXIAL_FIXED_COLS + S->n_st;
    m->cols = S->cols;
    m->output = axial_output;
    *out = m;
    return 0;
}

const bp_model_desc bp_model_cable = {BP_MODEL_CABLE, "cable", cable_create};
const bp_model_desc bp_model_axial = {BP_MODEL_AXIAL, "axial", axial_create};
