/* converge.c - the error measures of a convergence study (converge.h): the error of one
 * output column against a reference on the same grid and the observed slope.  The study
 * itself, `bpsim converge`, is src/cli/converge.c (docs/batch.md). */
#include "batch/converge.h"

#include <math.h>

int bp_converge_error(const bp_table *a, int col_a, const bp_table *ref, int col_ref,
                      bp_converge_err *e)
{
    e->max_abs = e->rms = e->ref_max = NAN;
    if (a->nrows != ref->nrows || a->nrows == 0)
        return -1;
    double mx = 0.0, ss = 0.0, rm = 0.0;
    for (long i = 0; i < a->nrows; ++i) {
        double ta = bp_table_at(a, i, 0), tr = bp_table_at(ref, i, 0);
        if (fabs(ta - tr) > 1e-9 * fmax(1.0, fabs(tr)))
            return -1;
        double d = bp_table_at(a, i, col_a) - bp_table_at(ref, i, col_ref);
        mx = fmax(mx, fabs(d));
        ss += d * d;
        rm = fmax(rm, fabs(bp_table_at(ref, i, col_ref)));
    }
    e->max_abs = mx;
    e->rms = sqrt(ss / (double)a->nrows);
    e->ref_max = rm;
    return 0;
}

double bp_converge_slope(int n, const double *x, const double *y)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    for (int i = 0; i < n; ++i) {
        if (!(x[i] > 0) || !(y[i] > 0) || !isfinite(x[i]) || !isfinite(y[i])) continue;
        double lx = log10(x[i]), ly = log10(y[i]);
        sx += lx; sy += ly; sxx += lx * lx; sxy += lx * ly;
        ++m;
    }
    if (m < 2) return NAN;
    double d = m * sxx - sx * sx;
    return d > 0 ? (m * sxy - sx * sy) / d : NAN;
}
