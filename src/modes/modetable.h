/* modetable.h - the eigensets of a case as tables: the beam-pendulum modes and their
 * shapes (modes.csv, shapes.csv), the cable + tip-mass modes (cable_modes.csv) and the
 * coupled beam-cable extensional modes (axial_modes.csv), shared by `bpsim modes` and
 * the public interface (bpsim.h). */
#ifndef BPSIM_MODETABLE_H
#define BPSIM_MODETABLE_H

#include <stddef.h>

#include "modes/axialmodes.h"
#include "modes/cablemodes.h"
#include "io/case.h"
#include "modes/flexmodes.h"
#include "io/table.h"

#define BP_MODETABLE_FLEX_COLS 10
#define BP_MODETABLE_CABLE_COLS 7
#define BP_MODETABLE_AXIAL_COLS 6

/* The units of the columns of each table.  The N columns are there twice: first under
 * their old names without a unit (Njj, Nbj: a public interface kept as it is), then
 * under names that carry it (Njj_kg, Nbj_kg; Nbj_s2 for the cable and axial sets). */
extern const char *const bp_modetable_flex_units[BP_MODETABLE_FLEX_COLS];
extern const char *const bp_modetable_cable_units[BP_MODETABLE_CABLE_COLS];
extern const char *const bp_modetable_axial_units[BP_MODETABLE_AXIAL_COLS];

/* Row j of modes.csv (BP_MODETABLE_FLEX_COLS values) from the eigenset m. */
void bp_modetable_flex_row(const bp_flexmodes *m, int j, double *row);

/* The beam-pendulum eigenset of c (n_modes 0: model.flex_modes) as modes.csv's table and,
 * when shapes is not NULL, shapes.csv's (x_m at output.shape_points stations, then the
 * pendulum mass at x = lb + lc).  *set (when not NULL) receives the eigenset, to be freed
 * by the caller.  Returns 0; 2 (the case has no flexural data; err), 3 (the eigenset
 * could not be computed; err) or -1 (no memory). */
int bp_modetable_flex(const bp_case *c, int n_modes, bp_table *modes, bp_table *shapes,
                      bp_flexmodes **set, char *err, size_t errlen);
/* The cable + tip-mass eigenset (n_modes 0: cable.modes); returns as bp_modetable_flex. */
int bp_modetable_cable(const bp_case *c, int n_modes, bp_table *t, bp_cablemodes **set,
                       char *err, size_t errlen);
/* The coupled extensional eigenset (n_modes 0: axial.modes); returns as bp_modetable_flex. */
int bp_modetable_axial(const bp_case *c, int n_modes, bp_table *t, bp_axialmodes **set,
                       char *err, size_t errlen);

#endif
