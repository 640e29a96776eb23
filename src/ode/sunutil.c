/* sunutil.c - see sunutil.h. */
#include "ode/sunutil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
 * stay 0 exactly when every element is finite.  Eight partial sums in four packed pairs
 * (GCC's vector extension: -O2 does not vectorise a floating-point reduction itself, since
 * that reorders the sum; here the order is irrelevant, every term is +-0 or NaN).  It
 * runs on every RHS evaluation, where isfinite's per-element branch cost as much as a
 * modal block (docs/bench.md, the erk floor). */
typedef double v2d __attribute__((vector_size(16)));

static v2d load2(const double *p)
{
    v2d v;
    memcpy(&v, p, sizeof v);
    return v;
}

int bp_sun_any_nonfinite(const double *v, int n)
{
    const v2d zero = {0.0, 0.0};
    v2d s0 = zero, s1 = zero, s2 = zero, s3 = zero;
    int i = 0;
    for (; i + 8 <= n; i += 8) {
        s0 += load2(v + i) * zero;
        s1 += load2(v + i + 2) * zero;
        s2 += load2(v + i + 4) * zero;
        s3 += load2(v + i + 6) * zero;
    }
    for (; i + 2 <= n; i += 2)
        s0 += load2(v + i) * zero;
    double s = i < n ? v[i] * 0.0 : 0.0;
    v2d t = (s0 + s1) + (s2 + s3);
    return (t[0] + t[1]) + s != 0.0;
}
