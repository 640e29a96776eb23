"""bench.py - the measurements of `make bench` (driven by scripts/bench.sh): every ratio is
measured in the same run, each timing is the best of >= 3 interleaved repetitions (the
machine is shared and noisy), and every result lands in OUT/bench.md and on stdout.

Sections:
  1  linear paper case: CVODE (the default BDF) against the exact closed form at the same
     output points: speed ratio and the error CVODE achieves;
  2  bpsim against the minimal CVODE drivers of tests/bench/ (the floor) at the same
     settings: linear, delayed and coupled Fig. 8 (each 20 s, the full cases);
  3  bpsim against SciPy solve_ivp (scripts/peer/) at matched accuracy: linear Fig. 4,
     delayed and coupled Fig. 8; per SciPy method the tolerance reaching bpsim's achieved
     error, then the speed ratio and both errors;
  4  KLU against dense as the cable modes grow (cable model, 1..1000 modes = 2..2000
     states), the cost per step against the number of states (fitted exponents), the
     dense/KLU crossover (cable and linear models, and the Fig. 8 cases at their size);
  5  what the cable/axial mode count costs: steps and time against cable.modes (cable
     model, delayed Fig. 8) and axial.modes (axial model);
  6  sweep throughput: measured by scripts/bench_throughput.py, which bench.sh runs first
     (its sweep.json feeds the target table here);
  7  solver.method = erk and auto (scripts/peer/bench_erk.py): ERK in every SciPy
     comparison at matched error, against its minimal ERKStep drivers (section 2), the auto
     choice per case, and the erk/bdf crossover against the frequency, run length and rtol.

    /usr/bin/python3 scripts/peer/bench.py --bpsim build/bpsim --floors build/bench \
        --out out/bench [--reps 3] [--quick]
Environment: BENCH_REPS, BENCH_FIG8_T_END (window of the SciPy Fig. 8 comparisons, s;
default 5), BENCH_SCIPY_RUN_MAX_S (give up a SciPy method whose single run exceeds
this, default 40), BENCH_FLOOR_CPU (the CPU section 2 pins bpsim and the floors to;
default the lowest allowed)."""
import argparse
import csv
import json
import math
import os
import re
import resource
import shutil
import subprocess
import sys
import time

import numpy as np

sys.dont_write_bytecode = True     # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bench_erk  # noqa: E402
import common  # noqa: E402
import coupled_fig8  # noqa: E402
import delayed_fig8  # noqa: E402
import linear_fig4  # noqa: E402

T_START = time.perf_counter()
LOG = []


def log(msg):
    el = time.perf_counter() - T_START
    line = f"[bench {el:6.1f} s, load {os.getloadavg()[0]:4.1f}] {msg}"
    print(line, flush=True)


def fmt_t(s):
    if s is None or not math.isfinite(s):
        return "-"
    if s >= 1:
        return f"{s:.2f} s"
    if s >= 1e-3:
        return f"{s * 1e3:.1f} ms"
    return f"{s * 1e6:.0f} us"


def fmt_e(e):
    return "-" if e is None or not math.isfinite(e) else f"{e:.1e}"


def fmt_x(r):
    return "-" if r is None or not math.isfinite(r) else (f"{r:.1f}x" if r < 100 else f"{r:.0f}x")


# -- running bpsim and the floors -------------------------------------------------------------

def child_cpu():
    """CPU time (user + sys) of the finished children so far."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


class Runner:
    def __init__(self, bpsim, floors, out):
        self.bpsim, self.floors, self.out = bpsim, floors, out
        self.runs = os.path.join(out, "runs")
        self.cpu = None          # set: every child runs on this one CPU (section 2)
        os.makedirs(self.runs, exist_ok=True)

    def _pin(self):
        """preexec_fn of the children: None, or pin the child to self.cpu."""
        if self.cpu is None:
            return None
        cpu = self.cpu
        return lambda: os.sched_setaffinity(0, {cpu})

    def bpsim_run(self, case, sets, name):
        d = os.path.join(self.runs, name)
        cmd = [self.bpsim, "run", case]
        for s in sets:
            cmd += ["--set", s]
        cmd += ["-o", d]
        t0, c0 = time.perf_counter(), child_cpu()
        p = subprocess.run(cmd, capture_output=True, text=True, preexec_fn=self._pin())
        wall, cpu = time.perf_counter() - t0, child_cpu() - c0
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
        s = common.load_json(os.path.join(d, "summary.json"))
        s["_process_s"] = wall
        s["_cpu_s"] = cpu
        s["_dir"] = d
        return s

    def bpsim_modes(self, case, sets, extra, d):
        cmd = [self.bpsim, "modes", case]
        for s in sets:
            cmd += ["--set", s]
        cmd += extra + ["-o", d]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")

    def floor(self, prog, args):
        cmd = [os.path.join(self.floors, prog)] + [str(a) for a in args]
        c0 = child_cpu()
        p = subprocess.run(cmd, capture_output=True, text=True, preexec_fn=self._pin())
        cpu = child_cpu() - c0
        if p.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr.strip()}")
        r = json.loads(p.stdout.strip().splitlines()[-1])
        r["_cpu_s"] = cpu
        return r


def interleaved(fns, reps):
    """Run every fn reps times, round robin; return per fn the list of results."""
    res = [[] for _ in fns]
    for _ in range(reps):
        for i, f in enumerate(fns):
            res[i].append(f())
    return res


def best(results, key="wall_time_s"):
    return min(results, key=lambda r: r[key])


def hist(summary):
    return common.load_history(os.path.join(summary["_dir"], "history.csv"))


# -- 1. CVODE vs exact ------------------------------------------------------------------------

def sec_exact(R, reps):
    log("1: linear paper case, CVODE (bdf, auto) vs exact closed form")
    reps = max(reps, 7)
    base = ["output.snapshots_s="]
    rb, re_ = interleaved([lambda: R.bpsim_run("cases/paper.ini", base, "exact-bdf"),
                           lambda: R.bpsim_run("cases/paper.ini", base + ["solver.method=exact"],
                                               "exact-exact")], reps)
    b, e = best(rb), best(re_)
    hb, he = hist(rb[-1]), hist(re_[-1])
    errs = {c: common.rel_err(hb[c], he[c]) for c in ("wL_m", "yp_m", "dwL_dt_m_s", "Q_N")}
    return {"bdf": b, "exact": e, "ratio": b["wall_time_s"] / e["wall_time_s"],
            "proc_ratio": min(r["_process_s"] for r in rb) / min(r["_process_s"] for r in re_),
            "errs": errs, "outputs": len(he["t_s"])}


# -- 2. floors --------------------------------------------------------------------------------

def floor_cpu():
    """The CPU section 2 pins bpsim and its floors to (BENCH_FLOOR_CPU, default the lowest
    one allowed): on the shared 2-core machine one core ran 1.4x slower than the other at
    times (docs/bench.md), and a best-of-N pair whose two sides landed on different cores
    measured the cores, not the programs."""
    allowed = sorted(os.sched_getaffinity(0))
    want = os.environ.get("BENCH_FLOOR_CPU")
    return int(want) if want not in (None, "") else allowed[0]


def sec_floor(R, reps, have_coupled):
    out = []
    reps = max(reps, 7)
    R.cpu = floor_cpu()
    log(f"2: bpsim vs the minimal CVODE drivers (floor), both on CPU {R.cpu}")
    jobs = [("linear Fig. 4 (paper.ini), BDF+KLU", "cases/paper.ini",
             ["output.snapshots_s=", "solver.linear_solver=klu"], "floor_modal",
             ["linear", "--ls", "klu"], ("wL_m", "wL_m")),
            ("linear Fig. 4 (paper.ini), BDF+dense", "cases/paper.ini",
             ["output.snapshots_s=", "solver.linear_solver=dense"], "floor_modal",
             ["linear", "--ls", "dense"], ("wL_m", "wL_m")),
            ("delayed Fig. 8 (Dt = 1 ms), BDF+KLU", "cases/coupling-fig8.ini",
             ["solver.linear_solver=klu"], "floor_delayed", ["--ls", "klu"], ("wL_m", "wL_m")),
            ("delayed Fig. 8 at Dt = 0, BDF+KLU", "cases/coupling-fig8.ini",
             ["solver.linear_solver=klu", "model.delay_s=0"], "floor_delayed",
             ["--ls", "klu", "--delay", "0"], ("wL_m", "wL_m"))]
    if have_coupled:
        jobs.append(("coupled Fig. 8 (spring), BDF+KLU", "cases/coupling-fig8.ini",
                     ["model.type=coupled", "solver.linear_solver=klu"], "floor_coupled",
                     ["--ls", "klu"], ("wL_m", "wL_m")))
    # the explicit order-8 pair against its minimal ERKStep drivers (docs/solvers.md)
    jobs += [("linear Fig. 4 (paper.ini), ERK order 8", "cases/paper.ini",
              ["output.snapshots_s=", "solver.method=erk"], "floor_modal",
              ["linear", "--method", "erk"], ("wL_m", "wL_m")),
             ("delayed Fig. 8 (Dt = 1 ms), ERK order 8", "cases/coupling-fig8.ini",
              ["solver.method=erk"], "floor_delayed", ["--method", "erk"], ("wL_m", "wL_m"))]
    if have_coupled:
        jobs.append(("coupled Fig. 8 (spring), ERK order 8", "cases/coupling-fig8.ini",
                     ["model.type=coupled", "solver.method=erk"], "floor_coupled",
                     ["--method", "erk"], ("wL_m", "wL_m")))
    for name, case, sets, prog, fargs, cols in jobs:
        tag = re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")
        csv = os.path.join(R.runs, f"floor-{tag}.csv")
        first = [True]

        def fl(prog=prog, fargs=fargs, csv=csv):
            a = fargs + ["--reps", 1]
            if first[0]:
                a += ["--csv", csv]
                first[0] = False
            return R.floor(prog, a)

        rb, rf = interleaved([lambda case=case, sets=sets, tag=tag:
                              R.bpsim_run(case, sets, "floor-" + tag), fl], reps)
        b, f = best(rb), best(rf)
        agree = common.rel_err(common.load_history(csv)[cols[1]], hist(rb[-1])[cols[0]])
        out.append({"name": name, "bpsim": b, "floor": f, "reps": reps,
                    "ratio": b["wall_time_s"] / f["wall_time_s"], "agree": agree,
                    "cpu_ratio": min(r["_cpu_s"] for r in rb) / min(r["_cpu_s"] for r in rf)})
        log(f"   {name}: bpsim {fmt_t(b['wall_time_s'])} ({b['solver']['steps']} steps), "
            f"floor {fmt_t(f['wall_time_s'])} ({f['steps']} steps): "
            f"{b['wall_time_s'] / f['wall_time_s']:.2f}x")
    R.cpu = None
    return out


# -- 3. SciPy at matched accuracy ---------------------------------------------------------------

SCIPY_METHODS = ("DOP853", "LSODA", "BDF", "Radau")


def match_tolerance(solve, err_of, target, atol_ratio, reps, run_max_s):
    """Find the loosest rtol (factor-of-10 search, then two bisections in log10) whose
    achieved error is <= target.  Returns the record of the matched tolerance (best time of
    `reps` runs there) and the list of every run."""
    tried = {}

    def run(lt):
        lt = round(lt, 3)
        if lt in tried:
            return tried[lt]
        rtol = 10.0 ** lt
        try:
            r = solve(rtol, rtol * atol_ratio)
            rec = {"rtol": rtol, "wall_s": r["wall_s"], "err": err_of(r), "nfev": r["nfev"],
                   "res": r}
        except Exception as ex:  # solver failure at this tolerance
            rec = {"rtol": rtol, "wall_s": math.inf, "err": math.inf, "nfev": 0,
                   "fail": str(ex)[:120]}
        tried[lt] = rec
        return rec

    lt = math.floor(math.log10(target)) + 1.0       # start one decade looser than the error
    ok_lt, bad_lt = None, None
    for _ in range(12):
        r = run(lt)
        if r["err"] <= target:
            prev = tried.get(round(ok_lt, 3)) if ok_lt is not None else None
            ok_lt = lt
            if bad_lt is not None or lt >= -2:
                break
            # a looser tolerance that is no faster (e.g. the step is capped at the delay):
            # stop loosening, the time will not fall further
            if prev is not None and r["wall_s"] > 0.9 * prev["wall_s"]:
                break
            lt += 1.0
        else:
            bad_lt = lt
            if ok_lt is not None or lt <= -13 or r["wall_s"] > run_max_s:
                break
            lt -= 1.0
    if ok_lt is None:
        return None, tried
    if bad_lt is not None:
        for _ in range(2):
            mid = 0.5 * (ok_lt + bad_lt)
            r = run(mid)
            if r["err"] <= target:
                ok_lt = mid
            else:
                bad_lt = mid
    m = dict(run(ok_lt))
    times = [m["wall_s"]]
    for _ in range(reps - 1):
        if m["wall_s"] > run_max_s:
            break
        r = solve(m["rtol"], m["rtol"] * atol_ratio)
        times.append(r["wall_s"])
    m["wall_s"] = min(times)
    m["reps"] = len(times)
    for rec in tried.values():
        if rec is not tried.get(round(ok_lt, 3)):
            rec.pop("res", None)
    return m, tried


def sec_scipy(R, reps, t_fig8, have_coupled, run_max_s):
    cases = []
    data = os.path.join(R.out, "peer-data")
    # linear Fig. 4: the full paper case, exact reference
    log("3: SciPy solve_ivp at matched accuracy")
    d = os.path.join(data, "linear")
    sets = ["output.snapshots_s="]
    R.bpsim_modes("cases/paper.ini", [], [], os.path.join(d, "modes"))
    ex = R.bpsim_run("cases/paper.ini", sets + ["solver.method=exact"], "peer-linear-exact")
    lin = linear_fig4.Linear(ex, os.path.join(d, "modes", "shapes.csv"))
    ref = hist(ex)
    cases.append({"name": "linear Fig. 4 (paper.ini, 20 s)", "case": "cases/paper.ini",
                  "sets": sets, "ref": ref, "ref_kind": "exact closed form",
                  "peer": lin, "cols": [("wL_m", "wL"), ("yp_m", "yp")], "tag": "linear"})
    # delayed Fig. 8: converged reference = tight bpsim run
    tset = [f"solver.t_end_s={t_fig8:g}"]
    d = os.path.join(data, "delayed")
    R.bpsim_modes("cases/coupling-fig8.ini", [], [], os.path.join(d, "modes"))
    R.bpsim_modes("cases/coupling-fig8.ini", [], ["--cable"], os.path.join(d, "cable"))
    rf = R.bpsim_run("cases/coupling-fig8.ini", tset + ["solver.rtol=1e-12", "solver.atol=1e-16"],
                     "peer-delayed-ref")
    rf2 = R.bpsim_run("cases/coupling-fig8.ini", tset + ["solver.rtol=1e-11", "solver.atol=1e-15"],
                      "peer-delayed-ref2")
    dl = delayed_fig8.Delayed(rf, os.path.join(d, "modes", "shapes.csv"),
                              os.path.join(d, "cable", "cable_modes.csv"))
    cases.append({"name": f"delayed Fig. 8 (Dt = 1 ms, 0-{t_fig8:g} s)",
                  "case": "cases/coupling-fig8.ini", "sets": tset, "ref": hist(rf),
                  "ref_kind": "bpsim rtol 1e-12 (vs 1e-11: wL %.1e)" %
                  common.rel_err(hist(rf2)["wL_m"], hist(rf)["wL_m"]),
                  "peer": dl, "cols": [("wL_m", "wL"), ("dQ_N", "dQ")], "tag": "delayed"})
    if have_coupled:
        cset = tset + ["model.type=coupled"]
        d = os.path.join(data, "coupled")
        R.bpsim_modes("cases/coupling-fig8.ini", ["pendulum.enabled=false"], [],
                      os.path.join(d, "modes"))
        rc = R.bpsim_run("cases/coupling-fig8.ini", cset + ["solver.rtol=1e-12", "solver.atol=1e-16"],
                         "peer-coupled-ref")
        rc2 = R.bpsim_run("cases/coupling-fig8.ini", cset + ["solver.rtol=1e-11", "solver.atol=1e-15"],
                          "peer-coupled-ref2")
        cp = coupled_fig8.Coupled(rc, os.path.join(d, "modes", "shapes.csv"))
        cases.append({"name": f"coupled Fig. 8 (spring, 0-{t_fig8:g} s)",
                      "case": "cases/coupling-fig8.ini", "sets": cset, "ref": hist(rc),
                      "ref_kind": "bpsim rtol 1e-12 (vs 1e-11: wL %.1e)" %
                      common.rel_err(hist(rc2)["wL_m"], hist(rc)["wL_m"]),
                      "peer": cp, "cols": [("wL_m", "wL"), ("yp_m", "yp"), ("dQ_N", "dQ")],
                      "tag": "coupled"})
    out = []
    for c in cases:
        log(f"   {c['name']}")
        rb, ra = interleaved([lambda c=c: R.bpsim_run(c["case"], c["sets"], "peer-" + c["tag"]),
                              lambda c=c: R.bpsim_run(c["case"], c["sets"] + ["solver.method=adams"],
                                                      "peer-" + c["tag"] + "-adams")], reps)
        b, a = best(rb), best(ra)
        hb, ha = hist(rb[-1]), hist(ra[-1])
        ref = c["ref"]
        b_err = {lab: common.rel_err(hb[col], ref[col]) for col, lab in c["cols"]}
        a_err = {lab: common.rel_err(ha[col], ref[col]) for col, lab in c["cols"]}
        target = b_err["wL"]
        atol_ratio = b["solver"]["atol"] / b["solver"]["rtol"]
        peer = c["peer"]
        # the peer solves the same equations: at a tight tolerance it meets the reference
        chk = peer.solve("DOP853", 1e-12, 1e-12 * atol_ratio)
        agree = {lab: common.rel_err(chk[lab], ref[col]) for col, lab in c["cols"]}
        rows = []
        for meth in SCIPY_METHODS:
            m, tried = match_tolerance(
                lambda rt, at, meth=meth: peer.solve(meth, rt, at),
                lambda r: common.rel_err(r["wL"], ref["wL_m"]), target, atol_ratio, reps,
                run_max_s)
            if m is None:
                bestrun = min(tried.values(), key=lambda r: r["err"])
                rows.append({"method": meth, "matched": False, "rtol": bestrun["rtol"],
                             "err": bestrun["err"], "wall_s": math.inf,
                             "runs": len(tried)})
                log(f"      {meth}: error {fmt_e(target)} not reached "
                    f"(best {fmt_e(bestrun['err'])} at rtol {bestrun['rtol']:.1e})")
                continue
            # every error at the matched tolerance
            r = m.pop("res")
            errs = {lab: common.rel_err(r[lab], ref[col]) for col, lab in c["cols"]}
            rows.append({"method": meth, "matched": True, "rtol": m["rtol"], "errs": errs,
                         "wall_s": m["wall_s"], "nfev": m["nfev"], "runs": len(tried),
                         "ratio": m["wall_s"] / b["wall_time_s"]})
            log(f"      {meth}: rtol {m['rtol']:.2e}, error wL {fmt_e(errs['wL'])}, "
                f"{fmt_t(m['wall_s'])} = {m['wall_s'] / b['wall_time_s']:.1f}x bpsim")
        fastest = min((r for r in rows if r["matched"]), key=lambda r: r["wall_s"], default=None)
        erk = bench_erk.matched(R, c, ref, target, atol_ratio, reps, run_max_s, match_tolerance,
                                best, hist, interleaved)
        log(f"      bpsim erk: " + (f"rtol {erk['matched']['rtol']:.2e}, error wL "
                                     f"{fmt_e(erk['matched']['err'])}, "
                                     f"{fmt_t(erk['matched']['wall_s'])}"
                                     if erk.get("matched") else "error not reached")
            + f"; auto ran {erk['auto_method']}")
        out.append({"name": c["name"], "ref_kind": c["ref_kind"], "bpsim": b, "adams": a,
                    "b_err": b_err, "a_err": a_err, "agree": agree, "rows": rows,
                    "fastest": fastest, "labels": [lab for _, lab in c["cols"]], "erk": erk})
    return out


# -- 4. KLU vs dense ---------------------------------------------------------------------------

def fit_exponent(x, y):
    x, y = np.log(np.asarray(x, float)), np.log(np.asarray(y, float))
    if len(x) < 2:
        return math.nan
    return float(np.polyfit(x, y, 1)[0])


def sec_scaling(R, reps, quick):
    log("4: KLU vs dense against the number of states")
    res = {"cable": [], "linear": [], "cases": []}
    modes = [1, 2, 3, 4, 5, 6, 8, 10, 15, 25, 50, 100, 200, 300, 500, 1000]
    dense_max = 200
    if quick:
        modes = [1, 2, 4, 8, 25, 100, 300, 1000]
        dense_max = 100
    for n in modes:
        tend = min(5.0, max(0.01, 10.0 / n))
        sets = [f"cable.modes={n}", f"solver.t_end_s={tend:g}"]
        fns = [lambda s=sets, n=n: R.bpsim_run("cases/cable-fig7.ini", s + ["solver.linear_solver=klu"],
                                               f"scale-cable-klu-{n}")]
        if n <= dense_max:
            fns.append(lambda s=sets, n=n: R.bpsim_run("cases/cable-fig7.ini",
                                                       s + ["solver.linear_solver=dense"],
                                                       f"scale-cable-dense-{n}"))
        rr = interleaved(fns, max(reps, 5) if n <= 25 else (1 if n >= 500 and quick else reps))
        k = best(rr[0])
        row = {"modes": n, "states": 2 * n, "t_end": tend, "klu": k,
               "klu_us": 1e6 * k["wall_time_s"] / k["solver"]["steps"],
               "omega_max": max(k["modes_omega_rad_s"]["cable"])}
        if len(rr) > 1:
            dn = best(rr[1])
            row["dense"] = dn
            row["dense_us"] = 1e6 * dn["wall_time_s"] / dn["solver"]["steps"]
        res["cable"].append(row)
        log(f"   cable {n:5d} modes ({2 * n} states, {tend:g} s): KLU {row['klu_us']:.1f} us/step"
            + (f", dense {row['dense_us']:.1f} us/step" if "dense_us" in row else ""))
    for n in ([1, 2, 3, 4, 5, 6, 8, 10] if not quick else [1, 2, 4, 6, 10]):
        sets = [f"model.flex_modes={n}", "output.snapshots_s="]
        rr = interleaved([lambda s=sets, n=n: R.bpsim_run("cases/paper.ini", s + ["solver.linear_solver=klu"],
                                                          f"scale-lin-klu-{n}"),
                          lambda s=sets, n=n: R.bpsim_run("cases/paper.ini", s + ["solver.linear_solver=dense"],
                                                          f"scale-lin-dense-{n}")], max(reps, 5))
        k, dn = best(rr[0]), best(rr[1])
        res["linear"].append({"modes": n, "states": 2 * n,
                              "klu_us": 1e6 * k["wall_time_s"] / max(1, k["solver"]["steps"]),
                              "dense_us": 1e6 * dn["wall_time_s"] / max(1, dn["solver"]["steps"]),
                              "klu": k, "dense": dn})
        log(f"   linear {n:2d} modes ({2 * n} states): KLU {res['linear'][-1]['klu_us']:.2f}, "
            f"dense {res['linear'][-1]['dense_us']:.2f} us/step")
    return res


def sec_real_sizes(R, reps, have_coupled, t_fig8):
    """dense vs KLU at the sizes users run (the Fig. 8 cases, the axial case)."""
    out = []
    jobs = [("delayed Fig. 8 (70 states, Dt = 1 ms)", "cases/coupling-fig8.ini",
             [f"solver.t_end_s={t_fig8:g}"]),
            ("delayed Fig. 8 (70 states, Dt = 0)", "cases/coupling-fig8.ini",
             [f"solver.t_end_s={t_fig8:g}", "model.delay_s=0"]),
            ("axial Fig. 9 (40 states)", "cases/axial-fig9.ini", ["solver.t_end_s=1"])]
    if have_coupled:
        jobs.append(("coupled Fig. 8 (24 states)", "cases/coupling-fig8.ini",
                     [f"solver.t_end_s={t_fig8:g}", "model.type=coupled"]))
    for name, case, sets in jobs:
        tag = re.sub(r"[^a-z0-9]+", "-", name.lower()).strip("-")
        rr = interleaved([lambda: R.bpsim_run(case, sets + ["solver.linear_solver=klu"], "size-k-" + tag),
                          lambda: R.bpsim_run(case, sets + ["solver.linear_solver=dense"], "size-d-" + tag)],
                         reps)
        k, dn = best(rr[0]), best(rr[1])
        out.append({"name": name, "states": k["solver"]["states"], "klu": k, "dense": dn,
                    "ratio": dn["wall_time_s"] / k["wall_time_s"]})
        log(f"   {name}: dense/KLU time {dn['wall_time_s'] / k['wall_time_s']:.2f}")
    return out


# -- 5. mode-count cost -------------------------------------------------------------------------

def sec_modecost(R, reps, t_fig8, quick):
    log("5: what the mode count costs")
    out = {"delayed": [], "axial": []}
    for n in ([5, 25, 100] if not quick else [5, 25]):
        sets = [f"solver.t_end_s={t_fig8:g}", f"cable.modes={n}"]
        r = best(interleaved([lambda s=sets, n=n: R.bpsim_run("cases/coupling-fig8.ini", s,
                                                               f"mc-delayed-{n}")], reps)[0])
        out["delayed"].append({"modes": n, "r": r, "omega_max": max(r["modes_omega_rad_s"]["cable"]),
                               "dQ": r["peaks"]["dQ_N"]["max_abs"],
                               "dTc": r["peaks"]["dTc_pivot_N"]["max_abs"]})
        log(f"   delayed Fig. 8, {n} cable modes: {r['solver']['steps']} steps, "
            f"{fmt_t(r['wall_time_s'])}")
    for n in ([2, 5, 10, 20] if not quick else [2, 20]):
        sets = ["solver.t_end_s=1", f"axial.modes={n}"]
        r = best(interleaved([lambda s=sets, n=n: R.bpsim_run("cases/axial-fig9.ini", s,
                                                               f"mc-axial-{n}")], reps)[0])
        out["axial"].append({"modes": n, "r": r, "omega_max": max(r["modes_omega_rad_s"]["axial"]),
                             "Tb": r["peaks"]["Tb_tip_N"]["max_abs"]})
        log(f"   axial Fig. 9, {n} modes: {r['solver']['steps']} steps, {fmt_t(r['wall_time_s'])}")
    return out


# -- 6. sweep -----------------------------------------------------------------------------------

def have_subcommand(bpsim, cmd):
    p = subprocess.run([bpsim, "help"], capture_output=True, text=True)
    return re.search(r"^\s+" + cmd + r"\s", p.stdout + p.stderr, re.M) is not None


def load_sweep(out):
    """The sweep-throughput results of scripts/bench_throughput.py (run first by bench.sh):
    one measurement, reported in its own section and used by the target table here."""
    try:
        with open(os.path.join(out, "sweep.json")) as f:
            return {r["label"]: r for r in json.load(f)["sweeps"]}
    except (OSError, ValueError, KeyError):
        return None


# -- report -------------------------------------------------------------------------------------

# one measure of the other processes' load for both bench scripts
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from bench_throughput import busy_cores as others_busy_cores, write_atomic, write_report  # noqa: E402


def machine_info(bpsim):
    info = {}
    try:
        with open("/proc/cpuinfo") as f:
            m = re.search(r"model name\s*:\s*(.*)", f.read())
            info["cpu"] = m.group(1).strip() if m else "?"
    except OSError:
        info["cpu"] = "?"
    info["cores"] = os.cpu_count()
    info["load"] = os.getloadavg()
    info["busy_start"] = others_busy_cores()
    for pkg in ("libsundials-dev", "python3-scipy"):
        p = subprocess.run(["dpkg-query", "-W", "-f=${Version}", pkg], capture_output=True,
                           text=True)
        info[pkg] = p.stdout.strip() or "?"
    p = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    info["commit"] = p.stdout.strip()
    p = subprocess.run(["git", "status", "--porcelain", "--", "src", "include", "Makefile"],
                       capture_output=True, text=True)
    info["dirty"] = bool(p.stdout.strip())
    return info


def report(args, info, s1, s2, s3, s4, s4b, s5, s6, have_coupled, have_sweep, t_fig8, s7=None):
    L = []
    w = L.append
    w("# bpsim benchmarks (`make bench`)\n")
    busy = max(info["busy_start"], info["busy_sweep"], info["busy_end"])
    if busy > 0.3:
        w(f"**Contended machine: other processes used {info['busy_start']:.1f}, "
          f"{info['busy_sweep']:.1f} and {info['busy_end']:.1f} of the {info['cores']} cores "
          f"(at the start, after the measurements, at the end).  Absolute times are inflated and "
          f"the -j 2 results cannot show the parallel speed-up; rerun on an idle machine.**\n")
    w(f"Commit {info['commit']}{' (src/include/Makefile modified in the work tree)' if info['dirty'] else ''}; "
      f"{info['cpu']}, {info['cores']} cores; load average {info['load'][0]:.2f} at the start, "
      f"{info.get('load_end', os.getloadavg())[0]:.2f} at the end (a shared machine: every time is the best of "
      f"{args.reps} interleaved repetitions, every ratio is measured in this run); SUNDIALS "
      f"{info['libsundials-dev']}, SciPy {info['python3-scipy']}; total "
      f"{info.get('total_s', time.perf_counter() - T_START):.0f} s.  Times are the in-process integration time "
      f"(bpsim: `wall_time_s` of summary.json, which covers the CVODE set-up, the integration "
      f"and the outputs, not the mode computation or file output; floors and SciPy: the same "
      f"span timed inside the program).\n")

    # targets
    w("## Targets\n")
    w("| target | measured | verdict |")
    w("|---|---|---|")
    for c in s3:
        f = c["fastest"]
        if f is None:
            w(f"| {c['name']}: bpsim >= 20x faster than the fastest SciPy method at bpsim's error | no SciPy method reached it | PASS (vacuous) |")
            continue
        r = f["wall_s"] / c["bpsim"]["wall_time_s"]
        w(f"| {c['name']}: bpsim (its default BDF) >= 20x faster than the fastest SciPy method at bpsim's error | "
          f"{fmt_x(r)} (fastest: {f['method']}, {fmt_t(f['wall_s'])} vs {fmt_t(c['bpsim']['wall_time_s'])}) | "
          f"{'PASS' if r >= 20 else 'MISS'} |")
        if c.get("exact"):
            r = f["wall_s"] / c["exact"]["wall_time_s"]
            w(f"| {c['name']} with `solver.method = exact` (error 0) vs the same SciPy run | "
              f"{fmt_x(r)} ({fmt_t(c['exact']['wall_time_s'])}) | {'PASS' if r >= 20 else 'MISS'} |")
    if not have_coupled:
        w("| coupled Fig. 8 vs SciPy | model.type = coupled not available in this build | MISSING |")
    for r in s2:
        w(f"| {r['name']}: within 1.5x of the minimal CVODE driver | {r['ratio']:.2f}x "
          f"({fmt_t(r['bpsim']['wall_time_s'])} vs {fmt_t(r['floor']['wall_time_s'])}) | "
          f"{'PASS' if r['ratio'] <= 1.5 else 'MISS'} |")
    kl = [r for r in s4["cable"] if r["states"] >= 50]
    ek = fit_exponent([r["states"] for r in kl], [r["klu_us"] for r in kl])
    w(f"| per-step cost with KLU linear in the states up to 2000 (cable model, 50-2000 states) | "
      f"exponent {ek:.2f} | {'PASS' if ek <= 1.15 else 'MISS'} |")
    rec = recommend_dense_max(s4)
    ok = consistent_dense_max(s4, args.dense_max)
    lo, up, fits = dense_max_band(s4)
    band = f"dense/KLU within 5 % between {lo} and {up} states, crossover fitted at " + \
        ", ".join(f"{f:.1f}" for f in fits) + " states (cable, linear)"
    w(f"| `linear_solver = auto` picks by a measured crossover | BP_AUTO_DENSE_MAX = {args.dense_max} "
      f"in src/ode/solver.h; {band} | {'PASS' if ok else 'MISS: set ' + str(rec)} |")
    if s6 and "exact" in s6:
        ex = s6["exact"]
        w(f"| exact sweep >= 1000 points/s with -j 2 ({ex['points']} points) | "
          f"{ex['j2_on']['pps']:.0f} points/s | {'PASS' if ex['j2_on']['pps'] >= 1000 else 'MISS'} |")
        for label in ("exact", "cvode"):
            if label in s6:
                r = s6[label]
                w(f"| {label} sweep: -j 2 >= 1.8x faster than -j 1 | {r['speedup_on']:.2f}x | "
                  f"{'PASS' if r['speedup_on'] >= 1.8 else 'MISS'} |")
    else:
        w("| sweep throughput -j 1 / -j 2 | no sweep.json from scripts/bench_throughput.py | MISSING |")
    for r in s2:
        if "Fig. 8" in r["name"] and "Dt = 0" not in r["name"]:
            w(f"| {r['name']}, full 20 s, well under a second | "
              f"{fmt_t(r['bpsim']['wall_time_s'])} ({r['bpsim']['solver']['steps']} steps) | "
              f"{'PASS' if r['bpsim']['wall_time_s'] < 0.5 else 'MISS' if r['bpsim']['wall_time_s'] >= 1 else 'PASS (< 1 s, not well under)'} |")
    w("")

    # 1
    b, e = s1["bdf"], s1["exact"]
    w("## 1. Linear paper case: CVODE against the exact closed form\n")
    w(f"`cases/paper.ini` (10 modes, 20 s, {s1['outputs']} output points, snapshots off), the "
      f"same output points.  Error = max |x - x_exact| / max |x_exact| over the output grid.\n")
    w("| method | time | process | steps | error wL | error yp | error wL' | error Q |")
    w("|---|---|---|---|---|---|---|---|")
    er = s1["errs"]
    w(f"| CVODE BDF ({b['solver']['linear_solver']}, rtol {b['solver']['rtol']:g}, atol {b['solver']['atol']:g}) | "
      f"{fmt_t(b['wall_time_s'])} | {fmt_t(b['_process_s'])} | {b['solver']['steps']} | {fmt_e(er['wL_m'])} | "
      f"{fmt_e(er['yp_m'])} | {fmt_e(er['dwL_dt_m_s'])} | {fmt_e(er['Q_N'])} |")
    w(f"| exact closed form | {fmt_t(e['wall_time_s'])} | {fmt_t(e['_process_s'])} | - | 0 | 0 | 0 | 0 |")
    w(f"\nCVODE / exact: **{fmt_x(s1['ratio'])}** in-process, {fmt_x(s1['proc_ratio'])} for the "
      f"whole process (start-up, modes and file output included).\n")

    # 2
    w("## 2. bpsim against the minimal CVODE driver (the floor)\n")
    w("`tests/bench/floor_*.c`: the equations hard-coded, libbpsim only for the modes, the same "
      "rtol/atol/method/linear solver, outputs and (delayed) breaking points; the full 20 s "
      "cases.  `agree` = max difference of wL between the two runs / max |wL|.\n")
    w("| case | bpsim | steps | floor | steps | bpsim/floor | whole-process CPU bpsim/floor | agree |")
    w("|---|---|---|---|---|---|---|---|")
    for r in s2:
        w(f"| {r['name']} | {fmt_t(r['bpsim']['wall_time_s'])} | {r['bpsim']['solver']['steps']} | "
          f"{fmt_t(r['floor']['wall_time_s'])} | {r['floor']['steps']} | **{r['ratio']:.2f}x** | "
          f"{r['cpu_ratio']:.2f}x | {fmt_e(r['agree'])} |")
    w(f"\nBest of {s2[0]['reps'] if s2 else 0} interleaved runs, bpsim and the floors pinned to "
      "one CPU (BENCH_FLOOR_CPU; the two cores of the shared machine ran at different speeds "
      "at times).  The CPU column (user + sys of "
      "the whole process, best run) is the cross-check that does not depend on other "
      "processes; it also counts bpsim's case parsing, mode computation and CSV/JSON output "
      "and the floor's mode computation.\n")

    # 3
    w("## 3. bpsim against SciPy solve_ivp at matched accuracy\n")
    w("Peers: `scripts/peer/linear_fig4.py`, `delayed_fig8.py`, `coupled_fig8.py`: the same "
      "equations and bpsim's own modal data (summary.json, `bpsim modes -o` CSVs).  The "
      "delayed peer implements the delay itself (Dt = 1 ms, not Dt = 0): the history is "
      "the SciPy solver's own dense output of every accepted step, the step is capped at Dt "
      "and the solver restarts on the breaking points k Dt (k <= 5), as bpsim does.  "
      "Implicit methods get the analytic Jacobian.  For each method the loosest rtol "
      "(atol/rtol as bpsim's) whose wL error is <= bpsim's wL error is searched (decades, "
      "then two bisections in log10 rtol), then timed.  bpsim runs its case settings "
      f"(BDF, rtol 1e-8).  The Fig. 8 comparisons cover 0-{t_fig8:g} s (BENCH_FIG8_T_END) to "
      "keep `make bench` within its budget; section 2 times the full 20 s.\n")
    for c in s3:
        labs = c["labels"]
        w(f"### {c['name']}\n")
        w(f"Reference: {c['ref_kind']}.  Peer check: DOP853 at rtol 1e-12 meets it to "
          + ", ".join(f"{l} {fmt_e(c['agree'][l])}" for l in labs) + ".\n")
        w("| solver | rtol | time | RHS evals | " + " | ".join(f"error {l}" for l in labs) + " | time / bpsim |")
        w("|---|---|---|---|" + "---|" * len(labs) + "---|")
        b = c["bpsim"]
        w(f"| **bpsim** BDF+{b['solver']['linear_solver']} | {b['solver']['rtol']:g} | {fmt_t(b['wall_time_s'])} | "
          f"{b['solver']['rhs_evals']} ({b['solver']['steps']} steps) | "
          + " | ".join(fmt_e(c["b_err"][l]) for l in labs) + " | 1 |")
        a = c["adams"]
        w(f"| bpsim Adams (same rtol) | {a['solver']['rtol']:g} | {fmt_t(a['wall_time_s'])} | "
          f"{a['solver']['rhs_evals']} ({a['solver']['steps']} steps) | "
          + " | ".join(fmt_e(c["a_err"][l]) for l in labs)
          + f" | {a['wall_time_s'] / b['wall_time_s']:.2f} |")
        if c.get("exact"):
            ex = c["exact"]
            w(f"| bpsim `solver.method = exact` | - | {fmt_t(ex['wall_time_s'])} | - | "
              + " | ".join("0 (reference)" for _ in labs)
              + f" | {ex['wall_time_s'] / b['wall_time_s']:.3f} |")
        w(bench_erk.scipy_rows(c, labs, fmt_t, fmt_e))
        for r in c["rows"]:
            if r["matched"]:
                w(f"| SciPy {r['method']} | {r['rtol']:.2e} | {fmt_t(r['wall_s'])} | {r['nfev']} | "
                  + " | ".join(fmt_e(r["errs"][l]) for l in labs) + f" | **{fmt_x(r['ratio'])}** |")
            else:
                w(f"| SciPy {r['method']} | - | not reached (best wL error {fmt_e(r['err'])} at "
                  f"rtol {r['rtol']:.1e}) | - | " + " | ".join("-" for _ in labs) + " | - |")
        w("")
    if not have_coupled:
        w("The coupled model (`model.type = coupled`) is not available in this build: its "
          "comparison is MISSING.\n")

    # 4
    w("## 4. KLU against dense as the states grow\n")
    w("Cable model (`cases/cable-fig7.ini --set cable.modes=N`), window t_end = 10/N s "
      "(0.01-5 s: about 4000 steps at every size); cost per step = time / steps.\n")
    w("| cable modes | states | window | steps | KLU us/step | dense us/step | dense/KLU |")
    w("|---|---|---|---|---|---|---|")
    for r in s4["cable"]:
        dn = r.get("dense_us")
        ds = "-" if dn is None else f"{dn:.2f}"
        dr = "-" if dn is None else f"{dn / r['klu_us']:.2f}"
        w(f"| {r['modes']} | {r['states']} | {r['t_end']:g} s | {r['klu']['solver']['steps']} | "
          f"{r['klu_us']:.2f} | {ds} | {dr} |")
    dl = [r for r in s4["cable"] if "dense_us" in r and r["states"] >= 50]
    ed = fit_exponent([r["states"] for r in dl], [r["dense_us"] for r in dl])
    w(f"\nFitted exponents of the cost per step against the states (log-log least squares, "
      f">= 50 states): **KLU {ek:.2f}** (50-2000 states), dense {ed:.2f} "
      f"(50-{max(r['states'] for r in dl) if dl else 0} states).\n")
    w("Linear model (`cases/paper.ini --set model.flex_modes=N`, 20 s):\n")
    w("| flex modes | states | steps | KLU us/step | dense us/step | dense/KLU |")
    w("|---|---|---|---|---|---|")
    for r in s4["linear"]:
        w(f"| {r['modes']} | {r['states']} | {r['klu']['solver']['steps']} | {r['klu_us']:.2f} | "
          f"{r['dense_us']:.2f} | {r['dense_us'] / r['klu_us']:.2f} |")
    w("\nThe shipped cases at their own size:\n")
    w("| case | states | KLU | dense | dense/KLU |")
    w("|---|---|---|---|---|")
    for r in s4b:
        w(f"| {r['name']} | {r['states']} | {fmt_t(r['klu']['wall_time_s'])} | "
          f"{fmt_t(r['dense']['wall_time_s'])} | {r['ratio']:.2f} |")
    parts = []
    for key in ("cable", "linear"):
        l, u, f = dense_band(s4[key])
        parts.append(f"{key} model: dense faster by > 5 % up to {l} states, KLU faster by > 5 % "
                     f"from {u} states on, fitted crossover {f:.1f} states")
    w(f"\nCrossover ({'; '.join(parts)}): below about 10 states the two differ by less than "
      f"the noise.  `BP_AUTO_DENSE_MAX` should lie in [{lo}, {up}); recommended **{rec}** "
      f"(now {args.dense_max}: {'consistent with the measurement' if ok else 'outside the band'}).\n")

    # 5
    w("## 5. What the mode count costs\n")
    w("Undamped, excited high modes are resolved by CVODE: the steps grow with the highest "
      "frequency kept.  Cable model (the runs of section 4):\n")
    w("| cable modes | highest w (rad/s) | steps per simulated s | steps per period of the highest mode | time per simulated s (KLU) |")
    w("|---|---|---|---|---|")
    for r in s4["cable"]:
        st = r["klu"]["solver"]["steps"] / r["t_end"]
        w(f"| {r['modes']} | {r['omega_max']:.0f} | {st:.0f} | "
          f"{st * 2 * math.pi / r['omega_max']:.1f} | {fmt_t(r['klu']['wall_time_s'] / r['t_end'])} |")
    w(f"\nDelayed Fig. 8 (0-{t_fig8:g} s):\n")
    w("| cable modes | highest w (rad/s) | steps | time | max abs dQ (N) | max abs dTc (N) |")
    w("|---|---|---|---|---|---|")
    for r in s5["delayed"]:
        w(f"| {r['modes']} | {r['omega_max']:.0f} | {r['r']['solver']['steps']} | "
          f"{fmt_t(r['r']['wall_time_s'])} | {r['dQ']:.4g} | {r['dTc']:.4g} |")
    w("\nAxial Fig. 9 (`cases/axial-fig9.ini`, 0-1 s):\n")
    w("| axial modes | highest w (rad/s) | steps | time | max abs T_b(lb) (N) |")
    w("|---|---|---|---|---|")
    for r in s5["axial"]:
        w(f"| {r['modes']} | {r['omega_max']:.0f} | {r['r']['solver']['steps']} | "
          f"{fmt_t(r['r']['wall_time_s'])} | {r['Tb']:.4g} |")
    w("")

    # 6
    w(bench_erk.report(s3, s2, s7, fmt_t, fmt_e, fmt_x))
    w("## 6. Sweep throughput\n")
    w("Measured by scripts/bench_throughput.py (section \"Sweep throughput (worker reuse on / "
      "off)\" below): points/s of a 1000-point linear kappa_o sweep, exact and CVODE, -j 1 "
      "and -j 2, the parallel efficiency and what the worker's mode cache and solver "
      "recycling save.\n")
    return "\n".join(L)


def dense_band(rows):
    """(lower, upper, fitted) for one model: lower = the largest size where dense is faster
    by more than 5 % (0 if none), upper = the size from which KLU is faster by more than 5 %
    at every larger measured size (inf if none), fitted = the state count where a log-log
    fit of dense/KLU against the states (sizes <= 50 states) crosses 1."""
    rows = [r for r in rows if "dense_us" in r]
    lower = max([r["states"] for r in rows if r["dense_us"] < 0.95 * r["klu_us"]], default=0)
    upper = math.inf
    for r in reversed(rows):
        if r["dense_us"] > 1.05 * r["klu_us"]:
            upper = r["states"]
        else:
            break
    small = [r for r in rows if r["states"] <= 50]
    fitted = math.nan
    if len(small) >= 3:
        b, a = np.polyfit(np.log([r["states"] for r in small]),
                          np.log([r["dense_us"] / r["klu_us"] for r in small]), 1)
        if b > 0:
            fitted = math.exp(-a / b)
    return lower, upper, fitted


def dense_max_band(s4):
    lo, up, fits = 0, math.inf, []
    for key in ("cable", "linear"):
        l, u, f = dense_band(s4[key])
        lo, up = max(lo, l), min(up, u)
        if math.isfinite(f):
            fits.append(f)
    return lo, up, fits


def recommend_dense_max(s4):
    """An even state count inside the measured band, nearest the fitted crossovers."""
    lo, up, fits = dense_max_band(s4)
    x = math.exp(sum(math.log(f) for f in fits) / len(fits)) if fits else lo
    rec = 2 * int(round(x / 2))
    hi = up - 2 if math.isfinite(up) else rec
    return int(max(lo, min(rec, hi)))


def consistent_dense_max(s4, cur):
    """True when the constant lies in the measured band: dense at every size where it is
    measurably (> 5 %) faster, KLU from where KLU is measurably faster for good."""
    lo, up, _ = dense_max_band(s4)
    return lo <= cur < up


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bpsim", default="build/bpsim")
    ap.add_argument("--floors", default="build/bench")
    ap.add_argument("--out", default="out/bench")
    ap.add_argument("--reps", type=int, default=int(os.environ.get("BENCH_REPS", "3")))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--dense-max", type=int, default=None)
    ap.add_argument("--report-only", action="store_true",
                    help="re-render OUT/bench.md from OUT/bench.json without measuring")
    args = ap.parse_args()
    args.reps = max(3, args.reps) if not args.quick else max(1, args.reps)
    if args.dense_max is None:
        with open("src/ode/solver.h") as f:
            m = re.search(r"#define\s+BP_AUTO_DENSE_MAX\s+(\d+)", f.read())
            args.dense_max = int(m.group(1)) if m else -1
    t_fig8 = float(os.environ.get("BENCH_FIG8_T_END", "5"))
    run_max = float(os.environ.get("BENCH_SCIPY_RUN_MAX_S", "40"))
    os.makedirs(args.out, exist_ok=True)
    if args.report_only:
        with open(os.path.join(args.out, "bench.json")) as f:
            j = json.load(f)
        md = report(args, j["info"], *[j[k] for k in ("s1", "s2", "s3", "s4", "s4b", "s5", "s6")],
                    j["have_coupled"], j["have_sweep"], j["t_fig8"], j.get("s7"))
        write_report(os.path.join(args.out, "bench.md"), md)
        return
    R = Runner(args.bpsim, args.floors, args.out)
    info = machine_info(args.bpsim)
    log(f"bpsim {args.bpsim}, commit {info['commit']}, {info['cores']} cores, load "
        f"{info['load'][0]:.2f}, best of {args.reps}")
    have_coupled = True
    p = subprocess.run([args.bpsim, "run", "cases/coupling-fig8.ini", "--set", "model.type=coupled",
                        "--set", "solver.t_end_s=0.01", "-o", os.path.join(R.runs, "probe-coupled")],
                       capture_output=True, text=True)
    if p.returncode != 0:
        have_coupled = False
        log("   coupled model not available: " + p.stderr.strip().splitlines()[-1])
    have_sweep = have_subcommand(args.bpsim, "sweep")
    if not have_sweep:
        log("   bpsim sweep not available")
    s1 = sec_exact(R, args.reps)
    s2 = sec_floor(R, args.reps, have_coupled)
    s3 = sec_scipy(R, args.reps, t_fig8, have_coupled, run_max)
    s3[0]["exact"] = s1["exact"]
    s4 = sec_scaling(R, args.reps, args.quick)
    s4b = sec_real_sizes(R, args.reps, have_coupled, t_fig8)
    s5 = sec_modecost(R, args.reps, t_fig8, args.quick)
    s7 = bench_erk.sec_auto(R, args.reps, best, interleaved, log, fmt_t)
    info["busy_sweep"] = others_busy_cores()
    s6 = load_sweep(args.out) if have_sweep else None
    info["busy_end"] = others_busy_cores()
    info["total_s"] = time.perf_counter() - T_START
    info["load_end"] = os.getloadavg()
    write_atomic(os.path.join(args.out, "bench.json"),
                 json.dumps({"info": info, "s1": s1, "s2": s2, "s3": s3, "s4": s4, "s4b": s4b,
                             "s5": s5, "s6": s6, "s7": s7, "have_coupled": have_coupled,
                             "have_sweep": have_sweep, "t_fig8": t_fig8},
                            default=lambda o: float(o) if isinstance(o, np.floating) else str(o)))
    md = report(args, info, s1, s2, s3, s4, s4b, s5, s6, have_coupled, have_sweep, t_fig8, s7)
    write_report(os.path.join(args.out, "bench.md"), md)


if __name__ == "__main__":
    main()
