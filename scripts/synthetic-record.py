#!/usr/bin/env python3
"""synthetic-record.py [DIR] - write the synthetic ground-motion record of the shipped
record case (cases/record.ini) as DIR/synthetic.at2 (PEER NGA AT2 layout, in g) and
DIR/synthetic.csv (time_s,acc_m_s2, the same samples in m/s^2); DIR defaults to
cases/records.

Filtered white noise with an envelope (docs/base-motion.md §5): Gaussian white noise from
a fixed-seed xorshift64* generator (Box-Muller), held over each sample, drives a
Kanai-Tajimi ground filter (omega_g = 2 pi 1.5 rad/s, zeta_g = 0.6; the ground
acceleration is the filter's absolute acceleration), then a Clough-Penzien high-pass
(omega_f = 2 pi 0.15 rad/s, zeta_f = 0.9) that removes the long-period content a real
processed record lacks; both filters integrated by RK4 with 10 substeps per sample.
Envelope: (t/2 s)^2 rising to 2 s, strong phase to 12 s, then exp(-0.25 (t - 12 s)).
8000 samples at 0.005 s (40 s), scaled to a peak of 0.25 g.  The generator is written
out here (no library RNG), so the files are the same on every machine and Python.
No third-party record is shipped.
"""
import math
import os
import sys

SEED = 20071218
N, DT = 8000, 0.005
PGA_G = 0.25
G = 9.80665
MASK = (1 << 64) - 1


class XorShift64Star:
    def __init__(self, seed):
        self.s = seed & MASK or 1

    def uniform(self):
        x = self.s
        x ^= x >> 12
        x ^= (x << 25) & MASK
        x ^= x >> 27
        self.s = x
        return (((x * 0x2545F4914F6CDD1D) & MASK) >> 11) * (1.0 / (1 << 53))

    def gauss_pair(self):
        u1 = self.uniform() or 1e-300
        u2 = self.uniform()
        r = math.sqrt(-2.0 * math.log(u1))
        return r * math.cos(2 * math.pi * u2), r * math.sin(2 * math.pi * u2)


def envelope(t):
    if t < 2.0:
        return (t / 2.0) ** 2
    if t < 12.0:
        return 1.0
    return math.exp(-0.25 * (t - 12.0))


def filtered_noise():
    rng = XorShift64Star(SEED)
    noise = []
    while len(noise) < N:
        noise.extend(rng.gauss_pair())
    wg, zg = 2 * math.pi * 1.5, 0.6
    wf, zf = 2 * math.pi * 0.15, 0.9

    def deriv(s, w):
        x, v, y, u = s
        ag = -(2 * zg * wg * v + wg * wg * x)          # Kanai-Tajimi absolute acceleration
        xdd = -w - 2 * zg * wg * v - wg * wg * x
        ydd = ag - 2 * zf * wf * u - wf * wf * y       # high-pass: output y''
        return (v, xdd, u, ydd)

    def output(s, w):
        return deriv(s, w)[3]

    state, acc, sub = (0.0, 0.0, 0.0, 0.0), [], 10
    h = DT / sub
    for i in range(N):
        w = noise[i] / math.sqrt(DT)
        acc.append(output(state, w) * envelope(i * DT))
        for _ in range(sub):
            k1 = deriv(state, w)
            k2 = deriv(tuple(a + h / 2 * b for a, b in zip(state, k1)), w)
            k3 = deriv(tuple(a + h / 2 * b for a, b in zip(state, k2)), w)
            k4 = deriv(tuple(a + h * b for a, b in zip(state, k3)), w)
            state = tuple(a + h / 6 * (b1 + 2 * b2 + 2 * b3 + b4)
                          for a, b1, b2, b3, b4 in zip(state, k1, k2, k3, k4))
    acc[0] = 0.0
    peak = max(abs(a) for a in acc)
    return [PGA_G * a / peak for a in acc]


def write(path, text):
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "..", "cases", "records")
    os.makedirs(out, exist_ok=True)
    g = [float("%.7E" % a) for a in filtered_noise()]
    lines = ["PEER NGA STRONG MOTION DATABASE RECORD (layout only: a synthetic record)",
             "SYNTHETIC, scripts/synthetic-record.py seed %d: Kanai-Tajimi filtered white noise"
             " with envelope" % SEED,
             "ACCELERATION TIME SERIES IN UNITS OF G",
             "NPTS=%6d, DT=%9.4f SEC" % (N, DT)]
    for i in range(0, N, 5):
        lines.append("".join("%15.7E" % a for a in g[i:i + 5]))
    write(os.path.join(out, "synthetic.at2"), "\n".join(lines) + "\n")
    csv = ["# synthetic ground motion, the samples of synthetic.at2 in m/s^2 "
           "(scripts/synthetic-record.py)", "time_s,acc_m_s2"]
    csv += ["%.3f,%.10e" % (i * DT, a * G) for i, a in enumerate(g)]
    write(os.path.join(out, "synthetic.csv"), "\n".join(csv) + "\n")
    print("synthetic-record: %d samples at %g s, peak %g g -> %s/synthetic.{at2,csv}"
          % (N, DT, max(abs(a) for a in g), out))


if __name__ == "__main__":
    main()
