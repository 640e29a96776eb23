/* converge.c - `bpsim converge` (docs/batch.md, docs/cli.md).
 *
 * The rtol ladder runs the case at every rtol for every method (and, for BDF, every
 * linear solver) with the case's number of modes; its reference has the same modes and
 * is the exact closed form for the linear model (solver.method = exact), otherwise BDF at
 * rtol = max(1e-14, smallest rtol / 100) and atol / 100.  The modes ladder (--modes LIST)
 * runs each number of modes with the reference's settings against the run with the most
 * modes.  Every run is the case file plus the user's --set plus the study's own
 * overrides (solver.method, solver.linear_solver, solver.rtol, the modes key), exactly as
 * `bpsim run --set` would do.  Errors are taken on the output grid (output.dt_s). */
#include "batch/converge.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/case.h"
#include "models/model.h"
#include "run/run.h"
#include "io/scriptpath.h"
#include "cli/cli.h"

#define MAX_LADDER 64
#define MAX_OUTPUTS 8

typedef struct {
    const char *case_path, *out_dir, *rtol_spec, *methods, *solvers, *modes, *modes_key,
        *outputs;
    char *case_text;        /* the case file, read once: every run parses these bytes */
    size_t case_len;
    int n_set, no_plot;
    double atol_scale;      /* > 0: atol = atol_scale * rtol for every run; 0: the case's */
    const char *set[BP_MAX_SET];
} conv_args;

/* One run of the study. */
typedef struct {
    char method[32], solver[32];
    double rtol, atol;      /* atol NaN: the case's */
    int modes;              /* 0: the case's         */
    bp_run_result r;
    int rc, have;
    char err[1024];
} conv_run;

static const cli_opt conv_opts[] = {
    CLI_SET(conv_args, set, n_set),
    CLI_STR("rtol", 0, conv_args, rtol_spec, "SPEC",
            "a:b:n (n rtols geometrically from a to b) or a list; default 1e-2:1e-12:11"),
    CLI_STR("methods", 0, conv_args, methods, "LIST",
            "bdf,adams,erk (default bdf,adams; erk: the order-8 explicit pair)"),
    CLI_STR("solvers", 0, conv_args, solvers, "LIST",
            "BDF's linear solvers: dense,klu,auto (default dense,klu)"),
    CLI_STR("modes", 0, conv_args, modes, "LIST",
            "also a mode-count ladder, e.g. 2,4,8,16 (reference: the most)"),
    CLI_STR("modes-key", 0, conv_args, modes_key, "KEY",
            "the mode-count key the modes ladder sets: model.flex_modes, cable.modes or "
            "axial.modes (default by model)"),
    CLI_STR("outputs", 0, conv_args, outputs, "LIST",
            "history columns compared (default those of wL_m, phi_rad, Q_N, dTc_pivot_N, "
            "Tb_tip_N the model has)"),
    CLI_NUM("atol-scale", 0, conv_args, atol_scale, "S", 1, 0, 1e6,
            "atol = S * rtol in every run (default: the case's solver.atol, which bounds "
            "the error at tight rtol)"),
    CLI_OUTPUT(conv_args, out_dir, "default out/<case name>-converge: converge.csv, "
               "converge_slopes.csv, converge.txt, work_precision.png"),
    CLI_FLAG("no-plot", 0, conv_args, no_plot, 1, "no work-precision plot"),
    CLI_HELP_OPT,
    CLI_END
};

static int split_list(const char *s, char items[][32], int max)
{
    int n = 0;
    const char *p = s;
    while (*p) {
        const char *c = strchr(p, ',');
        size_t l = c ? (size_t)(c - p) : strlen(p);
        if (!l || l >= 32 || n == max) return -1;
        memcpy(items[n], p, l);
        items[n++][l] = 0;
        p += l + (c ? 1 : 0);
        if (c && !*p) return -1;
    }
    return n;
}

static int parse_rtols(const char *spec, double *r, int max)
{
    double a, b;
    int n;
    char tail;
    if (strchr(spec, ':')) {
        if (sscanf(spec, "%lf:%lf:%d%c", &a, &b, &n, &tail) != 3 || !(a > 0) || !(b > 0) ||
            n < 1 || n > max)
            return -1;
        for (int i = 0; i < n; ++i)
            r[i] = n == 1 ? a : exp(log(a) + (log(b) - log(a)) * i / (n - 1));
    } else {
        char items[MAX_LADDER][32];
        n = split_list(spec, items, max);
        if (n < 1) return -1;
        for (int i = 0; i < n; ++i) {
            char *end;
            r[i] = strtod(items[i], &end);
            if (*end || !(r[i] > 0)) return -1;
        }
    }
    for (int i = 0; i < n; ++i)
        if (r[i] < 1e-14 || r[i] > 1) return -1;
    return n;
}

/* Run the case with the study's overrides. */
static void do_run(const conv_args *a, conv_run *run, const char *modes_key)
{
    const char *sets[BP_MAX_SET];
    char own[5][96];
    int n = 0, k = 0;
    for (int i = 0; i < a->n_set && n < BP_MAX_SET - 5; ++i) sets[n++] = a->set[i];
    snprintf(own[k], sizeof own[k], "solver.method=%s", run->method);
    sets[n++] = own[k++];
    if (strcmp(run->solver, "none")) {
        snprintf(own[k], sizeof own[k], "solver.linear_solver=%s", run->solver);
        sets[n++] = own[k++];
    }
    snprintf(own[k], sizeof own[k], "solver.rtol=%.17g", run->rtol);
    sets[n++] = own[k++];
    if (isfinite(run->atol)) {
        snprintf(own[k], sizeof own[k], "solver.atol=%.17g", run->atol);
        sets[n++] = own[k++];
    }
    if (run->modes > 0) {
        snprintf(own[k], sizeof own[k], "%s=%d", modes_key, run->modes);
        sets[n++] = own[k++];
    }
    bp_case c;
    bp_case_error ce;
    memset(&run->r, 0, sizeof run->r);
    run->have = 0;
    if (bp_case_load_text(a->case_path, a->case_text, a->case_len, n, sets, 0, &c, &ce)) {
        snprintf(run->err, sizeof run->err, "input: %s%s%s: %s", ce.key, ce.value[0] ? " = " : "",
                 ce.value, ce.message);
        run->rc = CLI_EXIT_BADINPUT;
        return;
    }
    bp_model *m = NULL;
    int rc = bp_model_create(&c, &m, run->err, sizeof run->err);
    if (rc) {
        char e[1024];
        snprintf(e, sizeof e, "%s", rc < 0 ? "out of memory" : run->err);
        snprintf(run->err, sizeof run->err, "input: %.1000s", e);
        run->rc = rc < 0 ? CLI_EXIT_NOMEM : CLI_EXIT_BADINPUT;
        return;
    }
    char e[1024] = "";
    rc = bp_run(&c, m, &run->r, e, sizeof e);
    bp_model_free(m);
    run->have = 1;
    if (rc) {
        snprintf(run->err, sizeof run->err, "%s: %.1000s", rc == 2 ? "input" : "solver",
                 rc < 0 ? "out of memory" : e);
        run->rc = rc == 2 ? CLI_EXIT_BADINPUT : rc < 0 ? CLI_EXIT_NOMEM : CLI_EXIT_SOLVER;
        return;
    }
    run->rc = 0;
    snprintf(run->err, sizeof run->err, "ok");
}

static void run_free(conv_run *run)
{
    if (run->have) bp_run_result_free(&run->r);
    run->have = 0;
}

/* The rows of the study, kept as text for the CSV and the table. */
typedef struct {
    char study[8], method[32], solver[32], output[64], status[1100];
    double rtol, err_max, err_rms, err_rel, wall_s;
    int modes;
    long steps, rhs, jac;
} conv_row;

typedef struct {
    conv_row *rows;
    int n, cap;
} conv_rows;

static int add_rows(conv_rows *R, const char *study, const conv_run *run, int modes,
                    const conv_run *ref, int n_out, const char outs[][32])
{
    for (int q = 0; q < n_out; ++q) {
        if (R->n == R->cap) {
            int cap = R->cap ? 2 * R->cap : 64;
            conv_row *nr = realloc(R->rows, (size_t)cap * sizeof *nr);
            if (!nr) return -1;
            R->rows = nr;
            R->cap = cap;
        }
        conv_row *w = &R->rows[R->n++];
        memset(w, 0, sizeof *w);
        snprintf(w->study, sizeof w->study, "%s", study);
        snprintf(w->method, sizeof w->method, "%.31s", run->method);
        snprintf(w->solver, sizeof w->solver, "%.31s", run->solver);
        snprintf(w->output, sizeof w->output, "%.31s", outs[q]);
        w->rtol = run->rtol;
        w->modes = modes;
        w->err_max = w->err_rms = w->err_rel = NAN;
        w->wall_s = run->r.wall_s;
        w->steps = run->r.stats.steps;
        w->rhs = run->r.stats.rhs_evals;
        w->jac = run->r.stats.jac_evals;
        snprintf(w->status, sizeof w->status, "%s", run->err);
        if (run->rc) continue;
        int ca = bp_table_col(&run->r.history, outs[q]), cr = bp_table_col(&ref->r.history, outs[q]);
        bp_converge_err e;
        if (ca < 0 || cr < 0 || bp_converge_error(&run->r.history, ca, &ref->r.history, cr, &e)) {
            snprintf(w->status, sizeof w->status, "internal: output grid differs from the "
                     "reference");
            continue;
        }
        w->err_max = e.max_abs;
        w->err_rms = e.rms;
        w->err_rel = e.ref_max > 0 ? e.max_abs / e.ref_max : NAN;
    }
    return 0;
}

static void csv_status(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; *s; ++s) {
        if (*s == '"') fputc('"', fp);
        fputc(*s == '\n' ? ' ' : *s, fp);
    }
    fputc('"', fp);
}

static void fmt_num(char *buf, size_t len, double v, int digits)
{
    if (isnan(v)) snprintf(buf, len, "nan");
    else snprintf(buf, len, "%.*g", digits, v);
}

/* Run plot-converge.sh DIR, found beside the executable only (scriptpath.h) and run by
 * /bin/sh with DIR as its argument (never pasted into a command line); the script hands
 * DIR to gnuplot as data (docs/reliability.md §4).  Returns 0 when the plot was made. */
static int run_plot(const char *dir)
{
    char *script;
    if (bp_script_find("plot-converge.sh", &script)) {
        fprintf(stderr, "bpsim converge: plot-converge.sh not found beside the executable "
                "(../scripts/ or ../libexec/bpsim/): no work-precision plot\n");
        return -2;
    }
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0) {
        free(script);
        return -1;
    }
    if (pid == 0) {
        dup2(STDERR_FILENO, STDOUT_FILENO);   /* keep stdout for the table */
        execl("/bin/sh", "sh", script, dir, (char *)NULL);
        _exit(127);
    }
    free(script);
    int status;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : -1;
}

/* The keys that count modes: the only ones a modes ladder may set. */
static int is_modes_key(const char *key)
{
    static const char *const keys[] = {"model.flex_modes", "cable.modes", "axial.modes"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; ++i)
        if (!strcmp(key, keys[i])) return 1;
    return 0;
}

static void conv_init(void *args)
{
    conv_args *a = args;
    a->rtol_spec = "1e-2:1e-12:11";
    a->methods = "bdf,adams";
    a->solvers = "dense,klu";
}

/* Write converge.csv, converge_slopes.csv and converge.txt; returns 0 or CLI_EXIT_IO. */
static int write_outputs(const char *dir, const conv_rows *R, const char *slopes_csv,
                         const char *text)
{
    char err[1024];
    bp_outset o;
    FILE *f1 = NULL;
    int bad = bp_outset_open(&o, dir, NULL, err, sizeof err) ||
              !(f1 = bp_outset_file(&o, "converge.csv", err, sizeof err));
    if (!bad) {
        fprintf(f1, "study,method,linear_solver,rtol,modes,output,err_max_abs,err_rms,"
                "err_max_rel,wall_time_s,steps,rhs_evals,jac_evals,status\n");
        for (int i = 0; i < R->n; ++i) {
            const conv_row *w = &R->rows[i];
            char e1[32], e2[32], e3[32];
            fmt_num(e1, sizeof e1, w->err_max, 10);
            fmt_num(e2, sizeof e2, w->err_rms, 10);
            fmt_num(e3, sizeof e3, w->err_rel, 10);
            fprintf(f1, "%s,%s,%s,%.6g,%d,%s,%s,%s,%s,%.6g,%ld,%ld,%ld,", w->study, w->method,
                    w->solver, w->rtol, w->modes, w->output, e1, e2, e3, w->wall_s, w->steps,
                    w->rhs, w->jac);
            csv_status(f1, w->status);
            fputc('\n', f1);
        }
        /* write errors of f1 stay in its error flag: the commit reports them */
        bad = bp_outset_text(&o, "converge_slopes.csv", slopes_csv, err, sizeof err) ||
              bp_outset_text(&o, "converge.txt", text, err, sizeof err);
    }
    if (bad || bp_outset_commit(&o, err, sizeof err)) {
        bp_outset_abort(&o);
        fprintf(stderr, "bpsim converge: cannot write the study into %s (%s)\n", dir, err);
        return CLI_EXIT_IO;
    }
    cli_note_written(dir);
    return 0;
}

/* Growable text buffer (the stdout table, also written to converge.txt). */
typedef struct { char *s; size_t n, cap; int bad; } textbuf;

static void tb_printf(textbuf *t, const char *fmt, ...)
{
    va_list ap;
    for (;;) {
        va_start(ap, fmt);
        int k = vsnprintf(t->s ? t->s + t->n : NULL, t->s ? t->cap - t->n : 0, fmt, ap);
        va_end(ap);
        if (k < 0) { t->bad = 1; return; }
        if (t->s && t->n + (size_t)k < t->cap) { t->n += (size_t)k; return; }
        size_t cap = t->cap ? t->cap : 4096;
        while (cap < t->n + (size_t)k + 1) cap *= 2;
        char *ns = realloc(t->s, cap);
        if (!ns) { t->bad = 1; return; }
        t->s = ns;
        t->cap = cap;
    }
}

static int converge_study(conv_args a);

/* The case file is read once: the study's runs all parse the same bytes (a file edited
 * meanwhile, or /dev/stdin, cannot give two cases). */
static int converge_main(const cli_command *cmd, int npos, char **pos, void *args)
{
    (void)cmd;
    (void)npos;
    conv_args a = *(const conv_args *)args;
    a.case_path = pos[0];
    bp_case_error ce;
    int rc = bp_case_read_text(a.case_path, &a.case_text, &a.case_len, &ce);
    if (rc) {
        fprintf(stderr, "bpsim converge: ");
        bp_case_error_print(&ce, stderr);
        return rc < 0 ? CLI_EXIT_NOMEM : CLI_EXIT_BADINPUT;
    }
    rc = converge_study(a);
    free(a.case_text);
    return rc;
}

/* The study's plan: ladders, methods, outputs and the references' settings. */
typedef struct {
    double rtols[MAX_LADDER], ref_rtol, ref_atol;
    int n_rtol, n_meth, n_sol, n_modes, n_out, linear;
    char methods[4][32], solvers[4][32], outs[MAX_OUTPUTS][32], first_solver[32];
    int modes_list[MAX_LADDER];
    const char *modes_key;
} conv_plan;

/* The n items of option opt (given as text) are each one of allowed (NULL-ended) and
 * none is repeated (a repeat would run the same ladder twice and fit its slope to
 * doubled points); otherwise says which item and what is allowed.  Returns 0 or -1. */
static int check_list(const char *opt, const char *text, char items[][32], int n,
                      const char *const *allowed)
{
    const char *note = strcmp(opt, "--methods") ? ""
                     : " (the exact closed form is the reference, not a ladder method)";
    char all[64] = "";
    for (int k = 0; allowed[k]; ++k)
        snprintf(all + strlen(all), sizeof all - strlen(all), "%s%s", k ? "," : "", allowed[k]);
    if (n < 1) {
        fprintf(stderr, "bpsim converge: %s '%s': expected a comma-separated list of %s, "
                "each once%s\n", opt, text, all, note);
        return -1;
    }
    for (int i = 0; i < n; ++i) {
        int known = 0;
        for (int k = 0; allowed[k]; ++k)
            known |= !strcmp(items[i], allowed[k]);
        const char *why = !known ? "is not one of" : NULL;
        for (int j = 0; j < i && !why; ++j)
            if (!strcmp(items[i], items[j]))
                why = "is repeated; each once, from";
        if (why) {
            fprintf(stderr, "bpsim converge: %s %s: '%s' %s %s%s\n", opt, text, items[i], why,
                    all, note);
            return -1;
        }
    }
    return 0;
}

/* Parse --rtol, --methods and --solvers into P; returns 0 or CLI_EXIT_BADINPUT. */
static int parse_ladders(const conv_args *a, conv_plan *P)
{
    P->n_rtol = parse_rtols(a->rtol_spec, P->rtols, MAX_LADDER);
    if (P->n_rtol < 1) {
        fprintf(stderr, "bpsim converge: --rtol %s: expected a:b:n (n rtols from a to b, "
                "geometric) or a list, every rtol in [1e-14, 1], at most %d\n", a->rtol_spec,
                MAX_LADDER);
        return CLI_EXIT_BADINPUT;
    }
    int n_meth = split_list(a->methods, P->methods, 4);
    int n_sol = split_list(a->solvers, P->solvers, 4);
    static const char *const meths[] = {"bdf", "adams", "erk", NULL};
    static const char *const sols[] = {"dense", "klu", "auto", NULL};
    if (check_list("--methods", a->methods, P->methods, n_meth, meths) ||
        check_list("--solvers", a->solvers, P->solvers, n_sol, sols))
        return CLI_EXIT_BADINPUT;
    P->n_meth = n_meth;
    P->n_sol = n_sol;
    return 0;
}

/* Parse --modes-key (default by model) and --modes into P; returns 0 or CLI_EXIT_BADINPUT. */
static int parse_modes(const conv_args *a, const bp_case *c, conv_plan *P)
{
    P->modes_key = a->modes_key ? a->modes_key
                 : c->type == BP_MODEL_CABLE ? "cable.modes"
                 : c->type == BP_MODEL_AXIAL ? "axial.modes" : "model.flex_modes";
    if (!is_modes_key(P->modes_key)) {
        fprintf(stderr, "bpsim converge: --modes-key %s: not a mode-count key (allowed: "
                "model.flex_modes, cable.modes, axial.modes)\n", P->modes_key);
        return CLI_EXIT_BADINPUT;
    }
    P->n_modes = 0;
    if (!a->modes) return 0;
    char modes_txt[MAX_LADDER][32];
    int n_modes = split_list(a->modes, modes_txt, MAX_LADDER);
    for (int i = 0; i < n_modes; ++i) {
        char *end;
        long v = strtol(modes_txt[i], &end, 10);
        if (*end || v < 1 || v > 5000) n_modes = -1;
        else P->modes_list[i] = (int)v;
    }
    if (n_modes < 2) {
        fprintf(stderr, "bpsim converge: --modes %s: expected a list of at least two mode "
                "counts, e.g. 2,4,8,16\n", a->modes);
        return CLI_EXIT_BADINPUT;
    }
    P->n_modes = n_modes;
    return 0;
}

/* Run the rtol ladder's reference into *ref (exact for the linear model, falling back to
 * BDF; clears P->linear on the fallback) and describe it in ref_text; returns 0 or the
 * exit status (the error printed). */
static int run_reference(const conv_args *a, const bp_case *c, conv_plan *P, conv_run *ref,
                         char *ref_text, size_t text_len)
{
    memset(ref, 0, sizeof *ref);
    if (P->linear) {
        snprintf(ref->method, sizeof ref->method, "exact");
        snprintf(ref->solver, sizeof ref->solver, "none");
        ref->rtol = c->rtol;
        ref->atol = NAN;
        do_run(a, ref, P->modes_key);
        snprintf(ref_text, text_len, "the exact closed form (solver.method = exact, "
                 "%d modes)", c->flex_modes);
        if (ref->rc == CLI_EXIT_SOLVER) {
            fprintf(stderr, "bpsim converge: no closed form for this case (%s); using BDF at "
                    "rtol %g instead\n", ref->err, P->ref_rtol);
            run_free(ref);
            P->linear = 0;
        }
    }
    if (!P->linear) {
        snprintf(ref->method, sizeof ref->method, "bdf");
        snprintf(ref->solver, sizeof ref->solver, "%s", P->first_solver);
        ref->rtol = P->ref_rtol;
        ref->atol = P->ref_atol;
        do_run(a, ref, P->modes_key);
        snprintf(ref_text, text_len, "BDF + %s at rtol = %g, atol = %g (the case's "
                 "modes), tighter than every ladder run", P->first_solver, P->ref_rtol,
                 P->ref_atol);
    }
    if (ref->rc) {
        fprintf(stderr, "bpsim converge: the reference run failed: %s\n", ref->err);
        run_free(ref);
        return ref->rc == CLI_EXIT_BADINPUT || ref->rc == CLI_EXIT_NOMEM ? ref->rc
                                                                         : CLI_EXIT_SOLVER;
    }
    return 0;
}

/* Choose the compared outputs (--outputs, or the preferred columns the reference has);
 * returns 0 or CLI_EXIT_BADINPUT (the error printed). */
static int pick_outputs(const conv_args *a, const bp_case *c, const conv_run *ref,
                        conv_plan *P)
{
    P->n_out = 0;
    if (a->outputs) {
        P->n_out = split_list(a->outputs, P->outs, MAX_OUTPUTS);
        for (int q = 0; q < P->n_out; ++q)
            if (bp_table_col(&ref->r.history, P->outs[q]) <= 0) {
                fprintf(stderr, "bpsim converge: --outputs: the %s model has no history column "
                        "%s (see README, Outputs)\n", bp_model_name(c->type), P->outs[q]);
                return CLI_EXIT_BADINPUT;
            }
    } else {
        static const char *const pref[] = {"wL_m", "phi_rad", "Q_N", "dTc_pivot_N", "Tb_tip_N"};
        for (size_t q = 0; q < sizeof pref / sizeof pref[0]; ++q)
            if (bp_table_col(&ref->r.history, pref[q]) > 0)
                snprintf(P->outs[P->n_out++], sizeof P->outs[0], "%s", pref[q]);
    }
    if (P->n_out < 1) {
        fprintf(stderr, "bpsim converge: give --outputs (history columns to compare)\n");
        return CLI_EXIT_BADINPUT;
    }
    return 0;
}

/* The table's heading: case, outputs, grid, reference and atol policy. */
static void print_heading(textbuf *T, const conv_args *a, const bp_case *c,
                          const conv_plan *P, const char *ref_text)
{
    tb_printf(T, "# bpsim converge %s: %s model, outputs", c->name, bp_model_name(c->type));
    for (int q = 0; q < P->n_out; ++q) tb_printf(T, " %s", P->outs[q]);
    tb_printf(T, "; errors on the output grid (dt = %g s, 0..%g s)\n", c->dt_s, c->t_end_s);
    tb_printf(T, "# rtol ladder reference: %s\n", ref_text);
    if (a->atol_scale > 0)
        tb_printf(T, "# atol = %g * rtol in every run\n", a->atol_scale);
    else
        tb_printf(T, "# atol = %g (the case's) in every ladder run: it bounds the error at "
                  "tight rtol (--atol-scale S sets atol = S rtol)\n", c->atol);
}

/* Run every method x solver x rtol against ref into R; returns 1 when out of memory. */
static int run_rtol_ladder(const conv_args *a, const conv_plan *P, const conv_run *ref,
                           conv_rows *R)
{
    int oom = 0;
    for (int mth = 0; mth < P->n_meth && !oom; ++mth) {
        /* only BDF has linear solvers to compare */
        int no_ls = !strcmp(P->methods[mth], "adams") || !strcmp(P->methods[mth], "erk");
        for (int s = 0; s < (no_ls ? 1 : P->n_sol) && !oom; ++s)
            for (int k = 0; k < P->n_rtol && !oom; ++k) {
                conv_run run;
                memset(&run, 0, sizeof run);
                snprintf(run.method, sizeof run.method, "%.31s", P->methods[mth]);
                snprintf(run.solver, sizeof run.solver, "%.31s", no_ls ? "none" : P->solvers[s]);
                run.rtol = P->rtols[k];
                run.atol = a->atol_scale > 0 ? fmax(1e-300, a->atol_scale * P->rtols[k]) : NAN;
                do_run(a, &run, P->modes_key);
                oom = add_rows(R, "rtol", &run, 0, ref, P->n_out, P->outs) != 0 ||
                      run.rc == CLI_EXIT_NOMEM;
                run_free(&run);
            }
    }
    return oom;
}

/* Run the modes ladder against the run with the most modes into R, its reference and a
 * failed reference noted in T; returns 1 when out of memory. */
static int run_modes_ladder(const conv_args *a, const bp_case *c, const conv_plan *P,
                            conv_rows *R, textbuf *T)
{
    char mref_text[512] = "";
    int mmax = P->modes_list[0];
    for (int i = 1; i < P->n_modes; ++i)
        mmax = P->modes_list[i] > mmax ? P->modes_list[i] : mmax;
    conv_run mref;
    memset(&mref, 0, sizeof mref);
    int use_exact = c->type == BP_MODEL_LINEAR && P->linear;
    snprintf(mref.method, sizeof mref.method, "%s", use_exact ? "exact" : "bdf");
    snprintf(mref.solver, sizeof mref.solver, "%s", use_exact ? "none" : P->first_solver);
    mref.rtol = use_exact ? c->rtol : P->ref_rtol;
    mref.atol = use_exact ? NAN : P->ref_atol;
    mref.modes = mmax;
    do_run(a, &mref, P->modes_key);
    if (use_exact)
        snprintf(mref_text, sizeof mref_text, "the exact closed form with %d modes (%s); "
                 "each count by the closed form", mmax, P->modes_key);
    else
        snprintf(mref_text, sizeof mref_text, "BDF + %s at rtol = %g with %d modes (%s); "
                 "each count with the same settings", P->first_solver, P->ref_rtol, mmax,
                 P->modes_key);
    tb_printf(T, "# modes ladder reference: %s\n", mref_text);
    int oom = mref.rc == CLI_EXIT_NOMEM;
    if (mref.rc) {
        tb_printf(T, "# modes ladder skipped: its reference failed: %s\n", mref.err);
    } else {
        for (int i = 0; i < P->n_modes && !oom; ++i) {
            conv_run run = mref;
            memset(&run.r, 0, sizeof run.r);
            run.have = 0;
            run.modes = P->modes_list[i];
            do_run(a, &run, P->modes_key);
            oom = add_rows(R, "modes", &run, P->modes_list[i], &mref, P->n_out, P->outs) != 0 ||
                  run.rc == CLI_EXIT_NOMEM;
            run_free(&run);
        }
    }
    run_free(&mref);
    return oom;
}

/* Append the rows of R to the table T. */
static void print_rows(textbuf *T, const conv_rows *R)
{
    tb_printf(T, "%-6s %-6s %-6s %9s %6s %-12s %12s %12s %11s %9s %9s %9s %7s  %s\n", "study",
              "method", "solver", "rtol", "modes", "output", "err_max_abs", "err_rms",
              "err_max_rel", "wall_s", "steps", "rhs", "jac", "status");
    for (int i = 0; i < R->n; ++i) {
        const conv_row *w = &R->rows[i];
        tb_printf(T, "%-6s %-6s %-6s %9.3g %6d %-12s %12.4g %12.4g %11.3g %9.4f %9ld %9ld %7ld  "
                  "%.120s\n", w->study, w->method, w->solver, w->rtol, w->modes, w->output,
                  w->err_max, w->err_rms, w->err_rel, w->wall_s, w->steps, w->rhs, w->jac,
                  w->status);
    }
}

/* Do rows a and b belong to the same series (study, method, solver, output)? */
static int same_series(const conv_row *a, const conv_row *b)
{
    return !strcmp(a->study, b->study) && !strcmp(a->method, b->method) &&
           !strcmp(a->solver, b->solver) && !strcmp(a->output, b->output);
}

/* Fit the observed slope of every series of R into S (CSV) and T (table). */
static void print_slopes(textbuf *S, textbuf *T, const conv_rows *R)
{
    tb_printf(S, "study,method,linear_solver,output,slope,points_fitted\n");
    tb_printf(T, "# observed slopes d log10(err_max_abs) / d log10(x):\n");
    for (int i = 0; i < R->n; ++i) {
        const conv_row *w = &R->rows[i];
        int first = 1;   /* first row of its series? */
        for (int j = 0; j < i && first; ++j)
            if (same_series(&R->rows[j], w)) first = 0;
        if (!first) continue;
        double x[MAX_LADDER], y[MAX_LADDER];
        int n = 0, fitted = 0;
        for (int j = i; j < R->n && n < MAX_LADDER; ++j) {
            const conv_row *u = &R->rows[j];
            if (!same_series(u, w)) continue;
            x[n] = !strcmp(u->study, "rtol") ? u->rtol : u->modes;
            y[n] = u->err_max;
            if (x[n] > 0 && y[n] > 0 && isfinite(y[n])) ++fitted;
            ++n;
        }
        double slope = bp_converge_slope(n, x, y);
        char sl[32];
        fmt_num(sl, sizeof sl, slope, 4);
        tb_printf(S, "%s,%s,%s,%s,%s,%d\n", w->study, w->method, w->solver, w->output, sl,
                  fitted);
        tb_printf(T, "#   %-5s %-6s %-6s %-12s vs %-5s: %7.3f  (%d %s)\n", w->study,
                  w->method, w->solver, w->output, !strcmp(w->study, "rtol") ? "rtol" : "modes",
                  slope, fitted, CLI_PL(fitted, "point"));
    }
}

/* Print the table, write the study into its directory, report and plot; returns 0 or the
 * exit status. */
static int finish_study(const conv_args *a, const bp_case *c, const conv_rows *R, int n_out,
                        const textbuf *T, const textbuf *S)
{
    char dflt[sizeof c->name + 16];
    snprintf(dflt, sizeof dflt, "out/%s-converge", c->name);
    const char *dir = a->out_dir ? a->out_dir : dflt;   /* any length: never truncated */
    int rc = 0;
    if (T->bad || S->bad) {
        rc = cli_nomem("converge");
    } else {
        fputs(T->s, stdout);
        fflush(stdout);
        rc = write_outputs(dir, R, S->s, T->s);
    }
    if (!rc) {
        int n_runs = R->n / (n_out ? n_out : 1);
        printf("bpsim: converge %s: %d %s -> %s/converge.csv", c->name, n_runs,
               CLI_PL(n_runs, "run"), dir);
        int plot = a->no_plot ? 1 : run_plot(dir);
        if (!plot)
            printf(", %s/work_precision.png", dir);
        else if (plot == -1)
            fprintf(stderr, "bpsim converge: the work-precision plot was not made (needs gnuplot:"
                    " make deps; then sh scripts/plot-converge.sh %s)\n", dir);
        printf("\n");
    }
    return rc;
}

/* The study: options, reference, ladders, table, slopes, outputs; returns the exit status. */
static int converge_study(conv_args a)
{
    bp_case c;
    bp_case_error ce;
    if (bp_case_load_text(a.case_path, a.case_text, a.case_len, a.n_set, a.set, 0, &c, &ce)) {
        fprintf(stderr, "bpsim converge: ");
        bp_case_error_print(&ce, stderr);
        return CLI_EXIT_BADINPUT;
    }
    conv_plan P;
    memset(&P, 0, sizeof P);
    int rc = parse_ladders(&a, &P);
    if (!rc) rc = parse_modes(&a, &c, &P);
    if (rc) return rc;
    P.linear = c.type == BP_MODEL_LINEAR;
    double rmin = P.rtols[0];
    for (int i = 1; i < P.n_rtol; ++i) rmin = fmin(rmin, P.rtols[i]);
    P.ref_rtol = fmax(1e-14, rmin / 100);
    P.ref_atol = a.atol_scale > 0 ? fmax(1e-300, a.atol_scale * P.ref_rtol) : c.atol / 100;
    snprintf(P.first_solver, sizeof P.first_solver, "%s", P.solvers[0]);

    conv_run ref;
    char ref_text[512];
    rc = run_reference(&a, &c, &P, &ref, ref_text, sizeof ref_text);
    if (rc) return rc;
    rc = pick_outputs(&a, &c, &ref, &P);
    if (rc) {
        run_free(&ref);
        return rc;
    }
    conv_rows R = {0};
    textbuf T = {0};
    print_heading(&T, &a, &c, &P, ref_text);
    int oom = run_rtol_ladder(&a, &P, &ref, &R);
    run_free(&ref);
    if (P.n_modes && !oom) oom = run_modes_ladder(&a, &c, &P, &R, &T);
    if (oom || T.bad) {
        free(R.rows);
        free(T.s);
        return cli_nomem("converge");
    }
    print_rows(&T, &R);
    textbuf S = {0};
    print_slopes(&S, &T, &R);
    rc = finish_study(&a, &c, &R, P.n_out, &T, &S);
    free(R.rows);
    free(T.s);
    free(S.s);
    return rc;
}

const cli_command cli_cmd_converge = {
    .name = "converge",
    .synopsis = "CASE [--rtol A:B:N] [--methods bdf,adams,erk] [--solvers dense,klu] [--modes LIST]",
    .summary = "tolerance/mode convergence: DIR/converge.csv, work_precision.png",
    .notes = "reference: the exact closed form for model.type = linear, otherwise BDF at\n"
             "rtol = smallest/100 (stated in the output).\n"
             "exit status: 0 written (failed runs are marked), 2 bad input, 3 the reference run\n"
             "failed, 4 an output not written (or only standard output failed: the message\n"
             "says which)\n",
    .opts = conv_opts,
    .min_pos = 1, .max_pos = 1, .pos_name = "a case file",
    .run = converge_main,
    .catch_signals = 1,
    .args_size = sizeof(conv_args),
    .init = conv_init,
};
