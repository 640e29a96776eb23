/* opt.c - the one option parser of every subcommand, driven by its cli_opt table
 * (cli.h), and the help text generated from the same table (docs/cli.md). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "io/safefs.h"
#include "cli/cli.h"

static void *field(void *args, size_t off) { return (char *)args + off; }

static int takes_value(const cli_opt *o)
{
    return o->kind != CLI_K_FLAG && o->kind != CLI_K_HELP;
}

/* the option named by s ("--name", "--name=value", "-x", "-xVALUE"); *inline_val is the
 * value written in the same word, or NULL */
static const cli_opt *find_opt(const cli_opt *opts, const char *s, const char **inline_val)
{
    *inline_val = NULL;
    if (s[1] == '-') {
        const char *name = s + 2, *eq = strchr(name, '=');
        size_t len = eq ? (size_t)(eq - name) : strlen(name);
        for (const cli_opt *o = opts; o->name; ++o)
            if (strlen(o->name) == len && !strncmp(o->name, name, len)) {
                *inline_val = eq ? eq + 1 : NULL;
                return o;
            }
        return NULL;
    }
    for (const cli_opt *o = opts; o->name; ++o)
        if (o->short_name && o->short_name == s[1]) {
            if (s[2]) *inline_val = s + 2;
            return o;
        }
    return NULL;
}

/* "--name" or "-x" as the user may write it, for messages */
static void opt_label(const cli_opt *o, const char *word, char *buf, size_t len)
{
    if (word[1] != '-' && o->short_name) snprintf(buf, len, "-%c", o->short_name);
    else snprintf(buf, len, "--%s", o->name);
}

static void range_text(const cli_opt *o, char *buf, size_t len)
{
    if (o->kind == CLI_K_NUM)
        snprintf(buf, len, "a number in %c%g, %g%c", o->ival ? '(' : '[', o->lo, o->hi,
                 isinf(o->hi) ? ')' : ']');
    else
        snprintf(buf, len, "an integer in [%.0f, %.0f]", o->lo, o->hi);
}

/* The names of the other subcommands that take the option s (for a refused option). */
static void owners(const cli_command *cmd, const char *s, char *buf, size_t len)
{
    size_t n = 0;
    buf[0] = 0;
    for (const cli_command *const *c = cli_commands; *c; ++c) {
        const char *iv;
        if (*c == cmd || !find_opt((*c)->opts, s, &iv)) continue;
        int k = snprintf(buf + n, len - n, "%s%s", n ? ", " : "", (*c)->name);
        if (k < 0 || (size_t)k >= len - n) break;
        n += (size_t)k;
    }
}

static int store_number(const cli_opt *o, const char *label, const char *v, void *args,
                        char *err, size_t errlen)
{
    char range[96];
    range_text(o, range, sizeof range);
    char *end;
    errno = 0;
    double x = o->kind == CLI_K_NUM ? strtod(v, &end) : (double)strtol(v, &end, 10);
    int bad_syntax = end == v || *end;
    int in = !bad_syntax && !errno && isfinite(x) && x <= o->hi &&
             (o->kind == CLI_K_NUM && o->ival ? x > o->lo : x >= o->lo);
    if (!in) {
        snprintf(err, errlen, "%s %s: %s (expected %s)", label, v,
                 bad_syntax ? (o->kind == CLI_K_NUM ? "not a number" : "not an integer")
                            : "out of range", range);
        return -1;
    }
    if (o->kind == CLI_K_INT) *(int *)field(args, o->off) = (int)x;
    else if (o->kind == CLI_K_LONG) *(long *)field(args, o->off) = (long)x;
    else *(double *)field(args, o->off) = x;
    return 0;
}

static int store(const cli_opt *o, const char *label, const char *v, void *args, char *err,
                 size_t errlen)
{
    switch (o->kind) {
    case CLI_K_FLAG:
        *(int *)field(args, o->off) = o->ival;
        return 0;
    case CLI_K_STR:
        /* a directory (-o DIR): "" or blanks would address "/points" and the like */
        if (o->metavar && !strcmp(o->metavar, "DIR") &&
            bp_fs_check_out_path(v, label, err, errlen))
            return -1;
        *(const char **)field(args, o->off) = v;
        return 0;
    case CLI_K_LIST: {
        int *n = field(args, o->count_off);
        if (*n >= o->ival) {
            snprintf(err, errlen, "too many %s (at most %d)", label, o->ival);
            return -1;
        }
        ((const char **)field(args, o->off))[(*n)++] = v;
        return 0;
    }
    case CLI_K_INT:
    case CLI_K_LONG:
    case CLI_K_NUM:
        return store_number(o, label, v, args, err, errlen);
    case CLI_K_HELP:
        break;
    }
    return 0;
}

/* One option word argv[*i] (and its value, which may be the next word). */
static int parse_opt(const cli_command *cmd, int argc, char **argv, int *i, void *args,
                     char *err, size_t errlen)
{
    const char *s = argv[*i], *v;
    const cli_opt *o = find_opt(cmd->opts, s, &v);
    if (!o) {
        char who[256];
        owners(cmd, s, who, sizeof who);
        snprintf(err, errlen, "unknown option %s (%s%s%ssee bpsim %s --help)", s,
                 who[0] ? "an option of " : "", who, who[0] ? "; " : "", cmd->name);
        return -1;
    }
    char label[64];
    opt_label(o, s, label, sizeof label);
    if (o->kind == CLI_K_HELP) return 1;
    if (!takes_value(o)) {
        if (v) {
            snprintf(err, errlen, "%s takes no value", label);
            return -1;
        }
        return store(o, label, NULL, args, err, errlen);
    }
    if (!v) {
        if (*i + 1 >= argc) {
            /* say what is missing: the value's name, its range, what the option does */
            char range[96] = "";
            if (o->kind != CLI_K_STR && o->kind != CLI_K_LIST) {
                range_text(o, range + 2, sizeof range - 3);
                memcpy(range, " (", 2);
                strcat(range, ")");
            }
            snprintf(err, errlen, "%s needs a value, %s%s: %s", label, o->metavar, range,
                     o->help);
            return -1;
        }
        v = argv[++*i];
    }
    return store(o, label, v, args, err, errlen);
}

int cli_parse(const cli_command *cmd, int argc, char **argv, void *args, int *npos,
              char *err, size_t errlen)
{
    int w = 0, only_pos = 0, help = 0;
    for (int i = 0; i < argc; ++i) {
        const char *s = argv[i];
        if (only_pos || s[0] != '-' || !s[1]) {
            argv[w++] = argv[i];
            continue;
        }
        if (!strcmp(s, "--")) {
            only_pos = 1;
            continue;
        }
        int rc = parse_opt(cmd, argc, argv, &i, args, err, errlen);
        if (rc < 0) return -1;
        if (rc > 0) help = 1;
    }
    *npos = w;
    if (help) return 1;
    if (w < cmd->min_pos) {
        snprintf(err, errlen, "%s %s needed (see bpsim %s --help)",
                 cmd->pos_name ? cmd->pos_name : "an argument", cmd->min_pos > 1 ? "are" : "is",
                 cmd->name);
        return -1;
    }
    if (cmd->max_pos >= 0 && w > cmd->max_pos) {
        snprintf(err, errlen, "unexpected argument %s (bpsim %s takes %s)", argv[cmd->max_pos],
                 cmd->name, cmd->max_pos && cmd->pos_name ? cmd->pos_name : "no arguments");
        return -1;
    }
    return 0;
}

int cli_exit(int status)
{
    if (status < 0) return CLI_EXIT_NOMEM;
    switch (status) {
    case 0: return CLI_EXIT_OK;
    case 2: return CLI_EXIT_BADINPUT;
    case 3: return CLI_EXIT_SOLVER;
    case 4: return CLI_EXIT_IO;
    default: return status;   /* 128 + signal */
    }
}

int cli_main(const cli_command *cmd, int argc, char **argv)
{
    int loud = cmd->begin ? cmd->begin() : 1;
    void *args = calloc(1, cmd->args_size ? cmd->args_size : 1);
    if (!args) {
        if (cmd->end) cmd->end();
        return cli_nomem(cmd->name);
    }
    if (cmd->init) cmd->init(args);
    char err[1024];
    int npos = 0, rc = cli_parse(cmd, argc, argv, args, &npos, err, sizeof err);
    if (rc > 0) {
        if (loud) cli_print_help(cmd, stdout);
        rc = CLI_EXIT_OK;
    } else if (rc < 0) {
        if (loud) fprintf(stderr, "bpsim %s: %s\n", cmd->name, err);
        rc = CLI_EXIT_BADINPUT;
    } else {
        rc = cmd->run(cmd, npos, argv, args);
    }
    free(args);
    if (cmd->end) cmd->end();
    return rc;
}

/* --- help ---------------------------------------------------------------------- */

static void opt_head(const cli_opt *o, char *buf, size_t len)
{
    char sh[8] = "    ";
    if (o->short_name) snprintf(sh, sizeof sh, "-%c, ", o->short_name);
    snprintf(buf, len, "%s--%s%s%s", sh, o->name, o->metavar ? " " : "",
             o->metavar ? o->metavar : "");
}

static void print_synopsis(const cli_command *cmd, FILE *out, const char *first,
                           const char *rest)
{
    const char *p = cmd->synopsis;
    if (!*p)                          /* a command without arguments */
        fprintf(out, "%sbpsim %s\n", first, cmd->name);
    for (int k = 0; *p; ++k) {
        const char *nl = strchr(p, '\n');
        int len = nl ? (int)(nl - p) : (int)strlen(p);
        fprintf(out, "%sbpsim %s %.*s\n", k ? rest : first, cmd->name, len, p);
        p += len + (nl ? 1 : 0);
    }
}

/* text with every line indented by indent spaces */
static void print_indented(FILE *out, const char *text, int indent)
{
    while (*text) {
        const char *nl = strchr(text, '\n');
        int len = nl ? (int)(nl - text) : (int)strlen(text);
        fprintf(out, "%*s%.*s\n", indent, "", len, text);
        text += len + (nl ? 1 : 0);
    }
}

/* text wrapped at width columns, continuation lines indented by indent; the first line
 * continues the current one (which is indent columns wide) */
static void print_wrapped(FILE *out, const char *text, int indent, int width)
{
    int col = indent;
    while (*text) {
        while (*text == ' ') ++text;
        size_t w = strcspn(text, " ");
        if (!w) break;
        if (col > indent && col + 1 + (int)w > width) {
            fprintf(out, "\n%*s", indent, "");
            col = indent;
        }
        fprintf(out, " %.*s", (int)w, text);
        col += 1 + (int)w;
        text += w;
    }
    fputc('\n', out);
}

void cli_print_help(const cli_command *cmd, FILE *out)
{
    print_synopsis(cmd, out, "usage: ", "       ");
    print_indented(out, cmd->summary, 0);
    fprintf(out, "options:\n");
    for (const cli_opt *o = cmd->opts; o->name; ++o) {
        char head[96];
        opt_head(o, head, sizeof head);
        if (strlen(head) > 24)          /* a long head: the text starts below it */
            fprintf(out, "  %s\n%26s", head, "");
        else
            fprintf(out, "  %-24s", head);
        print_wrapped(out, o->help, 26, 80);
    }
    if (cmd->notes) fputs(cmd->notes, out);
}

void cli_print_overview(FILE *out)
{
    fprintf(out, "usage: bpsim <command> [options]   (bpsim <command> --help for its options)\n"
            "\ncommands:\n");
    for (const cli_command *const *c = cli_commands; *c; ++c) {
        print_synopsis(*c, out, "  ", "  ");
        print_indented(out, (*c)->summary, 6);
    }
    fprintf(out, "  bpsim help [CMD | --man]\n      this overview, one command's help (as bpsim CMD "
            "--help), or the manual page\n      bpsim(1) in roff\n\n"
            "exit status: 0 ok, 2 bad input, 3 solver failure, 4 an output not written (or\n"
            "only standard output failed: the message says which), 5 out of memory, 128+N\n"
            "ended by signal N\n");
}
