/* compare.c - `bpsim compare`: the same case as the linear, delayed (one run per delay)
 * and fully coupled models, one table of peaks and differences (paper Fig. 8 study).
 *
 * For each quantity (wL, phi, Q, dTc, T_b where a model has it) and each variant: the peak
 * |value| and its time, and the RMS and maximum difference from the reference variant on
 * the common output grid.  The reference is the coupled model when it is among the
 * variants (the physical reference: no delay, no small-angle approximation), otherwise
 * the first variant; the table says which.  CVODE statistics and the wall time are listed
 * per variant.  Every variant's history is kept in DIR/<variant>/, and
 * scripts/plot-compare.sh draws the overlays. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/case.h"
#include "models/model.h"
#include "run/run.h"
#include "io/table.h"
#include "cli/cli.h"

#define MAX_VARIANTS 16

typedef struct {
    char name[64];
    bp_model_type type;
    double delay_s;
    bp_run_result r;
    int ok;
    char err[512];
} variant;

static const struct { const char *col, *label, *unit; } quantities[] = {
    {"wL_m", "wL", "m"},          {"phi_rad", "phi", "rad"}, {"Q_N", "Q", "N"},
    {"dTc_pivot_N", "dTc", "N"},  {"Tb_tip_N", "T_b", "N"},  {"dQ_N", "dQ", "N"},
    {"dwL_m", "dwL", "m"}};
#define N_Q (sizeof quantities / sizeof quantities[0])

/* Split a comma-separated list into items (each shorter than 32 characters, none
 * empty); returns the count, or -1 (an empty list or item, a long item, more than max). */
static int split_items(const char *s, char items[][32], int max)
{
    int n = 0;
    const char *p = s;
    do {
        size_t l = strcspn(p, ",");
        if (!l || l >= 32 || n == max) return -1;
        memcpy(items[n], p, l);
        items[n++][l] = 0;
        p += l;
    } while (*p++ == ',');
    return n;
}

typedef struct {
    const char *models, *delays, *out_dir;
    int n_set;
    const char *set[BP_MAX_SET];
} compare_args;

static const cli_opt compare_opts[] = {
    CLI_STR("models", 0, compare_args, models, "LIST",
            "models to run, from linear,delayed,coupled (default all three)"),
    CLI_STR("delays", 0, compare_args, delays, "LIST",
            "delays of the delayed model, s (default the case's model.delay_s)"),
    CLI_OUTPUT(compare_args, out_dir, "output directory (default out/<case name>-compare)"),
    CLI_SET(compare_args, set, n_set),
    CLI_HELP_OPT,
    CLI_END
};

static void compare_init(void *args)
{
    ((compare_args *)args)->models = "linear,delayed,coupled";
}

/* The delays of --delays (each checked like model.delay_s, with its range), or the
 * case's; returns the count, or -1 with a message. */
static int parse_delays(const char *delays, const bp_case *base, double *d)
{
    if (!delays) {
        d[0] = base->delay_s;
        return 1;
    }
    char items[MAX_VARIANTS][32];
    int n = split_items(delays, items, MAX_VARIANTS);
    if (n < 1) {
        fprintf(stderr, "bpsim compare: --delays '%s': expected a comma-separated list of "
                "delays in s, e.g. 0,1e-3,1e-2 (at most %d, none empty)\n", delays,
                MAX_VARIANTS);
        return -1;
    }
    for (int i = 0; i < n; ++i) {
        bp_case c = *base;
        bp_case_error e;
        char set[64];
        snprintf(set, sizeof set, "model.delay_s=%s", items[i]);
        if (bp_case_set(&c, set, &e)) {
            fprintf(stderr, "bpsim compare: --delays %s: %s = %s: %s\n", delays, e.key,
                    e.value, e.message);
            return -1;
        }
        d[i] = c.delay_s;
    }
    return n;
}

/* One variant per model of --models, the delayed model once per delay; each variant
 * given once (its name is its output directory).  Returns 0, or -1 with a message. */
static int parse_variants(const compare_args *a, const bp_case *base, variant *v, int *nv,
                          int *ref)
{
    char models[8][32];
    double d[MAX_VARIANTS];
    int nm = split_items(a->models, models, 8), nd = parse_delays(a->delays, base, d);
    if (nm < 1) {
        fprintf(stderr, "bpsim compare: --models '%s': expected a comma-separated list of "
                "linear, delayed, coupled (none empty)\n", a->models);
        return -1;
    }
    if (nd < 1)
        return -1;
    for (int i = 0; i < nm; ++i) {
        bp_model_type t;
        if (!strcmp(models[i], "linear")) t = BP_MODEL_LINEAR;
        else if (!strcmp(models[i], "delayed")) t = BP_MODEL_DELAYED;
        else if (!strcmp(models[i], "coupled")) t = BP_MODEL_COUPLED;
        else {
            fprintf(stderr, "bpsim compare: --models: unknown model '%s' (allowed: linear, "
                    "delayed, coupled)\n", models[i]);
            return -1;
        }
        for (int k = 0; k < (t == BP_MODEL_DELAYED ? nd : 1); ++k) {
            if (*nv == MAX_VARIANTS) {
                fprintf(stderr, "bpsim compare: at most %d variants\n", MAX_VARIANTS);
                return -1;
            }
            variant *x = &v[*nv];
            x->type = t;
            x->delay_s = t == BP_MODEL_DELAYED ? d[k] : 0.0;
            if (t == BP_MODEL_DELAYED)
                snprintf(x->name, sizeof x->name, "delayed_Dt%gs", x->delay_s);
            else
                snprintf(x->name, sizeof x->name, "%.31s", models[i]);
            for (int j = 0; j < *nv; ++j)
                if (!strcmp(v[j].name, x->name)) {
                    fprintf(stderr, "bpsim compare: the variant %s is given twice (--models "
                            "%s%s%s): give each model and delay once\n", x->name, a->models,
                            a->delays ? " --delays " : "", a->delays ? a->delays : "");
                    return -1;
                }
            if (t == BP_MODEL_COUPLED && *ref < 0)
                *ref = *nv;
            ++*nv;
        }
    }
    if (a->delays && !strstr(a->models, "delayed")) {
        fprintf(stderr, "bpsim compare: --delays %s needs the delayed model in --models %s\n",
                a->delays, a->models);
        return -1;
    }
    return 0;
}

/* Run variant x of the case base and write its history into dir/<variant>/; returns 0
 * (x->ok, or x->err given and reported; *nomem set when out of memory) or CLI_EXIT_IO
 * (the error printed). */
static int run_variant(const bp_case *base, variant *x, const char *dir, int *nomem)
{
    bp_case c = *base;
    c.type = x->type;
    c.delay_s = x->delay_s;
    if (c.type == BP_MODEL_LINEAR && c.method == BP_METHOD_EXACT)
        c.method = BP_METHOD_BDF;
    bp_case_error e;
    if (bp_case_validate(&c, 0, &e)) {
        /* e.g. a case without [cable] for the delayed and coupled variants: the variant
         * is reported as failed, never silently left out */
        if (e.key[0])
            snprintf(x->err, sizeof x->err, "%.100s = %.60s: %.300s", e.key, e.value,
                     e.message);
        else
            snprintf(x->err, sizeof x->err, "%s", e.message);
        fprintf(stderr, "bpsim compare: %-20s %s\n", x->name, x->err);
        return 0;
    }
    bp_model *m = NULL;
    int rc = bp_model_create(&c, &m, x->err, sizeof x->err);
    if (!rc)
        rc = bp_run(&c, m, &x->r, x->err, sizeof x->err);
    if (!rc) {
        char werr[1024];
        if (bp_run_write_in(&c, m, &x->r, dir, x->name, werr, sizeof werr)) {
            fprintf(stderr, "bpsim compare: %s\n", werr);
            bp_model_free(m);
            return CLI_EXIT_IO;
        }
        x->ok = 1;
    } else if (rc < 0) {
        snprintf(x->err, sizeof x->err, "out of memory");
        *nomem = 1;
    }
    bp_model_free(m);
    fprintf(stderr, "bpsim compare: %-20s %s\n", x->name, x->ok ? "ok" : x->err);
    /* the run's caveats, each once as bpsim run prints them (also in the variant's
     * summary.json) */
    for (int i = 0; x->ok && i < x->r.n_warnings; ++i)
        fprintf(stderr, "bpsim compare: %s: warning: %s\n", x->name, x->r.warnings[i]);
    return 0;
}

/* The RMS and maximum of column ci of x minus column cr of ref, row by row. */
static void diff_vs_ref(const variant *x, int ci, const variant *ref, int cr, double *rms,
                        double *mx)
{
    double s2 = 0.0;
    *mx = 0.0;
    for (long k = 0; k < x->r.history.nrows; ++k) {
        double d = bp_table_at(&x->r.history, k, ci) - bp_table_at(&ref->r.history, k, cr);
        s2 += d * d;
        *mx = fmax(*mx, fabs(d));
    }
    *rms = sqrt(s2 / x->r.history.nrows);
}

/* Write the rows of variant x (one per quantity it has, or one "failed") into txt and the
 * stdout table. */
static void write_variant_rows(FILE *txt, const variant *x, const variant *ref)
{
    if (!x->ok) {
        fprintf(txt, "%s,%s,%g,,,,,,,%s,,,,,\"failed: %s\"\n", x->name,
                bp_model_name(x->type), x->delay_s, ref->name, x->err);
        return;
    }
    for (size_t q = 0; q < N_Q; ++q) {
        int ci = bp_table_col(&x->r.history, quantities[q].col);
        if (ci < 0)
            continue;
        double pk, tp;
        bp_run_peak(&x->r.history, ci, &pk, &tp);
        double rms = NAN, mx = NAN;
        int cr = ref->ok ? bp_table_col(&ref->r.history, quantities[q].col) : -1;
        if (cr >= 0 && ref->r.history.nrows == x->r.history.nrows)
            diff_vs_ref(x, ci, ref, cr, &rms, &mx);
        const bp_solver_stats *st = &x->r.stats;
        fprintf(txt, "%s,%s,%g,%s,%s,%.10g,%.10g,%.10g,%.10g,%s,%ld,%ld,%ld,%.6f,ok\n",
                x->name, bp_model_name(x->type), x->delay_s, quantities[q].label,
                quantities[q].unit, pk, tp, rms, mx, ref->name, st->steps, st->rhs_evals,
                st->jac_evals, x->r.wall_s);
        printf("%-18s %-5s %12.5g %9.3f %12.4g %12.4g %9ld %8.3f\n", x->name,
               quantities[q].label, pk, tp, rms, mx, st->steps, x->r.wall_s);
    }
}

/* Write dir/compare.csv and the stdout table of the nv variants against v[ref], then the
 * summary line; returns 0 or CLI_EXIT_IO (the error printed). */
static int write_compare(const bp_case *base, const variant *v, int nv, int ref,
                         const char *dir, int failures)
{
    FILE *txt = NULL;
    bp_outset o;
    char err[1024];
    if (bp_outset_open(&o, dir, NULL, err, sizeof err) ||
        !(txt = bp_outset_file(&o, "compare.csv", err, sizeof err))) {
        bp_outset_abort(&o);
        fprintf(stderr, "bpsim compare: %s\n", err);
        return CLI_EXIT_IO;
    }
    fprintf(txt, "variant,model,delay_s,quantity,unit,peak_abs,t_peak_s,rms_diff_vs_ref,"
            "max_diff_vs_ref,reference,steps,rhs_evals,jac_evals,wall_s,status\n");
    printf("# bpsim compare %s: reference = %s (differences on the common %g s grid)\n",
           base->name, v[ref].name, base->dt_s);
    printf("%-18s %-5s %12s %9s %12s %12s %9s %8s\n", "variant", "qty", "peak", "t_peak_s",
           "rms_diff", "max_diff", "steps", "wall_s");
    for (int i = 0; i < nv; ++i)
        write_variant_rows(txt, &v[i], &v[ref]);
    if (bp_outset_commit(&o, err, sizeof err)) {   /* closes txt, reports its errors */
        fprintf(stderr, "bpsim compare: cannot write %s/compare.csv: %s\n", dir, err);
        return CLI_EXIT_IO;
    }
    cli_note_written(dir);
    if (failures)
        printf("bpsim compare: %d %s, %d failed (see above) -> %s/compare.csv\n", nv,
               CLI_PL(nv, "variant"), failures, dir);
    else
        printf("bpsim compare: %d %s -> %s/compare.csv\n", nv, CLI_PL(nv, "variant"), dir);
    return 0;
}

/* Run every variant of the case, then write the table; returns the exit status. */
static int compare_main(const cli_command *cmd, int npos, char **pos, void *args)
{
    (void)npos;
    const compare_args *a = args;
    const char *out_dir = a->out_dir;
    bp_case base;
    if (cli_load_case(cmd->name, pos[0], a->n_set, a->set, 0, &base))
        return CLI_EXIT_BADINPUT;
    variant *v = calloc(MAX_VARIANTS, sizeof *v);
    if (!v)
        return cli_nomem("compare");
    int nv = 0, ref = -1, nomem = 0;
    if (parse_variants(a, &base, v, &nv, &ref)) {
        free(v);
        return CLI_EXIT_BADINPUT;
    }
    if (ref < 0)
        ref = 0;
    char dflt[sizeof base.name + 16];
    snprintf(dflt, sizeof dflt, "out/%s-compare", base.name);
    const char *dir = out_dir ? out_dir : dflt;   /* any length: never truncated */
    int failures = 0, rc = 0;
    for (int i = 0; i < nv && !rc; ++i) {
        rc = run_variant(&base, &v[i], dir, &nomem);
        failures += !rc && !v[i].ok;
    }
    if (!rc)
        rc = write_compare(&base, v, nv, ref, dir, failures);
    for (int i = 0; i < nv; ++i)
        bp_run_result_free(&v[i].r);
    free(v);
    return rc ? rc : nomem ? CLI_EXIT_NOMEM : failures ? CLI_EXIT_SOLVER : CLI_EXIT_OK;
}

const cli_command cli_cmd_compare = {
    .name = "compare",
    .synopsis = "CASE [--models linear,delayed,coupled] [--delays 0,1e-3,1e-2] [-o DIR]",
    .summary = "the same case as each model: peaks, times, differences from the coupled\n"
               "model, CVODE statistics; DIR/compare.csv and DIR/<variant>/ histories",
    .notes = "exit status: 0 every variant ran, 2 bad input, 3 a variant failed (compare.csv\n"
             "marks it), 4 an output not written (or only standard output failed: the\n"
             "message says which)\n",
    .opts = compare_opts,
    .min_pos = 1, .max_pos = 1, .pos_name = "a case file",
    .run = compare_main,
    .catch_signals = 1,
    .args_size = sizeof(compare_args),
    .init = compare_init,
};
