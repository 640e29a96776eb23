/* sweep.c - the `bpsim sweep` and `bpsim merge` commands (sweep.h, docs/batch.md):
 * argument parsing, the plan / shard / point / resume logic around the store, the choice
 * between the fork pool and the MPI farm, the final assembly of sweep.csv, the summary
 * line and the exit status. */
#include "bpsim/sweep.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define EXIT_BADINPUT 2
#define EXIT_SOLVER 3
#define EXIT_IO 4

static void sweep_usage(FILE *out)
{
    fprintf(out,
        "usage: bpsim sweep CASE --vary SECTION.KEY=SPEC [--vary ...] [--set S.K=V]...\n"
        "                   [-j N] [-o DIR] [--resume [--retry-failed]] [--keep-histories]\n"
        "                   [--modes-only] [--plan | --shard K/N | --point I] [--fsync]\n"
        "                   [--progress | --no-progress]\n"
        "  SPEC: a:b:n (n values from a to b), log:a:b:n (geometric), a,b,c (a list of any\n"
        "        values); several --vary form a Cartesian product, the first varies slowest.\n"
        "        Derived keys beam.kappa_o (sets EI_Nm2) and beam.mu_r (sets\n"
        "        pendulum.mass_kg) may be varied like any key (--set semantics).\n"
        "  -j N            worker processes (default: the number of cores)\n"
        "  -o DIR          output directory (default out/<case name>-sweep): DIR/sweep.csv,\n"
        "                  DIR/plan.csv (the manifest), DIR/points/ (one row file per point)\n"
        "  --resume        keep the points already stored in DIR and compute the rest\n"
        "  --retry-failed  with --resume: compute again the stored points that failed\n"
        "  --keep-histories  also write DIR/histories/pNNNNNNNN/{history.csv,summary.json}\n"
        "  --modes-only    each point computes the eigenset only (like bpsim modes)\n"
        "  --plan          write DIR/plan.csv and DIR/plan.txt and stop\n"
        "  --shard K/N     compute the points i with i %% N == K-1 (K = 1..N) into DIR/points;\n"
        "                  join with `bpsim merge DIR...`\n"
        "  --point I       compute point I only (0-based, as in plan.csv)\n"
        "  --fsync         fsync every point file (survives a power cut, not only a kill)\n"
        "exit status: 0 every point ok; 2 bad input; 3 some point failed (its row says why;\n"
        "sweep.csv is still written); 4 output not written; 128+signal interrupted (the\n"
        "points stored so far are kept: rerun with --resume)\n");
}

typedef struct {
    const char *case_path, *dir;
    int n_vary, n_set;
    const char *vary[BP_SWEEP_MAX_AXES + 1];
    const char *set[BP_MAX_SET];
    int jobs, resume, retry_failed, keep_histories, modes_only, plan_only, do_fsync;
    int shard_k, shard_n, progress;  /* progress: -1 auto */
    long point;
    int help;
} sweep_args;

static int parse_long(const char *s, long lo, long hi, long *v)
{
    char *end;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (end == s || *end || errno || x < lo || x > hi) return -1;
    *v = x;
    return 0;
}

static int parse_sweep_args(int argc, char **argv, sweep_args *a, int loud)
{
    memset(a, 0, sizeof *a);
    a->point = -1;
    a->progress = -1;
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    a->jobs = ncpu > 0 ? (int)ncpu : 1;
    for (int i = 0; i < argc; ++i) {
        const char *s = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;
#define NEED(what) do { if (!val) { if (loud) fprintf(stderr, "bpsim sweep: %s needs %s\n", s, what); return -1; } ++i; } while (0)
        if (!strcmp(s, "--vary") || !strncmp(s, "--vary=", 7)) {
            const char *v = !strncmp(s, "--vary=", 7) ? s + 7 : NULL;
            if (!v) { NEED("section.key=SPEC"); v = val; }
            if (a->n_vary > BP_SWEEP_MAX_AXES) {
                if (loud) fprintf(stderr, "bpsim sweep: at most %d --vary\n", BP_SWEEP_MAX_AXES);
                return -1;
            }
            a->vary[a->n_vary++] = v;
        } else if (!strcmp(s, "--set") || !strcmp(s, "-s") || !strncmp(s, "--set=", 6)) {
            const char *v = !strncmp(s, "--set=", 6) ? s + 6 : NULL;
            if (!v) { NEED("section.key=value"); v = val; }
            if (a->n_set == BP_MAX_SET) {
                if (loud) fprintf(stderr, "bpsim sweep: too many --set\n");
                return -1;
            }
            a->set[a->n_set++] = v;
        } else if (!strcmp(s, "-j") || !strcmp(s, "--jobs") || (!strncmp(s, "-j", 2) && s[2])) {
            const char *v = s[1] == 'j' && s[2] ? s + 2 : NULL;
            if (!v) { NEED("a number of workers"); v = val; }
            long n;
            if (parse_long(v, 1, 4096, &n)) {
                if (loud) fprintf(stderr, "bpsim sweep: -j %s: expected a number of workers in "
                                  "[1, 4096]\n", v);
                return -1;
            }
            a->jobs = (int)n;
        } else if (!strcmp(s, "-o") || !strcmp(s, "--output")) {
            NEED("a directory");
            a->dir = val;
        } else if (!strcmp(s, "--resume")) {
            a->resume = 1;
        } else if (!strcmp(s, "--retry-failed")) {
            a->resume = a->retry_failed = 1;
        } else if (!strcmp(s, "--keep-histories")) {
            a->keep_histories = 1;
        } else if (!strcmp(s, "--modes-only")) {
            a->modes_only = 1;
        } else if (!strcmp(s, "--plan")) {
            a->plan_only = 1;
        } else if (!strcmp(s, "--fsync")) {
            a->do_fsync = 1;
        } else if (!strcmp(s, "--progress")) {
            a->progress = 1;
        } else if (!strcmp(s, "--no-progress")) {
            a->progress = 0;
        } else if (!strcmp(s, "--shard")) {
            NEED("K/N");
            long k, n;
            const char *slash = strchr(val, '/');
            char kbuf[32];
            if (!slash || (size_t)(slash - val) >= sizeof kbuf) k = n = -1;
            else {
                snprintf(kbuf, sizeof kbuf, "%.*s", (int)(slash - val), val);
                if (parse_long(kbuf, 1, 1000000, &k) || parse_long(slash + 1, 1, 1000000, &n))
                    k = n = -1;
            }
            if (k < 1 || n < 1 || k > n) {
                if (loud) fprintf(stderr, "bpsim sweep: --shard %s: expected K/N with 1 <= K <= N "
                                  "(shard K of N)\n", val);
                return -1;
            }
            a->shard_k = (int)k;
            a->shard_n = (int)n;
        } else if (!strcmp(s, "--point")) {
            NEED("a point index");
            if (parse_long(val, 0, BP_SWEEP_MAX_POINTS - 1, &a->point)) {
                if (loud) fprintf(stderr, "bpsim sweep: --point %s: expected a point index "
                                  "(0-based, as in plan.csv)\n", val);
                return -1;
            }
        } else if (!strcmp(s, "-h") || !strcmp(s, "--help")) {
            a->help = 1;
        } else if (s[0] == '-' && s[1]) {
            if (loud) fprintf(stderr, "bpsim sweep: unknown option %s (see bpsim sweep --help)\n", s);
            return -1;
        } else if (!a->case_path) {
            a->case_path = s;
        } else {
            if (loud) fprintf(stderr, "bpsim sweep: unexpected argument %s (one case file per "
                              "sweep)\n", s);
            return -1;
        }
#undef NEED
    }
    if (a->help) return 0;
    if (!a->case_path) {
        if (loud) fprintf(stderr, "bpsim sweep: a case file is needed (see bpsim sweep --help)\n");
        return -1;
    }
    if ((a->shard_n > 0) + (a->point >= 0) + a->plan_only > 1) {
        if (loud) fprintf(stderr, "bpsim sweep: give at most one of --plan, --shard, --point\n");
        return -1;
    }
    return 0;
}

static int sweep_main(int argc, char **argv)
{
    int rank = bp_sweep_mpi_rank(), size = bp_sweep_mpi_size(), loud = rank == 0;
    sweep_args a;
    if (parse_sweep_args(argc, argv, &a, loud))
        return EXIT_BADINPUT;
    if (a.help) {
        if (loud) sweep_usage(stdout);
        return 0;
    }
    char err[2048] = "";
    bp_sweep_plan p;
    if (bp_sweep_plan_init(&p, a.case_path, a.n_set, a.set, a.n_vary, a.vary, a.modes_only,
                           err, sizeof err)) {
        if (loud) fprintf(stderr, "bpsim sweep: %s\n", err);
        return EXIT_BADINPUT;
    }
    char dir[1100];
    if (a.dir) snprintf(dir, sizeof dir, "%s", a.dir);
    else snprintf(dir, sizeof dir, "out/%s-sweep", p.case_name);
    bp_sweep_opts o = {.dir = dir, .jobs = a.jobs, .resume = a.resume,
                       .retry_failed = a.retry_failed, .keep_histories = a.keep_histories,
                       .do_fsync = a.do_fsync, .shard_k = a.shard_k, .shard_n = a.shard_n,
                       .only_point = a.point,
                       .progress = a.progress >= 0 ? a.progress : isatty(STDERR_FILENO)};
    int rc = 0;
    if (a.point >= p.n_points) {
        if (loud) fprintf(stderr, "bpsim sweep: --point %ld: the sweep has %ld points (0 to %ld)\n",
                          a.point, p.n_points, p.n_points - 1);
        rc = EXIT_BADINPUT;
        goto done;
    }
    if (a.plan_only) {
        if (rank == 0) {
            rc = bp_sweep_store_open(dir, &p, err, sizeof err);
            if (rc) fprintf(stderr, "bpsim sweep: %s\n", err);
            else printf("bpsim: sweep plan: %ld points (fingerprint %s) -> %s/plan.csv\n",
                        p.n_points, p.fingerprint, dir);
        }
        goto done;
    }
    bp_sweep_stats st;
    memset(&st, 0, sizeof st);
    long n_todo = 0, *todo = NULL;
    if (rank == 0) {
        rc = bp_sweep_store_open(dir, &p, err, sizeof err);
        if (!rc) {
            bp_sweep_store_clean(dir);
            todo = bp_sweep_todo(&p, &o, &n_todo, &st);
            if (!todo) {
                snprintf(err, sizeof err, "out of memory listing the points");
                rc = EXIT_IO;
            } else if (!a.resume && st.stored_before > 0 && a.shard_n == 0 && a.point < 0) {
                snprintf(err, sizeof err, "%s already holds %ld stored points of this sweep: add "
                         "--resume to continue it (--retry-failed also recomputes the failed "
                         "ones), or use another -o DIR", dir, st.stored_before);
                rc = EXIT_BADINPUT;
            }
        }
        if (rc) fprintf(stderr, "bpsim sweep: %s\n", err);
    }
    bp_sweep_mpi_bcast(&rc);
    if (rc) {
        free(todo);
        goto done;
    }
    int workers = size > 1 ? size - 1 : (o.jobs < n_todo ? o.jobs : (int)(n_todo ? n_todo : 1));
    rc = size > 1 ? bp_sweep_mpi_farm(&p, &o, todo, n_todo, &st, err, sizeof err)
                  : bp_sweep_run_pool(&p, &o, todo, n_todo, &st, err, sizeof err);
    free(todo);
    if (rank != 0)
        goto done;
    if (rc >= 128) {
        fprintf(stderr, "bpsim: sweep %s interrupted by signal %d (%s): %ld of %ld points are "
                "stored in %s/points; run the same command with --resume to continue\n",
                p.case_name, rc - 128, strsignal(rc - 128), st.skipped + st.run, st.selected, dir);
        goto done;
    }
    if (rc) {
        fprintf(stderr, "bpsim sweep: %s\n", err);
        goto done;
    }
    long failed = st.failed + st.skipped_failed;
    double rate = st.wall_s > 0 ? st.run / st.wall_s : 0.0;
    if (a.shard_n == 0 && a.point < 0) {
        const char *dirs[1] = {dir};
        long n_ok, n_failed, n_missing;
        int arc = bp_sweep_assemble(1, dirs, dir, 0, &n_ok, &n_failed, &n_missing, err,
                                    sizeof err);
        if (arc) {
            fprintf(stderr, "bpsim sweep: %s\n", err);
            rc = EXIT_IO;
            goto done;
        }
        failed = n_failed;
        fprintf(stderr, "bpsim: sweep %s: %ld points (%ld resumed, %ld run, %ld failed) in "
                "%.3g s, %.4g points/s on %d %s%s -> %s/sweep.csv\n", p.case_name, st.selected,
                st.skipped, st.run, failed, st.wall_s, rate, workers,
                size > 1 ? "MPI compute rank" : "worker", workers == 1 ? "" : "s", dir);
    } else if (a.shard_n) {
        fprintf(stderr, "bpsim: sweep %s shard %d/%d: %ld points (%ld resumed, %ld run, %ld "
                "failed) in %.3g s -> %s/points/ (join the shards with bpsim merge)\n",
                p.case_name, a.shard_k, a.shard_n, st.selected, st.skipped, st.run, failed,
                st.wall_s, dir);
    } else {
        fprintf(stderr, "bpsim: sweep %s point %ld: %s%s -> %s/points/p%08ld.csv\n",
                p.case_name, a.point, failed ? "failed" : "ok",
                st.skipped ? " (already stored)" : "", dir, a.point);
    }
    rc = failed ? EXIT_SOLVER : 0;
done:
    bp_sweep_plan_free(&p);
    return rc;
}

int bp_cmd_sweep(int argc, char **argv)
{
    bp_sweep_mpi_init();
    int rc = sweep_main(argc, argv);
    bp_sweep_mpi_finalize();
    return rc;
}

int bp_cmd_merge(int argc, char **argv)
{
    const char *out = NULL;
    int partial = 0, n = 0;
    const char **dirs = calloc((size_t)(argc > 0 ? argc : 1), sizeof(char *));
    if (!dirs) return EXIT_IO;
    for (int i = 0; i < argc; ++i) {
        if (!strcmp(argv[i], "-o") || !strcmp(argv[i], "--output")) {
            if (i + 1 >= argc) {
                fprintf(stderr, "bpsim merge: -o needs a directory\n");
                free(dirs);
                return EXIT_BADINPUT;
            }
            out = argv[++i];
        } else if (!strcmp(argv[i], "--partial")) {
            partial = 1;
        } else if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            printf("usage: bpsim merge [-o OUT] [--partial] DIR...\n"
                   "  joins the points stored by the shards of one sweep (DIR/points/) into\n"
                   "  OUT/sweep.csv in point order (OUT defaults to the first DIR; it also\n"
                   "  receives the plan and the point files).  Missing points are an error\n"
                   "  unless --partial.  Exit: 0 all ok, 2 bad input or points missing, 3 some\n"
                   "  point failed, 4 output not written.\n");
            free(dirs);
            return 0;
        } else if (argv[i][0] == '-' && argv[i][1]) {
            fprintf(stderr, "bpsim merge: unknown option %s (see bpsim merge --help)\n", argv[i]);
            free(dirs);
            return EXIT_BADINPUT;
        } else {
            dirs[n++] = argv[i];
        }
    }
    if (!n) {
        fprintf(stderr, "bpsim merge: give the sweep directories to join (bpsim merge [-o OUT] "
                "DIR...)\n");
        free(dirs);
        return EXIT_BADINPUT;
    }
    if (!out) out = dirs[0];
    char err[2048] = "";
    long n_ok, n_failed, n_missing;
    double t0 = bp_sweep_now_s();
    int rc = bp_sweep_assemble(n, dirs, out, partial, &n_ok, &n_failed, &n_missing, err,
                               sizeof err);
    free(dirs);
    if (rc) {
        fprintf(stderr, "bpsim merge: %s\n", err);
        return rc;
    }
    fprintf(stderr, "bpsim: merged %ld points (%ld ok, %ld failed%s) from %d director%s in "
            "%.3g s -> %s/sweep.csv\n", n_ok + n_failed, n_ok, n_failed,
            n_missing ? ", some missing: partial" : "", n, n == 1 ? "y" : "ies",
            bp_sweep_now_s() - t0, out);
    return n_failed ? EXIT_SOLVER : 0;
}
