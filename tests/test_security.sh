#!/bin/sh
# test_security.sh - the file-system, script and output-commit classes of
# docs/reliability.md, one section per class, each as an adversary or a careless user:
#   1. links planted at the temporary names bpsim used to write (and at the final names
#      and the directories it owns) write nothing outside DIR; the outputs are files;
#   2. quote-laden output directories: converge and every plot script make their plot
#      and run nothing;
#   3. a script planted in the working directory is never run;
#   4. -o "" and -o "   " are refused by every subcommand, before anything is written;
#   5. an 1100-character output directory gets the right names; an over-long one is
#      refused with a message (never truncated);
#   6. the orphan clean-up of --resume leaves user files that look like temporaries;
#   7. a directory planted at snapshots.csv: the run fails before replacing anything and
#      says so truthfully;
#   8. two sweeps into one DIR: the second is refused naming the first's pid;
#   9. --resume recomputes damaged point files (missing field, a varied value that
#      contradicts plan.csv, a status that contradicts the header) and says so;
#  10. under a low `ulimit -v` the run exits (one BLAS thread).
# Usage: BPSIM=build/bpsim sh tests/test_security.sh   (make check runs it)
. "$(dirname "$0")/lib.sh"
case $BPSIM in /*) ;; *) BPSIM="$(pwd)/$BPSIM" ;; esac
is_file() { [ -f "$1" ] && [ ! -L "$1" ]; }

good="$tmp/good.ini"
good_case "$good"
cat >> "$good" <<'EOF'
[model]
flex_modes = 6
[solver]
t_end_s = 1
[output]
dt_s = 0.1
snapshots_s = 0.5
EOF
host=$(hostname 2>/dev/null | tr '/.' '__')

echo "-- 1. links planted at bpsim's names"
# the names bpsim wrote through before: .NAME.tmp.PID (outputs) and .NAME.HOST.PID.tmp
# (the sweep store), for the PID bpsim will have (exec keeps the shell's), pointing at a
# victim file outside DIR; a link at the final summary.json too
d="$tmp/hijack"; mkdir -p "$d"; printf 'victim\n' > "$tmp/victim"
sh -c 'for f in history.csv snapshots.csv summary.json; do ln -s "$2" "$1/.$f.tmp.$$"; done
       ln -s "$2" "$1/summary.json"; exec "$3" run "$4" -o "$1"' sh "$d" "$tmp/victim" "$BPSIM" "$good" >/dev/null 2>&1
rc=$?
[ $rc = 0 ] && [ "$(cat "$tmp/victim")" = victim ] && is_file "$d/history.csv" && is_file "$d/snapshots.csv" &&
  is_file "$d/summary.json"
check $? "run: links at the temporary names and at summary.json: exit $rc, victim untouched, outputs are files"
d="$tmp/hijack-sweep"; mkdir -p "$d"
sh -c 'for f in plan.csv plan.txt sweep.csv; do ln -s "$2" "$1/.$f.$5.$$.tmp"; done
       exec "$3" sweep "$4" --vary beam.mu_r=50,5 -j 1 --no-progress -o "$1"' sh "$d" "$tmp/victim" "$BPSIM" "$good" "$host" >/dev/null 2>&1
rc=$?
[ $rc = 0 ] && [ "$(cat "$tmp/victim")" = victim ] && is_file "$d/plan.csv" && is_file "$d/sweep.csv"
check $? "sweep: links at the store's temporary names: exit $rc, victim untouched, outputs are files"
# a link at a directory bpsim owns (DIR/points, a compare variant) is not followed
mkdir -p "$tmp/elsewhere" "$tmp/linkpts"; ln -s "$tmp/elsewhere" "$tmp/linkpts/points"
"$BPSIM" sweep "$good" --vary beam.mu_r=50,5 -j 1 --no-progress -o "$tmp/linkpts" 2>"$tmp/err"; rc=$?
[ $rc = 4 ] && grep -q "symbolic link" "$tmp/err" && [ -z "$(ls -A "$tmp/elsewhere")" ]
check $? "sweep: DIR/points a link elsewhere: refused (exit $rc), nothing written there"
mkdir -p "$tmp/linkcmp"; ln -s "$tmp/elsewhere" "$tmp/linkcmp/linear"
"$BPSIM" compare "$good" --models linear -o "$tmp/linkcmp" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 4 ] && [ -z "$(ls -A "$tmp/elsewhere")" ]
check $? "compare: DIR/linear a link elsewhere: refused (exit $rc), nothing written there"

echo "-- 2. gnuplot injection through output paths"
mkdir -p "$tmp/cwd"
W="$tmp/q'; system('touch PWNED1'); x=\"; system(\"touch PWNED2\"); set output 'x.png"
( cd "$tmp/cwd" && "$BPSIM" converge "$good" --rtol 1e-3:1e-5:3 --methods bdf --solvers dense \
    -o "$W/cv" >/dev/null 2>"$tmp/err" ); rc=$?
[ $rc = 0 ] && [ -f "$W/cv/work_precision.png" ]
check $? "converge -o with quotes and system(): exit $rc, work_precision.png made ($(tail -c 200 "$tmp/err"))"
"$BPSIM" run "$good" -o "$W/paper" >/dev/null 2>&1
"$BPSIM" modes "$good" -o "$W/modes-fig2" >/dev/null 2>&1
( cd "$tmp/cwd" && sh "$root/scripts/plot-all.sh" "$W" >/dev/null 2>&1 ); rc=$?
[ $rc = 0 ] && [ -f "$W/paper/fig4_beam_pendulum.png" ] && [ -f "$W/paper/fig6_snapshots.png" ] &&
  [ -f "$W/modes-fig2/fig2_mode_shapes.png" ]
check $? "plot-all.sh on such a directory: exit $rc, figures made"
mkdir -p "$W/paper-gravity"; cp "$W/paper/history.csv" "$W/paper-gravity/history.csv"
for g in "" -hanging; do
  "$BPSIM" modes --kappa-o 0.5:4:8 --mu-r 50 --modes 3 -o "$W/modes-fig3-mu50$g" >/dev/null 2>&1
done
( cd "$tmp/cwd" && sh "$root/scripts/plot-gravity.sh" "$W" >/dev/null 2>&1 ); rc=$?
[ $rc = 0 ] && [ -f "$W/paper-gravity/gravity_wL_yp.png" ] && [ -f "$W/gravity_fig3_w_tilde.png" ]
check $? "plot-gravity.sh on such a directory: exit $rc, both overlays made"
"$BPSIM" compare "$good" --models linear,delayed --delays 0.01 --set cable.EA_N=44.5 \
  --set cable.density_kg_m3=1100 -o "$W/cmp" >/dev/null 2>&1
( cd "$tmp/cwd" && sh "$root/scripts/plot-compare.sh" "$W/cmp" >/dev/null 2>&1 ); rc=$?
[ $rc = 0 ] && [ -f "$W/cmp/compare_overlay.png" ]
check $? "plot-compare.sh on such a directory: exit $rc, overlay made"
"$BPSIM" sweep "$good" --vary beam.kappa_o=1,2 --vary beam.mu_r=50,5 -j 1 --no-progress \
  --set solver.t_end_s=8 -o "$W/sw" 2>/dev/null
( cd "$tmp/cwd" && sh "$root/scripts/plot-sweep.sh" "$W/sw" >/dev/null 2>&1 ); rc=$?
[ $rc = 0 ] && [ -f "$W/sw/fig3_modes_vs_kappa_o.png" ] && [ -f "$W/sw/stiffness_sweep.png" ]
check $? "plot-sweep.sh on such a directory: exit $rc, plots made"
[ -z "$(find "$tmp" -name 'PWNED*')" ]
check $? "no command of the paths ran (no PWNED file anywhere)"

echo "-- 3. helper scripts only beside the executable"
mkdir -p "$tmp/plant/scripts" "$tmp/lonebin"
printf '#!/bin/sh\ntouch "%s/PLANTED"\n' "$tmp" > "$tmp/plant/scripts/plot-converge.sh"
cp "$BPSIM" "$tmp/lonebin/bpsim"
( cd "$tmp/plant" && "$tmp/lonebin/bpsim" converge "$good" --rtol 1e-3:1e-4:2 --methods bdf \
    --solvers dense -o "$tmp/plant/cv" >/dev/null 2>"$tmp/err" ); rc=$?
[ $rc = 0 ] && [ ! -e "$tmp/PLANTED" ] && grep -q "not found beside the executable" "$tmp/err" &&
  [ -f "$tmp/plant/cv/converge.csv" ] && [ ! -e "$tmp/plant/cv/work_precision.png" ]
check $? "a bpsim without scripts/ beside it: ./scripts/plot-converge.sh not run, says so, skips the plot (exit $rc)"

echo "-- 4. empty and all-blank output paths"
"$BPSIM" sweep "$good" --vary beam.mu_r=50 --plan -o "$tmp/plan1" >/dev/null 2>&1
for o in "" "   "; do
  for cmd in "run $good" "modes $good" "compare $good" "sweep $good --vary beam.mu_r=50" \
             "converge $good --rtol 1e-3:1e-4:2" "merge $tmp/plan1"; do
    # shellcheck disable=SC2086
    ( cd "$tmp/cwd" && "$BPSIM" $cmd -o "$o" >/dev/null 2>"$tmp/err" ); rc=$?
    [ $rc = 2 ] && grep -q "empty\|blank" "$tmp/err"
    check $? "${cmd%% *} -o '$o': refused (exit $rc: $(head -c 120 "$tmp/err"))"
  done
done
[ ! -e /points ] && [ ! -e /sweep.csv ] && [ ! -e /plan.txt ] && [ ! -e /linear ] &&
  [ -z "$(ls -A "$tmp/cwd" | grep -v '^q')" ]
check $? "nothing written at /points, /sweep.csv, /plan.txt, /linear or in the working directory"

echo "-- 5. long output paths"
long="$tmp"; while [ ${#long} -lt 1100 ]; do long="$long/$(printf '%0100d' 0)"; done
"$BPSIM" run "$good" -o "$long" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 0 ] && is_file "$long/history.csv" && is_file "$long/summary.json" &&
  [ "$(ls "$long" | tr '\n' ' ')" = "history.csv snapshots.csv summary.json " ]
check $? "a ${#long}-character -o directory: exit $rc, the three files under their names"
"$BPSIM" sweep "$good" --vary beam.mu_r=50,5 -j 1 --no-progress -o "$long/sw" 2>/dev/null; rc=$?
[ $rc = 0 ] && [ -f "$long/sw/sweep.csv" ] && [ -f "$long/sw/points/p00000001.csv" ]
check $? "a sweep under it: exit $rc, sweep.csv and the point files"
lc="$long/case.ini"; cp "$good" "$lc"
"$BPSIM" run "$lc" -o "$tmp/lc" >/dev/null 2>"$tmp/err"; rc=$?
"$BPSIM" sweep "$lc" --vary beam.mu_r=50 -o "$tmp/lcs" >/dev/null 2>"$tmp/err2"; rc2=$?
[ $rc = 2 ] && [ $rc2 = 2 ] && grep -q "path is ${#lc} characters" "$tmp/err" &&
  grep -q "path is ${#lc} characters" "$tmp/err2" &&
  [ ! -e "$tmp/lc" ]
check $? "a case file under it: run and sweep refuse the path with its length (exits $rc, $rc2), never read a truncated one"
huge="$long"; while [ ${#huge} -lt 5000 ]; do huge="$huge/$(printf '%0200d' 0)"; done
"$BPSIM" run "$good" -o "$huge" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 4 ] && grep -q "File name too long" "$tmp/err"
check $? "a ${#huge}-character directory: refused with the system's reason (exit $rc)"

echo "-- 6. the orphan clean-up removes only bpsim's own temporaries"
d="$tmp/clean"
"$BPSIM" sweep "$good" --vary beam.mu_r=50,5 -j 1 --no-progress -o "$d" 2>/dev/null
for f in .notes.tmp .session.tmp.42 .sweep.csv.tmp .plan.csv.x.1.tmp .sweep.csv.h.1.zzzzzzzz.tmp; do
  : > "$d/$f"; : > "$d/points/$f"
done
: > "$d/.sweep.csv.$host.99999.0badf00d.tmp"; : > "$d/points/.p00000001.csv.$host.99999.0badf00d.tmp"
find "$d" -name '.*tmp*' -exec touch -d '2 minutes ago' {} +
"$BPSIM" sweep "$good" --vary beam.mu_r=50,5 -j 1 --no-progress --resume -o "$d" 2>/dev/null
kept=0
for f in .notes.tmp .session.tmp.42 .sweep.csv.tmp .plan.csv.x.1.tmp .sweep.csv.h.1.zzzzzzzz.tmp; do
  [ -e "$d/$f" ] && [ -e "$d/points/$f" ] && kept=$((kept + 1))
done
[ $kept = 5 ] && [ ! -e "$d/.sweep.csv.$host.99999.0badf00d.tmp" ] &&
  [ ! -e "$d/points/.p00000001.csv.$host.99999.0badf00d.tmp" ]
check $? "--resume: 5 of 5 look-alike user files kept in DIR and DIR/points, bpsim's own orphans removed"

echo "-- 7. a failing commit replaces nothing"
d="$tmp/commit"
"$BPSIM" run "$good" -o "$d" >/dev/null 2>&1
cp "$d/history.csv" "$tmp/history.before"
rm "$d/snapshots.csv"; mkdir -p "$d/snapshots.csv"; : > "$d/snapshots.csv/keep"
"$BPSIM" run "$good" --set base.amplitude_m=0.02 -o "$d" >/dev/null 2>"$tmp/err"; rc=$?
[ $rc = 4 ] && grep -q "snapshots.csv: it is a directory" "$tmp/err" && grep -q "no output written" "$tmp/err" &&
  cmp -s "$d/history.csv" "$tmp/history.before" && [ -z "$(ls -A "$d" | grep '\.tmp$')" ]
check $? "a directory at snapshots.csv: exit $rc, says so, history.csv unchanged, no temporaries"

echo "-- 8. one sweep per directory"
slow="$tmp/slow.ini"
sed 's/^t_end_s = 1$/t_end_s = 40\nrtol = 1e-11/; s/^flex_modes = 6/flex_modes = 12/' "$good" > "$slow"
d="$tmp/two"
"$BPSIM" sweep "$slow" --vary beam.kappa_o=1:3:6 -j 1 --no-progress -o "$d" 2>"$tmp/err1" & p1=$!
i=0; while [ ! -s "$d/.bpsim-sweep.lock" ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i+1)); done
"$BPSIM" sweep "$slow" --vary beam.kappa_o=1:3:6 -j 1 --no-progress -o "$d" 2>"$tmp/err2"; rc2=$?
kill -TERM $p1 2>/dev/null; wait $p1; rc1=$?
[ $rc2 = 2 ] && grep -q "another bpsim sweep (pid $p1) is using $d" "$tmp/err2" && [ $rc1 = 143 ]
check $? "a second sweep into the first's new DIR: exit $rc2 naming pid $p1 ($(head -c 160 "$tmp/err2")); the first ran on (exit $rc1 on our SIGTERM)"
d="$tmp/two-at-once"
"$BPSIM" sweep "$slow" --vary beam.kappa_o=1:3:6 -j 1 --no-progress -o "$d" 2>"$tmp/err1" & p1=$!
"$BPSIM" sweep "$slow" --vary beam.kappa_o=1:3:6 -j 1 --no-progress -o "$d" 2>"$tmp/err2" & p2=$!
i=0; while ! grep -q "another bpsim sweep" "$tmp/err1" "$tmp/err2" 2>/dev/null && [ $i -lt 200 ]; do
  sleep 0.05; i=$((i+1)); done
sleep 0.5; kill -TERM $p1 $p2 2>/dev/null; wait $p1; rc1=$?; wait $p2; rc2=$?
{ [ $rc1 = 143 ] && [ $rc2 = 2 ] && grep -q "another bpsim sweep (pid $p1)" "$tmp/err2"; } ||
{ [ $rc2 = 143 ] && [ $rc1 = 2 ] && grep -q "another bpsim sweep (pid $p2)" "$tmp/err1"; }
check $? "two sweeps started at once into one new DIR: one runs, the other is refused naming it (exits $rc1, $rc2)"

echo "-- 9. --resume validates every stored row"
d="$tmp/resume"
"$BPSIM" sweep "$good" --vary beam.kappa_o=1,2,3,4 -j 1 --no-progress -o "$d" 2>/dev/null
strip "$d/sweep.csv" > "$tmp/sweep.before"
p="$d/points"
sed -i '2s/,[^,]*,"ok"/,"ok"/' "$p/p00000001.csv"          # a field missing
sed -i '2s/^2,3,/2,7,/' "$p/p00000002.csv"                  # kappa_o contradicts plan.csv
sed -i '2s/"ok"/"solver: failed"/' "$p/p00000003.csv"       # status contradicts the header
"$BPSIM" sweep "$good" --vary beam.kappa_o=1,2,3,4 -j 1 --no-progress --resume -o "$d" 2>"$tmp/err"; rc=$?
nre=$(grep -c "computing it again" "$tmp/err")
strip "$d/sweep.csv" > "$tmp/sweep.after"
[ $rc = 0 ] && [ "$nre" = 3 ] && grep -q "(1 resumed, 3 run" "$tmp/err" && cmp -s "$tmp/sweep.before" "$tmp/sweep.after"
check $? "three damaged point files: named ($nre), recomputed, sweep.csv as before (exit $rc)"
grep -q "has 32 fields where the sweep has 33" "$tmp/err" && grep -q "has '7' in field 2 where plan.csv has '3'" "$tmp/err" &&
  grep -q 'has the status "solver: failed" but its header says ok' "$tmp/err"
check $? "each message says what is wrong (field count, varied value vs plan.csv, status)"

echo "-- 10. a low address-space limit: the run exits"
if sh -c 'ulimit -v 200000 && exec "$1" keys' sh "$BPSIM" >/dev/null 2>&1; then
  d="$tmp/ulimit"
  # without OPENBLAS_NUM_THREADS in the environment: bpsim must see to it itself
  ( ulimit -v 100000; exec env -u OPENBLAS_NUM_THREADS timeout 60 "$BPSIM" run \
      "$root/cases/paper.ini" -o "$d" ) >/dev/null 2>&1; rc=$?
  [ $rc = 0 ] && [ -f "$d/summary.json" ]
  check $? "ulimit -v 100000: the paper case runs and exits (exit $rc; 124 = hung until timeout)"
else
  # a sanitizer build reserves more address space than any low limit allows: it must
  # still end, with an error
  ( ulimit -v 100000; exec env -u OPENBLAS_NUM_THREADS timeout 60 "$BPSIM" run \
      "$root/cases/paper.ini" -o "$tmp/ulimit" ) >/dev/null 2>&1; rc=$?
  [ $rc != 124 ]
  check $? "ulimit -v 100000 (sanitizer build): the process ends (exit $rc)"
fi

echo "test_security: $((n - fail)) passed, $fail failed"
[ $fail -eq 0 ]
