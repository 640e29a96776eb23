/* api.c - the public interface (bpsim.h) over the library: cases, runs and tables.
 *
 * A bpsim_case keeps the case file's text and its overrides, and every run parses and
 * validates them again with bp_case_load_text, exactly as `bpsim run CASE --set ...`
 * does with the file: so the messages are the command line's, and a case can be run by
 * several threads (each run has its own bp_case, model and solver; nothing here is
 * global). */
#include "bpsim/bpsim.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "api/apitable.h"
#include "io/case.h"
#include "io/status.h"
#include "models/model.h"
#include "run/run.h"

/* the public statuses are the library's (io/status.h), so a status passes through */
_Static_assert((int)BPSIM_ERR_INPUT == (int)BP_ERR_INPUT &&
               (int)BPSIM_ERR_SOLVER == (int)BP_ERR_SOLVER && (int)BPSIM_ERR_IO == (int)BP_ERR_IO,
               "bpsim_status and bp_status disagree");

struct bpsim_case {
    char path[1024];
    char name[256];         /* the path's basename without its extension (bp_case.name) */
    char *text;
    size_t len;
    int n_set;
    char *set[BP_MAX_SET];
};

struct bpsim_result {
    bp_case c;
    bp_model *m;
    bp_run_result r;
    bpsim_table history, snapshots;
};

bpsim_status bp_api_fail(bpsim_error *err, bpsim_status s, const char *fmt, ...)
{
    if (err) {
        err->status = s;
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->message, sizeof err->message, fmt, ap);
        va_end(ap);
    }
    return s;
}

static bpsim_status case_fail(bpsim_error *err, const bp_case_error *ce)
{
    char buf[2048];
    bp_case_error_format(ce, buf, sizeof buf);
    return bp_api_fail(err, BPSIM_ERR_INPUT, "%s", buf);
}

const char *bpsim_status_name(bpsim_status s)
{
    switch (s) {
    case BPSIM_OK: return "OK";
    case BPSIM_ERR_INPUT: return "ERR_INPUT";
    case BPSIM_ERR_SOLVER: return "ERR_SOLVER";
    case BPSIM_ERR_IO: return "ERR_IO";
    case BPSIM_ERR_NOMEM: return "ERR_NOMEM";
    case BPSIM_ERR_USAGE: return "ERR_USAGE";
    }
    return "unknown status";
}

/* --- cases ------------------------------------------------------------------------ */

int bp_api_case_parse(const bpsim_case *c, int modes_only, bp_case *out, bp_case_error *ce)
{
    return bp_case_load_text(c->path, c->text, c->len, c->n_set, (const char *const *)c->set,
                             modes_only, out, ce);
}

/* Check the syntax, keys and values of c (its completeness is checked by each run). */
static bpsim_status case_check(const bpsim_case *c, bpsim_error *err)
{
    bp_case *tmp = malloc(sizeof *tmp);
    bp_case_error ce;
    if (!tmp)
        return bp_api_fail(err, BPSIM_ERR_NOMEM, "out of memory");
    int rc = bp_api_case_parse(c, BP_CASE_PARSE_ONLY, tmp, &ce);
    free(tmp);
    return rc ? case_fail(err, &ce) : BPSIM_OK;
}

static bpsim_status case_new(const char *path, const char *text, size_t len,
                             bpsim_case **out, bpsim_error *err)
{
    bpsim_case *c = calloc(1, sizeof *c);
    if (!c || !(c->text = malloc(len + 1))) {
        free(c);
        return bp_api_fail(err, BPSIM_ERR_NOMEM, "out of memory");
    }
    if (strlen(path) >= sizeof c->path) {   /* never truncated: records resolve against it */
        size_t n = strlen(path), max = sizeof c->path - 1;
        bpsim_case_free(c);
        return bp_api_fail(err, BPSIM_ERR_INPUT, "the case file's path is %zu characters long "
                           "(at most %zu)", n, max);
    }
    snprintf(c->path, sizeof c->path, "%s", path);
    bp_case_name_of(path, c->name, sizeof c->name);
    memcpy(c->text, text, len);
    c->text[len] = 0;
    c->len = len;
    bpsim_status s = case_check(c, err);
    if (s) {
        bpsim_case_free(c);
        return s;
    }
    *out = c;
    return BPSIM_OK;
}

bpsim_status bpsim_case_load(const char *path, bpsim_case **out, bpsim_error *err)
{
    if (!path || !out)
        return bp_api_fail(err, BPSIM_ERR_USAGE, "bpsim_case_load: NULL argument");
    size_t len = 0;
    char *text = NULL;
    bp_case_error ce;
    int rc = bp_case_read_text(path, &text, &len, &ce);   /* a directory said so, too */
    if (rc) {
        char buf[1600];
        bp_case_error_format(&ce, buf, sizeof buf);
        return bp_api_fail(err, rc < 0 ? BPSIM_ERR_NOMEM : BPSIM_ERR_INPUT, "%s", buf);
    }
    bpsim_status s = case_new(path, text, len, out, err);
    free(text);
    return s;
}

bpsim_status bpsim_case_from_string(const char *text, const char *name, bpsim_case **out,
                                    bpsim_error *err)
{
    if (!text || !out)
        return bp_api_fail(err, BPSIM_ERR_USAGE, "bpsim_case_from_string: NULL argument");
    return case_new(name && *name ? name : "<string>", text, strlen(text), out, err);
}

bpsim_status bpsim_case_set(bpsim_case *c, const char *assignment, bpsim_error *err)
{
    if (!c || !assignment)
        return bp_api_fail(err, BPSIM_ERR_USAGE, "bpsim_case_set: NULL argument");
    if (c->n_set == BP_MAX_SET)
        return bp_api_fail(err, BPSIM_ERR_INPUT, "too many --set (at most %d)", BP_MAX_SET);
    if (!(c->set[c->n_set] = strdup(assignment)))
        return bp_api_fail(err, BPSIM_ERR_NOMEM, "out of memory");
    c->n_set++;
    bpsim_status s = case_check(c, err);
    if (s)
        free(c->set[--c->n_set]);
    return s;
}

bpsim_status bpsim_case_copy(const bpsim_case *c, bpsim_case **out, bpsim_error *err)
{
    if (!c || !out)
        return bp_api_fail(err, BPSIM_ERR_USAGE, "bpsim_case_copy: NULL argument");
    bpsim_case *d = calloc(1, sizeof *d);
    if (!d || !(d->text = malloc(c->len + 1))) {
        free(d);
        return bp_api_fail(err, BPSIM_ERR_NOMEM, "out of memory");
    }
    memcpy(d->path, c->path, sizeof d->path);
    memcpy(d->name, c->name, sizeof d->name);
    memcpy(d->text, c->text, c->len + 1);
    d->len = c->len;
    for (; d->n_set < c->n_set; ++d->n_set)
        if (!(d->set[d->n_set] = strdup(c->set[d->n_set]))) {
            bpsim_case_free(d);
            return bp_api_fail(err, BPSIM_ERR_NOMEM, "out of memory");
        }
    *out = d;
    return BPSIM_OK;
}

const char *bpsim_case_path(const bpsim_case *c) { return c ? c->path : NULL; }

const char *bpsim_case_name(const bpsim_case *c) { return c ? c->name : NULL; }

void bpsim_case_free(bpsim_case *c)
{
    if (!c)
        return;
    for (int i = 0; i < c->n_set; ++i)
        free(c->set[i]);
    free(c->text);
    free(c);
}

/* --- runs ------------------------------------------------------------------------- */

/* bp_model_create / bp_run's return codes as statuses (model.h, run.h) */
static bpsim_status run_status(int rc)
{
    return rc < 0 ? BPSIM_ERR_NOMEM : rc == 2 ? BPSIM_ERR_INPUT : BPSIM_ERR_SOLVER;
}

bpsim_status bpsim_run(const bpsim_case *c, bpsim_result **out, bpsim_error *err)
{
    if (!c || !out)
        return bp_api_fail(err, BPSIM_ERR_USAGE, "bpsim_run: NULL argument");
    bpsim_result *r = calloc(1, sizeof *r);
    if (!r)
        return bp_api_fail(err, BPSIM_ERR_NOMEM, "out of memory");
    bp_case_error ce;
    if (bp_api_case_parse(c, 0, &r->c, &ce)) {
        free(r);
        return case_fail(err, &ce);
    }
    char msg[1024] = "";
    int rc = bp_model_create(&r->c, &r->m, msg, sizeof msg);
    if (!rc)
        rc = bp_run(&r->c, r->m, &r->r, msg, sizeof msg);
    if (rc) {
        bpsim_status s = bp_api_fail(err, run_status(rc), "%s: %s", r->c.path,
                                     rc < 0 ? "out of memory" : msg);
        bpsim_result_free(r);
        return s;
    }
    bp_apitable_view(&r->history, &r->r.history);
    bp_apitable_view(&r->snapshots, &r->r.snapshots);
    *out = r;
    return BPSIM_OK;
}

const bpsim_table *bpsim_result_history(const bpsim_result *r)
{
    return r ? &r->history : NULL;
}

const bpsim_table *bpsim_result_snapshots(const bpsim_result *r)
{
    return r ? &r->snapshots : NULL;
}

const char *bpsim_result_model(const bpsim_result *r) { return r ? r->m->name : NULL; }

bpsim_status bpsim_result_peak(const bpsim_result *r, int col, double *max_abs, double *t_s)
{
    if (!r || !max_abs || !t_s || col < 0 || col >= r->r.history.ncols)
        return BPSIM_ERR_USAGE;
    bp_run_peak(&r->r.history, col, max_abs, t_s);
    return BPSIM_OK;
}

bpsim_status bpsim_result_stats(const bpsim_result *r, bpsim_stats *st)
{
    if (!r || !st)
        return BPSIM_ERR_USAGE;
    const bp_solver_stats *s = &r->r.stats;
    memset(st, 0, sizeof *st);
    snprintf(st->method, sizeof st->method, "%s",
             r->r.exact ? "exact" : bp_method_name(r->r.method));
    snprintf(st->linear_solver, sizeof st->linear_solver, "%s",
             s->linear_solver ? s->linear_solver : "none");
    st->states = r->m->layout.n;
    st->steps = s->steps;
    st->rhs_evals = s->rhs_evals;
    st->jac_evals = s->jac_evals;
    st->lin_setups = s->lin_setups;
    st->nonlin_iters = s->nonlin_iters;
    st->nonlin_conv_fails = s->nonlin_conv_fails;
    st->err_test_fails = s->err_test_fails;
    st->reinits = s->reinits;
    st->wall_s = r->r.wall_s;
    return BPSIM_OK;
}

int bpsim_result_warnings(const bpsim_result *r) { return r ? r->r.n_warnings : 0; }

const char *bpsim_result_warning(const bpsim_result *r, int i)
{
    return r && i >= 0 && i < r->r.n_warnings ? r->r.warnings[i] : NULL;
}

bpsim_status bpsim_result_write(const bpsim_result *r, const char *dir, bpsim_error *err)
{
    if (!r || !dir)
        return bp_api_fail(err, BPSIM_ERR_USAGE, "bpsim_result_write: NULL argument");
    char msg[1024] = "";
    if (bp_run_write(&r->c, r->m, &r->r, dir, msg, sizeof msg))
        return bp_api_fail(err, BPSIM_ERR_IO, "%s", msg);
    return BPSIM_OK;
}

void bpsim_result_free(bpsim_result *r)
{
    if (!r)
        return;
    bp_run_result_free(&r->r);
    bp_model_free(r->m);
    free(r);
}
