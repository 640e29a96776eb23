#!/bin/sh
# test_record.sh - records and moves from the command line (docs/base-motion.md): every
# kind of bad record is exit 2 naming the record file and line (missing file, times not
# increasing or duplicated, non-numbers, NaN/inf, empty, NPTS disagreeing with the data,
# too long, not a regular file) and writes nothing; the AT2 and CSV forms of the shipped
# record give the same run; a record suite and a scale sweep (`--vary base.record_file`,
# `--vary base.record_scale`) give the same rows on 1 and 2 workers, over shards and on
# the MPI farm, with the file name in the row, and a half-scaled record halves every
# response (linearity).
set -u
BPSIM=${BPSIM:-build/bpsim}
here=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0; n=0
ok()   { n=$((n+1)); echo "  ok   $1"; }
bad()  { n=$((n+1)); fail=$((fail+1)); echo "  FAIL $1"; }

cat > "$tmp/case.ini" <<'EOF'
[beam]
EI_Nm2 = 57.4
length_m = 5
mass_per_length_kg_m = 0.7
damping_ratio = 0.02
[pendulum]
mass_kg = 0.07
length_m = 5
[base]
motion = record
record_file = rec.csv
[solver]
method = exact
[output]
dt_s = 0.01
EOF

# bad RECORD-NAME "CONTENT" "PATTERN" DESCRIPTION: exit 2, stderr names file:line and the
# reason, no output directory
bad_record() {
  name=$1; pat=$3; what=$4
  printf '%b' "$2" > "$tmp/$name"
  rm -rf "$tmp/out"
  "$BPSIM" run "$tmp/case.ini" --set "base.record_file=$name" -o "$tmp/out" \
    >"$tmp/stdout" 2>"$tmp/err"
  rc=$?
  if [ "$rc" -ne 2 ]; then bad "$what: exit $rc, want 2 ($(head -c 300 "$tmp/err"))"; return; fi
  if ! grep -q -- "$pat" "$tmp/err"; then bad "$what: stderr lacks '$pat': $(cat "$tmp/err")"; return; fi
  if [ -e "$tmp/out" ]; then bad "$what: wrote $tmp/out"; return; fi
  ok "$what (exit 2, nothing written): $(head -1 "$tmp/err" | sed "s|$tmp/||g" | cut -c1-110)"
}

bad_record dup.csv 'time_s,acc\n0,0\n0.01,1\n0.01,2\n' "dup.csv:4: .*duplicate time" "duplicate time"
bad_record dec.csv '0,0\n0.02,1\n0.01,2\n' "dec.csv:3: .*decreasing time" "decreasing time"
bad_record word.csv '0,0\n0.01,abc\n' "word.csv:2: .*'abc' is not a finite number" "a non-number"
bad_record nan.csv '0,0\n0.01,nan\n' "nan.csv:2: .*not a finite number" "NaN"
bad_record inf.csv '0,0\n0.01,1\n0.02,-inf\n' "inf.csv:3: .*not a finite number" "inf"
bad_record three.csv '0,0,1\n' "three.csv:1: .*two comma-separated" "three fields"
bad_record neg.csv '-0.5,0\n0,1\n' "neg.csv:1: .*negative" "a negative start time"
bad_record empty.csv '' "empty.csv.*empty record" "an empty record"
bad_record header.csv 'time_s,acc\n# nothing\n' "header.csv.*empty record" "a header only"
bad_record one.csv '0,1\n' "one.csv.*at least 2 samples" "a single sample"
# a first line that begins with a number is a sample, never a header skipped in silence
bad_record typo.csv '0.0.1,5\n0.5,1\n1,0\n' "typo.csv:1: .*time '0.0.1' is not a finite number" \
  "a typo in the first sample (not taken for a header)"
bad_record nan1.csv 'nan,5\n0.5,1\n' "nan1.csv:1: .*time 'nan' is not a finite number" "NaN in the first line"
at2h='PEER\nEVENT\nACCELERATION TIME SERIES IN UNITS OF G\n'
bad_record few.at2 "${at2h}NPTS=   5, DT=   .0100 SEC\n 0.1 0.2\n 0.3\n" \
  "few.at2:6: .*NPTS = 5 but the file has 3 values" "AT2: fewer values than NPTS"
bad_record many.at2 "${at2h}NPTS=   2, DT=   .0100 SEC\n 0.1 0.2 0.3\n" \
  "many.at2:5: .*more values than NPTS = 2" "AT2: more values than NPTS"
bad_record word.at2 "${at2h}NPTS=   3, DT=   .0100 SEC\n 0.1 x 0.3\n" \
  "word.at2:5: .*'x' is not a finite number" "AT2: a non-number"
bad_record nan.at2 "${at2h}NPTS=   3, DT=   .0100 SEC\n 0.1 NaN 0.3\n" \
  "nan.at2:5: .*not a finite number" "AT2: NaN"
bad_record nohdr.at2 "${at2h}5 values follow\n" "nohdr.at2:4: .*NPTS= N, DT= dt" "AT2: no NPTS line"
bad_record dt0.at2 "${at2h}NPTS=   3, DT=   0 SEC\n1 2 3\n" "dt0.at2:4: .*DT = 0 s must be > 0" "AT2: DT = 0"
# strtod reads hexadecimal and inf / nan / infinity: none of them is a sample's number
bad_record hex.csv '0,0\n0.01,0x10\n' "hex.csv:2: .*value '0x10' is not a finite number" "a hexadecimal value"
bad_record hexp.csv '0,0\n0x1p-4,1\n' "hexp.csv:2: .*time '0x1p-4' is not a finite number" "a hexadecimal time"
bad_record hex1.csv '0x0,5\n0.5,1\n' "hex1.csv:1: .*time '0x0' is not a finite number" "hexadecimal in the first line"
bad_record infty.csv '0,0\n0.01,Infinity\n' "infty.csv:2: .*'Infinity' is not a finite number" "Infinity"
bad_record nanp.csv '0,0\n0.01,nan(123)\n' "nanp.csv:2: .*'nan(123)' is not a finite number" "nan(123)"
bad_record hex.at2 "${at2h}NPTS=   3, DT=   .0100 SEC\n 0.1 0x10 0.3\n" \
  "hex.at2:5: .*'0x10' is not a finite number" "AT2: a hexadecimal value"
bad_record inf.at2 "${at2h}NPTS=   3, DT=   .0100 SEC\n 0.1 -infinity 0.3\n" \
  "inf.at2:5: .*'-INFINITY' is not a finite number\|inf.at2:5: .*'-infinity' is not a finite number" "AT2: -infinity"
bad_record hexn.at2 "${at2h}NPTS= 0x3, DT= .0100 SEC\n 0.1 0.2 0.3\n" \
  "hexn.at2:4: .*NPTS= N, DT= dt" "AT2: a hexadecimal NPTS"
bad_record hexo.at2 "${at2h}  0x3  .0100 NPTS, DT\n 0.1 0.2 0.3\n" \
  "hexo.at2:4: .*NPTS= N, DT= dt" "AT2: a hexadecimal count in the old header"
# a second NPTS= or DT= on the header line: which one is meant is not known
bad_record npts2.at2 "${at2h}NPTS= 3, DT= .0100 SEC, NPTS= 2\n 0.1 0.2 0.3\n" \
  "npts2.at2:4: .*ambiguous AT2 header line: NPTS= given twice" "AT2: NPTS= twice"
bad_record dt2.at2 "${at2h}NPTS= 3, DT= .0100 SEC DT =.02\n 0.1 0.2 0.3\n" \
  "dt2.at2:4: .*ambiguous AT2 header line: DT= given twice" "AT2: DT= twice"
bad_record short.at2 'PEER\nEVENT\n' "short.at2.*header needs 4 lines" "AT2: a short header"
bad_record huge.at2 "${at2h}NPTS= 2000000, DT= .0050 SEC\n" \
  "huge.at2:4: .*record too long: NPTS = 2000000 (at most 1000000" "AT2: NPTS over the limit"
awk 'BEGIN { for (i = 0; i <= 1000000; i++) printf "%d,0\n", i }' > "$tmp/long.csv"
bad_record long.csv "$(cat "$tmp/long.csv")" "long.csv:1000001: .*record too long: more than 1000000" \
  "CSV: more samples than the limit"
bad_record noext.dat '0,0\n1,1\n' "noext.dat.*set base.record_format" "unknown extension"
mkdir -p "$tmp/dir.csv"
"$BPSIM" run "$tmp/case.ini" --set base.record_file=dir.csv -o "$tmp/out" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "dir.csv.*not a regular file" "$tmp/err" && [ ! -e "$tmp/out" ] &&
  ok "a directory as record (exit 2)" || bad "a directory as record: $(cat "$tmp/err")"
"$BPSIM" run "$tmp/case.ini" --set base.record_file=missing.csv -o "$tmp/out" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "missing.csv: base.record_file = missing.csv: cannot read the record: No such file" "$tmp/err" &&
  [ ! -e "$tmp/out" ] && ok "a missing record file (exit 2): $(sed "s|$tmp/||g" "$tmp/err")" ||
  bad "missing record file: $(cat "$tmp/err")"
"$BPSIM" run "$tmp/case.ini" --set base.motion=move --set base.move_distance_m=1 -o "$tmp/out" \
  >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "base.move_max_speed_m_s: missing required key" "$tmp/err" &&
  ok "a move without its limits (exit 2)" || bad "move without limits: $(cat "$tmp/err")"
"$BPSIM" run "$here/cases/cable-fig7.ini" --set base.motion=move -o "$tmp/out" >/dev/null 2>"$tmp/err"
[ $? -eq 2 ] && grep -q "base.motion = move: model.type = cable has no base" "$tmp/err" &&
  ok "base.motion on the cable model refused (exit 2)" || bad "cable + move: $(cat "$tmp/err")"

# absurd values: a finite record beyond the move keys' ranges (|f''| <= 1e6 m/s^2,
# |f'| <= 1e4 m/s, |f| <= 1e4 m) is refused, not integrated into numbers or a solver failure
bad_record big.csv '0,0\n0.1,1e50\n0.2,0\n' \
  "big.csv: .*acceleration f'' = 1e+50 m/s^2 at t = 0.1 s is out of range (allowed: |f''| <= 1e+06 m/s^2.*base.record_scale = 1" \
  "an acceleration of 1e50 m/s^2"
bad_record drift.csv '0,1\n2000,1\n' \
  "drift.csv: .*displacement f = 2e+06 m at t = 2000 s is out of range.*the drift (base.baseline)" \
  "a displacement drifting to 2e6 m"
# --set VALUE KEY PATTERN DESCRIPTION: a run refused (exit 2, nothing written) whose
# stderr matches PATTERN
refused() {
  rm -rf "$tmp/out"
  "$BPSIM" run "$tmp/case.ini" $1 -o "$tmp/out" >/dev/null 2>"$tmp/err"; rc=$?
  [ "$rc" -eq 2 ] && grep -q -- "$2" "$tmp/err" && [ ! -e "$tmp/out" ] &&
    ok "$3 (exit 2): $(sed "s|$tmp/||g" "$tmp/err" | cut -c1-110)" ||
    bad "$3: exit $rc: $(cat "$tmp/err")"
}
printf '0,0\n0.5,1\n1,0\n' > "$tmp/rec.csv"
refused "--set base.record_scale=0" \
  "^bpsim run: --set: base.record_scale = 0: a zero scale is no motion (allowed: nonzero" \
  "base.record_scale = 0 refused, naming --set"
mv="--set base.motion=move --set base.move_distance_m=1 --set base.move_max_speed_m_s=1 --set base.move_max_accel_m_s2=1"
refused "$mv --set base.move_start_s=6 --set solver.t_end_s=5" \
  "^bpsim run: --set: base.move_start_s = 6: the move starts after the run ends at solver.t_end_s = 5 s (allowed: \[0, 5) s)" \
  "a move starting after the run ends refused"
refused "$mv --set base.move_distance_m=1e4 --set base.move_max_speed_m_s=1e-300" \
  "the move's profile is not finite.*it would last about |D|/V + V/A = 1e+304 s; allowed: at most 1e7 s, raise base.move_max_speed_m_s" \
  "a move too slow to end names its duration and the bound"
refused "$mv --set base.move_distance_m=0" "^bpsim run: --set: base.move_distance_m = 0: a move needs a distance" \
  "a zero move distance given by --set names --set"
# a record or a move outlasting the run: one warning on stderr and in summary.json
warned() {
  rm -rf "$tmp/out"
  "$BPSIM" run "$tmp/case.ini" $1 -o "$tmp/out" >/dev/null 2>"$tmp/err"; rc=$?
  [ "$rc" -eq 0 ] && [ "$(grep -c -- "warning: $2" "$tmp/err")" -eq 1 ] &&
    grep -q -- "\"warnings\":.*$2" "$tmp/out/summary.json" &&
    ok "$3: $(sed "s|$tmp/||g" "$tmp/err" | cut -c1-110)" || bad "$3: exit $rc: $(cat "$tmp/err")"
}
warned "--set solver.t_end_s=0.6" "base.record_file = rec.csv: the run ends at solver.t_end_s = 0.6 s, before the record's last sample (at 1 s)" \
  "a run shorter than its record warns"
warned "$mv --set solver.t_end_s=1.5" "base.motion = move: the run ends at solver.t_end_s = 1.5 s, before the move does (at 2 s)" \
  "a run shorter than its move warns"
# keys of a motion the case does not run: a forgotten base.motion = record would run the
# sine (or the record) without a word
warned "--set base.amplitude_m=0.01 --set base.frequency_hz=1 --set solver.t_end_s=1" \
  "base.motion = record: base.amplitude_m (sine), base.frequency_hz (sine) not used" \
  "a record case with the sine's keys warns"
warned "--set base.motion=sine --set base.amplitude_m=0.01 --set base.frequency_hz=1 --set base.move_distance_m=2 --set solver.t_end_s=1" \
  "base.motion = sine: base.record_file (record), base.move_distance_m (move) not used" \
  "a sine case with a record file and a move distance warns"
warned "--set base.motion=sine --set base.amplitude_m=0.01 --set base.frequency_hz=1 --set base.record_pad_s=0 --set base.move_start_s=0 --set solver.t_end_s=1" \
  "base.motion = sine: base.record_file (record), base.record_pad_s (record), base.move_start_s (move) not used" \
  "a sine case given a record's pad and a move's start (their defaults) warns"
# solver keys the method does not read, given by the case (here --set; a default never
# warns): the closed form takes no error norm, Runge-Kutta pair or linear solver
warned "--set solver.error_norm=component --set solver.erk_order=8 --set solver.linear_solver=auto" \
  "solver.method = exact: solver.error_norm, solver.erk_order, solver.linear_solver not used" \
  "exact given an error norm, an erk order and a linear solver warns"
warned "--set solver.rtol=1e-6 --set solver.atol=1e-9 --set solver.max_steps=1000" \
  "solver.method = exact: solver.rtol, solver.atol, solver.max_steps not used" \
  "exact given tolerances and a step limit warns (the closed form reads none)"
warned "--set solver.method=adams --set solver.linear_solver=dense --set solver.erk_order=4 --set solver.rtol=1e-6" \
  "solver.method = adams: solver.erk_order, solver.linear_solver not used" \
  "adams given a linear solver and an erk order warns (rtol is used)"
warned "--set solver.method=erk --set solver.linear_solver=klu --set solver.erk_order=4 --set solver.rtol=1e-6" \
  "solver.method = erk: solver.linear_solver not used" "erk given a linear solver warns"
# base.record_pad_s only sets the end of a run without solver.t_end_s
warned "--set base.record_pad_s=0.5 --set solver.t_end_s=1" \
  "solver.t_end_s is given: base.record_pad_s (the zeros after the record, which only set the end of a run without solver.t_end_s) not used" \
  "record_pad_s with t_end_s given warns"
rm -rf "$tmp/out"
"$BPSIM" run "$tmp/case.ini" --set base.record_pad_s=0.5 -o "$tmp/out" >/dev/null 2>"$tmp/err" &&
  [ ! -s "$tmp/err" ] && ! grep -q '"warnings"' "$tmp/out/summary.json" &&
  ok "record_pad_s without t_end_s (it ends the run) does not warn" || bad "record_pad_s alone: $(cat "$tmp/err")"
rm -rf "$tmp/out"
"$BPSIM" run "$tmp/case.ini" --set solver.method=bdf --set solver.linear_solver=dense --set solver.error_norm=response --set solver.t_end_s=1 -o "$tmp/out" >/dev/null 2>"$tmp/err" &&
  [ ! -s "$tmp/err" ] && ! grep -q '"warnings"' "$tmp/out/summary.json" &&
  ok "bdf given its linear solver and error norm does not warn" || bad "bdf keys: $(cat "$tmp/err")"
rm -rf "$tmp/out"
"$BPSIM" run "$tmp/case.ini" --set solver.t_end_s=1 -o "$tmp/out" >/dev/null 2>"$tmp/err" &&
  [ ! -s "$tmp/err" ] && ! grep -q '"warnings"' "$tmp/out/summary.json" &&
  ok "a run to the record's end does not warn" || bad "run to the record's end: $(cat "$tmp/err")"

# a relative record path resolves against the case file's directory, never the working
# directory: from another directory holding a different rec.csv, with --set too
mkdir -p "$tmp/cwd" "$tmp/cased"
printf '0,0\n0.5,1\n1,0\n' > "$tmp/cased/rec.csv"
printf '0,0\n0.5,-7\n1,0\n' > "$tmp/cwd/rec.csv"
sed 's/^record_file = .*/record_file = rec.csv/' "$tmp/case.ini" > "$tmp/cased/c.ini"
cp "$tmp/cased/c.ini" "$tmp/cwd/c.ini"
bin=$(cd "$(dirname "$BPSIM")" && pwd)/$(basename "$BPSIM")
for how in "" "--set base.record_file=rec.csv"; do
  rm -rf "$tmp/rel"
  (cd "$tmp/cwd" && "$bin" run ../cased/c.ini $how -o ../rel >/dev/null 2>"$tmp/err") &&
    grep -q '"peak_acc_m_s2":	1$' "$tmp/rel/summary.json" &&
    ok "record_file rec.csv ${how:+(by --set) }read beside the case file, not in the working directory" ||
    bad "relative record ${how}: $(cat "$tmp/err") $(grep peak_acc "$tmp/rel/summary.json" 2>/dev/null)"
done

# a UTF-8 byte-order mark before the first sample: the sample is kept (it was read as a
# header and dropped)
printf '\357\273\2770,5\r\n0.5,1\r\n1,0\r\n' > "$tmp/rec.csv"
rm -rf "$tmp/out"
"$BPSIM" run "$tmp/case.ini" --set solver.t_end_s=1 -o "$tmp/out" >/dev/null 2>"$tmp/err" &&
  grep -q '"samples":	3,' "$tmp/out/summary.json" && grep -q '"peak_acc_m_s2":	5$' "$tmp/out/summary.json" &&
  ok "a byte-order mark before the first sample: 3 samples, peak 5 m/s^2" ||
  bad "BOM record: $(cat "$tmp/err") $(grep -E 'samples|peak_acc' "$tmp/out/summary.json" 2>/dev/null)"

# the help of run, sweep and converge names the base motions' and the solvers' keys
"$BPSIM" run --help > "$tmp/help" 2>&1
miss=""
for w in "base.motion = sine" "record (base.record_file" record_scale base.move_ \
    "solver.method = bdf | adams | exact | erk | auto" "solver.error_norm = component | response" \
    docs/base-motion.md; do
  grep -qF -- "$w" "$tmp/help" || miss="$miss '$w'"
done
[ -z "$miss" ] && ok "bpsim run --help names the motions, solver.method and error_norm" ||
  bad "bpsim run --help lacks$miss"
"$BPSIM" sweep --help 2>&1 | tr '\n' ' ' | grep -qF -- "--vary base.record_file=a.at2,b.at2 (relative to the case file" &&
  "$BPSIM" sweep --help 2>&1 | grep -qF -- "--vary base.record_scale=" &&
  ok "bpsim sweep --help shows a record suite and a scale sweep" || bad "bpsim sweep --help: no record suite"
"$BPSIM" converge --help 2>&1 | grep -qF -- "--methods LIST       bdf,adams,erk" &&
  ok "bpsim converge --help lists erk" || bad "bpsim converge --help lacks erk"

# a good CSV: header, comments, CRLF, non-uniform times; t_end = record end + pad
printf 'time_s,acc_m_s2\r\n# a comment\r\n0,0\r\n0.5,1\r\n0.7,-1\r\n1.5,0\r\n' > "$tmp/rec.csv"
"$BPSIM" run "$tmp/case.ini" --set base.record_pad_s=2 -o "$tmp/good" >/dev/null 2>"$tmp/err" &&
  tail -1 "$tmp/good/history.csv" | grep -q '^3.5,' &&
  grep -q '"dt_s":	"not uniform"' "$tmp/good/summary.json" &&
  ok "non-uniform CSV with header, comment, CRLF; t_end = end + pad = 3.5 s" ||
  bad "good CSV: $(cat "$tmp/err") $(tail -1 "$tmp/good/history.csv" 2>/dev/null)"

# the shipped record: AT2 (in g) and CSV (in m/s^2) are the same motion
rec="$here/cases/record.ini"
for f in at2 csv; do
  "$BPSIM" run "$rec" --set solver.method=exact --set base.record_file=records/synthetic.$f \
    --set solver.t_end_s=20 -o "$tmp/$f" >/dev/null 2>&1 || bad "record.ini from .$f"
done
if [ -f "$tmp/at2/history.csv" ] && [ -f "$tmp/csv/history.csv" ]; then
  d=$(paste -d, "$tmp/at2/history.csv" "$tmp/csv/history.csv" | awk -F, 'NR > 1 {
      for (i = 2; i <= 10; i++) { e = $i - $(i + 10); if (e < 0) e = -e; if (e > m) m = e } }
      END { printf "%.3g", m }')
  awk -v d="$d" 'BEGIN { exit !(d < 1e-8) }' && ok "AT2 and CSV forms of the record: max difference $d" ||
    bad "AT2 vs CSV differ by $d"
fi
grep -q '"record":	"synthetic.at2"' "$tmp/at2/summary.json" &&
  grep -q '"samples":	8000' "$tmp/at2/summary.json" && grep -q '"scale":	9.80665' "$tmp/at2/summary.json" &&
  ok "summary.json describes the record (name, samples, scale)" || bad "summary base_motion"

# a record suite and a scale sweep: rows identical on 1, 2 workers and over 2 shards
awk 'NR <= 4 { print; next } { for (i = 1; i <= NF; i++) printf "%15.7E", $i / 2; print "" }' \
  "$here/cases/records/synthetic.at2" > "$tmp/half.at2"
cp "$here/cases/records/synthetic.at2" "$tmp/full.at2"
cp "$rec" "$tmp/record.ini"
sw() { "$BPSIM" sweep "$tmp/record.ini" --set solver.method=exact --set solver.t_end_s=20 \
       --vary base.record_file=full.at2,half.at2 --vary base.record_scale=9.80665,4.903325 \
       --no-progress "$@" >/dev/null 2>"$tmp/sw.err"; }
sw -j 1 -o "$tmp/s1"; sw -j 2 -o "$tmp/s2"
sw --shard 1/2 -o "$tmp/sh1"; sw --shard 2/2 -o "$tmp/sh2"
"$BPSIM" merge -o "$tmp/sm" "$tmp/sh1" "$tmp/sh2" >/dev/null 2>&1
strip() { sed 's/,[^,]*$//' "$1/sweep.csv"; }
if [ -f "$tmp/s1/sweep.csv" ] && [ "$(strip "$tmp/s1")" = "$(strip "$tmp/s2")" ] &&
   [ "$(strip "$tmp/s1")" = "$(strip "$tmp/sm")" ]; then
  ok "record suite x scale sweep: identical rows on -j 1, -j 2 and 2 shards"
else
  bad "sweep rows differ or missing: $(cat "$tmp/sw.err")"
fi
# the MPI farm (when OpenMPI is here: the MPI=1 build of tests/test_sweep.sh) gives the
# same rows
if command -v mpicc >/dev/null 2>&1 && command -v mpirun >/dev/null 2>&1; then
  env -u MAKEFLAGS -u MFLAGS -u MAKELEVEL make -s -C "$here" MPI=1 BUILD=build-mpi XCFLAGS= \
    build-mpi/bpsim >"$tmp/mpimake" 2>&1 || cat "$tmp/mpimake"
  if [ -x "$here/build-mpi/bpsim" ] && ldd "$here/build-mpi/bpsim" | grep -q libmpi; then
    mpirun -np 2 --oversubscribe --allow-run-as-root "$here/build-mpi/bpsim" sweep \
      "$tmp/record.ini" --set solver.method=exact --set solver.t_end_s=20 \
      --vary base.record_file=full.at2,half.at2 --vary base.record_scale=9.80665,4.903325 \
      --no-progress -o "$tmp/smpi" >/dev/null 2>"$tmp/mpi.err"
    [ -f "$tmp/smpi/sweep.csv" ] && [ "$(strip "$tmp/s1")" = "$(strip "$tmp/smpi")" ] &&
      ok "record suite x scale sweep on mpirun -np 2: the same rows" ||
      bad "MPI record sweep: $(head -c 300 "$tmp/mpi.err")"
  else
    bad "make MPI=1 did not build an MPI-linked bpsim"
  fi
else
  echo "  (OpenMPI not installed: the MPI record sweep is not run; tests/test_sweep.sh installs it)"
fi
# the file name is in the row; half.at2 at full scale = full.at2 at half scale, and half
# of full.at2 at full scale (the model is linear)
peaks=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "wL_peak_m") c = i; next }
  { gsub(/"/, "", $2); p[$2 "@" $3] = $c; n++ }
  END { a = p["full.at2@9.80665"]; b = p["half.at2@9.80665"]; h = p["full.at2@4.903325"]
        printf "%s %s %s %d", a, b, h, n }' "$tmp/s1/sweep.csv")
set -- $peaks
awk -v a="$1" -v b="$2" -v h="$3" -v n="$4" 'BEGIN { e1 = (b - a / 2) / a; e2 = (h - b) / a;
  if (e1 < 0) e1 = -e1; if (e2 < 0) e2 = -e2; exit !(n == 4 && a > 0 && e1 < 1e-6 && e2 < 1e-6) }' &&
  ok "rows name the file; half.at2 = full.at2 x 1/2 = full.at2 at half scale (wL peaks $1, $2, $3)" ||
  bad "record suite rows: $peaks"

echo "record: $n checks, $fail failed"
[ "$fail" -eq 0 ]
