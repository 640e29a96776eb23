#!/bin/sh
# test_man.sh - the manual page bpsim(1) (`bpsim help --man`, installed by make install)
# is generated from the same tables as `bpsim help CMD` and `bpsim keys`: each command's
# section, with the roff escapes undone, equals `bpsim help CMD` byte for byte, the key
# list equals `bpsim keys`, every command has its section, and groff formats the page
# without a warning.  Also `bpsim --version` = `bpsim version`: bpsim's version from
# bpsim.h, then the SUNDIALS, KLU and OpenBLAS versions; `bpsim help CMD` = `bpsim CMD
# --help`; `bpsim help nosuch` is refused (exit 2).
set -u
BPSIM=${BPSIM:-build/bpsim}
here=$(cd "$(dirname "$0")/.." && pwd)
fail=0
ok() { echo "  ok   $1"; }
bad() { echo "  FAIL $1"; fail=1; }
check() { if eval "$2"; then ok "$1"; else bad "$1"; return 1; fi; }
T=$(mktemp -d /tmp/bpsim-test-man-XXXXXX)
trap 'rm -rf "$T"' EXIT

"$BPSIM" help --man >"$T/bpsim.1"
rc=$?
check "bpsim help --man" '[ $rc -eq 0 ] && [ -s "$T/bpsim.1" ]'
# the no-fill block after ".SS NAME" (or after the keys heading), escapes undone
block() {
    awk -v head="$1" '
        $0 == head { on = 1; next }
        on && $0 == ".nf" { inb = 1; next }
        inb && $0 == ".fi" { exit }
        inb { print }' "$T/bpsim.1" |
    sed -e 's/^\\&//' -e 's/\\-/-/g' -e 's/\\e/\\/g'
}
cmds=$("$BPSIM" help | sed -n 's/^  bpsim \([a-z]*\).*/\1/p' | grep -v '^help$' | sort -u)
n=0
for c in $cmds; do
    "$BPSIM" help "$c" >"$T/help.$c"
    block ".SS $c" >"$T/man.$c"
    if cmp -s "$T/help.$c" "$T/man.$c" && [ -s "$T/help.$c" ]; then n=$((n + 1)); else
        bad "man page section $c = bpsim help $c"; diff "$T/help.$c" "$T/man.$c" | head -5; fi
    "$BPSIM" "$c" --help >"$T/opt.$c"
    cmp -s "$T/help.$c" "$T/opt.$c" || bad "bpsim help $c = bpsim $c --help"
done
check "every command's man section = bpsim help CMD = bpsim CMD --help ($n commands)" \
    '[ $n -ge 8 ] && [ $n -eq $(echo $cmds | wc -w) ]'
"$BPSIM" keys >"$T/keys"
block '.SH CASE\-FILE KEYS' >"$T/man.keys"
check "the man page's key list = bpsim keys ($(wc -l <"$T/keys") lines)" \
    'cmp -s "$T/keys" "$T/man.keys" && [ -s "$T/keys" ]'
groff -man -Tutf8 -ww -z "$T/bpsim.1" 2>"$T/groff.err"
check "groff formats it without warnings" '[ ! -s "$T/groff.err" ]' || cat "$T/groff.err"
V=$(sed -n 's/^#define BPSIM_VERSION "\(.*\)"/\1/p' "$here/include/bpsim/bpsim.h")
"$BPSIM" --version >"$T/v1"
"$BPSIM" version >"$T/v2"
check "bpsim --version = bpsim version" 'cmp -s "$T/v1" "$T/v2"'
check "first line: bpsim $V" '[ "$(head -1 "$T/v1")" = "bpsim $V" ]'
check "then SUNDIALS, KLU and OpenBLAS" \
    'sed -n 2p "$T/v1" | grep -q "^SUNDIALS [0-9]" && sed -n 3p "$T/v1" | grep -q "^KLU [0-9]" && sed -n 4p "$T/v1" | grep -q "^OpenBLAS [0-9]"'
check "the man page's title carries the version" 'head -1 "$T/bpsim.1" | grep -q "\"bpsim $V\""'
"$BPSIM" help nosuch >/dev/null 2>&1
rc=$?
check "bpsim help nosuch: exit 2" '[ $rc -eq 2 ]'
[ $fail -eq 0 ] && echo "test_man: all passed"
exit $fail
