/* modalblock.c - displacement-form modal oscillator block (modalblock.h). */
#include "ode/modalblock.h"

#include <stdlib.h>

int bp_modalblock_init(bp_modalblock *mb, const bp_layout *L, bp_block b,
                       const double *omega_rad_s, const double *nb_over_njj, double zeta)
{
    mb->n = bp_modes_in(L, b);
    mb->off = L->off[b];
    mb->omega_rad_s = omega_rad_s;
    mb->nb_over_njj = nb_over_njj;
    mb->zeta = zeta;
    mb->slot0 = -1;
    mb->coef = malloc(3 * (size_t)(mb->n > 0 ? mb->n : 1) * sizeof(double));
    if (!mb->coef)
        return -1;
    for (int j = 0; j < mb->n; ++j) {
        double w = omega_rad_s[j];
        mb->coef[3 * j] = -w * w;             /* as the RHS wrote -w * w * q: (-w) w   */
        mb->coef[3 * j + 1] = 2.0 * zeta * w;
        mb->coef[3 * j + 2] = w * w;
    }
    return 0;
}

void bp_modalblock_free(bp_modalblock *mb)
{
    free(mb->coef);
    mb->coef = NULL;
}

int bp_modalblock_pattern(bp_modalblock *mb, bp_jacpattern *p)
{
    for (int j = 0; j < mb->n; ++j) {
        int q = mb->off + 2 * j, v = q + 1;
        int s = bp_jacpattern_add(p, q, v);
        if (s < 0 || bp_jacpattern_add(p, v, q) < 0 || bp_jacpattern_add(p, v, v) < 0)
            return -1;
        if (j == 0)
            mb->slot0 = s;
    }
    return 0;
}

void bp_modalblock_jac(const bp_modalblock *mb, double *slot_vals)
{
    double *sl = slot_vals + mb->slot0;
    for (int j = 0; j < mb->n; ++j) {
        double w = mb->omega_rad_s[j];
        sl[3 * j] = 1.0;                      /* d(q')/dv */
        sl[3 * j + 1] = -w * w;               /* d(v')/dq */
        sl[3 * j + 2] = -2.0 * mb->zeta * w;  /* d(v')/dv */
    }
}

