/* dde.c - driver loop for delay-differential models (dde.h). */
#include "bpsim/dde.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    double *t;
    int *src;
    int n, cap;
} bp_breaklist;

static int bl_add(bp_breaklist *b, double t, int src)
{
    if (b->n == b->cap) {
        int cap = b->cap ? 2 * b->cap : 32;
        double *nt = realloc(b->t, (size_t)cap * sizeof(double));
        if (!nt) return -1;
        b->t = nt;
        int *ns = realloc(b->src, (size_t)cap * sizeof(int));
        if (!ns) return -1;
        b->src = ns;
        b->cap = cap;
    }
    b->t[b->n] = t;
    b->src[b->n] = src;
    b->n++;
    return 0;
}

/* Every base + sum_i k_i d_i with 1 <= sum k_i <= order (k_i >= 0) and time <= t_max. */
static int add_shifts(bp_breaklist *b, double base, double shift, int used, int order, int i,
                      int nd, const double *d, double t_max)
{
    if (i == nd)
        return used > 0 ? bl_add(b, base + shift, -1) : 0;
    for (int k = 0; used + k <= order; ++k) {
        double s = shift + k * d[i];
        if (base + s > t_max)
            break;
        if (add_shifts(b, base, s, used + k, order, i + 1, nd, d, t_max))
            return -1;
    }
    return 0;
}

int bp_dde_breakpoints(double t0, double t_end, int n_delays, const double *delays_s, int order,
                       int n_sources, const double *sources_s, double **times, int **source_of,
                       int *n)
{
    *times = NULL;
    *source_of = NULL;
    *n = 0;
    if (!(t_end > t0) || n_delays < 0 || n_sources < 0 || order < 0)
        return -1;
    double *d = malloc(((size_t)n_delays + 1) * sizeof(double));
    if (!d)
        return -1;
    int nd = 0;
    double dmax = 0.0;
    for (int i = 0; i < n_delays; ++i) {
        if (!(delays_s[i] >= 0.0) || !isfinite(delays_s[i])) { free(d); return -1; }
        if (delays_s[i] > 0.0) {
            d[nd++] = delays_s[i];
            dmax = fmax(dmax, delays_s[i]);
        }
    }
    double tol = BP_HISTORY_TIME_TOL * (fabs(t0) + fabs(t_end) + dmax);
    double t_max = t_end + tol;
    bp_breaklist b = {0};
    int rc = add_shifts(&b, t0, 0.0, 0, order, 0, nd, d, t_max);
    for (int s = 0; s < n_sources && !rc; ++s) {
        rc = bl_add(&b, sources_s[s], s);
        if (!rc)
            rc = add_shifts(&b, sources_s[s], 0.0, 0, order, 0, nd, d, t_max);
    }
    free(d);
    if (rc) {
        free(b.t);
        free(b.src);
        return -1;
    }
    /* insertion sort (a few hundred points at most), sources first among equal times */
    for (int i = 1; i < b.n; ++i)
        for (int j = i; j > 0 && (b.t[j - 1] > b.t[j] ||
                                  (b.t[j - 1] == b.t[j] && b.src[j] > b.src[j - 1])); --j) {
            double tt = b.t[j]; b.t[j] = b.t[j - 1]; b.t[j - 1] = tt;
            int ss = b.src[j]; b.src[j] = b.src[j - 1]; b.src[j - 1] = ss;
        }
    /* keep (t0 + tol, t_end - tol), merge near-equal times (a source keeps its exact time) */
    int k = 0;
    for (int i = 0; i < b.n; ++i) {
        if (b.t[i] <= t0 + tol || b.t[i] >= t_end - tol)
            continue;
        if (k > 0 && b.t[i] - b.t[k - 1] <= tol) {
            if (b.src[k - 1] < 0 && b.src[i] >= 0) {
                b.t[k - 1] = b.t[i];
                b.src[k - 1] = b.src[i];
            }
            continue;
        }
        b.t[k] = b.t[i];
        b.src[k] = b.src[i];
        ++k;
    }
    if (k == 0) {
        free(b.t);
        free(b.src);
        return 0;
    }
    *times = b.t;
    *source_of = b.src;
    *n = k;
    return 0;
}

/* The next stop: the next breaking point (or t_end), or the next output time before it
 * when the solver lands on its outputs. */
static double next_stop(int nb, const double *bt, int ib, double t_end, int land_out,
                        int n_out, const double *t_out, int io)
{
    double stop = ib < nb ? bt[ib] : t_end;
    /* an output within round-off of the stop is served by the stop itself (no sliver step) */
    double tol = BP_HISTORY_TIME_TOL * fmax(1.0, fabs(t_end));
    if (land_out && io < n_out && t_out[io] < stop - tol)
        stop = t_out[io];
    return stop;
}

static int fail(char *err, size_t errlen, const char *msg, double t)
{
    if (err)
        snprintf(err, errlen, "%s (t = %.9g s)", msg, t);
    return -1;
}

/* Push (t, z(y), z'(y, ydot)). */
static int push_state(const bp_dde *d, double t, const double *y, const double *ydot, double *z,
                      double *zd)
{
    if (d->store) {
        if (d->store(t, y, ydot, z, zd, d->store_user))
            return -1;
        return bp_history_push(d->hist, t, z, zd);
    }
    return bp_history_push(d->hist, t, y, ydot);
}

typedef struct {
    double *yw, *ydw, *zw, *zdw, *zh, *zb, *zdb;
    double *zscale;          /* running max |z_i|, for the default absolute tolerance */
    int auto_atol;
} dde_work;

/* The interpolation check on the step [a, b] whose end b was just pushed with (zb, zdb):
 * insert interior points from CVODE's dense output until every sub-interval's midpoint
 * agrees with it (see dde.h). */
static int refine_step(const bp_dde *d, bp_solver *s, double a, double b, double rtol,
                       double atol, int halvings, dde_work *w, bp_dde_stats *st)
{
    bp_history *h = d->hist;
    int n = d->ode->n, m = h->m;
    double hmin = ldexp(b - a, -halvings) * (1.0 + 1e-9), L = a, R = b;
    for (;;) {
        double mid = 0.5 * (L + R);
        int ok = (R - L) <= hmin;
        if (!ok) {
            st->hist_checks++;
            if (bp_solver_dky(s, mid, 0, w->yw) || bp_solver_dky(s, mid, 1, w->ydw))
                return -1;
            if (d->store) {
                if (d->store(mid, w->yw, w->ydw, w->zw, w->zdw, d->store_user))
                    return -1;
            } else {
                memcpy(w->zw, w->yw, (size_t)n * sizeof(double));
                memcpy(w->zdw, w->ydw, (size_t)n * sizeof(double));
            }
            if (bp_history_eval(h, mid, w->zh, NULL))
                return -1;
            ok = 1;
            for (int i = 0; i < m && ok; ++i)
                ok = fabs(w->zh[i] - w->zw[i]) <=
                     rtol * fabs(w->zw[i]) + (w->auto_atol ? rtol * w->zscale[i] : atol);
        }
        if (ok) {
            if (R == b)
                return 0;
            L = R;
            R = b;
            if (bp_history_push(h, b, w->zb, w->zdb))
                return -1;
            continue;
        }
        /* too coarse: replace R by the midpoint (values from the dense output) */
        if (bp_history_pop(h) || bp_history_push(h, mid, w->zw, w->zdw))
            return -1;
        st->hist_points++;
        R = mid;
    }
}

int bp_dde_integrate(const bp_dde *d, const bp_solver_opts *o, double t0, const double *y0,
                     double t_end, int n_out, const double *t_out, double *y_out,
                     bp_dde_stats *st, char *err, size_t errlen)
{
    bp_dde_stats stats;
    memset(&stats, 0, sizeof stats);
    const bp_ode *ode = d->ode;
    int n = ode->n, rc = 0;
    if (!d->hist || (!d->store && d->hist->m != n))
        return fail(err, errlen, "bp_dde: no history, or z = y with hist->m != n", t0);
    if (!(t_end > t0))
        return fail(err, errlen, "bp_dde: t_end must be later than t0", t0);
    for (int i = 0; i < n_out; ++i)
        if (!(t_out[i] >= t0 && t_out[i] <= t_end) || (i > 0 && t_out[i] < t_out[i - 1]))
            return fail(err, errlen, "bp_dde: output times must be non-decreasing in "
                                     "[t0, t_end]", t_out[i]);
    double dmin = INFINITY, dmax = 0.0;
    for (int i = 0; i < d->n_delays; ++i)
        if (d->delays_s[i] > 0.0) {
            dmin = fmin(dmin, d->delays_s[i]);
            dmax = fmax(dmax, d->delays_s[i]);
        }
    if (dmax > d->hist->max_delay_s * (1.0 + BP_HISTORY_TIME_TOL))
        return fail(err, errlen, "bp_dde: a delay exceeds the history's max_delay_s", t0);
    bp_solver_opts opts = *o;
    if (!d->no_step_cap && isfinite(dmin)) {
        opts.max_step_s = opts.max_step_s > 0.0 ? fmin(opts.max_step_s, dmin) : dmin;
        stats.step_cap_s = opts.max_step_s;
    }

    double *bt = NULL;
    int *bsrc = NULL, nb = 0;
    if (bp_dde_breakpoints(t0, t_end, d->n_delays, d->delays_s,
                           d->order > 0 ? d->order : BP_DDE_DEFAULT_ORDER, d->n_sources,
                           d->sources_s, &bt, &bsrc, &nb))
        return fail(err, errlen, "bp_dde: cannot build the breaking points", t0);
    int m = d->hist->m;
    double *y = malloc((size_t)n * sizeof(double)), *ydot = malloc((size_t)n * sizeof(double));
    double *scratch = calloc((size_t)(3 * n + 8 * m), sizeof(double));
    double *z = scratch ? scratch + 3 * n : NULL, *zd = z ? z + m : NULL;
    dde_work w = {0};
    if (scratch) {
        w.yw = scratch + n;
        w.ydw = scratch + 2 * n;
        w.zw = z + 2 * m;
        w.zdw = z + 3 * m;
        w.zh = z + 4 * m;
        w.zb = z + 5 * m;
        w.zdb = z + 6 * m;
        w.zscale = z + 7 * m;
    }
    w.auto_atol = d->store && !(d->hist_atol > 0.0);
    double hist_rtol = d->hist_rtol > 0.0 ? d->hist_rtol : o->rtol;
    double hist_atol = d->hist_atol > 0.0 ? d->hist_atol : o->atol;
    int halvings = d->hist_max_halvings == 0 ? BP_DDE_DEFAULT_HALVINGS : d->hist_max_halvings;
    bp_solver *s = NULL;
    if (!y || !ydot || !scratch) {
        rc = fail(err, errlen, "bp_dde: no memory", t0);
        goto done;
    }
    memcpy(y, y0, (size_t)n * sizeof(double));

    /* the right limit at t0: z'(t0+) from the RHS, which reads the initial function */
    if (ode->rhs(t0, y, ydot, ode->user) || push_state(d, t0, y, ydot, z, zd)) {
        rc = fail(err, errlen, "bp_dde: RHS or history push failed at the initial time", t0);
        goto done;
    }
    stats.slope_rhs_evals++;
    if ((rc = bp_solver_create(ode, &opts, t0, y, &s, err, errlen)))
        goto done;
    int io = 0;
    for (; io < n_out && t_out[io] == t0; ++io) {
        if (y_out)
            memcpy(y_out + (size_t)io * (size_t)n, y, (size_t)n * sizeof(double));
        if (d->output && d->output(t0, y, d->output_user)) {
            rc = fail(err, errlen, "bp_dde: output callback failed", t0);
            goto done;
        }
    }

    int ib = 0;
    long steps_since_out = 0;
    /* a solver whose dense output is of lower order than its steps (ERK) also stops on
     * every output time: the outputs are then step values, not interpolated */
    int land_out = bp_solver_lands_on_outputs(s);
    double land_tol = BP_HISTORY_TIME_TOL * fmax(1.0, fabs(t_end));   /* as in next_stop */
    if (land_out)
        halvings = 0;     /* no dense output of the step's order to check the history by */
    double t = t0, stop = next_stop(nb, bt, 0, t_end, land_out, n_out, t_out, io);
    bp_solver_set_stop(s, stop);
    while (t < t_end) {
        double tn;
        /* tout = stop: after a (re-)init CVODE's first-step estimate probes at most a
         * tenth of the way there, i.e. inside the delay */
        /* ERK's stages land on the stop itself (CVODE's outputs are unchanged: +inf) */
        if (land_out)
            bp_history_set_left_after(d->hist, isfinite(dmin) ? t - dmin : INFINITY);
        if ((rc = bp_solver_advance(s, stop, 1, &tn, y, err, errlen)))
            goto done;
        if (!(tn > t)) {
            rc = fail(err, errlen, "bp_dde: CVODE made no progress", t);
            goto done;
        }
        stats.steps++;
        /* one-step mode never meets CVODE's per-call step limit: apply max_steps here, per
         * output interval, with the same message as the CV_NORMAL path */
        if (++steps_since_out > o->max_steps) {
            if (err)
                snprintf(err, errlen, "CVODE failed with CV_TOO_MUCH_WORK at t = %.9g s "
                         "(more than solver.max_steps = %ld steps since the last output); "
                         "hint: raise solver.max_steps, add modal damping "
                         "(beam.damping_ratio), or use fewer modes", tn, o->max_steps);
            rc = -1;
            goto done;
        }
        stats.max_step_s = fmax(stats.max_step_s, tn - t);
        int landed = (tn == stop) && ib < nb && tn == bt[ib];   /* on a breaking point */
        int src = landed ? bsrc[ib] : -1;
        /* z' at the accepted point: CVODE's slope for a source (the left limit there) */
        if (src >= 0 || d->slope_from_dky) {
            if (bp_solver_dky(s, tn, 1, ydot)) {
                rc = fail(err, errlen, "bp_dde: CVodeGetDky(t, 1) failed", tn);
                goto done;
            }
        } else {
            stats.slope_rhs_evals++;
            if (ode->rhs(tn, y, ydot, ode->user)) {
                rc = fail(err, errlen, "bp_dde: RHS failed at an accepted step", tn);
                goto done;
            }
        }
        if (push_state(d, tn, y, ydot, z, zd)) {
            rc = fail(err, errlen, "bp_dde: history push failed", tn);
            goto done;
        }
        if (halvings > 0) {
            memcpy(w.zb, d->store ? z : y, (size_t)m * sizeof(double));
            memcpy(w.zdb, d->store ? zd : ydot, (size_t)m * sizeof(double));
            for (int i = 0; i < m; ++i)
                w.zscale[i] = fmax(w.zscale[i], fabs(w.zb[i]));
            if (refine_step(d, s, t, tn, hist_rtol, hist_atol, halvings, &w, &stats)) {
                rc = fail(err, errlen, "bp_dde: interpolation check failed", tn);
                goto done;
            }
        }
        /* landing on the outputs, one within round-off after a stop is served there */
        for (; io < n_out && t_out[io] <= tn + (land_out ? land_tol : 0.0); ++io) {
            double *row = y_out ? y_out + (size_t)io * (size_t)n : scratch;
            if (t_out[io] >= tn)
                memcpy(row, y, (size_t)n * sizeof(double));
            else if (bp_solver_dky(s, t_out[io], 0, row)) {
                rc = fail(err, errlen, "bp_dde: CVodeGetDky(t_out, 0) failed", t_out[io]);
                goto done;
            }
            if (d->output && d->output(t_out[io], row, d->output_user)) {
                rc = fail(err, errlen, "bp_dde: output callback failed", t_out[io]);
                goto done;
            }
            steps_since_out = 0;
        }
        t = tn;
        if (landed) {
            stats.breaks_hit++;
            bp_history_mark_break(d->hist);
            if (src >= 0) {
                if (d->at_source && d->at_source(src, t, y, d->source_user)) {
                    rc = fail(err, errlen, "bp_dde: at_source failed", t);
                    goto done;
                }
                if (bp_solver_reinit(s, t, y)) {
                    rc = fail(err, errlen, "bp_dde: CVodeReInit failed", t);
                    goto done;
                }
                stats.reinits++;
                stats.slope_rhs_evals++;
                /* the right limit at the source (z may jump too if at_source changed y) */
                if (ode->rhs(t, y, ydot, ode->user) || push_state(d, t, y, ydot, z, zd)) {
                    rc = fail(err, errlen, "bp_dde: RHS or push failed after the re-init", t);
                    goto done;
                }
            } else if (!d->no_reinit_at_breaks) {
                if (bp_solver_reinit(s, t, y)) {
                    rc = fail(err, errlen, "bp_dde: CVodeReInit failed", t);
                    goto done;
                }
                stats.reinits++;
                /* ERK: the slope pushed at the break was the left limit (its stages read
                 * the left side of a jump of z there); push the right one too, as at a
                 * source, so the interval after the break has its own slope */
                if (land_out) {
                    bp_history_set_left_after(d->hist, INFINITY);
                    stats.slope_rhs_evals++;
                    if (ode->rhs(t, y, ydot, ode->user) || push_state(d, t, y, ydot, z, zd)) {
                        rc = fail(err, errlen, "bp_dde: RHS or push failed at a break", t);
                        goto done;
                    }
                }
            }
            ++ib;
        }
        stop = next_stop(nb, bt, ib, t_end, land_out, n_out, t_out, io);
        if (t < t_end)
            bp_solver_set_stop(s, stop);   /* SUNDIALS 6.4 forgets it after each stop */
    }
done:
    if (s) {
        bp_solver_get_stats(s, &stats.solver);
        bp_solver_free(s);
    }
    if (st)
        *st = stats;
    free(bt);
    free(bsrc);
    free(y);
    free(ydot);
    free(scratch);
    return rc;
}
