/* gravmodes.c - flexural eigenset of the beam under its own weight (docs/gravity.md §3).
 *
 * Basis.  With s = 2x/lb - 1, the curvature of basis function k is a Legendre polynomial,
 * phi_k'' = (4/lb^2) P_k(s), and phi_k', phi_k are its integrals from the clamp:
 *     phi_k'  = (2/lb) I1_k(s),  I1_k = int_{-1}^s P_k = (P_{k+1} - P_{k-1})/(2k+1), I1_0 = 1+s
 *     phi_k   =        I2_k(s),  I2_k = int_{-1}^s I1_k = (I1_{k+1} - I1_{k-1})/(2k+1),
 *                                I2_0 = (1+s)^2/2.
 * So w(0) = w'(0) = 0 hold exactly; the free-end conditions (w''(lb) = 0, end shear with
 * T w') and the pendulum's are natural conditions of the energy (docs/gravity.md §2).  The
 * eigenfunctions are entire functions, so the Ritz values converge faster than any power.
 *
 * Matrices, in units EI/lb^3 (stiffness) and mb lb (mass), unknowns c_0..c_{N-1} (m) and
 * the pendulum mass yp (m):
 *     Kb_kk = 16/(2k+1)                      (Legendre orthogonality: diagonal)
 *     Kg_ik = 2 int_{-1}^{1} t(s) I1_i I1_k ds,  t = T lb^2/EI = +-(P + gamma (1 - x/lb))
 *     spring kp = P lb/lc on (yp - w(lb)), w(lb) = 2 c_0 - (2/3) c_1  (I2_k(1) = 0, k >= 2)
 *     M_ik = (1/2) int I2_i I2_k ds,  M_yy = mp/(mb lb)
 * with P = mp g lb^2/EI and gamma = mb g lb^3/EI; Gauss-Legendre with N + 2 points is exact.
 * The eigenvalue lambda = omega^2 mb lb^4/EI; we solve M v = mu K v, mu = 1/lambda, because
 * K (diagonal bending plus a bounded geometric part) is the well-conditioned matrix that
 * dsygvx factors, while M's condition number grows like N^4; the largest mu are the wanted
 * lowest modes.  Each lambda is then recomputed as the Rayleigh quotient of its vector
 * (error quadratic in the vector's). */
#include "modes/gravmodes.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_BASIS 400

int bp_gravmodes_basis_size(const bp_flex_params *p, int n)
{
    /* Mode n oscillates like sin(k x / lb), k ~ pi n: 2n + 20 Legendre terms resolve it to
     * round-off.  Tension adds a layer of width lb (gamma + P)^(-1/2) at the clamp, which a
     * polynomial of degree ~ (gamma + P)^(1/4) resolves (the nodes crowd the ends like
     * 1/N^2).  Measured margins: tests/test_gravmodes.c. */
    const double L = p->length_m, EI = p->EI_Nm2, g = p->g_m_s2;
    double load = p->mass_per_length_kg_m * g * L * L * L / EI;
    if (p->pendulum)
        load += p->mass_kg * g * L * L / EI;
    double extra = p->gravity == BP_GRAVITY_NONE ? 0.0 : 2.0 * ceil(pow(load, 0.25));
    double nb = 2.0 * n + 20.0 + extra;
    return isfinite(nb) && nb <= MAX_BASIS ? (int)nb : -1;
}

/* Gauss-Legendre nodes s and weights w on [-1, 1]: Newton on P_q from Tricomi's guess. */
static void gauss_legendre(int q, double *s, double *w)
{
    for (int i = 0; i < (q + 1) / 2; ++i) {
        double x = cos(M_PI * (i + 0.75) / (q + 0.5)), dp = 1.0;
        for (int it = 0; it < 100; ++it) {
            double p0 = 1.0, p1 = x;
            for (int k = 2; k <= q; ++k) {
                double p2 = ((2.0 * k - 1.0) * x * p1 - (k - 1.0) * p0) / k;
                p0 = p1;
                p1 = p2;
            }
            dp = q * (x * p1 - p0) / (x * x - 1.0);
            double dx = p1 / dp;
            x -= dx;
            if (fabs(dx) < 1e-16)
                break;
        }
        s[i] = -x;
        s[q - 1 - i] = x;
        w[i] = w[q - 1 - i] = 2.0 / ((1.0 - x * x) * dp * dp);
    }
}

/* P_0..P_top at s. */
static void legendre_all(double s, int top, double *P)
{
    P[0] = 1.0;
    if (top >= 1)
        P[1] = s;
    for (int k = 1; k < top; ++k)
        P[k + 1] = ((2.0 * k + 1.0) * s * P[k] - k * P[k - 1]) / (k + 1.0);
}

/* I1_k and I2_k, k = 0..N-1, at s (P: scratch of N + 2). */
static void basis_at(double s, int N, double *P, double *I1, double *I2)
{
    legendre_all(s, N + 1, P);
    double I1N = 0.0;                             /* I1_N, needed by I2_{N-1} */
    for (int k = 0; k <= N; ++k) {
        double v = k == 0 ? 1.0 + s : (P[k + 1] - P[k - 1]) / (2.0 * k + 1.0);
        if (k < N)
            I1[k] = v;
        else
            I1N = v;
    }
    for (int k = 0; k < N; ++k) {
        double up = k + 1 < N ? I1[k + 1] : I1N;
        I2[k] = k == 0 ? 0.5 * (1.0 + s) * (1.0 + s) : (up - I1[k - 1]) / (2.0 * k + 1.0);
    }
}

/* Dimensionless tension t(s) = T lb^2 / EI. */
static double tension(int gravity, double P, double gamma, double s)
{
    double t = P + gamma * (1.0 - 0.5 * (1.0 + s));
    if (gravity == BP_GRAVITY_STANDING)
        return -t;
    return gravity == BP_GRAVITY_HANGING ? t : 0.0;
}

typedef struct {
    int N, nt, pend;
    double P, gamma, kp, mp_hat;
    double *K, *M;          /* nt x nt, column-major, full */
} gm_system;

static void gm_system_free(gm_system *S)
{
    free(S->K);
    free(S->M);
}

/* Assemble K and M (the header comment).  The static stability problem leaves Kb out
 * (static = 1) and the pendulum unknown too: yp = w(lb) minimises the spring energy, so
 * only the tip load mp g remains, through the tension. */
static int assemble(const bp_flex_params *p, int N, int static_problem, gm_system *S)
{
    const double L = p->length_m, EI = p->EI_Nm2, mb = p->mass_per_length_kg_m;
    const int with_bending = !static_problem;
    S->N = N;
    S->pend = p->pendulum != 0 && !static_problem;
    S->nt = N + S->pend;
    S->gamma = mb * p->g_m_s2 * L * L * L / EI;
    S->P = p->pendulum || p->tip_weight ? p->mass_kg * p->g_m_s2 * L * L / EI : 0.0;
    S->kp = S->P * L / p->cable_length_m;
    S->mp_hat = S->pend ? p->mass_kg / (mb * L) : 0.0;
    const int nt = S->nt, q = N + 2;
    S->K = calloc((size_t)nt * nt, sizeof(double));
    S->M = calloc((size_t)nt * nt, sizeof(double));
    double *buf = malloc((size_t)(2 * q + 3 * N + 2) * sizeof(double));
    if (!S->K || !S->M || !buf) {
        free(buf);
        return -1;
    }
    double *qs = buf, *qw = buf + q, *P = qw + q, *I1 = P + N + 2, *I2 = I1 + N;
    gauss_legendre(q, qs, qw);
    for (int g = 0; g < q; ++g) {
        basis_at(qs[g], N, P, I1, I2);
        double wt = 2.0 * qw[g] * tension(p->gravity, S->P, S->gamma, qs[g]);
        double wm = 0.5 * qw[g];
        for (int k = 0; k < N; ++k)
            for (int i = 0; i <= k; ++i) {
                S->K[i + (size_t)k * nt] += wt * I1[i] * I1[k];
                S->M[i + (size_t)k * nt] += wm * I2[i] * I2[k];
            }
    }
    free(buf);
    for (int k = 0; with_bending && k < N; ++k)
        S->K[k + (size_t)k * nt] += 16.0 / (2.0 * k + 1.0);
    if (S->pend) {
        const double e[2] = {2.0, -2.0 / 3.0};        /* w(lb) = sum c_k I2_k(1) */
        const int y = N;
        for (int k = 0; k < 2; ++k) {
            for (int i = 0; i <= k; ++i)
                S->K[i + (size_t)k * nt] += S->kp * e[i] * e[k];
            S->K[k + (size_t)y * nt] -= S->kp * e[k];
        }
        S->K[y + (size_t)y * nt] += S->kp;
        S->M[y + (size_t)y * nt] = S->mp_hat;
    }
    for (int k = 0; k < nt; ++k)                    /* mirror the upper triangle */
        for (int i = 0; i < k; ++i) {
            S->K[k + (size_t)i * nt] = S->K[i + (size_t)k * nt];
            S->M[k + (size_t)i * nt] = S->M[i + (size_t)k * nt];
        }
    return 0;
}

/* v^T A v for a full symmetric nt x nt A. */
static double quad_form(const double *A, const double *v, int nt)
{
    double s = 0.0;
    for (int k = 0; k < nt; ++k) {
        double r = 0.0;
        for (int i = 0; i < nt; ++i)
            r += A[i + (size_t)k * nt] * v[i];
        s += r * v[k];
    }
    return s;
}

/* Legendre series algebra: b = int_{-1}^s a (len + 1 terms), b = da/ds (len - 1 terms). */
static void series_integral(const double *a, int len, double *b)
{
    memset(b, 0, (size_t)(len + 1) * sizeof(double));
    b[0] += a[0];
    b[1] += a[0];
    for (int n = 1; n < len; ++n) {
        b[n + 1] += a[n] / (2.0 * n + 1.0);
        b[n - 1] -= a[n] / (2.0 * n + 1.0);
    }
}

static void series_derivative(const double *a, int len, double *b)
{
    /* b_{n-1} = (2n - 1)(a_n + b_{n+1}/(2n + 3)), from (2n+1) P_n = P'_{n+1} - P'_{n-1} */
    double next = 0.0, next2 = 0.0;       /* b_n, b_{n+1} */
    for (int n = len - 1; n >= 1; --n) {
        double bn1 = (2.0 * n - 1.0) * (a[n] + next2 / (2.0 * n + 3.0));
        b[n - 1] = bn1;
        next2 = next;
        next = bn1;
    }
}

static double series_eval(const double *a, int len, double s)
{
    double p0 = 1.0, p1 = s, sum = a[0] + (len > 1 ? a[1] * s : 0.0);
    for (int k = 1; k + 1 < len; ++k) {
        double p2 = ((2.0 * k + 1.0) * s * p1 - k * p0) / (k + 1.0);
        sum += a[k + 1] * p2;
        p0 = p1;
        p1 = p2;
    }
    return sum;
}

double bp_gravmodes_psi(const bp_flexmodes *m, int j, double x_m, int k)
{
    double s = 2.0 * x_m / m->p.length_m - 1.0;
    return series_eval(m->leg + (size_t)(4 * j + k) * m->nleg, m->nleg, s);
}

/* The four series of one mode from its curvature coefficients c (N terms). */
static void mode_series(const double *c, int N, double L, double *leg, int nleg)
{
    double *s0 = leg, *s1 = leg + nleg, *s2 = leg + 2 * nleg, *s3 = leg + 3 * nleg;
    memset(leg, 0, (size_t)4 * nleg * sizeof(double));
    for (int k = 0; k < N; ++k)
        s2[k] = 4.0 / (L * L) * c[k];
    series_integral(s2, N, s1);
    series_integral(s1, N + 1, s0);
    for (int k = 0; k < N + 2; ++k) {
        s1[k] *= 0.5 * L;
        s0[k] *= 0.25 * L * L;
    }
    series_derivative(s2, N, s3);
    for (int k = 0; k < N - 1; ++k)
        s3[k] *= 2.0 / L;
}

/* max |psi_j| on [0, L] for every mode of m (series in m->leg, not yet scaled): dense
 * sampling with one Legendre table per sample point shared by all modes, then Newton on
 * psi_j' = 0 from each mode's best sample (dx = -psi'/psi'', ds = 2 dx / L). */
static int all_max_abs(const bp_flexmodes *m, double L, double *best)
{
    const int nleg = m->nleg, ns = 2 * nleg + 32;
    double *P = malloc((size_t)nleg * sizeof(double));
    int *ib = calloc((size_t)m->n, sizeof(int));
    if (!P || !ib) {
        free(P);
        free(ib);
        return -1;
    }
    for (int j = 0; j < m->n; ++j)
        best[j] = -1.0;
    for (int i = 0; i <= ns; ++i) {
        legendre_all(-1.0 + 2.0 * i / ns, nleg - 1, P);
        for (int j = 0; j < m->n; ++j) {
            const double *a = m->leg + (size_t)4 * j * nleg;
            double v = 0.0;
            for (int k = 0; k < nleg; ++k)
                v += a[k] * P[k];
            if (fabs(v) > best[j]) {
                best[j] = fabs(v);
                ib[j] = i;
            }
        }
    }
    for (int j = 0; j < m->n; ++j) {
        if (ib[j] == 0 || ib[j] == ns)
            continue;
        const double *leg = m->leg + (size_t)4 * j * nleg;
        const double *s1 = leg + nleg, *s2 = leg + 2 * nleg;
        double s = -1.0 + 2.0 * ib[j] / ns, h = 2.0 / ns;
        for (int it = 0; it < 30; ++it) {
            double d2 = series_eval(s2, nleg, s);
            if (d2 == 0.0)
                break;
            double ds = -2.0 / L * series_eval(s1, nleg, s) / d2;
            if (fabs(ds) > h)
                break;
            s += ds;
            if (fabs(ds) < 1e-15)
                break;
        }
        if (s >= -1.0 && s <= 1.0)
            best[j] = fmax(best[j], fabs(series_eval(leg, nleg, s)));
    }
    free(P);
    free(ib);
    return 0;
}

/* The n largest mu of M v = mu K v (the n lowest modes), vectors in Z (nt x n, column n-1
 * is the lowest mode).  Returns 0, -2 when K is not positive definite (buckled), -1. */
static int solve_lowest(const gm_system *S, int n, double *mu, double *Z)
{
    const int nt = S->nt;
    double *A = malloc((size_t)nt * nt * sizeof(double));
    double *B = malloc((size_t)nt * nt * sizeof(double));
    double *wall = malloc((size_t)nt * sizeof(double));
    lapack_int *ifail = malloc((size_t)nt * sizeof(lapack_int));
    int rc = -1;
    if (A && B && wall && ifail) {
        memcpy(A, S->M, (size_t)nt * nt * sizeof(double));
        memcpy(B, S->K, (size_t)nt * nt * sizeof(double));
        lapack_int found = 0;
        lapack_int info = LAPACKE_dsygvx(LAPACK_COL_MAJOR, 1, 'V', 'I', 'U', nt, A, nt, B,
                                         nt, 0.0, 0.0, nt - n + 1, nt,
                                         2.0 * LAPACKE_dlamch('S'), &found, wall, Z, nt,
                                         ifail);
        if (info > nt)
            rc = -2;                 /* leading minor of K not positive definite */
        else if (info == 0 && found == n) {
            memcpy(mu, wall, (size_t)n * sizeof(double));
            rc = 0;
        }
    }
    free(A);
    free(B);
    free(wall);
    free(ifail);
    return rc;
}

/* Fill mode j of m from its Ritz vector v (scaled in place; its series already in m->leg,
 * max |psi_j| = maxabs). */
static int fill_mode(bp_flexmodes *m, const gm_system *S, int j, double *v, double maxabs)
{
    const bp_flex_params *p = &m->p;
    const double L = p->length_m, mb = p->mass_per_length_kg_m, EI = p->EI_Nm2;
    const int nt = S->nt, N = S->N;
    double lam = quad_form(S->K, v, nt) / quad_form(S->M, v, nt);
    double *leg = m->leg + (size_t)4 * j * m->nleg;
    double sf = 1.0 / maxabs;
    if (series_eval(leg + 2 * m->nleg, m->nleg, -1.0) < 0.0)
        sf = -sf;                                  /* psi''(0) > 0, as the closed form */
    for (int i = 0; i < 4 * m->nleg; ++i)
        leg[i] *= sf;
    for (int i = 0; i < nt; ++i)
        v[i] *= sf;
    const double mp = S->pend ? p->mass_kg : 0.0;
    m->omega_rad_s[j] = sqrt(lam * EI / (mb * L * L * L * L));
    m->w_tilde[j] = m->omega_rad_s[j] / m->omega_o_rad_s;
    m->kappa[j] = m->kappa_o * sqrt(m->w_tilde[j]);
    m->scale[j] = fabs(sf);
    m->psi_tip[j] = series_eval(leg, m->nleg, 1.0);
    m->Y_m[j] = S->pend ? v[N] : 0.0;
    m->Njj_kg[j] = mb * L * quad_form(S->M, v, nt);
    m->Nbj_paper_kg[j] = mb * L * leg[0];          /* int_0^L psi dx = L a_0 */
    m->Nbj_kg[j] = m->Nbj_paper_kg[j] + mp * m->Y_m[j];
    if (!(lam > 0) || !isfinite(m->omega_rad_s[j]) || !(m->omega_rad_s[j] > 0) ||
        !isfinite(m->Njj_kg[j]) || !(m->Njj_kg[j] > 0) || !isfinite(m->Nbj_kg[j]) ||
        !isfinite(m->Y_m[j]) || !isfinite(sf))
        return -1;
    return 0;
}

static int params_ok(const bp_flex_params *p)
{
    return p && p->EI_Nm2 > 0 && isfinite(p->EI_Nm2) && p->length_m > 0 &&
           isfinite(p->length_m) && p->mass_per_length_kg_m > 0 &&
           isfinite(p->mass_per_length_kg_m) && p->cable_length_m > 0 &&
           isfinite(p->cable_length_m) && p->g_m_s2 > 0 && isfinite(p->g_m_s2) &&
           (!(p->pendulum || p->tip_weight) || (p->mass_kg > 0 && isfinite(p->mass_kg))) &&
           p->gravity >= BP_GRAVITY_NONE && p->gravity <= BP_GRAVITY_STANDING;
}

int bp_gravmodes_create(const bp_flex_params *p, int n, int nbasis, bp_flexmodes **out)
{
    *out = NULL;
    if (!params_ok(p) || n < 1)
        return -1;
    int N = nbasis > 0 ? nbasis : bp_gravmodes_basis_size(p, n);
    if (N > MAX_BASIS || N < n + 2)
        return -1;
    gm_system S = {0};
    bp_flexmodes *m = bp_flexmodes_alloc(n);
    int rc = m ? assemble(p, N, 0, &S) : -1;
    double *mu = malloc((size_t)n * sizeof(double));
    double *Z = malloc((size_t)(N + 1) * n * sizeof(double));
    if (!rc && (!mu || !Z || !(m->leg = calloc((size_t)4 * n * (N + 2), sizeof(double)))))
        rc = -1;
    if (!rc) {
        m->p = *p;
        m->nleg = N + 2;
        m->omega_o_rad_s = sqrt(p->g_m_s2 / p->cable_length_m);
        m->kappa_o = p->length_m * pow(p->mass_per_length_kg_m * m->omega_o_rad_s *
                                       m->omega_o_rad_s / p->EI_Nm2, 0.25);
        m->mu_r = p->pendulum ? p->mass_per_length_kg_m * p->length_m / p->mass_kg
                              : INFINITY;
        m->gamma = S.gamma;
        m->tip_load = S.P;
        rc = solve_lowest(&S, n, mu, Z);
    }
    for (int j = 0; !rc && j < n; ++j)
        mode_series(Z + (size_t)(n - 1 - j) * S.nt, N, p->length_m,
                    m->leg + (size_t)4 * j * m->nleg, m->nleg);
    if (!rc)
        rc = all_max_abs(m, p->length_m, mu);     /* mu is free again: reused for max|psi| */
    for (int j = 0; !rc && j < n; ++j)
        rc = fill_mode(m, &S, j, Z + (size_t)(n - 1 - j) * S.nt, mu[j]);
    gm_system_free(&S);
    free(mu);
    free(Z);
    if (rc) {
        bp_flexmodes_free(m);
        return rc;
    }
    *out = m;
    return 0;
}

int bp_gravmodes_critical_EI(const bp_flex_params *p, double *EI_crit_Nm2)
{
    /* Stable iff EI Kb + Kg > 0 (docs/gravity.md §4).  Kb = D is diagonal and Kg scales
     * like 1/EI in these units, so EI_crit = EI lambda_max(-D^-1/2 Kg D^-1/2). */
    *EI_crit_Nm2 = 0.0;
    if (!params_ok(p))
        return -1;
    if (p->gravity != BP_GRAVITY_STANDING)
        return 0;
    const int N = 32;            /* the buckling mode is smooth: converged to round-off */
    gm_system S = {0};
    double *ev = malloc(N * sizeof(double));
    int rc = ev ? assemble(p, N, 1, &S) : -1;
    for (int k = 0; !rc && k < N; ++k)
        for (int i = 0; i < N; ++i)
            S.K[i + (size_t)k * N] *= -1.0 / sqrt(16.0 / (2.0 * i + 1.0) *
                                                  16.0 / (2.0 * k + 1.0));
    if (!rc && LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'U', N, S.K, N, ev) != 0)
        rc = -1;
    if (!rc)
        *EI_crit_Nm2 = fmax(0.0, ev[N - 1]) * p->EI_Nm2;
    free(ev);
    gm_system_free(&S);
    return rc;
}
