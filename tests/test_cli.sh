#!/bin/sh
# test_cli.sh - the command line as users meet it: every class of bad input gives its own
# message (file:line, key, value, allowed range) and exit 2; a solver failure exits 3 with
# the CVODE flag, the time reached and a hint, and leaves no output; an unwritable output
# directory exits 4; the public CSV headers are exactly the documented ones.
. "$(dirname "$0")/lib.sh"
trap 'chmod -R u+w "$tmp" 2>/dev/null; rm -rf "$tmp"' EXIT

# expect CODE "PATTERN" DESCRIPTION -- command...
expect() {
  code=$1; pat=$2; what=$3; shift 4
  "$@" >"$tmp/out" 2>"$tmp/err"; rc=$?
  if [ "$rc" -ne "$code" ]; then bad "$what: exit $rc, want $code ($(head -c 300 "$tmp/err"))"; return; fi
  if [ -n "$pat" ] && ! grep -q -- "$pat" "$tmp/err"; then
    bad "$what: stderr lacks '$pat': $(head -c 300 "$tmp/err")"; return
  fi
  ok "$what (exit $code)"
}

good="$tmp/good.ini"
good_case "$good"
cat >> "$good" <<'EOF'
[solver]
t_end_s = 1
[output]
dt_s = 0.1
EOF

# case file variants: sed expression -> expected message
mk() { sed "$1" "$good" > "$tmp/c.ini"; }

mk '/^EI_Nm2/d'
expect 2 "beam.EI_Nm2: missing required key" "missing key" -- "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
mk 's/^length_m = 5$/lenght_m = 5/;2,4!b'
mk '3s/length_m/lenght_m/'
expect 2 "c.ini:3: beam.lenght_m = 5: unknown key" "unknown key" -- "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
mk '1s/.*/[beem]/'
expect 2 "unknown section \[beem\]" "unknown section" -- "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
mk 's/^EI_Nm2 = 57.4/EI_Nm2 = -57.4/'
expect 2 "c.ini:2: beam.EI_Nm2 = -57.4: out of range (allowed: (0, 1e+12] N m^2)" "negative value" -- "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
mk 's/^mass_kg = 0.07/mass_kg = 0/'
expect 2 "c.ini:6: pendulum.mass_kg = 0: out of range" "zero value" -- "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
mk 's/^amplitude_m = 0.01/amplitude_m = nan/'
expect 2 "base.amplitude_m = nan: not a finite number" "NaN value" -- "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
mk 's/^frequency_hz = 0.4/frequency_hz = 0.4Hz/'
expect 2 "base.frequency_hz = 0.4Hz: not a finite number (allowed: (0, 10000] Hz)" "malformed number" -- "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
mk 's/^t_end_s = 1/t_end_s = 1\nt_end_s = 2/'
expect 2 "key given twice (first at line" "duplicate key" -- "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
mk 's/^\[solver\]/[solver]\nmethod = rk4/'
expect 2 "solver.method = rk4: unknown value (allowed: bdf | adams | exact | erk | auto)" "bad enum" -- "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
mk 's/^\[solver\]/[solver]\nmax_steps = 2.5/'
expect 2 "solver.max_steps = 2.5: not an integer" "non-integer" -- "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
mk 's/^dt_s = 0.1/dt_s = 5/'
expect 2 "output.dt_s = 5: must not exceed solver.t_end_s" "inconsistent keys" -- "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
mk 's/^length_m = 5$/this is not ini/'
expect 2 "c.ini:3: malformed line" "malformed line" -- "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
expect 2 "cannot read the case file" "unreadable file" -- "$BPSIM" run "$tmp/nonexistent.ini" -o "$tmp/o"
expect 2 "expected --set section.key=value" "bad --set syntax" -- "$BPSIM" run "$good" --set beamEI=3 -o "$tmp/o"
expect 2 "\-\-set: beam.EJ = 3: unknown key" "bad --set key" -- "$BPSIM" run "$good" --set beam.EJ=3 -o "$tmp/o"
expect 2 "\-\-set: beam.EI_Nm2 = abc: not a finite number" "bad --set value" -- "$BPSIM" run "$good" --set beam.EI_Nm2=abc -o "$tmp/o"
expect 2 "unknown option" "unknown option" -- "$BPSIM" run "$good" --frobnicate
expect 2 "unknown command" "unknown command" -- "$BPSIM" frobnicate
printf '[beam]\ngravity = none\nkappa_o = 1.98\nmu_r = 50\n[base]\namplitude_m = 0.01\nfrequency_hz = 0.4\n' > "$tmp/nd.ini"
expect 2 "only accepted by .bpsim modes." "nondimensional form refused by run" -- "$BPSIM" run "$tmp/nd.ini" -o "$tmp/o"
expect 0 "" "nondimensional form accepted by modes" -- "$BPSIM" modes "$tmp/nd.ini" --modes 2
grep -q "0.808056" "$tmp/out" && ok "nondimensional modes give w1 = 0.8081" || bad "nd modes output"
# the beam's own weight (docs/gravity.md): a case file defaults to hanging, which moves w1
sed '/^gravity = none$/d' "$tmp/nd.ini" > "$tmp/nd-hanging.ini"
expect 0 "" "a case without beam.gravity is accepted" -- "$BPSIM" modes "$tmp/nd-hanging.ini" --modes 2
grep -q "gravity = hanging: gamma = mb g lb^3/EbIb = 15.3695" "$tmp/out" && ok "... as hanging, gamma = kappa_o^4 printed" || bad "no hanging gamma line"
grep -q "0.808056" "$tmp/out" && bad "hanging modes equal the weightless ones" || ok "hanging modes differ from the weightless ones"
expect 2 "beam.gravity = standing: the standing beam buckles under its own weight and the pendulum's .gamma = mb g lb^3/EbIb = 14.9543, tip load mp g lb^2/EbIb = 0.299085.: EbIb = 57.4 N m^2 must exceed the critical 116.117 N m^2" \
  "the standing paper beam is refused with gamma, tip load and the critical EI" -- "$BPSIM" run "$good" --set beam.gravity=standing -o "$tmp/o"
expect 2 "belong to the --kappa-o sweep" "--gravity without --kappa-o refused" -- "$BPSIM" modes "$good" --gravity hanging
expect 2 "expected none, hanging or standing" "--gravity with a bad name refused" -- "$BPSIM" modes --kappa-o 1:2:3 --mu-r 50 --gravity up
"$BPSIM" modes --kappa-o 0.5:4:7 --mu-r 50 -o "$tmp/f3a" >/dev/null 2>&1
"$BPSIM" modes --kappa-o 0.5:4:7 --mu-r 50 --gravity none --lc-over-lb 1 -o "$tmp/f3b" >/dev/null 2>&1
cmp -s "$tmp/f3a/modes_sweep.csv" "$tmp/f3b/modes_sweep.csv" && ok "--kappa-o sweep: --gravity defaults to none" ||
  bad "--kappa-o sweep without --gravity differs from --gravity none"
expect 2 "buckles under its own weight and the pendulum's at kappa_o = 1.8125 (gamma = 10.7923" "standing --kappa-o sweep stops where the beam buckles" -- \
  "$BPSIM" modes --kappa-o 0.5:4:9 --mu-r 50 --gravity standing -o "$tmp/f3c"
[ -e "$tmp/o" ] && bad "a refused case left output behind" || ok "refused cases wrote nothing"

# --set overrides a file value
expect 0 "" "--set overrides" -- "$BPSIM" run "$good" --set solver.t_end_s=0.5 -o "$tmp/set"
rows=$(wc -l < "$tmp/set/history.csv")
[ "$rows" -eq 7 ] && ok "--set solver.t_end_s=0.5 gives 6 rows + header" || bad "--set: $rows lines"

# solver.error_norm: the value echoed in summary.json's solver object; a bad one refused
expect 0 "" "solver.error_norm = response runs" -- "$BPSIM" run "$good" --set solver.t_end_s=0.5 \
  --set solver.error_norm=response -o "$tmp/errnorm"
grep -q '"error_norm":[[:space:]]*"response"' "$tmp/errnorm/summary.json" &&
  ok "summary.json echoes solver.error_norm" || bad "summary.json lacks error_norm = response"
expect 2 "solver.error_norm = relative: unknown value (allowed: component | response)" \
  "bad solver.error_norm" -- "$BPSIM" run "$good" --set solver.error_norm=relative -o "$tmp/o"

# solver failure: exit 3, flag, time and hint, nothing written
expect 3 "CV_TOO_MUCH_WORK at t = " "solver failure (max_steps)" -- "$BPSIM" run "$good" --set solver.max_steps=5 -o "$tmp/fail"
grep -q "hint: raise solver.max_steps" "$tmp/err" && ok "solver failure gives a hint" || bad "no hint"
[ -e "$tmp/fail/history.csv" ] && bad "failed run left history.csv" || ok "failed run left no history.csv"

# unwritable output directory: exit 4 and no partial files (skipped as root: root may write)
mkdir -p "$tmp/ro"; chmod 555 "$tmp/ro"
if [ "$(id -u)" -ne 0 ]; then
  expect 4 "cannot" "read-only output directory" -- "$BPSIM" run "$good" -o "$tmp/ro/x"
else
  printf 'x' > "$tmp/file"
  expect 4 "not a directory" "output path is a file" -- "$BPSIM" run "$good" -o "$tmp/file"
fi

# public headers
expect 0 "" "good run" -- "$BPSIM" run "$good" -o "$tmp/run"
h=$(head -1 "$tmp/run/history.csv")
# the eight original columns, unchanged, then the base's velocity and acceleration (appended)
[ "$h" = "t_s,base_m,wL_m,wL_rel_m,yp_m,phi_rad,dwL_dt_m_s,Q_N,base_vel_m_s,base_acc_m_s2" ] &&
  ok "history.csv header" || bad "history header: $h"
python3 -c "import json,sys; d=json.load(open('$tmp/run/summary.json')); assert d['peaks']['wL_m']['max_abs']>0 and 'steps' in d['solver']" \
  && ok "summary.json has peaks and solver statistics" || bad "summary.json"
ls -a "$tmp/run" | grep -q '^\..*\.tmp$' && bad "temporary files left" || ok "no temporary files left"
expect 0 "" "modes -o" -- "$BPSIM" modes "$good" --modes 3 -o "$tmp/modes"
h=$(head -1 "$tmp/modes/modes.csv")
# the eight original columns, unchanged, then the N columns again under names with their
# unit (every physical column names its SI unit)
[ "$h" = "mode,omega_rad_s,w_tilde,kappa_over_pi,wL_over_wmx,log10_yp_over_wmx,Njj,Nbj,Njj_kg,Nbj_kg" ] && ok "modes.csv header" || bad "modes header: $h"
awk -F, 'NR > 1 && ($7 != $9 || $8 != $10) { bad = 1 } END { exit bad || NR < 4 }' \
  "$tmp/modes/modes.csv" && ok "modes.csv: Njj_kg, Nbj_kg repeat Njj, Nbj" || bad "modes.csv N columns differ"
expect 0 "" "modes --cable -o" -- "$BPSIM" modes "$root/cases/cable-fig7.ini" --cable --modes 3 -o "$tmp/mcab"
[ "$(head -1 "$tmp/mcab/cable_modes.csv")" = "mode,omega_rad_s,k_lc,Njj,Nbj,Njj_kg,Nbj_s2" ] &&
  ok "cable_modes.csv header (Njj_kg, Nbj_s2 appended)" || bad "cable_modes header: $(head -1 "$tmp/mcab/cable_modes.csv")"
expect 0 "" "modes --axial -o" -- "$BPSIM" modes "$root/cases/axial-fig9.ini" --axial --modes 3 -o "$tmp/max"
[ "$(head -1 "$tmp/max/axial_modes.csv")" = "mode,omega_rad_s,Njj,Nbj,Njj_kg,Nbj_s2" ] &&
  ok "axial_modes.csv header (Njj_kg, Nbj_s2 appended)" || bad "axial_modes header: $(head -1 "$tmp/max/axial_modes.csv")"
[ "$(head -1 "$tmp/modes/shapes.csv")" = "x_m,psi_1,psi_2,psi_3" ] && ok "shapes.csv header" || bad "shapes header"
expect 0 "" "modes sweep" -- "$BPSIM" modes --kappa-o 0.5:4:8 --mu-r 50 --modes 2 -o "$tmp/sw"
[ "$(head -1 "$tmp/sw/modes_sweep.csv")" = "kappa_o,mu_r,w_tilde_1,kappa_over_pi_1,wL_over_wmx_1,log10_yp_over_wmx_1,w_tilde_2,kappa_over_pi_2,wL_over_wmx_2,log10_yp_over_wmx_2" ] \
  && ok "modes_sweep.csv header" || bad "modes_sweep header: $(head -1 "$tmp/sw/modes_sweep.csv")"
[ "$(wc -l < "$tmp/sw/modes_sweep.csv")" -eq 9 ] && ok "8 sweep rows" || bad "sweep rows"
expect 2 "expected A:B:N" "bad --kappa-o" -- "$BPSIM" modes --kappa-o 1:2 --mu-r 5

# the initial swing: case keys of the coupled, linear and delayed models, refused by the
# cable and axial models and without the pendulum
printf '[cable]\nEA_N = 44.5\ndensity_kg_m3 = 1100\n[model]\ntype = coupled\ninitial_angle_rad = 0.5\n' > "$tmp/cpl.ini"
sed 's/^amplitude_m = 0.01/amplitude_m = 0/' "$good" > "$tmp/c0.ini"
cat "$tmp/c0.ini" "$tmp/cpl.ini" > "$tmp/swing.ini"
expect 0 "" "coupled model from model.initial_angle_rad = 0.5" -- "$BPSIM" run "$tmp/swing.ini" -o "$tmp/sw0"
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "theta_rad") c = i }
         NR == 2 { exit !(c && $c == 0.5) }' "$tmp/sw0/history.csv" &&
  ok "history.csv: theta_rad(0) = 0.5" || bad "theta_rad(0): $(head -2 "$tmp/sw0/history.csv")"
line=$(grep -n '^initial_angle_rad' "$tmp/swing.ini" | cut -d: -f1)
expect 2 "swing.ini:$line: model.initial_angle_rad = 0.5: an initial swing needs model.type = linear, delayed or coupled (the cable model" \
  "initial angle with model.type = cable" -- "$BPSIM" run "$tmp/swing.ini" --set model.type=cable -o "$tmp/o"
expect 2 "model.initial_rate_rad_s = 0.1: an initial swing needs the pendulum" \
  "initial rate without the pendulum" -- "$BPSIM" run "$tmp/swing.ini" --set model.type=linear \
  --set pendulum.enabled=false --set model.initial_angle_rad=0 --set model.initial_rate_rad_s=0.1 -o "$tmp/o"
# linear: the displaced mass projected on the modes gives yp(0) = lc sin(0.5) and a beam
# at rest to the truncation's accuracy (good.ini: lc = 5 m)
expect 0 "" "linear model from model.initial_angle_rad = 0.5" -- "$BPSIM" run "$tmp/swing.ini" \
  --set model.type=linear --set model.flex_modes=30 -o "$tmp/swl"
awk -F, 'NR == 2 { d = $5 - 5 * sin(0.5); if (d < 0) d = -d; w = $3 < 0 ? -$3 : $3;
                   printf "    yp(0) - lc sin(0.5) = %.3g m, wL(0) = %.3g m\n", d, w; exit !(d < 1e-6 && w < 1e-5) }' \
  "$tmp/swl/history.csv" && ok "linear: yp(0) = lc sin(theta0), wL(0) = 0 (30 modes)" || bad "linear initial swing: $(sed -n 2p "$tmp/swl/history.csv")"
expect 2 "model.initial_angle_rad = 3.2: out of range (allowed: (-3.14159, 3.14159) rad)" \
  "initial angle beyond pi" -- "$BPSIM" run "$tmp/swing.ini" --set model.initial_angle_rad=3.2 -o "$tmp/o"
expect 0 "" "model.initial_angle_rad = 0 with model.type = linear" -- \
  "$BPSIM" run "$tmp/swing.ini" --set model.type=linear --set model.initial_angle_rad=0 -o "$tmp/sw1"

# compare: a variant the case cannot run is reported, never silently left out (the paper
# case has no [cable]: the delayed and coupled variants are refused by validation)
cases=$(cd "$(dirname "$0")/.." && pwd)/cases
expect 3 "coupled .*cable.EA_N = .*missing required key" "compare: a refused variant is named" -- \
  "$BPSIM" compare "$cases/paper.ini" --set solver.t_end_s=0.2 --set output.snapshots_s= -o "$tmp/cmp"
grep -q '^coupled,.*"failed: cable.EA_N' "$tmp/cmp/compare.csv" && grep -q '^linear,.*,ok$' "$tmp/cmp/compare.csv" &&
  grep -q "3 variants, 2 failed" "$tmp/out" && ok "compare: compare.csv marks the refused variants failed, the linear one ok" ||
  bad "compare: refused variants not in compare.csv: $(head -c 300 "$tmp/cmp/compare.csv" 2>/dev/null)"
# with an initial swing all three models run
expect 0 "" "compare from model.initial_angle_rad = 0.1: linear, delayed, coupled" -- \
  "$BPSIM" compare "$cases/coupled-fig8.ini" --set model.initial_angle_rad=0.1 \
  --set solver.t_end_s=0.5 --set output.snapshots_s= -o "$tmp/cmp2"

# one option parser: every command refuses the options it does not take, names the
# commands that do, and spells the shared options the same way
expect 2 "unknown option --modes (an option of modes, converge" "run --modes refused" -- "$BPSIM" run "$good" --modes 3 -o "$tmp/o"
for o in --cable --axial --markdown "--kappa-o 1:2:3" "--mu-r 5" "--vary beam.mu_r=1,2" "--rtol 1e-3" "--delays 0"; do
  expect 2 "unknown option ${o%% *}" "run $o refused" -- "$BPSIM" run "$good" $o -o "$tmp/o"
done
expect 2 "unknown option --set" "keys --set refused" -- "$BPSIM" keys --set a.b=1
expect 2 "unknown option --vary" "modes --vary refused" -- "$BPSIM" modes "$good" --vary beam.mu_r=1
expect 2 "unknown option --resume" "compare --resume refused" -- "$BPSIM" compare "$good" --resume
expect 2 "unknown option --models" "converge --models refused" -- "$BPSIM" converge "$good" --models linear
# a bad or repeated ladder item is named with what is allowed (a repeat would run the
# ladder twice and fit its slope to doubled points)
expect 2 "converge: --methods erk,foo: 'foo' is not one of bdf,adams,erk" "converge --methods erk,foo names foo" -- \
  "$BPSIM" converge "$good" --methods erk,foo --no-plot -o "$tmp/o"
expect 2 "converge: --methods bdf,erk,bdf: 'bdf' is repeated; each once, from bdf,adams,erk" \
  "converge --methods bdf,erk,bdf refused" -- "$BPSIM" converge "$good" --methods bdf,erk,bdf --no-plot -o "$tmp/o"
expect 2 "converge: --solvers klu,klu: 'klu' is repeated; each once, from dense,klu,auto" \
  "converge --solvers klu,klu refused" -- "$BPSIM" converge "$good" --solvers klu,klu --no-plot -o "$tmp/o"
expect 2 "converge: --methods '': expected a comma-separated list of bdf,adams,erk" \
  "converge --methods '' refused" -- "$BPSIM" converge "$good" --methods "" --no-plot -o "$tmp/o"
[ -e "$tmp/o" ] && bad "a refused converge left output" || ok "refused converge studies wrote nothing"
[ -e "$tmp/o" ] && bad "a refused option left output behind" || ok "refused options wrote nothing"
expect 0 "" "run --output=DIR --set=K=V" -- "$BPSIM" run "$good" --output="$tmp/eq" --set=solver.t_end_s=0.5
[ "$(wc -l < "$tmp/eq/history.csv")" -eq 7 ] && ok "--set=K=V applied" || bad "--set=K=V not applied"
expect 0 "" "run -s K=V -oDIR" -- "$BPSIM" run "$good" -s solver.t_end_s=0.5 "-o$tmp/eq2"
cmp -s "$tmp/eq/history.csv" "$tmp/eq2/history.csv" && ok "-s / -oDIR spell --set / --output" || bad "-s, -oDIR differ"
expect 2 "\-\-set needs a value, S.K=V: override a case-file key" "--set without a value" -- "$BPSIM" run "$good" --set
expect 2 "\-j 0: out of range (expected an integer in \[1, 4096\])" "sweep -j 0" -- "$BPSIM" sweep "$good" --vary beam.mu_r=1 -j 0
expect 2 "unexpected argument x" "keys takes no argument" -- "$BPSIM" keys x
docs=$(cd "$(dirname "$0")/.." && pwd)/docs/cli.md
for c in run modes compare sweep merge converge keys; do
  "$BPSIM" $c --help > "$tmp/help" 2>&1 || bad "$c --help exits non-zero"
  miss=""
  for o in $(sed -n 's/^  \(-., \|    \)\(--[a-z-]*\).*/\2/p' "$tmp/help"); do
    awk -v c="### bpsim $c" -v o="\`$o\`" '$0 == c { on = 1; next } /^### / { on = 0 } on && index($0, o) { f = 1 } END { exit !f }' "$docs" || miss="$miss $o"
  done
  [ -z "$miss" ] && ok "docs/cli.md lists every option of $c" || bad "docs/cli.md lacks $c:$miss"
  # the option lines fit 80 columns, a long option's text starting below it in the column
  long=$(awk '/^  -|^      --|^                           [^ ]/ && length > 80' "$tmp/help")
  [ -z "$long" ] && ok "$c --help: the option lines fit 80 columns" ||
    bad "$c --help: option lines over 80 columns: $long"
done

# standard output is an output like the files: a full disk or a closed stdout is an error
# (exit 4) with its reason; a reader that leaves early (| head) is not
for c in "keys" "modes $good --modes 3"; do
  expect 4 "cannot write to standard output: No space left on device" "${c%% *} > /dev/full" -- \
    sh -c "exec \"\$0\" $c > /dev/full" "$BPSIM"
  grep -q "were written\|not written" "$tmp/err" && bad "${c%% *} > /dev/full speaks of outputs: $(cat "$tmp/err")"
done
# a command that committed its outputs and then failed only on stdout says both: DIR/
# is there, standard output failed (still exit 4: a failed write is never silent)
for c in "run $good -o $tmp/so-run" "compare $good --models linear -o $tmp/so-cmp" \
         "converge $good --rtol 1e-3 --methods bdf --solvers dense --no-plot -o $tmp/so-cv" \
         "modes --kappa-o 1:2:3 --mu-r 5 --modes 2 -o $tmp/so-mod" \
         "sweep $good --vary beam.mu_r=1,2 --plan -o $tmp/so-sw"; do
  d=$(echo "$c" | sed 's/.* -o //')
  expect 4 "the outputs in $d/ were written; cannot write to standard output: No space left on device" \
    "${c%% *} -o DIR > /dev/full names DIR as written" -- sh -c "exec \"\$0\" $c > /dev/full" "$BPSIM"
  [ -d "$d" ] && ok "${c%% *} > /dev/full: $d/ is there" || bad "${c%% *} > /dev/full: no $d/"
done
expect 4 "cannot write to standard output: Bad file descriptor" "modes with stdout closed" -- \
  sh -c 'exec "$0" modes "$1" >&-' "$BPSIM" "$good"
expect 0 "" "help > /dev/null" -- "$BPSIM" help
{ sleep 0.3; "$BPSIM" keys; echo $? > "$tmp/pipe-rc"; } 2>"$tmp/pipe-err" | true
[ ! -s "$tmp/pipe-err" ] && ok "keys | (a reader that left): no message (exit $(cat "$tmp/pipe-rc"), SIGPIPE)" ||
  bad "keys | true: $(head -c 200 "$tmp/pipe-err")"
( trap '' PIPE; { sleep 0.3; "$BPSIM" keys; echo $? > "$tmp/pipe-rc"; } 2>"$tmp/pipe-err" | true )
[ ! -s "$tmp/pipe-err" ] && [ "$(cat "$tmp/pipe-rc")" = 0 ] && ok "keys | true with SIGPIPE ignored: EPIPE is not an error (exit 0)" ||
  bad "EPIPE: exit $(cat "$tmp/pipe-rc"), $(head -c 200 "$tmp/pipe-err")"

# out of memory is its own message and exit status (5), never a truncated table: every
# allocation larger than 1 MB fails (tests/preload/failalloc.c, LD_PRELOAD; under
# AddressSanitizer, which owns malloc, its own max_allocation_size_mb)
fa=${BP_FAILALLOC:-$(dirname "$BPSIM")/tests/failalloc.so}
case ${BPSIM_XCFLAGS:-} in
  *sanitize=address*) oom() { ASAN_OPTIONS=allocator_may_return_null=1:max_allocation_size_mb=1 "$@"; } ;;
  *) oom() { env BP_FAILALLOC_OVER=1000000 LD_PRELOAD="$fa" "$@"; } ;;
esac
if [ -f "$fa" ]; then
  expect 5 "bpsim modes: out of memory" "modes --kappa-o sweep out of memory" -- \
    oom "$BPSIM" modes --kappa-o 0.05:10:12000 --mu-r 5 --modes 3 -o "$tmp/oom1"
  [ -e "$tmp/oom1/modes_sweep.csv" ] && bad "a truncated modes_sweep.csv was written" || ok "no truncated modes_sweep.csv"
  expect 5 "bpsim modes: out of memory" "modes shapes out of memory" -- \
    oom "$BPSIM" modes "$good" --set output.shape_points=100000 -o "$tmp/oom2"
  [ -e "$tmp/oom2/shapes.csv" ] && bad "a truncated shapes.csv was written" || ok "no truncated shapes.csv"
  expect 5 "out of memory" "run out of memory" -- oom "$BPSIM" run "$good" --set output.dt_s=1e-5 -o "$tmp/oom3"
  expect 5 "linear .*out of memory" "compare out of memory" -- \
    oom "$BPSIM" compare "$good" --models linear --set output.dt_s=1e-5 -o "$tmp/oom4"
  expect 5 "out of memory" "converge out of memory" -- oom "$BPSIM" converge "$good" --rtol 1e-3 \
    --methods bdf --solvers dense --set output.dt_s=1e-5 --no-plot -o "$tmp/oom5"
else
  bad "$fa not built (make all builds it)"
fi

# a sweep reads its case once: editing the case file while the sweep runs cannot mix two
# cases under one fingerprint (the rows equal those of a sweep of the original case)
cp "$good" "$tmp/sw-case.ini"
"$BPSIM" sweep "$tmp/sw-case.ini" --vary base.frequency_hz=0.3:0.5:100 -j 1 --no-progress \
  -o "$tmp/sw-edit" 2>"$tmp/sw-edit.err" &
swpid=$!
k=0
while [ ! -e "$tmp/sw-edit/points/p00000000.csv" ] && [ $k -lt 1000 ]; do sleep 0.01; k=$((k+1)); done
sed 's/^amplitude_m = 0.01/amplitude_m = 0.05/' "$good" > "$tmp/sw-case.new" && mv "$tmp/sw-case.new" "$tmp/sw-case.ini"
wait $swpid; swrc=$?
"$BPSIM" sweep "$good" --vary base.frequency_hz=0.3:0.5:100 -j 1 --no-progress -o "$tmp/sw-ref" 2>"$tmp/sw-ref.err"
if [ $swrc -eq 0 ] && sed 's/,[^,]*$//' "$tmp/sw-edit/sweep.csv" > "$tmp/swe-rows" &&
   sed 's/,[^,]*$//' "$tmp/sw-ref/sweep.csv" > "$tmp/swr-rows" && cmp -s "$tmp/swe-rows" "$tmp/swr-rows"; then
  ok "case edited during a sweep (after point 0 was stored): every row is of the original case"
else
  bad "case edited during a sweep: exit $swrc, rows differ from the original case's: $(diff "$tmp/swe-rows" "$tmp/swr-rows" 2>&1 | head -c 300) $(cat "$tmp/sw-ref.err" "$tmp/sw-edit.err" | head -c 300)"
fi

# a modes ladder sets a mode-count key only
expect 2 "\-\-modes-key beam.EI_Nm2: not a mode-count key (allowed: model.flex_modes, cable.modes, axial.modes)" \
  "converge --modes-key beam.EI_Nm2 refused" -- "$BPSIM" converge "$good" --modes 2,4 --modes-key beam.EI_Nm2 --no-plot -o "$tmp/cvk"
[ -e "$tmp/cvk" ] && bad "a refused --modes-key left output" || ok "a refused --modes-key wrote nothing"

# a step limit below the time resolution of the run is refused at validation (it spun
# until max_steps ran out); a failure caused by the step limit names solver.max_step_s
expect 2 "solver.max_step_s = 1e-300: below the time resolution of the run" "solver.max_step_s = 1e-300 refused" -- \
  timeout 20 "$BPSIM" run "$good" --set solver.max_step_s=1e-300 -o "$tmp/msr"
expect 3 "hint: raise solver.max_step_s (0 = no limit) or solver.max_steps" "a step-limit failure names solver.max_step_s" -- \
  "$BPSIM" run "$good" --set solver.max_step_s=1e-3 --set solver.max_steps=50 -o "$tmp/msr"
expect 3 "hint: raise solver.max_steps, add modal damping" "a max_steps failure without a step limit keeps its hint" -- \
  "$BPSIM" run "$good" --set solver.max_steps=5 -o "$tmp/msr"
[ -e "$tmp/msr" ] && bad "a refused or failed run left output" || ok "refused and failed runs wrote nothing"

# the small ones: compare's lists, modes --modes, a directory or a pipe as the case,
# plurals, --vary in --vary errors, a number beyond double precision
cpl="$cases/coupling-fig8.ini"
expect 2 "\-\-delays 1e9: model.delay_s = 1e9: out of range (allowed: \[0, 1000\] s)" "compare --delays 1e9 (model.delay_s's range)" -- \
  "$BPSIM" compare "$cpl" --delays 1e9 -o "$tmp/cmpx"
expect 2 "the variant delayed_Dt0s is given twice" "compare --delays 0,0 refused" -- "$BPSIM" compare "$cpl" --delays 0,0 -o "$tmp/cmpx"
expect 2 "the variant linear is given twice" "compare --models linear,linear refused" -- "$BPSIM" compare "$cpl" --models linear,linear -o "$tmp/cmpx"
expect 2 "\-\-models '': expected a comma-separated list of linear, delayed, coupled" "compare --models '' refused" -- \
  "$BPSIM" compare "$cpl" --models "" -o "$tmp/cmpx"
expect 2 "\-\-models needs a value, LIST: models to run, from linear,delayed,coupled" "compare --models without a value" -- \
  "$BPSIM" compare "$cpl" --models
expect 2 "\-\-delays 0.01 needs the delayed model" "compare --delays without the delayed model" -- \
  "$BPSIM" compare "$cpl" --models linear --delays 0.01 -o "$tmp/cmpx"
[ -e "$tmp/cmpx" ] && bad "a refused compare left output" || ok "refused compares wrote nothing"
expect 0 "" "modes --cable --modes 300 (cable.modes allows 5000)" -- "$BPSIM" modes "$cases/cable-fig7.ini" --cable --modes 300
[ "$(grep -c '^ *[0-9]' "$tmp/out")" -eq 300 ] && ok "300 cable modes listed" || bad "cable modes: $(grep -c '^ *[0-9]' "$tmp/out") rows"
expect 2 "\-\-modes 6000: out of range (expected an integer in \[1, 5000\])" "modes --cable --modes 6000" -- \
  "$BPSIM" modes "$cases/cable-fig7.ini" --cable --modes 6000
expect 2 "\-\-modes: model.flex_modes = 300: out of range (allowed: \[1, 200\])" "modes --modes 300 (flexural)" -- \
  "$BPSIM" modes "$good" --modes 300
expect 2 "$tmp: is a directory, not a case file" "run DIR" -- "$BPSIM" run "$tmp" -o "$tmp/o"
expect 2 "$tmp: is a directory, not a case file" "sweep DIR" -- "$BPSIM" sweep "$tmp" --vary beam.mu_r=1,2 -o "$tmp/o"
expect 2 "$tmp: is a directory, not a case file" "converge DIR" -- "$BPSIM" converge "$tmp" -o "$tmp/o"
# (from a pipe: a redirected file would be opened afresh through /dev/stdin)
expect 0 "" "run /dev/stdin" -- sh -c 'cat "$2" | "$0" run /dev/stdin -o "$1"' "$BPSIM" "$tmp/stdin-run" "$good"
expect 0 "" "converge /dev/stdin (read once for all its runs)" -- sh -c 'cat "$2" | "$0" converge /dev/stdin \
  --rtol 1e-3,1e-4 --methods bdf --solvers dense --no-plot -o "$1"' "$BPSIM" "$tmp/stdin-cv" "$good"
grep -q '"ok"' "$tmp/stdin-cv/converge.csv" 2>/dev/null && ! grep -q 'input:' "$tmp/stdin-cv/converge.csv" &&
  ok "converge /dev/stdin: every run ok" || bad "converge /dev/stdin: $(head -c 300 "$tmp/stdin-cv/converge.csv" 2>&1)"
expect 0 "" "sweep /dev/stdin (read once)" -- sh -c 'cat "$2" | "$0" sweep /dev/stdin --vary beam.mu_r=40,50 \
  -j 1 --no-progress -o "$1"' "$BPSIM" "$tmp/stdin-sw" "$good"
expect 0 "" "modes sweep of one point" -- "$BPSIM" modes --kappa-o 1:1:1 --mu-r 5 --modes 1 -o "$tmp/one"
grep -q "bpsim: 1 point, mu_r = 5, 1 mode ->" "$tmp/out" && ok "plural: 1 point, 1 mode" || bad "plural: $(cat "$tmp/out")"
expect 0 "" "sweep of one point" -- "$BPSIM" sweep "$good" --vary beam.mu_r=50 -j 1 --no-progress -o "$tmp/one-sw"
grep -q "sweep good: 1 point (" "$tmp/err" && ok "plural: sweep of 1 point" || bad "plural: $(cat "$tmp/err")"
expect 0 "" "converge of one run" -- "$BPSIM" converge "$good" --rtol 1e-3 --methods bdf --solvers dense --no-plot -o "$tmp/one-cv"
grep -q "converge good: 1 run ->" "$tmp/out" && ok "plural: 1 run" || bad "plural: $(tail -1 "$tmp/out")"
expect 2 "\-\-vary: beam.EI_Nm2 = abc: not a finite number" "a --vary error says --vary" -- \
  "$BPSIM" sweep "$good" --vary beam.EI_Nm2=abc,1 -o "$tmp/o"
expect 2 "\-\-vary: beam.EJ = 1: unknown key" "an unknown --vary key says --vary" -- "$BPSIM" sweep "$good" --vary beam.EJ=1,2 -o "$tmp/o"
expect 2 "\-\-set: beam.EI_Nm2 = 1e-400: out of range (beyond double precision" "1e-400 is out of range" -- \
  "$BPSIM" run "$good" --set beam.EI_Nm2=1e-400 -o "$tmp/o"
mk 's/^EI_Nm2 = 57.4/EI_Nm2 = 1e400/'
expect 2 "c.ini:2: beam.EI_Nm2 = 1e400: out of range (beyond double precision" "1e400 in a case file is out of range" -- \
  "$BPSIM" run "$tmp/c.ini" -o "$tmp/o"
[ -e "$tmp/o" ] && bad "a refused case left output" || ok "refused cases wrote nothing"

# the documented case-file key table (docs/keys.md) is exactly what `bpsim keys --markdown` prints
readme=$(cd "$(dirname "$0")/.." && pwd)/docs/keys.md
if [ -f "$readme" ]; then
  "$BPSIM" keys --markdown > "$tmp/keys.md"
  awk '/^\| key \| meaning \| unit \| default \| allowed \|$/ { on = 1 } on && !/^\|/ { exit } on' \
    "$readme" > "$tmp/readme-keys.md"
  cmp -s "$tmp/keys.md" "$tmp/readme-keys.md" && ok "docs/keys.md key table = bpsim keys --markdown" ||
    bad "docs/keys.md key table differs from bpsim keys --markdown: $(diff "$tmp/keys.md" "$tmp/readme-keys.md" | head -5)"
else
  bad "docs/keys.md not found beside tests/"
fi

echo "cli: $n checks, $fail failed"
[ "$fail" -eq 0 ]
