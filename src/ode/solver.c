/* solver.c - the solver interface (solver.h) over the step types of steptype.h: one
 * bp_solver is a step type and its integrator's memory; every call dispatches through the
 * const descriptor, so the run loop and the DDE driver are the same for CVODE and ERK. */
#include "ode/solver.h"

#include <stdio.h>
#include <stdlib.h>

#include "ode/steptype.h"

struct bp_solver {
    const bp_step_type *type;
    void *impl;
};

const bp_step_type *bp_step_type_for(bp_method method)
{
    return method == BP_METHOD_ERK ? &bp_step_erk : &bp_step_cvode;
}

bp_solver_opts bp_solver_opts_from_case(const bp_case *c)
{
    bp_solver_opts o = {.method = c->method, .erk_order = c->erk_order,
                        .erk_pair8 = c->erk_pair8,
                        .linear_solver = c->linear_solver, .rtol = c->rtol, .atol = c->atol,
                        .error_norm = c->error_norm,
                        .max_steps = c->max_steps, .max_step_s = c->max_step_s};
    return o;
}

int bp_solver_create(const bp_ode *ode, const bp_solver_opts *o, double t0, const double *y0,
                     bp_solver **out, char *err, size_t errlen)
{
    *out = NULL;
    if (o->method != BP_METHOD_BDF && o->method != BP_METHOD_ADAMS &&
        o->method != BP_METHOD_ERK) {
        snprintf(err, errlen, "solver.method = %s does not integrate (resolve it first)",
                 bp_method_name(o->method));
        return -1;
    }
    bp_solver *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "calloc returned NULL (out of memory?)");
        return -1;
    }
    s->type = bp_step_type_for(o->method);
    int rc = s->type->create(ode, o, t0, y0, &s->impl, err, errlen);
    if (rc) {
        free(s);
        return rc;
    }
    *out = s;
    return 0;
}

int bp_solver_reinit(bp_solver *s, double t0, const double *y0)
{
    return s->type->reinit(s->impl, t0, y0);
}

int bp_solver_set_stop(bp_solver *s, double tstop)
{
    return s->type->set_stop(s->impl, tstop);
}

int bp_solver_advance(bp_solver *s, double tout, int one_step, double *t_reached, double *y,
                      char *err, size_t errlen)
{
    return s->type->advance(s->impl, tout, one_step, t_reached, y, err, errlen);
}

int bp_solver_dky(bp_solver *s, double t, int k, double *out)
{
    return s->type->dky(s->impl, t, k, out);
}

int bp_solver_error_weights(bp_solver *s, double *w)
{
    return s->type->error_weights(s->impl, w);
}

void bp_solver_get_stats(const bp_solver *s, bp_solver_stats *st)
{
    s->type->get_stats(s->impl, st);
}

int bp_solver_lands_on_outputs(const bp_solver *s)
{
    return s->type->lands_on_outputs;
}

const char *bp_solver_type_name(const bp_solver *s)
{
    return s->type->name;
}

void bp_solver_free(bp_solver *s)
{
    if (!s)
        return;
    s->type->destroy(s->impl);
    free(s);
}

/* --- reuse across runs ------------------------------------------------------------- */

int bp_solver_acquire(bp_solver_slot *slot, const bp_ode *ode, const bp_solver_opts *o,
                      double t0, const double *y0, bp_solver **out, char *err, size_t errlen)
{
    *out = NULL;
    if (slot && slot->idle) {
        bp_solver *s = slot->idle;
        slot->idle = NULL;
        if (s->type == bp_step_type_for(o->method) &&
            s->type->recycle(s->impl, ode, o, t0, y0) == 0) {
            slot->reused++;
            *out = s;
            return 0;
        }
        bp_solver_free(s);      /* another shape (or a failed re-init): start afresh */
    }
    int rc = bp_solver_create(ode, o, t0, y0, out, err, errlen);
    if (!rc && slot)
        slot->created++;
    return rc;
}

void bp_solver_release(bp_solver_slot *slot, bp_solver *s, int reusable)
{
    if (!s)
        return;
    if (!slot || !reusable) {
        bp_solver_free(s);
        return;
    }
    bp_solver_free(slot->idle);
    slot->idle = s;
}

void bp_solver_slot_clear(bp_solver_slot *slot)
{
    if (!slot)
        return;
    bp_solver_free(slot->idle);
    slot->idle = NULL;
}
