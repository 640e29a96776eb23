/* cli.h - the command layer of bpsim (private to src/cli/ and src/cli/main.c; docs/cli.md).
 *
 * Every subcommand is one file in src/cli/ that exports one `const cli_command`
 * descriptor: its name, its synopsis, its option table and its function.  main.c keeps
 * the list of descriptors; one option parser (opt.c) reads every subcommand's command
 * line from its table, so the spelling is the same everywhere:
 *   --name VALUE and --name=VALUE; -x VALUE and -xVALUE for the one-letter aliases;
 *   -o/--output DIR, -s/--set K=V (repeatable), -h/--help in every subcommand that has
 *   them; `--` ends the options; an option the table does not list is an error (exit 2).
 *
 * Adding an option is one line in the subcommand's table, e.g. in modes.c
 *     CLI_NUM("gravity", 0, modes_args, g_m_s2, "G", 0, 0, 100, "gravity (m/s^2)"),
 * plus the field in that file's args struct (and a row in docs/cli.md).
 *
 * Exit statuses are chosen here only (cli_exit): library functions return their status
 * (0, 2 bad input, 3 solver, 4 I/O, < 0 out of memory) and the subcommand maps it. */
#ifndef BPSIM_CLI_H
#define BPSIM_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "io/case.h"

/* The exit statuses of bpsim (docs/cli.md, "Exit status"). */
enum {
    CLI_EXIT_OK = 0,
    CLI_EXIT_BADINPUT = 2,  /* case file, --set, command line                            */
    CLI_EXIT_SOLVER = 3,    /* the solver failed (or, compare / sweep: some variant/point) */
    CLI_EXIT_IO = 4,        /* an output (a file or stdout) could not be written        */
    CLI_EXIT_NOMEM = 5      /* out of memory                                            */
};

/* The exit status for a library status (0, 2, 3, 4, or < 0 for out of memory). */
int cli_exit(int status);

/* --- the option table ---------------------------------------------------------- */

typedef enum {
    CLI_K_FLAG,     /* --name: *(int *)field = ival                                     */
    CLI_K_STR,      /* --name VALUE: *(const char **)field = VALUE                      */
    CLI_K_LIST,     /* repeatable --name VALUE: appended to (const char **)field[max],
                       the count in the int at count_off                                */
    CLI_K_INT,      /* --name N: an integer in [lo, hi] into *(int *)field              */
    CLI_K_LONG,     /* --name N: an integer in [lo, hi] into *(long *)field             */
    CLI_K_NUM,      /* --name X: a finite number in [lo, hi] ((lo, hi] when ival = 1)
                       into *(double *)field                                            */
    CLI_K_HELP      /* -h, --help: print the subcommand's help on stdout, exit 0        */
} cli_kind;

typedef struct {
    const char *name;       /* long name without the leading "--"                      */
    char short_name;        /* one-letter alias ('o' for -o) or 0                       */
    cli_kind kind;
    size_t off;             /* offset of the field in the subcommand's args struct     */
    size_t count_off;       /* CLI_K_LIST: offset of the int count                      */
    int ival;               /* CLI_K_FLAG: value stored; CLI_K_LIST: capacity;
                               CLI_K_NUM: 1 when lo is excluded                          */
    double lo, hi;          /* CLI_K_INT / LONG / NUM: allowed range                     */
    const char *metavar;    /* what the value is, in messages and help ("DIR")          */
    const char *help;       /* one line for --help and docs/cli.md                      */
} cli_opt;

#define CLI_FLAG(name, sh, T, field, val, help) \
    {name, sh, CLI_K_FLAG, offsetof(T, field), 0, val, 0, 0, NULL, help}
#define CLI_STR(name, sh, T, field, metavar, help) \
    {name, sh, CLI_K_STR, offsetof(T, field), 0, 0, 0, 0, metavar, help}
#define CLI_LIST(name, sh, T, field, count, max, metavar, help) \
    {name, sh, CLI_K_LIST, offsetof(T, field), offsetof(T, count), max, 0, 0, metavar, help}
#define CLI_INT(name, sh, T, field, metavar, lo, hi, help) \
    {name, sh, CLI_K_INT, offsetof(T, field), 0, 0, lo, hi, metavar, help}
#define CLI_LONG(name, sh, T, field, metavar, lo, hi, help) \
    {name, sh, CLI_K_LONG, offsetof(T, field), 0, 0, lo, hi, metavar, help}
#define CLI_NUM(name, sh, T, field, metavar, lo_open, lo, hi, help) \
    {name, sh, CLI_K_NUM, offsetof(T, field), 0, lo_open, lo, hi, metavar, help}
#define CLI_HELP_OPT {"help", 'h', CLI_K_HELP, 0, 0, 0, 0, 0, NULL, "this help"}
/* the options every case-reading subcommand spells the same way */
#define CLI_OUTPUT(T, field, help) CLI_STR("output", 'o', T, field, "DIR", help)
#define CLI_SET(T, field, count) \
    CLI_LIST("set", 's', T, field, count, BP_MAX_SET, "S.K=V", \
             "override a case-file key (repeatable; applied in order)")
#define CLI_END {NULL, 0, CLI_K_FLAG, 0, 0, 0, 0, 0, NULL, NULL}

/* One subcommand. */
typedef struct cli_command {
    const char *name;
    const char *synopsis;   /* usage lines after "bpsim NAME ", '\n'-separated          */
    const char *summary;    /* what it does, for `bpsim help`                            */
    const char *notes;      /* text after the option list in NAME --help, or NULL        */
    const cli_opt *opts;    /* terminated by CLI_END                                     */
    int min_pos, max_pos;   /* number of positional arguments (max -1: any)              */
    const char *pos_name;   /* what they are, in messages ("a case file")               */
    int (*run)(const struct cli_command *cmd, int npos, char **pos, void *args);
    size_t args_size;       /* the args struct, zeroed, then init(args) if not NULL      */
    void (*init)(void *args);
    /* optional: called before parsing, returns 1 when this process reports errors (0
     * on the MPI compute ranks of a sweep); end() after the run */
    int (*begin)(void);
    void (*end)(void);
    /* 1: SIGINT / SIGTERM / SIGHUP while the outputs are written remove the temporaries
     * and end the process with 128 + signal (table.h: bp_outset_catch_signals) */
    int catch_signals;
} cli_command;

/* Parse argv (without the subcommand) into args and run the subcommand: the whole
 * life of one `bpsim NAME ...`.  Returns the exit status. */
int cli_main(const cli_command *cmd, int argc, char **argv);

/* Parse only (opt.c); positionals are moved to the front of argv, *npos counts them.
 * Returns 0, 1 (--help was given) or -1 with the message in err. */
int cli_parse(const cli_command *cmd, int argc, char **argv, void *args, int *npos,
              char *err, size_t errlen);
/* NAME --help (on out). */
void cli_print_help(const cli_command *cmd, FILE *out);
/* `bpsim help`: every subcommand's synopsis and summary. */
void cli_print_overview(FILE *out);
/* `bpsim help --man`: the manual page bpsim(1) in roff (man.c).  Returns 0, or -1 when
 * it could not be written. */
int cli_print_man(FILE *out);

/* One BLAS thread (blas_threads.c): when OPENBLAS_NUM_THREADS is not 1, set it and
 * execute /proc/self/exe again with the same argv (returns only when that fails). */
void cli_one_blas_thread(char **argv);

/* The registry (main.c): every subcommand, NULL-terminated. */
extern const cli_command *const cli_commands[];

/* The subcommands (one file each). */
extern const cli_command cli_cmd_run, cli_cmd_modes, cli_cmd_compare, cli_cmd_sweep,
    cli_cmd_merge, cli_cmd_converge, cli_cmd_keys, cli_cmd_version;

/* --- helpers shared by the subcommands ------------------------------------------ */

/* Load and validate a case (file + --set overrides); on failure print "bpsim CMD: " and
 * the error on stderr.  Returns 0 or CLI_EXIT_BADINPUT. */
int cli_load_case(const char *cmd, const char *path, int n_set, const char *const *set,
                  int modes_only, bp_case *c);
/* Standard output is checked like every other output: cli_stdout_init() at start-up,
 * cli_close_stdout() at the end flushes and closes it; a failed write (a full disk, a
 * closed stdout) is reported with its reason and turns an exit status of 0 into
 * CLI_EXIT_IO.  EPIPE (the reader left, `| head` with SIGPIPE ignored) is not an error;
 * with SIGPIPE at its default the process ends silently as usual. */
void cli_stdout_init(void);
int cli_close_stdout(const char *cmd, int rc);
/* The command committed its outputs into dir (copied): a failed stdout then says that
 * DIR/ was written and only standard output failed (still exit 4: no write is silent). */
void cli_note_written(const char *dir);
/* "point" or "points" for n: counts in messages read "1 point", "2 points". */
#define CLI_PL(n, word) ((n) == 1 ? word : word "s")

/* "bpsim CMD: out of memory" on stderr; returns CLI_EXIT_NOMEM. */
int cli_nomem(const char *cmd);

#endif
