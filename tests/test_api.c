/* test_api.c - the public interface (bpsim.h):
 *
 *   - a run through the interface is bit-for-bit the run of the library's own path
 *     (bp_case_load + bp_model_create + bp_run) with the same overrides, and a case given
 *     as text runs exactly like the same text read from its file;
 *   - threads: six different cases (every model) run at once on six threads give results
 *     identical, bit for bit, to the same cases run one after the other;
 *   - errors carry the command line's message: a bad key in the text names the file,
 *     line, key and value; a bad override names --set; an unreadable file, a case that
 *     fails validation only at run time, misuse (NULL, column out of range);
 *   - peaks equal the maximum of |column| found here; statistics and the written files;
 *   - the modes: every tabulated w_tilde is a root of the frequency function (paper
 *     Eq. 2) and they ascend; the shapes' last row is the mass amplitude of the modes;
 *   - units from the column names; the version string names its libraries. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "bpsim/bpsim.h"
#include "io/case.h"
#include "modes/flexmodes.h"
#include "models/model.h"
#include "run/run.h"
#include "support/check.h"

static bpsim_case *load(const char *path, const char *const *set, int n_set)
{
    bpsim_case *c = NULL;
    bpsim_error e;
    if (bpsim_case_load(path, &c, &e)) {
        fprintf(stderr, "load %s: %s\n", path, e.message);
        return NULL;
    }
    for (int i = 0; i < n_set; ++i)
        if (bpsim_case_set(c, set[i], &e)) {
            fprintf(stderr, "set %s: %s\n", set[i], e.message);
            bpsim_case_free(c);
            return NULL;
        }
    return c;
}

static int same_table(const bpsim_table *a, const bp_table *b)
{
    if (bpsim_table_ncols(a) != b->ncols || bpsim_table_nrows(a) != b->nrows)
        return 0;
    for (int j = 0; j < b->ncols; ++j)
        if (strcmp(bpsim_table_name(a, j), b->names[j]))
            return 0;
    return !memcmp(bpsim_table_data(a), b->data,
                   (size_t)b->nrows * (size_t)b->ncols * sizeof(double));
}

static int same_tables(const bpsim_table *a, const bpsim_table *b)
{
    long n = bpsim_table_nrows(a) * bpsim_table_ncols(a);
    return bpsim_table_ncols(a) == bpsim_table_ncols(b) &&
           bpsim_table_nrows(a) == bpsim_table_nrows(b) &&
           (!n || !memcmp(bpsim_table_data(a), bpsim_table_data(b), (size_t)n * sizeof(double)));
}

static void test_facade(void)
{
    const char *set[] = {"solver.t_end_s=3", "beam.kappa_o=1.5", "output.snapshots_s=0.5,2,3"};
    bpsim_case *c = load("cases/paper.ini", set, 3);
    bpsim_result *r = NULL;
    bpsim_error e;
    CHECK("paper case loads", c != NULL);
    CHECK("paper case runs", c && bpsim_run(c, &r, &e) == BPSIM_OK);
    bp_case lc;
    bp_case_error ce;
    bp_model *m = NULL;
    bp_run_result lr;
    char err[1024];
    int ok = !bp_case_load("cases/paper.ini", 3, set, 0, &lc, &ce) &&
             !bp_model_create(&lc, &m, err, sizeof err) && !bp_run(&lc, m, &lr, err, sizeof err);
    CHECK("library path runs", ok);
    CHECK("history identical to the library's", r && ok && same_table(bpsim_result_history(r),
                                                                     &lr.history));
    CHECK("snapshots identical to the library's",
          r && ok && same_table(bpsim_result_snapshots(r), &lr.snapshots));
    CHECK("model name", r && !strcmp(bpsim_result_model(r), "linear"));
    CHECK("no warnings (every snapshot within the run)",
          r && bpsim_result_warnings(r) == 0 && !bpsim_result_warning(r, 0));
    {   /* a shortened run: the snapshots after t_end are dropped, and the result says so */
        const char *sh[] = {"solver.t_end_s=1", "beam.kappa_o=1.5", "output.snapshots_s=0.5,2,3"};
        bpsim_case *cs = load("cases/paper.ini", sh, 3);
        bpsim_result *rs = NULL;
        int ran = cs && bpsim_run(cs, &rs, &e) == BPSIM_OK;
        const char *w = ran ? bpsim_result_warning(rs, 0) : NULL;
        CHECK("shortened run: one warning naming the dropped snapshot times",
              ran && bpsim_result_warnings(rs) == 1 && w &&
                  strstr(w, "2 times after solver.t_end_s = 1 s dropped (2, 3 s)") &&
                  !bpsim_result_warning(rs, 1) && !bpsim_result_warning(rs, -1) &&
                  bpsim_table_ncols(bpsim_result_snapshots(rs)) == 2);
        bpsim_result_free(rs);
        bpsim_case_free(cs);
    }
    bpsim_stats st;
    CHECK("stats", r && !bpsim_result_stats(r, &st) && st.steps == lr.stats.steps &&
                       st.states == m->layout.n && !strcmp(st.method, "bdf"));
    /* peaks: the maximum of |column| found here */
    const bpsim_table *h = r ? bpsim_result_history(r) : NULL;
    int col = bpsim_table_find(h, "wL_m");
    long n = bpsim_table_nrows(h);
    double *v = malloc((size_t)(n ? n : 1) * sizeof(double)), vmax = 0, tmax = 0, pk, tk;
    CHECK("column wL_m", col > 0 && !bpsim_table_column(h, col, v));
    int ct = bpsim_table_find(h, "t_s");
    double *t = malloc((size_t)(n ? n : 1) * sizeof(double));
    bpsim_table_column(h, ct, t);
    for (long i = 0; i < n; ++i)
        if (fabs(v[i]) > vmax) { vmax = fabs(v[i]); tmax = t[i]; }
    CHECK("peak of wL_m", !bpsim_result_peak(r, col, &pk, &tk) && pk == vmax && tk == tmax &&
                          vmax > 0);
    CHECK("column out of range refused", bpsim_table_column(h, 99, v) == BPSIM_ERR_USAGE &&
                                         bpsim_result_peak(r, -1, &pk, &tk) == BPSIM_ERR_USAGE);
    free(v);
    free(t);
    /* outputs written as bpsim run writes them */
    char dir[] = "/tmp/bpsim-test-api-XXXXXX";
    struct stat sb;
    CHECK("result written", mkdtemp(dir) && !bpsim_result_write(r, dir, &e));
    char path[600];
    snprintf(path, sizeof path, "%s/history.csv", dir);
    CHECK("history.csv exists", !stat(path, &sb) && sb.st_size > 1000);
    remove(path);
    snprintf(path, sizeof path, "%s/snapshots.csv", dir);
    remove(path);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    CHECK("summary.json exists", !stat(path, &sb));
    remove(path);
    rmdir(dir);
    if (ok) {
        bp_run_result_free(&lr);
    }
    bp_model_free(m);
    bpsim_result_free(r);
    bpsim_case_free(c);
}

/* The same text from a string and from its file: identical runs. */
static void test_string(void)
{
    FILE *fp = fopen("cases/lone-beam.ini", "r");
    char *text = calloc(1, 65536);
    size_t n = fp ? fread(text, 1, 65535, fp) : 0;
    if (fp) fclose(fp);
    bpsim_case *a = NULL, *b = load("cases/lone-beam.ini", NULL, 0);
    bpsim_error e;
    CHECK("case from a string", n > 0 && !bpsim_case_from_string(text, "lone.ini", &a, &e));
    CHECK("string case named", a && !strcmp(bpsim_case_name(a), "lone"));
    bpsim_result *ra = NULL, *rb = NULL;
    const char *shorter = "solver.t_end_s=2";
    CHECK("overrides", a && b && !bpsim_case_set(a, shorter, &e) && !bpsim_case_set(b, shorter, &e));
    CHECK("both run", a && b && !bpsim_run(a, &ra, &e) && !bpsim_run(b, &rb, &e));
    CHECK("string run = file run", ra && rb && same_tables(bpsim_result_history(ra),
                                                           bpsim_result_history(rb)));
    bpsim_result_free(ra);
    bpsim_result_free(rb);
    bpsim_case_free(a);
    bpsim_case_free(b);
    free(text);
}

typedef struct {
    const char *path, *set[4];
    bpsim_case *c;
    bpsim_result *serial, *parallel;
    bpsim_status s;
} job;

static void *run_job(void *arg)
{
    job *j = arg;
    j->s = bpsim_run(j->c, &j->parallel, NULL);
    return NULL;
}

static void test_threads(void)
{
    job jobs[] = {
        {.path = "cases/paper.ini", .set = {"solver.t_end_s=4", "output.snapshots_s=0.5,2", NULL}},
        {.path = "cases/lone-beam.ini", .set = {"solver.t_end_s=4", "solver.linear_solver=klu", NULL}},
        {.path = "cases/cable-fig7.ini", .set = {"solver.t_end_s=1", NULL}},
        {.path = "cases/axial-fig9.ini", .set = {"solver.t_end_s=0.5", NULL}},
        {.path = "cases/coupled-fig8.ini", .set = {"solver.t_end_s=1.5", "output.snapshots_s=1", NULL}},
        {.path = "cases/coupling-fig8.ini", .set = {"solver.t_end_s=1.5", "solver.method=adams", NULL}},
    };
    enum { NJ = sizeof jobs / sizeof jobs[0] };
    int ok = 1;
    for (int i = 0; i < NJ; ++i) {
        int ns = 0;
        while (jobs[i].set[ns]) ++ns;
        jobs[i].c = load(jobs[i].path, jobs[i].set, ns);
        ok = ok && jobs[i].c && !bpsim_run(jobs[i].c, &jobs[i].serial, NULL);
    }
    CHECK("six cases run serially", ok);
    pthread_t th[NJ];
    for (int i = 0; i < NJ && ok; ++i)
        ok = !pthread_create(&th[i], NULL, run_job, &jobs[i]);
    CHECK("six threads started", ok);
    for (int i = 0; i < NJ && ok; ++i)
        pthread_join(th[i], NULL);
    static const char *const models[NJ] = {"linear", "linear", "cable", "axial", "coupled",
                                           "delayed"};
    for (int i = 0; i < NJ && ok; ++i) {
        char what[160];
        snprintf(what, sizeof what, "%s on a thread = serial (%ld rows, %s model)",
                 jobs[i].path, bpsim_table_nrows(bpsim_result_history(jobs[i].serial)),
                 models[i]);
        CHECK(what, jobs[i].s == BPSIM_OK &&
                    !strcmp(bpsim_result_model(jobs[i].parallel), models[i]) &&
                    same_tables(bpsim_result_history(jobs[i].serial),
                                bpsim_result_history(jobs[i].parallel)) &&
                    same_tables(bpsim_result_snapshots(jobs[i].serial),
                                bpsim_result_snapshots(jobs[i].parallel)));
    }
    for (int i = 0; i < NJ; ++i) {
        bpsim_result_free(jobs[i].serial);
        bpsim_result_free(jobs[i].parallel);
        bpsim_case_free(jobs[i].c);
    }
}

static void test_errors(void)
{
    bpsim_case *c = NULL;
    bpsim_error e;
    const char *bad = "[beam]\nEI_Nm2 = 57.4\nbogus_key = 1\n";
    CHECK("bad key refused", bpsim_case_from_string(bad, "study.ini", &c, &e) == BPSIM_ERR_INPUT &&
                             e.status == BPSIM_ERR_INPUT && !c);
    CHECK("message names file, line, key, value",
          strstr(e.message, "study.ini:3: beam.bogus_key = 1: unknown key") == e.message);
    const char *range = "[beam]\nlength_m = -2\n";
    CHECK("value out of range refused",
          bpsim_case_from_string(range, "r.ini", &c, &e) == BPSIM_ERR_INPUT &&
          strstr(e.message, "r.ini:2: beam.length_m = -2: ") == e.message);
    CHECK("unreadable file", bpsim_case_load("cases/no-such.ini", &c, &e) == BPSIM_ERR_INPUT &&
                             strstr(e.message, "cases/no-such.ini: cannot read the case file"));
    c = load("cases/paper.ini", NULL, 0);
    CHECK("bad override refused", c && bpsim_case_set(c, "beam.nope=3", &e) == BPSIM_ERR_INPUT &&
                                  strstr(e.message, "--set: beam.nope = 3: unknown key"));
    CHECK("malformed override refused", c && bpsim_case_set(c, "nodot", &e) == BPSIM_ERR_INPUT);
    bpsim_result *r = NULL;
    CHECK("a refused override is not kept",
          c && !bpsim_case_set(c, "solver.t_end_s=0.5", &e) &&
          !bpsim_case_set(c, "output.snapshots_s=0.25", &e) && !bpsim_run(c, &r, &e));
    bpsim_result_free(r);
    r = NULL;
    /* valid syntax, incomplete case: found by the run, as bpsim run finds it */
    bpsim_case *m = NULL;
    CHECK("modes-only case loads", !bpsim_case_load("cases/modes-fig2.ini", &m, &e));
    CHECK("but does not run", m && bpsim_run(m, &r, &e) == BPSIM_ERR_INPUT && !r &&
                              strstr(e.message, "modes-fig2.ini") &&
                              strstr(e.message, "only accepted by `bpsim modes`"));
    CHECK("NULL refused", bpsim_run(NULL, &r, &e) == BPSIM_ERR_USAGE &&
                          bpsim_case_load(NULL, &c, NULL) == BPSIM_ERR_USAGE);
    CHECK("status names", !strcmp(bpsim_status_name(BPSIM_ERR_SOLVER), "ERR_SOLVER"));
    /* a solver failure: too few steps allowed */
    CHECK("solver failure", c && !bpsim_case_set(c, "solver.max_steps=10", &e) &&
                            bpsim_run(c, &r, &e) == BPSIM_ERR_SOLVER && !r &&
                            strstr(e.message, "cases/paper.ini: ") == e.message);
    bpsim_case_free(c);
    bpsim_case_free(m);
}

static void test_modes(void)
{
    bpsim_case *c = load("cases/modes-fig2.ini", NULL, 0);
    bpsim_table *t = NULL, *sh = NULL;
    bpsim_error e;
    CHECK("modes", c && !bpsim_modes(c, BPSIM_MODES_FLEX, 6, &t, &e));
    /* modes.csv's eight columns, then Njj_kg, Nbj_kg: Njj, Nbj under names with the unit */
    CHECK("six modes, ten columns", bpsim_table_nrows(t) == 6 && bpsim_table_ncols(t) == 10);
    int jn = bpsim_table_find(t, "Nbj_kg");
    CHECK("Nbj_kg is in kg, as Nbj", jn == 9 && !strcmp(bpsim_table_unit(t, jn), "kg") &&
                                     !strcmp(bpsim_table_unit(t, 7), "kg"));
    int jw = bpsim_table_find(t, "w_tilde");
    double w[6], g_max = 0;
    bpsim_table_column(t, jw, w);
    int asc = 1;
    for (int j = 0; j < 6; ++j) {
        g_max = fmax(g_max, fabs(bp_flex_freq_fn(w[j], 1.98, 50)));
        if (j && !(w[j] > w[j - 1])) asc = 0;
    }
    CHECK_ABS("frequency function at the tabulated roots", g_max, 0, 1e-9);
    CHECK("roots ascend", asc);
    CHECK("unit of omega", !strcmp(bpsim_table_unit(t, 1), "rad/s") &&
                           !strcmp(bpsim_table_unit(t, 6), "kg"));
    CHECK("shapes", !bpsim_modes(c, BPSIM_MODES_SHAPES, 3, &sh, &e) &&
                    bpsim_table_ncols(sh) == 4);
    /* the last row is the mass: yp amplitude Y_j = 10^log10_yp_over_wmx in magnitude */
    long last = bpsim_table_nrows(sh) - 1;
    int jy = bpsim_table_find(t, "log10_yp_over_wmx");
    double y[6];
    bpsim_table_column(t, jy, y);
    CHECK_REL("last shape row is the mass amplitude",
              fabs(bpsim_table_data(sh)[last * 4 + 1]), pow(10, y[0]), 1e-12);
    CHECK("cable modes need the cable", bpsim_modes(c, BPSIM_MODES_CABLE, 0, &t, &e) ==
                                            BPSIM_ERR_INPUT && strstr(e.message, "cable.EA_N"));
    bpsim_table_free(t);
    bpsim_table_free(sh);
    bpsim_case_free(c);
    c = load("cases/cable-fig7.ini", NULL, 0);
    CHECK("cable modes", c && !bpsim_modes(c, BPSIM_MODES_CABLE, 4, &t, &e) &&
                         bpsim_table_nrows(t) == 4 && !strcmp(bpsim_table_unit(t, 4), "s^2"));
    bpsim_table_free(t);
    bpsim_case_free(c);
}

static void test_units_version(void)
{
    bpsim_case *c = load("cases/cable-fig7.ini", (const char *const[]){"solver.t_end_s=0.1"}, 1);
    bpsim_result *r = NULL;
    CHECK("cable run", c && !bpsim_run(c, &r, NULL));
    const bpsim_table *h = bpsim_result_history(r);
    int a = bpsim_table_find(h, "uc_tip_acc_m_s2"), f = bpsim_table_find(h, "Fc_N");
    CHECK("unit m/s^2", a > 0 && !strcmp(bpsim_table_unit(h, a), "m/s^2"));
    CHECK("unit N", f > 0 && !strcmp(bpsim_table_unit(h, f), "N"));
    CHECK("unit s", !strcmp(bpsim_table_unit(h, 0), "s"));
    bpsim_result_free(r);
    bpsim_case_free(c);
    char v[512];
    CHECK("version info", !bpsim_version_info(v, sizeof v) && strstr(v, "bpsim " BPSIM_VERSION) &&
                          strstr(v, "SUNDIALS 6.") && strstr(v, "KLU 1.") &&
                          strstr(v, "OpenBLAS 0."));
    printf("  %s\n", v);
    CHECK("version info too long for the buffer", bpsim_version_info(v, 8) == BPSIM_ERR_USAGE);
    CHECK("version", !strcmp(bpsim_version(), BPSIM_VERSION));
}

int main(void)
{
    bp_check_begin("public interface (bpsim.h)");
    test_facade();
    test_string();
    test_threads();
    test_errors();
    test_modes();
    test_units_version();
    return bp_check_end();
}
