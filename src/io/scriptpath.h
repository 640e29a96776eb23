/* scriptpath.h - where bpsim finds its helper scripts (scripts/plot-*.sh;
 * docs/reliability.md §5): only beside its own executable, never in the working directory
 * or on PATH, so a script planted where bpsim happens to run is never executed. */
#ifndef BPSIM_SCRIPTPATH_H
#define BPSIM_SCRIPTPATH_H

/* The path of helper script `name`: the first readable regular file of
 *   EXE_DIR/../libexec/bpsim/NAME    (an installed bpsim: PREFIX/bin, PREFIX/libexec,
 *                                     docs/install.md)
 *   EXE_DIR/../scripts/NAME          (the source tree: build/bpsim beside scripts/)
 *   BPSIM_LIBEXECDIR/NAME            (when that macro is set at build time)
 * where EXE_DIR is the directory of /proc/self/exe.  Returns 0 with a malloc'ed path in
 * *path, or -1 (none found: the caller says so and skips the plot). */
int bp_script_find(const char *name, char **path);

#endif
