/* check.c - see check.h. */
#include "support/check.h"

#include <math.h>
#include <stdio.h>

static int n_checks, n_failed;
static const char *suite_name = "";

void bp_check_begin(const char *suite)
{
    suite_name = suite;
    n_checks = n_failed = 0;
}

int bp_check_end(void)
{
    printf("%s: %d checks, %d failed\n", suite_name, n_checks, n_failed);
    return n_failed ? 1 : 0;
}

static void report(const char *what, int ok, const char *detail, const char *file, int line)
{
    ++n_checks;
    if (!ok)
        ++n_failed;
    printf("  %-4s %-52s %s%s", ok ? "ok" : "FAIL", what, detail, ok ? "\n" : "");
    if (!ok)
        printf("   [%s:%d]\n", file, line);
}

void bp_check_true(const char *what, int ok, const char *file, int line)
{
    report(what, ok, "", file, line);
}

void bp_check_rel(const char *what, double got, double want, double tol, const char *file,
                  int line)
{
    char buf[160];
    double err = fabs(got - want) / fmax(fabs(want), 1e-300);
    snprintf(buf, sizeof buf, "got %.10g want %.10g rel err %.2e (tol %.1e)", got, want, err,
             tol);
    report(what, err <= tol && isfinite(got), buf, file, line);
}

void bp_check_abs(const char *what, double got, double want, double tol, const char *file,
                  int line)
{
    char buf[160];
    double err = fabs(got - want);
    snprintf(buf, sizeof buf, "got %.10g want %.10g abs err %.2e (tol %.1e)", got, want, err,
             tol);
    report(what, err <= tol && isfinite(got), buf, file, line);
}
