# tests/lib.sh - what the shell suites (tests/test_*.sh) share.  A suite sources it by
# its own location, so it works from any working directory:
#     . "$(dirname "$0")/lib.sh"
# It sets BPSIM (default build/bpsim, as `make test` passes it), root (the checkout),
# tmp (a new scratch directory, removed at exit unless the suite sets its own EXIT trap,
# which must remove it too), the counters n (checks), fail and skipped, and the helpers:
#   ok WHAT / bad WHAT      count a passed / failed check and print it
#   check STATUS WHAT       ok when STATUS is 0, else bad
#   skip WHAT               a check that cannot run here (counted apart, never a pass)
#   strip FILE              a CSV without its last column (wall_time_s, which differs
#                           between two runs of the same case)
#   same A B                A and B exist, are not empty and agree but for wall_time_s
#   good_case FILE [LINE...]  the small sine-driven beam + pendulum case every suite
#                           starts from ([beam] with LINE... first, [pendulum], [base]);
#                           the suite appends its [model], [solver] and [output]
set -u
BPSIM=${BPSIM:-build/bpsim}
root=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0; n=0; skipped=0

ok()    { n=$((n+1)); echo "  ok   $1"; }
bad()   { n=$((n+1)); fail=$((fail+1)); echo "  FAIL $1"; }
check() { if [ "$1" = 0 ]; then ok "$2"; else bad "$2"; fi; }
skip()  { skipped=$((skipped+1)); echo "  SKIP $1"; }
strip() { sed 's/,[^,]*$//' "$1"; }
same()  {
  [ -s "$1" ] && [ -s "$2" ] && strip "$1" > "$tmp/a.cmp" && strip "$2" > "$tmp/b.cmp" &&
    cmp -s "$tmp/a.cmp" "$tmp/b.cmp"
}

good_case() {
  _gc=$1; shift
  { echo '[beam]'
    for l in "$@"; do echo "$l"; done
    cat <<'EOF'
EI_Nm2 = 57.4
length_m = 5
mass_per_length_kg_m = 0.7
[pendulum]
mass_kg = 0.07
length_m = 5
[base]
amplitude_m = 0.01
frequency_hz = 0.4
decay_1_s = 0.3
EOF
  } > "$_gc"
}
