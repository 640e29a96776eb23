/* errweight.h - the integrators' error weights for solver.error_norm = response
 * (docs/solvers.md, "The error norm"): CVODE and ERKStep accept a step when the weighted
 * RMS norm of its local error estimate, sqrt(mean (w_i e_i)^2), is <= 1.  Their standard
 * weight w_i = 1 / (rtol |y_i| + atol) measures every coordinate against its own size, so
 * a higher mode's tiny modal coordinate is tracked to atol absolute however large the
 * response; the response weight measures it against the size of the response instead:
 *     w_i = 1 / (rtol max(|y_i|, S_g) + atol),
 * S_g the running maximum, over the accepted states of the run so far (the initial state
 * included), of max_{k in g} |y_k| over the state group g of component i.
 *
 * The groups follow the state layout (layout.h), one per physical kind, never mixing
 * displacement-like and velocity-like coordinates (nor blocks of different units):
 *   FLEX, CABLE, AXIAL modal blocks: their displacements q_j (one group per block) and
 *     their velocities q_j' (another);
 *   MASS with 2 states (the coupled model's rigid cable): the angle theta (rad) and the
 *     rate theta' (rad/s), one group each;
 *   MASS with 4 states and CHAIN (the elastic cable's lumped nodes, (x, z, x', z') per
 *     node, the mass being the last node): the nodes' horizontal displacements, their
 *     vertical displacements (the cable's stretch, far smaller than the swing: kept
 *     apart so that the tension, a difference of them, keeps its accuracy), their
 *     horizontal velocities and their vertical velocities: four groups over all nodes.
 *
 * Contract: bp_errweight_eval is called by the integrator with each accepted state (and
 * the initial one after every (re)init); it raises the running maxima with y and writes
 * the weights, without allocating.  Re-initialisations inside a run (breakpoints, DDE
 * breaking points) keep the maxima; bp_errweight_reset starts a new run. */
#ifndef BPSIM_ERRWEIGHT_H
#define BPSIM_ERRWEIGHT_H

#include <stddef.h>

#include "io/case.h"
#include "ode/layout.h"

/* At most this many groups: 2 x 3 modal blocks, 2 for a rigid-cable mass, 4 for nodes. */
#define BP_ERRW_MAX_GROUPS 12

typedef struct {
    int n;                               /* states                                    */
    int ngroups;
    int *group;                          /* n entries: the group of each state        */
    double scale[BP_ERRW_MAX_GROUPS];    /* S_g, the running maxima                   */
    double rtol, atol;
} bp_errweight;

/* The group of each of L's states (group: L->n entries) and their count, by the rules
 * above.  Returns 0, or -1 when a block has a size the rules do not cover (a modal block
 * of odd length, a MASS block other than 0, 2 or 4 states, a CHAIN not 4 per node). */
int bp_errweight_groups(const bp_layout *L, int *group, int *ngroups);

/* A weight function for layout L and tolerances rtol, atol > 0, maxima zero.  Returns 0,
 * or -1 (bad layout or tolerances, no memory; *out = NULL). */
int bp_errweight_create(const bp_layout *L, double rtol, double atol, bp_errweight **out);
/* Zero the running maxima (a new run on the same layout). */
void bp_errweight_reset(bp_errweight *w);
/* Raise the maxima with y (n states) and write the n weights to ewt.  Returns 0, or -1
 * when a weight is not positive and finite (a non-finite state). */
int bp_errweight_eval(bp_errweight *w, const double *y, double *ewt);
void bp_errweight_free(bp_errweight *w);

/* What the solver layer does with solver.error_norm at a create or recycle: for
 * component *w is freed and set to NULL (the integrator's standard weights); for response
 * *w becomes a new weight function for layout L (n states) with rtol, atol, maxima zero.
 * Returns 0, or -1 with a message in err (no layout, a layout of another size, ...). */
int bp_errweight_prepare(bp_errweight **w, bp_error_norm norm, const bp_layout *L, int n,
                         double rtol, double atol, char *err, size_t errlen);

#endif
