/* check.h - minimal assertion helpers for bpsim's C tests: each check prints one line
 * with the measured error and the tolerance, and the test's exit status counts failures. */
#ifndef BPSIM_TEST_CHECK_H
#define BPSIM_TEST_CHECK_H

void bp_check_begin(const char *suite);
int bp_check_end(void);     /* returns the exit status: 0 when every check passed */
void bp_check_true(const char *what, int ok, const char *file, int line);
void bp_check_rel(const char *what, double got, double want, double tol, const char *file,
                  int line);
void bp_check_abs(const char *what, double got, double want, double tol, const char *file,
                  int line);

#define CHECK(what, cond) bp_check_true((what), (cond), __FILE__, __LINE__)
#define CHECK_REL(what, got, want, tol) bp_check_rel((what), (got), (want), (tol), __FILE__, __LINE__)
#define CHECK_ABS(what, got, want, tol) bp_check_abs((what), (got), (want), (tol), __FILE__, __LINE__)

#endif
