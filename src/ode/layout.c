/* layout.c - state-vector layout (docs/models.md §8). */
#include "ode/layout.h"

int bp_layout_init(bp_layout *L, int flex_modes, int cable_modes, int axial_modes,
                   int mass_states, int chain_states)
{
    int len[BP_BLK_COUNT] = {2 * flex_modes, 2 * cable_modes, 2 * axial_modes, mass_states,
                             chain_states};
    int off = 0;
    for (int b = 0; b < BP_BLK_COUNT; ++b) {
        if (len[b] < 0)
            return -1;
        L->off[b] = off;
        L->len[b] = len[b];
        off += len[b];
    }
    L->n = off;
    return 0;
}
