#!/usr/bin/python3
"""Independent reference for the sampled-data SDRE/LQR loop on the bilinear plant.

Reads the bilinear model printed by `sdre model --json`, runs the loop of the paper's section 5
with SciPy's CARE solver and a fixed-step classical Runge-Kutta integration (fine steps inside each
zero-order-hold interval), and prints the state at every sample as CSV (t, x_1..x_n).
Nothing here shares code with the C++ implementation.

usage: sampled_data_loop.py MODEL.json --kind sdre|lqr --q Q --r R --x0 x1,..,xn
                            --duration D --sample-time T [--substeps S]
"""
import argparse
import json
import sys
import time

import numpy as np
from scipy.linalg import solve_continuous_are


def main():
    p = argparse.ArgumentParser()
    p.add_argument("model")
    p.add_argument("--kind", choices=["sdre", "lqr"], required=True)
    p.add_argument("--q", type=float, required=True)
    p.add_argument("--r", type=float, required=True)
    p.add_argument("--x0", required=True)
    p.add_argument("--duration", type=float, required=True)
    p.add_argument("--sample-time", type=float, required=True)
    p.add_argument("--substeps", type=int, default=50)
    p.add_argument("--timing", action="store_true", help="print seconds per sample to stderr")
    a = p.parse_args()

    with open(a.model) as f:
        m = json.load(f)
    A = np.array(m["A"])
    E = np.array(m["E"])
    F = [np.array(fi) for fi in m["F"]]
    n, k = E.shape
    Q = a.q * np.eye(n)
    R = a.r * np.eye(k)
    Rinv = np.linalg.inv(R)
    x = np.array([float(v) for v in a.x0.split(",")])
    assert x.size == n

    def B(x):
        return E + sum(xi * fi for xi, fi in zip(x, F))

    def gain(x):
        Bx = E if a.kind == "lqr" else B(x)
        X = solve_continuous_are(A, Bx, Q, R)
        return Rinv @ Bx.T @ X

    K_lqr = gain(np.zeros(n)) if a.kind == "lqr" else None
    steps = int(round(a.duration / a.sample_time))
    h = a.sample_time / a.substeps
    out = sys.stdout
    out.write("t," + ",".join(f"x_{i + 1}" for i in range(n)) + "\n")
    start = time.perf_counter()
    for step in range(steps + 1):
        t = step * a.sample_time
        out.write(repr(t) + "," + ",".join(repr(float(v)) for v in x) + "\n")
        if step == steps:
            break
        K = K_lqr if K_lqr is not None else gain(x)
        u = -K @ x
        f = lambda z: A @ z + B(z) @ u
        for _ in range(a.substeps):
            k1 = f(x)
            k2 = f(x + 0.5 * h * k1)
            k3 = f(x + 0.5 * h * k2)
            k4 = f(x + h * k3)
            x = x + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
    if a.timing:
        sys.stderr.write(f"{(time.perf_counter() - start) / (steps + 1)}\n")


if __name__ == "__main__":
    main()
