/* fuzz_run.c - libFuzzer target: a whole `run` with fuzzed parameters and a tiny time span.
 *
 * The input bytes choose a model type (linear, cable, axial, delayed, and coupled, which
 * must be refused cleanly while it does not exist), a method (bdf, adams, exact, erk,
 * auto), a linear solver (auto, dense, klu), and up to 12 `--set` overrides of the base
 * case (common.c).
 * Each override draws its value inside the key's allowed range, at a bound, just outside
 * it, or at a special point: cantilever roots for kappa_o (the coalescence points), the
 * clamped-pinned roots (a mode exactly at w~ = 1, the pendulum's pole), a base frequency
 * at or within ulps of a mode's resonance or at omega_o, a base stop on an output time,
 * denormal and huge values.  Values are formatted as text and go through bp_case_set, so
 * the number grammar is exercised too.  An input starting with "#set\n" is read as text
 * instead, one assignment per line (the form of the kept regressions).
 *
 * To keep one input fast the run is bounded: solver.t_end_s <= 0.05 s, at most 25 output
 * intervals, solver.max_steps <= 3000 (300 for large models), output.shape_points <= 32,
 * modes capped for the dense solver, a step-size floor for the delayed model, and a work
 * budget over the whole run from the size and sparsity of the model's Jacobian.
 *
 * Then, as `bpsim run` does: bp_case_validate, bp_model_create, bp_run, bp_run_write.
 * Required: every refusal is clean (rc 2 with a message; rc 3 names the CVODE flag, the
 * time reached and a hint; never a flag that means bpsim itself misdrove CVODE), and a
 * run that returns 0 has only finite numbers in history.csv and snapshots.csv, one row per
 * output time, writes its files, and - for solver.method = exact - agrees with BDF at
 * rtol 1e-11 to 1e-5 of the peak tip displacement. */
#include "common.c"
#include "ode/solver.h"

#include <dirent.h>
#include <sys/stat.h>

/* Flop-equivalents one input may spend integrating (see 5b below): ~1-2 s under ASan. */
#define BP_FUZZ_WORK_FLOPS 2e9

typedef enum { P_LOG, P_LIN, P_INT, P_BOOL, P_ENUM, P_LIST } bp_fuzz_kind;

typedef struct {
    const char *key;
    bp_fuzz_kind kind;
    double lo, hi;            /* allowed range (open bounds: the draw avoids them)       */
    const char *const *names; /* P_ENUM                                                  */
    const double *special;    /* special values, NaN-terminated                          */
} bp_fuzz_param;

static const char *const bp_fuzz_initial[] = {"comoving", "rest", "Rest", "frozen", NULL};
static const char *const bp_fuzz_gravity[] = {"none", "hanging", "standing", "Hanging",
                                              "upside-down", NULL};
static const char *const bp_fuzz_cable_model[] = {"rigid", "spring", "distributed", "slack",
                                                  NULL};
static const double bp_fuzz_sp_kappa[] = {
    1.875104068711961, 4.694091132974175, 7.854757438237613, /* cantilever roots       */
    3.926602312047919, 7.068582745628732,                    /* clamped-pinned: w~ = 1 */
    0.01, 100.0, 0.0099999999, NAN};
static const double bp_fuzz_sp_ratio[] = {0.0, 1e-300, 0.5, 0.999999999, 1.0, -0.0, NAN};
static const double bp_fuzz_sp_tiny[] = {1e-300, 2.2250738585072014e-308, 4.9e-324, 1e300,
                                         0.0, -1.0, NAN};
static const double bp_fuzz_sp_step[] = {0.0, 1e-300, 1e-9, 1e300, INFINITY, -1.0, NAN};
static const double bp_fuzz_sp_rtol[] = {1e-14, 9.9e-15, 1.0, 1.0000001, NAN};
static const double bp_fuzz_sp_swing[] = {0.0, 3.2, 3.2000001, 3.14159265358979, NAN};

static const char *const bp_fuzz_motion[] = {"sine", "move", "record", "Move", "ramp", NULL};
static const double bp_fuzz_sp_jerk[] = {0.0, 1e-300, 1e9, 1.0000001e9, NAN};

static const bp_fuzz_param bp_fuzz_params[] = {
    {"beam.EI_Nm2", P_LOG, 1e-6, 1e12, NULL, bp_fuzz_sp_tiny},
    {"beam.length_m", P_LOG, 1e-4, 1e4, NULL, bp_fuzz_sp_tiny},
    {"beam.mass_per_length_kg_m", P_LOG, 1e-4, 1e6, NULL, bp_fuzz_sp_tiny},
    {"beam.kappa_o", P_LOG, 0.01, 100, NULL, bp_fuzz_sp_kappa},
    {"beam.mu_r", P_LOG, 1e-3, 1e9, NULL, bp_fuzz_sp_tiny},
    {"beam.damping_ratio", P_LIN, 0, 1, NULL, bp_fuzz_sp_ratio},
    {"beam.gravity", P_ENUM, 0, 0, bp_fuzz_gravity, NULL},
    {"pendulum.mass_kg", P_LOG, 1e-6, 1e9, NULL, bp_fuzz_sp_tiny},
    {"pendulum.length_m", P_LOG, 1e-4, 1e4, NULL, bp_fuzz_sp_tiny},
    {"pendulum.g_m_s2", P_LOG, 1e-3, 1e3, NULL, bp_fuzz_sp_tiny},
    {"pendulum.enabled", P_BOOL, 0, 1, NULL, NULL},
    {"cable.EA_N", P_LOG, 1e-3, 1e12, NULL, bp_fuzz_sp_tiny},
    {"cable.density_kg_m3", P_LOG, 1e-3, 1e5, NULL, bp_fuzz_sp_tiny},
    {"cable.area_m2", P_LOG, 1e-9, 1, NULL, bp_fuzz_sp_tiny},
    {"cable.modes", P_INT, 1, 5000, NULL, NULL},
    {"cable.paper_projection", P_BOOL, 0, 1, NULL, NULL},
    {"cable.damping_ratio", P_LIN, 0, 1, NULL, bp_fuzz_sp_ratio},
    {"cable.model", P_ENUM, 0, 0, bp_fuzz_cable_model, NULL},
    {"cable.segments", P_INT, 1, 10000, NULL, NULL},
    {"axial.E_Pa", P_LOG, 1e3, 1e13, NULL, bp_fuzz_sp_tiny},
    {"axial.density_kg_m3", P_LOG, 1e-3, 1e5, NULL, bp_fuzz_sp_tiny},
    {"axial.modes", P_INT, 1, 5000, NULL, NULL},
    {"axial.stations_m", P_LIST, 0, 1.1, NULL, NULL},       /* x lb */
    {"axial.damping_ratio", P_LIN, 0, 1, NULL, bp_fuzz_sp_ratio},
    {"base.amplitude_m", P_LOG, 1e-6, 1e3, NULL, bp_fuzz_sp_tiny},
    {"base.frequency_hz", P_LOG, 1e-3, 1e4, NULL, NULL},   /* + resonance, see below */
    {"base.decay_1_s", P_LOG, 1e-3, 1e4, NULL, bp_fuzz_sp_tiny},
    {"base.duration_s", P_LOG, 1e-4, 1e6, NULL, NULL},     /* + on the output grid     */
    {"base.initial_state", P_ENUM, 0, 0, bp_fuzz_initial, NULL},
    {"base.motion", P_ENUM, 0, 0, bp_fuzz_motion, NULL},      /* record: no file, refused */
    {"base.move_distance_m", P_LIN, -1e4, 1e4, NULL, bp_fuzz_sp_tiny},
    {"base.move_max_speed_m_s", P_LOG, 1e-4, 1e4, NULL, bp_fuzz_sp_tiny},
    {"base.move_max_accel_m_s2", P_LOG, 1e-4, 1e6, NULL, bp_fuzz_sp_tiny},
    {"base.move_max_jerk_m_s3", P_LOG, 1e-3, 1e9, NULL, bp_fuzz_sp_jerk},
    {"base.move_start_s", P_LIN, 0, 1.1, NULL, NULL},         /* x t_end */
    {"model.flex_modes", P_INT, 1, 200, NULL, NULL},
    {"model.paper_nb", P_BOOL, 0, 1, NULL, NULL},
    {"model.swing_amplitude_rad", P_LIN, 0, 3.2, NULL, bp_fuzz_sp_swing},
    {"model.delay_s", P_LIN, 0, 1e3, NULL, NULL},
    {"model.initial_angle_rad", P_LIN, -3.1415, 3.1415, NULL, bp_fuzz_sp_swing},
    {"model.initial_rate_rad_s", P_LIN, -1e3, 1e3, NULL, bp_fuzz_sp_swing},
    {"solver.rtol", P_LOG, 1e-14, 1, NULL, bp_fuzz_sp_rtol},
    {"solver.atol", P_LOG, 1e-300, 1, NULL, bp_fuzz_sp_tiny},
    {"solver.max_step_s", P_LOG, 1e-6, 1, NULL, bp_fuzz_sp_step},
    {"output.dt_s", P_LIN, 0.04, 1.2, NULL, NULL},          /* x t_end */
    {"output.snapshots_s", P_LIST, 0, 1.1, NULL, NULL},     /* x t_end */
};
#define BP_FUZZ_NPARAM ((int)(sizeof bp_fuzz_params / sizeof bp_fuzz_params[0]))

/* Apply one "key=value" through the public grammar. Returns 0, or 2 (refused cleanly). */
static int bp_fuzz_apply(bp_case *c, const char *key, const char *value)
{
    char a[4200];
    snprintf(a, sizeof a, "%s=%s", key, value);
    bp_case_error err;
    int rc = bp_case_set(c, a, &err);
    if (bp_fuzz_verbose())
        fprintf(stderr, "  --set %s -> %d\n", a, rc);
    if (rc)
        bp_fuzz_check_error(rc, &err, "bp_case_set");
    return rc;
}

static void bp_fuzz_num(char *buf, size_t len, double v, int short_form)
{
    snprintf(buf, len, short_form ? "%g" : "%.17g", v);
}

/* A base frequency at (or within a few ulps of) the resonance of one flexural mode of the
 * current case, or at the pendulum frequency omega_o. */
static int bp_fuzz_resonance(const bp_case *cur, unsigned pick, double *f_hz)
{
    bp_case c = *cur;
    bp_case_error err;
    if (bp_case_validate(&c, 0, &err) || c.type != BP_MODEL_LINEAR)
        return -1;
    bp_flex_params fp;
    bp_case_flex_params(&c, 1, 0, &fp);
    bp_flexmodes *m;
    if (bp_flexmodes_create(&fp, c.flex_modes, &m))
        return -1;
    int j = (int)(pick % (unsigned)m->n);
    static const double detune[] = {0.0, 2.2e-16, -4.4e-16, 1e-15, 1e-13, 1e-10, 1e-6, 0.0};
    *f_hz = pick & 0x80 ? m->omega_o_rad_s / (2.0 * M_PI)
                        : m->omega_rad_s[j] / (2.0 * M_PI) * (1.0 + detune[(pick >> 4) & 7]);
    bp_flexmodes_free(m);
    return 0;
}

/* Draw one value for parameter p (text into buf).  t_end and dt are the run's bounds. */
static void bp_fuzz_value(bp_fuzz_bytes *b, const bp_fuzz_param *p, const bp_case *cur,
                          double t_end, double dt, char *buf, size_t len)
{
    unsigned how = bp_fuzz_u8(b), sf = how & 1;
    double u = bp_fuzz_unit(b), lo = p->lo, hi = p->hi, v;
    how = (how >> 1) % 8;
    switch (p->kind) {
    case P_BOOL: {
        static const char *const t[] = {"true", "false", "yes", "off", "1", "0", "TRUE", "2"};
        snprintf(buf, len, "%s", t[(unsigned)(u * 7.999)]);
        return;
    }
    case P_ENUM: {
        int n = 0;
        while (p->names[n]) ++n;
        snprintf(buf, len, "%s", p->names[(int)(u * (n - 0.001))]);
        return;
    }
    case P_LIST: {   /* up to 3 ascending values in [0, hi * scale] (or on the grid) */
        double scale = !strcmp(p->key, "output.snapshots_s") ? t_end : cur->length_m;
        int n = (int)(how % 4);
        size_t o = 0;
        double x = 0.0;
        buf[0] = 0;
        for (int i = 0; i < n && o + 40 < len; ++i) {
            x = how == 7 ? i * dt : x + hi * scale * (i ? bp_fuzz_unit(b) : u) / n;
            o += (size_t)snprintf(buf + o, len - o, "%s%.*g", i ? ", " : "", sf ? 6 : 17, x);
        }
        return;
    }
    default:
        break;
    }
    /* numbers: keys with a range relative to the run bounds */
    if (!strcmp(p->key, "output.dt_s") || !strcmp(p->key, "base.move_start_s")) {
        bp_fuzz_num(buf, len, t_end * (lo + (hi - lo) * u), sf);
        return;
    }
    if (!strcmp(p->key, "base.duration_s") && how >= 5) {
        if (how == 5) {              /* exactly on the output grid, as a user writes it */
            int k = 1 + (int)(u * (t_end / dt));
            snprintf(buf, len, "%g", k * dt);
        } else if (how == 6) {
            snprintf(buf, len, "%s", u < 0.3 ? "inf" : u < 0.6 ? "1e-300" : "-inf");
        } else {
            bp_fuzz_num(buf, len, t_end * (1.0 + (u - 0.5) * 1e-14), 0);
        }
        return;
    }
    if (!strcmp(p->key, "base.frequency_hz") && how >= 6) {
        double f;
        if (bp_fuzz_resonance(cur, bp_fuzz_u8(b), &f) == 0) {
            bp_fuzz_num(buf, len, f, sf && how == 7);
            return;
        }
    }
    switch (how) {
    case 4: v = p->kind == P_LOG && p->special == bp_fuzz_sp_tiny ? 0.0 : lo; break;
    case 5: v = hi; break;
    case 6: v = u < 0.5 ? hi * (1.0 + 1e-9) : (lo > 0 ? lo * (1.0 - 1e-9) : -1e-12); break;
    case 7:
        if (p->special) {
            int n = 0;
            while (!isnan(p->special[n])) ++n;
            v = p->special[(int)(u * (n - 0.001))];
            break;
        }
        /* fall through */
    default:
        if (p->kind == P_LOG)
            v = exp(log(lo) + (log(hi) - log(lo)) * u);
        else
            v = lo + (hi - lo) * u;
        if (p->kind == P_INT) {
            /* mostly small counts: the run must stay fast */
            v = floor(lo + (hi - lo) * pow(u, 4.0));
        }
        break;
    }
    if (p->kind == P_INT && how != 6)
        snprintf(buf, len, "%.0f", v);
    else
        bp_fuzz_num(buf, len, v, sf);
}

static int bp_fuzz_count_files(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (e->d_name[0] != '.' || (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")))
            ++n;
    closedir(d);
    return n;
}

static void bp_fuzz_rm_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *e;
    char p[1200];
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            unlink(p);
        }
    closedir(d);
    rmdir(dir);
}

/* Text inputs "#set\n" + one assignment per line: the overrides are applied to the base
 * case as they are (then the same caps).  Regression inputs are kept in this form: they
 * stay readable and do not depend on the byte mapping below. */
static int bp_fuzz_text_sets(bp_case *c, const uint8_t *data, size_t size)
{
    char line[4200];
    size_t i = 5;
    while (i < size) {
        size_t n = 0;
        while (i < size && data[i] != '\n') {
            if (n + 1 < sizeof line)
                line[n++] = (char)data[i];
            ++i;
        }
        ++i;
        line[n] = 0;
        char *eq = strchr(line, '=');
        if (!n || line[0] == '#')
            continue;
        if (!eq) {
            bp_case_error err;
            int rc = bp_case_set(c, line, &err);
            bp_fuzz_check_error(rc, &err, "bp_case_set");
            return rc;
        }
        *eq = 0;
        if (bp_fuzz_apply(c, line, eq + 1))
            return 2;
    }
    return 0;
}

/* Peak |column col| of a history table. */
static double bp_fuzz_peak(const bp_table *t, int col)
{
    double v, at;
    bp_run_peak(t, col, &v, &at);
    return v;
}

/* A work budget for one run: CVODE's max_steps counts per output interval (and per
 * segment between breaking points), and a step that fails its error or convergence test
 * refactors the Jacobian, ~ nnz^2/n flops with KLU (n^3/3 dense).  A stiff, near-singular
 * case with a few hundred coupled states could otherwise take minutes per input (seen in
 * CI: 200 flexural modes + 60 cable modes, 9 ms per step, 25 intervals x 3000 steps).
 * Returns the largest max_steps that keeps the run within BP_FUZZ_WORK_FLOPS (at least 3):
 * such cases still run, and fail cleanly with CV_TOO_MUCH_WORK when the budget is short. */
static long bp_fuzz_step_cap(const bp_case *c, const bp_model *m)
{
    const bp_jacpattern *jp = m->ode.pattern;
    double n = jp ? jp->n : 1.0, nnz = jp ? jp->nnz : 1.0;
    int dense_ls = c->linear_solver == BP_LS_DENSE ||
                   (c->linear_solver == BP_LS_AUTO && jp && !bp_solver_auto_klu(jp));
    /* + the per-state work of a step (RHS, Jacobian, vector operations under ASan): a
     * 10000-segment chain measured 30 ms per step, 6x the factorisation estimate */
    double per_step = (dense_ls ? n * n * n / 3.0 : nnz * nnz / n) + 500.0 * n;
    /* an explicit step: 13 RHS evaluations and 13-vector combinations, no factorisation;
     * erk and auto also estimate w_max by power iteration once (<= 4e7 flops) */
    if (c->method == BP_METHOD_ERK || c->method == BP_METHOD_AUTO)
        per_step = fmax(per_step, 13.0 * 500.0 * n + 13.0 * nnz);
    double segments = ceil(c->t_end_s / c->dt_s) + 2.0 + m->n_breaks;
    double cap = BP_FUZZ_WORK_FLOPS / (segments * per_step);
    return cap < 3.0 ? 3 : cap > 1e9 ? 1000000000L : (long)cap;
}

/* Second opinion for the closed form: the same case by BDF at a tight tolerance must give
 * the same tip history (the README's test_linear does this for the shipped cases; here
 * for any accepted parameters, e.g. a base frequency within ulps of a resonance). */
static void bp_fuzz_exact_vs_bdf(const bp_case *c, const bp_run_result *ex)
{
    bp_case cb = *c;
    cb.method = BP_METHOD_BDF;
    cb.rtol = 1e-11;
    double scale = fmax(bp_fuzz_peak(&ex->history, 2), c->amplitude_m);
    cb.atol = fmax(1e-14 * scale, 1e-300);
    cb.max_steps = 20000;
    bp_model *m = NULL;
    char msg[1024];
    if (bp_model_create(&cb, &m, msg, sizeof msg))
        return;
    /* only where BDF is itself reliable: few, moderate modes over the span */
    double wmax = m->flex ? m->flex->omega_rad_s[m->flex->n - 1] : INFINITY;
    long step_cap = bp_fuzz_step_cap(&cb, m);
    if (cb.max_steps > step_cap)
        cb.max_steps = step_cap;   /* too little budget: BDF stops, nothing is compared */
    /* below ~1e-200 m the BDF run itself works in subnormals (atol 1e-300) and loses
     * digits: a 1e-300 m amplitude checks nothing physical */
    if (!(wmax * c->t_end_s < 2000) || !(scale > 1e-200)) {
        bp_model_free(m);
        return;
    }
    bp_run_result rb;
    if (bp_run(&cb, m, &rb, msg, sizeof msg) == 0 && rb.history.nrows == ex->history.nrows) {
        double d = 0.0;
        for (long i = 0; i < rb.history.nrows; ++i)
            d = fmax(d, fabs(bp_table_at(&rb.history, i, 2) - bp_table_at(&ex->history, i, 2)));
        if (d > 1e-5 * scale)
            bp_fuzz_fail("exact and BDF (rtol 1e-11) differ by %.3g in wL (peak %.3g): the "
                         "closed form is wrong for this case", d, scale);
    }
    bp_run_result_free(&rb);
    bp_model_free(m);
}

/* "CVODE failed with FLAG at t = T s (aiming for A s)": was the segment negligible? */
static int bp_fuzz_negligible_segment(const char *msg, double t_end)
{
    const char *p = strstr(msg, " at t = ");
    double t, aim;
    if (!p || sscanf(p, " at t = %lf s (aiming for %lf s)", &t, &aim) != 2)
        return 0;
    return aim - t <= 1e-9 * t_end;
}

static int bp_fuzz_run_one(const uint8_t *data, size_t size)
{
    if (size > 4096)
        return 0;
    const bp_case base = *bp_fuzz_base_case();
    bp_case_error err;
    bp_case c = base;
    char v[4096];

    if (size >= 5 && !memcmp(data, "#set\n", 5)) {
        if (bp_fuzz_text_sets(&c, data, size))
            return 0;
    } else {
        if (size > 512)
            return 0;
        bp_fuzz_bytes b = {data, size};
        /* 1. model, method, linear solver */
        static const char *const types[] = {"linear", "linear", "linear", "cable", "cable",
                                            "axial", "axial", "delayed", "coupled", "Linear"};
        static const char *const methods[] = {"bdf", "bdf", "adams", "exact"};
        static const char *const solvers[] = {"auto", "dense", "klu"};
        unsigned sel = bp_fuzz_u8(&b);
        /* the top 16 selector values: the explicit Runge-Kutta pair or auto (the others
         * keep the mapping the corpus and the regressions were recorded with) */
        const char *method = sel >= 248 ? "auto" : sel >= 240 ? "erk" : methods[(sel / 10) % 4];
        if (bp_fuzz_apply(&c, "model.type", types[sel % 10]) ||
            bp_fuzz_apply(&c, "solver.method", method) ||
            bp_fuzz_apply(&c, "solver.linear_solver", solvers[(sel / 40) % 3]))
            bp_fuzz_fail("a valid enum was refused");

        /* 2. the bounds of one run: round numbers as users write them (1 in 8), or any
         * value in [1e-4, 0.05] s */
        static const double nice[] = {0.05, 0.03, 0.02, 0.01, 0.005, 0.001, 0.0003, 0.04};
        unsigned tu = bp_fuzz_u16(&b);
        int is_nice = tu < 8192;
        double t_end = is_nice ? nice[tu % 8]
                               : exp(log(1e-4) + (log(0.05) - log(1e-4)) * tu / 65535.0);
        int intervals = 1 + (int)(bp_fuzz_u8(&b) % 25);
        snprintf(v, sizeof v, is_nice ? "%g" : "%.17g", t_end);
        bp_fuzz_apply(&c, "solver.t_end_s", v);
        t_end = c.t_end_s;
        snprintf(v, sizeof v, is_nice ? "%g" : "%.17g", t_end / intervals);
        bp_fuzz_apply(&c, "output.dt_s", v);
        double dt = c.dt_s;
        snprintf(v, sizeof v, "%ld", 1 + (long)(bp_fuzz_u16(&b) % 3000));
        bp_fuzz_apply(&c, "solver.max_steps", v);
        snprintf(v, sizeof v, "%u", 2 + bp_fuzz_u8(&b) % 31);
        bp_fuzz_apply(&c, "output.shape_points", v);

        /* 3. fuzzed overrides */
        int n_over = (int)(bp_fuzz_u8(&b) % 13);
        for (int i = 0; i < n_over; ++i) {
            const bp_fuzz_param *p = &bp_fuzz_params[bp_fuzz_u8(&b) % BP_FUZZ_NPARAM];
            bp_fuzz_value(&b, p, &c, t_end, dt, v, sizeof v);
            if (bp_fuzz_apply(&c, p->key, v))
                return 0;                /* refused cleanly: nothing more to do */
        }
    }

    /* 4. caps that keep one run fast (states, total steps) */
    int dense = c.linear_solver == BP_LS_DENSE;
    int cap = dense ? 150 : 1000;
    if (c.cable_modes > cap) { snprintf(v, sizeof v, "%d", cap); bp_fuzz_apply(&c, "cable.modes", v); }
    if (c.axial_modes > cap) { snprintf(v, sizeof v, "%d", cap); bp_fuzz_apply(&c, "axial.modes", v); }
    /* a distributed cable has ~4 states per segment: a dense matrix of 2254 segments is
     * 650 MB and one factorisation minutes (found by the fuzzer) */
    if (dense && c.segments > cap / 4) { snprintf(v, sizeof v, "%d", cap / 4); bp_fuzz_apply(&c, "cable.segments", v); }
    /* the beam's own weight: numerical eigensets cost O(N^3) in their basis of up to 400
     * terms (docs/gravity.md §3), and the harness builds them several times per input */
    if (c.gravity != BP_GRAVITY_NONE && c.flex_modes > 40)
        bp_fuzz_apply(&c, "model.flex_modes", "40");
    int states = 2 * (c.type == BP_MODEL_CABLE ? c.cable_modes
                      : c.type == BP_MODEL_AXIAL ? c.axial_modes : c.flex_modes);
    if (states > 400 && c.max_steps > 300)
        bp_fuzz_apply(&c, "solver.max_steps", "300");
    if (c.t_end_s > 0.05)
        bp_fuzz_apply(&c, "solver.t_end_s", "0.05");
    if (c.t_end_s / c.dt_s > 25.5) {   /* a fuzzed output.dt_s: at most 25 intervals */
        snprintf(v, sizeof v, "%.17g", c.t_end_s / 25);
        bp_fuzz_apply(&c, "output.dt_s", v);
    }
    if (c.type == BP_MODEL_DELAYED) {
        /* the DDE driver does not apply solver.max_steps: bound the
         * work through the span, the size and the step size instead (relax once fixed) */
        if (c.t_end_s > 0.005) {
            bp_fuzz_apply(&c, "solver.t_end_s", "0.005");
            snprintf(v, sizeof v, "%.17g", fmin(c.dt_s, c.t_end_s));
            bp_fuzz_apply(&c, "output.dt_s", v);
        }
        if (c.t_end_s / c.dt_s > 25.5) {
            snprintf(v, sizeof v, "%.17g", c.t_end_s / 25);
            bp_fuzz_apply(&c, "output.dt_s", v);
        }
        if (c.max_step_s == 0 || c.max_step_s < c.t_end_s / 500) {
            snprintf(v, sizeof v, "%.17g", c.t_end_s / 500);
            bp_fuzz_apply(&c, "solver.max_step_s", v);
        }
        if (c.cable_modes > 60)
            bp_fuzz_apply(&c, "cable.modes", "60");
        if (c.method == BP_METHOD_ADAMS)   /* stiff cable modes: unbounded Adams steps */
            bp_fuzz_apply(&c, "solver.method", "bdf");
    }

    /* 5. as `bpsim run` does */
    int rc = bp_case_validate(&c, 0, &err);
    if (rc) {
        bp_fuzz_check_error(rc, &err, "bp_case_validate");
        return 0;
    }
    bp_fuzz_check_case(&c, 0);
    bp_model *m = NULL;
    char msg[1024] = "";
    rc = bp_model_create(&c, &m, msg, sizeof msg);
    if (bp_fuzz_verbose())
        fprintf(stderr, "bp_model_create = %d %s\n", rc, msg);
    if (rc) {
        if (rc != 2 || !msg[0])
            bp_fuzz_fail("bp_model_create returned %d with message '%s'", rc, msg);
        if (m)
            bp_fuzz_fail("bp_model_create failed but returned a model");
        return 0;
    }
    /* 5b. the work budget (bp_fuzz_step_cap) */
    long step_cap = bp_fuzz_step_cap(&c, m);
    if (c.max_steps > step_cap) {
        c.max_steps = step_cap;
        if (bp_fuzz_verbose())
            fprintf(stderr, "work budget: solver.max_steps = %ld\n", c.max_steps);
    }
    bp_run_result r;
    rc = bp_run(&c, m, &r, msg, sizeof msg);
    if (bp_fuzz_verbose())
        fprintf(stderr, "bp_run = %d %s (%ld steps)\n", rc, msg, r.stats.steps);
    if (rc) {
        if ((rc != 2 && rc != 3) || !msg[0])
            bp_fuzz_fail("bp_run returned %d with message '%s'", rc, msg);
        if ((strstr(msg, "CVODE failed") || strstr(msg, "ERKStep failed")) &&
            (!strstr(msg, " at t = ") || !strstr(msg, "hint: ")))
            bp_fuzz_fail("solver failure without the time reached or a hint: %s", msg);
        /* flags that mean bpsim drove CVODE wrongly, whatever the parameters: a segment
         * too short to integrate (a breakpoint within round-off of an output time) */
        const char *skip = getenv("BP_FUZZ_SKIP");   /* e.g. "A": skip the regressions named A-* */
        if ((!skip || !strchr(skip, 'A')) &&
            (strstr(msg, "CV_TOO_CLOSE") || strstr(msg, "ARK_TOO_CLOSE") ||
             (strstr(msg, "CV_ILL_INPUT") && bp_fuzz_negligible_segment(msg, c.t_end_s))))
            bp_fuzz_fail("an accepted case makes the run loop misuse CVODE: %s", msg);
    } else {
        bp_fuzz_check_table(&r.history, "history.csv");
        bp_fuzz_check_table(&r.snapshots, "snapshots.csv");
        long want = (long)floor(c.t_end_s / c.dt_s + 1e-9) + 1;
        if (fabs((want - 1) * c.dt_s - c.t_end_s) > 1e-9 * c.t_end_s)
            ++want;
        if (r.history.nrows != want)
            bp_fuzz_fail("history has %ld rows, want %ld", r.history.nrows, want);
        for (long i = 1; i < r.history.nrows; ++i)
            if (!(bp_table_at(&r.history, i, 0) > bp_table_at(&r.history, i - 1, 0)))
                bp_fuzz_fail("history times not ascending at row %ld", i);
        if (r.exact)
            bp_fuzz_exact_vs_bdf(&c, &r);
        /* the files, atomically, into a private directory */
        const char *tmp = getenv("TMPDIR");
        char dir[512];
        snprintf(dir, sizeof dir, "%s/bpsim-fuzz-run.%ld", tmp && *tmp ? tmp : "/tmp",
                 (long)getpid());
        if (bp_run_write(&c, m, &r, dir, msg, sizeof msg))
            bp_fuzz_fail("bp_run_write failed: %s", msg);
        int nf = bp_fuzz_count_files(dir), want_files = 2 + (r.snapshots.ncols > 0);
        if (nf != want_files)
            bp_fuzz_fail("output directory holds %d files, want %d", nf, want_files);
        bp_fuzz_rm_dir(dir);
    }
    bp_run_result_free(&r);
    bp_model_free(m);
    return 0;
}

BP_FUZZ_ENTRY(bp_fuzz_run_one)
