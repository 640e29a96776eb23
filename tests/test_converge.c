/* test_converge.c - `bpsim converge` (the executable beside build/tests/) on the linear paper case (5 s,
 * 10 modes, atol = 1e-4 rtol) and on the cable model.
 *
 * 1. The error falls as rtol falls: along every method/solver series max |wL - wL_exact|
 *    never grows by more than a factor 2 from one rtol to the next (adaptive step
 *    selection is not strictly monotone), and it falls at least 1e4-fold over the 8
 *    decades 1e-3 .. 1e-11; the fitted slope d log err / d log rtol is in [0.5, 1.3].
 * 2. The reported error is the true error: the rtol = 1e-7 BDF+dense point is re-run here
 *    with bp_run, the closed form is evaluated here on the output grid from the model's
 *    exact_state/output (not through bp_run), and max-abs and RMS errors computed here
 *    equal converge.csv's to 1e-8 relative (the CSV keeps 10 digits).  The same for the
 *    2-mode point of the modes ladder against the 8-mode closed form.
 * 3. The modes ladder: the truncation error falls strictly from 1 to 2 to 4 modes, and the
 *    reference (8 modes) has error 0.
 * 4. A model without closed form (cable) states its reference: BDF at rtol/100.
 * 5. scripts/plot-converge.sh renders the work-precision PNG (when gnuplot is there).
 * 6. --methods bdf,adams,erk: all three on the diagram; the ERK line has the slope of its
 *    order against the work, err ~ steps^-8, on the linear case against the closed form. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/case.h"
#include "batch/converge.h"
#include "models/model.h"
#include "run/blasthreads.h"
#include "run/run.h"
#include "support/check.h"

typedef struct {
    char study[8], method[16], solver[16], output[32];
    double rtol, err_max, err_rms, steps;
    int modes;
} row;

static int read_rows(const char *path, row *rows, int max)
{
    FILE *fp = fopen(path, "r");
    if (!fp) return -1;
    char line[2048];
    int n = 0;
    if (!fgets(line, sizeof line, fp)) { fclose(fp); return -1; }
    while (n < max && fgets(line, sizeof line, fp)) {
        char *f[14];
        int k = 0;
        for (char *s = line, *tok; k < 14 && (tok = strsep(&s, ","));) f[k++] = tok;
        if (k < 14) continue;
        row *r = &rows[n++];
        snprintf(r->study, sizeof r->study, "%s", f[0]);
        snprintf(r->method, sizeof r->method, "%s", f[1]);
        snprintf(r->solver, sizeof r->solver, "%s", f[2]);
        r->rtol = strtod(f[3], NULL);
        r->modes = atoi(f[4]);
        snprintf(r->output, sizeof r->output, "%s", f[5]);
        r->err_max = strtod(f[6], NULL);
        r->err_rms = strtod(f[7], NULL);
        r->steps = strtod(f[10], NULL);
    }
    fclose(fp);
    return n;
}

static const row *find(const row *rows, int n, const char *study, const char *method,
                       const char *solver, double rtol, int modes, const char *output)
{
    for (int i = 0; i < n; ++i)
        if (!strcmp(rows[i].study, study) && !strcmp(rows[i].method, method) &&
            !strcmp(rows[i].solver, solver) && !strcmp(rows[i].output, output) &&
            (rtol <= 0 || fabs(rows[i].rtol - rtol) <= 1e-6 * rtol) &&
            (modes < 0 || rows[i].modes == modes))
            return &rows[i];
    return NULL;
}

/* wL (history column 2) on the output grid from the closed form, evaluated here. */
static double *exact_wL(const bp_case *c, long *n)
{
    bp_model *m = NULL;
    char err[512];
    if (bp_model_create(c, &m, err, sizeof err) || !m->exact_state) return NULL;
    *n = (long)floor(c->t_end_s / c->dt_s + 1e-9) + 1;
    double *w = malloc((size_t)*n * sizeof(double));
    double *y = malloc((size_t)m->layout.n * sizeof(double));
    double *out = malloc((size_t)m->ncols * sizeof(double));
    for (long i = 0; w && y && out && i < *n; ++i) {
        double t = i * c->dt_s;
        m->exact_state(m, t, y);
        m->output(m, t, y, out);
        w[i] = out[2];
    }
    free(y);
    free(out);
    bp_model_free(m);
    return w;
}

/* max-abs and RMS of wL(run) - ref on the grid */
static int run_error(const bp_case *c, const double *ref, long n, double *mx, double *rms)
{
    bp_model *m = NULL;
    char err[512];
    bp_run_result r;
    if (bp_model_create(c, &m, err, sizeof err)) return -1;
    int rc = bp_run(c, m, &r, err, sizeof err);
    if (!rc && r.history.nrows == n) {
        double s = 0.0;
        *mx = 0.0;
        for (long i = 0; i < n; ++i) {
            double d = bp_table_at(&r.history, i, 2) - ref[i];
            *mx = fmax(*mx, fabs(d));
            s += d * d;
        }
        *rms = sqrt(s / (double)n);
    } else {
        rc = -1;
    }
    bp_run_result_free(&r);
    bp_model_free(m);
    return rc;
}

/* `bpsim converge ARGV...` run as the executable: BUILD/bpsim beside BUILD/tests/ (this
 * test's directory).  Returns its exit status, or -1. */
static int bpsim_converge(int argc, char **argv)
{
    char exe[1024];
    ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0) return -1;
    exe[len] = 0;
    for (int k = 0; k < 2; ++k) {
        char *slash = strrchr(exe, '/');
        if (!slash) return -1;
        *slash = 0;
    }
    if (strlen(exe) + 8 > sizeof exe) return -1;
    strcat(exe, "/bpsim");
    char **av = calloc((size_t)argc + 3, sizeof *av);
    if (!av) return -1;
    av[0] = exe;
    av[1] = "converge";
    for (int i = 0; i < argc; ++i) av[i + 2] = argv[i];
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        execv(exe, av);
        _exit(127);
    }
    free(av);
    int status;
    if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status)) return -1;
    return WEXITSTATUS(status);
}

static int load(const char *path, int n, const char *const *set, bp_case *c)
{
    bp_case_error e;
    if (bp_case_load(path, n, set, 0, c, &e)) {
        bp_case_error_print(&e, stdout);
        return -1;
    }
    return 0;
}

int main(void)
{
    bp_check_begin("test_converge");
    /* The runs re-done here must round as the CLI's did: bpsim runs with one BLAS
     * thread (cli/blas_threads.c), and OpenBLAS's threaded kernels sum in another order,
     * which moves a CVODE error of 1e-8 by 0.5 % (the check below is to 1e-8). */
    bp_blas_single_thread();
    char dir[] = "/tmp/bpsim-test-converge-XXXXXX";
    if (!mkdtemp(dir)) return 1;
    char case_path[256], out[256], out2[256], csv[300], txt[300];
    snprintf(case_path, sizeof case_path, "%s/paper5.ini", dir);
    FILE *fp = fopen(case_path, "w");
    fprintf(fp, "[beam]\nEI_Nm2 = 57.4\nlength_m = 5\nmass_per_length_kg_m = 0.7\n"
                "[pendulum]\nmass_kg = 0.07\nlength_m = 5\n"
                "[base]\namplitude_m = 0.01\nfrequency_hz = 0.4\ndecay_1_s = 0.3\n"
                "[model]\nflex_modes = 10\n[solver]\nt_end_s = 5\n[output]\ndt_s = 0.01\n");
    fclose(fp);
    snprintf(out, sizeof out, "%s/conv", dir);
    char *argv[] = {case_path, "--rtol", "1e-3,1e-5,1e-7,1e-9,1e-11", "--atol-scale", "1e-4",
                    "--methods", "bdf,adams", "--solvers", "dense,klu", "--modes", "1,2,4,8",
                    "--outputs", "wL_m,phi_rad", "-o", out, "--no-plot"};
    int rc = bpsim_converge((int)(sizeof argv / sizeof argv[0]), argv);
    CHECK("bpsim converge on the linear case exits 0", rc == 0);
    snprintf(csv, sizeof csv, "%s/converge.csv", out);
    row rows[256];
    int n = read_rows(csv, rows, 256);
    CHECK("converge.csv: (3 rtol series x 5 + 4 mode counts) x 2 outputs = 38 rows", n == 38);

    /* 1. monotone (within a factor 2) and a large overall fall */
    static const double rt[5] = {1e-3, 1e-5, 1e-7, 1e-9, 1e-11};
    const char *series[3][2] = {{"bdf", "dense"}, {"bdf", "klu"}, {"adams", "none"}};
    for (int s = 0; s < 3; ++s) {
        double e[5];
        int have = 1;
        for (int k = 0; k < 5; ++k) {
            const row *r = find(rows, n, "rtol", series[s][0], series[s][1], rt[k], -1, "wL_m");
            e[k] = r ? r->err_max : NAN;
            have &= r != NULL && e[k] > 0;
        }
        char what[160];
        double worst = 0.0;
        for (int k = 0; k + 1 < 5; ++k) worst = fmax(worst, e[k + 1] / e[k]);
        snprintf(what, sizeof what, "%s+%s: err(rtol_k+1)/err(rtol_k) <= 2 (worst %.3g)",
                 series[s][0], series[s][1], worst);
        CHECK(what, have && worst <= 2.0);
        snprintf(what, sizeof what, "%s+%s: error falls >= 1e4x over 1e-3..1e-11 (%.3g -> %.3g)",
                 series[s][0], series[s][1], e[0], e[4]);
        CHECK(what, have && e[4] <= 1e-4 * e[0]);
        double x[5], slope;
        for (int k = 0; k < 5; ++k) x[k] = rt[k];
        slope = bp_converge_slope(5, x, e);
        snprintf(what, sizeof what, "%s+%s: slope d log err / d log rtol = %.3f in [0.5, 1.3]",
                 series[s][0], series[s][1], slope);
        CHECK(what, slope >= 0.5 && slope <= 1.3);
    }

    /* 2. the reported error is the true error */
    const char *set_ex[] = {"solver.method=exact"};
    bp_case c_ex, c_run, c_ex8, c_m2;
    long ng = 0, ng8 = 0;
    double *ref = NULL, *ref8 = NULL;
    if (!load(case_path, 1, set_ex, &c_ex)) ref = exact_wL(&c_ex, &ng);
    char atol[64];
    snprintf(atol, sizeof atol, "solver.atol=%.17g", 1e-4 * 1e-7);
    const char *set_run[] = {"solver.method=bdf", "solver.linear_solver=dense", "solver.rtol=1e-7",
                             atol};
    double mx = NAN, rms = NAN;
    int ok = ref && !load(case_path, 4, set_run, &c_run) && !run_error(&c_run, ref, ng, &mx, &rms);
    const row *r = find(rows, n, "rtol", "bdf", "dense", 1e-7, -1, "wL_m");
    CHECK("re-run of bdf+dense rtol 1e-7 and the closed form, here", ok && r);
    if (ok && r) {
        CHECK_REL("reported err_max_abs = max |wL - wL_exact| computed here", r->err_max, mx, 1e-8);
        CHECK_REL("reported err_rms = RMS(wL - wL_exact) computed here", r->err_rms, rms, 1e-8);
    }
    const char *set_ex8[] = {"solver.method=exact", "model.flex_modes=8"};
    const char *set_m2[] = {"solver.method=exact", "model.flex_modes=2"};
    if (!load(case_path, 2, set_ex8, &c_ex8)) ref8 = exact_wL(&c_ex8, &ng8);
    double *w2 = NULL;
    long ng2 = 0;
    if (!load(case_path, 2, set_m2, &c_m2)) w2 = exact_wL(&c_m2, &ng2);
    r = find(rows, n, "modes", "exact", "none", 0, 2, "wL_m");
    ok = ref8 && w2 && ng2 == ng8 && r;
    if (ok) {
        double m2 = 0.0, s2 = 0.0;
        for (long i = 0; i < ng8; ++i) {
            double d = w2[i] - ref8[i];
            m2 = fmax(m2, fabs(d));
            s2 += d * d;
        }
        CHECK_REL("modes ladder: 2-mode err_max_abs = max |wL(2) - wL(8)| computed here",
                  r->err_max, m2, 1e-8);
        CHECK_REL("modes ladder: 2-mode err_rms computed here", r->err_rms, sqrt(s2 / ng8), 1e-8);
    } else {
        CHECK("modes ladder rows and the closed forms for 2 and 8 modes", 0);
    }
    free(ref);
    free(ref8);
    free(w2);

    /* 3. the modes ladder */
    const row *m1 = find(rows, n, "modes", "exact", "none", 0, 1, "wL_m");
    const row *m2r = find(rows, n, "modes", "exact", "none", 0, 2, "wL_m");
    const row *m4 = find(rows, n, "modes", "exact", "none", 0, 4, "wL_m");
    const row *m8 = find(rows, n, "modes", "exact", "none", 0, 8, "wL_m");
    ok = m1 && m2r && m4 && m8;
    char what[200];
    snprintf(what, sizeof what, "truncation error falls: 1 mode %.3g > 2 modes %.3g > 4 modes %.3g",
             ok ? m1->err_max : NAN, ok ? m2r->err_max : NAN, ok ? m4->err_max : NAN);
    CHECK(what, ok && m1->err_max > m2r->err_max && m2r->err_max > m4->err_max && m4->err_max > 0);
    CHECK("the reference (8 modes) has error 0", ok && m8->err_max == 0.0);
    snprintf(txt, sizeof txt, "%s/converge.txt", out);
    fp = fopen(txt, "r");
    char buf[65536] = "";
    size_t got = fp ? fread(buf, 1, sizeof buf - 1, fp) : 0;
    buf[got] = 0;
    if (fp) fclose(fp);
    CHECK("converge.txt states the reference: the exact closed form",
          strstr(buf, "rtol ladder reference: the exact closed form") != NULL);

    /* 4. no closed form: the reference is stated */
    snprintf(out2, sizeof out2, "%s/conv-cable", dir);
    char *argv2[] = {"cases/cable-fig7.ini", "--set", "solver.t_end_s=0.5", "--rtol", "1e-4,1e-6",
                     "--methods", "bdf", "--solvers", "klu", "-o", out2, "--no-plot"};
    rc = bpsim_converge((int)(sizeof argv2 / sizeof argv2[0]), argv2);
    snprintf(txt, sizeof txt, "%s/converge.txt", out2);
    fp = fopen(txt, "r");
    got = fp ? fread(buf, 1, sizeof buf - 1, fp) : 0;
    buf[got] = 0;
    if (fp) fclose(fp);
    CHECK("cable model: exit 0, reference stated as BDF + klu at rtol = 1e-08",
          rc == 0 && strstr(buf, "rtol ladder reference: BDF + klu at rtol = 1e-08") != NULL);
    snprintf(csv, sizeof csv, "%s/converge.csv", out2);
    n = read_rows(csv, rows, 256);
    const row *c4 = find(rows, n, "rtol", "bdf", "klu", 1e-4, -1, "dTc_pivot_N");
    const row *c6 = find(rows, n, "rtol", "bdf", "klu", 1e-6, -1, "dTc_pivot_N");
    CHECK("cable model: dTc error against the tight run falls from rtol 1e-4 to 1e-6",
          c4 && c6 && c6->err_max < c4->err_max && c6->err_max > 0);

    /* 6. all three methods on the work-precision diagram; the ERK line (order 8) has the
     * slope of its order against the work, err ~ steps^-8, on the linear case against its
     * exact closed form: 10 modes over 5 s (650-2000 steps, past the pre-asymptotic range
     * of a few dozen steps the 3-mode case took) and outputs every 0.5 s (so that landing
     * on them does not set the steps); rtol 1e-5 .. 1e-9, the points whose error is above
     * 1e-13 m (the closed form's digits end near 1e-14 m; at rtol 1e-10 the top mode's
     * stability, not the tolerance, sets the steps) */
    snprintf(out2, sizeof out2, "%s/conv-erk", dir);
    char *argv3[] = {case_path, "--set", "output.dt_s=0.5",
                     "--rtol", "1e-5:1e-9:5", "--atol-scale", "1e-6",
                     "--methods", "bdf,adams,erk", "--solvers", "klu", "--outputs", "wL_m",
                     "-o", out2, "--no-plot"};
    rc = bpsim_converge((int)(sizeof argv3 / sizeof argv3[0]), argv3);
    snprintf(csv, sizeof csv, "%s/converge.csv", out2);
    n = read_rows(csv, rows, 256);
    CHECK("converge --methods bdf,adams,erk: exit 0, 3 series x 5 rtols", rc == 0 && n == 15);
    double lx[6], ly[6], bdf_steps = 0.0, erk_steps = 0.0;
    int np = 0;
    for (int i = 0; i < n; ++i) {
        const row *w = &rows[i];
        if (fabs(w->rtol - 1e-9) > 1e-17)
            continue;
        if (!strcmp(w->method, "erk"))
            erk_steps = w->steps;
        else if (!strcmp(w->method, "bdf"))
            bdf_steps = w->steps;
    }
    for (int i = 0; i < n && np < 6; ++i) {
        const row *w = &rows[i];
        if (strcmp(w->method, "erk") || !(w->err_max > 1e-13) || !(w->steps > 0))
            continue;
        lx[np] = w->steps;
        ly[np] = w->err_max;
        printf("     erk rtol %.0e: %.0f steps, max |wL err| %.3e m\n", w->rtol, w->steps,
               w->err_max);
        ++np;
    }
    double slope = np >= 4 ? bp_converge_slope(np, lx, ly) : NAN;
    snprintf(what, sizeof what, "erk: slope d log err / d log steps = %.2f: order 8 (in [-9, "
             "-6.8]; order 6 would give ~-6), %d points", slope, np);
    CHECK(what, np >= 4 && slope >= -9.0 && slope <= -6.8);
    snprintf(what, sizeof what, "rtol 1e-9: erk takes fewer steps than bdf (%.0f vs %.0f)",
             erk_steps, bdf_steps);
    CHECK(what, erk_steps > 0 && bdf_steps > erk_steps);

    /* 5. the work-precision plot */
    if (system("command -v gnuplot >/dev/null 2>&1") == 0) {
        char cmd[600], png[300];
        snprintf(cmd, sizeof cmd, "sh scripts/plot-converge.sh %s >/dev/null 2>&1", out);
        snprintf(png, sizeof png, "%s/work_precision.png", out);
        rc = system(cmd);
        FILE *pf = fopen(png, "rb");
        long size = 0;
        if (pf) { fseek(pf, 0, SEEK_END); size = ftell(pf); fclose(pf); }
        CHECK("scripts/plot-converge.sh writes work_precision.png", rc == 0 && size > 10000);
    } else {
        printf("  SKIP work-precision plot: gnuplot not found (make deps)\n");
    }
    char rm[300];
    snprintf(rm, sizeof rm, "rm -rf %s", dir);
    if (system(rm)) {}
    return bp_check_end();
}
