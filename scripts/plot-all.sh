#!/bin/sh
# plot-all.sh OUT - PNG analogues of the paper's figures from the CSVs under OUT
# (the layout `make run` writes).  Each plot is made only when its data exist.
#   OUT/modes-fig2/shapes.csv            -> fig2_mode_shapes.png       (paper Fig. 2)
#   OUT/modes-fig3-mu{50,5}/modes_sweep  -> fig3_modes_vs_kappa_o.png  (paper Fig. 3)
#   OUT/paper/history.csv                -> fig4_beam_pendulum.png     (paper Fig. 4)
#   OUT/lone-beam/history.csv            -> fig5_lone_beam.png         (paper Fig. 5)
#   OUT/paper/snapshots.csv              -> fig6_snapshots.png         (paper Fig. 6)
#   OUT/cable-fig7/history.csv           -> fig7_cable.png             (paper Fig. 7; with
#   OUT/cable-fig7-paper/history.csv        the printed projection overlaid when present)
#   OUT/axial-fig9/history.csv           -> fig9_axial.png             (paper Fig. 9)
set -eu
out=${1:-out}
command -v gnuplot >/dev/null 2>&1 || { echo "plot-all: gnuplot not found (make deps)"; exit 1; }
made=""
# Every gnuplot script below is a quoted here-document: nothing from the shell is pasted
# into it.  Paths and labels reach gnuplot as ARG1, ARG2, ... of `gnuplot -c`, which it
# only ever treats as strings (docs/reliability.md §4).

if [ -f "$out/modes-fig2/shapes.csv" ]; then
  gnuplot -c /dev/stdin "$out" <<'EOF'
set terminal pngcairo size 1200,500 font ",10" noenhanced
set output ARG1."/modes-fig2/fig2_mode_shapes.png"
set datafile separator ","
set multiplot layout 1,3 title "Paper Fig. 2: beam-pendulum modes (mu_r = 50, kappa_o = 1.98); x/lb from the clamp, last point = pendulum mass"
do for [j=1:3] {
  set title sprintf("mode %d", j)
  set xlabel "psi (max |psi| on the beam = 1)"
  set ylabel "x / lb"
  set grid
  set xrange [-1.6:1.6]
  plot ARG1."/modes-fig2/shapes.csv" every ::1 using (column(j+1)):(column(1)) with linespoints pt 7 ps 0.3 notitle
}
unset multiplot
EOF
  made="$made $out/modes-fig2/fig2_mode_shapes.png"
fi

if [ -f "$out/modes-fig3-mu50/modes_sweep.csv" ] && [ -f "$out/modes-fig3-mu5/modes_sweep.csv" ]; then
  gnuplot -c /dev/stdin "$out" <<'EOF'
set terminal pngcairo size 1200,1400 font ",10" noenhanced
set output ARG1."/fig3_modes_vs_kappa_o.png"
set datafile separator ","
set key autotitle columnhead
set multiplot layout 4,2 title "Paper Fig. 3: nondimensional modal variables against kappa_o (left mu_r = 50, right mu_r = 5)"
labels = "w_tilde kappa/pi wL/w_mx log10(yp/w_mx)"
do for [q=0:3] {
  do for [d in "mu50 mu5"] {
    set title word(labels, q+1) . " (" . d . ")"
    set xlabel "kappa_o"
    set grid
    if (q == 0) { set logscale y; set yrange [0.1:100] } else { unset logscale y; set autoscale y }
    f = ARG1."/modes-fig3-" . d . "/modes_sweep.csv"
    plot f using 1:(column(3+q)) with lines lw 2 title "mode 1", \
         f using 1:(column(7+q)) with lines lw 2 dt 2 title "mode 2", \
         f using 1:(column(11+q)) with lines lw 2 dt 4 title "mode 3"
  }
}
unset multiplot
EOF
  made="$made $out/fig3_modes_vs_kappa_o.png"
fi

plot_history() { # dir png title with_pendulum
  gnuplot -c /dev/stdin "$1" "$2" "$3" "$4" <<'EOF'
set terminal pngcairo size 1000,1100 font ",10" noenhanced
set output ARG1."/".ARG2
set datafile separator ","
set multiplot layout (ARG4 eq "1" ? 4 : 3),1 title ARG3
set grid
set xlabel "t (s)"
set ylabel "cm"
h = ARG1."/history.csv"
set title "base displacement f"
plot h every ::1 using 1:(100*$2) with lines lw 1.5 notitle
set title "tip displacement wL (absolute)"
plot h every ::1 using 1:(100*$3) with lines lw 1.5 notitle
if (ARG4 eq "1") {
  set title "pendulum mass yp = lc phi"
  plot h every ::1 using 1:(100*$5) with lines lw 1.5 notitle
}
set title "tip velocity dwL/dt"
set ylabel "cm/s"
plot h every ::1 using 1:(100*$7) with lines lw 1.5 notitle
unset multiplot
EOF
  made="$made $1/$2"
}
[ -f "$out/paper/history.csv" ] && plot_history "$out/paper" fig4_beam_pendulum.png \
  "Paper Fig. 4: beam with pendulum, a_b = 1 cm" 1
[ -f "$out/lone-beam/history.csv" ] && plot_history "$out/lone-beam" fig5_lone_beam.png \
  "Paper Fig. 5: lone beam, a_b = 1 cm" 0

if [ -f "$out/paper/snapshots.csv" ]; then
  ncols=$(head -1 "$out/paper/snapshots.csv" | tr ',' '\n' | wc -l)
  titles=$(head -1 "$out/paper/snapshots.csv" | tr ',' ' ' | sed 's/w_m_at_//g')
  gnuplot -c /dev/stdin "$out" "$ncols" "$titles" <<'EOF'
set terminal pngcairo size 1500,900 font ",9" noenhanced
set output ARG1."/paper/fig6_snapshots.png"
set datafile separator ","
set multiplot layout 3,5 title "Paper Fig. 6: snapshots of beam (x <= lb) and pendulum (last point: the mass at x = lb + lc), w in cm"
set grid
set xrange [-20:20]
set yrange [0:10]
set ylabel "x (m)"
do for [k=2:int(ARG2)] {
  set title sprintf("t = %s", word(ARG3, k))
  plot ARG1."/paper/snapshots.csv" every ::1 using (100*column(k)):1 with linespoints pt 7 ps 0.3 lw 1.5 notitle
}
unset multiplot
EOF
  made="$made $out/paper/fig6_snapshots.png"
fi
if [ -f "$out/cable-fig7/history.csv" ]; then
  paper="$out/cable-fig7-paper/history.csv"
  have_paper=0; [ -f "$paper" ] && have_paper=1
  gnuplot -c /dev/stdin "$out" "$have_paper" <<'EOF'
set terminal pngcairo size 1000,1100 font ",10" noenhanced
set output ARG1."/cable-fig7/fig7_cable.png"
h = ARG1."/cable-fig7/history.csv"
paper = ARG1."/cable-fig7-paper/history.csv"
set datafile separator ","
set multiplot layout 4,1 title "Paper Fig. 7: cable with tip mass, prescribed swing phi_mx = 1 rad, 25 modes"
set grid
set xlabel "t (s)"
set title "(a) cable stretch at the mass u_c(lc)"
set ylabel "cm"
plot h every ::1 using 1:(100*$3) with lines lw 1.2 title "corrected"
set title "(b) acceleration of the mass d2u_c/dt2"
set ylabel "m/s^2"
plot h every ::1 using 1:4 with lines lw 1 notitle
set title "(c) incremental tension at the pivot dTc (25 modes)"
set ylabel "N"
if (ARG2 eq "1") {
  plot paper every ::1 using 1:5 with lines lc rgb "#bbbbbb" title "printed projection (Eq. 26)", \
       h every ::1 using 1:5 with lines lw 1.2 lc rgb "#0060c0" title "corrected", \
       h every ::1 using 1:2 with lines dt 2 lc rgb "black" title "Fc"
} else {
  plot h every ::1 using 1:5 with lines lw 1.2 title "corrected", \
       h every ::1 using 1:2 with lines dt 2 title "Fc"
}
set title "(d) one-mode tension dTc1"
plot h every ::1 using 1:6 with lines lw 1.2 notitle
unset multiplot
EOF
  made="$made $out/cable-fig7/fig7_cable.png"
fi

if [ -f "$out/axial-fig9/history.csv" ]; then
  gnuplot -c /dev/stdin "$out" <<'EOF'
set terminal pngcairo size 1000,1100 font ",10" noenhanced
set output ARG1."/axial-fig9/fig9_axial.png"
h = ARG1."/axial-fig9/history.csv"
set datafile separator ","
set multiplot layout 4,1 title "Paper Fig. 9: coupled beam-cable extension, phi_mx = 0.25 rad"
set grid
set xlabel "t (s)"
set title "(a) centrifugal force Fc"
set ylabel "N"
plot h every ::1 using 1:2 with lines lw 1.2 notitle
set title "(b) beam tip displacement u_b(lb)"
set ylabel "m"
plot h every ::1 using 1:3 with lines lw 1.2 notitle
set title "(c) beam axial force T_b(lb)"
set ylabel "N"
plot h every ::1 using 1:4 with lines lw 1.2 notitle
set title "(d) beam axial force T_b(lb/2)"
plot h every ::1 using 1:5 with lines lw 1.2 notitle
unset multiplot
EOF
  made="$made $out/axial-fig9/fig9_axial.png"
fi
echo "plot-all: wrote$made"
