/* jacpattern.h - a fixed sparsity pattern for a model's Jacobian, declared entry by entry
 * (slots) and compressed once to CSC for KLU; the same slot values fill a dense matrix,
 * so each model writes one analytic Jacobian for both linear solvers (docs/models.md §8). */
#ifndef BPSIM_JACPATTERN_H
#define BPSIM_JACPATTERN_H

typedef struct {
    int n;              /* matrix order                                   */
    int nslots, cap;    /* declared entries                               */
    int *row, *col;     /* entry of each slot                             */
    /* after bp_jacpattern_finalize: */
    int nnz;
    long *colptr;       /* n + 1                                          */
    long *rowind;       /* nnz                                            */
    int *slot_pos;      /* CSC position of each slot (duplicates merge)   */
} bp_jacpattern;

int bp_jacpattern_init(bp_jacpattern *p, int n);
/* Declare entry (row, col); returns its slot index (>= 0) or -1 on no memory. */
int bp_jacpattern_add(bp_jacpattern *p, int row, int col);
/* Add the explicit diagonal (KLU wants it stored, docs/models.md §8) and compress. */
int bp_jacpattern_finalize(bp_jacpattern *p);
void bp_jacpattern_free(bp_jacpattern *p);

/* Scatter slot values into CSC values (summing duplicates) or a dense column-major array. */
void bp_jacpattern_to_csc(const bp_jacpattern *p, const double *slot_vals, double *csc_vals);
void bp_jacpattern_to_dense(const bp_jacpattern *p, const double *slot_vals, double *dense,
                            int ld);

#endif
