#!/bin/sh
# plot-converge.sh DIR - the work-precision diagram of a `bpsim converge` study:
# DIR/converge.csv -> DIR/work_precision.png.  One row of panels per output: error
# (err_max_abs) against wall time, log-log, one line per method/solver (the
# work-precision diagram proper); error against rtol; and, when the study has a modes
# ladder, error against the number of modes.  `bpsim converge` runs this script itself.
set -eu
dir=${1:?usage: plot-converge.sh DIR (the -o DIR of bpsim converge)}
csv="$dir/converge.csv"
[ -f "$csv" ] || { echo "plot-converge: $csv not found (run bpsim converge CASE -o $dir)" >&2; exit 1; }
command -v gnuplot >/dev/null 2>&1 || { echo "plot-converge: gnuplot not found (make deps)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# split into one data file per output and series, named by numbers only: columns rtol
# wall err modes; the names of the outputs and series go to list files (fields 1-13 of
# converge.csv never contain commas; the quoted status is field 14)
awk -F, -v out="$tmp" 'NR > 1 && $7 != "nan" && $7 + 0 > 0 {
    if (!(($6) in oid)) { oid[$6] = ++no; print no, $6 > (out "/outputs") }
    s = $2 "+" $3
    if (!(s in sid)) { sid[s] = ++ns; print ns, s > (out "/series") }
    print $4, $10, $7, $5 > (out "/o" oid[$6] "_" $1 "_" sid[s] ".dat")
    if ($1 == "modes") has_modes = 1
} END { if (has_modes) print "1" > (out "/has_modes") }' "$csv"
[ -f "$tmp/outputs" ] || { echo "plot-converge: $csv has no finite positive errors to plot" >&2; exit 1; }
nout=$(wc -l < "$tmp/outputs")
ncol=2; [ -f "$tmp/has_modes" ] && ncol=3
# Nothing taken from the directory name or the data is pasted into the gnuplot script:
# paths reach gnuplot as ARG1 (DIR), ARG2 (the scratch directory) and ARG3 (DIR's name,
# for the title) of `gnuplot -c`, which it only ever treats as strings; labels from the
# data are reduced to letters, digits and _ . + = - (docs/reliability.md §4).
safe() { printf '%s' "$1" | tr -c 'A-Za-z0-9_.+=-' '_'; }

{
  echo "set terminal pngcairo size $((ncol * 520)),$((nout * 400 + 40)) font ',10' noenhanced"
  echo "set output ARG1.'/work_precision.png'"
  echo "set multiplot layout $nout,$ncol title 'bpsim converge: '.ARG3.' (errors against the reference on the output grid)'"
  echo "set logscale xy; set grid; set format y '%.0e'"
  while read -r k o; do
    o=$(safe "$o")
    rt=""; md=""
    while read -r j s; do
      s=$(safe "$s")
      [ -f "$tmp/o${k}_rtol_$j.dat" ] &&
        rt="$rt${rt:+, }ARG2.'/o${k}_rtol_$j.dat' using 2:3 with linespoints pt 7 title '$s'"
      [ -f "$tmp/o${k}_modes_$j.dat" ] &&
        md="$md${md:+, }ARG2.'/o${k}_modes_$j.dat' using 4:3 with linespoints pt 7 title '$s'"
    done < "$tmp/series"
    echo "set key right top"
    echo "set title 'work-precision: $o'; set xlabel 'wall time of the run, s'; set ylabel 'max |error| of $o'"
    if [ -n "$rt" ]; then echo "plot $rt"; else echo "set multiplot next"; fi
    echo "set key left top; set title 'error vs rtol: $o'; set xlabel 'rtol'"
    if [ -n "$rt" ]; then echo "plot $(echo "$rt" | sed 's/using 2:3/using 1:3/g')"; else echo "set multiplot next"; fi
    if [ "$ncol" = 3 ]; then
      echo "set key right top; set title 'error vs modes: $o'; set xlabel 'modes'"
      if [ -n "$md" ]; then echo "plot $md"; else echo "set multiplot next"; fi
    fi
  done < "$tmp/outputs"
  echo "unset multiplot"
} > "$tmp/plot.gp"
gnuplot -c "$tmp/plot.gp" "$dir" "$tmp" "$(basename -- "$dir")"
echo "plot-converge: $dir/work_precision.png"
