/* blasthreads.h - one BLAS thread per sweep worker.  The numerical eigensets of the beam
 * under its own weight (gravmodes.h) call LAPACK on matrices of a few dozen rows; in a
 * worker of the sweep pool (or an MPI compute rank) OpenBLAS's own thread pool only
 * contends with the other workers for the cores: measured 5x slower sweeps (docs/bench.md).
 * Workers are processes the sweep owns, so the setting is theirs to make. */
#ifndef BPSIM_BLASTHREADS_H
#define BPSIM_BLASTHREADS_H

/* openblas_set_num_threads(1) when the BLAS linked in is OpenBLAS; nothing otherwise. */
void bp_blas_single_thread(void);

#endif
