/* common.c - shared helpers of the bpsim fuzz targets (tests/fuzz/fuzz_*.c).
 *
 * Not a target of its own: every target #includes it, and so does
 * tests/test_fuzz_regressions.c, which #includes every target (one translation unit, hence
 * the include guard and the static functions).  What a target checks is written here once:
 *
 *   - an input is either accepted or refused with a clean error (rc 2, a non-empty
 *     message that bp_case_error_print renders as one line);
 *   - an accepted case satisfies what the rest of bpsim relies on (finite, positive
 *     physical parameters; outputs grid consistent);
 *   - a run that returns 0 produced only finite numbers.
 *
 * A violation prints "bpsim-fuzz: ..." and aborts, which libFuzzer records as a crash and
 * the regression replay as a failed input.  Nothing here writes outside TMPDIR (or /tmp). */
#ifndef BP_FUZZ_COMMON_C
#define BP_FUZZ_COMMON_C

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "io/case.h"
#include "modes/flexmodes.h"
#include "models/model.h"
#include "run/run.h"
#include "io/table.h"

/* every helper is static (one translation unit) and not every target uses all of them */
#define BP_FUZZ_FN static __attribute__((unused))

/* The libFuzzer entry point of a target, calling its one-input function fn; none when
 * tests/test_fuzz_regressions.c includes every target (BP_FUZZ_NO_LIBFUZZER). */
#ifndef BP_FUZZ_NO_LIBFUZZER
#define BP_FUZZ_ENTRY(fn)                                                              \
    int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);                      \
    int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return fn(data, size); }
#else
#define BP_FUZZ_ENTRY(fn)
#endif

__attribute__((format(printf, 1, 2), noreturn))
BP_FUZZ_FN void bp_fuzz_fail(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "bpsim-fuzz: invariant violated: ");
    vfprintf(stderr, fmt, ap);
    fprintf(stderr, "\n");
    va_end(ap);
    fflush(stderr);
    abort();
}

/* Verbose mode (BP_FUZZ_VERBOSE=1): print what each input did, for triage. */
BP_FUZZ_FN int bp_fuzz_verbose(void)
{
    static int v = -1;
    if (v < 0) {
        const char *s = getenv("BP_FUZZ_VERBOSE");
        v = s && *s && *s != '0';
    }
    return v;
}

/* A file holding `size` bytes, readable by fopen(path): an anonymous memfd (no file on
 * disk, /proc/self/fd/N), or a temporary file when memfd_create is not available.
 * Returns the fd to close with bp_fuzz_file_close, or -1. */
BP_FUZZ_FN int bp_fuzz_file(const uint8_t *data, size_t size, char *path, size_t pathlen,
                        int *is_tmp)
{
    *is_tmp = 0;
    int fd = -1;
#ifdef SYS_memfd_create
    fd = (int)syscall(SYS_memfd_create, "bpsim-fuzz-case", 1u /* MFD_CLOEXEC */);
#endif
    if (fd >= 0) {
        snprintf(path, pathlen, "/proc/self/fd/%d", fd);
        if (access(path, R_OK) != 0) {   /* no /proc: fall back to a file */
            close(fd);
            fd = -1;
        }
    }
    if (fd < 0) {
        const char *dir = getenv("TMPDIR");
        snprintf(path, pathlen, "%s/bpsim-fuzz-XXXXXX", dir && *dir ? dir : "/tmp");
        fd = mkstemp(path);
        if (fd < 0)
            return -1;
        *is_tmp = 1;
    }
    for (size_t off = 0; off < size;) {
        ssize_t w = write(fd, data + off, size - off);
        if (w <= 0) {
            if (w < 0 && errno == EINTR)
                continue;
            close(fd);
            if (*is_tmp)
                unlink(path);
            return -1;
        }
        off += (size_t)w;
    }
    return fd;
}

BP_FUZZ_FN void bp_fuzz_file_close(int fd, const char *path, int is_tmp)
{
    if (fd >= 0)
        close(fd);
    if (is_tmp)
        unlink(path);
}

BP_FUZZ_FN int bp_fuzz_nul_in(const char *s, size_t n) { return memchr(s, 0, n) != NULL; }

/* A refused input must come with a usable message. */
BP_FUZZ_FN void bp_fuzz_check_error(int rc, const bp_case_error *e, const char *what)
{
    if (rc != 2)
        bp_fuzz_fail("%s returned %d (want 0 or 2)", what, rc);
    if (!bp_fuzz_nul_in(e->file, sizeof e->file) || !bp_fuzz_nul_in(e->key, sizeof e->key) ||
        !bp_fuzz_nul_in(e->value, sizeof e->value) ||
        !bp_fuzz_nul_in(e->message, sizeof e->message))
        bp_fuzz_fail("%s: error fields not NUL-terminated", what);
    if (!e->message[0])
        bp_fuzz_fail("%s refused the input without a message", what);
    if (e->line < 0)
        bp_fuzz_fail("%s: negative line number %d", what, e->line);
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    if (!m)
        return;
    bp_case_error_print(e, m);
    fclose(m);
    if (!len || buf[len - 1] != '\n' || !strstr(buf, e->message))
        bp_fuzz_fail("%s: bp_case_error_print gave '%s'", what, buf ? buf : "");
    if (bp_fuzz_verbose())
        fprintf(stderr, "  refused: %s", buf);
    free(buf);
}

BP_FUZZ_FN void bp_fuzz_need(int ok, const char *what, double v)
{
    if (!ok)
        bp_fuzz_fail("accepted case has %s = %.17g", what, v);
}

#define BP_FUZZ_POS(x) bp_fuzz_need(isfinite(x) && (x) > 0, #x, (x))
#define BP_FUZZ_NONNEG(x) bp_fuzz_need(isfinite(x) && (x) >= 0, #x, (x))

/* What the models and the run loop rely on once bp_case_validate has accepted a case. */
BP_FUZZ_FN void bp_fuzz_check_case(const bp_case *c, int modes_only)
{
    if (c->nondimensional) {
        if (!modes_only)
            bp_fuzz_fail("nondimensional case accepted for run");
        BP_FUZZ_POS(c->kappa_o);
        bp_fuzz_need(c->mu_r > 0, "c->mu_r", c->mu_r);
        return;
    }
    BP_FUZZ_POS(c->g_m_s2);
    BP_FUZZ_POS(c->cable_length_m);
    BP_FUZZ_NONNEG(c->mass_kg);
    bp_fuzz_need(c->flex_modes >= 1 && c->flex_modes <= 200, "flex_modes", c->flex_modes);
    bp_fuzz_need(c->shape_points >= 2, "shape_points", c->shape_points);
    int needs_beam = c->type != BP_MODEL_CABLE;
    if (needs_beam) {
        BP_FUZZ_POS(c->length_m);
        BP_FUZZ_POS(c->mass_per_length_kg_m);
    }
    if (c->type == BP_MODEL_LINEAR && (!modes_only || isfinite(c->EI_Nm2)))
        BP_FUZZ_POS(c->EI_Nm2);
    if (c->type == BP_MODEL_LINEAR && c->enabled && (!modes_only || isfinite(c->EI_Nm2))) {
        BP_FUZZ_POS(c->mass_kg);
        /* kappa_o and mu_r of a physical case are not range-checked by the validation
         * (extreme lengths make kappa_o overflow): the model must then refuse cleanly */
    }
    if (modes_only)
        return;
    BP_FUZZ_POS(c->t_end_s);
    BP_FUZZ_POS(c->dt_s);
    bp_fuzz_need(c->dt_s <= c->t_end_s, "dt_s (> t_end_s)", c->dt_s);
    bp_fuzz_need(c->t_end_s / c->dt_s <= 2e7, "t_end_s/dt_s", c->t_end_s / c->dt_s);
    BP_FUZZ_POS(c->rtol);
    BP_FUZZ_POS(c->atol);
    bp_fuzz_need(c->max_steps >= 1, "max_steps", (double)c->max_steps);
    bp_fuzz_need(c->max_step_s >= 0 && isfinite(c->max_step_s), "max_step_s", c->max_step_s);
    bp_fuzz_need(c->duration_s > 0, "duration_s", c->duration_s);
    /* times after t_end are dropped by the run; at least the first lies within it */
    for (int i = 0; i < c->n_snapshots; ++i)
        bp_fuzz_need(c->snapshots_s[i] >= 0 && (i > 0 || c->snapshots_s[i] <= c->t_end_s) &&
                         (i == 0 || c->snapshots_s[i] > c->snapshots_s[i - 1]),
                     "snapshots_s[i]", c->snapshots_s[i]);
    if (c->motion == BP_BASE_MOVE) {   /* docs/base-motion.md §3: the limits of a move */
        bp_fuzz_need(c->move_distance_m != 0 && isfinite(c->move_distance_m),
                     "move_distance_m", c->move_distance_m);
        BP_FUZZ_POS(c->move_max_speed_m_s);
        BP_FUZZ_POS(c->move_max_accel_m_s2);
        BP_FUZZ_NONNEG(c->move_max_jerk_m_s3);
        BP_FUZZ_NONNEG(c->move_start_s);
    }
    if (c->motion != BP_BASE_SINE)
        bp_fuzz_need(c->type == BP_MODEL_LINEAR || c->type == BP_MODEL_DELAYED ||
                     c->type == BP_MODEL_COUPLED, "base.motion on a model without base",
                     (double)c->type);
    if (c->type == BP_MODEL_LINEAR && c->motion == BP_BASE_SINE) {
        BP_FUZZ_NONNEG(c->amplitude_m);
        BP_FUZZ_POS(c->frequency_hz);
        BP_FUZZ_NONNEG(c->decay_1_s);
    } else if (c->type != BP_MODEL_LINEAR) {
        /* every other model hangs the pendulum mass on the cable */
        bp_fuzz_need(c->enabled, "pendulum.enabled", c->enabled);
        BP_FUZZ_POS(c->mass_kg);
        BP_FUZZ_POS(c->EA_N);
        BP_FUZZ_POS(c->cable_density_kg_m3);
        BP_FUZZ_POS(c->area_m2);
    }
    if (c->type == BP_MODEL_AXIAL)
        for (int i = 0; i < c->n_stations; ++i)
            bp_fuzz_need(c->stations_m[i] >= 0 && c->stations_m[i] <= c->length_m,
                         "stations_m[i]", c->stations_m[i]);
}

BP_FUZZ_FN void bp_fuzz_check_table(const bp_table *t, const char *what)
{
    for (long r = 0; r < t->nrows; ++r)
        for (int c = 0; c < t->ncols; ++c) {
            double v = bp_table_at(t, r, c);
            if (!isfinite(v))
                bp_fuzz_fail("%s: row %ld, column %s = %g after a successful run", what, r,
                             t->names[c], v);
        }
}

/* The flexural eigenset of an accepted case, as `bpsim modes` computes it: must be
 * computable (or refused) and finite.  n is capped by the caller to keep inputs fast. */
BP_FUZZ_FN void bp_fuzz_check_flexmodes(const bp_case *c, int n)
{
    bp_flexmodes *m = NULL;
    int rc;
    if (!c->nondimensional && !isfinite(c->EI_Nm2))
        return;
    bp_flex_params fp;
    bp_case_flex_params(c, 1, 0, &fp);
    rc = bp_flexmodes_create(&fp, n, &m);
    if (rc)   /* `bpsim modes` reports "the eigenset could not be computed" (exit 3) */
        return;
    for (int j = 0; j < m->n; ++j) {
        double v[] = {m->w_tilde[j], m->omega_rad_s[j], m->kappa[j], m->psi_tip[j],
                      m->Njj_kg[j], m->Nbj_kg[j], m->Y_m[j]};
        for (size_t i = 0; i < sizeof v / sizeof v[0]; ++i)
            if (!isfinite(v[i]))
                bp_fuzz_fail("flexmodes: mode %d field %zu = %g", j + 1, i, v[i]);
        if (!(m->omega_rad_s[j] > 0) || (j && !(m->omega_rad_s[j] > m->omega_rad_s[j - 1])))
            bp_fuzz_fail("flexmodes: omega_%d = %g not positive ascending", j + 1,
                         m->omega_rad_s[j]);
    }
    bp_flexmodes_free(m);
}

/* Case echo as one string (for comparing two ways of building the same case). */
BP_FUZZ_FN void bp_fuzz_echo_cb(void *user, const char *section, const char *key,
                            const char *value)
{
    FILE *f = user;
    fprintf(f, "%s.%s=%s\n", section, key, value);
}

BP_FUZZ_FN char *bp_fuzz_echo(const bp_case *c)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    if (!m)
        return NULL;
    bp_case_echo(c, bp_fuzz_echo_cb, m);
    fclose(m);
    return buf;
}

/* A small byte reader (libFuzzer's FuzzedDataProvider, in C): reads past the end give 0. */
typedef struct {
    const uint8_t *p;
    size_t n;
} bp_fuzz_bytes;

BP_FUZZ_FN unsigned bp_fuzz_u8(bp_fuzz_bytes *b)
{
    if (!b->n)
        return 0;
    b->n--;
    return *b->p++;
}

BP_FUZZ_FN unsigned bp_fuzz_u16(bp_fuzz_bytes *b)
{
    unsigned hi = bp_fuzz_u8(b);
    return (hi << 8) | bp_fuzz_u8(b);
}

/* uniform in [0, 1] from 16 bits */
BP_FUZZ_FN double bp_fuzz_unit(bp_fuzz_bytes *b) { return bp_fuzz_u16(b) / 65535.0; }

/* The base case every --set and run target starts from: the paper's beam-pendulum with a
 * cable and an axial bar, so every model type can be selected by one override. */
static const char bp_fuzz_base_ini[] =
    "[beam]\n"
    "EI_Nm2 = 57.4\n"
    "length_m = 5\n"
    "mass_per_length_kg_m = 0.7\n"
    "[pendulum]\n"
    "mass_kg = 0.07\n"
    "length_m = 5\n"
    "g_m_s2 = 9.81\n"
    "[cable]\n"
    "EA_N = 44.5\n"
    "density_kg_m3 = 1100\n"
    "area_m2 = 7.0686e-6\n"
    "modes = 6\n"
    "[axial]\n"
    "E_Pa = 2.0e11\n"
    "density_kg_m3 = 7850\n"
    "modes = 6\n"
    "stations_m = 1.25, 3.75\n"
    "[base]\n"
    "amplitude_m = 0.01\n"
    "frequency_hz = 0.4\n"
    "decay_1_s = 0.3\n"
    "[model]\n"
    "type = linear\n"
    "flex_modes = 4\n"
    "[solver]\n"
    "rtol = 1e-6\n"
    "atol = 1e-10\n"
    "t_end_s = 0.05\n"
    "max_steps = 2000\n"
    "[output]\n"
    "dt_s = 0.01\n"
    "shape_points = 11\n";

/* The base case file, written once per process (memfd or temporary file, kept open). */
BP_FUZZ_FN const char *bp_fuzz_base_path(void)
{
    static char path[256];
    static int fd = -1;
    if (fd < 0) {
        int is_tmp;
        fd = bp_fuzz_file((const uint8_t *)bp_fuzz_base_ini, sizeof bp_fuzz_base_ini - 1,
                          path, sizeof path, &is_tmp);
        if (fd < 0)
            bp_fuzz_fail("cannot create the base case file");
    }
    return path;
}

/* The base case, loaded once per process from bp_fuzz_base_path(). */
BP_FUZZ_FN const bp_case *bp_fuzz_base_case(void)
{
    static bp_case base;
    static int have_base = 0;
    if (!have_base) {
        bp_case_error err;
        if (bp_case_load(bp_fuzz_base_path(), 0, NULL, 0, &base, &err)) {
            bp_case_error_print(&err, stderr);
            bp_fuzz_fail("the base case does not load");
        }
        have_base = 1;
    }
    return &base;
}

#endif /* BP_FUZZ_COMMON_C */
