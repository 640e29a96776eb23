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

#include "io/table.h"
#include "cli/cli.h"

/* Every subcommand; adding one is a line here and its file in src/cli/. */
const cli_command *const cli_commands[] = {
    &cli_cmd_run, &cli_cmd_modes, &cli_cmd_compare, &cli_cmd_sweep, &cli_cmd_merge,
    &cli_cmd_converge, &cli_cmd_keys, &cli_cmd_version, NULL
};

static const cli_command *find_command(const char *name)
{
    for (const cli_command *const *c = cli_commands; *c; ++c)
        if (!strcmp((*c)->name, name))
            return *c;
    return NULL;
}

/* bpsim help [CMD | --man]: the overview, one subcommand's help, or the manual page */
static int help(int argc, char **argv)
{
    cli_stdout_init();
    if (argc < 3) {
        cli_print_overview(stdout);
        return cli_close_stdout("help", CLI_EXIT_OK);
    }
    if (argc > 3) {
        fprintf(stderr, "bpsim help: one command at a time (bpsim help CMD)\n");
        return CLI_EXIT_BADINPUT;
    }
    if (!strcmp(argv[2], "--man"))
        return cli_close_stdout("help", cli_print_man(stdout) ? CLI_EXIT_IO : CLI_EXIT_OK);
    const cli_command *c = find_command(argv[2]);
    if (!c) {
        fprintf(stderr, "bpsim help: unknown command '%s'\n", argv[2]);
        cli_print_overview(stderr);
        return CLI_EXIT_BADINPUT;
    }
    cli_print_help(c, stdout);
    return cli_close_stdout("help", CLI_EXIT_OK);
}

int main(int argc, char **argv)
{
    cli_one_blas_thread(argv);   /* may execute bpsim again, with OPENBLAS_NUM_THREADS=1 */
    if (argc < 2) {
        cli_print_overview(stderr);
        return CLI_EXIT_BADINPUT;
    }
    const char *name = argv[1];
    if (!strcmp(name, "help") || !strcmp(name, "--help") || !strcmp(name, "-h"))
        return help(argc, argv);
    if (!strcmp(name, "--version"))
        name = "version";
    const cli_command *c = find_command(name);
    if (c) {
        /* bpsim sweep handles signals itself (it stops dispatching and keeps every
         * finished point for --resume) */
        if (c->catch_signals)
            bp_outset_catch_signals();
        cli_stdout_init();
        return cli_close_stdout(name, cli_main(c, argc - 2, argv + 2));
    }
    fprintf(stderr, "bpsim: unknown command '%s'\n", name);
    cli_print_overview(stderr);
    return CLI_EXIT_BADINPUT;
}
