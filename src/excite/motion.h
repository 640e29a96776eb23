/* motion.h - a general base motion f(t) as an exact piecewise polynomial
 * (docs/base-motion.md §2): on [t_k, t_{k+1}) the acceleration is linear,
 *     f''(t) = a_k + j_k (t - t_k),
 * so f' and f are the exact piecewise quadratic and cubic integrals, continuous
 * everywhere.  a_k is the right limit at t_k, so a trapezoidal move (f'' jumps) and a
 * record read with the Nigam-Jennings convention (f'' continuous) are the same object.
 * t_0 = 0, f(0) = 0; after the last knot f'' = 0 and the base keeps its final velocity.
 * Built from a ground-motion record (record.h) or a point-to-point move profile. */
#ifndef BPSIM_MOTION_H
#define BPSIM_MOTION_H

#include <stddef.h>

typedef enum { BP_MOTION_RECORD, BP_MOTION_MOVE } bp_motion_kind;
typedef enum { BP_QTY_ACCELERATION, BP_QTY_VELOCITY, BP_QTY_DISPLACEMENT } bp_record_quantity;
typedef enum { BP_BASELINE_NONE, BP_BASELINE_LINEAR, BP_BASELINE_QUADRATIC } bp_baseline;

typedef struct {
    bp_motion_kind kind;
    long n;                    /* knots                                                 */
    double *t_s, *f_m, *v_m_s; /* knot times and f, f' there                            */
    double *a_m_s2;            /* f'' at t_k+ (right limit)                             */
    double *j_m_s3;            /* f''' on [t_k, t_{k+1}); 0 after the last knot         */
    /* description (summary.json, docs/base-motion.md §4) */
    char name[256];            /* record file name (basename), or the profile name     */
    const char *format, *quantity, *baseline_name;
    long samples;
    double dt_min_s, dt_max_s, scale, pad_s;
    double dt_s;               /* the record's sample interval; NAN when not uniform   */
    double baseline_coef[3];   /* corrections of f'' (m/s^2, m/s^3, m/s^4)             */
    double end_s;              /* last knot: end of the record / of the move           */
    double peak_v_m_s, peak_a_m_s2;
} bp_motion;

/* Acceleration samples a_i at times t_i (t_0 = 0, strictly increasing), linear between
 * samples; quantity velocity: v_i linear between samples (f'' piecewise constant);
 * displacement: the not-a-knot cubic spline through d_i - d_0 (f'' linear, continuous).
 * Then the baseline correction (docs/base-motion.md §2.3).  Returns 0 or -1 (memory). */
int bp_motion_from_samples(long n, const double *t_s, const double *value,
                           bp_record_quantity q, bp_baseline bl, bp_motion **out);

/* The point-to-point move: distance (signed), speed and acceleration limits, optional
 * jerk limit (0: none, a trapezoidal velocity profile), starting at start_s.
 * Returns 0, -1 (memory) or 2 (a limit that is not positive and finite). */
int bp_motion_move(double distance_m, double max_speed_m_s, double max_accel_m_s2,
                   double max_jerk_m_s3, double start_s, bp_motion **out);

void bp_motion_free(bp_motion *m);

/* f, f', f'' at t (any pointer may be NULL); f'' is the right limit at a knot. */
void bp_motion_eval(const bp_motion *m, double t_s, double *f, double *fd, double *fdd);

/* The knots in (0, t_end) where f'' jumps (f' has a kink): where an integrator must stop
 * (kinks_only = 1), or every knot in (0, t_end) (kinks_only = 0, for measurements).
 * *times is malloc'ed (NULL when *n = 0).  Returns 0 or -1. */
int bp_motion_breaks(const bp_motion *m, double t_end_s, int kinks_only, double **times,
                     int *n);

#endif
