/* fe_beam.h - TEST SUPPORT: an independent finite-element model of the vertical cantilever
 * with a linear pendulum hung from its tip (docs/models.md §2-3), used as an oracle for the
 * modal code.  Nothing here uses the modal eigenset of src/: the beam is discretised with
 * Hermite cubic Euler-Bernoulli elements (consistent mass), the eigenproblem is solved by
 * LAPACKE_dsygv and the base-excited transient is integrated by Newmark's average-
 * acceleration rule directly in the physical DOFs (no modal superposition).
 *
 * DOF ordering (free DOFs, clamp w(0) = w'(0) = 0 removed): node i = 1..n_elem at
 * x_i = i lb/n_elem carries w at index 2(i-1) and w' at 2(i-1)+1; so the tip translation
 * w(lb) is index 2 n_elem - 2.  With the pendulum, its absolute lateral position yp is the
 * last DOF, index 2 n_elem; it is tied to w(lb) by the spring k_p = mp g/lc, i.e.
 * mp yp'' = -(mp g/lc)(yp - wL).  ndof = 2 n_elem (+1 with the pendulum).
 *
 * SI units throughout.  Functions return 0 on success, -1 on bad arguments, -2 when out of
 * memory, -3 when LAPACK fails (matrix not positive definite / no convergence). */
#ifndef BPSIM_TESTS_FE_BEAM_H
#define BPSIM_TESTS_FE_BEAM_H

typedef struct {
    double EI_Nm2;               /* flexural stiffness, N m^2                          */
    double length_m;             /* lb                                                 */
    double mass_per_length_kg_m; /* mb                                                 */
    double mass_kg;              /* mp (ignored when pendulum = 0)                     */
    double cable_length_m;       /* lc (ignored when pendulum = 0)                     */
    double g_m_s2;               /* g  (ignored when pendulum = 0)                     */
    int pendulum;                /* 1: pendulum mass DOF present; 0: lone cantilever   */
    int n_elem;                  /* number of beam elements, >= 1                      */
    int gravity;                 /* 0 weightless; 1 hanging, 2 standing: the axial force
                                  * T(x) = +-(mp g + mb g (lb - x)) (mp g only with the
                                  * pendulum) adds the geometric stiffness int T N_a' N_b'
                                  * (3-point Gauss per element: exact), docs/gravity.md §2 */
} fe_beam_params;

/* The assembled model.  A plain struct so that tests can inspect the matrices; treat it as
 * read-only and create/free it only through fe_beam_create/fe_beam_free (owns all arrays). */
typedef struct fe_beam {
    fe_beam_params p;
    int ndof;        /* free DOFs                                                        */
    int tip;         /* index of w(lb) among the free DOFs                              */
    int pend;        /* index of yp among the free DOFs, -1 without the pendulum         */
    double *K, *M;   /* ndof x ndof, column-major, symmetric (both triangles filled)     */
    double *r;       /* ndof: rigid lateral translation (1 on w DOFs and on yp, 0 on w') */
    double *Mr;      /* ndof: (M_full r_full) restricted to the free rows, i.e. the
                      * inertia load per unit base acceleration, INCLUDING the mass
                      * coupling of the first element to the moving clamp node (the
                      * consistent load of the uniform distributed force -mb f'').  It
                      * differs from M r only in the rows of node 1.                     */
    int nfull;       /* ndof + 2: the unconstrained model, clamp DOFs w(0), w'(0) first  */
    double *K_full, *M_full; /* nfull x nfull, column-major; K = K_full[2:,2:] etc.      */
} fe_beam;

/* Assemble K and M.  *out is set to a new model (free it with fe_beam_free). */
int fe_beam_create(const fe_beam_params *p, fe_beam **out);
void fe_beam_free(fe_beam *fe);
int fe_beam_ndof(const fe_beam *fe);   /* -1 when fe is NULL */

/* First n natural frequencies (rad/s, ascending) of K phi = omega^2 M phi, 1 <= n <= ndof,
 * via LAPACKE_dsygv.  The pencil is solved in the inverted form M z = (1/omega^2) K z
 * (K is positive definite once clamped), so that the LOW modes carry relative round-off of
 * order eps instead of eps * omega_max^2/omega_1^2 (~1e-4 for 200 elements in the direct
 * form).  vecs (may be NULL): ndof x n, column-major, mass-normalised (phi^T M phi = 1),
 * each signed so that its tip translation w(lb) is >= 0 (its largest-magnitude entry > 0
 * when the tip translation vanishes to round-off). */
int fe_beam_modes(const fe_beam *fe, int n, double *omega_rad_s, double *vecs);

/* Base-excited transient.  The clamp moves laterally by f(t) = a_b exp(-zeta_b t)
 * sin(omega_b t) for all t >= 0 (no cut-off duration).  Relative coordinates
 * u = u_abs - f(t) r give M u'' + K u = -Mr f''(t) (C = 0), with the exact
 *     f''(t) = a_b e^{-zeta t} [(zeta^2 - omega_b^2) sin(omega_b t) - 2 zeta omega_b cos(omega_b t)]
 * (docs/models.md §3; the paper's Eq. 20c has the sign wrong).
 * init = 0 "comoving": u(0) = 0, u'(0) = 0 (the structure starts moving with the base);
 * init = 1 "rest":     u(0) = 0, u'(0) = -f'(0) r  (absolute displacement and velocity 0).
 * Outputs at the n_out times t_out (ascending, >= 0): the ABSOLUTE tip displacement
 * wL_abs = f + u_tip and the ABSOLUTE pendulum displacement yp_abs = f + u_p (0 without the
 * pendulum).  yp_abs_m may be NULL.
 *
 * Output times are step points (each interval t_{j-1}..t_j is split into ceil(span/dt)
 * equal steps; no interpolation), so t_out need not be a multiple of dt; the factorisation
 * of M + (h^2/4) K is reused while the step size does not change (uniform outputs: once).
 * Cost O(ndof^2) per step.
 *
 * fe_beam_base_transient_levels: Newmark average acceleration (the trapezoidal rule on
 * (u, u'), whose global error expands in even powers of dt) with `levels` step sizes dt,
 * dt/2, ..., dt/2^(levels-1) (every step exactly halved) and a Richardson table:
 * levels = 1 plain Newmark, order 2; 2: order 4; 3: order 6 (cost 1, 3, 7 plain runs); <= 4.
 * fe_beam_base_transient = 3 levels.
 *
 * Accuracy, measured by tests/test_fe.c against fe_beam_base_transient_modal (the time-
 * exact solution of the same FE equations), max |error| over wL_abs and yp_abs, a_b = 1 cm:
 *  - all FE modes resolved (4 elements, omega_max = 345 rad/s, 0..2 s): orders 2.00, 4.0,
 *    5.8-5.9 observed; 3 levels at dt = 2e-4 s: 5e-13 m (comoving), 2e-11 m (rest).
 *  - paper case, 20 elements (omega_max = 8.7e3 rad/s), 0..20 s, 3 levels, dt = 1e-3 s:
 *    1.9e-7 m comoving (4e-6 of max |wL| = 4.26 a_b), 8e-5 m rest (0.5% of 1.76 a_b).
 *    Here the order is NOT reached: modes with omega dt >~ 0.3 keep their amplitude but
 *    lose their phase, and their tip amplitude (~ G phi_tip f''(0)/omega^2 comoving,
 *    ~ G phi_tip f'(0)/omega rest, i.e. ~ k^-5 and ~ k^-3) sets the floor.  The impulsive
 *    "rest" start excites the whole spectrum; for it prefer fe_beam_base_transient_modal.
 * Unresolved modes (omega dt >> 1) are never amplified by plain Newmark; the Richardson
 * weights can enlarge them by up to 1.9x (3 levels).
 * Mesh convergence (time-exact, comoving, paper case): yp changes by 1.3e-6 m from 10 to 20
 * elements and 7.9e-8 m from 20 to 40 (h^4); wL by 5.9e-6 and 7.2e-7 m.  In the rest state
 * wL converges only ~3x per halving (1.5e-4 m from 20 to 40 elements) because the FE
 * frequencies of the mid modes it excites are off by (k h)^4. */
int fe_beam_base_transient(const fe_beam *fe, double a_b_m, double omega_b_rad_s,
                           double zeta_b_1_s, int init, double dt_s, int n_out,
                           const double *t_out, double *wL_abs_m, double *yp_abs_m);
int fe_beam_base_transient_levels(const fe_beam *fe, double a_b_m, double omega_b_rad_s,
                                  double zeta_b_1_s, int init, double dt_s, int levels,
                                  int n_out, const double *t_out, double *wL_abs_m,
                                  double *yp_abs_m);

/* The same outputs, EXACT in time for the FE equations: full modal superposition over all
 * ndof FE modes (fe_beam_modes), each modal equation solved in closed form for the damped-
 * sine base (particular solution Im(c e^{st}), s = -zeta_b + i omega_b, plus the free
 * vibration that matches the initial state).  No truncation and no static correction, so
 * it shares nothing with the continuum modal code but K and M; it is the time-exact
 * reference for the Newmark integrator above (tests/test_fe.c compares them) and the
 * tighter oracle when a comparison needs better than the Newmark accuracy.  t_out may be in
 * any order.  O(ndof^3) for the eigenproblem + O(ndof^2 + ndof n_out).  Returns -1 for the
 * undamped resonant case (zeta_b = 0 and omega_b equal to an FE frequency). */
int fe_beam_base_transient_modal(const fe_beam *fe, double a_b_m, double omega_b_rad_s,
                                 double zeta_b_1_s, int init, int n_out, const double *t_out,
                                 double *wL_abs_m, double *yp_abs_m);

/* The base motion and its derivatives (k = 0, 1, 2), exact. */
double fe_base_motion(double a_b_m, double omega_b_rad_s, double zeta_b_1_s, double t_s, int k);

#endif
