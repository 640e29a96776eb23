/* test_history.c - the history buffer (history.c) and the DDE driver loop (dde.c) against
 * exact delay solutions, docs/models.md §6.
 *
 * (a) Hermite order by halving the spacing: cubic (value error ratio ~16, slope ~8) and the
 *     default quintic (~64, ~32), uniform and graded nodes; push semantics (jumps,
 *     truncation), breaking-point marks, the conditioning guard, ring wrap + growth, cursor
 *     lookup, error statuses.
 * (b) y' = -y(t-1), y = 1 for t <= 0, against its exact piecewise polynomial on [0, 10]
 *     (pieces by recursive integration, cross-checked with the closed-form sum), BDF,
 *     Adams and ERK (order 8: at round-off, it lands on the outputs) at rtol 1e-6, 1e-8,
 *     1e-10: max error <= 20 rtol, shrinking with rtol, and the
 *     delayed values the RHS received (the interpolant, not only the answer) as accurate;
 *     cubic/quintic with and without the interpolation check; slope from CVodeGetDky; the
 *     failure without re-inits at the breaking points.
 * (c) u' = -exp(-tau) u(t - tau), history exp(-t), exact exp(-t): tolerance study over
 *     rtol 1e-4 .. 1e-10, error monotonically decreasing and <= 50 rtol (ERK: <= 1e-10).
 * (d) a two-delay system (1/3, 1/5) against a fine fixed-step RK4 method-of-steps reference
 *     whose grid contains every breaking point (h = 1/3000 divides both delays); the
 *     breaking-point list; the same through a store function.
 * (e) history before t = 0 comes from the initial function (bitwise), and not any more once
 *     trimmed; the DDE runs see the initial function exactly.
 * (f) memory bounded by the delay: 1e6 pushes, and y' = -(pi/2) y(t-1) run to t = 1000.
 * (g) a delay (0.002 s) 25x shorter than CVODE's natural step: uncapped, the RHS reads
 *     extrapolations and misses the tolerance; with the step cap it meets it; a delay 20x
 *     longer than the step: the cap is inactive; ERK through the same cap.
 * (h) a source (RHS switch and state jump at t_s) through at_source, re-init and the right
 *     limit pushed at t_s, against the exact piecewise polynomial. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "ode/dde.h"
#include "ode/history.h"
#include "ode/jacpattern.h"
#include "ode/solver.h"
#include "support/check.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---------------------------------------------------------------------------------------
 * (a) interpolation on smooth functions */

static void smooth_f(double t, double *z, double *zd)
{
    z[0] = sin(3 * t);
    zd[0] = 3 * cos(3 * t);
    z[1] = exp(-t) * cos(t);
    zd[1] = -exp(-t) * (cos(t) + sin(t));
}

static int smooth_init(double t, double *z, double *zd, void *user)
{
    (void)user;
    smooth_f(t, z, zd);
    return 0;
}

/* Max value and slope errors over [0, 2] of the history filled at N nodes (graded:
 * t_k = 2 (k/N)^1.5). */
static void interp_errors(int order, int N, int graded, double *ev, double *es)
{
    bp_history *h;
    *ev = *es = INFINITY;
    if (bp_history_create(2, 10.0, smooth_init, NULL, &h))
        return;
    bp_history_set_order(h, order);
    for (int k = 0; k <= N; ++k) {
        double s = (double)k / N, t = 2.0 * (graded ? pow(s, 1.5) : s), z[2], zd[2];
        smooth_f(t, z, zd);
        bp_history_push(h, t, z, zd);
    }
    *ev = *es = 0.0;
    for (int i = 0; i <= 20000; ++i) {
        double t = 2.0 * i / 20000.0, z[2], zd[2], ze[2], zde[2];
        if (bp_history_eval(h, t, z, zd)) {
            *ev = *es = INFINITY;
            break;
        }
        smooth_f(t, ze, zde);
        for (int j = 0; j < 2; ++j) {
            *ev = fmax(*ev, fabs(z[j] - ze[j]));
            *es = fmax(*es, fabs(zd[j] - zde[j]));
        }
    }
    bp_history_free(h);
}

static void test_interpolation_order(void)
{
    printf("(a) Hermite interpolation order, by halving the spacing\n");
    for (int order = 3; order <= 5; order += 2)
        for (int graded = 0; graded < 2; ++graded) {
            double ev[4], es[4], rv = order == 3 ? 16.0 : 64.0, rs = rv / 2;
            int N0 = order == 3 ? 20 : 10;
            for (int r = 0; r < 4; ++r)
                interp_errors(order, N0 << r, graded, &ev[r], &es[r]);
            for (int r = 0; r < 4; ++r)
                printf("     order %d %s N = %4d: value err %.3e, slope err %.3e\n", order,
                       graded ? "graded " : "uniform", N0 << r, ev[r], es[r]);
            char what[96];
            for (int r = 1; r < 4; ++r) {
                snprintf(what, sizeof what, "order %d %s h/%d: value err ratio ~%.0f", order,
                         graded ? "graded" : "uniform", 1 << r, rv);
                CHECK_ABS(what, ev[r - 1] / ev[r], rv, rv / 8);
                snprintf(what, sizeof what, "order %d %s h/%d: slope err ratio ~%.0f", order,
                         graded ? "graded" : "uniform", 1 << r, rs);
                CHECK_ABS(what, es[r - 1] / es[r], rs, rs / 6);
            }
            if (!graded) {
                /* max|z^(4)| = 81, max|z^(6)| = 729 for sin 3t (the larger component) */
                double h = 2.0 / N0, bound = order == 3 ? pow(h, 4) * 81.0 / 384.0
                                                         : 4.0 * pow(h, 6) * 729.0 / (27 * 720);
                snprintf(what, sizeof what, "order %d uniform N = %d: value err <= bound", order,
                         N0);
                CHECK_ABS(what, ev[0], 0.0, bound);
            }
        }
}

/* cubic z = t^3 - 2t, z2 = 1 - t^2: reproduced exactly by every Hermite piece */
static void cubic_f(double t, double *z, double *zd)
{
    z[0] = t * t * t - 2 * t;
    zd[0] = 3 * t * t - 2;
    z[1] = 1 - t * t;
    zd[1] = -2 * t;
}

static int cubic_init(double t, double *z, double *zd, void *user)
{
    (void)user;
    cubic_f(t, z, zd);
    return 0;
}

static double cubic_err(bp_history *h, double t0, double t1, int n)
{
    double e = 0.0;
    for (int i = 0; i <= n; ++i) {
        double t = t0 + (t1 - t0) * i / n, z[2], zd[2], ze[2], zde[2];
        if (bp_history_eval(h, t, z, zd))
            return INFINITY;
        cubic_f(t, ze, zde);
        for (int j = 0; j < 2; ++j)
            e = fmax(e, fmax(fabs(z[j] - ze[j]), fabs(zd[j] - zde[j])) /
                            (1.0 + fabs(ze[j]) + fabs(zde[j])));
    }
    return e;
}

static void test_ring_and_push(void)
{
    printf("(a) ring buffer: wrap, growth, trimming, cursor, push semantics\n");
    bp_history *h;
    CHECK("create", bp_history_create(2, 5.0, cubic_init, NULL, &h) == 0);
    if (!h)
        return;
    double z[2], zd[2];
    /* coarse spacing: the ring wraps many times at a small count */
    double t = 0.0;
    for (int k = 0; k <= 100; ++k, t += 1.0) {
        cubic_f(t, z, zd);
        bp_history_push(h, t, z, zd);
    }
    long cap0 = h->cap, head0 = h->head;
    printf("     after 101 pushes at dt = 1: count %ld, cap %ld, head %ld\n", h->count, h->cap,
           h->head);
    CHECK("trimmed to the delay: count <= 5/1 + 3", h->count <= 8 && h->trimmed);
    CHECK("ring wrapped (head moved)", head0 > 0);
    /* fine spacing: the count grows past the capacity while wrapped */
    for (int k = 1; k <= 2000; ++k) {
        double tk = 100.0 + 0.0025 * k;
        cubic_f(tk, z, zd);
        if (bp_history_push(h, tk, z, zd))
            break;
    }
    printf("     after 2000 more at dt = 0.0025: count %ld, cap %ld (was %ld), grows %ld\n",
           h->count, h->cap, cap0, h->n_grow);
    int ordered = 1;
    for (long i = 1; i < h->count; ++i) {
        long a = (h->head + i - 1) % h->cap, b = (h->head + i) % h->cap;
        if (!(h->buf[a * h->stride] < h->buf[b * h->stride]))
            ordered = 0;
    }
    CHECK("grown while wrapped: times still increasing", ordered && h->cap > cap0);
    double tmin = bp_history_t_min(h);
    CHECK("oldest kept entry <= t_last - max_delay", tmin <= 105.0 - 5.0);
    /* (round-off: the slope from nodes 0.0025 apart carries eps |z| / (h |z'|) ~ 1e-13) */
    CHECK_ABS("cubic reproduced after growth (rel, order 5)", cubic_err(h, 100.0, 105.0, 777),
              0.0, 1e-11);
    CHECK_ABS("cubic reproduced on the coarse part (rel, order 5)",
              cubic_err(h, tmin, 100.0, 333), 0.0, 1e-13);
    bp_history_set_order(h, 3);
    CHECK_ABS("cubic reproduced after growth (rel, order 3)", cubic_err(h, 100.0, 105.0, 777),
              0.0, 1e-11);
    bp_history_set_order(h, 5);
    /* cursor: monotone queries are O(1), random ones fall back to binary search and give
     * bit-identical answers */
    long p0 = h->n_probe;
    double vals[1000];
    for (int i = 0; i < 1000; ++i) {
        bp_history_eval(h, 100.0 + 0.005 * i, z, NULL);
        vals[i] = z[0];
    }
    double mono = (double)(h->n_probe - p0) / 1000.0;
    p0 = h->n_probe;
    for (int i = 0; i < 1000; ++i)
        bp_history_eval(h, 100.0 + 0.005 * ((i * 617) % 1000), z, NULL);
    double rnd = (double)(h->n_probe - p0) / 1000.0;
    printf("     time comparisons per lookup among %ld entries: monotone %.2f, random %.2f\n",
           h->count, mono, rnd);
    CHECK_ABS("monotone queries (2 entries apart): <= 6 comparisons, O(1)", mono, 0.0, 6.0);
    CHECK_ABS("random queries: O(log n), <= 2 log2(n) + 3", rnd, 0.0,
              2.0 * log2((double)h->count) + 3.0);
    unsigned r = 12345u;
    int same = 1;
    for (int i = 0; i < 1000; ++i) {
        r = r * 1103515245u + 12345u;
        int j = (int)((r >> 8) % 1000u);
        bp_history_eval(h, 100.0 + 0.005 * j, z, NULL);
        same &= (z[0] == vals[j]);
    }
    CHECK("random-order queries give bit-identical values", same);
    /* status codes */
    CHECK("query older than the trimmed past: ETOO_OLD",
          bp_history_eval(h, tmin - 1e-6, z, zd) == BP_HISTORY_ETOO_OLD);
    double tl = bp_history_t_last(h);
    CHECK("query at t_last + 1e-13 (round-off): accepted",
          bp_history_eval(h, tl + 1e-13, z, zd) == 0);
    int rc = bp_history_eval(h, tl + 0.01, z, zd);
    double ze[2], zde[2];
    cubic_f(tl + 0.01, ze, zde);
    CHECK("query 0.01 s after t_last: ETOO_NEW", rc == BP_HISTORY_ETOO_NEW);
    CHECK_REL("... and the continuation is still written (exact for a cubic)", z[0], ze[0],
              1e-11);
    CHECK("non-finite query: EARG", bp_history_eval(h, NAN, z, zd) == BP_HISTORY_EARG);
    bp_history_free(h);

    /* jumps: z = t on [0, 1], z = 2 - t on [1, 2]: left and right limits at t = 1 */
    CHECK("create (m = 1)", bp_history_create(1, 10.0, NULL, NULL, &h) == 0);
    if (!h)
        return;
    double one = 1.0, mone = -1.0, zero = 0.0, two = 2.0, v, s;
    bp_history_push(h, 0.0, &zero, &one);
    bp_history_push(h, 1.0, &one, &one);
    bp_history_push(h, 1.0, &one, &mone);      /* right limit */
    bp_history_push(h, 2.0, &zero, &mone);
    CHECK("a push at t_last adds a right limit (4 entries)", h->count == 4);
    bp_history_eval(h, 0.999, &v, &s);
    CHECK_ABS("left of the jump: z(0.999) = 0.999 (slope +1)", v + fabs(s - 1.0), 0.999, 1e-14);
    bp_history_eval(h, 1.0, &v, &s);
    CHECK_ABS("at the jump: the right limit, slope -1", s, -1.0, 0.0);
    bp_history_eval(h, 1.5, &v, &s);
    CHECK_ABS("right of the jump: z(1.5) = 0.5 (slope -1)", v + fabs(s + 1.0), 0.5, 1e-14);
    /* re-initialisation at t = 1: the entry at 2 and the right limit go, the left stays */
    bp_history_push(h, 1.0, &one, &zero);
    CHECK("push at t < t_last truncates (3 entries: 0, 1-, 1+)",
          h->count == 3 && bp_history_t_last(h) == 1.0);
    bp_history_eval(h, 0.5, &v, &s);
    CHECK_ABS("left interval unchanged by the re-init", v, 0.5, 1e-15);
    bp_history_push(h, 1.0, &two, &zero);     /* a value jump replaces the right limit */
    CHECK("a third push at the same time replaces the right limit", h->count == 3);
    bp_history_eval(h, 1.0, &v, &s);
    CHECK_ABS("value jump kept: right limit 2", v, 2.0, 0.0);
    bp_history_eval(h, 1.0 - 1e-9, &v, &s);
    CHECK_ABS("value jump kept: left limit 1", v, 1.0, 1e-8);
    CHECK("no initial function: query before t0 fails (EINIT)",
          bp_history_eval(h, -0.1, &v, &s) == BP_HISTORY_EINIT);
    CHECK("non-finite push: EARG", bp_history_push(h, INFINITY, &v, &s) == BP_HISTORY_EARG);
    bp_history_free(h);
    /* breaking-point marks: z = (t - 1)_+^2 (z'' jumps at 1) at nodes 0.1 apart; on
     * [1, 1.1] the left stencil would reach across the kink to 0.9 */
    for (int mark = 0; mark < 2; ++mark) {
        bp_history_create(1, 10.0, NULL, NULL, &h);
        if (!h)
            return;
        for (int k = 0; k <= 20; ++k) {
            double tk = 0.1 * k, d = tk > 1.0 ? tk - 1.0 : 0.0, zz = d * d, ss = 2 * d;
            bp_history_push(h, tk, &zz, &ss);
            if (mark && k == 10)
                bp_history_mark_break(h);
        }
        double e = 0.0;
        for (int i = 1; i < 100; ++i) {
            double tq = 1.0 + 0.001 * i, d = tq - 1.0;
            bp_history_eval(h, tq, &v, NULL);
            e = fmax(e, fabs(v - d * d));
        }
        printf("     kink at t = 1 %s: max error on [1, 1.1] %.2e\n",
               mark ? "marked" : "not marked", e);
        if (mark)
            CHECK_ABS("marked kink at t = 1: [1, 1.1] exact (stencil 1, 1.1, 1.2)", e, 0.0, 1e-15);
        else
            CHECK_ABS("unmarked kink: the stencil crosses it (error > 1e-5)", fmin(e, 1e-5), 1e-5,
                      0.0);
        bp_history_free(h);
    }
    /* conditioning guard: nodes 0, 3.4e-5, 0.34 (a first step after a re-init, then a 1e4
     * times longer one), z = 1 - t with an error of 1e-12 in the middle value */
    bp_history_create(1, 10.0, NULL, NULL, &h);
    if (!h)
        return;
    {
        double ts[3] = {0.0, 3.4e-5, 0.34}, ds = -1.0;
        for (int k = 0; k < 3; ++k) {
            double zz = 1.0 - ts[k] + (k == 1 ? 1e-12 : 0.0);
            bp_history_push(h, ts[k], &zz, &ds);
        }
        double e = 0.0;
        for (int i = 1; i < 100; ++i) {
            double tq = 3.4e-5 + (0.34 - 3.4e-5) * i / 100.0;
            bp_history_eval(h, tq, &v, NULL);
            e = fmax(e, fabs(v - (1.0 - tq)));
        }
        CHECK_ABS("outer interval 1e4x shorter: no quintic, data error not amplified", e, 0.0,
                  2e-12);
    }
    bp_history_free(h);
    CHECK("create rejects m = 0 and a negative delay",
          bp_history_create(0, 1.0, NULL, NULL, &h) == BP_HISTORY_EARG &&
              bp_history_create(1, -1.0, NULL, NULL, &h) == BP_HISTORY_EARG && h == NULL);
}

/* ---------------------------------------------------------------------------------------
 * DDE problems on the driver */

typedef struct {
    bp_history *h;
    int m;
    int problem;                  /* 'b', 'c', 'd', 'f', 'g' */
    double tau[2];
    int lenient;                  /* use the extrapolation when ETOO_NEW (demo only) */
    long n_extrap;
    double max_extrap_s;
    double zerr;                  /* max |z(t - tau) - exact| over every RHS read */
    double zerr_pre;              /* same, for reads before t = 0 */
    void (*exact)(double t, double *z);
    int sum_diff;                 /* (d) through a store function: z = (x + y, x - y) */
} dde_ctx;

/* Read z(tq) for the RHS, tracking the interpolant's error against the exact solution. */
static int read_delayed(dde_ctx *c, double tq, double *z)
{
    int rc = bp_history_eval(c->h, tq, z, NULL);
    if (rc == BP_HISTORY_ETOO_NEW) {
        c->n_extrap++;
        c->max_extrap_s = fmax(c->max_extrap_s, tq - bp_history_t_last(c->h));
        if (!c->lenient)
            return 1;               /* recoverable: CVODE retries with a smaller step */
    } else if (rc) {
        return -1;
    }
    if (c->exact) {
        double ze[2], zl[2];
        c->exact(tq, ze);
        /* at a jump of the exact solution either limit is right: the one of the side the
         * step comes from (the left for ERK's stages landing on the stop, dde.h) */
        c->exact(nextafter(tq, -INFINITY), zl);
        for (int i = 0; i < c->m; ++i) {
            double e = fmin(fabs(z[i] - ze[i]), fabs(z[i] - zl[i]));
            c->zerr = fmax(c->zerr, e);
            if (tq < 0.0)
                c->zerr_pre = fmax(c->zerr_pre, e);
        }
    }
    return 0;
}

/* (b) pieces of y' = -y(t-1), y = 1 on t <= 0: on [k-1, k], y = p_k(s), s = t - (k-1),
 * p_0 = 1, p_k(s) = p_{k-1}(1) - int_0^s p_{k-1}(u) du (degree k). */
#define NPIECE 12
static double piece[NPIECE + 1][NPIECE + 2];

static double poly_eval(const double *c, int deg, double s)
{
    double v = 0.0;
    for (int j = deg; j >= 0; --j)
        v = v * s + c[j];
    return v;
}

static void build_pieces(void)
{
    memset(piece, 0, sizeof piece);
    piece[0][0] = 1.0;
    for (int k = 1; k <= NPIECE; ++k) {
        piece[k][0] = poly_eval(piece[k - 1], k - 1, 1.0);
        for (int j = 0; j <= k - 1; ++j)
            piece[k][j + 1] = -piece[k - 1][j] / (j + 1);
    }
}

static void exact_b(double t, double *z)
{
    if (t <= 0.0) {
        z[0] = 1.0;
        return;
    }
    int k = (int)floor(t) + 1;
    if (k > NPIECE)
        k = NPIECE;
    z[0] = poly_eval(piece[k], k, t - (k - 1));
}

/* the classical closed form y(t) = sum_{k=0}^{n} (-1)^k (t - k + 1)^k / k!, t in [n-1, n] */
static double exact_b_sum(double t)
{
    int n = (int)floor(t) + 1;
    double y = 0.0, fact = 1.0;
    for (int k = 0; k <= n; ++k) {
        if (k > 0)
            fact *= k;
        y += (k % 2 ? -1.0 : 1.0) * pow(t - k + 1, k) / fact;
    }
    return y;
}

static void exact_c(double t, double *z)
{
    z[0] = exp(-t);
}

/* (g) u' = c u(t - tau) for complex u = x + i y, c = lambda exp(lambda tau): the exact
 * solution and history are exp(lambda t), lambda = -G_SIGMA + i G_OMEGA */
#define G_SIGMA 0.5
#define G_OMEGA 1.0

static void exact_g(double t, double *z)
{
    z[0] = exp(-G_SIGMA * t) * cos(G_OMEGA * t);
    z[1] = exp(-G_SIGMA * t) * sin(G_OMEGA * t);
}

static int init_g(double t, double *z, double *zd, void *user)
{
    (void)user;
    exact_g(t, z);
    zd[0] = -G_SIGMA * z[0] - G_OMEGA * z[1];
    zd[1] = G_OMEGA * z[0] - G_SIGMA * z[1];
    return 0;
}

static void exact_f(double t, double *z)
{
    z[0] = sin(M_PI / 2 * t);
}

static int init_b(double t, double *z, double *zd, void *user)
{
    (void)t; (void)user;
    z[0] = 1.0;
    zd[0] = 0.0;
    return 0;
}

static int init_exp(double t, double *z, double *zd, void *user)
{
    (void)user;
    z[0] = exp(-t);
    zd[0] = -exp(-t);
    return 0;
}

static int init_sin(double t, double *z, double *zd, void *user)
{
    (void)user;
    z[0] = sin(M_PI / 2 * t);
    zd[0] = M_PI / 2 * cos(M_PI / 2 * t);
    return 0;
}

/* (d) x' = -0.2 x - x(t - 1/3) + 0.5 y(t - 1/5), y' = -0.5 y - 0.8 x(t - 1/5) + 0.3 y(t - 1/3),
 * history x = cos 2t, y = 0.5 for t <= 0 (slopes jump at 0) */
static void init_d_eval(double t, double *z, double *zd)
{
    z[0] = cos(2 * t);
    zd[0] = -2 * sin(2 * t);
    z[1] = 0.5;
    zd[1] = 0.0;
}

static int init_d(double t, double *z, double *zd, void *user)
{
    (void)user;
    init_d_eval(t, z, zd);
    return 0;
}

static void f_d(const double *y, const double *z3, const double *z5, double *yd)
{
    yd[0] = -0.2 * y[0] - z3[0] + 0.5 * z5[1];
    yd[1] = -0.5 * y[1] - 0.8 * z5[0] + 0.3 * z3[1];
}

static int dde_rhs(double t, const double *y, double *yd, void *user)
{
    dde_ctx *c = user;
    double z[2], z2[2];
    int rc;
    switch (c->problem) {
    case 'b':
        if ((rc = read_delayed(c, t - 1.0, z)))
            return rc;
        yd[0] = -z[0];
        return 0;
    case 'c':
        if ((rc = read_delayed(c, t - c->tau[0], z)))
            return rc;
        yd[0] = -exp(-c->tau[0]) * z[0];
        return 0;
    case 'g': {
        if ((rc = read_delayed(c, t - c->tau[0], z)))
            return rc;
        double tau = c->tau[0], e = exp(-G_SIGMA * tau), er = e * cos(G_OMEGA * tau),
               ei = e * sin(G_OMEGA * tau);
        double cr = -G_SIGMA * er - G_OMEGA * ei, ci = G_OMEGA * er - G_SIGMA * ei;
        yd[0] = cr * z[0] - ci * z[1];
        yd[1] = ci * z[0] + cr * z[1];
        return 0;
    }
    case 'f':
        if ((rc = read_delayed(c, t - 1.0, z)))
            return rc;
        yd[0] = -M_PI / 2 * z[0];
        return 0;
    case 'd':
        if ((rc = read_delayed(c, t - c->tau[0], z)) || (rc = read_delayed(c, t - c->tau[1], z2)))
            return rc;
        if (c->sum_diff) {
            double a = z[0], b = z[1];
            z[0] = 0.5 * (a + b);
            z[1] = 0.5 * (a - b);
            a = z2[0];
            b = z2[1];
            z2[0] = 0.5 * (a + b);
            z2[1] = 0.5 * (a - b);
        }
        f_d(y, z, z2, yd);
        return 0;
    }
    return -1;
}

/* (d) through a store function: z = (x + y, x - y), and its initial function */
static int store_sum_diff(double t, const double *y, const double *ydot, double *z, double *zd,
                          void *user)
{
    (void)t; (void)user;
    z[0] = y[0] + y[1];
    z[1] = y[0] - y[1];
    zd[0] = ydot[0] + ydot[1];
    zd[1] = ydot[0] - ydot[1];
    return 0;
}

static int init_d_sum_diff(double t, double *z, double *zd, void *user)
{
    double v[2], s[2];
    init_d_eval(t, v, s);
    return store_sum_diff(t, v, s, z, zd, user);
}

/* df/dy (current state only: the delayed values are known functions of time) */
static int dde_jac(double t, const double *y, double *slots, void *user)
{
    (void)t; (void)y;
    dde_ctx *c = user;
    if (c->problem == 'd') {
        slots[0] = -0.2;
        slots[1] = -0.5;
    } else {
        for (int i = 0; i < c->m; ++i)
            slots[i] = 0.0;
    }
    return 0;
}

typedef struct {
    bp_dde_stats st;
    double wall_s;
    int rc;
    char err[512];             /* the failure's message, "" when the run succeeded */
} dde_run;

typedef struct {
    bp_method method;
    double rtol, atol, t_end;
    int no_cap, slope_from_dky, order, no_reinit, halvings;
} run_opts;

/* Integrate problem c->problem from 0 to t_end; the state at the n_out times goes to y_out. */
static dde_run run_problem(dde_ctx *c, bp_history_init_fn init, const run_opts *ro, int n_out,
                           const double *t_out, double *y_out, const double *y0)
{
    bp_method method = ro->method;
    dde_run r;
    memset(&r, 0, sizeof r);
    int n = c->m, nd = c->problem == 'd' ? 2 : 1;
    bp_jacpattern pat;
    bp_jacpattern_init(&pat, n);
    bp_jacpattern_finalize(&pat);
    double dmax = fmax(c->tau[0], nd == 2 ? c->tau[1] : 0.0);
    if (bp_history_create(n, dmax, init, NULL, &c->h)) {
        r.rc = -99;
        bp_jacpattern_free(&pat);
        return r;
    }
    if (ro->order)
        bp_history_set_order(c->h, ro->order);
    bp_ode ode = {.n = n, .rhs = dde_rhs, .jac = method == BP_METHOD_BDF ? dde_jac : NULL,
                  .pattern = &pat, .user = c};
    bp_solver_opts o = {.method = method, .erk_order = 8, .linear_solver = BP_LS_DENSE,
                        .rtol = ro->rtol, 
                        .atol = ro->atol, .max_steps = 1000000, .max_step_s = 0.0};
    bp_dde d = {.ode = &ode, .hist = c->h, .n_delays = nd, .delays_s = c->tau,
                .store = c->sum_diff ? store_sum_diff : NULL,
                .slope_from_dky = ro->slope_from_dky, .no_step_cap = ro->no_cap,
                .no_reinit_at_breaks = ro->no_reinit, .hist_max_halvings = ro->halvings};
    char err[512] = "";
    double t0 = now_s();
    r.rc = bp_dde_integrate(&d, &o, 0.0, y0, ro->t_end, n_out, t_out, y_out, &r.st, err,
                            sizeof err);
    r.wall_s = now_s() - t0;
    if (r.rc)
        printf("     run failed%s: %s\n", ro->no_reinit ? " (as expected here)" : "", err);
    snprintf(r.err, sizeof r.err, "%s", err);
    bp_jacpattern_free(&pat);
    return r;
}

static const char *mname(bp_method m)
{
    return m == BP_METHOD_BDF ? "bdf" : m == BP_METHOD_ERK ? "erk" : "adams";
}

/* ---------------------------------------------------------------------------------------
 * (b) y' = -y(t-1) */

static double max_err_b(const double *t_out, const double *y_out, int n)
{
    double e = 0.0;
    for (int i = 0; i < n; ++i) {
        double ye;
        exact_b(t_out[i], &ye);
        e = fmax(e, fabs(y_out[i] - ye));
    }
    return e;
}

static void test_unit_delay(void)
{
    printf("(b) y' = -y(t-1), y = 1 for t <= 0, exact piecewise polynomial on [0, 10]\n");
    build_pieces();
    double d2[1], worst = 0.0;
    exact_b(2.0, d2);
    CHECK_ABS("exact pieces: y(2) = -1/2", d2[0], -0.5, 1e-15);
    for (int i = 0; i <= 1000; ++i) {
        double t = 0.01 * i, y;
        exact_b(t, &y);
        worst = fmax(worst, fabs(y - exact_b_sum(t)));
    }
    CHECK_ABS("exact pieces = closed-form sum on [0, 10]", worst, 0.0, 1e-11);

    enum { NOUT = 1001 };
    static double t_out[NOUT], y_out[NOUT];
    for (int i = 0; i < NOUT; ++i)
        t_out[i] = 0.01 * i;
    const double C = 20.0;
    bp_method methods[3] = {BP_METHOD_BDF, BP_METHOD_ADAMS, BP_METHOD_ERK};
    for (int mi = 0; mi < 3; ++mi) {
        double prev = INFINITY;
        for (int ri = 0; ri < 3; ++ri) {
            run_opts ro = {.method = methods[mi], .rtol = ri == 0 ? 1e-6 : ri == 1 ? 1e-8 : 1e-10,
                           .t_end = 10.0};
            double rtol = ro.rtol;
            ro.atol = rtol * 1e-3;
            dde_ctx c = {.m = 1, .problem = 'b', .tau = {1.0, 0.0}, .exact = exact_b};
            double y0 = 1.0;
            dde_run r = run_problem(&c, init_b, &ro, NOUT, t_out, y_out, &y0);
            double e = r.rc ? INFINITY : max_err_b(t_out, y_out, NOUT);
            /* the interpolant itself over its last stored delay [9, 10] */
            double eh = 0.0;
            for (int i = 0; i <= 997; ++i) {
                double t = 9.0 + i / 997.0, z, ze;
                if (bp_history_eval(c.h, t, &z, NULL)) { eh = INFINITY; break; }
                exact_b(t, &ze);
                eh = fmax(eh, fabs(z - ze));
            }
            printf("     %-5s rtol %.0e: max err %.2e (%.1f rtol), delayed values read by the "
                   "RHS %.2e, stored history %.2e; %ld steps (max %.3f s), %ld breaks, %ld "
                   "check points, %.1f ms\n", mname(methods[mi]), rtol, e, e / rtol, c.zerr, eh,
                   r.st.steps, r.st.max_step_s, r.st.breaks_hit, r.st.hist_points,
                   1e3 * r.wall_s);
            char what[120];
            snprintf(what, sizeof what, "%s rtol %.0e: max |y - exact| <= %g rtol",
                     mname(methods[mi]), rtol, C);
            CHECK_ABS(what, e / rtol, 0.0, C);
            snprintf(what, sizeof what, "%s rtol %.0e: delayed values read by RHS <= %g rtol",
                     mname(methods[mi]), rtol, C);
            CHECK_ABS(what, c.zerr / rtol, 0.0, C);
            snprintf(what, sizeof what, "%s rtol %.0e: stored history on [9,10] <= %g rtol",
                     mname(methods[mi]), rtol, C);
            CHECK_ABS(what, eh / rtol, 0.0, C);
            snprintf(what, sizeof what, "%s rtol %.0e: reads before t=0 = initial function",
                     mname(methods[mi]), rtol);
            CHECK_ABS(what, c.zerr_pre, 0.0, 0.0);
            if (ri == 0) {
                snprintf(what, sizeof what, "%s: landed (and re-inited) on breaking points 1..5",
                         mname(methods[mi]));
                CHECK(what, r.st.breaks_hit == 5 && r.st.reinits == 5);
            } else if (methods[mi] == BP_METHOD_ERK) {
                /* order 8 with the steps it lands on the 0.01 s outputs: exact up to round-off
                 * on the polynomial pieces, so there is no tolerance trend to see */
                snprintf(what, sizeof what, "%s rtol %.0e: max |y - exact| <= 1e-12 (round-off)",
                         mname(methods[mi]), rtol);
                CHECK_ABS(what, e, 0.0, 1e-12);
            } else {
                snprintf(what, sizeof what, "%s rtol %.0e: error shrinks >= 10x per 100x rtol",
                         mname(methods[mi]), rtol);
                CHECK_ABS(what, fmin(prev / e, 100.0), 100.0, 90.0);
            }
            prev = e;
            bp_history_free(c.h);
        }
    }

    /* interpolation order and the interpolation check: BDF at rtol 1e-10 takes steps up to
     * 0.66 on the polynomial pieces, CVODE's Adams (orders up to 12) up to 0.84 at 1e-8 */
    printf("     history variants (order, interpolation check):\n");
    struct { bp_method m; double rtol; int order, halvings; } v[8] = {
        {BP_METHOD_BDF, 1e-10, 3, -1}, {BP_METHOD_BDF, 1e-10, 3, 0},
        {BP_METHOD_BDF, 1e-10, 5, -1}, {BP_METHOD_BDF, 1e-10, 5, 0},
        {BP_METHOD_ADAMS, 1e-8, 3, -1}, {BP_METHOD_ADAMS, 1e-8, 3, 0},
        {BP_METHOD_ADAMS, 1e-8, 5, -1}, {BP_METHOD_ADAMS, 1e-8, 5, 0}};
    double ev[8];
    long pts[8];
    for (int k = 0; k < 8; ++k) {
        run_opts ro = {.method = v[k].m, .rtol = v[k].rtol, .atol = v[k].rtol * 1e-3,
                       .t_end = 10.0, .order = v[k].order, .halvings = v[k].halvings};
        dde_ctx c = {.m = 1, .problem = 'b', .tau = {1.0, 0.0}, .exact = exact_b};
        double y0 = 1.0;
        dde_run r = run_problem(&c, init_b, &ro, NOUT, t_out, y_out, &y0);
        ev[k] = (r.rc ? INFINITY : max_err_b(t_out, y_out, NOUT)) / ro.rtol;
        pts[k] = r.st.hist_points;
        printf("       %-5s rtol %.0e, order %d, check %-3s: max err %9.1f rtol, delayed values "
               "%9.1f rtol, %4ld points added, %ld steps\n", mname(v[k].m), ro.rtol, v[k].order,
               v[k].halvings < 0 ? "off" : "on", ev[k], c.zerr / ro.rtol, pts[k], r.st.steps);
        bp_history_free(c.h);
    }
    CHECK("bdf 1e-10, cubic, no check: misses 20 rtol (h^4 too coarse for BDF5's steps)",
          ev[0] > C);
    CHECK("adams 1e-8, quintic, no check: misses 20 rtol (Adams' order 12 outruns it)",
          ev[6] > C);
    CHECK("with the check every variant is within 20 rtol",
          ev[1] <= C && ev[3] <= C && ev[5] <= C && ev[7] <= C);
    CHECK("the quintic needs >= 10x fewer check points than the cubic",
          10 * pts[3] <= pts[1] && 10 * pts[7] <= pts[5]);

    /* z' from CVodeGetDky(t, 1) instead of an extra RHS call */
    {
        run_opts ro = {.method = BP_METHOD_BDF, .rtol = 1e-8, .atol = 1e-11, .t_end = 10.0,
                       .slope_from_dky = 1};
        dde_ctx c = {.m = 1, .problem = 'b', .tau = {1.0, 0.0}, .exact = exact_b};
        double y0 = 1.0;
        dde_run r = run_problem(&c, init_b, &ro, NOUT, t_out, y_out, &y0);
        double e = r.rc ? INFINITY : max_err_b(t_out, y_out, NOUT);
        printf("     bdf   rtol 1e-08, slope from CVodeGetDky: max err %.2e (%.1f rtol), "
               "delayed values %.2e, %ld steps, %ld driver RHS calls\n", e, e / ro.rtol,
               c.zerr, r.st.steps, r.st.slope_rhs_evals);
        CHECK_ABS("slope from CVodeGetDky(t,1): max err <= 20 rtol", e / ro.rtol, 0.0, C);
        bp_history_free(c.h);
    }
    /* why the driver re-inits at every breaking point: without, at rtol 1e-10 */
    {
        run_opts ro = {.method = BP_METHOD_BDF, .rtol = 1e-10, .atol = 1e-13, .t_end = 10.0,
                       .no_reinit = 1};
        dde_ctx c = {.m = 1, .problem = 'b', .tau = {1.0, 0.0}, .exact = exact_b};
        double y0 = 1.0;
        dde_run r = run_problem(&c, init_b, &ro, NOUT, t_out, y_out, &y0);
        double e = r.rc ? INFINITY : max_err_b(t_out, y_out, NOUT);
        printf("     bdf   rtol 1e-10 without re-init at breaking points: rc %d, max err %.2e "
               "(%.1f rtol), %ld steps\n", r.rc, e, e / ro.rtol, r.st.steps);
        CHECK("without the re-inits: fails or misses 20 rtol (the driver's default re-inits)",
              r.rc != 0 || e > C * ro.rtol);
        /* a BDF failure names the flag, the time and what to change, never BDF itself */
        CHECK("a BDF failure's hint does not suggest solver.method = bdf",
              !r.rc || (strstr(r.err, "CVODE failed with CV_") && strstr(r.err, " at t = ") &&
                        strstr(r.err, "hint: ") && !strstr(r.err, "solver.method = bdf")));
        bp_history_free(c.h);
    }
}

/* (c) u' = -exp(-tau) u(t - tau): the absolute error (max|u| = 1).  The relative error
 * grows like t^2 on this problem whatever the method: lambda = -1 is a double root of
 * lambda = -exp(-tau) exp(-lambda tau) at tau = 1, so perturbations grow like t exp(-t)
 * against the solution exp(-t); it is printed at t = 10 for information. */
static void test_tolerance_study(void)
{
    printf("(c) u' = -exp(-tau) u(t-tau), tau = 1, history exp(-t): tolerance study on [0, 10]\n");
    enum { NOUT = 201 };
    static double t_out[NOUT], y_out[NOUT];
    for (int i = 0; i < NOUT; ++i)
        t_out[i] = 0.05 * i;
    const double C = 50.0;
    bp_method methods[3] = {BP_METHOD_BDF, BP_METHOD_ADAMS, BP_METHOD_ERK};
    for (int mi = 0; mi < 3; ++mi) {
        double prev = INFINITY, worst = 0.0;
        int mono = 1, worst_erk_ok = 1;
        for (int ri = 0; ri <= 6; ++ri) {
            run_opts ro = {.method = methods[mi], .rtol = pow(10.0, -4 - ri), .t_end = 10.0};
            double rtol = ro.rtol;
            ro.atol = rtol * 1e-6;
            dde_ctx c = {.m = 1, .problem = 'c', .tau = {1.0, 0.0}, .exact = exact_c};
            double y0 = 1.0;
            dde_run r = run_problem(&c, init_exp, &ro, NOUT, t_out, y_out, &y0);
            double e = 0.0;
            for (int i = 0; i < NOUT; ++i)
                e = fmax(e, fabs(y_out[i] - exp(-t_out[i])));
            if (r.rc)
                e = INFINITY;
            double erel = fabs(y_out[NOUT - 1] / exp(-10.0) - 1.0);
            printf("     %-5s rtol %.0e: max err %.2e (%5.2f rtol), delayed values %.2e, rel err "
                   "at t = 10 %.1e, %ld steps, max step %.3f s, %.1f ms\n", mname(methods[mi]),
                   rtol, e, e / rtol, c.zerr, erel, r.st.steps, r.st.max_step_s,
                   1e3 * r.wall_s);
            mono &= e < prev;
            worst_erk_ok &= e <= 1e-3 * rtol + 2e-12;
            worst = fmax(worst, fmax(e, c.zerr) / rtol);
            prev = e;
            bp_history_free(c.h);
        }
        char what[120];
        if (methods[mi] == BP_METHOD_ERK) {
            /* steps of 0.05 s at most (it lands on the outputs): the order-8 error is far
             * below rtol at every rtol (Prince-Dormand: 1.5e-10 at rtol 1e-6, near 1e-12
             * elsewhere), no trend to see */
            snprintf(what, sizeof what, "%s: max err <= 1e-3 rtol + 2e-12 at every rtol 1e-4 .. "
                     "1e-10", mname(methods[mi]));
            CHECK(what, worst_erk_ok);
        } else {
            snprintf(what, sizeof what, "%s: error decreases monotonically, rtol 1e-4 .. 1e-10",
                     mname(methods[mi]));
            CHECK(what, mono);
        }
        snprintf(what, sizeof what, "%s: max err and delayed values <= %g rtol at every rtol",
                 mname(methods[mi]), C);
        CHECK_ABS(what, worst, 0.0, C);
    }
}

/* (d) two delays: RK4 reference on h = 1/(15 K), which contains every breaking point
 * i/3 + j/5 = (5i + 3j)/15 and makes both delays whole numbers of steps */
typedef struct {
    int K, N;
    double h;
    double *y, *f;       /* (N + 1) x 2 */
} rk_ref;

/* z(t_j + frac h), frac in {0, 1/2}, j may be negative (initial function) */
static void rk_delayed(const rk_ref *R, int j, int half, double *z)
{
    double zd[2];
    if (j < 0) {
        init_d_eval((j + 0.5 * half) * R->h, z, zd);
        return;
    }
    if (!half) {
        z[0] = R->y[2 * j];
        z[1] = R->y[2 * j + 1];
        return;
    }
    for (int i = 0; i < 2; ++i)     /* cubic Hermite midpoint, O(h^4) like RK4 */
        z[i] = 0.5 * (R->y[2 * j + i] + R->y[2 * j + 2 + i]) +
               R->h / 8.0 * (R->f[2 * j + i] - R->f[2 * j + 2 + i]);
}

static int rk_reference(rk_ref *R, int K, double t_end)
{
    R->K = K;
    R->h = 1.0 / (15.0 * K);
    R->N = (int)lround(t_end / R->h);
    R->y = malloc((size_t)(R->N + 1) * 2 * sizeof(double));
    R->f = malloc((size_t)(R->N + 1) * 2 * sizeof(double));
    if (!R->y || !R->f)
        return -1;
    int M3 = 5 * K, M5 = 3 * K;          /* 1/3 = M3 h, 1/5 = M5 h */
    double h = R->h, z3[2], z5[2];
    R->y[0] = 1.0;
    R->y[1] = 0.5;
    rk_delayed(R, -M3, 0, z3);
    rk_delayed(R, -M5, 0, z5);
    f_d(R->y, z3, z5, R->f);
    for (int n = 0; n < R->N; ++n) {
        double *yn = R->y + 2 * n, k1[2], k2[2], k3[2], k4[2], tmp[2];
        memcpy(k1, R->f + 2 * n, sizeof k1);
        rk_delayed(R, n - M3, 1, z3);
        rk_delayed(R, n - M5, 1, z5);
        for (int i = 0; i < 2; ++i) tmp[i] = yn[i] + 0.5 * h * k1[i];
        f_d(tmp, z3, z5, k2);
        for (int i = 0; i < 2; ++i) tmp[i] = yn[i] + 0.5 * h * k2[i];
        f_d(tmp, z3, z5, k3);
        rk_delayed(R, n + 1 - M3, 0, z3);
        rk_delayed(R, n + 1 - M5, 0, z5);
        for (int i = 0; i < 2; ++i) tmp[i] = yn[i] + h * k3[i];
        f_d(tmp, z3, z5, k4);
        for (int i = 0; i < 2; ++i)
            yn[2 + i] = yn[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
        f_d(yn + 2, z3, z5, R->f + 2 * n + 2);
    }
    return 0;
}

/* max |y - reference| over n_out output points (every 150th RK4 step of the fine
 * reference, K = 200) and both states */
static double max_err_vs_ref(const rk_ref *fine, const double *y_out, int n_out)
{
    double e = 0.0;
    for (int i = 0; i < n_out; ++i)
        for (int j = 0; j < 2; ++j)
            e = fmax(e, fabs(y_out[2 * i + j] - fine->y[2 * (i * 150) + j]));
    return e;
}

static void test_two_delays(void)
{
    printf("(d) two delays 1/3, 1/5 (2 states) against a fixed-step RK4 reference on [0, 10]\n");
    double tb0 = now_s();
    rk_ref fine = {0}, coarse = {0};
    int ok = rk_reference(&fine, 200, 10.0) == 0 && rk_reference(&coarse, 100, 10.0) == 0;
    double ref_ms = 1e3 * (now_s() - tb0);
    CHECK("RK4 references built", ok);
    if (!ok)
        return;
    enum { NOUT = 201 };
    static double t_out[NOUT], y_out[NOUT * 2];
    double dref = 0.0, scale = 0.0;
    for (int i = 0; i < NOUT; ++i) {
        t_out[i] = 0.05 * i;
        for (int j = 0; j < 2; ++j) {
            double a = fine.y[2 * (i * 150) + j], b = coarse.y[2 * (i * 75) + j];
            dref = fmax(dref, fabs(a - b));
            scale = fmax(scale, fabs(a));
        }
    }
    printf("     RK4 h = 1/3000 vs 1/1500: max diff %.2e (fine-grid error ~ diff/15), "
           "max|y| %.3f, %.0f ms\n", dref, scale, ref_ms);
    CHECK_ABS("RK4 reference converged (h vs 2h diff)", dref, 0.0, 1e-11);

    /* the breaking points of 0 through 1/3 and 1/5, order 2 on [0, 1] */
    double *bt = NULL;
    int *bs = NULL, nb = 0;
    double tau[2] = {1.0 / 3.0, 1.0 / 5.0}, src = 0.45;
    bp_dde_breakpoints(0.0, 1.0, 2, tau, 2, 0, NULL, &bt, &bs, &nb);
    double want[5] = {0.2, 1.0 / 3.0, 0.4, 8.0 / 15.0, 2.0 / 3.0}, be = nb == 5 ? 0.0 : 1.0;
    for (int i = 0; i < nb && nb == 5; ++i)
        be = fmax(be, fabs(bt[i] - want[i]));
    CHECK_ABS("breaking points (order 2): 1/5 1/3 2/5 8/15 2/3", be, 0.0, 1e-15);
    free(bt);
    free(bs);
    bp_dde_breakpoints(0.0, 1.0, 2, tau, 1, 1, &src, &bt, &bs, &nb);
    CHECK("with a source at 0.45 (order 1): 1/5 1/3 0.45(src) 0.65 0.7833",
          nb == 5 && bs[2] == 0 && bt[2] == 0.45 && fabs(bt[3] - 0.65) < 1e-15 &&
              fabs(bt[4] - (0.45 + 1.0 / 3.0)) < 1e-15 && bs[3] == -1);
    free(bt);
    free(bs);

    const double C = 20.0;
    bp_method methods[3] = {BP_METHOD_BDF, BP_METHOD_ADAMS, BP_METHOD_ERK};
    for (int mi = 0; mi < 3; ++mi) {
        double prev = INFINITY;
        for (int ri = 0; ri < 2; ++ri) {
            run_opts ro = {.method = methods[mi], .rtol = ri == 0 ? 1e-7 : 1e-9, .t_end = 10.0};
            double rtol = ro.rtol;
            ro.atol = rtol * 1e-3;
            dde_ctx c = {.m = 2, .problem = 'd', .tau = {1.0 / 3.0, 1.0 / 5.0}};
            double y0[2] = {1.0, 0.5};
            dde_run r = run_problem(&c, init_d, &ro, NOUT, t_out, y_out, y0);
            double e = r.rc ? INFINITY : max_err_vs_ref(&fine, y_out, NOUT);
            printf("     %-5s rtol %.0e: max err %.2e (%.1f rtol max|y|), %ld steps, "
                   "%ld breaks, %.1f ms\n", mname(methods[mi]), rtol, e, e / rtol / scale,
                   r.st.steps, r.st.breaks_hit, 1e3 * r.wall_s);
            char what[120];
            snprintf(what, sizeof what, "%s rtol %.0e: max err <= %g rtol max|y|",
                     mname(methods[mi]), rtol, C);
            CHECK_ABS(what, e / rtol / scale, 0.0, C);
            if (ri == 0) {
                /* 20 combinations with 1 <= i + j <= 5; 3/3 = 5/5 = 1 merge */
                snprintf(what, sizeof what, "%s: 19 breaking points i/3 + j/5, i + j <= 5",
                         mname(methods[mi]));
                CHECK(what, r.st.breaks_hit == 19);
            } else if (methods[mi] != BP_METHOD_ERK) {   /* ERK: no trend, see below */
                snprintf(what, sizeof what, "%s: error shrinks >= 10x for 100x rtol",
                         mname(methods[mi]));
                CHECK_ABS(what, fmin(prev / e, 100.0), 100.0, 90.0);
            }
            prev = e;
            bp_history_free(c.h);
        }
    }
    /* the same through a store function (z = (x + y, x - y), default absolute tolerance of
     * the interpolation check from the size of z) */
    {
        run_opts ro = {.method = BP_METHOD_BDF, .rtol = 1e-9, .atol = 1e-12, .t_end = 10.0};
        dde_ctx c = {.m = 2, .problem = 'd', .tau = {1.0 / 3.0, 1.0 / 5.0}, .sum_diff = 1};
        double y0[2] = {1.0, 0.5};
        dde_run r = run_problem(&c, init_d_sum_diff, &ro, NOUT, t_out, y_out, y0);
        double e = r.rc ? INFINITY : max_err_vs_ref(&fine, y_out, NOUT);
        printf("     bdf   rtol 1e-09 with a store function z = (x+y, x-y): max err %.2e (%.1f "
               "rtol max|y|), %ld steps, %ld check points\n", e, e / ro.rtol / scale,
               r.st.steps, r.st.hist_points);
        CHECK_ABS("store function z = (x+y, x-y): max err <= 20 rtol max|y|",
                  e / ro.rtol / scale, 0.0, C);
        bp_history_free(c.h);
    }
    free(fine.y); free(fine.f); free(coarse.y); free(coarse.f);
}

/* (e) the initial function */
static int failing_init(double t, double *z, double *zd, void *user)
{
    (void)t; (void)z; (void)zd; (void)user;
    return 1;
}

static void test_initial_function(void)
{
    printf("(e) history before t = 0 from the initial function\n");
    bp_history *h;
    if (bp_history_create(2, 0.25, smooth_init, NULL, &h)) {
        CHECK("create", 0);
        return;
    }
    double z[2], zd[2], ze[2], zde[2];
    smooth_f(0.7, ze, zde);
    CHECK("before any push: every query is the initial function (bitwise)",
          bp_history_eval(h, 0.7, z, zd) == 0 && z[0] == ze[0] && zd[1] == zde[1]);
    CHECK("t_min = -inf while the initial function applies",
          isinf(bp_history_t_min(h)) && bp_history_t_min(h) < 0);
    /* stored solution differs from the history: z = 2 + t on t >= 0 */
    for (int k = 0; k <= 10; ++k) {
        double t = 0.1 * k, v[2] = {2 + t, 2 + t}, s[2] = {1, 1};
        bp_history_push(h, t, v, s);
        if (k == 1) {
            smooth_f(-0.3, ze, zde);
            CHECK("before t0 after pushes: initial function (bitwise)",
                  bp_history_eval(h, -0.3, z, zd) == 0 && z[0] == ze[0] && z[1] == ze[1] &&
                      zd[0] == zde[0] && zd[1] == zde[1]);
            CHECK("at t0: the stored value (right side of the t0 jump)",
                  bp_history_eval(h, 0.0, z, zd) == 0 && z[0] == 2.0 && zd[0] == 1.0);
            bp_history_eval(h, 0.05, z, zd);
            CHECK_ABS("on [0, t1]: the stored solution, not the initial function", z[0], 2.05,
                      1e-15);
        }
    }
    CHECK("after the run passed t0 + max_delay: initial function gone (ETOO_OLD)",
          bp_history_eval(h, -0.3, z, zd) == BP_HISTORY_ETOO_OLD &&
              bp_history_eval(h, 0.0, z, zd) == BP_HISTORY_ETOO_OLD);
    /* the entry at or before 1.0 - 0.25 and its left neighbour (the quintic's stencil) */
    CHECK_ABS("t_min = oldest kept entry = 0.6", bp_history_t_min(h), 0.6, 1e-15);
    bp_history_free(h);
    bp_history_create(1, 1.0, failing_init, NULL, &h);
    CHECK("a failing initial function gives EINIT",
          h && bp_history_eval(h, -1.0, z, zd) == BP_HISTORY_EINIT);
    bp_history_free(h);
}

/* (f) bounded memory */
static void test_bounded_memory(void)
{
    printf("(f) memory bounded by the delay, not the run length\n");
    bp_history *h;
    bp_history_create(3, 1.0, NULL, NULL, &h);
    if (!h)
        return;
    double z[3] = {0}, zd[3] = {0};
    double t0 = now_s();
    for (long k = 0; k < 1000000; ++k)
        bp_history_push(h, 1e-3 * (double)k, z, zd);
    printf("     1e6 pushes at dt = 1e-3 s, max_delay 1 s: count %ld, peak %ld, cap %ld, "
           "%.1f ms\n", h->count, h->peak_count, h->cap, 1e3 * (now_s() - t0));
    CHECK("1e6 pushes: peak count <= 1/1e-3 + 4 and capacity <= 2048",
          h->peak_count <= 1004 && h->cap <= 2048);
    bp_history_free(h);

    dde_ctx c = {.m = 1, .problem = 'f', .tau = {1.0, 0.0}, .exact = exact_f};
    double y0 = 0.0, t_out[3] = {0.0, 999.5, 1000.0}, y_out[3];
    run_opts ro = {.method = BP_METHOD_BDF, .rtol = 1e-8, .atol = 1e-12, .t_end = 1000.0};
    dde_run r = run_problem(&c, init_sin, &ro, 3, t_out, y_out, &y0);
    double e = fmax(fabs(y_out[1] - sin(M_PI / 2 * 999.5)), fabs(y_out[2] - sin(M_PI / 2 * 1000)));
    double per_unit = (double)r.st.steps / ro.t_end;
    printf("     y' = -(pi/2) y(t-1), y = sin(pi t/2): t = 1000 in %ld steps (%.1f per delay), "
           "count at the end %ld, peak %ld (restarts at the breaking points 1..5), cap %ld, "
           "err at t = 1000 %.2e = %.2f rtol per step, %.1f ms\n", r.st.steps, per_unit,
           c.h ? c.h->count : -1L, c.h ? c.h->peak_count : -1L, c.h ? c.h->cap : -1L, e,
           e / ro.rtol / (double)r.st.steps, 1e3 * r.wall_s);
    CHECK("run to t = 1000 succeeded", r.rc == 0);
    if (c.h) {
        CHECK_ABS("count at the end / steps per delay (O(Dt/h), not O(T/h))",
                  (double)c.h->count / per_unit, 1.0, 0.5);
        CHECK_ABS("peak count / steps per delay", (double)c.h->peak_count / per_unit, 0.0,
                  6.0);
        CHECK("capacity <= 2 peak count + 64, and < steps / 100",
              c.h->cap <= 2 * c.h->peak_count + 64 && c.h->cap * 100 < r.st.steps);
    }
    /* neutral mode: errors neither grow nor decay, so each step may leave ~rtol behind */
    CHECK_ABS("neutral oscillation at t = 1000: err <= rtol x steps", e / ro.rtol / r.st.steps,
              0.0, 1.0);
    bp_history_free(c.h);
}

/* (g) the delay against the natural step, on u' = c u(t - tau), u = exp(lambda t),
 * lambda = -0.5 + i (2 states): tau = 0.002 is ~25x shorter than CVODE's step at rtol 1e-8,
 * tau = 1 is ~20x longer.  The bound is 5 rtol here (a damped problem: errors do not pile
 * up over the 5000 capped steps). */
static void test_short_delay(void)
{
    printf("(g) the delay against the natural step: u' = c u(t - tau), u = exp((-0.5 + i) t)\n");
    enum { NOUT = 201 };
    static double t_out[NOUT], y_out[2 * NOUT];
    for (int i = 0; i < NOUT; ++i)
        t_out[i] = 0.05 * i;
    double C = 5.0, err[2][2], zerr[2][2];
    long extrap[2][2], steps[2][2];
    double taus[2] = {0.002, 1.0};
    for (int ti = 0; ti < 2; ++ti)
        for (int capped = 0; capped < 2; ++capped) {
            run_opts ro = {.method = BP_METHOD_BDF, .rtol = 1e-8, .atol = 1e-11, .t_end = 10.0,
                           .no_cap = !capped};
            dde_ctx c = {.m = 2, .problem = 'g', .tau = {taus[ti], 0.0}, .exact = exact_g,
                         .lenient = 1};
            double y0[2] = {1.0, 0.0};
            dde_run r = run_problem(&c, init_g, &ro, NOUT, t_out, y_out, y0);
            double e = 0.0;
            for (int i = 0; i < NOUT; ++i) {
                double ze[2];
                exact_g(t_out[i], ze);
                e = fmax(e, fmax(fabs(y_out[2 * i] - ze[0]), fabs(y_out[2 * i + 1] - ze[1])));
            }
            if (r.rc)
                e = INFINITY;
            err[ti][capped] = e / ro.rtol;
            zerr[ti][capped] = c.zerr / ro.rtol;
            extrap[ti][capped] = c.n_extrap;
            steps[ti][capped] = r.st.steps;
            printf("     tau %.3f s, %s: max err %.2e (%.1f rtol), %ld reads past t_last (up to "
                   "%.4f s = %.0f delays), delayed values %.1f rtol, %ld steps, max step "
                   "%.4f s, %.1f ms\n", taus[ti], capped ? "step capped at tau" : "no step cap",
                   e, e / ro.rtol, c.n_extrap, c.max_extrap_s, c.max_extrap_s / taus[ti],
                   zerr[ti][capped], r.st.steps, r.st.max_step_s, 1e3 * r.wall_s);
            bp_history_free(c.h);
        }
    CHECK("tau << step, no cap: the RHS read extrapolations past the last step",
          extrap[0][0] > 0);
    CHECK_ABS("tau << step, no cap: misses 5 rtol", fmin(err[0][0], C), C, 0.0);
    CHECK_ABS("tau << step, no cap: delayed values read by the RHS miss 5 rtol",
              fmin(zerr[0][0], C), C, 0.0);
    CHECK("tau << step, capped: no read past the last accepted step", extrap[0][1] == 0);
    CHECK_ABS("tau << step, capped: max err / rtol <= 5", err[0][1], 0.0, C);
    CHECK_ABS("tau << step, capped: delayed values read by the RHS / rtol <= 5", zerr[0][1],
              0.0, C);
    CHECK("tau >> step: the cap is inactive (same steps), no extrapolation either way",
          steps[1][0] == steps[1][1] && extrap[1][0] == 0 && extrap[1][1] == 0);
    CHECK_ABS("tau >> step: max err / rtol <= 5", err[1][1], 0.0, C);
    /* ERK through the same cap: its steps too stop short of the delay */
    run_opts ro = {.method = BP_METHOD_ERK, .rtol = 1e-8, .atol = 1e-11, .t_end = 10.0};
    dde_ctx c = {.m = 2, .problem = 'g', .tau = {taus[0], 0.0}, .exact = exact_g, .lenient = 1};
    double y0[2] = {1.0, 0.0};
    dde_run r = run_problem(&c, init_g, &ro, NOUT, t_out, y_out, y0);
    double e = r.rc ? INFINITY : 0.0;
    for (int i = 0; !r.rc && i < NOUT; ++i) {
        double ze[2];
        exact_g(t_out[i], ze);
        e = fmax(e, fmax(fabs(y_out[2 * i] - ze[0]), fabs(y_out[2 * i + 1] - ze[1])));
    }
    printf("     tau %.3f s, erk, step capped at tau: max err %.2e (%.1f rtol), %ld reads past "
           "t_last, delayed values %.1f rtol, %ld steps, max step %.4f s\n", taus[0], e,
           e / ro.rtol, c.n_extrap, c.zerr / ro.rtol, r.st.steps, r.st.max_step_s);
    CHECK("erk, tau << step, capped: no read past the last accepted step and max step <= tau",
          c.n_extrap == 0 && r.st.max_step_s <= taus[0] * (1 + 1e-9));
    CHECK_ABS("erk, tau << step, capped: max err / rtol <= 5", e / ro.rtol, 0.0, C);
    CHECK_ABS("erk, tau << step, capped: delayed values read by the RHS / rtol <= 5",
              c.zerr / ro.rtol, 0.0, C);
    bp_history_free(c.h);
}

/* (h) a source: y' = -y(t-1) + g, g = 1 until t_s = 1.5 and 0 after, and y jumps by +0.25
 * at t_s (at_source changes y and switches the RHS).  Exact: on half-unit pieces
 * [j/2, (j+1)/2], y = q_j(s), q_j(s) = q_{j-1}(1/2) (+ 0.25 at j = 3) - int_0^s q_{j-2} + g s,
 * q_{-1} = q_{-2} = 1; right-continuous at t_s. */
#define H_TS 1.5
#define H_JUMP 0.25
#define NHALF 20
static double hpiece[NHALF][NHALF + 3];

static void build_half_pieces(void)
{
    static const double one[1] = {1.0};
    memset(hpiece, 0, sizeof hpiece);
    for (int j = 0; j < NHALF; ++j) {
        const double *prev = j >= 1 ? hpiece[j - 1] : one, *del = j >= 2 ? hpiece[j - 2] : one;
        int dp = j >= 1 ? j : 0, dd = j >= 2 ? j - 1 : 0;
        hpiece[j][0] = poly_eval(prev, dp, 0.5) + (j == 3 ? H_JUMP : 0.0);
        for (int k = 0; k <= dd; ++k)
            hpiece[j][k + 1] -= del[k] / (k + 1);
        if (j < 3)
            hpiece[j][1] += 1.0;
    }
}

static void exact_h(double t, double *z)
{
    if (t <= 0.0) {
        z[0] = 1.0;
        return;
    }
    int j = (int)floor(2.0 * t);
    if (j >= NHALF)
        j = NHALF - 1;
    z[0] = poly_eval(hpiece[j], j + 1, t - 0.5 * j);
}

typedef struct {
    dde_ctx c;
    int after;              /* the RHS's switch, set by at_source */
} h_ctx;

static int h_rhs(double t, const double *y, double *yd, void *user)
{
    (void)y;
    h_ctx *hc = user;
    double z;
    int rc = read_delayed(&hc->c, t - 1.0, &z);
    if (rc)
        return rc;
    yd[0] = -z + (hc->after ? 0.0 : 1.0);
    return 0;
}

static int h_source(int k, double t, double *y, void *user)
{
    (void)t;
    h_ctx *hc = user;
    if (k != 0)
        return -1;
    y[0] += H_JUMP;
    hc->after = 1;
    return 0;
}

static void test_source(void)
{
    printf("(h) a source at t_s = 1.5 (RHS switch + state jump) on y' = -y(t-1) + g(t)\n");
    build_half_pieces();
    double zl, zr;
    exact_h(1.5 - 1e-12, &zl);
    exact_h(1.5, &zr);
    CHECK_ABS("exact pieces: the jump at t_s is 0.25", zr - zl, H_JUMP, 1e-10);
    enum { NOUT = 1000 };
    static double t_out[NOUT], y_out[NOUT];
    for (int i = 0; i < NOUT; ++i)
        t_out[i] = 0.01 * i + 0.005;
    const double C = 20.0;
    bp_method methods[3] = {BP_METHOD_BDF, BP_METHOD_ADAMS, BP_METHOD_ERK};
    for (int mi = 0; mi < 3; ++mi) {
        double rtol = 1e-8, ts = H_TS;
        h_ctx hc = {.c = {.m = 1, .problem = 'h', .tau = {1.0, 0.0}, .exact = exact_h}};
        bp_jacpattern pat;
        bp_jacpattern_init(&pat, 1);
        bp_jacpattern_finalize(&pat);
        if (bp_history_create(1, 1.0, init_b, NULL, &hc.c.h)) {
            CHECK("create", 0);
            return;
        }
        bp_ode ode = {.n = 1, .rhs = h_rhs, .jac = methods[mi] == BP_METHOD_BDF ? dde_jac : NULL,
                      .pattern = &pat, .user = &hc.c};
        bp_solver_opts o = {.method = methods[mi], .erk_order = 8, .linear_solver = BP_LS_DENSE,
                            .rtol = rtol, .atol = rtol * 1e-3, .max_steps = 1000000};
        bp_dde d = {.ode = &ode, .hist = hc.c.h, .n_delays = 1, .delays_s = hc.c.tau,
                    .n_sources = 1, .sources_s = &ts, .at_source = h_source,
                    .source_user = &hc};
        bp_dde_stats st;
        char err[256];
        double y0 = 1.0, t0 = now_s();
        int rc = bp_dde_integrate(&d, &o, 0.0, &y0, 10.0, NOUT, t_out, y_out, &st, err,
                                  sizeof err);
        double wall = now_s() - t0, e = 0.0;
        if (rc)
            printf("     run failed: %s\n", err);
        for (int i = 0; i < NOUT; ++i) {
            double ye;
            exact_h(t_out[i], &ye);
            e = fmax(e, fabs(y_out[i] - ye));
        }
        if (rc)
            e = INFINITY;
        printf("     %-5s rtol 1e-08: max err %.2e (%.1f rtol), delayed values %.2e (%.1f rtol), "
               "%ld steps, %ld breaks, %ld re-inits, %.1f ms\n", mname(methods[mi]), e, e / rtol,
               hc.c.zerr, hc.c.zerr / rtol, st.steps, st.breaks_hit, st.reinits, 1e3 * wall);
        char what[120];
        snprintf(what, sizeof what, "%s: max err <= %g rtol across the source", mname(methods[mi]),
                 C);
        CHECK_ABS(what, e / rtol, 0.0, C);
        snprintf(what, sizeof what, "%s: delayed values across the jump <= %g rtol",
                 mname(methods[mi]), C);
        CHECK_ABS(what, hc.c.zerr / rtol, 0.0, C);
        snprintf(what, sizeof what, "%s: 11 breaking points (1..5, 1.5, 2.5..6.5), all re-inited",
                 mname(methods[mi]));
        CHECK(what, st.breaks_hit == 11 && st.reinits == 11 && hc.after == 1);
        bp_history_free(hc.c.h);
        bp_jacpattern_free(&pat);
    }
}

/* ---------------------------------------------------------------------------------------
 * (j) the kept quintic stencils: non-monotone queries alternating between two intervals (as
 * an ERK step's stages do) are exact on a quintic, and after a pop and a push of different
 * values at the same time the next query uses the new values, not the kept stencil */

static void quintic_f(double t, double c, double *z, double *zd)
{
    /* f = t^5 - 2 t^3 + t, plus c (t-3)^2 (t-4)^2, which leaves t = 3 and 4 unchanged */
    double u = t - 3.0, v = t - 4.0;
    z[0] = ((t * t - 2.0) * t * t + 1.0) * t + c * u * u * v * v;
    zd[0] = (5.0 * t * t - 6.0) * t * t + 1.0 + c * 2.0 * u * v * (u + v);
}

static void test_kept_stencils(void)
{
    bp_history *h;
    if (bp_history_create(1, 100.0, NULL, NULL, &h))
        return;
    double z, zd;
    for (int k = 0; k <= 5; ++k) {
        quintic_f(k, 0.0, &z, &zd);
        bp_history_push(h, k, &z, &zd);
    }
    const double q[] = {2.3, 3.7, 2.9, 3.1, 2.05, 3.95, 4.5, 2.5, 4.25};
    double worst = 0.0;
    for (int i = 0; i < 9; ++i) {
        double ze, zde, zi, zdi;
        quintic_f(q[i], 0.0, &ze, &zde);
        bp_history_eval(h, q[i], &zi, &zdi);
        worst = fmax(worst, fmax(fabs(zi - ze) / fabs(ze), fabs(zdi - zde) / fabs(zde)));
    }
    printf("  kept stencils: worst relative error %.2e over 9 alternating queries\n", worst);
    CHECK("alternating queries on a quintic: exact to 1e-12", worst < 1e-12);
    bp_history_pop(h);
    quintic_f(5.0, 2.0, &z, &zd);             /* a different quintic through t = 3, 4 */
    bp_history_push(h, 5.0, &z, &zd);
    double ze, zde, zi, zdi;
    quintic_f(4.5, 2.0, &ze, &zde);
    bp_history_eval(h, 4.5, &zi, &zdi);
    CHECK("after pop and push: the query uses the new entry (1e-12)",
          fabs(zi - ze) < 1e-12 * fabs(ze) && fabs(zdi - zde) < 1e-12 * fabs(zde));
    bp_history_free(h);
}

int main(void)
{
    double t0 = now_s();
    bp_check_begin("history");
    test_interpolation_order();
    test_ring_and_push();
    test_unit_delay();
    test_tolerance_study();
    test_two_delays();
    test_initial_function();
    test_bounded_memory();
    test_short_delay();
    test_source();
    test_kept_stencils();
    double wall = now_s() - t0;
    /* information only: speed targets live in make bench, never in a timed unit test */
    printf("total %.2f s\n", wall);
    return bp_check_end();
}
