#!/usr/bin/python3
"""The issue-4 speed target: the paper's 1 s SDRE run (1,001 samples) on the bilinear plant, end
to end through `sdre run` (process start, YAML, loop, CSV and JSON out; no report), against the
same loop in Python (benchmarks/python_sdre_loop.py: SciPy's CARE at every sample, solve_ivp RK45
per interval). Both are timed in this one script, alternating, so they see the same machine load.
Prints the medians, the ratios and sdre's per-sample cost split, for the plant integrated by CVODE
(the default) and by the exact zero-order-hold step (`plant: {integrator: exact}`); also the sample
loops alone (each program's own loop timer) and `sdre --version` (the process start and dynamic
loading that every run pays).

usage: compare_python_loop.py [BUILD_DIR] [--repeats N]     (make bench-loop)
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
a = p.parse_args()
sdre = str(pathlib.Path(a.build).resolve() / "bin" / "sdre")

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

    def sdre_run(name):
        seconds, _ = timed([sdre, "run", str(work / f"{name}.yaml"), "--out", str(work / name),
                            "--force", "--no-report", "--quiet"])
        timing = json.loads((work / name / "summary.json").read_text())["controllers"][0]["timing"]
        return seconds, timing["total_s"], timing["per_sample_us"]

    runs = {"sdre": [], "exact": []}
    py, py_loop = [], []
    for _ in range(a.repeats):
        for name in runs:
            runs[name].append(sdre_run(name))
        seconds, out = timed(["/usr/bin/python3", str(root / "benchmarks/python_sdre_loop.py"),
                              str(work / "model.json")])
        py.append(seconds)
        py_loop.append(json.loads(out)["seconds"])

    def report(name):
        end_to_end = statistics.median(r[0] for r in runs[name])
        loop = statistics.median(r[1] for r in runs[name])
        return {"sdre_run_seconds_median": end_to_end,
                "speedup_of_medians": statistics.median(py) / end_to_end,
                # The sample loop alone (summary.json timing.total_s), against the Python loop's
                # own timer (no interpreter start, no imports): what the fixed costs hide.
                "loop_seconds_median": loop,
                "loop_speedup_of_medians": statistics.median(py_loop) / loop,
                "per_sample_us_last_run": runs[name][-1][2]}

    print(json.dumps({
        "repeats": a.repeats,
        "python_scipy_seconds_median": statistics.median(py),
        "python_loop_seconds_median": statistics.median(py_loop),
        "sdre_version_seconds_median": statistics.median(
            timed([sdre, "--version"])[0] for _ in range(a.repeats)),
        "cvode": report("sdre"),
        "exact_hold": report("exact"),
    }, indent=2))
