/* common.c - helpers shared by the subcommands (cli.h). */
#include <stdio.h>

#include "cli/cli.h"

int cli_load_case(const char *cmd, const char *path, int n_set, const char *const *set,
                  int modes_only, bp_case *c)
{
    bp_case_error err;
    if (bp_case_load(path, n_set, set, modes_only, c, &err)) {
        fprintf(stderr, "bpsim %s: ", cmd);
        bp_case_error_print(&err, stderr);
        return CLI_EXIT_BADINPUT;
    }
    return 0;
}

int cli_nomem(const char *cmd)
{
    fprintf(stderr, "bpsim %s: out of memory\n", cmd);
    return CLI_EXIT_NOMEM;
}
