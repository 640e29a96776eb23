/* base.h - the prescribed base motion f(t) of every base-driven model
 * (docs/base-motion.md): the paper's Eq. (20) with the sign of f'' corrected (docs/models.md
 * §3), f(t) = a_b exp(-zeta_b t) sin(omega_b t) for 0 <= t < t_s, 0 after; or, with
 * base.motion = record | move, the piecewise polynomial of motion.h. */
#ifndef BPSIM_BASE_H
#define BPSIM_BASE_H

#include <stddef.h>

#include "excite/motion.h"
#include "excite/record.h"

typedef struct {
    double amplitude_m, omega_b_rad_s, decay_1_s, duration_s;
    const bp_motion *motion;   /* NULL: the sine above; otherwise this motion (not owned) */
} bp_base;

/* f (m), f' (m/s), f'' (m/s^2) at t (s); any pointer may be NULL.  Sine: for t >= t_s
 * all are 0 (the base has stopped); at t exactly t_s the value after the stop is
 * returned, so integrators must stop at t_s (the caller's contract).  A motion: its
 * piecewise polynomial (f'' the right limit at a knot). */
void bp_base_eval(const bp_base *b, double t_s, double *f, double *fd, double *fdd);

struct bp_case_s;
/* The base of a case: the sine parameters and, for base.motion = record | move, the
 * motion built from the record file or the move keys (owned by the caller: free it with
 * bp_motion_free).  Returns 0, 2 (message in err) or -1 (no memory). */
int bp_base_from_case(const struct bp_case_s *c, bp_base *b, bp_motion **motion, char *err,
                      size_t errlen);

/* The record of a case (base.motion = record): base.record_file resolved beside the case
 * file (bp_case_record_path, into path: len bytes) and read into *r with its values
 * scaled to SI (bp_case_record_scale).  Returns as bp_record_read: 0, 2 (e: the line and
 * the reason), -1 (no memory); the caller frees *r with bp_record_free. */
int bp_base_read_record(const struct bp_case_s *c, char *path, size_t len, bp_record *r,
                        bp_record_error *e);

/* Where the integrator must stop for this base in (0, t_end): t_s for the sine, the kinks
 * of f' for a motion (motion.h).  *times malloc'ed.  Returns 0 or -1. */
int bp_base_breaks(const struct bp_case_s *c, const bp_motion *motion, double **times, int *n);

#endif
