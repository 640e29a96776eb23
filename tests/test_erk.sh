#!/bin/sh
# test_erk.sh - solver.method = erk / auto, solver.erk_order and solver.erk_pair8 from the
# command line
# (docs/solvers.md): the stiffness warning (once, on stderr, with the estimate and the
# advice), a refused order, what summary.json records, a sweep on erk with the worker's
# solver recycling on and off.
. "$(dirname "$0")/lib.sh"
case=cases/paper.ini

echo "1. the stiffness warning: 40 flexural modes, damping ratio 0.2, on erk"
"$BPSIM" run "$case" --set model.flex_modes=40 --set beam.damping_ratio=0.2 \
  --set solver.method=erk --set solver.t_end_s=3 --set output.snapshots_s= \
  -o "$tmp/stiff" >"$tmp/stiff.out" 2>"$tmp/stiff.err"
check $? "the stiff case runs (exit 0): erk does not refuse it"
[ "$(grep -c 'stiff for solver.method = erk' "$tmp/stiff.err")" = 1 ]
check $? "warned exactly once"
grep -q 'highest modal frequency [0-9.e+]* rad/s x run length 3 s' "$tmp/stiff.err" &&
  grep -q 'expect about' "$tmp/stiff.err" && grep -q 'solver.method = bdf is the method' "$tmp/stiff.err"
check $? "the warning gives w_max x run length, the expected steps, and names bdf"
"$BPSIM" run "$case" --set model.flex_modes=40 --set beam.damping_ratio=0.05 \
  --set solver.method=erk --set solver.t_end_s=3 --set output.snapshots_s= \
  -o "$tmp/light" >/dev/null 2>"$tmp/light.err"
[ $? = 0 ] && ! grep -q stiff "$tmp/light.err"
check $? "damping ratio 0.05 (erk the faster there, 50 against 69 ms): no warning"
"$BPSIM" run "$case" --set solver.method=erk --set solver.t_end_s=1 --set output.snapshots_s= \
  -o "$tmp/plain" >/dev/null 2>"$tmp/plain.err"
[ $? = 0 ] && ! grep -q stiff "$tmp/plain.err"
check $? "the undamped 10-mode paper case on erk: no warning"

echo "2. solver.erk_order"
"$BPSIM" run "$case" --set solver.method=erk --set solver.erk_order=5 -o "$tmp/o5" \
  >/dev/null 2>"$tmp/o5.err"
rc=$?
[ $rc = 2 ] && grep -q 'solver.erk_order = 5' "$tmp/o5.err" && grep -q 'allowed: 4 | 6 | 8' "$tmp/o5.err" && "$BPSIM" keys | grep -A1 ' erk_order ' | grep -q 'allowed 4 | 6 | 8$'
check $? "erk_order = 5 refused (exit 2) naming key, value and the allowed orders"
for o in 4 6 8; do
  "$BPSIM" run "$case" --set solver.method=erk --set solver.erk_order=$o --set solver.t_end_s=1 \
    --set output.snapshots_s= -o "$tmp/o$o" >/dev/null 2>&1
  check $? "erk_order = $o runs"
done

echo "2b. solver.erk_pair8"
"$BPSIM" run "$case" --set solver.method=erk --set solver.erk_pair8=dopri -o "$tmp/pd" \
  >/dev/null 2>"$tmp/pd.err"
[ $? = 2 ] && grep -q 'solver.erk_pair8 = dopri' "$tmp/pd.err" &&
  grep -q 'allowed: prince-dormand | fehlberg' "$tmp/pd.err" && [ ! -e "$tmp/pd" ]
check $? "an unknown pair refused (exit 2) naming key, value and the pairs, nothing written"
for p in prince-dormand fehlberg; do
  "$BPSIM" run "$case" --set solver.method=erk --set solver.erk_pair8=$p --set solver.t_end_s=1 \
    --set output.snapshots_s= -o "$tmp/p$p" >/dev/null 2>"$tmp/p$p.err" &&
    grep -q "\"erk_pair8\":[[:space:]]*\"$p\"" "$tmp/p$p/summary.json" && [ ! -s "$tmp/p$p.err" ]
  check $? "erk_pair8 = $p runs, is echoed, warns of nothing"
done
! cmp -s "$tmp/pprince-dormand/history.csv" "$tmp/pfehlberg/history.csv"
check $? "the two pairs are different integrators (their histories differ)"
"$BPSIM" run "$case" --set solver.erk_pair8=fehlberg --set solver.t_end_s=1 \
  --set output.snapshots_s= -o "$tmp/pbdf" >/dev/null 2>"$tmp/pbdf.err"
grep -q 'solver.method = bdf: solver.erk_pair8 not used' "$tmp/pbdf.err" &&
  ! grep -q '"erk_pair8":' "$tmp/pbdf/summary.json"
check $? "bdf: erk_pair8 given is reported as not used and not echoed"
"$BPSIM" run "$case" --set solver.method=erk --set solver.erk_order=4 \
  --set solver.erk_pair8=fehlberg --set solver.t_end_s=1 --set output.snapshots_s= \
  -o "$tmp/p4" >/dev/null 2>"$tmp/p4.err"
grep -q 'solver.erk_order = 4: solver.erk_pair8 (the order-8 pair) not used' "$tmp/p4.err"
check $? "erk at order 4: erk_pair8 given is reported as not used"

echo "3. summary.json"
grep -q '"method":[[:space:]]*"erk"' "$tmp/plain/summary.json" &&
  grep -q '"erk_order":[[:space:]]*8' "$tmp/plain/summary.json" &&
  grep -q '"linear_solver":[[:space:]]*"none"' "$tmp/plain/summary.json" &&
  grep -q '"rhs_evals"' "$tmp/plain/summary.json" && grep -q '"err_test_fails"' "$tmp/plain/summary.json"
check $? "erk: method, erk_order, no linear solver, the same statistics keys as CVODE"
"$BPSIM" run "$case" --set solver.t_end_s=1 --set output.snapshots_s= -o "$tmp/bdf" >/dev/null 2>&1
! grep -q erk_order "$tmp/bdf/summary.json"
check $? "bdf: no erk_order in the echo (the other methods' summaries unchanged)"
"$BPSIM" run "$case" --set solver.method=auto --set solver.t_end_s=1 --set output.snapshots_s= \
  -o "$tmp/auto" >/dev/null 2>&1
grep -q '"method":[[:space:]]*"auto"' "$tmp/auto/summary.json" &&
  grep -Eq '"method_used":[[:space:]]*"(erk|bdf)"' "$tmp/auto/summary.json"
check $? "auto: method auto and the method used"

echo "4. a sweep on erk: recycled solvers give the same rows"
for r in 1 0; do
  BPSIM_SWEEP_REUSE=$r "$BPSIM" sweep cases/stiffness-sweep.ini --set solver.method=erk \
    --set solver.t_end_s=2 --vary base.amplitude_m=0.005:0.03:4 -j 1 --no-progress \
    -o "$tmp/sw$r" >/dev/null 2>&1 || bad "sweep reuse $r: exit $?"
done
sed 's/,[^,]*$//' "$tmp/sw1/sweep.csv" > "$tmp/a" 2>/dev/null
sed 's/,[^,]*$//' "$tmp/sw0/sweep.csv" > "$tmp/b" 2>/dev/null
[ -s "$tmp/a" ] && cmp -s "$tmp/a" "$tmp/b"
check $? "rows identical with and without the worker's reuse"

echo "erk cli: $n checks, $fail failed"
[ $fail = 0 ]
