/* test_nvfast.c - the compiled serial vector operations (src/ode/nvfast.c) against the
 * library's own serial vector: every operation, with the special coefficients (1, -1,
 * a = b, a = -b, general) and the aliasings (z = x, z = y, z = X_0) the SUNDIALS
 * integrators use, must give bitwise the same result as Debian's SUNDIALS (N_V*_Serial
 * called directly; the fused operations against the library's fallback of a scale and
 * linear sums into z, which is what CVODE and ERKStep ran before).  A difference of one
 * rounding, or of the sign of a zero, anywhere fails the test.
 *
 * Every operation runs at the lengths 1 ... 9 (the packed pairs and the odd last
 * element), 15, 16, 17, 31, 32, 37 and 70 (the linear combination's blocks of 16, its
 * overlapping last block and its path for fewer than 16 elements).  The linear
 * combination also runs with 1 ... 16 vectors, z separate, z = X_0 and z = X_last, and
 * with coefficients that are 0 or -0: nvfast.c leaves those terms out, which is bitwise
 * the library's result whenever the vectors with a zero coefficient are finite; the data
 * include signed zeros and denormals whose products underflow to -0, where leaving the
 * terms out naively would change the sign of a zero result (checked to happen).  All of
 * it runs twice: with the operations bp_nvector_fast_ops installs (on a CPU with AVX2,
 * the AVX2 linear combination) and with the baseline (SSE2) ones. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "ode/nvfast.h"
#include "support/check.h"

#define NV 17              /* 16 inputs of a linear combination and a separate result */

static const int lengths[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 15, 16, 17, 31, 32, 37, 70};
#define NLEN ((int)(sizeof lengths / sizeof lengths[0]))

static SUNContext ctx;
static int n;              /* the current length */

/* reference (library) vectors r[], fast vectors f[] with the same contents */
static N_Vector r[NV], f[NV];

static double value(int i, int seed)
{
    return sin(0.7 * i + 1.3 * seed) * pow(10.0, (i * 7 + seed) % 9 - 4) +
           (i % 5 == 0 ? 0.0 : 1e-3 * seed);
}

/* Most elements +0 or -0 (in every vector at once, so sums of them are zeros of either
 * sign), some the smallest denormal (times a coefficient below 1/2 it underflows to a
 * signed zero), the rest ordinary numbers. */
static double zeroish(int i, int seed)
{
    switch (i % 4) {
    case 0:
    case 1:
        return (i * 7 + seed * 3) % 5 < 2 ? -0.0 : 0.0;
    case 2:
        return (i + seed) % 2 ? -4.9406564584124654e-324 : 4.9406564584124654e-324;
    default:
        return value(i, seed);
    }
}

static void fill_with(double (*gen)(int, int))
{
    for (int k = 0; k < NV; ++k) {
        double *rd = N_VGetArrayPointer(r[k]), *fd = N_VGetArrayPointer(f[k]);
        for (int i = 0; i < n; ++i)
            rd[i] = fd[i] = gen(i, k + 1);
    }
}

static void reset(void)
{
    fill_with(value);
}

static int same(N_Vector a, N_Vector b)
{
    return memcmp(N_VGetArrayPointer(a), N_VGetArrayPointer(b), n * sizeof(double)) == 0;
}

static int same_d(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

static int linear_sums(void)
{
    const double coef[][2] = {{1, 1}, {1, -1}, {-1, 1}, {1, 0.3}, {0.3, 1}, {-1, 0.7},
                              {0.7, -1}, {0.4, 0.4}, {0.4, -0.4}, {0.3, 1.7}, {-1, -1}};
    int ok = 1;
    for (size_t k = 0; k < sizeof coef / sizeof coef[0]; ++k)
        for (int alias = 0; alias < 3; ++alias) {   /* z separate, z = x, z = y */
            reset();
            double a = coef[k][0], b = coef[k][1];
            N_Vector rz = alias == 1 ? r[0] : alias == 2 ? r[1] : r[2];
            N_Vector fz = alias == 1 ? f[0] : alias == 2 ? f[1] : f[2];
            N_VLinearSum_Serial(a, r[0], b, r[1], rz);
            N_VLinearSum(a, f[0], b, f[1], fz);
            ok &= same(rz, fz);
        }
    return ok;
}

static int scales(void)
{
    int ok = 1;
    const double cs[] = {1.0, -1.0, 0.37};
    for (int k = 0; k < 3; ++k) {
        reset();
        N_VScale_Serial(cs[k], r[0], r[1]);
        N_VScale(cs[k], f[0], f[1]);
        N_VScale_Serial(cs[k], r[2], r[2]);
        N_VScale(cs[k], f[2], f[2]);
        ok &= same(r[1], f[1]) && same(r[2], f[2]);
    }
    return ok;
}

static int elementwise(void)
{
    reset();
    N_VGetArrayPointer(r[0])[n / 2] = N_VGetArrayPointer(f[0])[n / 2] = -0.0;
    N_VProd_Serial(r[0], r[1], r[2]);   N_VProd(f[0], f[1], f[2]);
    N_VDiv_Serial(r[0], r[1], r[3]);    N_VDiv(f[0], f[1], f[3]);
    N_VAbs_Serial(r[0], r[4]);          N_VAbs(f[0], f[4]);
    N_VInv_Serial(r[1], r[5]);          N_VInv(f[1], f[5]);
    N_VAddConst_Serial(r[0], 0.3, r[6]); N_VAddConst(f[0], 0.3, f[6]);
    N_VConst_Serial(2.5, r[7]);         N_VConst(2.5, f[7]);
    N_VCompare_Serial(0.01, r[0], r[8]); N_VCompare(0.01, f[0], f[8]);
    N_VAbs_Serial(r[9], r[9]);          N_VAbs(f[9], f[9]);
    int ok = 1;
    for (int k = 2; k <= 9; ++k)
        ok &= same(r[k], f[k]);
    return ok;
}

static int inv_test(void)
{
    reset();
    N_VConst_Serial(0.0, r[3]); N_VConst(0.0, f[3]);
    N_VGetArrayPointer(r[0])[n / 2] = N_VGetArrayPointer(f[0])[n / 2] = 0.0;
    int rt = N_VInvTest_Serial(r[0], r[3]), ft = N_VInvTest(f[0], f[3]);
    return rt == ft && same(r[3], f[3]);
}

static int reductions(void)
{
    reset();
    N_VAbs_Serial(r[1], r[1]);
    N_VAbs(f[1], f[1]);
    N_VCompare_Serial(0.05, r[2], r[2]);
    N_VCompare(0.05, f[2], f[2]);
    return same_d(N_VDotProd_Serial(r[0], r[1]), N_VDotProd(f[0], f[1])) &&
           same_d(N_VMaxNorm_Serial(r[0]), N_VMaxNorm(f[0])) &&
           same_d(N_VWrmsNorm_Serial(r[0], r[1]), N_VWrmsNorm(f[0], f[1])) &&
           same_d(N_VWrmsNormMask_Serial(r[0], r[1], r[2]),
                  N_VWrmsNormMask(f[0], f[1], f[2])) &&
           same_d(N_VMin_Serial(r[0]), N_VMin(f[0])) &&
           same_d(N_VWL2Norm_Serial(r[0], r[1]), N_VWL2Norm(f[0], f[1])) &&
           same_d(N_VL1Norm_Serial(r[0]), N_VL1Norm(f[0])) &&
           same_d(N_VMinQuotient_Serial(r[0], r[2]), N_VMinQuotient(f[0], f[2])) &&
           same_d(N_VWSqrSumLocal_Serial(r[0], r[1]), N_VWSqrSumLocal(f[0], f[1]));
}

static int constr_mask(void)
{
    reset();
    N_VCompare_Serial(0.05, r[2], r[2]);
    N_VCompare(0.05, f[2], f[2]);
    N_VLinearSum_Serial(1.0, r[2], -2.0, r[3], r[3]);   /* constraints in {-1, 0, 1, 2} */
    N_VLinearSum(1.0, f[2], -2.0, f[3], f[3]);
    N_VCompare_Serial(0.5, r[3], r[3]);
    N_VCompare(0.5, f[3], f[3]);
    int rm = N_VConstrMask_Serial(r[3], r[0], r[4]), fm = N_VConstrMask(f[3], f[0], f[4]);
    return rm == fm && same(r[4], f[4]);
}

/* The library's non-fused fallback (what CVODE and ERKStep ran on before). */
static void ref_linear_combination(int nv, double *c, N_Vector *X, N_Vector z)
{
    N_VScale_Serial(c[0], X[0], z);
    for (int i = 1; i < nv; ++i)
        N_VLinearSum_Serial(c[i], X[i], 1.0, z, z);
}

/* The coefficients of pattern p for nv vectors: 0 none zero (1, -1 and others);
 * 1 ERKStep's shape (zeros in between, the last vector's c = 1); 2 c_0 = 0 and zeros of
 * both signs; 3 every one zero. */
static void coefficients(int p, int nv, double *c)
{
    static const double base[16] = {0.3, 1.0, -1.0, 0.1, -0.25, 2.0, 1e-3, -7.5,
                                    1.0, 0.6, -1.0, 0.9, 3.0, -0.45, 0.2, -2.5};
    for (int i = 0; i < nv; ++i) {
        c[i] = base[i];
        if (p == 1 && i % 3 == 1)
            c[i] = 0.0;
        if (p == 2 && i % 4 == 0)
            c[i] = 0.0;
        if (p == 2 && i % 4 == 2)
            c[i] = -0.0;
        if (p == 3)
            c[i] = i % 2 ? -0.0 : 0.0;
    }
    if (p == 1)
        c[nv - 1] = 1.0;
}

/* One linear combination of nv vectors with pattern p on the data gen, z separate
 * (alias 0), z = X_0 (1) or z = X_last (2): whether it is bitwise the library's. */
static int one_combination(double (*gen)(int, int), int nv, int p, int alias)
{
    double c[16];
    coefficients(p, nv, c);
    fill_with(gen);
    int zi = alias == 0 ? 16 : alias == 1 ? 0 : nv - 1;
    ref_linear_combination(nv, c, r, r[zi]);
    N_VLinearCombination(nv, c, f, f[zi]);
    return same(r[zi], f[zi]);
}

static int combinations(double (*gen)(int, int), int first_pattern, int last_pattern)
{
    int ok = 1;
    for (int nv = 1; nv <= 16; ++nv)
        for (int p = first_pattern; p <= last_pattern; ++p)
            for (int alias = 0; alias < 3; ++alias)
                ok &= one_combination(gen, nv, p, alias);
    return ok;
}

/* Elements where the sum over the nonzero terms alone (computed here in the same order)
 * differs in its bits from the library's full sum: the cases nvfast.c must repair. */
static int naive_skip_differences(void)
{
    int count = 0;
    for (int nv = 2; nv <= 16; ++nv)
        for (int p = 1; p <= 2; ++p) {
            double c[16];
            coefficients(p, nv, c);
            fill_with(zeroish);
            ref_linear_combination(nv, c, r, r[16]);
            const double *rz = N_VGetArrayPointer(r[16]);
            for (int i = 0; i < n; ++i) {
                double s = -0.0;
                for (int k = 0; k < nv; ++k)
                    if (c[k] != 0.0)
                        s += c[k] * N_VGetArrayPointer(r[k])[i];
                count += !same_d(s, rz[i]);
            }
        }
    return count;
}

/* Non-finite values in vectors whose coefficient is not zero: still the library's bits. */
static int nonfinite_terms(void)
{
    int ok = 1;
    for (int nv = 1; nv <= 16; ++nv) {
        double c[16];
        coefficients(1, nv, c);
        fill_with(value);
        for (int k = 0; k < nv; ++k)
            if (c[k] != 0.0) {
                N_VGetArrayPointer(r[k])[(k * 5) % n] = N_VGetArrayPointer(f[k])[(k * 5) % n] =
                    k % 2 ? -INFINITY : INFINITY;
            }
        ref_linear_combination(nv, c, r, r[16]);
        N_VLinearCombination(nv, c, f, f[16]);
        ok &= same(r[16], f[16]);
    }
    return ok;
}

/* The contract's limit: an infinity in a vector whose coefficient is 0 is not seen (the
 * library's 0 inf = NaN is not formed); the integrators never pass one (docs/bench.md). */
static int zero_times_inf_left_out(void)
{
    double c[2] = {1.0, 0.0};
    fill_with(value);
    N_VGetArrayPointer(r[1])[0] = N_VGetArrayPointer(f[1])[0] = INFINITY;
    ref_linear_combination(2, c, r, r[16]);
    N_VLinearCombination(2, c, f, f[16]);
    return isnan(N_VGetArrayPointer(r[16])[0]) &&
           same_d(N_VGetArrayPointer(f[16])[0], N_VGetArrayPointer(f[0])[0]);
}

static int scale_add_multi(void)
{
    double a[3] = {1.0, -1.0, 0.7};
    reset();
    for (int i = 0; i < 3; ++i)
        N_VLinearSum_Serial(a[i], r[0], 1.0, r[1 + i], r[4 + i]);
    N_VScaleAddMulti(3, a, f[0], &f[1], &f[4]);
    int ok = same(r[4], f[4]) && same(r[5], f[5]) && same(r[6], f[6]);
    reset();
    for (int i = 0; i < 3; ++i)
        N_VLinearSum_Serial(a[i], r[0], 1.0, r[1 + i], r[1 + i]);
    N_VScaleAddMulti(3, a, f[0], &f[1], &f[1]);
    return ok && same(r[1], f[1]) && same(r[2], f[2]) && same(r[3], f[3]);
}

static int dot_multi(void)
{
    reset();
    double rd[3], fd[3];
    for (int i = 0; i < 3; ++i)
        rd[i] = N_VDotProd_Serial(r[0], r[1 + i]);
    N_VDotProdMulti(3, f[0], &f[1], fd);
    return same_d(rd[0], fd[0]) && same_d(rd[1], fd[1]) && same_d(rd[2], fd[2]);
}

static int with_zero_coefficients(void)
{
    return combinations(value, 1, 3);
}

static int with_zero_coefficients_signed_zero_data(void)
{
    return combinations(zeroish, 0, 3);
}

static int nonzero_coefficients(void)
{
    return combinations(value, 0, 0);
}

static const struct {
    const char *what;
    int (*run)(void);
} cases[] = {
    {"linear sum: every coefficient case and aliasing", linear_sums},
    {"scale (c = 1, -1, other; z = x)", scales},
    {"prod, div, abs (z = x too), inv, addconst, const, compare", elementwise},
    {"invtest: same result and flag with a zero", inv_test},
    {"dot, max, wrms (masked), min, wl2, l1, min quotient, wsqrsum", reductions},
    {"constraint mask: same flag and mask", constr_mask},
    {"lin. comb., 1-16 vectors (z sep., = X_0, = X_last)", nonzero_coefficients},
    {"lin. comb. with zero coefficients (ERK shape, c_0 = 0, -0, all 0)",
     with_zero_coefficients},
    {"the same on data of signed zeros and underflowing denormals",
     with_zero_coefficients_signed_zero_data},
    {"lin. comb. with +-inf in vectors of nonzero coefficient", nonfinite_terms},
    {"scale-add-multi (Z = Y too) = one linear sum per vector", scale_add_multi},
    {"dot-product-multi = one dot product per vector", dot_multi},
};
#define NCASES ((int)(sizeof cases / sizeof cases[0]))

/* Every case at every length with the operations installed by install; ok[] collects. */
static int run_lengths(int (*install)(N_Vector), int *ok, int *naive, int *inf_limit)
{
    for (int l = 0; l < NLEN; ++l) {
        n = lengths[l];
        for (int k = 0; k < NV; ++k) {
            r[k] = N_VNew_Serial(n, ctx);
            f[k] = N_VNew_Serial(n, ctx);
            if (!r[k] || !f[k] || install(f[k]) != 0)
                return -1;
        }
        for (int c = 0; c < NCASES; ++c)
            ok[c] &= cases[c].run();
        *naive += naive_skip_differences();
        *inf_limit &= zero_times_inf_left_out();
        for (int k = 0; k < NV; ++k) {
            N_VDestroy(r[k]);
            N_VDestroy(f[k]);
        }
    }
    return 0;
}

int main(void)
{
    bp_check_begin("nvfast");
    if (SUNContext_Create(NULL, &ctx))
        return 1;
    N_Vector v = N_VNew_Serial(4, ctx), b = N_VNew_Serial(4, ctx), w = N_VNew_Serial(4, ctx);
    if (!v || !b || !w || bp_nvector_fast_ops(v) || bp_nvector_fast_ops_baseline(b))
        return 1;
    N_Vector cl = N_VClone(v);
    CHECK("clone's linear combination is the compiled one",
          cl && cl->ops->nvlinearcombination == v->ops->nvlinearcombination &&
              cl->ops->nvlinearcombination != NULL && w->ops->nvlinearcombination == NULL);
    int avx2 = v->ops->nvlinearcombination != b->ops->nvlinearcombination;
    printf("  (this CPU runs the %s linear combination; both are checked)\n",
           avx2 ? "AVX2" : "baseline");
    N_VDestroy(cl);
    N_VDestroy(v);
    N_VDestroy(b);
    N_VDestroy(w);
    static const struct {
        const char *name;
        int (*install)(N_Vector);
    } paths[] = {{"installed", bp_nvector_fast_ops}, {"baseline", bp_nvector_fast_ops_baseline}};
    for (int p = 0; p < 2; ++p) {
        int ok[NCASES], naive = 0, inf_limit = 1;
        for (int c = 0; c < NCASES; ++c)
            ok[c] = 1;
        if (run_lengths(paths[p].install, ok, &naive, &inf_limit))
            return 1;
        for (int c = 0; c < NCASES; ++c) {
            char name[200];
            snprintf(name, sizeof name, "%s: bitwise, lengths 1-70 (%s)", cases[c].what,
                     paths[p].name);
            CHECK(name, ok[c]);
        }
        printf("  (leaving the zero terms out naively would differ in %d elements)\n",
               naive);
        CHECK("the signed-zero data catch a naive omission of the zero terms", naive > 0);
        CHECK("documented limit: 0 inf is left out (library: NaN), the rest identical",
              inf_limit);
    }
    SUNContext_Free(&ctx);
    return bp_check_end();
}
