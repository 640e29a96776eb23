/* apitable.c - the public interface's tables (apitable.h, bpsim.h). */
#include "api/apitable.h"

#include <stdlib.h>
#include <string.h>

void bp_apitable_view(bpsim_table *t, const bp_table *data)
{
    memset(t, 0, sizeof *t);
    t->t = data;
}

/* Name suffixes and their units, longest first (every name carries its unit: README). */
static const struct { const char *suffix, *unit; } suffixes[] = {
    {"_m_s2", "m/s^2"}, {"_rad_s2", "rad/s^2"}, {"_m_s", "m/s"}, {"_rad_s", "rad/s"},
    {"_kg_m3", "kg/m^3"}, {"_kg_m", "kg/m"}, {"_Nm2", "N m^2"}, {"_m2", "m^2"},
    {"_Pa", "Pa"}, {"_rad", "rad"}, {"_kg", "kg"}, {"_N", "N"}, {"_J", "J"}, {"_m", "m"},
    {"_s", "s"},
};

const char *bp_unit_of(const char *name)
{
    if (strstr(name, "_m_at_"))          /* snapshots: w_m_at_<time>s */
        return "m";
    size_t n = strlen(name);
    for (size_t i = 0; i < sizeof suffixes / sizeof suffixes[0]; ++i) {
        size_t k = strlen(suffixes[i].suffix);
        if (n > k && !strcmp(name + n - k, suffixes[i].suffix))
            return suffixes[i].unit;
    }
    return "1";
}

const char *bpsim_unit(const char *column_name)
{
    return column_name ? bp_unit_of(column_name) : NULL;
}

int bpsim_table_ncols(const bpsim_table *t) { return t ? t->t->ncols : 0; }
long bpsim_table_nrows(const bpsim_table *t) { return t ? t->t->nrows : 0; }

const char *bpsim_table_name(const bpsim_table *t, int col)
{
    return t && col >= 0 && col < t->t->ncols ? t->t->names[col] : NULL;
}

const char *bpsim_table_unit(const bpsim_table *t, int col)
{
    const char *name = bpsim_table_name(t, col);
    if (!name)
        return NULL;
    return t->units ? t->units[col] : bp_unit_of(name);
}

int bpsim_table_find(const bpsim_table *t, const char *name)
{
    return t ? bp_table_col(t->t, name) : -1;
}

bpsim_status bpsim_table_column(const bpsim_table *t, int col, double *out)
{
    if (!t || !out || col < 0 || col >= t->t->ncols)
        return BPSIM_ERR_USAGE;
    for (long i = 0; i < t->t->nrows; ++i)
        out[i] = bp_table_at(t->t, i, col);
    return BPSIM_OK;
}

const double *bpsim_table_data(const bpsim_table *t) { return t ? t->t->data : NULL; }

void bpsim_table_free(bpsim_table *t)
{
    if (!t || !t->owned)
        return;
    bp_table_free(&t->own);
    free(t);
}
