/* modalblock.h - one block of uncoupled modal oscillators in displacement form, driven by a
 * scalar load s(t) through the static-dynamic superposition (docs/models.md §3-5).  The flexural
 * (s = base motion f), cable and extensional (s = centrifugal force Fc) blocks are all this:
 *     b_j'' + 2 zeta w_j b_j' + w_j^2 b_j = N~_j (w_j^2 s + 2 zeta w_j s'),
 * with outputs from the static correction a_j = b_j - N~_j s (mode-acceleration form). */
#ifndef BPSIM_MODALBLOCK_H
#define BPSIM_MODALBLOCK_H

#include "ode/jacpattern.h"
#include "ode/layout.h"

typedef struct {
    int n;                        /* modes                                            */
    int off;                      /* first state of the block (layout.off[block])     */
    const double *omega_rad_s;    /* n frequencies (owned by the eigenset)            */
    const double *nb_over_njj;    /* n projections N~_j = N_bj/N_jj (owned by caller) */
    double zeta;                  /* modal damping ratio (relative to the static state) */
    int slot0;                    /* first Jacobian slot (3 per mode)                 */
} bp_modalblock;

/* Describe block `b` of layout L. */
void bp_modalblock_init(bp_modalblock *mb, const bp_layout *L, bp_block b,
                        const double *omega_rad_s, const double *nb_over_njj, double zeta);
/* ydot of the block's states for load s, s' (other forcing may be added by the caller). */
void bp_modalblock_rhs(const bp_modalblock *mb, const double *y, double s, double s_dot,
                       double *ydot);
/* Declare the block's 2x2 Jacobian entries (3 per mode) in p; returns 0 or -1. */
int bp_modalblock_pattern(bp_modalblock *mb, bp_jacpattern *p);
/* Write the block's Jacobian slot values. */
void bp_modalblock_jac(const bp_modalblock *mb, double *slot_vals);
/* Static-corrected relative coordinate a_j (and a_j' when ad != NULL). */
void bp_modalblock_rel(const bp_modalblock *mb, const double *y, int j, double s, double s_dot,
                       double *a, double *ad);
/* sum_j a_j phi_j for per-mode values phi (e.g. shapes at a point). */
double bp_modalblock_sum(const bp_modalblock *mb, const double *y, double s, const double *phi);

#endif
