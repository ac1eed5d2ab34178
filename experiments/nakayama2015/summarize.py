#!/usr/bin/python3
"""Prints the table of experiments/nakayama2015/README.md from the runs of
`make study-nakayama2015` (OUT/nakayama2015/<experiment>/summary.json).

usage: summarize.py [OUT_DIR]   (default: out)
"""
import json
import math
import pathlib
import sys

import numpy as np

out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "out") / "nakayama2015"
print("| experiment | controller | settling [s] | IAE [rad s] | overshoot Δq2 [deg] | max Δq1 [deg]"
      " | peak tension [N] | slack samples | outside fit | fallbacks |")
print("|---|---|---|---|---|---|---|---|---|---|")
for summary_path in sorted(out.glob("*/summary.json")):
    summary = json.loads(summary_path.read_text())
    for c in summary["controllers"]:
        m = c["metrics"]
        data = np.genfromtxt(summary_path.parent / c["trajectory"], delimiter=",", names=True)
        settle = m["settling_time_s"]
        print(f"| {summary_path.parent.name} | {c['name']} | "
              f"{'not settled' if settle is None else f'{settle:.3f}'} | {m['iae']:.4f} | "
              f"{m['overshoot_deg']:.1f} | {math.degrees(np.abs(data['dq_1']).max()):.1f} | "
              f"{m['peak_tension_N']:.0f} | {m['slack_samples']} | {m['out_of_range_samples']} | "
              f"{c['solver']['fallbacks']} |")
