/* table.c - named numeric tables and atomic output files (table.h). */
#include "bpsim/table.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int bp_table_init(bp_table *t, int ncols, const char *const *names)
{
    memset(t, 0, sizeof *t);
    t->ncols = ncols;
    t->names = calloc((size_t)ncols, sizeof(char *));
    if (!t->names)
        return -1;
    for (int i = 0; i < ncols; ++i) {
        t->names[i] = strdup(names[i]);
        if (!t->names[i])
            return -1;
    }
    return 0;
}

int bp_table_add_row(bp_table *t, const double *row)
{
    if (t->nrows == t->cap) {
        long cap = t->cap ? 2 * t->cap : 256;
        double *d = realloc(t->data, (size_t)cap * (size_t)t->ncols * sizeof(double));
        if (!d)
            return -1;
        t->data = d;
        t->cap = cap;
    }
    memcpy(t->data + t->nrows * t->ncols, row, (size_t)t->ncols * sizeof(double));
    t->nrows++;
    return 0;
}

void bp_table_free(bp_table *t)
{
    if (t->names)
        for (int i = 0; i < t->ncols; ++i)
            free(t->names[i]);
    free(t->names);
    free(t->data);
    memset(t, 0, sizeof *t);
}

int bp_mkdir_p(const char *dir, char *err, size_t errlen)
{
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; ; ++p) {
        if (*p == '/' || *p == 0) {
            char saved = *p;
            *p = 0;
            if (mkdir(buf, 0777) && errno != EEXIST) {
                snprintf(err, errlen, "cannot create directory %s: %s", buf, strerror(errno));
                return -1;
            }
            *p = saved;
            if (!saved)
                break;
        }
    }
    struct stat st;
    if (stat(dir, &st) || !S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s is not a directory", dir);
        return -1;
    }
    return 0;
}

int bp_table_write_csv(const bp_table *t, const char *tmp_path, char *err, size_t errlen)
{
    FILE *fp = fopen(tmp_path, "w");
    if (!fp) {
        snprintf(err, errlen, "cannot write %s: %s", tmp_path, strerror(errno));
        return -1;
    }
    int bad = 0;
    for (int c = 0; c < t->ncols; ++c)
        bad |= fprintf(fp, "%s%s", c ? "," : "", t->names[c]) < 0;
    bad |= fputc('\n', fp) == EOF;
    for (long r = 0; r < t->nrows && !bad; ++r) {
        for (int c = 0; c < t->ncols; ++c)
            bad |= fprintf(fp, "%s%.10g", c ? "," : "", bp_table_at(t, r, c)) < 0;
        bad |= fputc('\n', fp) == EOF;
    }
    bad |= fflush(fp) != 0;
    bad |= ferror(fp) != 0;
    if (fclose(fp) != 0)
        bad = 1;
    if (bad) {
        snprintf(err, errlen, "error writing %s: %s (disk full?)", tmp_path, strerror(errno));
        remove(tmp_path);
        return -1;
    }
    return 0;
}

const char *bp_outset_add(bp_outset *o, const char *dir, const char *name)
{
    if (o->n >= 16)
        return NULL;
    snprintf(o->final[o->n], sizeof o->final[0], "%s/%s", dir, name);
    snprintf(o->tmp[o->n], sizeof o->tmp[0], "%s/.%s.tmp.%ld", dir, name, (long)getpid());
    return o->tmp[o->n++];
}

void bp_outset_abort(bp_outset *o)
{
    for (int i = 0; i < o->n; ++i)
        remove(o->tmp[i]);
    o->n = 0;
}

int bp_outset_commit(bp_outset *o, char *err, size_t errlen)
{
    for (int i = 0; i < o->n; ++i)
        if (rename(o->tmp[i], o->final[i])) {
            snprintf(err, errlen, "cannot rename %s to %s: %s", o->tmp[i], o->final[i],
                     strerror(errno));
            bp_outset_abort(o);
            return -1;
        }
    o->n = 0;
    return 0;
}
