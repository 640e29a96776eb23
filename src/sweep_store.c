/* sweep_store.c - the on-disk state of a sweep (sweep.h, docs/batch.md):
 *
 *   DIR/plan.txt               fingerprint, point count, columns (the sweep's identity)
 *   DIR/plan.csv               the manifest: point index and the varied values
 *   DIR/points/pNNNNNNNN.csv   one file per finished point: "# bpsim-sweep FP point=I
 *                              status=ok|failed" and the result row
 *   DIR/sweep.csv              every row in point order, assembled when all are stored
 *
 * Every file is written under a temporary name unique to host and process and renamed
 * into place, so a killed writer leaves either the whole file or none; a point file is
 * accepted only when both lines are complete and the fingerprint matches, so even a file
 * damaged by a machine crash is recomputed rather than trusted.  One file per point means
 * concurrent writers (workers, shards, GNU parallel jobs, MPI) never share a file and a
 * point can never be stored twice. */
#include "bpsim/sweep.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "bpsim/table.h"

static void tmp_name(char *buf, size_t len, const char *dir, const char *name)
{
    char host[64] = "host";
    gethostname(host, sizeof host);
    host[sizeof host - 1] = 0;
    for (char *s = host; *s; ++s)
        if (*s == '/' || *s == '.') *s = '_';
    snprintf(buf, len, "%s/.%s.%s.%ld.tmp", dir, name, host, (long)getpid());
}

/* Write text to dir/name atomically (optionally fsync'ed).  Returns 0 or 4. */
static int write_atomic(const char *dir, const char *name, const char *const *parts,
                        int n_parts, int do_fsync, char *err, size_t errlen)
{
    char tmp[1400], final[1400];
    tmp_name(tmp, sizeof tmp, dir, name);
    snprintf(final, sizeof final, "%s/%s", dir, name);
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) {
        snprintf(err, errlen, "cannot write %s: %s (is the output directory writable?)", tmp,
                 strerror(errno));
        return 4;
    }
    int bad = 0;
    for (int k = 0; k < n_parts && !bad; ++k) {
        size_t n = strlen(parts[k]), o = 0;
        while (o < n) {
            ssize_t w = write(fd, parts[k] + o, n - o);
            if (w < 0 && errno == EINTR) continue;
            if (w <= 0) { bad = 1; break; }
            o += (size_t)w;
        }
    }
    if (!bad && do_fsync && fsync(fd)) bad = 1;
    int e = errno;
    if (close(fd)) bad = 1;
    if (bad) {
        snprintf(err, errlen, "error writing %s: %s (disk full?)", tmp, strerror(e));
        unlink(tmp);
        return 4;
    }
    if (rename(tmp, final)) {
        snprintf(err, errlen, "cannot rename %s to %s: %s", tmp, final, strerror(errno));
        unlink(tmp);
        return 4;
    }
    return 0;
}

/* Read a whole small file; returns its length or -1. */
static long read_small(const char *path, char *buf, size_t len)
{
    int fd = open(path, O_RDONLY);
    if (fd < 0) return -1;
    size_t o = 0;
    for (;;) {
        if (o + 1 >= len) { close(fd); return -1; }
        ssize_t r = read(fd, buf + o, len - 1 - o);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) { close(fd); return -1; }
        if (r == 0) break;
        o += (size_t)r;
    }
    close(fd);
    buf[o] = 0;
    return (long)o;
}

int bp_sweep_store_id(const char *dir, bp_sweep_id *id, char *err, size_t errlen)
{
    memset(id, 0, sizeof *id);
    id->n_points = -1;
    char path[1200];
    snprintf(path, sizeof path, "%s/plan.txt", dir);
    FILE *fp = fopen(path, "r");
    if (!fp) {
        snprintf(err, errlen, "%s: no sweep plan here (%s); run `bpsim sweep ... -o %s` or "
                 "`--plan` first", dir, strerror(errno), dir);
        return 2;
    }
    char line[BP_SWEEP_LINE_MAX + 64];
    while (fgets(line, sizeof line, fp)) {
        line[strcspn(line, "\n")] = 0;
        if (!strncmp(line, "fingerprint = ", 14))
            snprintf(id->fingerprint, sizeof id->fingerprint, "%.16s", line + 14);
        else if (!strncmp(line, "points = ", 9))
            id->n_points = strtol(line + 9, NULL, 10);
        else if (!strncmp(line, "columns = ", 10))
            snprintf(id->columns, sizeof id->columns, "%.8000s", line + 10);
    }
    fclose(fp);
    if (strlen(id->fingerprint) != 16 || id->n_points < 1 || !id->columns[0]) {
        snprintf(err, errlen, "%s is not a complete bpsim sweep plan (remove it, or the whole "
                 "directory, and run the sweep again)", path);
        return 2;
    }
    return 0;
}

int bp_sweep_store_open(const char *dir, const bp_sweep_plan *p, char *err, size_t errlen)
{
    char points[1200];
    snprintf(points, sizeof points, "%s/points", dir);
    if (bp_mkdir_p(points, err, errlen))
        return 4;
    char path[1200];
    snprintf(path, sizeof path, "%s/plan.txt", dir);
    if (!access(path, F_OK)) {
        bp_sweep_id id;
        if (bp_sweep_store_id(dir, &id, err, errlen))
            return 2;
        if (strcmp(id.fingerprint, p->fingerprint)) {
            snprintf(err, errlen, "%s holds another sweep (fingerprint %s; this one is %s: the "
                     "case file, --set, --vary or --modes-only differ): use another -o DIR, "
                     "or remove %s to start this sweep there", dir, id.fingerprint,
                     p->fingerprint, dir);
            return 2;
        }
        return 0;
    }
    /* plan.txt */
    size_t cap = 4096 + (size_t)BP_SWEEP_LINE_MAX;
    for (int k = 0; k < p->n_set; ++k) cap += strlen(p->set[k]) + 16;
    for (int a = 0; a < p->n_axes; ++a) cap += strlen(p->axes[a].spec) + 160;
    char *txt = malloc(cap), cols[BP_SWEEP_LINE_MAX];
    if (!txt || bp_sweep_header(p, 1, cols, sizeof cols)) {
        free(txt);
        snprintf(err, errlen, "out of memory");
        return 4;
    }
    size_t o = (size_t)snprintf(txt, cap, "# bpsim sweep plan (the fingerprint identifies the "
                                "sweep for --resume, --shard and merge; do not edit)\n"
                                "fingerprint = %s\npoints = %ld\ncase = %s\nmode = %s\n",
                                p->fingerprint, p->n_points, p->case_path,
                                p->modes_only ? "modes" : "run");
    for (int k = 0; k < p->n_set; ++k)
        o += (size_t)snprintf(txt + o, cap - o, "set = %s\n", p->set[k]);
    for (int a = 0; a < p->n_axes; ++a)
        o += (size_t)snprintf(txt + o, cap - o, "vary = %s=%s (%d values)\n", p->axes[a].key,
                              p->axes[a].spec, p->axes[a].n);
    snprintf(txt + o, cap - o, "columns = %s\n", cols);
    /* plan.csv: the manifest */
    size_t mcap = 256, mo = 0;
    char *man = malloc(mcap);
    int bad = !man || bp_sweep_header(p, 0, man, mcap);
    if (!bad) {
        mo = strlen(man);
        man[mo++] = '\n';
    }
    for (long i = 0; i < p->n_points && !bad; ++i) {
        char row[BP_SWEEP_LINE_MAX];
        int idx[BP_SWEEP_MAX_AXES];
        bp_sweep_point_index(p, i, idx);
        size_t r = (size_t)snprintf(row, sizeof row, "%ld", i);
        for (int a = 0; a < p->n_axes && r < sizeof row; ++a)
            r += (size_t)snprintf(row + r, sizeof row - r, ",%s", p->axes[a].values[idx[a]]);
        if (r + 2 >= sizeof row) { bad = 1; break; }
        row[r++] = '\n';
        row[r] = 0;
        if (mo + r + 1 > mcap) {
            while (mo + r + 1 > mcap) mcap *= 2;
            char *nm = realloc(man, mcap);
            if (!nm) { bad = 1; break; }
            man = nm;
        }
        memcpy(man + mo, row, r + 1);
        mo += r;
    }
    if (bad) {
        free(txt);
        free(man);
        snprintf(err, errlen, "out of memory writing the plan");
        return 4;
    }
    man[mo] = 0;
    const char *pm[1] = {man}, *pt[1] = {txt};
    int rc = write_atomic(dir, "plan.csv", pm, 1, 0, err, errlen);
    if (!rc) rc = write_atomic(dir, "plan.txt", pt, 1, 0, err, errlen);
    free(txt);
    free(man);
    return rc;
}

static void point_path(char *buf, size_t len, const char *dir, long i)
{
    snprintf(buf, len, "%s/points/p%08ld.csv", dir, i);
}

int bp_sweep_store_put(const char *dir, const char *fingerprint, long i, int ok,
                       const char *line, int do_fsync, char *err, size_t errlen)
{
    char head[128], pdir[1200], name[32];
    snprintf(head, sizeof head, "# bpsim-sweep %s point=%ld status=%s\n", fingerprint, i,
             ok ? "ok" : "failed");
    snprintf(pdir, sizeof pdir, "%s/points", dir);
    snprintf(name, sizeof name, "p%08ld.csv", i);
    const char *parts[3] = {head, line, "\n"};
    return write_atomic(pdir, name, parts, 3, do_fsync, err, errlen);
}

int bp_sweep_store_get(const char *dir, const char *fingerprint, long i, int *ok,
                       char *line, size_t len)
{
    char path[1200];
    point_path(path, sizeof path, dir, i);
    char buf[BP_SWEEP_LINE_MAX + 256];
    long n = read_small(path, buf, sizeof buf);
    if (n < 0)
        return errno == ENOENT ? 0 : -1;
    char want[128];
    int hl = snprintf(want, sizeof want, "# bpsim-sweep %s point=%ld status=", fingerprint, i);
    if (n < hl || strncmp(buf, want, (size_t)hl))
        return -1;
    const char *s = buf + hl;
    if (!strncmp(s, "ok\n", 3)) { *ok = 1; s += 3; }
    else if (!strncmp(s, "failed\n", 7)) { *ok = 0; s += 7; }
    else return -1;
    const char *nl = strchr(s, '\n');
    if (!nl || nl[1] || (size_t)(nl - s) + 1 > len)
        return -1;
    char lead[32];
    int ll = snprintf(lead, sizeof lead, "%ld,", i);
    if (strncmp(s, lead, (size_t)ll))
        return -1;
    memcpy(line, s, (size_t)(nl - s));
    line[nl - s] = 0;
    return 1;
}

/* A writer's temporary: ".NAME.HOST.PID.tmp" (the sweep store) or ".NAME.tmp.PID"
 * (bp_outset, which writes the per-point histories). */
static int is_temporary(const char *name)
{
    size_t l = strlen(name);
    if (name[0] != '.' || l < 5)
        return 0;
    if (!strcmp(name + l - 4, ".tmp"))
        return 1;
    const char *t = strstr(name, ".tmp.");
    if (!t || !t[5])
        return 0;
    for (t += 5; *t; ++t)
        if (*t < '0' || *t > '9')
            return 0;
    return 1;
}

/* Remove dir's temporaries older than a minute: every file is written in well under a
 * second, so older ones are orphans of killed writers (age, not a dead PID, decides: the
 * writer may be a live process on another host of a shared file system). */
static void clean_dir(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d) return;
    time_t now = time(NULL);
    struct dirent *e;
    while ((e = readdir(d))) {
        if (!is_temporary(e->d_name))
            continue;
        char path[1500];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat st;
        if (!stat(path, &st) && S_ISREG(st.st_mode) && now - st.st_mtime > 60)
            unlink(path);
    }
    closedir(d);
}

void bp_sweep_store_clean(const char *dir)
{
    char pdir[1200];
    snprintf(pdir, sizeof pdir, "%s/points", dir);
    clean_dir(pdir);
    clean_dir(dir);
    /* per-point histories: DIR/histories/pNNNNNNNN/ */
    snprintf(pdir, sizeof pdir, "%s/histories", dir);
    DIR *d = opendir(pdir);
    if (!d)
        return;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (e->d_name[0] != 'p')
            continue;
        char sub[1500];
        snprintf(sub, sizeof sub, "%s/%s", pdir, e->d_name);
        clean_dir(sub);
    }
    closedir(d);
}

static int same_dir(const char *a, const char *b)
{
    char ra[PATH_MAX], rb[PATH_MAX];
    if (!realpath(a, ra) || !realpath(b, rb)) return !strcmp(a, b);
    return !strcmp(ra, rb);
}

static int copy_file(const char *from_dir, const char *to_dir, const char *name, char *err,
                     size_t errlen)
{
    char path[1400];
    snprintf(path, sizeof path, "%s/%s", from_dir, name);
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        snprintf(err, errlen, "cannot read %s: %s", path, strerror(errno));
        return 4;
    }
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    size_t r;
    while (buf && (r = fread(buf + n, 1, cap - n - 1, fp)) > 0) {
        n += r;
        if (n + 1 == cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) { free(buf); buf = NULL; }
            buf = nb;
        }
    }
    fclose(fp);
    if (!buf) { snprintf(err, errlen, "out of memory copying %s", path); return 4; }
    buf[n] = 0;
    const char *parts[1] = {buf};
    int rc = write_atomic(to_dir, name, parts, 1, 0, err, errlen);
    free(buf);
    return rc;
}

int bp_sweep_assemble(int n_dirs, const char *const *dirs, const char *out_dir, int partial,
                      long *n_ok, long *n_failed, long *n_missing, char *err, size_t errlen)
{
    *n_ok = *n_failed = *n_missing = 0;
    bp_sweep_id id, other;
    if (n_dirs < 1) {
        snprintf(err, errlen, "no sweep directory given");
        return 2;
    }
    if (bp_sweep_store_id(dirs[0], &id, err, errlen))
        return 2;
    for (int d = 1; d < n_dirs; ++d) {
        if (bp_sweep_store_id(dirs[d], &other, err, errlen))
            return 2;
        if (strcmp(other.fingerprint, id.fingerprint)) {
            snprintf(err, errlen, "%s (fingerprint %s) and %s (fingerprint %s) hold different "
                     "sweeps: merge only the shards of one sweep", dirs[0], id.fingerprint,
                     dirs[d], other.fingerprint);
            return 2;
        }
    }
    char points[1200];
    snprintf(points, sizeof points, "%s/points", out_dir);
    if (bp_mkdir_p(points, err, errlen))
        return 4;
    int out_is_src = -1;
    for (int d = 0; d < n_dirs; ++d)
        if (same_dir(dirs[d], out_dir)) out_is_src = d;
    if (out_is_src < 0) {
        char path[1200];
        snprintf(path, sizeof path, "%s/plan.txt", out_dir);
        if (!access(path, F_OK)) {
            if (bp_sweep_store_id(out_dir, &other, err, errlen))
                return 2;
            if (strcmp(other.fingerprint, id.fingerprint)) {
                snprintf(err, errlen, "%s already holds another sweep (fingerprint %s, the "
                         "shards have %s): choose another -o", out_dir, other.fingerprint,
                         id.fingerprint);
                return 2;
            }
        } else if (copy_file(dirs[0], out_dir, "plan.csv", err, errlen) ||
                   copy_file(dirs[0], out_dir, "plan.txt", err, errlen)) {
            return 4;
        }
    }
    char tmp[1400], final[1400];
    tmp_name(tmp, sizeof tmp, out_dir, "sweep.csv");
    snprintf(final, sizeof final, "%s/sweep.csv", out_dir);
    FILE *fp = fopen(tmp, "w");
    if (!fp) {
        snprintf(err, errlen, "cannot write %s: %s", tmp, strerror(errno));
        return 4;
    }
    int bad = fprintf(fp, "%s\n", id.columns) < 0;
    char missing[256] = "";
    size_t mo = 0;
    char line[BP_SWEEP_LINE_MAX];
    for (long i = 0; i < id.n_points && !bad; ++i) {
        int found = -1, ok = 0;
        for (int d = 0; d < n_dirs; ++d) {
            int dok;
            /* line keeps the row of the last directory that had the point: dirs[found] */
            if (bp_sweep_store_get(dirs[d], id.fingerprint, i, &dok, line, sizeof line) == 1) {
                found = d;
                ok = dok;
                if (ok) break;  /* a retried ok row wins over a failed one elsewhere */
            }
        }
        if (found < 0) {
            if (++*n_missing <= 8 && mo < sizeof missing)
                mo += (size_t)snprintf(missing + mo, sizeof missing - mo, "%s%ld",
                                       mo ? ", " : "", i);
            continue;
        }
        if (found != out_is_src &&
            bp_sweep_store_put(out_dir, id.fingerprint, i, ok, line, 0, err, errlen)) {
            bad = 2;
            break;
        }
        ok ? ++*n_ok : ++*n_failed;
        bad |= fprintf(fp, "%s\n", line) < 0;
    }
    if (bad != 2) {
        bad |= fflush(fp) != 0 || ferror(fp);
        bad |= fsync(fileno(fp)) != 0;
    }
    if (fclose(fp)) bad = 1;
    if (bad) {
        unlink(tmp);
        if (bad != 2)
            snprintf(err, errlen, "error writing %s: %s (disk full?)", tmp, strerror(errno));
        return 4;
    }
    if (*n_missing && !partial) {
        unlink(tmp);
        snprintf(err, errlen, "%ld of %ld points are not stored yet (%s%s): run the missing "
                 "shards (or the sweep with --resume), or merge with --partial", *n_missing,
                 id.n_points, missing, *n_missing > 8 ? ", ..." : "");
        return 2;
    }
    if (rename(tmp, final)) {
        snprintf(err, errlen, "cannot rename %s to %s: %s", tmp, final, strerror(errno));
        unlink(tmp);
        return 4;
    }
    return 0;
}
