/* table.c - named numeric tables and atomic output files (table.h). */
#define _GNU_SOURCE   /* renameat2 */
#include "io/table.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int bp_table_init(bp_table *t, int ncols, const char *const *names)
{
    memset(t, 0, sizeof *t);
    t->ncols = ncols;
    t->names = calloc((size_t)ncols, sizeof(char *));
    if (!t->names)
        return -1;
    for (int i = 0; i < ncols; ++i) {
        t->names[i] = strdup(names[i]);
        if (!t->names[i])
            return -1;
    }
    return 0;
}

int bp_table_add_row(bp_table *t, const double *row)
{
    if (t->nrows == t->cap) {
        long cap = t->cap ? 2 * t->cap : 256;
        double *d = realloc(t->data, (size_t)cap * (size_t)t->ncols * sizeof(double));
        if (!d)
            return -1;
        t->data = d;
        t->cap = cap;
    }
    memcpy(t->data + t->nrows * t->ncols, row, (size_t)t->ncols * sizeof(double));
    t->nrows++;
    return 0;
}

void bp_table_free(bp_table *t)
{
    if (t->names)
        for (int i = 0; i < t->ncols; ++i)
            free(t->names[i]);
    free(t->names);
    free(t->data);
    memset(t, 0, sizeof *t);
}

int bp_table_col(const bp_table *t, const char *name)
{
    for (int c = 0; t && name && c < t->ncols; ++c)
        if (!strcmp(t->names[c], name))
            return c;
    return -1;
}

int bp_mkdir_p(const char *dir, char *err, size_t errlen)
{
    return bp_fs_mkdir_p(dir, err, errlen);
}

int bp_table_print_csv(const bp_table *t, FILE *fp)
{
    for (int c = 0; c < t->ncols; ++c)
        if (fprintf(fp, "%s%s", c ? "," : "", t->names[c]) < 0) return -1;
    if (fputc('\n', fp) == EOF) return -1;
    for (long r = 0; r < t->nrows; ++r) {
        for (int c = 0; c < t->ncols; ++c)
            if (fprintf(fp, "%s%.10g", c ? "," : "", bp_table_at(t, r, c)) < 0) return -1;
        if (fputc('\n', fp) == EOF) return -1;
    }
    return 0;
}

/* -- the registry of live temporaries ------------------------------------------------
 *
 * A fixed array of path buffers, read by the signal handler.  bpsim has a second thread
 * (OpenBLAS's pool, which does not block signals), so a process-directed signal can run
 * the handler on that thread while the main thread is changing the registry or renaming.
 * Every change therefore happens in a critical section:
 *   - the changing thread blocks SIGINT/SIGTERM/SIGHUP (a handler on this thread cannot
 *     run: the kernel keeps the signal pending until the section ends), and
 *   - moves reg_state from IDLE to BUSY; a handler on another thread that finds BUSY
 *     records the signal in reg_state's high bits and returns; the section's end takes
 *     the recorded signal and terminates the process itself.
 * The handler reads the registry only after moving reg_state from IDLE to DYING, so it
 * never sees a half-written entry; a section never starts once DYING is set (it waits
 * for the handler's thread to end the process).  Only lock-free atomics, unlinkat,
 * getpid, sigaction, pthread_sigmask and raise are used in the handler. */
#define REG_SLOTS 64
enum { ST_IDLE = 0, ST_BUSY = 1, ST_DYING = 2, ST_MASK = 0xff };

_Static_assert(ATOMIC_INT_LOCK_FREE == 2, "the registry needs a lock-free atomic_int");

static char reg_name[REG_SLOTS][BP_FS_NAME_MAX];
static int reg_dirfd[REG_SLOTS];
static pid_t reg_pid[REG_SLOTS];
static int reg_live[REG_SLOTS];
static atomic_int reg_state = ST_IDLE;     /* ST_* | pending signal << 8 */
static void (*commit_hook)(int, void *);
static void *commit_hook_ctx;

static const int caught_signals[] = {SIGINT, SIGTERM, SIGHUP};

static void caught_set(sigset_t *s)
{
    sigemptyset(s);
    for (size_t k = 0; k < sizeof caught_signals / sizeof caught_signals[0]; ++k)
        sigaddset(s, caught_signals[k]);
}

/* Remove this process's registered temporaries, then die of `sig` (128 + sig).  Returns
 * only when reg_state is not IDLE: a section is running (it will see the signal) or
 * another thread is already terminating the process. */
static void terminate(int sig)
{
    int expect = ST_IDLE;
    if (!atomic_compare_exchange_strong(&reg_state, &expect, ST_DYING))
        return;
    pid_t me = getpid();
    for (int i = 0; i < REG_SLOTS; ++i)
        if (reg_live[i] && reg_pid[i] == me)
            unlinkat(reg_dirfd[i], reg_name[i], 0);
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = SIG_DFL;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, NULL);
    sigset_t s;
    sigemptyset(&s);
    sigaddset(&s, sig);
    pthread_sigmask(SIG_UNBLOCK, &s, NULL);
    raise(sig);
    _exit(128 + sig);   /* not reached: the default action of sig terminates */
}

static void on_signal(int sig)
{
    int saved = errno;
    for (;;) {
        int s = atomic_load(&reg_state);
        if ((s & ST_MASK) == ST_DYING)
            break;                      /* another thread is ending the process */
        if ((s & ST_MASK) == ST_BUSY) {
            if ((s >> 8) || atomic_compare_exchange_strong(&reg_state, &s, ST_BUSY | sig << 8))
                break;                  /* recorded: the section's end terminates */
            continue;
        }
        terminate(sig);                 /* returns only if reg_state changed meanwhile */
    }
    errno = saved;
}

static void reg_enter(sigset_t *old)
{
    sigset_t s;
    caught_set(&s);
    pthread_sigmask(SIG_BLOCK, &s, old);
    int expect = ST_IDLE;
    while (!atomic_compare_exchange_weak(&reg_state, &expect, ST_BUSY)) {
        if ((expect & ST_MASK) == ST_DYING)
            for (;;) pause();           /* the handler's thread is ending the process */
        expect = ST_IDLE;
    }
}

static void reg_leave(const sigset_t *old)
{
    int s = atomic_exchange(&reg_state, ST_IDLE);
    if (s >> 8)
        terminate(s >> 8);
    pthread_sigmask(SIG_SETMASK, old, NULL);   /* a signal pending on this thread: now */
}

/* In a section: enter dirfd/name; returns its slot + 1, or 0 when the registry is full. */
static int reg_add(int dirfd, const char *name)
{
    for (int i = 0; i < REG_SLOTS; ++i)
        if (!reg_live[i]) {
            snprintf(reg_name[i], sizeof reg_name[i], "%s", name);
            reg_dirfd[i] = dirfd;
            reg_pid[i] = getpid();
            reg_live[i] = 1;
            return i + 1;
        }
    return 0;
}

/* Close every open temporary of o; returns 0, or -1 with err naming the first that
 * failed (a full disk shows here: the real errno). */
static int close_files(bp_outset *o, char *err, size_t errlen)
{
    int rc = 0;
    for (int i = 0; i < o->n; ++i) {
        if (!o->fp[i])
            continue;
        errno = 0;
        int bad = fflush(o->fp[i]) != 0 || ferror(o->fp[i]);
        int e = errno;
        if (fclose(o->fp[i]) && !bad) { bad = 1; e = errno; }
        o->fp[i] = NULL;
        if (bad && !rc) {
            snprintf(err, errlen, "error writing %s/%s: %s", o->label, o->tmp[i],
                     e ? strerror(e) : "write error");
            rc = -1;
        }
    }
    return rc;
}

/* In a section: remove every temporary of o from index `from` on (file and entry), drop
 * the entries of the files before it (renamed), and end the set. */
static void outset_release(bp_outset *o, int from)
{
    for (int i = 0; i < o->n; ++i) {
        if (o->fp[i]) fclose(o->fp[i]);
        o->fp[i] = NULL;
        if (i >= from && o->open)
            unlinkat(o->dirfd, o->tmp[i], 0);
        if (o->slot[i] > 0 && o->slot[i] <= REG_SLOTS)
            reg_live[o->slot[i] - 1] = 0;
        o->slot[i] = 0;
    }
    o->n = 0;
    if (o->open)
        close(o->dirfd);
    o->open = 0;
    o->dirfd = -1;
    free(o->label);
    o->label = NULL;
}

int bp_outset_catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    caught_set(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    int rc = 0;
    for (size_t k = 0; k < sizeof caught_signals / sizeof caught_signals[0]; ++k) {
        struct sigaction old;
        if (sigaction(caught_signals[k], NULL, &old)) {
            rc = -1;
            continue;
        }
        if (!(old.sa_flags & SA_SIGINFO) && old.sa_handler == SIG_IGN)
            continue;                   /* ignored (nohup, a background job): keep it so */
        if (sigaction(caught_signals[k], &sa, NULL))
            rc = -1;
    }
    return rc;
}

void bp_outset_set_commit_hook(void (*hook)(int renamed, void *ctx), void *ctx)
{
    commit_hook = hook;
    commit_hook_ctx = ctx;
}

int bp_outset_open(bp_outset *o, const char *dir, const char *sub, char *err, size_t errlen)
{
    memset(o, 0, sizeof *o);
    o->dirfd = -1;
    size_t ld = strlen(dir), ls = sub ? strlen(sub) + 1 : 0;
    o->label = malloc(ld + ls + 1);
    if (!o->label) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    memcpy(o->label, dir, ld);
    if (sub) {
        o->label[ld] = '/';
        memcpy(o->label + ld + 1, sub, ls - 1);
    }
    o->label[ld + ls] = 0;
    char ab[BP_FS_ABBREV];
    const char *shown = bp_fs_abbrev(o->label, ab);
    if (shown != o->label)   /* messages only: keep the reason after the path in view */
        memmove(o->label, shown, strlen(shown) + 1);
    o->dirfd = bp_fs_open_dir(dir, sub, 1, err, errlen);
    if (o->dirfd < 0)
        return -1;
    o->open = 1;
    return 0;
}

FILE *bp_outset_file(bp_outset *o, const char *name, char *err, size_t errlen)
{
    if (!o->open) {
        snprintf(err, errlen, "internal: output set not open");
        return NULL;
    }
    if (o->n >= BP_OUTSET_MAX || strlen(name) + 1 > sizeof o->final[0]) {
        snprintf(err, errlen, "internal: too many or too long output names (%s)", name);
        o->failed = 1;
        return NULL;
    }
    int i = o->n, fd = -1, e = EEXIST;
    snprintf(o->final[i], sizeof o->final[i], "%s", name);
    /* registered before the file exists, so it is never alive unregistered; a name taken
     * meanwhile (EEXIST: nothing of ours) is dropped from the registry and redrawn */
    for (int attempt = 0; attempt < 100 && fd < 0 && e == EEXIST; ++attempt) {
        if (bp_fs_temp_name(name, o->tmp[i])) {
            e = ENAMETOOLONG;
            break;
        }
        sigset_t old;
        reg_enter(&old);
        o->slot[i] = reg_add(o->dirfd, o->tmp[i]);
        reg_leave(&old);
        fd = bp_fs_open_temp(o->dirfd, o->tmp[i]);
        e = errno;
        if (fd < 0) {
            reg_enter(&old);
            if (o->slot[i] > 0) reg_live[o->slot[i] - 1] = 0;
            o->slot[i] = 0;
            reg_leave(&old);
        }
    }
    if (fd < 0) {
        snprintf(err, errlen, "cannot create %s/%s: %s", o->label, o->tmp[i], strerror(e));
        o->failed = 1;
        return NULL;
    }
    o->fp[i] = NULL;
    o->n++;
    o->fp[i] = fdopen(fd, "w");
    if (!o->fp[i]) {
        snprintf(err, errlen, "cannot write %s/%s: %s", o->label, o->tmp[i], strerror(errno));
        close(fd);
        o->failed = 1;
    }
    return o->fp[i];
}

int bp_outset_table(bp_outset *o, const char *name, const bp_table *t, char *err,
                    size_t errlen)
{
    FILE *fp = bp_outset_file(o, name, err, errlen);
    if (!fp)
        return -1;
    if (bp_table_print_csv(t, fp)) {
        o->failed = 1;
        snprintf(err, errlen, "error writing %s/%s: %s", o->label, name, strerror(errno));
        return -1;
    }
    return 0;
}

int bp_outset_text(bp_outset *o, const char *name, const char *text, char *err,
                   size_t errlen)
{
    FILE *fp = bp_outset_file(o, name, err, errlen);
    if (!fp)
        return -1;
    if (fputs(text, fp) == EOF) {
        o->failed = 1;
        snprintf(err, errlen, "error writing %s/%s: %s", o->label, name, strerror(errno));
        return -1;
    }
    return 0;
}

void bp_outset_abort(bp_outset *o)
{
    sigset_t old;
    reg_enter(&old);
    outset_release(o, 0);    /* each file removed before its entry: never unregistered alive */
    reg_leave(&old);
}

/* Rename temporary i onto its final name.  *swapped: 1 when the final name existed and
 * was exchanged with the temporary (the old file now has the temporary's name), 0 when
 * it was a plain rename, -1 when a plain rename replaced an existing file (the file
 * system cannot exchange: not revertible). */
static int commit_one(bp_outset *o, int i, int *swapped)
{
    struct stat st;
    int exists = !fstatat(o->dirfd, o->final[i], &st, AT_SYMLINK_NOFOLLOW);
    *swapped = 0;
    if (exists && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) {
        errno = S_ISDIR(st.st_mode) ? EISDIR : EEXIST;   /* appeared since the check */
        return -1;
    }
    if (exists) {
        if (!renameat2(o->dirfd, o->tmp[i], o->dirfd, o->final[i], RENAME_EXCHANGE)) {
            *swapped = 1;
            return 0;
        }
        if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
            return -1;
        *swapped = -1;
    }
    return renameat(o->dirfd, o->tmp[i], o->dirfd, o->final[i]);
}

/* Undo the renames of files 0..k-1 (k - 1 first); returns 0, or -1 if one could not be
 * undone (its name is written to *stuck). */
static int roll_back(bp_outset *o, int k, const int *swapped, int *stuck)
{
    int rc = 0;
    for (int j = k - 1; j >= 0; --j) {
        int bad = swapped[j] == 1
            ? renameat2(o->dirfd, o->tmp[j], o->dirfd, o->final[j], RENAME_EXCHANGE)
            : swapped[j] == 0 ? renameat(o->dirfd, o->final[j], o->dirfd, o->tmp[j]) : -1;
        if (bad && !rc) { rc = -1; *stuck = j; }
    }
    return rc;
}

/* The renames run in one section: a signal that arrives meanwhile takes effect after the
 * last one, so the directory gets all the final files or (signal before the commit) none. */
int bp_outset_commit(bp_outset *o, char *err, size_t errlen)
{
    if (!o->open) {
        snprintf(err, errlen, "internal: output set not open");
        return -1;
    }
    if (o->failed) {
        snprintf(err, errlen, "internal: committing an output set after a failed write");
        bp_outset_abort(o);
        return -1;
    }
    int rc = close_files(o, err, errlen);
    for (int i = 0; i < o->n && !rc; ++i)
        rc = bp_fs_check_replaceable(o->dirfd, o->label, o->final[i], err, errlen);
    if (rc) {
        bp_outset_abort(o);
        return -1;
    }
    int swapped[BP_OUTSET_MAX], i, stuck = -1;
    sigset_t old;
    reg_enter(&old);
    for (i = 0; i < o->n; ++i) {
        if (commit_one(o, i, &swapped[i])) {
            int e = errno;
            int undone = !roll_back(o, i, swapped, &stuck);
            snprintf(err, errlen, "cannot rename %s/%s to %s: %s%s%s", o->label, o->tmp[i],
                     o->final[i], strerror(e), undone ? "" : "; already replaced: ",
                     undone ? "" : o->final[stuck]);
            rc = -1;
            break;
        }
        if (commit_hook)
            commit_hook(i + 1, commit_hook_ctx);
    }
    /* renamed ones: the old files (exchanged) keep the temporaries' names: remove them */
    for (int j = 0; j < i && !rc; ++j)
        if (swapped[j] == 1)
            unlinkat(o->dirfd, o->tmp[j], 0);
    outset_release(o, rc ? 0 : i);
    reg_leave(&old);
    return rc;
}
