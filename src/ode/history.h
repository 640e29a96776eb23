/* history.h - the past of the delayed quantities z(t) (e.g. the lateral pivot force dQ, in N)
 * for a delay-differential RHS that needs z(t - Dt): a ring of accepted CVODE steps (t_k,
 * z(t_k), z'(t_k)) read back by Hermite interpolation, docs/models.md §6.
 *
 * Interpolation (bp_history_set_order):
 * - 5 (default): on [t_k, t_k+1] the quintic matching z and z' at t_k, t_k+1 and t_k-1
 *   (t_k+2 when t_k is a breaking point; the cubic when neither exists or the outer
 *   interval is < 1/4 of this one, which would make the quintic ill-conditioned); error
 *   <= 4 h^6 max|z^(6)| / (27 * 720) on even spacing: 6th order.
 * - 3: the cubic matching z and z' at t_k and t_k+1; error <= h^4 max|z^(4)| / 384: 4th
 *   order.  Measured (test_history (b)): on y' = -y(t-1) BDF takes steps up to 0.66 on the
 *   polynomial pieces, where at rtol 1e-10 the cubic puts 3000 rtol into the delayed values
 *   and 380 rtol into the answer; the quintic 5.6 rtol.  (bp_dde_integrate also checks
 *   every step's interpolant against CVODE's own dense output and refines it.)
 * Slopes are one order lower.  Before the first stored point (and before any push) z comes
 * from the user's initial function.  Memory is bounded by the delay: a push drops the
 * entries that no query at t >= t_last - max_delay can need, so the count is about
 * max_delay / h, whatever the run length.  A jump of z' (or z) at a breaking point is kept
 * exactly: pushing twice at the same time stores a left and a right limit; stencils never
 * reach across such a point, nor across one marked by bp_history_mark_break.
 *
 * Step size versus delay: the caller caps the CVODE step at the smallest positive delay
 * (bp_dde_integrate does, through bp_solver_opts.max_step_s), so every query t - Dt made
 * during the step from t_n to t_n + h is <= t_n, i.e. inside the stored past; a query
 * beyond the last stored time is an error (BP_HISTORY_ETOO_NEW), never a silent
 * extrapolation.  Not thread-safe: one history per integration. */
#ifndef BPSIM_HISTORY_H
#define BPSIM_HISTORY_H

/* The history before the first stored point: z(t) and z'(t) at t (s) for t < t_0, m values
 * each.  Returns 0, or non-zero on failure (passed on by bp_history_eval). */
typedef int (*bp_history_init_fn)(double t_s, double *z, double *zdot, void *user);

/* Status codes (0 = success). */
#define BP_HISTORY_ETOO_OLD (-1)   /* t_query before the oldest entry kept after trimming  */
#define BP_HISTORY_ETOO_NEW (-2)   /* t_query later than the last stored time + tolerance  */
#define BP_HISTORY_EINIT    (-3)   /* the initial function failed, or there is none       */
#define BP_HISTORY_EARG     (-4)   /* bad argument (non-finite time, bad order, empty)    */
#define BP_HISTORY_ENOMEM   (-5)   /* no memory (bp_history_push / bp_history_reserve)    */

/* Relative time tolerance: queries up to t_last + BP_HISTORY_TIME_TOL (|t_last| + max_delay)
 * are accepted (round-off of t + h - Dt); the same slack widens the trim cut. */
#define BP_HISTORY_TIME_TOL 1e-12

typedef struct {
    int m;                     /* number of stored quantities                          */
    double max_delay_s;        /* longest delay any query will use (s), >= 0           */
    bp_history_init_fn init;   /* history for t < t_0 (may be NULL: such queries fail)   */
    void *init_user;
    int order;                 /* interpolation order: 5 (default) or 3                */
    /* ring: entry i (0 = oldest) lives at slot (head + i) % cap; a slot holds stride =
     * 2 + 2m doubles: t (s), flags (breaking point), z[m], z'[m] (units of z, per s) */
    double *buf;
    long cap, head, count;
    int stride;
    int trimmed;               /* 1 once an entry was dropped: no more initial function */
    long cursor;               /* entry index of the last interval found               */
    double left_after_s;       /* a query exactly at a jump later than this time gets the
                                  left limit (bp_history_set_left_after; default +inf)   */
    double *work;              /* 2m scratch for NULL outputs                          */
    long gen;                  /* bumped by every change of the entries (push, pop, ...) */
    double *c5;                /* two quintics, of entries c5_first[c]..+2 at generation
                                  c5_gen[c]: 6 nodes, then 6 divided differences per z */
    long c5_first[2], c5_gen[2];
    int c5_next;               /* the one to replace next                              */
    /* statistics */
    long n_push, n_trimmed, n_truncated, n_grow, peak_count, n_eval;
    long n_probe;              /* time comparisons by lookups (O(1) per monotone query) */
} bp_history;

/* Create an empty history of m quantities for delays up to max_delay_s (s), order 5.  init
 * gives the history before the first push (it may be NULL).  Returns 0, BP_HISTORY_EARG
 * (m < 1, max_delay_s negative or not finite) or BP_HISTORY_ENOMEM; *out is NULL on
 * failure. */
int bp_history_create(int m, double max_delay_s, bp_history_init_fn init, void *init_user,
                      bp_history **out);
/* Free everything (NULL is fine). */
void bp_history_free(bp_history *h);
/* Interpolation order, 5 or 3 (see the top of this file).  Returns 0 or BP_HISTORY_EARG. */
int bp_history_set_order(bp_history *h, int order);
/* Make room for n entries without further growth (e.g. max_delay / h_min + 4).  Returns 0
 * or BP_HISTORY_ENOMEM (the history is unchanged then). */
int bp_history_reserve(bp_history *h, long n);

/* Store z(t) and z'(t) at t (s) (m values each; they are copied).
 * - t > t_last: appended (the usual case, one call per accepted step).
 * - t == t_last: the new entry becomes the RIGHT limit at t and the previous one stays as
 *   the left limit, so a jump of z' (or of z) at a breaking point is represented exactly:
 *   queries before t interpolate towards the left limit, queries at or after t use the
 *   right one.  A third push at the same time replaces the right limit.  When the entry at
 *   t is the only one, it is replaced (the initial function is the left side there).
 * - t < t_last: re-initialisation at an earlier time: every entry later than t is dropped
 *   (a right limit at t too), then the rules above apply.
 * Afterwards, entries no longer needed by queries >= t - max_delay_s are trimmed.  The ring
 * doubles when full (order kept).  Returns 0, BP_HISTORY_EARG (t not finite) or
 * BP_HISTORY_ENOMEM. */
int bp_history_push(bp_history *h, double t, const double *z, const double *zdot);

/* Remove the newest entry (undo the last push; what that push trimmed stays trimmed, which
 * is harmless when the next push is not earlier than t - max_delay).  Used by the
 * interpolation check of bp_dde_integrate.  Returns 0, or BP_HISTORY_EARG when empty. */
int bp_history_pop(bp_history *h);

/* Queries exactly at a jump (two entries at one time) later than t_s return the left
 * limit from now on; +inf (the default) restores the right limit everywhere.  The DDE
 * driver sets t_n - (smallest delay) before each ERK step from t_n: the stages landing on
 * a breaking point s + Dt read z(s) from the side they come from (the left), the first
 * stage of the next step, at s + Dt, the right limit (docs/solvers.md). */
void bp_history_set_left_after(bp_history *h, double t_s);

/* Mark the newest entry as a breaking point (a jump in some derivative of z there): the
 * interpolation stencils of the intervals on either side stop at it.  bp_dde_integrate
 * marks every breaking point it lands on.  Returns 0, or BP_HISTORY_EARG when empty. */
int bp_history_mark_break(bp_history *h);

/* z(t_query) and z'(t_query) (m values each; either output may be NULL).
 * t_query before the first stored time: from the initial function, unless trimming has
 * dropped that part (BP_HISTORY_ETOO_OLD).  Between stored times: Hermite (order above).
 * At a stored time: the stored values (the right limit at a jump, the left one when the
 * jump is later than bp_history_set_left_after's time).  Up to
 * BP_HISTORY_TIME_TOL beyond the last time: the last interval's polynomial continued.
 * Further: BP_HISTORY_ETOO_NEW, and the outputs still receive that continuation (an
 * extrapolation, for diagnostics only; a model RHS should return a recoverable error, 1,
 * to CVODE).  Lookup: O(1) from the cursor for monotone queries (galloping forward), else
 * binary search, O(log n).  Returns 0 or a status. */
int bp_history_eval(bp_history *h, double t_query, double *z_out, double *zdot_out);

/* Stored times (s): oldest and newest entry; NAN when empty. */
double bp_history_t_first(const bp_history *h);
double bp_history_t_last(const bp_history *h);
/* Oldest time a query may use: -INFINITY while the initial function still applies, then
 * the oldest kept entry. */
double bp_history_t_min(const bp_history *h);

#endif
