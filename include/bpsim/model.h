/* model.h - what every bpsim model provides to the shared run loop: its state layout, its
 * ODE (RHS + analytic Jacobian on a fixed pattern), its history columns, the beam shape,
 * its breakpoints (times where the RHS is discontinuous) and, for linear cases, the exact
 * closed-form state. */
#ifndef BPSIM_MODEL_H
#define BPSIM_MODEL_H

#include <stddef.h>

#include "bpsim/case.h"
#include "bpsim/dde.h"
#include "bpsim/flexmodes.h"
#include "bpsim/jacpattern.h"
#include "bpsim/layout.h"
#include "bpsim/modecache.h"
#include "bpsim/motion.h"
#include "bpsim/solver.h"

typedef struct bp_model bp_model;
struct bp_model {
    const char *name;          /* "linear", ...                                     */
    bp_layout layout;
    bp_jacpattern pattern;
    bp_ode ode;
    double *y0;                /* initial state (layout.n)                          */
    int ncols;
    const char *const *cols;   /* history.csv header, every name with its unit      */
    int n_breaks;
    double *breaks_s;          /* increasing, malloc'ed (freed by bp_model_free)      */
    bp_motion *motion;         /* base.motion = record | move (owned), NULL: sine     */
    const bp_flexmodes *flex;  /* flexural eigenset, when the model has one          */
    const double *block_omega_rad_s[BP_BLK_COUNT]; /* frequencies of each modal block  */
    /* one history row at (t, y) */
    int (*output)(bp_model *m, double t, const double *y, double *row);
    /* lateral beam displacement w(x, t) (m) at nx points, and the pendulum mass yp (m) */
    int (*shape)(bp_model *m, double t, const double *y, int nx, const double *x_m,
                 double *w_m, double *yp_m);
    /* called when the integration reaches breakpoint k at t; may change y and the RHS */
    int (*at_break)(bp_model *m, int k, double t, double *y);
    /* exact state at t (NULL when there is no closed form) */
    int (*exact_state)(bp_model *m, double t, double *y);
    void (*destroy)(bp_model *m);
    void *impl;
    /* delay models only (hist != NULL): the run loop uses the DDE driver (dde.h) */
    bp_history *hist;          /* owned by the model, freed by bp_model_free          */
    int n_delays;
    double delays_s[4];
    bp_dde_store_fn store;     /* the stored quantities of a state (user = the model) */
};

/* Build the model the case asks for.  Returns 0, 2 for a case that cannot be built
 * (message in err), or -1 for no memory. */
int bp_model_create(const bp_case *c, bp_model **out, char *err, size_t errlen);
/* The same with the eigensets taken from, and added to, the mode cache mc (modecache.h;
 * NULL: bp_model_create).  The model holds references to cached sets and drops them in
 * bp_model_free; the result is bit-for-bit the model bp_model_create builds.  Used by the
 * linear, cable and axial models; the delayed and coupled models (delayed.c, coupled.c)
 * compute their own sets. */
int bp_model_create_cached(const bp_case *c, bp_modecache *mc, bp_model **out, char *err,
                           size_t errlen);
void bp_model_free(bp_model *m);

/* The linear beam-pendulum model (linear.c); mc may be NULL. */
int bp_linear_create(const bp_case *c, bp_model **out, char *err, size_t errlen);
int bp_linear_create_cached(const bp_case *c, bp_modecache *mc, bp_model **out, char *err,
                            size_t errlen);
/* The prescribed-swing axial subsystems (swingmodels.c): cable + tip mass, and the
 * coupled beam-cable extension; mc may be NULL. */
int bp_cable_create(const bp_case *c, bp_model **out, char *err, size_t errlen);
int bp_axial_create(const bp_case *c, bp_model **out, char *err, size_t errlen);
int bp_cable_create_cached(const bp_case *c, bp_modecache *mc, bp_model **out, char *err,
                           size_t errlen);
int bp_axial_create_cached(const bp_case *c, bp_modecache *mc, bp_model **out, char *err,
                           size_t errlen);
/* The paper's delayed cable coupling (delayed.c). */
int bp_delayed_create(const bp_case *c, bp_model **out, char *err, size_t errlen);
/* The flexural block's initial state (comoving / rest, plus model.initial_angle_rad and
 * initial_rate_rad_s) in y0, and N_bj/N_jj in nb_over_njj; shared by the linear and
 * delayed models (linear.c).  Returns 0 or -1 (no memory, or a swing without pendulum). */
int bp_linear_initial_state(const bp_case *c, const bp_flexmodes *modes, double *nb_over_njj,
                            double fd0, const bp_layout *lay, double *y0);
int bp_delayed_create_cached(const bp_case *c, bp_modecache *mc, bp_model **out, char *err,
                             size_t errlen);

#endif
