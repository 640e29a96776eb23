/* record.h - ground-motion record readers (docs/base-motion.md §1): CSV `time_s,value`
 * (optional header, strictly increasing times, uniform or not) and the PEER NGA AT2 text
 * format (four header lines, `NPTS=..., DT=...` in the fourth, then the values, sample i
 * at t = i DT).  Every malformed input is refused with the line and the reason. */
#ifndef BPSIM_RECORD_H
#define BPSIM_RECORD_H

#include <stddef.h>

#define BP_RECORD_MAX_SAMPLES 1000000L        /* longest record accepted               */
#define BP_RECORD_MAX_BYTES (64L * 1024 * 1024) /* largest record file accepted        */
#define BP_RECORD_MAX_LINE 4096               /* longest line of a record file          */

typedef enum { BP_RECFMT_AUTO, BP_RECFMT_CSV, BP_RECFMT_AT2 } bp_record_format;

typedef struct {
    long n;
    double *t_s, *value;       /* n samples (value in the file's units)              */
    bp_record_format format;
    double dt_s;               /* AT2: DT; CSV: NAN                                  */
} bp_record;

typedef struct {
    int line;                  /* 1-based line of the file, 0 when not about a line  */
    char message[512];
} bp_record_error;

/* The format named by the file's extension (.csv/.txt: CSV; .at2/.vt2/.dt2: AT2), or
 * BP_RECFMT_AUTO when the extension says nothing. */
bp_record_format bp_record_format_of(const char *path);
const char *bp_record_format_name(bp_record_format f);

/* Parse len bytes of text (fmt CSV or AT2).  Returns 0, 2 (bad record: e filled) or -1
 * (no memory). */
int bp_record_parse(const char *text, size_t len, bp_record_format fmt, bp_record *r,
                    bp_record_error *e);
/* The bytes of the regular file path (at most BP_RECORD_MAX_BYTES) into *text (malloc'ed,
 * NUL-terminated; the caller frees it) and *len: what bp_record_read parses, for a sweep's
 * fingerprint (docs/batch.md).  Returns 0, 2 (e filled) or -1 (no memory). */
int bp_record_read_bytes(const char *path, char **text, size_t *len, bp_record_error *e);
/* Read and parse the regular file path (fmt AUTO: by extension). Returns as parse. */
int bp_record_read(const char *path, bp_record_format fmt, bp_record *r, bp_record_error *e);
void bp_record_free(bp_record *r);

#endif
