/* erktable.h - the Runge-Kutta pairs of the erk method (docs/solvers.md "The erk pairs"):
 * order 8, Prince and Dormand's RK8(7)13M (the default, built here from its published
 * coefficients) or ARKODE's Fehlberg 13-7-8; order 6, Verner 8-5-6; order 4, Zonneveld
 * 5-3-4 (both ARKODE's), and the stability limit of each on the imaginary axis. */
#ifndef BPSIM_ERKTABLE_H
#define BPSIM_ERKTABLE_H

#include <stdio.h>  /* arkode_butcher.h uses FILE */
#include <arkode/arkode_butcher_erk.h>

#include "io/case.h"

/* A new copy of the Butcher table of the order-`order` pair (4, 6 or 8; at 8 the pair
 * named by pair8, solver.erk_pair8), owned by the caller (ARKodeButcherTable_Free).
 * Returns 0, or -1 for an unknown order or pair or when ARKODE cannot allocate it. */
int bp_erk_table_create(int order, bp_erk_pair8 pair8, ARKodeButcherTable *out);

/* Its name as it appears in summary.json, e.g. "prince-dormand-13-7-8"; NULL for an
 * unknown order or pair. */
const char *bp_erk_table_name(int order, bp_erk_pair8 pair8);

/* |R(iy)| of the stability function R(z) = 1 + z b^T (I - zA)^-1 1 of table B (explicit:
 * A strictly lower triangular); -1 when B has more than 32 stages. */
double bp_erk_amplification(ARKodeButcherTable B, double y);

/* The stability limit beta of table B on the imaginary axis: the end of the first
 * interval of y > 0 on which the undamped oscillation y' = i w y, stepped with h w = y,
 * decays, |R(iy)| <= 1 (docs/solvers.md "The stability limit").  Near y = 0, |R(iy)| - 1
 * is the pair's amplitude error, O(y^(q+1)), of either sign: a pair whose error there is
 * positive (Prince-Dormand) is not unstable but inaccurate, which the error test
 * controls, so the scan starts where |R(iy)| first falls below 1. */
double bp_erk_beta(ARKodeButcherTable B);

/* The stability limit bp_erk_beta gives for the order-`order` pair (at 8 the pair pair8)
 * and its stage count, without building the table or scanning (erktable.c keeps them;
 * the tests check them against the scan).  Returns 0, or -1 for an unknown order or pair. */
int bp_erk_pair_limit(int order, bp_erk_pair8 pair8, double *beta, int *stages);

#endif
