/* test_fuzz_regressions.c - replay every fuzz input kept in the repository through the
 * same entry points as the libFuzzer targets, without libFuzzer, so `make check` covers
 * them: every file of tests/fuzz/regressions/<target>/ (every crash or invariant violation
 * ever found) and of the seed corpora tests/fuzz/corpus/<target>/.
 *
 * Each input runs in a forked child (a crash, an abort from a violated invariant or a hang
 * - 60 s alarm - fails that input only, and the report names it).  An input whose file
 * name ends in ".pending" reproduces a bug that is reported but not fixed yet: its failure
 * is listed as XFAIL and does not fail the test; when it passes, the test says so (XPASS:
 * drop the suffix to make it a regression test; the axial-phase regressions are undefined behaviour that only a
 * sanitizer build detects, so it shows as XPASS in the plain build).  Run from the
 * repository root, or set BP_FUZZ_DIR to the tests/fuzz directory. */
#define BP_FUZZ_NO_LIBFUZZER 1
#include "fuzz/fuzz_case_file.c"
#include "fuzz/fuzz_run.c"
#include "fuzz/fuzz_set.c"
#include "fuzz/fuzz_vary.c"
#include "fuzz/fuzz_record.c"

#include <signal.h>
#include <sys/wait.h>

typedef int (*entry_fn)(const uint8_t *data, size_t size);

static const struct {
    const char *name;
    entry_fn fn;
} targets[] = {
    {"case_file", bp_fuzz_case_file_one},
    {"set", bp_fuzz_set_one},
    {"run", bp_fuzz_run_one},
    {"vary", bp_fuzz_vary_one},
    {"record", bp_fuzz_record_one},
};

static int n_ok, n_fail, n_xfail, n_xpass;

static int ends_with(const char *s, const char *tail)
{
    size_t a = strlen(s), b = strlen(tail);
    return a >= b && !strcmp(s + a - b, tail);
}

static int read_all(const char *path, uint8_t **data, size_t *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    size_t cap = 4096, n = 0;
    uint8_t *buf = malloc(cap);
    for (size_t r; buf && (r = fread(buf + n, 1, cap - n, f)) > 0;) {
        n += r;
        if (n == cap) {
            uint8_t *nb = realloc(buf, cap *= 2);
            if (!nb) { free(buf); buf = NULL; }
            buf = nb;
        }
    }
    fclose(f);
    if (!buf)
        return -1;
    *data = buf;
    *size = n;
    return 0;
}

/* Run one input in a child; returns 0 when it passed. */
static int replay(entry_fn fn, const char *path, char *why, size_t whylen)
{
    uint8_t *data;
    size_t size;
    if (read_all(path, &data, &size)) {
        snprintf(why, whylen, "cannot read");
        return -1;
    }
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        free(data);
        snprintf(why, whylen, "fork failed");
        return -1;
    }
    if (pid == 0) {
        alarm(60);
        fn(data, size);
        _exit(0);
    }
    free(data);
    int st;
    if (waitpid(pid, &st, 0) != pid) {
        snprintf(why, whylen, "waitpid failed");
        return -1;
    }
    if (WIFEXITED(st) && WEXITSTATUS(st) == 0)
        return 0;
    if (WIFSIGNALED(st))
        snprintf(why, whylen, "%s", WTERMSIG(st) == SIGALRM ? "hang (> 60 s)"
                                   : WTERMSIG(st) == SIGABRT ? "abort (invariant violated)"
                                                             : strsignal(WTERMSIG(st)));
    else
        snprintf(why, whylen, "exit %d", WEXITSTATUS(st));
    return -1;
}

static void replay_dir(const char *dir, entry_fn fn, int must_exist)
{
    DIR *d = opendir(dir);
    if (!d) {
        if (must_exist) {
            printf("  FAIL %s: cannot open (run from the repository root or set BP_FUZZ_DIR)\n",
                   dir);
            ++n_fail;
        }
        return;
    }
    /* sorted, for a stable report */
    char **names = NULL;
    int n = 0, cap = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.')
            continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            char **nn = realloc(names, (size_t)cap * sizeof *names);
            if (!nn)
                break;
            names = nn;
        }
        names[n++] = strdup(e->d_name);
    }
    closedir(d);
    for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && strcmp(names[j - 1], names[j]) > 0; --j) {
            char *t = names[j];
            names[j] = names[j - 1];
            names[j - 1] = t;
        }
    int ok_here = 0;
    for (int i = 0; i < n; ++i) {
        char path[2048], why[256] = "";
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        int pending = ends_with(names[i], ".pending");
        int rc = replay(fn, path, why, sizeof why);
        if (rc == 0 && !pending) {
            ++n_ok;
            ++ok_here;
        } else if (rc == 0) {
            ++n_xpass;
            printf("  XPASS %s (fixed? drop the .pending suffix; a UB-only bug passes "
                   "without a sanitizer: check with tests/fuzz/run.sh 0)\n", path);
        } else if (pending) {
            ++n_xfail;
            printf("  XFAIL %s: %s (known bug, not fixed yet)\n", path, why);
        } else {
            ++n_fail;
            printf("  FAIL %s: %s\n", path, why);
        }
        free(names[i]);
    }
    free(names);
    printf("  ok   %s: %d inputs passed\n", dir, ok_here);
}

int main(void)
{
    const char *base = getenv("BP_FUZZ_DIR");
    if (!base || !*base)
        base = "tests/fuzz";
    /* a failing child's stderr is kept: it names the violated invariant */
    for (size_t t = 0; t < sizeof targets / sizeof targets[0]; ++t) {
        char dir[1024];
        snprintf(dir, sizeof dir, "%s/corpus/%s", base, targets[t].name);
        replay_dir(dir, targets[t].fn, 1);
        snprintf(dir, sizeof dir, "%s/regressions/%s", base, targets[t].name);
        replay_dir(dir, targets[t].fn, 0);
    }
    printf("fuzz regressions: %d passed, %d failed, %d known failures (xfail), %d xpass\n",
           n_ok, n_fail, n_xfail, n_xpass);
    return n_fail ? 1 : 0;
}
