/* test_outset.c - the atomic output sets of table.c and their signal handling:
 *
 *   - commit renames every temporary into place, abort removes them all; a final name
 *     that is a directory is refused before the first rename (nothing replaced, no
 *     temporary left); a rename that fails after others (a directory planted during the
 *     commit) rolls the earlier ones back: the previous files are in place again;
 *   - the registry of live temporaries: entries are freed by commit and abort, a full
 *     registry (64 entries) still hands out working temporaries, unregistered;
 *   - bp_outset_catch_signals, in forked children (each must die of the signal):
 *       a signal before the commit removes every temporary and commits nothing;
 *       a signal raised on the committing thread after the first of three renames (the
 *       test hook) takes effect after the last one: all three final files, no temporary;
 *       the same with the signal sent to another thread (one that does not block it,
 *       like OpenBLAS's pool): its handler defers the signal to the end of the commit;
 *       an ignored signal stays ignored; a forked grandchild that inherits the handler
 *       and the registry removes nothing of its parent's.
 * Everything is sequenced by the hooks and waits, not by timing. */
#include <dirent.h>
#include <errno.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/table.h"
#include "support/check.h"

static char root[512];

static int write_text(const char *path, const char *text)
{
    FILE *fp = path ? fopen(path, "w") : NULL;
    if (!fp) return -1;
    int bad = fputs(text, fp) == EOF;
    return fclose(fp) || bad ? -1 : 0;
}

/* Open the set in dir if it is not open yet, then add file name with text. */
static int add_text(bp_outset *o, const char *dir, const char *name, const char *text)
{
    char err[512];
    if (!o->open && bp_outset_open(o, dir, NULL, err, sizeof err)) return -1;
    return bp_outset_text(o, name, text, err, sizeof err);
}

static int has_text(const char *dir, const char *name, const char *text)
{
    char path[1200], buf[256] = "";
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *fp = fopen(path, "r");
    if (!fp) return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    buf[n] = 0;
    return !strcmp(buf, text);
}

static int exists(const char *dir, const char *name)
{
    char path[1200];
    struct stat st;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return !lstat(path, &st);
}

/* Number of entries of dir that are temporaries (safefs.h; -1 if unreadable). */
static int n_temporaries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += e->d_name[0] == '.' && strlen(e->d_name) > 4 &&
             !strcmp(e->d_name + strlen(e->d_name) - 4, ".tmp");
    closedir(d);
    return n;
}

static int n_entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    closedir(d);
    return n;
}

static void make_dir(char *dir, size_t len, const char *name)
{
    snprintf(dir, len, "%s/%s", root, name);
    if (mkdir(dir, 0777) && errno != EEXIST) {
        perror(dir);
        exit(2);
    }
}

static const char *const names[3] = {"history.csv", "snapshots.csv", "summary.json"};
static const char *const texts[3] = {"a,b\n1,2\n", "x\n3\n", "{}\n"};

/* Add and write the three files of a run into dir; returns 0 or -1. */
static int write_three(bp_outset *o, const char *dir)
{
    for (int k = 0; k < 3; ++k)
        if (add_text(o, dir, names[k], texts[k])) return -1;
    return 0;
}

static int all_three(const char *dir)
{
    for (int k = 0; k < 3; ++k)
        if (!has_text(dir, names[k], texts[k])) return 0;
    return 1;
}

/* Fork; the child runs fn(dir) and _exits with its value.  Returns the wait status. */
static int in_child(int (*fn)(const char *), const char *dir)
{
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) _exit(fn(dir));
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return status;
}

static int died_of(int status, int sig) { return WIFSIGNALED(status) && WTERMSIG(status) == sig; }

/* -- children ------------------------------------------------------------------------ */

static int child_before_commit(const char *dir)
{
    if (bp_outset_catch_signals()) return 10;
    bp_outset o = {0};
    if (write_three(&o, dir)) return 11;
    if (n_temporaries(dir) != 3) return 12;
    raise(SIGINT);
    return 13;   /* not reached */
}

static void hook_raise(int renamed, void *ctx)
{
    (void)ctx;
    if (renamed == 1) raise(SIGINT);   /* pending on this thread until the commit ends */
}

static int child_raise_in_commit(const char *dir)
{
    if (bp_outset_catch_signals()) return 10;
    bp_outset o = {0};
    if (write_three(&o, dir)) return 11;
    bp_outset_set_commit_hook(hook_raise, NULL);
    char err[256];
    bp_outset_commit(&o, err, sizeof err);
    return 13;   /* not reached: SIGINT at the end of the commit */
}

static pthread_t helper;
static atomic_int helper_ready, helper_woken;

/* Blocks SIGTERM except inside sigsuspend, so the signal sent by the hook is handled
 * there (never before the wait starts), then counts the wake-up. */
static void *helper_main(void *arg)
{
    (void)arg;
    sigset_t term, none;
    sigemptyset(&term);
    sigaddset(&term, SIGTERM);
    sigemptyset(&none);
    pthread_sigmask(SIG_BLOCK, &term, NULL);
    atomic_store(&helper_ready, 1);
    for (;;) {
        sigsuspend(&none);             /* returns after a handler ran on this thread */
        atomic_fetch_add(&helper_woken, 1);
    }
    return NULL;
}

static void hook_other_thread(int renamed, void *ctx)
{
    (void)ctx;
    if (renamed != 1) return;
    pthread_kill(helper, SIGTERM);
    for (long spin = 0; !atomic_load(&helper_woken) && spin < 200000; ++spin)
        usleep(50);                    /* the helper's handler has run and returned */
    if (!atomic_load(&helper_woken)) _exit(20);
}

static int child_other_thread_in_commit(const char *dir)
{
    if (bp_outset_catch_signals()) return 10;
    if (pthread_create(&helper, NULL, helper_main, NULL)) return 14;
    while (!atomic_load(&helper_ready)) usleep(100);
    bp_outset o = {0};
    if (write_three(&o, dir)) return 11;
    bp_outset_set_commit_hook(hook_other_thread, NULL);
    char err[256];
    bp_outset_commit(&o, err, sizeof err);
    return 13;   /* not reached: SIGTERM at the end of the commit */
}

static int child_ignored(const char *dir)
{
    signal(SIGHUP, SIG_IGN);
    if (bp_outset_catch_signals()) return 10;
    bp_outset o = {0};
    if (write_three(&o, dir)) return 11;
    raise(SIGHUP);
    char err[256];
    return bp_outset_commit(&o, err, sizeof err) ? 12 : 0;
}

static int grandchild(const char *dir)
{
    (void)dir;
    raise(SIGINT);      /* the inherited handler: nothing of the parent's is removed */
    return 13;
}

static int child_fork(const char *dir)
{
    if (bp_outset_catch_signals()) return 10;
    bp_outset o = {0};
    if (write_three(&o, dir)) return 11;
    int status = in_child(grandchild, dir);
    if (!died_of(status, SIGINT)) return 12;
    if (n_temporaries(dir) != 3) return 13;
    bp_outset_abort(&o);
    return n_temporaries(dir) == 0 ? 0 : 14;
}

/* -- the checks ---------------------------------------------------------------------- */

static char plant_at[800];

/* After the first rename, plant a non-empty directory at the third final name. */
static void hook_plant(int renamed, void *ctx)
{
    (void)ctx;
    if (renamed != 1) return;
    char keep[900];
    mkdir(plant_at, 0777);
    snprintf(keep, sizeof keep, "%s/keep", plant_at);
    write_text(keep, "x");
}

static void test_plain(void)
{
    char dir[700], err[512];
    make_dir(dir, sizeof dir, "plain");
    bp_outset o = {0};
    CHECK("three temporaries written", !write_three(&o, dir) && n_temporaries(dir) == 3);
    CHECK("each temporary is registered", o.slot[0] > 0 && o.slot[1] > 0 && o.slot[2] > 0);
    CHECK("commit returns 0", !bp_outset_commit(&o, err, sizeof err));
    CHECK("commit: the three final files, no temporary",
          all_three(dir) && n_temporaries(dir) == 0 && n_entries(dir) == 3);
    CHECK("commit empties the set", o.n == 0 && o.slot[0] == 0);

    make_dir(dir, sizeof dir, "abort");
    bp_outset a = {0};
    CHECK("abort: written", !write_three(&a, dir));
    bp_outset_abort(&a);
    CHECK("abort removes every temporary", n_entries(dir) == 0 && a.n == 0);

    /* the second final name is a non-empty directory: refused before any rename */
    make_dir(dir, sizeof dir, "renamefail");
    char sub[800];
    snprintf(sub, sizeof sub, "%s/%s", dir, names[1]);
    mkdir(sub, 0777);
    snprintf(sub, sizeof sub, "%s/%s/keep", dir, names[1]);
    write_text(sub, "x");
    bp_outset r = {0};
    CHECK("directory at a final name: written", !write_three(&r, dir));
    int rc = bp_outset_commit(&r, err, sizeof err);
    CHECK("directory at a final name: commit returns -1 naming it", rc == -1 &&
          strstr(err, "is a directory") && strstr(err, names[1]));
    CHECK("directory at a final name: no temporary left", n_temporaries(dir) == 0);
    CHECK("directory at a final name: nothing replaced (checked before the first rename)",
          !exists(dir, names[0]) && !exists(dir, names[2]));

    /* a rename that fails after the first (a directory planted during the commit): the
     * first file is rolled back to its previous content */
    make_dir(dir, sizeof dir, "rollback");
    snprintf(sub, sizeof sub, "%s/%s", dir, names[0]);
    write_text(sub, "old\n");
    bp_outset b = {0};
    CHECK("rollback: written", !write_three(&b, dir));
    snprintf(plant_at, sizeof plant_at, "%s/%s", dir, names[2]);
    bp_outset_set_commit_hook(hook_plant, NULL);
    rc = bp_outset_commit(&b, err, sizeof err);
    bp_outset_set_commit_hook(NULL, NULL);
    CHECK("rollback: the commit fails naming the file", rc == -1 && strstr(err, names[2]));
    CHECK("rollback: the previous history.csv is back, nothing else replaced",
          has_text(dir, names[0], "old\n") && !exists(dir, names[1]));
    CHECK("rollback: no temporary left", n_temporaries(dir) == 0);
}

static void test_registry(void)
{
    char dir[700], err[256];
    make_dir(dir, sizeof dir, "registry");
    static bp_outset o[5];
    memset(o, 0, sizeof o);
    int registered = 0, ok = 1;
    for (int s = 0; s < 5; ++s)
        for (int k = 0; k < 16; ++k) {
            char name[32];
            snprintf(name, sizeof name, "f%d_%d", s, k);
            ok &= !add_text(&o[s], dir, name, "x");
            registered += o[s].slot[k] > 0;
        }
    CHECK("80 temporaries handed out and written", ok && n_temporaries(dir) == 80);
    CHECK("the registry holds 64 of them", registered == 64);
    CHECK("a set holds 16 files", bp_outset_file(&o[0], "one-more", err, sizeof err) == NULL);
    for (int s = 0; s < 5; ++s) bp_outset_abort(&o[s]);
    CHECK("abort frees every entry and file", n_entries(dir) == 0);
    bp_outset q = {0};
    for (int k = 0; k < 16; ++k) {
        char name[32];
        snprintf(name, sizeof name, "g%d", k);
        add_text(&q, dir, name, "x");
    }
    int all = 1;
    for (int k = 0; k < 16; ++k) all &= q.slot[k] > 0;
    CHECK("entries are reused after abort", all);
    bp_outset_abort(&q);
}

static void test_signals(void)
{
    char dir[700];
    make_dir(dir, sizeof dir, "sig-before");
    int st = in_child(child_before_commit, dir);
    CHECK("SIGINT before the commit: the child dies of SIGINT", died_of(st, SIGINT));
    CHECK("SIGINT before the commit: nothing committed, no temporary", n_entries(dir) == 0);

    make_dir(dir, sizeof dir, "sig-commit");
    st = in_child(child_raise_in_commit, dir);
    CHECK("SIGINT raised after rename 1 of 3: dies of SIGINT", died_of(st, SIGINT));
    CHECK("SIGINT during the commit: all three final files",
          all_three(dir) && n_temporaries(dir) == 0 && n_entries(dir) == 3);

    make_dir(dir, sizeof dir, "sig-thread");
    st = in_child(child_other_thread_in_commit, dir);
    CHECK("SIGTERM to another thread after rename 1: dies of SIGTERM", died_of(st, SIGTERM));
    if (!died_of(st, SIGTERM)) printf("       (child status %d)\n", st);
    CHECK("SIGTERM on another thread during the commit: all three final files",
          all_three(dir) && n_temporaries(dir) == 0 && n_entries(dir) == 3);

    make_dir(dir, sizeof dir, "sig-ignored");
    st = in_child(child_ignored, dir);
    CHECK("an ignored SIGHUP stays ignored: the commit completes",
          WIFEXITED(st) && WEXITSTATUS(st) == 0 && all_three(dir) && n_entries(dir) == 3);

    make_dir(dir, sizeof dir, "sig-fork");
    st = in_child(child_fork, dir);
    CHECK("a forked grandchild's SIGINT removes none of its parent's temporaries",
          WIFEXITED(st) && WEXITSTATUS(st) == 0 && n_entries(dir) == 0);
    if (!WIFEXITED(st) || WEXITSTATUS(st))
        printf("       (child status %d)\n", st);
}

static void remove_tree(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return;
    for (struct dirent *e; (e = readdir(d));) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        char path[1400];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat st;
        if (!lstat(path, &st) && S_ISDIR(st.st_mode)) remove_tree(path);
        else unlink(path);
    }
    closedir(d);
    rmdir(dir);
}

int main(void)
{
    const char *t = getenv("TMPDIR");
    snprintf(root, sizeof root, "%s/bpsim-outset-XXXXXX", t && *t ? t : "/tmp");
    if (!mkdtemp(root)) {
        perror("bpsim test_outset: mkdtemp");
        return 2;
    }
    bp_check_begin("outset");
    test_plain();
    test_registry();
    test_signals();
    remove_tree(root);
    return bp_check_end();
}
