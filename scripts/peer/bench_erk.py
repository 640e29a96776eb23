"""bench_erk.py - the `solver.method = erk` and `auto` measurements of `make bench`
(called by bench.py; docs/solvers.md, docs/bench.md):

  * ERK in every SciPy comparison: the loosest rtol at which bpsim's order-8 pair meets the
    same wL error as bpsim's default BDF run (the target the SciPy methods are matched
    to), timed like them; ERK at the case's own rtol; the method `auto` ran;
  * the floor ratios of ERK against its minimal ERKStep drivers (tests/bench/floor_*.c
    --method erk) are measured by bench.py's section 2 and reported here with the targets;
  * the erk/bdf crossover: both methods timed on the linear model against the highest
    frequency kept (model.flex_modes), the tolerance and the damping, with the method auto
    picks for each, and whether that was the faster one."""
import math

import common


def _erk_solve(R, c, rtol, atol, order=8):
    s = R.bpsim_run(c["case"], c["sets"] + ["solver.method=erk", f"solver.rtol={rtol:.6g}",
                                             f"solver.atol={atol:.6g}",
                                             f"solver.erk_order={order}"],
                    "peer-" + c["tag"] + f"-erk{order}")
    h = common.load_history(s["_dir"] + "/history.csv")
    return {"wall_s": s["wall_time_s"], "nfev": s["solver"]["rhs_evals"], "wL": h["wL_m"],
            "steps": s["solver"]["steps"], "hist": h}


def matched(R, c, ref, target, atol_ratio, reps, run_max_s, match_tolerance, best, hist,
            interleaved):
    """ERK matched to the target wL error; ERK at the case's rtol; the auto run."""
    out = {}
    # the order-8 pair, and the order-4 one (cheaper where order 8 is held by something
    # other than the tolerance: docs/bench.md, the delayed case)
    for order, key in ((8, "matched"), (4, "matched4")):
        m, _ = match_tolerance(lambda rt, at, q=order: _erk_solve(R, c, rt, at, q),
                               lambda r: common.rel_err(r["wL"], ref["wL_m"]), target,
                               atol_ratio, reps, run_max_s)
        if m is not None:
            r = m.pop("res")
            out[key] = {"rtol": m["rtol"], "wall_s": m["wall_s"], "err": m["err"],
                        "nfev": m["nfev"], "steps": r["steps"], "order": order,
                        "errs": {lab: common.rel_err(r["hist"][col], ref[col])
                                 for col, lab in c["cols"]}}
    same = best(interleaved([lambda: R.bpsim_run(c["case"], c["sets"] + ["solver.method=erk"],
                                                 "peer-" + c["tag"] + "-erk-same")], reps)[0])
    hs = hist(same)
    out["same"] = {"wall_s": same["wall_time_s"], "rtol": same["solver"]["rtol"],
                   "steps": same["solver"]["steps"], "nfev": same["solver"]["rhs_evals"],
                   "errs": {lab: common.rel_err(hs[col], ref[col]) for col, lab in c["cols"]}}
    au = R.bpsim_run(c["case"], c["sets"] + ["solver.method=auto"], "peer-" + c["tag"] + "-auto")
    out["auto_method"] = au["solver"].get("method_used", "?")
    out["auto_wall_s"] = au["wall_time_s"]
    return out


def scipy_rows(c, labs, fmt_t, fmt_e):
    """The ERK rows of one SciPy comparison table (bench.py section 3)."""
    e = c.get("erk")
    if not e:
        return ""
    b = c["bpsim"]
    rows = []
    s = e["same"]
    rows.append(f"| bpsim ERK order 8 (same rtol) | {s['rtol']:g} | {fmt_t(s['wall_s'])} | "
                f"{s['nfev']} ({s['steps']} steps) | "
                + " | ".join(fmt_e(s["errs"][l]) for l in labs)
                + f" | {s['wall_s'] / b['wall_time_s']:.2f} |")
    for key in ("matched", "matched4"):
        m = e.get(key)
        if m:
            rows.append(f"| **bpsim ERK order {m['order']}, matched** | {m['rtol']:.2e} | "
                        f"{fmt_t(m['wall_s'])} | {m['nfev']} ({m['steps']} steps) | "
                        + " | ".join(fmt_e(m["errs"][l]) for l in labs)
                        + f" | {m['wall_s'] / b['wall_time_s']:.2f} |")
    rows.append(f"| bpsim `auto` (ran {e['auto_method']}) | {b['solver']['rtol']:g} | "
                f"{fmt_t(e['auto_wall_s'])} | - | " + " | ".join("-" for _ in labs)
                + f" | {e['auto_wall_s'] / b['wall_time_s']:.2f} |")
    return "\n".join(rows)


# -- the crossover -----------------------------------------------------------------------

CROSS = [  # (label, sets)
    ("3 modes, rtol 1e-8", ["model.flex_modes=3"]),
    ("10 modes, rtol 1e-6", ["solver.rtol=1e-6"]),
    ("10 modes, rtol 1e-8 (paper.ini)", []),
    ("10 modes, rtol 1e-10", ["solver.rtol=1e-10", "solver.atol=1e-14"]),
    ("10 modes, rtol 1e-8, outputs every 1 s", ["output.dt_s=1"]),
    ("20 modes, rtol 1e-8", ["model.flex_modes=20"]),
    ("40 modes, rtol 1e-8, 5 s", ["model.flex_modes=40", "solver.t_end_s=5"]),
    ("40 modes, damping 0.05, 5 s", ["model.flex_modes=40", "beam.damping_ratio=0.05",
                                     "solver.t_end_s=5"]),
    ("10 modes, damping 0.05", ["beam.damping_ratio=0.05"]),
]


def sec_auto(R, reps, best, interleaved, log, fmt_t):
    log("7: erk vs bdf: the auto crossover (linear model)")
    out = []
    for label, sets in CROSS:
        base = ["output.snapshots_s="] + sets
        tag = "".join(ch if ch.isalnum() else "-" for ch in label.lower())
        rr = interleaved([lambda b=base, t=tag: R.bpsim_run("cases/paper.ini", b, "x-bdf-" + t),
                          lambda b=base, t=tag: R.bpsim_run("cases/paper.ini",
                                                            b + ["solver.method=erk"],
                                                            "x-erk-" + t)], reps)
        bd, er = best(rr[0]), best(rr[1])
        au = R.bpsim_run("cases/paper.ini", base + ["solver.method=auto"], "x-auto-" + tag)
        om = max(bd["modes_omega_rad_s"]["flex"])
        row = {"label": label, "omega_max": om, "t_end": bd["case"]["solver"]["t_end_s"],
               "bdf_s": bd["wall_time_s"], "bdf_steps": bd["solver"]["steps"],
               "erk_s": er["wall_time_s"], "erk_steps": er["solver"]["steps"],
               "auto": au["solver"].get("method_used", "?")
                       + str(au["solver"].get("erk_order_used", ""))}
        row["faster"] = "erk" if row["erk_s"] < row["bdf_s"] else "bdf"
        row["close"] = abs(row["erk_s"] / row["bdf_s"] - 1.0) < 0.15
        out.append(row)
        log(f"   {label}: bdf {fmt_t(row['bdf_s'])} ({row['bdf_steps']} steps), erk "
            f"{fmt_t(row['erk_s'])} ({row['erk_steps']}), auto -> {row['auto']}")
    return out


def report(s3, s2, s7, fmt_t, fmt_e, fmt_x):
    L = []
    w = L.append
    w("## 7. `solver.method = erk` and `auto`\n")
    w("The order-8 explicit pair (ARKODE ERKStep, Fehlberg 13-7-8; docs/solvers.md) at the "
      "error of bpsim's default BDF run (section 3's target), against the fastest SciPy "
      "method at that error; its floor ratio (section 2); the method `auto` ran.\n")
    w("| target | measured | verdict |")
    w("|---|---|---|")
    for c in s3:
        e, f = c.get("erk"), c["fastest"]
        if e:    # the verdict on the faster matched pair (8 or 4)
            ms = [e[k] for k in ("matched", "matched4") if e.get(k)]
            e = dict(e, matched=min(ms, key=lambda x: x["wall_s"])) if ms else e
        if not e or not e.get("matched"):
            w(f"| {c['name']}: erk >= 20x faster than the fastest SciPy method at the matched error | "
              f"erk did not reach the error | MISS |")
            continue
        m = e["matched"]
        if f is None:
            w(f"| {c['name']}: erk >= 20x the fastest SciPy method | no SciPy method reached the error | PASS (vacuous) |")
            continue
        r = f["wall_s"] / m["wall_s"]
        w(f"| {c['name']}: erk >= 20x faster than the fastest SciPy method at the matched error | "
          f"{fmt_x(r)} (SciPy {f['method']} {fmt_t(f['wall_s'])} vs erk order {m['order']} {fmt_t(m['wall_s'])} at rtol "
          f"{m['rtol']:.1e}, wL error {fmt_e(m['err'])}) | {'PASS' if r >= 20 else 'MISS'} |")
    for r in s2:
        if "ERK" not in r["name"]:
            continue
        w(f"| {r['name']}: within 1.5x of its minimal ERKStep driver | {r['ratio']:.2f}x "
          f"({fmt_t(r['bpsim']['wall_time_s'])} vs {fmt_t(r['floor']['wall_time_s'])}; "
          f"{r['bpsim']['solver']['steps']} vs {r['floor']['steps']} steps) | "
          f"{'PASS' if r['ratio'] <= 1.5 else 'MISS'} |")
        if "delayed" in r["name"]:
            t = r["bpsim"]["wall_time_s"]
            w(f"| delayed Fig. 8 over 20 s on erk well under 0.1 s | {fmt_t(t)} | "
              f"{'PASS' if t < 0.05 else 'PASS (< 0.1 s, not well under)' if t < 0.1 else 'MISS'} |")
    w("")
    if s7:
        w("### The erk/bdf crossover and the auto choice (linear model, `cases/paper.ini`)\n")
        w("Both methods timed (best of the interleaved repetitions) at the case's settings "
          "with the changes listed; `auto` is the method the rule of "
          "`bp_method_estimate_run` (src/ode/methodpick.c) picked for the same case.  `agrees`: "
          "auto picked the faster one, or the two are within 15 %.\n")
        w("| case | highest w (rad/s) | w T (rad) | bdf | steps | erk | steps | erk/bdf | auto | agrees |")
        w("|---|---|---|---|---|---|---|---|---|---|")
        n_ok = 0
        for r in s7:
            ok = r["auto"].rstrip("48") == r["faster"] or r["close"]
            n_ok += ok
            w(f"| {r['label']} | {r['omega_max']:.0f} | {r['omega_max'] * r['t_end']:.3g} | "
              f"{fmt_t(r['bdf_s'])} | {r['bdf_steps']} | {fmt_t(r['erk_s'])} | {r['erk_steps']} | "
              f"{r['erk_s'] / r['bdf_s']:.2f} | {r['auto']} | {'yes' if ok else 'NO'} |")
        w(f"\nauto agrees with the measurement in {n_ok} of {len(s7)} cases.\n")
    return "\n".join(L)
