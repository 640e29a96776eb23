/* case.h - the bpsim case model: every input parameter, its defaults, the INI parser
 * (libinih), `--set section.key=value` overrides and the validation that turns a case file
 * into a consistent, fully specified problem.  All quantities are SI.  The key names are
 * the public interface (docs/models.md §1, README "Case-file reference"). */
#ifndef BPSIM_CASE_H
#define BPSIM_CASE_H

#include <stddef.h>
#include <stdio.h>

#include "modes/axialmodes.h"
#include "modes/cablemodes.h"
#include "modes/flexmodes.h"

#define BP_MAX_LIST 64   /* longest list value (snapshots, stations) */
#define BP_MAX_SET 256   /* most --set overrides on one command line  */
#define BP_MAX_LINE 16384 /* longest key = value line of a case file, comments and the
                           * white space around key and value not counted (comment lines
                           * may have any length) */

typedef enum { BP_MODEL_LINEAR, BP_MODEL_CABLE, BP_MODEL_AXIAL, BP_MODEL_DELAYED,
               BP_MODEL_COUPLED } bp_model_type;
typedef enum { BP_METHOD_BDF, BP_METHOD_ADAMS, BP_METHOD_EXACT, BP_METHOD_ERK,
               BP_METHOD_AUTO } bp_method;
typedef enum { BP_LS_AUTO, BP_LS_DENSE, BP_LS_KLU } bp_linsolver;
/* solver.error_norm: the integrators' standard per-component weights, or weights relative
 * to the size of the response (src/ode/errweight.h, docs/solvers.md) */
typedef enum { BP_ERRNORM_COMPONENT, BP_ERRNORM_RESPONSE } bp_error_norm;
/* solver.erk_pair8: the erk method's order-8 pair (src/ode/erktable.h, docs/solvers.md) */
typedef enum { BP_ERK8_PRINCE_DORMAND, BP_ERK8_FEHLBERG } bp_erk_pair8;
typedef enum { BP_INIT_COMOVING, BP_INIT_REST } bp_initial_state;
typedef enum { BP_CABLE_RIGID, BP_CABLE_SPRING, BP_CABLE_DISTRIBUTED } bp_cable_model;
typedef enum { BP_ANGLE_THETA, BP_ANGLE_PHI } bp_delayed_angle;
typedef enum { BP_BASE_SINE, BP_BASE_RECORD, BP_BASE_MOVE } bp_base_motion;

#define BP_MAX_PATH 512   /* longest base.record_file */
#define BP_MAX_KEYS 96    /* room for a flag per key of the key table (bp_case.given) */

typedef struct bp_case_s {
    /* [beam] */
    double EI_Nm2, length_m, mass_per_length_kg_m;
    double kappa_o, mu_r;            /* nondimensional alternative (modes only) */
    double damping_ratio;            /* modal damping of the flexural modes, - */
    int nondimensional;              /* 1 when kappa_o/mu_r replace the physical set */
    int gravity;                     /* bp_gravity (flexmodes.h), docs/gravity.md    */
    /* [pendulum] */
    double mass_kg, cable_length_m, g_m_s2;
    int enabled;
    /* [cable] */
    double EA_N, cable_density_kg_m3, area_m2, cable_damping_ratio;
    int cable_modes, paper_projection, segments;
    bp_cable_model cable_model;
    /* [axial] */
    double axial_E_Pa, axial_density_kg_m3, axial_damping_ratio;
    int axial_modes;
    int n_stations;
    double stations_m[BP_MAX_LIST];
    /* [base] */
    double amplitude_m, frequency_hz, decay_1_s, duration_s;
    bp_initial_state initial_state;
    bp_base_motion motion;           /* sine (paper Eq. 20) | record | move              */
    char record_file[BP_MAX_PATH];   /* relative to the case file's directory            */
    int record_format;               /* bp_record_format (record.h): auto | csv | at2    */
    int record_quantity;             /* bp_record_quantity (motion.h)                    */
    int baseline;                    /* bp_baseline (motion.h)                           */
    double record_scale;             /* record units -> SI; NAN: auto (AT2 in g)         */
    double record_pad_s;             /* zeros after the record (extends t_end)           */
    double move_distance_m, move_max_speed_m_s, move_max_accel_m_s2, move_max_jerk_m_s3;
    double move_start_s;
    /* [model] */
    bp_model_type type;
    int flex_modes, paper_nb, axial_on;
    double swing_amplitude_rad, delay_s;
    bp_delayed_angle delayed_angle;
    double initial_angle_rad;        /* coupled: cable angle from the vertical at t = 0 */
    double initial_rate_rad_s;       /* coupled: its rate at t = 0                       */
    /* [solver] */
    bp_method method;
    bp_linsolver linear_solver;
    bp_error_norm error_norm;
    int erk_order;                   /* ERK: 4, 6 or 8                                    */
    bp_erk_pair8 erk_pair8;          /* ERK at order 8: Prince-Dormand or Fehlberg        */
    double rtol, atol, t_end_s, max_step_s;
    long max_steps;
    /* [output] */
    double dt_s;
    int n_snapshots;
    double snapshots_s[BP_MAX_LIST];
    int shape_points;
    /* bookkeeping */
    int t_end_given;                 /* solver.t_end_s set by the file or --set          */
    unsigned char given[BP_MAX_KEYS]; /* key i of the key table set by the file or --set
                                        (bp_case_given): a default is never "given"   */
    char name[256];                  /* case name: file basename without .ini */
    char path[1024];
} bp_case;

/* A parse/validation error: where and why.  `line` is 0 for command-line overrides and
 * for consistency errors that involve several keys. */
typedef struct {
    char file[1024];
    int line;
    char key[128];
    char value[256];
    char message[512];
} bp_case_error;

/* Fill `c` with the defaults of every optional key (required keys are NaN/unset). */
void bp_case_defaults(bp_case *c);

/* The case's name from its file's path: the last component without its extension
 * ("cases/paper.ini" -> "paper"; a leading dot is kept), into name (len bytes). */
void bp_case_name_of(const char *path, char *name, size_t len);

/* Parse the INI file `path`, then apply the `n_set` overrides "section.key=value" in
 * order, then validate.  `modes_only` relaxes the requirements to what `bpsim modes`
 * needs (kappa_o/mu_r may replace the physical beam and pendulum properties).
 * Returns 0 on success, otherwise 2 with `err` filled in. */
int bp_case_load(const char *path, int n_set, const char *const *set, int modes_only,
                 bp_case *c, bp_case_error *err);

/* The same with the case file's contents given as text (len bytes; NUL bytes end a line
 * as in a file): `path` names it in c->path, c->name and every message.  modes_only =
 * BP_CASE_PARSE_ONLY checks the syntax, the keys and each value's range, not the case's
 * completeness or consistency (bpsim.h: a case is validated by each run). */
#define BP_CASE_PARSE_ONLY (-1)
/* Read the case file `path` whole (at most BP_CASE_TEXT_MAX bytes) into *text (malloc'ed,
 * *len bytes): read once, then parsed any number of times with bp_case_load_text, so a
 * study's runs all see the same case even if the file changes or is a pipe (/dev/stdin).
 * Returns 0, 2 (unreadable, a directory, too large; err filled) or -1 (no memory). */
#define BP_CASE_TEXT_MAX (16u << 20)
int bp_case_read_text(const char *path, char **text, size_t *len, bp_case_error *err);
int bp_case_load_text(const char *path, const char *text, size_t len, int n_set,
                      const char *const *set, int modes_only, bp_case *c, bp_case_error *err);

/* 1 when section.key was set by the case file or a --set (not left at its default). */
int bp_case_given(const bp_case *c, const char *section, const char *key);

/* Apply one "section.key=value" override to an already-loaded case (no validation). */
int bp_case_set(bp_case *c, const char *assignment, bp_case_error *err);

/* Check ranges and consistency of a case (also derives nondimensional groups). */
int bp_case_validate(bp_case *c, int modes_only, bp_case_error *err);

/* Print the error in the one documented format: "file:line: key = value: message". */
void bp_case_error_print(const bp_case_error *err, FILE *out);
/* The same message in buf (no newline). */
void bp_case_error_format(const bp_case_error *err, char *buf, size_t len);

/* Nondimensional groups of docs/models.md §1 (Eq. 4). */
double bp_case_omega_o(const bp_case *c);   /* sqrt(g/lc), rad/s */
double bp_case_kappa_o(const bp_case *c);
double bp_case_mu_r(const bp_case *c);
/* Self-weight and tip-load parameters of docs/gravity.md §1 (whatever beam.gravity says):
 * gamma = mb g lb^3/EbIb (= kappa_o^4 lc/lb) and mp g lb^2/EbIb (= gamma/mu_r; 0 without
 * the pendulum).  NaN when the case has no flexural beam. */
double bp_case_gamma(const bp_case *c);
double bp_case_tip_load(const bp_case *c);

/* The flexural eigenproblem of the case (its beam, gravity and, with pendulum = 1 and
 * pendulum.enabled, its pendulum).  pendulum = 0 gives the lone beam; with tip_weight = 1
 * it still carries the pendulum's weight at its tip (the coupled model, docs/gravity.md
 * §5).  The nondimensional form (modes only) has lb = mb = omega_o = 1 and lc = lb. */
void bp_case_flex_params(const bp_case *c, int pendulum, int tip_weight, bp_flex_params *fp);
/* The parameters of the cable + tip-mass eigenset (docs/models.md §4) and of the coupled
 * beam-cable extensional eigenset (§5) of case c: the one place they are read from a case. */
void bp_case_cable_params(const bp_case *c, bp_cable_params *cp);
void bp_case_axial_params(const bp_case *c, bp_axial_params *ap);

/* Every key with its meaning, unit, default and allowed range: plain text for
 * `bpsim keys`, or a Markdown table (markdown = 1) for the README. */
void bp_case_print_keys(FILE *out, int markdown);

/* Call emit(section, key, value-as-text) for every key of the case (summary echo). */
void bp_case_echo(const bp_case *c,
                  void (*emit)(void *user, const char *section, const char *key,
                               const char *value),
                  void *user);

/* base.record_file resolved against the case file's directory, into buf. */
void bp_case_record_path(const bp_case *c, char *buf, size_t len);
/* The record scale in effect (base.record_scale, or auto: 9.80665 m/s^2 per g for an
 * AT2 acceleration record, 1 otherwise) for the resolved format fmt. */
double bp_case_record_scale(const bp_case *c, int fmt);

/* Names for the enums (for summaries and error messages). */
const char *bp_model_name(bp_model_type t);
const char *bp_method_name(bp_method m);
const char *bp_linsolver_name(bp_linsolver l);
const char *bp_error_norm_name(bp_error_norm e);
const char *bp_erk_pair8_name(bp_erk_pair8 p);
const char *bp_gravity_name(int gravity);

#endif
