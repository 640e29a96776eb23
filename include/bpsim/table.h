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

/* A set of output files written under temporary names and committed together.
 *
 * Signals: every temporary name is also entered in a fixed-size, preallocated registry
 * of live temporaries (table.c) that bp_outset_catch_signals' handler reads.  A SIGINT,
 * SIGTERM or SIGHUP that arrives before the commit unlinks the registered temporaries
 * (only those of this process), restores the default disposition and re-raises the
 * signal, so the exit status stays 128 + signal and nothing is left behind.  The commit
 * is all-or-nothing with respect to these signals: they are blocked around the rename
 * loop (and a handler running on another thread, e.g. OpenBLAS's, defers the signal), so
 * a signal during the commit takes effect after the last rename, with every final file
 * in place.  (A rename that fails for another reason still leaves the files renamed
 * before it: bp_outset_commit reports it and removes the remaining temporaries.) */
typedef struct {
    int n;
    int slot[16];      /* registry slot + 1 of each temporary (0: not registered) */
    char tmp[16][1100], final[16][1100];
} bp_outset;

/* Reserve the next file `name` in `dir`: returns the temporary path to write to (NULL
 * when the set is full).  If the registry is full (64 live temporaries in the process),
 * the file is written and committed as usual but not removed by a signal. */
const char *bp_outset_add(bp_outset *o, const char *dir, const char *name);
/* Rename every temporary to its final name (returns 0), or on failure remove them all. */
int bp_outset_commit(bp_outset *o, char *err, size_t errlen);
/* Remove every temporary (after a failure). */
void bp_outset_abort(bp_outset *o);

/* Install the handler described above for SIGINT, SIGTERM and SIGHUP (a signal that is
 * ignored, e.g. SIGHUP under nohup, stays ignored).  For the single-process commands
 * (bpsim run, modes, compare, converge); bpsim sweep keeps its own handlers, and its
 * forked workers reset theirs to SIG_DFL.  A forked child that keeps the handler
 * removes nothing: entries are tagged with the registering process's id.  Returns 0, or
 * -1 if sigaction failed. */
int bp_outset_catch_signals(void);

/* Test only: call hook(k, ctx) inside bp_outset_commit after the k-th rename (k = 1..n),
 * with the signals blocked.  NULL removes it. */
void bp_outset_set_commit_hook(void (*hook)(int renamed, void *ctx), void *ctx);

#endif
