/* motion_bench.c - `make bench`, base motion (docs/base-motion.md §6): the shipped record
 * case (cases/record.ini: 40 s at 0.005 s, 8000 samples, the paper's structure, 10 modes)
 *   1. on the linear model's exact path (Nigam-Jennings, pwexact.c): bp_run wall time,
 *      target < 10 ms;
 *   2. on CVODE (BDF, rtol 1e-8, atol 1e-12) against the same run with the paper's damped
 *      sine (base.motion = sine, a_b 1 cm, 0.4 Hz, 0.3 1/s), target ratio < 2, with each
 *      error norm (solver.error_norm = component and response, docs/solvers.md), and the
 *      error each run achieves against the exact path (max |wL - exact| and |yp - exact|
 *      over max |wL|, max |yp|), so that a faster but less accurate run shows as such;
 * over t = 0..40 s with output every 0.01 s.  Best of K interleaved repetitions (model
 * built outside the timing, as in summary.json's wall_time_s).  Prints a Markdown section.
 *
 *   motion_bench [CASE_DIR] [--reps K] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/case.h"
#include "models/model.h"
#include "run/run.h"
#include "../support/tablediff.h"

static int load(const char *path, int sine, int exact, int response, bp_case *c)
{
    const char *set[10];
    int n = 0;
    set[n++] = "solver.t_end_s=40";
    if (response > 1)
        set[n++] = "solver.rtol=1e-9";
    set[n++] = exact ? "solver.method=exact" : "solver.method=bdf";
    set[n++] = response ? "solver.error_norm=response" : "solver.error_norm=component";
    if (sine) {
        set[n++] = "base.motion=sine";
        set[n++] = "base.amplitude_m=0.01";
        set[n++] = "base.frequency_hz=0.4";
        set[n++] = "base.decay_1_s=0.3";
    }
    bp_case_error e;
    if (bp_case_load(path, n, set, 0, c, &e)) {
        bp_case_error_print(&e, stderr);
        return -1;
    }
    return 0;
}

/* bp_run's wall time (s) and steps of one run; with ref, the wL and yp errors against it
 * (relative to their peaks); with keep, the history is moved there. */
static double timed(const bp_case *c, long *steps, const bp_run_result *ref, double *e_wl,
                    double *e_yp, bp_run_result *keep)
{
    bp_model *m = NULL;
    char err[1024];
    if (bp_model_create(c, &m, err, sizeof err)) {
        fprintf(stderr, "motion_bench: %s\n", err);
        return -1.0;
    }
    bp_run_result r;
    int rc = bp_run(c, m, &r, err, sizeof err);
    double w = rc ? -1.0 : r.wall_s;
    if (steps) *steps = r.stats.steps;
    if (rc) fprintf(stderr, "motion_bench: %s\n", err);
    if (!rc && ref) {
        *e_wl = bp_test_column_rel_diff(&r.history, &ref->history, "wL_m");
        *e_yp = bp_test_column_rel_diff(&r.history, &ref->history, "yp_m");
    }
    if (!rc && keep)
        *keep = r;
    else
        bp_run_result_free(&r);
    bp_model_free(m);
    return w;
}

/* One CVODE configuration: the case, its exact reference, and what was measured. */
typedef struct {
    bp_case c;
    const bp_run_result *ref;
    double best_s, e_wl, e_yp;
    long steps;
} bench_run;

static int measure(bench_run *b)
{
    double w = timed(&b->c, &b->steps, b->ref, &b->e_wl, &b->e_yp, NULL);
    if (w < 0)
        return -1;
    if (w < b->best_s) b->best_s = w;
    return 0;
}

static void print_row(const char *what, const bench_run *b)
{
    printf("| %s | %ld | %.1f ms | %.2f us | %.1e | %.1e |\n", what, b->steps, 1e3 * b->best_s,
           1e6 * b->best_s / (double)b->steps, b->e_wl, b->e_yp);
}

int main(int argc, char **argv)
{
    const char *dir = "cases";
    int reps = 5;
    for (int i = 1; i < argc; ++i) {
        if (!strcmp(argv[i], "--reps") && i + 1 < argc) reps = atoi(argv[++i]);
        else dir = argv[i];
    }
    char path[1024];
    snprintf(path, sizeof path, "%s/record.ini", dir);
    bp_case rx, sx;
    bp_run_result ref_r, ref_s;   /* the exact paths: the references of the errors */
    if (load(path, 0, 1, 0, &rx) || load(path, 1, 1, 0, &sx) ||
        timed(&sx, NULL, NULL, NULL, NULL, &ref_s) < 0)
        return 1;
    double best_x = 1e30;
    /* record, sine with component; record, sine with response; record with response at
     * rtol 1e-9 (about the sine's component error) */
    bench_run b[5];
    for (int k = 0; k < 5; ++k) {
        b[k].ref = k % 2 ? &ref_s : &ref_r;
        b[k].best_s = 1e30;
        if (load(path, k % 2, 0, k / 2, &b[k].c))
            return 1;
    }
    for (int k = 0; k < reps; ++k) {
        double x = timed(&rx, NULL, NULL, NULL, NULL, k == 0 ? &ref_r : NULL);
        if (x < 0)
            return 1;
        if (x < best_x) best_x = x;
        for (int j = 0; j < 5; ++j)
            if (measure(&b[j]))
                return 1;
    }
    printf("## Base motion: a 40 s record at 0.005 s (cases/record.ini)\n\n");
    printf("Best of %d interleaved runs, bp_run wall time (tests/bench/motion_bench.c). "
           "Errors: max |wL - exact| / max |wL| and the same for yp, against the exact "
           "path (Nigam-Jennings for the record, the closed form for the sine).\n\n", reps);
    printf("| run | wall time | target | met |\n|---|---|---|---|\n");
    printf("| record, linear exact path (Nigam-Jennings, 8000 samples, 10 modes) | %.2f ms | < 10 ms | %s |\n",
           1e3 * best_x, best_x < 0.010 ? "yes" : "no");
    for (int n = 0; n < 2; ++n) {
        const bench_run *r = &b[2 * n], *s = &b[2 * n + 1];
        double ratio = r->best_s / s->best_s;
        printf("| ratio record / sine on CVODE BDF rtol 1e-8, error_norm = %s (steps %.2f) | "
               "%.2f | < 2 | %s |\n", n ? "response" : "component",
               (double)r->steps / (double)s->steps, ratio, ratio < 2.0 ? "yes" : "no");
    }
    printf("| at about equal error: record (response, rtol 1e-9) / sine (component, rtol 1e-8) "
           "(steps %.2f) | %.2f | | |\n", (double)b[4].steps / (double)b[1].steps,
           b[4].best_s / b[1].best_s);
    printf("\n| CVODE BDF, atol 1e-12 (rtol 1e-8 unless said) | steps | wall time | per step | wL error | "
           "yp error |\n|---|---|---|---|---|---|\n");
    static const char *const name[5] = {"record, error_norm = component",
        "paper sine, error_norm = component", "record, error_norm = response",
        "paper sine, error_norm = response", "record, error_norm = response, rtol 1e-9"};
    for (int k = 0; k < 5; ++k)
        print_row(name[k], &b[k]);
    bp_run_result_free(&ref_r);
    bp_run_result_free(&ref_s);
    return 0;
}
