/* history.c - ring buffer of accepted steps with Hermite read-back (history.h). */
#include "ode/history.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Slot layout: [t, flags, z[m], z'[m]]. */
#define F_BREAK 1.0

static long slot(const bp_history *h, long i)
{
    long j = h->head + i;
    return j >= h->cap ? j - h->cap : j;
}

static double *entry(const bp_history *h, long i)
{
    return h->buf + (size_t)slot(h, i) * (size_t)h->stride;
}

static double t_of(const bp_history *h, long i)
{
    return entry(h, i)[0];
}

static int is_break(const bp_history *h, long i)
{
    return entry(h, i)[1] != 0.0;
}

static double time_tol(const bp_history *h)
{
    double tl = h->count ? fabs(t_of(h, h->count - 1)) : 0.0;
    return BP_HISTORY_TIME_TOL * (tl + h->max_delay_s);
}

int bp_history_create(int m, double max_delay_s, bp_history_init_fn init, void *init_user,
                      bp_history **out)
{
    *out = NULL;
    if (m < 1 || !(max_delay_s >= 0.0) || !isfinite(max_delay_s))
        return BP_HISTORY_EARG;
    bp_history *h = calloc(1, sizeof *h);
    if (!h)
        return BP_HISTORY_ENOMEM;
    h->m = m;
    h->max_delay_s = max_delay_s;
    h->init = init;
    h->init_user = init_user;
    h->order = 5;
    h->left_after_s = INFINITY;
    h->stride = 2 + 2 * m;
    h->work = malloc(2 * (size_t)m * sizeof(double));
    h->c5 = malloc(12 * ((size_t)m + 1) * sizeof(double));
    h->c5_first[0] = h->c5_first[1] = -1;
    if (!h->work || !h->c5 || bp_history_reserve(h, 64)) {
        bp_history_free(h);
        return BP_HISTORY_ENOMEM;
    }
    h->n_grow = 0;
    *out = h;
    return 0;
}

void bp_history_free(bp_history *h)
{
    if (!h)
        return;
    free(h->buf);
    free(h->work);
    free(h->c5);
    free(h);
}

int bp_history_set_order(bp_history *h, int order)
{
    if (order != 3 && order != 5)
        return BP_HISTORY_EARG;
    h->order = order;
    return 0;
}

int bp_history_reserve(bp_history *h, long n)
{
    if (n <= h->cap)
        return 0;
    double *b = realloc(h->buf, (size_t)n * (size_t)h->stride * sizeof(double));
    if (!b)
        return BP_HISTORY_ENOMEM;
    h->buf = b;
    h->n_grow++;
    h->gen++;
    if (h->head + h->count > h->cap) {
        /* wrapped: move the oldest run [head, cap) to the end of the larger ring */
        long run = h->cap - h->head, nh = n - run;
        memmove(b + (size_t)nh * (size_t)h->stride, b + (size_t)h->head * (size_t)h->stride,
                (size_t)run * (size_t)h->stride * sizeof(double));
        h->head = nh;
    } else if (h->count == 0) {
        h->head = 0;
    }
    h->cap = n;
    return 0;
}

static void put(bp_history *h, long i, double t, const double *z, const double *zdot,
                double flags)
{
    double *e = entry(h, i);
    e[0] = t;
    e[1] = flags;
    memcpy(e + 2, z, (size_t)h->m * sizeof(double));
    memcpy(e + 2 + h->m, zdot, (size_t)h->m * sizeof(double));
}

int bp_history_push(bp_history *h, double t, const double *z, const double *zdot)
{
    if (!h || !isfinite(t))
        return BP_HISTORY_EARG;
    h->n_push++;
    h->gen++;
    /* re-initialisation at an earlier time: drop what lies after t */
    while (h->count > 0 && t_of(h, h->count - 1) > t) {
        h->count--;
        h->n_truncated++;
    }
    long n = h->count;
    if (n > 0 && t_of(h, n - 1) == t && (n == 1 || t_of(h, n - 2) == t)) {
        put(h, n - 1, t, z, zdot, entry(h, n - 1)[1]);   /* replace the (right) limit */
    } else {
        if (n == h->cap && bp_history_reserve(h, 2 * h->cap))
            return BP_HISTORY_ENOMEM;
        int jump = n > 0 && t_of(h, n - 1) == t;
        if (jump)
            entry(h, n - 1)[1] = F_BREAK;                 /* the left limit */
        put(h, n, t, z, zdot, jump ? F_BREAK : 0.0);      /* append (right limit if jump) */
        h->count++;
    }
    if (h->count > h->peak_count)
        h->peak_count = h->count;
    /* trim: the oldest possible query lies in the interval starting at the last entry <= cut;
     * keep that entry and its left neighbour (the quintic's stencil), so that trimming never
     * changes an interpolated value */
    double cut = t - h->max_delay_s - time_tol(h);
    while (h->count >= 3 && t_of(h, 2) <= cut) {
        h->head = slot(h, 1);
        h->count--;
        h->n_trimmed++;
        h->trimmed = 1;
        h->cursor--;
    }
    if (h->cursor < 0 || h->cursor >= h->count)
        h->cursor = 0;
    return 0;
}

int bp_history_pop(bp_history *h)
{
    if (!h || h->count == 0)
        return BP_HISTORY_EARG;
    h->gen++;
    h->count--;
    if (h->cursor >= h->count)
        h->cursor = h->count > 0 ? h->count - 1 : 0;
    return 0;
}

int bp_history_mark_break(bp_history *h)
{
    if (!h || h->count == 0)
        return BP_HISTORY_EARG;
    h->gen++;
    entry(h, h->count - 1)[1] = F_BREAK;
    return 0;
}

/* Largest entry index k with t_k <= q, given t_0 <= q.  Forward from the cursor by
 * galloping (O(1) for monotone queries advancing a few entries per call), else binary
 * search (O(log n)). */
static long find(bp_history *h, double q)
{
    long n = h->count, c = h->cursor, lo, hi;
    h->n_probe++;
    if (t_of(h, c) <= q) {
        h->n_probe++;
        if (c == n - 1 || q < t_of(h, c + 1))
            return c;
        lo = c + 1;                    /* t_lo <= q */
        long step = 1;
        while (lo + step < n) {
            h->n_probe++;
            if (t_of(h, lo + step) > q)
                break;
            lo += step;
            step *= 2;
        }
        hi = lo + step < n ? lo + step - 1 : n - 1;
    } else {
        lo = 0;
        hi = c - 1;
    }
    while (lo < hi) {                  /* t_lo <= q; the answer lies in [lo, hi] */
        long mid = lo + (hi - lo + 1) / 2;
        h->n_probe++;
        if (t_of(h, mid) <= q)
            lo = mid;
        else
            hi = mid - 1;
    }
    return h->cursor = lo;
}

/* Cubic Hermite on entries a, b (t_a < t_b) at q (q may lie outside: extrapolation). */
static void hermite3(const bp_history *h, long a, long b, double q, double *z, double *zd)
{
    const double *ea = entry(h, a), *eb = entry(h, b);
    int m = h->m;
    double dt = eb[0] - ea[0], s = (q - ea[0]) / dt, s1 = s - 1.0;
    double h00 = (1 + 2 * s) * s1 * s1, h10 = s * s1 * s1 * dt;
    double h01 = s * s * (3 - 2 * s), h11 = s * s * s1 * dt;
    double d00 = 6 * s * s1 / dt, d10 = s1 * (3 * s - 1), d11 = s * (3 * s - 2);
    for (int i = 0; i < m; ++i) {
        double y0 = ea[2 + i], y1 = eb[2 + i], p0 = ea[2 + m + i], p1 = eb[2 + m + i];
        z[i] = h00 * y0 + h10 * p0 + h01 * y1 + h11 * p1;
        zd[i] = d00 * (y0 - y1) + d10 * p0 + d11 * p1;
    }
}

/* Quintic Hermite through entries a, a+1, a+2 (values and slopes), Newton form on the
 * doubled nodes x0 x0 x1 x1 x2 x2, at q.  The divided differences of the last two stencils
 * are kept (h->c5, valid while h->gen and the first entry are the same): the stages of one
 * step query the same two intervals in turn (their times are not monotone), so most calls
 * only evaluate the polynomial. */
static void hermite5(bp_history *h, long a, double q, double *z, double *zd)
{
    int m = h->m, c = h->c5_first[0] == a && h->c5_gen[0] == h->gen ? 0
                    : h->c5_first[1] == a && h->c5_gen[1] == h->gen ? 1 : -1;
    if (c < 0) {
        c = h->c5_next;
        h->c5_next = 1 - c;
    }
    double *x = h->c5 + (size_t)c * (6 + 6 * (size_t)m), *dd = x + 6;
    if (h->c5_first[c] != a || h->c5_gen[c] != h->gen) {
        const double *e[3] = {entry(h, a), entry(h, a + 1), entry(h, a + 2)};
        for (int j = 0; j < 6; ++j)
            x[j] = e[j / 2][0];
        for (int i = 0; i < m; ++i) {
            double *d = dd + 6 * i;
            for (int j = 0; j < 6; ++j)
                d[j] = e[j / 2][2 + i];
            /* order 1: slopes on doubled nodes, secants between */
            for (int j = 5; j >= 1; --j)
                d[j] = (j % 2) ? e[j / 2][2 + m + i] : (d[j] - d[j - 1]) / (x[j] - x[j - 1]);
            for (int k = 2; k <= 5; ++k)
                for (int j = 5; j >= k; --j)
                    d[j] = (d[j] - d[j - 1]) / (x[j] - x[j - k]);
        }
        h->c5_first[c] = a;
        h->c5_gen[c] = h->gen;
    }
    for (int i = 0; i < m; ++i) {
        const double *d = dd + 6 * i;
        double p = d[5], dp = 0.0;
        for (int j = 4; j >= 0; --j) {
            dp = dp * (q - x[j]) + p;
            p = p * (q - x[j]) + d[j];
        }
        z[i] = p;
        zd[i] = dp;
    }
}

/* Interpolate on [t_k, t_k+1] (k + 1 < n, t_k < t_k+1).  Order 5: the quintic on nodes
 * k-1, k, k+1 unless t_k is a breaking point, the first entry, or the outer interval is
 * shorter than a quarter of this one; then likewise on k, k+1, k+2; else the cubic.  (A
 * much shorter outer interval, e.g. the first step after a re-init followed by a 10^4 times
 * longer one, makes the quintic amplify the data's errors like (h/h_outer)^2: measured 7e3
 * rtol on exactly linear data.)  The left stencil is preferred because it already exists
 * when the interval is created: the interpolant a step was checked with (bp_dde_integrate)
 * is the one used later, and trimming keeps its node. */
#define BP_STENCIL_RATIO 4.0

static void interp(bp_history *h, long k, double q, double *z, double *zd)
{
    long n = h->count;
    if (h->order == 5) {
        double tk = t_of(h, k), tk1 = t_of(h, k + 1), w = (tk1 - tk) / BP_STENCIL_RATIO;
        if (k >= 1 && !is_break(h, k) && tk - t_of(h, k - 1) >= w) {
            hermite5(h, k - 1, q, z, zd);
            return;
        }
        if (k + 2 < n && !is_break(h, k + 1) && t_of(h, k + 2) - tk1 >= w) {
            hermite5(h, k, q, z, zd);
            return;
        }
    }
    hermite3(h, k, k + 1, q, z, zd);
}

int bp_history_eval(bp_history *h, double t_query, double *z_out, double *zdot_out)
{
    if (!h || !isfinite(t_query))
        return BP_HISTORY_EARG;
    double *z = z_out ? z_out : h->work, *zd = zdot_out ? zdot_out : h->work + h->m;
    h->n_eval++;
    if (h->count == 0 || t_query < t_of(h, 0)) {
        if (h->trimmed)
            return BP_HISTORY_ETOO_OLD;
        if (!h->init || h->init(t_query, z, zd, h->init_user))
            return BP_HISTORY_EINIT;
        return 0;
    }
    long n = h->count, k = find(h, t_query);
    const double *e = entry(h, k);
    if (t_query == e[0]) {
        if (t_query > h->left_after_s && k > 0 && t_of(h, k - 1) == t_query)
            e = entry(h, k - 1);                   /* the left limit of the jump */
        memcpy(z, e + 2, (size_t)h->m * sizeof(double));
        memcpy(zd, e + 2 + h->m, (size_t)h->m * sizeof(double));
        return 0;
    }
    if (k < n - 1) {
        interp(h, k, t_query, z, zd);
        return 0;
    }
    /* beyond the last stored time: continue the last interval's polynomial (linear from a
     * lone entry or from a right limit, whose neighbour lies across the jump) */
    if (n >= 2 && t_of(h, n - 2) < e[0]) {
        interp(h, n - 2, t_query, z, zd);
    } else {
        double d = t_query - e[0];
        for (int i = 0; i < h->m; ++i) {
            z[i] = e[2 + i] + d * e[2 + h->m + i];
            zd[i] = e[2 + h->m + i];
        }
    }
    return t_query > e[0] + time_tol(h) ? BP_HISTORY_ETOO_NEW : 0;
}

double bp_history_t_first(const bp_history *h)
{
    return h->count ? t_of(h, 0) : NAN;
}

double bp_history_t_last(const bp_history *h)
{
    return h->count ? t_of(h, h->count - 1) : NAN;
}

double bp_history_t_min(const bp_history *h)
{
    if (!h->trimmed)
        return -INFINITY;
    return h->count ? t_of(h, 0) : NAN;
}

void bp_history_set_left_after(bp_history *h, double t_s)
{
    h->left_after_s = t_s;
}
