#!/usr/bin/python3
"""The report of one `sdre run`: the paper's figures 4-10 and a self-contained HTML page.

Usage: /usr/bin/python3 analysis/plots/run_report.py RUN_DIR

Reads RUN_DIR/summary.json and the trajectory.csv of every controller it lists, writes
RUN_DIR/figures/<figure>.png and .svg and RUN_DIR/report.html (figures embedded as base64 PNG,
no external CSS or JavaScript), and prints the path of report.html.

Exit codes: 0 written; 2 an input file is missing or not in the expected format (the message
names the file and what was expected); 3 numpy or matplotlib cannot be imported.

Run it with /usr/bin/python3: Debian's numpy and matplotlib import only under that interpreter.
"""

import base64
import csv
import datetime
import json
import math
import os
import re
import sys

from report_common import script_main
from report_common import (CSS, EXIT_ENVIRONMENT, EXIT_INPUT, V_SPLIT_S, EnvironmentError_,
                           Figures, ReportError, draw_lyapunov, esc, fmt_number, fmt_value,
                           key_value_table)
from report_common import controller_line as _controller_line
from report_common import log_decades as _log_decades
from report_common import window as _window

STATUSES = ("complete", "failed", "interrupted")
# Column families of trajectory.csv: joint errors, joint rates (N each), motor offsets,
# elongations, tensions (M each); the scalars after them.
JOINT_FAMILIES = ("dq", "dqdot")
TENDON_FAMILIES = ("u", "l", "tension")
REQUIRED_SCALARS = ("t", "V", "solve_us", "fallback")
OPTIONAL_SCALARS = ("Vdot", "xDx", "lambda_max")  # drawn when present, ignored otherwise


# --------------------------------------------------------------------------------------------
# Input
# --------------------------------------------------------------------------------------------

def load_summary(run_dir):
    path = os.path.join(run_dir, "summary.json")
    if not os.path.isdir(run_dir):
        raise ReportError(f"{run_dir}: no such run directory (expected the --out DIR of `sdre run`)")
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        raise ReportError(f"{path}: file not found (expected the summary.json written by `sdre run`)")
    except (OSError, UnicodeDecodeError) as e:
        raise ReportError(f"{path}: cannot read: {e}")
    try:
        summary = json.loads(text)
    except json.JSONDecodeError as e:
        raise ReportError(f"{path}: not valid JSON (line {e.lineno}, column {e.colno}: {e.msg})")
    if not isinstance(summary, dict):
        raise ReportError(f"{path}: expected a JSON object at the top level")
    status = summary.get("status")
    if status not in STATUSES:
        raise ReportError(f"{path}: key 'status' must be one of {', '.join(STATUSES)}, "
                          f"found {json.dumps(status)}")
    for key in ("experiment", "versions"):
        if key in summary and not isinstance(summary[key], dict):
            raise ReportError(f"{path}: key '{key}' must be an object")
    controllers = summary.get("controllers")
    if not isinstance(controllers, list) or not controllers:
        raise ReportError(f"{path}: key 'controllers' must be a non-empty list")
    names = set()
    for i, c in enumerate(controllers):
        where = f"{path}: controllers[{i}]"
        if not isinstance(c, dict):
            raise ReportError(f"{where}: expected an object")
        name = c.get("name")
        if not isinstance(name, str) or not name:
            raise ReportError(f"{where}: key 'name' must be a non-empty string")
        if name in names:
            raise ReportError(f"{where}: duplicate controller name {json.dumps(name)}")
        names.add(name)
        if not isinstance(c.get("trajectory"), str) or not c["trajectory"]:
            raise ReportError(f"{where} ({name}): key 'trajectory' must be a path relative to "
                              f"the run directory, e.g. \"{name}/trajectory.csv\"")
        for key in ("metrics", "solver"):
            if key in c and not isinstance(c[key], dict):
                raise ReportError(f"{where} ({name}): key '{key}' must be an object")
    return summary


def _family_columns(header, family, path):
    """Indices of columns family_1..family_K (in index order); K = 0 if none."""
    pattern = re.compile(rf"^{family}_(\d+)$")
    found = {}
    for col, name in enumerate(header):
        m = pattern.match(name)
        if m:
            found[int(m.group(1))] = col
    if found and sorted(found) != list(range(1, len(found) + 1)):
        raise ReportError(f"{path}: columns {family}_* must be numbered 1..{len(found)} "
                          f"without gaps, found {', '.join(f'{family}_{k}' for k in sorted(found))}")
    return [found[k] for k in sorted(found)]


def load_trajectory(path, controller):
    """The columns of a trajectory.csv as numpy arrays: dict with t, dq (S x N), dqdot, u, l,
    tension (S x M), V, solve_us, fallback, and the optional scalars present."""
    import numpy as np

    expected = ("expected a header 't,dq_1..dq_N,dqdot_1..dqdot_N,u_1..u_M,l_1..l_M,"
                "tension_1..tension_M,V,solve_us,fallback' and one row per sample")
    try:
        f = open(path, newline="", encoding="utf-8")
    except FileNotFoundError:
        raise ReportError(f"{path}: file not found (the trajectory of controller '{controller}' "
                          f"named in summary.json)")
    except OSError as e:
        raise ReportError(f"{path}: cannot read: {e}")
    with f:
        try:
            rows = [r for r in csv.reader(f)]
        except (csv.Error, UnicodeDecodeError) as e:
            raise ReportError(f"{path}: not a CSV file ({e}); {expected}")
    rows_with_line = [(i + 1, r) for i, r in enumerate(rows) if r and any(s.strip() for s in r)]
    if not rows_with_line:
        raise ReportError(f"{path}: empty file; {expected}")
    _, header = rows_with_line[0]
    header = [h.strip() for h in header]
    duplicates = sorted({h for h in header if header.count(h) > 1})
    if duplicates:
        raise ReportError(f"{path}: duplicate columns {', '.join(duplicates)}; {expected}")
    families = {fam: _family_columns(header, fam, path) for fam in JOINT_FAMILIES + TENDON_FAMILIES}
    missing = ["t"] if "t" not in header else []  # in the order of the expected header
    missing += [f"{fam}_1" for fam, cols in families.items() if not cols]
    missing += [s for s in REQUIRED_SCALARS[1:] if s not in header]
    if missing:
        raise ReportError(f"{path}: missing columns {', '.join(missing)}; {expected}")
    n, m = len(families["dq"]), len(families["u"])
    for fam in JOINT_FAMILIES + TENDON_FAMILIES:
        want = n if fam in JOINT_FAMILIES else m
        if len(families[fam]) != want:
            raise ReportError(f"{path}: {len(families[fam])} columns {fam}_* but "
                              f"{want} columns {'dq' if want == n else 'u'}_*; {expected}")
    data_rows = rows_with_line[1:]
    if not data_rows:
        raise ReportError(f"{path}: header only, no samples; {expected}")

    wanted = {s: header.index(s) for s in REQUIRED_SCALARS + OPTIONAL_SCALARS if s in header}
    used = sorted(set(wanted.values()) | {c for cols in families.values() for c in cols})
    values = np.empty((len(data_rows), len(header)))
    for k, (line, row) in enumerate(data_rows):
        if len(row) != len(header):
            raise ReportError(f"{path}: line {line}: {len(row)} fields, expected {len(header)} "
                              f"as in the header")
        for col in used:
            try:
                values[k, col] = float(row[col])
            except ValueError:
                raise ReportError(f"{path}: line {line}, column '{header[col]}': "
                                  f"expected a number, found {json.dumps(row[col])}")
    traj = {fam: values[:, cols] for fam, cols in families.items()}
    traj.update({s: values[:, col] for s, col in wanted.items()})
    t = traj["t"]
    if not np.all(np.isfinite(t)):
        raise ReportError(f"{path}: column 't' has non-finite values")
    if np.any(np.diff(t) < 0):
        line = data_rows[int(np.argmax(np.diff(t) < 0)) + 1][0]
        raise ReportError(f"{path}: line {line}: column 't' decreases (expected sample times "
                          f"in increasing order)")
    traj["n"], traj["m"] = n, m
    traj["ignored"] = [h for i, h in enumerate(header) if i not in used]
    return traj


# --------------------------------------------------------------------------------------------
# Figures
# --------------------------------------------------------------------------------------------

# Controller colours and styles are in report_common (shared with the certificate report).
TENDON_COLOURS = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02",
                  "#a6761d", "#666666")


def _tendon_line(j):
    return {"color": TENDON_COLOURS[j % len(TENDON_COLOURS)],
            "linestyle": ("-", "--")[(j // len(TENDON_COLOURS)) % 2], "linewidth": 1.1}


def _settling_label(controller):
    ts = (controller.get("metrics") or {}).get("settling_time_s")
    if isinstance(ts, (int, float)) and not isinstance(ts, bool) and ts >= 0:
        # Milliseconds for all (0.290 beside 0.291, not 0.29), the digits below them if shorter.
        return f"{controller['name']}: all joints settle at {ts:.3f} s" if ts >= 0.01 else \
            f"{controller['name']}: all joints settle at {ts:.3g} s"
    if controller.get("status") in ("failed", "interrupted"):  # no settling time past a stop
        return f"{controller['name']}: run {controller['status']}, settling not known"
    return f"{controller['name']}: not settled"


def _panel_grid(plt, k, height_per_row=2.7, width=7.4):
    ncols = 1 if k == 1 else 2
    nrows = math.ceil(k / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(width if k > 1 else 6.2, 0.6 + height_per_row * nrows),
                             sharex=True, sharey=True, squeeze=False)
    flat = list(axes.flat)
    for ax in flat[k:]:
        ax.set_visible(False)
    for ax in flat[:k]:
        ax.tick_params(labelleft=True, labelbottom=True)
    return fig, flat[:k]


def draw_joint_errors(figs, controllers, trajs):
    import numpy as np
    n = max(tr["n"] for tr in trajs)
    paper = {2: "fig. 4", 1: "fig. 5"} if n == 2 else {}
    order = [2, 1] if n == 2 else list(range(1, n + 1))  # the paper shows Δq2 first
    for j in order:
        fig, ax = figs.plt.subplots(figsize=(6.2, 3.4))
        for i, (c, tr) in enumerate(zip(controllers, trajs)):
            if tr["n"] >= j:
                ax.plot(tr["t"], np.degrees(tr["dq"][:, j - 1]), label=_settling_label(c),
                        **_controller_line(i))
        ax.axhline(0.0, color="black", linewidth=0.7, alpha=0.6)
        ax.set_xlabel("time t [s]")
        ax.set_ylabel(rf"joint error $\Delta q_{{{j}}}$ [deg]")
        ax.set_title(rf"Joint {j}: $\Delta q_{{{j}}} = q_{{{j}}} - q_{{o,{j}}}$")
        ax.legend(loc="best")
        fig.tight_layout()
        ref = f"the analogue of the paper's {paper[j]}" if j in paper else \
            "the analogue of the paper's figs. 4–5 for this joint"
        figs.save(fig, f"joint_error_q{j}", f"Joint error Δq{j}",
                  f"Error of joint {j} from the operating point for every controller over the "
                  f"whole run, in degrees ({ref}).")


def draw_lyapunov_derivative(figs, controllers, trajs):
    """Figs. 8-9: x'dX x (the certificate's V', eq. 8) against the V' the run recorded, or the
    slope of the sampled V when it did not."""
    import numpy as np
    chosen = [(i, c, tr) for i, (c, tr) in enumerate(zip(controllers, trajs))
              if "xDx" in tr or "Vdot" in tr]
    if not chosen:
        return
    t_end = max(tr["t"][-1] for _, _, tr in chosen)
    windows = [(0.0, min(V_SPLIT_S, t_end), "early", "fig. 8")]
    if t_end > V_SPLIT_S:
        windows.append((V_SPLIT_S, t_end, "late", "fig. 9"))
    for lo, hi, stem, ref in windows:
        fig, axes = _panel_grid(figs.plt, len(chosen))
        fig_has_fd = False
        for ax, (i, c, tr) in zip(axes, chosen):
            w = _window(tr["t"], lo, hi)
            t = tr["t"][w]
            if "xDx" in tr:
                ax.plot(t, tr["xDx"][w], color="#1f4e9c", label=r"$x^{T}\Delta X(x)\,x$ (eq. 8)")
            if "Vdot" in tr:
                ax.plot(t, tr["Vdot"][w], color="#c0392b", linestyle="--",
                        label=r"$\dot V$ (recorded)")
            elif len(tr["t"]) > 1:
                slope = np.gradient(tr["V"], tr["t"])
                ax.plot(t, slope[w], color="#c0392b", linestyle="--",
                        label=r"$dV/dt$ (finite difference of V)")
                fig_has_fd = True
            ax.axhline(0.0, color="black", linewidth=0.7, alpha=0.6)
            ax.set_title(c["name"])
            ax.set_xlim(lo, hi)
            ax.set_xlabel("time t [s]")
            ax.set_ylabel("rate of V [(unit of V)/s]")
            ax.legend(loc="best")
        fig.tight_layout()
        what = "xᵀΔX(x)x" if any("xDx" in tr for _, _, tr in chosen) else "V̇"
        against = " against the slope of the sampled V" if fig_has_fd else \
            " against the recorded V̇" if all("Vdot" in tr for _, _, tr in chosen) else ""
        figs.save(fig, f"lyapunov_derivative_{stem}", f"Derivative of V, {lo:g}–{hi:.3g} s",
                  f"{what}{against} for each controller that recorded it on {lo:g}–{hi:.3g} s; "
                  f"negative values mean V decreases (the analogue of the paper's {ref}).")


def draw_lambda_max(figs, controllers, trajs):
    chosen = [(i, c, tr) for i, (c, tr) in enumerate(zip(controllers, trajs)) if "lambda_max" in tr]
    if not chosen:
        return
    fig, ax = figs.plt.subplots(figsize=(6.2, 3.4))
    for i, c, tr in chosen:
        ax.plot(tr["t"], tr["lambda_max"], label=c["name"], **_controller_line(i))
    ax.axhline(0.0, color="black", linewidth=0.7, alpha=0.6)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel(r"$\lambda_{max}$")
    ax.set_title("Column lambda_max of the trajectory")
    ax.legend(loc="best")
    fig.tight_layout()
    figs.save(fig, "lambda_max", "lambda_max",
              "The trajectory column lambda_max over the run, as recorded by it, for every "
              "controller that wrote it (no counterpart figure in the paper).")


def draw_per_controller(figs, controllers, trajs, family, stem, title, ylabel, scale, symbol,
                        caption, extra=None):
    fig, axes = _panel_grid(figs.plt, len(controllers))
    tendons, references = {}, {}
    for ax, c, tr in zip(axes, controllers, trajs):
        for j in range(tr["m"]):
            (h,) = ax.plot(tr["t"], scale * tr[family][:, j], label=rf"${symbol}_{{{j + 1}}}$",
                           **_tendon_line(j))
            tendons.setdefault(h.get_label(), h)
        if extra:
            for h in extra(ax):
                references.setdefault(h.get_label(), h)
        ax.set_title(c["name"])
        ax.set_xlabel("time t [s]")
        ax.set_ylabel(ylabel)
    # Shared legends above the panels (the tendons are the same in every panel), in rows of at
    # most 8 entries: the tendons first, then the reference lines.
    per_row = 8
    items = list(tendons.items())
    rows = [items[k:k + per_row] for k in range(0, len(items), per_row)]
    if references:
        if rows and len(rows[-1]) + len(references) <= per_row:
            rows[-1] = rows[-1] + list(references.items())
        else:
            rows.append(list(references.items()))
    row_height = 0.27 / fig.get_figheight()
    for r, row in enumerate(rows):
        fig.legend([h for _, h in row], [label for label, _ in row], loc="upper center",
                   ncol=len(row), frameon=False, bbox_to_anchor=(0.5, 1.0 - r * row_height),
                   borderaxespad=0.2, handlelength=1.8, columnspacing=1.2)
    fig.tight_layout(rect=(0, 0, 1, 1 - (0.08 / fig.get_figheight() + row_height * len(rows))))
    figs.save(fig, stem, title, caption)


def draw_elongations(figs, summary, controllers, trajs):
    nst = ((summary.get("experiment") or {}).get("nst") or {})
    fitted = nst.get("fitted_range") if isinstance(nst, dict) else None
    valid_range = (isinstance(fitted, list) and len(fitted) == 2 and
                   all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in fitted))

    def extra(ax):
        hs = [ax.axhline(0.0, color="black", linewidth=1.0, linestyle=":",
                         label="slack (l = 0, no tension)")]
        if valid_range:
            hs.append(ax.axhspan(1e3 * fitted[0], 1e3 * fitted[1], color="#999999", alpha=0.18,
                                 linewidth=0, label="NST fitted range"))
        return hs

    rng = (f", and the grey band of {1e3 * fitted[0]:.3g}–{1e3 * fitted[1]:.3g} mm on which "
           f"the NST tension curve was fitted") if valid_range else ""
    draw_per_controller(figs, controllers, trajs, "l", "tendon_elongations", "Tendon elongations",
                        "elongation l [mm]", 1e3, "l",
                        f"Elongations l_i of all tendons, one panel per controller, with the slack "
                        f"line l = 0 below which a tendon carries no tension{rng} (the analogue "
                        f"of the paper's fig. 10).", extra)


def draw_solve_time(figs, controllers, trajs):
    import numpy as np
    fig, ax = figs.plt.subplots(figsize=(6.2, 3.4))
    shown, no_solve, fallbacks = [], [], 0
    for i, (c, tr) in enumerate(zip(controllers, trajs)):
        us = tr["solve_us"]
        positive = np.isfinite(us) & (us > 0)
        if not positive.any():
            no_solve.append(c["name"])
            continue
        median = float(np.median(us[positive]))
        ax.plot(tr["t"], np.where(positive, us, np.nan), color=_controller_line(i)["color"],
                linewidth=0.7, alpha=0.85, label=f"{c['name']} (median {median:.3g} µs)")
        shown.append(us[positive])
        fb = tr["fallback"] > 0.5
        if fb.any():
            fallbacks += int(fb.sum())
            ax.plot(tr["t"][fb], np.where(positive[fb], us[fb], median), "x", color="black",
                    markersize=7, markeredgewidth=1.5, zorder=5,
                    label=f"{c['name']}: fallback gain ({int(fb.sum())} samples)")
    decades = _log_decades(shown)
    # Solve times are heavy-tailed: a log axis when they spread over a decade, else linear from 0.
    log = decades is not None and decades >= 1.0
    if log:
        ax.set_yscale("log")
    elif shown:
        ax.set_ylim(bottom=0.0)
    for name in no_solve:
        ax.plot([], [], " ", label=f"{name}: no per-sample solve (0 µs)")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("Riccati solve time [µs]")
    ax.set_title("Per-sample Riccati solve time")
    ax.legend(loc="best")
    fig.tight_layout()
    axis = "a logarithmic" if log else "a linear"
    fb_text = ", crosses mark the samples that used a fallback gain" if fallbacks else ""
    figs.save(fig, "solve_time", "Riccati solve time",
              f"Wall-clock time of the Riccati solve at every sample on {axis} axis{fb_text} "
              f"(no counterpart figure in the paper).")


# --------------------------------------------------------------------------------------------
# HTML
# --------------------------------------------------------------------------------------------


def metrics_table(controllers, trajs):
    columns = [  # key, heading, scale, is a count of bad samples
        ("settling_time_s", "settling time [s]", 1.0, False),
        ("iae", "IAE [rad·s]", 1.0, False),
        ("itae", "ITAE [rad·s²]", 1.0, False),
        ("overshoot_deg", "overshoot [deg]", 1.0, False),
        ("peak_tension_N", "peak tension [N]", 1.0, False),
        ("min_elongation_m", "min elongation [mm]", 1e3, False),
        ("max_elongation_m", "max elongation [mm]", 1e3, False),
        ("slack_samples", "slack samples", 1.0, True),
        ("out_of_range_samples", "out-of-range samples", 1.0, True),
    ]
    head = "".join(f"<th>{esc(h)}</th>" for _, h, _, _ in columns)
    out = [f'<table id="metrics"><tr><th class="l">controller</th><th class="l">kind</th>'
           f"<th>samples</th>{head}</tr>"]
    for c, tr in zip(controllers, trajs):
        m = c.get("metrics") or {}
        cells = []
        for key, _, scale, bad_count in columns:
            v = m.get(key)
            if key == "settling_time_s" and key in m and (v is None or (
                    isinstance(v, (int, float)) and not isinstance(v, bool) and v < 0)):
                stopped = c.get("status") in ("failed", "interrupted")
                cells.append(f'<td class="warn">not known (run {esc(c["status"])})</td>'
                             if stopped else '<td class="warn">not settled</td>')
                continue
            if isinstance(v, (int, float)) and not isinstance(v, bool) and scale != 1.0:
                v = v * scale
            cls = ' class="warn"' if bad_count and isinstance(v, (int, float)) and v > 0 else ""
            cells.append(f"<td{cls}>{fmt_number(v)}</td>")
        out.append(f'<tr><td class="l">{esc(c["name"])}</td><td class="l">{esc(c.get("kind", "—"))}'
                   f'</td><td>{len(tr["t"])}</td>{"".join(cells)}</tr>')
    out.append("</table>")
    return "\n".join(out)


def solver_table(controllers):
    out = ['<table id="solver"><tr><th class="l">controller</th><th class="l">backend</th>'
           "<th>median solve [µs]</th><th>p99 solve [µs]</th><th>max residual</th>"
           "<th>fallbacks</th></tr>"]
    for c in controllers:
        s = c.get("solver") or {}
        backend = s.get("backend", c.get("backend", "—"))
        fb = s.get("fallbacks")
        cls = ' class="warn"' if isinstance(fb, (int, float)) and fb > 0 else ""
        out.append(f'<tr><td class="l">{esc(c["name"])}</td><td class="l">{esc(backend)}</td>'
                   f'<td>{fmt_number(s.get("median_us"))}</td><td>{fmt_number(s.get("p99_us"))}</td>'
                   f'<td>{fmt_number(s.get("max_residual"), 3)}</td><td{cls}>{fmt_number(fb)}</td></tr>')
    out.append("</table>")
    return "\n".join(out)


def experiment_section(summary, controllers, trajs):
    exp = summary.get("experiment") or {}
    pairs = []
    arm = exp.get("arm")
    pairs.append(("arm", fmt_value(arm) if arm is not None else "—"))
    plant = exp.get("plant")
    if isinstance(plant, dict):
        rest = {k: v for k, v in plant.items() if k != "model"}
        text = esc(plant.get("model", "—"))
        if rest:
            text += " " + fmt_value(rest)
        pairs.append(("plant", text))
    elif plant is not None:
        pairs.append(("plant", fmt_value(plant)))
    scenario = exp.get("scenario") if isinstance(exp.get("scenario"), dict) else {}
    labels = {"q_initial_deg": "initial joint angles q_i [deg]",
              "q_target_deg": "operating point q_o [deg]", "duration": "duration [s]",
              "sample_time": "sample time [s]"}
    for key, label in labels.items():
        if key in scenario:
            pairs.append((label, fmt_value(scenario[key])))
    for key, value in scenario.items():
        if key not in labels:
            pairs.append((f"scenario.{key}", fmt_value(value)))
    n = sorted({tr["n"] for tr in trajs})
    m = sorted({tr["m"] for tr in trajs})
    pairs.append(("joints N, tendons M", f"{'/'.join(map(str, n))}, {'/'.join(map(str, m))}"))
    pairs.append(("controllers", esc(", ".join(c["name"] for c in controllers))))
    t_ends = {c["name"]: tr["t"][-1] for c, tr in zip(controllers, trajs)}
    duration = scenario.get("duration")
    span = ", ".join(f"{esc(k)}: {v:.4g} s" for k, v in t_ends.items())
    if isinstance(duration, (int, float)) and any(v < duration - 1e-9 for v in t_ends.values()):
        pairs.append(("trajectory ends", f'<span class="warn">{span} — shorter than the '
                                         f"duration {duration:g} s</span>"))
    else:
        pairs.append(("trajectory ends", span))
    ignored = sorted({h for tr in trajs for h in tr["ignored"]})
    if ignored:
        pairs.append(("columns not drawn", esc(", ".join(ignored))))
    table = key_value_table(pairs, "experiment")
    full = esc(json.dumps(exp, indent=2, ensure_ascii=False))
    return (f"{table}\n<details><summary>Resolved experiment configuration (JSON)</summary>"
            f"<pre>{full}</pre></details>")


def write_html(run_dir, summary, controllers, trajs, figures):
    status = summary["status"]
    reason = summary.get("reason") or ""
    title = f"sdre run report — {os.path.basename(os.path.abspath(run_dir))}"
    if status == "complete":
        banner = f'<div class="status ok" id="status">Status: <b>complete</b>{" — " + esc(reason) if reason else ""}</div>'
    else:
        banner = (f'<div class="status bad" id="status">&#9888; Status: <b>{esc(status)}</b> — '
                  f'{esc(reason) if reason else "no reason given"}. The figures and metrics below '
                  f"show only the data the run wrote before it stopped.</div>")
    versions = summary.get("versions") or {}
    version_pairs = [(k, fmt_value(v)) for k, v in versions.items()]
    version_pairs.append(("git revision", f"<code>{esc(summary.get('git_revision', '—'))}</code>"))
    fig_html = []
    for k, (stem, fig_title, caption, png) in enumerate(figures, start=1):
        data = base64.b64encode(png).decode("ascii")
        fig_html.append(
            f'<figure id="fig-{esc(stem)}"><img alt="{esc(fig_title)}" '
            f'src="data:image/png;base64,{data}">'
            f"<figcaption><b>Figure {k}.</b> {esc(caption)} "
            f'<span class="muted">(vector: <code>figures/{esc(stem)}.svg</code>)</span>'
            f"</figcaption></figure>")
    generated = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{esc(title)}</title><style>{CSS}</style></head>
<body>
<h1>{esc(title)}</h1>
<p class="muted">State-dependent Riccati equation control of a tendon-driven arm, compared with the
paper's figures 4–10 (Nakayama 2015). Run directory <code>{esc(os.path.abspath(run_dir))}</code>;
report generated {generated}.</p>
{banner}
<h2>Experiment</h2>
{experiment_section(summary, controllers, trajs)}
<h2>Metrics</h2>
{metrics_table(controllers, trajs)}
<p class="muted">Settling time, IAE and ITAE are over the joint errors; slack samples are samples
with a tendon without tension (l &le; 0, or the fitted curve at zero), out-of-range samples those with an elongation outside the NST fitted range.</p>
<h2>Riccati solver</h2>
{solver_table(controllers)}
<h2>Figures</h2>
{"".join(fig_html)}
<h2>Versions</h2>
{key_value_table(version_pairs, "versions")}
</body></html>
"""
    path = os.path.join(run_dir, "report.html")
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(tmp, path)
    return path


# --------------------------------------------------------------------------------------------

def make_report(run_dir):
    summary = load_summary(run_dir)
    try:
        import numpy  # noqa: F401
    except ImportError as e:
        raise EnvironmentError_(f"cannot import numpy under {sys.executable} ({e}); install "
                                f"python3-numpy and run the script with /usr/bin/python3")
    controllers = summary["controllers"]
    trajs = [load_trajectory(os.path.join(run_dir, c["trajectory"]), c["name"])
             for c in controllers]
    try:
        figs = Figures(os.path.join(run_dir, "figures"))
    except ImportError as e:
        raise EnvironmentError_(f"cannot import matplotlib under {sys.executable} ({e}); install "
                                f"python3-matplotlib and run the script with /usr/bin/python3")
    draw_joint_errors(figs, controllers, trajs)
    draw_lyapunov(figs, controllers, trajs)
    draw_lyapunov_derivative(figs, controllers, trajs)
    draw_elongations(figs, summary, controllers, trajs)
    draw_per_controller(figs, controllers, trajs, "tension", "tendon_tensions", "Tendon tensions",
                        r"tension $f_t$ [N]", 1.0, "f",
                        "Tensions f_t(l_i) of all tendons, one panel per controller (no "
                        "counterpart figure in the paper).")
    draw_per_controller(figs, controllers, trajs, "u", "motor_inputs", "Motor inputs",
                        r"motor offset $\Delta\theta$ [deg]", 180.0 / math.pi, r"\Delta\theta",
                        "Motor angle offsets u_i = Δθ_i from the operating point, held for one "
                        "sample, one panel per controller, in degrees (no counterpart figure in "
                        "the paper).")
    draw_solve_time(figs, controllers, trajs)
    draw_lambda_max(figs, controllers, trajs)
    return write_html(run_dir, summary, controllers, trajs, figs.items)


def main(argv):
    return script_main(argv, make_report, "run_report", __doc__)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
