/* series.c - see series.h.  Each series is summed term by term with the ratio of
 * consecutive terms, until a term is below 1e-18 of the partial sum (at most 30 terms; for
 * the arguments below the switch-over points about 10 are needed). */
#include "exact/series.h"

#include <math.h>

double bp_one_minus_sinc(double y, double sin_y)
{
    if (fabs(y) < 1.0) {
        double y2 = y * y, term = y2 / 6.0, sum = 0.0;
        for (int n = 1; n < 30 && fabs(term) > 1e-18 * fabs(sum); n++) {
            sum += term;
            /* term_n = (-1)^(n+1) y^(2n)/(2n+1)!  ->  term_{n+1} */
            term *= -y2 / ((2.0 * n + 2.0) * (2.0 * n + 3.0));
        }
        return sum;
    }
    return 1.0 - sin_y / y;
}

double bp_sin_minus_xcos_over_x2(double x, double sin_x, double cos_x)
{
    if (fabs(x) < 0.5) {
        double x2 = x * x, term = x / 3.0, sum = 0.0;
        for (int n = 1; n < 30 && fabs(term) > 1e-18 * fabs(sum); n++) {
            sum += term;
            /* term_n = (-1)^(n+1) 2n x^(2n-1)/(2n+1)!  ->  term_{n+1} */
            term *= -x2 / (2.0 * n * (2.0 * n + 3.0));
        }
        return sum;
    }
    return (sin_x - x * cos_x) / (x * x);
}

double bp_xsin_minus_omc_over_x2(double x, double sin_x, double omc_x)
{
    if (fabs(x) < 0.5) {
        double x2 = x * x, term = 0.5, sum = 0.0;
        for (int n = 1; n < 30 && fabs(term) > 1e-18 * fabs(sum); n++) {
            sum += term;
            /* term_n = (-1)^(n+1) (2n-1) x^(2n-2)/(2n)!  ->  term_{n+1} */
            term *= -x2 / ((2.0 * n - 1.0) * (2.0 * n + 2.0));
        }
        return sum;
    }
    return (x * sin_x - omc_x) / (x * x);
}
