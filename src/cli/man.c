/* man.c - the manual page bpsim(1), `bpsim help --man`: generated from the same tables
 * as `bpsim help CMD` (each subcommand's descriptor and option table) and `bpsim keys`
 * (the key table of src/io/case.c).  Each subcommand's section and the key list are that
 * text verbatim in no-fill blocks, escaped for roff, so that tests/test_man.sh can check
 * them equal to the command line's own output. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bpsim/bpsim.h"
#include "cli/cli.h"

/* text as roff no-fill lines: \ -> \e, - -> \-, a leading . or ' guarded by \& */
static void roff_block(FILE *out, const char *text, size_t len)
{
    fputs(".nf\n", out);
    int bol = 1;
    for (size_t i = 0; i < len; ++i) {
        char ch = text[i];
        if (bol && (ch == '.' || ch == '\''))
            fputs("\\&", out);
        if (ch == '\\') fputs("\\e", out);
        else if (ch == '-') fputs("\\-", out);
        else fputc(ch, out);
        bol = ch == '\n';
    }
    if (!bol) fputc('\n', out);
    fputs(".fi\n", out);
}

/* what print(arg, stream) writes, as a roff block */
static int block_of(FILE *out, void (*print)(const void *, FILE *), const void *arg)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *mem = open_memstream(&buf, &len);
    if (!mem) return -1;
    print(arg, mem);
    if (fclose(mem)) { free(buf); return -1; }
    roff_block(out, buf, len);
    free(buf);
    return 0;
}

static void print_help(const void *cmd, FILE *out) { cli_print_help(cmd, out); }
static void print_keys(const void *unused, FILE *out)
{
    (void)unused;
    bp_case_print_keys(out, 0);
}

static const char *const man_head =
    ".SH NAME\n"
    "bpsim \\- transient dynamics of a beam carrying a pendulum on an elastic cable\n"
    ".SH SYNOPSIS\n"
    ".B bpsim\n"
    ".I command\n"
    "[\\fIoptions\\fR]\n"
    ".br\n"
    ".B bpsim help\n"
    "[\\fIcommand\\fR]\n"
    ".SH DESCRIPTION\n"
    "bpsim integrates the truncated modal equations of a vertical cantilever beam carrying a\n"
    "pendulum on an elastic cable, driven by a moving support (El\\-Raheb 2007), with\n"
    "SUNDIALS CVODE or the closed form of the linear model.  A case file (INI) describes\n"
    "the problem; every key is listed under CASE\\-FILE KEYS.  Each command below is\n"
    "printed as \\fBbpsim help\\fR \\fIcommand\\fR prints it.\n"
    ".SH COMMANDS\n";

static const char *const man_tail =
    ".SH EXIT STATUS\n"
    "0 success; 2 bad input (the message names the file, line, key, value and the allowed\n"
    "range); 3 solver failure (the solver flag, the time reached and the key to change;\n"
    "compare and sweep: some variant or point failed); 4 an output could not be written;\n"
    "5 out of memory; 128+N ended by signal N.  A failed run writes nothing.\n"
    ".SH ENVIRONMENT\n"
    ".TP\n"
    ".B BPSIM_SCRIPTS\n"
    "directory of the plot scripts (default: the executable's ../libexec/bpsim, or its\n"
    "\\&../scripts in the build tree)\n"
    ".TP\n"
    ".B BPSIM_SWEEP_REUSE, BPSIM_SWEEP_STATS\n"
    "worker reuse in sweeps and its counts (share/doc/bpsim/batch.md)\n"
    ".SH FILES\n"
    "share/bpsim/cases/*.ini (the shipped cases), share/doc/bpsim/ (the manual),\n"
    "include/bpsim/bpsim.h and lib/libbpsim.so (the C library), lib/pkgconfig/bpsim.pc\n"
    ".SH SEE ALSO\n"
    ".BR gnuplot (1),\n"
    ".BR pkg\\-config (1)\n";

int cli_print_man(FILE *out)
{
    fprintf(out, ".TH BPSIM 1 \"\" \"bpsim %s\" \"User Commands\"\n", BPSIM_VERSION);
    fputs(man_head, out);
    for (const cli_command *const *c = cli_commands; *c; ++c) {
        fprintf(out, ".SS %s\n", (*c)->name);
        if (block_of(out, print_help, *c)) return -1;
    }
    fputs(".SH CASE\\-FILE KEYS\n", out);
    if (block_of(out, print_keys, NULL)) return -1;
    fputs(man_tail, out);
    return fflush(out) || ferror(out) ? -1 : 0;
}
