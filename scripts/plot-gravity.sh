#!/bin/sh
# plot-gravity.sh OUT - what the beam's own weight changes (docs/gravity.md), from the CSVs
# `make run` writes under OUT; each plot is made only when its data exist.
#   OUT/paper/history.csv + OUT/paper-gravity/history.csv
#       -> OUT/paper-gravity/gravity_wL_yp.png: wL and yp of the Fig. 4 case, weightless
#          (beam.gravity = none) and hanging
#   OUT/modes-fig3-mu50/modes_sweep.csv + OUT/modes-fig3-mu50-hanging/modes_sweep.csv
#       -> OUT/gravity_fig3_w_tilde.png: the first three w~ against kappa_o, mu_r = 50,
#          without and with gravity (lc = lb)
set -eu
out=${1:-out}
command -v gnuplot >/dev/null 2>&1 || { echo "plot-gravity: gnuplot not found (make deps)"; exit 1; }
made=""
# The gnuplot scripts are quoted here-documents: nothing from the shell is pasted into
# them; the paths reach gnuplot as ARG1, ARG2, ... of `gnuplot -c`, which it only ever
# treats as strings (docs/reliability.md §4).
none="$out/paper/history.csv"
hang="$out/paper-gravity/history.csv"
if [ -f "$none" ] && [ -f "$hang" ]; then
  gnuplot -c /dev/stdin "$out" "$none" "$hang" <<'GP'
set terminal pngcairo size 1000,800 font ",10" noenhanced
set output ARG1."/paper-gravity/gravity_wL_yp.png"
set datafile separator ","
set multiplot layout 2,1 title "Paper Fig. 4 case (a_b = 1 cm): weightless beam (gravity = none) and hanging beam (gravity = hanging)"
set grid
set xlabel "t (s)"
set ylabel "cm"
set title "tip displacement wL (absolute)"
plot ARG2 every ::1 using 1:(100*$3) with lines lw 1.2 lc rgb "#888888" title "none", \
     ARG3 every ::1 using 1:(100*$3) with lines lw 1.5 lc rgb "#c03000" title "hanging"
set title "pendulum mass yp"
plot ARG2 every ::1 using 1:(100*$5) with lines lw 1.2 lc rgb "#888888" title "none", \
     ARG3 every ::1 using 1:(100*$5) with lines lw 1.5 lc rgb "#0060c0" title "hanging"
unset multiplot
GP
  made="$made $out/paper-gravity/gravity_wL_yp.png"
fi
f0="$out/modes-fig3-mu50/modes_sweep.csv"
f1="$out/modes-fig3-mu50-hanging/modes_sweep.csv"
if [ -f "$f0" ] && [ -f "$f1" ]; then
  gnuplot -c /dev/stdin "$out" "$f0" "$f1" <<'GP'
set terminal pngcairo size 900,650 font ",10" noenhanced
set output ARG1."/gravity_fig3_w_tilde.png"
set datafile separator ","
set title "Paper Fig. 3 (mu_r = 50): w~ = omega/omega_o of the first three modes; thin: weightless, thick: hanging (lc = lb)"
set xlabel "kappa_o"
set ylabel "w~"
set logscale y
set yrange [0.1:100]
set grid
plot ARG2 every ::1 using 1:3 with lines lw 1 lc rgb "#888888" title "mode 1, none", \
     ARG2 every ::1 using 1:7 with lines lw 1 dt 2 lc rgb "#888888" title "mode 2, none", \
     ARG2 every ::1 using 1:11 with lines lw 1 dt 4 lc rgb "#888888" title "mode 3, none", \
     ARG3 every ::1 using 1:3 with lines lw 2.5 lc rgb "#c03000" title "mode 1, hanging", \
     ARG3 every ::1 using 1:7 with lines lw 2.5 dt 2 lc rgb "#0060c0" title "mode 2, hanging", \
     ARG3 every ::1 using 1:11 with lines lw 2.5 dt 4 lc rgb "#008040" title "mode 3, hanging"
GP
  made="$made $out/gravity_fig3_w_tilde.png"
fi
[ -n "$made" ] && echo "plot-gravity: wrote$made" || echo "plot-gravity: no data under $out"
