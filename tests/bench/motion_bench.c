/* motion_bench.c - `make bench`, base motion (docs/base-motion.md §6): the shipped record
 * case (cases/record.ini: 40 s at 0.005 s, 8000 samples, the paper's structure, 10 modes)
 *   1. on the linear model's exact path (Nigam-Jennings, pwexact.c): bp_run wall time,
 *      target < 10 ms;
 *   2. on CVODE (BDF, rtol 1e-8, the case's settings) against the same run with the
 *      paper's damped sine (base.motion = sine, a_b 1 cm, 0.4 Hz, 0.3 1/s), target ratio
 *      < 2;
 * over t = 0..40 s with output every 0.01 s.  Best of K interleaved repetitions (model
 * built outside the timing, as in summary.json's wall_time_s).  Prints a Markdown section.
 *
 *   motion_bench [CASE_DIR] [--reps K] */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/case.h"
#include "models/model.h"
#include "run/run.h"

static int load(const char *path, int sine, int exact, bp_case *c)
{
    const char *set[8];
    int n = 0;
    set[n++] = "solver.t_end_s=40";
    set[n++] = exact ? "solver.method=exact" : "solver.method=bdf";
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

/* bp_run's wall time (s) and steps of one run. */
static double timed(const bp_case *c, long *steps)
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
    bp_run_result_free(&r);
    bp_model_free(m);
    return w;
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
    bp_case rx, rb, sb;
    if (load(path, 0, 1, &rx) || load(path, 0, 0, &rb) || load(path, 1, 0, &sb))
        return 1;
    double best_x = 1e30, best_r = 1e30, best_s = 1e30;
    long steps_r = 0, steps_s = 0;
    for (int k = 0; k < reps; ++k) {
        double x = timed(&rx, NULL), r = timed(&rb, &steps_r), s = timed(&sb, &steps_s);
        if (x < 0 || r < 0 || s < 0)
            return 1;
        if (x < best_x) best_x = x;
        if (r < best_r) best_r = r;
        if (s < best_s) best_s = s;
    }
    printf("## Base motion: a 40 s record at 0.005 s (cases/record.ini)\n\n");
    printf("Best of %d interleaved runs, bp_run wall time (tests/bench/motion_bench.c).\n\n", reps);
    printf("| run | wall time | target | met |\n|---|---|---|---|\n");
    printf("| record, linear exact path (Nigam-Jennings, 8000 samples, 10 modes) | %.2f ms | < 10 ms | %s |\n",
           1e3 * best_x, best_x < 0.010 ? "yes" : "no");
    printf("| record, CVODE BDF rtol 1e-8 (%ld steps, %.2f us/step) | %.1f ms | | |\n", steps_r,
           1e6 * best_r / (double)steps_r, 1e3 * best_r);
    printf("| paper sine, same structure and settings (%ld steps, %.2f us/step) | %.1f ms | | |\n",
           steps_s, 1e6 * best_s / (double)steps_s, 1e3 * best_s);
    printf("| ratio record / sine on CVODE | %.2f | < 2 | %s |\n", best_r / best_s,
           best_r / best_s < 2.0 ? "yes" : "no");
    printf("| of which steps (record / sine) | %.2f | | |\n", (double)steps_r / (double)steps_s);
    printf("| and cost per step (record / sine) | %.2f | | |\n",
           (best_r / (double)steps_r) / (best_s / (double)steps_s));
    return 0;
}
