/* flexmodes.h - the beam-pendulum flexural eigenset (docs/models.md §2, paper Eqs. 1-7):
 * frequencies from the closed-form frequency function, bracketed by interlacing with the
 * cantilever roots so that no root is missed or duplicated; mode shapes in a cancellation-
 * free form; generalised masses N_jj and base projections N_bj; the 4x4 form of Eq. (5)
 * solved with LAPACKE as an independent check. */
#ifndef BPSIM_FLEXMODES_H
#define BPSIM_FLEXMODES_H

/* The beam's own weight (docs/gravity.md): none is the paper's weightless beam (the closed
 * form below); hanging / standing put the beam in tension / compression
 * T(x) = +-(mp g + mb g (lb - x)) and use the numerical eigensolver (gravmodes.h). */
typedef enum { BP_GRAVITY_NONE = 0, BP_GRAVITY_HANGING, BP_GRAVITY_STANDING } bp_gravity;

/* Physical description of the beam and its pendulum.  With `pendulum = 0` the lone
 * cantilever is described (mp and lc ignored, omega_o still used to scale w_tilde). */
typedef struct {
    double EI_Nm2, length_m, mass_per_length_kg_m;
    double mass_kg, cable_length_m, g_m_s2;
    int pendulum;
    int gravity;            /* bp_gravity; 0 (none) when left out of an initialiser */
    int tip_weight;         /* with pendulum = 0 and gravity: the lone beam still carries
                               the pendulum's weight mp g at its tip (the coupled model's
                               beam modes, docs/gravity.md §5); 0 otherwise            */
} bp_flex_params;

/* The eigenset.  Shapes psi_j(x) = s_j [C(bx) - sigma_j S(bx)] with C = cosh - cos,
 * S = sinh - sin, b = kappa_j/lb, scaled by s_j > 0 so that max|psi_j| on [0, lb] = 1
 * (hence psi_j''(0) > 0). */
typedef struct {
    int n;
    bp_flex_params p;
    double omega_o_rad_s, kappa_o, mu_r;
    double *w_tilde;        /* omega_j / omega_o                                  */
    double *omega_rad_s;    /* omega_j                                            */
    double *kappa;          /* beta_j lb = kappa_o sqrt(w_tilde_j)                */
    double *sigma;          /* (cosh k + cos k)/(sinh k + sin k)                  */
    double *one_m_sigma;    /* 1 - sigma, computed without cancellation           */
    double *scale;          /* s_j                                                */
    double *psi_tip;        /* psi_j(lb)                                          */
    double *Y_m;            /* pendulum-mass amplitude yp per unit modal coord    */
    double *Njj_kg;         /* mb int psi^2 + mp Y^2 (Eq. 7)                       */
    double *Nbj_kg;         /* mb int psi + mp Y   (docs/models.md §3, corrected)      */
    double *Nbj_paper_kg;   /* mb int psi          (Eq. 16 as printed)            */
    double gamma;           /* self-weight parameter mb g lb^3 / EI, -            */
    double tip_load;        /* tip-load parameter mp g lb^2 / EI (0 lone), -       */
    int nleg;               /* numerical sets (gravmodes.h): Legendre terms per    */
    double *leg;            /* series, leg[(4 j + k) nleg + i]: d^k psi_j / dx^k   */
    int refs;               /* references: 1 when created, + bp_flexmodes_ref;
                               bp_flexmodes_free drops one (modecache.h)          */
} bp_flexmodes;

/* Frequency function of docs/models.md §2 divided by cosh k:
 * g(w) = (1 - w^2)(1/cosh k + cos k) + (k/mu_r)(cos k tanh k - sin k), k = kappa_o sqrt(w).
 * `mu_r = INFINITY` (or pendulum absent) gives the cantilever function 1/cosh k + cos k. */
double bp_flex_freq_fn(double w_tilde, double kappa_o, double mu_r);

/* n-th root (n >= 1) of 1 + cos k cosh k = 0 (the lone cantilever), to machine precision. */
double bp_cantilever_root(int n);

/* The first n roots w_tilde of bp_flex_freq_fn, ascending.  Root j is bracketed in
 * (c_{j-1}, c_j), c_0 = 0, c_j = (cantilever root j / kappa_o)^2 (interlacing of a
 * rank-one spring attachment).  Returns 0, or -1 on bad arguments. */
int bp_flex_roots(double kappa_o, double mu_r, int n, double *w_tilde);

/* Create the eigenset of the first n modes.  Returns 0, or -1 (bad arguments / no memory). */
int bp_flexmodes_create(const bp_flex_params *p, int n, bp_flexmodes **out);
/* Create dispatches on p->gravity: none is the closed form of this file, hanging and
 * standing the numerical eigensolver of gravmodes.h (same fields, same shape accessor).
 * Same for the nondimensional problem: lb = 1 m, mb = 1 kg/m, omega_o = 1 rad/s and
 * mp = 1/mu_r kg, so N_jj and N_bj come out in units of mb lb. */
int bp_flexmodes_create_nd(double kappa_o, double mu_r, int n, bp_flexmodes **out);
/* The physical parameters bp_flexmodes_create_nd uses.  Returns 0, or -1 on bad arguments. */
int bp_flex_params_nd(double kappa_o, double mu_r, bp_flex_params *p);
/* The nondimensional parameters with gravity: lc = lc_over_lb lb (then g = lc, so that
 * omega_o = 1 and gamma = kappa_o^4 lc/lb).  lc_over_lb = 1 with BP_GRAVITY_NONE is
 * bp_flex_params_nd.  Returns 0, or -1 on bad arguments. */
int bp_flex_params_nd_gravity(double kappa_o, double mu_r, double lc_over_lb, int gravity,
                              bp_flex_params *p);
/* Drop one reference; the eigenset is freed with its last one (a set from bp_modecache
 * is shared by the cache and every model built from it). */
void bp_flexmodes_free(bp_flexmodes *m);
/* An empty set of n modes (every array zeroed, refs = 1), for the eigensolvers; NULL on
 * no memory or n < 1. */
bp_flexmodes *bp_flexmodes_alloc(int n);
/* Take another reference to m (returns m). */
bp_flexmodes *bp_flexmodes_ref(bp_flexmodes *m);

/* d^k psi_j / dx^k at x (m), k = 0..3, j = 0..n-1 (units 1/m^k). */
double bp_flexmodes_psi(const bp_flexmodes *m, int j, double x_m, int k);

/* An initial swing in the modes: the pendulum mass (mass_kg) displaced by dX_m and moving
 * at dXd_m_s relative to the undeformed, resting beam, projected with the modes' mass
 * orthogonality (Eq. 7): a_j(0) = mp Y_j dX / N_jj, a_j'(0) = mp Y_j dXd / N_jj.  a0 and
 * ad0 have m->n entries.  Returns 0, or -1 when the set has no pendulum. */
int bp_flexmodes_swing_state(const bp_flexmodes *m, double mass_kg, double dX_m,
                             double dXd_m_s, double *a0, double *ad0);

/* 4x4 form of Eq. (5) in the real basis {cos bx, sin bx, cosh bx, sinh bx}, columns 3-4
 * scaled by 1/cosh k: determinant (LAPACKE_dgetrf) and unit null vector (LAPACKE_dgesvd,
 * coefficients of that basis).  Returns 0 or the LAPACK info. */
int bp_flex_det4(double w_tilde, double kappa_o, double mu_r, double *det,
                 double null_vec[4]);

#endif
