/* dde.c - driver loop for delay-differential models (dde.h). */
#include "ode/dde.h"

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

/* Everything one bp_dde_integrate call shares between its steps. */
typedef struct {
    const bp_dde *d;
    const bp_ode *ode;
    int n, m;                        /* state size, history width                        */
    double t_end;
    int n_out;
    const double *t_out;
    double *y_out;
    char *err;
    size_t errlen;
    bp_solver_opts opts;             /* the caller's, the step capped at the delay       */
    double dmin;                     /* shortest positive delay (s); INFINITY: none      */
    double *bt;                      /* breaking points and their source (-1: propagated) */
    int *bsrc, nb, ib;
    double *y, *ydot, *scratch, *z, *zd;
    dde_work w;
    double hist_rtol, hist_atol;
    int halvings;
    bp_solver *s;
    int io;                          /* next output                                      */
    long steps_since_out;
    int land_out;                    /* the solver stops on every output time (ERK)      */
    double land_tol;
    bp_dde_stats stats;
} dde_run;

/* The arguments' preconditions; *dmin = the shortest positive delay (INFINITY: none);
 * 0 or -1 (message in err). */
static int check_args(const bp_dde *d, double t0, double t_end, int n_out, const double *t_out,
                      double *dmin, char *err, size_t errlen)
{
    int n = d->ode->n;
    if (!d->hist || (!d->store && d->hist->m != n))
        return fail(err, errlen, "bp_dde: no history, or z = y with hist->m != n", t0);
    if (!(t_end > t0))
        return fail(err, errlen, "bp_dde: t_end must be later than t0", t0);
    for (int i = 0; i < n_out; ++i)
        if (!(t_out[i] >= t0 && t_out[i] <= t_end) || (i > 0 && t_out[i] < t_out[i - 1]))
            return fail(err, errlen, "bp_dde: output times must be non-decreasing in "
                                     "[t0, t_end]", t_out[i]);
    double dmax = 0.0;
    *dmin = INFINITY;
    for (int i = 0; i < d->n_delays; ++i)
        if (d->delays_s[i] > 0.0) {
            *dmin = fmin(*dmin, d->delays_s[i]);
            dmax = fmax(dmax, d->delays_s[i]);
        }
    if (dmax > d->hist->max_delay_s * (1.0 + BP_HISTORY_TIME_TOL))
        return fail(err, errlen, "bp_dde: a delay exceeds the history's max_delay_s", t0);
    return 0;
}

/* The state and history scratch (one block) and the history check's tolerances; 0 or -1. */
static int alloc_work(dde_run *R)
{
    const bp_dde *d = R->d;
    int n = R->n, m = R->m;
    R->y = malloc((size_t)n * sizeof(double));
    R->ydot = malloc((size_t)n * sizeof(double));
    R->scratch = calloc((size_t)(3 * n + 8 * m), sizeof(double));
    double *z = R->scratch ? R->scratch + 3 * n : NULL;
    R->z = z;
    R->zd = z ? z + m : NULL;
    if (R->scratch) {
        R->w.yw = R->scratch + n;
        R->w.ydw = R->scratch + 2 * n;
        R->w.zw = z + 2 * m;
        R->w.zdw = z + 3 * m;
        R->w.zh = z + 4 * m;
        R->w.zb = z + 5 * m;
        R->w.zdb = z + 6 * m;
        R->w.zscale = z + 7 * m;
    }
    R->w.auto_atol = d->store && !(d->hist_atol > 0.0);
    R->hist_rtol = d->hist_rtol > 0.0 ? d->hist_rtol : R->opts.rtol;
    R->hist_atol = d->hist_atol > 0.0 ? d->hist_atol : R->opts.atol;
    R->halvings = d->hist_max_halvings == 0 ? BP_DDE_DEFAULT_HALVINGS : d->hist_max_halvings;
    return R->y && R->ydot && R->scratch ? 0 : -1;
}

/* y = y0, the right limit z'(t0+) pushed, the solver created, the outputs at t0 served and
 * the first stop set; 0 or an error code (message in err). */
static int start(dde_run *R, double t0, const double *y0)
{
    const bp_dde *d = R->d;
    const bp_ode *ode = R->ode;
    int n = R->n, rc;
    memcpy(R->y, y0, (size_t)n * sizeof(double));
    /* the right limit at t0: z'(t0+) from the RHS, which reads the initial function */
    if (ode->rhs(t0, R->y, R->ydot, ode->user) || push_state(d, t0, R->y, R->ydot, R->z, R->zd))
        return fail(R->err, R->errlen, "bp_dde: RHS or history push failed at the initial "
                    "time", t0);
    R->stats.slope_rhs_evals++;
    if ((rc = bp_solver_create(ode, &R->opts, t0, R->y, &R->s, R->err, R->errlen)))
        return rc;
    for (; R->io < R->n_out && R->t_out[R->io] == t0; ++R->io) {
        if (R->y_out)
            memcpy(R->y_out + (size_t)R->io * (size_t)n, R->y, (size_t)n * sizeof(double));
        if (d->output && d->output(t0, R->y, d->output_user))
            return fail(R->err, R->errlen, "bp_dde: output callback failed", t0);
    }
    /* a solver whose dense output is of lower order than its steps (ERK) also stops on
     * every output time: the outputs are then step values, not interpolated */
    R->land_out = bp_solver_lands_on_outputs(R->s);
    R->land_tol = BP_HISTORY_TIME_TOL * fmax(1.0, fabs(R->t_end));   /* as in next_stop */
    if (R->land_out)
        R->halvings = 0;  /* no dense output of the step's order to check the history by */
    bp_solver_set_stop(R->s, next_stop(R->nb, R->bt, 0, R->t_end, R->land_out, R->n_out,
                                       R->t_out, R->io));
    return 0;
}

/* Push the accepted point (tn, z, z'), z' from CVODE's slope at a source (the left limit
 * there) or on request, else from the RHS; then check the history on [t, tn]; 0 or -1. */
static int push_step(dde_run *R, double t, double tn, int src)
{
    const bp_dde *d = R->d;
    const bp_ode *ode = R->ode;
    int m = R->m;
    if (src >= 0 || d->slope_from_dky) {
        if (bp_solver_dky(R->s, tn, 1, R->ydot))
            return fail(R->err, R->errlen, "bp_dde: CVodeGetDky(t, 1) failed", tn);
    } else {
        R->stats.slope_rhs_evals++;
        if (ode->rhs(tn, R->y, R->ydot, ode->user))
            return fail(R->err, R->errlen, "bp_dde: RHS failed at an accepted step", tn);
    }
    if (push_state(d, tn, R->y, R->ydot, R->z, R->zd))
        return fail(R->err, R->errlen, "bp_dde: history push failed", tn);
    if (R->halvings > 0) {
        memcpy(R->w.zb, d->store ? R->z : R->y, (size_t)m * sizeof(double));
        memcpy(R->w.zdb, d->store ? R->zd : R->ydot, (size_t)m * sizeof(double));
        for (int i = 0; i < m; ++i)
            R->w.zscale[i] = fmax(R->w.zscale[i], fabs(R->w.zb[i]));
        if (refine_step(d, R->s, t, tn, R->hist_rtol, R->hist_atol, R->halvings, &R->w,
                        &R->stats))
            return fail(R->err, R->errlen, "bp_dde: interpolation check failed", tn);
    }
    return 0;
}

/* Serve the outputs up to tn (one within round-off after a stop is served there when the
 * solver lands on its outputs); 0 or -1. */
static int serve_outputs(dde_run *R, double tn)
{
    const bp_dde *d = R->d;
    int n = R->n;
    for (; R->io < R->n_out && R->t_out[R->io] <= tn + (R->land_out ? R->land_tol : 0.0);
         ++R->io) {
        double to = R->t_out[R->io];
        double *row = R->y_out ? R->y_out + (size_t)R->io * (size_t)n : R->scratch;
        if (to >= tn)
            memcpy(row, R->y, (size_t)n * sizeof(double));
        else if (bp_solver_dky(R->s, to, 0, row))
            return fail(R->err, R->errlen, "bp_dde: CVodeGetDky(t_out, 0) failed", to);
        if (d->output && d->output(to, row, d->output_user))
            return fail(R->err, R->errlen, "bp_dde: output callback failed", to);
        R->steps_since_out = 0;
    }
    return 0;
}

/* Re-init the solver at (t, y); 0 or -1. */
static int reinit_at(dde_run *R, double t)
{
    if (bp_solver_reinit(R->s, t, R->y))
        return fail(R->err, R->errlen, "bp_dde: CVodeReInit failed", t);
    R->stats.reinits++;
    return 0;
}

/* Push the right limit at t, its slope from the RHS; 0 or -1 (message `what`). */
static int push_right_limit(dde_run *R, double t, const char *what)
{
    R->stats.slope_rhs_evals++;
    if (R->ode->rhs(t, R->y, R->ydot, R->ode->user) ||
        push_state(R->d, t, R->y, R->ydot, R->z, R->zd))
        return fail(R->err, R->errlen, what, t);
    return 0;
}

/* On a breaking point at t: mark it in the history; at a source, the model's at_source,
 * a re-init and the right limit (z may jump too if at_source changed y); at a propagated
 * break, a re-init unless disabled; 0 or -1. */
static int at_breakpoint(dde_run *R, double t, int src)
{
    const bp_dde *d = R->d;
    R->stats.breaks_hit++;
    bp_history_mark_break(d->hist);
    if (src >= 0) {
        if (d->at_source && d->at_source(src, t, R->y, d->source_user))
            return fail(R->err, R->errlen, "bp_dde: at_source failed", t);
        if (reinit_at(R, t))
            return -1;
        return push_right_limit(R, t, "bp_dde: RHS or push failed after the re-init");
    }
    if (d->no_reinit_at_breaks)
        return 0;
    if (reinit_at(R, t))
        return -1;
    /* ERK: the slope pushed at the break was the left limit (its stages read the left side
     * of a jump of z there); push the right one too, as at a source, so the interval after
     * the break has its own slope */
    if (!R->land_out)
        return 0;
    bp_history_set_left_after(d->hist, INFINITY);
    return push_right_limit(R, t, "bp_dde: RHS or push failed at a break");
}

/* One accepted solver step from *t towards the current stop: the step limit per output
 * interval, the push and history check, the outputs, the breaking point landed on, the
 * next stop; 0 or an error code (message in err). */
static int advance_one(dde_run *R, double *t)
{
    double tn, stop = next_stop(R->nb, R->bt, R->ib, R->t_end, R->land_out, R->n_out,
                                R->t_out, R->io);
    int rc;
    /* tout = stop: after a (re-)init CVODE's first-step estimate probes at most a
     * tenth of the way there, i.e. inside the delay */
    /* ERK's stages land on the stop itself (CVODE's outputs are unchanged: +inf) */
    if (R->land_out)
        bp_history_set_left_after(R->d->hist, isfinite(R->dmin) ? *t - R->dmin : INFINITY);
    if ((rc = bp_solver_advance(R->s, stop, 1, &tn, R->y, R->err, R->errlen)))
        return rc;
    int erk = R->opts.method == BP_METHOD_ERK;
    if (!(tn > *t))
        return fail(R->err, R->errlen, erk ? "bp_dde: ERKStep made no progress"
                                           : "bp_dde: CVODE made no progress", *t);
    R->stats.steps++;
    /* one-step mode never meets the integrators' per-call step limit: apply max_steps
     * here, per output interval, with the message of their normal mode (CVODE's flag, or
     * ERKStep's with the hint the erk step type gives, solver_erk.c) */
    if (++R->steps_since_out > R->opts.max_steps) {
        if (R->err)
            snprintf(R->err, R->errlen, "%s at t = %.9g s "
                     "(more than solver.max_steps = %ld steps since the last output); "
                     "hint: raise solver.max_steps, add modal damping "
                     "(beam.damping_ratio), or use fewer modes%s",
                     erk ? "ERKStep failed with ARK_TOO_MUCH_WORK"
                         : "CVODE failed with CV_TOO_MUCH_WORK",
                     tn, R->opts.max_steps,
                     erk ? "; a stiff case (bpsim warns on stderr) runs faster with "
                           "solver.method = bdf" : "");
        return -1;
    }
    R->stats.max_step_s = fmax(R->stats.max_step_s, tn - *t);
    int landed = (tn == stop) && R->ib < R->nb && tn == R->bt[R->ib];   /* on a break */
    int src = landed ? R->bsrc[R->ib] : -1;
    if (push_step(R, *t, tn, src) || serve_outputs(R, tn))
        return -1;
    *t = tn;
    if (landed) {
        if (at_breakpoint(R, tn, src))
            return -1;
        ++R->ib;
    }
    if (*t < R->t_end)      /* SUNDIALS 6.4 forgets the stop after each one */
        bp_solver_set_stop(R->s, next_stop(R->nb, R->bt, R->ib, R->t_end, R->land_out,
                                           R->n_out, R->t_out, R->io));
    return 0;
}

int bp_dde_integrate(const bp_dde *d, const bp_solver_opts *o, double t0, const double *y0,
                     double t_end, int n_out, const double *t_out, double *y_out,
                     bp_dde_stats *st, char *err, size_t errlen)
{
    dde_run R = {.d = d, .ode = d->ode, .n = d->ode->n, .t_end = t_end, .n_out = n_out,
                 .t_out = t_out, .y_out = y_out, .err = err, .errlen = errlen, .opts = *o};
    if (check_args(d, t0, t_end, n_out, t_out, &R.dmin, err, errlen))
        return -1;
    if (!d->no_step_cap && isfinite(R.dmin)) {
        R.opts.max_step_s = o->max_step_s > 0.0 ? fmin(o->max_step_s, R.dmin) : R.dmin;
        R.stats.step_cap_s = R.opts.max_step_s;
    }
    if (bp_dde_breakpoints(t0, t_end, d->n_delays, d->delays_s,
                           d->order > 0 ? d->order : BP_DDE_DEFAULT_ORDER, d->n_sources,
                           d->sources_s, &R.bt, &R.bsrc, &R.nb))
        return fail(err, errlen, "bp_dde: cannot build the breaking points", t0);
    R.m = d->hist->m;
    int rc = alloc_work(&R) ? fail(err, errlen, "bp_dde: no memory", t0) : start(&R, t0, y0);
    for (double t = t0; !rc && t < t_end;)
        rc = advance_one(&R, &t);
    if (R.s) {
        bp_solver_get_stats(R.s, &R.stats.solver);
        bp_solver_free(R.s);
    }
    if (st)
        *st = R.stats;
    free(R.bt);
    free(R.bsrc);
    free(R.y);
    free(R.ydot);
    free(R.scratch);
    return rc;
}
