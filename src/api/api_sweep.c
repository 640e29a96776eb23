/* api_sweep.c - bpsim_sweep (bpsim.h): `bpsim sweep CASE --vary ... -o DIR [--resume]`
 * through the same plan, store, fork pool and assembly (sweep.h, docs/batch.md). */
#include <stdio.h>
#include "io/status.h"
#include <stdlib.h>
#include <unistd.h>

#include "api/apitable.h"
#include "batch/sweep.h"

/* Open the store, list the points to compute (refusing to overwrite another run's points
 * without resume, as the command line does) and run them on the pool. */
static int sweep_points(const bp_sweep_plan *p, const bp_sweep_opts *o, char *err,
                        size_t errlen)
{
    int rc = bp_sweep_store_open(o->dir, p, err, errlen);
    if (rc)
        return rc;
    bp_sweep_store_clean(o->dir);
    bp_sweep_stats st = {0};
    long n_todo = 0, *todo = bp_sweep_todo(p, o, &n_todo, &st);
    if (!todo) {
        snprintf(err, errlen, "out of memory listing the points");
        return BP_ERR_IO;
    }
    if (!o->resume && st.stored_before > 0) {
        snprintf(err, errlen, "%s already holds %ld stored points of this sweep: add "
                 "--resume to continue it (--retry-failed also recomputes the failed ones), "
                 "or use another -o DIR", o->dir, st.stored_before);
        rc = 2;
    } else {
        rc = bp_sweep_run_pool(p, o, todo, n_todo, &st, err, errlen);
        if (rc >= 128)
            snprintf(err, errlen, "sweep %s interrupted by signal %d: %ld of %ld points are "
                     "stored in %s/points; resume to continue", p->case_name, rc - 128,
                     st.skipped + st.run, st.selected, o->dir);
    }
    free(todo);
    return rc;
}

static bpsim_status code_status(int rc)
{
    return rc == 2 ? BPSIM_ERR_INPUT : rc == 3 ? BPSIM_ERR_SOLVER : BPSIM_ERR_IO;
}

bpsim_status bpsim_sweep(const char *case_path, int n_set, const char *const *set,
                         int n_vary, const char *const *vary, const bpsim_sweep_opts *so,
                         const char *dir, bpsim_error *err)
{
    if (!case_path || (n_set && !set) || (n_vary && !vary) || n_set < 0 || n_vary < 0)
        return bp_api_fail(err, BPSIM_ERR_USAGE, "bpsim_sweep: bad arguments");
    bpsim_sweep_opts d = {0};
    if (!so)
        so = &d;
    char msg[2048] = "";
    bp_sweep_plan p;
    if (bp_sweep_plan_init(&p, case_path, n_set, set, n_vary, vary, so->modes_only, msg,
                           sizeof msg))
        return bp_api_fail(err, BPSIM_ERR_INPUT, "%s", msg);
    char where[1100];
    if (dir) snprintf(where, sizeof where, "%s", dir);
    else snprintf(where, sizeof where, "out/%s-sweep", p.case_name);
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    bp_sweep_opts o = {.dir = where, .jobs = so->jobs > 0 ? so->jobs : ncpu > 0 ? (int)ncpu : 1,
                       .resume = so->resume, .keep_histories = so->keep_histories,
                       .only_point = -1, .progress = so->progress};
    /* a whole sweep owns DIR, as on the command line; the lock ends with this call */
    int lock_fd;
    int rc = bp_sweep_store_lock_fd(where, 0, 1, &lock_fd, msg, sizeof msg);
    if (!rc)
        rc = sweep_points(&p, &o, msg, sizeof msg);
    long n_ok = 0, n_failed = 0, n_missing = 0;
    const char *dirs[1] = {where};
    if (!rc && bp_sweep_assemble(1, dirs, where, 0, &n_ok, &n_failed, &n_missing, msg,
                                 sizeof msg))
        rc = 4;
    if (lock_fd >= 0)
        close(lock_fd);
    bp_sweep_plan_free(&p);
    if (rc)
        return bp_api_fail(err, code_status(rc), "%s", msg);
    if (n_failed)
        return bp_api_fail(err, BPSIM_ERR_SOLVER, "sweep %s: %ld of %ld points failed (their "
                           "rows in %s/sweep.csv say why)", case_path, n_failed,
                           n_ok + n_failed, where);
    return BPSIM_OK;
}
