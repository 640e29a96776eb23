/* run.c - the run loop shared by every model (run.h).
 *
 * Events are the output grid t_i = i dt (computed, not accumulated) and the snapshot
 * times, merged in order.  Between events CVODE advances in CV_NORMAL mode with its stop
 * time set to the next breakpoint (or t_end), so no step ever crosses a discontinuity of
 * the RHS; at a breakpoint the model updates itself (at_break) and CVODE is re-initialised
 * from the state reached.  CVodeSetStopTime is set again after each stop (SUNDIALS 6.4
 * clears it when reached).  Nothing is written until the whole run has succeeded. */
#include "run/run.h"
#include "io/status.h"

#include "ode/methodpick.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "excite/base.h"
#include "bpsim/bpsim.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef struct {
    double t;
    int is_output, snapshot; /* snapshot: index + 1, 0 if none */
} event;

static int cmp_event(const void *a, const void *b)
{
    double x = ((const event *)a)->t, y = ((const event *)b)->t;
    return (x > y) - (x < y);
}

/* How many snapshot times lie within the run (the list ascends strictly; the later ones
 * are dropped, and reported by add_warnings). */
static int snapshots_in_run(const bp_case *c)
{
    int n = 0;
    while (n < c->n_snapshots && c->snapshots_s[n] <= c->t_end_s)
        ++n;
    return n;
}

static event *build_events(const bp_case *c, long *n_out)
{
    long n = (long)floor(c->t_end_s / c->dt_s + 1e-9) + 1;
    int add_end = fabs((n - 1) * c->dt_s - c->t_end_s) > 1e-9 * c->t_end_s;
    int n_snap = snapshots_in_run(c);
    long total = n + add_end + n_snap;
    event *ev = calloc((size_t)total, sizeof *ev);
    if (!ev)
        return NULL;
    long k = 0;
    for (long i = 0; i < n; ++i)
        ev[k++] = (event){.t = i * c->dt_s, .is_output = 1};
    if (add_end)
        ev[k++] = (event){.t = c->t_end_s, .is_output = 1};
    for (int i = 0; i < n_snap; ++i)
        ev[k++] = (event){.t = c->snapshots_s[i], .snapshot = i + 1};
    qsort(ev, (size_t)k, sizeof *ev, cmp_event);
    /* merge events at the same time (within round-off of the grid) */
    long m = 0;
    for (long i = 0; i < k; ++i) {
        if (m && fabs(ev[i].t - ev[m - 1].t) <= 1e-12 * fmax(1.0, ev[i].t)) {
            ev[m - 1].is_output |= ev[i].is_output;
            if (ev[i].snapshot) ev[m - 1].snapshot = ev[i].snapshot;
            continue;
        }
        ev[m++] = ev[i];
    }
    *n_out = m;
    return ev;
}

static int snapshot_columns(const bp_case *c, bp_table *t)
{
    int nc = 1 + snapshots_in_run(c);
    char **names = calloc((size_t)nc, sizeof(char *));
    if (!names)
        return -1;
    char buf[64];
    names[0] = strdup("x_m");
    for (int i = 0; i + 1 < nc; ++i) {
        snprintf(buf, sizeof buf, "w_m_at_%gs", c->snapshots_s[i]);
        names[i + 1] = strdup(buf);
    }
    int rc = bp_table_init(t, nc, (const char *const *)names);
    for (int i = 0; i < nc; ++i)
        free(names[i]);
    free(names);
    return rc;
}

/* Fill column `col` of the snapshot table with w(x) at time t. */
static int take_snapshot(const bp_case *c, bp_model *m, double t, const double *y, int col,
                         bp_run_result *r)
{
    int np = c->shape_points;
    double *x = calloc((size_t)np, sizeof(double)), *w = calloc((size_t)np, sizeof(double));
    if (!x || !w) {
        free(x);
        free(w);
        return -1;
    }
    for (int i = 0; i < np; ++i)
        x[i] = c->length_m * i / (np - 1);
    double yp = 0.0;
    m->shape(m, t, y, np, x, w, &yp);
    for (int i = 0; i < np; ++i)
        r->snapshots.data[(long)i * r->snapshots.ncols + col] = w[i];
    /* last row: the pendulum mass at x = lb + lc (the cable is the segment to it) */
    r->snapshots.data[(long)np * r->snapshots.ncols + col] = yp;
    free(x);
    free(w);
    return 0;
}

/* What every path of the run loop shares: the case, the model, the events and the result
 * being filled (docs/architecture.md, "A case from main to history.csv"). */
typedef struct {
    const bp_case *c;
    bp_model *m;
    const event *ev;
    long n_ev;
    double *y;                 /* the state (m->layout.n), starting at m->y0 */
    double *row;               /* one history row (m->ncols)                 */
    bp_run_result *r;
    char *err;
    size_t errlen;
} run_ctx;

/* The one emitter: event e reached at (t, y).  The state must be finite; an output event
 * adds a history row, which must be finite too (never write a non-finite number as a
 * result: name the column and the time instead); a snapshot event fills its column.
 * Returns 0, 3 (message in err) or -1 (no memory). */
static int emit_event(run_ctx *x, const event *e, double t, const double *y, char *err,
                      size_t errlen)
{
    bp_model *m = x->m;
    for (int k = 0; k < m->layout.n; ++k)
        if (!isfinite(y[k])) {
            snprintf(err, errlen, "the solution became non-finite at t = %g s (state "
                     "%d); hint: check the case parameters or tighten solver.rtol", t, k);
            return BP_ERR_SOLVER;
        }
    if (e->is_output) {
        m->output(m, t, y, x->row);
        for (int k = 0; k < m->ncols; ++k)
            if (!isfinite(x->row[k])) {
                snprintf(err, errlen, "%s is not finite at t = %g s (the case is "
                         "numerically degenerate: check extreme parameter values)",
                         m->cols[k], t);
                return BP_ERR_SOLVER;
            }
        if (bp_table_add_row(&x->r->history, x->row))
            return -1;
    }
    if (e->snapshot && m->shape && take_snapshot(x->c, m, t, y, e->snapshot, x->r))
        return -1;
    return 0;
}

/* The exact path: the model's closed-form state at every event time. */
static int run_exact(run_ctx *x)
{
    bp_model *m = x->m;
    if (!m->exact_state) {
        snprintf(x->err, x->errlen, "solver.method = exact: model %s has no closed form",
                 m->name);
        return BP_ERR_INPUT;
    }
    x->r->exact = 1;
    x->r->method = BP_METHOD_EXACT;
    x->r->stats.linear_solver = "none";
    int nb = 0;
    for (long i = 0; i < x->n_ev; ++i) {
        double t = x->ev[i].t;
        /* at a breakpoint the closed form already gives the post-break state */
        if (m->exact_state(m, t, x->y)) {
            snprintf(x->err, x->errlen, "exact solution not available for this case "
                     "(resonant forcing or damping ratio >= 1): use solver.method = bdf");
            return BP_ERR_SOLVER;
        }
        for (; nb < m->n_breaks && t >= m->breaks_s[nb]; ++nb)
            if (m->at_break)   /* let the model switch its output formulas at t_s */
                m->at_break(m, nb, m->breaks_s[nb], x->y);
        int rc = emit_event(x, &x->ev[i], t, x->y, x->err, x->errlen);
        if (rc)
            return rc;
    }
    return 0;
}

/* The DDE path (models with a delayed part): the driver of dde.h steps one accepted step
 * at a time, fills the model's history, lands on the breaking points and hands back the
 * state at every event time to the emitter. */
typedef struct {
    run_ctx *x;
    long next;
    int rc;                    /* the emitter's status, when it stopped the driver */
    char err[512];             /* and its message (the driver writes its own in x->err) */
} dde_emit;

static int dde_output(double t, const double *y, void *user)
{
    dde_emit *d = user;
    return d->rc = emit_event(d->x, &d->x->ev[d->next++], t, y, d->err, sizeof d->err);
}

static int dde_source(int k, double t, double *y, void *user)
{
    bp_model *m = user;
    return m->at_break ? m->at_break(m, k, t, y) : 0;
}

static int run_dde(run_ctx *x, const bp_solver_opts *opts)
{
    bp_model *m = x->m;
    double *t_out = malloc((size_t)x->n_ev * sizeof(double));
    if (!t_out)
        return -1;
    for (long i = 0; i < x->n_ev; ++i)
        t_out[i] = x->ev[i].t;
    dde_emit de = {.x = x};
    const bp_model_delay *dl = m->delay;
    bp_dde d = {.ode = &m->ode, .hist = dl->hist, .store = dl->store, .store_user = m,
                .n_delays = dl->n_delays, .delays_s = dl->delays_s,
                .n_sources = m->n_breaks, .sources_s = m->breaks_s,
                .at_source = dde_source, .source_user = m,
                .output = dde_output, .output_user = &de,
                /* BDF (order <= 5) is served by the quintic history without the per-step
                 * check against CVODE's dense output (docs/bench.md: 2.5x faster on the
                 * Fig. 8 case, errors unchanged); Adams (order up to 12) keeps it.  ERK
                 * has no dense output of its own order to check against (docs/solvers.md) */
                .hist_max_halvings = opts->method == BP_METHOD_ADAMS ? 0 : -1,
                /* ERK: the step's end slope is the interpolant's (f at the new point,
                 * which ERKStep evaluates anyway), not one more RHS call */
                .slope_from_dky = opts->method == BP_METHOD_ERK};
    bp_dde_stats st;
    memset(&st, 0, sizeof st);
    int rc = bp_dde_integrate(&d, opts, 0.0, x->y, x->c->t_end_s, (int)x->n_ev, t_out, NULL,
                              &st, x->err, x->errlen);
    free(t_out);
    x->r->stats = st.solver;
    if (de.rc) {
        snprintf(x->err, x->errlen, "%s", de.err);
        return de.rc;
    }
    return rc ? 3 : 0;
}

/* Cross every breakpoint of the model at or before `target` (the ODE path): advance to
 * it, let the model update itself there and restart the solver from the state reached. */
static int cross_breaks(run_ctx *x, bp_solver *s, int *next_break, double *t, double target,
                        double tiny)
{
    bp_model *m = x->m;
    while (*next_break < m->n_breaks && m->breaks_s[*next_break] <= target) {
        double tb = m->breaks_s[*next_break];
        /* a segment within round-off of zero is not integrated (CVODE would refuse it
         * with CV_TOO_CLOSE): the state there is the state reached */
        if (tb - *t > tiny && bp_solver_advance(s, tb, 0, t, x->y, x->err, x->errlen))
            return BP_ERR_SOLVER;
        *t = tb;
        if (m->at_break && m->at_break(m, *next_break, tb, x->y)) {
            snprintf(x->err, x->errlen, "model failed at breakpoint t = %g s", tb);
            return BP_ERR_SOLVER;
        }
        bp_solver_reinit(s, tb, x->y);
        ++*next_break;
        bp_solver_set_stop(s, *next_break < m->n_breaks ? m->breaks_s[*next_break]
                                                        : x->c->t_end_s);
    }
    return 0;
}

/* The ODE path (CVODE or ERKStep through solver.h): between events the solver's stop
 * time is the next breakpoint (or t_end), so no step crosses a discontinuity. */
static int run_ode(run_ctx *x, const bp_solver_opts *opts, bp_solver_slot *slot)
{
    bp_model *m = x->m;
    bp_solver *s = NULL;
    if (bp_solver_acquire(slot, &m->ode, opts, 0.0, x->y, &s, x->err, x->errlen))
        return BP_ERR_SOLVER;
    int next_break = 0, rc = 0;
    double t = 0.0, tiny = 1e-12 * x->c->t_end_s;
    bp_solver_set_stop(s, m->n_breaks ? m->breaks_s[0] : x->c->t_end_s);
    for (long i = 0; i < x->n_ev && !rc; ++i) {
        double target = x->ev[i].t;
        if ((rc = cross_breaks(x, s, &next_break, &t, target, tiny)))
            break;
        if (target - t > tiny && bp_solver_advance(s, target, 0, &t, x->y, x->err, x->errlen)) {
            rc = 3;
            break;
        }
        t = fmax(t, target);
        rc = emit_event(x, &x->ev[i], target, x->y, x->err, x->errlen);
    }
    bp_solver_get_stats(s, &x->r->stats);
    bp_solver_release(slot, s, rc == 0);
    return rc;
}

/* The integrator options of this run: the case's, with solver.method = auto resolved,
 * the highest modal frequency for ERK's stability limit (methodpick.h) and the model's
 * state layout (the groups of solver.error_norm = response, errweight.h). */
static bp_solver_opts run_solver_opts(const bp_case *c, bp_model *m)
{
    bp_solver_opts opts = bp_solver_opts_from_case(c);
    opts.layout = &m->layout;             /* the groups of error_norm = response */
    if (c->method == BP_METHOD_AUTO || c->method == BP_METHOD_ERK) {
        bp_method_estimate me;
        if (bp_method_estimate_run(c, m, &me) == 0) {
            opts.omega_max_rad_s = me.omega_max_rad_s;
            if (c->method == BP_METHOD_AUTO) {
                opts.method = me.choice;
                opts.erk_order = me.erk_order;      /* auto's pair: 8, 6 or 4 */
            }
            else if (me.stiff)
                bp_method_warn_stiff(&me);
        } else if (c->method == BP_METHOD_AUTO) {
            opts.method = BP_METHOD_BDF;   /* no estimate: the method that never fails it */
        }
    }
    return opts;
}

/* The history and snapshot tables of a run, before its first event (snapshots.csv's
 * x_m column: the stations along the beam, then the pendulum mass at lb + lc). */
static int run_tables(const bp_case *c, const bp_model *m, bp_run_result *r)
{
    if (bp_table_init(&r->history, m->ncols, m->cols))
        return -1;
    if (!c->n_snapshots || !m->shape)
        return 0;
    if (snapshot_columns(c, &r->snapshots))
        return -1;
    double *zero = calloc((size_t)r->snapshots.ncols, sizeof(double));
    if (!zero)
        return -1;
    for (int i = 0; i <= c->shape_points; ++i) {
        zero[0] = i < c->shape_points ? c->length_m * i / (c->shape_points - 1)
                                      : c->length_m + c->cable_length_m;
        if (bp_table_add_row(&r->snapshots, zero)) {
            free(zero);
            return -1;
        }
    }
    free(zero);
    return 0;
}

static void add_warning(bp_run_result *r, const char *text)
{
    if (r->n_warnings < BP_RUN_MAX_WARNINGS)
        snprintf(r->warnings[r->n_warnings++], sizeof r->warnings[0], "%s", text);
}

/* A record or a move that outlasts the run: the part after solver.t_end_s is not used
 * (a move's residual swing has nothing to measure), docs/base-motion.md §1, §3. */
static void add_motion_warning(const bp_case *c, const bp_model *m, bp_run_result *r)
{
    const bp_motion *mo = m->motion;
    if (!mo || !(mo->end_s > c->t_end_s))
        return;
    char buf[sizeof r->warnings[0]];
    if (mo->kind == BP_MOTION_MOVE)
        snprintf(buf, sizeof buf, "base.motion = move: the run ends at solver.t_end_s = %g s, "
                 "before the move does (at %g s): the support has not arrived, and there is "
                 "no residual swing to report", c->t_end_s, mo->end_s);
    else
        snprintf(buf, sizeof buf, "base.record_file = %.200s: the run ends at solver.t_end_s "
                 "= %g s, before the record's last sample (at %g s): the rest of the record "
                 "is not used", c->record_file, c->t_end_s, mo->end_s);
    add_warning(r, buf);
}

/* Keys of a motion the case does not run (base.record_file in a sine case: a forgotten
 * base.motion = record would otherwise run the sine without a word): the keys without a
 * default when set, the others when the case file or a --set gives them (bp_case_given;
 * a default is never reported).  Cable and axial models have no base. */
static void add_unused_motion_keys(const bp_case *c, bp_run_result *r)
{
    if (c->type == BP_MODEL_CABLE || c->type == BP_MODEL_AXIAL)
        return;
    struct { int motion, given; const char *key; } k[] = {
        {BP_BASE_SINE, isfinite(c->amplitude_m), "amplitude_m"},
        {BP_BASE_SINE, isfinite(c->frequency_hz), "frequency_hz"},
        {BP_BASE_RECORD, c->record_file[0] != 0, "record_file"},
        {BP_BASE_RECORD, isfinite(c->record_scale), "record_scale"},
        {BP_BASE_MOVE, isfinite(c->move_distance_m), "move_distance_m"},
        {BP_BASE_MOVE, isfinite(c->move_max_speed_m_s), "move_max_speed_m_s"},
        {BP_BASE_MOVE, isfinite(c->move_max_accel_m_s2), "move_max_accel_m_s2"},
        {BP_BASE_SINE, bp_case_given(c, "base", "decay_1_s"), "decay_1_s"},
        {BP_BASE_SINE, bp_case_given(c, "base", "duration_s"), "duration_s"},
        {BP_BASE_RECORD, bp_case_given(c, "base", "record_format"), "record_format"},
        {BP_BASE_RECORD, bp_case_given(c, "base", "record_quantity"), "record_quantity"},
        {BP_BASE_RECORD, bp_case_given(c, "base", "baseline"), "baseline"},
        {BP_BASE_RECORD, bp_case_given(c, "base", "record_pad_s"), "record_pad_s"},
        {BP_BASE_MOVE, bp_case_given(c, "base", "move_max_jerk_m_s3"), "move_max_jerk_m_s3"},
        {BP_BASE_MOVE, bp_case_given(c, "base", "move_start_s"), "move_start_s"}};
    static const char *const motion[3] = {"sine", "record", "move"};
    char buf[sizeof r->warnings[0]];
    size_t o = 0;
    for (size_t i = 0; i < sizeof k / sizeof k[0]; ++i)
        if (k[i].given && k[i].motion != (int)c->motion)
            o += (size_t)snprintf(buf + o, sizeof buf - o, "%sbase.%s (%s)", o ? ", " : "",
                                  k[i].key, motion[k[i].motion]);
    if (!o)
        return;
    char w[sizeof r->warnings[0]];
    snprintf(w, sizeof w, "base.motion = %s: %.300s not used", motion[c->motion], buf);
    add_warning(r, w);
}

/* Solver keys the case gives (file or --set; a default is never reported) that the
 * method it runs does not read: the closed form (solver.method = exact, docs/solvers.md)
 * takes no tolerance, error norm, linear solver or Runge-Kutta pair; the order of the
 * pair and the order-8 pair mean nothing to bdf and adams, the order-8 pair nothing to
 * erk at order 4 or 6; adams (fixed-point iteration) and erk solve no Newton system.
 * base.record_pad_s only sets the end of a run that does not give solver.t_end_s. */
static void add_unused_solver_keys(const bp_case *c, bp_run_result *r)
{
    int exact = c->method == BP_METHOD_EXACT;
    struct { int unused; const char *key; } k[] = {
        {exact, "error_norm"},
        {c->method != BP_METHOD_ERK && c->method != BP_METHOD_AUTO, "erk_order"},
        {c->method != BP_METHOD_ERK && c->method != BP_METHOD_AUTO, "erk_pair8"},
        {c->method != BP_METHOD_BDF && c->method != BP_METHOD_AUTO, "linear_solver"},
        {exact, "rtol"}, {exact, "atol"}, {exact, "max_steps"}, {exact, "max_step_s"}};
    char buf[sizeof r->warnings[0]];
    size_t o = 0;
    for (size_t i = 0; i < sizeof k / sizeof k[0]; ++i)
        if (k[i].unused && bp_case_given(c, "solver", k[i].key))
            o += (size_t)snprintf(buf + o, sizeof buf - o, "%ssolver.%s", o ? ", " : "",
                                  k[i].key);
    if (o) {
        char w[sizeof r->warnings[0]];
        snprintf(w, sizeof w, "solver.method = %s: %.300s not used",
                 bp_method_name(c->method), buf);
        add_warning(r, w);
    }
    if (c->method == BP_METHOD_ERK && c->erk_order != 8 &&
        bp_case_given(c, "solver", "erk_pair8")) {
        char w[sizeof r->warnings[0]];
        snprintf(w, sizeof w, "solver.erk_order = %d: solver.erk_pair8 (the order-8 pair) not "
                 "used", c->erk_order);
        add_warning(r, w);
    }
    if (c->motion == BP_BASE_RECORD && c->t_end_given && bp_case_given(c, "base", "record_pad_s"))
        add_warning(r, "solver.t_end_s is given: base.record_pad_s (the zeros after the "
                    "record, which only set the end of a run without solver.t_end_s) not used");
}

/* The snapshot times after t_end (named, as many as fit), the motion that outlasts the
 * run, keys of another motion or method and the model's caveat. */
static void add_warnings(const bp_case *c, const bp_model *m, bp_run_result *r)
{
    int in = snapshots_in_run(c);
    if (in < c->n_snapshots) {
        char buf[sizeof r->warnings[0]];
        size_t o = (size_t)snprintf(buf, sizeof buf, "output.snapshots_s: %d time%s after "
                                    "solver.t_end_s = %g s dropped (",
                                    c->n_snapshots - in, c->n_snapshots - in > 1 ? "s" : "",
                                    c->t_end_s);
        for (int i = in; i < c->n_snapshots && o + 40 < sizeof buf; ++i)
            o += (size_t)snprintf(buf + o, sizeof buf - o, "%s%g", i > in ? ", " : "",
                                  c->snapshots_s[i]);
        snprintf(buf + o, sizeof buf - o, "%s s)",
                 o + 40 >= sizeof buf ? ", ..." : "");
        add_warning(r, buf);
    }
    add_motion_warning(c, m, r);
    add_unused_motion_keys(c, r);
    add_unused_solver_keys(c, r);
    if (m->warning)
        add_warning(r, m->warning);
}

int bp_run(const bp_case *c, bp_model *m, bp_run_result *r, char *err, size_t errlen)
{
    return bp_run_reuse(c, m, NULL, r, err, errlen);
}

int bp_run_reuse(const bp_case *c, bp_model *m, bp_solver_slot *slot, bp_run_result *r,
                 char *err, size_t errlen)
{
    memset(r, 0, sizeof *r);
    add_warnings(c, m, r);
    double t_start = now_s();
    run_ctx x = {.c = c, .m = m, .r = r, .err = err, .errlen = errlen};
    x.ev = build_events(c, &x.n_ev);
    x.y = malloc((size_t)m->layout.n * sizeof(double));
    x.row = malloc((size_t)m->ncols * sizeof(double));
    int rc = -1;
    if (x.ev && x.y && x.row && run_tables(c, m, r) == 0) {
        memcpy(x.y, m->y0, (size_t)m->layout.n * sizeof(double));
        if (c->method == BP_METHOD_EXACT) {
            rc = run_exact(&x);
        } else {
            bp_solver_opts opts = run_solver_opts(c, m);
            r->method = opts.method;
            r->erk_order = opts.method == BP_METHOD_ERK ? opts.erk_order : 0;
            rc = m->delay ? run_dde(&x, &opts) : run_ode(&x, &opts, slot);
        }
    }
    r->wall_s = now_s() - t_start;
    free((void *)x.ev);
    free(x.y);
    free(x.row);
    return rc;
}

void bp_run_result_free(bp_run_result *r)
{
    bp_table_free(&r->history);
    bp_table_free(&r->snapshots);
}

void bp_run_peak(const bp_table *t, int col, double *max_abs, double *t_at)
{
    *max_abs = 0.0;
    *t_at = 0.0;
    for (long i = 0; i < t->nrows; ++i) {
        double v = fabs(bp_table_at(t, i, col));
        if (v > *max_abs) {
            *max_abs = v;
            *t_at = bp_table_at(t, i, 0);
        }
    }
}

static void echo_to_json(void *user, const char *section, const char *key, const char *value)
{
    cJSON *root = user;
    cJSON *sec = cJSON_GetObjectItemCaseSensitive(root, section);
    if (!sec)
        sec = cJSON_AddObjectToObject(root, section);
    char *end;
    double v = strtod(value, &end);
    if (*value && !*end && isfinite(v))
        cJSON_AddNumberToObject(sec, key, v);
    else
        cJSON_AddStringToObject(sec, key, value);
}

/* Peaks of every history column over the rows at t >= t_from. */
static void peaks_json(cJSON *obj, const bp_table *h, double t_from)
{
    for (int col = 1; col < h->ncols; ++col) {
        double v = 0.0, t = NAN;
        for (long i = 0; i < h->nrows; ++i)
            if (bp_table_at(h, i, 0) >= t_from && fabs(bp_table_at(h, i, col)) >= v) {
                v = fabs(bp_table_at(h, i, col));
                t = bp_table_at(h, i, 0);
            }
        cJSON *o = cJSON_AddObjectToObject(obj, h->names[col]);
        cJSON_AddNumberToObject(o, "max_abs", v);
        if (isfinite(t)) cJSON_AddNumberToObject(o, "t_s", t);
        else cJSON_AddStringToObject(o, "t_s", "none");
    }
}

/* After a move: the peaks, at t >= t_from, of the motion relative to the base (the base
 * has stopped displaced): the mass yp - f, the cable angle (yp - wL)/lc, the tip wL - f. */
static void residual_json(cJSON *o, const bp_table *h, double t_from, double lc_m)
{
    int cb = bp_table_col(h, "base_m"), cw = bp_table_col(h, "wL_m"), cy = bp_table_col(h, "yp_m");
    double pk[3] = {0, 0, 0}, at[3] = {NAN, NAN, NAN};
    for (long i = 0; i < h->nrows && cb > 0 && cw > 0 && cy > 0; ++i) {
        double t = bp_table_at(h, i, 0), f = bp_table_at(h, i, cb);
        double w = bp_table_at(h, i, cw), y = bp_table_at(h, i, cy);
        double v[3] = {y - f, (y - w) / lc_m, w - f};
        for (int k = 0; k < 3 && t >= t_from; ++k)
            if (fabs(v[k]) >= pk[k]) { pk[k] = fabs(v[k]); at[k] = t; }
    }
    static const char *const names[3] = {"yp_rel_m", "cable_angle_rad", "wL_rel_m"};
    cJSON_AddNumberToObject(o, "from_t_s", t_from);
    for (int k = 0; k < 3; ++k) {
        cJSON *p = cJSON_AddObjectToObject(o, names[k]);
        cJSON_AddNumberToObject(p, "max_abs", pk[k]);
        if (isfinite(at[k])) cJSON_AddNumberToObject(p, "t_s", at[k]);
        else cJSON_AddStringToObject(p, "t_s", "none (the run ends before the move does)");
    }
}

/* The base motion of a record or move case (docs/base-motion.md §4); a move also gives
 * the peaks after it has ended, the residual swing. */
static void motion_json(cJSON *root, const bp_model *m, const bp_run_result *r, double lc_m)
{
    const bp_motion *mo = m->motion;
    cJSON *o = cJSON_AddObjectToObject(root, "base_motion");
    int rec = mo->kind == BP_MOTION_RECORD;
    cJSON_AddStringToObject(o, "kind", rec ? "record" : "move");
    if (rec) {
        cJSON_AddStringToObject(o, "record", mo->name);
        cJSON_AddStringToObject(o, "format", mo->format);
        cJSON_AddStringToObject(o, "quantity", mo->quantity);
        cJSON_AddNumberToObject(o, "samples", (double)mo->samples);
        if (isfinite(mo->dt_s))
            cJSON_AddNumberToObject(o, "dt_s", mo->dt_s);
        else
            cJSON_AddStringToObject(o, "dt_s", "not uniform");
        cJSON_AddNumberToObject(o, "dt_min_s", mo->dt_min_s);
        cJSON_AddNumberToObject(o, "dt_max_s", mo->dt_max_s);
        cJSON_AddNumberToObject(o, "scale", mo->scale);
        cJSON_AddStringToObject(o, "baseline", mo->baseline_name);
        cJSON_AddItemToObject(o, "baseline_fdd_coef_m_s2_m_s3_m_s4",
                              cJSON_CreateDoubleArray(mo->baseline_coef, 3));
        cJSON_AddNumberToObject(o, "pad_s", mo->pad_s);
    } else {
        cJSON_AddStringToObject(o, "profile", mo->name);
        cJSON_AddNumberToObject(o, "start_s", mo->t_s[0] > 0.0 ? mo->t_s[0] :
                                mo->n > 1 && mo->a_m_s2[0] == 0.0 && mo->j_m_s3[0] == 0.0 ?
                                mo->t_s[1] : 0.0);
    }
    cJSON_AddNumberToObject(o, "end_s", mo->end_s);
    cJSON_AddNumberToObject(o, "final_disp_m", mo->f_m[mo->n - 1]);
    cJSON_AddNumberToObject(o, "final_vel_m_s", mo->v_m_s[mo->n - 1]);
    cJSON_AddNumberToObject(o, "peak_vel_m_s", mo->peak_v_m_s);
    cJSON_AddNumberToObject(o, "peak_acc_m_s2", mo->peak_a_m_s2);
    if (!rec) {
        residual_json(cJSON_AddObjectToObject(o, "residual_swing"), &r->history, mo->end_s,
                      lc_m);
        peaks_json(cJSON_AddObjectToObject(o, "peaks_after_move"), &r->history, mo->end_s);
    }
}

/* A base stop within the run (models driven by the base): when, and the jumps of the
 * base velocity and position there, f(t_s+) - f(t_s-). */
static void add_base_stop(cJSON *root, const bp_case *c, const bp_model *m)
{
    if (m->motion)      /* a record or a move: f' is continuous, no stop */
        return;
    int driven = c->type == BP_MODEL_LINEAR || c->type == BP_MODEL_DELAYED ||
                 c->type == BP_MODEL_COUPLED;
    if (!driven || !(c->duration_s < c->t_end_s) || !isfinite(c->amplitude_m))
        return;
    bp_base b = {.amplitude_m = c->amplitude_m, .omega_b_rad_s = 2.0 * M_PI * c->frequency_hz,
                 .decay_1_s = c->decay_1_s, .duration_s = INFINITY};
    double f, fd;
    bp_base_eval(&b, c->duration_s, &f, &fd, NULL);
    cJSON *o = cJSON_AddObjectToObject(root, "base_stop");
    cJSON_AddNumberToObject(o, "t_s", c->duration_s);
    cJSON_AddNumberToObject(o, "velocity_jump_m_s", -fd + 0.0);
    cJSON_AddNumberToObject(o, "position_jump_m", -f + 0.0);
}

static cJSON *summary_json(const bp_case *c, const bp_model *m, const bp_run_result *r)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "bpsim", BPSIM_VERSION);
    cJSON_AddStringToObject(root, "case_file", c->path);
    cJSON_AddStringToObject(root, "case_name", c->name);
    cJSON_AddStringToObject(root, "model", m->name);
    bp_case_echo(c, echo_to_json, cJSON_AddObjectToObject(root, "case"));
    cJSON *d = cJSON_AddObjectToObject(root, "derived");
    cJSON_AddNumberToObject(d, "omega_o_rad_s", bp_case_omega_o(c));
    cJSON_AddNumberToObject(d, "kappa_o", bp_case_kappa_o(c));
    if (isfinite(bp_case_mu_r(c)))
        cJSON_AddNumberToObject(d, "mu_r", bp_case_mu_r(c));
    else
        cJSON_AddStringToObject(d, "mu_r", "inf (no pendulum)");
    if (isfinite(bp_case_gamma(c))) {          /* docs/gravity.md §1 */
        cJSON_AddNumberToObject(d, "gamma", bp_case_gamma(c));
        cJSON_AddNumberToObject(d, "tip_load", bp_case_tip_load(c));
    }
    if (m->flex) {
        cJSON *arr = cJSON_AddArrayToObject(root, "flex_modes");
        for (int j = 0; j < m->flex->n; ++j) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddNumberToObject(o, "mode", j + 1);
            cJSON_AddNumberToObject(o, "omega_rad_s", m->flex->omega_rad_s[j]);
            cJSON_AddNumberToObject(o, "w_tilde", m->flex->w_tilde[j]);
            cJSON_AddNumberToObject(o, "Njj_kg", m->flex->Njj_kg[j]);
            cJSON_AddNumberToObject(o, "Nbj_kg", c->paper_nb ? m->flex->Nbj_paper_kg[j]
                                                             : m->flex->Nbj_kg[j]);
            cJSON_AddItemToArray(arr, o);
        }
    }
    static const char *const block_names[BP_BLK_COUNT] = {"flex", "cable", "axial", "mass",
                                                          "chain"};
    cJSON *modes = cJSON_AddObjectToObject(root, "modes_omega_rad_s");
    for (int b = 0; b < BP_BLK_COUNT; ++b)
        if (m->block_omega_rad_s[b] && bp_modes_in(&m->layout, (bp_block)b) > 0)
            cJSON_AddItemToObject(modes, block_names[b],
                                  cJSON_CreateDoubleArray(m->block_omega_rad_s[b],
                                                          bp_modes_in(&m->layout, (bp_block)b)));
    if (m->motion)
        motion_json(root, m, r, c->cable_length_m);
    cJSON *peaks = cJSON_AddObjectToObject(root, "peaks");
    for (int col = 1; col < r->history.ncols; ++col) {
        double v, t;
        bp_run_peak(&r->history, col, &v, &t);
        cJSON *o = cJSON_AddObjectToObject(peaks, r->history.names[col]);
        cJSON_AddNumberToObject(o, "max_abs", v);
        cJSON_AddNumberToObject(o, "t_s", t);
    }
    cJSON *s = cJSON_AddObjectToObject(root, "solver");
    cJSON_AddStringToObject(s, "method", r->exact ? "exact" : bp_method_name(c->method));
    if (!r->exact && c->method == BP_METHOD_AUTO) {
        cJSON_AddStringToObject(s, "method_used", bp_method_name(r->method));
        if (r->erk_order)
            cJSON_AddNumberToObject(s, "erk_order_used", r->erk_order);
    }
    cJSON_AddStringToObject(s, "linear_solver",
                            r->stats.linear_solver ? r->stats.linear_solver : "none");
    cJSON_AddNumberToObject(s, "rtol", c->rtol);
    cJSON_AddNumberToObject(s, "atol", c->atol);
    cJSON_AddStringToObject(s, "error_norm", bp_error_norm_name(c->error_norm));
    cJSON_AddNumberToObject(s, "states", m->layout.n);
    cJSON_AddNumberToObject(s, "steps", (double)r->stats.steps);
    cJSON_AddNumberToObject(s, "rhs_evals", (double)r->stats.rhs_evals);
    cJSON_AddNumberToObject(s, "jac_evals", (double)r->stats.jac_evals);
    cJSON_AddNumberToObject(s, "lin_setups", (double)r->stats.lin_setups);
    cJSON_AddNumberToObject(s, "nonlin_iters", (double)r->stats.nonlin_iters);
    cJSON_AddNumberToObject(s, "nonlin_conv_fails", (double)r->stats.nonlin_conv_fails);
    cJSON_AddNumberToObject(s, "err_test_fails", (double)r->stats.err_test_fails);
    cJSON_AddNumberToObject(s, "reinits", (double)r->stats.reinits);
    add_base_stop(root, c, m);
    if (r->n_warnings) {
        cJSON *w = cJSON_AddArrayToObject(root, "warnings");
        for (int i = 0; i < r->n_warnings; ++i)
            cJSON_AddItemToArray(w, cJSON_CreateString(r->warnings[i]));
    }
    cJSON_AddNumberToObject(root, "wall_time_s", r->wall_s);
    return root;
}

int bp_run_write_in(const bp_case *c, const bp_model *m, const bp_run_result *r,
                    const char *dir, const char *sub, char *err, size_t errlen)
{
    bp_outset o;
    if (bp_outset_open(&o, dir, sub, err, errlen) ||
        bp_outset_table(&o, "history.csv", &r->history, err, errlen) ||
        (r->snapshots.ncols &&
         bp_outset_table(&o, "snapshots.csv", &r->snapshots, err, errlen)))
        goto fail;
    cJSON *root = summary_json(c, m, r);
    char *text = root ? cJSON_Print(root) : NULL;
    cJSON_Delete(root);
    if (!text) {
        snprintf(err, errlen, "out of memory writing %s/summary.json", dir);
        goto fail;
    }
    FILE *fp = bp_outset_file(&o, "summary.json", err, errlen);
    int bad = !fp || fputs(text, fp) == EOF || fputc('\n', fp) == EOF;
    free(text);
    if (bad && fp)
        snprintf(err, errlen, "error writing %s/summary.json: %s", dir, strerror(errno));
    if (bad)
        goto fail;
    return bp_outset_commit(&o, err, errlen);
fail:
    bp_outset_abort(&o);
    return -1;
}

int bp_run_write(const bp_case *c, const bp_model *m, const bp_run_result *r,
                 const char *dir, char *err, size_t errlen)
{
    return bp_run_write_in(c, m, r, dir, NULL, err, errlen);
}
