"""linear_fig4.py - SciPy solve_ivp peer of bpsim's linear model (paper Fig. 4, cases/paper.ini).

The same displacement-form modal equations bpsim integrates (src/models/linear.c, src/ode/modalblock.c),
with the same modal data (exported by bpsim: summary.json + shapes.csv):

    b_j'' + 2 zeta w_j b_j' + w_j^2 b_j = N~_j (w_j^2 f + 2 zeta w_j f'),
    f = a e^(-zeta_b t) sin(omega_b t),   a_j = b_j - N~_j f,
    wL = f + sum_j a_j psi_j(lb),  yp = f + sum_j a_j Y_j,

state [b_1, b_1', ..., b_n, b_n'] (bpsim's layout), comoving start b_j(0) = 0,
b_j'(0) = N~_j f'(0).  Implicit methods get the exact constant Jacobian.  The base never
stops in the paper case (base.duration_s = inf); a finite t_s is refused here.

    /usr/bin/python3 scripts/peer/linear_fig4.py DATA_DIR METHOD RTOL [ATOL]
prints one JSON line (wall time of solve_ivp, nfev, steps, error against DATA_DIR/exact/)."""
import math
import os
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import common  # noqa: E402


class Linear:
    def __init__(self, summary, shapes_csv):
        self.case = common.case_of(summary)
        self.flex = common.Flex(summary, shapes_csv)
        self.base = common.Base(self.case)
        if math.isfinite(self.base.ts):
            raise SystemExit("linear_fig4.py: the peer handles base.duration_s = inf only")
        fl, n = self.flex, self.flex.n
        zeta = float(self.case["beam"]["damping_ratio"])
        w = fl.omega
        A = np.zeros((2 * n, 2 * n))
        for j in range(n):
            A[2 * j, 2 * j + 1] = 1.0
            A[2 * j + 1, 2 * j] = -w[j] ** 2
            A[2 * j + 1, 2 * j + 1] = -2.0 * zeta * w[j]
        self.A = A
        self.g1 = fl.Nt * w * w                  # on f
        self.g2 = fl.Nt * 2.0 * zeta * w         # on f'
        self.w2 = w * w
        self.cz = 2.0 * zeta * w
        self.n = n
        _, fd0, _ = self.base.eval(0.0)
        y0 = np.zeros(2 * n)
        if self.case["base"]["initial_state"] == "comoving":
            y0[1::2] = fl.Nt * fd0
        self.y0 = y0
        self.t_out = common.output_grid(self.case)

    def rhs(self, t, y):
        f, fd, _ = self.base.eval(t)
        q, v = y[0::2], y[1::2]
        yd = np.empty_like(y)
        yd[0::2] = v
        yd[1::2] = -self.w2 * q - self.cz * v + self.g1 * f + self.g2 * fd
        return yd

    def jac(self, t, y):
        return self.A

    def outputs(self, t, Y):
        """wL, yp on the grid t from states Y (2n x len(t))."""
        f, _ = self.base.eval_vec(t)
        a = Y[0::2, :] - self.flex.Nt[:, None] * f[None, :]
        return f + self.flex.psi_tip @ a, f + self.flex.Y @ a

    def solve(self, method, rtol, atol):
        kw = {}
        if method in ("BDF", "Radau", "LSODA"):
            kw["jac"] = self.jac
        t0 = time.perf_counter()
        sol = solve_ivp(self.rhs, (0.0, self.t_out[-1]), self.y0, method=method,
                        t_eval=self.t_out, rtol=rtol, atol=atol, **kw)
        wL, yp = self.outputs(sol.t, sol.y)
        wall = time.perf_counter() - t0
        if sol.status != 0:
            raise RuntimeError(f"{method} rtol {rtol}: {sol.message}")
        return {"wall_s": wall, "nfev": int(sol.nfev), "njev": int(sol.njev),
                "nlu": int(sol.nlu), "wL": wL, "yp": yp}


def main():
    common.peer_main(lambda s, d: Linear(s, os.path.join(d, "modes", "shapes.csv")), "exact",
                     {"wL": "wL_m", "yp": "yp_m"})


if __name__ == "__main__":
    main()
