/* sweep_point.c - one sweep point (sweep.h): build its case, run its model (or compute
 * its eigenset), reduce the history to the row of sweep.csv (docs/batch.md lists every
 * column): the first three modes, peaks and their times, the envelope dip of wL (the
 * energy-exchange measure), CVODE statistics, status and wall time. */
#include "batch/sweep.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "modes/flexmodes.h"
#include "modes/modecache.h"
#include "models/model.h"
#include "run/run.h"

#define N_MODE_COLS 3   /* the first three modes are reported */

/* The numeric result columns, in order, every name with its unit ('-' = none). */
static const char *const result_cols[] = {
    "kappa_o", "mu_r",
    "w_tilde_1", "w_tilde_2", "w_tilde_3",
    "kappa_over_pi_1", "kappa_over_pi_2", "kappa_over_pi_3",
    "wL_over_wmx_1", "wL_over_wmx_2", "wL_over_wmx_3",
    "log10_yp_over_wmx_1", "log10_yp_over_wmx_2", "log10_yp_over_wmx_3",
    "wL_peak_m", "wL_peak_t_s", "phi_peak_rad", "phi_peak_t_s", "Q_peak_N", "Q_peak_t_s",
    "dTc_peak_N", "dTc_peak_t_s", "Tb_peak_N", "Tb_peak_t_s",
    "wL_env_dip_ratio", "wL_env_dip_t_s",
    "steps", "rhs_evals", "jac_evals",
};
enum {
    R_KAPPA_O, R_MU_R, R_WT, R_KPI = R_WT + 3, R_WLW = R_KPI + 3, R_LYP = R_WLW + 3,
    R_PEAKS = R_LYP + 3, R_DIP = R_PEAKS + 10, R_DIP_T, R_STEPS, R_RHS, R_JAC, R_COUNT
};
/* history columns whose peaks are reported (absent ones give nan) */
static const char *const peak_source[5] = {"wL_m", "phi_rad", "Q_N", "dTc_pivot_N", "Tb_tip_N"};

_Static_assert(sizeof result_cols / sizeof result_cols[0] == R_COUNT,
               "result_cols and the R_ indices must match");

int bp_sweep_ncols(const bp_sweep_plan *p) { return 1 + p->n_axes + R_COUNT + 2; }

/* Append formatted text at *o; returns -1 when it does not fit. */
static int put(char *buf, size_t len, size_t *o, const char *fmt, ...)
{
    if (*o >= len) return -1;
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf + *o, len - *o, fmt, ap);
    va_end(ap);
    if (n < 0 || (size_t)n >= len - *o) { *o = len; return -1; }
    *o += (size_t)n;
    return 0;
}

int bp_sweep_header(const bp_sweep_plan *p, int full, char *buf, size_t len)
{
    size_t o = 0;
    int bad = put(buf, len, &o, "point");
    for (int a = 0; a < p->n_axes; ++a)
        bad |= put(buf, len, &o, ",%s", p->axes[a].key);
    if (full) {
        for (int r = 0; r < R_COUNT; ++r)
            bad |= put(buf, len, &o, ",%s", result_cols[r]);
        bad |= put(buf, len, &o, ",status,wall_time_s");
    }
    return bad ? -1 : 0;
}

struct bp_sweep_cache {
    bp_modecache *mc;       /* eigensets of this worker (LRU, modecache.h)              */
    int reuse_modes;        /* models take their eigensets from mc                      */
    int reuse_solver;       /* consecutive CVODE runs recycle one solver (solver.h)      */
    bp_solver_slot slot;
    long points;
};

bp_sweep_cache *bp_sweep_cache_new(void)
{
    bp_sweep_cache *k = calloc(1, sizeof *k);
    if (!k) return NULL;
    k->mc = bp_modecache_new(0);
    if (!k->mc) { free(k); return NULL; }
    /* BPSIM_SWEEP_REUSE (undocumented knob for make bench and the tests): 0 / none turns
     * both reuses off, modes / solver keeps only that one; anything else, or unset: both */
    const char *e = getenv("BPSIM_SWEEP_REUSE");
    int none = e && (!strcmp(e, "0") || !strcmp(e, "none"));
    k->reuse_modes = !none && !(e && !strcmp(e, "solver"));
    k->reuse_solver = !none && !(e && !strcmp(e, "modes"));
    return k;
}

void bp_sweep_cache_get_stats(const bp_sweep_cache *k, bp_sweep_cache_stats *st)
{
    memset(st, 0, sizeof *st);
    if (!k) return;
    bp_modecache_get_stats(k->mc, &st->modes);
    st->solvers_created = k->slot.created;
    st->solvers_reused = k->slot.reused;
    st->points = k->points;
    st->reuse_modes = k->reuse_modes;
    st->reuse_solver = k->reuse_solver;
}

void bp_sweep_cache_free(bp_sweep_cache *k)
{
    if (!k) return;
    const char *e = getenv("BPSIM_SWEEP_STATS");
    if (e && *e && strcmp(e, "0")) {
        bp_sweep_cache_stats st;
        bp_sweep_cache_get_stats(k, &st);
        fprintf(stderr, "bpsim: worker %ld: %ld points; modes cache (%s): %ld hits, %ld misses, "
                "%ld evictions; CVODE solver (%s): %ld reused, %ld created\n", (long)getpid(),
                st.points, st.reuse_modes ? "on" : "off", st.modes.hits, st.modes.misses,
                st.modes.evictions, st.reuse_solver ? "on" : "off", st.solvers_reused,
                st.solvers_created);
    }
    bp_solver_slot_clear(&k->slot);
    bp_modecache_free(k->mc);
    free(k);
}

/* The first N_MODE_COLS flexural modes of case c, from the worker's mode cache (a new
 * reference: bp_flexmodes_free it).  NULL when the case has no flexural beam. */
static bp_flexmodes *cached_modes(bp_sweep_cache *k, const bp_case *c)
{
    bp_flexmodes *fm = NULL;
    if (!c->nondimensional &&
        (!isfinite(c->EI_Nm2) || !isfinite(c->length_m) ||
         !isfinite(c->mass_per_length_kg_m) || !isfinite(c->cable_length_m)))
        return NULL;
    bp_modecache *mc = k ? k->mc : NULL;
    bp_flex_params fp;
    bp_case_flex_params(c, 1, 0, &fp);
    if (bp_modecache_flex(mc, &fp, N_MODE_COLS, &fm))
        return NULL;
    return fm;
}

static void mode_values(const bp_flexmodes *fm, double *v)
{
    int n = fm->n < N_MODE_COLS ? fm->n : N_MODE_COLS;
    for (int j = 0; j < n; ++j) {
        v[R_WT + j] = fm->w_tilde[j];
        v[R_KPI + j] = fm->kappa[j] / M_PI;
        v[R_WLW + j] = fm->psi_tip[j];
        v[R_LYP + j] = fm->p.pendulum ? log10(fabs(fm->Y_m[j])) : -INFINITY;
    }
}

double bp_sweep_envelope_dip(const double *t, const double *v, long n, double window_s,
                             double *t_dip_s)
{
    *t_dip_s = NAN;
    if (n < 3 || !(window_s > 0) || t[n - 1] - t[0] < window_s)
        return NAN;
    long *dq = malloc((size_t)n * sizeof(long));
    double *E = malloc((size_t)n * sizeof(double));
    double *after = malloc((size_t)n * sizeof(double));
    if (!dq || !E || !after) {
        free(dq); free(E); free(after);
        return NAN;
    }
    double h = 0.5 * window_s, eps = 1e-9 * (t[n - 1] - t[0]);
    long head = 0, tail = 0, r = 0, lo = -1, hi = -1;
    for (long i = 0; i < n; ++i) {      /* sliding max of |v| over [t - h, t + h] */
        for (; r < n && t[r] <= t[i] + h + eps; ++r) {
            while (tail > head && fabs(v[dq[tail - 1]]) <= fabs(v[r])) --tail;
            dq[tail++] = r;
        }
        while (t[dq[head]] < t[i] - h - eps) ++head;
        E[i] = fabs(v[dq[head]]);
        if (t[i] - h >= t[0] - eps && t[i] + h <= t[n - 1] + eps) {
            if (lo < 0) lo = i;
            hi = i;
        }
    }
    double best = 1.0;
    if (lo >= 0 && hi - lo >= 2) {
        after[hi] = E[hi];
        for (long i = hi - 1; i >= lo; --i) after[i] = fmax(E[i], after[i + 1]);
        double before = E[lo];
        for (long i = lo + 1; i < hi; ++i) {
            double shoulder = fmin(before, after[i + 1]);
            if (shoulder > 0 && E[i] / shoulder < best) {
                best = E[i] / shoulder;
                *t_dip_s = t[i];
            }
            before = fmax(before, E[i]);
        }
    }
    free(dq);
    free(E);
    free(after);
    return lo >= 0 ? best : NAN;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Format the row: point, varied values, results, "status", wall time. */
static int format_row(const bp_sweep_plan *p, long i, const double *v, const char *status,
                      double wall_s, char *line, size_t len)
{
    int idx[BP_SWEEP_MAX_AXES];
    bp_sweep_point_index(p, i, idx);
    size_t o = 0;
    int bad = put(line, len, &o, "%ld", i);
    for (int a = 0; a < p->n_axes; ++a)
        bad |= put(line, len, &o, ",%s", p->axes[a].values[idx[a]]);
    for (int r = 0; r < R_COUNT; ++r) {
        if (isnan(v[r])) bad |= put(line, len, &o, ",nan");
        else if (r >= R_STEPS) bad |= put(line, len, &o, ",%.0f", v[r]);
        else bad |= put(line, len, &o, ",%.10g", v[r]);
    }
    bad |= put(line, len, &o, ",\"");
    for (const char *s = status; *s && !bad; ++s) {
        char ch = (*s == '\n' || *s == '\r' || *s == '\t') ? ' ' : *s;
        bad |= ch == '"' ? put(line, len, &o, "\"\"") : put(line, len, &o, "%c", ch);
    }
    bad |= put(line, len, &o, "\",%.6g", wall_s);
    return bad ? -1 : 0;
}

int bp_sweep_failed_row(const bp_sweep_plan *p, long i, const char *status, char *line,
                        size_t len)
{
    double v[R_COUNT];
    for (int r = 0; r < R_COUNT; ++r) v[r] = NAN;
    return format_row(p, i, v, status, 0.0, line, len);
}

static void case_error_text(const bp_case_error *e, char *out, size_t len)
{
    if (e->key[0] && e->value[0])
        snprintf(out, len, "%s = %s: %s", e->key, e->value, e->message);
    else if (e->key[0])
        snprintf(out, len, "%s: %s", e->key, e->message);
    else
        snprintf(out, len, "%s", e->message);
}

/* The reductions of a successful run into v. */
static int reduce_history(const bp_model *m, const bp_run_result *r, double *v)
{
    const bp_table *h = &r->history;
    for (int q = 0; q < 5; ++q) {
        int col = bp_table_col(h, peak_source[q]);
        if (col > 0 && h->nrows > 0)
            bp_run_peak(h, col, &v[R_PEAKS + 2 * q], &v[R_PEAKS + 2 * q + 1]);
    }
    int col = bp_table_col(h, "wL_m");
    if (col > 0 && m->flex && m->flex->n > 0 && h->nrows > 2) {
        double *t = malloc((size_t)h->nrows * sizeof(double));
        double *w = malloc((size_t)h->nrows * sizeof(double));
        if (!t || !w) { free(t); free(w); return -1; }
        for (long k = 0; k < h->nrows; ++k) {
            t[k] = bp_table_at(h, k, 0);
            w[k] = bp_table_at(h, k, col);
        }
        /* window: half the longest modal period (|wL| has a crest every half period) */
        v[R_DIP] = bp_sweep_envelope_dip(t, w, h->nrows, M_PI / m->flex->omega_rad_s[0],
                                         &v[R_DIP_T]);
        free(t);
        free(w);
    }
    return 0;
}

int bp_sweep_run_point(const bp_sweep_plan *p, long i, bp_sweep_cache *k,
                       const char *hist_dir, char *line, size_t len)
{
    double t0 = now_s();
    double v[R_COUNT];
    for (int r = 0; r < R_COUNT; ++r) v[r] = NAN;
    char status[1400] = "ok", err[1024] = "";
    int ok = 0;
    bp_case c;
    bp_case_error ce;
    if (bp_sweep_point_case(p, i, &c, &ce)) {
        char text[1200];
        case_error_text(&ce, text, sizeof text);
        snprintf(status, sizeof status, "input: %s", text);
        goto out;
    }
    v[R_KAPPA_O] = bp_case_kappa_o(&c);
    v[R_MU_R] = bp_case_mu_r(&c);
    if (k) k->points++;
    if (p->modes_only) {
        bp_flexmodes *fm = cached_modes(k, &c);
        if (!fm) {
            snprintf(status, sizeof status, "input: the flexural eigenset needs beam.EI_Nm2 "
                     "(or beam.kappa_o), beam.length_m, beam.mass_per_length_kg_m and "
                     "pendulum.length_m, and could not be computed");
            goto out;
        }
        v[R_KAPPA_O] = fm->kappa_o;
        v[R_MU_R] = fm->mu_r;
        mode_values(fm, v);
        bp_flexmodes_free(fm);
        ok = 1;
        goto out;
    }
    bp_model *m = NULL;
    bp_model_ctx ctx = {.c = &c, .cache = k && k->reuse_modes ? k->mc : NULL, .err = err,
                        .errlen = sizeof err};
    int rc = bp_model_build(&ctx, &m);
    if (rc) {
        snprintf(status, sizeof status, rc < 0 ? "memory: out of memory building the model"
                                                : "input: %s", err);
        goto out;
    }
    if (m->flex) {
        mode_values(m->flex, v);
    } else {
        bp_flexmodes *fm = cached_modes(k, &c);
        if (fm) mode_values(fm, v);
        bp_flexmodes_free(fm);
    }
    bp_run_result r;
    rc = bp_run_reuse(&c, m, k && k->reuse_solver ? &k->slot : NULL, &r, err, sizeof err);
    v[R_STEPS] = (double)r.stats.steps;
    v[R_RHS] = (double)r.stats.rhs_evals;
    v[R_JAC] = (double)r.stats.jac_evals;
    if (rc) {
        snprintf(status, sizeof status, "%s: %s", rc < 0 ? "memory" : rc == 2 ? "input" : "solver",
                 rc < 0 ? "out of memory during the run" : err);
    } else if (reduce_history(m, &r, v)) {
        snprintf(status, sizeof status, "memory: out of memory reducing the history");
    } else {
        ok = 1;
        if (hist_dir) {
            char sub[64];
            snprintf(sub, sizeof sub, "histories/p%08ld", i);
            if (bp_run_write_in(&c, m, &r, hist_dir, sub, err, sizeof err)) {
                snprintf(status, sizeof status, "output: history not written: %s", err);
                ok = 0;
            }
        }
    }
    bp_run_result_free(&r);
    bp_model_free(m);
out:
    if (format_row(p, i, v, status, now_s() - t0, line, len))
        return -1;
    return ok;
}
