/* test_erktable.c - the Runge-Kutta pairs of the erk method (src/ode/erktable.c,
 * docs/solvers.md "The erk pairs").
 *
 * 1. The order of each pair's solution and of its embedding, measured: ARKODE's ERKStep
 *    with a fixed step on the Kepler problem at eccentricity 0.6 (a nonlinear system of
 *    four equations whose exact solution follows from Kepler's equation, solved here by
 *    Newton's method), one period at N and 2N steps: log2 of the error ratio is the
 *    order (8 and 7 for both order-8 pairs, 6 and 5, 4 and 3).  A wrong digit in any
 *    coefficient of the Prince-Dormand table lowers its measured order.
 *    Before the end-slope fix (erktable.c) ARKODE 6.4 reused the last stage's derivative
 *    as the next step's first and these measured 6.9, 5.4 and 3.2 for the order-8 and
 *    order-6 solutions.
 * 2. The row sums: c_i = sum_j a_ij to round-off (the last node 2e-10 below, the fix).
 * 3. The stability limit: Fehlberg's, Verner's and Zonneveld's are where |R(iy)| first
 *    exceeds 1 (as scanned from y = 0); Prince-Dormand's amplitude error near y = 0 is
 *    positive (below 1e-7) and its limit the end of the decaying stretch after it, where
 *    |R(iy)| <= 1 + 1e-12 all the way and exceeds it just beyond.  The limits erktable.c
 *    keeps (bp_erk_pair_limit) equal the scan's bit for bit. */
#include <math.h>
#include <stdio.h>

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include "ode/erktable.h"
#include "support/check.h"

#define ECC 0.6

/* Kepler's problem r'' = -r / |r|^3, y = (x, y, x', y') */
static int kepler(realtype t, N_Vector yv, N_Vector ydot, void *user)
{
    (void)t; (void)user;
    const double *y = N_VGetArrayPointer(yv);
    double *d = N_VGetArrayPointer(ydot);
    double r3 = pow(y[0] * y[0] + y[1] * y[1], 1.5);
    d[0] = y[2];
    d[1] = y[3];
    d[2] = -y[0] / r3;
    d[3] = -y[1] / r3;
    return 0;
}

/* The exact orbit at time t (semi-major axis 1, period 2 pi, pericentre at t = 0). */
static void kepler_exact(double t, double *y)
{
    double E = t;
    for (int it = 0; it < 50; ++it)
        E -= (E - ECC * sin(E) - t) / (1.0 - ECC * cos(E));
    double s = sqrt(1.0 - ECC * ECC), den = 1.0 - ECC * cos(E);
    y[0] = cos(E) - ECC;
    y[1] = s * sin(E);
    y[2] = -sin(E) / den;
    y[3] = s * cos(E) / den;
}

/* Max-norm error after one period in n fixed steps of table B; INFINITY on failure. */
static double period_error(ARKodeButcherTable B, int n, SUNContext ctx)
{
    double y0[4], ex[4], T = 2.0 * M_PI, err = INFINITY;
    kepler_exact(0.0, y0);
    kepler_exact(T, ex);
    N_Vector y = N_VNew_Serial(4, ctx);
    if (!y)
        return INFINITY;
    for (int i = 0; i < 4; ++i)
        NV_Ith_S(y, i) = y0[i];
    void *ark = ERKStepCreate(kepler, 0.0, y, ctx);
    realtype t = 0.0;
    int ok = ark && ERKStepSetTable(ark, B) == ARK_SUCCESS &&
             ERKStepSetFixedStep(ark, T / n) == ARK_SUCCESS;
    /* n single steps: the last ends on T up to round-off (no stop-time clipping) */
    for (int k = 0; ok && k < n; ++k)
        ok = ERKStepEvolve(ark, T, y, &t, ARK_ONE_STEP) >= 0;
    if (ok && fabs(t - T) < 1e-12) {
        err = 0.0;
        for (int i = 0; i < 4; ++i)
            err = fmax(err, fabs(NV_Ith_S(y, i) - ex[i]));
    }
    ERKStepFree(&ark);
    N_VDestroy(y);
    return err;
}

/* The same table with the embedding's weights as the solution's (order p). */
static ARKodeButcherTable embedding_of(ARKodeButcherTable B)
{
    int s = B->stages;
    double A[32 * 32], c[32], d[32];
    for (int i = 0; i < s; ++i) {
        c[i] = B->c[i];
        d[i] = B->d[i];
        for (int j = 0; j < s; ++j)
            A[i * s + j] = B->A[i][j];
    }
    return ARKodeButcherTable_Create(s, B->p, 0, c, A, d, NULL);
}

/* log2 of the error ratio from n to 2n steps */
static double measured_order(ARKodeButcherTable B, int n, SUNContext ctx)
{
    double e1 = period_error(B, n, ctx), e2 = period_error(B, 2 * n, ctx);
    printf("       %4d steps: %.3e   %4d steps: %.3e\n", n, e1, 2 * n, e2);
    return log2(e1 / e2);
}

static void test_orders(SUNContext ctx)
{
    printf("1. measured orders on the Kepler problem (e = %.1f, one period)\n", ECC);
    struct { int order; bp_erk_pair8 pair; int n; } v[] = {
        {8, BP_ERK8_PRINCE_DORMAND, 200}, {8, BP_ERK8_FEHLBERG, 200},
        {6, BP_ERK8_FEHLBERG, 400}, {4, BP_ERK8_FEHLBERG, 800}};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; ++k) {
        ARKodeButcherTable B = NULL, E = NULL;
        if (bp_erk_table_create(v[k].order, v[k].pair, &B) || !(E = embedding_of(B))) {
            CHECK("table created", 0);
            ARKodeButcherTable_Free(B);
            continue;
        }
        printf("     %s (q = %d, p = %d)\n", bp_erk_table_name(v[k].order, v[k].pair), B->q,
               B->p);
        double q = measured_order(B, v[k].n, ctx), p = measured_order(E, v[k].n, ctx);
        printf("     measured q = %.2f, p = %.2f\n", q, p);
        char what[160];
        snprintf(what, sizeof what, "%s: solution of order %d", bp_erk_table_name(v[k].order,
                 v[k].pair), B->q);
        CHECK_ABS(what, q, (double)B->q, 0.6);
        snprintf(what, sizeof what, "%s: embedding of order %d", bp_erk_table_name(v[k].order,
                 v[k].pair), B->p);
        CHECK_ABS(what, p, (double)B->p, 0.6);
        ARKodeButcherTable_Free(B);
        ARKodeButcherTable_Free(E);
    }
    ARKodeButcherTable B = NULL;
    CHECK("no order 5", bp_erk_table_create(5, BP_ERK8_FEHLBERG, &B) != 0 && !B);
    CHECK("no such order-8 pair", bp_erk_table_create(8, (bp_erk_pair8)7, &B) != 0 && !B);
}

static void test_row_sums(void)
{
    printf("2. row sums of the Prince-Dormand table\n");
    ARKodeButcherTable B = NULL;
    if (bp_erk_table_create(8, BP_ERK8_PRINCE_DORMAND, &B)) {
        CHECK("table created", 0);
        return;
    }
    double worst = 0.0, bsum = 0.0, dsum = 0.0, last = 0.0;
    for (int i = 0; i < B->stages; ++i) {
        double s = 0.0;
        for (int j = 0; j < i; ++j)
            s += B->A[i][j];
        if (i < B->stages - 1)
            worst = fmax(worst, fabs(s - B->c[i]));
        else
            last = s - B->c[i];
        bsum += B->b[i];
        dsum += B->d[i];
    }
    CHECK_ABS("c_i = sum_j a_ij", worst, 0.0, 4e-15);
    /* the last node, moved by the end-slope fix (erktable.c, force_end_slope) */
    CHECK_ABS("c_13 = sum_j a_13j - 2e-10", last, 2e-10, 1e-15);
    CHECK_ABS("sum b_i = 1", bsum, 1.0, 4e-15);
    CHECK_ABS("sum d_i = 1", dsum, 1.0, 4e-15);
    CHECK("13 stages, q = 8, p = 7", B->stages == 13 && B->q == 8 && B->p == 7);
    ARKodeButcherTable_Free(B);
}

/* the first y > 0 (step 1e-3) with |R(iy)| > 1 + 1e-12, scanning from 0 */
static double first_growth(ARKodeButcherTable B)
{
    double y = 0.0;
    while (y < 20.0 && bp_erk_amplification(B, y + 1e-3) <= 1.0 + 1e-12)
        y += 1e-3;
    return y;
}

static void test_beta(void)
{
    printf("3. stability limits on the imaginary axis\n");
    struct { int order; bp_erk_pair8 pair; } v[] = {
        {8, BP_ERK8_FEHLBERG}, {6, BP_ERK8_FEHLBERG}, {4, BP_ERK8_FEHLBERG},
        {8, BP_ERK8_PRINCE_DORMAND}};
    for (size_t k = 0; k < sizeof v / sizeof v[0]; ++k) {
        ARKodeButcherTable B = NULL;
        if (bp_erk_table_create(v[k].order, v[k].pair, &B)) {
            CHECK("table created", 0);
            continue;
        }
        const char *name = bp_erk_table_name(v[k].order, v[k].pair);
        double beta = bp_erk_beta(B), grow = first_growth(B), kept = 0.0;
        int stages = 0;
        char what_kept[160];
        snprintf(what_kept, sizeof what_kept, "%s: bp_erk_pair_limit is the scan's beta bit "
                 "for bit and the table's stages", name);
        CHECK(what_kept, bp_erk_pair_limit(v[k].order, v[k].pair, &kept, &stages) == 0 &&
                             kept == beta && stages == B->stages);
        printf("     %-22s beta %.3f, first growth at %.3f\n", name, beta, grow);
        char what[160];
        if (v[k].pair == BP_ERK8_FEHLBERG || v[k].order != 8) {
            snprintf(what, sizeof what, "%s: beta where |R| first exceeds 1", name);
            CHECK(what, beta == grow);
        } else {
            double peak = 0.0, y_dip = 0.0;
            for (double y = 1e-3; y < beta; y += 1e-3) {
                double r = bp_erk_amplification(B, y);
                peak = fmax(peak, r - 1.0);
                if (y_dip == 0.0 && r < 1.0 - 1e-12)
                    y_dip = y;
            }
            printf("     amplitude error up to %.2e, decay from y = %.3f\n", peak, y_dip);
            CHECK("Prince-Dormand grows first (its amplitude error)", grow < 1.0);
            CHECK_ABS("that growth stays below 1e-7 per step", peak, 0.0, 1e-7);
            int ok = 1;
            for (double y = y_dip; y <= beta; y += 1e-3)
                ok &= bp_erk_amplification(B, y) <= 1.0 + 1e-12;
            CHECK("|R| <= 1 from the decay to beta", y_dip > 0.0 && ok);
            CHECK("|R| > 1 just beyond beta", bp_erk_amplification(B, beta + 2e-3) > 1.0 + 1e-12);
            CHECK("beta within its 13 stages and above Fehlberg's", beta > 2.5 && beta < 13.0);
        }
        ARKodeButcherTable_Free(B);
    }
}

int main(void)
{
    bp_check_begin("erktable");
    SUNContext ctx;
    if (SUNContext_Create(NULL, &ctx)) {
        CHECK("SUNContext", 0);
        return bp_check_end();
    }
    test_orders(ctx);
    test_row_sums();
    test_beta();
    SUNContext_Free(&ctx);
    return bp_check_end();
}
