"""delayed_fig8.py - SciPy peer of bpsim's delayed model (paper Eqs. 30-32, Fig. 8 case
cases/coupling-fig8.ini), the same equations as src/models/delayed.c with the same modal data
(exported by bpsim: the run's summary.json, shapes.csv of `bpsim modes`, cable_modes.csv of
`bpsim modes --cable`):

    a_j = b_j - N~_j f,  wL = f + sum a_j psi_j(lb),  yp = f + sum a_j Y_j,
    theta = (yp - wL)/lc (model.delayed_angle = theta),  rate = theta',
    Fc = mp lc rate^2,  dTc(0) = EcAc sum_k (c_k - N~_ck Fc) k_k + Fc,  dQ = dTc(0) theta,
    b_j'' + 2 z w_j b_j' + w_j^2 b_j = N~_j (w_j^2 f + 2 z w_j f') + psi_j(lb)/N_jj P(t),
    c_k'' + 2 z_c w_ck c_k' + w_ck^2 c_k = N~_ck (w_ck^2 Fc + 2 z_c w_ck Fc'),
    P(t) = dQ(t - Dt)   (P = dQ(t) when Dt = 0; dQ = 0 before t = 0).

This peer implements the DELAY itself (it does not fall back to Dt = 0): the history is the
solver's own dense output.  The integration runs step by step on the OdeSolver class that
solve_ivp uses for the method (DOP853, LSODA, BDF, Radau) with max_step = Dt, so every
stage time t_n + c h reads the state at t_n + c h - Dt <= t_n, inside an accepted step whose
dense-output polynomial is kept; dQ(t - Dt) is evaluated from that polynomial (the state at
t - Dt, then dTc(0) theta).  Like bpsim (src/ode/dde.c) the solver is restarted on the breaking
points k Dt, k = 1..5, where the derivative jumps of t = 0 propagate.  Outputs on the
output.dt_s grid from the dense output.  Implicit methods get bpsim's Jacobian (block
diagonals + dFc/dv in the cable rows; with Dt = 0 also dP/dy in the flexural rows).

    /usr/bin/python3 scripts/peer/delayed_fig8.py DATA_DIR METHOD RTOL [ATOL]"""
import bisect
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK45, Radau

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402

SOLVERS = {"DOP853": DOP853, "LSODA": LSODA, "BDF": BDF, "Radau": Radau, "RK45": RK45}
BREAK_ORDER = 5


class Delayed:
    def __init__(self, summary, shapes_csv, cable_csv):
        c = self.case = common.case_of(summary)
        if c["model"].get("axial") == "true" or c["model"].get("delayed_angle") != "theta":
            raise SystemExit("delayed_fig8.py: model.axial = false and delayed_angle = theta only")
        self.base = common.Base(c)
        if math.isfinite(self.base.ts):
            raise SystemExit("delayed_fig8.py: base.duration_s = inf only")
        fl = self.flex = common.Flex(summary, shapes_csv)
        self.mp = c["pendulum"]["mass_kg"]
        self.lc = c["pendulum"]["length_m"]
        cb = self.cable = common.Cable(summary, cable_csv, self.lc)
        self.EA = c["cable"]["EA_N"]
        self.delay = float(c["model"]["delay_s"])
        zf, zc = float(c["beam"]["damping_ratio"]), float(c["cable"]["damping_ratio"])
        self.nf, self.nc = fl.n, cb.n
        nf, nc = self.nf, self.nc
        self.w2f, self.czf = fl.omega ** 2, 2 * zf * fl.omega
        self.w2c, self.czc = cb.omega ** 2, 2 * zc * cb.omega
        self.Ntf, self.Ntc = fl.Nt, cb.Nt
        self.tip_njj = fl.psi_tip / fl.Njj
        self.cpos = (fl.Y - fl.psi_tip) / self.lc        # theta weights on a_j
        self.static_sum = 1.0 - self.EA * np.sum(cb.Nt * cb.k)
        self.n = 2 * (nf + nc)
        y0 = np.zeros(self.n)
        _, fd0, _ = self.base.eval(0.0)
        if c["base"]["initial_state"] == "comoving":
            y0[1:2 * nf:2] = fl.Nt * fd0
        self.y0 = y0
        self.t_out = common.output_grid(c)
        # constant part of the Jacobian (block diagonals)
        J0 = np.zeros((self.n, self.n))
        for j in range(nf):
            J0[2 * j, 2 * j + 1] = 1.0
            J0[2 * j + 1, 2 * j] = -self.w2f[j]
            J0[2 * j + 1, 2 * j + 1] = -self.czf[j]
        for k in range(nc):
            r = 2 * nf + 2 * k
            J0[r, r + 1] = 1.0
            J0[r + 1, r] = -self.w2c[k]
            J0[r + 1, r + 1] = -self.czc[k]
        self.J0 = J0
        self.hist = []     # (t_old, t_new, dense) of accepted steps
        self.hist_t = []   # their t_new, for bisect

    # -- kinematics and the pivot load -------------------------------------------------
    def kin(self, t, y):
        f, fd, fdd = self.base.eval(t)
        nf = self.nf
        q, v = y[0:2 * nf:2], y[1:2 * nf:2]
        a, ad = q - self.Ntf * f, v - self.Ntf * fd
        return f, fd, fdd, float(self.cpos @ a), float(self.cpos @ ad)

    def tension(self, y, Fc):
        cq = y[2 * self.nf::2]
        return self.EA * float((cq - self.Ntc * Fc) @ self.cable.k) + Fc

    def dQ(self, t, y):
        _, _, _, th, rate = self.kin(t, y)
        return self.tension(y, self.mp * self.lc * rate * rate) * th

    def delayed_load(self, t):
        s = t - self.delay
        if s <= 0.0:
            return 0.0
        i = bisect.bisect_left(self.hist_t, s)
        if i >= len(self.hist):
            # t = t_n + Dt with h = max_step = Dt: s = t_n up to round-off
            if self.hist and s - self.hist_t[-1] <= 1e-9 * self.delay:
                i = len(self.hist) - 1
            else:
                raise RuntimeError(f"history read beyond the stored past at t = {t}")
        return self.dQ(s, self.hist[i][2](s))

    # -- the ODE -------------------------------------------------------------------------
    def rhs(self, t, y):
        nf = self.nf
        f, fd, fdd, th, rate = self.kin(t, y)
        Fc = self.mp * self.lc * rate * rate
        P = self.delayed_load(t) if self.delay > 0 else self.tension(y, Fc) * th
        yd = np.empty_like(y)
        q, v = y[0:2 * nf:2], y[1:2 * nf:2]
        yd[0:2 * nf:2] = v
        acc = -self.w2f * q - self.czf * v + self.Ntf * (self.w2f * f + self.czf * fd) + \
            self.tip_njj * P
        yd[1:2 * nf:2] = acc
        # rate' from the flexural accelerations (for Fc' in the damped cable term)
        rate_dot = float(self.cpos @ (acc - self.Ntf * fdd))
        Fcd = 2.0 * self.mp * self.lc * rate * rate_dot
        cq, cv = y[2 * nf::2], y[2 * nf + 1::2]
        yd[2 * nf::2] = cv
        yd[2 * nf + 1::2] = -self.w2c * cq - self.czc * cv + \
            self.Ntc * (self.w2c * Fc + self.czc * Fcd)
        return yd

    def jac(self, t, y):
        nf = self.nf
        J = self.J0.copy()
        _, _, _, th, rate = self.kin(t, y)
        dFc_dv = 2.0 * self.mp * self.lc * rate * self.cpos            # d Fc / d v_j
        J[2 * nf + 1::2, 1:2 * nf:2] += np.outer(self.w2c * self.Ntc, dFc_dv)
        if self.delay == 0.0:
            Fc = self.mp * self.lc * rate * rate
            T = self.tension(y, Fc)
            J[1:2 * nf:2, 0:2 * nf:2] += np.outer(self.tip_njj, T * self.cpos)
            J[1:2 * nf:2, 1:2 * nf:2] += np.outer(self.tip_njj, th * self.static_sum * dFc_dv)
            J[1:2 * nf:2, 2 * nf::2] += np.outer(self.tip_njj, th * self.EA * self.cable.k)
        return J

    def outputs(self, t, Y):
        """wL and dQ on the grid t from states Y (n x len(t))."""
        wL = np.empty(len(t))
        dq = np.empty(len(t))
        for i, ti in enumerate(t):
            f, fd, _ = self.base.eval(ti)
            a = Y[0:2 * self.nf:2, i] - self.Ntf * f
            wL[i] = f + float(self.flex.psi_tip @ a)
            dq[i] = self.dQ(ti, Y[:, i])
        return wL, dq

    def solve(self, method, rtol, atol):
        cls = SOLVERS[method]
        kw = {"rtol": rtol, "atol": atol}
        if self.delay > 0:
            kw["max_step"] = self.delay
        if method in ("BDF", "Radau", "LSODA"):
            kw["jac"] = self.jac
        tend = float(self.t_out[-1])
        breaks = [k * self.delay for k in range(1, BREAK_ORDER + 1)
                  if self.delay > 0 and k * self.delay < tend]
        self.hist, self.hist_t = [], []
        t0w = time.perf_counter()
        Y = np.empty((self.n, len(self.t_out)))
        Y[:, 0] = self.y0
        iout, nfev, njev, nlu, steps = 1, 0, 0, 0, 0
        t, y = 0.0, self.y0.copy()
        for tb in breaks + [tend]:
            s = cls(self.rhs, t, y, tb, **kw)
            while s.status == "running":
                msg = s.step()
                if s.status == "failed":
                    raise RuntimeError(f"{method} rtol {rtol}: {msg} at t = {s.t}")
                steps += 1
                d = s.dense_output()
                self.hist.append((s.t_old, s.t, d))
                self.hist_t.append(s.t)
                while iout < len(self.t_out) and self.t_out[iout] <= s.t + 1e-12 * tend:
                    Y[:, iout] = d(min(self.t_out[iout], s.t))
                    iout += 1
                if self.delay > 0:          # keep only what the delay can still read
                    while len(self.hist) > 64 and self.hist[32][1] < s.t - 2 * self.delay:
                        del self.hist[:32]
                        del self.hist_t[:32]
            nfev += s.nfev
            njev += getattr(s, "njev", 0) or 0
            nlu += getattr(s, "nlu", 0) or 0
            t, y = s.t, s.y.copy()
        wL, dq = self.outputs(self.t_out, Y)
        wall = time.perf_counter() - t0w
        return {"wall_s": wall, "nfev": nfev, "njev": njev, "nlu": nlu, "steps": steps,
                "wL": wL, "dQ": dq}


def main():
    common.peer_main(lambda s, d: Delayed(s, os.path.join(d, "modes", "shapes.csv"),
                                          os.path.join(d, "cable", "cable_modes.csv")),
                     "ref", {"wL": "wL_m", "dQ": "dQ_N"}, extra=("steps",))


if __name__ == "__main__":
    main()
