#!/bin/sh
# test_install.sh - make install into a temporary DESTDIR, then:
#   - the layout: bin/bpsim, libexec/bpsim/plot-*.sh, share/bpsim/cases, share/doc/bpsim,
#     lib/libbpsim.so.VERSION with SONAME libbpsim.so.MAJOR (+ links), libbpsim.a,
#     include/bpsim/bpsim.h only, lib/pkgconfig/bpsim.pc with the header's version;
#   - the install moved elsewhere still works: its bpsim runs a shipped case from another
#     directory, and `bpsim converge` finds its plot script in ../libexec/bpsim and draws
#     work_precision.png; the installed plot-all.sh draws the Fig. 4 plot;
#   - a C program built with `pkg-config --cflags --libs bpsim` against the installed
#     header and shared library (and once against libbpsim.a with --static) writes the
#     same history.csv, byte for byte, as the installed bpsim;
#   - the installed Python module, run from there with its own library, writes the same
#     history.csv as the installed bpsim;
#   - make uninstall removes every file and link the install made and nothing else (a
#     foreign file in bin/ and share/doc/ stays).
set -u
BPSIM=${BPSIM:-build/bpsim}
here=$(cd "$(dirname "$0")/.." && pwd)
B=$(cd "$(dirname "$BPSIM")" && pwd)
fail=0
ok() { echo "  ok   $1"; }
bad() { echo "  FAIL $1"; fail=1; }
check() { if eval "$2"; then ok "$1"; else bad "$1"; return 1; fi; }

D=$(mktemp -d /tmp/bpsim-install-XXXXXX)
trap '[ -n "${KEEP:-}" ] || rm -rf "$D"' EXIT
P=/opt/bpsim-test
R=$D$P
mkdir -p "$R/bin" "$R/share/doc"
echo foreign >"$R/bin/other-tool"
echo foreign >"$R/share/doc/other.txt"

make --no-print-directory -s -C "$here" install BUILD="$B" DESTDIR="$D" PREFIX="$P" \
    >"$D/install.log" 2>&1 || { cat "$D/install.log"; bad "make install"; exit 1; }
ok "make install DESTDIR=$D PREFIX=$P"
V=$(sed -n 's/^#define BPSIM_VERSION "\(.*\)"/\1/p' "$here/include/bpsim/bpsim.h")
M=$(sed -n 's/^#define BPSIM_VERSION_MAJOR \([0-9]*\)/\1/p' "$here/include/bpsim/bpsim.h")
check "bin/bpsim" '[ -x "$R/bin/bpsim" ]'
check "plot scripts in libexec/bpsim" '[ -f "$R/libexec/bpsim/plot-converge.sh" ] && [ -f "$R/libexec/bpsim/plot-all.sh" ]'
check "shipped cases" '[ "$(ls "$R/share/bpsim/cases" | wc -l)" = "$(ls "$here"/cases/*.ini | wc -l)" ]'
check "the manual page bpsim(1)" 'MANWIDTH=80 man -l "$R/share/man/man1/bpsim.1" 2>/dev/null | grep -q "bpsim help"'
check "docs" '[ -f "$R/share/doc/bpsim/README.md" ] && [ -f "$R/share/doc/bpsim/batch.md" ]'
check "lib/libbpsim.so.$V, SONAME libbpsim.so.$M" \
    'readelf -d "$R/lib/libbpsim.so.$V" | grep -q "SONAME.*\[libbpsim.so.$M\]"'
check "links libbpsim.so -> libbpsim.so.$M -> libbpsim.so.$V" \
    '[ "$(readlink "$R/lib/libbpsim.so")" = libbpsim.so.$M ] && [ "$(readlink "$R/lib/libbpsim.so.$M")" = libbpsim.so.$V ]'
check "the shared library exports bpsim_* only" \
    '! nm -D --defined-only "$R/lib/libbpsim.so.$V" | awk "{print \$3}" | grep -v "^bpsim_" | grep -q .'
check "libbpsim.a" '[ -f "$R/lib/libbpsim.a" ]'
check "one public header" '[ "$(ls "$R/include/bpsim")" = bpsim.h ]'
check "bpsim.pc version $V" 'grep -qx "Version: $V" "$R/lib/pkgconfig/bpsim.pc"'

# a moved install, used from another directory
mv "$R" "$D/moved"
E=$D/moved
mkdir "$D/work"
cd "$D/work" || exit 2
"$E/bin/bpsim" run "$E/share/bpsim/cases/lone-beam.ini" --set solver.t_end_s=2 -o cli \
    >"$D/run.log" 2>&1
check "installed bpsim runs a shipped case elsewhere" '[ -s cli/history.csv ]'
check "summary.json carries version $V" 'grep -q "\"bpsim\":[[:space:]]*\"$V\"" cli/summary.json'
env -u BPSIM_SCRIPTS "$E/bin/bpsim" converge "$E/share/bpsim/cases/lone-beam.ini" \
    --set solver.t_end_s=1 --rtol 1e-4:1e-6:2 --methods bdf --solvers dense \
    -o conv >"$D/converge.log" 2>&1
check "bpsim converge finds libexec/bpsim/plot-converge.sh: work_precision.png" \
    '[ -s conv/work_precision.png ]' || cat "$D/converge.log"
mkdir -p figs/paper
"$E/bin/bpsim" run "$E/share/bpsim/cases/paper.ini" --set solver.t_end_s=15 -o figs/paper \
    >/dev/null 2>&1
sh "$E/libexec/bpsim/plot-all.sh" figs >"$D/plot.log" 2>&1
check "installed plot-all.sh draws the Fig. 4 plot" '[ -s figs/paper/fig4_beam_pendulum.png ]'
py=$(find "$E/lib" -path '*-packages/bpsim/__init__.py' | head -1)
check "the Python module under lib/python*/dist-packages" '[ -n "$py" ]'
case ${BPSIM_XCFLAGS:-} in   # a sanitized library needs its runtimes loaded first
*-fsanitize=address*) pre="$(${CC:-cc} -print-file-name=libasan.so) $(${CC:-cc} -print-file-name=libubsan.so)" ;;
*) pre= ;;
esac
env -u BPSIM_LIB LD_PRELOAD="$pre" ASAN_OPTIONS=detect_leaks=0 PYTHONDONTWRITEBYTECODE=1 \
    PYTHONPATH="${py%/bpsim/__init__.py}" /usr/bin/python3 -c '
import sys, bpsim
assert bpsim.__file__.startswith(sys.argv[1]), bpsim.__file__
bpsim.run(sys.argv[2], set={"solver.t_end_s": 2}).write("py")
' "$E/lib" "$E/share/bpsim/cases/lone-beam.ini" >"$D/py.log" 2>&1
check "the installed Python module (its own libbpsim.so) = the installed bpsim" \
    'cmp -s py/history.csv cli/history.csv' || cat "$D/py.log"
mv "$E" "$R"

# a C program against the installed header and library
cat >prog.c <<'EOF'
#include <bpsim/bpsim.h>
#include <stdio.h>
int main(int argc, char **argv)
{
    bpsim_case *c;
    bpsim_result *r;
    bpsim_error e;
    if (bpsim_case_load(argv[1], &c, &e) || bpsim_case_set(c, "solver.t_end_s=2", &e) ||
        bpsim_run(c, &r, &e) || bpsim_result_write(r, argv[2], &e)) {
        fprintf(stderr, "prog: %s\n", e.message);
        return 1;
    }
    printf("%s %d\n", bpsim_version(), argc);
    bpsim_result_free(r);
    bpsim_case_free(c);
    return 0;
}
EOF
export PKG_CONFIG_SYSROOT_DIR="$D" PKG_CONFIG_PATH="$R/lib/pkgconfig"
# shellcheck disable=SC2086
${CC:-cc} ${BPSIM_XCFLAGS:-} prog.c $(pkg-config --cflags --libs bpsim) -o prog 2>"$D/cc.log"
check "cc prog.c \$(pkg-config --cflags --libs bpsim)" '[ -x prog ]' || cat "$D/cc.log"
check "prog needs libbpsim.so.$M" 'readelf -d prog | grep -q "NEEDED.*\[libbpsim.so.$M\]"'
LD_LIBRARY_PATH="$R/lib" ./prog "$R/share/bpsim/cases/lone-beam.ini" api >"$D/prog.out" 2>&1
check "prog (shared) prints the version" 'grep -q "^$V 3$" "$D/prog.out"' || cat "$D/prog.out"
check "prog's history.csv = the installed bpsim's" 'cmp -s api/history.csv cli/history.csv'
libs=$(pkg-config --static --libs-only-l bpsim | sed 's/-lbpsim//')
# shellcheck disable=SC2086
${CC:-cc} ${BPSIM_XCFLAGS:-} prog.c $(pkg-config --cflags bpsim) "$R/lib/libbpsim.a" $libs \
    -o prog-static 2>"$D/cc.log"
check "prog linked with libbpsim.a and Libs.private" '[ -x prog-static ]' || cat "$D/cc.log"
./prog-static "$R/share/bpsim/cases/lone-beam.ini" api-static >/dev/null 2>&1
check "prog (static) history.csv = the installed bpsim's" 'cmp -s api-static/history.csv cli/history.csv'
cd "$here" || exit 2

make --no-print-directory -s -C "$here" uninstall DESTDIR="$D" PREFIX="$P" \
    >"$D/uninstall.log" 2>&1 || { cat "$D/uninstall.log"; bad "make uninstall"; }
left=$(cd "$R" && find . \( -type f -o -type l \) ! -name other-tool ! -name other.txt)
check "make uninstall leaves nothing of bpsim" '[ -z "$left" ]' || echo "$left"
check "the foreign files stay" '[ -f "$R/bin/other-tool" ] && [ -f "$R/share/doc/other.txt" ]'
check "bpsim's own directories are gone" '[ ! -d "$R/share/bpsim" ] && [ ! -d "$R/libexec/bpsim" ] && [ ! -d "$R/include/bpsim" ]'
[ $fail -eq 0 ] && echo "test_install: all passed"
exit $fail
