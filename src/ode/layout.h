/* layout.h - the one state-vector layout shared by every bpsim model (docs/models.md §8).
 * Each block of modal oscillators stores (q_j, dq_j/dt) interleaved, so the Jacobian is
 * 2x2 block-diagonal per mode plus a few coupling rows and columns (an arrow). */
#ifndef BPSIM_LAYOUT_H
#define BPSIM_LAYOUT_H

typedef enum {
    BP_BLK_FLEX,   /* beam-pendulum (or lone-beam) flexural modes: absolute modal coords */
    BP_BLK_CABLE,  /* cable extensional modes (tip mass), total modal coords b_cj       */
    BP_BLK_AXIAL,  /* coupled beam-cable extensional modes                              */
    BP_BLK_MASS,   /* nonlinear pendulum-mass coordinates (coupled model)               */
    BP_BLK_CHAIN,  /* distributed cable: lumped-mass chain coordinates (coupled model)  */
    BP_BLK_COUNT
} bp_block;

typedef struct {
    int n;                     /* total number of states                         */
    int off[BP_BLK_COUNT];     /* first state of each block                      */
    int len[BP_BLK_COUNT];     /* number of states in each block                 */
} bp_layout;

/* Lay out blocks in the enum's order; modal blocks get 2 states per mode, the mass and
 * chain blocks take the number of states given.  Returns 0, or -1 on a negative size. */
int bp_layout_init(bp_layout *L, int flex_modes, int cable_modes, int axial_modes,
                   int mass_states, int chain_states);

/* Index of mode j's displacement and velocity in a modal block. */
static inline int bp_q(const bp_layout *L, bp_block b, int j) { return L->off[b] + 2 * j; }
static inline int bp_v(const bp_layout *L, bp_block b, int j) { return L->off[b] + 2 * j + 1; }
static inline int bp_modes_in(const bp_layout *L, bp_block b) { return L->len[b] / 2; }

#endif
