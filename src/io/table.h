/* table.h - a growable numeric table with named columns (every name carries its unit),
 * and the atomic file writing all bpsim outputs use: write to a temporary name in the
 * same directory, check every write, then rename, so a failed run leaves no partial file. */
#ifndef BPSIM_TABLE_H
#define BPSIM_TABLE_H

#include <stddef.h>
#include <stdio.h>

#include "io/safefs.h"

typedef struct {
    int ncols;
    char **names;
    long nrows, cap;
    double *data;      /* row-major, nrows x ncols */
} bp_table;

int bp_table_init(bp_table *t, int ncols, const char *const *names);
int bp_table_add_row(bp_table *t, const double *row);
void bp_table_free(bp_table *t);
/* The index of the column called name, or -1 when t has none. */
int bp_table_col(const bp_table *t, const char *name);
static inline double bp_table_at(const bp_table *t, long r, int c) { return t->data[r * t->ncols + c]; }

/* mkdir -p (safefs.h: any length, the real errno in err); returns 0 or -1 with err. */
int bp_mkdir_p(const char *dir, char *err, size_t errlen);

/* Write `t` as CSV (header row, %.10g values) to fp.  Returns 0 or -1 (errno set). */
int bp_table_print_csv(const bp_table *t, FILE *fp);

/* A set of output files of one directory, written under temporary names and committed
 * together (docs/reliability.md §1-§3).
 *
 * bp_outset_open creates the directory (mkdir -p; an empty or all-blank name is refused)
 * and keeps its descriptor; every file is a new temporary of that descriptor, created
 * with O_CREAT|O_EXCL|O_NOFOLLOW under a random name (safefs.h), so nothing planted in
 * the directory is ever opened or written through, and every rename stays inside it.
 *
 * The commit closes every temporary (a write error, e.g. a full disk, fails it with the
 * real errno), then checks that every final name can be replaced (absent, a file or a
 * link; a directory there is refused) before the first rename, then renames.  Where the
 * file system supports it a final name that exists is swapped with its temporary
 * (renameat2 RENAME_EXCHANGE), so a rename that still fails rolls the earlier ones back:
 * on failure the directory holds what it held before, and "no output written" is true.
 *
 * Signals: every temporary is also entered in a fixed-size, preallocated registry of
 * live temporaries (table.c) that bp_outset_catch_signals' handler reads.  A SIGINT,
 * SIGTERM or SIGHUP that arrives before the commit unlinks the registered temporaries
 * (only those of this process), restores the default disposition and re-raises the
 * signal, so the exit status stays 128 + signal and nothing is left behind.  The commit
 * is all-or-nothing with respect to these signals: they are blocked around the rename
 * loop (and a handler running on another thread, e.g. OpenBLAS's, defers the signal), so
 * a signal during the commit takes effect after the last rename, with every final file
 * in place. */
#define BP_OUTSET_MAX 16
typedef struct {
    int open;          /* dirfd is valid */
    int failed;        /* a file of the set could not be created or written */
    int dirfd;
    char *label;       /* the directory as given (messages) */
    int n;
    int slot[BP_OUTSET_MAX];     /* registry slot + 1 of each temporary (0: not registered) */
    FILE *fp[BP_OUTSET_MAX];     /* the open temporaries (NULL once closed) */
    char tmp[BP_OUTSET_MAX][BP_FS_NAME_MAX], final[BP_OUTSET_MAX][BP_FS_NAME_MAX];
} bp_outset;

/* Start a set in dir (created), or in dir/sub when sub is not NULL (each component of
 * sub is a directory bpsim owns: created, and opened without following links).
 * Returns 0 or -1 with err; bp_outset_abort is safe after either. */
int bp_outset_open(bp_outset *o, const char *dir, const char *sub, char *err, size_t errlen);
/* Create the temporary of the final file `name` and return it open for writing (the set
 * owns it: the commit closes it).  NULL with err when it cannot be created or the set is
 * full (BP_OUTSET_MAX files).  If the registry is full (64 live temporaries in the
 * process), the file is written and committed as usual but not removed by a signal. */
FILE *bp_outset_file(bp_outset *o, const char *name, char *err, size_t errlen);
/* bp_outset_file + bp_table_print_csv / fputs text.  Returns 0 or -1 with err. */
int bp_outset_table(bp_outset *o, const char *name, const bp_table *t, char *err,
                    size_t errlen);
int bp_outset_text(bp_outset *o, const char *name, const char *text, char *err,
                   size_t errlen);
/* Close and check every file, check every final name, rename them all into place
 * (returns 0), or on failure leave the directory as it was and remove every temporary
 * (-1 with err).  Ends the set either way. */
int bp_outset_commit(bp_outset *o, char *err, size_t errlen);
/* Remove every temporary and end the set (after a failure; safe to repeat). */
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
