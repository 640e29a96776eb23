/* tablediff.h - the difference of one named column of two tables of the same rows: the
 * measure the record, move and error-norm tests and the base-motion benchmark compare a
 * run with its oracle by.  Header-only so that the benchmarks, which link libbpsim
 * alone, share it with the tests. */
#ifndef BPSIM_TEST_TABLEDIFF_H
#define BPSIM_TEST_TABLEDIFF_H

#include <math.h>

#include "io/table.h"

/* max |a - b| over the rows of column name, and max |b| into scale (if not NULL);
 * INFINITY when either table lacks the column or their row counts differ. */
static inline double bp_test_column_diff(const bp_table *a, const bp_table *b,
                                         const char *name, double *scale)
{
    int ca = bp_table_col(a, name), cb = bp_table_col(b, name);
    double e = 0.0, s = 0.0;
    if (ca < 0 || cb < 0 || a->nrows != b->nrows)
        return INFINITY;
    for (long i = 0; i < a->nrows; ++i) {
        e = fmax(e, fabs(bp_table_at(a, i, ca) - bp_table_at(b, i, cb)));
        s = fmax(s, fabs(bp_table_at(b, i, cb)));
    }
    if (scale) *scale = s;
    return e;
}

/* The same over max |b| (INFINITY: tables that do not match, or b zero throughout). */
static inline double bp_test_column_rel_diff(const bp_table *a, const bp_table *b,
                                             const char *name)
{
    double s = 0.0, e = bp_test_column_diff(a, b, name, &s);
    return isfinite(e) && s > 0.0 ? e / s : INFINITY;
}

#endif
