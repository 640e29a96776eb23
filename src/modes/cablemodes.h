/* cablemodes.h - extensional (axial) modes of the elastic pendulum cable, fixed at the pivot
 * r = 0 and carrying the pendulum mass mp at r = lc (paper Sec. 3.1, docs/models.md §4): modal
 * frequencies, shapes, generalised masses and the static-load projections N_cbj that the
 * displacement-form modal equations (docs/models.md §4) need.  Pure modal math, no integration. */
#ifndef BPSIM_CABLEMODES_H
#define BPSIM_CABLEMODES_H

/* Physical description of the cable and its tip mass (all SI). */
typedef struct {
    double EA_N;           /* EcAc, axial stiffness                          (N)      */
    double density_kg_m3;  /* rho_c                                          (kg/m^3) */
    double area_m2;        /* Ac                                             (m^2)    */
    double length_m;       /* lc                                             (m)      */
    double mass_kg;        /* mp at r = lc; 0 gives the fixed-free string    (kg)     */
    int paper_projection;  /* 1: Nbj_s2 = Eq. (26) as printed (no mp term)            */
} bp_cable_params;

/* The first n cable modes, j = 0..n-1 (mode number j+1).  Shapes are exactly the paper's
 * psi_cj(r) = sin(k_j r) (Eq. 25), NOT rescaled (so max|psi_c1| = sin(k_1 lc) < 1 when
 * k_1 lc < pi/2).  Arrays have n entries. */
typedef struct {
    int n;
    bp_cable_params p;
    double wave_speed_m_s;   /* c = sqrt(Ec/rho_c) = sqrt(EcAc/(rho_c Ac))            */
    double mass_ratio;       /* gamma = rho_c Ac lc / mp (cable mass / tip mass);
                                INFINITY when mp = 0                                  */
    double *k_lc;            /* k_j lc, root of (k lc) tan(k lc) = gamma on the branch
                                ((j-1) pi, (j-1/2) pi)                              (-) */
    double *k_rad_m;         /* k_j                                              (1/m) */
    double *omega_rad_s;     /* omega_cj = k_j c                               (rad/s) */
    double *sin_klc;         /* psi_cj(lc) = sin(k_j lc), computed without the loss of
                                accuracy of sin() of a large argument               (-) */
    double *cos_klc;         /* cos(k_j lc), same care                              (-) */
    double *dpsi_tip_1_m;    /* psi_cj'(lc) = k_j cos(k_j lc)                    (1/m) */
    double *Njj_kg;          /* rho_c Ac int psi^2 + mp psi(lc)^2 (Eq. 26)          (kg) */
    double *Nbj_corrected_s2;/* rho_c Ac int u_cs psi + mp u_cs(lc) psi(lc), u_cs = r/EcAc
                                (docs/models.md §4); equals psi(lc)/omega^2     (kg m/N = s^2) */
    double *Nbj_paper_s2;    /* rho_c Ac int u_cs psi (Eq. 26 as printed)          (s^2) */
    double *Nbj_s2;          /* the one selected by p.paper_projection             (s^2) */
    double *Nbj_over_Njj_m_N;/* N~_cbj = Nbj_s2 / Njj_kg                           (m/N) */
    int refs;                /* references: 1 when created, + bp_cablemodes_ref;
                                bp_cablemodes_free drops one (modecache.h)            */
} bp_cablemodes;

/* Pole-free dispersion function f(x) = x sin x - gamma cos x of x = k lc; its positive
 * zeros are the roots of x tan x = gamma.  gamma = INFINITY returns -cos x (f/gamma in the
 * limit).  Returns 0, or -1 on bad arguments (gamma <= 0 or NaN, x NaN). */
int bp_cable_freq_fn(double mass_ratio, double k_lc, double *f);

/* The j-th (j >= 1) root x = k lc of x tan x = gamma, the only one in ((j-1) pi, (j-1/2) pi),
 * with sin x and cos x (accurate to a few ulp even when x ~ 1e5 or when x is within 1e-10 of
 * a branch end).  Any of the output pointers may be NULL.  Returns 0, -1 on bad arguments,
 * -2 if the iteration failed to converge (does not happen for gamma in [1e-300, 1e300]). */
int bp_cable_root(double mass_ratio, int j, double *k_lc, double *sin_klc, double *cos_klc);

/* Create the first n modes.  Returns 0, -1 on bad arguments (non-positive EA, density, area,
 * length, negative mass, n < 1, non-finite values), -2 on root-finding failure, -3 out of
 * memory. */
int bp_cablemodes_create(const bp_cable_params *p, int n, bp_cablemodes **out);
/* Drop one reference; freed with the last one (sets from bp_modecache are shared). */
void bp_cablemodes_free(bp_cablemodes *m);
/* Take another reference to m (returns m). */
bp_cablemodes *bp_cablemodes_ref(bp_cablemodes *m);

/* d^deriv psi_cj / dr^deriv at r (0 <= r <= lc), deriv = 0, 1, 2 (units 1/m^deriv);
 * j = 0..n-1.  At r = lc the stored accurate sin/cos of k lc are used.  Returns 0 or -1. */
int bp_cablemodes_psi(const bp_cablemodes *m, int j, double r_m, int deriv, double *value);

/* Static solution of Eq. (24) for a unit tip force: u_cs(r) = r/EcAc (m/N).  Returns 0 or -1. */
int bp_cablemodes_static(const bp_cablemodes *m, double r_m, double *u_m_N);

#endif
