/* test_modecache.c - what a sweep worker reuses between points (docs/batch.md
 * throughput) changes no result:
 *
 * 1. The mode cache (modecache.h): the same parameters give the same set (a hit, one more
 *    reference), parameters one ulp apart, another mode count or -0.0 for 0.0 miss; LRU
 *    eviction drops only the cache's reference (a model's set stays valid); cached sets
 *    are bit-for-bit the uncached ones.
 * 2. Models built with the cache (linear, cable, axial) run to bit-identical histories.
 * 3. Solver reuse (bp_run_reuse): a chain of runs through one slot - BDF dense and KLU,
 *    Adams, a breakpoint, max_step set then cleared, other tolerances, another size in
 *    between - gives, run by run, the history (bitwise) and the statistics of a fresh
 *    solver; the slot reports its reuses.
 * 4. bp_sweep_run_point with the worker cache on and off (BPSIM_SWEEP_REUSE=0): a sweep
 *    over keys that do not change the modes (base.amplitude_m, solver.rtol) gives the
 *    same rows except wall_time_s and reports cache hits; a kappa_o sweep (every point
 *    its own modes) gives the same rows and never hits. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/case.h"
#include "modes/modecache.h"
#include "models/model.h"
#include "run/run.h"
#include "ode/solver.h"
#include "batch/sweep.h"
#include "support/check.h"

static int load(const char *path, int n_set, const char *const *set, bp_case *c)
{
    bp_case_error e;
    if (bp_case_load(path, n_set, set, 0, c, &e)) {
        bp_case_error_print(&e, stdout);
        return -1;
    }
    return 0;
}

static int same_table(const bp_table *a, const bp_table *b)
{
    return a->ncols == b->ncols && a->nrows == b->nrows &&
           !memcmp(a->data, b->data, (size_t)a->nrows * (size_t)a->ncols * sizeof(double));
}

static int same_stats(const bp_solver_stats *a, const bp_solver_stats *b)
{
    return a->steps == b->steps && a->rhs_evals == b->rhs_evals &&
           a->jac_evals == b->jac_evals && a->lin_setups == b->lin_setups &&
           a->nonlin_iters == b->nonlin_iters && a->nonlin_conv_fails == b->nonlin_conv_fails &&
           a->err_test_fails == b->err_test_fails && a->reinits == b->reinits &&
           !memcmp(&a->last_step_s, &b->last_step_s, sizeof(double)) &&
           !strcmp(a->linear_solver ? a->linear_solver : "", b->linear_solver ? b->linear_solver : "");
}

static int same_flex(const bp_flexmodes *a, const bp_flexmodes *b)
{
    size_t sz = (size_t)a->n * sizeof(double);
    return a->n == b->n && !memcmp(a->omega_rad_s, b->omega_rad_s, sz) &&
           !memcmp(a->Njj_kg, b->Njj_kg, sz) && !memcmp(a->Nbj_kg, b->Nbj_kg, sz) &&
           !memcmp(a->Y_m, b->Y_m, sz) && !memcmp(a->scale, b->scale, sz) &&
           !memcmp(a->sigma, b->sigma, sz);
}

/* 1 */
static void test_cache_api(void)
{
    bp_modecache *mc = bp_modecache_new(2);
    bp_flex_params p = {.EI_Nm2 = 57.4, .length_m = 5, .mass_per_length_kg_m = 0.7,
                        .mass_kg = 0.07, .cable_length_m = 5, .g_m_s2 = 9.81, .pendulum = 1};
    bp_flexmodes *a = NULL, *b = NULL, *c = NULL, *d = NULL, *ref = NULL;
    CHECK("first get computes", bp_modecache_flex(mc, &p, 6, &a) == 0 && a);
    CHECK("same parameters: the same set", bp_modecache_flex(mc, &p, 6, &b) == 0 && b == a);
    CHECK("references: cache + 2 models", a && a->refs == 3);
    bp_flexmodes_create(&p, 6, &ref);
    CHECK("the cached set is bit-for-bit the computed one", ref && a && same_flex(a, ref));
    bp_flex_params q = p;
    q.EI_Nm2 = nextafter(p.EI_Nm2, INFINITY);
    CHECK("EI one ulp higher: another set", bp_modecache_flex(mc, &q, 6, &c) == 0 && c && c != a);
    bp_flexmodes *e = NULL;
    CHECK("another mode count: another set", bp_modecache_flex(mc, &p, 5, &e) == 0 && e && e != a);
    bp_modecache_stats st;
    bp_modecache_get_stats(mc, &st);
    CHECK("stats: 1 hit, 3 misses, 1 eviction (capacity 2)",
          st.hits == 1 && st.misses == 3 && st.evictions == 1 && st.entries == 2);
    /* a was the least recently used: evicted, but the two models still hold it */
    CHECK("evicted set still referenced by its models", a->refs == 2 && a->n == 6 &&
          !memcmp(a->omega_rad_s, ref->omega_rad_s, 6 * sizeof(double)));
    bp_flexmodes_free(b);
    bp_flexmodes_free(a);       /* the last reference: freed (ASan / valgrind check it) */
    CHECK("after eviction the same parameters compute again",
          bp_modecache_flex(mc, &p, 6, &d) == 0 && d && same_flex(d, ref));
    bp_modecache_get_stats(mc, &st);
    CHECK("stats: 1 hit, 4 misses", st.hits == 1 && st.misses == 4);
    /* the sign of zero is part of the key: a lone cantilever with mass 0.0 / -0.0 */
    bp_flex_params z = p;
    z.pendulum = 0;
    z.mass_kg = 0.0;
    bp_flexmodes *z1 = NULL, *z2 = NULL;
    bp_modecache_flex(mc, &z, 3, &z1);
    z.mass_kg = -0.0;
    bp_modecache_flex(mc, &z, 3, &z2);
    CHECK("0.0 and -0.0 are different keys", z1 && z2 && z1 != z2);
    bp_flexmodes_free(z1);
    bp_flexmodes_free(z2);
    /* the beam's own weight and the coupled model's tip weight are part of the key */
    bp_flex_params gh = p, gt = p;
    gh.gravity = BP_GRAVITY_HANGING;
    gt.gravity = BP_GRAVITY_HANGING;
    gt.pendulum = 0;
    gt.tip_weight = 1;
    bp_flexmodes *g0 = NULL, *g1 = NULL, *g2 = NULL, *g3 = NULL, *gref = NULL;
    bp_modecache_flex(mc, &p, 3, &g0);
    bp_modecache_flex(mc, &gh, 3, &g1);
    bp_flexmodes_create(&gh, 3, &gref);
    CHECK("gravity = hanging: another set, bit-for-bit the computed one",
          g0 && g1 && g0 != g1 && gref && same_flex(g1, gref) &&
          g1->omega_rad_s[0] != g0->omega_rad_s[0]);
    gt.pendulum = 0;
    bp_modecache_flex(mc, &gt, 3, &g2);
    gt.tip_weight = 0;
    bp_modecache_flex(mc, &gt, 3, &g3);
    CHECK("the tip weight: another set", g2 && g3 && g2 != g3 &&
          g2->omega_rad_s[0] != g3->omega_rad_s[0]);
    bp_flexmodes_free(g0);
    bp_flexmodes_free(g1);
    bp_flexmodes_free(g2);
    bp_flexmodes_free(g3);
    bp_flexmodes_free(gref);
    bp_flexmodes *bad = NULL;
    bp_flex_params pb = p;
    pb.EI_Nm2 = -1;
    CHECK("invalid parameters: refused, not cached",
          bp_modecache_flex(mc, &pb, 6, &bad) != 0 && !bad);
    bp_modecache_get_stats(mc, &st);
    CHECK("stats: 1 failure", st.failures == 1);
    bp_modecache_free(mc);      /* c, d, e outlive the cache */
    CHECK("sets outlive the cache", c->n == 6 && d->n == 6 && e->n == 5);
    bp_flexmodes_free(c);
    bp_flexmodes_free(d);
    bp_flexmodes_free(e);
    bp_flexmodes_free(ref);

    /* nondimensional sets: the key of bp_flexmodes_create_nd's parameters */
    mc = bp_modecache_new(0);
    bp_flexmodes *n1 = NULL, *n2 = NULL, *n3 = NULL;
    bp_modecache_flex_nd(mc, 1.98, 50, 3, &n1);
    bp_modecache_flex_nd(mc, 1.98, 50, 3, &n2);
    bp_flexmodes_create_nd(1.98, 50, 3, &n3);
    CHECK("nondimensional: hit, equal to bp_flexmodes_create_nd", n1 && n1 == n2 && n3 &&
          same_flex(n1, n3));
    bp_flexmodes_free(n1);
    bp_flexmodes_free(n2);
    bp_flexmodes_free(n3);

    /* cable and axial sets */
    bp_cable_params cp = {.EA_N = 44.5, .density_kg_m3 = 1100, .area_m2 = 7.0686e-6,
                          .length_m = 5, .mass_kg = 0.07};
    bp_cablemodes *c1 = NULL, *c2 = NULL, *c3 = NULL;
    bp_modecache_cable(mc, &cp, 10, &c1);
    bp_modecache_cable(mc, &cp, 10, &c2);
    cp.paper_projection = 1;
    bp_modecache_cable(mc, &cp, 10, &c3);
    CHECK("cable: hit; the projection flag is part of the key", c1 && c1 == c2 && c3 && c3 != c1);
    bp_axial_params ap = {.bar_E_Pa = 2e11, .bar_density_kg_m3 = 7850,
                          .bar_mass_per_length_kg_m = 0.7, .bar_length_m = 5,
                          .cable_EA_N = 44.5, .cable_density_kg_m3 = 1100,
                          .cable_area_m2 = 7.0686e-6, .cable_length_m = 5, .mass_kg = 0.07};
    bp_axialmodes *x1 = NULL, *x2 = NULL;
    bp_modecache_axial(mc, &ap, 4, &x1);
    bp_modecache_axial(mc, &ap, 4, &x2);
    CHECK("axial: hit", x1 && x1 == x2);
    bp_modecache_free(mc);
    bp_cablemodes_free(c1);
    bp_cablemodes_free(c2);
    bp_cablemodes_free(c3);
    bp_axialmodes_free(x1);
    bp_axialmodes_free(x2);
}

/* 2 */
static void test_cached_models(void)
{
    static const struct { const char *path; const char *set[3]; int n_set; } cases[] = {
        {"cases/stiffness-sweep.ini", {"solver.t_end_s=2", "solver.method=exact"}, 2},
        {"cases/stiffness-sweep.ini", {"solver.t_end_s=2", "solver.method=bdf"}, 2},
        {"cases/cable-fig7.ini", {"solver.t_end_s=0.2", "cable.modes=6"}, 2},
        {"cases/axial-fig9.ini", {"solver.t_end_s=0.05", "axial.modes=3"}, 2},
    };
    bp_modecache *mc = bp_modecache_new(0);
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        bp_case c;
        if (load(cases[i].path, cases[i].n_set, cases[i].set, &c)) {
            CHECK("case loads", 0);
            continue;
        }
        char what[160], err[1024];
        bp_run_result r[3];
        int ok = 1;
        for (int k = 0; k < 3; ++k) {    /* uncached, cached (miss), cached (hit) */
            bp_model *m = NULL;
            bp_model_ctx ctx = {.c = &c, .cache = k ? mc : NULL, .err = err,
                                .errlen = sizeof err};
            ok &= bp_model_build(&ctx, &m) == 0;
            ok &= m && bp_run(&c, m, &r[k], err, sizeof err) == 0;
            bp_model_free(m);
        }
        snprintf(what, sizeof what, "%s %s: cached models run bit-identical", cases[i].path,
                 cases[i].set[1]);
        CHECK(what, ok && same_table(&r[0].history, &r[1].history) &&
                        same_table(&r[0].history, &r[2].history));
        for (int k = 0; k < 3; ++k)
            bp_run_result_free(&r[k]);
    }
    bp_modecache_stats st;
    bp_modecache_get_stats(mc, &st);
    CHECK("each model's second build hit the cache", st.hits >= 3);
    bp_modecache_free(mc);
}

/* 3 */
static void test_solver_reuse(void)
{
    static const struct { const char *path; const char *set[4]; int n_set; } chain[] = {
        {"cases/stiffness-sweep.ini", {"solver.method=bdf", "solver.t_end_s=3"}, 2},                 /* KLU */
        {"cases/stiffness-sweep.ini", {"solver.method=bdf", "solver.t_end_s=3", "beam.kappa_o=3"}, 3},
        {"cases/stiffness-sweep.ini", {"solver.method=bdf", "solver.t_end_s=3", "solver.rtol=1e-6",
                             "base.duration_s=1.3"}, 4},                                   /* a break */
        {"cases/stiffness-sweep.ini", {"solver.method=bdf", "solver.t_end_s=2", "solver.max_step_s=0.01"}, 3},
        {"cases/stiffness-sweep.ini", {"solver.method=bdf", "solver.t_end_s=2"}, 2},   /* max_step cleared */
        {"cases/stiffness-sweep.ini", {"solver.method=bdf", "solver.t_end_s=2", "model.flex_modes=3"}, 3}, /* dense */
        {"cases/stiffness-sweep.ini", {"solver.method=bdf", "solver.t_end_s=2", "model.flex_modes=3",
                             "beam.kappa_o=4"}, 4},
        {"cases/stiffness-sweep.ini", {"solver.method=adams", "solver.t_end_s=2"}, 2},
        {"cases/stiffness-sweep.ini", {"solver.method=adams", "solver.t_end_s=2", "base.amplitude_m=0.03"}, 3},
        {"cases/stiffness-sweep.ini", {"solver.method=bdf", "solver.t_end_s=2", "solver.linear_solver=dense"}, 3},
        {"cases/stiffness-sweep.ini", {"solver.method=bdf", "solver.t_end_s=2", "solver.linear_solver=dense",
                             "solver.atol=1e-10"}, 4},
        {"cases/cable-fig7.ini", {"solver.t_end_s=0.2", "cable.modes=10"}, 2}, /* 20 states, KLU */
        {"cases/stiffness-sweep.ini", {"solver.method=bdf", "solver.t_end_s=2"}, 2},
    };
    bp_solver_slot slot = {0};
    int all_hist = 1, all_stats = 1;
    for (size_t i = 0; i < sizeof chain / sizeof chain[0]; ++i) {
        bp_case c;
        if (load(chain[i].path, chain[i].n_set, chain[i].set, &c)) {
            CHECK("case loads", 0);
            continue;
        }
        char err[1024];
        bp_model *m = NULL, *m2 = NULL;     /* a model per run: at_break changes it */
        bp_run_result fresh, reused;
        int ok = bp_model_create(&c, &m, err, sizeof err) == 0 &&
                 bp_model_create(&c, &m2, err, sizeof err) == 0;
        ok = ok && bp_run(&c, m, &fresh, err, sizeof err) == 0;
        ok = ok && bp_run_reuse(&c, m2, &slot, &reused, err, sizeof err) == 0;
        bp_model_free(m);
        bp_model_free(m2);
        if (!ok) {
            printf("run %zu failed: %s\n", i, err);
            all_hist = all_stats = 0;
            continue;
        }
        int h = same_table(&fresh.history, &reused.history);
        int s = same_stats(&fresh.stats, &reused.stats);
        if (!h || !s)
            printf("  chain run %zu (%s %s %s): history %s, stats %s (steps %ld / %ld, jac %ld / %ld)\n",
                   i, chain[i].path, chain[i].set[0], chain[i].n_set > 2 ? chain[i].set[2] : "",
                   h ? "same" : "DIFFERENT", s ? "same" : "DIFFERENT", fresh.stats.steps,
                   reused.stats.steps, fresh.stats.jac_evals, reused.stats.jac_evals);
        all_hist &= h;
        all_stats &= s;
        bp_run_result_free(&fresh);
        bp_run_result_free(&reused);
    }
    CHECK("every run of the chain: history bit-identical to a fresh solver's", all_hist);
    CHECK("every run of the chain: the statistics of a fresh solver", all_stats);
    printf("  slot: %ld reused, %ld created\n", slot.reused, slot.created);
    /* new solvers: the first, dense (3 modes), Adams, dense forced, the cable after
     * dense: 5; everything else recycled, including the last linear run on the cable
     * model's solver (20 states, the same block-diagonal pattern, KLU) */
    CHECK("slot: 8 runs recycled, 5 solvers built", slot.reused == 8 && slot.created == 5);
    bp_solver_slot_clear(&slot);

    /* a failed run is not kept: the next run starts with a new solver */
    bp_case c;
    const char *fail_set[] = {"solver.method=bdf", "solver.max_steps=3"};
    if (!load("cases/stiffness-sweep.ini", 2, fail_set, &c)) {
        char err[1024];
        bp_model *m = NULL;
        bp_run_result r;
        bp_model_create(&c, &m, err, sizeof err);
        int rc = bp_run_reuse(&c, m, &slot, &r, err, sizeof err);
        bp_run_result_free(&r);
        bp_model_free(m);
        CHECK("max_steps = 3 fails, and its solver is not kept", rc == 3 && slot.idle == NULL);
    }
    bp_solver_slot_clear(&slot);
}

/* 4: rows of a sweep (plan of `n_vary` axes over cases/stiffness-sweep.ini) with the
 * worker cache on and off; returns the cache statistics of the "on" pass in st. */
static int sweep_rows_equal(int n_set, const char *const *set, int n_vary,
                            const char *const *vary, bp_sweep_cache_stats *st)
{
    bp_sweep_plan p;
    char err[1024];
    if (bp_sweep_plan_init(&p, "cases/stiffness-sweep.ini", n_set, set, n_vary, vary, 0, err,
                           sizeof err)) {
        printf("plan: %s\n", err);
        return 0;
    }
    char **rows[2] = {calloc((size_t)p.n_points, sizeof(char *)),
                      calloc((size_t)p.n_points, sizeof(char *))};
    int same = rows[0] && rows[1];
    for (int pass = 0; pass < 2 && same; ++pass) {
        if (pass == 0)
            unsetenv("BPSIM_SWEEP_REUSE");
        else
            setenv("BPSIM_SWEEP_REUSE", "0", 1);
        bp_sweep_cache *k = bp_sweep_cache_new();
        char line[BP_SWEEP_LINE_MAX];
        for (long i = 0; i < p.n_points; ++i) {
            if (bp_sweep_run_point(&p, i, k, NULL, line, sizeof line) != 1)
                printf("  point %ld: %s\n", i, line);
            char *comma = strrchr(line, ',');       /* wall_time_s is the last column */
            if (comma) *comma = 0;
            rows[pass][i] = strdup(line);
        }
        if (pass == 0)
            bp_sweep_cache_get_stats(k, st);
        bp_sweep_cache_free(k);
    }
    unsetenv("BPSIM_SWEEP_REUSE");
    for (long i = 0; same && i < p.n_points; ++i)
        if (!rows[0][i] || !rows[1][i] || strcmp(rows[0][i], rows[1][i])) {
            printf("  point %ld differs:\n    %s\n    %s\n", i, rows[0][i], rows[1][i]);
            same = 0;
        }
    for (int pass = 0; pass < 2; ++pass) {
        for (long i = 0; rows[pass] && i < p.n_points; ++i)
            free(rows[pass][i]);
        free(rows[pass]);
    }
    bp_sweep_plan_free(&p);
    return same;
}

static void test_sweep_rows(void)
{
    bp_sweep_cache_stats st;
    const char *set_bdf[] = {"solver.method=bdf", "solver.t_end_s=3"};
    const char *set_ex[] = {"solver.t_end_s=5"};
    const char *amp[] = {"base.amplitude_m=0.005,0.01,0.02,0.04"};
    const char *rtol[] = {"solver.rtol=1e-6,1e-7,1e-8"};
    const char *kap[] = {"beam.kappa_o=log:0.8:6:8"};

    CHECK("amplitude sweep, exact: rows identical with and without the cache",
          sweep_rows_equal(1, set_ex, 1, amp, &st));
    CHECK("amplitude sweep, exact: 3 of 4 points hit the mode cache",
          st.modes.hits == 3 && st.modes.misses == 1);
    CHECK("amplitude sweep, BDF: rows identical with and without reuse",
          sweep_rows_equal(2, set_bdf, 1, amp, &st));
    CHECK("amplitude sweep, BDF: 3 mode hits, 3 solvers recycled",
          st.modes.hits == 3 && st.solvers_reused == 3 && st.solvers_created == 1);
    CHECK("rtol sweep, BDF: rows identical with and without reuse",
          sweep_rows_equal(2, set_bdf, 1, rtol, &st));
    CHECK("rtol sweep, BDF: 2 mode hits, 2 solvers recycled",
          st.modes.hits == 2 && st.solvers_reused == 2);
    CHECK("kappa_o sweep, BDF: rows identical with and without reuse",
          sweep_rows_equal(2, set_bdf, 1, kap, &st));
    CHECK("kappa_o sweep, BDF: no mode hit (8 misses), 7 solvers recycled",
          st.modes.hits == 0 && st.modes.misses == 8 && st.solvers_reused == 7);
    CHECK("kappa_o sweep, exact: rows identical, no mode hit",
          sweep_rows_equal(1, set_ex, 1, kap, &st) && st.modes.hits == 0);
}

int main(void)
{
    bp_check_begin("modecache");
    test_cache_api();
    test_cached_models();
    test_solver_reuse();
    test_sweep_rows();
    return bp_check_end();
}
