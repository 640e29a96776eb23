/* common.c - helpers shared by the subcommands (cli.h). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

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

/* the output directory the command committed (a copy), for the message of a failed
 * stdout */
static char *written_dir;

void cli_note_written(const char *dir)
{
    free(written_dir);
    written_dir = strdup(dir);   /* out of memory: the message just does not name it */
}

void cli_stdout_init(void)
{
    /* one buffer for a whole table: a write error then shows at the final flush, where
     * its errno is still known (a terminal stays line-buffered) */
    if (!isatty(STDOUT_FILENO))
        setvbuf(stdout, NULL, _IOFBF, 1 << 16);
}

int cli_close_stdout(const char *cmd, int rc)
{
    int failed = ferror(stdout) != 0, err = 0;
    errno = 0;
    if (fflush(stdout) != 0) {
        failed = 1;
        err = errno;
    }
    errno = 0;
    /* a closed stdout nothing was written to is not an error (EBADF at fclose) */
    if (fclose(stdout) != 0 && !failed && errno != EBADF) {
        failed = 1;
        err = errno;
    }
    if (!failed || err == EPIPE) {   /* the reader left (| head): not an error */
        free(written_dir);
        return rc;
    }
    /* only stdout failed: the committed outputs are there, and the message says so */
    if (written_dir)
        fprintf(stderr, "bpsim %s: the outputs in %s/ were written; ", cmd, written_dir);
    else
        fprintf(stderr, "bpsim %s: ", cmd);
    if (err)
        fprintf(stderr, "cannot write to standard output: %s\n", strerror(err));
    else
        fprintf(stderr, "cannot write to standard output (a write failed)\n");
    free(written_dir);
    return rc ? rc : CLI_EXIT_IO;
}
