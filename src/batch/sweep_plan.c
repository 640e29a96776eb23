/* sweep_plan.c - the plan of a sweep (sweep.h): --vary SPEC parsing, the Cartesian
 * product in canonical order, the fingerprint that identifies a sweep across resumes,
 * shards and hosts, and the case of one point (--set semantics). */
#include "batch/sweep.h"
#include "io/status.h"
#include "excite/record.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* FNV-1a, 64 bit: a stable identity, not a security measure. */
static uint64_t fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *s = data;
    for (size_t i = 0; i < n; ++i) {
        h ^= s[i];
        h *= 1099511628211ULL;
    }
    return h;
}
#define FNV_INIT 14695981039346656037ULL

static int parse_double(const char *s, double *v)
{
    char *end;
    while (isspace((unsigned char)*s)) ++s;
    if (!*s) return -1;
    *v = strtod(s, &end);
    while (isspace((unsigned char)*end)) ++end;
    return *end || !isfinite(*v) ? -1 : 0;
}

static int parse_count(const char *s, int *n)
{
    char *end;
    long v = strtol(s, &end, 10);
    while (isspace((unsigned char)*end)) ++end;
    if (end == s || *end || v < 1 || v > 1000000)
        return -1;
    *n = (int)v;
    return 0;
}

/* Append a value; the array doubles whenever n reaches a power of two (so its capacity
 * is implicit and appending n values costs O(n), not O(n^2)). */
static int add_value(bp_sweep_axis *ax, const char *text)
{
    int n = ax->n;
    if (n == 0 || (n & (n - 1)) == 0) {
        char **v = realloc(ax->values, (size_t)(n ? 2 * n : 1) * sizeof *v);
        if (!v) return -1;
        ax->values = v;
    }
    char **v = ax->values;
    if (!(v[ax->n] = strdup(text))) return -1;
    ax->n++;
    return 0;
}

static void axis_free(bp_sweep_axis *ax)
{
    for (int i = 0; i < ax->n; ++i) free(ax->values[i]);
    free(ax->values);
    ax->values = NULL;
    ax->n = 0;
}

int bp_sweep_parse_spec(const char *key, const char *spec, bp_sweep_axis *ax, char *err,
                        size_t errlen)
{
    memset(ax, 0, sizeof *ax);
    snprintf(ax->key, sizeof ax->key, "%s", key);
    snprintf(ax->spec, sizeof ax->spec, "%s", spec);
    char buf[512];
    if (strlen(spec) >= sizeof buf) {
        snprintf(err, errlen, "--vary %s: SPEC longer than %zu characters", key, sizeof buf - 1);
        return BP_ERR_INPUT;
    }
    snprintf(buf, sizeof buf, "%s", spec);
    if (strchr(buf, ':')) {
        int geometric = !strncmp(buf, "log:", 4);
        char *f[4] = {0};
        int nf = 0;
        for (char *s = buf + (geometric ? 4 : 0), *tok; nf < 4 && (tok = strsep(&s, ":"));)
            f[nf++] = tok;
        double a, b;
        int n;
        if (nf != 3 || strchr(f[2], ':') || parse_double(f[0], &a) || parse_double(f[1], &b) ||
            parse_count(f[2], &n) || (geometric && !(a > 0 && b > 0))) {
            snprintf(err, errlen, "--vary %s=%s: expected a:b:n (n evenly spaced values from "
                     "a to b), log:a:b:n (geometric, a, b > 0) or a list a,b,c; n is an "
                     "integer in [1, 1000000]", key, spec);
            return BP_ERR_INPUT;
        }
        for (int i = 0; i < n; ++i) {
            double v;
            if (i == 0) v = a;
            else if (i == n - 1) v = b;
            else if (geometric) v = exp(log(a) + (log(b) - log(a)) * i / (n - 1));
            else v = a + (b - a) * i / (n - 1);
            char num[40];
            snprintf(num, sizeof num, "%.12g", v);
            if (add_value(ax, num)) { axis_free(ax); snprintf(err, errlen, "out of memory"); return BP_ERR_INPUT; }
        }
        return 0;
    }
    char *s = buf, *tok;
    while ((tok = strsep(&s, ","))) {
        while (isspace((unsigned char)*tok)) ++tok;
        size_t l = strlen(tok);
        while (l && isspace((unsigned char)tok[l - 1])) tok[--l] = 0;
        if (!l || strpbrk(tok, "\"\n\r")) {
            snprintf(err, errlen, "--vary %s=%s: empty or quoted value in the list (expected "
                     "a,b,c)", key, spec);
            axis_free(ax);
            return BP_ERR_INPUT;
        }
        if (add_value(ax, tok)) { axis_free(ax); snprintf(err, errlen, "out of memory"); return BP_ERR_INPUT; }
    }
    return 0;
}

void bp_sweep_point_index(const bp_sweep_plan *p, long i, int idx[BP_SWEEP_MAX_AXES])
{
    for (int a = p->n_axes - 1; a >= 0; --a) {
        idx[a] = (int)(i % p->axes[a].n);
        i /= p->axes[a].n;
    }
}

typedef struct {
    char section[64], key[64];
    char value[2048];
    int found;
} echo_find;

static void on_echo(void *user, const char *section, const char *key, const char *value)
{
    echo_find *f = user;
    if (!strcmp(section, f->section) && !strcmp(key, f->key)) {
        snprintf(f->value, sizeof f->value, "%s", value);
        f->found = 1;
    }
}

static void fill_err(bp_case_error *err, const char *key, const char *value, const char *msg)
{
    memset(err, 0, sizeof *err);
    snprintf(err->file, sizeof err->file, "--vary");
    snprintf(err->key, sizeof err->key, "%s", key);
    snprintf(err->value, sizeof err->value, "%s", value);
    snprintf(err->message, sizeof err->message, "%s", msg);
}

int bp_sweep_point_case(const bp_sweep_plan *p, long i, bp_case *c, bp_case_error *err)
{
    if (p->n_set + p->n_axes > BP_MAX_SET) {
        fill_err(err, "", "", "too many --set and --vary (at most 256 together)");
        return BP_ERR_INPUT;
    }
    const char *sets[BP_MAX_SET];
    char assign[BP_SWEEP_MAX_AXES][700];
    int idx[BP_SWEEP_MAX_AXES];
    bp_sweep_point_index(p, i, idx);
    int n = 0;
    for (int k = 0; k < p->n_set; ++k)
        sets[n++] = p->set[k];
    for (int a = 0; a < p->n_axes; ++a) {
        snprintf(assign[a], sizeof assign[a], "%s=%s", p->axes[a].key, p->axes[a].values[idx[a]]);
        sets[n++] = assign[a];
    }
    /* the bytes read once by bp_sweep_plan_init: an edit of the file during the sweep
     * cannot reach a point (the fingerprint is of the same bytes) */
    int rc = bp_case_load_text(p->case_path, p->case_text, p->case_len, n, sets,
                               p->modes_only, c, err);
    if (rc) {
        /* an axis value is applied like --set, but the user wrote --vary */
        for (int a = 0; a < p->n_axes; ++a)
            if (!strcmp(err->file, "--set") && !strcmp(err->key, p->axes[a].key) &&
                !strcmp(err->value, p->axes[a].values[idx[a]]))
                snprintf(err->file, sizeof err->file, "--vary");
        return rc;
    }
    /* a varied value that validation replaced (a derived key of the file wins) */
    for (int a = 0; a < p->n_axes; ++a) {
        echo_find f;
        memset(&f, 0, sizeof f);
        const char *dot = strchr(p->axes[a].key, '.');
        if (!dot) continue;
        snprintf(f.section, sizeof f.section, "%.*s", (int)(dot - p->axes[a].key), p->axes[a].key);
        snprintf(f.key, sizeof f.key, "%s", dot + 1);
        bp_case_echo(c, on_echo, &f);
        double want, got;
        const char *given = p->axes[a].values[idx[a]];
        if (!f.found || parse_double(given, &want) || parse_double(f.value, &got))
            continue;
        if (fabs(got - want) > 1e-9 * fmax(fabs(got), fabs(want))) {
            char msg[512];
            snprintf(msg, sizeof msg, "point %ld: validation replaced the varied value by %.64s "
                     "(a derived key of the case, beam.kappa_o or beam.mu_r, sets it): vary "
                     "the derived key instead, or remove it from the case file", i, f.value);
            fill_err(err, p->axes[a].key, given, msg);
            return BP_ERR_INPUT;
        }
    }
    return 0;
}

void bp_sweep_plan_free(bp_sweep_plan *p)
{
    for (int a = 0; a < p->n_axes; ++a)
        axis_free(&p->axes[a]);
    for (int k = 0; k < p->n_set; ++k)
        free(p->set[k]);
    free(p->set);
    free(p->case_text);
    for (int r = 0; r < p->n_records; ++r) {
        free(p->records[r].value);
        free(p->records[r].path);
    }
    free(p->records);
    memset(p, 0, sizeof *p);
}

/* The whole case file into p->case_text (malloc'ed); returns 0, or 2 with err. */
static int read_case(bp_sweep_plan *p, const char *path, char *err, size_t errlen)
{
    bp_case_error e;
    if (bp_case_read_text(path, &p->case_text, &p->case_len, &e)) {
        bp_case_error_format(&e, err, errlen);
        return BP_ERR_INPUT;
    }
    return 0;
}

static void case_error_text(const bp_case_error *e, char *out, size_t len)
{
    size_t o = 0;
    if (e->line > 0) o += (size_t)snprintf(out + o, len - o, "%s:%d: ", e->file, e->line);
    else if (e->file[0]) o += (size_t)snprintf(out + o, len - o, "%s: ", e->file);
    if (o < len && e->key[0]) {
        o += (size_t)snprintf(out + o, len - o, "%s", e->key);
        if (o < len && e->value[0]) o += (size_t)snprintf(out + o, len - o, " = %s", e->value);
        if (o < len) o += (size_t)snprintf(out + o, len - o, ": ");
    }
    if (o < len) snprintf(out + o, len - o, "%s", e->message);
}

/* Validate point i; on error describe it (with the point's values) in err. */
static int check_point(const bp_sweep_plan *p, long i, char *err, size_t errlen)
{
    bp_case c;
    bp_case_error e;
    if (!bp_sweep_point_case(p, i, &c, &e))
        return 0;
    char text[1400], where[700] = "";
    case_error_text(&e, text, sizeof text);
    int idx[BP_SWEEP_MAX_AXES];
    bp_sweep_point_index(p, i, idx);
    size_t o = 0;
    for (int a = 0; a < p->n_axes && o < sizeof where; ++a)
        o += (size_t)snprintf(where + o, sizeof where - o, "%s%s=%s", a ? ", " : "",
                              p->axes[a].key, p->axes[a].values[idx[a]]);
    snprintf(err, errlen, "%s\n  (sweep point %ld: %s; fix the --vary range, the --set "
             "overrides or the case file)", text, i, where);
    return BP_ERR_INPUT;
}

/* Add the record base.record_file = value, resolved to path, with the hash of its bytes,
 * unless the plan has it already.  Returns 0, or -1 when out of memory. */
static int add_record(bp_sweep_plan *p, const char *value, const char *path)
{
    for (int r = 0; r < p->n_records; ++r)
        if (!strcmp(p->records[r].value, value))
            return 0;
    bp_sweep_record *nr = realloc(p->records, (size_t)(p->n_records + 1) * sizeof *nr);
    if (!nr) return -1;
    p->records = nr;
    bp_sweep_record *rec = &p->records[p->n_records];
    rec->value = strdup(value);
    rec->path = strdup(path);
    if (!rec->value || !rec->path) {
        free(rec->value);
        free(rec->path);
        return -1;
    }
    char *text;
    size_t len;
    bp_record_error e;
    int rc = bp_record_read_bytes(path, &text, &len, &e);
    if (rc < 0) {
        free(rec->value);
        free(rec->path);
        return -1;
    }
    if (rc)
        snprintf(rec->hash, sizeof rec->hash, "unreadable");
    else
        snprintf(rec->hash, sizeof rec->hash, "%016llx",
                 (unsigned long long)fnv1a(FNV_INIT, text, len));
    free(text);
    p->n_records++;
    return 0;
}

/* The record files the points read, into p->records: base.record_file at point 0 (the
 * case's or --set's), or at each value of a --vary base.record_file axis (the others at
 * their first value; the plan validated those points).  Only base.record_file names a
 * file a point reads besides the case; --modes-only points read none.  Returns 0, or 2
 * with err. */
static int collect_records(bp_sweep_plan *p, char *err, size_t errlen)
{
    if (p->modes_only)    /* an eigenset reads no record */
        return 0;
    long stride = 1, rec_stride = 1;
    int rec_axis = -1;
    for (int a = p->n_axes - 1; a >= 0; --a) {
        if (!strcmp(p->axes[a].key, "base.record_file")) {
            rec_axis = a;
            rec_stride = stride;
        }
        stride *= p->axes[a].n;
    }
    int n = rec_axis >= 0 ? p->axes[rec_axis].n : 1;
    for (int v = 0; v < n; ++v) {
        bp_case c;
        bp_case_error e;
        if (bp_sweep_point_case(p, v * rec_stride, &c, &e))
            return check_point(p, v * rec_stride, err, errlen);
        if (!c.record_file[0])
            continue;
        char path[BP_MAX_PATH + 1100];
        bp_case_record_path(&c, path, sizeof path);
        if (add_record(p, c.record_file, path)) {
            snprintf(err, errlen, "out of memory");
            return BP_ERR_INPUT;
        }
    }
    return 0;
}

/* p->fingerprint: the case bytes, overrides, axes with every value, mode (not the path,
 * so shards run on other hosts or from other directories agree) and, when the points
 * read records, each record's name as given and the hash of its bytes (a sweep without
 * records keeps the fingerprint it always had). */
static void fingerprint(bp_sweep_plan *p)
{
    uint64_t h = FNV_INIT;
    char line[1200];
    int n = snprintf(line, sizeof line, "bpsim-sweep-1\nmode=%s\ncase=%016llx\n",
                     p->modes_only ? "modes" : "run", (unsigned long long)p->case_hash);
    h = fnv1a(h, line, (size_t)n);
    for (int k = 0; k < p->n_set; ++k) {
        h = fnv1a(h, "set=", 4);
        h = fnv1a(h, p->set[k], strlen(p->set[k]) + 1);
    }
    for (int a = 0; a < p->n_axes; ++a) {
        h = fnv1a(h, "vary=", 5);
        h = fnv1a(h, p->axes[a].key, strlen(p->axes[a].key) + 1);
        for (int v = 0; v < p->axes[a].n; ++v)
            h = fnv1a(h, p->axes[a].values[v], strlen(p->axes[a].values[v]) + 1);
    }
    for (int r = 0; r < p->n_records; ++r) {
        h = fnv1a(h, "record=", 7);
        h = fnv1a(h, p->records[r].value, strlen(p->records[r].value) + 1);
        h = fnv1a(h, p->records[r].hash, strlen(p->records[r].hash) + 1);
    }
    snprintf(p->fingerprint, sizeof p->fingerprint, "%016llx", (unsigned long long)h);
}

int bp_sweep_plan_init(bp_sweep_plan *p, const char *case_path, int n_set,
                       const char *const *set, int n_vary, const char *const *vary,
                       int modes_only, char *err, size_t errlen)
{
    memset(p, 0, sizeof *p);
    if (strlen(case_path) >= sizeof p->case_path) {   /* never truncated */
        snprintf(err, errlen, "the case file's path is %zu characters long (at most %zu)",
                 strlen(case_path), sizeof p->case_path - 1);
        return BP_ERR_INPUT;
    }
    snprintf(p->case_path, sizeof p->case_path, "%s", case_path);
    bp_case_name_of(case_path, p->case_name, sizeof p->case_name);
    p->modes_only = modes_only;
    if (n_vary > BP_SWEEP_MAX_AXES) {
        snprintf(err, errlen, "at most %d --vary axes", BP_SWEEP_MAX_AXES);
        return BP_ERR_INPUT;
    }
    p->set = calloc((size_t)(n_set ? n_set : 1), sizeof(char *));
    if (!p->set) { snprintf(err, errlen, "out of memory"); return BP_ERR_INPUT; }
    for (int k = 0; k < n_set; ++k)
        if (!(p->set[p->n_set++] = strdup(set[k]))) { snprintf(err, errlen, "out of memory"); goto fail; }
    p->n_points = 1;
    for (int a = 0; a < n_vary; ++a) {
        const char *eq = strchr(vary[a], '=');
        if (!eq || eq == vary[a] || !eq[1] || !memchr(vary[a], '.', (size_t)(eq - vary[a])) ||
            (size_t)(eq - vary[a]) >= sizeof p->axes[0].key) {
            snprintf(err, errlen, "--vary %s: expected --vary section.key=SPEC, e.g. --vary "
                     "beam.kappa_o=log:0.5:8:20", vary[a]);
            goto fail;
        }
        char key[128];
        snprintf(key, sizeof key, "%.*s", (int)(eq - vary[a]), vary[a]);
        for (int b = 0; b < p->n_axes; ++b)
            if (!strcmp(p->axes[b].key, key)) {
                snprintf(err, errlen, "--vary %s given twice: give one SPEC per key (a list "
                         "a,b,c may hold any values)", key);
                goto fail;
            }
        if (bp_sweep_parse_spec(key, eq + 1, &p->axes[p->n_axes], err, errlen))
            goto fail;
        p->n_points *= p->axes[p->n_axes].n;
        p->n_axes++;
        if (p->n_points > BP_SWEEP_MAX_POINTS) {
            snprintf(err, errlen, "the sweep has more than %ld points: split it (e.g. one "
                     "sweep per value of the first --vary)", BP_SWEEP_MAX_POINTS);
            goto fail;
        }
    }
    if (read_case(p, case_path, err, errlen))
        goto fail;
    p->case_hash = fnv1a(FNV_INIT, p->case_text, p->case_len);
    /* validate: every point of a modest plan, else each axis value at the others' first */
    if (p->n_points <= BP_SWEEP_FULL_CHECK) {
        for (long i = 0; i < p->n_points; ++i)
            if (check_point(p, i, err, errlen)) goto fail;
    } else {
        long stride = 1;
        for (int a = p->n_axes - 1; a >= 0; --a) {
            for (int v = 0; v < p->axes[a].n; ++v)
                if (check_point(p, v * stride, err, errlen)) goto fail;
            stride *= p->axes[a].n;
        }
    }
    /* the records of validated points, then the identity of the whole */
    if (collect_records(p, err, errlen))
        goto fail;
    fingerprint(p);
    return 0;
fail:
    bp_sweep_plan_free(p);
    return BP_ERR_INPUT;
}

int bp_sweep_selected(const bp_sweep_plan *p, const bp_sweep_opts *o, long i)
{
    (void)p;
    if (o->only_point >= 0)
        return i == o->only_point;
    if (o->shard_n > 0)
        return i % o->shard_n == o->shard_k - 1;
    return 1;
}
