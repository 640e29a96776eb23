"""coupled_fig8.py - SciPy solve_ivp peer of bpsim's fully coupled model with the spring cable
(cable.model = spring, no beam extension; docs/coupled-model.md Eqs. 1-4, 9, 10, src/models/coupled.c)
on the Fig. 8 case (cases/coupling-fig8.ini --set model.type=coupled), with bpsim's modal data
(the run's summary.json: lone-cantilever omega_j, N_jj, N_bj; shapes.csv of
`bpsim modes CASE --set pendulum.enabled=false -o DIR`: psi_j(lb)):

    b_j'' + 2 z w_j b_j' + w_j^2 b_j = N~_j (w_j^2 f + 2 z w_j f') + psi_j(lb)/N_jj Gx,
    wL = f + sum_j (b_j - N~_j f) psi_j(lb),
    d = (x - wL, Zs + z), l = |d|, T = (EA/L0)(l - L0)_+, F = T d/l, Gx = F_x,
    mp x'' = -F_x,  mp z'' = mp g - F_z,  L0 = lc EA/(EA + mp g), Zs = L0 (1 + mp g/EA),

state [b_1, b_1', ..., x, z, x', z'], comoving start.  Implicit methods get the analytic
Jacobian.  Outputs wL, yp = x and dQ = Gx - (mp g/lc)(x - wL).

    /usr/bin/python3 scripts/peer/coupled_fig8.py DATA_DIR METHOD RTOL [ATOL]"""
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402


class Coupled:
    def __init__(self, summary, shapes_csv):
        c = self.case = common.case_of(summary)
        if c["cable"]["model"] != "spring" or c["model"].get("axial") == "true":
            raise SystemExit("coupled_fig8.py: cable.model = spring, model.axial = false only")
        self.base = common.Base(c)
        if math.isfinite(self.base.ts):
            raise SystemExit("coupled_fig8.py: base.duration_s = inf only")
        fl = self.flex = common.Flex(summary, shapes_csv)
        self.nf = nf = fl.n
        zeta = float(c["beam"]["damping_ratio"])
        self.w2, self.cz = fl.omega ** 2, 2 * zeta * fl.omega
        self.Nt, self.psi = fl.Nt, fl.psi_tip
        self.tipN = fl.psi_tip / fl.Njj
        self.mp = c["pendulum"]["mass_kg"]
        self.g = c["pendulum"]["g_m_s2"]
        self.lc = c["pendulum"]["length_m"]
        EA = c["cable"]["EA_N"]
        W = self.mp * self.g
        self.L0 = self.lc / (1.0 + W / EA)
        self.k = EA / self.L0
        self.Zs = self.L0 * (1.0 + W / EA)
        self.n = 2 * nf + 4
        y0 = np.zeros(self.n)
        f0, fd0, _ = self.base.eval(0.0)
        if c["base"]["initial_state"] == "comoving":
            y0[0:2 * nf:2] = self.Nt * f0
            y0[1:2 * nf:2] = self.Nt * fd0
            y0[2 * nf] = f0
            y0[2 * nf + 2] = fd0
        self.y0 = y0
        self.t_out = common.output_grid(c)

    def spring(self, dx, dz, want_K=False):
        l = math.hypot(dx, dz)
        T = self.k * (l - self.L0) if l > self.L0 else 0.0
        nx, nz = dx / l, dz / l
        F = (T * nx, T * nz)
        if not want_K:
            return F, None
        a, kp = T / l, (self.k if l > self.L0 else 0.0)
        K = (a + (kp - a) * nx * nx, (kp - a) * nx * nz, a + (kp - a) * nz * nz)
        return F, K

    def rhs(self, t, y):
        nf = self.nf
        f, fd, _ = self.base.eval(t)
        q, v = y[0:2 * nf:2], y[1:2 * nf:2]
        wL = f + float(self.psi @ (q - self.Nt * f))
        m = 2 * nf
        (Fx, Fz), _ = self.spring(y[m] - wL, self.Zs + y[m + 1])
        yd = np.empty_like(y)
        yd[0:m:2] = v
        yd[1:m:2] = -self.w2 * q - self.cz * v + self.Nt * (self.w2 * f + self.cz * fd) + \
            self.tipN * Fx
        yd[m] = y[m + 2]
        yd[m + 1] = y[m + 3]
        yd[m + 2] = -Fx / self.mp
        yd[m + 3] = self.g - Fz / self.mp
        return yd

    def jac(self, t, y):
        nf, m = self.nf, 2 * self.nf
        f, _, _ = self.base.eval(t)
        wL = f + float(self.psi @ (y[0:m:2] - self.Nt * f))
        _, (kxx, kxz, kzz) = self.spring(y[m] - wL, self.Zs + y[m + 1], True)
        J = np.zeros((self.n, self.n))
        idx = np.arange(nf)
        J[2 * idx, 2 * idx + 1] = 1.0
        J[2 * idx + 1, 2 * idx] = -self.w2
        J[2 * idx + 1, 2 * idx + 1] = -self.cz
        J[1:m:2, 0:m:2] -= np.outer(self.tipN * kxx, self.psi)
        J[1:m:2, m] = self.tipN * kxx
        J[1:m:2, m + 1] = self.tipN * kxz
        J[m, m + 2] = J[m + 1, m + 3] = 1.0
        J[m + 2, m], J[m + 2, m + 1] = -kxx / self.mp, -kxz / self.mp
        J[m + 3, m], J[m + 3, m + 1] = -kxz / self.mp, -kzz / self.mp
        J[m + 2, 0:m:2] = kxx * self.psi / self.mp
        J[m + 3, 0:m:2] = kxz * self.psi / self.mp
        return J

    def outputs(self, t, Y):
        m = 2 * self.nf
        f, _ = self.base.eval_vec(t)
        wL = f + self.psi @ (Y[0:m:2, :] - self.Nt[:, None] * f[None, :])
        x = Y[m, :]
        dq = np.empty(len(t))
        for i in range(len(t)):
            (Fx, _), _ = self.spring(x[i] - wL[i], self.Zs + Y[m + 1, i])
            dq[i] = Fx - self.mp * self.g / self.lc * (x[i] - wL[i])
        return wL, x, dq

    def solve(self, method, rtol, atol):
        kw = {}
        if method in ("BDF", "Radau", "LSODA"):
            kw["jac"] = self.jac
        t0 = time.perf_counter()
        sol = solve_ivp(self.rhs, (0.0, self.t_out[-1]), self.y0, method=method,
                        t_eval=self.t_out, rtol=rtol, atol=atol, **kw)
        if sol.status != 0:
            raise RuntimeError(f"{method} rtol {rtol}: {sol.message}")
        wL, yp, dq = self.outputs(sol.t, sol.y)
        wall = time.perf_counter() - t0
        return {"wall_s": wall, "nfev": int(sol.nfev), "njev": int(sol.njev),
                "nlu": int(sol.nlu), "wL": wL, "yp": yp, "dQ": dq}


def main():
    common.peer_main(lambda s, d: Coupled(s, os.path.join(d, "modes", "shapes.csv")), "ref",
                     {"wL": "wL_m", "yp": "yp_m", "dQ": "dQ_N"})


if __name__ == "__main__":
    main()
