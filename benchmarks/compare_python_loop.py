#!/usr/bin/python3
"""The issue-4 speed target: the paper's 1 s SDRE run (1,001 samples) on the bilinear plant, end
to end through `sdre run` (process start, YAML, loop, CSV and JSON out; no report), against the
same loop in Python (benchmarks/python_sdre_loop.py: SciPy's CARE at every sample). Each of sdre's
two integrators is paired with its Python counterpart: CVODE (the default) with solve_ivp RK45 at
the same tolerances, and the exact zero-order-hold step (`plant: {integrator: exact}`) with the
same step through scipy.linalg.expm. The exact hold against RK45 is reported too
("exact_hold_vs_python_rk45"): the comparison of earlier sessions. All are timed in this one
script, alternating, so they see the same machine load. Prints the medians, the ratios and sdre's
per-sample cost split; also the sample loops alone (each program's own loop timer), the final
dq_2 of both exact-hold loops (the same discretisation: they agree to roundoff), and
`sdre --version` (the process start, and in the static program also its first C++ exception:
CLI11 throws to report the version; benchmarks/README.md, seventh session). With --baseline
OTHER_BUILD_DIR, that build's `sdre` is timed in the same alternation too and reported under
"baseline", against the same Python medians.

usage: compare_python_loop.py [BUILD_DIR] [--repeats N] [--baseline OTHER_BUILD_DIR]  (make bench-loop)
"""
import argparse
import json
import pathlib
import statistics
import subprocess
import tempfile
import time

root = pathlib.Path(__file__).resolve().parent.parent
p = argparse.ArgumentParser()
p.add_argument("build", nargs="?", default="build")
p.add_argument("--repeats", type=int, default=5)
p.add_argument("--baseline", help="another build directory, timed in the same alternation")
a = p.parse_args()
sdre = str(pathlib.Path(a.build).resolve() / "bin" / "sdre")
baseline = str(pathlib.Path(a.baseline).resolve() / "bin" / "sdre") if a.baseline else None

with tempfile.TemporaryDirectory() as work:
    work = pathlib.Path(work)
    text = (root / "experiments/nakayama2015/bilinear-plant.yaml").read_text()
    text = text.replace("arm: ../../", f"arm: {root}/")
    text = "\n".join(line for line in text.splitlines() if "name: LQR" not in line) + "\n"
    (work / "sdre.yaml").write_text(text)
    # The same experiment with the exact zero-order-hold step instead of CVODE.
    (work / "exact.yaml").write_text(text.replace("plant: {model: bilinear,", "plant: {model: bilinear, integrator: exact,"))
    model = subprocess.run([sdre, "model", "--json", str(root / "data/arms/nakayama2015-printed.yaml")],
                           check=True, capture_output=True, text=True).stdout
    (work / "model.json").write_text(model)

    def timed(command):
        start = time.perf_counter()
        out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
        return time.perf_counter() - start, out

    def sdre_run(name, program=sdre):
        seconds, _ = timed([program, "run", str(work / f"{name}.yaml"), "--out", str(work / name),
                            "--force", "--no-report", "--quiet"])
        timing = json.loads((work / name / "summary.json").read_text())["controllers"][0]["timing"]
        return seconds, timing["total_s"], timing["per_sample_us"]

    runs = {"sdre": [], "exact": []}
    baseline_runs = {"sdre": [], "exact": []}
    # Python's end to end and its loop alone, per integrator; its last final dq_2.
    py = {"rk45": [], "exact": []}
    py_loop = {"rk45": [], "exact": []}
    py_final_dq2 = {}
    for _ in range(a.repeats):
        for name in runs:
            runs[name].append(sdre_run(name))
            if baseline:
                baseline_runs[name].append(sdre_run(name, baseline))
        for integrator in py:
            seconds, out = timed(["/usr/bin/python3", str(root / "benchmarks/python_sdre_loop.py"),
                                  str(work / "model.json"), "--integrator", integrator])
            py[integrator].append(seconds)
            py_loop[integrator].append(json.loads(out)["seconds"])
            py_final_dq2[integrator] = json.loads(out)["final_dq2"]

    def report(name, python, runs=runs):
        end_to_end = statistics.median(r[0] for r in runs[name])
        loop = statistics.median(r[1] for r in runs[name])
        return {"python": python,
                "sdre_run_seconds_median": end_to_end,
                "speedup_of_medians": statistics.median(py[python]) / end_to_end,
                # The sample loop alone (summary.json timing.total_s), against the Python loop's
                # own timer (no interpreter start, no imports): what the fixed costs hide.
                "loop_seconds_median": loop,
                "loop_speedup_of_medians": statistics.median(py_loop[python]) / loop,
                "per_sample_us_last_run": runs[name][-1][2]}

    def final_dq2(name):
        with open(work / name / "SDRE" / "trajectory.csv") as f:
            header, *rows = f.read().split()
        return float(rows[-1].split(",")[header.split(",").index("dq_2")])

    result = {
        "repeats": a.repeats,
        "python_scipy_seconds_median": {k: statistics.median(v) for k, v in py.items()},
        "python_loop_seconds_median": {k: statistics.median(v) for k, v in py_loop.items()},
        "final_dq2_exact_hold": {"sdre": final_dq2("exact"), "python": py_final_dq2["exact"]},
        "sdre_version_seconds_median": statistics.median(
            timed([sdre, "--version"])[0] for _ in range(a.repeats)),
        "cvode": report("sdre", "rk45"),
        "exact_hold": report("exact", "exact"),
        "exact_hold_vs_python_rk45": report("exact", "rk45"),
    }
    if baseline:
        result["baseline"] = {
            "sdre": baseline,
            "sdre_version_seconds_median": statistics.median(
                timed([baseline, "--version"])[0] for _ in range(a.repeats)),
            "cvode": report("sdre", "rk45", baseline_runs),
            "exact_hold": report("exact", "exact", baseline_runs),
            "exact_hold_vs_python_rk45": report("exact", "rk45", baseline_runs),
        }
    print(json.dumps(result, indent=2))
