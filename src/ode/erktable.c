/* erktable.c - the Runge-Kutta pairs of the erk method (erktable.h, docs/solvers.md "The
 * erk pairs").
 *
 * Order 8 is by default the pair of P. J. Prince and J. R. Dormand, "High order embedded
 * Runge-Kutta formulae", J. Comput. Appl. Math. 7 (1981) 67-75, RK8(7)13M: 13 stages,
 * an 8th-order solution with a 7th-order embedding, coefficients as the paper prints
 * them (rational approximations, exact to about 1e-18).  ARKODE 6.4 ships no 8th-order
 * table but Fehlberg 13-7-8; at equal error Prince-Dormand takes 10-25 % fewer
 * right-hand sides on the linear and coupled models (docs/bench.md, "erk: the order-8
 * pair").  tests/test_erktable.c measures the order of every pair's solution and
 * embedding on a nonlinear system with an exact solution. */
#include "ode/erktable.h"

#include <complex.h>
#include <math.h>

enum { PD_STAGES = 13 };

/* the nodes c_i */
static const double pd_c[PD_STAGES] = {
    0.0, 1.0 / 18, 1.0 / 12, 1.0 / 8, 5.0 / 16, 3.0 / 8, 59.0 / 400, 93.0 / 200,
    5490023248.0 / 9719169821.0, 13.0 / 20, 1201146811.0 / 1299019798.0, 1.0, 1.0};

/* the non-zero a_ij, row by row (the columns 1 and 2 vanish from row 3 on) */
static const struct { int i, j; double a; } pd_a[] = {
    {1, 0, 1.0 / 18},
    {2, 0, 1.0 / 48}, {2, 1, 1.0 / 16},
    {3, 0, 1.0 / 32}, {3, 2, 3.0 / 32},
    {4, 0, 5.0 / 16}, {4, 2, -75.0 / 64}, {4, 3, 75.0 / 64},
    {5, 0, 3.0 / 80}, {5, 3, 3.0 / 16}, {5, 4, 3.0 / 20},
    {6, 0, 29443841.0 / 614563906.0}, {6, 3, 77736538.0 / 692538347.0},
    {6, 4, -28693883.0 / 1125000000.0}, {6, 5, 23124283.0 / 1800000000.0},
    {7, 0, 16016141.0 / 946692911.0}, {7, 3, 61564180.0 / 158732637.0},
    {7, 4, 22789713.0 / 633445777.0}, {7, 5, 545815736.0 / 2771057229.0},
    {7, 6, -180193667.0 / 1043307555.0},
    {8, 0, 39632708.0 / 573591083.0}, {8, 3, -433636366.0 / 683701615.0},
    {8, 4, -421739975.0 / 2616292301.0}, {8, 5, 100302831.0 / 723423059.0},
    {8, 6, 790204164.0 / 839813087.0}, {8, 7, 800635310.0 / 3783071287.0},
    {9, 0, 246121993.0 / 1340847787.0}, {9, 3, -37695042795.0 / 15268766246.0},
    {9, 4, -309121744.0 / 1061227803.0}, {9, 5, -12992083.0 / 490766935.0},
    {9, 6, 6005943493.0 / 2108947869.0}, {9, 7, 393006217.0 / 1396673457.0},
    {9, 8, 123872331.0 / 1001029789.0},
    {10, 0, -1028468189.0 / 846180014.0}, {10, 3, 8478235783.0 / 508512852.0},
    {10, 4, 1311729495.0 / 1432422823.0}, {10, 5, -10304129995.0 / 1701304382.0},
    {10, 6, -48777925059.0 / 3047939560.0}, {10, 7, 15336726248.0 / 1032824649.0},
    {10, 8, -45442868181.0 / 3398467696.0}, {10, 9, 3065993473.0 / 597172653.0},
    {11, 0, 185892177.0 / 718116043.0}, {11, 3, -3185094517.0 / 667107341.0},
    {11, 4, -477755414.0 / 1098053517.0}, {11, 5, -703635378.0 / 230739211.0},
    {11, 6, 5731566787.0 / 1027545527.0}, {11, 7, 5232866602.0 / 850066563.0},
    {11, 8, -4093664535.0 / 808688257.0}, {11, 9, 3962137247.0 / 1805957418.0},
    {11, 10, 65686358.0 / 487910083.0},
    {12, 0, 403863854.0 / 491063109.0}, {12, 3, -5068492393.0 / 434740067.0},
    {12, 4, -411421997.0 / 543043805.0}, {12, 5, 652783627.0 / 914296604.0},
    {12, 6, 11173962825.0 / 925320556.0}, {12, 7, -13158990841.0 / 6184727034.0},
    {12, 8, 3936647629.0 / 1978049680.0}, {12, 9, -160528059.0 / 685178525.0},
    {12, 10, 248638103.0 / 1413531060.0}};

/* the 8th-order weights b_i (the solution) and the 7th-order ones (the embedding) */
static const double pd_b[PD_STAGES] = {
    14005451.0 / 335480064.0, 0.0, 0.0, 0.0, 0.0, -59238493.0 / 1068277825.0,
    181606767.0 / 758867731.0, 561292985.0 / 797845732.0, -1041891430.0 / 1371343529.0,
    760417239.0 / 1151165299.0, 118820643.0 / 751138087.0, -528747749.0 / 2220607170.0,
    1.0 / 4};
static const double pd_d[PD_STAGES] = {
    13451932.0 / 455176623.0, 0.0, 0.0, 0.0, 0.0, -808719846.0 / 976000145.0,
    1757004468.0 / 5645159321.0, 656045339.0 / 265891186.0, -3867574721.0 / 1518517206.0,
    465885868.0 / 322736535.0, 53011238.0 / 667516719.0, 2.0 / 45, 0.0};

static ARKodeButcherTable prince_dormand(void)
{
    double A[PD_STAGES * PD_STAGES] = {0.0};
    for (size_t k = 0; k < sizeof pd_a / sizeof pd_a[0]; ++k)
        A[pd_a[k].i * PD_STAGES + pd_a[k].j] = pd_a[k].a;
    /* ARKODE copies the arrays; its prototype takes them as non-const */
    double c[PD_STAGES], b[PD_STAGES], d[PD_STAGES];
    for (int i = 0; i < PD_STAGES; ++i) {
        c[i] = pd_c[i];
        b[i] = pd_b[i];
        d[i] = pd_d[i];
    }
    return ARKodeButcherTable_Create(PD_STAGES, 8, 7, c, A, b, d);
}

/* 1 when the last stage of B is the step's solution (the last row of A equals b), so its
 * derivative is the next step's first (first same as last) */
static int is_fsal(ARKodeButcherTable B)
{
    int s = B->stages;
    for (int j = 0; j < s; ++j)
        if (B->A[s - 1][j] != B->b[j])
            return 0;
    return 1;
}

/* Contract: after it, ERKStep evaluates the derivative at each step's new point instead
 * of reusing the last stage's.  Why: ARKODE 6.4's ERKStep takes a last node c_s = 1 (to
 * within 1e-10) as "first same as last" and copies the last stage's derivative into the
 * next step's first stage and the dense output's end slope, also when the last stage is
 * not the solution (Fehlberg 13-7-8, Verner 8-5-6, Prince-Dormand: their last row of A
 * is not b).  Every step then starts from a wrong slope: measured order 6.9, 1.6 and 5.4
 * instead of 8, 6 and 8 (tests/test_erktable.c, Kepler's problem at eccentricity 0.6).  Moving c_s to 1 - 2e-10, past that
 * test, makes ARKODE evaluate f at (t_n+1, y_n+1) (one more evaluation per step, the
 * correct count); the last stage's time moves by 2e-10 h, which changes the step by
 * about b_s 2e-10 h^2 |df/dt|, far below round-off for the steps bpsim takes
 * (docs/solvers.md "The erk pairs"). */
static void force_end_slope(ARKodeButcherTable B)
{
    int s = B->stages;
    if (s > 1 && B->c[s - 1] == 1.0 && !is_fsal(B))
        B->c[s - 1] = 1.0 - 2e-10;
}

int bp_erk_table_create(int order, bp_erk_pair8 pair8, ARKodeButcherTable *out)
{
    *out = NULL;
    switch (order) {
    case 8:
        if (pair8 == BP_ERK8_PRINCE_DORMAND)
            *out = prince_dormand();
        else if (pair8 == BP_ERK8_FEHLBERG)
            *out = ARKodeButcherTable_LoadERK(ARKODE_FEHLBERG_13_7_8);
        break;
    /* at 6 and 4 the pair with the fewest stages ARKODE ships */
    case 6: *out = ARKodeButcherTable_LoadERK(ARKODE_VERNER_8_5_6); break;
    case 4: *out = ARKodeButcherTable_LoadERK(ARKODE_ZONNEVELD_5_3_4); break;
    default: break;
    }
    if (!*out)
        return -1;
    force_end_slope(*out);
    return 0;
}

const char *bp_erk_table_name(int order, bp_erk_pair8 pair8)
{
    switch (order) {
    case 8:
        return pair8 == BP_ERK8_PRINCE_DORMAND ? "prince-dormand-13-7-8"
               : pair8 == BP_ERK8_FEHLBERG     ? "fehlberg-13-7-8"
                                               : NULL;
    case 6: return "verner-8-5-6";
    case 4: return "zonneveld-5-3-4";
    default: return NULL;
    }
}

double bp_erk_amplification(ARKodeButcherTable B, double y)
{
    if (B->stages > 32)
        return -1.0;
    double complex z = I * y, k[32], sum = 0.0;
    for (int i = 0; i < B->stages; ++i) {
        double complex a = 0.0;
        for (int j = 0; j < i; ++j)
            a += B->A[i][j] * k[j];
        k[i] = 1.0 + z * a;
        sum += B->b[i] * k[i];
    }
    return cabs(1.0 + z * sum);
}

/* the scan's step in y */
#define BETA_SCAN_DY 1e-3

double bp_erk_beta(ARKodeButcherTable B)
{
    /* 1e-12: beyond the round-off of |R| near 1; 20: above every pair's limit */
    const double tol = 1e-12, dy = BETA_SCAN_DY, y_max = 20.0;
    double y = 0.0, r = 1.0;
    while (y < y_max && fabs((r = bp_erk_amplification(B, y + dy)) - 1.0) <= tol)
        y += dy;
    if (y < y_max && r > 1.0 + tol) {
        /* a growing start is the amplitude error: skip to where the decay begins (a pair
         * that never decays is unstable from where it first grew) */
        double y_grow = y;
        while (y < y_max && bp_erk_amplification(B, y + dy) >= 1.0 - tol)
            y += dy;
        if (y >= y_max)
            return y_grow;
    }
    while (y < y_max && bp_erk_amplification(B, y + dy) <= 1.0 + tol)
        y += dy;
    return y;
}

/* Each pair's stages and the number of scan steps bp_erk_beta takes to its beta
 * (tests/test_erktable.c checks both against the tables and the scan).  The scan costs
 * 0.1-0.4 ms; every erk or auto run needs the limit (the step's cap and the method
 * estimate), a sweep point once more per run. */
static const struct {
    int order;
    bp_erk_pair8 pair8;
    int stages, beta_steps;
} pair_limits[] = {
    {8, BP_ERK8_PRINCE_DORMAND, 13, 3702},
    {8, BP_ERK8_FEHLBERG, 13, 2365},
    {6, BP_ERK8_PRINCE_DORMAND, 8, 1306},
    {4, BP_ERK8_PRINCE_DORMAND, 5, 2828},
};

int bp_erk_pair_limit(int order, bp_erk_pair8 pair8, double *beta, int *stages)
{
    for (size_t k = 0; k < sizeof pair_limits / sizeof pair_limits[0]; ++k)
        if (pair_limits[k].order == order && (order != 8 || pair_limits[k].pair8 == pair8)) {
            /* the scan's own sum of its steps, so that beta is bp_erk_beta's bit for bit */
            double y = 0.0;
            for (int i = 0; i < pair_limits[k].beta_steps; ++i)
                y += BETA_SCAN_DY;
            *beta = y;
            *stages = pair_limits[k].stages;
            return 0;
        }
    return -1;
}
