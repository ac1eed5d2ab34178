#!/usr/bin/python3
"""The issue-4 speed target: the paper's 1 s SDRE run (1,001 samples) on the bilinear plant, end
to end through `sdre run` (process start, YAML, loop, CSV and JSON out; no report), against the
same loop in Python (benchmarks/python_sdre_loop.py: SciPy's CARE at every sample, solve_ivp RK45
per interval). Both are timed in this one script, alternating, so they see the same machine load.
Prints the medians, the ratios and sdre's per-sample cost split, for the plant integrated by CVODE
(the default) and by the exact zero-order-hold step (`plant: {integrator: exact}`).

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
        subprocess.run(command, check=True, capture_output=True)
        return time.perf_counter() - start

    cpp, exact, py = [], [], []
    for _ in range(a.repeats):
        cpp.append(timed([sdre, "run", str(work / "sdre.yaml"), "--out", str(work / "run"), "--force",
                          "--no-report", "--quiet"]))
        exact.append(timed([sdre, "run", str(work / "exact.yaml"), "--out", str(work / "exact"), "--force",
                            "--no-report", "--quiet"]))
        py.append(timed(["/usr/bin/python3", str(root / "benchmarks/python_sdre_loop.py"),
                         str(work / "model.json")]))
    summary = json.loads((work / "run/summary.json").read_text())
    summary_exact = json.loads((work / "exact/summary.json").read_text())
    print(json.dumps({
        "repeats": a.repeats,
        "python_scipy_seconds_median": statistics.median(py),
        "cvode": {"sdre_run_seconds_median": statistics.median(cpp),
                  "speedup_of_medians": statistics.median(py) / statistics.median(cpp),
                  "per_sample_us_last_run": summary["controllers"][0]["timing"]["per_sample_us"]},
        "exact_hold": {"sdre_run_seconds_median": statistics.median(exact),
                       "speedup_of_medians": statistics.median(py) / statistics.median(exact),
                       "per_sample_us_last_run": summary_exact["controllers"][0]["timing"]["per_sample_us"]},
    }, indent=2))
