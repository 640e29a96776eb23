"""bench_throughput.py - two sections of `make bench` (scripts/bench.sh):

  sweep      sweep throughput: points/s of the 1000-point linear kappa_o stiffness sweep
             (cases/stiffness-sweep.ini --vary beam.kappa_o=log:0.5:10:1000 --vary
             beam.mu_r=50), exact closed form (20 s, 2001 rows), the same with the beam's
             own weight (beam.gravity = hanging: numerical modes) and CVODE BDF (5 s, 501 rows),
             with -j 1 and -j 2, the worker reuse (mode cache + CVODE solver recycling) on
             and off (BPSIM_SWEEP_REUSE=0), the parallel efficiency and the CPU time per
             point; plus a sweep whose points share their modes (10 base amplitudes per
             kappa_o) to show the mode cache.  Every on/off pair is checked row for row.
  crossover  dense vs KLU (tests/bench/ls_crossover.c) against size and Jacobian density,
             and the real case of the brief: the delayed Fig. 8 model with 200 flexural
             modes at delay 0 (412 states, 49 % dense).

    /usr/bin/python3 scripts/bench_throughput.py --bpsim build/bpsim --floors build/bench \\
        --out out/bench [--section sweep|crossover|all] [--reps N]
Environment: BENCH_SWEEP_POINTS (1000), BENCH_SWEEP_CVODE_POINTS (1000),
BENCH_SWEEP_CVODE_REPS (1), BENCH_REPS (3).  Writes OUT/sweep.md + sweep.json and
OUT/crossover.md + crossover.csv, and prints them."""
import argparse
import csv
import json
import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True


def log(msg):
    print(msg, file=sys.stderr, flush=True)


def children_cpu():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def busy_cores(seconds=1.0):
    """Cores' worth of CPU used by other processes over `seconds` (from /proc/stat)."""
    def snap():
        with open("/proc/stat") as f:
            v = [float(x) for x in f.readline().split()[1:]]
        return sum(v), v[3] + (v[4] if len(v) > 4 else 0.0)
    try:
        t0, i0 = snap()
        time.sleep(seconds)
        t1, i1 = snap()
    except OSError:
        return math.nan
    tot = t1 - t0
    return (os.cpu_count() or 1) * (1.0 - (i1 - i0) / tot) if tot > 0 else math.nan


def write_atomic(path, text):
    """Write text to path atomically: a new temporary in the same directory (mkstemp:
    O_EXCL, a random name, never through a planted link), then a rename over path
    (docs/reliability.md, section 1)."""
    d, base = os.path.split(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + base + ".", suffix=".tmp", dir=d)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def write_report(path, md):
    """Write a markdown report atomically and print it."""
    write_atomic(path, md + "\n")
    print("\n" + md)
    log(f"wrote {path}")


def rows_without_wall(path):
    with open(path) as f:
        return [line.rstrip("\n").rsplit(",", 1)[0] for line in f]


# -- sweep ----------------------------------------------------------------------------------

def one_sweep(bpsim, runs, label, varies, sets, j, reuse):
    d = os.path.join(runs, f"sweep-{label}-j{j}-{'on' if reuse else 'off'}")
    shutil.rmtree(d, ignore_errors=True)
    cmd = [bpsim, "sweep", "cases/stiffness-sweep.ini"]
    for v in varies:
        cmd += ["--vary", v]
    for s in sets:
        cmd += ["--set", s]
    cmd += ["-j", str(j), "-o", d, "--no-progress"]
    env = dict(os.environ, BPSIM_SWEEP_STATS="1")
    if reuse:
        env.pop("BPSIM_SWEEP_REUSE", None)
    else:
        env["BPSIM_SWEEP_REUSE"] = "0"
    c0, t0 = children_cpu(), time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    wall, cpu = time.perf_counter() - t0, children_cpu() - c0
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
    hits = reused = created = 0
    for line in p.stderr.splitlines():
        if "modes cache" in line:
            w = line.replace(",", " ").replace(";", " ").split()
            hits += int(w[w.index("hits") - 1])
            reused += int(w[w.index("reused") - 1])
            created += int(w[w.index("created") - 1])
    return {"dir": d, "wall_s": wall, "cpu_s": cpu, "load": os.getloadavg()[0],
            "mode_hits": hits, "solvers_reused": reused, "solvers_created": created}


def sec_sweep(args):
    runs = os.path.join(args.out, "runs")
    os.makedirs(runs, exist_ok=True)
    n_ex = int(os.environ.get("BENCH_SWEEP_POINTS", "1000"))
    n_cv = int(os.environ.get("BENCH_SWEEP_CVODE_POINTS", "1000"))
    cv_reps = int(os.environ.get("BENCH_SWEEP_CVODE_REPS", "1"))
    n_amp = 10
    configs = [
        ("exact", [f"beam.kappa_o=log:0.5:10:{n_ex}", "beam.mu_r=50"], [], n_ex, args.reps),
        ("exact-gravity", [f"beam.kappa_o=log:0.5:10:{n_ex}", "beam.mu_r=50"],
         ["beam.gravity=hanging"], n_ex, args.reps),
        ("cvode", [f"beam.kappa_o=log:0.5:10:{n_cv}", "beam.mu_r=50"],
         ["solver.method=bdf", "solver.t_end_s=5"], n_cv, cv_reps),
        ("exact-shared-modes", [f"beam.kappa_o=log:0.5:10:{max(1, n_ex // n_amp)}",
                                f"base.amplitude_m=0.005:0.05:{n_amp}"], [],
         max(1, n_ex // n_amp) * n_amp, args.reps),
    ]
    info = {"cores": os.cpu_count(), "busy_before": busy_cores(), "load_before": os.getloadavg()}
    res = []
    for label, varies, sets, n, reps in configs:
        log(f"sweep throughput: {label}, {n} points, best of {reps}")
        combos = [(j, reuse) for j in (1, 2) for reuse in (True, False)]
        got = {c: [] for c in combos}
        for _ in range(reps):                       # interleaved repetitions
            for c in combos:
                got[c].append(one_sweep(args.bpsim, runs, label, varies, sets, *c))
        best = {c: min(v, key=lambda r: r["wall_s"]) for c, v in got.items()}
        ref = rows_without_wall(os.path.join(best[(1, False)]["dir"], "sweep.csv"))
        identical = all(rows_without_wall(os.path.join(best[c]["dir"], "sweep.csv")) == ref
                        for c in combos)
        row = {"label": label, "points": n, "reps": reps, "identical": identical,
               "varies": varies, "sets": sets}
        for (j, reuse), r in best.items():
            k = f"j{j}_{'on' if reuse else 'off'}"
            row[k] = dict(r, pps=n / r["wall_s"], cpu_ms=1e3 * r["cpu_s"] / n)
        for reuse in ("on", "off"):
            s = row[f"j2_{reuse}"]["pps"] / row[f"j1_{reuse}"]["pps"]
            row[f"speedup_{reuse}"] = s
            row[f"efficiency_{reuse}"] = s / 2
        res.append(row)
        log(f"   -j 1 {row['j1_on']['pps']:.1f}/s (off {row['j1_off']['pps']:.1f}), "
            f"-j 2 {row['j2_on']['pps']:.1f}/s (off {row['j2_off']['pps']:.1f}), "
            f"rows identical: {identical}")
    info["busy_after"] = busy_cores()
    info["load_after"] = os.getloadavg()
    write_atomic(os.path.join(args.out, "sweep.json"),
                 json.dumps({"info": info, "sweeps": res}, indent=1))
    L = ["## Sweep throughput (worker reuse on / off)\n",
         f"`bpsim sweep cases/stiffness-sweep.ini --vary ... -j J`: points/s = points / wall "
         f"time of the whole command; CPU = user + system time of bpsim and its workers per "
         f"point.  Reuse = the worker's mode cache and CVODE solver recycling; off = "
         f"`BPSIM_SWEEP_REUSE=0`.  Other processes used {info['busy_before']:.1f} / "
         f"{info['busy_after']:.1f} of the {info['cores']} cores before / after (load "
         f"{info['load_before'][0]:.1f} / {info['load_after'][0]:.1f}): the -j 2 figures "
         f"are bounded by that.\n",
         "| sweep | points | reuse | -j 1 points/s | -j 2 points/s | -j 2 / -j 1 | parallel "
         "efficiency | CPU per point -j 1 / -j 2 | mode hits | solvers recycled | rows "
         "identical on/off |",
         "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in res:
        for reuse in ("on", "off"):
            a, b = r[f"j1_{reuse}"], r[f"j2_{reuse}"]
            L.append(f"| {r['label']} | {r['points']} | {reuse} | {a['pps']:.1f} | "
                     f"{b['pps']:.1f} | {r[f'speedup_{reuse}']:.2f}x | "
                     f"{100 * r[f'efficiency_{reuse}']:.0f} % | {a['cpu_ms']:.2f} / "
                     f"{b['cpu_ms']:.2f} ms | {a['mode_hits']} | {a['solvers_reused']} | "
                     f"{'yes' if r['identical'] else 'NO'} |")
    L.append("\nexact, cvode: `--vary beam.kappa_o=log:0.5:10:N --vary beam.mu_r=50` (cvode: "
             "`--set solver.method=bdf --set solver.t_end_s=5`); every point has its own "
             "modes, so only the solver recycling can act.  exact-shared-modes: `--vary "
             "beam.kappa_o=log:0.5:10:N/10 --vary base.amplitude_m=0.005:0.05:10`: ten points "
             "per eigenset.  Mode hits and recycled solvers are counted at -j 1.  "
             "exact-gravity: the exact sweep with `--set beam.gravity=hanging` (numerical "
             "eigensets, docs/gravity.md §3).\n")
    gv = next((r for r in res if r["label"] == "exact-gravity"), None)
    ex = next((r for r in res if r["label"] == "exact"), None)
    if gv and ex:
        pps = gv["j2_on"]["pps"]
        L.append(f"Target (docs/gravity.md): the exact kappa_o sweep with gravity at -j 2 >= "
                 f"1000 points/s: **{pps:.0f} points/s, {'met' if pps >= 1000 else 'MISSED'}** "
                 f"({pps / ex['j2_on']['pps']:.2f} of the closed form's "
                 f"{ex['j2_on']['pps']:.0f} points/s in the same run; CPU per point "
                 f"{gv['j1_on']['cpu_ms']:.2f} ms against {ex['j1_on']['cpu_ms']:.2f} ms).\n")
    return "\n".join(L)


# -- crossover ------------------------------------------------------------------------------

def sec_crossover(args):
    exe = os.path.join(args.floors, "ls_crossover")
    csv_path = os.path.join(args.out, "crossover.csv")
    log("dense/KLU crossover against size and density (tests/bench/ls_crossover.c)")
    subprocess.run([exe, "--reps", str(args.reps), "--csv", csv_path], check=True)
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    real = []
    if os.environ.get("BENCH_CROSSOVER_REAL", "1") != "0":
        log("   the delayed Fig. 8 case, 200 flexural modes, delay 0 (412 states)")
        for ls in ("dense", "klu"):
            d = os.path.join(args.out, "runs", f"crossover-delayed200-{ls}")
            cmd = [args.bpsim, "run", "cases/coupling-fig8.ini", "--set", "model.flex_modes=200",
                   "--set", "cable.modes=6", "--set", "model.delay_s=0", "--set",
                   "solver.t_end_s=0.02", "--set", f"solver.linear_solver={ls}", "-o", d]
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True, capture_output=True)
            wall = time.perf_counter() - t0
            with open(os.path.join(d, "summary.json")) as f:
                s = json.load(f)["solver"]
            real.append({"ls": ls, "wall_s": wall, "steps": s["steps"], "states": s["states"]})
    L = ["## Dense vs KLU against the Jacobian's density\n",
         "Synthetic linear stiff ODEs on bp_solver (BDF, rtol 1e-6), best of "
         f"{args.reps}; dense/KLU = time ratio (> 1: KLU faster).  random: unsymmetric random "
         "pattern (fills in almost completely in LU: KLU's worst case); modal: oscillators "
         "whose accelerations couple to the first k oscillators (the delayed model's "
         "structure at delay 0; at most ~55 % dense).  crossover.csv also has KLU's estimate of "
         "its factors' entries / n^2 (fill_est).\n",
         "| family | n | dense/KLU at the sparsest pattern | near 50 % density | at the densest "
         "(density) | lowest dense/KLU (density) |", "|---|---|---|---|---|---|"]
    for fam in ("random", "modal"):
        for n in sorted({int(r["n"]) for r in rows if r["family"] == fam}):
            rs = [r for r in rows if r["family"] == fam and int(r["n"]) == n]
            rs.sort(key=lambda r: float(r["density"]))
            near = lambda x: min(rs, key=lambda r: abs(float(r["density"]) - x))
            lo = min(rs, key=lambda r: float(r["dense_over_klu"]))
            L.append(f"| {fam} | {n} | {float(rs[0]['dense_over_klu']):.2f} | "
                     f"{float(near(0.5)['dense_over_klu']):.2f} "
                     f"({float(near(0.5)['density']):.2f}) | "
                     f"{float(rs[-1]['dense_over_klu']):.2f} ({float(rs[-1]['density']):.2f}) "
                     f"| {float(lo['dense_over_klu']):.2f} ({float(lo['density']):.2f}) |")
    n_dense = sum(1 for r in rows if int(r["n"]) > 6 and float(r["dense_over_klu"]) < 0.95)
    L.append(f"\nPoints above 6 states where dense is > 5 % faster: {n_dense} of "
             f"{sum(1 for r in rows if int(r['n']) > 6)}.\n")
    if real:
        a, b = real
        L.append(f"Delayed Fig. 8, 200 flexural + 6 cable modes, delay 0 ({a['states']} states, "
                 f"0.02 s): dense {a['wall_s']:.2f} s ({a['steps']} steps), KLU "
                 f"{b['wall_s']:.2f} s ({b['steps']} steps): dense/KLU = "
                 f"{a['wall_s'] / b['wall_s']:.1f}.\n")
    return "\n".join(L)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bpsim", default="build/bpsim")
    ap.add_argument("--floors", default="build/bench")
    ap.add_argument("--out", default="out/bench")
    ap.add_argument("--section", choices=("sweep", "crossover", "all"), default="all")
    ap.add_argument("--reps", type=int, default=int(os.environ.get("BENCH_REPS", "3")))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for sec, fn in (("sweep", sec_sweep), ("crossover", sec_crossover)):
        if args.section in (sec, "all"):
            write_report(os.path.join(args.out, f"{sec}.md"), fn(args))


if __name__ == "__main__":
    main()
