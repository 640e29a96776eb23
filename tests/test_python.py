"""test_python.py - the Python module bpsim (python/bpsim) against the command line.

    BPSIM=build/bpsim BPSIM_LIB=build/libbpsim.so.0 PYTHONPATH=python python3 tests/test_python.py

  - every shipped case: bpsim.run's history and snapshots, printed with the CSV's %.10g,
    equal the CLI's history.csv / snapshots.csv field for field (the modes-* cases:
    bpsim.modes against `bpsim modes`' modes.csv and shapes.csv, and the cable and axial
    eigensets against --cable / --axial); the summary's peaks equal Result.peaks;
  - bpsim.sweep on the fork pool equals `bpsim sweep`'s sweep.csv, value for value (all but
    the wall time);
  - a bad key in a case file raises bpsim.Error whose message is the CLI's stderr line
    (file:line: key = value: ...), a bad override the same; a solver failure raises with
    status ERR_SOLVER;
  - units, the version, three runs on three threads equal to serial runs; the worked
    example of docs/python.md runs and plots.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile
import threading

import numpy as np

import bpsim

BPSIM = os.environ.get("BPSIM", "build/bpsim")
failed = 0


def check(what, ok, detail=""):
    global failed
    print("  %s %s%s" % ("ok  " if ok else "FAIL", what, (" (%s)" % detail) if detail else ""))
    if not ok:
        failed += 1


def cli(*args):
    return subprocess.run([BPSIM] + list(args), capture_output=True, text=True)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def same_as_csv(table, path):
    """Every value of table printed as the CSV prints it (%.10g) equals the CSV's text."""
    names, rows = read_csv(path)
    if names != table.names or len(rows) != table.nrows:
        return False, "header or row count differ: %s / %d vs %d" % (names, len(rows),
                                                                      table.nrows)
    for j, n in enumerate(names):
        col = table[n]
        for i, r in enumerate(rows):
            if "%.10g" % col[i] != r[j]:
                return False, "%s row %d: %.10g vs %s" % (n, i, col[i], r[j])
    return True, "%d rows x %d columns" % (len(rows), len(names))


def test_cases(tmp):
    for f in sorted(os.listdir("cases")):
        if not f.endswith(".ini"):
            continue
        path, name = os.path.join("cases", f), f[:-4]
        out = os.path.join(tmp, name)
        if name.startswith("modes-"):
            p = cli("modes", path, "-o", out)
            check("bpsim modes %s" % path, p.returncode == 0, p.stderr.strip())
            ok, why = same_as_csv(bpsim.modes(path), os.path.join(out, "modes.csv"))
            check("%s: bpsim.modes = modes.csv" % name, ok, why)
            ok, why = same_as_csv(bpsim.modes(path, "shapes"), os.path.join(out, "shapes.csv"))
            check("%s: bpsim.modes(shapes) = shapes.csv" % name, ok, why)
            continue
        p = cli("run", path, "-o", out)
        check("bpsim run %s" % path, p.returncode == 0, p.stderr.strip())
        r = bpsim.run(path)
        ok, why = same_as_csv(r, os.path.join(out, "history.csv"))
        check("%s (%s model): bpsim.run = history.csv" % (name, r.model), ok, why)
        if r.snapshots.names:
            ok, why = same_as_csv(r.snapshots, os.path.join(out, "snapshots.csv"))
            check("%s: snapshots = snapshots.csv" % name, ok, why)
        with open(os.path.join(out, "summary.json")) as fp:
            peaks = json.load(fp)["peaks"]
        # cJSON prints 15 significant digits, or 17 when 15 do not give the number back
        same = lambda j, v: j == v or j == float("%.15g" % v)
        check("%s: peaks = summary.json's" % name,
              all(same(peaks[n]["max_abs"], r.peaks[n][0]) and
                  same(peaks[n]["t_s"], r.peaks[n][1]) for n in peaks) and
              set(peaks) == set(r.peaks))
    for kind, flag in (("cable", "--cable"), ("axial", "--axial")):
        out = os.path.join(tmp, "modes-" + kind)
        p = cli("modes", "cases/axial-fig9.ini", flag, "-o", out)
        ok, why = same_as_csv(bpsim.modes("cases/axial-fig9.ini", kind),
                              os.path.join(out, kind + "_modes.csv"))
        check("axial-fig9: bpsim.modes(%s) = bpsim modes %s" % (kind, flag),
              p.returncode == 0 and ok, why)


def test_sweep(tmp):
    vary = ["beam.kappa_o=log:0.3:6:5", "beam.mu_r=50,5"]
    out = os.path.join(tmp, "sweep-cli")
    p = cli("sweep", "cases/stiffness-sweep.ini", "--vary", vary[0], "--vary", vary[1],
            "--set", "solver.t_end_s=8", "-j", "2", "--no-progress", "-o", out)
    check("bpsim sweep", p.returncode == 0, p.stderr.strip())
    s = bpsim.sweep("cases/stiffness-sweep.ini",
                    vary={"beam.kappa_o": "log:0.3:6:5", "beam.mu_r": [50, 5]},
                    set={"solver.t_end_s": 8}, jobs=2)
    names, rows = read_csv(os.path.join(out, "sweep.csv"))
    same = names == s.names and len(rows) == s.nrows == 10
    for j, n in enumerate(names):
        if n == "wall_time_s" or not same:
            continue
        for i, row in enumerate(rows):
            v = s[n][i]     # the same text gives the same number
            if (v != row[j]) if isinstance(v, str) else not (
                    v == float(row[j]) or (np.isnan(v) and row[j] == "nan")):
                same = False
                print("    %s row %d: %r vs %s" % (n, i, v, row[j]))
                break
    check("bpsim.sweep = bpsim sweep's sweep.csv (10 points, all but wall_time_s)", same)
    check("sweep units", s.units["wL_peak_m"] == "m" and s.units["status"] == "")


def test_errors(tmp):
    bad = os.path.join(tmp, "bad.ini")
    with open("cases/paper.ini") as f:
        lines = f.read().splitlines()
    lines.insert(3, "bogus_key = 7")
    with open(bad, "w") as f:
        f.write("\n".join(lines) + "\n")
    p = cli("run", bad, "-o", os.path.join(tmp, "bad"))
    msg = p.stderr.splitlines()[0] if p.stderr else ""
    try:
        bpsim.run(bad)
        check("a bad key raises bpsim.Error", False)
    except bpsim.Error as e:
        check("a bad key raises bpsim.Error with the CLI's message",
              p.returncode == 2 and msg == "bpsim run: " + str(e) and ":4: " in str(e) and
              e.status == "ERR_INPUT" and e.code == 2, str(e))
    p = cli("run", "cases/paper.ini", "--set", "beam.EI_Nm2=-3")
    try:
        bpsim.run("cases/paper.ini", set={"beam.EI_Nm2": -3})
        check("a bad override raises", False)
    except bpsim.Error as e:
        check("a bad override raises with the CLI's message",
              p.stderr.splitlines()[0] == "bpsim run: " + str(e), str(e))
    try:
        bpsim.run("cases/paper.ini", set={"solver.max_steps": 5})
        check("a solver failure raises", False)
    except bpsim.Error as e:
        check("a solver failure raises ERR_SOLVER (exit 3)", e.status == "ERR_SOLVER" and
              e.code == 3 and str(e).startswith("cases/paper.ini: "), str(e))


def test_warnings(tmp):
    """A run's caveats: the CLI's warning lines are Result.warnings."""
    p = cli("run", "cases/paper.ini", "--set", "solver.t_end_s=1", "-o", os.path.join(tmp, "w"))
    lines = [l for l in p.stderr.splitlines() if ": warning: " in l]
    r = bpsim.run("cases/paper.ini", set={"solver.t_end_s": 1})
    check("warnings = the CLI's (%d)" % len(lines), len(lines) > 0 and lines == [
        "bpsim run: cases/paper.ini: warning: " + w for w in r.warnings], str(r.warnings))


def test_misc():
    r = bpsim.run("cases/cable-fig7.ini", set={"solver.t_end_s": 0.2})
    check("units", r.units["t_s"] == "s" and r.units["uc_tip_acc_m_s2"] == "m/s^2" and
          r.units["Fc_N"] == "N", str(r.units))
    check("version", bpsim.__version__ == bpsim.version() and
          bpsim.version_info().startswith("bpsim " + bpsim.version() + "; SUNDIALS "))
    c = bpsim.Case("cases/paper.ini").set({"solver.t_end_s": 3, "output.snapshots_s": [0.5, 1]})
    jobs = [(c, {"beam.kappa_o": 1.2}), (c, {"beam.kappa_o": 2.5}),
            ("cases/coupled-fig8.ini", {"solver.t_end_s": 1, "output.snapshots_s": 0.5})]
    serial = [bpsim.run(case, s) for case, s in jobs]
    par = [None] * len(jobs)

    def work(i):
        par[i] = bpsim.run(*jobs[i])
    th = [threading.Thread(target=work, args=(i,)) for i in range(len(jobs))]
    for t in th:
        t.start()
    for t in th:
        t.join()
    check("three runs on threads = serial", all(
        np.array_equal(a.array(), b.array()) for a, b in zip(serial, par)))
    check("a case's overrides are its own", c.overrides == ["solver.t_end_s=3",
                                                           "output.snapshots_s=0.5,1"])


def test_example(tmp):
    """docs/python.md's worked study runs (a coarse grid) and draws its plot."""
    out = os.path.join(tmp, "example")
    p = subprocess.run([sys.executable, "python/examples/stiffness.py", out, "12"],
                       capture_output=True, text=True)
    check("python/examples/stiffness.py runs and plots", p.returncode == 0 and
          "mu_r = 50: deepest exchange at kappa_o = " in p.stdout and
          os.path.getsize(os.path.join(out, "stiffness.png")) > 10000, p.stderr.strip())


def main():
    with tempfile.TemporaryDirectory(prefix="bpsim-test-python-") as tmp:
        test_example(tmp)
        test_cases(tmp)
        test_sweep(tmp)
        test_errors(tmp)
        test_warnings(tmp)
        test_misc()
    print("test_python: %s" % ("all passed" if not failed else "%d FAILED" % failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
