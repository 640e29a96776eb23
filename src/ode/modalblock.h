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
    double *coef;                 /* 3 per mode, from omega and zeta at init (owned):
                                     -w^2, 2 zeta w, w^2 (the RHS's products, once)   */
} bp_modalblock;

/* Describe block `b` of layout L (omega_rad_s and zeta fixed from here on; the N~ values
 * may still change); once per block, freed by bp_modalblock_free.  Returns 0, or -1 (no
 * memory). */
int bp_modalblock_init(bp_modalblock *mb, const bp_layout *L, bp_block b,
                       const double *omega_rad_s, const double *nb_over_njj, double zeta);
/* Free what init allocated (a zeroed or freed block is fine). */
void bp_modalblock_free(bp_modalblock *mb);
/* ydot of the block's states for load s, s' (other forcing may be added by the caller).
 * Inline, with the block's fields in locals and the per-mode products of omega and zeta
 * from init (the same values, rounded the same way): it runs in every RHS evaluation
 * (docs/bench.md, the erk floor). */
static inline void bp_modalblock_rhs(const bp_modalblock *mb, const double *y, double s,
                                     double s_dot, double *ydot)
{
    const double *yb = y + mb->off, *cf = mb->coef, *nb = mb->nb_over_njj;
    double *yd = ydot + mb->off;
    int n = mb->n;
    if (mb->zeta == 0.0) {
        /* undamped (the paper's cases): the damping products are +-0 and change no value
         * (at most the sign of an exactly zero derivative; a non-finite v is still caught
         * through the displacement row, yd = v) */
        for (int j = 0; j < n; ++j) {
            double mw2 = cf[3 * j], w2 = cf[3 * j + 2], q = yb[2 * j], v = yb[2 * j + 1];
            yd[2 * j] = v;
            yd[2 * j + 1] = mw2 * q + nb[j] * (w2 * s);
        }
        return;
    }
    for (int j = 0; j < n; ++j) {
        double mw2 = cf[3 * j], cz = cf[3 * j + 1], w2 = cf[3 * j + 2];
        double q = yb[2 * j], v = yb[2 * j + 1];
        yd[2 * j] = v;
        yd[2 * j + 1] = mw2 * q - cz * v + nb[j] * (w2 * s + cz * s_dot);
    }
}
/* Declare the block's 2x2 Jacobian entries (3 per mode) in p; returns 0 or -1. */
int bp_modalblock_pattern(bp_modalblock *mb, bp_jacpattern *p);
/* Write the block's Jacobian slot values. */
void bp_modalblock_jac(const bp_modalblock *mb, double *slot_vals);
/* Static-corrected relative coordinate a_j (and a_j' when ad != NULL). */
static inline void bp_modalblock_rel(const bp_modalblock *mb, const double *y, int j,
                                     double s, double s_dot, double *a, double *ad)
{
    const double *yb = y + mb->off;
    *a = yb[2 * j] - mb->nb_over_njj[j] * s;
    if (ad)
        *ad = yb[2 * j + 1] - mb->nb_over_njj[j] * s_dot;
}
/* sum_j a_j phi_j for per-mode values phi (e.g. shapes at a point). */
static inline double bp_modalblock_sum(const bp_modalblock *mb, const double *y, double s,
                                       const double *phi)
{
    const double *yb = y + mb->off, *nb = mb->nb_over_njj;
    double acc = 0.0;
    int n = mb->n;
    for (int j = 0; j < n; ++j)
        acc += (yb[2 * j] - nb[j] * s) * phi[j];
    return acc;
}

#endif
