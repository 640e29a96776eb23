#!/bin/sh
# scripts/bench.sh - `make bench`: builds bpsim and the minimal CVODE drivers of tests/bench/
# (the floor), installs Debian's python3-scipy when it is missing (the SciPy peers of
# scripts/peer/), then runs every measurement of scripts/peer/bench.py: ratios measured in
# this one run, best of >= 3 interleaved repetitions.  Writes out/bench/bench.md (and prints
# it); the sweep-throughput and dense/KLU-density sections of scripts/bench_throughput.py
# run first (appended to bench.md; also in sweep.md, crossover.md).
# About 10-14 minutes on 2 cores; not part of `make check`.
#
#   sh scripts/bench.sh [--quick] [--reps N]
#   sh scripts/bench.sh --sweep [--reps N]       only the sweep throughput (about 3 min)
#   sh scripts/bench.sh --crossover [--reps N]   only dense vs KLU against density (~2 min)
#   sh scripts/bench.sh --motion [--reps N]      only the base-motion section (~30 s;
#                                                out/bench/motion.md, also run last in full)
# Environment: BUILD (default build), CC (gcc), BENCH_OUT (out/bench), the BENCH_* knobs
# of scripts/peer/bench.py (BENCH_FIG8_T_END, BENCH_SWEEP_POINTS, BENCH_SWEEP_CVODE_POINTS,
# BENCH_SCIPY_RUN_MAX_S, BENCH_FLOOR_CPU) and of scripts/bench_throughput.py (BENCH_SWEEP_POINTS,
# BENCH_SWEEP_CVODE_POINTS, BENCH_SWEEP_CVODE_REPS, BENCH_CROSSOVER_REAL).
set -eu
ONLY=
case "${1:-}" in
    --sweep) ONLY=sweep; shift ;;
    --crossover) ONLY=crossover; shift ;;
    --motion) ONLY=motion; shift ;;
esac
cd "$(dirname "$0")/.."
BUILD=${BUILD:-build}
CC=${CC:-gcc}
OUT=${BENCH_OUT:-out/bench}
PY=/usr/bin/python3     # Debian's interpreter: python3-scipy is installed for it

# the Makefile's flags and libraries
CPPFLAGS="-Iinclude -Isrc -I/usr/include/suitesparse -D_DEFAULT_SOURCE"
CFLAGS="-std=c11 -O2 -g -Wall -Wextra -Werror -Wshadow -Wpointer-arith -Wstrict-prototypes \
-Wmissing-prototypes -Wformat=2 -Wundef -Wvla"
LDLIBS="-lsundials_cvode -lsundials_arkode -lsundials_nvecserial -lsundials_sunmatrixdense \
-lsundials_sunlinsoldense -lsundials_sunmatrixsparse -lsundials_sunlinsolklu -lklu \
-lsundials_sunnonlinsolnewton -lsundials_sunnonlinsolfixedpoint -llapacke -lopenblas \
-linih -lcjson -lm"

echo "bench: building $BUILD/bpsim"
if ! make --no-print-directory BUILD="$BUILD" "$BUILD/bpsim" "$BUILD/libbpsim.a" >/dev/null; then
    # the work tree may be mid-edit: measure the last good build rather than nothing
    if [ -x "$BUILD/bpsim" ] && [ -f "$BUILD/libbpsim.a" ]; then
        echo "bench: WARNING: the build failed; measuring the existing $BUILD/bpsim" >&2
    else
        echo "bench: the build failed and there is no $BUILD/bpsim to measure" >&2
        exit 1
    fi
fi
mkdir -p "$BUILD/bench"
for src in tests/bench/*.c; do
    exe="$BUILD/bench/$(basename "$src" .c)"
    if [ ! -x "$exe" ] || [ "$src" -nt "$exe" ] || [ "$BUILD/libbpsim.a" -nt "$exe" ]; then
        # shellcheck disable=SC2086
        $CC $CPPFLAGS $CFLAGS "$src" "$BUILD/libbpsim.a" $LDLIBS -o "$exe"
    fi
done

# the base-motion section (docs/base-motion.md §6): a 40 s record on the exact path and
# on CVODE against the sine -> $OUT/motion.md (written whole, then renamed)
motion_section() {
    mkdir -p "$OUT"
    m=$(mktemp "$OUT/.motion.md.XXXXXXXX.tmp")   # O_EXCL, random name
    "$BUILD/bench/motion_bench" cases "$@" > "$m" && chmod 644 "$m" && mv -f "$m" "$OUT/motion.md" ||
        { rm -f "$m"; return 1; }
    cat "$OUT/motion.md"
}
if [ "$ONLY" = motion ]; then
    motion_section "$@"
    exit 0
fi

if [ -n "$ONLY" ]; then
    exec "$PY" scripts/bench_throughput.py --bpsim "$BUILD/bpsim" --floors "$BUILD/bench" \
        --out "$OUT" --section "$ONLY" "$@"
fi

if ! dpkg-query -W -f='${Status}' python3-scipy 2>/dev/null | grep -q 'ok installed'; then
    echo "bench: installing python3-scipy (the SciPy peers)"
    if ! DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-scipy; then
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-scipy
    fi
fi

# the throughput sections first: bench.py's target table reads their sweep.json.
# bench.py takes --quick / --reps; the throughput sections only --reps
REPS=
prev=
for a in "$@"; do
    case "$prev${prev:+ }$a" in "--reps "*) REPS="--reps $a" ;; esac
    prev=$a
done
# shellcheck disable=SC2086
"$PY" scripts/bench_throughput.py --bpsim "$BUILD/bpsim" --floors "$BUILD/bench" \
    --out "$OUT" --section all $REPS
"$PY" scripts/peer/bench.py --bpsim "$BUILD/bpsim" --floors "$BUILD/bench" --out "$OUT" "$@"
motion_section $REPS
# appended through a new temporary (mktemp: O_EXCL, random name) renamed over bench.md
t=$(mktemp "$OUT/.bench.md.XXXXXXXX.tmp")
{ cat "$OUT/bench.md"; echo; cat "$OUT/sweep.md"; echo; cat "$OUT/crossover.md"; echo; cat "$OUT/motion.md"; } > "$t" &&
  chmod 644 "$t" && mv -f "$t" "$OUT/bench.md" || { rm -f "$t"; exit 1; }
echo "bench: appended the throughput and base-motion sections to $OUT/bench.md"
