/* main.c - the bpsim command line: dispatch `bpsim NAME ...` to the subcommand NAME
 * (src/cli/, one file each; docs/cli.md).
 *
 * Exit status (cli.h): 0 success; 2 bad input (case file, --set, command line); 3 solver
 * failure (CVODE flag, time reached and a hint on stderr); 4 output could not be written;
 * 5 out of memory.  A failed run writes nothing: outputs are committed by rename only
 * after success; a run ended by SIGINT / SIGTERM / SIGHUP exits with 128 + signal and
 * leaves no temporaries. */
#include <stdio.h>
#include <string.h>

#include "bpsim/table.h"
#include "cli/cli.h"

/* Every subcommand; adding one is a line here and its file in src/cli/. */
const cli_command *const cli_commands[] = {
    &cli_cmd_run, &cli_cmd_modes, &cli_cmd_compare, &cli_cmd_sweep, &cli_cmd_merge,
    &cli_cmd_converge, &cli_cmd_keys, NULL
};

int main(int argc, char **argv)
{
    if (argc < 2) {
        cli_print_overview(stderr);
        return CLI_EXIT_BADINPUT;
    }
    const char *name = argv[1];
    if (!strcmp(name, "help") || !strcmp(name, "--help") || !strcmp(name, "-h")) {
        cli_print_overview(stdout);
        return cli_close_stdout("help", CLI_EXIT_OK);
    }
    for (const cli_command *const *c = cli_commands; *c; ++c) {
        if (strcmp((*c)->name, name))
            continue;
        /* bpsim sweep handles signals itself (it stops dispatching and keeps every
         * finished point for --resume) */
        if ((*c)->catch_signals)
            bp_outset_catch_signals();
        cli_stdout_init();
        return cli_close_stdout(name, cli_main(*c, argc - 2, argv + 2));
    }
    fprintf(stderr, "bpsim: unknown command '%s'\n", name);
    cli_print_overview(stderr);
    return CLI_EXIT_BADINPUT;
}
