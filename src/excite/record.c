/* record.c - the CSV and PEER AT2 record readers (record.h, docs/base-motion.md §1).
 *
 * The whole file is read first (a regular file of at most BP_RECORD_MAX_BYTES, so a
 * device or a FIFO named as a record cannot block or stream forever), then parsed line by
 * line with the line counted, so every refusal names its line. */
#include "excite/record.h"
#include "io/status.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

__attribute__((format(printf, 3, 4)))
static int fail(bp_record_error *e, int line, const char *fmt, ...)
{
    e->line = line;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e->message, sizeof e->message, fmt, ap);
    va_end(ap);
    return BP_ERR_INPUT;
}

bp_record_format bp_record_format_of(const char *path)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    if (!dot || (slash && dot < slash))
        return BP_RECFMT_AUTO;
    if (!strcasecmp(dot, ".csv") || !strcasecmp(dot, ".txt"))
        return BP_RECFMT_CSV;
    if (!strcasecmp(dot, ".at2") || !strcasecmp(dot, ".vt2") || !strcasecmp(dot, ".dt2"))
        return BP_RECFMT_AT2;
    return BP_RECFMT_AUTO;
}

const char *bp_record_format_name(bp_record_format f)
{
    return f == BP_RECFMT_CSV ? "csv" : f == BP_RECFMT_AT2 ? "at2" : "auto";
}

void bp_record_free(bp_record *r)
{
    free(r->t_s);
    free(r->value);
    r->t_s = r->value = NULL;
    r->n = 0;
}

/* A line cursor over the text: the current line, NUL-terminated, stripped. */
typedef struct {
    const char *p, *end;
    int line;
    char buf[BP_RECORD_MAX_LINE + 1];
} lines;

/* Next line into L->buf; returns 1, 0 at the end, 2 when too long (e filled). */
static int next_line(lines *L, bp_record_error *e)
{
    if (L->p >= L->end)
        return 0;
    const char *nl = memchr(L->p, '\n', (size_t)(L->end - L->p));
    const char *stop = nl ? nl : L->end;
    size_t len = (size_t)(stop - L->p);
    L->line++;
    if (len > BP_RECORD_MAX_LINE)
        return fail(e, L->line, "line too long (%zu characters; at most %d)", len,
                    BP_RECORD_MAX_LINE);
    memcpy(L->buf, L->p, len);
    L->buf[len] = 0;
    if (memchr(L->buf, 0, len))
        return fail(e, L->line, "a NUL byte in the line (not a text record)");
    L->p = nl ? nl + 1 : L->end;
    char *s = L->buf;
    while (isspace((unsigned char)*s)) ++s;
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1])) s[--n] = 0;
    memmove(L->buf, s, n + 1);
    return 1;
}

/* strtod at s, but only a decimal number: strtod also reads hexadecimal ("0x10" = 16,
 * "0x1p3") and inf / nan / infinity, which no record writes for a sample; such a
 * spelling is not a number (*end = s, NAN).  Every character strtod took after the
 * leading blanks must be a digit, a sign, the point or an exponent's e. */
static double decimal(const char *s, char **end)
{
    double v = strtod(s, end);
    const char *c = s;
    while (isspace((unsigned char)*c))   /* strtod skips leading blanks */
        ++c;
    for (; c < *end; ++c)
        if (!isdigit((unsigned char)*c) && !strchr("+-.eE", *c)) {
            *end = (char *)s;
            return NAN;
        }
    return v;
}

/* A number token: the whole token, decimal, finite.  Returns 0, or -1. */
static int number(const char *tok, double *v)
{
    char *end;
    errno = 0;
    *v = decimal(tok, &end);
    if (end == tok || *end)
        return -1;
    if (!isfinite(*v) || (errno == ERANGE && fabs(*v) > 1.0))
        return -1;
    return 0;
}

static int grow(bp_record *r, long *cap, int with_time)
{
    if (r->n < *cap)
        return 0;
    long nc = *cap ? 2 * *cap : 1024;
    double *v = realloc(r->value, (size_t)nc * sizeof(double));
    if (!v)
        return -1;
    r->value = v;
    if (with_time) {
        double *t = realloc(r->t_s, (size_t)nc * sizeof(double));
        if (!t)
            return -1;
        r->t_s = t;
    }
    *cap = nc;
    return 0;
}

static const char *cut(const char *s, char *buf, size_t len)
{
    snprintf(buf, len, "%.40s%s", s, strlen(s) > 40 ? "..." : "");
    return buf;
}

/* One CSV data line "time,value" into the record. */
static int csv_sample(bp_record *r, lines *L, char *s, int *prev_line, bp_record_error *e)
{
    char *comma = strchr(s, ','), tb[64];
    if (!comma || strchr(comma + 1, ','))
        return fail(e, L->line, "expected two comma-separated fields time_s,value: '%s'",
                    cut(s, tb, sizeof tb));
    *comma = 0;
    char *f[2] = {s, comma + 1};
    double x[2];
    for (int i = 0; i < 2; ++i) {
        while (isspace((unsigned char)*f[i])) ++f[i];
        size_t n = strlen(f[i]);
        while (n && isspace((unsigned char)f[i][n - 1])) f[i][--n] = 0;
        if (number(f[i], &x[i]))
            return fail(e, L->line, "%s '%s' is not a finite number (a decimal number; "
                        "not hexadecimal, inf or nan)", i ? "value" : "time",
                        cut(f[i], tb, sizeof tb));
    }
    if (r->n == 0 && x[0] < 0.0)
        return fail(e, L->line, "time %.17g s is negative (a record starts at t >= 0)", x[0]);
    if (r->n > 0 && !(x[0] > r->t_s[r->n - 1]))
        return fail(e, L->line, "%s time %.17g s (previous sample %.17g s at line %d): times "
                    "must increase strictly", x[0] == r->t_s[r->n - 1] ? "duplicate" :
                    "decreasing", x[0], r->t_s[r->n - 1], *prev_line);
    r->t_s[r->n] = x[0];
    r->value[r->n] = x[1];
    r->n++;
    *prev_line = L->line;
    return 0;
}

/* The first content line is a header when its first field does not begin with a number
 * ("time_s,acc"); one that does ("0.0.1,5", "nan,1") is a sample, checked as one, so
 * that a typo in the first sample is an error, not a line silently skipped. */
static int is_header(const char *s)
{
    char *end;
    (void)strtod(s, &end);
    return end == s;
}

static int parse_csv(lines *L, bp_record *r, bp_record_error *e)
{
    long cap = 0;
    int rc, content = 0, prev_line = 0;
    while ((rc = next_line(L, e)) == 1) {
        char *s = L->buf;
        if (!*s || *s == '#')
            continue;
        if (!content++ && is_header(s))
            continue;                       /* the header line */
        if (r->n >= BP_RECORD_MAX_SAMPLES)
            return fail(e, L->line, "record too long: more than %ld samples",
                        BP_RECORD_MAX_SAMPLES);
        if (grow(r, &cap, 1))
            return -1;
        if ((rc = csv_sample(r, L, s, &prev_line, e)))
            return rc;
    }
    if (rc)
        return rc;
    if (r->n == 0)
        return fail(e, L->line, "empty record: no time_s,value samples");
    if (r->n < 2)
        return fail(e, L->line, "a record needs at least 2 samples (it has 1)");
    r->dt_s = NAN;
    return 0;
}

/* How many times `name` followed by '=' (blanks between allowed) occurs in s. */
static int assignments(const char *s, const char *name)
{
    int k = 0;
    size_t len = strlen(name);
    for (const char *p = strstr(s, name); p; p = strstr(p + len, name)) {
        const char *q = p + len;
        while (*q == ' ' || *q == '\t') ++q;
        k += *q == '=';
    }
    return k;
}

/* Line 4 of an AT2 file: "NPTS= 4000, DT= .0050 SEC" (or the older "4000 .0050 NPTS, DT"). */
static int at2_counts(const char *s, int line, long *npts, double *dt, bp_record_error *e)
{
    char up[BP_RECORD_MAX_LINE + 1], tb[64];
    size_t i = 0;
    for (; s[i] && i < BP_RECORD_MAX_LINE; ++i)
        up[i] = (char)toupper((unsigned char)s[i]);
    up[i] = 0;
    const char *pn = strstr(up, "NPTS"), *pd = strstr(up, "DT");
    /* "NPTS= 4000, DT= .005, NPTS= 2000": which count is meant is not known; refused
     * rather than the first one read */
    if (assignments(up, "NPTS") > 1 || assignments(up, "DT") > 1)
        return fail(e, line, "ambiguous AT2 header line: %s given twice: '%s'",
                    assignments(up, "NPTS") > 1 ? "NPTS=" : "DT=", cut(s, tb, sizeof tb));
    double n = NAN, d = NAN;
    char *end;
    if (pn && pd && strchr(pn, '=') && strchr(pd, '=')) {
        const char *q = strchr(pn, '=') + 1, *r = strchr(pd, '=') + 1;
        n = decimal(q, &end);
        if (end == q) n = NAN;
        d = decimal(r, &end);
        if (end == r) d = NAN;
    } else if (pn) {
        n = decimal(up, &end);
        const char *q = end;
        d = decimal(q, &end);
        if (end == q) d = NAN;
    }
    if (!isfinite(n) || !isfinite(d))
        return fail(e, line, "expected the AT2 header line 'NPTS= N, DT= dt SEC': '%s'",
                    cut(s, tb, sizeof tb));
    if (n != floor(n) || n < 0)
        return fail(e, line, "NPTS = %g is not a count", n);
    if (n > BP_RECORD_MAX_SAMPLES)
        return fail(e, line, "record too long: NPTS = %.0f (at most %ld samples)", n,
                    BP_RECORD_MAX_SAMPLES);
    if (!(d > 0.0))
        return fail(e, line, "DT = %g s must be > 0", d);
    if (!isfinite(d * n))
        return fail(e, line, "NPTS x DT = %g x %g s is not a finite duration", n, d);
    *npts = (long)n;
    *dt = d;
    return 0;
}

static int parse_at2(lines *L, bp_record *r, bp_record_error *e)
{
    int rc;
    for (int k = 0; k < 4; ++k)
        if ((rc = next_line(L, e)) != 1)
            return rc ? rc : fail(e, L->line, "the AT2 header needs 4 lines; the file has %d",
                                  L->line);
    long npts;
    double dt;
    if ((rc = at2_counts(L->buf, 4, &npts, &dt, e)))
        return rc;
    if (npts < 2)
        return fail(e, 4, npts ? "a record needs at least 2 samples (NPTS = 1)" :
                    "empty record: NPTS = 0");
    r->value = malloc((size_t)npts * sizeof(double));
    r->t_s = malloc((size_t)npts * sizeof(double));
    if (!r->value || !r->t_s)
        return -1;
    while ((rc = next_line(L, e)) == 1) {
        char *save = NULL, tb[64];
        for (char *tok = strtok_r(L->buf, " \t,", &save); tok; tok = strtok_r(NULL, " \t,", &save)) {
            double v;
            if (number(tok, &v))
                return fail(e, L->line, "'%s' is not a finite number (a decimal number; not "
                            "hexadecimal, inf or nan)", cut(tok, tb, sizeof tb));
            if (r->n == npts)
                return fail(e, L->line, "more values than NPTS = %ld", npts);
            r->t_s[r->n] = (double)r->n * dt;
            r->value[r->n++] = v;
        }
    }
    if (rc)
        return rc;
    if (r->n < npts)
        return fail(e, L->line, "NPTS = %ld but the file has %ld values", npts, r->n);
    r->dt_s = dt;
    return 0;
}

int bp_record_parse(const char *text, size_t len, bp_record_format fmt, bp_record *r,
                    bp_record_error *e)
{
    memset(r, 0, sizeof *r);
    memset(e, 0, sizeof *e);
    lines *L = malloc(sizeof *L);
    if (!L)
        return -1;
    /* a UTF-8 byte-order mark (spreadsheets write one) is not part of the first line */
    if (len >= 3 && !memcmp(text, "\xEF\xBB\xBF", 3)) {
        text += 3;
        len -= 3;
    }
    L->p = text;
    L->end = text + len;
    L->line = 0;
    r->format = fmt;
    int rc = fmt == BP_RECFMT_AT2 ? parse_at2(L, r, e) : parse_csv(L, r, e);
    free(L);
    if (rc)
        bp_record_free(r);
    return rc;
}

int bp_record_read_bytes(const char *path, char **text, size_t *len, bp_record_error *e)
{
    *text = NULL;
    *len = 0;
    memset(e, 0, sizeof *e);
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        return fail(e, 0, "cannot read the record: %s", strerror(errno));
    struct stat st;
    if (fstat(fd, &st) || !S_ISREG(st.st_mode)) {
        close(fd);
        return fail(e, 0, "the record is not a regular file");
    }
    if (st.st_size > BP_RECORD_MAX_BYTES) {
        close(fd);
        return fail(e, 0, "record file too long (%lld bytes; at most %ld)",
                    (long long)st.st_size, BP_RECORD_MAX_BYTES);
    }
    size_t size = (size_t)st.st_size, got = 0;
    char *buf = malloc(size + 1);
    if (!buf) {
        close(fd);
        return -1;
    }
    while (got < size) {
        ssize_t k = read(fd, buf + got, size - got);
        if (k < 0 && errno == EINTR)
            continue;
        if (k <= 0)
            break;
        got += (size_t)k;
    }
    close(fd);
    if (got != size) {
        free(buf);
        return fail(e, 0, "cannot read the record: short read");
    }
    buf[size] = 0;
    *text = buf;
    *len = size;
    return 0;
}

int bp_record_read(const char *path, bp_record_format fmt, bp_record *r, bp_record_error *e)
{
    memset(r, 0, sizeof *r);
    memset(e, 0, sizeof *e);
    if (fmt == BP_RECFMT_AUTO && (fmt = bp_record_format_of(path)) == BP_RECFMT_AUTO)
        return fail(e, 0, "cannot tell the record format from the file name (.csv, .txt, "
                    ".at2): set base.record_format = csv | at2");
    char *text;
    size_t size;
    int rc = bp_record_read_bytes(path, &text, &size, e);
    if (rc)
        return rc;
    rc = bp_record_parse(text, size, fmt, r, e);
    free(text);
    return rc;
}
