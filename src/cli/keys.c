/* keys.c - `bpsim keys`: every case-file key with its unit, default and allowed range,
 * from the key table of src/io/case.c (--markdown: the table of docs/keys.md / README). */
#include <stdio.h>

#include "cli/cli.h"

typedef struct {
    int markdown;
} keys_args;

static const cli_opt keys_opts[] = {
    CLI_FLAG("markdown", 0, keys_args, markdown, 1, "print the key table in Markdown"),
    CLI_HELP_OPT,
    CLI_END
};

static int keys_main(const cli_command *cmd, int npos, char **pos, void *args)
{
    (void)cmd;
    (void)npos;
    (void)pos;
    bp_case_print_keys(stdout, ((const keys_args *)args)->markdown);
    return CLI_EXIT_OK;
}

const cli_command cli_cmd_keys = {
    .name = "keys",
    .synopsis = "[--markdown]",
    .summary = "every case-file key with its unit, default and allowed range",
    .opts = keys_opts,
    .min_pos = 0, .max_pos = 0,
    .run = keys_main,
    .args_size = sizeof(keys_args),
};
