/* test_nvfast.c - the compiled serial vector operations (src/ode/nvfast.c) against the
 * library's own serial vector: every operation, with the special coefficients (1, -1,
 * a = b, a = -b, general) and the aliasings (z = x, z = y, z = X_0) the SUNDIALS
 * integrators use, must give bitwise the same result as Debian's SUNDIALS (N_V*_Serial
 * called directly; the fused operations against the library's fallback of a scale and
 * linear sums into z, which is what CVODE and ERKStep ran before).  A difference of one
 * rounding anywhere fails the test. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "ode/nvfast.h"
#include "support/check.h"

#define N 37               /* odd, not a multiple of the 4-element block */

static SUNContext ctx;

static void fill(N_Vector v, int seed)
{
    double *d = N_VGetArrayPointer(v);
    for (int i = 0; i < N; ++i)
        d[i] = sin(0.7 * i + 1.3 * seed) * pow(10.0, (i * 7 + seed) % 9 - 4) +
               (i % 5 == 0 ? 0.0 : 1e-3 * seed);
}

static int same(N_Vector a, N_Vector b)
{
    return memcmp(N_VGetArrayPointer(a), N_VGetArrayPointer(b), N * sizeof(double)) == 0;
}

static int same_d(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* reference (library) vectors r[], fast vectors f[] with the same contents */
static N_Vector r[16], f[16];

static void reset(void)
{
    for (int k = 0; k < 16; ++k) {
        fill(r[k], k + 1);
        fill(f[k], k + 1);
    }
}

static void linear_sums(void)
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
    CHECK("linear sum: every coefficient case and aliasing, bitwise", ok);
}

static void elementwise(void)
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
    CHECK("scale (c = 1, -1, other; z = x), bitwise", ok);
    reset();
    N_VProd_Serial(r[0], r[1], r[2]);   N_VProd(f[0], f[1], f[2]);
    N_VDiv_Serial(r[0], r[1], r[3]);    N_VDiv(f[0], f[1], f[3]);
    N_VAbs_Serial(r[0], r[4]);          N_VAbs(f[0], f[4]);
    N_VInv_Serial(r[1], r[5]);          N_VInv(f[1], f[5]);
    N_VAddConst_Serial(r[0], 0.3, r[6]); N_VAddConst(f[0], 0.3, f[6]);
    N_VConst_Serial(2.5, r[7]);         N_VConst(2.5, f[7]);
    N_VCompare_Serial(0.01, r[0], r[8]); N_VCompare(0.01, f[0], f[8]);
    ok = 1;
    for (int k = 2; k <= 8; ++k)
        ok &= same(r[k], f[k]);
    CHECK("prod, div, abs, inv, addconst, const, compare: bitwise", ok);
    reset();
    N_VConst_Serial(0.0, r[3]); N_VConst(0.0, f[3]);
    N_VGetArrayPointer(r[0])[4] = N_VGetArrayPointer(f[0])[4] = 0.0;
    int rt = N_VInvTest_Serial(r[0], r[3]), ft = N_VInvTest(f[0], f[3]);
    CHECK("invtest: same result and flag with a zero", rt == ft && same(r[3], f[3]));
}

static void reductions(void)
{
    reset();
    N_VAbs_Serial(r[1], r[1]);
    N_VAbs(f[1], f[1]);
    N_VCompare_Serial(0.05, r[2], r[2]);
    N_VCompare(0.05, f[2], f[2]);
    int ok = same_d(N_VDotProd_Serial(r[0], r[1]), N_VDotProd(f[0], f[1])) &&
             same_d(N_VMaxNorm_Serial(r[0]), N_VMaxNorm(f[0])) &&
             same_d(N_VWrmsNorm_Serial(r[0], r[1]), N_VWrmsNorm(f[0], f[1])) &&
             same_d(N_VWrmsNormMask_Serial(r[0], r[1], r[2]),
                    N_VWrmsNormMask(f[0], f[1], f[2])) &&
             same_d(N_VMin_Serial(r[0]), N_VMin(f[0])) &&
             same_d(N_VWL2Norm_Serial(r[0], r[1]), N_VWL2Norm(f[0], f[1])) &&
             same_d(N_VL1Norm_Serial(r[0]), N_VL1Norm(f[0])) &&
             same_d(N_VMinQuotient_Serial(r[0], r[2]), N_VMinQuotient(f[0], f[2])) &&
             same_d(N_VWSqrSumLocal_Serial(r[0], r[1]), N_VWSqrSumLocal(f[0], f[1]));
    CHECK("dot, max, wrms (masked), min, wl2, l1, min quotient, wsqrsum: bitwise", ok);
    reset();
    N_VCompare_Serial(0.05, r[2], r[2]);
    N_VCompare(0.05, f[2], f[2]);
    N_VLinearSum_Serial(1.0, r[2], -2.0, r[3], r[3]);   /* constraints in {-1, 0, 1, 2} */
    N_VLinearSum(1.0, f[2], -2.0, f[3], f[3]);
    N_VCompare_Serial(0.5, r[3], r[3]);
    N_VCompare(0.5, f[3], f[3]);
    int rm = N_VConstrMask_Serial(r[3], r[0], r[4]), fm = N_VConstrMask(f[3], f[0], f[4]);
    CHECK("constraint mask: same flag and mask", rm == fm && same(r[4], f[4]));
}

/* The library's non-fused fallback (what CVODE and ERKStep ran on before). */
static void ref_linear_combination(int nv, double *c, N_Vector *X, N_Vector z)
{
    N_VScale_Serial(c[0], X[0], z);
    for (int i = 1; i < nv; ++i)
        N_VLinearSum_Serial(c[i], X[i], 1.0, z, z);
}

static void fused(void)
{
    double c[13] = {0.3, 1.0, -1.0, 0.1, -0.25, 2.0, 1e-3, -7.5, 1.0, 0.6, -1.0, 0.9, 3.0};
    int ok = 1;
    for (int nv = 1; nv <= 13; ++nv)
        for (int alias = 0; alias < 2; ++alias)       /* z separate, z = X_0 */
            for (int c0 = 0; c0 < 2; ++c0) {          /* c_0 = 0.3, c_0 = 1 */
                reset();
                c[0] = c0 ? 1.0 : 0.3;
                N_Vector *rz = alias ? &r[0] : &r[15], *fz = alias ? &f[0] : &f[15];
                ref_linear_combination(nv, c, r, *rz);
                N_VLinearCombination(nv, c, f, *fz);
                ok &= same(*rz, *fz);
            }
    CHECK("linear combination of 1-13 vectors (z = X_0 too) = the library's fallback", ok);
    reset();
    ref_linear_combination(4, c, r, r[2]);             /* z = X_2: the passes see z */
    N_VLinearCombination(4, c, f, f[2]);
    CHECK("linear combination with z = X_2 = the library's fallback", same(r[2], f[2]));
    double a[3] = {1.0, -1.0, 0.7};
    reset();
    for (int i = 0; i < 3; ++i)
        N_VLinearSum_Serial(a[i], r[0], 1.0, r[1 + i], r[4 + i]);
    N_VScaleAddMulti(3, a, f[0], &f[1], &f[4]);
    ok = same(r[4], f[4]) && same(r[5], f[5]) && same(r[6], f[6]);
    reset();
    for (int i = 0; i < 3; ++i)
        N_VLinearSum_Serial(a[i], r[0], 1.0, r[1 + i], r[1 + i]);
    N_VScaleAddMulti(3, a, f[0], &f[1], &f[1]);
    ok &= same(r[1], f[1]) && same(r[2], f[2]) && same(r[3], f[3]);
    CHECK("scale-add-multi (Z = Y too) = one linear sum per vector", ok);
    reset();
    double rd[3], fd[3];
    for (int i = 0; i < 3; ++i)
        rd[i] = N_VDotProd_Serial(r[0], r[1 + i]);
    N_VDotProdMulti(3, f[0], &f[1], fd);
    CHECK("dot-product-multi = one dot product per vector",
          same_d(rd[0], fd[0]) && same_d(rd[1], fd[1]) && same_d(rd[2], fd[2]));
}

int main(void)
{
    bp_check_begin("nvfast");
    if (SUNContext_Create(NULL, &ctx))
        return 1;
    for (int k = 0; k < 16; ++k) {
        r[k] = N_VNew_Serial(N, ctx);
        f[k] = N_VNew_Serial(N, ctx);
        CHECK("compiled operations installed", bp_nvector_fast_ops(f[k]) == 0);
        if (!r[k] || !f[k])
            return 1;
    }
    N_Vector cl = N_VClone(f[0]);
    CHECK("clone's linear combination is the compiled one",
          cl && cl->ops->nvlinearcombination == f[0]->ops->nvlinearcombination &&
              cl->ops->nvlinearcombination != NULL && r[0]->ops->nvlinearcombination == NULL);
    N_VDestroy(cl);
    linear_sums();
    elementwise();
    reductions();
    fused();
    for (int k = 0; k < 16; ++k) {
        N_VDestroy(r[k]);
        N_VDestroy(f[k]);
    }
    SUNContext_Free(&ctx);
    return bp_check_end();
}
