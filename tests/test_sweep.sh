#!/bin/sh
# test_sweep.sh - bpsim sweep / merge (docs/batch.md) as users and clusters drive them.
# Every comparison is of sweep.csv without its last column, wall_time_s (the one column
# that differs between two runs of the same sweep):
#  1. -j 1 and -j 2 give the same file, rows in point order, every point ok; the derived
#     keys set what they say (kappa_o, mu_r columns = the varied values); the exact fast
#     path agrees with CVODE (peaks within 1e-6 relative); --keep-histories.
#  2. SIGINT, SIGTERM and SIGKILL of a running sweep leave a resumable state (exit 130 /
#     143, no orphan workers, no partial file); --resume completes it to the same file as
#     an uninterrupted run, every point exactly once.
#  3. A point that fails (solver.max_steps = 3) is reported with its reason while the
#     others are ok (exit 3); a worker killed mid-point is recorded as crashed and
#     --retry-failed recomputes it.
#  4. --plan, --point, --shard K/N + merge (separate and shared directories) = the full
#     sweep; meaningful exit codes; bad input exits 2 with what to do; a record file
#     edited between runs makes --resume refuse, naming it.
#  5. --modes-only = `bpsim modes --kappa-o` (paper Fig. 3); the wL envelope dip tells the
#     pendulum's energy exchange (paper case) from none (lone beam).
#  6. scripts/sweep-parallel.sh (GNU parallel), scripts/sweep-slurm.sh (job scripts run as
#     Slurm would) and the MPI farm (make MPI=1, mpirun -np 2 / -np 3) = the serial sweep.
. "$(dirname "$0")/lib.sh"
case $BPSIM in /*) ;; *) BPSIM="$(pwd)/$BPSIM" ;; esac
col() { awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i; next } { print $c }' "$1"; }
rows() { echo $(($(wc -l < "$1") - 1)); }

if ! "$BPSIM" sweep --help >/dev/null 2>&1; then
  echo "test_sweep: $BPSIM has no sweep subcommand (src/cli/main.c must list the subcommands of src/cli/)"
  exit 1
fi

case_ini="$tmp/case.ini"
good_case "$case_ini" "; the paper's weightless beam (docs/gravity.md): section 5 checks the paper's energy exchange" \
  "gravity = none"
cat >> "$case_ini" <<'EOF'
[model]
flex_modes = 6
[solver]
t_end_s = 2
[output]
dt_s = 0.01
EOF
V="--vary beam.kappa_o=log:0.5:4:6 --vary beam.mu_r=50,5"

echo "-- 1. serial = parallel, derived keys, exact = CVODE"
"$BPSIM" sweep "$case_ini" $V -j 1 -o "$tmp/j1" 2>"$tmp/err"; rc1=$?
"$BPSIM" sweep "$case_ini" $V -j 2 -o "$tmp/j2" 2>>"$tmp/err"; rc2=$?
check $((rc1 + rc2)) "sweeps with -j 1 and -j 2 exit 0"
grep -q "12 points (0 resumed, 12 run, 0 failed)" "$tmp/err"; check $? "one summary line on stderr (not a terminal)"
"$BPSIM" sweep "$case_ini" $V --progress -o "$tmp/pg" 2>"$tmp/err"
grep -q '12/12 points, 0 failed, .* elapsed, ETA' "$tmp/err"; check $? "--progress (a terminal's default): bar with done/total, failures, elapsed, ETA"
same "$tmp/j1/sweep.csv" "$tmp/j2/sweep.csv"; check $? "-j 1 and -j 2 give the same sweep.csv"
[ "$(rows "$tmp/j1/sweep.csv")" = 12 ] && [ "$(col "$tmp/j1/sweep.csv" point | tr '\n' ' ')" = "0 1 2 3 4 5 6 7 8 9 10 11 " ]
check $? "12 rows in point order"
[ "$(col "$tmp/j1/sweep.csv" status | sort -u)" = '"ok"' ]; check $? "every status is \"ok\""
head -1 "$tmp/j1/sweep.csv" | grep -q '^point,beam.kappa_o,beam.mu_r,kappa_o,mu_r,w_tilde_1,w_tilde_2,w_tilde_3,.*,wL_peak_m,wL_peak_t_s,phi_peak_rad,phi_peak_t_s,Q_peak_N,Q_peak_t_s,dTc_peak_N,dTc_peak_t_s,Tb_peak_N,Tb_peak_t_s,wL_env_dip_ratio,wL_env_dip_t_s,steps,rhs_evals,jac_evals,status,wall_time_s$'
check $? "documented header"
awk -F, 'NR > 1 { if (($2 - $4) ^ 2 > 1e-18 * $2 ^ 2 || ($3 - $5) ^ 2 > 1e-18 * $3 ^ 2) bad = 1 } END { exit bad }' "$tmp/j1/sweep.csv"
check $? "beam.kappa_o / beam.mu_r set the kappa_o / mu_r the run used (1e-9)"
"$BPSIM" sweep "$case_ini" $V --set solver.method=exact -o "$tmp/ex" 2>/dev/null
paste -d, "$tmp/j1/sweep.csv" "$tmp/ex/sweep.csv" | awk -F, -v nc="$(head -1 "$tmp/j1/sweep.csv" | awk -F, '{print NF}')" '
  NR == 1 { for (i = 1; i <= nc; ++i) if ($i == "wL_peak_m" || $i == "phi_peak_rad" || $i == "Q_peak_N") c[i] = 1; next }
  { for (i in c) { d = $i - $(i + nc); if (d < 0) d = -d; m = $i < 0 ? -$i : $i; if (d > 1e-6 * m + 1e-15) bad = 1; if (d > w) w = d } }
  END { printf "    max |peak(bdf) - peak(exact)| = %.3g\n", w; exit bad }'
check $? "solver.method = exact (fast path) agrees with BDF: peaks within 1e-6 relative"
"$BPSIM" sweep "$case_ini" --vary beam.mu_r=50 --keep-histories -o "$tmp/kh" 2>/dev/null
pk=$(col "$tmp/kh/sweep.csv" wL_peak_m)
hm=$(awk -F, 'NR > 1 { v = $3 < 0 ? -$3 : $3; if (v > m) m = v } END { printf "%.10g", m }' "$tmp/kh/histories/p00000000/history.csv" 2>/dev/null)
[ -n "$hm" ] && [ "$pk" = "$hm" ] && [ -f "$tmp/kh/histories/p00000000/summary.json" ]
check $? "--keep-histories writes the point's history; its max |wL| is the row's wL_peak_m ($pk)"
# orphans of killed writers (temporaries ".NAME.HOST.PID.RRRRRRRR.tmp" of the names bpsim
# writes, under histories/ too) are removed on --resume once older than a minute; fresh ones stay
h="$tmp/kh/histories/p00000000"
: > "$h/.history.csv.host.99999.0badf00d.tmp"; : > "$tmp/kh/.sweep.csv.host.99999.deadbeef.tmp"
: > "$h/.summary.json.host.99998.00c0ffee.tmp"
touch -d '2 minutes ago' "$h/.history.csv.host.99999.0badf00d.tmp" "$tmp/kh/.sweep.csv.host.99999.deadbeef.tmp"
"$BPSIM" sweep "$case_ini" --vary beam.mu_r=50 --keep-histories -o "$tmp/kh" --resume 2>/dev/null
[ ! -e "$h/.history.csv.host.99999.0badf00d.tmp" ] && [ ! -e "$tmp/kh/.sweep.csv.host.99999.deadbeef.tmp" ] && [ -e "$h/.summary.json.host.99998.00c0ffee.tmp" ]
check $? "--resume removes orphaned temporaries older than a minute (histories too), keeps fresh ones"
rm -f "$h/.summary.json.host.99998.00c0ffee.tmp"

echo "-- 2. interrupted sweeps resume to the same file"
slow_ini="$tmp/slow.ini"
sed 's/^t_end_s = 2/t_end_s = 20\nrtol = 1e-11/; s/^flex_modes = 6/flex_modes = 10/' "$case_ini" > "$slow_ini"
SV="--vary beam.kappa_o=1:3:8"
"$BPSIM" sweep "$slow_ini" $SV -j 2 -o "$tmp/full" 2>/dev/null
[ "$(rows "$tmp/full/sweep.csv")" = 8 ]; check $? "uninterrupted reference sweep (8 slow points)"
wait_points() {  # DIR COUNT: wait until COUNT point files exist (10 s at most)
  k=0
  while [ "$(ls "$1/points" 2>/dev/null | grep -c '^p')" -lt "$2" ] && [ $k -lt 200 ]; do sleep 0.05; k=$((k+1)); done
}
for sig in INT TERM KILL; do
  d="$tmp/int-$sig"
  "$BPSIM" sweep "$slow_ini" $SV -j 2 -o "$d" 2>"$tmp/err-$sig" & pid=$!
  wait_points "$d" 2
  kill -"$sig" $pid; { wait $pid; rc=$?; } 2>/dev/null
  sleep 0.2
  stored=$(ls "$d/points" | grep -c '^p')
  orphans=$(ps -eo args | grep -c "^$BPSIM sweep $slow_ini")
  case $sig in INT) want=130 ;; TERM) want=143 ;; KILL) want=137 ;; esac
  [ $rc = $want ] && [ "$stored" -ge 2 ] && [ "$stored" -lt 8 ] && [ ! -f "$d/sweep.csv" ] && [ "$orphans" = 0 ]
  check $? "SIG$sig mid-sweep: exit $rc (want $want), $stored of 8 points stored, no sweep.csv, no orphan workers ($orphans)"
  if [ $sig = INT ]; then grep -q "run the same command with --resume" "$tmp/err-$sig"; check $? "the interrupt message says how to continue"; fi
  "$BPSIM" sweep "$slow_ini" $SV -j 2 -o "$d" 2>/dev/null; rc=$?
  [ $rc = 2 ]; check $? "rerun without --resume refuses to overwrite (exit $rc)"
  "$BPSIM" sweep "$slow_ini" $SV -j 2 -o "$d" --resume 2>"$tmp/err"; rc=$?
  dup=$(col "$d/sweep.csv" point | sort | uniq -d | wc -l)
  [ $rc = 0 ] && same "$d/sweep.csv" "$tmp/full/sweep.csv" && [ "$dup" = 0 ] && [ "$(rows "$d/sweep.csv")" = 8 ] &&
    grep -q "($stored resumed, $((8 - stored)) run" "$tmp/err"
  check $? "--resume after SIG$sig: same sweep.csv as uninterrupted, 8 rows, none twice, $stored reused"
done

echo "-- 3. failing and crashing points"
"$BPSIM" sweep "$case_ini" --vary beam.kappa_o=1,2,3 --vary solver.max_steps=100000000,3 -o "$tmp/fail" 2>/dev/null; rc=$?
st=$(col "$tmp/fail/sweep.csv" status | tr '\n' '|')
nok=$(col "$tmp/fail/sweep.csv" status | grep -c '^"ok"$')
nfail=$(col "$tmp/fail/sweep.csv" status | grep -c '^"solver: .*CV_TOO_MUCH_WORK')
[ $rc = 3 ] && [ "$nok" = 3 ] && [ "$nfail" = 3 ] && [ "$(rows "$tmp/fail/sweep.csv")" = 6 ]
check $? "max_steps = 3 fails its points with the CVODE reason, the others are ok, exit $rc (want 3)"
awk -F, 'NR > 1 && $3 == 3 && $18 != "nan" { bad = 1 } END { exit bad }' "$tmp/fail/sweep.csv"
check $? "a failed point reports no peaks (nan)"
d="$tmp/crash"
"$BPSIM" sweep "$slow_ini" $SV -j 1 -o "$d" 2>/dev/null & pid=$!
wait_points "$d" 1
sleep 0.1
wpid=$(ps -o pid= --ppid $pid | head -1)
kill -KILL $wpid; { wait $pid; rc=$?; } 2>/dev/null
ncr=$(col "$d/sweep.csv" status | grep -c '"crashed: the worker computing this point died of signal 9')
[ $rc = 3 ] && [ "$ncr" = 1 ] && [ "$(col "$d/sweep.csv" status | grep -c '^"ok"$')" = 7 ]
check $? "a worker killed mid-point: that point is 'crashed', the 7 others ok, exit $rc (want 3)"
"$BPSIM" sweep "$slow_ini" $SV -j 2 -o "$d" --resume --retry-failed 2>/dev/null; rc=$?
[ $rc = 0 ] && same "$d/sweep.csv" "$tmp/full/sweep.csv"
check $? "--retry-failed recomputes the crashed point: same as the uninterrupted sweep"

echo "-- 4. plan, point, shards, merge, bad input"
"$BPSIM" sweep "$case_ini" $V --plan -o "$tmp/pl" >/dev/null 2>&1; rc=$?
[ $rc = 0 ] && [ "$(rows "$tmp/pl/plan.csv")" = 12 ] && [ "$(sed -n 2p "$tmp/pl/plan.csv")" = "0,0.5,50" ] && [ ! -d "$tmp/pl/points" -o -z "$(ls "$tmp/pl/points")" ]
check $? "--plan writes the 12-point manifest and computes nothing"
"$BPSIM" sweep "$case_ini" $V --point 5 -o "$tmp/pl" 2>/dev/null; rc=$?
[ $rc = 0 ] && [ "$(ls "$tmp/pl/points")" = p00000005.csv ] &&
  [ "$(sed -n 2p "$tmp/pl/points/p00000005.csv" | sed 's/,[^,]*$//')" = "$(strip "$tmp/j1/sweep.csv" | sed -n 7p)" ]
check $? "--point 5 computes exactly point 5 (exit $rc)"
"$BPSIM" sweep "$case_ini" $V --point 12 -o "$tmp/pl" 2>"$tmp/err"; rc=$?
[ $rc = 2 ] && grep -q "the sweep has 12 points (0 to 11)" "$tmp/err"; check $? "--point 12 is bad input (exit $rc)"
"$BPSIM" merge "$tmp/pl" 2>"$tmp/err"; rc=$?
[ $rc = 2 ] && grep -q "11 of 12 points are not stored yet (0, 1, 2, 3, 4, 6, 7, 8, ...)" "$tmp/err" && [ ! -f "$tmp/pl/sweep.csv" ]
check $? "merge of an incomplete sweep: exit $rc, names the missing points, writes nothing"
"$BPSIM" sweep "$case_ini" $V --shard 1/2 -o "$tmp/sh1" 2>/dev/null; r1=$?
"$BPSIM" sweep "$case_ini" $V --shard 2/2 -o "$tmp/sh2" 2>/dev/null; r2=$?
[ "$(ls "$tmp/sh1/points" | wc -l)" = 6 ] && [ "$(ls "$tmp/sh2/points" | wc -l)" = 6 ] && [ $((r1 + r2)) = 0 ]
check $? "--shard 1/2 and 2/2 compute 6 disjoint points each (exit 0)"
"$BPSIM" merge -o "$tmp/merged" "$tmp/sh2" "$tmp/sh1" 2>/dev/null; rc=$?
[ $rc = 0 ] && same "$tmp/merged/sweep.csv" "$tmp/j1/sweep.csv"; check $? "merge of the shards (any order) = the full sweep"
"$BPSIM" sweep "$case_ini" $V --shard 1/3 -o "$tmp/shs" 2>/dev/null
"$BPSIM" sweep "$case_ini" $V --shard 3/3 -o "$tmp/shs" 2>/dev/null
"$BPSIM" sweep "$case_ini" $V --shard 2/3 -o "$tmp/shs" 2>/dev/null
"$BPSIM" merge "$tmp/shs" 2>/dev/null; rc=$?
[ $rc = 0 ] && same "$tmp/shs/sweep.csv" "$tmp/j1/sweep.csv"; check $? "three shards in one shared directory + merge = the full sweep"
"$BPSIM" sweep "$case_ini" --vary beam.kappa_o=1,2,3 --vary solver.max_steps=100000000,3 --shard 2/2 -o "$tmp/shf" 2>/dev/null; rc=$?
[ $rc = 3 ]; check $? "a shard with a failed point exits 3"
"$BPSIM" merge "$tmp/sh1" "$tmp/fail" 2>"$tmp/err"; rc=$?
[ $rc = 2 ] && grep -q "hold different sweeps" "$tmp/err"; check $? "merge refuses shards of different sweeps (exit $rc)"
# merge writes OUT under the sweep lock shared (as a shard): refused while a whole sweep
# runs there, even with --partial; shards running side by side do not stop it
d="$tmp/busy"
"$BPSIM" sweep "$slow_ini" $SV -j 1 -o "$d" 2>/dev/null & pid=$!
wait_points "$d" 1
"$BPSIM" merge --partial "$d" 2>"$tmp/err"; rc=$?
[ -f "$d/sweep.csv" ]; had=$?
wait $pid; swrc=$?
[ $rc = 2 ] && grep -q "another bpsim sweep (pid $pid) is using $d" "$tmp/err" && [ $had = 1 ] && [ $swrc = 0 ]
check $? "merge --partial into a DIR a whole sweep is running in: refused naming its pid (exit $rc), no sweep.csv written"
"$BPSIM" sweep "$case_ini" $V --shard 1/2 -o "$tmp/shp" 2>/dev/null
( flock -s 9; "$BPSIM" merge --partial "$tmp/shp" 2>"$tmp/err" ) 9<"$tmp/shp/.bpsim-sweep.lock"; rc=$?
[ $rc = 0 ] && [ "$(rows "$tmp/shp/sweep.csv")" = 6 ]
check $? "merge --partial beside a running shard (lock held shared): 6 of 12 rows (exit $rc)"
"$BPSIM" sweep "$case_ini" --vary beam.mu_r=7 -o "$tmp/j1" 2>"$tmp/err"; rc=$?
[ $rc = 2 ] && grep -q "holds another sweep" "$tmp/err"; check $? "a directory of another sweep is refused (exit $rc)"
# the fingerprint covers the bytes of the records the points read (a --vary list of
# records and the case's own record_file): edit one and --resume refuses, naming it
mkdir -p "$tmp/rec/records"
cp "$root/cases/records/synthetic.at2" "$tmp/rec/records/a.at2"
cp "$root/cases/records/synthetic.at2" "$tmp/rec/records/b.at2"
sed 's/^record_pad_s = 10/record_pad_s = 0/; s/^method = bdf/method = exact/; s|records/synthetic.at2|records/a.at2|' \
  "$root/cases/record.ini" > "$tmp/rec/rec.ini"
RV="--vary base.record_file=records/a.at2,records/b.at2 --vary base.record_scale=1,2"
"$BPSIM" sweep "$tmp/rec/rec.ini" $RV -o "$tmp/recs" 2>/dev/null; r1=$?
"$BPSIM" sweep "$tmp/rec/rec.ini" $RV -o "$tmp/recs" --resume 2>"$tmp/err"; r2=$?
[ $r1 = 0 ] && [ $r2 = 0 ] && grep -q "(4 resumed, 0 run" "$tmp/err"
check $? "a sweep over two records resumes while the records are unchanged (exit $r1, $r2)"
cp "$tmp/recs/sweep.csv" "$tmp/recs.before"
# one sample of b.at2 changes in its last digit: a new record, the same size
awk 'NR == 10 { sub(/[0-9]$/, $0 ~ /7$/ ? "3" : "7") } { print }' "$tmp/rec/records/b.at2" > "$tmp/b.new" &&
  ! cmp -s "$tmp/b.new" "$tmp/rec/records/b.at2" && cat "$tmp/b.new" > "$tmp/rec/records/b.at2"
"$BPSIM" sweep "$tmp/rec/rec.ini" $RV -o "$tmp/recs" --resume 2>"$tmp/err"; rc=$?
[ $rc = 2 ] && grep -q "the record file $tmp/rec/records/b.at2 (base.record_file = records/b.at2) has changed" "$tmp/err" &&
  cmp -s "$tmp/recs/sweep.csv" "$tmp/recs.before"
check $? "--vary base.record_file: one record edited, --resume refuses naming it (exit $rc), sweep.csv untouched"
"$BPSIM" sweep "$tmp/rec/rec.ini" --vary base.record_scale=1,2 -o "$tmp/reca" 2>/dev/null; r1=$?
awk 'NR == 10 { sub(/[0-9]$/, $0 ~ /7$/ ? "3" : "7") } { print }' "$tmp/rec/records/a.at2" > "$tmp/a.new" &&
  cat "$tmp/a.new" > "$tmp/rec/records/a.at2"
"$BPSIM" sweep "$tmp/rec/rec.ini" --vary base.record_scale=1,2 -o "$tmp/reca" --resume 2>"$tmp/err"; rc=$?
[ $r1 = 0 ] && [ $rc = 2 ] && grep -q "the record file $tmp/rec/records/a.at2 (base.record_file = records/a.at2) has changed" "$tmp/err"
check $? "the case's own record_file edited: --resume refuses naming it (exit $rc)"
expect_bad() {  # PATTERN DESCRIPTION -- args...
  pat=$1; what=$2; shift 3
  "$BPSIM" sweep "$@" >/dev/null 2>"$tmp/err"; rc=$?
  [ $rc = 2 ] && tr '\n' ' ' < "$tmp/err" | grep -q -- "$pat"
  check $? "$what (exit $rc): $(head -c 150 "$tmp/err" | tr '\n' ' ')"
}
expect_bad "expected a:b:n" "malformed SPEC" -- "$case_ini" --vary beam.kappa_o=1:2 -o "$tmp/x"
expect_bad "expected --vary section.key=SPEC" "--vary without =" -- "$case_ini" --vary beam.kappa_o -o "$tmp/x"
expect_bad "beam.kapa_o = 1: unknown key" "unknown key" -- "$case_ini" --vary beam.kapa_o=1,2 -o "$tmp/x"
expect_bad "beam.kappa_o = 200: out of range .*sweep point 1: beam.kappa_o=200" "a value out of range names the point and its values" -- "$case_ini" --vary beam.kappa_o=1,200 -o "$tmp/x"
sed 's/^EI_Nm2 = 57.4/kappa_o = 1.9/' "$case_ini" > "$tmp/ko.ini"
expect_bad "vary the derived key instead" "varying EI_Nm2 when the case gives kappa_o" -- "$tmp/ko.ini" --vary beam.EI_Nm2=10,20 -o "$tmp/x"
expect_bad "1 <= K <= N" "bad --shard" -- "$case_ini" $V --shard 3/2 -o "$tmp/x"

echo "-- 5. modes-only = bpsim modes; energy exchange"
printf '[beam]\ngravity = none\nkappa_o = 1\nmu_r = 50\n' > "$tmp/nd.ini"
"$BPSIM" sweep "$tmp/nd.ini" --modes-only --vary beam.kappa_o=0.5:4:8 -o "$tmp/mo" 2>/dev/null; r1=$?
"$BPSIM" modes --kappa-o 0.5:4:8 --mu-r 50 --modes 3 -o "$tmp/mref" >/dev/null; r2=$?
paste -d, "$tmp/mo/sweep.csv" "$tmp/mref/modes_sweep.csv" | awk -F, -v nc="$(head -1 "$tmp/mo/sweep.csv" | awk -F, '{print NF}')" '
  NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
  { for (j = 1; j <= 3; ++j) { a = $(c["w_tilde_" j]); b = $(nc + 3 + 4 * (j - 1)); if ((a - b) ^ 2 > 1e-18 * b ^ 2) bad = 1 }
    a = $(c["kappa_o"]); b = $(nc + 1); if ((a - b) ^ 2 > 1e-18 * b ^ 2) bad = 1 }
  END { exit bad || NR != 9 }'
check $((r1 + r2 + $?)) "--modes-only w~ of modes 1-3 = bpsim modes --kappa-o (paper Fig. 3), 8 points"
sed 's/^t_end_s = 2/t_end_s = 20\nmethod = exact/; s/^flex_modes = 6/flex_modes = 10/' "$case_ini" > "$tmp/paper.ini"
"$BPSIM" sweep "$tmp/paper.ini" --vary pendulum.enabled=true,false -o "$tmp/ee" 2>/dev/null
dips=$(col "$tmp/ee/sweep.csv" wL_env_dip_ratio | tr '\n' ' ')
echo "$dips" | awk '{ exit !($1 < 0.6 && $2 > 0.9) }'
check $? "wL envelope dip: paper case $(echo $dips | cut -d' ' -f1) (< 0.6: energy goes to the pendulum), lone beam $(echo $dips | cut -d' ' -f2) (> 0.9)"
# the beam's own weight as a sweep key (docs/gravity.md): hanging, the dyad separates and
# the exchange is gone
BPSIM_SWEEP_STATS=1 "$BPSIM" sweep "$tmp/paper.ini" --vary beam.gravity=none,hanging -j 1 -o "$tmp/gv" 2>"$tmp/gv.err"; rc=$?
dips=$(col "$tmp/gv/sweep.csv" wL_env_dip_ratio | tr '\n' ' ')
w1=$(col "$tmp/gv/sweep.csv" w_tilde_1 | tr '\n' ' ')
[ $rc = 0 ] && echo "$dips" | awk '{ exit !($1 < 0.6 && $2 > 0.9) }' && echo "$w1" | awk '{ exit !($1 < 0.82 && $2 > 0.95) }'
check $? "--vary beam.gravity=none,hanging: w1 $w1, wL dip $dips (hanging: no exchange)"

echo "-- 6. GNU parallel, Slurm job scripts, MPI"
if ! command -v parallel >/dev/null 2>&1; then
  echo "  (GNU parallel missing: apt-get install -y parallel)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq parallel >/dev/null 2>&1 ||
    { apt-get update -qq >/dev/null 2>&1 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq parallel >/dev/null 2>&1; }
fi
if command -v parallel >/dev/null 2>&1; then
  BPSIM="$BPSIM" sh "$root/scripts/sweep-parallel.sh" -j 2 -- "$case_ini" $V -o "$tmp/gp" >/dev/null 2>&1; rc=$?
  [ $rc = 0 ] && same "$tmp/gp/sweep.csv" "$tmp/j1/sweep.csv" && [ "$(rows "$tmp/gp/parallel.joblog")" -ge 1 ]
  check $? "scripts/sweep-parallel.sh -j 2 (GNU parallel, joblog) = the serial sweep (exit $rc)"
  before=$(wc -l < "$tmp/gp/parallel.joblog")
  BPSIM="$BPSIM" sh "$root/scripts/sweep-parallel.sh" -j 2 -- "$case_ini" $V -o "$tmp/gp" >/dev/null 2>&1; rc=$?
  [ $rc = 0 ] && [ "$(wc -l < "$tmp/gp/parallel.joblog")" = "$before" ] && same "$tmp/gp/sweep.csv" "$tmp/j1/sweep.csv"
  check $? "running it again resumes from the joblog (no job rerun) and gives the same file"
else
  skip "GNU parallel could not be installed (apt-get install -y parallel failed): sweep-parallel.sh not tested"
fi
BPSIM="$BPSIM" sh "$root/scripts/sweep-slurm.sh" -n 3 --dry-run -- "$case_ini" $V -o "$tmp/sl" >/dev/null 2>&1; rc=$?
grep -q '^#SBATCH --array=1-3$' "$tmp/sl/slurm-array.sh" 2>/dev/null; check $((rc + $?)) "scripts/sweep-slurm.sh --dry-run writes a 3-task job array"
for k in 1 2 3; do SLURM_ARRAY_TASK_ID=$k sh "$tmp/sl/slurm-array.sh" 2>/dev/null; done
sh "$tmp/sl/slurm-merge.sh" 2>/dev/null; rc=$?
[ $rc = 0 ] && same "$tmp/sl/sweep.csv" "$tmp/j1/sweep.csv"; check $? "its array tasks + merge job, run as Slurm would, = the serial sweep"

if ! command -v mpicc >/dev/null 2>&1 || ! command -v mpirun >/dev/null 2>&1; then
  echo "  (OpenMPI missing: apt-get install -y libopenmpi-dev openmpi-bin)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libopenmpi-dev openmpi-bin >/dev/null 2>&1 ||
    { apt-get update -qq >/dev/null 2>&1 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libopenmpi-dev openmpi-bin >/dev/null 2>&1; }
fi
if command -v mpicc >/dev/null 2>&1 && command -v mpirun >/dev/null 2>&1; then
  MPIBIN=${BPSIM_MPI_BIN:-}
  if [ -z "$MPIBIN" ]; then
    # a separate build directory (kept between runs, so this is incremental)
    # a plain (unsanitized) MPI build even under make sanitize: OpenMPI and ASan do not mix
    env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s -C "$root" MPI=1 BUILD=build-mpi XCFLAGS= build-mpi/bpsim >"$tmp/mpimake" 2>&1 || cat "$tmp/mpimake"
    MPIBIN="$root/build-mpi/bpsim"
  fi
  if [ -x "$MPIBIN" ] && ldd "$MPIBIN" | grep -q libmpi; then
    mpirun -np 2 --oversubscribe --allow-run-as-root "$MPIBIN" sweep "$case_ini" $V -o "$tmp/mpi2" >/dev/null 2>"$tmp/err"; rc=$?
    [ $rc = 0 ] && same "$tmp/mpi2/sweep.csv" "$tmp/j1/sweep.csv" && grep -q "on 1 MPI compute rank" "$tmp/err"
    check $? "mpirun -np 2 (rank 0 farms, rank 1 computes) = the serial sweep (exit $rc)"
    mpirun -np 3 --oversubscribe --allow-run-as-root "$MPIBIN" sweep "$case_ini" --vary beam.kappa_o=1,2,3 --vary solver.max_steps=100000000,3 -o "$tmp/mpif" >/dev/null 2>&1; rc=$?
    [ $rc = 3 ] && same "$tmp/mpif/sweep.csv" "$tmp/fail/sweep.csv"
    check $? "mpirun -np 3 with failing points: exit $rc (want 3), same rows as the serial sweep"
    "$MPIBIN" sweep "$case_ini" $V -j 2 -o "$tmp/mpis" >/dev/null 2>&1; rc=$?
    [ $rc = 0 ] && same "$tmp/mpis/sweep.csv" "$tmp/j1/sweep.csv"
    check $? "the MPI build without mpirun runs the fork pool"
  else
    bad "make MPI=1 did not build an MPI-linked bpsim ($MPIBIN): the Makefile needs its MPI=1 lines (see docs/batch.md)"
  fi
else
  skip "OpenMPI could not be installed (apt-get install -y libopenmpi-dev openmpi-bin failed): MPI farm not tested"
fi

echo "test_sweep: $((n - fail)) passed, $fail failed, $skipped skipped"
[ $fail = 0 ]
