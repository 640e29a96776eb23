"""stiffness.py - a stiffness study from Python (docs/python.md).

    PYTHONPATH=python python3 python/examples/stiffness.py [OUT] [N]

Sweeps the beam stiffness kappa_o of the paper case (cases/stiffness-sweep.ini) over N
log-spaced values for mu_r = 50 and 5 on bpsim's worker pool, finds the stiffness of the
deepest energy exchange (the smallest wL envelope dip ratio, docs/batch.md), runs that
case and a stiffer beam again for their histories, and writes OUT/stiffness_mu{50,5}.csv,
OUT/histories.csv and OUT/stiffness.png (gnuplot).
"""
import os
import subprocess
import sys

import numpy as np

import bpsim

CASE = "cases/stiffness-sweep.ini"


def study(out, n):
    s = bpsim.sweep(CASE, vary={"beam.mu_r": [50, 5], "beam.kappa_o": "log:0.2:10:%d" % n})
    ok = s["status"] == "ok"
    print("%d points, %d ok" % (s.nrows, ok.sum()))
    rows = []
    for mu in (50.0, 5.0):
        sel = ok & (s["mu_r"] == mu)
        k, dip = s["kappa_o"][sel], s["wL_env_dip_ratio"][sel]
        best = np.nanargmin(dip)      # nan: the record is shorter than one window
        print("mu_r = %g: deepest exchange at kappa_o = %.3f (envelope dip %.3f at %.1f s)"
              % (mu, k[best], dip[best], s["wL_env_dip_t_s"][sel][best]))
        rows.append((mu, k[best]))
        np.savetxt(os.path.join(out, "stiffness_mu%g.csv" % mu),
                   np.column_stack([k, dip, s["wL_peak_m"][sel]]), delimiter=",",
                   header="kappa_o,wL_env_dip_ratio,wL_peak_m", comments="")
    # the histories of the deepest exchange (mu_r = 50) and of a stiffer beam (smaller
    # kappa_o: EI = mb omega_o^2 lb^4 / kappa_o^4)
    k_best = rows[0][1]
    best = bpsim.run(CASE, set={"beam.kappa_o": k_best})
    stiff = bpsim.run(CASE, set={"beam.kappa_o": 0.5})
    print("peak wL %.2f cm at %.2f s (kappa_o = %.3f), %.2f cm (kappa_o = 0.5); units: %s" % (
        100 * best.peaks["wL_m"][0], best.peaks["wL_m"][1], k_best,
        100 * stiff.peaks["wL_m"][0], best.units["wL_m"]))
    np.savetxt(os.path.join(out, "histories.csv"),
               np.column_stack([best["t_s"], best["wL_m"], best["yp_m"], stiff["wL_m"]]),
               delimiter=",", header="t_s,wL_m_best,yp_m_best,wL_m_stiff", comments="")
    return k_best


# The gnuplot script takes the directory and the stiffness as arguments (gnuplot -c): no
# path is ever pasted into its text.
PLOT = """
dir = ARG1
k = real(ARG2)
set terminal pngcairo size 1100,800 font ",10" noenhanced
set output dir."/stiffness.png"
set datafile separator ","
set multiplot layout 2,1
set title "envelope dip ratio of wL against kappa_o (1: no exchange)"
set logscale x
set xlabel "kappa_o"
set ylabel "min E(t) / max E"
set grid
plot dir."/stiffness_mu50.csv" every ::1 using 1:2 with linespoints pt 7 ps 0.5 title "mu_r = 50", \\
     dir."/stiffness_mu5.csv" every ::1 using 1:2 with linespoints pt 7 ps 0.5 title "mu_r = 5"
unset logscale x
set title sprintf("tip displacement wL(t): kappa_o = %.3f (deepest exchange) and 0.5 (stiffer)", k)
set xlabel "t (s)"
set ylabel "displacement (m)"
plot dir."/histories.csv" every ::1 using 1:2 with lines title "wL, deepest exchange", \\
     dir."/histories.csv" every ::1 using 1:3 with lines title "yp (pendulum mass)", \\
     dir."/histories.csv" every ::1 using 1:4 with lines title "wL, kappa_o = 0.5"
unset multiplot
"""


def plot(out, k_best):
    script = os.path.join(out, "stiffness.gp")
    with open(script, "w") as f:
        f.write(PLOT)
    subprocess.run(["gnuplot", "-c", script, out, repr(k_best)], check=True)
    print("-> %s/stiffness.png" % out)


if __name__ == "__main__":
    out = sys.argv[1] if len(sys.argv) > 1 else "out/python-stiffness"
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 60
    os.makedirs(out, exist_ok=True)
    plot(out, study(out, n))
