/* io_shim.c - an LD_PRELOAD shim for the shell tests (test_failures.sh): it stands in
 * for the devices the tests once planted at bpsim's predictable temporary names, which
 * bpsim now refuses to open (O_EXCL|O_NOFOLLOW, random names: docs/reliability.md §1).
 *
 * When bpsim creates the temporary of the output named $BPSIM_SHIM_NAME (openat of
 * ".NAME.*" with O_CREAT), the shim lets the file be created, then per $BPSIM_SHIM_MODE:
 *   full  the descriptor is replaced by one of /dev/full: every write fails with ENOSPC;
 *   fifo  the descriptor is replaced by the FIFO $BPSIM_SHIM_FIFO (opened read-write, no
 *         reader): bpsim blocks inside a write once the pipe is full;
 *   hold  bpsim blocks in the open (sleeps until a signal ends it).
 * $BPSIM_SHIM_MARK, when set, is created at that moment (the test waits for it).
 * Built by the test with `cc -shared -fPIC -o io_shim.so io_shim.c -ldl`. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

typedef int (*openat_fn)(int, const char *, int, ...);

static int matches(const char *path, int flags)
{
    const char *want = getenv("BPSIM_SHIM_NAME");
    if (!want || !(flags & O_CREAT)) return 0;
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    size_t n = strlen(want);
    return base[0] == '.' && !strncmp(base + 1, want, n) && base[1 + n] == '.';
}

static int shim(openat_fn real, int dirfd, const char *path, int flags, mode_t mode)
{
    int fd = real(dirfd, path, flags, mode);
    if (fd < 0 || !matches(path, flags)) return fd;
    const char *m = getenv("BPSIM_SHIM_MODE"), *mark = getenv("BPSIM_SHIM_MARK");
    m = m ? m : "";
    int sub = -1;
    if (!strcmp(m, "full")) sub = real(AT_FDCWD, "/dev/full", O_WRONLY, 0);
    if (!strcmp(m, "fifo") && getenv("BPSIM_SHIM_FIFO"))
        sub = real(AT_FDCWD, getenv("BPSIM_SHIM_FIFO"), O_RDWR, 0);
    if (sub >= 0) {
        dup2(sub, fd);
        close(sub);
    }
    if (mark) {
        int k = real(AT_FDCWD, mark, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (k >= 0) close(k);
    }
    if (!strcmp(m, "hold"))
        for (;;) sleep(1);
    return fd;
}

/* The wrapper of the libc function called name (resolved once into *real): the mode of
 * an O_CREAT call is read from ap (the wrapper's variadic arguments), then shim decides. */
static int wrap(openat_fn *real, const char *name, int dirfd, const char *path, int flags,
                va_list ap)
{
    if (!*real) *real = (openat_fn)dlsym(RTLD_NEXT, name);
    mode_t mode = flags & O_CREAT ? (mode_t)va_arg(ap, int) : 0;
    return shim(*real, dirfd, path, flags, mode);
}

int openat(int dirfd, const char *path, int flags, ...)
{
    static openat_fn real;
    va_list ap;
    va_start(ap, flags);
    int fd = wrap(&real, "openat", dirfd, path, flags, ap);
    va_end(ap);
    return fd;
}

int openat64(int dirfd, const char *path, int flags, ...)
{
    static openat_fn real;
    va_list ap;
    va_start(ap, flags);
    int fd = wrap(&real, "openat64", dirfd, path, flags, ap);
    va_end(ap);
    return fd;
}
