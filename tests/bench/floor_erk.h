/* floor_erk.h - the ERKStep every minimal driver runs, configured as bpsim's erk method
 * is by default (docs/solvers.md): the Prince-Dormand 8(7) pair as bpsim builds it
 * (erktable.h: the derivative at each new point evaluated, not ARKODE 6.4's copy of the
 * last stage's), the cubic Hermite interpolant, scalar tolerances, no step limit to
 * speak of.  One place, so that the three floors of the erk comparison cannot drift
 * apart in their settings. */
#ifndef BPSIM_FLOOR_ERK_H
#define BPSIM_FLOOR_ERK_H

#include <arkode/arkode_erkstep.h>

#include "ode/erktable.h"

/* A configured ERKStep from t = 0 at y, with data as the RHS's user data; NULL when
 * ARKODE refuses any setting (the memory is then freed). */
static inline void *floor_erk_create(ARKRhsFn rhs, N_Vector y, SUNContext ctx, void *data,
                                     double rtol, double atol)
{
    void *ark = ERKStepCreate(rhs, 0.0, y, ctx);
    ARKodeButcherTable B = NULL;
    if (ark && (bp_erk_table_create(8, BP_ERK8_PRINCE_DORMAND, &B) < 0 ||
                ERKStepSetUserData(ark, data) < 0 || ERKStepSetTable(ark, B) < 0 ||
                ERKStepSetInterpolantDegree(ark, 3) < 0 ||
                ERKStepSStolerances(ark, rtol, atol) < 0 ||
                ERKStepSetMaxNumSteps(ark, 100000000L) < 0))
        ERKStepFree(&ark);
    ARKodeButcherTable_Free(B);
    return ark;
}

#endif
