/* quad.h - TEST SUPPORT: Gauss-Legendre quadrature for the tests that integrate mode shapes
 * numerically (generalised masses, projections, orthogonality) as an independent check of
 * the closed forms.  Nothing is cached: the rule is computed on each call (10 Newton
 * solves), so there is no hidden state. */
#ifndef BPSIM_TESTS_QUAD_H
#define BPSIM_TESTS_QUAD_H

#define QUAD_GL_N 10   /* points per panel */

/* The QUAD_GL_N-point Gauss-Legendre rule on [-1, 1]: nodes x (descending) and weights w. */
typedef struct {
    double x[QUAD_GL_N], w[QUAD_GL_N];
} quad_gl_rule;

/* The rule, by Newton's method on P_n from the Chebyshev-like guesses cos(pi (i + 3/4)/(n +
 * 1/2)), to |dz| < 1e-16 (exact for polynomials of degree <= 2 QUAD_GL_N - 1). */
quad_gl_rule quad_gl_rule_make(void);

/* Composite rule on [0, L] with `panels` equal panels: nodes r[] and weights w[], each of
 * panels * QUAD_GL_N entries, panel by panel (so int_0^L f ~ sum_q w[q] f(r[q])). */
void quad_composite(double L, int panels, double *r, double *w);

#endif
