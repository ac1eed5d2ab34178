#!/usr/bin/python3
"""How much of an `sdre run`'s wall time is the machine's state rather than sdre: the issue-4 run
(1 s, bilinear plant, exact hold, no report), timed as compare_python_loop.py times it, after each
of these, in a shuffled order every repeat:
  back-to-back   right after another `sdre run`
  sleep-0.05     50 ms idle
  sleep-0.2      0.2 s idle
  spin-0.6       0.6 s of CPU-bound Python in this process (what a Python loop run leaves behind)
and, after the same states, /bin/true: a process that does nothing, for what every process pays.
Prints the medians [ms]. On this project's machines (benchmarks/README.md, fifteenth session,
--repeats 12) a run right after another took 4.94 ms, one after 0.2 s idle 5.38 ms and one after
the spin 5.62 ms, and /bin/true 1.82, 2.35 and 2.40 ms: in the loop comparison every sdre run
follows a Python run, so it is always the slow case.

usage: machine_state_probe.py [BUILD_DIR] [--repeats N]
"""
import pathlib
import random
import statistics
import subprocess
import tempfile
import time

from issue4_experiment import argument_parser, parse_with_sdre, write_experiments

p = argument_parser(default_repeats=15)
a, sdre = parse_with_sdre(p)

with tempfile.TemporaryDirectory() as work:
    work = pathlib.Path(work)
    _, exact = write_experiments(work)
    run = [str(sdre), "run", str(exact), "--out", str(work / "out"), "--force", "--no-report",
           "--quiet"]
    programs = {"sdre run": run, "/bin/true": ["/bin/true"]}

    def timed(command):
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True)
        return time.perf_counter() - start

    def spin(seconds):
        until = time.perf_counter() + seconds
        while time.perf_counter() < until:
            pass

    states = {"back-to-back": lambda: timed(run), "sleep-0.05": lambda: time.sleep(0.05),
              "sleep-0.2": lambda: time.sleep(0.2), "spin-0.6": lambda: spin(0.6)}
    times = {(state, program): [] for state in states for program in programs}
    order = random.Random(2015)
    for _ in range(a.repeats):
        for state, program in order.sample(list(times), len(times)):
            states[state]()
            times[(state, program)].append(timed(programs[program]))
    print(f"{'after':<14} " + " ".join(f"{program:>10}" for program in programs)
          + f"   [ms, medians of {a.repeats}]")
    for state in states:
        medians = [1e3 * statistics.median(times[(state, program)]) for program in programs]
        print(f"{state:<14} " + " ".join(f"{median:>10.3f}" for median in medians))
