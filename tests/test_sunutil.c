/* test_sunutil.c - bp_sun_any_nonfinite (src/ode/sunutil.c), the check every RHS
 * evaluation of both integrators passes through: a NaN, +inf or -inf at any position
 * (each lane of its eight partial sums over blocks of eight, then of the four, two and
 * one left over, for every length up to 19) is found, and finite values of every magnitude
 * and sign (the largest double, denormals, -0) are not. */
#include <float.h>
#include <math.h>
#include <stdio.h>

#include "ode/sunutil.h"
#include "support/check.h"

#define N 19              /* up to two blocks of eight and every remainder 0 ... 7 */

int main(void)
{
    bp_check_begin("sunutil");
    const double finite[] = {0.0, -0.0, 1.0, -DBL_MAX, DBL_MAX, DBL_MIN, 4.9e-324, -1e300};
    const double bad[] = {NAN, -NAN, INFINITY, -INFINITY};
    for (int n = 0; n <= N; ++n) {
        double v[N];
        for (int i = 0; i < n; ++i)
            v[i] = finite[i % 8];
        char name[96];
        snprintf(name, sizeof name, "%d finite values (+-DBL_MAX, denormals, -0): none found",
                 n);
        CHECK(name, bp_sun_any_nonfinite(v, n) == 0);
        for (int pos = 0; pos < n; ++pos)
            for (int b = 0; b < 4; ++b) {
                double keep = v[pos];
                v[pos] = bad[b];
                snprintf(name, sizeof name, "n = %d: %g at position %d found", n, bad[b], pos);
                CHECK(name, bp_sun_any_nonfinite(v, n) == 1);
                v[pos] = keep;
            }
    }
    return bp_check_end();
}
