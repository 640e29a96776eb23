/* nvfast.h - compiled serial vector operations for the SUNDIALS integrators.
 *
 * Debian's SUNDIALS 6.4.1 is built without optimisation (-O0: every local lives on the
 * stack), and the vector operations of the serial N_Vector are most of the run time of
 * the small undamped systems bpsim integrates (docs/bench.md, "The vector operations").
 * bp_nvector_fast_ops replaces the operations of a serial N_Vector by the same loops
 * compiled with bpsim's flags; clones (N_VClone, which SUNDIALS uses for all its work
 * vectors) copy the operations table, so setting them on the template vector before
 * CVodeInit / ERKStepCreate covers every vector the integrator makes.
 *
 * Contract: each operation performs, element by element, the same floating-point
 * operations in the same order as the SUNDIALS 6.4 serial implementation (its special
 * cases a = +-1, a = b, z aliasing x or y included; sums accumulated in index order), so
 * results are bitwise identical to the library's as long as the compiler neither
 * contracts a*b+c into an FMA nor reassociates (bpsim builds with -std=c11, whose
 * default is -ffp-contract=off, and without -ffast-math).  The loops work on packed pairs
 * of doubles (SSE2; the linear combination's kernel VEX-encoded when the CPU has AVX2),
 * which round each element exactly as the scalar operation does.  The
 * fused operations (linear combination, scale-add-multi, dot-product-multi) are enabled:
 * they give the same results as the library's fallback of one scale and repeated linear
 * sums.  The linear combination leaves out terms whose coefficient is 0 (repairing the
 * sign of a zero result, nvfast.c), which is bitwise the library's result whenever the
 * vectors with a zero coefficient are finite, as the integrators' vectors are. */
#ifndef BPSIM_NVFAST_H
#define BPSIM_NVFAST_H

#include <nvector/nvector_serial.h>

/* Install the compiled operations in the serial vector v (before it is cloned).
 * Returns 0, or -1 when v is not a serial N_Vector (then v is unchanged). */
int bp_nvector_fast_ops(N_Vector v);

/* The same with every kernel compiled for x86-64's baseline (SSE2) only: what
 * bp_nvector_fast_ops installs on a CPU without AVX2, for the tests of that path. */
int bp_nvector_fast_ops_baseline(N_Vector v);

#endif
