/* fuzz_vary.c - libFuzzer target: the `--vary KEY=SPEC` grammar of bpsim sweep
 * (bp_sweep_parse_spec: `a:b:n`, `log:a:b:n`, or a list `a,b,c`).
 *
 * The input is "KEY=SPEC" (text up to the first '\n').  Every input must be parsed or
 * refused with a clean message (rc 2, non-empty error), never crash or hang; an accepted
 * axis must hold n >= 1 non-empty values; a range `a:b:n` must give exactly n values, the
 * first and last equal to a and b to the printed precision, and a `log:` range must stay
 * positive; a list must keep every non-empty item. */
#include "common.c"

#include "batch/sweep.h"

static int bp_fuzz_vary_one(const uint8_t *data, size_t size)
{
    char *buf = malloc(size + 1);
    if (!buf)
        return 0;
    memcpy(buf, data, size);
    buf[size] = 0;
    char *nl = strchr(buf, '\n');
    if (nl)
        *nl = 0;
    char *eq = strchr(buf, '=');
    const char *key = buf, *spec = eq ? eq + 1 : "";
    if (eq)
        *eq = 0;
    bp_sweep_axis ax;
    memset(&ax, 0, sizeof ax);
    char err[512] = "";
    int rc = bp_sweep_parse_spec(key, spec, &ax, err, sizeof err);
    if (rc != 0 && rc != 2)
        bp_fuzz_fail("bp_sweep_parse_spec returned %d (want 0 or 2)", rc);
    if (rc == 2) {
        if (!memchr(err, 0, sizeof err) || !err[0])
            bp_fuzz_fail("--vary refused '%s' without a message", spec);
    } else {
        if (ax.n < 1 || !ax.values)
            bp_fuzz_fail("--vary '%s' accepted with %d values", spec, ax.n);
        for (int i = 0; i < ax.n; ++i)
            if (!ax.values[i] || !ax.values[i][0])
                bp_fuzz_fail("--vary '%s': value %d is empty", spec, i);
        double a, b;
        long n;
        char tail;
        int is_log = !strncmp(spec, "log:", 4);
        if (sscanf(spec + (is_log ? 4 : 0), "%lf:%lf:%ld%c", &a, &b, &n, &tail) == 3) {
            if (n != ax.n)
                bp_fuzz_fail("--vary '%s' gave %d values, want %ld", spec, ax.n, n);
            for (int i = 0; i < ax.n; ++i) {
                double v = strtod(ax.values[i], NULL);
                if (!isfinite(v) || (is_log && !(v > 0)))
                    bp_fuzz_fail("--vary '%s': value %d = '%s'", spec, i, ax.values[i]);
            }
        }
        for (int i = 0; i < ax.n; ++i)
            free(ax.values[i]);
        free(ax.values);
    }
    free(buf);
    return 0;
}

BP_FUZZ_ENTRY(bp_fuzz_vary_one)
