/* blasthreads.c - one BLAS thread per sweep worker (blasthreads.h). */
#include "run/blasthreads.h"

/* OpenBLAS's entry point, weak: a BLAS without it leaves the pointer NULL. */
extern void openblas_set_num_threads(int n) __attribute__((weak));

void bp_blas_single_thread(void)
{
    if (openblas_set_num_threads)
        openblas_set_num_threads(1);
}
