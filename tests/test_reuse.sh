#!/bin/sh
# test_reuse.sh - what sweep workers reuse between points (docs/batch.md, throughput),
# end to end through the fork pool: with the mode cache and the CVODE solver recycling on
# (the default) and off (BPSIM_SWEEP_REUSE=0), -j 1 and -j 2 give the same sweep.csv
# except wall_time_s; BPSIM_SWEEP_STATS=1 reports the reuse: a sweep over a key that does
# not change the modes (base.amplitude_m) hits the mode cache, a kappa_o sweep (every
# point its own modes) never does, and consecutive CVODE points recycle the solver.
# (tests/test_modecache.c checks the same bitwise, in process.)
. "$(dirname "$0")/lib.sh"
# sum of a counter ("hits", "reused", ...) over the workers' BPSIM_SWEEP_STATS lines
count() { tr ',;' '  ' < "$1" | awk -v w="$2" '/modes cache/ { for (i = 2; i <= NF; ++i) if ($i == w) s += $(i - 1) } END { print s + 0 }'; }

# run LABEL J REUSE SWEEP-ARGS...: DIR $tmp/LABEL-jJ-REUSE, stderr in .err
run() {
  label=$1 j=$2 reuse=$3; shift 3
  d="$tmp/$label-j$j-$reuse"
  if [ "$reuse" = on ]; then
    BPSIM_SWEEP_STATS=1 "$BPSIM" sweep "${CASE:-cases/stiffness-sweep.ini}" "$@" -j "$j" -o "$d" --no-progress 2> "$d.err"
  else
    BPSIM_SWEEP_STATS=1 BPSIM_SWEEP_REUSE=0 "$BPSIM" sweep "${CASE:-cases/stiffness-sweep.ini}" "$@" -j "$j" -o "$d" --no-progress 2> "$d.err"
  fi
}

echo "1. a key that keeps the modes: base.amplitude_m (exact path, 4 x 6 points)"
for j in 1 2; do for r in on off; do
  run amp "$j" "$r" --vary beam.kappa_o=0.8,1.5,3,6 --vary base.amplitude_m=0.005:0.03:6 \
    --set solver.t_end_s=5 || bad "amp -j $j reuse $r: exit $?"
done; done
same "$tmp/amp-j1-on/sweep.csv" "$tmp/amp-j1-off/sweep.csv"; check $? "-j 1: rows identical with and without reuse"
same "$tmp/amp-j2-on/sweep.csv" "$tmp/amp-j1-off/sweep.csv"; check $? "-j 2 with reuse = -j 1 without"
h=$(count "$tmp/amp-j1-on.err" hits); m=$(count "$tmp/amp-j1-on.err" misses)
[ "$h" = 20 ] && [ "$m" = 4 ]; check $? "-j 1: 20 mode-cache hits, 4 misses (got $h, $m)"
h=$(count "$tmp/amp-j1-off.err" hits)
[ "$h" = 0 ]; check $? "BPSIM_SWEEP_REUSE=0: no hits (got $h)"

echo "2. a key that changes the modes: beam.kappa_o (CVODE, 12 points)"
for j in 1 2; do for r in on off; do
  run kap "$j" "$r" --vary beam.kappa_o=log:0.8:6:12 --set solver.method=bdf \
    --set solver.t_end_s=2 || bad "kappa -j $j reuse $r: exit $?"
done; done
same "$tmp/kap-j1-on/sweep.csv" "$tmp/kap-j1-off/sweep.csv"; check $? "-j 1: rows identical with and without reuse"
same "$tmp/kap-j2-on/sweep.csv" "$tmp/kap-j1-off/sweep.csv"; check $? "-j 2 with reuse = -j 1 without"
h=$(count "$tmp/kap-j1-on.err" hits); m=$(count "$tmp/kap-j1-on.err" misses)
[ "$h" = 0 ] && [ "$m" = 12 ]; check $? "no mode-cache hit, 12 misses (got $h, $m)"
u=$(count "$tmp/kap-j1-on.err" reused); c=$(count "$tmp/kap-j1-on.err" created)
[ "$u" = 11 ] && [ "$c" = 1 ]; check $? "-j 1: 11 solvers recycled, 1 built (got $u, $c)"
u=$(count "$tmp/kap-j2-on.err" reused); c=$(count "$tmp/kap-j2-on.err" created)
[ "$((u + c))" = 12 ] && [ "$c" -le 2 ]; check $? "-j 2: one solver per worker (got $u recycled, $c built)"

echo "3. the delayed and coupled models share the cache (base.amplitude_m, 3 points each)"
for t in delayed coupled; do for r in on off; do
  if [ $t = delayed ]; then CASE=cases/coupling-fig8.ini; else CASE=cases/coupled-fig8.ini; fi
  CASE=$CASE run "$t" 1 "$r" --vary base.amplitude_m=0.01,0.02,0.04 \
    --set solver.t_end_s=0.5 --set output.snapshots_s= || bad "$t reuse $r: exit $?"
done
same "$tmp/$t-j1-on/sweep.csv" "$tmp/$t-j1-off/sweep.csv"; check $? "$t: rows identical with and without reuse"
h=$(count "$tmp/$t-j1-on.err" hits); m=$(count "$tmp/$t-j1-on.err" misses)
[ "$h" -ge 2 ] && [ "$h" -gt "$m" ]; check $? "$t: mode-cache hits after the first point (got $h hits, $m misses)"
done

echo "test_reuse: $n checks, $fail failed"
[ "$fail" = 0 ]
