/* errweight.c - error weights relative to the size of the response (errweight.h,
 * docs/solvers.md "The error norm"). */
#include "ode/errweight.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Assign the groups of a modal block at [off, off + len): q_j to gq, q_j' to gv. */
static void modal_groups(int off, int len, int gq, int gv, int *group)
{
    for (int k = 0; k < len; ++k)
        group[off + k] = (k % 2) ? gv : gq;
}

int bp_errweight_groups(const bp_layout *L, int *group, int *ngroups)
{
    static const bp_block modal[] = {BP_BLK_FLEX, BP_BLK_CABLE, BP_BLK_AXIAL};
    int g = 0;
    for (size_t b = 0; b < sizeof modal / sizeof modal[0]; ++b) {
        int len = L->len[modal[b]];
        if (len % 2)
            return -1;
        if (len > 0) {
            modal_groups(L->off[modal[b]], len, g, g + 1, group);
            g += 2;
        }
    }
    int mlen = L->len[BP_BLK_MASS], clen = L->len[BP_BLK_CHAIN];
    if ((mlen != 0 && mlen != 2 && mlen != 4) || clen % 4 || (clen > 0 && mlen != 4))
        return -1;
    if (mlen == 2) {                       /* rigid cable: theta (rad), theta' (rad/s) */
        modal_groups(L->off[BP_BLK_MASS], 2, g, g + 1, group);
        g += 2;
    } else if (mlen == 4) {                /* nodes (x, z, x', z'): the mass, the chain */
        for (int k = 0; k < 4; ++k)
            group[L->off[BP_BLK_MASS] + k] = g + k;
        for (int k = 0; k < clen; ++k)
            group[L->off[BP_BLK_CHAIN] + k] = g + k % 4;
        g += 4;
    }
    *ngroups = g;
    return 0;
}

int bp_errweight_create(const bp_layout *L, double rtol, double atol, bp_errweight **out)
{
    *out = NULL;
    if (!L || L->n <= 0 || !(rtol > 0.0) || !(atol > 0.0) || !isfinite(rtol) ||
        !isfinite(atol))
        return -1;
    bp_errweight *w = calloc(1, sizeof *w);
    if (!w)
        return -1;
    w->group = malloc((size_t)L->n * sizeof(int));
    if (!w->group || bp_errweight_groups(L, w->group, &w->ngroups)) {
        bp_errweight_free(w);
        return -1;
    }
    w->n = L->n;
    w->rtol = rtol;
    w->atol = atol;
    *out = w;
    return 0;
}

void bp_errweight_reset(bp_errweight *w)
{
    memset(w->scale, 0, sizeof w->scale);
}

int bp_errweight_eval(bp_errweight *w, const double *y, double *ewt)
{
    const int *g = w->group;
    double *S = w->scale;
    for (int i = 0; i < w->n; ++i) {
        double a = fabs(y[i]);
        if (a > S[g[i]])              /* false for NaN: a non-finite y fails below */
            S[g[i]] = a;
    }
    int ok = 1;
    for (int i = 0; i < w->n; ++i) {
        double tol = w->rtol * fmax(fabs(y[i]), S[g[i]]) + w->atol;
        ewt[i] = 1.0 / tol;
        ok &= isfinite(y[i]) && isfinite(tol) && ewt[i] > 0.0;
    }
    return ok ? 0 : -1;
}

void bp_errweight_free(bp_errweight *w)
{
    if (!w)
        return;
    free(w->group);
    free(w);
}

int bp_errweight_prepare(bp_errweight **w, bp_error_norm norm, const bp_layout *L, int n,
                         double rtol, double atol, char *err, size_t errlen)
{
    bp_errweight_free(*w);
    *w = NULL;
    if (norm != BP_ERRNORM_RESPONSE)
        return 0;
    if (!L || L->n != n) {
        if (err)
            snprintf(err, errlen, "solver.error_norm = response needs the model's state "
                     "layout (%d states; the layout gives %d)", n, L ? L->n : -1);
        return -1;
    }
    if (bp_errweight_create(L, rtol, atol, w)) {
        if (err)
            snprintf(err, errlen, "solver.error_norm = response: no groups for this state "
                     "layout, or rtol = %g, atol = %g not positive (or out of memory)", rtol,
                     atol);
        return -1;
    }
    return 0;
}
