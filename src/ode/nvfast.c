/* nvfast.c - the serial vector operations compiled with bpsim's flags (nvfast.h).
 *
 * Each loop does, per element, what SUNDIALS 6.4's serial vector (and, for the fused
 * operations, the generic fallback of sundials_nvector.c: one scale, then linear sums
 * into the result) does: the same special cases, the same operands in the same order.
 * SUNDIALS' documented contract for the operations allows z to alias x or y; the loops
 * read element i of every operand before writing element i of z. */
#include "ode/nvfast.h"

#include <sundials/sundials_math.h>

#define LEN(v) NV_LENGTH_S(v)
#define DAT(v) NV_DATA_S(v)

/* y <- a x + y, with the library's cases a = 1 and a = -1 */
static void axpy(double a, const double *x, double *y, sunindextype n)
{
    if (a == 1.0)
        for (sunindextype i = 0; i < n; ++i) y[i] += x[i];
    else if (a == -1.0)
        for (sunindextype i = 0; i < n; ++i) y[i] -= x[i];
    else
        for (sunindextype i = 0; i < n; ++i) y[i] += a * x[i];
}

/* z = a x + b y: SUNDIALS' case order (axpy forms, sum, difference, a = 1 or b = 1,
 * a = -1 or b = -1, a = b, a = -b, general) */
static void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z)
{
    sunindextype n = LEN(x), i;
    double *xd = DAT(x), *yd = DAT(y), *zd = DAT(z);
    if (b == 1.0 && z == y) { axpy(a, xd, yd, n); return; }
    if (a == 1.0 && z == x) { axpy(b, yd, xd, n); return; }
    if (a == 1.0 && b == 1.0) {
        for (i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
        return;
    }
    if ((a == 1.0 && b == -1.0) || (a == -1.0 && b == 1.0)) {
        const double *p = a == 1.0 ? xd : yd, *m = a == 1.0 ? yd : xd;
        for (i = 0; i < n; ++i) zd[i] = p[i] - m[i];
        return;
    }
    if (a == 1.0 || b == 1.0) {          /* z = c v1 + v2 */
        double c = a == 1.0 ? b : a;
        const double *v1 = a == 1.0 ? yd : xd, *v2 = a == 1.0 ? xd : yd;
        for (i = 0; i < n; ++i) zd[i] = (c * v1[i]) + v2[i];
        return;
    }
    if (a == -1.0 || b == -1.0) {        /* z = c v1 - v2 */
        double c = a == -1.0 ? b : a;
        const double *v1 = a == -1.0 ? yd : xd, *v2 = a == -1.0 ? xd : yd;
        for (i = 0; i < n; ++i) zd[i] = (c * v1[i]) - v2[i];
        return;
    }
    if (a == b) {
        for (i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
        return;
    }
    if (a == -b) {
        for (i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
        return;
    }
    for (i = 0; i < n; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
}

static void vconst(double c, N_Vector z)
{
    double *zd = DAT(z);
    for (sunindextype i = 0; i < LEN(z); ++i) zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z)
{
    double *xd = DAT(x), *yd = DAT(y), *zd = DAT(z);
    for (sunindextype i = 0; i < LEN(x); ++i) zd[i] = xd[i] * yd[i];
}

static void vdiv(N_Vector x, N_Vector y, N_Vector z)
{
    double *xd = DAT(x), *yd = DAT(y), *zd = DAT(z);
    for (sunindextype i = 0; i < LEN(x); ++i) zd[i] = xd[i] / yd[i];
}

static void scale(double c, N_Vector x, N_Vector z)
{
    sunindextype n = LEN(x), i;
    double *xd = DAT(x), *zd = DAT(z);
    if (z == x)
        for (i = 0; i < n; ++i) xd[i] *= c;
    else if (c == 1.0)
        for (i = 0; i < n; ++i) zd[i] = xd[i];
    else if (c == -1.0)
        for (i = 0; i < n; ++i) zd[i] = -xd[i];
    else
        for (i = 0; i < n; ++i) zd[i] = c * xd[i];
}

static void vabs(N_Vector x, N_Vector z)
{
    double *xd = DAT(x), *zd = DAT(z);
    for (sunindextype i = 0; i < LEN(x); ++i) zd[i] = SUNRabs(xd[i]);
}

static void inv(N_Vector x, N_Vector z)
{
    double *xd = DAT(x), *zd = DAT(z);
    for (sunindextype i = 0; i < LEN(x); ++i) zd[i] = 1.0 / xd[i];
}

static void add_const(N_Vector x, double b, N_Vector z)
{
    double *xd = DAT(x), *zd = DAT(z);
    for (sunindextype i = 0; i < LEN(x); ++i) zd[i] = xd[i] + b;
}

static double dot(N_Vector x, N_Vector y)
{
    double s = 0.0, *xd = DAT(x), *yd = DAT(y);
    for (sunindextype i = 0; i < LEN(x); ++i) s += xd[i] * yd[i];
    return s;
}

static double max_norm(N_Vector x)
{
    double m = 0.0, *xd = DAT(x);
    for (sunindextype i = 0; i < LEN(x); ++i)
        if (SUNRabs(xd[i]) > m) m = SUNRabs(xd[i]);
    return m;
}

static double wsqr_sum(N_Vector x, N_Vector w)
{
    double s = 0.0, *xd = DAT(x), *wd = DAT(w);
    for (sunindextype i = 0; i < LEN(x); ++i) {
        double p = xd[i] * wd[i];
        s += p * p;
    }
    return s;
}

static double wsqr_sum_mask(N_Vector x, N_Vector w, N_Vector id)
{
    double s = 0.0, *xd = DAT(x), *wd = DAT(w), *idd = DAT(id);
    for (sunindextype i = 0; i < LEN(x); ++i)
        if (idd[i] > 0.0) {
            double p = xd[i] * wd[i];
            s += p * p;
        }
    return s;
}

static double wrms_norm(N_Vector x, N_Vector w)
{
    return SUNRsqrt(wsqr_sum(x, w) / LEN(x));
}

static double wrms_norm_mask(N_Vector x, N_Vector w, N_Vector id)
{
    return SUNRsqrt(wsqr_sum_mask(x, w, id) / LEN(x));
}

static double vmin(N_Vector x)
{
    double *xd = DAT(x), m = xd[0];
    for (sunindextype i = 1; i < LEN(x); ++i)
        if (xd[i] < m) m = xd[i];
    return m;
}

static double wl2_norm(N_Vector x, N_Vector w)
{
    return SUNRsqrt(wsqr_sum(x, w));
}

static double l1_norm(N_Vector x)
{
    double s = 0.0, *xd = DAT(x);
    for (sunindextype i = 0; i < LEN(x); ++i) s += SUNRabs(xd[i]);
    return s;
}

static void compare(double c, N_Vector x, N_Vector z)
{
    double *xd = DAT(x), *zd = DAT(z);
    for (sunindextype i = 0; i < LEN(x); ++i) zd[i] = SUNRabs(xd[i]) >= c ? 1.0 : 0.0;
}

static booleantype inv_test(N_Vector x, N_Vector z)
{
    double *xd = DAT(x), *zd = DAT(z);
    booleantype ok = SUNTRUE;
    for (sunindextype i = 0; i < LEN(x); ++i) {
        if (xd[i] == 0.0) ok = SUNFALSE;
        else zd[i] = 1.0 / xd[i];
    }
    return ok;
}

static booleantype constr_mask(N_Vector c, N_Vector x, N_Vector m)
{
    double *cd = DAT(c), *xd = DAT(x), *md = DAT(m), any = 0.0;
    for (sunindextype i = 0; i < LEN(x); ++i) {
        md[i] = 0.0;
        if (cd[i] == 0.0)
            continue;
        if ((SUNRabs(cd[i]) > 1.5 && xd[i] * cd[i] <= 0.0) ||
            (SUNRabs(cd[i]) > 0.5 && xd[i] * cd[i] < 0.0))
            any = md[i] = 1.0;
    }
    return any == 1.0 ? SUNFALSE : SUNTRUE;
}

static double min_quotient(N_Vector num, N_Vector den)
{
    double *nd = DAT(num), *dd = DAT(den), m = SUN_BIG_REAL;
    int first = 1;
    for (sunindextype i = 0; i < LEN(num); ++i) {
        if (dd[i] == 0.0)
            continue;
        if (first) { m = nd[i] / dd[i]; first = 0; }
        else m = SUNMIN(m, nd[i] / dd[i]);
    }
    return m;
}

/* z = sum c_i X_i as the library's fallback computes it: z = c_0 X_0 (a scale), then
 * z += c_i X_i (a linear sum into z) for i = 1 ... nvec-1.  Per element that is the sum
 * c_0 x_0 + c_1 x_1 + ... in index order (c = 1 and c = -1 give the same bits as the
 * library's copy, negation, z + x and z - x), accumulated here in registers over a block
 * of elements instead of one pass over z per vector; when z is also one of X_1 ... the
 * library's passes (which see z updated) are kept. */
static int linear_combination(int nvec, realtype *c, N_Vector *X, N_Vector z)
{
    if (nvec < 1)
        return -1;
    int alias = 0;
    for (int i = 1; i < nvec; ++i)
        alias |= X[i] == z;
    sunindextype n = LEN(z);
    double *zd = DAT(z);
    if (alias || nvec > 64) {
        scale(c[0], X[0], z);
        for (int i = 1; i < nvec; ++i)
            axpy(c[i], DAT(X[i]), zd, n);
        return 0;
    }
    const double *xd[64];
    for (int i = 0; i < nvec; ++i)
        xd[i] = DAT(X[i]);
    sunindextype j = 0;
    for (; j + 4 <= n; j += 4) {
        double a0 = c[0] * xd[0][j], a1 = c[0] * xd[0][j + 1], a2 = c[0] * xd[0][j + 2],
               a3 = c[0] * xd[0][j + 3];
        for (int i = 1; i < nvec; ++i) {
            const double ci = c[i], *x = xd[i] + j;
            a0 += ci * x[0];
            a1 += ci * x[1];
            a2 += ci * x[2];
            a3 += ci * x[3];
        }
        zd[j] = a0;
        zd[j + 1] = a1;
        zd[j + 2] = a2;
        zd[j + 3] = a3;
    }
    for (; j < n; ++j) {
        double a = c[0] * xd[0][j];
        for (int i = 1; i < nvec; ++i)
            a += c[i] * xd[i][j];
        zd[j] = a;
    }
    return 0;
}

/* Z_i = a_i x + Y_i: one linear sum per vector, as the fallback does */
static int scale_add_multi(int nvec, realtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
    if (nvec < 1)
        return -1;
    for (int i = 0; i < nvec; ++i)
        linear_sum(a[i], x, 1.0, Y[i], Z[i]);
    return 0;
}

static int dot_multi(int nvec, N_Vector x, N_Vector *Y, realtype *d)
{
    if (nvec < 1)
        return -1;
    for (int i = 0; i < nvec; ++i)
        d[i] = dot(x, Y[i]);
    return 0;
}

int bp_nvector_fast_ops(N_Vector v)
{
    if (!v || !v->ops || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL)
        return -1;
    N_Vector_Ops o = v->ops;
    o->nvlinearsum = linear_sum;
    o->nvconst = vconst;
    o->nvprod = prod;
    o->nvdiv = vdiv;
    o->nvscale = scale;
    o->nvabs = vabs;
    o->nvinv = inv;
    o->nvaddconst = add_const;
    o->nvdotprod = dot;
    o->nvmaxnorm = max_norm;
    o->nvwrmsnorm = wrms_norm;
    o->nvwrmsnormmask = wrms_norm_mask;
    o->nvmin = vmin;
    o->nvwl2norm = wl2_norm;
    o->nvl1norm = l1_norm;
    o->nvcompare = compare;
    o->nvinvtest = inv_test;
    o->nvconstrmask = constr_mask;
    o->nvminquotient = min_quotient;
    o->nvlinearcombination = linear_combination;
    o->nvscaleaddmulti = scale_add_multi;
    o->nvdotprodmulti = dot_multi;
    /* the local reductions are the global ones on one process */
    o->nvdotprodlocal = dot;
    o->nvmaxnormlocal = max_norm;
    o->nvminlocal = vmin;
    o->nvl1normlocal = l1_norm;
    o->nvinvtestlocal = inv_test;
    o->nvconstrmasklocal = constr_mask;
    o->nvminquotientlocal = min_quotient;
    o->nvwsqrsumlocal = wsqr_sum;
    o->nvwsqrsummasklocal = wsqr_sum_mask;
    return 0;
}
