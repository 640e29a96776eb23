/* paper_case.h - TEST SUPPORT: the paper's example (El-Raheb 2007; docs/models.md §1) as a
 * bp_case, the common starting point of the model tests, which then apply their own
 * overrides (method, tolerances, times, cable model, ...). */
#ifndef BPSIM_TESTS_PAPER_CASE_H
#define BPSIM_TESTS_PAPER_CASE_H

#include "io/case.h"

/* bp_case_defaults, then model.type = type and the paper's parameters:
 *   beam     EI 57.4 N m^2, lb 5 m, mb 0.7 kg/m
 *   pendulum mp 0.07 kg, lc 5 m (g the default 9.81 m/s^2)
 *   cable    EcAc 44.5 N, rho_c 1100 kg/m^3, Ac 7.0686e-6 m^2 (set for every type; the
 *            linear model does not read them)
 *   base     a_b = a_b_m, 0.4 Hz, zeta_b 0.3 1/s (no stop)
 *   output   t_end 20 s, dt 0.01 s; path and name "test".
 *   gravity  none: the paper's weightless beam (docs/gravity.md).
 * Validated with bp_test_validate (an error is printed, the case is returned as it is). */
bp_case bp_test_paper_case(bp_model_type type, double a_b_m);

/* bp_case_validate (not modes-only); prints the error to stdout when it fails.  Returns 0,
 * or -1 when the case is invalid. */
int bp_test_validate(bp_case *c);

#endif
