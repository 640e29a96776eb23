/* paper_case.c - see paper_case.h. */
#include "support/paper_case.h"

#include <stdio.h>

int bp_test_validate(bp_case *c)
{
    bp_case_error e;
    if (bp_case_validate(c, 0, &e)) {
        bp_case_error_print(&e, stdout);
        return -1;
    }
    return 0;
}

bp_case bp_test_paper_case(bp_model_type type, double a_b_m)
{
    bp_case c;
    bp_case_defaults(&c);
    c.type = type;
    c.gravity = BP_GRAVITY_NONE;     /* the paper's weightless beam (docs/gravity.md) */
    c.EI_Nm2 = 57.4;
    c.length_m = 5.0;
    c.mass_per_length_kg_m = 0.7;
    c.mass_kg = 0.07;
    c.cable_length_m = 5.0;
    c.EA_N = 44.5;
    c.cable_density_kg_m3 = 1100.0;
    c.area_m2 = 7.0686e-6;
    c.amplitude_m = a_b_m;
    c.frequency_hz = 0.4;
    c.decay_1_s = 0.3;
    c.t_end_s = 20.0;
    c.dt_s = 0.01;
    snprintf(c.path, sizeof c.path, "test");
    snprintf(c.name, sizeof c.name, "test");
    bp_test_validate(&c);
    return c;
}
