/* sunutil.h - what the two SUNDIALS step types (solver_cvode.c, solver_erk.c) share: the
 * checked-call idiom of the SUNDIALS examples, silenced library messages (bpsim reports
 * every failure itself, with the flag, the time and a hint) and the non-finite test of
 * their right-hand-side adapters.  Private to the solver layer. */
#ifndef BPSIM_SUNUTIL_H
#define BPSIM_SUNUTIL_H

#include <stddef.h>

/* CVodeGetReturnFlagName, ERKStepGetReturnFlagName: a malloc'ed name of a return flag. */
typedef char *(*bp_sun_flag_name_fn)(long int flag);

/* The name of flag in buf (copied, the library's string freed). */
void bp_sun_flag_name(bp_sun_flag_name_fn name_of, int flag, char *buf, size_t len);

/* 0 if flag >= 0; otherwise flag, with "CALL failed: FLAG_NAME" in err (when not NULL). */
int bp_sun_check_flag(bp_sun_flag_name_fn name_of, int flag, const char *call, char *err,
                      size_t errlen);

/* An error handler (CVErrHandlerFn / ARKErrHandlerFn) that prints nothing. */
void bp_sun_quiet_errors(int code, const char *module, const char *function, char *msg,
                         void *user);

/* 1 if any of v[0..n) is NaN or infinite, else 0. */
int bp_sun_any_nonfinite(const double *v, int n);

#endif
