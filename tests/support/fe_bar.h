/* fe_bar.h - TEST SUPPORT: an independent finite-element model of the axial chain clamped at
 * x = 0: n_bar uniform 2-node bar elements on [0, lb], then n_cable uniform 2-node cable
 * elements on [0, lc] (the junction node is shared), and a point mass at the last node.
 * Element K = EA/h [1 -1; -1 1], consistent M = rhoA h/6 [2 1; 1 2].  n_bar = 0 is the cable
 * alone, fixed at its pivot.  The oracle of the cable and of the coupled bar + cable
 * extensional modes (tests/test_cablemodes.c, tests/test_axialmodes.c,
 * tests/test_swingmodels.c); nothing here uses src/.
 *
 * DOFs: the nodes along the chain without the clamp, dof i = node i + 1, i = 0..ndof-1,
 * ndof = n_bar + n_cable; the junction is dof n_bar - 1 (n_bar >= 1), the mass dof ndof - 1.
 * So K and M are tridiagonal.  SI units. */
#ifndef BPSIM_TESTS_FE_BAR_H
#define BPSIM_TESTS_FE_BAR_H

typedef struct {
    double bar_EA_N, bar_rhoA_kg_m, bar_length_m;         /* ignored when n_bar = 0       */
    double cable_EA_N, cable_rhoA_kg_m, cable_length_m;
    double mass_kg;                                       /* at the last node, >= 0       */
    int n_bar, n_cable;                                   /* n_bar >= 0, n_cable >= 1     */
} fe_bar_chain;

int fe_bar_ndof(const fe_bar_chain *f);   /* n_bar + n_cable */

/* K and M, ndof x ndof, column-major, both triangles filled (overwrites them entirely). */
void fe_bar_assemble_dense(const fe_bar_chain *f, double *K, double *M);

/* Number of eigenvalues of (K, M) below lambda = omega^2: the negative pivots of the
 * tridiagonal LDL^T of K - lambda M (Sylvester's law of inertia; M is positive definite). */
long fe_bar_sturm(const fe_bar_chain *f, double lambda);

/* The j-th (1-based) FE frequency omega_j (rad/s) by bisection on the Sturm count over
 * lambda in [0, w_hi^2] (w_hi doubled until it bounds omega_j), to a relative 1e-15 in
 * lambda.  Unlike dsygv it keeps the low eigenvalues when the mass dominates M. */
double fe_bar_omega_bisect(const fe_bar_chain *f, int j, double w_hi);

/* All ndof FE frequencies (rad/s, ascending; sqrt(max(lambda, 0))) into w_out by
 * LAPACKE_dsygv on the dense matrices.  Returns the LAPACK info (0 on success), -1 when out
 * of memory. */
int fe_bar_dsygv(const fe_bar_chain *f, double *w_out);

/* 1 when the Sturm count of f at the midpoint of every gap of its FE spectrum w_fe (the
 * ndof ascending frequencies of fe_bar_dsygv) is the number of frequencies below it, i.e.
 * fe_bar_sturm and fe_bar_dsygv agree; 0 otherwise. */
int fe_bar_sturm_matches(const fe_bar_chain *f, const double *w_fe);

/* 1 when, for j = 0..n-1, exactly j of the n_fe ascending FE frequencies w_fe lie below the
 * midpoint of the j-th gap of the ascending modal spectrum omega[0..n-1] (omega[0]/2 for
 * j = 0): no modal frequency below omega[n-1] is missed or doubled; 0 otherwise. */
int fe_bar_count_matches(const double *omega, int n, const double *w_fe, int n_fe);

#endif
