/* table.c - named numeric tables and atomic output files (table.h). */
#include "bpsim/table.h"

#include <errno.h>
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

int bp_mkdir_p(const char *dir, char *err, size_t errlen)
{
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", dir);
    for (char *p = buf + 1; ; ++p) {
        if (*p == '/' || *p == 0) {
            char saved = *p;
            *p = 0;
            if (mkdir(buf, 0777) && errno != EEXIST) {
                snprintf(err, errlen, "cannot create directory %s: %s", buf, strerror(errno));
                return -1;
            }
            *p = saved;
            if (!saved)
                break;
        }
    }
    struct stat st;
    if (stat(dir, &st) || !S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s is not a directory", dir);
        return -1;
    }
    return 0;
}

int bp_table_write_csv(const bp_table *t, const char *tmp_path, char *err, size_t errlen)
{
    FILE *fp = fopen(tmp_path, "w");
    if (!fp) {
        snprintf(err, errlen, "cannot write %s: %s", tmp_path, strerror(errno));
        return -1;
    }
    int bad = 0;
    for (int c = 0; c < t->ncols; ++c)
        bad |= fprintf(fp, "%s%s", c ? "," : "", t->names[c]) < 0;
    bad |= fputc('\n', fp) == EOF;
    for (long r = 0; r < t->nrows && !bad; ++r) {
        for (int c = 0; c < t->ncols; ++c)
            bad |= fprintf(fp, "%s%.10g", c ? "," : "", bp_table_at(t, r, c)) < 0;
        bad |= fputc('\n', fp) == EOF;
    }
    bad |= fflush(fp) != 0;
    bad |= ferror(fp) != 0;
    if (fclose(fp) != 0)
        bad = 1;
    if (bad) {
        snprintf(err, errlen, "error writing %s: %s (disk full?)", tmp_path, strerror(errno));
        remove(tmp_path);
        return -1;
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
 * for the handler's thread to end the process).  Only lock-free atomics, unlink,
 * getpid, sigaction, pthread_sigmask and raise are used in the handler. */
#define REG_SLOTS 64
enum { ST_IDLE = 0, ST_BUSY = 1, ST_DYING = 2, ST_MASK = 0xff };

_Static_assert(ATOMIC_INT_LOCK_FREE == 2, "the registry needs a lock-free atomic_int");

static char reg_path[REG_SLOTS][sizeof ((bp_outset *)0)->tmp[0]];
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
            unlink(reg_path[i]);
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

/* In a section: enter `path`; returns its slot + 1, or 0 when the registry is full. */
static int reg_add(const char *path)
{
    for (int i = 0; i < REG_SLOTS; ++i)
        if (!reg_live[i]) {
            snprintf(reg_path[i], sizeof reg_path[i], "%s", path);
            reg_pid[i] = getpid();
            reg_live[i] = 1;
            return i + 1;
        }
    return 0;
}

/* In a section: remove every temporary of o from index `from` on (file and entry), and
 * drop the entries of the files before it (renamed). */
static void outset_release(bp_outset *o, int from)
{
    for (int i = 0; i < o->n; ++i) {
        if (i >= from)
            remove(o->tmp[i]);
        if (o->slot[i] > 0 && o->slot[i] <= REG_SLOTS)
            reg_live[o->slot[i] - 1] = 0;
        o->slot[i] = 0;
    }
    o->n = 0;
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

const char *bp_outset_add(bp_outset *o, const char *dir, const char *name)
{
    if (o->n >= 16)
        return NULL;
    snprintf(o->final[o->n], sizeof o->final[0], "%s/%s", dir, name);
    snprintf(o->tmp[o->n], sizeof o->tmp[0], "%s/.%s.tmp.%ld", dir, name, (long)getpid());
    sigset_t old;
    reg_enter(&old);
    o->slot[o->n] = reg_add(o->tmp[o->n]);   /* registered before the file exists */
    reg_leave(&old);
    return o->tmp[o->n++];
}

void bp_outset_abort(bp_outset *o)
{
    sigset_t old;
    reg_enter(&old);
    outset_release(o, 0);    /* each file removed before its entry: never unregistered alive */
    reg_leave(&old);
}

/* The renames run in one section: a signal that arrives meanwhile takes effect after the
 * last one, so the directory gets all the final files or (signal before the commit) none. */
int bp_outset_commit(bp_outset *o, char *err, size_t errlen)
{
    int rc = 0, i;
    sigset_t old;
    reg_enter(&old);
    for (i = 0; i < o->n; ++i) {
        if (rename(o->tmp[i], o->final[i])) {
            snprintf(err, errlen, "cannot rename %s to %s: %s", o->tmp[i], o->final[i],
                     strerror(errno));
            rc = -1;
            break;
        }
        if (commit_hook)
            commit_hook(i + 1, commit_hook_ctx);
    }
    outset_release(o, i);
    reg_leave(&old);
    return rc;
}
