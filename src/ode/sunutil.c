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
 * stay 0 exactly when every element is finite (the order of the sum is irrelevant: every
 * term is +-0 or NaN).  Four packed pairs of partial sums over blocks of eight, then the
 * four, two and one left over without a loop.  It runs on every RHS evaluation, where
 * isfinite's per-element branch cost as much as a modal block (docs/bench.md, the erk
 * floor; the packed version's timings there too). */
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
    if (i + 4 <= n) {                   /* at most seven left: no loop, no chain */
        s0 += load2(v + i) * zero;
        s1 += load2(v + i + 2) * zero;
        i += 4;
    }
    if (i + 2 <= n) {
        s2 += load2(v + i) * zero;
        i += 2;
    }
    double s = i < n ? v[i] * 0.0 : 0.0;
    v2d t = (s0 + s1) + (s2 + s3);
    return (t[0] + t[1]) + s != 0.0;
}
