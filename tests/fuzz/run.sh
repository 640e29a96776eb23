#!/bin/sh
# tests/fuzz/run.sh - build every libFuzzer target of bpsim and run each for a bounded time.
#
#   tests/fuzz/run.sh [SECONDS]      default 60 s per target; 0 = only replay the seed
#                                    corpora and tests/fuzz/regressions (a quick check)
#
# Environment: FUZZ_TARGETS="case_file set run" (a subset), FUZZ_BUILD (default
# build-fuzz), FUZZ_TIMEOUT (seconds one input may take, default 25), CC (default clang),
# FUZZ_CFLAGS (extra compiler flags, e.g. -fno-sanitize=float-cast-overflow to fuzz past a
# known UB finding), FUZZ_ARGS (extra libFuzzer flags, e.g. "-jobs=2 -workers=2").
#
# Targets (tests/fuzz/fuzz_*.c; shared checks in tests/fuzz/common.c):
#   case_file  bytes -> a case file (memfd) -> bp_case_load for `run` and for `modes`
#   set        lines -> --set overrides of a valid case, two ways that must agree
#   run        bytes -> model/method/linear solver + up to 12 overrides, tiny time span,
#              bp_model_create + bp_run + bp_run_write; every history value finite
#   vary       "KEY=SPEC" -> bp_sweep_parse_spec (the `--vary` grammar of bpsim sweep):
#              parsed with n >= 1 non-empty values (a range gives exactly n) or refused
#              with a message
#   record     byte 0 (format, quantity) + text -> bp_record_parse (CSV or AT2) and the
#              motion built from an accepted record: refused with a line and a message,
#              or samples finite and strictly increasing, the motion finite
#
# Each target is compiled with clang -fsanitize=fuzzer,address,undefined against the
# project sources (src/LAYER/*.c except src/cli, compiled here with the Makefile's -I flags and
# libraries).  The script fails if any target crashes, leaks, times out, runs out of
# memory, or finds an invariant violated (a non-finite number in a successful run's
# outputs, an unclean error: see common.c).  Crash inputs land in
# $FUZZ_BUILD/artifacts/<target>/; reproduce one with `$FUZZ_BUILD/fuzz_<target> FILE`
# (BP_FUZZ_VERBOSE=1 prints what the input did), then copy it into
# tests/fuzz/regressions/<target>/ so that `make check` replays it
# (tests/test_fuzz_regressions.c).
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
cd "$root" || exit 2

secs=${1:-60}
case $secs in ''|*[!0-9]*) echo "usage: tests/fuzz/run.sh [SECONDS]" >&2; exit 2;; esac
B=${FUZZ_BUILD:-build-fuzz}
CC=${CC:-clang}
timeout_s=${FUZZ_TIMEOUT:-25}
targets=${FUZZ_TARGETS:-$(for f in tests/fuzz/fuzz_*.c; do n=${f##*/fuzz_}; echo "${n%.c}"; done)}

command -v "$CC" >/dev/null 2>&1 || { echo "fuzz: $CC not found (apt-get install clang)" >&2; exit 2; }

# The Makefile's preprocessor flags and libraries (asked from make itself, so the two
# cannot drift apart; the defaults are used only when make cannot answer).
cppflags="-Iinclude -Isrc -I/usr/include/suitesparse -D_DEFAULT_SOURCE"
ldlibs="-lsundials_cvode -lsundials_arkode -lsundials_nvecserial -lsundials_sunmatrixdense \
-lsundials_sunlinsoldense -lsundials_sunmatrixsparse -lsundials_sunlinsolklu -lklu \
-lsundials_sunnonlinsolnewton -lsundials_sunnonlinsolfixedpoint -llapacke -lopenblas \
-linih -lcjson -lm"
vars=$(printf 'bpfuzz-print-vars:\n\t@echo "CPPFLAGS=$(CPPFLAGS)"; echo "LDLIBS=$(LDLIBS)"\n' |
       make -s --no-print-directory -f Makefile -f - bpfuzz-print-vars 2>/dev/null)
v=$(printf '%s\n' "$vars" | sed -n 's/^CPPFLAGS=//p'); [ -n "$v" ] && cppflags=$v
v=$(printf '%s\n' "$vars" | sed -n 's/^LDLIBS=//p'); [ -n "$v" ] && ldlibs=$v

san="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
cflags="-std=c11 -g -O1 $san ${FUZZ_CFLAGS:-}"
mkdir -p "$B/obj" "$B/artifacts" "$B/corpus" || exit 2
# objects compiled with other flags are rebuilt
if [ "$(cat "$B/flags" 2>/dev/null)" != "$CC $cppflags $cflags" ]; then
  rm -f "$B"/obj/*.o
  printf '%s\n' "$CC $cppflags $cflags" > "$B/flags"
fi

# -- build ---------------------------------------------------------------------------
echo "fuzz: compiling src/*/*.c (except src/cli) with $CC $san"
objs=""
for s in src/*/*.c; do
  case $s in src/cli/*) continue;; esac
  o="$B/obj/$(basename "$(dirname "$s")")_$(basename "$s" .c).o"
  objs="$objs $o"
  if [ ! -e "$o" ] || [ "$s" -nt "$o" ] || [ -n "$(find include src -newer "$o" -name '*.h' 2>/dev/null | head -1)" ]; then
    # shellcheck disable=SC2086
    $CC $cppflags $cflags -fsanitize=fuzzer-no-link -c "$s" -o "$o" || { echo "fuzz: cannot compile $s" >&2; exit 2; }
  fi
done

# dictionaries from the key table itself (bp_case_print_keys), so they follow new keys
cat > "$B/keys.c" <<'EOF'
#include <stdio.h>
#include "io/case.h"
int main(void) { bp_case_print_keys(stdout, 1); return 0; }
EOF
# shellcheck disable=SC2086
$CC $cppflags $cflags "$B/keys.c" $objs $ldlibs -o "$B/keys" || exit 2
ASAN_OPTIONS=detect_leaks=0 "$B/keys" | sed -n 's/^| `\([a-z_]*\)\.\([A-Za-z0-9_]*\)`.*/\1 \2/p' > "$B/keys.txt"
{
  for s in $(cut -d' ' -f1 "$B/keys.txt" | sort -u); do echo "\"[$s]\""; done
  cut -d' ' -f2 "$B/keys.txt" | sort -u | sed 's/.*/"&"/'
  for w in ' = ' '=' '\x0a' '; ' '# ' 'inf' '-inf' 'nan' 'true' 'false' '1e308' '1e-308' \
           '4.9e-324' '0x1p-3' ',' 'linear' 'cable' 'axial' 'delayed' 'coupled' 'bdf' \
           'adams' 'exact' 'erk' 'dense' 'klu' 'auto' 'comoving' 'rest' 'prescribed' \
           'rigid' 'spring' 'distributed' '1.875104068711961' '3.926602312047919'; do
    echo "\"$w\""
  done
} > "$B/case_file.dict"
{
  sed 's/\(.*\) \(.*\)/"\1.\2="/' "$B/keys.txt"
  for w in '\x0a' 'inf' 'nan' 'true' 'false' '1e308' ',' '-0' 'linear' 'cable' 'axial' \
           'exact' 'adams' 'erk' 'klu' 'dense' 'rest' '1e-300' '0x1p-3'; do echo "\"$w\""; done
} > "$B/set.dict"
cp "$B/set.dict" "$B/run.dict"
for w in 'NPTS=' 'DT=' ' SEC' 'NPTS, DT' 'time_s,value' ',' '\x0a' '\x0d\x0a' '# ' 'nan' 'inf' \
         '1e308' '1e-308' '4.9e-324' 'E+00' 'E-03' '0x1p-3' '-0' '0.005'; do
  echo "\"$w\""
done > "$B/record.dict"

for t in $targets; do
  [ -f "tests/fuzz/fuzz_$t.c" ] || { echo "fuzz: no target tests/fuzz/fuzz_$t.c" >&2; exit 2; }
  echo "fuzz: building $B/fuzz_$t"
  # shellcheck disable=SC2086
  $CC $cppflags $cflags -Wall -Wextra -fsanitize=fuzzer "tests/fuzz/fuzz_$t.c" $objs $ldlibs \
    -o "$B/fuzz_$t" || { echo "fuzz: cannot build fuzz_$t" >&2; exit 2; }
done

# -- run -----------------------------------------------------------------------------
fail=0
summary=""
export TMPDIR="${TMPDIR:-/tmp}"
for t in $targets; do
  corpus="$B/corpus/$t"
  art="$B/artifacts/$t"
  mkdir -p "$corpus" "$art"
  # seeds: the corpus and the regressions, except *.pending (reproducers of bugs reported
  # but not fixed yet: tests/test_fuzz_regressions.c lists them as XFAIL)
  seeds="$B/seeds/$t"
  rm -rf "$seeds"; mkdir -p "$seeds"
  for d in "tests/fuzz/corpus/$t" "tests/fuzz/regressions/$t"; do
    [ -d "$d" ] || continue
    for f in "$d"/*; do
      case $f in *.pending) continue;; esac
      [ -f "$f" ] && cp "$f" "$seeds/"
    done
  done
  case $t in case_file) maxlen=8192;; set) maxlen=2048;; record) maxlen=4096;; *) maxlen=256;; esac
  dict=""
  [ -f "$B/$t.dict" ] && dict="-dict=$B/$t.dict"
  before=$(ls "$art" | wc -l)
  if [ "$secs" -eq 0 ]; then
    echo "fuzz: $t: replaying the seed corpus and the regressions ($(ls "$seeds" | wc -l) inputs)"
    # shellcheck disable=SC2086
    "$B/fuzz_$t" -runs=0 -timeout="$timeout_s" -rss_limit_mb=2048 -artifact_prefix="$art/" \
      $seeds > "$B/$t.log" 2>&1
  else
    echo "fuzz: $t: fuzzing for $secs s (log: $B/$t.log)"
    # shellcheck disable=SC2086
    # a unit slower than the default 10 s is reported only when it nears the timeout:
    # on a loaded shared machine a 1 s input can take 12 s of wall time (the work budget
    # of fuzz_run.c bounds the CPU, not the load)
    "$B/fuzz_$t" -max_total_time="$secs" -timeout="$timeout_s" -rss_limit_mb=2048 \
      -report_slow_units="$timeout_s" -max_len="$maxlen" $dict -artifact_prefix="$art/" -print_final_stats=1 \
      ${FUZZ_ARGS:-} "$corpus" $seeds > "$B/$t.log" 2>&1
  fi
  rc=$?
  after=$(ls "$art" | wc -l)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$B/$t.log" | tail -1)
  [ -n "$execs" ] || execs=$(sed -n 's/^Done \([0-9]*\) runs.*/\1/p' "$B/$t.log" | tail -1)
  if [ "$rc" -ne 0 ] || [ "$after" -ne "$before" ]; then
    fail=1
    summary="$summary
  FAIL $t (exit $rc): $(grep -m1 -E 'runtime error|invariant violated|ERROR|timeout|out-of-memory' "$B/$t.log")
       artifacts: $(ls -t "$art" | head -3 | sed "s|^|$art/|" | tr '\n' ' ')"
  else
    summary="$summary
  ok   $t (${execs:-?} inputs)"
  fi
done
echo "fuzz: summary$summary"
[ "$fail" -eq 0 ] && echo "fuzz: all targets clean" || echo "fuzz: FAILED (reproduce: $B/fuzz_<target> ARTIFACT)"
exit "$fail"
