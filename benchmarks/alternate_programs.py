#!/usr/bin/python3
"""Runs several commands alternately, N times each, and prints each one's median wall time, CPU
time and page faults (from wait4's rusage), with the wall-time ratio to the first command. The
commands see the same machine load, which on these machines moves more between minutes than
between two builds; see benchmarks/README.md.

usage: alternate_programs.py N 'LABEL|ENV=VALUE,...|COMMAND ARGS...' ...
  e.g. alternate_programs.py 40 'before||/tmp/old/bin/sdre run e.yaml --out o --force --quiet' \\
                                'after||build/bin/sdre run e.yaml --out o --force --quiet'
The standard output of the commands goes to /dev/null; a command that fails stops the script.
"""
import os
import shlex
import statistics
import sys
import time

if len(sys.argv) < 3:
    sys.exit(__doc__)
repeats = int(sys.argv[1])
commands = []
for spec in sys.argv[2:]:
    parts = spec.split("|")
    if len(parts) != 3:
        sys.exit(f"alternate_programs.py: '{spec}': expected LABEL|ENV|COMMAND")
    label, env_text, command = parts
    env = dict(os.environ)
    for assignment in filter(None, env_text.split(",")):
        key, _, value = assignment.partition("=")
        env[key] = value
    commands.append((label, env, shlex.split(command)))

runs = {label: [] for label, _, _ in commands}
devnull = [(os.POSIX_SPAWN_OPEN, 1, "/dev/null", os.O_WRONLY, 0)]
for _ in range(repeats):
    for label, env, argv in commands:
        start = time.perf_counter()
        pid = os.posix_spawnp(argv[0], argv, env, file_actions=devnull)
        _, status, usage = os.wait4(pid, 0)
        wall = time.perf_counter() - start
        if status != 0:
            code = os.waitstatus_to_exitcode(status)  # negative: killed by that signal
            sys.exit(f"alternate_programs.py: {label}: {' '.join(argv)} exited with {code}")
        runs[label].append((wall, usage.ru_utime + usage.ru_stime, usage.ru_minflt))

first = None
for label, samples in runs.items():
    wall = statistics.median(s[0] for s in samples) * 1e3
    cpu = statistics.median(s[1] for s in samples) * 1e3
    faults = statistics.median(s[2] for s in samples)
    first = first or wall
    print(f"{label:16s} wall {wall:8.3f} ms ({wall / first:5.3f})  cpu {cpu:7.2f} ms  "
          f"page faults {faults:.0f}")
