/* base.c - prescribed base motion (base.h): the paper's Eq. (20) with Eq. (20c)
 * corrected (docs/models.md §3), f'' = a e^(-z t)[(z^2 - w^2) sin wt - 2 z w cos wt]; or a
 * record / move (motion.h, docs/base-motion.md), built here from the case's keys. */
#include "excite/base.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/case.h"
#include "excite/record.h"

void bp_base_eval(const bp_base *b, double t_s, double *f, double *fd, double *fdd)
{
    if (b->motion) {
        bp_motion_eval(b->motion, t_s, f, fd, fdd);
        return;
    }
    double v = 0.0, d = 0.0, dd = 0.0;
    if (t_s >= 0.0 && t_s < b->duration_s) {
        double a = b->amplitude_m * exp(-b->decay_1_s * t_s);
        double w = b->omega_b_rad_s, z = b->decay_1_s;
        double s = sin(w * t_s), c = cos(w * t_s);
        v = a * s;
        d = a * (w * c - z * s);
        dd = a * ((z * z - w * w) * s - 2.0 * z * w * c);
    }
    if (f) *f = v;
    if (fd) *fd = d;
    if (fdd) *fdd = dd;
}

static const char *const quantity_name[] = {"acceleration", "velocity", "displacement"};
static const char *const baseline_name[] = {"none", "linear", "quadratic"};

/* The record of the case, scaled to SI, as a motion (the case was validated: the reader's
 * refusals were reported then, with their file and line). */
int bp_base_read_record(const bp_case *c, char *path, size_t len, bp_record *r,
                        bp_record_error *e)
{
    bp_case_record_path(c, path, len);
    int rc = bp_record_read(path, (bp_record_format)c->record_format, r, e);
    if (rc)
        return rc;
    double scale = bp_case_record_scale(c, r->format);
    for (long i = 0; i < r->n; ++i)
        r->value[i] *= scale;
    return 0;
}

static int record_motion(const bp_case *c, bp_motion **out, char *err, size_t errlen)
{
    char path[BP_MAX_PATH + 1100];
    bp_record r;
    bp_record_error e;
    int rc = bp_base_read_record(c, path, sizeof path, &r, &e);
    if (rc) {
        if (rc > 0)
            snprintf(err, errlen, "%s:%d: base.record_file = %s: %s", path, e.line,
                     c->record_file, e.message);
        return rc;
    }
    double scale = bp_case_record_scale(c, r.format);
    rc = bp_motion_from_samples(r.n, r.t_s, r.value, (bp_record_quantity)c->record_quantity,
                                (bp_baseline)c->baseline, out);
    if (!rc) {
        bp_motion *m = *out;
        const char *slash = strrchr(c->record_file, '/');
        snprintf(m->name, sizeof m->name, "%.255s", slash ? slash + 1 : c->record_file);
        m->format = bp_record_format_name(r.format);
        m->quantity = quantity_name[c->record_quantity];
        m->baseline_name = baseline_name[c->baseline];
        m->scale = scale;
        m->pad_s = c->record_pad_s;
        m->dt_s = r.format == BP_RECFMT_AT2 ? r.dt_s
                : m->dt_max_s - m->dt_min_s <= 1e-9 * m->dt_max_s ? r.t_s[r.n - 1] / (double)(r.n - 1)
                : NAN;
    }
    bp_record_free(&r);
    return rc;
}

int bp_base_from_case(const bp_case *c, bp_base *b, bp_motion **motion, char *err,
                      size_t errlen)
{
    *motion = NULL;
    *b = (bp_base){.amplitude_m = c->amplitude_m, .omega_b_rad_s = 2.0 * M_PI * c->frequency_hz,
                   .decay_1_s = c->decay_1_s, .duration_s = INFINITY};
    if (c->motion == BP_BASE_SINE)
        return 0;
    int rc;
    if (c->motion == BP_BASE_RECORD) {
        rc = record_motion(c, motion, err, errlen);
    } else {
        rc = bp_motion_move(c->move_distance_m, c->move_max_speed_m_s, c->move_max_accel_m_s2,
                            c->move_max_jerk_m_s3, c->move_start_s, motion);
        if (rc > 0)
            snprintf(err, errlen, "base.motion = move: the limits must be positive and finite");
    }
    if (rc)
        return rc;
    *b = (bp_base){.amplitude_m = 0.0, .omega_b_rad_s = 0.0, .decay_1_s = 0.0,
                   .duration_s = INFINITY, .motion = *motion};
    return 0;
}

int bp_base_breaks(const bp_case *c, const bp_motion *motion, double **times, int *n)
{
    *times = NULL;
    *n = 0;
    if (motion)
        return bp_motion_breaks(motion, c->t_end_s, 1, times, n);
    if (!(isfinite(c->duration_s) && c->duration_s < c->t_end_s))
        return 0;
    *times = malloc(sizeof(double));
    if (!*times)
        return -1;
    (*times)[0] = c->duration_s;
    *n = 1;
    return 0;
}
