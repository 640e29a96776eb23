#!/bin/sh
# plot-sweep.sh DIR - plots of a stiffness sweep (bpsim sweep ... -o DIR, docs/batch.md)
# from DIR/sweep.csv, one line per value of mu_r, against kappa_o:
#   DIR/fig3_modes_vs_kappa_o.png  paper Fig. 3: w~, kappa/pi, wL/w_mx, log10(yp/w_mx) of
#                                  the first three modes (any sweep, --modes-only too)
#   DIR/stiffness_sweep.png        the transient study (runs only): peak tip displacement
#                                  and pendulum angle, the wL envelope dip (energy
#                                  exchange; 1 = none) and its time
# Columns are found by name, so any sweep with kappa_o and mu_r columns works.
set -eu
dir=${1:?usage: plot-sweep.sh DIR (the -o DIR of bpsim sweep)}
csv="$dir/sweep.csv"
[ -f "$csv" ] || { echo "plot-sweep: $csv not found (run bpsim sweep ... -o $dir)" >&2; exit 1; }
command -v gnuplot >/dev/null 2>&1 || { echo "plot-sweep: gnuplot not found (make deps)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# one file per mu_r: kappa_o w1 w2 w3 kp1 kp2 kp3 wl1 wl2 wl3 ly1 ly2 ly3 wLpk phipk dip diptime
awk -F, -v out="$tmp" '
NR == 1 {
    for (i = 1; i <= NF; ++i) c[$i] = i
    n = split("kappa_o w_tilde_1 w_tilde_2 w_tilde_3 kappa_over_pi_1 kappa_over_pi_2 kappa_over_pi_3 wL_over_wmx_1 wL_over_wmx_2 wL_over_wmx_3 log10_yp_over_wmx_1 log10_yp_over_wmx_2 log10_yp_over_wmx_3 wL_peak_m phi_peak_rad wL_env_dip_ratio wL_env_dip_t_s", want, " ")
    for (k = 1; k <= n; ++k) if (!(want[k] in c)) { print "plot-sweep: no column " want[k] > "/dev/stderr"; bad = 1; exit 1 }
    if (!("mu_r" in c)) { print "plot-sweep: no column mu_r" > "/dev/stderr"; bad = 1; exit 1 }
    next
}
{
    mu = $(c["mu_r"])
    if (!(mu in seen)) { seen[mu] = ++nser; print mu > (out "/series") }
    f = out "/mu_" seen[mu] ".dat"
    line = ""
    for (k = 1; k <= n; ++k) line = line (k > 1 ? " " : "") $(c[want[k]])
    print line > f
    x = $(c["kappa_o"]) + 0
    if (x > 0 && (xmin == "" || x < xmin)) xmin = x
    if (x > xmax) xmax = x
    if ($(c["wL_peak_m"]) != "nan") runs = 1
}
END {
    if (bad) exit 1
    printf "%s %s %d\n", xmin, xmax, runs > (out "/range")
}' "$csv"
read -r xmin xmax runs < "$tmp/range"
logx=$(awk -v a="$xmin" -v b="$xmax" 'BEGIN { print (a > 0 && b / a > 20) ? "set logscale x" : "unset logscale x" }')
# Nothing taken from the directory name or the data is pasted into the gnuplot scripts:
# paths reach gnuplot as ARG1 (DIR), ARG2 (the scratch directory) and ARG3 (DIR's name,
# for the titles) of `gnuplot -c`, which it only ever treats as strings; the mu_r labels
# are reduced to letters, digits and _ . + = - (docs/reliability.md §4).
safe() { printf '%s' "$1" | tr -c 'A-Za-z0-9_.+=-' '_'; }
series=""
i=0
while read -r mu; do
  i=$((i + 1))
  series="$series $i:$(safe "$mu")"
done < "$tmp/series"

plot_modes() {   # $1 = column offset of mode 1 (2 w~, 5 kappa/pi, 8 wL/wmx, 11 log10 yp/wmx)
  cmd=""
  for s in $series; do
    k=${s%%:*}; mu=${s#*:}
    for j in 1 2 3; do
      cmd="$cmd${cmd:+, }ARG2.'/mu_$k.dat' using 1:$(($1 + j - 1)) with lines lw 2 dt $k lc $j title 'mode $j, mu_r = $mu'"
    done
  done
  echo "plot $cmd"
}

{
  echo "set terminal pngcairo size 1200,900 font ',10' noenhanced"
  echo "set output ARG1.'/fig3_modes_vs_kappa_o.png'"
  echo "set multiplot layout 2,2 title 'Paper Fig. 3 from the sweep '.ARG3.': the first three modes against kappa_o'"
  echo "set grid; set xlabel 'kappa_o'; $logx; set key outside right"
  echo "set logscale y; set title 'w~ = omega / omega_o'"; plot_modes 2
  echo "unset logscale y; set title 'kappa / pi'"; plot_modes 5
  echo "set title 'wL / w_mx (tip amplitude of the mode shape)'"; plot_modes 8
  echo "set title 'log10(yp / w_mx) (pendulum-mass amplitude)'"; plot_modes 11
  echo "unset multiplot"
} > "$tmp/fig3.gp"
gnuplot -c "$tmp/fig3.gp" "$dir" "$tmp" "$(basename -- "$dir")"
made="$dir/fig3_modes_vs_kappa_o.png"

if [ "$runs" = 1 ]; then
  plot_col() {   # $1 column, $2 scale
    cmd=""
    for s in $series; do
      k=${s%%:*}; mu=${s#*:}
      cmd="$cmd${cmd:+, }ARG2.'/mu_$k.dat' using 1:(\$$1*$2) with linespoints pt 7 ps 0.5 lw 2 lc $k title 'mu_r = $mu'"
    done
    echo "plot $cmd"
  }
  {
    echo "set terminal pngcairo size 1200,900 font ',10' noenhanced"
    echo "set output ARG1.'/stiffness_sweep.png'"
    echo "set multiplot layout 2,2 title 'Stiffness study '.ARG3.': transient response against kappa_o'"
    echo "set grid; set xlabel 'kappa_o'; $logx; set key top right"
    echo "set title 'peak tip displacement max |wL|'; set ylabel 'cm'"; plot_col 14 100
    echo "set title 'peak pendulum angle max |phi|'; set ylabel 'rad'"; plot_col 15 1
    echo "set title 'energy exchange: deepest dip of the wL envelope (1 = none)'; set ylabel 'dip ratio'; set yrange [0:1.05]"; plot_col 16 1
    echo "set autoscale y; set title 'time of the deepest dip'; set ylabel 's'"; plot_col 17 1
    echo "unset multiplot"
  } > "$tmp/stiff.gp"
  gnuplot -c "$tmp/stiff.gp" "$dir" "$tmp" "$(basename -- "$dir")"
  made="$made $dir/stiffness_sweep.png"
fi
echo "plot-sweep: wrote $made"
