/* tally.c - see tally.h. */
#include "support/tally.h"

#include <math.h>
#include <stdio.h>

void tally_err(tally *t, const char *name, double err, double tol)
{
    int ok = (err <= tol) && !isnan(err);
    t->n_check++;
    if (!ok) t->n_fail++;
    printf("  [%s] %-66s err = %.3e  (tol %.1e)\n", ok ? "PASS" : "FAIL", name, err, tol);
}

void tally_int(tally *t, const char *name, long got, long want)
{
    int ok = got == want;
    t->n_check++;
    if (!ok) t->n_fail++;
    printf("  [%s] %-66s got %ld, want %ld\n", ok ? "PASS" : "FAIL", name, got, want);
}

int tally_end(const tally *t, const char *suite)
{
    printf("%s: %d/%d checks passed\n", suite, t->n_check - t->n_fail, t->n_check);
    return t->n_fail ? 1 : 0;
}
