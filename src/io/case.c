/* case.c - case files (libinih), --set overrides and validation (case.h).
 *
 * One table lists every key: its section, type, unit, default, allowed range and help.
 * The parser, the override grammar, the validator, `bpsim keys` and the README's
 * case-file reference all come from it, so a key cannot be documented in one place and
 * behave differently in another.
 *
 * Lines: libinih (ini_parse_stream) keeps the grammar - sections, key = value, the
 * inline comment " ;", its error line numbers - but Debian builds it with INI_MAX_LINE =
 * 200 and without INI_HANDLER_LINENO.  So the reader below reads every physical line in
 * full itself (any length), counts it, and hands libinih one line per physical line:
 * blank for a comment line, the line itself when it fits, and for a longer key line the
 * same line reduced (inline comment and white space removed; the value kept aside and
 * given to the handler in place of an empty one), so that sections, duplicate keys and
 * every error keep their meaning and their line numbers. */
#include "io/case.h"
#include "io/status.h"
#include "modes/gravmodes.h"

#include "excite/base.h"
#include "excite/motion.h"
#include "excite/record.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <sys/stat.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

typedef enum { K_DOUBLE, K_INT, K_LONG, K_BOOL, K_ENUM, K_LIST, K_STRING } key_type;

typedef struct {
    const char *section, *key;
    key_type type;
    size_t offset;        /* field in bp_case                                     */
    size_t count_offset;  /* K_LIST: the int holding the list length              */
    double lo, hi;        /* allowed range                                        */
    int lo_open, hi_open; /* 1: bound excluded                                    */
    int allow_inf;        /* "inf" accepted (means "never" / "no limit")          */
    const char *const *names; /* K_ENUM: value names, in enum order, NULL-ended;   */
                              /* K_INT: the only values allowed, NULL-ended      */
    const char *unit, *help;
} key_def;

static const char *const model_names[] = {"linear", "cable", "axial", "delayed", "coupled",
                                          NULL};
static const char *const method_names[] = {"bdf", "adams", "exact", "erk", "auto", NULL};
static const char *const ls_names[] = {"auto", "dense", "klu", NULL};
static const char *const erk_order_values[] = {"4", "6", "8", NULL};
static const char *const errnorm_names[] = {"component", "response", NULL};
static const char *const erk_pair8_names[] = {"prince-dormand", "fehlberg", NULL};
static const char *const init_names[] = {"comoving", "rest", NULL};
static const char *const cable_model_names[] = {"rigid", "spring", "distributed", NULL};
static const char *const swing_names[] = {"prescribed", NULL};
static const char *const angle_names[] = {"theta", "phi", NULL};
static const char *const motion_names[] = {"sine", "record", "move", NULL};
static const char *const recfmt_names[] = {"auto", "csv", "at2", NULL};
static const char *const quantity_names[] = {"acceleration", "velocity", "displacement", NULL};
static const char *const baseline_names[] = {"none", "linear", "quadratic", NULL};
static const char *const gravity_names[] = {"none", "hanging", "standing", NULL};

#define F(x) offsetof(bp_case, x)
#define POS(lo, hi) lo, hi, 1, 0, 0
#define RANGE(lo, hi) lo, hi, 0, 0, 0
static const key_def keys[] = {
    {"beam", "EI_Nm2", K_DOUBLE, F(EI_Nm2), 0, POS(0, 1e12), NULL, "N m^2",
     "flexural stiffness EbIb"},
    {"beam", "length_m", K_DOUBLE, F(length_m), 0, POS(0, 1e4), NULL, "m", "beam length lb"},
    {"beam", "mass_per_length_kg_m", K_DOUBLE, F(mass_per_length_kg_m), 0, POS(0, 1e6), NULL,
     "kg/m", "beam mass per unit length mb"},
    {"beam", "kappa_o", K_DOUBLE, F(kappa_o), 0, RANGE(0.01, 100), NULL, "-",
     "wave-number parameter lb (mb omega_o^2/EbIb)^(1/4); with the physical set given it "
     "sets EI_Nm2, otherwise (with mu_r) it replaces it for `modes`"},
    {"beam", "mu_r", K_DOUBLE, F(mu_r), 0, RANGE(1e-3, 1e9), NULL, "-",
     "mass ratio mb lb/mp; with the physical set given it sets pendulum.mass_kg"},
    {"beam", "damping_ratio", K_DOUBLE, F(damping_ratio), 0, 0, 1, 0, 1, 0, NULL, "-",
     "modal damping ratio of every flexural mode (relative to the base)"},
    {"beam", "gravity", K_ENUM, F(gravity), 0, RANGE(0, 2), gravity_names, "-",
     "the beam's own weight (docs/gravity.md): hanging from the moving support (tension "
     "mp g + mb g (lb - x)), standing on it (the same as compression; refused when it "
     "buckles), none (the paper's weightless beam, closed-form modes)"},
    {"pendulum", "mass_kg", K_DOUBLE, F(mass_kg), 0, POS(0, 1e9), NULL, "kg",
     "pendulum mass mp"},
    {"pendulum", "length_m", K_DOUBLE, F(cable_length_m), 0, POS(0, 1e4), NULL, "m",
     "cable length lc (pendulum frequency omega_o = sqrt(g/lc))"},
    {"pendulum", "g_m_s2", K_DOUBLE, F(g_m_s2), 0, POS(0, 1e3), NULL, "m/s^2",
     "acceleration of gravity g"},
    {"pendulum", "enabled", K_BOOL, F(enabled), 0, RANGE(0, 1), NULL, "-",
     "false: the lone beam (paper Fig. 5)"},
    {"cable", "EA_N", K_DOUBLE, F(EA_N), 0, POS(0, 1e12), NULL, "N",
     "cable axial stiffness EcAc"},
    {"cable", "density_kg_m3", K_DOUBLE, F(cable_density_kg_m3), 0, POS(0, 1e5), NULL,
     "kg/m^3", "cable density rho_c"},
    {"cable", "area_m2", K_DOUBLE, F(area_m2), 0, POS(0, 1.0), NULL, "m^2",
     "cable cross-section Ac"},
    {"cable", "modes", K_INT, F(cable_modes), 0, RANGE(1, 5000), NULL, "-",
     "cable extensional modes kept"},
    {"cable", "paper_projection", K_BOOL, F(paper_projection), 0, RANGE(0, 1), NULL, "-",
     "true: the printed Eq. (26) projection without the mass term (reproduces the paper's "
     "artefact, docs/models.md §4)"},
    {"cable", "model", K_ENUM, F(cable_model), 0, RANGE(0, 2), cable_model_names, "-",
     "cable level of the coupled model: rigid | spring | distributed"},
    {"cable", "segments", K_INT, F(segments), 0, RANGE(1, 10000), NULL, "-",
     "segments of the distributed (lumped-mass) cable"},
    {"cable", "damping_ratio", K_DOUBLE, F(cable_damping_ratio), 0, 0, 1, 0, 1, 0, NULL, "-",
     "modal damping ratio of the cable modes"},
    {"axial", "E_Pa", K_DOUBLE, F(axial_E_Pa), 0, POS(0, 1e13), NULL, "Pa",
     "beam Young's modulus Eb (Ab = mb/rho_b)"},
    {"axial", "density_kg_m3", K_DOUBLE, F(axial_density_kg_m3), 0, POS(0, 1e5), NULL,
     "kg/m^3", "beam density rho_b"},
    {"axial", "modes", K_INT, F(axial_modes), 0, RANGE(1, 5000), NULL, "-",
     "coupled beam-cable extensional modes kept"},
    {"axial", "stations_m", K_LIST, F(stations_m), F(n_stations), RANGE(0, 1e4), NULL, "m",
     "extra beam stations x for T_b output (comma-separated)"},
    {"axial", "damping_ratio", K_DOUBLE, F(axial_damping_ratio), 0, 0, 1, 0, 1, 0, NULL, "-",
     "modal damping ratio of the extensional modes"},
    {"base", "amplitude_m", K_DOUBLE, F(amplitude_m), 0, RANGE(0, 1e3), NULL, "m",
     "base amplitude a_b"},
    {"base", "frequency_hz", K_DOUBLE, F(frequency_hz), 0, POS(0, 1e4), NULL, "Hz",
     "base frequency Omega_b (omega_b = 2 pi Omega_b)"},
    {"base", "decay_1_s", K_DOUBLE, F(decay_1_s), 0, RANGE(0, 1e4), NULL, "1/s",
     "base decay rate zeta_b"},
    {"base", "duration_s", K_DOUBLE, F(duration_s), 0, 0, INFINITY, 1, 0, 1, NULL, "s",
     "t_s: the base stops (f = 0) from then on; inf = never"},
    {"base", "initial_state", K_ENUM, F(initial_state), 0, RANGE(0, 1), init_names, "-",
     "comoving: structure starts moving rigidly with the base (reproduces the paper's "
     "figures); rest: Eq. (18) as printed, at rest while the base starts at a_b omega_b"},
    {"base", "motion", K_ENUM, F(motion), 0, RANGE(0, 2), motion_names, "-",
     "sine: the paper's Eq. (20) (amplitude_m ... duration_s); record: a ground-motion "
     "record (record_*); move: a point-to-point move (move_*); docs/base-motion.md"},
    {"base", "record_file", K_STRING, F(record_file), 0, RANGE(0, 0), NULL, "-",
     "record: the record file, relative to the case file's directory"},
    {"base", "record_format", K_ENUM, F(record_format), 0, RANGE(0, 2), recfmt_names, "-",
     "record: auto (by extension: .csv/.txt, .at2/.vt2/.dt2) | csv (time_s,value) | at2 "
     "(PEER NGA: NPTS=, DT= in line 4, then the values)"},
    {"base", "record_quantity", K_ENUM, F(record_quantity), 0, RANGE(0, 2), quantity_names, "-",
     "record: what the values are; acceleration linear between samples, velocity linear "
     "between samples, displacement the not-a-knot cubic spline"},
    {"base", "record_scale", K_DOUBLE, F(record_scale), 0, RANGE(-1e6, 1e6), NULL, "SI/unit",
     "record: factor from the record's units to SI, not 0 (auto: 9.80665 for an AT2 "
     "acceleration record, in g; 1 otherwise); the scaled record must stay within |f''| <= "
     "1e6 m/s^2, |f'| <= 1e4 m/s, |f| <= 1e4 m"},
    {"base", "baseline", K_ENUM, F(baseline), 0, RANGE(0, 2), baseline_names, "-",
     "record: drift correction, the least-squares displacement trend whose f'' is linear "
     "(linear) or quadratic (quadratic) in t, removed from the acceleration"},
    {"base", "record_pad_s", K_DOUBLE, F(record_pad_s), 0, RANGE(0, 1e6), NULL, "s",
     "record: zero acceleration after the record; solver.t_end_s, when not given, is the "
     "record's end plus this"},
    {"base", "move_distance_m", K_DOUBLE, F(move_distance_m), 0, RANGE(-1e4, 1e4), NULL, "m",
     "move: the support's travel (signed, not 0)"},
    {"base", "move_max_speed_m_s", K_DOUBLE, F(move_max_speed_m_s), 0, POS(0, 1e4), NULL,
     "m/s", "move: speed limit"},
    {"base", "move_max_accel_m_s2", K_DOUBLE, F(move_max_accel_m_s2), 0, POS(0, 1e6), NULL,
     "m/s^2", "move: acceleration limit"},
    {"base", "move_max_jerk_m_s3", K_DOUBLE, F(move_max_jerk_m_s3), 0, RANGE(0, 1e9), NULL,
     "m/s^3", "move: jerk limit (S-curve); 0 = none (trapezoidal velocity profile)"},
    {"base", "move_start_s", K_DOUBLE, F(move_start_s), 0, RANGE(0, 1e6), NULL, "s",
     "move: when the move starts (before solver.t_end_s)"},
    {"model", "type", K_ENUM, F(type), 0, RANGE(0, 4), model_names, "-",
     "linear | cable | axial | delayed | coupled"},
    {"model", "flex_modes", K_INT, F(flex_modes), 0, RANGE(1, 200), NULL, "-",
     "beam-pendulum flexural modes kept"},
    {"model", "paper_nb", K_BOOL, F(paper_nb), 0, RANGE(0, 1), NULL, "-",
     "true: N_bj of Eq. (16) as printed, which omits the pendulum's inertia mp Y_j"},
    {"model", "axial", K_BOOL, F(axial_on), 0, RANGE(0, 1), NULL, "-",
     "delayed/coupled: also integrate the beam's extensional modes"},
    {"model", "swing", K_ENUM, F(swing_amplitude_rad), 0, RANGE(0, 0), swing_names, "-",
     "cable/axial models: pendulum swing phi(t) = phi_mx sin(omega_o t) (prescribed)"},
    {"model", "swing_amplitude_rad", K_DOUBLE, F(swing_amplitude_rad), 0, RANGE(0, 3.2),
     NULL, "rad", "phi_mx of the prescribed swing"},
    {"model", "delay_s", K_DOUBLE, F(delay_s), 0, RANGE(0, 1e3), NULL, "s",
     "Dt of the delayed cable tension (0 = undelayed)"},
    {"model", "delayed_angle", K_ENUM, F(delayed_angle), 0, RANGE(0, 1), angle_names, "-",
     "delayed model: the angle in Fc = mp lc angle'^2 and dQ = dTc angle: theta = (yp - wL)/lc, "
     "the cable's own angle (default), or phi = yp/lc as printed in Eq. (30b)"},
    {"model", "initial_angle_rad", K_DOUBLE, F(initial_angle_rad), 0, -M_PI, M_PI, 1, 1, 0,
     NULL, "rad",
     "cable angle theta from the vertical at t = 0 (positive toward +x), the beam "
     "undeformed, the mass moving with the pivot unless initial_rate_rad_s. Coupled model: "
     "exact geometry, an elastic cable starts stretched for its quasi-static tension "
     "(docs/coupled-model.md); linear and delayed: the mass displaced by lc sin(theta) "
     "projected on the modes (the delayed model's cable starts unstretched); cable, axial "
     "models: 0 only"},
    {"model", "initial_rate_rad_s", K_DOUBLE, F(initial_rate_rad_s), 0, RANGE(-1e3, 1e3), NULL,
     "rad/s", "theta' at t = 0, about the pivot (linear and delayed: the mass moving at lc "
     "cos(theta) theta' relative to the beam). Cable, axial models: 0 only"},
    {"solver", "method", K_ENUM, F(method), 0, RANGE(0, 4), method_names, "-",
     "bdf | adams | exact (closed form, linear model only) | erk (explicit Runge-Kutta, "
     "ARKODE ERKStep: the non-stiff runs) | auto (erk or bdf per run from the estimated "
     "step counts, docs/solvers.md)"},
    {"solver", "erk_order", K_INT, F(erk_order), 0, RANGE(4, 8), erk_order_values, "-",
     "order of the erk method's Runge-Kutta pair: 8 (solver.erk_pair8), 6 (Verner 8-5-6) "
     "or 4 (Zonneveld 5-3-4)"},
    {"solver", "erk_pair8", K_ENUM, F(erk_pair8), 0, RANGE(0, 1), erk_pair8_names, "-",
     "prince-dormand | fehlberg: the erk method's order-8 pair, Prince-Dormand RK8(7)13M "
     "or ARKODE's Fehlberg 13-7-8 (docs/solvers.md)"},
    {"solver", "linear_solver", K_ENUM, F(linear_solver), 0, RANGE(0, 2), ls_names, "-",
     "auto | dense | klu (BDF's Newton systems; auto picks by size)"},
    {"solver", "rtol", K_DOUBLE, F(rtol), 0, RANGE(1e-14, 1.0), NULL, "-",
     "CVODE relative tolerance"},
    {"solver", "atol", K_DOUBLE, F(atol), 0, POS(0, 1.0), NULL, "m (modal units)",
     "CVODE absolute tolerance"},
    {"solver", "error_norm", K_ENUM, F(error_norm), 0, RANGE(0, 1), errnorm_names, "-",
     "component | response: the step's error measured per coordinate, rtol |y_i| + atol "
     "(the integrators' standard), or relative to the size of the response, rtol "
     "max(|y_i|, S_g) + atol with S_g the running maximum of the coordinate's group "
     "(docs/solvers.md)"},
    {"solver", "t_end_s", K_DOUBLE, F(t_end_s), 0, POS(0, 1e6), NULL, "s", "end of the run"},
    {"solver", "max_steps", K_LONG, F(max_steps), 0, RANGE(1, 1e12), NULL, "-",
     "CVODE step limit per output interval"},
    {"solver", "max_step_s", K_DOUBLE, F(max_step_s), 0, 0, INFINITY, 0, 1, 0, NULL, "s",
     "largest CVODE step (0 = no limit)"},
    {"output", "dt_s", K_DOUBLE, F(dt_s), 0, POS(0, 1e6), NULL, "s",
     "history output interval"},
    {"output", "snapshots_s", K_LIST, F(snapshots_s), F(n_snapshots), RANGE(0, 1e6), NULL, "s",
     "times of the beam-shape snapshots (comma-separated, paper Fig. 6; at most 64 "
     "values); times after solver.t_end_s are dropped with a warning"},
    {"output", "shape_points", K_INT, F(shape_points), 0, RANGE(2, 100000), NULL, "-",
     "points along the beam in shapes.csv and snapshots.csv"},
};
#undef F
#define N_KEYS (sizeof keys / sizeof keys[0])
_Static_assert(N_KEYS <= BP_MAX_KEYS, "bp_case.given holds a flag per key");

/* Which keys were given, and where, so that duplicates, requirements and consistency
 * errors can name the line. */
typedef struct {
    bp_case *c;
    bp_case_error *err;
    const char *file;
    int line;
    int given_line[N_KEYS];
    int failed;
    FILE *fp;
    char *buf;            /* the physical line (getline)                              */
    size_t cap;
    char *long_value;     /* value of the current line when too long for libinih      */
    char section[64];     /* the current section, for the messages of the reader      */
} parse_ctx;

__attribute__((format(printf, 6, 7)))
static void set_err(bp_case_error *err, const char *file, int line, const char *key,
                    const char *value, const char *fmt, ...)
{
    snprintf(err->file, sizeof err->file, "%s", file ? file : "");
    err->line = line;
    snprintf(err->key, sizeof err->key, "%s", key ? key : "");
    snprintf(err->value, sizeof err->value, "%s", value ? value : "");
    if (value && strlen(value) >= sizeof err->value)   /* a long list: say it is cut */
        memcpy(err->value + sizeof err->value - 4, "...", 4);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err->message, sizeof err->message, fmt, ap);
    va_end(ap);
}

void bp_case_defaults(bp_case *c)
{
    memset(c, 0, sizeof *c);
    c->EI_Nm2 = c->length_m = c->mass_per_length_kg_m = NAN;
    c->kappa_o = c->mu_r = NAN;
    c->mass_kg = c->cable_length_m = NAN;
    c->g_m_s2 = 9.81;
    c->enabled = 1;
    c->EA_N = c->cable_density_kg_m3 = NAN;
    c->area_m2 = 7.0686e-6;          /* 3 mm cord, docs/models.md §1 (assumed) */
    c->cable_modes = 25;
    c->cable_model = BP_CABLE_SPRING;
    c->segments = 20;
    c->axial_E_Pa = 2.0e11;          /* steel, docs/models.md §1 (assumed) */
    c->axial_density_kg_m3 = 7850.0;
    c->axial_modes = 20;
    c->amplitude_m = c->frequency_hz = NAN;
    c->decay_1_s = 0.0;
    c->duration_s = INFINITY;
    c->initial_state = BP_INIT_COMOVING;
    c->motion = BP_BASE_SINE;
    c->record_scale = NAN;
    c->move_distance_m = c->move_max_speed_m_s = c->move_max_accel_m_s2 = NAN;
    c->type = BP_MODEL_LINEAR;
    c->flex_modes = 10;
    c->gravity = BP_GRAVITY_HANGING;   /* docs/gravity.md §1 */
    c->swing_amplitude_rad = 1.0;
    c->method = BP_METHOD_BDF;
    c->linear_solver = BP_LS_AUTO;
    c->error_norm = BP_ERRNORM_COMPONENT;
    c->erk_order = 8;
    c->erk_pair8 = BP_ERK8_PRINCE_DORMAND;
    c->rtol = 1e-8;
    c->atol = 1e-12;
    c->t_end_s = 20.0;
    c->max_steps = 100000000L;
    c->dt_s = 0.01;
    c->shape_points = 201;
}

static const key_def *find_key(const char *section, const char *key, int *index)
{
    for (size_t i = 0; i < N_KEYS; ++i)
        if (!strcmp(keys[i].section, section) && !strcmp(keys[i].key, key)) {
            if (index) *index = (int)i;
            return &keys[i];
        }
    return NULL;
}

static int section_known(const char *section)
{
    for (size_t i = 0; i < N_KEYS; ++i)
        if (!strcmp(keys[i].section, section))
            return 1;
    return 0;
}

static void range_text(const key_def *k, char *buf, size_t len)
{
    if (k->type == K_BOOL) {
        snprintf(buf, len, "true | false");
    } else if (k->type == K_STRING) {
        snprintf(buf, len, "a file name");
    } else if (k->type == K_ENUM || (k->type == K_INT && k->names)) {
        size_t o = 0;
        buf[0] = 0;
        for (int i = 0; k->names[i] && o < len; ++i)
            o += (size_t)snprintf(buf + o, len - o, "%s%s", i ? " | " : "", k->names[i]);
    } else {
        char hi[32];
        if (isinf(k->hi)) snprintf(hi, sizeof hi, "inf");
        else snprintf(hi, sizeof hi, "%g", k->hi);
        int unitless = !strcmp(k->unit, "-");
        snprintf(buf, len, "%s%g, %s%s%s%s%s", k->lo_open ? "(" : "[", k->lo, hi,
                 (k->hi_open || isinf(k->hi)) && !k->allow_inf ? ")" : "]",
                 unitless ? "" : " ", unitless ? "" : k->unit,
                 k->type == K_LIST ? ", comma-separated" : "");
    }
}

/* Parse one number strictly: the whole token, finite unless inf is allowed. */
/* Returns 0, -1 (not a number, NaN, or inf where not allowed) or 1 (a number beyond what
 * a double holds: overflow or underflow, e.g. 1e400, 1e-400). */
static int parse_number(const char *s, int allow_inf, double *out)
{
    while (isspace((unsigned char)*s)) ++s;
    if (!*s) return -1;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    while (isspace((unsigned char)*end)) ++end;
    if (*end) return -1;
    if (errno == ERANGE) return 1;
    if (isnan(v)) return -1;
    if (isinf(v) && !allow_inf) return -1;
    *out = v;
    return 0;
}

static int in_range(const key_def *k, double v)
{
    if (isinf(v) && v > 0 && k->allow_inf) return 1;
    if (k->lo_open ? !(v > k->lo) : !(v >= k->lo)) return 0;
    if (k->hi_open ? !(v < k->hi) : !(v <= k->hi)) return 0;
    return 1;
}

/* Where a value being assigned came from, for its error messages: the file (or --set)
 * and line, the key's full name "section.key" and its allowed range as text. */
typedef struct {
    const char *file;
    int line;
    const char *full, *range;
    bp_case_error *err;
} assign_ctx;

/* K_STRING: value (shorter than BP_MAX_PATH) into the BP_MAX_PATH bytes at field,
 * zero-padded.  Returns 0, or 2 with err filled. */
static int assign_string(const assign_ctx *a, const char *value, char *field)
{
    size_t n = strlen(value);
    if (n >= BP_MAX_PATH) {
        set_err(a->err, a->file, a->line, a->full, value, "too long (%zu characters; at most %d)",
                n, BP_MAX_PATH - 1);
        return BP_ERR_INPUT;
    }
    memset(field, 0, BP_MAX_PATH);
    memcpy(field, value, n);
    return 0;
}

/* K_BOOL: true/yes/on/1 or false/no/off/0 (any case) into the int at field.  Returns 0,
 * or 2 with err filled. */
static int assign_bool(const assign_ctx *a, const char *value, int *field)
{
    const char *t[] = {"true", "yes", "on", "1"}, *f[] = {"false", "no", "off", "0"};
    for (int i = 0; i < 4; ++i) {
        if (!strcasecmp(value, t[i])) { *field = 1; return 0; }
        if (!strcasecmp(value, f[i])) { *field = 0; return 0; }
    }
    set_err(a->err, a->file, a->line, a->full, value, "not a boolean (allowed: %s)", a->range);
    return BP_ERR_INPUT;
}

/* K_ENUM: the index of value among k->names (any case) into the int at field (swing
 * has one value: nothing is stored).  Returns 0, or 2 with err filled. */
static int assign_enum(const assign_ctx *a, const key_def *k, const char *value, int *field)
{
    for (int i = 0; k->names[i]; ++i)
        if (!strcasecmp(value, k->names[i])) {
            if (k->names != swing_names)
                *field = i;
            return 0;
        }
    set_err(a->err, a->file, a->line, a->full, value, "unknown value (allowed: %s)", a->range);
    return BP_ERR_INPUT;
}

/* K_LIST: comma-separated numbers, each in k's range, strictly ascending, at most
 * BP_MAX_LIST, into arr[] and their count into *count (left alone on an error).  Returns
 * 0, or 2 with err filled. */
static int assign_list(const assign_ctx *a, const key_def *k, const char *value, double *arr,
                       int *count)
{
    int n = 0, rc = 0, prc;
    char msg[512];
    char *buf = strdup(value);   /* any length: the limits are BP_MAX_LIST values */
    if (!buf) {                  /* and, in a file, BP_MAX_LINE characters        */
        set_err(a->err, a->file, a->line, a->full, "", "no memory for the list%s", "");
        return BP_ERR_INPUT;
    }
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok && !rc;
         tok = strtok_r(NULL, ",", &save)) {
        double v;
        if (n == BP_MAX_LIST) {
            snprintf(msg, sizeof msg, "more than %d values", BP_MAX_LIST);
            set_err(a->err, a->file, a->line, a->full, value, "%s", msg);
            rc = 2;
        } else if ((prc = parse_number(tok, 0, &v)) != 0) {
            snprintf(msg, sizeof msg, "'%.64s%s' is %s (allowed: %s)", tok,
                     strlen(tok) > 64 ? "..." : "",
                     prc > 0 ? "out of range (beyond double precision)" : "not a number",
                     a->range);
            set_err(a->err, a->file, a->line, a->full, value, "%s", msg);
            rc = 2;
        } else if (!in_range(k, v)) {
            snprintf(msg, sizeof msg, "%g is out of range (allowed: %s)", v, a->range);
            set_err(a->err, a->file, a->line, a->full, value, "%s", msg);
            rc = 2;
        } else if (n && !(v > arr[n - 1])) {
            set_err(a->err, a->file, a->line, a->full, value, "values must ascend strictly%s", "");
            rc = 2;
        } else {
            arr[n++] = v;
        }
    }
    free(buf);
    if (!rc)
        *count = n;
    return rc;
}

/* 1 when v is one of the integers written in values (NULL-ended), else 0. */
static int listed_value(const char *const *values, int v)
{
    for (int i = 0; values[i]; ++i)
        if (atoi(values[i]) == v) return 1;
    return 0;
}

/* K_DOUBLE, K_INT, K_LONG: a number in k's range (an integer for K_INT / K_LONG) into
 * the double, int or long at field.  Returns 0, or 2 with err filled. */
static int assign_number(const assign_ctx *a, const key_def *k, const char *value, char *field)
{
    double v;
    int prc = parse_number(value, k->allow_inf, &v);
    if (prc) {
        set_err(a->err, a->file, a->line, a->full, value, "%s (allowed: %s)",
                prc > 0 ? "out of range (beyond double precision)" : "not a finite number",
                a->range);
        return BP_ERR_INPUT;
    }
    if (!in_range(k, v)) {
        set_err(a->err, a->file, a->line, a->full, value, "out of range (allowed: %s)", a->range);
        return BP_ERR_INPUT;
    }
    if (k->type == K_INT || k->type == K_LONG) {
        if (v != floor(v)) {
            set_err(a->err, a->file, a->line, a->full, value, "not an integer (allowed: %s)",
                    a->range);
            return BP_ERR_INPUT;
        }
        if (k->type == K_INT && k->names && !listed_value(k->names, (int)v)) {
            set_err(a->err, a->file, a->line, a->full, value, "not an allowed value (allowed: %s)",
                    a->range);
            return BP_ERR_INPUT;
        }
        if (k->type == K_INT) *(int *)field = (int)v;
        else *(long *)field = (long)v;
    } else {
        *(double *)field = v;
    }
    return 0;
}

/* Store `value` into key k of case c (by k's type; solver.t_end_s also marks itself
 * given).  Returns 0, or 2 with err filled naming file, line, key, value and range. */
static int assign(bp_case *c, const key_def *k, const char *value, const char *file, int line,
                  bp_case_error *err)
{
    char full[128], range[256];
    snprintf(full, sizeof full, "%s.%s", k->section, k->key);
    range_text(k, range, sizeof range);
    const assign_ctx a = {file, line, full, range, err};
    char *field = (char *)c + k->offset;
    if (k->offset == offsetof(bp_case, t_end_s))
        c->t_end_given = 1;       /* a record's default end does not override it */
    switch (k->type) {
    case K_STRING: return assign_string(&a, value, field);
    case K_BOOL:   return assign_bool(&a, value, (int *)field);
    case K_ENUM:   return assign_enum(&a, k, value, (int *)field);
    case K_LIST:   return assign_list(&a, k, value, (double *)field,
                                      (int *)((char *)c + k->count_offset));
    default:       return assign_number(&a, k, value, field);
    }
}

/* libinih's scan for the end of a name, a value or a section name (ini.c,
 * find_chars_or_comment, built with INI_ALLOW_INLINE_COMMENTS and the prefix ";"): the
 * first of `chars`, or an inline comment, a ';' right after white space. */
static char *ini_scan(char *s, const char *chars)
{
    int was_space = 0;
    while (*s && (!chars || !strchr(chars, *s)) && !(was_space && *s == ';')) {
        was_space = isspace((unsigned char)*s);
        ++s;
    }
    return s;
}

static char *rstrip(char *s)
{
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1]))
        s[--n] = 0;
    return s;
}

/* Give libinih `text` (len characters) as this line. */
static char *hand(char *str, const char *text, size_t len)
{
    memcpy(str, text, len);
    str[len] = '\n';
    str[len + 1] = 0;
    return str;
}

/* Give libinih "name<sep>value" as this line. */
static char *hand_kv(char *str, const char *name, size_t nl, char sep, const char *value,
                     size_t vl)
{
    memcpy(str, name, nl);
    str[nl] = sep;
    hand(str + nl + 1, value, vl);
    return str;
}

/* Refuse the current line: "KEY = VALUE...: line too long (N characters; at most M)". */
static void line_too_long(parse_ctx *p, const char *what, const char *key, const char *value,
                          size_t n, size_t most)
{
    if (p->failed)
        return;
    char k[128], v[64];
    if (key && *key && p->section[0] && strlen(key) < 64)
        snprintf(k, sizeof k, "%s.%s", p->section, key);
    else
        snprintf(k, sizeof k, "%.40s%s", key ? key : "", key && strlen(key) > 40 ? "..." : "");
    snprintf(v, sizeof v, "%.40s%s", value ? value : "", value && strlen(value) > 40 ? "..." : "");
    set_err(p->err, p->file, p->line, k, v, "%s too long (%zu characters; at most %zu)", what,
            n, most);
    p->failed = 1;
}

/* A line longer than libinih takes (num - 2 characters and the newline). */
static char *long_line(parse_ctx *p, char *s, char *str, int num)
{
    size_t room = (size_t)num - 2;
    if (*s == '[') {
        char *e = ini_scan(s + 1, "]");
        if (*e != ']')                    /* no ']': libinih's malformed-line error */
            return hand(str, "[", 1);
        size_t n = (size_t)(e - s) + 1;   /* the rest of the line is ignored by libinih */
        if (n > room) {
            *e = 0;
            line_too_long(p, "section line", s, "", n, room);
            return hand(str, "", 0);
        }
        return hand(str, s, n);
    }
    char *e = ini_scan(s, "=:");
    if (*e != '=' && *e != ':')           /* no '=': malformed, here as in libinih */
        return hand(str, "?", 1);
    char sep = *e;
    *e = 0;
    char *name = rstrip(s), *value = e + 1, *ve = ini_scan(value, NULL);
    *ve = 0;
    while (isspace((unsigned char)*value))
        ++value;
    rstrip(value);
    size_t nl = strlen(name), vl = strlen(value), n = nl + 1 + vl;
    if (n <= room)                        /* the same line without comment and blanks */
        return hand_kv(str, name, nl, sep, value, vl);
    if (nl + 1 > room) {                  /* no key is that long: libinih must see it */
        line_too_long(p, "key name", name, value, nl, room - 1);
        return hand(str, "", 0);
    }
    if (n > BP_MAX_LINE) {
        line_too_long(p, "line", name, value, n, BP_MAX_LINE);
        return hand(str, "", 0);
    }
    /* libinih gets "name =" (it tracks the section, the handler checks the key); the
     * handler takes the value from here */
    p->long_value = strdup(value);
    if (!p->long_value) {
        if (!p->failed)
            set_err(p->err, p->file, p->line, name, "", "no memory for a %zu-character line",
                    n);
        p->failed = 1;
        return hand(str, "", 0);
    }
    return hand_kv(str, name, nl, sep, "", 0);
}

/* The reader given to ini_parse_stream: one physical line per call, counted. */
static char *counting_reader(char *str, int num, void *stream)
{
    parse_ctx *p = stream;
    free(p->long_value);
    p->long_value = NULL;
    if (num < 3 || getline(&p->buf, &p->cap, p->fp) < 0)
        return NULL;
    p->line++;
    char *s = p->buf;                     /* a NUL byte ends the line, as for fgets */
    if (p->line == 1 && !strncmp(s, "\xEF\xBB\xBF", 3))
        s += 3;                           /* UTF-8 byte-order mark (libinih skips it too) */
    /* white space around a line carries no meaning (libinih would read an indented line
     * as the continuation of the previous value); this also drops the CR of CRLF */
    while (isspace((unsigned char)*s))
        ++s;
    rstrip(s);
    if (!*s || *s == ';' || *s == '#')    /* blank or comment line: any length */
        return hand(str, "", 0);
    if (*s == '[') {                      /* the section, for the reader's messages */
        char *e = ini_scan(s + 1, "]");
        if (*e == ']')
            snprintf(p->section, sizeof p->section, "%.*s", (int)(e - s - 1), s + 1);
    }
    size_t len = strlen(s);
    if (len + 2 <= (size_t)num)
        return hand(str, s, len);
    return long_line(p, s, str, num);
}

static int on_ini_entry(void *user, const char *section, const char *name, const char *value)
{
    parse_ctx *p = user;
    if (p->failed)
        return 1;
    if (!name) /* a section header: checked on its first key, or here when empty */
        return 1;
    if (p->long_value)   /* a line too long for libinih: the reader kept its value */
        value = p->long_value;
    char full[256];
    snprintf(full, sizeof full, "%s.%s", section, name);
    if (!section_known(section)) {
        set_err(p->err, p->file, p->line, full, value,
                "unknown section [%s] (sections: beam pendulum cable axial base model "
                "solver output)", section);
        p->failed = 1;
        return 1;
    }
    int idx;
    const key_def *k = find_key(section, name, &idx);
    if (!k) {
        set_err(p->err, p->file, p->line, full, value,
                "unknown key (run `bpsim keys` for the list of keys of [%s])", section);
        p->failed = 1;
        return 1;
    }
    if (p->given_line[idx]) {
        char msg[64];
        snprintf(msg, sizeof msg, "%d", p->given_line[idx]);
        set_err(p->err, p->file, p->line, full, value, "key given twice (first at line %s)",
                msg);
        p->failed = 1;
        return 1;
    }
    p->given_line[idx] = p->line;
    p->c->given[idx] = 1;
    if (assign(p->c, k, value, p->file, p->line, p->err))
        p->failed = 1;
    return 1;
}

static int parse_assignment(const char *a, char *section, char *key, const char **value)
{
    const char *dot = strchr(a, '.'), *eq = strchr(a, '=');
    if (!dot || !eq || dot > eq || dot == a || eq == dot + 1)
        return -1;
    size_t ls = (size_t)(dot - a), lk = (size_t)(eq - dot - 1);
    if (ls >= 64 || lk >= 64)
        return -1;
    memcpy(section, a, ls);
    section[ls] = 0;
    memcpy(key, dot + 1, lk);
    key[lk] = 0;
    *value = eq + 1;
    return 0;
}

static int set_with_ctx(parse_ctx *p, const char *assignment)
{
    char section[64], key[64];
    const char *value;
    if (parse_assignment(assignment, section, key, &value)) {
        set_err(p->err, "--set", 0, assignment, "",
                "expected --set section.key=value, e.g. --set beam.EI_Nm2=57.4%s", "");
        return BP_ERR_INPUT;
    }
    int idx;
    const key_def *k = find_key(section, key, &idx);
    if (!k) {
        char full[160];
        snprintf(full, sizeof full, "%s.%s", section, key);
        set_err(p->err, "--set", 0, full, value,
                "unknown key (run `bpsim keys` for every section.key)%s", "");
        return BP_ERR_INPUT;
    }
    p->given_line[idx] = -1;   /* given on the command line */
    p->c->given[idx] = 1;
    return assign(p->c, k, value, "--set", 0, p->err);
}

int bp_case_given(const bp_case *c, const char *section, const char *key)
{
    int idx;
    return find_key(section, key, &idx) && c->given[idx];
}

int bp_case_set(bp_case *c, const char *assignment, bp_case_error *err)
{
    parse_ctx p;
    memset(&p, 0, sizeof p);
    p.c = c;
    p.err = err;
    return set_with_ctx(&p, assignment);
}

double bp_case_omega_o(const bp_case *c) { return sqrt(c->g_m_s2 / c->cable_length_m); }

double bp_case_kappa_o(const bp_case *c)
{
    if (c->nondimensional)
        return c->kappa_o;
    double w = bp_case_omega_o(c);
    return c->length_m * pow(c->mass_per_length_kg_m * w * w / c->EI_Nm2, 0.25);
}

double bp_case_mu_r(const bp_case *c)
{
    if (c->nondimensional)
        return c->mu_r;
    return c->enabled ? c->mass_per_length_kg_m * c->length_m / c->mass_kg : INFINITY;
}

void bp_case_flex_params(const bp_case *c, int pendulum, int tip_weight, bp_flex_params *fp)
{
    int with_p = pendulum && c->enabled;
    if (c->nondimensional) {
        bp_flex_params_nd_gravity(c->kappa_o, with_p ? c->mu_r : INFINITY, 1.0, c->gravity, fp);
        return;
    }
    *fp = (bp_flex_params){.EI_Nm2 = c->EI_Nm2, .length_m = c->length_m,
                           .mass_per_length_kg_m = c->mass_per_length_kg_m,
                           .mass_kg = with_p || tip_weight ? c->mass_kg : 0.0,
                           .cable_length_m = c->cable_length_m, .g_m_s2 = c->g_m_s2,
                           .pendulum = with_p, .gravity = c->gravity,
                           .tip_weight = !with_p && tip_weight && c->enabled};
}

void bp_case_cable_params(const bp_case *c, bp_cable_params *cp)
{
    *cp = (bp_cable_params){.EA_N = c->EA_N, .density_kg_m3 = c->cable_density_kg_m3,
                            .area_m2 = c->area_m2, .length_m = c->cable_length_m,
                            .mass_kg = c->mass_kg, .paper_projection = c->paper_projection};
}

void bp_case_axial_params(const bp_case *c, bp_axial_params *ap)
{
    *ap = (bp_axial_params){.bar_E_Pa = c->axial_E_Pa,
                            .bar_density_kg_m3 = c->axial_density_kg_m3,
                            .bar_mass_per_length_kg_m = c->mass_per_length_kg_m,
                            .bar_length_m = c->length_m, .cable_EA_N = c->EA_N,
                            .cable_density_kg_m3 = c->cable_density_kg_m3,
                            .cable_area_m2 = c->area_m2, .cable_length_m = c->cable_length_m,
                            .mass_kg = c->mass_kg, .paper_projection = c->paper_projection};
}

double bp_case_gamma(const bp_case *c)
{
    bp_flex_params fp;
    if (!c->nondimensional && !isfinite(c->EI_Nm2))
        return NAN;
    bp_case_flex_params(c, 1, 0, &fp);
    return fp.mass_per_length_kg_m * fp.g_m_s2 * pow(fp.length_m, 3.0) / fp.EI_Nm2;
}

double bp_case_tip_load(const bp_case *c)
{
    bp_flex_params fp;
    if (!c->nondimensional && !isfinite(c->EI_Nm2))
        return NAN;
    bp_case_flex_params(c, 1, 0, &fp);
    return fp.pendulum ? fp.mass_kg * fp.g_m_s2 * fp.length_m * fp.length_m / fp.EI_Nm2 : 0.0;
}

const char *bp_gravity_name(int gravity)
{
    return gravity >= 0 && gravity <= BP_GRAVITY_STANDING ? gravity_names[gravity] : "?";
}

static int line_of(const parse_ctx *p, const char *section, const char *key)
{
    int idx;
    return find_key(section, key, &idx) ? (p->given_line[idx] > 0 ? p->given_line[idx] : 0) : 0;
}

void bp_case_record_path(const bp_case *c, char *buf, size_t len)
{
    const char *slash = strrchr(c->path, '/');
    if (c->record_file[0] == '/' || !slash)
        snprintf(buf, len, "%s", c->record_file);
    else
        snprintf(buf, len, "%.*s/%s", (int)(slash - c->path), c->path, c->record_file);
}

double bp_case_record_scale(const bp_case *c, int fmt)
{
    if (!isnan(c->record_scale))
        return c->record_scale;
    return fmt == BP_RECFMT_AT2 && c->record_quantity == BP_QTY_ACCELERATION ? 9.80665 : 1.0;
}

/* A motion's knots must stay finite (huge values, samples 1e-300 s apart). */
static int motion_finite(const bp_motion *m)
{
    for (long k = 0; k < m->n; ++k)
        if (!isfinite(m->f_m[k]) || !isfinite(m->v_m_s[k]) || !isfinite(m->a_m_s2[k]) ||
            !isfinite(m->j_m_s3[k]))
            return 0;
    return isfinite(m->peak_v_m_s) && isfinite(m->peak_a_m_s2);
}

/* The bounds of a scaled record's motion at its samples: the ranges of the move keys
 * (base.move_max_accel_m_s2, move_max_speed_m_s, move_distance_m), docs/base-motion.md
 * §1.  A record beyond them is a wrong scale or quantity, not a motion to integrate (the
 * error weights overflow long before the motion does). */
#define REC_MAX_ACC_M_S2 1e6
#define REC_MAX_VEL_M_S 1e4
#define REC_MAX_DISP_M 1e4

/* The first knot of a finite motion beyond a bound: the quantity, its unit, value and
 * time in *what, *unit, *v, *t; returns 1 (acceleration), 2 (velocity), 3
 * (displacement), or 0 when every knot is within the bounds. */
static int motion_beyond(const bp_motion *m, const char **what, const char **unit,
                         double *v, double *t)
{
    for (long k = 0; k < m->n; ++k) {
        double q[3] = {m->a_m_s2[k], m->v_m_s[k], m->f_m[k]};
        static const double lim[3] = {REC_MAX_ACC_M_S2, REC_MAX_VEL_M_S, REC_MAX_DISP_M};
        static const char *const name[3] = {"acceleration f''", "velocity f'",
                                            "displacement f"};
        static const char *const units[3] = {"m/s^2", "m/s", "m"};
        for (int i = 0; i < 3; ++i)
            if (fabs(q[i]) > lim[i]) {
                *what = name[i];
                *unit = units[i];
                *v = q[i];
                *t = m->t_s[k];
                return i + 1;
            }
    }
    return 0;
}

/* The record's scaled motion: finite and within the bounds above (errors name the record
 * file, the scale and the quantity); returns 0 or BP_ERR_INPUT. */
static int check_record_motion(parse_ctx *p, const char *path, const bp_motion *m,
                               double scale)
{
    bp_case *c = p->c;
    if (!motion_finite(m)) {
        set_err(p->err, path, 0, "base.record_file", c->record_file, "%s", "the scaled "
                "record's motion is not finite (values too large for base.record_scale, or "
                "samples too close in time)");
        return BP_ERR_INPUT;
    }
    const char *what, *unit;
    double v, t;
    int beyond = motion_beyond(m, &what, &unit, &v, &t);
    if (!beyond)
        return 0;
    set_err(p->err, path, 0, "base.record_file", c->record_file, "the scaled record's %s = "
            "%g %s at t = %g s is out of range (allowed: |f''| <= %g m/s^2, |f'| <= %g m/s, "
            "|f| <= %g m at the samples, the ranges of the move keys): check "
            "base.record_scale = %g, base.record_quantity = %s%s", what, v, unit, t,
            REC_MAX_ACC_M_S2, REC_MAX_VEL_M_S, REC_MAX_DISP_M, scale,
            quantity_names[c->record_quantity], beyond == 3 && c->baseline ==
            BP_BASELINE_NONE && c->record_quantity != BP_QTY_DISPLACEMENT ?
            " and the drift (base.baseline)" : "");
    return BP_ERR_INPUT;
}

/* base.motion = record: read the record (errors name its file and line), check that its
 * scaled, integrated motion is finite and in range, and end the run at its end +
 * record_pad_s unless solver.t_end_s was given. */
static int validate_record(parse_ctx *p)
{
    bp_case *c = p->c;
    int line = line_of(p, "base", "record_file");
    if (!c->record_file[0]) {
        set_err(p->err, p->file, line_of(p, "base", "motion"), "base.record_file", "",
                "missing required key (base.motion = record needs the record file)%s", "");
        return BP_ERR_INPUT;
    }
    char path[BP_MAX_PATH + 1100];
    bp_record r;
    bp_record_error e;
    int rc = bp_base_read_record(c, path, sizeof path, &r, &e);
    if (rc) {
        set_err(p->err, path, e.line, "base.record_file", c->record_file, "%s",
                rc < 0 ? "no memory for the record" : e.message);
        return BP_ERR_INPUT;
    }
    double scale = bp_case_record_scale(c, r.format);   /* already applied by the read */
    if (scale == 0.0) {
        bp_record_free(&r);
        set_err(p->err, p->file, line_of(p, "base", "record_scale"), "base.record_scale", "0",
                "a zero scale is no motion (allowed: nonzero in [-1e6, 1e6] SI/unit)%s", "");
        return BP_ERR_INPUT;
    }
    bp_motion *m = NULL;
    rc = bp_motion_from_samples(r.n, r.t_s, r.value, (bp_record_quantity)c->record_quantity,
                                (bp_baseline)c->baseline, &m);
    double end = r.t_s[r.n - 1];
    bp_record_free(&r);
    if (rc) {
        set_err(p->err, path, 0, "base.record_file", c->record_file, "%s",
                "no memory for the record");
        return BP_ERR_INPUT;
    }
    rc = check_record_motion(p, path, m, scale);
    bp_motion_free(m);
    if (rc)
        return rc;
    if (!c->t_end_given) {
        c->t_end_s = end + c->record_pad_s;
        if (!(c->t_end_s > 0.0 && c->t_end_s <= 1e6)) {
            char v[64];
            snprintf(v, sizeof v, "%g", c->t_end_s);
            set_err(p->err, p->file, line, "solver.t_end_s", v, "the record's end plus "
                    "base.record_pad_s must be in (0, 1e6] s: give solver.t_end_s%s", "");
            return BP_ERR_INPUT;
        }
    }
    return 0;
}

static int validate_move(parse_ctx *p)
{
    bp_case *c = p->c;
    struct { const char *k; double v; } req[] = {
        {"move_distance_m", c->move_distance_m},
        {"move_max_speed_m_s", c->move_max_speed_m_s},
        {"move_max_accel_m_s2", c->move_max_accel_m_s2}};
    for (int i = 0; i < 3; ++i)
        if (!isfinite(req[i].v)) {
            char full[64];
            snprintf(full, sizeof full, "base.%s", req[i].k);
            set_err(p->err, p->file, line_of(p, "base", "motion"), full, "",
                    "missing required key (base.motion = move)%s", "");
            return BP_ERR_INPUT;
        }
    if (c->move_distance_m == 0.0) {
        set_err(p->err, p->file, line_of(p, "base", "move_distance_m"), "base.move_distance_m",
                "0", "a move needs a distance (allowed: nonzero in [-1e4, 1e4] m)%s", "");
        return BP_ERR_INPUT;
    }
    bp_motion *m = NULL;
    int rc = bp_motion_move(c->move_distance_m, c->move_max_speed_m_s, c->move_max_accel_m_s2,
                            c->move_max_jerk_m_s3, c->move_start_s, &m);
    int finite = !rc && motion_finite(m) && isfinite(m->end_s) && m->end_s <= 1e7;
    bp_motion_free(m);
    if (!finite) {
        set_err(p->err, p->file, line_of(p, "base", "motion"), "base.motion", "move",
                "the move's profile is not finite for these limits (distance %g m, speed "
                "%g m/s, acceleration %g m/s^2, jerk %g m/s^3: it would last about "
                "|D|/V + V/A = %.6g s; allowed: at most 1e7 s, raise "
                "base.move_max_speed_m_s)", c->move_distance_m, c->move_max_speed_m_s,
                c->move_max_accel_m_s2, c->move_max_jerk_m_s3,
                fabs(c->move_distance_m) / c->move_max_speed_m_s +
                c->move_max_speed_m_s / c->move_max_accel_m_s2);
        return BP_ERR_INPUT;
    }
    if (c->move_start_s >= c->t_end_s) {   /* a run of the support at rest */
        char v[64];
        snprintf(v, sizeof v, "%g", c->move_start_s);
        set_err(p->err, p->file, line_of(p, "base", "move_start_s"), "base.move_start_s", v,
                "the move starts after the run ends at solver.t_end_s = %g s (allowed: [0, "
                "%g) s)", c->t_end_s, c->t_end_s);
        return BP_ERR_INPUT;
    }
    return 0;
}

static int validate_motion(parse_ctx *p)
{
    bp_case *c = p->c;
    if (c->type == BP_MODEL_CABLE || c->type == BP_MODEL_AXIAL) {
        set_err(p->err, p->file, line_of(p, "base", "motion"), "base.motion",
                motion_names[c->motion], "model.type = %s has no base (it prescribes the "
                "swing); base.motion applies to linear, delayed and coupled (allowed here: "
                "sine)", bp_model_name(c->type));
        return BP_ERR_INPUT;
    }
    return c->motion == BP_BASE_RECORD ? validate_record(p) : validate_move(p);
}

/* A standing beam that buckles under its own weight and the pendulum's is refused
 * (docs/gravity.md §4): the message names gamma, the tip load and the critical EI. */
static int check_buckling(parse_ctx *p)
{
    bp_case *c = p->c;
    if (c->gravity != BP_GRAVITY_STANDING)
        return 0;
    bp_flex_params fp;
    bp_case_flex_params(c, 1, 0, &fp);
    double EIc = 0.0;
    if (bp_gravmodes_critical_EI(&fp, &EIc))
        return 0;                    /* parameters out of range: the model reports them */
    if (fp.EI_Nm2 > EIc * (1.0 + 1e-9))
        return 0;
    const double L = fp.length_m, g = fp.g_m_s2;
    double gam = fp.mass_per_length_kg_m * g * L * L * L / fp.EI_Nm2;
    double tip = fp.pendulum ? fp.mass_kg * g * L * L / fp.EI_Nm2 : 0.0;
    set_err(p->err, p->file, line_of(p, "beam", "gravity"), "beam.gravity", "standing",
            "the standing beam buckles under its own weight%s (gamma = mb g lb^3/EbIb = %.6g, "
            "tip load mp g lb^2/EbIb = %.6g): EbIb = %.6g %s must exceed the critical "
            "%.6g %s (allowed: hanging, none, or a stiffer beam)",
            fp.pendulum ? " and the pendulum's" : "", gam, tip, c->nondimensional ?
            fp.EI_Nm2 : c->EI_Nm2, c->nondimensional ? "mb omega_o^2 lb^4" : "N m^2",
            EIc, c->nondimensional ? "mb omega_o^2 lb^4" : "N m^2");
    return BP_ERR_INPUT;
}

/* The nondimensional form (kappa_o and mu_r without the physical set): `bpsim modes`
 * only; returns 0 or BP_ERR_INPUT. */
static int validate_nondim(parse_ctx *p, int modes_only)
{
    bp_case *c = p->c;
    if (!modes_only) {
        set_err(p->err, p->file, line_of(p, "beam", "kappa_o"), "beam.kappa_o", "",
                "the nondimensional form (kappa_o, mu_r without EI_Nm2, length_m, "
                "mass_per_length_kg_m) is only accepted by `bpsim modes`%s", "");
        return BP_ERR_INPUT;
    }
    if (!isfinite(c->mu_r) && c->enabled) {
        set_err(p->err, p->file, 0, "beam.mu_r", "",
                "missing required key (with beam.kappa_o in place of the physical "
                "properties, beam.mu_r is needed too)%s", "");
        return BP_ERR_INPUT;
    }
    c->nondimensional = 1;
    if (!c->enabled) c->mu_r = INFINITY;
    return check_buckling(p);
}

/* The physical keys the model needs, from req[first_req] on (the cable model needs no
 * beam, the axial model no bending stiffness), and the pendulum's mass or mu_r; returns
 * 0 or BP_ERR_INPUT. */
static int validate_required(parse_ctx *p, size_t first_req)
{
    bp_case *c = p->c;
    struct { const char *s, *k; double val; } req[] = {
        {"beam", "EI_Nm2", c->EI_Nm2},
        {"beam", "length_m", c->length_m},
        {"beam", "mass_per_length_kg_m", c->mass_per_length_kg_m},
        {"pendulum", "length_m", c->cable_length_m},
    };
    for (size_t i = first_req; i < sizeof req / sizeof req[0]; ++i)
        if (!isfinite(req[i].val) && !(i == 0 && isfinite(c->kappa_o))) {
            char full[128];
            snprintf(full, sizeof full, "%s.%s", req[i].s, req[i].k);
            set_err(p->err, p->file, 0, full, "",
                    "missing required key in [%s]", req[i].s);
            return BP_ERR_INPUT;
        }
    if (c->enabled && !isfinite(c->mass_kg) && !isfinite(c->mu_r)) {
        set_err(p->err, p->file, 0, "pendulum.mass_kg", "",
                "missing required key in [pendulum] (or give beam.mu_r)%s", "");
        return BP_ERR_INPUT;
    }
    return 0;
}

/* The derived keys: kappa_o sets EI with the rest fixed, mu_r sets mp; each refused
 * beside the key it derives; returns 0 or BP_ERR_INPUT. */
static int derive_keys(parse_ctx *p)
{
    bp_case *c = p->c;
    if (isfinite(c->kappa_o)) {
        double w = bp_case_omega_o(c);
        if (isfinite(c->EI_Nm2) && line_of(p, "beam", "EI_Nm2") && line_of(p, "beam", "kappa_o")) {
            set_err(p->err, p->file, line_of(p, "beam", "kappa_o"), "beam.kappa_o", "",
                    "give either beam.EI_Nm2 or beam.kappa_o, not both%s", "");
            return BP_ERR_INPUT;
        }
        c->EI_Nm2 = c->mass_per_length_kg_m * w * w * pow(c->length_m / c->kappa_o, 4.0);
    }
    if (isfinite(c->mu_r)) {
        if (!isfinite(c->mass_per_length_kg_m) || !isfinite(c->length_m)) {
            set_err(p->err, p->file, line_of(p, "beam", "mu_r"), "beam.mu_r", "",
                    "sets pendulum.mass_kg = mb lb/mu_r, so it needs beam.length_m and "
                    "beam.mass_per_length_kg_m%s", "");
            return BP_ERR_INPUT;
        }
        if (isfinite(c->mass_kg) && line_of(p, "pendulum", "mass_kg") && line_of(p, "beam", "mu_r")) {
            set_err(p->err, p->file, line_of(p, "beam", "mu_r"), "beam.mu_r", "",
                    "give either pendulum.mass_kg or beam.mu_r, not both%s", "");
            return BP_ERR_INPUT;
        }
        c->mass_kg = c->mass_per_length_kg_m * c->length_m / c->mu_r;
    }
    return 0;
}

/* The physical form: required keys, derived keys, the pendulum mass and EI in range, the
 * standing beam's buckling; returns 0 or BP_ERR_INPUT. */
static int validate_physical(parse_ctx *p)
{
    bp_case *c = p->c;
    char v[64];
    c->nondimensional = 0;
    size_t first_req = c->type == BP_MODEL_CABLE ? 3 : c->type == BP_MODEL_AXIAL ? 1 : 0;
    if (validate_required(p, first_req) || derive_keys(p))
        return BP_ERR_INPUT;
    if (!isfinite(c->mass_kg)) c->mass_kg = 0.0;   /* lone beam without a mass given */
    if (c->enabled && !(c->mass_kg > 0 && isfinite(c->mass_kg))) {
        snprintf(v, sizeof v, "%g", c->mass_kg);
        set_err(p->err, p->file, 0, "pendulum.mass_kg", v,
                "the (derived) pendulum mass must be finite and > 0%s", "");
        return BP_ERR_INPUT;
    }
    if (first_req == 0 && (!(c->EI_Nm2 > 0) || !isfinite(c->EI_Nm2))) {
        snprintf(v, sizeof v, "%g", c->EI_Nm2);
        set_err(p->err, p->file, 0, "beam.EI_Nm2", v, "derived EI_Nm2 out of range%s", "");
        return BP_ERR_INPUT;
    }
    if (first_req == 0 && check_buckling(p))
        return BP_ERR_INPUT;
    return 0;
}

/* The base (its motion, or the sine's keys) and, for every model but linear, the cable
 * and the pendulum; returns 0 or the status. */
static int validate_base_cable(parse_ctx *p)
{
    bp_case *c = p->c;
    if (c->motion != BP_BASE_SINE) {
        int rc = validate_motion(p);
        if (rc)
            return rc;
    }
    int sine = c->motion == BP_BASE_SINE;
    if (sine && !isfinite(c->amplitude_m) && c->type != BP_MODEL_CABLE && c->type != BP_MODEL_AXIAL) {
        set_err(p->err, p->file, 0, "base.amplitude_m", "", "missing required key in [base]%s", "");
        return BP_ERR_INPUT;
    }
    if (sine && !isfinite(c->frequency_hz) && c->type != BP_MODEL_CABLE && c->type != BP_MODEL_AXIAL) {
        set_err(p->err, p->file, 0, "base.frequency_hz", "", "missing required key in [base]%s", "");
        return BP_ERR_INPUT;
    }
    if (c->type == BP_MODEL_LINEAR)
        return 0;
    if (!isfinite(c->EA_N)) {
        set_err(p->err, p->file, 0, "cable.EA_N", "",
                "missing required key in [cable] (model.type needs the cable)%s", "");
        return BP_ERR_INPUT;
    }
    if (!isfinite(c->cable_density_kg_m3)) {
        set_err(p->err, p->file, 0, "cable.density_kg_m3", "",
                "missing required key in [cable] (model.type needs the cable)%s", "");
        return BP_ERR_INPUT;
    }
    if (!c->enabled) {
        set_err(p->err, p->file, line_of(p, "pendulum", "enabled"), "pendulum.enabled", "false",
                "model.type %s needs the pendulum", bp_model_name(c->type));
        return BP_ERR_INPUT;
    }
    return 0;
}

/* An initial swing: the coupled model has the cable angle as a state, the linear and
 * delayed models project the displaced mass on their modes; the cable and axial models
 * prescribe the swing, and there is nothing to swing without the pendulum.  Returns 0 or
 * BP_ERR_INPUT. */
static int validate_swing(parse_ctx *p)
{
    bp_case *c = p->c;
    char v[64];
    for (int i = 0; i < 2; ++i) {
        double val = i ? c->initial_rate_rad_s : c->initial_angle_rad;
        const char *key = i ? "initial_rate_rad_s" : "initial_angle_rad";
        int takes = c->type == BP_MODEL_COUPLED || c->type == BP_MODEL_LINEAR ||
                    c->type == BP_MODEL_DELAYED;
        if (val != 0.0 && (!takes || !c->enabled)) {
            char full[64];
            snprintf(full, sizeof full, "model.%s", key);
            snprintf(v, sizeof v, "%g", val);
            if (!takes)
                set_err(p->err, p->file, line_of(p, "model", key), full, v,
                        "an initial swing needs model.type = linear, delayed or coupled (the "
                        "%s model prescribes the swing; allowed here: 0)",
                        bp_model_name(c->type));
            else
                set_err(p->err, p->file, line_of(p, "model", key), full, v,
                        "an initial swing needs the pendulum (pendulum.enabled = true; "
                        "allowed here: 0)%s", "");
            return BP_ERR_INPUT;
        }
    }
    return 0;
}

/* The solver's keys: the ERK order, the closed form's model, a step the time resolution
 * allows; returns 0 or BP_ERR_INPUT. */
static int validate_solver(parse_ctx *p)
{
    bp_case *c = p->c;
    char v[64];
    if (c->erk_order != 4 && c->erk_order != 6 && c->erk_order != 8) {
        snprintf(v, sizeof v, "%d", c->erk_order);
        set_err(p->err, p->file, line_of(p, "solver", "erk_order"), "solver.erk_order", v,
                "allowed: 4, 6 or 8%s", "");
        return BP_ERR_INPUT;
    }
    if (c->method == BP_METHOD_EXACT && c->type != BP_MODEL_LINEAR) {
        set_err(p->err, p->file, line_of(p, "solver", "method"), "solver.method", "exact",
                "the closed form exists for model.type = linear only%s", "");
        return BP_ERR_INPUT;
    }
    /* a step shorter than the spacing of the doubles near t_end cannot advance time
     * (t + h == t): CVODE would spin until solver.max_steps ran out */
    double t_res_s = nextafter(c->t_end_s, INFINITY) - c->t_end_s;
    if (c->max_step_s > 0 && c->max_step_s < t_res_s) {
        snprintf(v, sizeof v, "%g", c->max_step_s);
        set_err(p->err, p->file, line_of(p, "solver", "max_step_s"), "solver.max_step_s", v,
                "below the time resolution of the run (%.3g s: the spacing of the times "
                "near solver.t_end_s, where t + step == t; 0 = no limit)", t_res_s);
        return BP_ERR_INPUT;
    }
    return 0;
}

/* The outputs: the history grid, the snapshot times, the axial stations; returns 0 or
 * BP_ERR_INPUT. */
static int validate_output(parse_ctx *p)
{
    bp_case *c = p->c;
    char v[64];
    if (c->dt_s > c->t_end_s) {
        snprintf(v, sizeof v, "%g", c->dt_s);
        set_err(p->err, p->file, line_of(p, "output", "dt_s"), "output.dt_s", v,
                "must not exceed solver.t_end_s%s", "");
        return BP_ERR_INPUT;
    }
    if (c->t_end_s / c->dt_s > 2e7) {
        snprintf(v, sizeof v, "%g", c->dt_s);
        set_err(p->err, p->file, line_of(p, "output", "dt_s"), "output.dt_s", v,
                "more than 2e7 output rows: raise output.dt_s or lower solver.t_end_s%s", "");
        return BP_ERR_INPUT;
    }
    /* snapshot times after t_end are dropped by the run, with a warning (run.h); a list
     * with none inside the run is a mistake */
    if (c->n_snapshots && c->snapshots_s[0] > c->t_end_s) {
        snprintf(v, sizeof v, "%g", c->snapshots_s[0]);
        char te[32];
        snprintf(te, sizeof te, "%g", c->t_end_s);
        set_err(p->err, p->file, line_of(p, "output", "snapshots_s"), "output.snapshots_s", v,
                "no snapshot within the run: every time is after solver.t_end_s = %s s "
                "(allowed: at least one time in [0, %s] s; the later ones are dropped)", te,
                te);
        return BP_ERR_INPUT;
    }
    for (int i = 0; i < c->n_stations; ++i)
        if (c->stations_m[i] > c->length_m) {
            snprintf(v, sizeof v, "%g", c->stations_m[i]);
            set_err(p->err, p->file, line_of(p, "axial", "stations_m"), "axial.stations_m", v,
                    "station beyond the beam tip (beam.length_m)%s", "");
            return BP_ERR_INPUT;
        }
    return 0;
}

/* The whole case (modes_only: what `bpsim modes` needs), in the order the checks report:
 * beam and pendulum, base and cable, swing, solver, outputs; returns 0 or the status. */
static int validate_ctx(parse_ctx *p, int modes_only)
{
    bp_case *c = p->c;
    int have_phys_beam = isfinite(c->EI_Nm2) || isfinite(c->length_m) ||
                         isfinite(c->mass_per_length_kg_m);
    if (!have_phys_beam && isfinite(c->kappa_o))
        return validate_nondim(p, modes_only);
    int rc = validate_physical(p);
    if (rc || modes_only)
        return rc;
    rc = validate_base_cable(p);
    if (!rc) rc = validate_swing(p);
    if (!rc) rc = validate_solver(p);
    if (!rc) rc = validate_output(p);
    return rc;
}

/* A validation error about a key given by --set names --set, not the case file (the
 * checks above name p->file and the key's line, 0 for a key of the command line). */
static void blame_set(const parse_ctx *p)
{
    char section[64], key[64];
    const char *dot = strchr(p->err->key, '.');
    int idx;
    if (!dot || dot - p->err->key >= (long)sizeof section || strlen(dot + 1) >= sizeof key ||
        !p->file || strcmp(p->err->file, p->file))
        return;
    memcpy(section, p->err->key, (size_t)(dot - p->err->key));
    section[dot - p->err->key] = 0;
    snprintf(key, sizeof key, "%s", dot + 1);
    if (find_key(section, key, &idx) && p->given_line[idx] == -1) {
        snprintf(p->err->file, sizeof p->err->file, "--set");
        p->err->line = 0;
    }
}

static int validate_and_blame(parse_ctx *p, int modes_only)
{
    int rc = validate_ctx(p, modes_only);
    if (rc)
        blame_set(p);
    return rc;
}

int bp_case_validate(bp_case *c, int modes_only, bp_case_error *err)
{
    parse_ctx p;
    memset(&p, 0, sizeof p);
    p.c = c;
    p.err = err;
    p.file = c->path;
    return validate_ctx(&p, modes_only);
}

/* Parse the open stream fp (named path in c->path, c->name and every message), apply
 * the overrides and validate: the body of bp_case_load and bp_case_load_text. */
static int load_stream(FILE *fp, const char *path, int n_set, const char *const *set,
                       int modes_only, bp_case *c, bp_case_error *err)
{
    parse_ctx p;
    memset(&p, 0, sizeof p);
    p.c = c;
    p.err = err;
    p.file = path;
    p.fp = fp;
    int rc = ini_parse_stream(counting_reader, &p, on_ini_entry, &p);
    free(p.buf);
    free(p.long_value);
    if (p.failed)
        return BP_ERR_INPUT;
    if (rc != 0) {
        set_err(err, path, rc > 0 ? rc : 0, "", "",
                "malformed line (expected [section], key = value, or a ; comment)%s", "");
        return BP_ERR_INPUT;
    }
    for (int i = 0; i < n_set; ++i)
        if (set_with_ctx(&p, set[i]))
            return BP_ERR_INPUT;
    return modes_only == BP_CASE_PARSE_ONLY ? 0 : validate_and_blame(&p, modes_only);
}

/* Defaults, then the case's path and name (the basename without its extension).  A path
 * longer than c->path is refused, never truncated (records resolve against it).
 * Returns 0 or 2. */
void bp_case_name_of(const char *path, char *name, size_t len)
{
    const char *base = strrchr(path, '/');
    snprintf(name, len, "%s", base ? base + 1 : path);
    char *dot = strrchr(name, '.');
    if (dot && dot != name) *dot = 0;
}

static int load_begin(const char *path, bp_case *c, bp_case_error *err)
{
    memset(err, 0, sizeof *err);
    bp_case_defaults(c);
    if (strlen(path) >= sizeof c->path) {
        set_err(err, "", 0, "", "", "the case file's path is %zu characters long (at most "
                "%zu)", strlen(path), sizeof c->path - 1);
        return BP_ERR_INPUT;
    }
    snprintf(c->path, sizeof c->path, "%s", path);
    bp_case_name_of(path, c->name, sizeof c->name);
    return 0;
}

int bp_case_load(const char *path, int n_set, const char *const *set, int modes_only,
                 bp_case *c, bp_case_error *err)
{
    if (load_begin(path, c, err))
        return BP_ERR_INPUT;
    FILE *fp = fopen(path, "r");
    if (!fp) {
        set_err(err, path, 0, "", "", "cannot read the case file: %s", strerror(errno));
        return BP_ERR_INPUT;
    }
    struct stat st;
    if (fstat(fileno(fp), &st) == 0 && S_ISDIR(st.st_mode)) {
        fclose(fp);
        set_err(err, path, 0, "", "", "is a directory, not a case file%s", "");
        return BP_ERR_INPUT;
    }
    int rc = load_stream(fp, path, n_set, set, modes_only, c, err);
    if (ferror(fp)) {   /* a read error is not the end of the file */
        set_err(err, path, 0, "", "", "cannot read the case file: %s", strerror(errno));
        rc = 2;
    }
    fclose(fp);
    return rc;
}

int bp_case_read_text(const char *path, char **text, size_t *len, bp_case_error *err)
{
    memset(err, 0, sizeof *err);
    *text = NULL;
    *len = 0;
    FILE *fp = fopen(path, "rb");
    int e = fp ? 0 : errno;
    char *buf = NULL;
    size_t n = 0, cap = 0;
    while (fp) {
        if (n == cap) {
            char *nb = cap < BP_CASE_TEXT_MAX ? realloc(buf, cap ? 2 * cap : 8192) : NULL;
            if (!nb) {
                e = cap < BP_CASE_TEXT_MAX ? ENOMEM : EFBIG;
                break;
            }
            buf = nb;
            cap = cap ? 2 * cap : 8192;
        }
        errno = 0;
        size_t got = fread(buf + n, 1, cap - n, fp);
        n += got;
        if (!got) {
            if (ferror(fp)) e = errno ? errno : EIO;
            break;
        }
    }
    if (fp) fclose(fp);
    if (e) {
        free(buf);
        if (e == EISDIR)
            set_err(err, path, 0, "", "", "is a directory, not a case file%s", "");
        else
            set_err(err, path, 0, "", "", "cannot read the case file: %s",
                    e == EFBIG ? "larger than 16 MB" : strerror(e));
        return e == ENOMEM ? -1 : 2;
    }
    *text = buf;
    *len = n;
    return 0;
}

int bp_case_load_text(const char *path, const char *text, size_t len, int n_set,
                      const char *const *set, int modes_only, bp_case *c, bp_case_error *err)
{
    if (load_begin(path, c, err))
        return BP_ERR_INPUT;
    /* fmemopen refuses an empty buffer: an empty case is one blank line */
    FILE *fp = len ? fmemopen((void *)text, len, "r") : fmemopen("\n", 1, "r");
    if (!fp) {
        set_err(err, path, 0, "", "", "cannot read the case text: %s", strerror(errno));
        return BP_ERR_INPUT;
    }
    int rc = load_stream(fp, path, n_set, set, modes_only, c, err);
    fclose(fp);
    return rc;
}

void bp_case_error_format(const bp_case_error *err, char *buf, size_t len)
{
    char where[1100] = "", what[400] = "";
    if (err->line > 0)
        snprintf(where, sizeof where, "%s:%d: ", err->file, err->line);
    else if (err->file[0])
        snprintf(where, sizeof where, "%s: ", err->file);
    if (err->key[0])
        snprintf(what, sizeof what, "%s%s%s: ", err->key, err->value[0] ? " = " : "",
                 err->value);
    snprintf(buf, len, "%s%s%s", where, what, err->message);
}

void bp_case_error_print(const bp_case_error *err, FILE *out)
{
    char buf[2048];
    bp_case_error_format(err, buf, sizeof buf);
    fprintf(out, "%s\n", buf);
}

const char *bp_model_name(bp_model_type t) { return model_names[t]; }
const char *bp_method_name(bp_method m) { return method_names[m]; }
const char *bp_linsolver_name(bp_linsolver l) { return ls_names[l]; }
const char *bp_error_norm_name(bp_error_norm e) { return errnorm_names[e]; }
const char *bp_erk_pair8_name(bp_erk_pair8 p) { return erk_pair8_names[p]; }

/* Markdown table cell: '|' must be escaped. */
static void md_cell(FILE *out, const char *text)
{
    for (; *text; ++text) {
        if (*text == '|')
            fputc('\\', out);
        fputc(*text, out);
    }
}

void bp_case_print_keys(FILE *out, int markdown)
{
    const char *sec = "";
    bp_case d;
    bp_case_defaults(&d);
    if (markdown)
        fprintf(out, "| key | meaning | unit | default | allowed |\n|---|---|---|---|---|\n");
    for (size_t i = 0; i < N_KEYS; ++i) {
        const key_def *k = &keys[i];
        char range[256], def[64];
        range_text(k, range, sizeof range);
        const char *field = (const char *)&d + k->offset;
        switch (k->type) {
        case K_DOUBLE: {
            double v = *(const double *)field;
            if (isnan(v)) snprintf(def, sizeof def, "required");
            else snprintf(def, sizeof def, "%g", v);
            if (!strcmp(k->key, "kappa_o") || !strcmp(k->key, "mu_r"))
                snprintf(def, sizeof def, "-");
            if (!strcmp(k->key, "record_scale"))
                snprintf(def, sizeof def, "auto");
            if (!strncmp(k->key, "move_", 5) && isnan(v))
                snprintf(def, sizeof def, "required (move)");
            break;
        }
        case K_INT: snprintf(def, sizeof def, "%d", *(const int *)field); break;
        case K_LONG: snprintf(def, sizeof def, "%ld", *(const long *)field); break;
        case K_BOOL: snprintf(def, sizeof def, "%s", *(const int *)field ? "true" : "false"); break;
        case K_ENUM:
            snprintf(def, sizeof def, "%s",
                     k->names == swing_names ? "prescribed" : k->names[*(const int *)field]);
            break;
        case K_STRING: snprintf(def, sizeof def, "required (record)"); break;
        default: snprintf(def, sizeof def, "(none)"); break;
        }
        if (markdown) {
            fprintf(out, "| `%s.%s` | ", k->section, k->key);
            md_cell(out, k->help);
            fprintf(out, " | %s | %s | ", k->unit, def);
            md_cell(out, range);
            fprintf(out, " |\n");
        } else {
            if (strcmp(sec, k->section)) {
                fprintf(out, "[%s]\n", k->section);
                sec = k->section;
            }
            fprintf(out, "  %-22s %s\n  %-22s unit %s; default %s; allowed %s\n", k->key,
                    k->help, "", k->unit, def, range);
        }
    }
}

/* The keys of the base motion that is not in use are not echoed (the summary of a sine
 * case is unchanged by the record and move keys, and a record case does not echo the
 * sine's parameters); nor are solver.erk_order and erk_pair8 unless the method is erk or
 * auto. */
static int key_applies(const bp_case *c, const key_def *k)
{
    /* the order of the erk pair means nothing to the other methods: echoed with erk and
     * auto only (the summaries of the other methods stay as they were) */
    if (!strcmp(k->section, "solver") &&
        (!strcmp(k->key, "erk_order") || !strcmp(k->key, "erk_pair8")))
        return c->method == BP_METHOD_ERK || c->method == BP_METHOD_AUTO;
    if (strcmp(k->section, "base"))
        return 1;
    const char *n = k->key;
    if (!strcmp(n, "motion"))
        return c->motion != BP_BASE_SINE;
    if (!strcmp(n, "amplitude_m") || !strcmp(n, "frequency_hz") || !strcmp(n, "decay_1_s") ||
        !strcmp(n, "duration_s"))
        return c->motion == BP_BASE_SINE;
    if (!strncmp(n, "record_", 7) || !strcmp(n, "baseline"))
        return c->motion == BP_BASE_RECORD;
    if (!strncmp(n, "move_", 5))
        return c->motion == BP_BASE_MOVE;
    return 1;
}

void bp_case_echo(const bp_case *c,
                  void (*emit)(void *user, const char *section, const char *key,
                               const char *value),
                  void *user)
{
    for (size_t i = 0; i < N_KEYS; ++i) {
        const key_def *k = &keys[i];
        const char *field = (const char *)c + k->offset;
        char buf[2048];
        if (!key_applies(c, k))
            continue;
        switch (k->type) {
        case K_STRING: snprintf(buf, sizeof buf, "%s", field); break;
        case K_DOUBLE:
            if (isnan(*(const double *)field) && !strcmp(k->key, "record_scale")) {
                snprintf(buf, sizeof buf, "auto");
                break;
            }
            snprintf(buf, sizeof buf, "%.10g", *(const double *)field);
            break;
        case K_INT: snprintf(buf, sizeof buf, "%d", *(const int *)field); break;
        case K_LONG: snprintf(buf, sizeof buf, "%ld", *(const long *)field); break;
        case K_BOOL: snprintf(buf, sizeof buf, "%s", *(const int *)field ? "true" : "false"); break;
        case K_ENUM:
            snprintf(buf, sizeof buf, "%s",
                     k->names == swing_names ? "prescribed" : k->names[*(const int *)field]);
            break;
        case K_LIST: {
            const double *arr = (const double *)field;
            int n = *(const int *)((const char *)c + k->count_offset);
            size_t o = 0;
            buf[0] = 0;
            for (int j = 0; j < n && o < sizeof buf - 32; ++j)
                o += (size_t)snprintf(buf + o, sizeof buf - o, "%s%.10g", j ? "," : "", arr[j]);
            break;
        }
        }
        emit(user, k->section, k->key, buf);
    }
}
