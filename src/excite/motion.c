/* motion.c - a base motion as an exact piecewise polynomial (motion.h,
 * docs/base-motion.md §2): the knots, their exact integration, the baseline correction,
 * evaluation and the list of places where the integrator must stop. */
#include "excite/motion.h"
#include "io/status.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static bp_motion *motion_alloc(long n)
{
    bp_motion *m = calloc(1, sizeof *m);
    if (!m)
        return NULL;
    m->n = n;
    m->t_s = calloc((size_t)n, sizeof(double));
    m->f_m = calloc((size_t)n, sizeof(double));
    m->v_m_s = calloc((size_t)n, sizeof(double));
    m->a_m_s2 = calloc((size_t)n, sizeof(double));
    m->j_m_s3 = calloc((size_t)n, sizeof(double));
    if (!m->t_s || !m->f_m || !m->v_m_s || !m->a_m_s2 || !m->j_m_s3) {
        bp_motion_free(m);
        return NULL;
    }
    m->format = m->quantity = m->baseline_name = "";
    return m;
}

void bp_motion_free(bp_motion *m)
{
    if (!m)
        return;
    free(m->t_s);
    free(m->f_m);
    free(m->v_m_s);
    free(m->a_m_s2);
    free(m->j_m_s3);
    free(m);
}

/* f and f' at every knot from f(0) = 0, f'(0) = v0 and the piecewise-linear f'' (exact
 * integration: f' quadratic, f cubic on each interval); then the peaks of f' and f''. */
static void integrate(bp_motion *m, double v0)
{
    m->f_m[0] = 0.0;
    m->v_m_s[0] = v0;
    m->j_m_s3[m->n - 1] = 0.0;
    m->a_m_s2[m->n - 1] = 0.0;     /* after the last knot the base coasts */
    double pv = fabs(v0), pa = 0.0;
    for (long k = 0; k + 1 < m->n; ++k) {
        double h = m->t_s[k + 1] - m->t_s[k], a = m->a_m_s2[k], j = m->j_m_s3[k];
        double v = m->v_m_s[k];
        m->f_m[k + 1] = m->f_m[k] + h * (v + h * (a / 2.0 + h * j / 6.0));
        m->v_m_s[k + 1] = v + h * (a + h * j / 2.0);
        pa = fmax(pa, fmax(fabs(a), fabs(a + j * h)));
        pv = fmax(pv, fabs(m->v_m_s[k + 1]));
        if (j != 0.0) {            /* f' has an extremum inside where f'' = 0 */
            double tau = -a / j;
            if (tau > 0.0 && tau < h)
                pv = fmax(pv, fabs(v + tau * (a + tau * j / 2.0)));
        }
    }
    m->peak_v_m_s = pv;
    m->peak_a_m_s2 = pa;
}

/* Solve the n x n system A x = b (n <= 3) by Gaussian elimination with pivoting.
 * Returns 0, or -1 when singular. */
static int solve_small(int n, double A[3][3], double b[3], double x[3])
{
    for (int c = 0; c < n; ++c) {
        int p = c;
        for (int r = c + 1; r < n; ++r)
            if (fabs(A[r][c]) > fabs(A[p][c])) p = r;
        if (!(fabs(A[p][c]) > 0.0))
            return -1;
        for (int k = 0; k < n; ++k) { double s = A[c][k]; A[c][k] = A[p][k]; A[p][k] = s; }
        double s = b[c]; b[c] = b[p]; b[p] = s;
        for (int r = c + 1; r < n; ++r) {
            double f = A[r][c] / A[c][c];
            for (int k = c; k < n; ++k) A[r][k] -= f * A[c][k];
            b[r] -= f * b[c];
        }
    }
    for (int r = n - 1; r >= 0; --r) {
        double s = b[r];
        for (int k = r + 1; k < n; ++k) s -= A[r][k] * x[k];
        x[r] = s / A[r][r];
    }
    return 0;
}

/* The baseline correction (docs/base-motion.md §2.3): the least-squares fit of the
 * displacement at the knots by p(t) = sum c_i phi_i(t/T), phi = s^2/2, s^3/6 (linear) and
 * s^4/12 (quadratic), T the record's end; its second derivative (linear or quadratic in t,
 * vanishing p(0) = p'(0) = 0) is subtracted from the acceleration samples and f is
 * integrated again, so f stays the exact integral of the corrected f''. */
static void baseline(bp_motion *m, int order, double v0)
{
    int nc = order + 1;
    double T = m->t_s[m->n - 1], A[3][3] = {{0}}, b[3] = {0}, c[3] = {0};
    static const double fac[3] = {2.0, 6.0, 12.0};
    for (long k = 1; k < m->n; ++k) {
        double s = m->t_s[k] / T, phi[3];
        for (int i = 0; i < nc; ++i)
            phi[i] = pow(s, i + 2) / fac[i];
        for (int i = 0; i < nc; ++i) {
            b[i] += phi[i] * m->f_m[k];
            for (int l = 0; l < nc; ++l)
                A[i][l] += phi[i] * phi[l];
        }
    }
    if (solve_small(nc, A, b, c))
        return;
    for (int i = 0; i < nc; ++i)
        m->baseline_coef[i] = c[i] / pow(T, i + 2);
    const double *bc = m->baseline_coef;
    for (long k = 0; k + 1 < m->n; ++k) {
        double t0 = m->t_s[k], t1 = m->t_s[k + 1];
        double d0 = bc[0] + t0 * (bc[1] + t0 * bc[2]), d1 = bc[0] + t1 * (bc[1] + t1 * bc[2]);
        m->a_m_s2[k] -= d0;
        m->j_m_s3[k] -= (d1 - d0) / (t1 - t0);
    }
    integrate(m, v0);
}

/* Second derivatives M_k of the not-a-knot cubic spline through (t_k, d_k): M linear over
 * the first two and the last two intervals (f''' continuous at t_1 and t_n-2), so f' and
 * f'' at the ends keep the spline's accuracy (a natural spline's M = 0 at the ends would
 * make f'(0) first order in the sample interval).  Tridiagonal (Thomas) solve for
 * M_1..M_n-2 with the end conditions folded into the first and last rows; n = 3: the
 * parabola, n = 2: the straight line. */
static int spline_moments(long n, const double *t, const double *d, double *M)
{
    if (n <= 3) {
        double m2 = 0.0;
        if (n == 3)
            m2 = 2.0 * ((d[2] - d[1]) / (t[2] - t[1]) - (d[1] - d[0]) / (t[1] - t[0])) /
                 (t[2] - t[0]);
        for (long k = 0; k < n; ++k) M[k] = m2;
        return 0;
    }
    long m = n - 2;
    double *a = calloc((size_t)(3 * m), sizeof(double));
    if (!a)
        return -1;
    double *b = a + m, *c = a + 2 * m;
    for (long k = 1; k <= m; ++k) {
        double h0 = t[k] - t[k - 1], h1 = t[k + 1] - t[k];
        a[k - 1] = h0;
        b[k - 1] = 2.0 * (h0 + h1);
        c[k - 1] = h1;
        M[k] = 6.0 * ((d[k + 1] - d[k]) / h1 - (d[k] - d[k - 1]) / h0);
    }
    double h0 = t[1] - t[0], h1 = t[2] - t[1], hp = t[n - 2] - t[n - 3], hl = t[n - 1] - t[n - 2];
    b[0] += h0 * (h0 + h1) / h1;            /* M_0 = ((h0+h1) M_1 - h0 M_2)/h1 */
    c[0] -= h0 * h0 / h1;
    b[m - 1] += hl * (hp + hl) / hp;        /* M_n-1 = ((hp+hl) M_n-2 - hl M_n-3)/hp */
    a[m - 1] -= hl * hl / hp;
    for (long i = 1; i < m; ++i) {          /* forward elimination */
        double w = a[i] / b[i - 1];
        b[i] -= w * c[i - 1];
        M[i + 1] -= w * M[i];
    }
    M[m] /= b[m - 1];
    for (long i = m - 2; i >= 0; --i)
        M[i + 1] = (M[i + 1] - c[i] * M[i + 2]) / b[i];
    M[0] = ((h0 + h1) * M[1] - h0 * M[2]) / h1;
    M[n - 1] = ((hp + hl) * M[n - 2] - hl * M[n - 3]) / hp;
    free(a);
    return 0;
}

int bp_motion_from_samples(long n_in, const double *t_in, const double *value,
                           bp_record_quantity q, bp_baseline bl, bp_motion **out)
{
    *out = NULL;
    long pre = t_in[0] > 0.0, n = n_in + pre;   /* the base at rest before the record */
    bp_motion *m = motion_alloc(n);
    double *val = calloc((size_t)n, sizeof(double));
    if (!m || !val) {
        bp_motion_free(m);
        free(val);
        return -1;
    }
    for (long i = 0; i < n_in; ++i) {
        m->t_s[i + pre] = t_in[i];
        val[i + pre] = value[i];
    }
    if (pre)
        val[0] = q == BP_QTY_DISPLACEMENT ? value[0] : 0.0;
    double v0 = 0.0;
    if (q == BP_QTY_ACCELERATION) {
        for (long k = 0; k + 1 < n; ++k) {
            m->a_m_s2[k] = val[k];
            m->j_m_s3[k] = (val[k + 1] - val[k]) / (m->t_s[k + 1] - m->t_s[k]);
        }
    } else if (q == BP_QTY_VELOCITY) {
        v0 = val[0];
        for (long k = 0; k + 1 < n; ++k)
            m->a_m_s2[k] = (val[k + 1] - val[k]) / (m->t_s[k + 1] - m->t_s[k]);
    } else {
        double *M = calloc((size_t)n, sizeof(double));
        if (!M || spline_moments(n, m->t_s, val, M)) {
            free(M);
            free(val);
            bp_motion_free(m);
            return -1;
        }
        double h0 = m->t_s[1] - m->t_s[0];
        v0 = (val[1] - val[0]) / h0 - h0 * (2.0 * M[0] + M[1]) / 6.0;
        for (long k = 0; k + 1 < n; ++k) {
            m->a_m_s2[k] = M[k];
            m->j_m_s3[k] = (M[k + 1] - M[k]) / (m->t_s[k + 1] - m->t_s[k]);
        }
        free(M);
    }
    free(val);
    integrate(m, v0);
    if (bl != BP_BASELINE_NONE && n > 2)
        baseline(m, bl == BP_BASELINE_LINEAR ? 1 : 2, v0);
    m->kind = BP_MOTION_RECORD;
    m->samples = n_in;
    m->end_s = m->t_s[n - 1];
    m->dt_min_s = INFINITY;
    m->dt_max_s = 0.0;
    for (long k = 1; k < n_in; ++k) {
        double h = t_in[k] - t_in[k - 1];
        m->dt_min_s = fmin(m->dt_min_s, h);
        m->dt_max_s = fmax(m->dt_max_s, h);
    }
    *out = m;
    return 0;
}

/* The phases of a move: (duration, f'' at its start, f''') for up to 7 phases. */
typedef struct {
    int n;
    double dur[7], a[7], j[7];
} phases;

static void phase(phases *p, double dur, double a, double j)
{
    if (dur > 0.0) {
        p->dur[p->n] = dur;
        p->a[p->n] = a;
        p->j[p->n] = j;
        p->n++;
    }
}

/* The trapezoidal (J = 0) or jerk-limited S-curve velocity profile covering distance
 * D > 0 within V, A, J (docs/base-motion.md §3): the peak speed is V when the distance
 * allows it, otherwise the largest the distance allows. */
static void move_phases(double D, double V, double A, double J, phases *p)
{
    p->n = 0;
    if (J <= 0.0) {
        double Vp = fmin(V, sqrt(D * A)), ta = Vp / A, tc = D / Vp - ta;
        phase(p, ta, A, 0.0);
        phase(p, tc, 0.0, 0.0);
        phase(p, ta, -A, 0.0);
        return;
    }
    /* accelerating phase of duration T(Vp) = tj + Vp/Ap covers Vp T / 2 */
    double Vp = V, Ap = A, tj = A / J;
    if (Vp < A * A / J) { Ap = sqrt(Vp * J); tj = Ap / J; }
    double Ta = Vp / Ap + tj;
    if (Vp * Ta > D) {               /* the distance is too short for V */
        Vp = A / 2.0 * (-A / J + sqrt(A * A / (J * J) + 4.0 * D / A));
        Ap = A;
        tj = A / J;
        if (Vp < A * A / J) {        /* nor for A: triangular acceleration */
            Vp = pow(D * sqrt(J) / 2.0, 2.0 / 3.0);
            Ap = sqrt(Vp * J);
            tj = Ap / J;
        }
        Ta = Vp / Ap + tj;
    }
    double tca = Vp / Ap - tj, tcv = D / Vp - Ta;
    phase(p, tj, 0.0, J);
    phase(p, tca, Ap, 0.0);
    phase(p, tj, Ap, -J);
    phase(p, tcv, 0.0, 0.0);
    phase(p, tj, 0.0, -J);
    phase(p, tca, -Ap, 0.0);
    phase(p, tj, -Ap, J);
}

int bp_motion_move(double distance_m, double max_speed_m_s, double max_accel_m_s2,
                   double max_jerk_m_s3, double start_s, bp_motion **out)
{
    *out = NULL;
    double D = fabs(distance_m), sg = distance_m < 0.0 ? -1.0 : 1.0;
    if (!(D > 0.0 && isfinite(D)) || !(max_speed_m_s > 0.0) || !(max_accel_m_s2 > 0.0) ||
        !isfinite(max_speed_m_s) || !isfinite(max_accel_m_s2) ||
        !(max_jerk_m_s3 >= 0.0 && isfinite(max_jerk_m_s3)) || !(start_s >= 0.0))
        return BP_ERR_INPUT;
    phases p;
    move_phases(D, max_speed_m_s, max_accel_m_s2, max_jerk_m_s3, &p);
    int pre = start_s > 0.0;
    bp_motion *m = motion_alloc(pre + p.n + 1);
    if (!m)
        return -1;
    double t = start_s;
    for (int i = 0; i < p.n; ++i) {
        m->t_s[pre + i] = t;
        m->a_m_s2[pre + i] = sg * p.a[i];
        m->j_m_s3[pre + i] = sg * p.j[i];
        t += p.dur[i];
    }
    m->t_s[m->n - 1] = t;
    integrate(m, 0.0);
    m->f_m[m->n - 1] = distance_m;    /* exactly at rest at D (round-off of the sums) */
    m->v_m_s[m->n - 1] = 0.0;
    m->kind = BP_MOTION_MOVE;
    m->end_s = t;
    m->samples = m->n;
    snprintf(m->name, sizeof m->name, "%s", max_jerk_m_s3 > 0.0 ? "s-curve" : "trapezoid");
    *out = m;
    return 0;
}

/* The interval holding t: the largest k with t_k <= t (binary search). */
static long interval_of(const bp_motion *m, double t)
{
    long lo = 0, hi = m->n - 1;
    if (t >= m->t_s[hi])
        return hi;
    while (hi - lo > 1) {
        long mid = lo + (hi - lo) / 2;
        if (m->t_s[mid] <= t) lo = mid;
        else hi = mid;
    }
    return lo;
}

void bp_motion_eval(const bp_motion *m, double t_s, double *f, double *fd, double *fdd)
{
    double x = 0.0, v = 0.0, a = 0.0;
    if (t_s >= 0.0) {
        long k = interval_of(m, t_s);
        double tau = t_s - m->t_s[k], ak = m->a_m_s2[k], jk = m->j_m_s3[k];
        x = m->f_m[k] + tau * (m->v_m_s[k] + tau * (ak / 2.0 + tau * jk / 6.0));
        v = m->v_m_s[k] + tau * (ak + tau * jk / 2.0);
        a = ak + tau * jk;
    }
    if (f) *f = x;
    if (fd) *fd = v;
    if (fdd) *fdd = a;
}

int bp_motion_breaks(const bp_motion *m, double t_end_s, int kinks_only, double **times,
                     int *n)
{
    *times = NULL;
    *n = 0;
    double amax = fmax(m->peak_a_m_s2, 1e-300);
    long cnt = 0;
    double *out = malloc((size_t)m->n * sizeof(double));
    if (!out)
        return -1;
    for (long k = 1; k < m->n; ++k) {
        double t = m->t_s[k];
        if (!(t < t_end_s))
            break;
        double left = m->a_m_s2[k - 1] + m->j_m_s3[k - 1] * (t - m->t_s[k - 1]);
        if (!kinks_only || fabs(m->a_m_s2[k] - left) > 1e-12 * amax)
            out[cnt++] = t;
    }
    if (!cnt) {
        free(out);
        return 0;
    }
    *times = out;
    *n = (int)cnt;
    return 0;
}
