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

int bp_sun_any_nonfinite(const double *v, int n)
{
    for (int i = 0; i < n; ++i)
        if (!isfinite(v[i]))
            return 1;
    return 0;
}
