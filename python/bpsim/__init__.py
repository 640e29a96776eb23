"""bpsim from Python: the beam-pendulum-cable simulator's library (docs/python.md).

    import bpsim
    r = bpsim.run("cases/paper.ini", set={"beam.kappa_o": 1.9})
    r["wL_m"], r.units["wL_m"]          # a numpy array and "m"
    r.peaks["wL_m"]                     # (max |wL|, its time)
    m = bpsim.modes("cases/modes-fig2.ini", n=3)
    s = bpsim.sweep("cases/stiffness-sweep.ini", vary={"beam.kappa_o": "log:0.2:10:20"})

A thin layer (ctypes) over libbpsim.so's public interface (bpsim/bpsim.h, docs/api.md):
the numbers are the library's, bit for bit the command line's; every failure raises
bpsim.Error with the message `bpsim` prints for the same input.  Calls release the GIL,
so different cases may run on different threads.
"""
import csv
import ctypes
import os
import shutil
import tempfile

import numpy as np

__all__ = ["Error", "Case", "Table", "Result", "run", "modes", "sweep", "version",
           "version_info"]


class Error(Exception):
    """A bpsim failure: .status is the status name ("ERR_INPUT", "ERR_SOLVER", ...),
    .code the command line's exit status, str() the command line's message."""

    def __init__(self, message, status="ERR_INPUT", code=2):
        super().__init__(message)
        self.message, self.status, self.code = message, status, code


# --- the library -------------------------------------------------------------------

def _candidates():
    env = os.environ.get("BPSIM_LIB")
    if env:
        return [env]
    here = os.path.dirname(os.path.abspath(__file__))
    return [os.path.join(here, "..", "..", "build", "libbpsim.so.0"),   # build tree
            os.path.join(here, "..", "..", "..", "libbpsim.so.0"),       # PREFIX/lib
            "libbpsim.so.0"]                                             # the loader's


def _load():
    errors = []
    for path in _candidates():
        if os.sep in path and not os.path.exists(path):
            continue
        try:
            return ctypes.CDLL(path)
        except OSError as e:
            errors.append(str(e))
    raise ImportError("bpsim: libbpsim.so.0 not found (build it with make, install it "
                      "with make install, or set BPSIM_LIB): " + "; ".join(errors))


class _Err(ctypes.Structure):
    _fields_ = [("status", ctypes.c_int), ("message", ctypes.c_char * 2048)]


class _Stats(ctypes.Structure):
    _fields_ = [("method", ctypes.c_char * 16), ("linear_solver", ctypes.c_char * 16),
                ("states", ctypes.c_int)] + \
               [(k, ctypes.c_long) for k in ("steps", "rhs_evals", "jac_evals", "lin_setups",
                                             "nonlin_iters", "nonlin_conv_fails",
                                             "err_test_fails", "reinits")] + \
               [("wall_s", ctypes.c_double)]


class _SweepOpts(ctypes.Structure):
    _fields_ = [(k, ctypes.c_int) for k in ("jobs", "resume", "modes_only",
                                            "keep_histories", "progress")]


_lib = _load()
_P, _I, _L, _D, _S = ctypes.c_void_p, ctypes.c_int, ctypes.c_long, ctypes.c_double, ctypes.c_char_p
_PP, _E = ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(_Err)
_SIGS = {
    "bpsim_status_name": (_S, [_I]),
    "bpsim_version": (_S, []),
    "bpsim_version_info": (_I, [ctypes.c_char_p, ctypes.c_size_t]),
    "bpsim_case_load": (_I, [_S, _PP, _E]),
    "bpsim_case_from_string": (_I, [_S, _S, _PP, _E]),
    "bpsim_case_set": (_I, [_P, _S, _E]),
    "bpsim_case_copy": (_I, [_P, _PP, _E]),
    "bpsim_case_name": (_S, [_P]),
    "bpsim_case_path": (_S, [_P]),
    "bpsim_case_free": (None, [_P]),
    "bpsim_table_ncols": (_I, [_P]),
    "bpsim_table_nrows": (_L, [_P]),
    "bpsim_table_name": (_S, [_P, _I]),
    "bpsim_table_unit": (_S, [_P, _I]),
    "bpsim_table_data": (ctypes.POINTER(_D), [_P]),
    "bpsim_unit": (_S, [_S]),
    "bpsim_table_free": (None, [_P]),
    "bpsim_run": (_I, [_P, _PP, _E]),
    "bpsim_result_history": (_P, [_P]),
    "bpsim_result_snapshots": (_P, [_P]),
    "bpsim_result_model": (_S, [_P]),
    "bpsim_result_warnings": (_I, [_P]),
    "bpsim_result_warning": (_S, [_P, _I]),
    "bpsim_result_peak": (_I, [_P, _I, ctypes.POINTER(_D), ctypes.POINTER(_D)]),
    "bpsim_result_stats": (_I, [_P, ctypes.POINTER(_Stats)]),
    "bpsim_result_write": (_I, [_P, _S, _E]),
    "bpsim_result_free": (None, [_P]),
    "bpsim_modes": (_I, [_P, _I, _I, _PP, _E]),
    "bpsim_sweep": (_I, [_S, _I, ctypes.POINTER(_S), _I, ctypes.POINTER(_S),
                         ctypes.POINTER(_SweepOpts), _S, _E]),
}
for _name, (_res, _args) in _SIGS.items():
    _f = getattr(_lib, _name)
    _f.restype, _f.argtypes = _res, _args


def _check(status, err):
    if status:
        name = _lib.bpsim_status_name(status).decode()
        raise Error(err.message.decode(errors="replace"), name, status)


def _b(s):
    return s.encode() if isinstance(s, str) else s


def version():
    """The version of the loaded libbpsim (BPSIM_VERSION)."""
    return _lib.bpsim_version().decode()


def version_info():
    """bpsim's version and the SUNDIALS, KLU and OpenBLAS versions in use."""
    buf = ctypes.create_string_buffer(1024)
    _lib.bpsim_version_info(buf, len(buf))
    return buf.value.decode()


__version__ = version()


def _text(v):
    """A Python value as case-file text: bools true/false, sequences a,b,c, floats with
    the digits that give them back exactly."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    if isinstance(v, (list, tuple, np.ndarray)):
        return ",".join(_text(x) for x in v)
    return str(v)


def _assignments(set):
    if not set:
        return []
    items = set.items() if hasattr(set, "items") else (kv.split("=", 1) for kv in set)
    return ["%s=%s" % (k, _text(v)) for k, v in items]


# --- cases -------------------------------------------------------------------------

class Case:
    """A case: a case file (path) or its text, and overrides ("section.key" -> value).

    Case("cases/paper.ini"), Case(text="[beam]\\n...", name="study.ini"),
    c.set({"beam.kappa_o": 1.9}) or c.set(beam__kappa_o=1.9)."""

    def __init__(self, path=None, text=None, name=None, set=None):
        if (path is None) == (text is None):
            raise TypeError("Case: give a path or a text")
        err, h = _Err(), ctypes.c_void_p()
        if path is not None:
            path = os.fspath(path)
            _check(_lib.bpsim_case_load(_b(path), ctypes.byref(h), ctypes.byref(err)), err)
        else:
            _check(_lib.bpsim_case_from_string(_b(text), _b(name or "<string>"),
                                               ctypes.byref(h), ctypes.byref(err)), err)
        self._h = h
        self.path = path
        self.overrides = []
        self.set(set)

    def set(self, assignments=None, **kw):
        """Apply overrides in order; keyword form: section__key=value."""
        items = _assignments(assignments)
        items += _assignments({k.replace("__", "."): v for k, v in kw.items()})
        for a in items:
            err = _Err()
            _check(_lib.bpsim_case_set(self._h, _b(a), ctypes.byref(err)), err)
            self.overrides.append(a)
        return self

    def copy(self):
        err, h = _Err(), ctypes.c_void_p()
        _check(_lib.bpsim_case_copy(self._h, ctypes.byref(h), ctypes.byref(err)), err)
        c = Case.__new__(Case)
        c._h, c.path, c.overrides = h, self.path, list(self.overrides)
        return c

    @property
    def name(self):
        return _lib.bpsim_case_name(self._h).decode()

    def __del__(self):
        h = getattr(self, "_h", None)
        if h:
            _lib.bpsim_case_free(h)
            self._h = None

    def __repr__(self):
        return "bpsim.Case(%r, overrides=%r)" % (self.name, self.overrides)


def _case(case, set):
    """A Case from a Case (copied when overrides are added), a path or a Path."""
    if isinstance(case, Case):
        return case.copy().set(set) if set else case
    return Case(case, set=set)


# --- tables ------------------------------------------------------------------------

class Table:
    """Named columns as numpy arrays (t["wL_m"]), their units (t.units["wL_m"] == "m"),
    in the CSV's order (t.names)."""

    def __init__(self, names, columns, units):
        self.names, self.columns, self.units = list(names), dict(columns), dict(units)

    @classmethod
    def _from_c(cls, h):
        nc, nr = _lib.bpsim_table_ncols(h), _lib.bpsim_table_nrows(h)
        names = [_lib.bpsim_table_name(h, j).decode() for j in range(nc)]
        units = {n: _lib.bpsim_table_unit(h, j).decode() for j, n in enumerate(names)}
        data = np.empty((nr, nc))
        if nr and nc:
            ptr = _lib.bpsim_table_data(h)
            data[:] = np.ctypeslib.as_array(ptr, shape=(nr, nc))
        return cls(names, {n: data[:, j].copy() for j, n in enumerate(names)}, units)

    def __getitem__(self, name):
        return self.columns[name]

    def __contains__(self, name):
        return name in self.columns

    def __iter__(self):
        return iter(self.names)

    def __len__(self):
        return len(self.names)

    def keys(self):
        return list(self.names)

    @property
    def nrows(self):
        return len(self.columns[self.names[0]]) if self.names else 0

    def array(self):
        """The table as one (nrows, ncols) float array (numeric columns only)."""
        return np.column_stack([self.columns[n] for n in self.names])

    def __repr__(self):
        return "bpsim.Table(%d rows: %s)" % (
            self.nrows, ", ".join("%s [%s]" % (n, self.units.get(n, "")) for n in self.names))


class Result(Table):
    """A run: the history columns (a Table), .snapshots (a Table), .peaks {column:
    (max |value|, t_s)}, .stats (the integrator's counts), .model, .warnings (the
    caveats bpsim run prints); .write(dir)."""

    def __init__(self, h, case):
        hist = Table._from_c(_lib.bpsim_result_history(h))
        super().__init__(hist.names, hist.columns, hist.units)
        self.snapshots = Table._from_c(_lib.bpsim_result_snapshots(h))
        self.model = _lib.bpsim_result_model(h).decode()
        self.warnings = [_lib.bpsim_result_warning(h, i).decode()
                         for i in range(_lib.bpsim_result_warnings(h))]
        self.peaks = {}
        for j, n in enumerate(self.names[1:], start=1):
            v, t = _D(), _D()
            _lib.bpsim_result_peak(h, j, ctypes.byref(v), ctypes.byref(t))
            self.peaks[n] = (v.value, t.value)
        st = _Stats()
        _lib.bpsim_result_stats(h, ctypes.byref(st))
        self.stats = {k: getattr(st, k) for k, _ in _Stats._fields_}
        for k in ("method", "linear_solver"):
            self.stats[k] = self.stats[k].decode()
        self._h, self.case = h, case

    def write(self, directory):
        """history.csv, snapshots.csv and summary.json into directory (as bpsim run -o)."""
        err = _Err()
        _check(_lib.bpsim_result_write(self._h, _b(os.fspath(directory)), ctypes.byref(err)),
               err)

    def __del__(self):
        h = getattr(self, "_h", None)
        if h:
            _lib.bpsim_result_free(h)
            self._h = None


def run(case, set=None):
    """Run a case (a path or a Case) with overrides {"section.key": value}; any model.
    Returns a Result; raises Error with the command line's message."""
    c = _case(case, set)
    err, h = _Err(), ctypes.c_void_p()
    _check(_lib.bpsim_run(c._h, ctypes.byref(h), ctypes.byref(err)), err)
    return Result(h, c)


_KINDS = {"flex": 0, "shapes": 1, "cable": 2, "axial": 3}


def modes(case, kind="flex", n=0, set=None):
    """The eigenset as `bpsim modes` tabulates it: kind "flex" (modes.csv), "shapes"
    (shapes.csv), "cable" (cable_modes.csv) or "axial" (axial_modes.csv); n modes (0: the
    case's count).  Returns a Table."""
    if kind not in _KINDS:
        raise ValueError("bpsim.modes: kind is one of " + ", ".join(_KINDS))
    c = _case(case, set)
    err, h = _Err(), ctypes.c_void_p()
    _check(_lib.bpsim_modes(c._h, _KINDS[kind], int(n), ctypes.byref(h), ctypes.byref(err)),
           err)
    try:
        return Table._from_c(h)
    finally:
        _lib.bpsim_table_free(h)


def _strings(items):
    arr = (ctypes.c_char_p * max(1, len(items)))(*[_b(s) for s in items])
    return arr, len(items)


def _read_sweep(path):
    """sweep.csv as a Table: numeric columns as float arrays, the others as str arrays."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names, body = rows[0], rows[1:]
    cols, units = {}, {}
    for j, n in enumerate(names):
        vals = [r[j] for r in body]
        try:
            cols[n] = np.array([float(v) for v in vals])
            units[n] = _lib.bpsim_unit(_b(n)).decode()
        except ValueError:
            cols[n] = np.array(vals, dtype=object)
            units[n] = ""
    return Table(names, cols, units)


def sweep(case, vary, set=None, jobs=0, out=None, resume=False, modes_only=False,
          progress=False):
    """`bpsim sweep` on its fork pool: case (a case file's path), vary {"section.key":
    SPEC or values}, where SPEC is a:b:n, log:a:b:n or a list; the first key varies
    slowest.  jobs: worker processes (0: every core).  out: the sweep directory (kept;
    default a temporary one, removed).  Returns sweep.csv as a Table (failed points have
    NaN results and their reason in "status")."""
    if isinstance(case, Case):
        if case.path is None or case.overrides:
            raise TypeError("bpsim.sweep: give the case file's path and the overrides as set=")
        case = case.path
    items = vary.items() if hasattr(vary, "items") else vary
    specs = ["%s=%s" % (k, v if isinstance(v, str) else _text(list(v))) for k, v in items]
    sets = _assignments(set)
    va, nv = _strings(specs)
    sa, ns = _strings(sets)
    o = _SweepOpts(jobs=int(jobs), resume=int(bool(resume)), modes_only=int(bool(modes_only)),
                   keep_histories=0, progress=int(bool(progress)))
    d = os.fspath(out) if out is not None else tempfile.mkdtemp(prefix="bpsim-sweep-")
    err = _Err()
    try:
        s = _lib.bpsim_sweep(_b(os.fspath(case)), ns, sa, nv, va, ctypes.byref(o), _b(d),
                             ctypes.byref(err))
        if s and s != 3:       # 3: some points failed, their rows say why
            _check(s, err)
        return _read_sweep(os.path.join(d, "sweep.csv"))
    finally:
        if out is None:
            shutil.rmtree(d, ignore_errors=True)
