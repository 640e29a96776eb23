/* sweep_store.c - the on-disk state of a sweep (sweep.h, docs/batch.md):
 *
 *   DIR/plan.txt               fingerprint, point count, columns (the sweep's identity)
 *   DIR/plan.csv               the manifest: point index and the varied values
 *   DIR/points/pNNNNNNNN.csv   one file per finished point: "# bpsim-sweep FP point=I
 *                              status=ok|failed" and the result row
 *   DIR/sweep.csv              every row in point order, assembled when all are stored
 *
 * Every file is written under a new temporary (O_EXCL|O_NOFOLLOW, a random name with
 * host and process, safefs.h) and renamed into place within its directory, so a killed
 * writer leaves either the whole file or none; a point file is accepted only when both
 * lines are complete, the fingerprint matches and its row passes bp_sweep_row_check
 * (field count, the plan's varied values, the status), so even a file damaged by a
 * machine crash or an edit is recomputed rather than trusted.  DIR/.bpsim-sweep.lock
 * (flock) keeps two sweeps from sharing DIR: a whole sweep holds it exclusively, shards,
 * single points and --plan share it.  One file per point means
 * concurrent writers (workers, shards, GNU parallel jobs, MPI) never share a file and a
 * point can never be stored twice. */
#include "batch/sweep.h"
#include "io/status.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <sys/file.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "io/safefs.h"

/* Write text to dir/sub/name atomically (optionally fsync'ed); sub is NULL or a
 * directory bpsim owns.  Returns 0 or 4. */
static int write_atomic(const char *dir, const char *sub, const char *name,
                        const char *const *parts, int n_parts, int do_fsync, char *err,
                        size_t errlen)
{
    int fd = bp_fs_open_dir(dir, sub, 0, err, errlen);
    if (fd < 0)
        return BP_ERR_IO;
    const char *label = dir;
    char *lab = NULL;
    if (sub && (lab = malloc(strlen(dir) + strlen(sub) + 2))) {
        sprintf(lab, "%s/%s", dir, sub);
        label = lab;
    }
    int rc = bp_fs_write_atomic(fd, label, name, parts, n_parts, do_fsync, err, errlen) ? 4 : 0;
    free(lab);
    close(fd);
    return rc;
}

/* fopen of dir/name for reading, not through a link at name.  NULL with errno set. */
static FILE *open_read(const char *dir, const char *name)
{
    int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) return NULL;
    int fd = openat(dfd, name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    int e = errno;
    close(dfd);
    FILE *fp = fd >= 0 ? fdopen(fd, "r") : NULL;
    if (fd >= 0 && !fp) { e = errno; close(fd); }
    errno = e;
    return fp;
}

int bp_sweep_store_lock_fd(const char *dir, int shared, int create, int *lock_fd, char *err,
                           size_t errlen)
{
    *lock_fd = -1;
    if (!create) {   /* nothing to lock where no sweep has been */
        struct stat st;
        if (stat(dir, &st) && errno == ENOENT)
            return 0;
    }
    int dfd = bp_fs_open_dir(dir, NULL, create, err, errlen);
    if (dfd < 0)
        return BP_ERR_IO;
    int fd = openat(dfd, ".bpsim-sweep.lock", O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    int e = errno;
    close(dfd);
    if (fd < 0) {
        snprintf(err, errlen, "cannot open %s/.bpsim-sweep.lock: %s", dir, strerror(e));
        return BP_ERR_IO;
    }
    if (flock(fd, (shared ? LOCK_SH : LOCK_EX) | LOCK_NB)) {
        e = errno;
        char pid[32] = "";
        /* the holder writes its pid right after taking the lock: wait a little for it */
        for (int k = 0; k < 50 && !pid[0]; ++k) {
            ssize_t r = pread(fd, pid, sizeof pid - 1, 0);
            pid[r > 0 ? r : 0] = 0;
            pid[strcspn(pid, "\n")] = 0;
            if (!pid[0]) usleep(10000);
        }
        close(fd);
        if (e == EWOULDBLOCK)
            snprintf(err, errlen, "another bpsim sweep (pid %s) is using %s: wait for it to "
                     "finish, or use another -o DIR", pid[0] ? pid : "unknown", dir);
        else
            snprintf(err, errlen, "cannot lock %s/.bpsim-sweep.lock: %s", dir, strerror(e));
        return e == EWOULDBLOCK ? 2 : 4;
    }
    char pid[32];
    int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
    if (!shared && ftruncate(fd, 0)) { /* the pid below still names the holder */ }
    if (pwrite(fd, pid, (size_t)n, 0) != n) { /* the lock holds without the pid */ }
    *lock_fd = fd;
    return 0;
}

int bp_sweep_store_lock(const char *dir, int shared, char *err, size_t errlen)
{
    int fd;
    /* fd stays open: the lock lasts as long as the process (and its workers) */
    return bp_sweep_store_lock_fd(dir, shared, 1, &fd, err, errlen);
}

int bp_sweep_plan_row(const bp_sweep_plan *p, long i, char *row, size_t len)
{
    int idx[BP_SWEEP_MAX_AXES];
    bp_sweep_point_index(p, i, idx);
    size_t r = (size_t)snprintf(row, len, "%ld", i);
    for (int a = 0; a < p->n_axes && r < len; ++a)
        r += (size_t)snprintf(row + r, len - r, ",%s", p->axes[a].values[idx[a]]);
    return r < len ? 0 : -1;
}

int bp_sweep_store_id(const char *dir, bp_sweep_id *id, char *err, size_t errlen)
{
    memset(id, 0, sizeof *id);
    id->n_points = -1;
    FILE *fp = open_read(dir, "plan.txt");
    if (!fp) {
        snprintf(err, errlen, "%s: no sweep plan here (%s); run `bpsim sweep ... -o %s` or "
                 "`--plan` first", dir, strerror(errno), dir);
        return BP_ERR_INPUT;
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
        snprintf(err, errlen, "%s/plan.txt is not a complete bpsim sweep plan (remove it, or "
                 "the whole directory, and run the sweep again)", dir);
        return BP_ERR_INPUT;
    }
    return 0;
}

/* When DIR/plan.txt lists one of p's record files (base.record_file as given) with
 * other bytes than it has now, say so in err, naming the file, and return 1; else 0. */
static int changed_record(const char *dir, const bp_sweep_plan *p, char *err, size_t errlen)
{
    FILE *fp = open_read(dir, "plan.txt");
    if (!fp)
        return 0;
    char line[BP_SWEEP_LINE_MAX + 64], was[17];
    int found = 0, off = 0;
    while (!found && fgets(line, sizeof line, fp)) {
        line[strcspn(line, "\n")] = 0;
        off = 0;
        if (sscanf(line, "record = %16s %n", was, &off) != 1 || !off)
            continue;
        for (int r = 0; r < p->n_records && !found; ++r) {
            const bp_sweep_record *rec = &p->records[r];
            if (strcmp(line + off, rec->value) || !strcmp(was, rec->hash))
                continue;
            snprintf(err, errlen, "the record file %s (base.record_file = %s) has changed "
                     "since the points in %s were computed (its bytes hash %s, they had %s): "
                     "restore it to resume, or use another -o DIR, or remove %s to start "
                     "this sweep there", rec->path, rec->value, dir, rec->hash, was, dir);
            found = 1;
        }
    }
    fclose(fp);
    return found;
}

/* DIR holds a plan (plan.txt): check that it is p's.  Returns 0, or 2 with err naming a
 * changed record file or, otherwise, the two fingerprints. */
static int check_same_sweep(const char *dir, const bp_sweep_plan *p, char *err, size_t errlen)
{
    bp_sweep_id id;
    if (bp_sweep_store_id(dir, &id, err, errlen))
        return BP_ERR_INPUT;
    if (strcmp(id.fingerprint, p->fingerprint)) {
        if (!changed_record(dir, p, err, errlen))
            snprintf(err, errlen, "%s holds another sweep (fingerprint %s; this one is %s: "
                     "the case file, --set, --vary, --modes-only or a record file "
                     "differ): use another -o DIR, or remove %s to start this sweep "
                     "there", dir, id.fingerprint, p->fingerprint, dir);
        return BP_ERR_INPUT;
    }
    return 0;
}

/* The text of plan.txt (malloc'ed, the caller frees it): fingerprint, points, case, mode,
 * the overrides, the axes, the records with their hashes and the columns.  NULL when out
 * of memory. */
static char *plan_text(const bp_sweep_plan *p)
{
    size_t cap = 4096 + (size_t)BP_SWEEP_LINE_MAX;
    for (int k = 0; k < p->n_set; ++k) cap += strlen(p->set[k]) + 16;
    for (int a = 0; a < p->n_axes; ++a) cap += strlen(p->axes[a].spec) + 160;
    for (int r = 0; r < p->n_records; ++r) cap += strlen(p->records[r].value) + 32;
    char *txt = malloc(cap), cols[BP_SWEEP_LINE_MAX];
    if (!txt || bp_sweep_header(p, 1, cols, sizeof cols)) {
        free(txt);
        return NULL;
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
    for (int r = 0; r < p->n_records && o < cap; ++r)
        o += (size_t)snprintf(txt + o, cap - o, "record = %s %s\n", p->records[r].hash,
                              p->records[r].value);
    if (o < cap)
        snprintf(txt + o, cap - o, "columns = %s\n", cols);
    return txt;
}

/* The text of plan.csv (malloc'ed, the caller frees it): the header point,<varied keys>
 * and one row per point.  NULL when out of memory. */
static char *plan_manifest(const bp_sweep_plan *p)
{
    size_t mcap = 256, mo = 0;
    char *man = malloc(mcap);
    int bad = !man || bp_sweep_header(p, 0, man, mcap);
    if (!bad) {
        mo = strlen(man);
        man[mo++] = '\n';
    }
    for (long i = 0; i < p->n_points && !bad; ++i) {
        char row[BP_SWEEP_LINE_MAX];
        if (bp_sweep_plan_row(p, i, row, sizeof row - 2)) { bad = 1; break; }
        size_t r = strlen(row);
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
        free(man);
        return NULL;
    }
    man[mo] = 0;
    return man;
}

int bp_sweep_store_open(const char *dir, const bp_sweep_plan *p, char *err, size_t errlen)
{
    int pfd = bp_fs_open_dir(dir, "points", 1, err, errlen);
    if (pfd < 0)
        return BP_ERR_IO;
    close(pfd);
    FILE *have = open_read(dir, "plan.txt");
    if (have || errno != ENOENT) {
        if (have) fclose(have);
        return check_same_sweep(dir, p, err, errlen);
    }
    char *txt = plan_text(p);
    if (!txt) {
        snprintf(err, errlen, "out of memory");
        return BP_ERR_IO;
    }
    char *man = plan_manifest(p);
    if (!man) {
        free(txt);
        snprintf(err, errlen, "out of memory writing the plan");
        return BP_ERR_IO;
    }
    const char *pm[1] = {man}, *pt[1] = {txt};
    int rc = write_atomic(dir, NULL, "plan.csv", pm, 1, 0, err, errlen);
    if (!rc) rc = write_atomic(dir, NULL, "plan.txt", pt, 1, 0, err, errlen);
    free(txt);
    free(man);
    return rc;
}

int bp_sweep_store_put(const char *dir, const char *fingerprint, long i, int ok,
                       const char *line, int do_fsync, char *err, size_t errlen)
{
    char head[128], name[32];
    snprintf(head, sizeof head, "# bpsim-sweep %s point=%ld status=%s\n", fingerprint, i,
             ok ? "ok" : "failed");
    snprintf(name, sizeof name, "p%08ld.csv", i);
    const char *parts[3] = {head, line, "\n"};
    return write_atomic(dir, "points", name, parts, 3, do_fsync, err, errlen);
}

/* The end of the CSV field that starts at s (a quoted field may hold commas and ""). */
static const char *field_end(const char *s)
{
    if (*s != '"')
        return s + strcspn(s, ",");
    for (++s; *s; ++s)
        if (*s == '"') {
            if (s[1] != '"') return s + 1;
            ++s;
        }
    return s;
}

int bp_sweep_row_check(const char *line, int ncols, const char *plan_row, int ok, char *why,
                       size_t len)
{
    int n = 1;
    for (const char *e = field_end(line); *e == ','; e = field_end(e + 1)) ++n;
    if (n != ncols) {
        snprintf(why, len, "has %d fields where the sweep has %d", n, ncols);
        return -1;
    }
    int n_plan = 0;
    for (const char *q = plan_row; q; q = strchr(q, ',')) { ++n_plan; ++q; }
    const char *s = line, *pr = plan_row;
    for (int k = 1; k <= ncols; ++k) {
        const char *e = field_end(s);
        int fl = (int)(e - s), show = fl > 60 ? 60 : fl;
        if (k <= n_plan) {              /* point index and varied values: as in plan.csv */
            int pl = (int)strcspn(pr, ",");
            if (fl != pl || strncmp(s, pr, (size_t)pl)) {
                snprintf(why, len, "has '%.*s' in field %d where plan.csv has '%.*s'", show, s,
                         k, pl > 60 ? 60 : pl, pr);
                return -1;
            }
            pr += pl + (pr[pl] == ',');
        } else if (k == ncols - 1) {    /* the status, quoted */
            int is_ok = fl == 4 && !strncmp(s, "\"ok\"", 4);
            if (fl < 3 || s[0] != '"' || s[fl - 1] != '"' || is_ok != ok) {
                snprintf(why, len, "has the status %.*s but its header says %s", show, s,
                         ok ? "ok" : "failed");
                return -1;
            }
        } else {                        /* a number (nan allowed) */
            char num[64], *end;
            snprintf(num, sizeof num, "%.*s", fl < 63 ? fl : 63, s);
            strtod(num, &end);
            if (!fl || fl > 63 || *end) {
                snprintf(why, len, "has '%.*s' in field %d, not a number", show, s, k);
                return -1;
            }
        }
        s = *e ? e + 1 : e;
    }
    return 0;
}

int bp_sweep_store_points(const char *dir)
{
    int dfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd < 0) return -1;
    int fd = openat(dfd, "points", O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    int e = errno;
    close(dfd);
    errno = e;
    return fd;
}

int bp_sweep_store_get_at(int pfd, const char *fingerprint, long i, int *ok, char *line,
                          size_t len, char *why, size_t whylen)
{
    char name[32], w[8];
    if (!why) { why = w; whylen = sizeof w; }
    snprintf(name, sizeof name, "p%08ld.csv", i);
    char buf[BP_SWEEP_LINE_MAX + 256];
    long n = pfd >= 0 ? bp_fs_read_small(pfd, name, buf, sizeof buf) : (errno = ENOENT, -1);
    if (n < 0) {
        snprintf(why, whylen, "cannot be read (%s)", strerror(errno));
        return errno == ENOENT ? 0 : -1;
    }
    char want[128];
    int hl = snprintf(want, sizeof want, "# bpsim-sweep %s point=%ld status=", fingerprint, i);
    const char *s = buf + hl, *nl = NULL;
    if (n < hl || strncmp(buf, want, (size_t)hl)) {
        snprintf(why, whylen, "has no header of this sweep (fingerprint %s, point %ld)",
                 fingerprint, i);
        return -1;
    }
    if (!strncmp(s, "ok\n", 3)) { *ok = 1; s += 3; }
    else if (!strncmp(s, "failed\n", 7)) { *ok = 0; s += 7; }
    else { snprintf(why, whylen, "has a header without a status"); return -1; }
    nl = strchr(s, '\n');
    if (!nl || nl[1] || (size_t)(nl - s) + 1 > len) {
        snprintf(why, whylen, "is truncated or has extra lines");
        return -1;
    }
    memcpy(line, s, (size_t)(nl - s));
    line[nl - s] = 0;
    return 1;
}

int bp_sweep_store_get(const char *dir, const char *fingerprint, long i, int *ok,
                       char *line, size_t len)
{
    int pfd = bp_sweep_store_points(dir);
    int rc = bp_sweep_store_get_at(pfd, fingerprint, i, ok, line, len, NULL, 0);
    if (pfd >= 0) close(pfd);
    return rc;
}

/* The names bpsim writes in each directory of a sweep: only their temporaries are
 * orphans it may remove (bp_fs_is_temp_name matches the whole temporary name). */
static int owned_top(const char *b, size_t n)
{
    return (n == 8 && (!strncmp(b, "plan.csv", 8) || !strncmp(b, "plan.txt", 8))) ||
           (n == 9 && !strncmp(b, "sweep.csv", 9));
}

static int is_point_name(const char *b, size_t n, const char *ext)
{
    size_t le = strlen(ext);
    if (n < 9 + le || b[0] != 'p' || strncmp(b + n - le, ext, le)) return 0;
    for (size_t k = 1; k < n - le; ++k)
        if (b[k] < '0' || b[k] > '9') return 0;
    return 1;
}

static int owned_points(const char *b, size_t n) { return is_point_name(b, n, ".csv"); }

static int owned_history(const char *b, size_t n)
{
    return (n == 11 && !strncmp(b, "history.csv", 11)) ||
           (n == 13 && !strncmp(b, "snapshots.csv", 13)) ||
           (n == 12 && !strncmp(b, "summary.json", 12));
}

/* Remove the temporaries of bpsim's own names in the directory fd (consumed) older than
 * a minute: every file is written in well under a second, so older ones are orphans of
 * killed writers (age, not a dead PID, decides: the writer may be a live process on
 * another host of a shared file system). */
static void clean_dir(int fd, int (*owned)(const char *, size_t))
{
    DIR *d = fd >= 0 ? fdopendir(fd) : NULL;
    if (!d) {
        if (fd >= 0) close(fd);
        return;
    }
    time_t now = time(NULL);
    struct dirent *e;
    while ((e = readdir(d))) {
        if (!bp_fs_is_temp_name(e->d_name, owned))
            continue;
        struct stat st;
        if (!fstatat(dirfd(d), e->d_name, &st, AT_SYMLINK_NOFOLLOW) && S_ISREG(st.st_mode) &&
            now - st.st_mtime > 60)
            unlinkat(dirfd(d), e->d_name, 0);
    }
    closedir(d);
}

void bp_sweep_store_clean(const char *dir)
{
    char err[256];
    clean_dir(bp_fs_open_dir(dir, "points", 0, err, sizeof err), owned_points);
    clean_dir(bp_fs_open_dir(dir, NULL, 0, err, sizeof err), owned_top);
    /* per-point histories: DIR/histories/pNNNNNNNN/ */
    int hfd = bp_fs_open_dir(dir, "histories", 0, err, sizeof err);
    DIR *d = hfd >= 0 ? fdopendir(hfd) : NULL;
    if (!d) {
        if (hfd >= 0) close(hfd);
        return;
    }
    struct dirent *e;
    while ((e = readdir(d)))
        if (is_point_name(e->d_name, strlen(e->d_name), ""))
            clean_dir(openat(dirfd(d), e->d_name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW |
                             O_CLOEXEC), owned_history);
    closedir(d);
}

static int same_dir(const char *a, const char *b)
{
    struct stat sa, sb;
    if (stat(a, &sa) || stat(b, &sb)) return !strcmp(a, b);
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

static int copy_file(const char *from_dir, const char *to_dir, const char *name, char *err,
                     size_t errlen)
{
    FILE *fp = open_read(from_dir, name);
    if (!fp) {
        snprintf(err, errlen, "cannot read %s/%s: %s", from_dir, name, strerror(errno));
        return BP_ERR_IO;
    }
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    size_t r;
    while (buf && (r = fread(buf + n, 1, cap - n - 1, fp)) > 0) {
        n += r;
        if (n + 1 == cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) free(buf);
            buf = nb;
        }
    }
    fclose(fp);
    if (!buf) { snprintf(err, errlen, "out of memory copying %s/%s", from_dir, name); return BP_ERR_IO; }
    buf[n] = 0;
    const char *parts[1] = {buf};
    int rc = write_atomic(to_dir, NULL, name, parts, 1, 0, err, errlen);
    free(buf);
    return rc;
}

/* Check the output directory of a merge: the sweep's plan, or none yet (then copy it). */
static int prepare_out(int n_dirs, const char *const *dirs, const char *out_dir,
                       const bp_sweep_id *id, int *out_is_src, char *err, size_t errlen)
{
    int pfd = bp_fs_open_dir(out_dir, "points", 1, err, errlen);
    if (pfd < 0)
        return BP_ERR_IO;
    close(pfd);
    *out_is_src = -1;
    for (int d = 0; d < n_dirs; ++d)
        if (same_dir(dirs[d], out_dir)) *out_is_src = d;
    if (*out_is_src >= 0)
        return 0;
    FILE *have = open_read(out_dir, "plan.txt");
    if (!have && errno == ENOENT)
        return copy_file(dirs[0], out_dir, "plan.csv", err, errlen) ||
               copy_file(dirs[0], out_dir, "plan.txt", err, errlen) ? 4 : 0;
    if (have) fclose(have);
    bp_sweep_id other;
    if (bp_sweep_store_id(out_dir, &other, err, errlen))
        return BP_ERR_INPUT;
    if (strcmp(other.fingerprint, id->fingerprint)) {
        snprintf(err, errlen, "%s already holds another sweep (fingerprint %s, the shards have "
                 "%s): choose another -o", out_dir, other.fingerprint, id->fingerprint);
        return BP_ERR_INPUT;
    }
    return 0;
}

/* The next row of plan.csv (point i: "i,v1,..."), without its newline; -1 at the end or
 * when the row is not point i's. */
static int plan_row(FILE *plan, long i, char **row, size_t *cap)
{
    ssize_t n = plan ? getline(row, cap, plan) : -1;
    if (n <= 0) return -1;
    (*row)[strcspn(*row, "\n")] = 0;
    char lead[32];
    int ll = snprintf(lead, sizeof lead, "%ld", i);
    return strncmp(*row, lead, (size_t)ll) || ((*row)[ll] && (*row)[ll] != ',') ? -1 : 0;
}

/* The stored row of point i from the first directory that has a valid ok row (else the
 * last with a valid failed row) into line; cand: scratch.  Returns the directory or -1. */
static int find_row(const bp_sweep_id *id, int ncols, int n_dirs, const char *const *dirs,
                    const int *pfd, long i, const char *prow, char *line, char *cand, int *ok)
{
    int found = -1;
    for (int d = 0; d < n_dirs; ++d) {
        int dok;
        char why[256];
        int g = bp_sweep_store_get_at(pfd[d], id->fingerprint, i, &dok, cand,
                                      BP_SWEEP_LINE_MAX, why, sizeof why);
        if (g == 1 && bp_sweep_row_check(cand, ncols, prow, dok, why, sizeof why))
            g = -1;
        if (g < 0)
            fprintf(stderr, "bpsim: point %ld: %s/points/p%08ld.csv %s: not used (compute it "
                    "again with --resume)\n", i, dirs[d], i, why);
        if (g != 1)
            continue;
        found = d;
        *ok = dok;
        memcpy(line, cand, strlen(cand) + 1);
        if (dok) break;   /* a retried ok row wins over a failed one elsewhere */
    }
    return found;
}

static int assemble_rows(const bp_sweep_id *id, int ncols, int n_dirs, const char *const *dirs,
                         const int *pfd, FILE *plan, const char *out_dir, int ofd,
                         int out_is_src, int partial, char *line, long *n_ok, long *n_failed,
                         long *n_missing, char *err, size_t errlen)
{
    char tmp[BP_FS_NAME_MAX];
    if (bp_fs_check_replaceable(ofd, out_dir, "sweep.csv", err, errlen))
        return BP_ERR_IO;
    int fd = bp_fs_create_temp(ofd, out_dir, "sweep.csv", tmp, err, errlen);
    FILE *fp = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!fp) {
        if (fd >= 0) {
            snprintf(err, errlen, "cannot write %s/%s: %s", out_dir, tmp, strerror(errno));
            close(fd);
            unlinkat(ofd, tmp, 0);
        }
        return BP_ERR_IO;
    }
    int bad = fprintf(fp, "%s\n", id->columns) < 0, e = 0;
    char missing[256] = "", *prow = NULL, lead[32];
    size_t mo = 0, pcap = 0;
    for (long i = 0; i < id->n_points && !bad; ++i) {
        snprintf(lead, sizeof lead, "%ld", i);
        int have_plan = !plan_row(plan, i, &prow, &pcap);
        int ok = 0;
        int found = find_row(id, ncols, n_dirs, dirs, pfd, i, have_plan ? prow : lead, line,
                             line + BP_SWEEP_LINE_MAX, &ok);
        if (found < 0) {
            if (++*n_missing <= 8 && mo < sizeof missing)
                mo += (size_t)snprintf(missing + mo, sizeof missing - mo, "%s%ld",
                                       mo ? ", " : "", i);
            continue;
        }
        if (found != out_is_src &&
            bp_sweep_store_put(out_dir, id->fingerprint, i, ok, line, 0, err, errlen)) {
            bad = 2;
            break;
        }
        ok ? ++*n_ok : ++*n_failed;
        bad |= fprintf(fp, "%s\n", line) < 0;
    }
    free(prow);
    if (bad != 2) {
        errno = 0;
        bad |= fflush(fp) != 0 || ferror(fp);
        bad |= fsync(fileno(fp)) != 0;
        e = errno;
    }
    if (fclose(fp) && !e) { bad |= 1; e = errno; }
    if (bad) {
        unlinkat(ofd, tmp, 0);
        if (bad != 2)
            snprintf(err, errlen, "error writing %s/%s: %s", out_dir, tmp,
                     e ? strerror(e) : "write error");
        return BP_ERR_IO;
    }
    if (*n_missing && !partial) {
        unlinkat(ofd, tmp, 0);
        snprintf(err, errlen, "%ld of %ld points are not stored yet (%s%s): run the missing "
                 "shards (or the sweep with --resume), or merge with --partial", *n_missing,
                 id->n_points, missing, *n_missing > 8 ? ", ..." : "");
        return BP_ERR_INPUT;
    }
    if (bp_fs_check_replaceable(ofd, out_dir, "sweep.csv", err, errlen) ||
        renameat(ofd, tmp, ofd, "sweep.csv")) {
        if (!err[0] || !strstr(err, "sweep.csv"))
            snprintf(err, errlen, "cannot rename %s/%s to sweep.csv: %s", out_dir, tmp,
                     strerror(errno));
        unlinkat(ofd, tmp, 0);
        return BP_ERR_IO;
    }
    return 0;
}

int bp_sweep_assemble(int n_dirs, const char *const *dirs, const char *out_dir, int partial,
                      long *n_ok, long *n_failed, long *n_missing, char *err, size_t errlen)
{
    *n_ok = *n_failed = *n_missing = 0;
    bp_sweep_id id, other;
    if (n_dirs < 1) {
        snprintf(err, errlen, "no sweep directory given");
        return BP_ERR_INPUT;
    }
    if (bp_sweep_store_id(dirs[0], &id, err, errlen))
        return BP_ERR_INPUT;
    for (int d = 1; d < n_dirs; ++d) {
        if (bp_sweep_store_id(dirs[d], &other, err, errlen))
            return BP_ERR_INPUT;
        if (strcmp(other.fingerprint, id.fingerprint)) {
            snprintf(err, errlen, "%s (fingerprint %s) and %s (fingerprint %s) hold different "
                     "sweeps: merge only the shards of one sweep", dirs[0], id.fingerprint,
                     dirs[d], other.fingerprint);
            return BP_ERR_INPUT;
        }
    }
    int out_is_src;
    int rc = prepare_out(n_dirs, dirs, out_dir, &id, &out_is_src, err, errlen);
    if (rc)
        return rc;
    int ncols = 1;
    for (const char *c = id.columns; (c = strchr(c, ',')); ++c) ++ncols;
    int ofd = bp_fs_open_dir(out_dir, NULL, 0, err, errlen);
    if (ofd < 0)
        return BP_ERR_IO;
    int *pfd = malloc((size_t)n_dirs * sizeof *pfd);
    char *line = malloc(2 * (size_t)BP_SWEEP_LINE_MAX);
    FILE *plan = open_read(dirs[0], "plan.csv");
    if (!pfd || !line) {
        free(pfd);
        free(line);
        if (plan) fclose(plan);
        close(ofd);
        snprintf(err, errlen, "out of memory");
        return BP_ERR_IO;
    }
    for (int d = 0; d < n_dirs; ++d) pfd[d] = bp_sweep_store_points(dirs[d]);
    if (plan) {   /* skip the header */
        char *h = NULL;
        size_t hc = 0;
        if (getline(&h, &hc, plan) <= 0) { fclose(plan); plan = NULL; }
        free(h);
    }
    err[0] = 0;
    rc = assemble_rows(&id, ncols, n_dirs, dirs, pfd, plan, out_dir, ofd, out_is_src, partial,
                       line, n_ok, n_failed, n_missing, err, errlen);
    for (int d = 0; d < n_dirs; ++d) if (pfd[d] >= 0) close(pfd[d]);
    free(pfd);
    free(line);
    if (plan) fclose(plan);
    close(ofd);
    return rc;
}
