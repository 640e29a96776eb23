#!/bin/sh
# test_run_warnings.sh - the caveats `bpsim run` reports, once on stderr and in
# summary.json (run.h): snapshot times after solver.t_end_s are dropped (a shortened run
# works and names them; a list with none inside the run stays an error, exit 2), for
# every model; a coupled run with cable.model = rigid and a base-velocity jump says so
# (the jump in m/s), the spring cable and a stop without a velocity jump do not.
. "$(dirname "$0")/lib.sh"
cases=$root/cases

# count LINES of stderr matching PATTERN
count() { grep -c -- "$2" "$1" 2>/dev/null || true; }

# 1. the shortened Fig. 8 run (snapshots 2, 4, 6, 8, 10 s; t_end 5 s)
"$BPSIM" run "$cases/coupled-fig8.ini" --set solver.t_end_s=5 -o "$tmp/f8" \
  >"$tmp/out" 2>"$tmp/err"; rc=$?
want="output.snapshots_s: 3 times after solver.t_end_s = 5 s dropped (6, 8, 10 s)"
[ "$rc" -eq 0 ] && ok "coupled-fig8 with solver.t_end_s=5 runs (exit 0)" ||
  bad "coupled-fig8 with solver.t_end_s=5: exit $rc: $(head -c 300 "$tmp/err")"
[ "$(count "$tmp/err" "warning: $want")" -eq 1 ] && [ "$(grep -c . "$tmp/err")" -eq 1 ] &&
  ok "one warning on stderr naming the dropped times 6, 8, 10 s" ||
  bad "stderr: $(head -c 400 "$tmp/err")"
grep -q "\"warnings\":.*$want" "$tmp/f8/summary.json" &&
  ok "summary.json lists the same warning" || bad "summary.json lacks the snapshot warning"
[ "$(head -1 "$tmp/f8/snapshots.csv")" = "x_m,w_m_at_2s,w_m_at_4s" ] &&
  ok "snapshots.csv holds the 2 s and 4 s snapshots" ||
  bad "snapshots.csv header: $(head -1 "$tmp/f8/snapshots.csv" | head -c 200)"

# every model: the run loop drops them (linear closed form, CVODE, the delayed model's DDE
# driver, the prescribed-swing cable model)
for c in paper lone-beam coupling-fig8 cable-fig7; do
  "$BPSIM" run "$cases/$c.ini" --set solver.t_end_s=0.4 --set output.snapshots_s=0.2,0.3,5,6 \
    -o "$tmp/$c" >"$tmp/out" 2>"$tmp/err"; rc=$?
  [ "$rc" -eq 0 ] && [ "$(count "$tmp/err" "2 times after solver.t_end_s = 0.4 s dropped (5, 6 s)")" -eq 1 ] &&
    { [ ! -f "$tmp/$c/snapshots.csv" ] ||
      [ "$(head -1 "$tmp/$c/snapshots.csv")" = "x_m,w_m_at_0.2s,w_m_at_0.3s" ]; } &&
    ok "$c: snapshots after t_end dropped with one warning" ||
    bad "$c: exit $rc: $(head -c 300 "$tmp/err")"
done

# none inside the run: an error that names the key, the value and the allowed range
"$BPSIM" run "$cases/coupled-fig8.ini" --set solver.t_end_s=1 -o "$tmp/none" \
  >"$tmp/out" 2>"$tmp/err"; rc=$?
[ "$rc" -eq 2 ] && grep -q "coupled-fig8.ini:[0-9]*: output.snapshots_s = 2: no snapshot within the run.*\[0, 1\] s" "$tmp/err" &&
  [ ! -e "$tmp/none" ] && ok "no snapshot within the run: exit 2, file:line, key, value, range" ||
  bad "no snapshot within the run: exit $rc: $(head -c 300 "$tmp/err")"

# 2. the rigid cable at a base-velocity jump (0.25 Hz, stop at t_s = 2 s where f = 0)
stop="--set base.amplitude_m=0.3 --set base.frequency_hz=0.25 --set base.duration_s=2
      --set solver.t_end_s=2.5 --set output.snapshots_s= --set solver.rtol=1e-6"
# shellcheck disable=SC2086
"$BPSIM" run "$cases/coupled-fig8.ini" $stop --set cable.model=rigid -o "$tmp/rigid" \
  >"$tmp/out" 2>"$tmp/err"; rc=$?
[ "$rc" -eq 0 ] && [ "$(count "$tmp/err" "warning: the base velocity jumps by 0.2586 m/s at its stop")" -eq 1 ] &&
  [ "$(grep -c . "$tmp/err")" -eq 1 ] && grep -q "depend on model.flex_modes" "$tmp/err" &&
  ok "rigid cable, velocity jump: one warning on stderr with the jump in m/s" ||
  bad "rigid cable, velocity jump: exit $rc: $(head -c 400 "$tmp/err")"
grep -q '"warnings":.*cable.model = rigid' "$tmp/rigid/summary.json" &&
  grep -q '"velocity_jump_m_s":	0.2586' "$tmp/rigid/summary.json" &&
  ok "summary.json: the warning and base_stop.velocity_jump_m_s" ||
  bad "summary.json: $(grep -A4 base_stop "$tmp/rigid/summary.json" | head -c 300)"
# shellcheck disable=SC2086
"$BPSIM" run "$cases/coupled-fig8.ini" $stop -o "$tmp/spring" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ "$rc" -eq 0 ] && [ ! -s "$tmp/err" ] && ! grep -q '"warnings"' "$tmp/spring/summary.json" &&
  ok "spring cable, velocity jump: no warning" || bad "spring cable: exit $rc: $(head -c 300 "$tmp/err")"
# shellcheck disable=SC2086
"$BPSIM" run "$cases/coupled-fig8.ini" $stop --set cable.model=rigid --set base.decay_1_s=12 \
  -o "$tmp/smooth" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ "$rc" -eq 0 ] && [ ! -s "$tmp/err" ] &&
  ok "rigid cable, stop after the base has come to rest (f' = 3.8e-11 a_b w_b): no warning" ||
  bad "rigid cable, smooth stop: exit $rc: $(head -c 300 "$tmp/err")"

# 3. bpsim compare prints each variant's caveats once on stderr, with the variant's name,
# as bpsim run does (they are also in each variant's summary.json)
"$BPSIM" compare "$cases/coupling-fig8.ini" --models linear,coupled --set solver.t_end_s=0.4 \
  --set output.snapshots_s=0.2,5 -o "$tmp/cmpw" >"$tmp/out" 2>"$tmp/err"; rc=$?
want="output.snapshots_s: 1 time after solver.t_end_s = 0.4 s dropped (5 s)"
[ "$rc" -eq 0 ] && [ "$(count "$tmp/err" "^bpsim compare: linear: warning: $want")" -eq 1 ] &&
  [ "$(count "$tmp/err" "^bpsim compare: coupled: warning: $want")" -eq 1 ] &&
  [ "$(count "$tmp/err" "warning:")" -eq 2 ] &&
  ok "compare: each variant's warning once on stderr, named by the variant" ||
  bad "compare warnings: exit $rc: $(head -c 600 "$tmp/err")"
grep -q "\"warnings\":.*$want" "$tmp/cmpw/linear/summary.json" &&
  grep -q "\"warnings\":.*$want" "$tmp/cmpw/coupled/summary.json" &&
  ok "compare: the same warnings in each variant's summary.json" ||
  bad "compare: a variant's summary.json lacks its warning"
"$BPSIM" compare "$cases/coupling-fig8.ini" --models linear --set solver.t_end_s=0.4 \
  --set output.snapshots_s=0.2 -o "$tmp/cmpn" >"$tmp/out" 2>"$tmp/err"; rc=$?
[ "$rc" -eq 0 ] && [ "$(count "$tmp/err" "warning")" -eq 0 ] &&
  ok "compare: a variant without caveats prints none" || bad "compare without caveats: $(head -c 300 "$tmp/err")"

echo "run warnings: $n checks, $fail failed"
[ "$fail" -eq 0 ]
