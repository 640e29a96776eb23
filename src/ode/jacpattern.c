/* jacpattern.c - slot-declared sparsity pattern compressed to CSC (docs/models.md §8). */
#include "ode/jacpattern.h"

#include <stdlib.h>
#include <string.h>

int bp_jacpattern_init(bp_jacpattern *p, int n)
{
    memset(p, 0, sizeof *p);
    p->n = n;
    p->cap = 4 * n + 16;
    p->row = malloc((size_t)p->cap * sizeof(int));
    p->col = malloc((size_t)p->cap * sizeof(int));
    return (p->row && p->col) ? 0 : -1;
}

int bp_jacpattern_add(bp_jacpattern *p, int row, int col)
{
    if (row < 0 || col < 0 || row >= p->n || col >= p->n)
        return -1;
    if (p->nslots == p->cap) {
        int cap = 2 * p->cap;
        int *r = realloc(p->row, (size_t)cap * sizeof(int));
        if (!r) return -1;
        p->row = r;
        int *c = realloc(p->col, (size_t)cap * sizeof(int));
        if (!c) return -1;
        p->col = c;
        p->cap = cap;
    }
    p->row[p->nslots] = row;
    p->col[p->nslots] = col;
    return p->nslots++;
}

int bp_jacpattern_finalize(bp_jacpattern *p)
{
    int user_slots = p->nslots;
    for (int i = 0; i < p->n; ++i)           /* explicit diagonal; KLU pivots on it */
        if (bp_jacpattern_add(p, i, i) < 0)
            return -1;
    int n = p->n, ns = p->nslots;
    /* Dense marker per column is O(n^2) memory for big n; sort slots by (col,row). */
    int *order = malloc((size_t)ns * sizeof(int));
    p->colptr = calloc((size_t)n + 1, sizeof(long));
    p->rowind = malloc((size_t)ns * sizeof(long));
    p->slot_pos = malloc((size_t)ns * sizeof(int));
    if (!order || !p->colptr || !p->rowind || !p->slot_pos) {
        free(order);
        return -1;
    }
    /* Counting sort by column, then insertion by row inside each column (columns are short). */
    int *count = calloc((size_t)n + 1, sizeof(int));
    if (!count) { free(order); return -1; }
    for (int s = 0; s < ns; ++s) count[p->col[s] + 1]++;
    for (int c = 0; c < n; ++c) count[c + 1] += count[c];
    int *fill = malloc((size_t)n * sizeof(int));
    if (!fill) { free(order); free(count); return -1; }
    memcpy(fill, count, (size_t)n * sizeof(int));
    for (int s = 0; s < ns; ++s) order[fill[p->col[s]]++] = s;
    for (int c = 0; c < n; ++c)
        for (int a = count[c] + 1; a < count[c + 1]; ++a)
            for (int b = a; b > count[c] && p->row[order[b - 1]] > p->row[order[b]]; --b) {
                int t = order[b]; order[b] = order[b - 1]; order[b - 1] = t;
            }
    int nnz = 0;
    for (int c = 0; c < n; ++c) {
        p->colptr[c] = nnz;
        int last_row = -1;
        for (int a = count[c]; a < count[c + 1]; ++a) {
            int s = order[a];
            if (p->row[s] != last_row) {
                p->rowind[nnz++] = p->row[s];
                last_row = p->row[s];
            }
            p->slot_pos[s] = nnz - 1;
        }
    }
    p->colptr[n] = nnz;
    p->nnz = nnz;
    (void)user_slots;
    free(order); free(count); free(fill);
    return 0;
}

void bp_jacpattern_free(bp_jacpattern *p)
{
    free(p->row); free(p->col); free(p->colptr); free(p->rowind); free(p->slot_pos);
    memset(p, 0, sizeof *p);
}

void bp_jacpattern_to_csc(const bp_jacpattern *p, const double *slot_vals, double *csc_vals)
{
    memset(csc_vals, 0, (size_t)p->nnz * sizeof(double));
    for (int s = 0; s < p->nslots; ++s)
        csc_vals[p->slot_pos[s]] += slot_vals[s];
}

void bp_jacpattern_to_dense(const bp_jacpattern *p, const double *slot_vals, double *dense,
                            int ld)
{
    for (int c = 0; c < p->n; ++c)
        memset(dense + (size_t)c * ld, 0, (size_t)p->n * sizeof(double));
    for (int s = 0; s < p->nslots; ++s)
        dense[p->row[s] + (size_t)p->col[s] * ld] += slot_vals[s];
}
