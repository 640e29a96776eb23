/* scriptpath.c - helper scripts beside the executable (scriptpath.h). */
#include "io/scriptpath.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* The directory of the running executable (malloc'ed), or NULL. */
static char *exe_dir(void)
{
    for (size_t cap = 256; cap <= 1 << 20; cap *= 2) {
        char *buf = malloc(cap);
        if (!buf) return NULL;
        ssize_t n = readlink("/proc/self/exe", buf, cap);
        if (n < 0) { free(buf); return NULL; }
        if ((size_t)n < cap) {
            buf[n] = 0;
            char *slash = strrchr(buf, '/');
            if (!slash) { free(buf); return NULL; }
            *slash = 0;
            return buf;
        }
        free(buf);   /* truncated: try a larger buffer */
    }
    return NULL;
}

/* dir + rel + name when it is a readable regular file (malloc'ed), else NULL. */
static char *candidate(const char *dir, const char *rel, const char *name)
{
    size_t n = strlen(dir) + strlen(rel) + strlen(name) + 3;
    char *p = malloc(n);
    if (!p) return NULL;
    snprintf(p, n, "%s/%s%s", dir, rel, name);
    struct stat st;
    if (!stat(p, &st) && S_ISREG(st.st_mode) && !access(p, R_OK))
        return p;
    free(p);
    return NULL;
}

int bp_script_find(const char *name, char **path)
{
    *path = NULL;
    char *dir = exe_dir();
    if (dir) {
        *path = candidate(dir, "../libexec/bpsim/", name);
        if (!*path) *path = candidate(dir, "../scripts/", name);
        free(dir);
    }
#ifdef BPSIM_LIBEXECDIR
    if (!*path) *path = candidate(BPSIM_LIBEXECDIR, "", name);
#endif
    return *path ? 0 : -1;
}
