/* safefs.c - directories by descriptor, exclusive temporaries, the temporary-name grammar
 * (safefs.h, docs/reliability.md §1). */
#include "io/safefs.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

const char *bp_fs_abbrev(const char *path, char buf[BP_FS_ABBREV])
{
    size_t n = strlen(path);
    if (n < BP_FS_ABBREV - 8)
        return path;
    snprintf(buf, BP_FS_ABBREV, "...%s", path + n - 300);
    return buf;
}

int bp_fs_check_out_path(const char *path, const char *what, char *err, size_t errlen)
{
    const char *s = path;
    while (s && *s && isspace((unsigned char)*s)) ++s;
    if (path && *s)
        return 0;
    snprintf(err, errlen, "%s '%s' is %s: give a directory name", what, path ? path : "",
             path && *path ? "all blanks" : "empty");
    return -1;
}

int bp_fs_mkdir_p(const char *dir, char *err, size_t errlen)
{
    if (bp_fs_check_out_path(dir, "the output directory", err, errlen))
        return -1;
    char *buf = strdup(dir);
    if (!buf) {
        snprintf(err, errlen, "out of memory creating %.200s", dir);
        return -1;
    }
    int rc = 0;
    for (char *p = buf + 1; ; ++p) {
        if (*p != '/' && *p)
            continue;
        char saved = *p;
        *p = 0;
        if (mkdir(buf, 0777) && errno != EEXIST) {
            char ab[BP_FS_ABBREV];
            snprintf(err, errlen, "cannot create directory %s: %s", bp_fs_abbrev(buf, ab),
                     strerror(errno));
            rc = -1;
            break;
        }
        *p = saved;
        if (!saved)
            break;
    }
    free(buf);
    struct stat st;
    char ab[BP_FS_ABBREV];
    if (!rc && stat(dir, &st)) {
        snprintf(err, errlen, "cannot use directory %s: %s", bp_fs_abbrev(dir, ab),
                 strerror(errno));
        rc = -1;
    } else if (!rc && !S_ISDIR(st.st_mode)) {
        snprintf(err, errlen, "%s is not a directory", bp_fs_abbrev(dir, ab));
        rc = -1;
    }
    return rc;
}

/* Open component `name` of the directory parent (creating it when create), never
 * through a symbolic link.  Returns the descriptor or -1 with err. */
static int open_component(int parent, const char *label, const char *name, int create,
                          char *err, size_t errlen)
{
    char ab[BP_FS_ABBREV];
    label = bp_fs_abbrev(label, ab);
    if (create && mkdirat(parent, name, 0777) && errno != EEXIST) {
        snprintf(err, errlen, "cannot create directory %s/%s: %s", label, name,
                 strerror(errno));
        return -1;
    }
    int fd = openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
        int e = errno;
        struct stat st;
        int link = !fstatat(parent, name, &st, AT_SYMLINK_NOFOLLOW) && S_ISLNK(st.st_mode);
        snprintf(err, errlen, "cannot open directory %s/%s: %s", label, name,
                 link ? "it is a symbolic link (bpsim does not follow links at the names it "
                        "owns)" : strerror(e));
    }
    return fd;
}

int bp_fs_open_dir(const char *dir, const char *sub, int create, char *err, size_t errlen)
{
    if (create ? bp_fs_mkdir_p(dir, err, errlen)
               : bp_fs_check_out_path(dir, "the directory", err, errlen))
        return -1;
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) {
        char ab[BP_FS_ABBREV];
        snprintf(err, errlen, "cannot open directory %s: %s", bp_fs_abbrev(dir, ab),
                 strerror(errno));
        return -1;
    }
    if (!sub)
        return fd;
    char *copy = strdup(sub);
    if (!copy) {
        close(fd);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    for (char *save = NULL, *c = strtok_r(copy, "/", &save); c && fd >= 0;
         c = strtok_r(NULL, "/", &save)) {
        int next = open_component(fd, dir, c, create, err, errlen);
        close(fd);
        fd = next;
    }
    free(copy);
    return fd;
}

/* 32 random bits for a temporary's name (the kernel's generator; the clock, the pid and
 * a counter when it is unavailable: O_EXCL keeps even a guessed name safe). */
static uint32_t random_tag(void)
{
    static uint32_t counter;
    uint32_t r;
    if (getrandom(&r, sizeof r, GRND_NONBLOCK) == (ssize_t)sizeof r)
        return r;
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint32_t)ts.tv_nsec ^ (uint32_t)getpid() * 2654435761u ^ ++counter * 40503u;
}

/* The host part of a temporary's name: [A-Za-z0-9_-], at most 32 characters. */
static void host_token(char *buf, size_t len)
{
    char host[65] = "host";
    if (gethostname(host, sizeof host - 1)) snprintf(host, sizeof host, "host");
    host[sizeof host - 1] = 0;
    size_t k = 0;
    for (const char *s = host; *s && k + 1 < len && k < 32; ++s)
        buf[k++] = isalnum((unsigned char)*s) || *s == '-' ? *s : '_';
    if (!k) buf[k++] = 'h';
    buf[k] = 0;
}

int bp_fs_temp_name(const char *name, char *tmp)
{
    char host[40];
    host_token(host, sizeof host);
    int n = snprintf(tmp, BP_FS_NAME_MAX, ".%s.%s.%ld.%08x.tmp", name, host, (long)getpid(),
                     (unsigned)random_tag());
    return n < 0 || n >= BP_FS_NAME_MAX ? -1 : 0;
}

int bp_fs_open_temp(int dirfd, const char *tmp)
{
    return openat(dirfd, tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
}

int bp_fs_create_temp(int dirfd, const char *label, const char *name, char *tmp,
                      char *err, size_t errlen)
{
    char ab[BP_FS_ABBREV];
    label = bp_fs_abbrev(label, ab);
    for (int attempt = 0; attempt < 100; ++attempt) {
        if (bp_fs_temp_name(name, tmp)) {
            snprintf(err, errlen, "internal: output name %s is too long", name);
            return -1;
        }
        int fd = bp_fs_open_temp(dirfd, tmp);
        if (fd >= 0)
            return fd;
        if (errno != EEXIST) {
            snprintf(err, errlen, "cannot create %s/%s: %s", label, tmp, strerror(errno));
            return -1;
        }
    }
    snprintf(err, errlen, "cannot create a temporary for %s/%s: 100 names taken", label, name);
    return -1;
}

int bp_fs_check_replaceable(int dirfd, const char *label, const char *name, char *err,
                            size_t errlen)
{
    char ab[BP_FS_ABBREV];
    label = bp_fs_abbrev(label, ab);
    struct stat st;
    if (fstatat(dirfd, name, &st, AT_SYMLINK_NOFOLLOW)) {
        if (errno == ENOENT)
            return 0;
        snprintf(err, errlen, "cannot check %s/%s: %s", label, name, strerror(errno));
        return -1;
    }
    if (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode))
        return 0;
    snprintf(err, errlen, "cannot replace %s/%s: it is %s, not a file", label, name,
             S_ISDIR(st.st_mode) ? "a directory" : "a special file");
    return -1;
}

static int write_all(int fd, const char *s, size_t n)
{
    size_t o = 0;
    while (o < n) {
        ssize_t w = write(fd, s + o, n - o);
        if (w < 0 && errno == EINTR) continue;
        if (w < 0) return -1;
        if (w == 0) { errno = ENOSPC; return -1; }
        o += (size_t)w;
    }
    return 0;
}

int bp_fs_write_atomic(int dirfd, const char *label, const char *name,
                       const char *const *parts, int n, int do_fsync, char *err,
                       size_t errlen)
{
    char tmp[BP_FS_NAME_MAX], ab[BP_FS_ABBREV];
    if (bp_fs_check_replaceable(dirfd, label, name, err, errlen))
        return -1;
    label = bp_fs_abbrev(label, ab);
    int fd = bp_fs_create_temp(dirfd, label, name, tmp, err, errlen);
    if (fd < 0)
        return -1;
    int bad = 0, e = 0;
    for (int k = 0; k < n && !bad; ++k)
        if (write_all(fd, parts[k], strlen(parts[k]))) { bad = 1; e = errno; }
    if (!bad && do_fsync && fsync(fd)) { bad = 1; e = errno; }
    if (close(fd) && !bad) { bad = 1; e = errno; }
    if (bad) {
        snprintf(err, errlen, "error writing %s/%s: %s", label, tmp, strerror(e));
        unlinkat(dirfd, tmp, 0);
        return -1;
    }
    if (renameat(dirfd, tmp, dirfd, name)) {
        snprintf(err, errlen, "cannot rename %s/%s to %s: %s", label, tmp, name,
                 strerror(errno));
        unlinkat(dirfd, tmp, 0);
        return -1;
    }
    return 0;
}

long bp_fs_read_small(int dirfd, const char *name, char *buf, size_t len)
{
    int fd = openat(dirfd, name, O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) return -1;
    struct stat st;
    if (fstat(fd, &st) || !S_ISREG(st.st_mode)) {
        close(fd);
        errno = EINVAL;
        return -1;
    }
    size_t o = 0;
    for (;;) {
        if (o + 1 >= len) { close(fd); errno = EFBIG; return -1; }
        ssize_t r = read(fd, buf + o, len - 1 - o);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) { int e = errno; close(fd); errno = e; return -1; }
        if (r == 0) break;
        o += (size_t)r;
    }
    close(fd);
    buf[o] = 0;
    return (long)o;
}

/* Strip ".<field>" from the end of [s, s + *len) when every character of the field
 * satisfies ok and its length is in [lo, hi]. */
static int strip_field(const char *s, size_t *len, size_t lo, size_t hi, int (*ok)(int))
{
    size_t k = *len;
    while (k > 0 && s[k - 1] != '.' && ok((unsigned char)s[k - 1])) --k;
    size_t flen = *len - k;
    if (k == 0 || s[k - 1] != '.' || flen < lo || flen > hi) return 0;
    *len = k - 1;
    return 1;
}

static int is_hex(int c) { return isdigit(c) || (c >= 'a' && c <= 'f'); }
static int is_digit(int c) { return isdigit(c); }
static int is_host(int c) { return isalnum(c) || c == '-' || c == '_'; }

int bp_fs_is_temp_name(const char *name, int (*owned)(const char *base, size_t len))
{
    size_t len = strlen(name);
    if (len < 6 || name[0] != '.' || strcmp(name + len - 4, ".tmp"))
        return 0;
    len -= 4;
    if (!strip_field(name, &len, 8, 8, is_hex) || !strip_field(name, &len, 1, 10, is_digit) ||
        !strip_field(name, &len, 1, 32, is_host) || len < 2)
        return 0;
    return owned(name + 1, len - 1);
}
