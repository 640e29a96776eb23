/* nvfast.c - the serial vector operations compiled with bpsim's flags (nvfast.h).
 *
 * Each loop does, per element, what SUNDIALS 6.4's serial vector (and, for the fused
 * operations, the generic fallback of sundials_nvector.c: one scale, then linear sums
 * into the result) does: the same special cases, the same operands in the same order.
 * SUNDIALS' documented contract for the operations allows z to alias x or y; the loops
 * read element i of every operand before writing element i of z. */
#include "ode/nvfast.h"

#include <math.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include <sundials/sundials_math.h>

#define LEN(v) NV_LENGTH_S(v)
#define DAT(v) NV_DATA_S(v)

/* Two doubles, for packed SSE2 arithmetic (GCC's vector extension: +, -, * and / act
 * lane by lane with the same IEEE rounding as the scalar operation, so a loop over pairs
 * gives each element exactly the scalar loop's result).  -O2 vectorises only loops whose
 * trip count and aliasing it can prove, which none of these has; memcpy loads and stores
 * them unaligned and lets z be x itself (both lanes are read before either is written). */
typedef double v2d __attribute__((vector_size(16)));
typedef long long v2i __attribute__((vector_size(16)));

static inline v2d ld2(const double *p)
{
    v2d v;
    memcpy(&v, p, sizeof v);
    return v;
}

static inline void st2(double *p, v2d v)
{
    memcpy(p, &v, sizeof v);
}

static inline v2d bc2(double a)
{
    return (v2d){a, a};
}

/* y <- a x + y, with the library's cases a = 1 and a = -1 */
static void axpy(double a, const double *x, double *y, sunindextype n)
{
    sunindextype i = 0;
    if (a == 1.0) {
        for (; i + 2 <= n; i += 2) st2(y + i, ld2(y + i) + ld2(x + i));
        if (i < n) y[i] += x[i];
    } else if (a == -1.0) {
        for (; i + 2 <= n; i += 2) st2(y + i, ld2(y + i) - ld2(x + i));
        if (i < n) y[i] -= x[i];
    } else {
        v2d av = bc2(a);
        for (; i + 2 <= n; i += 2) st2(y + i, ld2(y + i) + av * ld2(x + i));
        if (i < n) y[i] += a * x[i];
    }
}

/* z = p - m */
static void vsub(const double *p, const double *m, double *z, sunindextype n)
{
    sunindextype i = 0;
    for (; i + 2 <= n; i += 2) st2(z + i, ld2(p + i) - ld2(m + i));
    if (i < n) z[i] = p[i] - m[i];
}

/* z = (c v1) + v2 when plus, else (c v1) - v2 */
static void scaled_sum(double c, const double *v1, const double *v2, int plus, double *z,
                       sunindextype n)
{
    sunindextype i = 0;
    v2d cv = bc2(c);
    if (plus) {
        for (; i + 2 <= n; i += 2) st2(z + i, cv * ld2(v1 + i) + ld2(v2 + i));
        if (i < n) z[i] = (c * v1[i]) + v2[i];
    } else {
        for (; i + 2 <= n; i += 2) st2(z + i, cv * ld2(v1 + i) - ld2(v2 + i));
        if (i < n) z[i] = (c * v1[i]) - v2[i];
    }
}

/* z = a (x + y) when plus, else a (x - y) */
static void common_scale(double a, const double *x, const double *y, int plus, double *z,
                         sunindextype n)
{
    sunindextype i = 0;
    v2d av = bc2(a);
    if (plus) {
        for (; i + 2 <= n; i += 2) st2(z + i, av * (ld2(x + i) + ld2(y + i)));
        if (i < n) z[i] = a * (x[i] + y[i]);
    } else {
        for (; i + 2 <= n; i += 2) st2(z + i, av * (ld2(x + i) - ld2(y + i)));
        if (i < n) z[i] = a * (x[i] - y[i]);
    }
}

/* z = a x + b y: SUNDIALS' case order (axpy forms, sum, difference, a = 1 or b = 1,
 * a = -1 or b = -1, a = b, a = -b, general) */
static void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z)
{
    sunindextype n = LEN(x), i = 0;
    double *xd = DAT(x), *yd = DAT(y), *zd = DAT(z);
    if (b == 1.0 && z == y) { axpy(a, xd, yd, n); return; }
    if (a == 1.0 && z == x) { axpy(b, yd, xd, n); return; }
    if (a == 1.0 && b == 1.0) {
        for (; i + 2 <= n; i += 2) st2(zd + i, ld2(xd + i) + ld2(yd + i));
        if (i < n) zd[i] = xd[i] + yd[i];
        return;
    }
    if ((a == 1.0 && b == -1.0) || (a == -1.0 && b == 1.0)) {
        vsub(a == 1.0 ? xd : yd, a == 1.0 ? yd : xd, zd, n);
        return;
    }
    if (a == 1.0 || b == 1.0) {          /* z = c v1 + v2 */
        scaled_sum(a == 1.0 ? b : a, a == 1.0 ? yd : xd, a == 1.0 ? xd : yd, 1, zd, n);
        return;
    }
    if (a == -1.0 || b == -1.0) {        /* z = c v1 - v2 */
        scaled_sum(a == -1.0 ? b : a, a == -1.0 ? yd : xd, a == -1.0 ? xd : yd, 0, zd, n);
        return;
    }
    if (a == b || a == -b) {
        common_scale(a, xd, yd, a == b, zd, n);
        return;
    }
    v2d av = bc2(a), bv = bc2(b);
    for (; i + 2 <= n; i += 2) st2(zd + i, (av * ld2(xd + i)) + (bv * ld2(yd + i)));
    if (i < n) zd[i] = (a * xd[i]) + (b * yd[i]);
}

static void vconst(double c, N_Vector z)
{
    sunindextype n = LEN(z), i = 0;
    double *zd = DAT(z);
    for (; i + 2 <= n; i += 2) st2(zd + i, bc2(c));
    if (i < n) zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z)
{
    sunindextype n = LEN(x), i = 0;
    double *xd = DAT(x), *yd = DAT(y), *zd = DAT(z);
    for (; i + 2 <= n; i += 2) st2(zd + i, ld2(xd + i) * ld2(yd + i));
    if (i < n) zd[i] = xd[i] * yd[i];
}

static void vdiv(N_Vector x, N_Vector y, N_Vector z)
{
    sunindextype n = LEN(x), i = 0;
    double *xd = DAT(x), *yd = DAT(y), *zd = DAT(z);
    for (; i + 2 <= n; i += 2) st2(zd + i, ld2(xd + i) / ld2(yd + i));
    if (i < n) zd[i] = xd[i] / yd[i];
}

static void scale(double c, N_Vector x, N_Vector z)
{
    sunindextype n = LEN(x), i = 0;
    double *xd = DAT(x), *zd = DAT(z);
    v2d cv = bc2(c);
    if (z != x && c == 1.0) {
        for (; i + 2 <= n; i += 2) st2(zd + i, ld2(xd + i));
        if (i < n) zd[i] = xd[i];
    } else if (z != x && c == -1.0) {
        for (; i + 2 <= n; i += 2) st2(zd + i, -ld2(xd + i));
        if (i < n) zd[i] = -xd[i];
    } else {                             /* the library's x *= c (z = x) and z = c x */
        for (; i + 2 <= n; i += 2) st2(zd + i, cv * ld2(xd + i));
        if (i < n) zd[i] = c * xd[i];
    }
}

/* |x| clears the sign bit, as fabs does */
static void vabs(N_Vector x, N_Vector z)
{
    sunindextype n = LEN(x), i = 0;
    double *xd = DAT(x), *zd = DAT(z);
    const v2i mag = {0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
    for (; i + 2 <= n; i += 2) st2(zd + i, (v2d)((v2i)ld2(xd + i) & mag));
    if (i < n) zd[i] = SUNRabs(xd[i]);
}

static void inv(N_Vector x, N_Vector z)
{
    sunindextype n = LEN(x), i = 0;
    double *xd = DAT(x), *zd = DAT(z);
    for (; i + 2 <= n; i += 2) st2(zd + i, bc2(1.0) / ld2(xd + i));
    if (i < n) zd[i] = 1.0 / xd[i];
}

static void add_const(N_Vector x, double b, N_Vector z)
{
    sunindextype n = LEN(x), i = 0;
    double *xd = DAT(x), *zd = DAT(z);
    v2d bv = bc2(b);
    for (; i + 2 <= n; i += 2) st2(zd + i, ld2(xd + i) + bv);
    if (i < n) zd[i] = xd[i] + b;
}

/* The reductions add in index order (a reordered sum rounds differently); only the
 * products are computed two at a time. */
static double dot(N_Vector x, N_Vector y)
{
    sunindextype n = LEN(x), i = 0;
    double s = 0.0, *xd = DAT(x), *yd = DAT(y);
    for (; i + 2 <= n; i += 2) {
        v2d p = ld2(xd + i) * ld2(yd + i);
        s += p[0];
        s += p[1];
    }
    if (i < n) s += xd[i] * yd[i];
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
    sunindextype n = LEN(x), i = 0;
    double s = 0.0, *xd = DAT(x), *wd = DAT(w);
    for (; i + 2 <= n; i += 2) {
        v2d p = ld2(xd + i) * ld2(wd + i);
        p *= p;
        s += p[0];
        s += p[1];
    }
    if (i < n) {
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
 * of sixteen elements (eight packed pairs) instead of one pass over z per vector.  When z
 * is also one of X_1 ... the library's passes (which see z updated) are kept.
 *
 * Terms with c_i = 0 (ERKStep passes h A[i][j] of every earlier stage, the Fehlberg 7(8)
 * table's zeros included) are left out.  For a finite x, 0 x is +0 or -0, and a + (+-0)
 * is a, except -0 + +0 = +0.  So, by induction over the terms, the sum without them
 * (started from the first nonzero term, as if from -0, the exact identity of +) equals
 * the full sum bit for bit, or is -0 where the full sum is +0; an element that comes out
 * -0 is therefore recomputed with every term.  The result is bitwise the library's
 * whenever every X_i with c_i = 0 is finite (0 inf is NaN, which leaving the term out
 * does not form).  The integrators' are: ERKStep combines stage derivatives, and a
 * non-finite derivative ends the run in both RHS adapters (docs/solvers.md); CVODE
 * combines the history of accepted steps.  tests/test_nvfast.c checks both sides. */
#define LC_MAX 64

typedef struct {
    int nvec, nt;                  /* all vectors; the terms with c_i != 0 */
    const double *c;
    N_Vector *X;
    const double *tx[LC_MAX];      /* the terms' data and coefficients (both lanes) */
    v2d tc[LC_MAX];
} lc_terms;

/* element j of the full sum, no term left out */
static double lc_full(const lc_terms *t, sunindextype j)
{
    double a = t->c[0] * DAT(t->X[0])[j];
    for (int i = 1; i < t->nvec; ++i)
        a += t->c[i] * DAT(t->X[i])[j];
    return a;
}

/* Where an element of a[0..len-1] is -0 and a term was left out, the full sum. */
__attribute__((noinline, cold)) static void lc_fix(const lc_terms *t, sunindextype j,
                                                   double *a, int len)
{
    for (int k = 0; k < len; ++k)
        if (a[k] == 0.0 && signbit(a[k]))
            a[k] = lc_full(t, j + k);
}

/* a0 ... a7 as dst[0..15] */
__attribute__((always_inline)) static inline void st16(double *dst, v2d a0, v2d a1, v2d a2,
                                                       v2d a3, v2d a4, v2d a5, v2d a6,
                                                       v2d a7)
{
    st2(dst, a0);
    st2(dst + 2, a1);
    st2(dst + 4, a2);
    st2(dst + 6, a3);
    st2(dst + 8, a4);
    st2(dst + 10, a5);
    st2(dst + 12, a6);
    st2(dst + 14, a7);
}

/* lc_fix, then a0 ... a7 as dst[0..15] (out of line: the callers' accumulators stay in
 * registers) */
__attribute__((noinline, cold)) static void lc_store_fixed(const lc_terms *t, sunindextype j,
                                                           double *dst, v2d a0, v2d a1,
                                                           v2d a2, v2d a3, v2d a4, v2d a5,
                                                           v2d a6, v2d a7)
{
    double a[16];
    st16(a, a0, a1, a2, a3, a4, a5, a6, a7);
    lc_fix(t, j, a, 16);
    memcpy(dst, a, sizeof a);
}

/* Whether a lane of p is 0 or NaN (!(0 < |p|)).  lc_block16 passes the product of its
 * eight pairs: a zero element makes its lane 0 or NaN (0 x finite = 0, 0 x inf = NaN,
 * NaN x anything = NaN); an underflow to 0 is a false alarm, which costs only lc_fix. */
static int lc_maybe_zero(v2d p)
{
#ifdef __SSE2__
    const __m128d mag = (__m128d)(v2i){0x7fffffffffffffffLL, 0x7fffffffffffffffLL};
    return _mm_movemask_pd(_mm_cmpnlt_pd(_mm_setzero_pd(), _mm_and_pd(p, mag))) != 0;
#else
    return !(p[0] > 0.0 || p[0] < 0.0) || !(p[1] > 0.0 || p[1] < 0.0);
#endif
}

/* Elements j ... j+15 of the sum into dst[0..15]: eight pairs, eight independent
 * additions in flight for each term.  Every term is read before dst is written, so dst
 * may be X_0's own elements. */
__attribute__((always_inline)) static inline void lc_block16(const lc_terms *t,
                                                            sunindextype j, double *dst)
{
    const double *x = t->tx[0] + j;
    v2d c = t->tc[0], a0 = c * ld2(x), a1 = c * ld2(x + 2), a2 = c * ld2(x + 4),
        a3 = c * ld2(x + 6), a4 = c * ld2(x + 8), a5 = c * ld2(x + 10),
        a6 = c * ld2(x + 12), a7 = c * ld2(x + 14);
    for (int k = 1; k < t->nt; ++k) {
        x = t->tx[k] + j;
        c = t->tc[k];
        a0 += c * ld2(x);
        a1 += c * ld2(x + 2);
        a2 += c * ld2(x + 4);
        a3 += c * ld2(x + 6);
        a4 += c * ld2(x + 8);
        a5 += c * ld2(x + 10);
        a6 += c * ld2(x + 12);
        a7 += c * ld2(x + 14);
    }
    if (t->nt < t->nvec && lc_maybe_zero(((a0 * a1) * (a2 * a3)) * ((a4 * a5) * (a6 * a7)))) {
        lc_store_fixed(t, j, dst, a0, a1, a2, a3, a4, a5, a6, a7);
        return;
    }
    st16(dst, a0, a1, a2, a3, a4, a5, a6, a7);
}

/* A vector shorter than 16: the sums accumulated in memory, one pass over the terms. */
static void lc_short(const lc_terms *t, double *z, int n)
{
    double a[16];
    int i, np = n / 2;
    const double *x = t->tx[0];
    v2d c = t->tc[0];
    for (i = 0; i < np; ++i)
        st2(a + 2 * i, c * ld2(x + 2 * i));
    if (n & 1)
        a[n - 1] = c[0] * x[n - 1];
    for (int k = 1; k < t->nt; ++k) {
        x = t->tx[k];
        c = t->tc[k];
        for (i = 0; i < np; ++i)
            st2(a + 2 * i, ld2(a + 2 * i) + c * ld2(x + 2 * i));
        if (n & 1)
            a[n - 1] += c[0] * x[n - 1];
    }
    if (t->nt < t->nvec)
        lc_fix(t, 0, a, n);
    memcpy(z, a, (size_t)n * sizeof *a);
}

/* The linear combination with the block kernel block (lc_block16, compiled for the
 * baseline or for AVX2 below). */
typedef void lc_block_fn(const lc_terms *t, sunindextype j, double *dst);

__attribute__((always_inline)) static inline int
lc_run(int nvec, realtype *c, N_Vector *X, N_Vector z, lc_block_fn *block)
{
    if (nvec < 1)
        return -1;
    lc_terms t;                          /* not zeroed: only the first nt terms are used */
    t.nvec = nvec;
    t.nt = 0;
    t.c = c;
    t.X = X;
    int alias = 0;
    for (int i = 0; i < nvec && i < LC_MAX; ++i) {
        alias |= i > 0 && X[i] == z;
        if (c[i] != 0.0) {
            t.tx[t.nt] = DAT(X[i]);
            t.tc[t.nt++] = bc2(c[i]);
        }
    }
    sunindextype n = LEN(z), j = 0;
    double *zd = DAT(z);
    if (alias || nvec > LC_MAX || t.nt == 0) {
        scale(c[0], X[0], z);
        for (int i = 1; i < nvec; ++i)
            axpy(c[i], DAT(X[i]), zd, n);
        return 0;
    }
    if (n < 16) {
        lc_short(&t, zd, (int)n);
        return 0;
    }
    for (; j + 16 <= n; j += 16)
        block(&t, j, zd + j);
    if (j < n) {
        /* the last 16 elements, overlapping the blocks before by 16 - (n - j): of them
         * only the n - j not yet written are kept, computed from X_0's own elements if
         * z is X_0 (the others read overwritten ones and are discarded) */
        double last[16];
        sunindextype jl = n - 16;
        block(&t, jl, last);
        memcpy(zd + j, last + (j - jl), (size_t)(n - j) * sizeof *zd);
    }
    return 0;
}

/* The same kernel twice: for x86-64's baseline SSE2 and, chosen at run time when the CPU
 * has it, with AVX2 enabled (the same pair arithmetic, VEX-encoded: the loads fold into
 * the multiplications).  AVX2 has no FMA (a separate extension that bpsim does not
 * enable), and -ffp-contract=off forbids contraction anyway: the bits are the same. */
static void lc_block16_base(const lc_terms *t, sunindextype j, double *dst)
{
    lc_block16(t, j, dst);
}

static int linear_combination(int nvec, realtype *c, N_Vector *X, N_Vector z)
{
    return lc_run(nvec, c, X, z, lc_block16_base);
}

#if defined(__x86_64__) && defined(__GNUC__)
#define NVFAST_AVX2 1
__attribute__((target("avx2"))) static void lc_block16_avx2(const lc_terms *t,
                                                             sunindextype j, double *dst)
{
    lc_block16(t, j, dst);
}

static int linear_combination_avx2(int nvec, realtype *c, N_Vector *X, N_Vector z)
{
    return lc_run(nvec, c, X, z, lc_block16_avx2);
}
#endif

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
    int rc = bp_nvector_fast_ops_baseline(v);
#ifdef NVFAST_AVX2
    __builtin_cpu_init();
    if (rc == 0 && __builtin_cpu_supports("avx2"))
        v->ops->nvlinearcombination = linear_combination_avx2;
#endif
    return rc;
}

int bp_nvector_fast_ops_baseline(N_Vector v)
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
