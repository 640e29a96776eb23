/* blas_threads.c - one BLAS thread for the whole process (docs/reliability.md §10).
 *
 * bpsim's dense algebra is small (LAPACKE on problems of a few hundred unknowns at most)
 * and its parallelism is processes (sweep workers), so BLAS threads only cost.  They can
 * also hang the process: OpenBLAS starts its thread pool in its library constructor and
 * each pool thread allocates its buffer at start; under a low `ulimit -v` that allocation
 * fails and the thread retries forever, so the exit, which joins the pool, never returns.
 * The library reads OPENBLAS_NUM_THREADS in that constructor, before main() -- and before
 * libc has set up the environment that setenv would change (even an entry of the
 * executable's .preinit_array is too early: libc's own initialiser then resets environ).
 * So when the variable is not 1, bpsim sets it (and OMP_NUM_THREADS, for an OpenMP build
 * of the library) and executes itself again, once: the new image starts with an empty
 * pool.  Child processes (sweep workers, the plot scripts) inherit the setting.  If the
 * re-execution fails, the run goes on with openblas_set_num_threads(1), where present. */
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "run/blasthreads.h"

void cli_one_blas_thread(char **argv)
{
    const char *v = getenv("OPENBLAS_NUM_THREADS");
    if (v && !strcmp(v, "1"))
        return;
    setenv("OPENBLAS_NUM_THREADS", "1", 1);
    setenv("OMP_NUM_THREADS", "1", 1);
    execv("/proc/self/exe", argv);
    bp_blas_single_thread();   /* not re-executed: at least no parallel BLAS calls */
}
