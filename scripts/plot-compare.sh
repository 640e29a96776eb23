#!/bin/sh
# plot-compare.sh DIR - PNG overlays of the histories written by `bpsim compare ... -o DIR`
# (one subdirectory per variant): wL, phi, Q and dTc, plus the incremental responses dwL
# and dQ_xxL against the linear model (paper Fig. 8 layout) -> DIR/compare_overlay.png.
set -eu
dir=${1:?usage: plot-compare.sh DIR}
command -v gnuplot >/dev/null 2>&1 || { echo "plot-compare: gnuplot not found (make deps)"; exit 1; }
# Nothing from the directory name is pasted into the gnuplot script: DIR reaches gnuplot as
# ARG1 (and its name, for the title, as ARG2) of `gnuplot -c`, which it only ever treats
# as strings; a variant is plotted only when its name is letters, digits and _ . + - (the
# names bpsim compare gives), so it can be written into the script (docs/reliability.md §4).
variants=""
for d in "$dir"/*/; do
  [ -f "$d/history.csv" ] || continue
  v=$(basename -- "$d")
  case $v in *[!A-Za-z0-9_.+-]*) echo "plot-compare: skipping the directory '$v' (not a variant name)" >&2; continue ;; esac
  variants="$variants $v"
done
[ -n "$variants" ] || { echo "plot-compare: no variant histories under $dir"; exit 1; }
# gnuplot column numbers by name, looked up per file (models append different columns)
colnum() { head -1 "$1" | tr ',' '\n' | grep -n -x "$2" | cut -d: -f1; }
plot_cmd() { # column-name ylabel-scale
  sep=""; cmd=""
  for v in $variants; do
    c=$(colnum "$dir/$v/history.csv" "$1" || true)
    [ -n "$c" ] || continue
    cmd="$cmd${sep}ARG1.'/$v/history.csv' every ::1 using 1:(\$$c*$2) with lines lw 1.2 title '$v'"; sep=", "
  done
  echo "$cmd"
}
gnuplot -c /dev/stdin "$dir" "$(basename -- "$dir")" <<EOF
set terminal pngcairo size 1200,1400 font ",10" noenhanced
set output ARG1.'/compare_overlay.png'
set datafile separator ","
set multiplot layout 3,2 title 'bpsim compare: '.ARG2.' (paper Fig. 8 layout)'
set grid
set xlabel "t (s)"
set key top right font ",8"
set title "(a1) tip displacement wL (cm)"
plot $(plot_cmd wL_m 100)
set title "(b1) tip shear Q (N)"
plot $(plot_cmd Q_N 1)
set title "(c1) pendulum angle phi (rad)"
plot $(plot_cmd phi_rad 1)
set title "(a2) incremental tip displacement dwL vs linear (cm)"
plot $(plot_cmd dwL_m 100)
set title "(b2) incremental tip shear dQ_xxL vs linear (N)"
plot $(plot_cmd dQ_xxL_N 1)
set title "(c2) incremental cable tension at the pivot dTc (N)"
plot $(plot_cmd dTc_pivot_N 1)
unset multiplot
EOF
echo "plot-compare: wrote $dir/compare_overlay.png"
