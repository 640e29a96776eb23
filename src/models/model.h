/* model.h - what every bpsim model provides to the shared run loop: its state layout, its
 * ODE (RHS + analytic Jacobian on a fixed pattern), its history columns, the beam shape,
 * its breakpoints (times where the RHS is discontinuous) and, for linear cases, the exact
 * closed-form state. */
#ifndef BPSIM_MODEL_H
#define BPSIM_MODEL_H

#include <stddef.h>

#include "io/case.h"
#include "ode/dde.h"
#include "modes/flexmodes.h"
#include "ode/jacpattern.h"
#include "ode/layout.h"
#include "modes/modecache.h"
#include "excite/motion.h"
#include "ode/solver.h"

typedef struct bp_model bp_model;

/* The optional delayed part of a model (docs/models.md §6): when a model has one, the run
 * loop integrates it with the DDE driver (dde.h), which fills hist with the stored
 * quantities of every accepted step and stops on the breaking points of the delays. */
typedef struct {
    bp_history *hist;          /* freed by bp_model_free                               */
    int n_delays;
    double delays_s[4];
    bp_dde_store_fn store;     /* the stored quantities of a state (user = the model) */
} bp_model_delay;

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
    const char *warning;       /* a caveat about this case's results (NULL: none), e.g.
                                * the coupled rigid cable at a base-velocity jump; the
                                * run reports it (run.h)                              */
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
    bp_model_delay *delay;     /* delayed terms (NULL: none); owned by the model       */
};

/* What building a model needs: the validated case, a sweep worker's mode cache (modecache.h;
 * NULL: every eigenset is computed afresh, with the same result bit for bit) and the buffer
 * for the message of a case that cannot be built. */
typedef struct {
    const bp_case *c;
    bp_modecache *cache;
    char *err;
    size_t errlen;
} bp_model_ctx;

/* One model, in the style of GSL's step types: each model file exports one const
 * descriptor, and bp_model_build finds it by model.type (docs/architecture.md).
 * create: build the model of ctx->c (whose type it does not look at); 0, 2 for a case
 * that cannot be built (message in ctx->err) or -1 for no memory. */
typedef struct {
    bp_model_type type;
    const char *name;
    int (*create)(const bp_model_ctx *ctx, bp_model **out);
} bp_model_desc;

extern const bp_model_desc bp_model_linear;   /* linear.c                                */
extern const bp_model_desc bp_model_cable;    /* swingmodels.c: cable + tip mass         */
extern const bp_model_desc bp_model_axial;    /* swingmodels.c: beam-cable extension     */
extern const bp_model_desc bp_model_delayed;  /* delayed.c: the paper's delayed coupling */
extern const bp_model_desc bp_model_coupled;  /* coupled.c: the fully coupled model      */

/* The descriptor of model.type t, or NULL when this build has none. */
const bp_model_desc *bp_model_desc_of(bp_model_type t);

/* Build the model ctx->c->type names.  Returns 0, 2 (message in ctx->err) or -1. */
int bp_model_build(const bp_model_ctx *ctx, bp_model **out);
/* The same without a mode cache. */
int bp_model_create(const bp_case *c, bp_model **out, char *err, size_t errlen);
void bp_model_free(bp_model *m);

/* The flexural block's initial state (comoving / rest, plus model.initial_angle_rad and
 * initial_rate_rad_s) in y0, and N_bj/N_jj in nb_over_njj; shared by the linear and
 * delayed models (linear.c).  Returns 0 or -1 (no memory, or a swing without pendulum). */
int bp_linear_initial_state(const bp_case *c, const bp_flexmodes *modes, double *nb_over_njj,
                            double fd0, const bp_layout *lay, double *y0);

#endif
