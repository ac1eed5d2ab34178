#!/usr/bin/python3
"""The report of one `sdre tune`: convergence, trade-off and responses in one HTML page.

Usage: /usr/bin/python3 analysis/plots/tuning_report.py DIR

Reads DIR/tuning.json and the verification run DIR/best/ (summary.json and the trajectory.csv of
its controllers "tuned" and "baseline"); writes DIR/figures/{convergence,tradeoff,response}.png
and .svg, and DIR/tuning.html (figures embedded as base64 PNG, no external files).

Exit codes: 0 written; 2 an input file is missing or malformed (one line naming it); 3 numpy or
matplotlib cannot be imported. Run it with /usr/bin/python3 (Debian's numpy and matplotlib).
"""

import base64
import csv
import html
import io
import json
import math
import os
import sys

EXIT_INPUT = 2
EXIT_ENVIRONMENT = 3


class ReportError(Exception):
    pass


def load_json(path, what):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except FileNotFoundError:
        raise ReportError(f"{path}: file not found (expected {what})")
    except (OSError, ValueError) as e:
        raise ReportError(f"{path}: cannot read as JSON: {e}")


def require(obj, key, path, kind):
    if not isinstance(obj, dict) or key not in obj or not isinstance(obj[key], kind):
        raise ReportError(f"{path}: key '{key}' missing or not a {kind.__name__}")
    return obj[key]


def load_trajectory(path):
    try:
        with open(path, newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
    except FileNotFoundError:
        raise ReportError(f"{path}: file not found (expected a trajectory.csv of `sdre run`)")
    if len(rows) < 2 or "t" not in rows[0]:
        raise ReportError(f"{path}: expected a header with 't' and one row per sample")
    header = rows[0]
    try:
        data = [[float(v) for v in r] for r in rows[1:] if r]
    except ValueError as e:
        raise ReportError(f"{path}: not a number: {e}")
    cols = {name: [row[i] for row in data] for i, name in enumerate(header)}
    return cols


def figure_png(fig, figures_dir, stem):
    fig.savefig(os.path.join(figures_dir, stem + ".png"), dpi=120, bbox_inches="tight")
    fig.savefig(os.path.join(figures_dir, stem + ".svg"), bbox_inches="tight")
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120, bbox_inches="tight")
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return EXIT_INPUT
    out_dir = argv[1]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        print(f"tuning_report: cannot import matplotlib under {sys.executable}: {e}", file=sys.stderr)
        return EXIT_ENVIRONMENT

    tuning_path = os.path.join(out_dir, "tuning.json")
    tuning = load_json(tuning_path, "the tuning.json written by `sdre tune`")
    history = require(tuning, "history", tuning_path, list)
    if not history:
        raise ReportError(f"{tuning_path}: the history is empty (the study was interrupted "
                          f"before its first evaluation)")
    figures_dir = os.path.join(out_dir, "figures")
    os.makedirs(figures_dir, exist_ok=True)
    images = []

    # Convergence: best feasible settling time (sample grid) and objective J so far, and the
    # least constraint violation so far (right axis). The evaluation axis is the history's order:
    # a stage's parallel starts one after the other, in start order.
    fig, ax = plt.subplots(figsize=(7, 4))
    best_t, best_j, least = math.inf, math.inf, math.inf
    t_curve, j_curve, v_curve = [], [], []
    for h in history:
        if h.get("feasible"):
            if h.get("settling_time_s") is not None:
                best_t = min(best_t, h["settling_time_s"])
            best_j = min(best_j, h.get("objective", math.inf))
        least = min(least, h.get("violation", math.inf))
        t_curve.append(best_t if math.isfinite(best_t) else float("nan"))
        j_curve.append(best_j if math.isfinite(best_j) else float("nan"))
        v_curve.append(least)
    n = list(range(len(history)))
    ax.step(n, t_curve, where="post", label="best feasible settling time [s]")
    ax.step(n, j_curve, where="post", linestyle="--", label="best feasible objective J [s]")
    right = ax.twinx()
    # A log axis has no place for g <= 0: the curve stops where a feasible point was found.
    right.step(n, [v if v > 0 else float("nan") for v in v_curve], where="post", color="tab:red",
               alpha=0.6, label="least violation max g so far, until feasible (right)")
    right.set_yscale("log")
    right.set_ylabel("max normalised constraint g (≤ 0 feasible)")
    last = None
    labelled = 0
    for i, h in enumerate(history):
        if h.get("stage") != last:
            last = h.get("stage")
            ax.axvline(i, color="0.8", linewidth=0.8)
            # Alternate heights: the baseline and the first stage start one evaluation apart.
            ax.text(i + 1, 0.02 + 0.06 * (labelled % 2), last, transform=ax.get_xaxis_transform(),
                    fontsize=7, color="0.4")
            labelled += 1
    ax.set_xlabel("evaluation (history order)")
    ax.set_ylabel("s")
    ax.set_title("Convergence")
    lines = ax.get_legend_handles_labels()
    rlines = right.get_legend_handles_labels()
    ax.legend(lines[0] + rlines[0], lines[1] + rlines[1], fontsize=8, loc="upper right")
    images.append(("Convergence: best so far against evaluations", figure_png(fig, figures_dir, "convergence")))
    plt.close(fig)

    # Trade-off: settling time against peak tension, every evaluation that settled.
    fig, ax = plt.subplots(figsize=(7, 4.5))
    groups = {"feasible": ([], []), "infeasible": ([], [])}

    def peak(h):
        # The peak tension over the constraint window when the study constrains it, else the run's.
        c = h.get("constraints", {}).get("peak_tension_N", {})
        return c.get("value") if c.get("value") is not None else h.get("peak_tension_N", float("nan"))

    windowed = "peak_tension_N" in tuning.get("study", {}).get("constraints", {}).get("limits", {})
    for h in history:
        t = h.get("settling_time_s")
        if t is None or h.get("failed"):
            continue
        g = groups["feasible" if h.get("feasible") else "infeasible"]
        g[0].append(peak(h))
        g[1].append(t)
    ax.scatter(*groups["infeasible"], s=12, c="tab:red", alpha=0.5, label="infeasible")
    ax.scatter(*groups["feasible"], s=14, c="tab:green", label="feasible")
    for key, marker, color in (("baseline", "s", "k"), ("best", "*", "tab:blue")):
        b = tuning.get(key)
        if isinstance(b, dict) and b.get("settling_time_s") is not None:
            ax.scatter([peak(b)], [b["settling_time_s"]], marker=marker, s=120,
                       c=color, label=key, zorder=5)
    limits = tuning.get("study", {}).get("constraints", {}).get("limits", {})
    if "peak_tension_N" in limits:
        ax.axvline(limits["peak_tension_N"]["limit"], color="tab:red", linestyle=":",
                   label="peak tension limit")
    ax.set_xscale("log")
    window = tuning.get("study", {}).get("constraints", {}).get("from_time_s", 0)
    ax.set_xlabel(f"peak tension for t ≥ {window} s [N] (worst initial state)" if windowed
                  else "peak tension over the run [N] (worst initial state)")
    ax.set_ylabel("settling time [s]")
    ax.set_title("Trade-off over all evaluations that settled")
    ax.legend(fontsize=8)
    images.append(("Trade-off: settling time against peak tension", figure_png(fig, figures_dir, "tradeoff")))
    plt.close(fig)

    # Responses of the verification run: baseline and tuned overlaid, per joint.
    best_dir = os.path.join(out_dir, "best")
    summary_path = os.path.join(best_dir, "summary.json")
    summary = load_json(summary_path, "the summary.json of the verification run")
    controllers = require(summary, "controllers", summary_path, list)
    curves = []
    for c in controllers:
        curves.append((c.get("name"), load_trajectory(os.path.join(best_dir, c["trajectory"]))))
    joints = sorted(k for k in curves[0][1] if k.startswith("dq_"))
    fig, axes = plt.subplots(len(joints), 1, figsize=(7, 2.6 * len(joints)), sharex=True, squeeze=False)
    for j, key in enumerate(joints):
        ax = axes[j][0]
        for name, cols in curves:
            ax.plot(cols["t"], [math.degrees(v) for v in cols[key]], label=name)
        ax.set_ylabel(f"Δq{key[3:]} [deg]")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=8)
    axes[-1][0].set_xlabel("t [s]")
    axes[0][0].set_title("Verification run (best.yaml): baseline and tuned")
    images.append(("Responses: baseline and tuned", figure_png(fig, figures_dir, "response")))
    plt.close(fig)

    def fmt(v):
        if isinstance(v, bool):  # before the number test: a bool is an int in Python
            return "yes" if v else "no"
        return "—" if v is None else (f"{v:.6g}" if isinstance(v, (int, float)) else html.escape(str(v)))

    rows = []
    verification = tuning.get("verification", {})
    for key in ("tuned", "baseline"):
        v = verification.get(key, {})
        cons = ", ".join(f"{html.escape(n)} {fmt(c.get('value'))} ({'ok' if c.get('satisfied') else 'violated'})"
                         for n, c in v.get("constraints", {}).items())
        rows.append(f"<tr><td>{key}</td><td>{fmt(v.get('settling_time_s'))}</td>"
                    f"<td>{fmt(v.get('peak_tension_N'))}</td><td>{cons}</td></tr>")
    best = tuning.get("best", {})
    note = ""
    if not tuning.get("feasible_found", False):
        note = (f"<p><b>No evaluated point satisfies every constraint.</b> Shown: the least-violating "
                f"point; binding constraint: {html.escape(str(best.get('binding_constraint')))}.</p>")
    body = "\n".join(f"<h2>{html.escape(t)}</h2><img src='data:image/png;base64,{img}'>" for t, img in images)
    page = f"""<!doctype html><html><head><meta charset="utf-8"><title>sdre tune</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:auto}}td,th{{padding:0.2em 0.6em;border-bottom:1px solid #ddd}}</style>
</head><body><h1>sdre tune: {html.escape(str(tuning.get('study', {}).get('file', '')))}</h1>
<p>Status: {html.escape(str(tuning.get('status')))}; {tuning.get('evaluations')} evaluations;
speed-up of the tuned weights over the baseline in the verification run:
{fmt(verification.get('speedup'))}; reproduces the study: {fmt(verification.get('reproduces_study'))}.</p>
{note}
<p>Tuned Q = {html.escape(json.dumps(best.get('Q')))}, R = {html.escape(json.dumps(best.get('R')))}</p>
<table><tr><th>controller</th><th>settling time [s]</th><th>peak tension, whole run from t = 0 [N]</th><th>constraints (window from {fmt(tuning.get('study', {}).get('constraints', {}).get('from_time_s'))} s)</th></tr>
{''.join(rows)}</table>
{body}
</body></html>
"""
    path = os.path.join(out_dir, "tuning.html")
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(tmp, path)
    print(path)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    except ReportError as e:
        print(f"tuning_report: {e}", file=sys.stderr)
        sys.exit(EXIT_INPUT)
