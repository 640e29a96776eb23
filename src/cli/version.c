/* version.c - `bpsim version` (and `bpsim --version`): bpsim's version (BPSIM_VERSION,
 * bpsim.h: the one place it is written) and the SUNDIALS, KLU and OpenBLAS versions in
 * use, one per line. */
#include <stdio.h>
#include <string.h>

#include "bpsim/bpsim.h"
#include "cli/cli.h"

typedef struct {
    int unused;
} version_args;

static const cli_opt version_opts[] = {
    CLI_HELP_OPT,
    CLI_END
};

static int version_main(const cli_command *cmd, int npos, char **pos, void *args)
{
    (void)cmd;
    (void)npos;
    (void)pos;
    (void)args;
    char info[1024];
    if (bpsim_version_info(info, sizeof info))
        snprintf(info, sizeof info, "bpsim %s", BPSIM_VERSION);
    /* "bpsim 0.1; SUNDIALS 6.4.1; ..." -> one line each */
    for (char *p = info, *sep; p; p = sep ? sep + 2 : NULL) {
        sep = strstr(p, "; ");
        if (sep) *sep = 0;
        puts(p);
    }
    return CLI_EXIT_OK;     /* stdout is checked at exit (cli_close_stdout) */
}

const cli_command cli_cmd_version = {
    .name = "version",
    .synopsis = "",
    .summary = "bpsim's version and the SUNDIALS, KLU and OpenBLAS versions in use\n"
               "(also: bpsim --version)",
    .opts = version_opts,
    .min_pos = 0, .max_pos = 0,
    .run = version_main,
    .args_size = sizeof(version_args),
};
