/* sunutil.c - see sunutil.h. */
#include "ode/sunutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

void bp_sun_flag_name(bp_sun_flag_name_fn name_of, int flag, char *buf, size_t len)
{
    char *name = name_of(flag);
    snprintf(buf, len, "%s", name ? name : "unknown flag");
    free(name);
}

int bp_sun_check_flag(bp_sun_flag_name_fn name_of, int flag, const char *call, char *err,
                      size_t errlen)
{
    if (flag >= 0)
        return 0;
    if (err) {
        char name[64];
        bp_sun_flag_name(name_of, flag, name, sizeof name);
        snprintf(err, errlen, "%s failed: %s", call, name);
    }
    return flag;
}

void bp_sun_quiet_errors(int code, const char *module, const char *function, char *msg,
                         void *user)
{
    (void)code; (void)module; (void)function; (void)msg; (void)user;
}

/* Branch-free: x * 0 is 0 for a finite x and NaN for an infinity or a NaN, so the sums
 * stay 0 exactly when every element is finite (four sums: independent additions).  It
 * runs on every RHS evaluation, where isfinite's per-element branch cost as much as a
 * modal block (docs/bench.md, the erk floor). */
int bp_sun_any_nonfinite(const double *v, int n)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    int i = 0;
    for (; i + 4 <= n; i += 4) {
        s0 += v[i] * 0.0;
        s1 += v[i + 1] * 0.0;
        s2 += v[i + 2] * 0.0;
        s3 += v[i + 3] * 0.0;
    }
    for (; i < n; ++i)
        s0 += v[i] * 0.0;
    return (s0 + s1) + (s2 + s3) != 0.0;
}
