/* gravmodes.h - the flexural eigenset of a beam under its own weight (docs/gravity.md):
 * EI w'''' - (T w')' + mb w_tt = 0 with T(x) = +-(mp g + mb g (lb - x)), the pendulum
 * spring mp g / lc at the tip.  There is no closed form: Rayleigh-Ritz in a basis whose
 * curvature is a Legendre series (w'' = sum c_k P_k(2x/lb - 1), w and w' integrated from the
 * clamp, so the clamp conditions hold exactly and the free-end and pendulum conditions are
 * natural), and the generalised symmetric eigenproblem M v = mu K v (mu = 1/omega^2, the
 * stiffness K is the well-conditioned, Cholesky-factored side) solved with LAPACKE_dsygvx
 * for the wanted modes only, frequencies refined by the Rayleigh quotient.  The result is a
 * bp_flexmodes (flexmodes.h) with the same fields, read through bp_flexmodes_psi. */
#ifndef BPSIM_GRAVMODES_H
#define BPSIM_GRAVMODES_H

#include "modes/flexmodes.h"

/* Basis size bp_flexmodes_create uses for the first n modes of p (every one of the n
 * frequencies converged to < 1e-10 relative; tests/test_gravmodes.c), or -1 when that
 * would exceed the largest basis (400 terms: a beam so slender that (gamma + P)^(1/4)
 * approaches 190, gamma ~ 1e9). */
int bp_gravmodes_basis_size(const bp_flex_params *p, int n);

/* The first n modes for p with nbasis Legendre terms (nbasis <= 0: the default above;
 * n + 2 <= nbasis <= 400).  p->gravity = BP_GRAVITY_NONE solves the same discretisation with
 * T = 0 (the check against the closed form).  Returns 0; -1 on bad arguments, no memory
 * or a LAPACK failure; -2 when the standing beam buckles (K not positive definite). */
int bp_gravmodes_create(const bp_flex_params *p, int n, int nbasis, bp_flexmodes **out);

/* d^k psi_j / dx^k at x (m), k = 0..3, of a set made by bp_gravmodes_create. */
double bp_gravmodes_psi(const bp_flexmodes *m, int j, double x_m, int k);

/* Static stability of p->gravity = standing: the smallest EI for which the beam does not
 * buckle under its own weight and the pendulum's dead load mp g at the tip (the pendulum
 * spring does not help: in the static problem the mass follows the tip).  EI_crit is
 * computed for any gravity (0 for hanging and none).  Returns 0 or -1. */
int bp_gravmodes_critical_EI(const bp_flex_params *p, double *EI_crit_Nm2);

#endif
