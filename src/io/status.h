/* status.h - what a library function of bpsim returns (docs/architecture.md): 0 for
 * success, a positive status naming what went wrong (its message is in the caller's error
 * buffer), or BP_ERR_NOMEM.  The command line maps them to exit statuses in one place
 * (src/cli/cli.h, cli_exit); the public interface's bpsim_status has the same values
 * (bpsim.h). */
#ifndef BPSIM_STATUS_H
#define BPSIM_STATUS_H

typedef enum {
    BP_OK = 0,
    BP_ERR_INPUT = 2,    /* the case, an override, a record or an argument is not valid  */
    BP_ERR_SOLVER = 3,   /* the integrator, an eigenvalue search or a run failed          */
    BP_ERR_IO = 4,       /* an output could not be written (nothing was committed)       */
    BP_ERR_NOMEM = -1    /* out of memory                                                 */
} bp_status;

#endif
