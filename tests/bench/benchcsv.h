/* benchcsv.h - the CSV a bench driver writes (--csv PATH), created as bpsim creates its
 * outputs (docs/reliability.md §1): the rows are printed to memory, then committed whole
 * under a new O_EXCL|O_NOFOLLOW temporary renamed to PATH (bp_fs_write_atomic), so a
 * file or link already at PATH is replaced, never written through. */
#ifndef BPSIM_BENCHCSV_H
#define BPSIM_BENCHCSV_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/safefs.h"

typedef struct {
    FILE *f;        /* where the rows are printed */
    char *buf;      /* what they are, once closed */
    size_t len;
} bench_csv;

/* Start the CSV: returns the stream to print the rows to, or NULL (out of memory). */
static inline FILE *bench_csv_open(bench_csv *c)
{
    c->buf = NULL;
    c->len = 0;
    c->f = open_memstream(&c->buf, &c->len);
    return c->f;
}

/* Close the stream and commit the rows to path (a directory part must exist).  Returns 0,
 * or 4 with the reason on stderr (nothing is left at path's temporary). */
static inline int bench_csv_close(bench_csv *c, const char *path)
{
    int bad = fclose(c->f) != 0;
    char dir[4096], err[1024] = "out of memory";
    const char *slash = strrchr(path, '/'), *name = slash ? slash + 1 : path;
    if (slash == path) snprintf(dir, sizeof dir, "/");
    else snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - path) : 1, slash ? path : ".");
    int dfd = bad ? -1 : bp_fs_open_dir(dir, NULL, 0, err, sizeof err);
    const char *parts[1] = {c->buf};
    bad = dfd < 0 || bp_fs_write_atomic(dfd, dir, name, parts, 1, 0, err, sizeof err);
    if (dfd >= 0) close(dfd);
    free(c->buf);
    c->buf = NULL;
    if (bad) {
        fprintf(stderr, "%s: %s\n", path, err);
        return 4;
    }
    return 0;
}

#endif
