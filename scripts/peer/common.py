"""common.py - shared helpers of the SciPy peers (scripts/peer/): the modal data exported by
bpsim (summary.json, shapes.csv of `bpsim modes -o`, cable_modes.csv of `bpsim modes --cable
-o`), the base motion of paper Eq. (20), histories and the error metric of the bench.

Nothing here integrates: each peer (linear_fig4.py, delayed_fig8.py) builds its own RHS from
these arrays, so bpsim and the peer solve identical equations with identical data."""
import csv
import json
import math
import os
import sys

import numpy as np


def load_json(path):
    with open(path) as f:
        return json.load(f)


def load_csv(path):
    """CSV with a header row -> (names, 2-D float array)."""
    with open(path) as f:
        rd = csv.reader(f)
        names = next(rd)
        rows = [[float(v) for v in r] for r in rd if r]
    return names, np.array(rows)


def load_history(path):
    names, a = load_csv(path)
    return {n: a[:, i] for i, n in enumerate(names)}


class Flex:
    """Beam-pendulum flexural modes: omega (17 digits from summary.json), N~ = Nbj/Njj, the
    tip value psi_j(lb) and the pendulum-mass amplitude Y_j (shapes.csv rows x = lb and the
    last row x = lb + lc)."""

    def __init__(self, summary, shapes_csv, paper_nb=False):
        fm = summary["flex_modes"]
        self.n = len(fm)
        self.omega = np.array([m["omega_rad_s"] for m in fm])
        njj = np.array([m["Njj_kg"] for m in fm])
        nbj = np.array([m["Nbj_kg"] for m in fm])
        self.Njj = njj
        self.Nt = nbj / njj
        _, sh = load_csv(shapes_csv)
        lb = summary["case"]["beam"]["length_m"]
        itip = int(np.argmin(np.abs(sh[:-1, 0] - lb)))
        self.psi_tip = sh[itip, 1:1 + self.n].copy()
        self.Y = sh[-1, 1:1 + self.n].copy()


class Cable:
    """Cable + tip-mass modes: omega (17 digits from the run's summary.json), N~_c =
    Nbj/Njj and psi_c'(0) = k from cable_modes.csv."""

    def __init__(self, summary, cable_csv, lc):
        _, a = load_csv(cable_csv)
        om = summary.get("modes_omega_rad_s", {}).get("cable")
        self.n = a.shape[0]
        self.omega = np.array(om[: self.n]) if om else a[:, 1]
        self.Nt = a[:, 4] / a[:, 3]
        self.k = a[:, 2] / lc


class Base:
    """f(t) = a e^(-zeta_b t) sin(omega_b t) for t < t_s (paper Eq. 20), f' and f''."""

    def __init__(self, case):
        b = case["base"]
        self.a = b["amplitude_m"]
        self.w = 2.0 * math.pi * b["frequency_hz"]
        self.z = b["decay_1_s"]
        ts = b.get("duration_s", math.inf)
        self.ts = math.inf if ts in (None, "inf") else float(ts)

    def eval(self, t):
        if t < 0.0 or t >= self.ts:
            return 0.0, 0.0, 0.0
        e = self.a * math.exp(-self.z * t)
        s, c = math.sin(self.w * t), math.cos(self.w * t)
        w, z = self.w, self.z
        return e * s, e * (w * c - z * s), e * ((z * z - w * w) * s - 2.0 * z * w * c)

    def eval_vec(self, t):
        t = np.asarray(t, dtype=float)
        e = self.a * np.exp(-self.z * t)
        s, c = np.sin(self.w * t), np.cos(self.w * t)
        on = (t >= 0.0) & (t < self.ts)
        return np.where(on, e * s, 0.0), np.where(on, e * (self.w * c - self.z * s), 0.0)


def case_of(summary):
    return summary["case"]


def output_grid(case):
    dt = case["output"]["dt_s"]
    tend = case["solver"]["t_end_s"]
    n = int(math.floor(tend / dt + 1e-9)) + 1
    t = np.arange(n) * dt
    if abs(t[-1] - tend) > 1e-9 * tend:
        t = np.append(t, tend)
    return t


def rel_err(x, ref):
    """max |x - ref| / max |ref| over the output grid (the bench's error metric)."""
    x, ref = np.asarray(x), np.asarray(ref)
    m = min(len(x), len(ref))
    return float(np.max(np.abs(x[:m] - ref[:m])) / np.max(np.abs(ref[:m])))


def peer_main(make_model, ref_name, errors, extra=()):
    """The command line every peer shares: DIR METHOD RTOL [ATOL] (atol default rtol*1e-4).
    make_model(summary, DIR) builds the peer; its solve(method, rtol, atol) result is
    compared with DIR/ref_name/history.csv: errors maps a result key to a history column
    (printed as err_KEY); extra lists result keys printed as they are.  One JSON line."""
    d, method, rtol = sys.argv[1], sys.argv[2], float(sys.argv[3])
    m = make_model(load_json(os.path.join(d, "run", "summary.json")), d)
    atol = float(sys.argv[4]) if len(sys.argv) > 4 else rtol * 1e-4
    r = m.solve(method, rtol, atol)
    ref = load_history(os.path.join(d, ref_name, "history.csv"))
    out = {"method": method, "rtol": rtol, "atol": atol, "wall_s": r["wall_s"],
           "nfev": r["nfev"]}
    out.update({k: r[k] for k in extra})
    out.update({"err_" + k: rel_err(r[k], ref[col]) for k, col in errors.items()})
    print(json.dumps(out))


def here(*p):
    return os.path.join(os.path.dirname(os.path.abspath(__file__)), *p)
