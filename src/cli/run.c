/* run.c - `bpsim run CASE`: integrate the case's model and write history.csv,
 * snapshots.csv and summary.json (docs/cli.md), as a client of the public interface
 * (bpsim.h).  A failed run writes nothing: the outputs are committed by rename only after
 * success. */
#include <stdio.h>

#include "bpsim/bpsim.h"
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

/* The case file and its overrides through the public interface (bpsim.h), whose
 * messages are this command's. */
static int load(const char *path, const run_args *a, bpsim_case **c)
{
    bpsim_error e;
    if (bpsim_case_load(path, c, &e))
        goto fail;
    for (int i = 0; i < a->n_set; ++i)
        if (bpsim_case_set(*c, a->set[i], &e)) {
            bpsim_case_free(*c);
            goto fail;
        }
    return 0;
fail:
    fprintf(stderr, "bpsim run: %s\n", e.message);
    return cli_exit(e.status == BPSIM_ERR_NOMEM ? -1 : (int)e.status);
}

/* the run's caveats (dropped snapshots, the model's own), each once */
static void print_warnings(const bpsim_case *c, const bpsim_result *r)
{
    for (int i = 0; i < bpsim_result_warnings(r); ++i)
        fprintf(stderr, "bpsim run: %s: warning: %s\n", bpsim_case_path(c),
                bpsim_result_warning(r, i));
}

static int run_main(const cli_command *cmd, int npos, char **pos, void *args)
{
    (void)cmd;
    (void)npos;
    const run_args *a = args;
    bpsim_case *c = NULL;
    int rc = load(pos[0], a, &c);
    if (rc)
        return rc;
    char dflt[300];   /* the case's name is at most 255 characters */
    snprintf(dflt, sizeof dflt, "out/%s", bpsim_case_name(c));
    const char *dir = a->out_dir ? a->out_dir : dflt;   /* any length: never truncated */
    bpsim_result *r = NULL;
    bpsim_error e;
    bpsim_stats st;
    if (bpsim_run(c, &r, &e)) {
        /* a case refused as a whole writes nothing to begin with */
        fprintf(stderr, "bpsim run: %s\n%s", e.message,
                e.status == BPSIM_ERR_INPUT ? "" : "bpsim run: no output written\n");
        rc = cli_exit(e.status == BPSIM_ERR_NOMEM ? -1 : (int)e.status);
    } else {
        print_warnings(c, r);
        if (bpsim_result_write(r, dir, &e)) {
            fprintf(stderr, "bpsim run: %s\nbpsim run: no output written\n", e.message);
            rc = CLI_EXIT_IO;
        } else {
            cli_note_written(dir);
            bpsim_result_stats(r, &st);
            printf("bpsim: %s (%s model, %d states, %s) -> %s/  [%ld steps, %.3f s]\n",
                   bpsim_case_name(c), bpsim_result_model(r), st.states, st.method, dir,
                   st.steps, st.wall_s);
        }
    }
    bpsim_result_free(r);
    bpsim_case_free(c);
    return rc;
}

const cli_command cli_cmd_run = {
    .name = "run",
    .synopsis = "CASE [--set S.K=V]... [-o DIR]",
    .summary = "integrate the case's model; writes DIR/history.csv, DIR/snapshots.csv,\n"
               "DIR/summary.json (default DIR: out/<case name>)",
    .notes = "The case file's keys: bpsim keys (docs/keys.md).  The support moves by\n"
             "base.motion = sine (paper Eq. (20)) | record (base.record_file, a CSV or PEER AT2\n"
             "ground-motion record relative to the case file; base.record_format,\n"
             "record_quantity, record_scale, baseline, record_pad_s) | move (base.move_*: a\n"
             "trapezoidal or S-curve point-to-point move); docs/base-motion.md.  The\n"
             "integrator: solver.method = bdf | adams | exact | erk | auto and\n"
             "solver.error_norm = component | response (docs/solvers.md).\n"
             "exit status: 0 written, 2 bad input, 3 solver failure, 4 an output not written\n"
             "(or only standard output failed: the message says which), 5 out of memory,\n"
             "128+N ended by signal N\n",
    .opts = run_opts,
    .min_pos = 1, .max_pos = 1, .pos_name = "a case file",
    .run = run_main,
    .catch_signals = 1,
    .args_size = sizeof(run_args),
};
