#!/usr/bin/python3
"""The baseline of the loop benchmark: the paper's SDRE loop on the bilinear plant written the way
a researcher would in Python — SciPy's solve_continuous_are at every sample, and over each
zero-order-hold interval either SciPy's solve_ivp (RK45, rtol 1e-8, atol 1e-10: the tolerances of
`sdre run`'s default plant; the default) or, with --integrator exact, the exact step of
`plant: {integrator: exact}`: with u held the plant is x' = M x + c, M = A + [F_1 u ... F_n u],
c = E u, and [x(T); 1] = expm([[M, c], [0, 0]] T) [x(0); 1] (scipy.linalg.expm).

usage: python_sdre_loop.py MODEL.json [--duration 1.0] [--sample-time 0.001] [--integrator rk45|exact]
                           [--trajectory CSV]
Prints {"seconds": total, "per_sample_us": {"solve": .., "integrate": ..}, "final_dq2": .., "cpu": ..}
(the CPU the loop ended on); with
--trajectory, also writes dq_1..dq_N at every sample to CSV (a run to compare, not to time).
"""
import argparse
import json
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm, solve_continuous_are


def main():
    p = argparse.ArgumentParser()
    p.add_argument("model")
    p.add_argument("--duration", type=float, default=1.0)
    p.add_argument("--sample-time", type=float, default=1e-3)
    p.add_argument("--integrator", choices=["rk45", "exact"], default="rk45")
    p.add_argument("--trajectory", help="write dq at every sample to this CSV file")
    a = p.parse_args()
    with open(a.model) as f:
        m = json.load(f)
    A, E = np.array(m["A"]), np.array(m["E"])
    F = [np.array(fi) for fi in m["F"]]
    n, k = E.shape
    Q, R = 1e-3 * np.eye(n), 10 * np.eye(k)
    Rinv = np.linalg.inv(R)
    x = np.array([0.0, -np.pi / 2, 0.0, 0.0])
    B = lambda z: E + sum(zi * fi for zi, fi in zip(z, F))
    steps = int(round(a.duration / a.sample_time))
    solve_s = integrate_s = 0.0
    start = time.perf_counter()
    joints = n // 2
    dq = []
    for step in range(steps + 1):
        if a.trajectory:
            dq.append(x[:joints].copy())
        t0 = time.perf_counter()
        Bx = B(x)
        X = solve_continuous_are(A, Bx, Q, R)
        u = -Rinv @ Bx.T @ X @ x
        solve_s += time.perf_counter() - t0
        if step == steps:
            break
        t0 = time.perf_counter()
        if a.integrator == "exact":
            G = np.zeros((n + 1, n + 1))
            G[:n, :n] = A + np.column_stack([fi @ u for fi in F])
            G[:n, n] = E @ u
            x = (expm(G * a.sample_time) @ np.append(x, 1.0))[:n]
        else:
            sol = solve_ivp(lambda t, z: A @ z + B(z) @ u, (0.0, a.sample_time), x, method="RK45",
                            rtol=1e-8, atol=1e-10)
            x = sol.y[:, -1]
        integrate_s += time.perf_counter() - t0
    total = time.perf_counter() - start
    if a.trajectory:
        np.savetxt(a.trajectory, np.array(dq), delimiter=",", fmt="%.17g",
                   header=",".join(f"dq_{i + 1}" for i in range(joints)), comments="")
    samples = steps + 1
    # The CPU the loop ended on (field 39 of /proc/self/stat), as sdre's summary.json gives it.
    with open("/proc/self/stat") as f:
        cpu = int(f.read().rsplit(")", 1)[1].split()[36])
    print(json.dumps({"seconds": total, "per_sample_us": {"solve": 1e6 * solve_s / samples,
                      "integrate": 1e6 * integrate_s / samples}, "final_dq2": float(x[1]),
                      "cpu": cpu}))


if __name__ == "__main__":
    main()
