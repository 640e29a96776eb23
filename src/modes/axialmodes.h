/* axialmodes.h - coupled extensional modes of the clamped beam (a bar on 0 <= x <= lb) and the
 * elastic cable hung from its tip (0 <= r <= lc) carrying the pendulum mass mp at r = lc
 * (paper Sec. 3.2, docs/models.md §5): frequencies found with a Wittrick-Williams eigenvalue count
 * (no root can be missed), shapes, generalised masses and static-load projections N_ebj. */
#ifndef BPSIM_AXIALMODES_H
#define BPSIM_AXIALMODES_H

/* Physical description (SI).  The bar area is Ab = mb / rho_b (docs/models.md §1). */
typedef struct {
    double bar_E_Pa;                   /* Eb                    (axial.E_Pa)              */
    double bar_density_kg_m3;          /* rho_b                 (axial.density_kg_m3)     */
    double bar_mass_per_length_kg_m;   /* mb = rho_b Ab         (beam.mass_per_length_kg_m) */
    double bar_length_m;               /* lb                    (beam.length_m)           */
    double cable_EA_N;                 /* EcAc                                             */
    double cable_density_kg_m3;        /* rho_c                                            */
    double cable_area_m2;              /* Ac                                               */
    double cable_length_m;             /* lc                                               */
    double mass_kg;                    /* mp at r = lc (>= 0; 0 = free cable end)          */
    int paper_projection;              /* 1: Nbj_s2 = Eq. (37) as printed (no mp term)     */
} bp_axial_params;

/* The first n coupled modes, j = 0..n-1, omega ascending.  Mode j:
 *   psi_eb(x) = C1 sin(kb x),  psi_ec(r) = C3 sin(kc r) + C4 cos(kc r),
 *   kb = omega/cb, kc = omega/cc, C4 = C1 sin(kb lb), C3 = C1 beta_e cos(kb lb)
 * (docs/models.md §5; Eq. 34 swaps the labels of C3 and C4), scaled by C1 > 0 so that
 * max |psi| over bar and cable together is 1.  The sign convention C1 > 0 makes the bar's
 * axial force at the clamp, EbAb psi_eb'(0) = EbAb C1 kb, positive. */
typedef struct {
    int n;
    bp_axial_params p;
    double bar_area_m2, bar_EA_N;        /* Ab = mb/rho_b, EbAb                           */
    double bar_wave_speed_m_s;           /* cb = sqrt(Eb/rho_b)                           */
    double cable_wave_speed_m_s;         /* cc = sqrt(EcAc/(rho_c Ac))                    */
    double beta_e;                       /* EbAb kb/(EcAc kc) = EbAb cc/(EcAc cb)  (Eq. 34) */
    double *omega_rad_s;                 /* omega_j                                (rad/s) */
    double *kb_rad_m, *kc_rad_m;         /* wavenumbers                             (1/m) */
    double *kb_lb, *kc_lc;               /* phase lengths theta_b, theta_c            (-) */
    double *C1, *C3, *C4;                /* scaled shape coefficients                 (-) */
    double *sin_kb_lb, *cos_kb_lb;       /* sin, cos of theta_b, accurate (pi-reduced) (-) */
    double *sin_kc_lc, *cos_kc_lc;       /* sin, cos of theta_c, accurate (pi-reduced) (-) */
    double *psi_junction;                /* psi_eb(lb) = psi_ec(0) = C4                (-) */
    double *psi_tip;                     /* psi_ec(lc)                                 (-) */
    double *dpsi_tip_1_m;                /* psi_ec'(lc)                             (1/m) */
    double *bar_mass_fraction;           /* rho_b Ab int psi_eb^2 / Njj: share of the modal
                                            kinetic energy in the bar (~1: bar mode)     (-) */
    double *Njj_kg;                      /* rho_b Ab int psi_eb^2 + rho_c Ac int psi_ec^2
                                            + mp psi_ec(lc)^2 (Eq. 37, mass at r = lc)  (kg) */
    double *Nbj_corrected_s2;            /* rho_b Ab int u_bs psi_eb + rho_c Ac int u_cs psi_ec
                                            + mp u_cs(lc) psi_ec(lc); = psi_ec(lc)/omega^2
                                            (docs/models.md §5)                            (s^2) */
    double *Nbj_paper_s2;                /* Eq. (37) as printed, without the mp term  (s^2) */
    double *Nbj_s2;                      /* the one selected by p.paper_projection    (s^2) */
    double *Nbj_over_Njj_m_N;            /* Nbj_s2 / Njj_kg                           (m/N) */
    int refs;                            /* references: 1 when created, + bp_axialmodes_ref;
                                            bp_axialmodes_free drops one (modecache.h)    */
} bp_axialmodes;

/* Pole-free frequency function (Eq. 35 divided by alpha_e, so that mp = 0 is allowed):
 *   D(omega) = (beta_e cb cc - sb sc) - q (beta_e cb sc + sb cc),
 *   q = 1/alpha_e = mp omega cc/EcAc,
 * sb = sin(kb lb), cb = cos(kb lb), sc = sin(kc lc), cc = cos(kc lc).  Its zeros for omega > 0
 * are exactly the natural frequencies, all simple.  Returns 0 or -1. */
int bp_axial_freq_fn(const bp_axial_params *p, double omega_rad_s, double *D);

/* Wittrick-Williams count: the number of natural frequencies strictly below omega_rad_s
 * (omega > 0).  Exact, not a sampling: see axialmodes.c.  Returns 0 or -1. */
int bp_axial_count_below(const bp_axial_params *p, double omega_rad_s, int *count);

/* Create the first n modes.  Returns 0, -1 on bad arguments (non-positive or non-finite
 * properties, negative mass, n < 1), -2 if two roots could not be separated in double
 * precision (not expected: the roots are simple), -3 out of memory. */
int bp_axialmodes_create(const bp_axial_params *p, int n, bp_axialmodes **out);
/* Drop one reference; freed with the last one (sets from bp_modecache are shared). */
void bp_axialmodes_free(bp_axialmodes *m);
/* Take another reference to m (returns m). */
bp_axialmodes *bp_axialmodes_ref(bp_axialmodes *m);

/* d^deriv psi_ebj/dx^deriv at x in [0, lb], and d^deriv psi_ecj/dr^deriv at r in [0, lc],
 * deriv = 0, 1, 2 (units 1/m^deriv).  The axial forces are T_b = EbAb psi_eb' and
 * T_c = EcAc psi_ec' per unit modal coordinate.  Returns 0 or -1. */
int bp_axialmodes_psi_b(const bp_axialmodes *m, int j, double x_m, int deriv, double *value);
int bp_axialmodes_psi_c(const bp_axialmodes *m, int j, double r_m, int deriv, double *value);

/* Static solution for a unit force at the mass (Eq. 36): u_bs(x) = x/EbAb,
 * u_cs(r) = lb/EbAb + r/EcAc (m/N).  Returns 0 or -1. */
int bp_axialmodes_static_b(const bp_axialmodes *m, double x_m, double *u_m_N);
int bp_axialmodes_static_c(const bp_axialmodes *m, double r_m, double *u_m_N);

#endif
