/* compare.h - `bpsim compare`: one case run as the linear, delayed (per delay) and fully
 * coupled models, with one table of peaks, times and differences from the coupled model
 * (paper Fig. 8 study). */
#ifndef BPSIM_COMPARE_H
#define BPSIM_COMPARE_H

/* argv without the subcommand; returns the exit status (0, 2 bad input, 3 a variant
 * failed, 4 output not written). */
int bp_cmd_compare(int argc, char **argv);

#endif
