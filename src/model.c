/* model.c - model factory and the parts every model shares (model.h). */
#include "bpsim/model.h"

#include "bpsim/coupled.h"

#include <stdio.h>
#include <stdlib.h>

int bp_model_create(const bp_case *c, bp_model **out, char *err, size_t errlen)
{
    return bp_model_create_cached(c, NULL, out, err, errlen);
}

int bp_model_create_cached(const bp_case *c, bp_modecache *mc, bp_model **out, char *err,
                           size_t errlen)
{
    *out = NULL;
    switch (c->type) {
    case BP_MODEL_LINEAR:
        return bp_linear_create_cached(c, mc, out, err, errlen);
    case BP_MODEL_CABLE:
        return bp_cable_create_cached(c, mc, out, err, errlen);
    case BP_MODEL_AXIAL:
        return bp_axial_create_cached(c, mc, out, err, errlen);
    case BP_MODEL_DELAYED:
        return bp_delayed_create_cached(c, mc, out, err, errlen);
    case BP_MODEL_COUPLED:
        return bp_coupled_create_cached(c, mc, out, err, errlen);
    default:
        snprintf(err, errlen, "model.type = %s is not available in this version of bpsim "
                 "(available: linear, cable, axial, delayed, coupled)", bp_model_name(c->type));
        return 2;
    }
}

void bp_model_free(bp_model *m)
{
    if (!m)
        return;
    if (m->destroy)
        m->destroy(m);
    bp_history_free(m->hist);
    bp_jacpattern_free(&m->pattern);
    free(m->breaks_s);
    bp_motion_free(m->motion);
    free(m->y0);
    free(m);
}
