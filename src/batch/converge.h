/* converge.h - tolerance and mode-count convergence studies (`bpsim converge`,
 * docs/batch.md): ladders of runs against a stated reference on the output grid, max-abs
 * and RMS errors, their cost and the observed slopes. */
#ifndef BPSIM_CONVERGE_H
#define BPSIM_CONVERGE_H

#include "io/table.h"

/* Error of one output column against the reference on the same grid. */
typedef struct {
    double max_abs;     /* max_i |y_i - ref_i|, in the column's unit                  */
    double rms;         /* sqrt(mean_i (y_i - ref_i)^2)                                */
    double ref_max;     /* max_i |ref_i| (err_max_rel = max_abs / ref_max)             */
} bp_converge_err;

/* Compare column col_a of a with column col_ref of ref.  The grids (column 0, time) must
 * agree row by row.  Returns 0, or -1 when they do not. */
int bp_converge_error(const bp_table *a, int col_a, const bp_table *ref, int col_ref,
                      bp_converge_err *e);

/* Least-squares slope of log10 y against log10 x over the pairs with x, y > 0 and finite;
 * NaN with fewer than two such pairs. */
double bp_converge_slope(int n, const double *x, const double *y);

#endif
