#!/usr/bin/python3
"""The issue-4 speed target: the paper's 1 s SDRE run (1,001 samples) on the bilinear plant, end to
end through `sdre run` (process start, YAML, loop, CSV and JSON out; no report), against the same
loop in Python (benchmarks/python_sdre_loop.py: SciPy's CARE at every sample). Each of sdre's two
integrators is paired with its Python counterpart: CVODE (the default) with solve_ivp RK45 at the
same tolerances, and the exact zero-order-hold step (`plant: {integrator: exact}`) with the same
step through scipy.linalg.expm. The exact hold against RK45 is reported too
("exact_hold_vs_python_rk45"): the comparison of earlier sessions. Python's loop is timed twice:
bare (it records nothing and writes nothing, the comparison of the sessions before the fifteenth),
and with --out, where it also records and writes what `sdre run` writes, worked out over all
samples at once after the loop ("cvode_same_outputs", "exact_hold_same_outputs": the two programs
doing the same job; tests/experiments/reference_loop_test.cpp checks that the files agree). All are
timed in this one script, alternating, so they see the same machine load. Prints the medians, the
ratios and sdre's per-sample cost split; also the sample loops alone (each program's own loop
timer), the largest joint-angle gaps between the loops over the whole run (sdre's exact hold
against Python's: the same discretisation, they agree to roundoff; and each adaptive loop against
its program's exact hold, which is the sampled-data loop's exact solution: what the tolerances
buy), and `sdre --version` (the process start, and in the static program also its first C++
exception: CLI11 throws to report the version; benchmarks/README.md, seventh session). With
--baseline OTHER_BUILD_DIR, that build's `sdre` is timed in the same alternation too and reported
under "baseline", against the same Python medians.

Each program is run from --copies fresh copies of its file, in turn (default 4; 1: the build's
own file). On these machines the same bytes run from two files differed by up to 9 % in wall
time, steadily, whatever the order (benchmarks/README.md, tenth session): where a file's pages
sit in memory is a draw, and one file is one draw.

usage: compare_python_loop.py [BUILD_DIR] [--repeats N] [--baseline OTHER_BUILD_DIR] [--copies K]
       (make bench-loop)
"""
import argparse
import json
import pathlib
import random
import shutil
import statistics
import subprocess
import tempfile
import time

from issue4_experiment import write_experiments

root = pathlib.Path(__file__).resolve().parent.parent
p = argparse.ArgumentParser()
p.add_argument("build", nargs="?", default="build")
p.add_argument("--repeats", type=int, default=5)
p.add_argument("--baseline", help="another build directory, timed in the same alternation")
p.add_argument("--copies", type=int, default=4, help="run each sdre from this many copies in turn")
a = p.parse_args()
if a.copies < 1:
    p.error("--copies: expected 1 or more")
sdre = str(pathlib.Path(a.build).resolve() / "bin" / "sdre")
baseline = str(pathlib.Path(a.baseline).resolve() / "bin" / "sdre") if a.baseline else None

with tempfile.TemporaryDirectory() as work:
    work = pathlib.Path(work)
    write_experiments(work)  # sdre.yaml (CVODE) and exact.yaml (the exact hold)
    def copies(program, label):
        """The program's own file (--copies 1) or that many fresh copies of it."""
        if a.copies == 1:
            return [program]
        (work / "programs").mkdir(exist_ok=True)
        return [shutil.copy2(program, work / "programs" / f"{label}-{i}") for i in range(a.copies)]

    sdre_files = copies(sdre, "sdre")
    baseline_files = copies(baseline, "baseline") if baseline else []
    model = subprocess.run([sdre, "model", "--json", str(root / "data/arms/nakayama2015-printed.yaml")],
                           check=True, capture_output=True, text=True).stdout
    (work / "model.json").write_text(model)

    def timed(command):
        start = time.perf_counter()
        out = subprocess.run(command, check=True, capture_output=True, text=True).stdout
        return time.perf_counter() - start, out

    def sdre_run(name, repeat, files=sdre_files):
        out = work / f"{name}-{'baseline' if files is baseline_files else 'sdre'}"
        program = str(files[repeat % len(files)])
        seconds, _ = timed([program, "run", str(work / f"{name}.yaml"), "--out", str(out),
                            "--force", "--no-report", "--quiet"])
        timing = json.loads((out / "summary.json").read_text())["controllers"][0]["timing"]
        return seconds, timing["total_s"], timing["per_sample_us"], timing.get("cpu", -1)

    runs = {"sdre": [], "exact": []}
    baseline_runs = {"sdre": [], "exact": []}
    # Python's end to end and its loop alone, per integrator; "-outputs": with --out, the loop
    # also records and writes what `sdre run` writes (trajectory.csv's columns, summary.json's
    # metrics), so that the two programs do the same job.
    variants = ["rk45", "exact", "rk45-outputs", "exact-outputs"]
    py = {v: [] for v in variants}
    py_loop = {v: [] for v in variants}
    py_cpu = {v: [] for v in variants}  # the CPU each run's loop ended on
    def python_run(variant):
        integrator, outputs = variant.split("-")[0], variant.endswith("-outputs")
        seconds, out = timed(["/usr/bin/python3", str(root / "benchmarks/python_sdre_loop.py"),
                              str(work / "model.json"), "--integrator", integrator]
                             + (["--out", str(work / f"python-{variant}")] if outputs else []))
        py[variant].append(seconds)
        py_loop[variant].append(json.loads(out)["seconds"])
        py_cpu[variant].append(json.loads(out)["cpu"])

    # One repeat runs every program once, in an order drawn afresh for each repeat (seeded): here
    # a process started 30-150 ms after a large one (Python) has exited took up to 1 ms longer to
    # reach its first code (the exec and the C library's start), so in a fixed order a program's
    # place decides part of its time (the same binary in the baseline's place took 13-17 % longer
    # end to end; benchmarks/README.md, eleventh session). Shuffled, every program has every place.
    jobs = [lambda repeat, name=name: runs[name].append(sdre_run(name, repeat)) for name in runs]
    if baseline:
        jobs += [lambda repeat, name=name: baseline_runs[name].append(
            sdre_run(name, repeat, baseline_files)) for name in runs]
    jobs += [lambda repeat, variant=variant: python_run(variant) for variant in py]
    order = random.Random(2015)
    for repeat in range(a.repeats):
        for job in order.sample(jobs, len(jobs)):
            job(repeat)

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
                "per_sample_us_last_run": runs[name][-1][2],
                "by_cpu": by_cpu(name, python, runs)}

    def by_cpu(name, python, runs):
        """The same medians over the runs whose loop ended on each CPU: the CPUs of these machines
        are not equally fast (one ran Python's loop 1.6x and sdre's 1.3x slower than the other),
        and a run lands on either, so the medians above mix the two."""
        result = {}
        for cpu in sorted((set(py_cpu[python]) | {r[3] for r in runs[name]}) - {-1}):
            p = [t for t, c in zip(py[python], py_cpu[python]) if c == cpu]
            q = [r[0] for r in runs[name] if r[3] == cpu]
            result[str(cpu)] = {"python_runs": len(p), "sdre_runs": len(q)}
            if p and q:
                result[str(cpu)].update({
                    "python_seconds_median": statistics.median(p),
                    "sdre_run_seconds_median": statistics.median(q),
                    "speedup_of_medians": statistics.median(p) / statistics.median(q)})
        return result

    def joint_angles(path):
        """Columns dq_1..dq_N of a CSV with a header line, as rows of floats."""
        with open(path) as f:
            header, *rows = f.read().split()
        columns = [i for i, name in enumerate(header.split(",")) if name.startswith("dq_")]
        return [[float(row.split(",")[i]) for i in columns] for row in rows]

    def largest_gap(a, b):
        return max(abs(p - q) for row_a, row_b in zip(a, b) for p, q in zip(row_a, row_b))

    # The trajectories compared: sdre's last runs, and an untimed Python run of each loop.
    python_dq = {}
    for integrator in ("rk45", "exact"):
        path = work / f"python-{integrator}.csv"
        subprocess.run(["/usr/bin/python3", str(root / "benchmarks/python_sdre_loop.py"),
                        str(work / "model.json"), "--integrator", integrator, "--trajectory",
                        str(path)], check=True, capture_output=True)
        python_dq[integrator] = joint_angles(path)
    sdre_dq = {name: joint_angles(work / f"{name}-sdre" / "SDRE" / "trajectory.csv")
               for name in runs}

    result = {
        "repeats": a.repeats,
        "copies": a.copies,
        "python_scipy_seconds_median": {k: statistics.median(v) for k, v in py.items()},
        "python_loop_seconds_median": {k: statistics.median(v) for k, v in py_loop.items()},
        "largest_joint_gap_rad": {
            "sdre_exact_hold_vs_python_exact": largest_gap(sdre_dq["exact"], python_dq["exact"]),
            "sdre_cvode_vs_sdre_exact_hold": largest_gap(sdre_dq["sdre"], sdre_dq["exact"]),
            "python_rk45_vs_python_exact": largest_gap(python_dq["rk45"], python_dq["exact"]),
        },
        "sdre_version_seconds_median": statistics.median(
            timed([str(sdre_files[i % len(sdre_files)]), "--version"])[0]
            for i in range(a.repeats)),
        "cvode": report("sdre", "rk45"),
        "exact_hold": report("exact", "exact"),
        "exact_hold_vs_python_rk45": report("exact", "rk45"),
        "cvode_same_outputs": report("sdre", "rk45-outputs"),
        "exact_hold_same_outputs": report("exact", "exact-outputs"),
    }
    if baseline:
        result["baseline"] = {
            "sdre": baseline,
            "sdre_version_seconds_median": statistics.median(
                timed([str(baseline_files[i % len(baseline_files)]), "--version"])[0]
                for i in range(a.repeats)),
            "cvode": report("sdre", "rk45", baseline_runs),
            "exact_hold": report("exact", "exact", baseline_runs),
            "exact_hold_vs_python_rk45": report("exact", "rk45", baseline_runs),
            "cvode_same_outputs": report("sdre", "rk45-outputs", baseline_runs),
            "exact_hold_same_outputs": report("exact", "exact-outputs", baseline_runs),
        }
    print(json.dumps(result, indent=2))
