#!/usr/bin/python3
"""The baseline of the loop benchmark: the paper's SDRE loop on the bilinear plant written the way
a researcher would in Python — SciPy's solve_continuous_are at every sample, and over each
zero-order-hold interval either SciPy's solve_ivp (RK45, rtol 1e-8, atol 1e-10: the tolerances of
`sdre run`'s default plant; the default) or, with --integrator exact, the exact step of
`plant: {integrator: exact}`: with u held the plant is x' = M x + c, M = A + [F_1 u ... F_n u],
c = E u, and [x(T); 1] = expm([[M, c], [0, 0]] T) [x(0); 1] (scipy.linalg.expm).

With --out DIR it also does the rest of what `sdre run` does, as a researcher would in NumPy, so
that the two programs do the same job end to end: the loop keeps x, u, X(x), B(x) and the solve's
time at every sample, and after it the rows of sdre's trajectory.csv are worked out over all
samples at once (t, dq, dqdot, u, the elongations l = J_t q + R_a theta (eq. 18) and the NST
tensions, V = x^T X x, solve_us, fallback, the CARE residual as sdre normalises it) and written
to DIR/trajectory.csv (the same columns but sdre's `iterations`, which SciPy's direct solver has
not; doubles by repr, which round-trips), with DIR/summary.json holding the metrics and solver
statistics of sdre's summary.json as analysis/run_metrics.cpp and analysis/metrics.cpp define
them. The tendons and the NST curve come from the model file (`sdre model --json`).

usage: python_sdre_loop.py MODEL.json [--duration 1.0] [--sample-time 0.001] [--integrator rk45|exact]
                           [--trajectory CSV] [--out DIR] [--settling-band 0.02]
Prints {"seconds": total, "per_sample_us": {"solve": .., "integrate": ..}, "final_dq2": .., "cpu": ..}
(the CPU the loop ended on; "seconds" is the loop, with --out including its recording, and
"output_seconds" the files); with
--trajectory, also writes dq_1..dq_N at every sample to CSV (a run to compare, not to time).
"""
import argparse
import json
import pathlib
import time

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm, solve_continuous_are


def nst_tension(model):
    """f_t(l) on every tendon, as core/nst_curve.cpp's NstCurve::evaluate: none at l <= 0 (slack)
    or where the curve is negative; beyond the fitted range the value and slope at its end
    (`end-slope`) or the polynomial itself. Returns the tensions and which tendons are slack
    (no tension, whichever part of the curve gives it: experiment_runner.cpp's count) and which
    are out of the fitted range (l > 0)."""
    nst = model["tendons"]["nst"]
    c = np.array(nst["coefficients"])
    dc = np.polynomial.polynomial.polyder(c)
    lo, hi = nst["fitted_range"]
    end_slope = nst["out_of_range"] == "end-slope"

    def tension(l):
        f = np.polynomial.polynomial.polyval(l, c)
        outside = (l < lo) | (l > hi)
        if end_slope:
            end = np.where(l < lo, lo, hi)
            at_end = np.polynomial.polynomial.polyval(end, c)
            slope = np.where(at_end > 0, np.polynomial.polynomial.polyval(end, dc), 0.0)
            f = np.where(outside, np.maximum(at_end, 0.0) + slope * (l - end), f)
        values = np.where(l > 0, np.maximum(f, 0.0), 0.0)
        return values, values == 0.0, (l > 0) & outside

    return tension


def care_residual(A, G, Q, X):
    """solvers/riccati_solver.cpp's care_residual at every sample at once (G and X stacked,
    samples first): ||A^T X + X A - X G X + Q||_1 over the terms' own ||Q||_1 + 2 ||X A||_1 +
    ||X G X||_1, with induced 1-norms (the largest column sum)."""
    norm = lambda M: np.abs(M).sum(axis=-2).max(axis=-1)
    xa, xgx = X @ A, X @ G @ X
    return norm(xa.transpose(0, 2, 1) + xa - xgx + Q) / (norm(Q) + 2 * norm(xa) + norm(xgx))


def write_outputs(folder, model, Q, Rinv, sample_time, band, states, inputs, riccati,
                  input_matrices, solve_us):
    """trajectory.csv and summary.json from what the loop kept at every sample (x, u, X(x), B(x)
    and the solve's time), worked out over all samples at once, with the definitions of
    analysis/run_metrics.cpp and analysis/metrics.cpp."""
    folder = pathlib.Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    x, u, X, Bx = np.array(states), np.array(inputs), np.array(riccati), np.array(input_matrices)
    samples, n = x.shape
    joints, m = n // 2, u.shape[1]
    t = sample_time * np.arange(samples)
    e = x[:, :joints]
    # l = J_t q + R_a theta = l_o + J_t dq + R_a u (eq. 18), with q = q_o + dq, theta = theta_o + u.
    l = (np.array(model["operating_point"]["l"]) + e @ np.array(model["tendons"]["jacobian"]).T
         + u * np.array(model["tendons"]["motor_pulley_radii"]))
    tension, slack, outside = nst_tension(model)(l)
    V = np.einsum("ki,kij,kj->k", x, X, x)
    residual = care_residual(np.array(model["A"]), Bx @ Rinv @ Bx.transpose(0, 2, 1), Q, X)
    rows = np.column_stack([t, x, u, l, tension, V, solve_us, np.zeros(samples), residual])
    names = (["t"] + [f"dq_{i + 1}" for i in range(joints)]
             + [f"dqdot_{i + 1}" for i in range(joints)] + [f"u_{i + 1}" for i in range(m)] + [f"l_{i + 1}" for i in range(m)]
             + [f"tension_{i + 1}" for i in range(m)] + ["V", "solve_us", "fallback", "residual"])
    with open(folder / "trajectory.csv", "w") as f:
        f.write(",".join(names) + "\n")
        f.writelines(",".join(map(repr, row)) + "\n" for row in rows.tolist())
    error = np.abs(e).max(axis=1)
    # 2 % of the largest initial joint error; of the largest over the run from the target itself
    # (analysis/metrics.cpp's settling_time).
    reference = error[0] if error[0] > 0 else error.max()
    beyond = np.nonzero(error > band * reference)[0]
    # Settled from the sample after the last one outside the band; never, if that is the last.
    last = beyond[-1] if beyond.size else -1
    settled = t[last + 1] if last + 1 < samples else None
    weights = np.abs(e).sum(axis=1)
    dt = np.diff(t)
    overshoot = max([np.max(-np.sign(e[0, j]) * e[:, j]) for j in range(joints) if e[0, j] != 0.0],
                    default=0.0)
    times = np.sort(solve_us[solve_us > 0])
    metrics = {"settling_time_s": None if settled is None else float(settled),
               "iae": float(np.sum(0.5 * (weights[:-1] + weights[1:]) * dt)),
               "itae": float(np.sum(0.5 * (t[:-1] * weights[:-1] + t[1:] * weights[1:]) * dt)),
               "overshoot_deg": max(0.0, float(np.degrees(overshoot))),
               "peak_tension_N": float(tension.max()),
               "min_elongation_m": float(l.min()), "max_elongation_m": float(l.max()),
               "slack_samples": int(slack.any(axis=1).sum()),
               "out_of_range_samples": int(outside.any(axis=1).sum())}
    solver = {"backend": "scipy.linalg.solve_continuous_are", "solves": int(times.size),
              "median_us": float(np.quantile(times, 0.5)),
              "p99_us": float(np.quantile(times, 0.99)),
              "max_residual": float(residual.max()), "fallbacks": 0}
    summary = {"controllers": [{"name": "SDRE", "kind": "sdre", "samples": samples,
                                "metrics": metrics, "solver": solver}]}
    (folder / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("model")
    p.add_argument("--duration", type=float, default=1.0)
    p.add_argument("--sample-time", type=float, default=1e-3)
    p.add_argument("--integrator", choices=["rk45", "exact"], default="rk45")
    p.add_argument("--trajectory", help="write dq at every sample to this CSV file")
    p.add_argument("--out",
                   help="write trajectory.csv and summary.json, as `sdre run`, to this folder")
    p.add_argument("--settling-band", type=float, default=0.02)
    a = p.parse_args()
    try:
        with open(a.model) as f:
            m = json.load(f)
    except (OSError, ValueError) as e:
        p.error(f"{a.model}: expected the JSON of `sdre model --json`: {e}")
    if a.out and "tendons" not in m:
        p.error(f"{a.model}: --out needs the model's 'tendons' (J_t, R_a and the NST curve), which "
                "a current `sdre model --json` prints; rerun it")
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
    kept = ([], [], [], [], [])  # with --out: x, u, X(x), B(x), the solve's time [us]
    for step in range(steps + 1):
        if a.trajectory:
            dq.append(x[:joints].copy())
        t0 = time.perf_counter()
        Bx = B(x)
        X = solve_continuous_are(A, Bx, Q, R)
        u = -Rinv @ Bx.T @ X @ x
        solve_time = time.perf_counter() - t0
        solve_s += solve_time
        if a.out:
            for record, value in zip(kept, (x, u, X, Bx, 1e6 * solve_time)):
                record.append(value)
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
    output_seconds = 0.0
    if a.out:
        t0 = time.perf_counter()
        write_outputs(a.out, m, Q, Rinv, a.sample_time, a.settling_band, *kept[:4],
                      np.array(kept[4]))
        output_seconds = time.perf_counter() - t0
    if a.trajectory:
        np.savetxt(a.trajectory, np.array(dq), delimiter=",", fmt="%.17g",
                   header=",".join(f"dq_{i + 1}" for i in range(joints)), comments="")
    samples = steps + 1
    # The CPU the loop ended on (field 39 of /proc/self/stat), as sdre's summary.json gives it.
    with open("/proc/self/stat") as f:
        cpu = int(f.read().rsplit(")", 1)[1].split()[36])
    print(json.dumps({"seconds": total, "per_sample_us": {"solve": 1e6 * solve_s / samples,
                      "integrate": 1e6 * integrate_s / samples}, "final_dq2": float(x[1]),
                      "output_seconds": output_seconds, "cpu": cpu}))


if __name__ == "__main__":
    main()
