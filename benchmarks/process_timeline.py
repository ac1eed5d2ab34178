#!/usr/bin/python3
"""Where the wall time of the issue-4 run goes inside the process, against programs that do
nothing: the kernel's exec and exit tracepoints and uprobes at a few functions of each program
(tracefs; needs root), median microseconds per segment over --repeats runs. Each run follows the
Python exact-hold loop (--before python, as every sdre run does in compare_python_loop.py) or
nothing (--before none). The programs, in a shuffled order each repeat:
  sdre          the 1 s exact-hold run of issue4_experiment.py, with probes
  empty-c       a static C `int main() { return 0; }`, with probes
  empty-c++     a static C++ main that writes "" to std::cout (libstdc++'s start-up), with probes
the last two built here with gcc and g++ -O2 -static, and each of the three again from another
file without probes (LABEL-bare): the wall time of LABEL minus LABEL-bare's is what its probes
cost (a hit traps twice, and the first one also maps the uprobe page). "wall" is the parent's
(posix_spawn to waitpid), which also holds the spawn, the exec before its tracepoint and the exit
after it.

Segments (sdre): exec -> libc_start (the static C library's entry) -> prepare_memory (sdre's
.preinit_array: hot pages and the huge-page heap) -> main (the static initialisers between) ->
run_command (CLI11's set-up and parse) -> run_controller (YAML files, arm model, set-up) ->
csv_stream (the controller's set-up) -> csv_finish (the writer thread started, the sample loop,
the metrics) -> run_summary -> exit (summary.json, _Exit).

On this project's machines (benchmarks/README.md, sixteenth session), after a Python run and
without probes, the empty static C and C++ programs took 2.8 ms from spawn to wake-up and sdre
6.3-6.7 ms; the segment of sdre's sample loop took 2.0-2.1 ms.

usage: process_timeline.py [BUILD_DIR] [--repeats N] [--before python|none]
"""
import os
import pathlib
import random
import re
import shutil
import statistics
import subprocess
import tempfile
import time

from issue4_experiment import argument_parser, parse_with_sdre, root, write_experiments

TRACEFS = pathlib.Path("/sys/kernel/tracing")
GROUP = "sdre_timeline"

# (event name, mangled symbol) in the order a run reaches them.
SDRE_PROBES = [
    ("libc_start", "__libc_start_main_impl"),
    ("prepare_memory", "_ZN4sdre3cli12_GLOBAL__N_114prepare_memoryEiPPcS3_"),
    ("main", "main"),
    ("run_command", "_ZN4sdre3cli12_GLOBAL__N_13runERKNS1_17RunCommandOptionsE"),
    ("run_controller", "_ZN4sdre14run_controllerERKNS_16ExperimentConfigERKNS_15ExperimentSetupER"
                       "KNS_16ControllerConfigERKNS_10RunOptionsE"),
    ("csv_stream", "_ZN4sdre19TrajectoryCsvStreamC2ERNS_10TrajectoryERKNSt7__cxx1112basic_string"
                   "IcSt11char_traitsIcESaIcEEE"),
    ("csv_finish", "_ZN4sdre19TrajectoryCsvStream6finishEv"),
    ("run_summary", "_ZN4sdre11run_summaryERKNS_16ExperimentConfigERKSt6vectorINS_13ControllerRun"
                    "ESaIS4_EENS_9RunStatusERKNSt7__cxx1112basic_stringIcSt11char_traitsIcESaIcE"
                    "EE"),
]
REFERENCE_PROBES = [("libc_start", "__libc_start_main_impl"), ("main", "main")]

p = argument_parser(default_repeats=12)
p.add_argument("--before", choices=["python", "none"], default="python")
a, sdre = parse_with_sdre(p)
if not os.access(TRACEFS / "uprobe_events", os.W_OK):
    p.error(f"{TRACEFS}/uprobe_events: not writable (tracefs mounted there, and root, needed)")
for tool in ("gcc", "g++", "nm", "readelf"):
    if shutil.which(tool) is None:
        p.error(f"{tool}: not found (binutils and gcc/g++ build the reference programs)")


def file_offset(program, address):
    """The file offset of virtual address ADDRESS in PROGRAM, from its LOAD program headers."""
    headers = subprocess.run(["readelf", "-lW", program], check=True, capture_output=True,
                             text=True).stdout
    for line in headers.splitlines():
        fields = line.split()
        if fields[:1] == ["LOAD"]:
            offset, vaddr, size = (int(x, 16) for x in (fields[1], fields[2], fields[4]))
            if vaddr <= address < vaddr + size:
                return address - vaddr + offset
    raise SystemExit(f"{program}: address {address:#x} is in no LOAD segment")


def event_tag(label):
    """LABEL as a tracefs event name may spell it."""
    return label.replace("-", "_").replace("+", "x")


def probe_lines(program, tag, probes):
    symbols = {}
    for line in subprocess.run(["nm", "--defined-only", program], check=True,
                               capture_output=True, text=True).stdout.splitlines():
        fields = line.split()
        if len(fields) == 3 and fields[1] in "tT":
            symbols.setdefault(fields[2], int(fields[0], 16))
    lines = []
    for event, symbol in probes:
        if symbol not in symbols:
            raise SystemExit(f"{program}: no function {symbol} (renamed? update SDRE_PROBES in "
                             f"{pathlib.Path(__file__).name})")
        offset = file_offset(program, symbols[symbol])
        lines.append(f"p:{GROUP}/{tag}_{event} {program}:{offset:#x}")
    return lines


def write(path, text, flags=os.O_TRUNC):
    """One write(2) of TEXT to the tracefs file PATH (Python's buffered files seek, which
    tracefs refuses)."""
    try:
        fd = os.open(path, os.O_WRONLY | flags)
        try:
            os.write(fd, text.encode())
        finally:
            os.close(fd)
    except OSError as e:
        raise SystemExit(f"{path}: cannot write {text.strip()!r}: {e.strerror}") from e


def append(path, text):
    write(path, text + "\n", os.O_APPEND)


EVENT = re.compile(r"\s*\S+-(\d+)\s+\[\d+\]\s+\S+\s+([\d.]+): (\w+):(.*)")


def segments(trace, label, tag, names):
    """The durations [us] between the events NAMES (tracefs names TAG_NAME) of the one run of the
    program file LABEL in TRACE."""
    pid, times = None, {}
    for line in trace.splitlines():
        m = EVENT.match(line)
        if not m:
            continue
        event_pid, t, event, rest = m.group(1), float(m.group(2)), m.group(3), m.group(4)
        if event == "sched_process_exec" and rest.split()[0].endswith("/" + label):
            pid, times = event_pid, {"exec": t}
        elif event_pid == pid and event.startswith(tag + "_"):
            times.setdefault(event[len(tag) + 1:], t)
        elif event_pid == pid and event == "sched_process_exit" and "group_dead=true" in rest:
            times["exit"] = t
    order = ["exec"] + names + ["exit"]
    if any(name not in times for name in order):
        return None
    return {f"{x} -> {y}": 1e6 * (times[y] - times[x]) for x, y in zip(order, order[1:])} | {
        "exec -> exit": 1e6 * (times["exit"] - times["exec"])}


with tempfile.TemporaryDirectory() as work:
    work = pathlib.Path(work)
    _, exact = write_experiments(work)
    model = work / "model.json"
    model.write_text(subprocess.run([str(sdre), "model", "--json",
                                     str(root / "data/arms/nakayama2015-printed.yaml")],
                                    check=True, capture_output=True, text=True).stdout)
    (work / "empty.c").write_text("int main(void) { return 0; }\n")
    (work / "empty.cpp").write_text("#include <iostream>\nint main() { std::cout << \"\"; }\n")
    subprocess.run(["gcc", "-O2", "-static", str(work / "empty.c"), "-o", str(work / "empty-c")],
                   check=True)
    subprocess.run(["g++", "-O2", "-static", str(work / "empty.cpp"), "-o",
                    str(work / "empty-c++")], check=True)
    shutil.copy2(sdre, work / "sdre")
    probes = {"sdre": SDRE_PROBES, "empty-c": REFERENCE_PROBES, "empty-c++": REFERENCE_PROBES}
    for label in probes:
        shutil.copy2(work / label, work / f"{label}-bare")  # uprobes belong to a file
    run_args = ["run", str(exact), "--out", str(work / "out"), "--force", "--no-report", "--quiet"]
    programs = {}
    for label in probes:
        for name in (label, f"{label}-bare"):
            programs[name] = [str(work / name)] + (run_args if label == "sdre" else [])
    python_loop = ["/usr/bin/python3", str(root / "benchmarks/python_sdre_loop.py"), str(model),
                   "--integrator", "exact"]

    events = [TRACEFS / "events/sched" / e / "enable"
              for e in ("sched_process_exec", "sched_process_exit")]
    added = []
    try:
        for label, program_probes in probes.items():
            for line in probe_lines(programs[label][0], event_tag(label), program_probes):
                append(TRACEFS / "uprobe_events", line)
                added.append(line.split()[0][2:])
        write(TRACEFS / "events" / GROUP / "enable", "1")
        for e in events:
            write(e, "1")
        write(TRACEFS / "buffer_size_kb", "4096")
        write(TRACEFS / "tracing_on", "1")

        walls = {label: [] for label in programs}
        found = {label: [] for label in probes}
        devnull = [(os.POSIX_SPAWN_OPEN, 1, "/dev/null", os.O_WRONLY, 0)]
        order = random.Random(2015)
        for _ in range(a.repeats):
            for label in order.sample(list(programs), len(programs)):
                if a.before == "python":
                    subprocess.run(python_loop, check=True, capture_output=True)
                write(TRACEFS / "trace", "")
                start = time.perf_counter()
                pid = os.posix_spawn(programs[label][0], programs[label], os.environ,
                                     file_actions=devnull)
                _, status = os.waitpid(pid, 0)
                walls[label].append(time.perf_counter() - start)
                if os.waitstatus_to_exitcode(status) != 0:
                    raise SystemExit(f"{label}: exited with {os.waitstatus_to_exitcode(status)}")
                if label in probes:
                    trace = (TRACEFS / "trace").read_text()
                    result = segments(trace, label, event_tag(label), [e for e, _ in probes[label]])
                    if result is not None:
                        found[label].append(result)
    finally:
        write(TRACEFS / "tracing_on", "0")
        for e in events:
            write(e, "0")
        if added:
            write(TRACEFS / "events" / GROUP / "enable", "0")
            for name in added:
                append(TRACEFS / "uprobe_events", f"-:{name}")

print(f"{a.repeats} runs each, after {'the Python loop' if a.before == 'python' else 'nothing'}; "
      "medians [us]")
print("the probes' cost (LABEL's wall minus LABEL-bare's) lies inside LABEL's segments, most of it "
      "in the one after the first probe")
for label in probes:
    wall, bare = (1e6 * statistics.median(walls[name]) for name in (label, f"{label}-bare"))
    print(f"\n{label}: wall {wall:.0f}, without probes {bare:.0f}; the {len(probes[label])} "
          f"probes' cost {wall - bare:.0f}")
    if not found[label]:
        print("  (no complete trace: the trace buffer lost events?)")
        continue
    for segment in found[label][0]:
        values = [r[segment] for r in found[label]]
        print(f"  {segment:34s} {statistics.median(values):7.0f}   "
              f"(min {min(values):.0f}, max {max(values):.0f}, {len(values)} runs)")
