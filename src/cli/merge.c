/* merge.c - `bpsim merge`: join the points stored by the shards of one sweep into
 * OUT/sweep.csv in point order (docs/batch.md, docs/cli.md). */
#include <stdio.h>
#include <unistd.h>

#include "batch/sweep.h"
#include "cli/cli.h"

typedef struct {
    const char *out;
    int partial;
} merge_args;

static const cli_opt merge_opts[] = {
    CLI_OUTPUT(merge_args, out, "where sweep.csv goes (default the first DIR; it also "
               "receives the plan and the point files)"),
    CLI_FLAG("partial", 0, merge_args, partial, 1, "missing points are not an error"),
    CLI_HELP_OPT,
    CLI_END
};

static int merge_main(const cli_command *cmd, int n, char **pos, void *args)
{
    (void)cmd;
    const merge_args *a = args;
    const char *out = a->out ? a->out : pos[0];
    char err[2048] = "";
    long n_ok, n_failed, n_missing;
    double t0 = bp_sweep_now_s();
    /* OUT is written like a shard's DIR: share its lock (a whole sweep running there
     * holds it exclusively and the merge is refused; shards may still run) */
    int lock_fd;
    int rc = bp_sweep_store_lock_fd(out, 1, 0, &lock_fd, err, sizeof err);
    if (!rc)
        rc = bp_sweep_assemble(n, (const char *const *)pos, out, a->partial, &n_ok, &n_failed,
                               &n_missing, err, sizeof err);
    if (lock_fd >= 0)
        close(lock_fd);
    if (rc) {
        fprintf(stderr, "bpsim merge: %s\n", err);
        return cli_exit(rc);
    }
    cli_note_written(out);
    fprintf(stderr, "bpsim: merged %ld %s (%ld ok, %ld failed%s) from %d director%s in "
            "%.3g s -> %s/sweep.csv\n", n_ok + n_failed, CLI_PL(n_ok + n_failed, "point"),
            n_ok, n_failed,
            n_missing ? ", some missing: partial" : "", n, n == 1 ? "y" : "ies",
            bp_sweep_now_s() - t0, out);
    return n_failed ? CLI_EXIT_SOLVER : CLI_EXIT_OK;
}

const cli_command cli_cmd_merge = {
    .name = "merge",
    .synopsis = "[-o OUT] [--partial] DIR...",
    .summary = "join the shards of a sweep into OUT/sweep.csv",
    .notes = "Missing points are an error unless --partial.\n"
             "exit status: 0 all ok, 2 bad input or points missing, 3 some point failed,\n"
             "4 an output not written (or only standard output failed: the message says which)\n",
    .opts = merge_opts,
    .min_pos = 1, .max_pos = -1, .pos_name = "a sweep directory to join",
    .run = merge_main,
    .args_size = sizeof(merge_args),
};
