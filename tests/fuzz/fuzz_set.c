/* fuzz_set.c - libFuzzer target: the `--set section.key=value` grammar.
 *
 * The input is split at '\n' into up to 32 assignments, applied to a valid base case
 * (common.c) in two ways that must agree:
 *   (a) bp_case_load(base, n, assignments) - what `bpsim run CASE --set ...` does;
 *   (b) bp_case_set on a copy of the loaded base case, one assignment at a time, then
 *       bp_case_validate - what a sweep applying overrides to a loaded case does.
 * Both must accept or both refuse (with clean errors); when both accept, the cases must be
 * identical (compared through bp_case_echo), must satisfy the model invariants, and
 * validating the accepted case again must change nothing (validation is idempotent). */
#include "common.c"

#define BP_FUZZ_MAX_ASSIGN 32

/* The last assignment to a list key that was accepted must have kept every value given:
 * count its comma-separated tokens independently and compare with the stored list. */
static void bp_fuzz_check_list(const bp_case *c, int n, const char *const *set)
{
    static const char *const lists[] = {"output.snapshots_s=", "axial.stations_m="};
    for (int k = 0; k < 2; ++k) {
        const char *last = NULL;
        for (int i = 0; i < n; ++i)
            if (!strncmp(set[i], lists[k], strlen(lists[k])))
                last = set[i] + strlen(lists[k]);
        if (!last)
            continue;
        int tokens = 0;
        double lastv = NAN;
        for (const char *p = last; *p;) {
            const char *e = strchr(p, ',');
            size_t len = e ? (size_t)(e - p) : strlen(p);
            if (strspn(p, " \t") < len) {
                ++tokens;
                lastv = strtod(p, NULL);
            }
            p += len + (e != NULL);
        }
        int stored = k == 0 ? c->n_snapshots : c->n_stations;
        const double *arr = k == 0 ? c->snapshots_s : c->stations_m;
        if (stored != tokens || (stored && arr[stored - 1] != lastv))
            bp_fuzz_fail("%s%.40s...: %d values given, %d stored (last %.17g, given %.17g)",
                         lists[k], last, tokens, stored, stored ? arr[stored - 1] : NAN, lastv);
    }
}

static int bp_fuzz_set_one(const uint8_t *data, size_t size)
{
    if (size > 16384)
        return 0;
    const bp_case base = *bp_fuzz_base_case();
    bp_case_error err;
    /* split into NUL-terminated assignments */
    char *buf = malloc(size + 1);
    if (!buf)
        return 0;
    memcpy(buf, data, size);
    buf[size] = 0;
    const char *set[BP_FUZZ_MAX_ASSIGN];
    int n = 0;
    for (char *s = buf; n < BP_FUZZ_MAX_ASSIGN;) {
        char *nl = memchr(s, '\n', (size_t)(buf + size - s));
        set[n++] = s;
        if (!nl)
            break;
        *nl = 0;
        s = nl + 1;
    }

    /* (a) as the command line does */
    bp_case ca;
    int rc_a = bp_case_load(bp_fuzz_base_path(), n, set, 0, &ca, &err);
    if (rc_a)
        bp_fuzz_check_error(rc_a, &err, "bp_case_load with --set");

    /* (b) one bp_case_set at a time, then validate */
    bp_case cb = base;
    int rc_b = 0;
    for (int i = 0; i < n && !rc_b; ++i) {
        rc_b = bp_case_set(&cb, set[i], &err);
        if (rc_b)
            bp_fuzz_check_error(rc_b, &err, "bp_case_set");
    }
    if (!rc_b) {
        rc_b = bp_case_validate(&cb, 0, &err);
        if (rc_b)
            bp_fuzz_check_error(rc_b, &err, "bp_case_validate");
    }
    if (bp_fuzz_verbose())
        fprintf(stderr, "%d assignments: load %d, set+validate %d\n", n, rc_a, rc_b);
    if ((rc_a == 0) != (rc_b == 0))
        bp_fuzz_fail("bp_case_load --set gives %d but bp_case_set + validate gives %d", rc_a,
                     rc_b);
    if (!rc_a) {
        bp_fuzz_check_case(&ca, 0);
        bp_fuzz_check_list(&ca, n, set);
        char *ea = bp_fuzz_echo(&ca), *eb = bp_fuzz_echo(&cb);
        if (ea && eb && strcmp(ea, eb))
            bp_fuzz_fail("the two ways of applying --set give different cases:\n%s\n---\n%s",
                         ea, eb);
        bp_case again = ca;
        if (bp_case_validate(&again, 0, &err))
            bp_fuzz_fail("an accepted case is refused when validated again: %s", err.message);
        char *e2 = bp_fuzz_echo(&again);
        if (ea && e2 && strcmp(ea, e2))
            bp_fuzz_fail("validating an accepted case again changed it:\n%s\n---\n%s", ea, e2);
        free(ea);
        free(eb);
        free(e2);
        if (ca.type == BP_MODEL_LINEAR)
            bp_fuzz_check_flexmodes(&ca, ca.flex_modes < 8 ? ca.flex_modes : 8);
    }
    free(buf);
    return 0;
}

BP_FUZZ_ENTRY(bp_fuzz_set_one)
