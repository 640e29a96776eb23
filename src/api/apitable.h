/* apitable.h - the public interface's tables (bpsim.h: bpsim_table) and the pieces of
 * api.c that api_modes.c and api_sweep.c share.  Private to the library. */
#ifndef BPSIM_APITABLE_H
#define BPSIM_APITABLE_H

#include "bpsim/bpsim.h"
#include "io/case.h"
#include "io/table.h"

struct bpsim_table {
    bp_table own;               /* the data of a table the caller frees (bpsim_modes)  */
    const bp_table *t;          /* the data: &own, or a result's table                 */
    const char *const *units;   /* per column, or NULL: from the names (bp_unit_of)    */
    int owned;                  /* 1: bpsim_table_free frees it                        */
};

/* t as a view of data (owned by someone else). */
void bp_apitable_view(bpsim_table *t, const bp_table *data);

/* The unit a column name carries in its suffix: "wL_m" -> "m", "uc_tip_acc_m_s2" ->
 * "m/s^2", "w_m_at_0.5s" -> "m"; "1" when it carries none (dimensionless). */
const char *bp_unit_of(const char *name);

/* Fill err (when not NULL) with status s and the formatted message; returns s. */
bpsim_status bp_api_fail(bpsim_error *err, bpsim_status s, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Parse and validate case c (its text and overrides) into out: bp_case_load_text's
 * return and error. */
int bp_api_case_parse(const bpsim_case *c, int modes_only, bp_case *out, bp_case_error *ce);

#endif
