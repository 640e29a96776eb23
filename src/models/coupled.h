/* coupled.h - `[model] type = coupled`: the fully coupled nonlinear beam-pendulum-cable
 * model (docs/models.md §7, docs/coupled-model.md).  A linear modal beam (lone-cantilever modes,
 * base by static-dynamic superposition) carries at its tip a mass that moves in the vertical
 * plane with exact kinematics and gravity, hung by a rigid, elastic-spring or lumped-mass
 * cable; the cable force loads the beam tip (optionally also the beam's extension).
 *
 * State (layout.h): FLEX = b_j, b_j' (displacement form, as linear.c); AXIAL = e_k, e_k'
 * (model.axial); MASS = theta, theta' (cable.model = rigid) or x, z, x', z' of the mass
 * (spring, distributed), where x is the absolute lateral position and z the downward
 * displacement from the static hanging position; CHAIN = x, z, x', z' of each interior
 * node of the distributed cable, from the pivot down (same convention). */
#ifndef BPSIM_COUPLED_H
#define BPSIM_COUPLED_H

#include <stddef.h>

#include "io/case.h"
#include "models/model.h"

/* The model is built through its descriptor bp_model_coupled (model.h). */

/* Mechanical energy of a state (docs/coupled-model.md (14)), J.  Gravity potential is
 * -m g Z with Z measured downward from the undeformed beam tip.  Conserved by the ODE when
 * the base is at rest (after t_s, or amplitude 0) and there is no damping. */
typedef struct {
    double beam_J;        /* flexural kinetic (absolute velocity) + strain                */
    double axial_J;       /* extensional kinetic + strain (0 without model.axial)         */
    double kinetic_J;     /* pendulum mass, chain nodes and the pivot node                */
    double gravity_J;     /* -sum m g Z of the mass and the cable nodes (and pivot node)  */
    double cable_J;       /* elastic strain of the cable (0 for the rigid cable)          */
    double total_J;       /* sum of the above                                             */
    double above_static_J;/* total minus the total of the static equilibrium at rest     */
} bp_coupled_energy;

/* Energy of state y at time t, with the model's current base motion (the base is taken as
 * stopped once the run loop has called at_break).  Returns 0, or -1 if m is not coupled. */
int bp_coupled_energy_of(const bp_model *m, double t, const double *y, bp_coupled_energy *e);

/* Replace the cable/mass part of the initial state m->y0 by a straight cable at angle
 * theta_rad from the vertical turning at theta_dot_rad_s about the static pivot (plus the
 * base velocity f'(0) for the comoving start).  Elastic segments are stretched for their
 * quasi-static tension T_i = sum_{k >= i} m_k (g cos(theta) + rho_k theta_dot^2) (rho_k:
 * the node's distance from the pivot), so that nothing but the swing starts moving: at
 * theta_dot = 0 the tension g W cos(theta) of the rotated static chain, and for
 * cos(theta) < 0 the segments start slack.  the model's create applies the case keys
 * model.initial_angle_rad / initial_rate_rad_s through this function.  Returns 0, 1 when
 * an elastic cable has no such state (the centrifugal force outgrows EA, or the static
 * stretch exceeds 100 %; y0 is then unchanged), or -1 if m is not coupled. */
int bp_coupled_set_swing(bp_model *m, double theta_rad, double theta_dot_rad_s);

/* Absolute position (X lateral, Z downward from the undeformed tip) and velocity of the
 * pendulum mass, and the cable tension at the pivot (N), at state y.  Returns 0 or -1. */
int bp_coupled_mass_state(bp_model *m, double t, const double *y, double *X_m, double *Z_m,
                          double *Xd_m_s, double *Zd_m_s, double *T_pivot_N);

#endif
