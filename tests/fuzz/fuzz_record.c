/* fuzz_record.c - libFuzzer target: the record readers (record.h) and the motion built
 * from what they accept (motion.h).
 *
 * The first byte picks the format (even: CSV, odd: AT2) and the record quantity, the rest
 * is the file's text.  Every input must be parsed or refused with a line and a message
 * (rc 2), never crash or hang; an accepted record has n >= 2 samples (at most
 * BP_RECORD_MAX_SAMPLES), finite values and finite, strictly increasing times from t >= 0
 * (AT2: t_i = i DT).  The motion built from it (each quantity, with the quadratic
 * baseline) must either have finite knots or be one the validator refuses (motion
 * overflow); when finite, f, f', f'' at the knots and between them must be finite and f(0)
 * = 0.  Work is linear in the input (the readers are single-pass). */
#include "common.c"

#include "excite/motion.h"
#include "excite/record.h"

static void check_motion(const bp_record *r, int quantity)
{
    bp_motion *m = NULL;
    if (bp_motion_from_samples(r->n, r->t_s, r->value, (bp_record_quantity)quantity,
                               BP_BASELINE_QUADRATIC, &m))
        return;                                       /* no memory */
    int finite = isfinite(m->peak_v_m_s) && isfinite(m->peak_a_m_s2);
    for (long k = 0; k < m->n && finite; ++k)
        finite = isfinite(m->f_m[k]) && isfinite(m->v_m_s[k]) && isfinite(m->a_m_s2[k]) &&
                 isfinite(m->j_m_s3[k]);
    if (finite) {
        if (m->f_m[0] != 0.0 || m->t_s[0] != 0.0)
            bp_fuzz_fail("motion does not start at f(0) = 0, t = 0");
        for (long k = 0; k + 1 < m->n; ++k) {
            if (!(m->t_s[k + 1] > m->t_s[k]))
                bp_fuzz_fail("motion knots not increasing at %ld", k);
        }
        for (long k = 0; k < m->n && k < 64; ++k) {
            double h = k + 1 < m->n ? m->t_s[k + 1] - m->t_s[k] : 1.0, f, v, a;
            bp_motion_eval(m, m->t_s[k] + 0.5 * h, &f, &v, &a);
            /* moderate knots over a moderate interval cannot overflow in between */
            int moderate = fabs(m->f_m[k]) < 1e100 && fabs(m->v_m_s[k]) < 1e100 &&
                           fabs(m->a_m_s2[k]) < 1e100 && fabs(m->j_m_s3[k]) < 1e100 && h < 1e6;
            if (moderate && !(isfinite(f) && isfinite(v) && isfinite(a)))
                bp_fuzz_fail("motion not finite between knots %ld and %ld", k, k + 1);
        }
        double *br = NULL;
        int nb = 0;
        if (!bp_motion_breaks(m, INFINITY, 1, &br, &nb)) {
            for (int i = 1; i < nb; ++i)
                if (!(br[i] > br[i - 1]))
                    bp_fuzz_fail("breaks not increasing");
            free(br);
        }
    }
    bp_motion_free(m);
}

static int bp_fuzz_record_one(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    bp_record_format fmt = (data[0] & 1) ? BP_RECFMT_AT2 : BP_RECFMT_CSV;
    int quantity = (data[0] >> 1) % 3;
    bp_record r;
    bp_record_error e;
    int rc = bp_record_parse((const char *)data + 1, size - 1, fmt, &r, &e);
    if (rc == -1)
        return 0;
    if (rc != 0 && rc != 2)
        bp_fuzz_fail("bp_record_parse returned %d (want 0 or 2)", rc);
    if (rc == 2) {
        if (!memchr(e.message, 0, sizeof e.message) || !e.message[0] || e.line < 0)
            bp_fuzz_fail("a record refused without a message or with line %d", e.line);
        return 0;
    }
    if (r.n < 2 || r.n > BP_RECORD_MAX_SAMPLES)
        bp_fuzz_fail("record accepted with %ld samples", r.n);
    for (long i = 0; i < r.n; ++i) {
        if (!isfinite(r.t_s[i]) || !isfinite(r.value[i]))
            bp_fuzz_fail("record sample %ld not finite", i);
        if ((i == 0 && r.t_s[0] < 0) || (i > 0 && !(r.t_s[i] > r.t_s[i - 1])))
            bp_fuzz_fail("record times not increasing at sample %ld", i);
    }
    check_motion(&r, quantity);
    bp_record_free(&r);
    return 0;
}

BP_FUZZ_ENTRY(bp_fuzz_record_one)
