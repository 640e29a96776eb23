/* modes.c - `bpsim modes`: the eigensets without a time integration (docs/cli.md):
 * the beam-pendulum modes of a case (table on stdout; DIR/modes.csv, DIR/shapes.csv),
 * the cable + tip-mass modes (--cable, docs/models.md §4), the coupled beam-cable
 * extensional modes (--axial, §5) and the nondimensional sweep of paper Fig. 3 (--kappa-o,
 * --mu-r: DIR/modes_sweep.csv). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "modes/axialmodes.h"
#include "modes/cablemodes.h"
#include "modes/flexmodes.h"
#include "modes/modetable.h"
#include "io/table.h"
#include "cli/cli.h"

typedef struct {
    const char *out_dir, *kappa_spec, *gravity;
    double mu_r, lc_over_lb;
    int n_modes, n_set, cable, axial;
    const char *set[BP_MAX_SET];
} modes_args;

static const cli_opt modes_opts[] = {
    CLI_OUTPUT(modes_args, out_dir, "also write the tables into DIR (CSV)"),
    CLI_SET(modes_args, set, n_set),
    CLI_INT("modes", 0, modes_args, n_modes, "K", 1, 5000,
            "number of modes, as the key of the eigenset: model.flex_modes (1 to 200), with "
            "--cable cable.modes, with --axial axial.modes (1 to 5000); default the case's"),
    CLI_FLAG("cable", 0, modes_args, cable, 1, "the cable + tip-mass eigenset"),
    CLI_FLAG("axial", 0, modes_args, axial, 1, "the coupled beam-cable extensional eigenset"),
    CLI_STR("kappa-o", 0, modes_args, kappa_spec, "A:B:N",
            "nondimensional sweep of kappa_o over N points from A to B (paper Fig. 3)"),
    CLI_NUM("mu-r", 0, modes_args, mu_r, "M", 1, 0, INFINITY,
            "mass ratio mu_r of the --kappa-o sweep"),
    CLI_STR("gravity", 0, modes_args, gravity, "none|hanging|standing",
            "the beam's own weight in the --kappa-o sweep (default none: the paper's "
            "two-parameter problem; docs/gravity.md)"),
    CLI_NUM("lc-over-lb", 0, modes_args, lc_over_lb, "R", 1, 0, 1e4,
            "cable-to-beam length ratio lc/lb of the --kappa-o sweep with gravity "
            "(default 1; gamma = kappa_o^4 R)"),
    CLI_HELP_OPT,
    CLI_END
};

static void modes_init(void *args)
{
    ((modes_args *)args)->mu_r = NAN;
    ((modes_args *)args)->lc_over_lb = NAN;
}

static int parse_range(const char *spec, double *a, double *b, int *n)
{
    char tail;
    if (sscanf(spec, "%lf:%lf:%d%c", a, b, n, &tail) != 3 || !(*a > 0) || !(*b >= *a) ||
        *n < 1 || *n > 1000000 || !isfinite(*b))
        return -1;
    return 0;
}

/* A table whose columns are named fixed[0..n_fixed), then
 * stem[q]_k for k = 1..n_per and each of the n_stem stems.  Returns 0 or -1 (memory). */
static int table_named(bp_table *t, int n_fixed, const char *const *fixed, int n_stem,
                       const char *const *stem, int n_per)
{
    int nc = n_fixed + n_stem * n_per;
    const char **names = calloc((size_t)nc, sizeof *names);
    char (*buf)[48] = calloc((size_t)nc, sizeof *buf);
    int rc = -1;
    if (names && buf) {
        for (int i = 0; i < n_fixed; ++i) names[i] = fixed[i];
        for (int k = 0; k < n_per; ++k)
            for (int q = 0; q < n_stem; ++q) {
                int i = n_fixed + n_stem * k + q;
                snprintf(buf[i], sizeof buf[i], "%s_%d", stem[q], k + 1);
                names[i] = buf[i];
            }
        rc = bp_table_init(t, nc, names);
    } else {
        memset(t, 0, sizeof *t);
    }
    free(names);
    free(buf);
    return rc;
}

/* Write the tables t[0..n) as DIR/name[k] atomically (one output set); returns 0 or
 * CLI_EXIT_IO. */
static int write_tables(int n, const bp_table *const *t, const char *dir,
                        const char *const *name)
{
    char err[1024];
    bp_outset o;
    int bad = bp_outset_open(&o, dir, NULL, err, sizeof err);
    for (int k = 0; k < n && !bad; ++k)
        bad = bp_outset_table(&o, name[k], t[k], err, sizeof err);
    if (bad || bp_outset_commit(&o, err, sizeof err)) {
        bp_outset_abort(&o);
        fprintf(stderr, "bpsim: %s\n", err);
        return CLI_EXIT_IO;
    }
    cli_note_written(dir);
    return 0;
}

static int write_table(const bp_table *t, const char *dir, const char *name)
{
    return write_tables(1, &t, dir, &name);
}

/* The --kappa-o sweep's rows into t, with gravity grav and lc/lb = ratio (docs/gravity.md
 * §1); returns 0, CLI_EXIT_BADINPUT (a standing beam buckles), CLI_EXIT_SOLVER or
 * CLI_EXIT_NOMEM. */
static int sweep_rows(bp_table *t, double k0, double k1, int np, double mu_r, int nm,
                      int grav, double ratio)
{
    double *row = calloc((size_t)t->ncols, sizeof(double));
    if (!row)
        return cli_nomem("modes");
    int rc = 0;
    for (int i = 0; i < np && !rc; ++i) {
        double ko = np == 1 ? k0 : k0 + (k1 - k0) * i / (np - 1);
        bp_flexmodes *m;
        bp_flex_params fp;
        bp_flex_params_nd_gravity(ko, mu_r, ratio, grav, &fp);
        int mrc = bp_flexmodes_create(&fp, nm, &m);
        if (mrc == -2) {
            double gam = pow(ko, 4.0) * ratio;
            fprintf(stderr, "bpsim: --gravity standing: the beam buckles under its own weight "
                    "and the pendulum's at kappa_o = %g (gamma = %g, tip load %g); keep "
                    "kappa_o below that point\n", ko, gam, gam / mu_r);
            rc = CLI_EXIT_BADINPUT;
            break;
        }
        if (mrc) {
            fprintf(stderr, "bpsim: modes failed at kappa_o = %g\n", ko);
            rc = CLI_EXIT_SOLVER;
            break;
        }
        row[0] = ko;
        row[1] = mu_r;
        for (int j = 0; j < nm; ++j) {
            double mr[BP_MODETABLE_FLEX_COLS];
            bp_modetable_flex_row(m, j, mr);
            memcpy(row + 2 + 4 * j, mr + 2, 4 * sizeof(double));
        }
        bp_flexmodes_free(m);
        if (bp_table_add_row(t, row))
            rc = cli_nomem("modes");
    }
    free(row);
    return rc;
}

static int cmd_modes_sweep(const modes_args *a)
{
    double k0, k1;
    int np;
    if (parse_range(a->kappa_spec, &k0, &k1, &np) || k0 < 0.01 || k1 > 100) {
        fprintf(stderr, "bpsim: --kappa-o %s: expected A:B:N with 0.01 <= A <= B <= 100, "
                "N >= 1\n", a->kappa_spec);
        return CLI_EXIT_BADINPUT;
    }
    if (!isfinite(a->mu_r)) {
        fprintf(stderr, "bpsim: --kappa-o needs --mu-r M\n");
        return CLI_EXIT_BADINPUT;
    }
    int grav = BP_GRAVITY_NONE;
    if (a->gravity) {
        for (grav = BP_GRAVITY_STANDING; grav >= 0; --grav)
            if (!strcmp(a->gravity, bp_gravity_name(grav)))
                break;
        if (grav < 0) {
            fprintf(stderr, "bpsim: --gravity %s: expected none, hanging or standing\n",
                    a->gravity);
            return CLI_EXIT_BADINPUT;
        }
    }
    double ratio = isfinite(a->lc_over_lb) ? a->lc_over_lb : 1.0;
    int nm = a->n_modes ? a->n_modes : 3;
    if (nm > 200) {
        fprintf(stderr, "bpsim modes: --modes %d: out of range for the flexural modes of the "
                "--kappa-o sweep (allowed: [1, 200], as model.flex_modes)\n", nm);
        return CLI_EXIT_BADINPUT;
    }
    static const char *const fixed[] = {"kappa_o", "mu_r"};
    static const char *const stem[] = {"w_tilde", "kappa_over_pi", "wL_over_wmx",
                                       "log10_yp_over_wmx"};
    bp_table t;
    int rc = table_named(&t, 2, fixed, 4, stem, nm) ? cli_nomem("modes")
                                                     : sweep_rows(&t, k0, k1, np, a->mu_r, nm,
                                                                  grav, ratio);
    if (!rc) {
        const char *dir = a->out_dir ? a->out_dir : "out/modes-sweep";
        rc = write_table(&t, dir, "modes_sweep.csv");
        if (!rc)
            printf("bpsim: %d %s, mu_r = %g, %d %s -> %s/modes_sweep.csv\n", np,
                   CLI_PL(np, "point"), a->mu_r, nm, CLI_PL(nm, "mode"), dir);
    }
    bp_table_free(&t);
    return rc;
}

/* A table of modetable.c (rc: its return) or the exit status of its failure. */
static int table_status(int rc, const char *err)
{
    if (rc < 0)
        return cli_nomem("modes");
    if (rc)
        fprintf(stderr, "bpsim: %s\n", err);
    return cli_exit(rc);
}

/* bpsim modes CASE --cable: the cable + tip-mass eigenset (docs/models.md §4). */
static int cmd_modes_cable(const modes_args *a, const bp_case *c)
{
    bp_table t;
    bp_cablemodes *m = NULL;
    char err[1024];
    memset(&t, 0, sizeof t);
    int rc = table_status(bp_modetable_cable(c, 0, &t, &m, err, sizeof err), err);
    if (!rc) {
        printf("# cable modes of %s: rho_c Ac lc/mp = %.6g, c = %.6g m/s, N_cbj %s\n", c->name,
               m->mass_ratio, m->wave_speed_m_s,
               c->paper_projection ? "as printed (no mass term)" : "corrected (with mp)");
        printf("%4s %14s %12s %12s %14s\n", "mode", "omega_rad_s", "k_lc", "Njj_kg", "Nbj_s2");
        for (long j = 0; j < t.nrows; ++j)
            printf("%4ld %14.8g %12.8f %12.6g %14.6g\n", j + 1, bp_table_at(&t, j, 1),
                   bp_table_at(&t, j, 2), bp_table_at(&t, j, 3), bp_table_at(&t, j, 4));
        rc = a->out_dir ? write_table(&t, a->out_dir, "cable_modes.csv") : 0;
    }
    bp_table_free(&t);
    if (m)
        bp_cablemodes_free(m);
    return rc;
}

/* bpsim modes CASE --axial: the coupled beam-cable extensional eigenset (docs/models.md §5). */
static int cmd_modes_axial(const modes_args *a, const bp_case *c)
{
    bp_table t;
    bp_axialmodes *m = NULL;
    char err[1024];
    memset(&t, 0, sizeof t);
    int rc = table_status(bp_modetable_axial(c, 0, &t, &m, err, sizeof err), err);
    if (!rc) {
        printf("# coupled beam-cable extensional modes of %s: EbAb = %.6g N, N_ebj %s\n",
               c->name, m->bar_EA_N,
               c->paper_projection ? "as printed (no mass term)" : "corrected (with mp)");
        printf("%4s %14s %12s %14s %12s\n", "mode", "omega_rad_s", "Njj_kg", "Nbj_s2",
               "bar_share");
        for (long j = 0; j < t.nrows; ++j)
            printf("%4ld %14.8g %12.6g %14.6g %12.4f\n", j + 1, bp_table_at(&t, j, 1),
                   bp_table_at(&t, j, 2), bp_table_at(&t, j, 3), m->bar_mass_fraction[j]);
        rc = a->out_dir ? write_table(&t, a->out_dir, "axial_modes.csv") : 0;
    }
    bp_table_free(&t);
    if (m)
        bp_axialmodes_free(m);
    return rc;
}

static void print_flex(const bp_case *c, const bp_flexmodes *m, const bp_table *t)
{
    printf("# beam-pendulum modes of %s: kappa_o = %.6g, mu_r = %.6g, omega_o = %.6g rad/s%s\n",
           c->name, m->kappa_o, m->mu_r, m->omega_o_rad_s,
           c->nondimensional ? " (nondimensional: lb = mb = omega_o = 1, N in units of mb lb)"
                             : "");
    printf("# gravity = %s: gamma = mb g lb^3/EbIb = %.6g, tip load mp g lb^2/EbIb = %.6g "
           "(docs/gravity.md)\n", bp_gravity_name(c->gravity), m->gamma, m->tip_load);
    printf("%4s %14s %11s %13s %11s %17s %12s %12s\n", "mode", "omega_rad_s", "w_tilde",
           "kappa_over_pi", "wL_over_wmx", "log10_yp_over_wmx", "Njj_kg", "Nbj_kg");
    for (long j = 0; j < t->nrows; ++j) {
        const double *r = t->data + j * t->ncols;
        printf("%4ld %14.8g %11.6f %13.6f %11.6f %17.6f %12.6g %12.6g\n", j + 1, r[1], r[2],
               r[3], r[4], r[5], r[6], r[7]);
    }
}

/* bpsim modes CASE: the beam-pendulum eigenset (docs/models.md §2), its tables from
 * modetable.c (the same as the public interface's bpsim_modes). */
static int cmd_modes_flex(const modes_args *a, const bp_case *c)
{
    bp_flexmodes *m = NULL;
    bp_table t, sh;
    char err[1024];
    memset(&t, 0, sizeof t);
    memset(&sh, 0, sizeof sh);
    int rc = table_status(bp_modetable_flex(c, 0, &t, a->out_dir ? &sh : NULL, &m,
                                            err, sizeof err), err);
    if (!rc) {
        print_flex(c, m, &t);
        static const char *const names[] = {"modes.csv", "shapes.csv"};
        const bp_table *tabs[] = {&t, &sh};
        rc = a->out_dir ? write_tables(2, tabs, a->out_dir, names) : 0;
    }
    bp_table_free(&sh);
    bp_table_free(&t);
    if (m)
        bp_flexmodes_free(m);
    return rc;
}

/* Load the case with --modes K applied as the key of the eigenset asked for (its range
 * is the key's: model.flex_modes [1, 200], cable.modes and axial.modes [1, 5000]). */
static int load_modes_case(const modes_args *a, const char *path, bp_case *c)
{
    const char *key = a->cable ? "cable.modes" : a->axial ? "axial.modes" : "model.flex_modes";
    const char **sets = calloc((size_t)a->n_set + 1, sizeof *sets);
    if (!sets)
        return cli_nomem("modes");
    char modes_set[64];
    int n = a->n_set;
    memcpy(sets, a->set, (size_t)n * sizeof *sets);
    if (a->n_modes) {
        snprintf(modes_set, sizeof modes_set, "%s=%d", key, a->n_modes);
        sets[n++] = modes_set;
    }
    bp_case_error err;
    int rc = bp_case_load(path, n, sets, 1, c, &err);
    free(sets);
    if (rc) {
        if (a->n_modes && !strcmp(err.file, "--set") && !strcmp(err.key, key))
            snprintf(err.file, sizeof err.file, "--modes");
        fprintf(stderr, "bpsim modes: ");
        bp_case_error_print(&err, stderr);
        return CLI_EXIT_BADINPUT;
    }
    return 0;
}

static int modes_main(const cli_command *cmd, int npos, char **pos, void *args)
{
    (void)cmd;
    const modes_args *a = args;
    if (a->cable && a->axial) {
        fprintf(stderr, "bpsim modes: give one of --cable, --axial\n");
        return CLI_EXIT_BADINPUT;
    }
    if (a->kappa_spec) {
        if (npos > 0 || a->cable || a->axial || a->n_set) {
            fprintf(stderr, "bpsim modes: --kappa-o is the nondimensional sweep: it takes no "
                    "case file, --set, --cable or --axial\n");
            return CLI_EXIT_BADINPUT;
        }
        return cmd_modes_sweep(a);
    }
    if (npos < 1) {
        fprintf(stderr, "bpsim modes: a case file is needed, or --kappa-o A:B:N --mu-r M "
                "(see bpsim modes --help)\n");
        return CLI_EXIT_BADINPUT;
    }
    if (a->gravity || isfinite(a->lc_over_lb)) {
        fprintf(stderr, "bpsim modes: --gravity and --lc-over-lb belong to the --kappa-o sweep; "
                "a case file sets beam.gravity (--set beam.gravity=...)\n");
        return CLI_EXIT_BADINPUT;
    }
    bp_case c;
    int rc = load_modes_case(a, pos[0], &c);
    if (rc)
        return rc;
    if (a->cable)
        return cmd_modes_cable(a, &c);
    if (a->axial)
        return cmd_modes_axial(a, &c);
    return cmd_modes_flex(a, &c);
}

const cli_command cli_cmd_modes = {
    .name = "modes",
    .synopsis = "CASE [--set S.K=V]... [--modes K] [-o DIR]\n"
                "CASE --cable | --axial [--modes K] [-o DIR]\n"
                "--kappa-o A:B:N --mu-r M [--gravity G] [--lc-over-lb R] [--modes K] [-o DIR]",
    .summary = "beam-pendulum eigenset: table on stdout; DIR/modes.csv, DIR/shapes.csv;\n"
               "--cable: cable + tip-mass modes (DIR/cable_modes.csv); --axial: coupled\n"
               "beam-cable extensional modes (DIR/axial_modes.csv); --kappa-o: the\n"
               "nondimensional sweep of paper Fig. 3 (DIR/modes_sweep.csv)",
    .opts = modes_opts,
    .min_pos = 0, .max_pos = 1, .pos_name = "a case file",
    .run = modes_main,
    .catch_signals = 1,
    .args_size = sizeof(modes_args),
    .init = modes_init,
};
