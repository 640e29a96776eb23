#!/bin/sh
# plot-motion.sh DIR... - for each run directory DIR (bpsim run of a record or move case,
# docs/base-motion.md), DIR/motion.png: the base's displacement and acceleration, then the
# response: the tip relative to the base (wL - f) and the pendulum mass relative to the
# base (yp - f, the swing).  Columns are found by name in DIR/history.csv; the gnuplot
# script is fixed text run inside DIR (no path is pasted into it).
set -eu
command -v gnuplot >/dev/null 2>&1 || { echo "plot-motion: gnuplot not found (make deps)"; exit 1; }
[ $# -ge 1 ] || { echo "usage: plot-motion.sh DIR..." >&2; exit 2; }
for dir in "$@"; do
  [ -f "$dir/history.csv" ] || { echo "plot-motion: no $dir/history.csv" >&2; exit 1; }
  (cd "$dir" && gnuplot <<'EOF'
set terminal pngcairo size 1000,1100 font ",10" noenhanced
set output "motion.png"
set datafile separator ","
names = system("head -1 history.csv | tr ',' ' '")
col(name) = sum [i=1:words(names)] (word(names, i) eq name ? i : 0)
cb = col("base_m"); ca = col("base_acc_m_s2"); cw = col("wL_rel_m"); cy = col("yp_m")
set multiplot layout 4,1 title "base motion and response (history.csv)"
set grid
set xlabel "t (s)"
set title "base displacement f"
set ylabel "m"
plot "history.csv" every ::1 using 1:(column(cb)) with lines lw 1.5 notitle
set title "base acceleration f''"
set ylabel "m/s^2"
plot "history.csv" every ::1 using 1:(column(ca)) with lines lw 1 notitle
set title "tip relative to the base, wL - f"
set ylabel "cm"
plot "history.csv" every ::1 using 1:(100*column(cw)) with lines lw 1.5 notitle
set title "pendulum mass relative to the base, yp - f (the swing)"
set ylabel "cm"
plot "history.csv" every ::1 using 1:(100*(column(cy)-column(cb))) with lines lw 1.5 notitle
unset multiplot
EOF
  )
  echo "plot-motion: $dir/motion.png"
done
