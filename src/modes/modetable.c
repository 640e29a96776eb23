/* modetable.c - the eigensets of a case as tables (modetable.h). */
#include "modes/modetable.h"
#include "io/status.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* The N columns first had no unit in their names (Njj, Nbj); the same values follow
 * under names with the unit (Njj_kg, ...), the old names kept for the files' readers. */
static const char *const flex_cols[BP_MODETABLE_FLEX_COLS] = {
    "mode", "omega_rad_s", "w_tilde", "kappa_over_pi", "wL_over_wmx", "log10_yp_over_wmx",
    "Njj", "Nbj", "Njj_kg", "Nbj_kg"};
const char *const bp_modetable_flex_units[BP_MODETABLE_FLEX_COLS] = {
    "1", "rad/s", "1", "1", "1", "1", "kg", "kg", "kg", "kg"};
static const char *const cable_cols[BP_MODETABLE_CABLE_COLS] = {
    "mode", "omega_rad_s", "k_lc", "Njj", "Nbj", "Njj_kg", "Nbj_s2"};
const char *const bp_modetable_cable_units[BP_MODETABLE_CABLE_COLS] = {
    "1", "rad/s", "1", "kg", "s^2", "kg", "s^2"};
static const char *const axial_cols[BP_MODETABLE_AXIAL_COLS] = {
    "mode", "omega_rad_s", "Njj", "Nbj", "Njj_kg", "Nbj_s2"};
const char *const bp_modetable_axial_units[BP_MODETABLE_AXIAL_COLS] = {
    "1", "rad/s", "kg", "s^2", "kg", "s^2"};

void bp_modetable_flex_row(const bp_flexmodes *m, int j, double *row)
{
    row[0] = j + 1;
    row[1] = m->omega_rad_s[j];
    row[2] = m->w_tilde[j];
    row[3] = m->kappa[j] / M_PI;
    row[4] = m->psi_tip[j];
    row[5] = m->p.pendulum ? log10(fabs(m->Y_m[j])) : -INFINITY;
    row[6] = row[8] = m->Njj_kg[j];
    row[7] = row[9] = m->Nbj_kg[j];
}

/* shapes.csv: x_m, psi_1..psi_n at the stations, then the pendulum mass (amplitude Y_j) */
static int shape_table(const bp_case *c, const bp_flexmodes *m, bp_table *sh)
{
    int nm = m->n, np = c->shape_points, rc = -1;
    const char **names = calloc((size_t)nm + 1, sizeof(char *));
    char (*buf)[32] = calloc((size_t)nm, sizeof *buf);
    double *row = calloc((size_t)nm + 1, sizeof(double));
    if (!names || !buf || !row)
        goto done;
    names[0] = "x_m";
    for (int j = 0; j < nm; ++j) {
        snprintf(buf[j], sizeof buf[j], "psi_%d", j + 1);
        names[j + 1] = buf[j];
    }
    if (bp_table_init(sh, nm + 1, names))
        goto done;
    double L = m->p.length_m;
    for (int i = 0; i <= np; ++i) {
        row[0] = i < np ? L * i / (np - 1) : L + m->p.cable_length_m;
        for (int j = 0; j < nm; ++j)
            row[j + 1] = i < np ? bp_flexmodes_psi(m, j, row[0], 0) : m->Y_m[j];
        if (bp_table_add_row(sh, row))
            goto done;
    }
    rc = 0;
done:
    free(names);
    free(buf);
    free(row);
    return rc;
}

static int flex_set(const bp_case *c, int nm, bp_flexmodes **m)
{
    bp_flex_params fp;
    bp_case_flex_params(c, 1, 0, &fp);      /* beam.gravity included (docs/gravity.md) */
    return bp_flexmodes_create(&fp, nm, m);
}

int bp_modetable_flex(const bp_case *c, int n_modes, bp_table *modes, bp_table *shapes,
                      bp_flexmodes **set, char *err, size_t errlen)
{
    if (!c->nondimensional && !isfinite(c->EI_Nm2)) {
        snprintf(err, errlen, "%s: beam.EI_Nm2 (or beam.kappa_o) is needed for the flexural "
                 "modes (use --cable or --axial for the axial subsystems)", c->path);
        return BP_ERR_INPUT;
    }
    int nm = n_modes ? n_modes : c->flex_modes;
    if (nm < 1 || nm > 200) {
        snprintf(err, errlen, "%s: %d modes: the number of modes must be in [1, 200]", c->path,
                 nm);
        return BP_ERR_INPUT;
    }
    bp_flexmodes *m = NULL;
    if (flex_set(c, nm, &m)) {
        snprintf(err, errlen, "%s: the eigenset could not be computed", c->path);
        return BP_ERR_SOLVER;
    }
    int rc = bp_table_init(modes, BP_MODETABLE_FLEX_COLS, flex_cols);
    for (int j = 0; j < nm && !rc; ++j) {
        double row[BP_MODETABLE_FLEX_COLS];
        bp_modetable_flex_row(m, j, row);
        rc = bp_table_add_row(modes, row);
    }
    if (!rc && shapes)
        rc = shape_table(c, m, shapes);
    if (rc || !set)
        bp_flexmodes_free(m);
    else
        *set = m;
    return rc ? -1 : 0;
}

static int need_cable(const bp_case *c, char *err, size_t errlen)
{
    if (isfinite(c->EA_N) && isfinite(c->cable_density_kg_m3) && c->mass_kg > 0)
        return 0;
    snprintf(err, errlen, "%s: cable modes need cable.EA_N, cable.density_kg_m3 and "
             "pendulum.mass_kg", c->path);
    return BP_ERR_INPUT;
}

int bp_modetable_cable(const bp_case *c, int n_modes, bp_table *t, bp_cablemodes **set,
                       char *err, size_t errlen)
{
    if (need_cable(c, err, errlen))
        return BP_ERR_INPUT;
    int nm = n_modes ? n_modes : c->cable_modes;
    bp_cable_params cp;
    bp_case_cable_params(c, &cp);
    bp_cablemodes *m;
    if (bp_cablemodes_create(&cp, nm, &m)) {
        snprintf(err, errlen, "%s: the cable eigenset could not be computed", c->path);
        return BP_ERR_SOLVER;
    }
    int rc = bp_table_init(t, BP_MODETABLE_CABLE_COLS, cable_cols);
    for (int j = 0; j < nm && !rc; ++j) {
        double row[BP_MODETABLE_CABLE_COLS] = {j + 1, m->omega_rad_s[j], m->k_lc[j],
                                               m->Njj_kg[j], m->Nbj_s2[j], m->Njj_kg[j],
                                               m->Nbj_s2[j]};
        rc = bp_table_add_row(t, row);
    }
    if (rc || !set)
        bp_cablemodes_free(m);
    else
        *set = m;
    return rc ? -1 : 0;
}

int bp_modetable_axial(const bp_case *c, int n_modes, bp_table *t, bp_axialmodes **set,
                       char *err, size_t errlen)
{
    if (need_cable(c, err, errlen))
        return BP_ERR_INPUT;
    int nm = n_modes ? n_modes : c->axial_modes;
    bp_axial_params ap;
    bp_case_axial_params(c, &ap);
    bp_axialmodes *m;
    if (bp_axialmodes_create(&ap, nm, &m)) {
        snprintf(err, errlen, "%s: the extensional eigenset could not be computed", c->path);
        return BP_ERR_SOLVER;
    }
    int rc = bp_table_init(t, BP_MODETABLE_AXIAL_COLS, axial_cols);
    for (int j = 0; j < nm && !rc; ++j) {
        double row[BP_MODETABLE_AXIAL_COLS] = {j + 1, m->omega_rad_s[j], m->Njj_kg[j],
                                               m->Nbj_s2[j], m->Njj_kg[j], m->Nbj_s2[j]};
        rc = bp_table_add_row(t, row);
    }
    if (rc || !set)
        bp_axialmodes_free(m);
    else
        *set = m;
    return rc ? -1 : 0;
}
