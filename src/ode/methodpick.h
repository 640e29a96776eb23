/* methodpick.h - solver.method = auto: erk or bdf for one run, from the step count each
 * would need (the highest frequency, the run length, the tolerance) and the cost of its
 * steps; the same estimate warns when a case on erk is stiff (docs/solvers.md). */
#ifndef BPSIM_METHODPICK_H
#define BPSIM_METHODPICK_H

#include "io/case.h"
#include "models/model.h"

typedef struct {
    double omega_max_rad_s;   /* spectral radius of the Jacobian at t = 0 (every state)   */
    double active_rad;        /* integral over the run of the highest frequency whose
                                 mode has not decayed below rtol (rad)                   */
    double run_s;             /* t_end_s                                                  */
    double erk_beta;          /* imaginary stability limit h w of the erk pair            */
    int erk_order;            /* the pair estimated: solver.erk_order, or auto's own pick  */
    double erk_acc_steps;     /* its steps for the accuracy alone                          */
    double erk_stab_steps;    /* its steps for the stability limit alone                   */
    double erk_steps;         /* expected steps: max(accuracy, stability, cap) + outputs   */
    double bdf_steps;         /* expected steps: accuracy on active_rad                   */
    double erk_cost, bdf_cost;/* expected work, in units of one BDF step                  */
    bp_method choice;         /* BP_METHOD_ERK or BP_METHOD_BDF                           */
    int stiff;                /* 1: bdf chosen, erk held by its stability limit rather
                                 than by the tolerance, and erk's cost over 1.5x bdf's
                                 (erk warns)                                              */
} bp_method_estimate;

/* What the rule needs to know of a run (bp_method_estimate_run fills it from the case and
 * the model; the tests give synthetic values). */
typedef struct {
    double omega_max_rad_s;   /* highest frequency of the system (rad/s)                  */
    double active_rad;        /* radians to resolve (the damping's share removed)         */
    double run_s;             /* run length (s)                                           */
    double rtol;
    double outputs;           /* output and snapshot times the run lands on               */
    double hcap_s;            /* step cap: solver.max_step_s, the smallest delay (INFINITY) */
    int erk_order;            /* 4, 6 or 8: the pair erk runs; 0: auto picks 8, 6 or 4    */
    bp_erk_pair8 erk_pair8;   /* the order-8 pair (solver.erk_pair8)                      */
    /* the pieces of active_rad (n_pieces = 0: all of it at omega_max_rad_s): the frequency
     * piece_omega_rad_s[k] is the highest one still active for piece_s[k] seconds; each
     * piece is weighted by the excitation of its own frequency (methodpick.c) */
    const double *piece_omega_rad_s, *piece_s;
    int n_pieces;
} bp_method_inputs;

/* The estimate and the choice from the inputs alone (the one rule; methodpick.c has its
 * measured constants).  Returns 0 or -1 (an unknown erk_order). */
int bp_method_choose(const bp_method_inputs *in, bp_method_estimate *e);

/* The step-count factor of a method whose steps grow as w_max^g, against the reference
 * case of the tables (contract in methodpick.c). */
double bp_method_excitation_scale(double omega_max_rad_s, double g);

/* Highest frequency of the model's linearisation at (t, y): sqrt of the spectral radius of
 * J^2 by power iteration (the eigenvalues of an undamped oscillator's J are +-i w, those
 * of J^2 -w^2).  Returns 0 or -1 (no Jacobian, no memory, a failed evaluation). */
int bp_model_omega_max(bp_model *m, double t, const double *y, double *omega_rad_s);

/* The estimate and the choice for case c on model m (the one rule: methodpick.c).
 * Returns 0 or -1 (no estimate: then auto takes bdf). */
int bp_method_estimate_run(const bp_case *c, bp_model *m, bp_method_estimate *e);

/* Once per process, on stderr (when e->stiff): the case is stiff for erk, the estimate, and that bdf is the
 * method for it. */
void bp_method_warn_stiff(const bp_method_estimate *e);

#endif
