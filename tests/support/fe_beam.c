/* fe_beam.c - TEST SUPPORT: Hermite-cubic finite-element oracle for the beam-pendulum
 * (see fe_beam.h).  Deliberately self-contained: it uses only LAPACKE and libm, none of the
 * modal code it is meant to check. */
#include "support/fe_beam.h"

#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define IDX(i, j, n) ((size_t)(j) * (size_t)(n) + (size_t)(i))

static int params_ok(const fe_beam_params *p)
{
    if (!p || !(p->EI_Nm2 > 0.0) || !(p->length_m > 0.0) || !(p->mass_per_length_kg_m > 0.0)
        || p->n_elem < 1 || p->n_elem > 100000)
        return 0;
    if (p->pendulum != 0 && p->pendulum != 1)
        return 0;
    if (p->pendulum && (!(p->mass_kg > 0.0) || !(p->cable_length_m > 0.0) || !(p->g_m_s2 > 0.0)))
        return 0;
    if (p->gravity < 0 || p->gravity > 2 || (p->gravity && !(p->g_m_s2 > 0.0)))
        return 0;
    return isfinite(p->EI_Nm2) && isfinite(p->length_m) && isfinite(p->mass_per_length_kg_m);
}

void fe_beam_free(fe_beam *fe)
{
    if (!fe)
        return;
    free(fe->K);
    free(fe->M);
    free(fe->r);
    free(fe->Mr);
    free(fe->K_full);
    free(fe->M_full);
    free(fe);
}

int fe_beam_ndof(const fe_beam *fe)
{
    return fe ? fe->ndof : -1;
}

/* Geometric stiffness of element e: int T(x) N_a'(x) N_b'(x) dx over the element, Hermite
 * cubics N = (1 - 3s^2 + 2s^3, h(s - 2s^2 + s^3), 3s^2 - 2s^3, h(s^3 - s^2)), s = local
 * coordinate in [0, 1]; the integrand is a polynomial of degree 5 in s (T linear), so the
 * 3-point Gauss rule is exact. */
static void geometric_element(const fe_beam_params *p, int e, double h, double kg[4][4])
{
    memset(kg, 0, 16 * sizeof(double));
    if (!p->gravity)
        return;
    const double gs[3] = {0.5 - 0.5 * sqrt(0.6), 0.5, 0.5 + 0.5 * sqrt(0.6)};
    const double gw[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
    const double sign = p->gravity == 2 ? -1.0 : 1.0, g = p->g_m_s2;
    const double tip = p->pendulum ? p->mass_kg * g : 0.0;
    for (int q = 0; q < 3; q++) {
        const double s = gs[q], x = (e + s) * h;
        const double T = sign * (tip + p->mass_per_length_kg_m * g * (p->length_m - x));
        const double d[4] = {(-6.0 * s + 6.0 * s * s) / h, 1.0 - 4.0 * s + 3.0 * s * s,
                             (6.0 * s - 6.0 * s * s) / h, 3.0 * s * s - 2.0 * s};
        for (int a = 0; a < 4; a++)
            for (int b = 0; b < 4; b++)
                kg[a][b] += gw[q] * h * T * d[a] * d[b];
    }
}

int fe_beam_create(const fe_beam_params *p, fe_beam **out)
{
    if (!out)
        return -1;
    *out = NULL;
    if (!params_ok(p))
        return -1;
    fe_beam *fe = calloc(1, sizeof *fe);
    if (!fe)
        return -2;
    fe->p = *p;
    const int ne = p->n_elem;
    const int nb = 2 * (ne + 1);                 /* beam DOFs including the clamp node */
    fe->nfull = nb + (p->pendulum ? 1 : 0);
    fe->ndof = fe->nfull - 2;
    fe->tip = 2 * ne - 2;
    fe->pend = p->pendulum ? 2 * ne : -1;
    const int nf = fe->nfull, n = fe->ndof;
    fe->K_full = calloc((size_t)nf * (size_t)nf, sizeof(double));
    fe->M_full = calloc((size_t)nf * (size_t)nf, sizeof(double));
    fe->K = calloc((size_t)n * (size_t)n, sizeof(double));
    fe->M = calloc((size_t)n * (size_t)n, sizeof(double));
    fe->r = calloc((size_t)n, sizeof(double));
    fe->Mr = calloc((size_t)n, sizeof(double));
    if (!fe->K_full || !fe->M_full || !fe->K || !fe->M || !fe->r || !fe->Mr) {
        fe_beam_free(fe);
        return -2;
    }

    /* Element matrices, DOFs (w1, w1', w2, w2'), length h. */
    const double h = p->length_m / ne, EI = p->EI_Nm2, m = p->mass_per_length_kg_m;
    const double ks = EI / (h * h * h), ms = m * h / 420.0;
    const double ke[4][4] = {
        { 12.0 * ks, 6.0 * h * ks, -12.0 * ks, 6.0 * h * ks },
        { 6.0 * h * ks, 4.0 * h * h * ks, -6.0 * h * ks, 2.0 * h * h * ks },
        { -12.0 * ks, -6.0 * h * ks, 12.0 * ks, -6.0 * h * ks },
        { 6.0 * h * ks, 2.0 * h * h * ks, -6.0 * h * ks, 4.0 * h * h * ks },
    };
    const double me[4][4] = {
        { 156.0 * ms, 22.0 * h * ms, 54.0 * ms, -13.0 * h * ms },
        { 22.0 * h * ms, 4.0 * h * h * ms, 13.0 * h * ms, -3.0 * h * h * ms },
        { 54.0 * ms, 13.0 * h * ms, 156.0 * ms, -22.0 * h * ms },
        { -13.0 * h * ms, -3.0 * h * h * ms, -22.0 * h * ms, 4.0 * h * h * ms },
    };
    for (int e = 0; e < ne; e++) {
        const int base = 2 * e;
        double kg[4][4];
        geometric_element(p, e, h, kg);
        for (int a = 0; a < 4; a++)
            for (int b = 0; b < 4; b++) {
                fe->K_full[IDX(base + a, base + b, nf)] += ke[a][b] + kg[a][b];
                fe->M_full[IDX(base + a, base + b, nf)] += me[a][b];
            }
    }
    if (p->pendulum) {
        const double kp = p->mass_kg * p->g_m_s2 / p->cable_length_m;
        const int t = nb - 2, q = nb;          /* full indices of w(lb) and yp */
        fe->K_full[IDX(t, t, nf)] += kp;
        fe->K_full[IDX(t, q, nf)] -= kp;
        fe->K_full[IDX(q, t, nf)] -= kp;
        fe->K_full[IDX(q, q, nf)] += kp;
        fe->M_full[IDX(q, q, nf)] += p->mass_kg;
    }

    /* Free-DOF blocks, rigid vector and the inertia load (M_full r_full)_free. */
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            fe->K[IDX(i, j, n)] = fe->K_full[IDX(i + 2, j + 2, nf)];
            fe->M[IDX(i, j, n)] = fe->M_full[IDX(i + 2, j + 2, nf)];
        }
    for (int i = 0; i < n; i++)
        fe->r[i] = (i == fe->pend || (i % 2 == 0 && i < 2 * ne)) ? 1.0 : 0.0;
    for (int i = 0; i < n; i++) {
        double s = fe->M_full[IDX(i + 2, 0, nf)];      /* clamp translation, r = 1 */
        for (int j = 0; j < n; j++)
            s += fe->M_full[IDX(i + 2, j + 2, nf)] * fe->r[j];
        fe->Mr[i] = s;
    }
    *out = fe;
    return 0;
}

int fe_beam_modes(const fe_beam *fe, int n, double *omega_rad_s, double *vecs)
{
    if (!fe || !omega_rad_s || n < 1 || n > fe->ndof)
        return -1;
    const int N = fe->ndof;
    const size_t nn = (size_t)N * (size_t)N;
    double *A = malloc(nn * sizeof(double));
    double *B = malloc(nn * sizeof(double));
    double *mu = malloc((size_t)N * sizeof(double));
    if (!A || !B || !mu) {
        free(A);
        free(B);
        free(mu);
        return -2;
    }
    memcpy(A, fe->M, nn * sizeof(double));
    memcpy(B, fe->K, nn * sizeof(double));
    /* M z = mu K z, mu = 1/omega^2 ascending; the lowest mode is the last column. */
    lapack_int info = LAPACKE_dsygv(LAPACK_COL_MAJOR, 1, vecs ? 'V' : 'N', 'U', N, A, N, B, N, mu);
    int rc = 0;
    if (info != 0) {
        rc = -3;
        goto done;
    }
    for (int j = 0; j < n; j++) {
        const int c = N - 1 - j;
        if (!(mu[c] > 0.0)) {
            rc = -3;
            goto done;
        }
        omega_rad_s[j] = 1.0 / sqrt(mu[c]);
        if (vecs) {
            /* z^T K z = 1 and z^T M z = mu: phi = z/sqrt(mu) has phi^T M phi = 1. */
            const double *z = A + (size_t)c * (size_t)N;
            double *phi = vecs + (size_t)j * (size_t)N;
            double s = 1.0 / sqrt(mu[c]), big = 0.0;
            int ibig = 0;
            for (int i = 0; i < N; i++)
                if (fabs(z[i]) > big) {
                    big = fabs(z[i]);
                    ibig = i;
                }
            const double ref = fabs(z[fe->tip]) > 1e-12 * big ? z[fe->tip] : z[ibig];
            if (ref < 0.0)
                s = -s;
            for (int i = 0; i < N; i++)
                phi[i] = s * z[i];
        }
    }
done:
    free(A);
    free(B);
    free(mu);
    return rc;
}

double fe_base_motion(double a, double wb, double z, double t, int k)
{
    const double e = a * exp(-z * t), s = sin(wb * t), c = cos(wb * t);
    switch (k) {
    case 0:
        return e * s;
    case 1: /* d/dt e^{-zt} sin = e^{-zt} (wb cos - z sin) */
        return e * (wb * c - z * s);
    case 2: /* d/dt of the above: e^{-zt} [(z^2 - wb^2) sin - 2 z wb cos] */
        return e * ((z * z - wb * wb) * s - 2.0 * z * wb * c);
    default:
        return NAN;
    }
}

/* y = A x for a dense column-major n x n matrix. */
static void matvec(int n, const double *A, const double *x, double *y)
{
    for (int i = 0; i < n; i++)
        y[i] = 0.0;
    for (int j = 0; j < n; j++) {
        const double xj = x[j];
        if (xj == 0.0)
            continue;
        const double *col = A + (size_t)j * (size_t)n;
        for (int i = 0; i < n; i++)
            y[i] += col[i] * xj;
    }
}

/* Factor S = M + (h^2/4) K (Cholesky, upper). */
static int factor_eff(const fe_beam *fe, double h, double *S)
{
    const size_t nn = (size_t)fe->ndof * (size_t)fe->ndof;
    const double q = 0.25 * h * h;
    for (size_t k = 0; k < nn; k++)
        S[k] = fe->M[k] + q * fe->K[k];
    return LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', fe->ndof, S, fe->ndof) == 0 ? 0 : -3;
}

/* One plain Newmark (beta = 1/4, gamma = 1/2) run; relative tip and pendulum displacement
 * at t_out.  Acceleration form, which avoids the 4/h^2 cancellation of the displacement
 * form:  (M + h^2/4 K) a_{k+1} = F_{k+1} - K (u_k + h v_k + h^2/4 a_k),
 * u_{k+1} = u_k + h v_k + h^2/4 (a_k + a_{k+1}),  v_{k+1} = v_k + h/2 (a_k + a_{k+1}).
 * Equilibrium M a + K u = F holds at every step.
 * The output times are step points: each interval (t_{j-1}, t_j] (t_{-1} = 0) is split into
 * m = sub * ceil(dt_j/dt) equal steps, so no interpolation is needed; Richardson level l
 * uses sub = 2^l with the same dt, so that every step of level l-1 is exactly halved.  (Interpolating with u', u''
 * would amplify the unresolved FE modes, omega h >> 1, by (omega h)^k.)  The factorisation
 * is reused while the step stays within 1e-12 relative (uniform outputs: once). */
static int newmark_run(const fe_beam *fe, double ab, double wb, double zb, int init, double dt,
                       long sub, int n_out, const double *t_out, double *rel_tip, double *rel_p)
{
    const int n = fe->ndof;
    const size_t nn = (size_t)n * (size_t)n;
    double *S = malloc(nn * sizeof(double));
    double *work = malloc((size_t)5 * (size_t)n * sizeof(double));
    if (!S || !work) {
        free(S);
        free(work);
        return -2;
    }
    double *u = work, *v = work + n, *a = work + 2 * n, *up = work + 3 * n, *rhs = work + 4 * n;
    int rc = 0;

    /* Initial acceleration: M a0 = -Mr f''(0) - K u0 (u0 = 0). */
    memcpy(S, fe->M, nn * sizeof(double));
    if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'U', n, S, n) != 0) {
        rc = -3;
        goto done;
    }
    const double f2_0 = fe_base_motion(ab, wb, zb, 0.0, 2), f1_0 = fe_base_motion(ab, wb, zb, 0.0, 1);
    for (int i = 0; i < n; i++) {
        u[i] = 0.0;
        v[i] = init ? -f1_0 * fe->r[i] : 0.0;
        a[i] = -fe->Mr[i] * f2_0;
    }
    if (LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', n, 1, S, n, a, n) != 0) {
        rc = -3;
        goto done;
    }

    double h_fact = -1.0, t_prev = 0.0;
    for (int j = 0; j < n_out; j++) {
        const double span = t_out[j] - t_prev;
        if (span > 0.0) {
            double mf = ceil(span / dt * (1.0 - 1e-12));
            if (mf < 1.0)
                mf = 1.0;
            const long m = (long)mf * sub;
            double h = span / (double)m;
            if (h_fact > 0.0 && fabs(h - h_fact) <= 1e-12 * h_fact)
                h = h_fact;   /* same step up to round-off: keep the factorisation */
            else {
                if ((rc = factor_eff(fe, h, S)) != 0)
                    goto done;
                h_fact = h;
            }
            const double q = 0.25 * h * h;
            for (long k = 1; k <= m; k++) {
                const double t1 = k == m ? t_out[j] : t_prev + (double)k * h;
                const double f2 = fe_base_motion(ab, wb, zb, t1, 2);
                for (int i = 0; i < n; i++)
                    up[i] = u[i] + h * v[i] + q * a[i];
                matvec(n, fe->K, up, rhs);
                for (int i = 0; i < n; i++)
                    rhs[i] = -fe->Mr[i] * f2 - rhs[i];
                if (LAPACKE_dpotrs(LAPACK_COL_MAJOR, 'U', n, 1, S, n, rhs, n) != 0) {
                    rc = -3;
                    goto done;
                }
                for (int i = 0; i < n; i++) {
                    u[i] = up[i] + q * rhs[i];
                    v[i] += 0.5 * h * (a[i] + rhs[i]);
                    a[i] = rhs[i];
                }
            }
            t_prev = t_out[j];
        }
        rel_tip[j] = u[fe->tip];
        rel_p[j] = fe->pend >= 0 ? u[fe->pend] : 0.0;
    }
done:
    free(S);
    free(work);
    return rc;
}

int fe_beam_base_transient_levels(const fe_beam *fe, double a_b_m, double omega_b_rad_s,
                                  double zeta_b_1_s, int init, double dt_s, int levels,
                                  int n_out, const double *t_out, double *wL_abs_m,
                                  double *yp_abs_m)
{
    if (!fe || !(dt_s > 0.0) || !isfinite(dt_s) || (init != 0 && init != 1) || levels < 1
        || levels > 4 || n_out < 0 || (n_out > 0 && (!t_out || !wL_abs_m))
        || !isfinite(a_b_m) || !isfinite(omega_b_rad_s) || !isfinite(zeta_b_1_s))
        return -1;
    for (int j = 0; j < n_out; j++)
        if (!(t_out[j] >= 0.0) || !isfinite(t_out[j]) || (j > 0 && t_out[j] < t_out[j - 1]))
            return -1;
    if (n_out == 0)
        return 0;
    if (t_out[n_out - 1] / dt_s * (double)(1 << (levels - 1)) > 1e9)
        return -1;  /* absurd step count */

    const size_t no = (size_t)n_out, L = (size_t)levels;
    double *tab = malloc(2 * L * no * sizeof(double));   /* [level][tip|p][j] */
    if (!tab)
        return -2;
    int rc = 0;
    for (int l = 0; l < levels && rc == 0; l++)
        rc = newmark_run(fe, a_b_m, omega_b_rad_s, zeta_b_1_s, init, dt_s, 1L << l, n_out, t_out, tab + (2 * (size_t)l) * no, tab + (2 * (size_t)l + 1) * no);
    if (rc == 0) {
        /* Richardson (Neville) table in h^2: T[l] <- T[l] + (T[l] - T[l-1])/(4^m - 1). */
        for (int m = 1; m < levels; m++) {
            const double c = 1.0 / (pow(4.0, m) - 1.0);
            for (int l = levels - 1; l >= m; l--)
                for (size_t k = 0; k < 2 * no; k++) {
                    double *hi = tab + 2 * (size_t)l * no + k, *lo = tab + 2 * (size_t)(l - 1) * no + k;
                    *hi += (*hi - *lo) * c;
                }
        }
        const double *tip = tab + 2 * (L - 1) * no, *pen = tip + no;
        for (size_t j = 0; j < no; j++) {
            const double f = fe_base_motion(a_b_m, omega_b_rad_s, zeta_b_1_s, t_out[j], 0);
            wL_abs_m[j] = f + tip[j];
            if (yp_abs_m)
                yp_abs_m[j] = fe->pend >= 0 ? f + pen[j] : 0.0;
        }
    }
    free(tab);
    return rc;
}

int fe_beam_base_transient(const fe_beam *fe, double a_b_m, double omega_b_rad_s,
                           double zeta_b_1_s, int init, double dt_s, int n_out,
                           const double *t_out, double *wL_abs_m, double *yp_abs_m)
{
    return fe_beam_base_transient_levels(fe, a_b_m, omega_b_rad_s, zeta_b_1_s, init, dt_s, 3,
                                         n_out, t_out, wL_abs_m, yp_abs_m);
}

int fe_beam_base_transient_modal(const fe_beam *fe, double a_b_m, double omega_b_rad_s,
                                 double zeta_b_1_s, int init, int n_out, const double *t_out,
                                 double *wL_abs_m, double *yp_abs_m)
{
    if (!fe || (init != 0 && init != 1) || n_out < 0 || (n_out > 0 && (!t_out || !wL_abs_m))
        || !isfinite(a_b_m) || !isfinite(omega_b_rad_s) || !isfinite(zeta_b_1_s))
        return -1;
    for (int j = 0; j < n_out; j++)
        if (!isfinite(t_out[j]))
            return -1;
    const int n = fe->ndof;
    double *w = malloc((size_t)n * sizeof(double));
    double *V = malloc((size_t)n * (size_t)n * sizeof(double));
    double *Mr0 = malloc((size_t)n * sizeof(double));
    double *yp = malloc(((size_t)n_out + 1) * sizeof(double));
    if (!w || !V || !Mr0 || !yp) {
        free(w);
        free(V);
        free(Mr0);
        free(yp);
        return -2;
    }
    int rc = fe_beam_modes(fe, n, w, V);
    matvec(n, fe->M, fe->r, Mr0);   /* M r: projects the initial velocity -f'(0) r */
    for (int j = 0; j < n_out; j++)
        wL_abs_m[j] = yp[j] = 0.0;
    /* f = a Im e^{st}, s = -zeta + i omega_b, f'' = a Im s^2 e^{st}.  Mode m:
     * q'' + w^2 q = -G f'',  G = phi^T Mr;  particular q_p = Im(c e^{st}),
     * c = -G a s^2/(s^2 + w^2); homogeneous part fitted to q(0) = 0, q'(0) = -f'(0) phi^T M r
     * (rest) or 0 (comoving).  s^2 + w^2 never vanishes for zeta != 0; for zeta = 0 and
     * omega_b = w exactly the resonant case is rejected (-1). */
    const double complex s = -zeta_b_1_s + I * omega_b_rad_s;
    const double f1_0 = fe_base_motion(a_b_m, omega_b_rad_s, zeta_b_1_s, 0.0, 1);
    for (int m = 0; rc == 0 && m < n; m++) {
        const double *phi = V + (size_t)m * (size_t)n;
        double G = 0.0, Gr = 0.0;
        for (int i = 0; i < n; i++) {
            G += phi[i] * fe->Mr[i];
            Gr += phi[i] * Mr0[i];
        }
        const double om = w[m];
        const double complex den = s * s + om * om;
        if (cabs(den) <= 1e-14 * om * om) {
            rc = -1;
            break;
        }
        const double complex c = -G * a_b_m * s * s / den;
        const double qp0 = cimag(c), vp0 = cimag(c * s);
        const double v0 = init ? -f1_0 * Gr : 0.0;
        const double A = -qp0, B = (v0 - vp0) / om;
        const double pt = phi[fe->tip], pp = fe->pend >= 0 ? phi[fe->pend] : 0.0;
        for (int j = 0; j < n_out; j++) {
            const double t = t_out[j];
            const double q = cimag(c * cexp(s * t)) + A * cos(om * t) + B * sin(om * t);
            wL_abs_m[j] += q * pt;
            yp[j] += q * pp;
        }
    }
    if (rc == 0)
        for (int j = 0; j < n_out; j++) {
            const double f = fe_base_motion(a_b_m, omega_b_rad_s, zeta_b_1_s, t_out[j], 0);
            wL_abs_m[j] += f;
            if (yp_abs_m)
                yp_abs_m[j] = fe->pend >= 0 ? f + yp[j] : 0.0;
        }
    free(w);
    free(V);
    free(Mr0);
    free(yp);
    return rc;
}
