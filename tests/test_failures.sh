#!/bin/sh
# test_failures.sh - failure handling as users meet it, beyond test_cli.sh:
#   - solver failures (max_steps too small; a right-hand side that overflows from a
#     valid-looking case): exit 3 with the CVODE flag, the time reached and a hint, and
#     the output directory untouched (earlier results kept byte for byte, no temporaries);
#   - tolerances: below the floor refused (exit 2), at the floor a run succeeds
#     (CV_TOO_MUCH_ACC cannot be reached from a case file, see test_failures.c);
#   - physically invalid or degenerate cases: refused with the key, value and range, or
#     computed (kappa_o at a coalescence point, a mode at w~ = 1) without NaN;
#   - unwritable outputs as root (chmod does not stop root): a path under a regular file,
#     /proc, a full disk (/dev/full behind the temporary name, a 16 KB tmpfs when mount is
#     allowed), a read-only tmpfs, a read-only directory for an unprivileged user (setpriv):
#     exit 4, a clear message, nothing committed, no temporaries left;
#   - SIGINT / SIGTERM during the integration and during the writing of the files.
# Every check is a plain check: a failure found once and fixed stays here as a regression.
. "$(dirname "$0")/lib.sh"
case $BPSIM in /*) ;; *) BPSIM=$(pwd)/$BPSIM;; esac
mounted=""
cleanup() {
  for m in $mounted; do umount "$m" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# regression DESCRIPTION STATUS: a failure found and fixed once, kept as a plain check
regression() { if [ "$2" -eq 0 ]; then ok "$1"; else bad "$1 (a fixed failure is back)"; fi; }

# run_expect CODE "PATTERN" -- command... : sets $rc, $tmp/out, $tmp/err; returns 0 when
# the exit status is CODE and stderr contains PATTERN (a fixed string)
run_expect() {
  code=$1; pat=$2; shift 3
  "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?
  [ "$rc" -eq "$code" ] || return 1
  [ -z "$pat" ] || grep -qF -- "$pat" "$tmp/err"
}
expect() {   # expect CODE "PATTERN" DESCRIPTION -- command...
  c=$1; p=$2; w=$3; shift 3
  if run_expect "$c" "$p" "$@"; then ok "$w (exit $c)"
  else bad "$w: exit $rc, want $c with '$p': $(head -c 300 "$tmp/err")"; fi
}
# no_outputs DIR: neither results nor temporaries in DIR (which may not exist)
no_outputs() {
  [ -d "$1" ] || return 0
  [ -z "$(ls -A "$1" 2>/dev/null)" ]
}
no_temporaries() { ! ls -A "$1" 2>/dev/null | grep -q '^\..*\.tmp$'; }
# the LD_PRELOAD shim that stands in for full disks and slow writes (tests/preload/io_shim.c)
shim="$tmp/io_shim.so"
${CC:-cc} -shared -fPIC -o "$shim" "$(dirname "$0")/preload/io_shim.c" -ldl ||
  { echo "test_failures: cannot build the I/O shim"; exit 1; }
# under AddressSanitizer a preloaded library comes before its runtime: allow that
case ${BPSIM_XCFLAGS:-} in
  *sanitize=address*) ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0"
                      export ASAN_OPTIONS ;;
esac

good="$tmp/good.ini"
good_case "$good"
cat >> "$good" <<'EOF'
[cable]
EA_N = 44.5
density_kg_m3 = 1100
modes = 6
[solver]
t_end_s = 1
[output]
dt_s = 0.1
snapshots_s = 0.5
EOF

echo "# solver failures leave the output directory as it was"
d="$tmp/keep"
expect 0 "" "a first run writes results" -- "$BPSIM" run "$good" -o "$d"
cp -p "$d/history.csv" "$tmp/h.before"; cp -p "$d/summary.json" "$tmp/s.before"
for m in bdf adams; do
  if run_expect 3 "CV_TOO_MUCH_WORK at t = " -- "$BPSIM" run "$good" --set solver.method=$m \
       --set solver.max_steps=4 --set output.snapshots_s=0.2,0.7 -o "$d" &&
     grep -qF "hint: raise solver.max_steps" "$tmp/err" && grep -qF "no output written" "$tmp/err"; then
    ok "$m, max_steps = 4: exit 3, flag, time, hint, 'no output written'"
  else bad "$m max_steps failure: exit $rc: $(head -c 300 "$tmp/err")"; fi
  if cmp -s "$d/history.csv" "$tmp/h.before" && cmp -s "$d/summary.json" "$tmp/s.before" &&
     no_temporaries "$d" && [ "$(ls -A "$d" | wc -l)" -eq 3 ]; then
    ok "$m: the earlier results are untouched, nothing added"
  else bad "$m: output directory changed: $(ls -A "$d" | tr '\n' ' ')"; fi
done
for t in cable axial; do
  expect 3 "CV_TOO_MUCH_WORK at t = " "model $t, max_steps = 2" -- "$BPSIM" run "$good" \
    --set model.type=$t --set solver.max_steps=2 -o "$tmp/fail-$t"
  no_outputs "$tmp/fail-$t" && ok "model $t: no output" || bad "model $t left output"
done
# a valid-looking case whose right-hand side is astronomically large (cable wave speed
# 4e149 m/s: density and area at their lower limits): CVODE's step collapses at t = 0
if run_expect 3 "CVODE failed with CV_" -- "$BPSIM" run "$good" --set model.type=cable \
     --set cable.density_kg_m3=1e-150 --set cable.area_m2=1e-150 -o "$tmp/huge" &&
   grep -qF " at t = 0 s" "$tmp/err" && grep -qF "hint: " "$tmp/err"; then
  ok "overflowing RHS (cable density 1e-150, area 1e-150): exit 3, flag, time, hint"
else bad "overflowing RHS: exit $rc: $(head -c 300 "$tmp/err")"; fi
no_outputs "$tmp/huge" && ok "overflowing RHS: no output" || bad "overflowing RHS left output"
# the delayed model must honour solver.max_steps like the others
run_expect 3 "CV_TOO_MUCH_WORK" -- "$BPSIM" run "$good" --set model.type=delayed \
  --set model.delay_s=0.001 --set solver.max_steps=3 -o "$tmp/fail-delayed"
regression "delayed model, max_steps = 3: exit 3 with CV_TOO_MUCH_WORK (got exit $rc)" $?
# ... and on erk it names ERKStep's flag, not CVODE's
if run_expect 3 "ERKStep failed with ARK_TOO_MUCH_WORK at t = " -- "$BPSIM" run "$good" \
     --set model.type=delayed --set model.delay_s=0.001 --set solver.method=erk \
     --set solver.max_steps=3 -o "$tmp/fail-delayed-erk" &&
   grep -qF "solver.max_steps" "$tmp/err" && ! grep -qF "CVODE" "$tmp/err"; then
  ok "delayed model on erk, max_steps = 3: exit 3, ERKStep's flag, the key, no CVODE"
else bad "delayed model on erk, max_steps = 3: exit $rc: $(head -c 300 "$tmp/err")"; fi
no_outputs "$tmp/fail-delayed-erk" && ok "delayed on erk: no output" || bad "delayed on erk left output"

echo "# tolerances"
expect 2 "solver.rtol = 1e-15: out of range (allowed: [1e-14, 1])" "rtol below the floor" -- \
  "$BPSIM" run "$good" --set solver.rtol=1e-15 -o "$tmp/tol"
expect 2 "solver.atol = 0: out of range (allowed: (0, 1]" "atol = 0" -- \
  "$BPSIM" run "$good" --set solver.atol=0 -o "$tmp/tol"
expect 0 "" "rtol = 1e-14, atol = 1e-300 runs (CV_TOO_MUCH_ACC unreachable)" -- \
  "$BPSIM" run "$good" --set solver.rtol=1e-14 --set solver.atol=1e-300 -o "$tmp/tol"
grep -qi nan "$tmp/tol/history.csv" && bad "rtol 1e-14: NaN in history" || ok "rtol 1e-14: finite history"

echo "# physically invalid cases are refused with key, value and range"
for kv in "beam.length_m=0|(0, 10000] m" "beam.length_m=-5|(0, 10000] m" \
          "pendulum.mass_kg=-0.07|(0, 1e+09] kg" "pendulum.length_m=0|(0, 10000] m" \
          "beam.mass_per_length_kg_m=0|(0, 1e+06] kg/m" "beam.EI_Nm2=0|(0, 1e+12] N m^2" \
          "pendulum.g_m_s2=0|(0, 1000] m/s^2" "beam.mu_r=0|[0.001, 1e+09]" \
          "beam.kappa_o=0|[0.01, 100]" "beam.damping_ratio=1|[0, 1)" \
          "cable.EA_N=0|(0, 1e+12] N" "base.frequency_hz=0|(0, 10000] Hz" \
          "base.duration_s=0|(0, inf] s" "model.flex_modes=0|[1, 200]" \
          "solver.max_step_s=-1|[0, inf) s" "output.dt_s=0|(0, 1e+06] s"; do
  a=${kv%%|*}; r=${kv#*|}; k=${a%%=*}; v=${a#*=}
  expect 2 "$k = $v: out of range (allowed: $r)" "$k = $v refused" -- \
    "$BPSIM" run "$good" --set "$a" -o "$tmp/inv"
done
no_outputs "$tmp/inv" && ok "refused cases wrote nothing" || bad "a refused case wrote output"
# the cable model with the pendulum mass given as beam.mu_r but no beam: mp would be 0/NaN
printf '[pendulum]\nlength_m = 5\n[beam]\nmu_r = 50\n[cable]\nEA_N = 44.5\ndensity_kg_m3 = 1100\n[model]\ntype = cable\n[solver]\nt_end_s = 0.1\n[output]\ndt_s = 0.01\n' > "$tmp/cmu.ini"
run_expect 2 "mu_r" -- "$BPSIM" run "$tmp/cmu.ini" -o "$tmp/cmu"
st=$?
[ "$st" -ne 0 ] && [ -f "$tmp/cmu/history.csv" ] && grep -qi nan "$tmp/cmu/history.csv" &&
  echo "       (now: exit $rc, NaN in $(head -1 "$tmp/cmu/history.csv" | cut -d, -f4))"
regression "cable model with beam.mu_r and no beam: refused (exit 2), not mp = 0 and NaN" $st

echo "# degenerate cases are computed without NaN (the weightless closed form's: beam.gravity = none)"
for kv in "1.875104068711961|coalescence point (cantilever root 1)" \
          "4.694091132974175|coalescence point (cantilever root 2)" \
          "3.926602312047919|a mode at w~ = 1 (clamped-pinned root)"; do
  k=${kv%%|*}; w=${kv#*|}
  if run_expect 0 "" -- "$BPSIM" modes "$good" --set beam.gravity=none --set beam.kappa_o=$k --modes 4 &&
     ! grep -qi 'nan\|inf' "$tmp/out"; then ok "modes at kappa_o = $k, $w: finite"
  else bad "modes at kappa_o = $k: exit $rc $(head -c 300 "$tmp/err")"; fi
  for m in bdf exact; do
    if run_expect 0 "" -- "$BPSIM" run "$good" --set beam.gravity=none --set beam.kappa_o=$k --set solver.method=$m \
         -o "$tmp/deg" && ! grep -qi 'nan\|inf' "$tmp/deg/history.csv"; then
      ok "run ($m) at kappa_o = $k: finite"
    else bad "run ($m) at kappa_o = $k: exit $rc $(head -c 300 "$tmp/err")"; fi
  done
done
"$BPSIM" modes "$good" --set beam.gravity=none --set beam.kappa_o=3.926602312047919 --modes 3 > "$tmp/m.txt" 2>&1
awk 'NR > 2 && $3 == "1.000000" { f = 1 } END { exit !f }' "$tmp/m.txt" &&
  ok "kappa_o = 3.926602312047919: w~ = 1.000000 is a mode" || bad "no w~ = 1 mode: $(cat "$tmp/m.txt")"
# the base stops exactly on an output time, written as users write it (0.3 s = 3 x 0.1 s)
for ts in 0.3 0.6 0.7; do
  run_expect 0 "" -- "$BPSIM" run "$good" --set base.duration_s=$ts -o "$tmp/stop"
  st=$?
  [ "$st" -ne 0 ] && echo "       (now: exit $rc: $(head -c 160 "$tmp/err"))"
  regression "base.duration_s = $ts with output.dt_s = 0.1: runs" $st
done

echo "# unwritable outputs"
printf 'x' > "$tmp/afile"
expect 4 "cannot create directory" "output under a regular file" -- \
  "$BPSIM" run "$good" -o "$tmp/afile/sub"
[ "$(cat "$tmp/afile")" = x ] && ok "the regular file is untouched" || bad "regular file changed"
expect 4 "cannot create directory /proc/bpsim" "output under /proc" -- \
  "$BPSIM" run "$good" -o /proc/bpsim-failures-test
# disk full: /dev/full behind the temporary of history.csv (the first file written) and
# of summary.json (the last): the LD_PRELOAD shim tests/preload/io_shim.c swaps the
# descriptor once bpsim has created the temporary (planting a link at its name no longer
# works: bpsim creates temporaries with O_EXCL|O_NOFOLLOW under random names)
d="$tmp/full"; mkdir -p "$d"
if run_expect 4 "No space left on device" -- env LD_PRELOAD="$shim" BPSIM_SHIM_NAME=history.csv \
     BPSIM_SHIM_MODE=full "$BPSIM" run "$good" -o "$d"; then
  ok "disk full on history.csv: exit 4, the real errno ('No space left on device')"
else bad "disk full: exit $rc: $(head -c 300 "$tmp/err")"; fi
no_outputs "$d" && ok "disk full: nothing committed, no temporaries" || bad "disk full left: $(ls -A "$d")"
# disk full on the last file: the files already written are not committed either
d="$tmp/full2"; mkdir -p "$d"
if run_expect 4 "No space left on device" -- env LD_PRELOAD="$shim" BPSIM_SHIM_NAME=summary.json \
     BPSIM_SHIM_MODE=full "$BPSIM" run "$good" -o "$d"; then ok "disk full on summary.json: exit 4"
else bad "disk full on summary.json: exit $rc: $(head -c 300 "$tmp/err")"; fi
no_outputs "$d" && ok "disk full on summary.json: history.csv and snapshots.csv not committed" ||
  bad "disk full on summary.json left: $(ls -A "$d")"
# a real full file system and a read-only one (tmpfs; needs mount privileges)
mkdir -p "$tmp/tfs"
if mount -t tmpfs -o size=16k tmpfs "$tmp/tfs" 2>/dev/null; then
  mounted="$tmp/tfs"
  expect 4 "No space left on device" "16 KB tmpfs, 2000-row history" -- \
    "$BPSIM" run "$good" --set solver.t_end_s=20 --set output.dt_s=0.01 -o "$tmp/tfs/o"
  no_outputs "$tmp/tfs/o" && ok "full tmpfs: nothing left" || bad "full tmpfs left: $(ls -A "$tmp/tfs/o")"
  if mount -o remount,ro "$tmp/tfs" 2>/dev/null; then
    expect 4 "Read-only file system" "read-only file system" -- "$BPSIM" run "$good" -o "$tmp/tfs/o"
  else skip "read-only remount not permitted"; fi
else
  skip "tmpfs mount not permitted here (full and read-only file systems untested)"
fi
# a read-only directory, for a user root is not: setpriv to nobody
if [ "$(id -u)" -ne 0 ]; then
  mkdir -p "$tmp/ro"; chmod 555 "$tmp/ro"
  expect 4 "Permission denied" "read-only directory" -- "$BPSIM" run "$good" -o "$tmp/ro/x"
elif command -v setpriv >/dev/null 2>&1 && setpriv --reuid=65534 --regid=65534 --clear-groups true 2>/dev/null; then
  pub=$(mktemp -d /tmp/bpsim-ro.XXXXXX); chmod 755 "$pub"; cp "$good" "$pub/good.ini"
  chmod 644 "$pub/good.ini"; mkdir "$pub/ro"; chmod 555 "$pub/ro"
  if setpriv --reuid=65534 --regid=65534 --clear-groups test -x "$BPSIM"; then
    expect 4 "Permission denied" "read-only directory (as nobody)" -- setpriv --reuid=65534 \
      --regid=65534 --clear-groups "$BPSIM" run "$pub/good.ini" -o "$pub/ro/x"
    expect 4 "Permission denied" "read-only existing output directory (as nobody)" -- \
      setpriv --reuid=65534 --regid=65534 --clear-groups "$BPSIM" run "$pub/good.ini" -o "$pub/ro"
    no_outputs "$pub/ro" && ok "read-only directory: nothing written" || bad "ro dir: $(ls -A "$pub/ro")"
  else skip "$BPSIM is not executable by nobody"; fi
  rm -rf "$pub"
else
  skip "read-only directory: running as root without setpriv"
fi

echo "# signals"
# a non-interactive shell starts background commands with SIGINT ignored: restore the
# default disposition for bpsim (GNU env), as a terminal or a job scheduler would have it
if env --default-signal=INT true 2>/dev/null; then dflt="env --default-signal=INT,TERM"
else dflt="env"; echo "  (env --default-signal not available: SIGINT checks may not apply)"; fi
long="$tmp/long.ini"
sed 's/^t_end_s = 1$/t_end_s = 100000/; s/^dt_s = 0.1$/dt_s = 10/; /^snapshots_s/d' "$good" > "$long"
for sig in INT TERM; do
  d="$tmp/sig-$sig"
  $dflt "$BPSIM" run "$long" --set model.flex_modes=60 -o "$d" >/dev/null 2>&1 &
  pid=$!
  sleep 1
  kill -s $sig $pid 2>/dev/null
  ( sleep 20; kill -9 $pid 2>/dev/null ) & dog=$!
  wait $pid; st=$?
  kill $dog 2>/dev/null; wait $dog 2>/dev/null
  want=130; [ $sig = TERM ] && want=143
  if [ $st -eq $want ]; then ok "SIG$sig during the integration ends the run (status $st)"
  else bad "SIG$sig: status $st (the run finished before the signal?)"; fi
  no_outputs "$d" && ok "SIG$sig during the integration: no files" || bad "SIG$sig left: $(ls -A "$d")"
done
# during the writing: the shim (tests/preload/io_shim.c) holds bpsim there; signal it.
#   - history.csv (the first file): its descriptor is a FIFO nobody reads, so bpsim
#     blocks inside a write once the pipe is full; SIGINT and SIGHUP;
#   - summary.json (the last file): bpsim blocks in its open, with the temporaries of
#     history.csv and snapshots.csv already written; SIGTERM.
# Each must exit 128 + signal, commit nothing and remove every temporary.
wdflt=$dflt; [ "$dflt" = env ] || wdflt="env --default-signal=INT,TERM,HUP"
for spec in INT:history.csv:fifo TERM:summary.json:hold HUP:history.csv:fifo; do
  sig=${spec%%:*}; f=${spec#*:}; mode=${f#*:}; f=${f%%:*}
  d="$tmp/sig-write-$sig"; mkdir -p "$d"; rm -f "$tmp/reading" "$tmp/fifo"; mkfifo "$tmp/fifo"
  $wdflt LD_PRELOAD="$shim" BPSIM_SHIM_NAME=$f BPSIM_SHIM_MODE=$mode BPSIM_SHIM_FIFO="$tmp/fifo" \
    BPSIM_SHIM_MARK="$tmp/reading" "$BPSIM" run "$good" --set solver.t_end_s=20 \
    --set output.dt_s=0.01 -o "$d" >/dev/null 2>&1 &
  pid=$!
  i=0; while [ ! -e "$tmp/reading" ] && [ $i -lt 200 ]; do sleep 0.1; i=$((i+1)); done
  if [ -e "$tmp/reading" ]; then
    sleep 0.5
    kill -s $sig $pid 2>/dev/null
    ( sleep 20; kill -9 $pid 2>/dev/null ) & dog=$!
    wait $pid; st=$?
    kill $dog 2>/dev/null; wait $dog 2>/dev/null
    want=130; [ $sig = TERM ] && want=143; [ $sig = HUP ] && want=129
    [ $st -eq $want ] && ok "SIG$sig while writing $f ends the run (status $st)" ||
      bad "SIG$sig while writing $f: status $st, want $want"
    [ ! -e "$d/history.csv" ] && [ ! -e "$d/snapshots.csv" ] && [ ! -e "$d/summary.json" ] &&
      ok "SIG$sig while writing $f: nothing committed" || bad "SIG$sig while writing $f committed: $(ls -A "$d")"
    no_temporaries "$d"; st=$?
    [ $st -ne 0 ] && echo "       (left behind: $(ls -A "$d" | tr '\n' ' '))"
    regression "SIG$sig while writing $f: the temporary files are removed" $st
  else
    kill $pid 2>/dev/null; wait $pid 2>/dev/null
    bad "SIG$sig while writing $f: bpsim never reached the write (shim set-up failed)"
  fi
done

echo "# case-file lines"
# bpsim reads each physical line itself and hands libinih (Debian: INI_MAX_LINE = 200) a
# blank line for a comment, the line when it fits, or the reduced key line; longer key
# lines keep their value aside; only a key = value longer than 16384 characters is refused
{ printf '; %0240d\n' 0; cat "$good"; } > "$tmp/longcomment.ini"
run_expect 0 "" -- "$BPSIM" run "$tmp/longcomment.ini" -o "$tmp/lc"; st=$?
[ "$st" -ne 0 ] && echo "       (now: $(head -c 160 "$tmp/err"))"
regression "a 242-character comment line is accepted" $st
"$BPSIM" run "$good" -o "$tmp/lc0" >/dev/null 2>&1
for form in '; %05000d' '# %05000d' '   ;%05000d' '\t# %05000d'; do
  { printf "$form\\n" 0; cat "$good"; } > "$tmp/lc5k.ini"
  if run_expect 0 "" -- "$BPSIM" run "$tmp/lc5k.ini" -o "$tmp/lc5k" &&
     cmp -s "$tmp/lc0/history.csv" "$tmp/lc5k/history.csv"; then
    ok "a 5000-character comment line ('$(printf "$form" 0 | cut -c1-4)...'): accepted, same results"
  else bad "5000-character comment line '$form': exit $rc: $(head -c 200 "$tmp/err")"; fi
done
snap=$(awk 'BEGIN { for (i = 1; i <= 40; i++) printf "%s%.3f", (i > 1 ? ", " : ""), i * 0.02 }')
{ cat "$good" | sed '/^snapshots_s/d'; echo "snapshots_s = $snap"; } > "$tmp/longlist.ini"
run_expect 0 "" -- "$BPSIM" run "$tmp/longlist.ini" -o "$tmp/ll"
st=$?
[ "$st" -ne 0 ] && echo "       (now: $(head -c 160 "$tmp/err"))"
regression "a 40-value snapshots_s line (${#snap} characters): accepted" $st
[ "$st" -eq 0 ] && [ "$(head -1 "$tmp/ll/snapshots.csv" | tr ',' '\n' | grep -c '^w_m_at_')" -eq 40 ] &&
  ok "the 40 snapshots are all taken" || bad "40 snapshots: $(head -1 "$tmp/ll/snapshots.csv" | head -c 200)"
# the longest list bpsim takes: 64 values with 17 digits, then an inline comment
snap=$(awk 'BEGIN { for (i = 1; i <= 64; i++) printf "%s%.17f", (i > 1 ? ", " : ""), i * 0.015 }')
{ sed '/^snapshots_s/d' "$good"; echo "snapshots_s   =   $snap   ; 64 snapshots"; } > "$tmp/l64.ini"
if run_expect 0 "" -- "$BPSIM" run "$tmp/l64.ini" -o "$tmp/l64" &&
   [ "$(head -1 "$tmp/l64/snapshots.csv" | tr ',' '\n' | grep -c '^w_m_at_')" -eq 64 ]; then
  ok "a 64-value snapshots_s line (${#snap} characters) with an inline comment: 64 snapshots"
else bad "64-value list: exit $rc: $(head -c 200 "$tmp/err")"; fi
# a long inline comment after a short key line
pad=$(printf '%0600d' 0)
sed "s/^t_end_s = 1\$/t_end_s = 0.5 ; $pad/" "$good" > "$tmp/ic.ini"
if run_expect 0 "" -- "$BPSIM" run "$tmp/ic.ini" -o "$tmp/ic" &&
   [ "$(wc -l < "$tmp/ic/history.csv")" -eq 7 ]; then
  ok "a 600-character inline comment: accepted, the value (t_end_s = 0.5) read"
else bad "long inline comment: exit $rc: $(head -c 200 "$tmp/err")"; fi
# the inline-comment grammar is libinih's for long lines too: the same line, short and
# made long by blanks (which carry no meaning), gives the same result, message included
spaces=$(printf '%300s' '')
for l in 't_end_s = 0.5 ; c' 't_end_s = 0.5;c' 't_end_s =;0.5' 't_end_s = ;0.5' \
         't_end_s : 0.5' 't_end_s = 0.5 # c' 't_end_s ; = 0.5' 't_end_s = 0.5	;tab' \
         't_end_s = 0.5 ; c = 2' '[solver] ; x' '[solver'; do
  mkdir -p "$tmp/gs" "$tmp/gl"
  printf '%s\n' "$l" > "$tmp/line"
  awk -v L="$l" '/^t_end_s = 1$/ { print L; next } { print }' "$good" > "$tmp/gs/g.ini"
  awk -v L="$l" -v P="$spaces" '/^t_end_s = 1$/ { if (L ~ /^\[/) { print L P } else {
        i = match(L, /[=:;]/); print substr(L, 1, i - 1) P substr(L, i) }; next } { print }' \
    "$good" > "$tmp/gl/g.ini"
  (cd "$tmp/gs" && "$BPSIM" run g.ini -o o >out 2>err; echo $? > rc)
  (cd "$tmp/gl" && "$BPSIM" run g.ini -o o >out 2>err; echo $? > rc)
  if [ "$(awk '{ print length }' "$tmp/gl/g.ini" | sort -n | tail -1)" -gt 300 ] &&
     cmp -s "$tmp/gs/rc" "$tmp/gl/rc" && cmp -s "$tmp/gs/err" "$tmp/gl/err"; then
    ok "'$l': the same as a 300-character line (exit $(cat "$tmp/gs/rc"))"
  else bad "'$l': short exit $(cat "$tmp/gs/rc") '$(head -c 120 "$tmp/gs/err")', long exit $(cat "$tmp/gl/rc") '$(head -c 120 "$tmp/gl/err")'"; fi
  rm -rf "$tmp/gs" "$tmp/gl"
done
# CRLF line endings, with a long comment and a long list
{ printf '; %0500d\n' 0; cat "$tmp/longlist.ini"; } | sed 's/$/\r/' > "$tmp/crlf.ini"
if run_expect 0 "" -- "$BPSIM" run "$tmp/crlf.ini" -o "$tmp/crlf" &&
   cmp -s "$tmp/crlf/history.csv" "$tmp/ll/history.csv" &&
   cmp -s "$tmp/crlf/snapshots.csv" "$tmp/ll/snapshots.csv"; then
  ok "CRLF line endings (long comment, long list): the same results as LF"
else bad "CRLF: exit $rc: $(head -c 200 "$tmp/err")"; fi
# a key line too long: refused, naming file:line, the key and the limit
big=$(awk 'BEGIN { for (i = 1; i <= 2500; i++) printf "%s%.5f", (i > 1 ? ", " : ""), i * 0.0001 }')
{ printf '; %0300d\n' 0; sed '/^snapshots_s/d' "$good"; echo "snapshots_s = $big"; } > "$tmp/toolong.ini"
n_line=$(wc -l < "$tmp/toolong.ini")
# N counts key=value without the blanks around '=' (and without comments)
expect 2 "toolong.ini:$n_line: output.snapshots_s = 0.00010, 0.00020, 0.00030, 0.00040, 0.00...: line too long ($((12 + ${#big})) characters" \
  "a $((14 + ${#big}))-character key line: refused with file:line, key, value and the limit" -- \
  "$BPSIM" run "$tmp/toolong.ini" -o "$tmp/tl"
grep -qF "characters; at most 16384)" "$tmp/err" && ok "the message gives the limit (16384)" ||
  bad "too long: $(head -c 300 "$tmp/err")"
no_outputs "$tmp/tl" && ok "the refused case wrote nothing" || bad "too long line left output"
# line numbers of later errors after long lines (comment, list, inline comment)
{ printf '; %05000d\n' 0; sed "s/^t_end_s = 1\$/t_end_s = 1 ; $pad/" "$tmp/longlist.ini"
  printf '# %03000d\n[solver]\n' 0; echo "t_end_s = 2"; } > "$tmp/later.ini"
n_line=$(wc -l < "$tmp/later.ini")
first=$(grep -n '^t_end_s' "$tmp/later.ini" | head -1 | cut -d: -f1)
expect 2 "later.ini:$n_line: solver.t_end_s = 2: key given twice (first at line $first)" \
  "after long lines, a duplicate key names its line ($n_line) and the first ($first)" -- \
  "$BPSIM" run "$tmp/later.ini" -o "$tmp/lat"
{ printf '; %05000d\n' 0; cat "$tmp/longlist.ini"; echo "this is not ini"; } > "$tmp/later2.ini"
n_line=$(wc -l < "$tmp/later2.ini")
expect 2 "later2.ini:$n_line: malformed line" "after long lines, a malformed line is line $n_line" -- \
  "$BPSIM" run "$tmp/later2.ini" -o "$tmp/lat"
{ cat "$tmp/longlist.ini"; echo "snapshots_s = $snap"; } > "$tmp/dup.ini"
n_line=$(wc -l < "$tmp/dup.ini")
expect 2 "dup.ini:$n_line: output.snapshots_s = 0.01500000000000000, 0.03" \
  "a long list given twice: refused at line $n_line" -- "$BPSIM" run "$tmp/dup.ini" -o "$tmp/lat"
grep -qF "key given twice (first at line $((n_line - 1)))" "$tmp/err" && ok "... naming the first line" ||
  bad "long duplicate: $(head -c 300 "$tmp/err")"
{ sed '/^snapshots_s/d' "$good"; echo "snapshots_s = $snap, 0.99"; } > "$tmp/l65.ini"
expect 2 "more than 64 values" "a 65-value list: refused (more than 64 values)" -- \
  "$BPSIM" run "$tmp/l65.ini" -o "$tmp/lat"
sed 's/^length_m = 5$/  length_m = 5/' "$good" > "$tmp/ws.ini"
run_expect 0 "" -- "$BPSIM" run "$tmp/ws.ini" -o "$tmp/ind"; st=$?
if [ "$st" -ne 0 ] && grep -qi "indented\|leading white" "$tmp/err"; then st=0; fi
[ "$st" -ne 0 ] && echo "       (now: $(head -c 160 "$tmp/err"))"
regression "an indented key line is read as a key (or refused as indented)" $st

echo "failures: $n checks, $fail failed"
[ "$fail" -eq 0 ]
