/* model.c - the registry of model descriptors and the parts every model shares (model.h). */
#include "models/model.h"
#include "io/status.h"

#include <stdio.h>
#include <stdlib.h>

static const bp_model_desc *const registry[] = {
    &bp_model_linear, &bp_model_cable, &bp_model_axial, &bp_model_delayed, &bp_model_coupled,
};

const bp_model_desc *bp_model_desc_of(bp_model_type t)
{
    for (size_t i = 0; i < sizeof registry / sizeof registry[0]; ++i)
        if (registry[i]->type == t)
            return registry[i];
    return NULL;
}

int bp_model_build(const bp_model_ctx *ctx, bp_model **out)
{
    *out = NULL;
    const bp_model_desc *d = bp_model_desc_of(ctx->c->type);
    if (!d) {
        snprintf(ctx->err, ctx->errlen, "model.type = %s is not available in this version of "
                 "bpsim (available: linear, cable, axial, delayed, coupled)",
                 bp_model_name(ctx->c->type));
        return BP_ERR_INPUT;
    }
    return d->create(ctx, out);
}

int bp_model_create(const bp_case *c, bp_model **out, char *err, size_t errlen)
{
    bp_model_ctx ctx = {.c = c, .cache = NULL, .err = err, .errlen = errlen};
    return bp_model_build(&ctx, out);
}

void bp_model_free(bp_model *m)
{
    if (!m)
        return;
    if (m->destroy)
        m->destroy(m);
    if (m->delay) {
        bp_history_free(m->delay->hist);
        free(m->delay);
    }
    bp_jacpattern_free(&m->pattern);
    free(m->breaks_s);
    bp_motion_free(m->motion);
    free(m->y0);
    free(m);
}
