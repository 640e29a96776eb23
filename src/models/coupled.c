/* coupled.c - `[model] type = coupled`, the fully coupled nonlinear model (docs/models.md §7;
 * equations numbered as in docs/coupled-model.md).
 *
 * Beam: lone-cantilever modes, w = f + sum a_j psi_j, integrated in the displacement form
 * b_j = a_j + N~_j f of linear.c, loaded at the tip by the lateral force Gx of the cable:
 *
 *     b_j'' + 2 zeta w_j b_j' + w_j^2 b_j = N~_j (w_j^2 f + 2 zeta w_j f') + psi_j(lb) Gx/N_jj  (3)
 *     wL = kappa f + sum psi_j(lb) b_j,  kappa = 1 - sum N~_j psi_j(lb)                        (2)
 *     wL'' = A + C Gx,  A = kappa f'' + sum psi_j(lb) R_j,  C = sum psi_j(lb)^2/N_jj           (4)
 *
 * (R_j: right side of (3) without the tip load).  With model.axial the vertical force Gz
 * drives the clamped-free bar modes e_k, and the pivot moves down by zt = sum phi_k e_k (5-6).
 * Cable levels:
 *   rigid        theta, theta' with the algebraic loop of the tension solved in closed form:
 *                T = mp (g c + lc theta'^2 - A s - Az c) / (1 + mp (C s^2 + Cz c^2))      (8)
 *   spring       the mass in Cartesian coordinates on a tension-only spring (9-10)
 *   distributed  a lumped-mass chain of N tension-only segments (11-13), the spring being
 *                its N = 1, massless case; the pivot node m0 moves with the beam tip.
 * The analytic Jacobian is a dense block coupling the modal velocity rows, the mass rows and
 * the columns of every modal state and of the first cable node, plus the chain's
 * block-tridiagonal links (docs (15)). */
#include "models/coupled.h"
#include "io/status.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "excite/base.h"
#include "ode/modalblock.h"

#define BASE_COLS 13
static const char *const base_cols[BASE_COLS] = {
    "t_s", "base_m", "wL_m", "wL_rel_m", "yp_m", "phi_rad", "dwL_dt_m_s", "Q_N",
    "Fc_N", "dTc_pivot_N", "dQ_N", "dwL_m", "dQ_xxL_N"};

/* Everything the RHS, the Jacobian and the outputs share at one (t, y). */
typedef struct {
    double f, fd, fdd;          /* base                                                 */
    double wL, wLd, zt, ztd;    /* pivot (beam tip) position and velocity               */
    double A, Az;               /* tip accelerations without the tip loads (4), (6)     */
    double Gx, Gz;              /* force of the cable (and pivot node) on the beam tip  */
    double T;                   /* cable tension at the pivot                            */
    double X, Z, Xd, Zd;        /* pendulum mass, absolute (Z down from undeformed tip)  */
    double theta, theta_d;      /* cable chord angle from the vertical and its rate      */
    double s, c, D;             /* rigid: sin, cos theta and the loop denominator (8)    */
    double wLdd, ztdd, thdd;    /* rigid: pivot and angular accelerations               */
} cpl_eval;

/* Partial derivatives of one quantity with respect to the interface variables. */
typedef struct {
    double A, Az, wL, zt, l[2];
} cpl_grad;

typedef struct {
    int i, j, slot;             /* rows of node i (accelerations) x positions of node j */
} chain_link;

typedef struct {
    bp_cable_model cable;
    int n, na, N;               /* flexural modes, axial modes, cable segments (0 rigid)  */
    double mp, lc, g, EA, zeta, zeta_a, mb, lb;
    bp_flexmodes *modes;        /* lone cantilever                                        */
    bp_base base;               /* active base (amplitude 0 after t_s)                    */
    double *nb;                 /* N~_j = N_bj/N_jj                                       */
    double *tip_over_N;         /* psi_j(lb)/N_jj (1/kg)                                  */
    double kappa, C;            /* (2), (4)                                               */
    bp_modalblock fb, ab;
    /* axial bar (6) */
    double *Om, *phiA, *nbA, *phiA_over_N;
    double Cz, NA_kg;
    /* statics */
    double W_static;            /* static downward force on the beam tip, N              */
    double T_static;            /* static tension of the first segment (pivot), N        */
    double zt_s;                /* static pivot drop, m                                   */
    /* chain (11): node masses 1..N, pivot node m0, unstretched segment length */
    double *mnode, *Zs;         /* N: masses (kg) and static Z (m) of nodes 1..N         */
    int *noff;                  /* N: state offset of node i (the mass is node N)        */
    double *Wseg;               /* N: static tension of segment i                         */
    double m0, L0, kseg;
    double *segF, *segK, *segT; /* per segment: force on its upper node [2], dF/dd [4], T   */
    /* Jacobian: dense coupled block nr x nc + identity slots + chain links */
    int nr, nc, *row_state, *col_state, *dslot, nloc_rows;
    double *cA, *cAz, *cwL, *czt;
    int *cloc;
    int n_ident, *ident_slot;
    int n_links;
    chain_link *links;
    double *work;               /* ydot scratch (layout.n)                                */
    /* the linear model of the same case, for dwL and dQ_xxL */
    bp_model *lin;
    double *ylin, *rowlin;
    int lin_broken;
    double *lin_a0, *lin_ad0;   /* the initial swing in the linear model's modes (or NULL) */
    double zeta_lin;
    int comoving;
    double E_static;
    const char *cols[BASE_COLS + 4];
    char warning[400];          /* rigid cable at a base-velocity jump (bp_model.warning) */
} cpl_impl;

/* ------------------------------------------------------------------------------------ */

/* Pivot position/velocity (2), (5) from the modal states. */
static void pivot(const cpl_impl *C, const double *y, double f, double fd, double *wL,
                  double *wLd, double *zt, double *ztd)
{
    const double *yb = y + C->fb.off;
    double p = C->kappa * f, pd = C->kappa * fd;
    for (int j = 0; j < C->n; ++j) {
        p += C->modes->psi_tip[j] * yb[2 * j];
        pd += C->modes->psi_tip[j] * yb[2 * j + 1];
    }
    *wL = p;
    *wLd = pd;
    double z = 0.0, zd = 0.0;
    if (C->na) {
        const double *ya = y + C->ab.off;
        for (int k = 0; k < C->na; ++k) {
            z += C->phiA[k] * ya[2 * k];
            zd += C->phiA[k] * ya[2 * k + 1];
        }
    }
    *zt = z;
    *ztd = zd;
}

/* Force of a tension-only segment on its upper end, F = T d/l (10), and dF/dd (15). */
static void segment(const cpl_impl *C, double dx, double dz, double *F, double *K,
                    double *T_out)
{
    double l = hypot(dx, dz);
    double T = l > C->L0 ? C->kseg * (l - C->L0) : 0.0;
    *T_out = T;
    if (!(l > 0.0)) {
        F[0] = F[1] = 0.0;
        if (K) K[0] = K[1] = K[2] = K[3] = 0.0;
        return;
    }
    double nx = dx / l, nz = dz / l;
    F[0] = T * nx;
    F[1] = T * nz;
    if (K) {
        double a = T / l, kp = l > C->L0 ? C->kseg : 0.0;
        K[0] = a + (kp - a) * nx * nx;   /* xx */
        K[1] = (kp - a) * nx * nz;       /* xz */
        K[2] = K[1];                     /* zx */
        K[3] = a + (kp - a) * nz * nz;   /* zz */
    }
}

/* Evaluate the model at (t, y): the RHS into ydot (never NULL: the scratch for outputs) and
 * every shared quantity into e; with want_K the segment stiffnesses too. */
/* The rigid cable (paper level 1): theta, theta' at y[mo], y[mo + 1] with the tension
 * in closed form (8); fills the mass rows of ydot and e's tension, tip forces, angles and
 * mass position from e->A, e->Az and the pivot already in e. */
static void eval_rigid(const cpl_impl *C, int mo, const double *y, double *ydot, cpl_eval *e)
{
    const double mp = C->mp, g = C->g, lc = C->lc;
    double th = y[mo], om = y[mo + 1], s = sin(th), c = cos(th);
    double D = 1.0 + mp * (C->C * s * s + C->Cz * c * c);
    double T = mp * (g * c + lc * om * om - e->A * s - e->Az * c) / D;   /* (8) */
    e->s = s;
    e->c = c;
    e->D = D;
    e->T = T;
    e->Gx = T * s;
    e->Gz = T * c;
    e->wLdd = e->A + C->C * e->Gx;
    e->ztdd = e->Az + C->Cz * e->Gz;
    e->thdd = -(g * s + e->wLdd * c - e->ztdd * s) / lc;                /* (7) */
    ydot[mo] = om;
    ydot[mo + 1] = e->thdd;
    e->theta = th;
    e->theta_d = om;
    e->X = e->wL + lc * s;
    e->Z = e->zt + lc * c;
    e->Xd = e->wLd + lc * c * om;
    e->Zd = e->ztd - lc * s * om;
}

/* The spring or distributed cable: the N segments' forces (and, with want_K, their
 * stiffness) into C's scratch, the node rows of ydot (12), the pivot forces (13) and the
 * mass's position (and, with want_angle, its chord angle and rate: outputs only, an atan2
 * the RHS does not need) into e, from e->A, e->Az and the pivot already in e. */
static void eval_chain(cpl_impl *C, const double *y, double *ydot, int want_K, int want_angle,
                       cpl_eval *e)
{
    const double g = C->g;
    double px = e->wL, pz = e->zt;
    for (int i = 0; i < C->N; ++i) {
        int o = C->noff[i];
        double xi = y[o], zi = C->Zs[i] + y[o + 1];
        segment(C, xi - px, zi - pz, C->segF + 2 * i, want_K ? C->segK + 4 * i : NULL,
                C->segT + i);
        px = xi;
        pz = zi;
    }
    for (int i = 0; i < C->N; ++i) {                                   /* (12) */
        int o = C->noff[i];
        const double *Fi = C->segF + 2 * i;
        double Fn[2] = {0.0, 0.0};
        if (i + 1 < C->N) {
            Fn[0] = C->segF[2 * i + 2];
            Fn[1] = C->segF[2 * i + 3];
        }
        ydot[o] = y[o + 2];
        ydot[o + 1] = y[o + 3];
        ydot[o + 2] = (Fn[0] - Fi[0]) / C->mnode[i];
        ydot[o + 3] = g + (Fn[1] - Fi[1]) / C->mnode[i];
    }
    e->T = C->segT[0];
    e->Gx = (C->segF[0] - C->m0 * e->A) / (1.0 + C->C * C->m0);         /* (13) */
    e->Gz = (C->segF[1] + C->m0 * g - C->m0 * e->Az) / (1.0 + C->Cz * C->m0);
    int oN = C->noff[C->N - 1];
    e->X = y[oN];
    e->Z = C->Zs[C->N - 1] + y[oN + 1];
    e->Xd = y[oN + 2];
    e->Zd = y[oN + 3];
    if (!want_angle)
        return;
    double rx = e->X - e->wL, rz = e->Z - e->zt;
    double rxd = e->Xd - e->wLd, rzd = e->Zd - e->ztd, r2 = rx * rx + rz * rz;
    e->theta = atan2(rx, rz);
    e->theta_d = r2 > 0.0 ? (rxd * rz - rx * rzd) / r2 : 0.0;
}

/* The whole right-hand side at (t, y) into ydot, and everything the Jacobian and the
 * outputs share into e (zeroed first): the base, the beam and bar modes without the cable
 * loads, the pivot, the cable (rigid or chain), then the tip loads Gx, Gz on the modes.
 * want_K: the chain's segment stiffnesses (the Jacobian); want_angle: the chain's chord
 * angle and rate, e->theta and e->theta_d (the outputs; the rigid cable always has them). */
static void evaluate(bp_model *m, double t, const double *y, double *ydot, int want_K,
                     int want_angle, cpl_eval *e)
{
    cpl_impl *C = m->impl;
    memset(e, 0, sizeof *e);
    bp_base_eval(&C->base, t, &e->f, &e->fd, &e->fdd);
    /* beam modes without the tip load: R_j in ydot (3) */
    bp_modalblock_rhs(&C->fb, y, e->f, e->fd, ydot);
    pivot(C, y, e->f, e->fd, &e->wL, &e->wLd, &e->zt, &e->ztd);
    e->A = C->kappa * e->fdd;                                        /* (4) */
    for (int j = 0; j < C->n; ++j)
        e->A += C->modes->psi_tip[j] * ydot[C->fb.off + 2 * j + 1];
    if (C->na) {
        bp_modalblock_rhs(&C->ab, y, 0.0, 0.0, ydot);                /* (6) without Gz */
        for (int k = 0; k < C->na; ++k)
            e->Az += C->phiA[k] * ydot[C->ab.off + 2 * k + 1];
    }
    if (C->cable == BP_CABLE_RIGID)
        eval_rigid(C, m->layout.off[BP_BLK_MASS], y, ydot, e);
    else
        eval_chain(C, y, ydot, want_K, want_angle, e);
    for (int j = 0; j < C->n; ++j)
        ydot[C->fb.off + 2 * j + 1] += C->tip_over_N[j] * e->Gx;           /* (3) */
    for (int k = 0; k < C->na; ++k)
        ydot[C->ab.off + 2 * k + 1] += C->phiA_over_N[k] * e->Gz;          /* (6) */
}

static int cpl_rhs(double t, const double *y, double *ydot, void *user)
{
    cpl_eval e;
    evaluate(user, t, y, ydot, 0, 0, &e);
    return isfinite(e.Gx) && isfinite(e.Gz) ? 0 : 1;
}

/* Value of gradient q in coupled column k. */
static double grad_at(const cpl_impl *C, const cpl_grad *q, int k)
{
    double v = q->A * C->cA[k] + q->Az * C->cAz[k] + q->wL * C->cwL[k] + q->zt * C->czt[k];
    if (C->cloc[k] >= 0)
        v += q->l[C->cloc[k]];
    return v;
}

/* Analytic Jacobian (docs (15)). */
static int cpl_jac(double t, const double *y, double *slot, void *user)
{
    bp_model *m = user;
    cpl_impl *C = m->impl;
    for (int s = 0; s < m->pattern.nslots; ++s)
        slot[s] = 0.0;
    cpl_eval e;
    evaluate(m, t, y, C->work, 1, 0, &e);
    bp_modalblock_jac(&C->fb, slot);
    if (C->na)
        bp_modalblock_jac(&C->ab, slot);
    for (int s = 0; s < C->n_ident; ++s)
        slot[C->ident_slot[s]] = 1.0;
    cpl_grad gx = {0}, gz = {0}, loc[2];
    memset(loc, 0, sizeof loc);
    const double mp = C->mp, g = C->g, lc = C->lc;
    if (C->cable == BP_CABLE_RIGID) {
        double s = e.s, c = e.c, D = e.D, T = e.T, om = e.theta_d;
        /* dT/d(A, Az, theta, omega) from (8) */
        double TA = -mp * s / D, TAz = -mp * c / D, Tom = 2.0 * mp * lc * om / D;
        double Tth = (mp * (-g * s - e.A * c + e.Az * s) -
                      T * mp * 2.0 * s * c * (C->C - C->Cz)) / D;
        gx = (cpl_grad){.A = s * TA, .Az = s * TAz, .l = {s * Tth + T * c, s * Tom}};
        gz = (cpl_grad){.A = c * TA, .Az = c * TAz, .l = {c * Tth - T * s, c * Tom}};
        /* wL'' = A + C Gx, zt'' = Az + Cz Gz; theta'' of (7) */
        cpl_grad wdd = {.A = 1.0 + C->C * gx.A, .Az = C->C * gx.Az,
                        .l = {C->C * gx.l[0], C->C * gx.l[1]}};
        cpl_grad zdd = {.A = C->Cz * gz.A, .Az = 1.0 + C->Cz * gz.Az,
                        .l = {C->Cz * gz.l[0], C->Cz * gz.l[1]}};
        loc[0].A = -(c * wdd.A - s * zdd.A) / lc;
        loc[0].Az = -(c * wdd.Az - s * zdd.Az) / lc;
        loc[0].l[0] = -(g * c - e.wLdd * s - e.ztdd * c + c * wdd.l[0] - s * zdd.l[0]) / lc;
        loc[0].l[1] = -(c * wdd.l[1] - s * zdd.l[1]) / lc;
    } else {
        const double *K1 = C->segK, *K2 = C->N > 1 ? C->segK + 4 : NULL;
        double den = 1.0 + C->C * C->m0, denz = 1.0 + C->Cz * C->m0, m1 = C->mnode[0];
        gx = (cpl_grad){.A = -C->m0 / den, .wL = -K1[0] / den, .zt = -K1[1] / den,
                        .l = {K1[0] / den, K1[1] / den}};
        gz = (cpl_grad){.Az = -C->m0 / denz, .wL = -K1[2] / denz, .zt = -K1[3] / denz,
                        .l = {K1[2] / denz, K1[3] / denz}};
        for (int r = 0; r < 2; ++r) {
            double k2a = K2 ? K2[2 * r] : 0.0, k2b = K2 ? K2[2 * r + 1] : 0.0;
            loc[r] = (cpl_grad){.wL = K1[2 * r] / m1, .zt = K1[2 * r + 1] / m1,
                                .l = {-(K1[2 * r] + k2a) / m1, -(K1[2 * r + 1] + k2b) / m1}};
        }
    }
    /* the dense coupled block */
    for (int r = 0; r < C->nr; ++r) {
        cpl_grad q;
        double scale = 1.0;
        if (r < C->n) {
            q = gx;
            scale = C->tip_over_N[r];
        } else if (r < C->n + C->na) {
            q = gz;
            scale = C->phiA_over_N[r - C->n];
        } else {
            q = loc[r - C->n - C->na];
        }
        for (int k = 0; k < C->nc; ++k)
            slot[C->dslot[r * C->nc + k]] += scale * grad_at(C, &q, k);
    }
    /* chain links: d(accel of node i)/d(position of node j), (12) */
    for (int l = 0; l < C->n_links; ++l) {
        int i = C->links[l].i, j = C->links[l].j;
        double Kb[4] = {0, 0, 0, 0};
        if (j == i - 1) {
            memcpy(Kb, C->segK + 4 * i, sizeof Kb);                 /* +K_i */
        } else if (j == i + 1) {
            memcpy(Kb, C->segK + 4 * (i + 1), sizeof Kb);           /* +K_{i+1} */
        } else {
            for (int a = 0; a < 4; ++a)
                Kb[a] = -C->segK[4 * i + a] - (i + 1 < C->N ? C->segK[4 * (i + 1) + a] : 0.0);
        }
        for (int a = 0; a < 4; ++a)
            slot[C->links[l].slot + a] = Kb[a] / C->mnode[i];
    }
    return 0;
}

/* ------------------------------------------------------------------------------------ */

static void energy(const bp_model *m, double f, double fd, const double *y,
                   bp_coupled_energy *E)
{
    const cpl_impl *C = m->impl;
    memset(E, 0, sizeof *E);
    const bp_flexmodes *fm = C->modes;
    double wL, wLd, zt, ztd;
    pivot(C, y, f, fd, &wL, &wLd, &zt, &ztd);
    /* beam (14a): 1/2 mb lb f'^2 + f' sum N_bj a_j' + 1/2 sum N_jj (a_j'^2 + w_j^2 a_j^2) */
    double Eb = 0.5 * C->mb * C->lb * fd * fd;
    for (int j = 0; j < C->n; ++j) {
        double a, ad;
        bp_modalblock_rel(&C->fb, y, j, f, fd, &a, &ad);
        double w = fm->omega_rad_s[j];
        Eb += fd * fm->Nbj_kg[j] * ad + 0.5 * fm->Njj_kg[j] * (ad * ad + w * w * a * a);
    }
    E->beam_J = Eb;
    for (int k = 0; k < C->na; ++k) {
        double e = y[C->ab.off + 2 * k], ed = y[C->ab.off + 2 * k + 1], w = C->Om[k];
        E->axial_J += 0.5 * C->NA_kg * (ed * ed + w * w * e * e);
    }
    int mo = m->layout.off[BP_BLK_MASS];
    if (C->cable == BP_CABLE_RIGID) {
        double th = y[mo], om = y[mo + 1], s = sin(th), c = cos(th);
        double Xd = wLd + C->lc * c * om, Zd = ztd - C->lc * s * om;
        E->kinetic_J = 0.5 * C->mp * (Xd * Xd + Zd * Zd);
        E->gravity_J = -C->mp * C->g * (zt + C->lc * c);
    } else {
        E->kinetic_J = 0.5 * C->m0 * (wLd * wLd + ztd * ztd);
        E->gravity_J = -C->m0 * C->g * zt;
        double px = wL, pz = zt;
        for (int i = 0; i < C->N; ++i) {
            int o = C->noff[i];
            double xi = y[o], zi = C->Zs[i] + y[o + 1];
            E->kinetic_J += 0.5 * C->mnode[i] * (y[o + 2] * y[o + 2] + y[o + 3] * y[o + 3]);
            E->gravity_J -= C->mnode[i] * C->g * zi;
            double l = hypot(xi - px, zi - pz);
            if (l > C->L0)
                E->cable_J += 0.5 * C->kseg * (l - C->L0) * (l - C->L0);
            px = xi;
            pz = zi;
        }
    }
    E->total_J = E->beam_J + E->axial_J + E->kinetic_J + E->gravity_J + E->cable_J;
    E->above_static_J = E->total_J - C->E_static;
}

static int is_coupled(const bp_model *m)
{
    return m && m->name && !strcmp(m->name, "coupled") && m->impl;
}

int bp_coupled_energy_of(const bp_model *m, double t, const double *y, bp_coupled_energy *e)
{
    if (!is_coupled(m))
        return -1;
    const cpl_impl *C = m->impl;
    double f, fd;
    bp_base_eval(&C->base, t, &f, &fd, NULL);
    energy(m, f, fd, y, e);
    return 0;
}

int bp_coupled_mass_state(bp_model *m, double t, const double *y, double *X_m, double *Z_m,
                          double *Xd_m_s, double *Zd_m_s, double *T_pivot_N)
{
    if (!is_coupled(m))
        return -1;
    cpl_impl *C = m->impl;
    cpl_eval e;
    evaluate(m, t, y, C->work, 0, 1, &e);
    if (X_m) *X_m = e.X;
    if (Z_m) *Z_m = e.Z;
    if (Xd_m_s) *Xd_m_s = e.Xd;
    if (Zd_m_s) *Zd_m_s = e.Zd;
    if (T_pivot_N) *T_pivot_N = e.T;
    return 0;
}

/* Radii rho_i of the chain nodes of a straight cable turning rigidly at angle theta, rate
 * om about the pivot, each segment stretched for its quasi-static tension
 * T_i = sum_{k >= i} m_k (g cos theta + rho_k om^2) (gravity's radial part and the
 * centripetal force; negative: the segment is slack, shorter than L0).  A fixed point in
 * rho, started from om = 0 (where it is exact at once).  Returns 0, or 1 when there is no
 * such state (the centrifugal force outgrows the cable's stiffness). */
static int swing_radii(const cpl_impl *C, double c, double om, double *rho)
{
    double w2 = om * om;
    for (int it = 0; it < 5000; ++it) {
        double Tc = 0.0, r = 0.0, change = 0.0;
        for (int i = C->N - 1; i >= 0; --i) {      /* tensions from the current radii */
            if (it)
                Tc += C->mnode[i] * rho[i] * w2;
            C->segT[i] = C->Wseg[i] * c + Tc;
        }
        for (int i = 0; i < C->N; ++i) {
            r += C->L0 * (1.0 + C->segT[i] / C->EA);
            if (!(r > 0.0) || !isfinite(r))
                return 1;
            if (it)
                change = fmax(change, fabs(r - rho[i]));
            rho[i] = r;
        }
        if (w2 == 0.0 || (it && change <= 1e-15 * C->lc))
            return 0;
    }
    return 1;
}

int bp_coupled_set_swing(bp_model *m, double theta_rad, double theta_dot_rad_s)
{
    if (!is_coupled(m))
        return -1;
    cpl_impl *C = m->impl;
    double *y = m->y0;
    /* the base velocity the comoving start gives every node */
    double fd0 = 0.0;
    if (C->comoving)
        bp_base_eval(&C->base, 0.0, NULL, &fd0, NULL);
    double vx0 = fd0;
    int mo = m->layout.off[BP_BLK_MASS];
    if (C->cable == BP_CABLE_RIGID) {
        y[mo] = theta_rad;
        y[mo + 1] = theta_dot_rad_s;
        return 0;
    }
    double s = sin(theta_rad), c = cos(theta_rad);
    double *rho = C->segF;              /* scratch (N <= 2N values), recomputed by the RHS */
    if (swing_radii(C, c, theta_dot_rad_s, rho))
        return 1;
    for (int i = C->N - 1; i >= 0; --i) {
        int o = C->noff[i];
        double r = rho[i];
        y[o] = r * s;                                     /* x: absolute lateral      */
        y[o + 1] = C->zt_s + r * c - C->Zs[i];            /* z: from the static place */
        y[o + 2] = vx0 + r * theta_dot_rad_s * c;
        y[o + 3] = -r * theta_dot_rad_s * s;
    }
    return 0;
}

/* ------------------------------------------------------------------------------------ */

/* The linear reference of an initial swing: its modes' free, damped response to the
 * initial modal state lin_a0, lin_ad0, added to the base-driven closed form in ylin (the
 * model is linear, and b_j = a_j + N~_j f moves with a_j). */
static void add_free_swing(cpl_impl *C, double t)
{
    const bp_flexmodes *fm = C->lin->flex;
    double z = C->zeta_lin;
    for (int j = 0; j < fm->n; ++j) {
        double w = fm->omega_rad_s[j], wd = w * sqrt(1.0 - z * z), a0 = C->lin_a0[j],
               v0 = C->lin_ad0[j];
        double e = exp(-z * w * t), cs = cos(wd * t), sn = sin(wd * t);
        C->ylin[bp_q(&C->lin->layout, BP_BLK_FLEX, j)] += e * (a0 * cs + (v0 + z * w * a0) / wd * sn);
        C->ylin[bp_v(&C->lin->layout, BP_BLK_FLEX, j)] += e * (v0 * cs - (w * w * a0 + z * w * v0) / wd * sn);
    }
}

static int cpl_output(bp_model *m, double t, const double *y, double *row)
{
    cpl_impl *C = m->impl;
    cpl_eval e;
    evaluate(m, t, y, C->work, 0, 1, &e);
    const double mp = C->mp, g = C->g, lc = C->lc;
    double Q = -e.Gx + 0.0;                          /* (16); + 0.0: no "-0" in the CSV */
    row[0] = t;
    row[1] = e.f;
    row[2] = e.wL;
    row[3] = e.wL - e.f;
    row[4] = e.X;
    row[5] = e.X / lc;
    row[6] = e.wLd;
    row[7] = Q;
    row[8] = mp * lc * e.theta_d * e.theta_d;
    row[9] = e.T - C->T_static;
    row[10] = e.Gx - mp * g / lc * (e.X - e.wL);
    /* the linear model of the same case, by its closed form, at the same time */
    double wl = NAN, ql = NAN;
    if (C->lin) {
        if (!C->lin_broken && m->n_breaks && t >= m->breaks_s[0]) {
            C->lin->at_break(C->lin, 0, m->breaks_s[0], C->ylin);
            C->lin_broken = 1;
        }
        if (C->lin->exact_state && C->lin->exact_state(C->lin, t, C->ylin) == 0) {
            if (C->lin_a0)
                add_free_swing(C, t);
            C->lin->output(C->lin, t, C->ylin, C->rowlin);
            wl = C->rowlin[2];
            ql = C->rowlin[7];
        }
    }
    row[11] = e.wL - wl;
    row[12] = Q - ql;
    int k = BASE_COLS;
    if (C->na)
        row[k++] = e.Gz - C->W_static;
    row[k++] = e.theta;
    row[k++] = e.fd;
    row[k] = e.fdd;
    return 0;
}

static int cpl_shape(bp_model *m, double t, const double *y, int nx, const double *x_m,
                     double *w_m, double *yp_m)
{
    cpl_impl *C = m->impl;
    cpl_eval e;
    evaluate(m, t, y, C->work, 0, 1, &e);
    for (int i = 0; i < nx; ++i)
        w_m[i] = e.f;
    for (int j = 0; j < C->n; ++j) {
        double a;
        bp_modalblock_rel(&C->fb, y, j, e.f, 0.0, &a, NULL);
        for (int i = 0; i < nx; ++i)
            w_m[i] += a * bp_flexmodes_psi(C->modes, j, x_m[i], 0);
    }
    *yp_m = e.X;
    return 0;
}

/* The impulse (N s) the cable and the pivot node give the beam tip, (Jx, Jz), when the
 * base velocity jumps by dfd at state y: (8) and (13) integrated across f'' = dfd delta,
 * whose only impulsive input is A's kappa f'' (docs/coupled-model.md (18)). */
static void stop_impulse(const cpl_impl *C, int mo, const double *y, double dfd, double *Jx,
                         double *Jz)
{
    double dA = C->kappa * dfd;
    if (C->cable == BP_CABLE_RIGID) {
        double s = sin(y[mo]), c = cos(y[mo]);
        double D = 1.0 + C->mp * (C->C * s * s + C->Cz * c * c);
        double J = -C->mp * s * dA / D;                                   /* (8) */
        *Jx = J * s;
        *Jz = J * c;
    } else {
        *Jx = -C->m0 * dA / (1.0 + C->C * C->m0);                         /* (13) */
        *Jz = 0.0;
    }
}

/* The base stops at t_s: f' jumps by -f'(t_s-).  The generalised momenta of the truncated
 * system are conserved (docs/coupled-model.md (18)): b_j' and e_k' take the tip impulse,
 * the rod turns so that the mass keeps its velocity across the rod; positions (b, e, theta,
 * the nodes) are continuous. */
static int cpl_at_break(bp_model *m, int k, double t, double *y)
{
    (void)k;
    cpl_impl *C = m->impl;
    if (C->base.motion)            /* a record or a move: f' is continuous, no impulse */
        return 0;
    double fd;
    bp_base_eval(&C->base, t, NULL, &fd, NULL);
    C->base.amplitude_m = 0.0;
    int mo = m->layout.off[BP_BLK_MASS];
    double Jx, Jz;
    stop_impulse(C, mo, y, -fd, &Jx, &Jz);
    if (Jx == 0.0 && Jz == 0.0)    /* spring cable, or no jump: nothing changes */
        return 0;
    for (int j = 0; j < C->n; ++j)
        y[C->fb.off + 2 * j + 1] += C->tip_over_N[j] * Jx;               /* (3) */
    for (int q = 0; q < C->na; ++q)
        y[C->ab.off + 2 * q + 1] += C->phiA_over_N[q] * Jz;              /* (6) */
    if (C->cable == BP_CABLE_RIGID) {                                     /* (7) */
        double s = sin(y[mo]), c = cos(y[mo]);
        double dwLd = -C->kappa * fd + C->C * Jx, dztd = C->Cz * Jz;
        y[mo + 1] -= (c * dwLd - s * dztd) / C->lc;
    }
    return 0;
}

static void cpl_destroy(bp_model *m)
{
    cpl_impl *C = m->impl;
    if (!C)
        return;
    bp_flexmodes_free(C->modes);
    bp_model_free(C->lin);
    bp_modalblock_free(&C->fb);
    bp_modalblock_free(&C->ab);
    void *bufs[] = {C->nb, C->tip_over_N, C->Om, C->phiA, C->nbA, C->phiA_over_N, C->mnode,
                    C->Zs, C->noff, C->Wseg, C->segF, C->segK, C->segT, C->row_state,
                    C->col_state, C->dslot, C->cA, C->cAz, C->cwL, C->czt, C->cloc,
                    C->ident_slot, C->links, C->work, C->ylin, C->rowlin, C->lin_a0,
                    C->lin_ad0};
    for (size_t i = 0; i < sizeof bufs / sizeof bufs[0]; ++i)
        free(bufs[i]);
    free(C);
    m->impl = NULL;
}

/* The sizes of the dense coupled block and the Jacobian bookkeeping arrays; 0 or -1. */
static int pattern_alloc(cpl_impl *C)
{
    int rigid = C->cable == BP_CABLE_RIGID;
    C->nloc_rows = rigid ? 1 : 2;
    C->nr = C->n + C->na + C->nloc_rows;
    C->nc = 2 * C->n + 2 * C->na + 2;
    C->row_state = malloc((size_t)C->nr * sizeof(int));
    C->col_state = malloc((size_t)C->nc * sizeof(int));
    C->dslot = malloc((size_t)C->nr * (size_t)C->nc * sizeof(int));
    C->cA = calloc((size_t)C->nc, sizeof(double));
    C->cAz = calloc((size_t)C->nc, sizeof(double));
    C->cwL = calloc((size_t)C->nc, sizeof(double));
    C->czt = calloc((size_t)C->nc, sizeof(double));
    C->cloc = malloc((size_t)C->nc * sizeof(int));
    int nid_max = 2 * (C->N > 0 ? C->N : 1);
    C->ident_slot = malloc((size_t)nid_max * sizeof(int));
    int nl_max = C->N > 0 ? 3 * C->N : 1;
    C->links = malloc((size_t)nl_max * sizeof(chain_link));
    if (!C->row_state || !C->col_state || !C->dslot || !C->cA || !C->cAz || !C->cwL ||
        !C->czt || !C->cloc || !C->ident_slot || !C->links)
        return -1;
    return 0;
}

/* The dense block's rows (modal velocities, first cable node's accelerations) and columns
 * (modal states, first cable node) with each column's interface coefficients. */
static void dense_rows_cols(const bp_layout *L, cpl_impl *C)
{
    int mo = L->off[BP_BLK_MASS];
    int rigid = C->cable == BP_CABLE_RIGID;
    int r = 0;
    for (int j = 0; j < C->n; ++j)
        C->row_state[r++] = bp_v(L, BP_BLK_FLEX, j);
    for (int k = 0; k < C->na; ++k)
        C->row_state[r++] = bp_v(L, BP_BLK_AXIAL, k);
    if (rigid) {
        C->row_state[r++] = mo + 1;
    } else {
        C->row_state[r++] = C->noff[0] + 2;
        C->row_state[r++] = C->noff[0] + 3;
    }
    int k = 0;
    const bp_flexmodes *fm = C->modes;
    for (int j = 0; j < C->n; ++j) {
        double w = fm->omega_rad_s[j], psi = fm->psi_tip[j];
        C->col_state[k] = bp_q(L, BP_BLK_FLEX, j);
        C->cA[k] = -w * w * psi;
        C->cwL[k] = psi;
        C->cloc[k++] = -1;
        C->col_state[k] = bp_v(L, BP_BLK_FLEX, j);
        C->cA[k] = -2.0 * C->zeta * w * psi;
        C->cloc[k++] = -1;
    }
    for (int q = 0; q < C->na; ++q) {
        double w = C->Om[q], phi = C->phiA[q];
        C->col_state[k] = bp_q(L, BP_BLK_AXIAL, q);
        C->cAz[k] = -w * w * phi;
        C->czt[k] = phi;
        C->cloc[k++] = -1;
        C->col_state[k] = bp_v(L, BP_BLK_AXIAL, q);
        C->cAz[k] = -2.0 * C->zeta_a * w * phi;
        C->cloc[k++] = -1;
    }
    int first = rigid ? mo : C->noff[0];
    C->col_state[k] = first;          /* theta, or x of node 1 */
    C->cloc[k++] = 0;
    C->col_state[k] = first + 1;      /* theta', or z of node 1 */
    C->cloc[k++] = 1;
}

/* The identity rows (position' = velocity) and the chain's links, 2x2 blocks (accel rows
 * of node i) x (positions of node j); 0 or -1. */
static int chain_slots(bp_jacpattern *P, cpl_impl *C, int mo)
{
    int rigid = C->cable == BP_CABLE_RIGID;
    C->n_ident = 0;
    if (rigid) {
        if ((C->ident_slot[C->n_ident++] = bp_jacpattern_add(P, mo, mo + 1)) < 0)
            return -1;
    } else {
        for (int i = 0; i < C->N; ++i)
            for (int d = 0; d < 2; ++d)
                if ((C->ident_slot[C->n_ident++] =
                         bp_jacpattern_add(P, C->noff[i] + d, C->noff[i] + 2 + d)) < 0)
                    return -1;
    }
    C->n_links = 0;
    for (int i = 0; !rigid && i < C->N; ++i)
        for (int j = i - 1; j <= i + 1; ++j) {
            if (j < 0 || j >= C->N || (i == 0 && j == 0))
                continue;           /* node 1 on itself is in the dense block */
            chain_link *lk = &C->links[C->n_links++];
            lk->i = i;
            lk->j = j;
            lk->slot = -1;
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b) {
                    int s = bp_jacpattern_add(P, C->noff[i] + 2 + a, C->noff[j] + b);
                    if (s < 0)
                        return -1;
                    if (lk->slot < 0)
                        lk->slot = s;
                }
        }
    return 0;
}

/* Declare the Jacobian pattern (docs (15)): the modal blocks, the dense coupled block, the
 * identity rows and the chain links; 0 or -1. */
static int build_pattern(bp_model *m, cpl_impl *C)
{
    const bp_layout *L = &m->layout;
    if (pattern_alloc(C))
        return -1;
    dense_rows_cols(L, C);
    if (bp_jacpattern_init(&m->pattern, L->n) || bp_modalblock_pattern(&C->fb, &m->pattern))
        return -1;
    if (C->na && bp_modalblock_pattern(&C->ab, &m->pattern))
        return -1;
    for (int r = 0; r < C->nr; ++r)
        for (int k = 0; k < C->nc; ++k)
            if ((C->dslot[r * C->nc + k] =
                     bp_jacpattern_add(&m->pattern, C->row_state[r], C->col_state[k])) < 0)
                return -1;
    if (chain_slots(&m->pattern, C, L->off[BP_BLK_MASS]))
        return -1;
    return bp_jacpattern_finalize(&m->pattern);
}

/* The rigid link passes the tip acceleration, which holds every beam mode, straight into
 * the tension: after a jump of the base velocity the cable force peaks grow with the mode
 * count (docs/coupled-model.md (18)).  A jump below 1e-6 of the base's velocity scale
 * a_b omega_b counts as a smooth stop. */
static void rigid_stop_warning(bp_model *m, cpl_impl *C, double ts)
{
    double fd;
    bp_base_eval(&C->base, ts, NULL, &fd, NULL);
    if (!(fabs(fd) > 1e-6 * C->base.amplitude_m * C->base.omega_b_rad_s))
        return;
    snprintf(C->warning, sizeof C->warning,
             "the base velocity jumps by %.4g m/s at its stop (base.duration_s = %g s): with "
             "cable.model = rigid the force peaks after it (dTc_pivot_N, Q_N, dQ_N, "
             "dQ_xxL_N%s) depend on model.flex_modes (%d here) and do not converge; "
             "cable.model = spring or a stop without a velocity jump gives converged forces "
             "(docs/coupled-model.md)", -fd, ts, C->na ? ", Tb_tip_N" : "", C->n);
    m->warning = C->warning;
}

static int fail(bp_model *m, int rc)
{
    bp_model_free(m);
    return rc;
}

/* The case's preconditions for this model; 0, or 2 with the message in err. */
static int check_case(const bp_case *c, char *err, size_t errlen)
{
    if (!c->enabled) {
        snprintf(err, errlen, "model.type = coupled needs the pendulum (pendulum.enabled = "
                 "true)");
        return BP_ERR_INPUT;
    }
    if (!(c->mass_kg > 0) || !(c->cable_length_m > 0) || !(c->g_m_s2 > 0)) {
        snprintf(err, errlen, "model.type = coupled needs pendulum.mass_kg > 0, "
                 "pendulum.length_m > 0 and pendulum.g_m_s2 > 0");
        return BP_ERR_INPUT;
    }
    if (c->cable_model != BP_CABLE_RIGID && !(c->EA_N > 0 && isfinite(c->EA_N))) {
        snprintf(err, errlen, "cable.model = spring/distributed needs cable.EA_N > 0");
        return BP_ERR_INPUT;
    }
    if (c->cable_model == BP_CABLE_DISTRIBUTED &&
        !(c->cable_density_kg_m3 > 0 && c->area_m2 > 0 && c->segments >= 1)) {
        snprintf(err, errlen, "cable.model = distributed needs cable.density_kg_m3 > 0, "
                 "cable.area_m2 > 0 and cable.segments >= 1");
        return BP_ERR_INPUT;
    }
    return 0;
}

/* Copy the case's scalars into C (no allocation). */
static void copy_params(cpl_impl *C, const bp_case *c)
{
    C->cable = c->cable_model;
    C->n = c->flex_modes;
    C->na = c->axial_on ? c->axial_modes : 0;
    C->mp = c->mass_kg;
    C->lc = c->cable_length_m;
    C->g = c->g_m_s2;
    C->EA = c->EA_N;
    C->zeta = c->damping_ratio;
    C->zeta_a = c->axial_damping_ratio;
    C->mb = c->mass_per_length_kg_m;
    C->lb = c->length_m;
}

/* Lone-cantilever modes, the base, N~_j, psi_j(lb)/N_jj, kappa (2) and C (4);
 * 0, 2 (message in err) or -1. */
static int beam_eigenset(bp_model *m, cpl_impl *C, const bp_case *c, bp_modecache *cache,
                         char *err, size_t errlen)
{
    /* lone-cantilever modes (pendulum = 0); with gravity they carry the static tension,
     * the pendulum's weight included (docs/gravity.md §5) */
    bp_flex_params fp;
    bp_case_flex_params(c, 0, 1, &fp);
    if (bp_modecache_flex(cache, &fp, C->n, &C->modes)) {
        snprintf(err, errlen, "could not compute %d cantilever modes for this case", C->n);
        return BP_ERR_INPUT;
    }
    m->flex = C->modes;
    m->block_omega_rad_s[BP_BLK_FLEX] = C->modes->omega_rad_s;
    int brc = bp_base_from_case(c, &C->base, &m->motion, err, errlen);
    if (brc)
        return brc;
    C->nb = calloc((size_t)C->n, sizeof(double));
    C->tip_over_N = calloc((size_t)C->n, sizeof(double));
    if (!C->nb || !C->tip_over_N)
        return -1;
    C->kappa = 1.0;
    C->C = 0.0;
    for (int j = 0; j < C->n; ++j) {
        double psi = C->modes->psi_tip[j], Njj = C->modes->Njj_kg[j];
        C->nb[j] = C->modes->Nbj_kg[j] / Njj;
        C->tip_over_N[j] = psi / Njj;
        C->kappa -= C->nb[j] * psi;                                      /* (2) */
        C->C += psi * psi / Njj;                                         /* (4) */
    }
    return 0;
}

/* The clamped-free bar's modes (6) when C->na > 0; 0, 2 (message in err) or -1. */
static int axial_eigenset(bp_model *m, cpl_impl *C, const bp_case *c, char *err,
                          size_t errlen)
{
    /* clamped-free bar (6): psi_k = sin(beta_k x), beta_k lb = (k - 1/2) pi */
    if (!C->na)
        return 0;
    if (!(c->axial_E_Pa > 0) || !(c->axial_density_kg_m3 > 0)) {
        snprintf(err, errlen, "model.axial needs axial.E_Pa > 0 and axial.density_kg_m3 > 0");
        return BP_ERR_INPUT;
    }
    C->Om = calloc((size_t)C->na, sizeof(double));
    C->phiA = calloc((size_t)C->na, sizeof(double));
    C->nbA = calloc((size_t)C->na, sizeof(double));
    C->phiA_over_N = calloc((size_t)C->na, sizeof(double));
    if (!C->Om || !C->phiA || !C->nbA || !C->phiA_over_N)
        return -1;
    double cb = sqrt(c->axial_E_Pa / c->axial_density_kg_m3);
    C->NA_kg = 0.5 * C->mb * C->lb;
    C->Cz = 0.0;
    for (int k = 0; k < C->na; ++k) {
        C->Om[k] = (k + 0.5) * M_PI * cb / C->lb;
        C->phiA[k] = (k % 2) ? -1.0 : 1.0;
        C->phiA_over_N[k] = C->phiA[k] / C->NA_kg;
        C->nbA[k] = C->phiA[k] / (C->NA_kg * C->Om[k] * C->Om[k]);  /* static, m/N */
        C->Cz += C->phiA[k] * C->phiA[k] / C->NA_kg;
    }
    m->block_omega_rad_s[BP_BLK_AXIAL] = C->Om;
    return 0;
}

/* Cable statics (9), (11): node masses, segment tensions, L0, kseg, the static tip load
 * and pivot drop; 0 or -1. */
static int cable_statics(cpl_impl *C, const bp_case *c)
{
    if (C->cable == BP_CABLE_RIGID) {
        C->N = 0;
        C->W_static = C->T_static = C->mp * C->g;
    } else {
        C->N = C->cable == BP_CABLE_SPRING ? 1 : c->segments;
        double mc = C->cable == BP_CABLE_SPRING ? 0.0
                                                : c->cable_density_kg_m3 * c->area_m2 * C->lc;
        int N = C->N;
        C->mnode = calloc((size_t)N, sizeof(double));
        C->Zs = calloc((size_t)N, sizeof(double));
        C->noff = calloc((size_t)N, sizeof(int));
        C->Wseg = calloc((size_t)N, sizeof(double));
        C->segF = calloc((size_t)2 * N, sizeof(double));
        C->segK = calloc((size_t)4 * N, sizeof(double));
        C->segT = calloc((size_t)N, sizeof(double));
        if (!C->mnode || !C->Zs || !C->noff || !C->Wseg || !C->segF || !C->segK || !C->segT)
            return -1;
        C->m0 = mc / (2.0 * N);                       /* trapezoidal lumping           */
        for (int i = 0; i < N; ++i)
            C->mnode[i] = mc / N;
        C->mnode[N - 1] = mc / (2.0 * N) + C->mp;
        double W = 0.0, sum = 0.0;
        for (int i = N - 1; i >= 0; --i) {
            W += C->mnode[i] * C->g;                  /* segment i carries nodes i..N  */
            C->Wseg[i] = W;
        }
        for (int i = 0; i < N; ++i)
            sum += 1.0 + C->Wseg[i] / C->EA;
        C->L0 = C->lc / sum;                          /* static chain length = lc      */
        C->kseg = C->EA / C->L0;
        C->T_static = C->Wseg[0];
        C->W_static = C->Wseg[0] + C->m0 * C->g;      /* = (mp + mc) g                 */
    }
    C->zt_s = 0.0;
    for (int k = 0; k < C->na; ++k)
        C->zt_s += C->phiA[k] * C->nbA[k] * C->W_static;
    return 0;
}

/* The state layout, node offsets and static Z, the modal blocks, y0 at static
 * equilibrium and its energy E_static; 0 or -1. */
static int layout_and_statics(bp_model *m, cpl_impl *C)
{
    /* layout (layout.h): FLEX, AXIAL, MASS, CHAIN */
    int mass_states = C->cable == BP_CABLE_RIGID ? 2 : 4;
    int chain_states = C->N > 1 ? 4 * (C->N - 1) : 0;
    if (bp_layout_init(&m->layout, C->n, 0, C->na, mass_states, chain_states))
        return -1;
    for (int i = 0; i < C->N; ++i) {
        C->noff[i] = i == C->N - 1 ? m->layout.off[BP_BLK_MASS]
                                   : m->layout.off[BP_BLK_CHAIN] + 4 * i;
        double z = C->zt_s;
        for (int s = 0; s <= i; ++s)
            z += C->L0 * (1.0 + C->Wseg[s] / C->EA);
        C->Zs[i] = z;
    }
    if (bp_modalblock_init(&C->fb, &m->layout, BP_BLK_FLEX, C->modes->omega_rad_s, C->nb,
                           C->zeta) ||
        (C->na && bp_modalblock_init(&C->ab, &m->layout, BP_BLK_AXIAL, C->Om, C->nbA,
                                     C->zeta_a)))
        return -1;
    m->y0 = calloc((size_t)m->layout.n, sizeof(double));
    C->work = calloc((size_t)m->layout.n, sizeof(double));
    if (!m->y0 || !C->work)
        return -1;
    /* static equilibrium at rest, then its energy */
    for (int k = 0; k < C->na; ++k)
        m->y0[bp_q(&m->layout, BP_BLK_AXIAL, k)] = C->nbA[k] * C->W_static;
    bp_coupled_energy E;
    energy(m, 0.0, 0.0, m->y0, &E);
    C->E_static = E.total_J;
    return 0;
}

/* The initial state (comoving or rest, then the initial swing); *dX0, *dXd0 = what the
 * swing changes in the mass's lateral position and velocity; 0 or 2 (message in err). */
static int initial_state(bp_model *m, cpl_impl *C, const bp_case *c, double *dX0,
                         double *dXd0, char *err, size_t errlen)
{
    /* initial state: comoving (everything moves rigidly with the base) or rest */
    double f0, fd0;
    bp_base_eval(&C->base, 0.0, &f0, &fd0, NULL);
    C->comoving = c->initial_state == BP_INIT_COMOVING;
    if (C->comoving) {
        for (int j = 0; j < C->n; ++j) {
            m->y0[bp_q(&m->layout, BP_BLK_FLEX, j)] = C->nb[j] * f0;
            m->y0[bp_v(&m->layout, BP_BLK_FLEX, j)] = C->nb[j] * fd0;
        }
        for (int i = 0; i < C->N; ++i) {
            m->y0[C->noff[i]] = f0;
            m->y0[C->noff[i] + 2] = fd0;
        }
    }
    /* initial swing (model.initial_angle_rad, initial_rate_rad_s): bp_coupled_set_swing */
    *dX0 = *dXd0 = 0.0;
    if (c->initial_angle_rad == 0.0 && c->initial_rate_rad_s == 0.0)
        return 0;
    cpl_eval e0, e1;
    evaluate(m, 0.0, m->y0, C->work, 0, 1, &e0);
    if (bp_coupled_set_swing(m, c->initial_angle_rad, c->initial_rate_rad_s)) {
        snprintf(err, errlen, "model.initial_angle_rad = %g, model.initial_rate_rad_s = "
                 "%g: the %s cable has no quasi-static stretched state there (its "
                 "stiffness cable.EA_N cannot hold the centrifugal force, or the static "
                 "stretch exceeds 100 %%)", c->initial_angle_rad, c->initial_rate_rad_s,
                 C->cable == BP_CABLE_SPRING ? "spring" : "distributed");
        return BP_ERR_INPUT;
    }
    evaluate(m, 0.0, m->y0, C->work, 0, 1, &e1);
    *dX0 = e1.X - e0.X;
    *dXd0 = e1.Xd - e0.Xd;
    return 0;
}

/* The linear model of the same case (dwL, dQ_xxL) and, with a swing, its initial modal
 * state; 0, 2 or -1 (message in err). */
static int linear_reference(cpl_impl *C, const bp_case *c, int swing, double dX0,
                            double dXd0, char *err, size_t errlen)
{
    bp_case cl = *c;
    cl.type = BP_MODEL_LINEAR;
    /* the reference's swing is this model's exact dX0, dXd0 (add_free_swing), not the
     * linear model's own reading of the keys */
    cl.initial_angle_rad = cl.initial_rate_rad_s = 0.0;
    char lerr[256];
    bp_model_ctx lctx = {.c = &cl, .cache = NULL, .err = lerr, .errlen = sizeof lerr};
    int rc = bp_model_linear.create(&lctx, &C->lin);
    if (rc) {
        snprintf(err, errlen, "linear reference model: %s", rc == 2 ? lerr : "no memory");
        return rc;
    }
    C->ylin = calloc((size_t)C->lin->layout.n, sizeof(double));
    C->rowlin = calloc((size_t)C->lin->ncols, sizeof(double));
    if (!C->ylin || !C->rowlin)
        return -1;
    /* the initial swing for the linear reference: the mass displaced by dX0 (moving at
     * dXd0) relative to the undeformed beam, projected on the beam-pendulum modes with
     * their mass orthogonality, a_j(0) = mp Y_j dX0 / N_jj */
    const bp_flexmodes *lf = C->lin->flex;
    if (swing && lf && lf->Y_m) {
        C->lin_a0 = calloc((size_t)lf->n, sizeof(double));
        C->lin_ad0 = calloc((size_t)lf->n, sizeof(double));
        if (!C->lin_a0 || !C->lin_ad0)
            return -1;
        bp_flexmodes_swing_state(lf, C->mp, dX0, dXd0, C->lin_a0, C->lin_ad0);
        C->zeta_lin = c->damping_ratio;
    }
    return 0;
}

/* The output columns and the model's callbacks (no allocation). */
static void set_outputs(bp_model *m, cpl_impl *C)
{
    int nc = 0;
    for (; nc < BASE_COLS; ++nc)
        C->cols[nc] = base_cols[nc];
    if (C->na)
        C->cols[nc++] = "Tb_tip_N";
    C->cols[nc++] = "theta_rad";
    C->cols[nc++] = "base_vel_m_s";
    C->cols[nc++] = "base_acc_m_s2";
    m->ncols = nc;
    m->cols = C->cols;
    m->output = cpl_output;
    m->shape = cpl_shape;
    m->at_break = cpl_at_break;
    m->exact_state = NULL;
}

/* With a sweep worker's mode cache (modecache.h): the cantilever set is a shared
 * reference, dropped by the model's usual free call. */
static int coupled_create(const bp_model_ctx *ctx, bp_model **out)
{
    const bp_case *c = ctx->c;
    char *err = ctx->err;
    size_t errlen = ctx->errlen;
    *out = NULL;
    int rc = check_case(c, err, errlen);
    if (rc)
        return rc;
    bp_model *m = calloc(1, sizeof *m);
    cpl_impl *C = calloc(1, sizeof *C);
    if (!m || !C) {
        free(m);
        free(C);
        return -1;
    }
    m->impl = C;
    m->name = "coupled";
    m->destroy = cpl_destroy;
    copy_params(C, c);
    double dX0, dXd0;
    if ((rc = beam_eigenset(m, C, c, ctx->cache, err, errlen)) ||
        (rc = axial_eigenset(m, C, c, err, errlen)) || (rc = cable_statics(C, c)) ||
        (rc = layout_and_statics(m, C)) ||
        (rc = initial_state(m, C, c, &dX0, &dXd0, err, errlen)))
        return fail(m, rc);
    if (build_pattern(m, C))
        return fail(m, -1);
    m->ode = (bp_ode){.n = m->layout.n, .rhs = cpl_rhs, .jac = cpl_jac,
                      .pattern = &m->pattern, .user = m};
    int swing = c->initial_angle_rad != 0.0 || c->initial_rate_rad_s != 0.0;
    if ((rc = linear_reference(C, c, swing, dX0, dXd0, err, errlen)))
        return fail(m, rc);
    set_outputs(m, C);
    if (bp_base_breaks(c, m->motion, &m->breaks_s, &m->n_breaks))
        return fail(m, -1);
    if (!m->motion && C->cable == BP_CABLE_RIGID && c->duration_s < c->t_end_s)
        rigid_stop_warning(m, C, c->duration_s);
    *out = m;
    return 0;
}

const bp_model_desc bp_model_coupled = {BP_MODEL_COUPLED, "coupled", coupled_create};
