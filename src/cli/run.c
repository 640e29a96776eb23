/* run.c - `bpsim run CASE`: integrate the case's model and write history.csv,
 * snapshots.csv and summary.json (docs/cli.md).  A failed run writes nothing: the outputs
 * are committed by rename only after success. */
#include <stdio.h>

#include "bpsim/model.h"
#include "bpsim/run.h"
#include "cli/cli.h"

typedef struct {
    const char *out_dir;
    int n_set;
    const char *set[BP_MAX_SET];
} run_args;

static const cli_opt run_opts[] = {
    CLI_OUTPUT(run_args, out_dir, "output directory (default out/<case name>)"),
    CLI_SET(run_args, set, n_set),
    CLI_HELP_OPT,
    CLI_END
};

static int run_main(const cli_command *cmd, int npos, char **pos, void *args)
{
    (void)npos;
    const run_args *a = args;
    bp_case c;
    int rc = cli_load_case(cmd->name, pos[0], a->n_set, a->set, 0, &c);
    if (rc)
        return rc;
    char dir[1100], err[1024] = "";
    if (a->out_dir)
        snprintf(dir, sizeof dir, "%s", a->out_dir);
    else
        snprintf(dir, sizeof dir, "out/%s", c.name);
    bp_model *m = NULL;
    rc = bp_model_create(&c, &m, err, sizeof err);
    if (rc) {
        fprintf(stderr, "bpsim run: %s: %s\n", c.path, rc < 0 ? "out of memory" : err);
        return rc < 0 ? CLI_EXIT_NOMEM : CLI_EXIT_BADINPUT;
    }
    bp_run_result r;
    rc = bp_run(&c, m, &r, err, sizeof err);
    if (rc) {
        fprintf(stderr, "bpsim run: %s: %s\nbpsim run: no output written\n", c.path,
                rc < 0 ? "out of memory" : err);
        bp_run_result_free(&r);
        bp_model_free(m);
        return rc == 2 ? CLI_EXIT_BADINPUT : rc < 0 ? CLI_EXIT_NOMEM : CLI_EXIT_SOLVER;
    }
    for (int i = 0; i < r.n_warnings; ++i)
        fprintf(stderr, "bpsim run: %s: warning: %s\n", c.path, r.warnings[i]);
    if (bp_run_write(&c, m, &r, dir, err, sizeof err)) {
        fprintf(stderr, "bpsim run: %s\nbpsim run: no output written\n", err);
        rc = CLI_EXIT_IO;
    } else {
        printf("bpsim: %s (%s model, %d states, %s) -> %s/  [%ld steps, %.3f s]\n", c.name,
               m->name, m->layout.n, r.exact ? "exact" : bp_method_name(c.method), dir,
               r.stats.steps, r.wall_s);
    }
    bp_run_result_free(&r);
    bp_model_free(m);
    return rc;
}

const cli_command cli_cmd_run = {
    .name = "run",
    .synopsis = "CASE [--set S.K=V]... [-o DIR]",
    .summary = "integrate the case's model; writes DIR/history.csv, DIR/snapshots.csv,\n"
               "DIR/summary.json (default DIR: out/<case name>)",
    .opts = run_opts,
    .min_pos = 1, .max_pos = 1, .pos_name = "a case file",
    .run = run_main,
    .catch_signals = 1,
    .args_size = sizeof(run_args),
};
