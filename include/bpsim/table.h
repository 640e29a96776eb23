/* table.h - a growable numeric table with named columns (every name carries its unit),
 * and the atomic file writing all bpsim outputs use: write to a temporary name in the
 * same directory, check every write, then rename, so a failed run leaves no partial file. */
#ifndef BPSIM_TABLE_H
#define BPSIM_TABLE_H

#include <stddef.h>

typedef struct {
    int ncols;
    char **names;
    long nrows, cap;
    double *data;      /* row-major, nrows x ncols */
} bp_table;

int bp_table_init(bp_table *t, int ncols, const char *const *names);
int bp_table_add_row(bp_table *t, const double *row);
void bp_table_free(bp_table *t);
static inline double bp_table_at(const bp_table *t, long r, int c) { return t->data[r * t->ncols + c]; }

/* mkdir -p; returns 0 or -1 with err filled. */
int bp_mkdir_p(const char *dir, char *err, size_t errlen);

/* Write `t` as CSV (header row, %.10g values) to `tmp_path`.  Returns 0 or -1 with err. */
int bp_table_write_csv(const bp_table *t, const char *tmp_path, char *err, size_t errlen);

/* A set of output files written under temporary names and committed together. */
typedef struct {
    int n;
    char tmp[16][1100], final[16][1100];
} bp_outset;

/* Reserve the next file `name` in `dir`: returns the temporary path to write to. */
const char *bp_outset_add(bp_outset *o, const char *dir, const char *name);
/* Rename every temporary to its final name (returns 0), or on failure remove them all. */
int bp_outset_commit(bp_outset *o, char *err, size_t errlen);
/* Remove every temporary (after a failure). */
void bp_outset_abort(bp_outset *o);

#endif
