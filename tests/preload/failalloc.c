/* failalloc.c - an LD_PRELOAD library that makes large allocations fail, to test how
 * bpsim handles running out of memory without exhausting the machine:
 *     BP_FAILALLOC_OVER=N LD_PRELOAD=BUILD/tests/failalloc.so bpsim ...
 * makes every malloc / calloc / realloc of more than N bytes return NULL (errno ENOMEM);
 * smaller requests go to the real allocator.  Without BP_FAILALLOC_OVER nothing fails.
 * (Not with AddressSanitizer, which owns malloc: there use its max_allocation_size_mb.) */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <errno.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

static void *(*real_malloc)(size_t);
static void *(*real_calloc)(size_t, size_t);
static void *(*real_realloc)(void *, size_t);
static size_t limit = (size_t)-1;
static int ready;

/* dlsym may itself call calloc before real_calloc is known: serve it from here */
static unsigned char boot[4096];
static size_t boot_used;

static void init(void)
{
    if (ready) return;
    ready = -1;
    real_malloc = (void *(*)(size_t))dlsym(RTLD_NEXT, "malloc");
    real_calloc = (void *(*)(size_t, size_t))dlsym(RTLD_NEXT, "calloc");
    real_realloc = (void *(*)(void *, size_t))dlsym(RTLD_NEXT, "realloc");
    const char *s = getenv("BP_FAILALLOC_OVER");
    if (s && *s) limit = (size_t)strtoull(s, NULL, 10);
    ready = 1;
}

static int refuse(size_t n)
{
    if (n <= limit) return 0;
    errno = ENOMEM;
    return 1;
}

static void *boot_alloc(size_t total)
{
    if (boot_used + total > sizeof boot) return NULL;
    void *p = boot + boot_used;
    boot_used += (total + 15) & ~(size_t)15;
    return p;    /* zeroed: static storage, never reused */
}

void *malloc(size_t n)
{
    init();
    if (!real_malloc) return boot_alloc(n);      /* during dlsym */
    return refuse(n) ? NULL : real_malloc(n);
}

void *calloc(size_t n, size_t size)
{
    if (ready < 0 || !real_calloc) return boot_alloc(n * size);   /* during dlsym */
    init();
    if (size && n > (size_t)-1 / size) return NULL;
    return refuse(n * size) ? NULL : real_calloc(n, size);
}

void *realloc(void *p, size_t n)
{
    init();
    if (!real_realloc) return NULL;
    return refuse(n) ? NULL : real_realloc(p, n);
}

void free(void *p)
{
    static void (*real_free)(void *);
    if ((unsigned char *)p >= boot && (unsigned char *)p < boot + sizeof boot) return;
    if (!real_free) real_free = (void (*)(void *))dlsym(RTLD_NEXT, "free");
    real_free(p);
}
