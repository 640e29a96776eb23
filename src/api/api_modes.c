/* api_modes.c - bpsim_modes (bpsim.h): the eigensets of a case as tables, validated as
 * `bpsim modes CASE` validates it (the nondimensional form kappa_o, mu_r is accepted). */
#include <stdlib.h>

#include "api/apitable.h"
#include "modes/modetable.h"

static bpsim_status fill(const bp_case *c, bpsim_modes_kind kind, int n, bpsim_table *t,
                         bpsim_error *err)
{
    char msg[1024] = "";
    bp_table scratch;
    int rc;
    switch (kind) {
    case BPSIM_MODES_FLEX:
        t->units = bp_modetable_flex_units;
        rc = bp_modetable_flex(c, n, &t->own, NULL, NULL, msg, sizeof msg);
        break;
    case BPSIM_MODES_SHAPES:
        rc = bp_modetable_flex(c, n, &scratch, &t->own, NULL, msg, sizeof msg);
        if (!rc)
            bp_table_free(&scratch);
        break;
    case BPSIM_MODES_CABLE:
        t->units = bp_modetable_cable_units;
        rc = bp_modetable_cable(c, n, &t->own, NULL, msg, sizeof msg);
        break;
    case BPSIM_MODES_AXIAL:
        t->units = bp_modetable_axial_units;
        rc = bp_modetable_axial(c, n, &t->own, NULL, msg, sizeof msg);
        break;
    default:
        return bp_api_fail(err, BPSIM_ERR_USAGE, "bpsim_modes: unknown kind %d", (int)kind);
    }
    if (rc)
        return bp_api_fail(err, rc < 0 ? BPSIM_ERR_NOMEM : rc == 2 ? BPSIM_ERR_INPUT
                                                                   : BPSIM_ERR_SOLVER,
                           "%s", rc < 0 ? "out of memory" : msg);
    return BPSIM_OK;
}

bpsim_status bpsim_modes(const bpsim_case *cs, bpsim_modes_kind kind, int n_modes,
                         bpsim_table **out, bpsim_error *err)
{
    if (!cs || !out)
        return bp_api_fail(err, BPSIM_ERR_USAGE, "bpsim_modes: NULL argument");
    if (n_modes < 0 || n_modes > 200)
        return bp_api_fail(err, BPSIM_ERR_INPUT, "--modes needs an integer in [1, 200]");
    bp_case *c = malloc(sizeof *c);
    bpsim_table *t = calloc(1, sizeof *t);
    if (!c || !t) {
        free(c);
        free(t);
        return bp_api_fail(err, BPSIM_ERR_NOMEM, "out of memory");
    }
    bp_case_error ce;
    bpsim_status s = BPSIM_OK;
    if (bp_api_case_parse(cs, 1, c, &ce)) {
        char buf[2048];
        bp_case_error_format(&ce, buf, sizeof buf);
        s = bp_api_fail(err, BPSIM_ERR_INPUT, "%s", buf);
    } else {
        t->owned = 1;
        t->t = &t->own;
        s = fill(c, kind, n_modes, t, err);
    }
    free(c);
    if (s) {
        bp_table_free(&t->own);
        free(t);
        return s;
    }
    *out = t;
    return BPSIM_OK;
}
