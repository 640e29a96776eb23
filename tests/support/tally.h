/* tally.h - TEST SUPPORT: the error-vs-tolerance check lines of the modal-math tests
 * (test_cablemodes, test_axialmodes): each check prints one line with the measured error
 * and its tolerance and is counted in a tally the test owns (no state in here). */
#ifndef BPSIM_TESTS_TALLY_H
#define BPSIM_TESTS_TALLY_H

typedef struct {
    int n_check, n_fail;
} tally;

/* Pass when err <= tol (NaN fails); prints "[PASS|FAIL] name err = ... (tol ...)". */
void tally_err(tally *t, const char *name, double err, double tol);

/* Pass when got == want; prints "[PASS|FAIL] name got ..., want ...". */
void tally_int(tally *t, const char *name, long got, long want);

/* Prints "suite: passed/total checks passed" and returns the exit status (0: none failed). */
int tally_end(const tally *t, const char *suite);

#endif
