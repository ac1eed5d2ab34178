#!/usr/bin/python3
"""The report of one `sdre certify`: the stability certificate of Theorem 2.1 in figures and words.

Usage: /usr/bin/python3 analysis/plots/certificate_report.py DIR

Reads DIR/certificate.json, writes DIR/figures/<figure>.png and .svg and DIR/certificate.html
(figures embedded as base64 PNG, no external CSS or JavaScript), and prints the path of
certificate.html.

Theorem 2.1 (Nakayama 2015): if X(x) > 0 solves the SDRE and ΔX = Ẋ − Q − XBR⁻¹BᵀX < 0 (eq. 5),
then V = xᵀX(x)x is a Lyapunov function with V̇ = xᵀΔX(x)x. The report draws the analogues of
the paper's figs. 6-9 along each trajectory, λ_max(ΔX) along them, and maps of λ_max(ΔX) and of
xᵀΔXx / xᵀXx over the searched box, and says in words what was and was not shown.

Exit codes: 0 written; 2 certificate.json is missing or not in the expected format (the message
names the file and the key); 3 numpy or matplotlib cannot be imported.

Run it with /usr/bin/python3: Debian's numpy and matplotlib import only under that interpreter.
"""

import base64
import datetime
import json
import math
import os
import re
import sys

from report_common import script_main
from report_common import (CSS, EXIT_ENVIRONMENT, EXIT_INPUT, V_SPLIT_S, EnvironmentError_,
                           Figures, ReportError, controller_line, draw_lyapunov, esc, fmt_number,
                           fmt_value, key_value_table, window)

STATUSES = ("complete", "failed", "interrupted")
TRAJECTORY_KEYS = ("t", "V", "Vdot", "xDx", "lambda_max")
EXTRA_CSS = """
.verdict td{text-align:left;vertical-align:top}.verdict th{width:13em}
td.good{background:#e8f5e9}td.fail{background:#fdecea;color:#7b1f16}td.unsure{background:#fff8e1}
.caveats{background:#fff8e1;border:1px solid #e0c36c;border-radius:4px;padding:.4em 1.2em;margin:1em 0}
.caveats li{margin:.3em 0}
"""


# --------------------------------------------------------------------------------------------
# Input: every check names certificate.json and the key, and says what was expected
# --------------------------------------------------------------------------------------------

def _is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


class Loader:
    def __init__(self, path):
        self.path = path

    def fail(self, key, what, found=None):
        text = f"{self.path}: key '{key}' {what}"
        if found is not None:
            shown = json.dumps(found, ensure_ascii=False)
            text += f", found {shown if len(shown) <= 60 else shown[:57] + '...'}"
        raise ReportError(text)

    def require(self, obj, key, prefix):
        if key not in obj:
            raise ReportError(f"{self.path}: missing key '{prefix}{key}'")
        return obj[key]

    def number(self, value, key, nullable=False):
        if value is None and nullable:
            return None
        if not _is_number(value) or not math.isfinite(value):
            self.fail(key, "must be a finite number" + (" or null" if nullable else ""), value)
        return float(value)

    def string(self, value, key):
        if not isinstance(value, str):
            self.fail(key, "must be a string", value)
        return value

    def vector(self, value, key, length=None, nullable_entries=True):
        """A list of numbers (null = NaN) as a numpy array."""
        import numpy as np
        if not isinstance(value, list):
            self.fail(key, "must be a list of numbers", value)
        if length is not None and len(value) != length:
            self.fail(key, f"must have {length} entries, has {len(value)}")
        out = np.empty(len(value))
        for i, v in enumerate(value):
            if v is None and nullable_entries:
                out[i] = np.nan
            elif _is_number(v):
                out[i] = float(v)
            else:
                self.fail(f"{key}[{i}]", "must be a number" + (" or null" if nullable_entries
                                                              else ""), v)
        return out

    def array(self, value, key, shape):
        """A nested list of numbers or null with the given shape, as a numpy array (null = NaN)."""
        import numpy as np

        def walk(v, depth, where):
            if depth == len(shape):
                if v is None:
                    return [math.nan]
                if _is_number(v):
                    return [float(v)]
                self.fail(where, "must be a number or null", v)
            if not isinstance(v, list) or len(v) != shape[depth]:
                size = f"a list of {len(v)}" if isinstance(v, list) else "not a list"
                self.fail(where, f"must be a {' × '.join(map(str, shape))} array (region.grid), "
                                 f"first index the first state; at depth {depth + 1} expected "
                                 f"{shape[depth]} entries, {size}")
            flat = []
            for i, item in enumerate(v):
                flat.extend(walk(item, depth + 1, f"{where}[{i}]"))
            return flat

        return np.array(walk(value, 0, key)).reshape(shape)


def load_certificate(cert_dir):
    path = os.path.join(cert_dir, "certificate.json")
    if not os.path.isdir(cert_dir):
        raise ReportError(f"{cert_dir}: no such directory (expected the --out DIR of `sdre certify`)")
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        raise ReportError(f"{path}: file not found (expected the certificate.json written by "
                          f"`sdre certify`)")
    except (OSError, UnicodeDecodeError) as e:
        raise ReportError(f"{path}: cannot read: {e}")
    try:
        cert = json.loads(text)
    except json.JSONDecodeError as e:
        raise ReportError(f"{path}: not valid JSON (line {e.lineno}, column {e.colno}: {e.msg})")
    if not isinstance(cert, dict):
        raise ReportError(f"{path}: expected a JSON object at the top level")
    ld = Loader(path)
    status = cert.get("status")
    if status not in STATUSES:
        ld.fail("status", f"must be one of {', '.join(STATUSES)}", status)
    for key in ("experiment", "versions", "well_posedness"):
        if key in cert and not isinstance(cert[key], dict):
            ld.fail(key, "must be an object", cert[key])
    for key in ("reason", "controller", "backend", "git_revision"):
        if key in cert and cert[key] is not None:
            ld.string(cert[key], key)
    caveats = cert.get("caveats", [])
    if not isinstance(caveats, list) or not all(isinstance(c, str) for c in caveats):
        ld.fail("caveats", "must be a list of strings", caveats)
    complete = status == "complete"
    # A certify that stopped early may not have reached the region or the trajectories: the
    # report then shows what there is, under the warning banner.
    for key in ("experiment", "region", "trajectories"):
        if key not in cert and complete:
            raise ReportError(f"{path}: missing key '{key}' (required when status is complete)")
    region = parse_region(ld, cert["region"]) if cert.get("region") is not None else None
    trajs = parse_trajectories(ld, cert["trajectories"], region) \
        if cert.get("trajectories") is not None else {}
    wp = cert.get("well_posedness") or {}
    for key in ("min_closed_loop_margin", "max_x_condition", "unsolved_points"):
        if key in wp:
            ld.number(wp[key], f"well_posedness.{key}", nullable=True)
    return cert, region, trajs


def parse_region(ld, region):
    import numpy as np
    p = "region."
    if not isinstance(region, dict):
        ld.fail("region", "must be an object", region)
    r = {}
    states = ld.require(region, "states", p)
    if not isinstance(states, list) or not states or not all(isinstance(s, str) for s in states):
        ld.fail(p + "states", "must be a non-empty list of state names", states)
    k = len(states)
    r["states"] = states
    labels = ld.require(region, "labels", p)
    if not isinstance(labels, list) or len(labels) != k or not all(isinstance(s, str) for s in labels):
        ld.fail(p + "labels", f"must be a list of {k} strings (one per state of region.states)",
                labels)
    r["labels"] = labels
    bounds = ld.require(region, "bounds", p)
    if not isinstance(bounds, list) or len(bounds) != k:
        ld.fail(p + "bounds", f"must be a list of {k} [low, high] pairs", bounds)
    r["bounds"] = []
    for i, b in enumerate(bounds):
        lo_hi = ld.vector(b, f"{p}bounds[{i}]", 2, nullable_entries=False)
        if not lo_hi[0] < lo_hi[1]:
            ld.fail(f"{p}bounds[{i}]", "must be [low, high] with low < high", b)
        r["bounds"].append(tuple(float(v) for v in lo_hi))
    grid = ld.require(region, "grid", p)
    if (not isinstance(grid, list) or len(grid) != k or
            not all(isinstance(g, int) and not isinstance(g, bool) and g >= 2 for g in grid)):
        ld.fail(p + "grid", f"must be a list of {k} integers ≥ 2 (points per state)", grid)
    r["grid"] = grid
    axes = ld.require(region, "axes", p)
    if not isinstance(axes, list) or len(axes) != k:
        ld.fail(p + "axes", f"must be a list of {k} lists of grid values", axes)
    r["axes"] = []
    for i, a in enumerate(axes):
        v = ld.vector(a, f"{p}axes[{i}]", grid[i], nullable_entries=False)
        if np.any(np.diff(v) <= 0):
            ld.fail(f"{p}axes[{i}]", "must be strictly increasing")
        r["axes"].append(v)
    shape = tuple(grid)
    r["lambda_max"] = ld.array(ld.require(region, "lambda_max", p), p + "lambda_max", shape)
    r["normalised_decrease"] = ld.array(ld.require(region, "normalised_decrease", p),
                                        p + "normalised_decrease", shape)
    exact = ld.require(region, "exact", p)
    if not isinstance(exact, bool):
        ld.fail(p + "exact", "must be true or false", exact)
    r["exact"] = exact
    r["exact_reason"] = ld.string(ld.require(region, "exact_reason", p), p + "exact_reason")
    r["worst_lambda_max"] = ld.number(ld.require(region, "worst_lambda_max", p),
                                      p + "worst_lambda_max", nullable=True)
    r["worst_state_named"] = ld.vector(ld.require(region, "worst_state_named", p),
                                       p + "worst_state_named", k)
    if "worst_state" in region:
        r["worst_state"] = ld.vector(region["worst_state"], p + "worst_state")
    search = region.get("worst_search")
    if search is not None and not isinstance(search, dict):
        ld.fail(p + "worst_search", "must be an object", search)
    r["worst_search"] = search or {}
    for key in ("kkt_error", "improved_on_grid_by"):
        if key in r["worst_search"]:
            ld.number(r["worst_search"][key], f"{p}worst_search.{key}", nullable=True)
    for key in ("worst_lambda_rounding", "worst_decrease_rounding"):  # optional: the sign bands
        r[key] = ld.number(region.get(key), p + key, nullable=True)
    r["worst_decrease"] = ld.number(region.get("worst_decrease"), p + "worst_decrease",
                                    nullable=True)
    if region.get("worst_decrease_state_named") is not None:
        r["worst_decrease_state_named"] = ld.vector(region["worst_decrease_state_named"],
                                                    p + "worst_decrease_state_named", k)
    for key in ("certified_fraction", "decrease_fraction"):
        f = ld.number(ld.require(region, key, p), p + key, nullable=True)
        if f is not None and not 0.0 <= f <= 1.0:
            ld.fail(p + key, "must be a fraction in [0, 1]", f)
        r[key] = f
    r["roa_level"] = ld.number(ld.require(region, "roa_level", p), p + "roa_level", nullable=True)
    r["roa_resolution"] = ld.string(region.get("roa_resolution", ""), p + "roa_resolution")
    r["roa_limited_by"] = ld.string(region.get("roa_limited_by", ""), p + "roa_limited_by")
    # Whether the box names every state (else its maps and level are of a slice), and whether the
    # initial state lies in the box, on it: a file without them is read as "no".
    for key in ("spans_state", "initial_state_in_box"):
        value = region.get(key, False)
        if not isinstance(value, bool):
            ld.fail(p + key, "must be true or false", value)
        r[key] = value
    r["initial_state_V"] = ld.number(ld.require(region, "initial_state_V", p),
                                     p + "initial_state_V", nullable=True)
    r["initial_state_named"] = ld.vector(ld.require(region, "initial_state_named", p),
                                         p + "initial_state_named", k)
    return r


def parse_trajectories(ld, trajectories, region):
    import numpy as np
    if not isinstance(trajectories, dict):
        ld.fail("trajectories", "must be an object with one entry per controller", trajectories)
    out = {}
    for name, tr in trajectories.items():
        p = f"trajectories.{name}"
        if not isinstance(tr, dict):
            ld.fail(p, "must be an object with keys " + ", ".join(TRAJECTORY_KEYS) + ", named", tr)
        t = ld.vector(ld.require(tr, "t", p + "."), p + ".t", nullable_entries=False)
        if t.size == 0:
            ld.fail(p + ".t", "must have at least one sample")
        if np.any(np.diff(t) < 0):
            ld.fail(p + ".t", "must be in increasing order")
        d = {"t": t}
        for key in TRAJECTORY_KEYS[1:]:
            d[key] = ld.vector(ld.require(tr, key, p + "."), f"{p}.{key}", t.size)
        k = len(region["states"]) if region else None
        named = ld.require(tr, "named", p + ".")
        if not isinstance(named, list) or (k is not None and len(named) != k):
            ld.fail(p + ".named", f"must be a list of {k} series (one per state of region.states)",
                    named)
        d["named"] = [ld.vector(s, f"{p}.named[{j}]", t.size) for j, s in enumerate(named)]
        out[name] = d
    return out


# --------------------------------------------------------------------------------------------
# Words about states and numbers
# --------------------------------------------------------------------------------------------

def split_label(label):
    """'Δq₂ [deg]' -> ('Δq₂', 'deg'); a label without a unit -> (label, '')."""
    m = re.match(r"^(.*?)\s*\[(.*)\]\s*$", label)
    return (m.group(1), m.group(2)) if m else (label, "")


def fmt_state(labels, values):
    parts = []
    for label, v in zip(labels, values):
        name, unit = split_label(label)
        parts.append(f"{name} = {fmt_number(float(v), 4) if math.isfinite(v) else '—'}"
                     f"{' ' + unit if unit else ''}")
    return ", ".join(parts)


def fmt_matrix(m):
    """A diagonal matrix with one value as 'q·I (n×n)', anything else as JSON."""
    if (isinstance(m, list) and m and all(isinstance(r, list) and len(r) == len(m) for r in m)
            and all(_is_number(v) for r in m for v in r)):
        n = len(m)
        diag = {m[i][i] for i in range(n)}
        off = all(m[i][j] == 0 for i in range(n) for j in range(n) if i != j)
        if off and len(diag) == 1:
            return f"{fmt_number(float(m[0][0]))} · I ({n}×{n})"
        if off:
            return "diag(" + ", ".join(fmt_number(float(m[i][i])) for i in range(n)) + ")"
    return fmt_value(m)


def pct(f):
    return "—" if f is None else f"{100.0 * f:.1f} %"


# --------------------------------------------------------------------------------------------
# Figures
# --------------------------------------------------------------------------------------------

def _windows(t_end):
    out = [(0.0, min(V_SPLIT_S, t_end), "early", "figs. 6 and 8")]
    if t_end > V_SPLIT_S:
        out.append((V_SPLIT_S, t_end, "late", "figs. 7 and 9"))
    return out


def _panel_grid(plt, k, height_per_row=2.7, width=7.4, sharey=False):
    ncols = 1 if k == 1 else 2
    nrows = math.ceil(k / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(width if k > 1 else 6.2,
                                                    0.6 + height_per_row * nrows),
                             sharex=True, sharey=sharey, squeeze=False)
    flat = list(axes.flat)
    for ax in flat[k:]:
        ax.set_visible(False)
    for ax in flat[:k]:
        ax.tick_params(labelleft=True, labelbottom=True)
    return fig, flat[:k]


def _shade_positive(ax, t, values, colour="#e67e22", alpha=0.16, label=None):
    """Shades the time intervals where values > 0 over the whole height of ax."""
    import numpy as np
    positive = np.isfinite(values) & (values > 0)
    if positive.any():
        ax.fill_between(t, 0, 1, where=positive, step="mid", color=colour, alpha=alpha,
                        linewidth=0, transform=ax.get_xaxis_transform(), label=label)
    return bool(positive.any())


def draw_decrease(figs, names, trajs, plant_model):
    """Figs. 8-9: the V̇ that happened (from the plant) against the model's xᵀΔXx."""
    import numpy as np
    t_end = max(tr["t"][-1] for tr in trajs)
    for lo, hi, stem, _ in _windows(t_end):
        ref = "fig. 8" if stem == "early" else "fig. 9"
        fig, axes = _panel_grid(figs.plt, len(names))
        any_positive = False
        for ax, name, tr in zip(axes, names, trajs):
            w = window(tr["t"], lo, hi)
            t = tr["t"][w]
            any_positive |= _shade_positive(ax, t, tr["xDx"][w],
                                            label=r"$x^{T}\Delta X x > 0$ (model: V grows)")
            ax.plot(t, tr["xDx"][w], color="#1f4e9c", label=r"$x^{T}\Delta X(x)\,x$ (model, eq. 8)")
            ax.plot(t, tr["Vdot"][w], color="#c0392b", linestyle="--",
                    label=r"$\dot V$ from the plant")
            ax.axhline(0.0, color="black", linewidth=0.8, alpha=0.7)
            ax.set_title(name)
            ax.set_xlim(lo, hi)
            ax.set_xlabel("time t [s]")
            ax.set_ylabel("rate of V [(unit of V)/s]")
            finite = np.concatenate([tr["xDx"][w], tr["Vdot"][w]])
            finite = finite[np.isfinite(finite)]
            if finite.size and np.ptp(finite) == 0:
                ax.set_ylim(finite[0] - 1, finite[0] + 1)
        handles, labels = axes[0].get_legend_handles_labels()
        seen = dict(zip(labels, handles))
        for ax in axes[1:]:
            for h, lab in zip(*ax.get_legend_handles_labels()):
                seen.setdefault(lab, h)
        fig.legend(list(seen.values()), list(seen.keys()), loc="upper center", ncol=len(seen),
                   frameon=False, bbox_to_anchor=(0.5, 1.0), borderaxespad=0.2)
        fig.tight_layout(rect=(0, 0, 1, 1 - 0.38 / fig.get_figheight()))
        gap = ("on the bilinear plant they should coincide, so a gap is an error of the "
               "computation or of sample-and-hold" if plant_model == "bilinear" else
               f"the runs use the {plant_model} plant, so their gap is the bilinear model's error")
        shade = ("; orange bands mark where xᵀΔXx > 0, i.e. where the model predicts V to grow"
                 if any_positive else "; xᵀΔXx ≤ 0 throughout this window")
        figs.save(fig, f"decrease_{stem}", f"V̇ and xᵀΔXx, {lo:g}–{hi:.3g} s",
                  f"The V̇ = xᵀẊx + 2xᵀXẋ that happened (ẋ from the plant, dashed) against the "
                  f"model's xᵀΔX(x)x (solid) per controller on {lo:g}–{hi:.3g} s, with the zero "
                  f"line{shade}; {gap} (the analogue of the paper's {ref}).")


def draw_lambda_trajectory(figs, names, indices, trajs):
    import numpy as np
    t_end = max(tr["t"][-1] for tr in trajs)
    wins = _windows(t_end)
    fig, axes = figs.plt.subplots(1, len(wins), figsize=(3.6 * len(wins) + 0.8, 3.4),
                                  squeeze=False)
    axes = list(axes.flat)
    for ax, (lo, hi, _, _) in zip(axes, wins):
        for i, name, tr in zip(indices, names, trajs):
            w = window(tr["t"], lo, hi)
            ax.plot(tr["t"][w], tr["lambda_max"][w], label=name, **controller_line(i))
        ax.axhline(0.0, color="black", linewidth=0.8, alpha=0.7)
        ax.set_xlim(lo, hi)
        ax.set_xlabel("time t [s]")
        ax.set_title(f"{lo:g}–{hi:.3g} s")
    axes[0].set_ylabel(r"$\lambda_{max}(\Delta X(x(t)))$")
    axes[0].legend(loc="best")
    fig.tight_layout()
    share = []
    for name, tr in zip(names, trajs):
        lam = tr["lambda_max"]
        ok = np.isfinite(lam)
        if ok.any():
            share.append(f"{name} {pct(float(np.mean(lam[ok] >= 0)))}")  # as the table: 0.3 %, not 0 %
    figs.save(fig, "lambda_trajectory", "λ_max(ΔX) along the trajectories",
              "Largest eigenvalue of ΔX(x) at every sample of each run, split at 0.1 s like "
              "figs. 6–9; above the zero line ΔX < 0 (eq. 5) fails at the state the run is in "
              f"(share of samples with λ_max ≥ 0: {', '.join(share) or '—'}; no counterpart "
              "figure in the paper).")


def _map_norm(z):
    """A colour scale centred at 0, each sign scaled to its own extreme: the sign is what
    matters, and the positive and negative ranges usually differ by orders of magnitude."""
    import numpy as np
    from matplotlib.colors import TwoSlopeNorm
    finite = z[np.isfinite(z)]
    lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (-1.0, 1.0)
    scale = max(abs(lo), abs(hi), 1e-300)
    lo, hi = min(lo, -1e-3 * scale), max(hi, 1e-3 * scale)
    return TwoSlopeNorm(vcenter=0.0, vmin=lo, vmax=hi)


def draw_region_map(figs, region, names, indices, trajs, field, stem, title, symbol, quantity,
                    worst_key, worst_value, extra_caption, plot_title=None,
                    caption_quantity=None, controller=None):
    import numpy as np
    import matplotlib.patheffects as pe
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    plt = figs.plt
    x, y = region["axes"]
    z = region[field]
    zt = np.ma.masked_invalid(z.T)
    cmap = plt.get_cmap("RdBu_r").copy()
    cmap.set_bad("#9e9e9e")
    fig, ax = plt.subplots(figsize=(6.4, 4.9))
    norm = _map_norm(z)
    ax.grid(False)
    mesh = ax.pcolormesh(x, y, zt, shading="nearest", cmap=cmap, norm=norm, rasterized=True)
    bar = fig.colorbar(mesh, ax=ax, pad=0.02, fraction=0.05)
    bar.set_label(quantity)
    bar.ax.axhline(0.0, color="black", linewidth=1.0)
    # Each sign has its own scale: the automatic ticks may all fall on the longer side, so both
    # extremes are ticked too (the worst value can be read off the bar).
    ticks = [t for t in bar.get_ticks() if norm.vmin <= t <= norm.vmax]
    bar.set_ticks(sorted(set(ticks) | {float(norm.vmin), 0.0, float(norm.vmax)}))
    legend = []
    finite = z[np.isfinite(z)]
    has_pos = finite.size and finite.max() > 0
    has_neg = finite.size and finite.min() < 0
    if has_pos:
        with plt.rc_context({"hatch.color": "#5a1010", "hatch.linewidth": 0.5}):
            ax.contourf(x, y, zt, levels=[0.0, float(finite.max()) * (1 + 1e-9) + 1e-300],
                        colors="none", hatches=["////"])
        legend.append(Patch(facecolor="none", edgecolor="#5a1010", hatch="////",
                            label=f"{symbol} > 0"))
    if has_pos and has_neg:
        ax.contour(x, y, zt, levels=[0.0], colors="black", linewidths=1.3)
        legend.append(Line2D([], [], color="black", linewidth=1.3, label=f"{symbol} = 0"))
    unsolved = int(np.sum(~np.isfinite(z)))
    if unsolved:
        legend.append(Patch(facecolor="#9e9e9e",
                            label=f"no value ({unsolved} point{'s' if unsolved > 1 else ''})"))
    stroke = [pe.withStroke(linewidth=3.2, foreground="white")]
    (lo0, hi0), (lo1, hi1) = region["bounds"]
    left_box = []
    for i, name, tr in zip(indices, names, trajs):
        a, b = tr["named"]
        h, = ax.plot(a, b, linewidth=1.4, path_effects=stroke, label=f"trajectory: {name}",
                     **controller_line(i))
        legend.append(h)
        ok = np.isfinite(a) & np.isfinite(b)
        if np.any(ok & ((a < lo0) | (a > hi0) | (b < lo1) | (b > hi1))):
            left_box.append(name)
    x0 = region["initial_state_named"]
    legend.append(ax.plot(x0[0], x0[1], "o", markersize=8, markerfacecolor="white",
                          markeredgecolor="black", markeredgewidth=1.4, linestyle="none",
                          label="initial state", zorder=6, clip_on=False)[0])
    worst = region.get(worst_key)
    if worst is not None and np.all(np.isfinite(worst)) and worst_value is not None:
        legend.append(ax.plot(worst[0], worst[1], "*", markersize=15, markerfacecolor="#ffd54f",
                              markeredgecolor="black", markeredgewidth=1.0, linestyle="none",
                              label=f"worst: {symbol} = {worst_value:.3g}", zorder=7,
                              clip_on=False)[0])
    # The box, to the outer edges of its border cells (the mesh draws each value on its cell).
    ax.set_xlim(x[0] - 0.5 * (x[1] - x[0]), x[-1] + 0.5 * (x[-1] - x[-2]))
    ax.set_ylim(y[0] - 0.5 * (y[1] - y[0]), y[-1] + 0.5 * (y[-1] - y[-2]))
    ax.set_xlabel(region["labels"][0])
    ax.set_ylabel(region["labels"][1])
    ax.set_title(plot_title or title)
    ax.legend(handles=legend, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3,
              frameon=False, handlelength=2.2, columnspacing=1.4)
    fig.tight_layout()
    if field == "lambda_max":
        kind = ("an exact map (" + region["exact_reason"] + ")" if region["exact"] else
                "a slice with the other states at zero (" + region["exact_reason"] + ")")
    elif region["spans_state"]:
        kind = "an exact map (the box names every state)"
    else:
        kind = ("a slice with the other states at zero: xᵀΔXx depends on them through x itself, "
                "even where ΔX does not")
    out = (f"; the paths of {', '.join(left_box)} leave the box, and are drawn only inside it"
           if left_box else "")
    whose = ""
    if controller:
        others = [n for n in names if n != controller]
        whose = (f" The map is that of {controller}'s X(x)"
                 + (f"; the path of {', '.join(others)} shows where its state went, not its own "
                    f"ΔX." if others else "."))
    figs.save(fig, stem, title,
              f"{caption_quantity or quantity} over the {region['grid'][0]} × {region['grid'][1]} grid of the box, "
              f"on a diverging scale centred at 0 (each sign scaled to its own extreme), hatched "
              f"where positive, with the zero contour, the worst state found (star), the initial "
              f"state (circle) and each run's path{out}. Each cell is one grid point; the zero "
              f"contour is interpolated between them. {extra_caption} This is {kind}.{whose}")


def draw_region_curves(figs, region):
    """The 1-state region: λ_max and the normalised decrease as curves over the one axis."""
    import numpy as np
    x = region["axes"][0]
    fig, axes = figs.plt.subplots(2, 1, figsize=(6.2, 5.2), sharex=True)
    rows = [("lambda_max", r"$\lambda_{max}(\Delta X)$", region.get("worst_state_named"),
             region["worst_lambda_max"]),
            ("normalised_decrease", r"$x^{T}\Delta X x / x^{T} X x$ [1/s]",
             region.get("worst_decrease_state_named"), region.get("worst_decrease"))]
    for ax, (field, label, worst, worst_value) in zip(axes, rows):
        z = region[field]
        _shade_positive(ax, x, z, colour="#c0392b", label="> 0")
        ax.plot(x, z, color="#1f4e9c")
        ax.axhline(0.0, color="black", linewidth=0.8)
        ax.axvline(region["initial_state_named"][0], color="black", linestyle=":",
                   label="initial state")
        if worst is not None and worst_value is not None and np.isfinite(worst[0]):
            ax.plot(worst[0], worst_value, "*", markersize=13, markerfacecolor="#ffd54f",
                    markeredgecolor="black", label=f"worst {worst_value:.3g}", clip_on=False)
        ax.set_ylabel(label)
        ax.legend(loc="best")
    axes[-1].set_xlabel(region["labels"][0])
    axes[-1].set_xlim(*region["bounds"][0])
    fig.tight_layout()
    kind = ("exact" if region["exact"] and region["spans_state"] else
            "a slice with the other states at zero" if not region["exact"] else
            "exact for λ_max(ΔX); for xᵀΔXx/xᵀXx a slice with the other states at zero")
    figs.save(fig, "region_curves", "λ_max(ΔX) and xᵀΔXx/xᵀXx over the box",
              f"λ_max(ΔX) (top) and the relative decay rate xᵀΔXx/xᵀXx of V (bottom) along the "
              f"one named state of the box, shaded where positive, with the initial state "
              f"(dotted) and the worst points found (stars); the curves are {kind}.")


# --------------------------------------------------------------------------------------------
# HTML
# --------------------------------------------------------------------------------------------

def controller_order(cert, trajectories):
    """Names in the order of experiment.controllers (so colours match the run report), then any
    other trajectory."""
    listed = []
    for c in (cert.get("experiment") or {}).get("controllers") or []:
        name = c.get("name") if isinstance(c, dict) else c if isinstance(c, str) else None
        if isinstance(name, str) and name not in listed:
            listed.append(name)
    names = [n for n in listed if n in trajectories] + \
        [n for n in trajectories if n not in listed]
    index = {n: (listed.index(n) if n in listed else len(listed) + k)
             for k, n in enumerate(n for n in names)}
    return names, [index[n] for n in names]


def verdict_rows(cert, region):
    """(heading, html, css class) rows saying what the grid and the search found, honestly."""
    import numpy as np
    rows = []
    labels = region["labels"]
    lam = region["worst_lambda_max"]
    # Signs within what rounding can do decide nothing (sdre certify's kSignTolerance band; 0 for
    # a certificate.json written without it).
    lam_band = region.get("worst_lambda_rounding") or 0.0
    cf_all = region["certified_fraction"]
    npts = int(np.prod(region["grid"]))
    unsolved = int(np.sum(~np.isfinite(region["lambda_max"])))
    wp = cert.get("well_posedness") or {}
    if _is_number(wp.get("unsolved_points")):
        unsolved = max(unsolved, int(wp["unsolved_points"]))
    search = region["worst_search"]
    where = fmt_state(labels, region["worst_state_named"])
    if lam is None:
        rows.append(("ΔX(x) < 0 (eq. 5)",
                     "No worst case was found (worst_lambda_max is null): the grid and the "
                     "search give no evidence either way.", "unsure"))
    elif -lam_band <= lam <= lam_band or (
            lam < 0 and cf_all is not None and round(cf_all * npts) < npts - unsolved):
        rows.append(("ΔX(x) < 0 (eq. 5)",
                     f"Not decided: the largest λ_max(ΔX) found, {lam:.4g} at {esc(where)}, is "
                     f"within rounding of 0 (±{lam_band:.2g}), or ΔX &lt; 0 is not decided at "
                     f"every grid point (it holds beyond rounding at {pct(cf_all)} of them). "
                     f"Sampled/searched, not verified.", "unsure"))
    elif lam < 0 and unsolved == 0:
        rows.append(("ΔX(x) < 0 (eq. 5)",
                     f"No violation of ΔX &lt; 0 found on the grid and by the search in the box — "
                     f"this supports the certificate on this box; it does not prove it "
                     f"(sampled/searched, not verified). The largest λ_max(ΔX) found is "
                     f"{lam:.4g}, at {esc(where)}.", "good"))
    elif lam < 0:
        rows.append(("ΔX(x) < 0 (eq. 5)",
                     f"No violation of ΔX &lt; 0 found where the SDRE could be solved (largest "
                     f"λ_max = {lam:.4g} at {esc(where)}), but the box is not covered: see "
                     f"the unsolved points below. Sampled/searched, not verified.", "unsure"))
    else:
        cf = region["certified_fraction"]
        rows.append(("ΔX(x) < 0 (eq. 5)",
                     f"ΔX &lt; 0 fails at {esc(where)}: λ_max(ΔX) = {lam:.4g} ≥ 0 there, so "
                     f"the theorem does not apply there, and it does not certify this box. "
                     f"ΔX &lt; 0 holds beyond rounding at {pct(cf)} of the {npts} grid points "
                     f"(the λ_max map hatches λ_max ≥ 0).", "fail"))
    if unsolved:
        rows.append(("SDRE solvable",
                     f"The SDRE has no solution at {unsolved} of the {npts} grid points: "
                     f"X(x) &gt; 0, a hypothesis of Theorem 2.1, is not established there and "
                     f"the certificate cannot cover them.", "fail"))
    wd, df = region.get("worst_decrease"), region["decrease_fraction"]
    wd_band = region.get("worst_decrease_rounding") or 0.0
    wd_where = region.get("worst_decrease_state_named")
    wd_at = f" at {esc(fmt_state(labels, wd_where))}" if wd_where is not None else ""
    if wd is None:
        rows.append(("V̇ = xᵀΔXx < 0", f"Not evaluated (worst_decrease missing); xᵀΔXx &lt; 0 at "
                                       f"{pct(df)} of the grid points.", "unsure"))
    elif -wd_band <= wd <= wd_band or (wd < 0 and unsolved == 0 and df is not None and df < 1.0):
        rows.append(("V̇ = xᵀΔXx < 0",
                     f"Not decided: the largest relative rate found, {wd:.3g} /s{wd_at}, is "
                     f"within rounding of 0 (±{wd_band:.2g} /s), or xᵀΔXx &lt; 0 is not decided "
                     f"at every grid point (it holds beyond rounding at {pct(df)} of them).",
                     "unsure"))
    elif wd < 0:
        rows.append(("V̇ = xᵀΔXx < 0",
                     f"xᵀΔXx &lt; 0 at every sampled point of the box (x ≠ 0): under the bilinear "
                     f"model V decreases there; the slowest relative decay found is "
                     f"{-wd:.3g} /s{wd_at}.", "good"))
    else:
        rows.append(("V̇ = xᵀΔXx < 0",
                     f"xᵀΔXx &gt; 0 somewhere in the box: under the bilinear model V grows "
                     f"there, at a relative rate up to {wd:.3g} /s{wd_at}. xᵀΔXx &lt; 0 at "
                     f"{pct(df)} of the grid points.", "fail"))
    cf = region["certified_fraction"]
    if cf is not None and df is not None and df > cf + 1e-12:
        rows.append(("ΔX < 0 vs. V̇ < 0",
                     f"ΔX &lt; 0 is sufficient, not necessary: V̇ = xᵀΔXx &lt; 0 holds at "
                     f"{pct(df)} of the grid points, ΔX &lt; 0 at only {pct(cf)}.", ""))
    if search:
        parts = [f"{esc(search.get('method', 'search'))}"]
        if "status" in search:
            parts.append(f"status {esc(search['status'])}")
        if _is_number(search.get("kkt_error")):
            parts.append(f"KKT error {search['kkt_error']:.2g}")
        if _is_number(search.get("improved_on_grid_by")):
            parts.append(f"raised the grid's worst λ_max by {search['improved_on_grid_by']:.3g}")
        ok = str(search.get("status", "")).lower() in ("", "ok", "converged", "solve_succeeded",
                                                       "success", "optimal", "solved")
        rows.append(("Worst-case search", "; ".join(parts) + ". A local search: it finds local "
                     "maxima of λ_max from its starts, not the global one.", "" if ok else "unsure"))
    rows.append(("Map", ("<b>exact</b>: " if region["exact"] else
                         "<b>a slice</b> (other states at zero): ") + esc(region["exact_reason"]),
                 "" if region["exact"] else "unsure"))
    rows.append(roa_row(region))
    return rows


def roa_row(region):
    c, v0 = region["roa_level"], region["initial_state_V"]
    x0 = esc(fmt_state(region["labels"], region["initial_state_named"]))
    res = f" Resolution: {esc(region['roa_resolution'])}." if region["roa_resolution"] else ""
    limited = region["roa_limited_by"]
    if c is None:
        why = f" ({esc(limited)})" if limited else ""
        return ("Region of attraction",
                f"No sublevel set {{V &lt; c}} in the box has V̇ &lt; 0 at all its sampled "
                f"points{why}: no region-of-attraction estimate, so nothing is said about the "
                f"initial state ({x0}).{res}", "fail")
    level = f"{{V &lt; {c:.4g}}}" + (f", limited by {esc(limited)}" if limited else "")
    if v0 is None:
        return ("Region of attraction", f"Estimate {level}; V at the initial state ({x0}) is not "
                                        f"known.{res}", "unsure")
    if not region["initial_state_in_box"]:
        return ("Region of attraction",
                f"Estimate {level}. The initial state ({x0}) is not in the box (or not on its "
                f"slice): nothing was sampled around it, so nothing is said about its motion, "
                f"whatever V(x₀) = {v0:.4g} is.{res}", "unsure")
    if v0 < c:
        if not region["spans_state"]:
            return ("Region of attraction",
                    f"V(x₀) = {v0:.4g} at the initial state ({x0}) is below the level c = "
                    f"{c:.4g} ({level}), but the level is of the slice with the states not named "
                    f"in the box at zero: a motion leaves the slice, and {{V &lt; c}} of the "
                    f"whole state space was not sampled, so this is <b>not</b> a region of "
                    f"attraction of the system.{res}", "unsure")
        # Not green: c is the smallest violating V that the grid and the rays found, an upper
        # bound on the certified level. On a 5⁴ box of the paper's arm a violation lay at a V 6.3
        # times below the rays' level (review, eighteenth session).
        return ("Region of attraction",
                f"The initial state ({x0}) is <b>inside</b> the estimate: V(x₀) = {v0:.4g} &lt; c = "
                f"{c:.4g} ({level}). For the bilinear model with continuous feedback a motion from "
                f"it would stay in {{V &lt; c}} with V decreasing if no point of {{V &lt; c}} had "
                f"xᵀΔXx ≥ 0. That was checked only at the sampled points: c is the smallest V at a "
                f"violation found, an <b>upper bound</b> on the certified level (a violation "
                f"between the samples lowers it), so this is evidence, not a certificate.{res}",
                "unsure")
    return ("Region of attraction",
            f"The initial state ({x0}) is <b>outside</b> the estimate {level}: V(x₀) = {v0:.4g} "
            f"≥ c = {c:.4g} ({v0 / c:.3g} times the level). The certificate says nothing about "
            f"the motion from this initial state: that the runs converge is observed, not "
            f"certified.{res}", "fail")


def well_posedness_table(wp):
    if not wp:
        return '<p class="muted">certificate.json has no well_posedness section.</p>'
    rows = []
    m = wp.get("min_closed_loop_margin")
    if "min_closed_loop_margin" in wp:
        cls = "good" if _is_number(m) and m > 0 else "fail"
        words = ("every grid point's A − GX is Hurwitz" if _is_number(m) and m > 0 else
                 "some grid point's A − GX is not Hurwitz (or unknown)")
        rows.append(("min closed-loop margin −max Re λ(A − GX) [1/s]", fmt_number(m), words, cls))
    c = wp.get("max_x_condition")
    if "max_x_condition" in wp:
        bad = not _is_number(c) or c > 1e10
        words = ("X is nearly singular somewhere: V and ΔX there carry few correct digits" if bad
                 else "X is well enough conditioned for V and ΔX to be trusted")
        rows.append(("max cond(X)", fmt_number(c, 3), words, "unsure" if bad else "good"))
    u = wp.get("unsolved_points")
    if "unsolved_points" in wp:
        cls = "good" if u == 0 else "fail"
        words = "the SDRE was solved at every grid point" if u == 0 else \
            "grid points where the SDRE had no stabilising solution"
        rows.append(("grid points without a solution", fmt_number(u), words, cls))
    body = "".join(f'<tr><th class="l">{esc(k)}</th><td>{v}</td><td class="l {cls}">{esc(w)}</td></tr>'
                   for k, v, w, cls in rows)
    return f'<table id="well-posedness" class="verdict">{body}</table>'


def trajectory_table(names, trajs, region):
    import numpy as np
    out = ['<table id="trajectories"><tr><th class="l">controller</th><th>samples</th>'
           "<th>end [s]</th><th>V(0)</th><th>V(end)</th><th>max λ_max(ΔX)</th>"
           "<th>samples with λ_max ≥ 0</th><th>samples with xᵀΔXx &gt; 0</th>"
           "<th>samples with V̇ &gt; 0</th><th>max |V̇ − xᵀΔXx| / max |V̇|</th>"
           '<th class="l">path in the box</th></tr>']
    for name, tr in zip(names, trajs):
        def frac(v, strict=True):
            # None without a finite sample (a run on fallback gains throughout), not nan %.
            ok = np.isfinite(v)
            if not ok.any():
                return None
            return float(np.mean(v[ok] > 0)) if strict else float(np.mean(v[ok] >= 0))

        lam = tr["lambda_max"]
        lam_max = float(np.nanmax(lam)) if np.isfinite(lam).any() else None
        gap = np.abs(tr["Vdot"] - tr["xDx"])
        scale = np.nanmax(np.abs(tr["Vdot"])) if np.isfinite(tr["Vdot"]).any() else None
        rel = float(np.nanmax(gap) / scale) if scale and np.isfinite(gap).any() else None
        inside = "—"
        if region and len(region["states"]) <= 2:
            ok = np.all([np.isfinite(s) for s in tr["named"]], axis=0)
            within = np.ones_like(ok)
            for s, (lo, hi) in zip(tr["named"], region["bounds"]):
                within &= (s >= lo) & (s <= hi)
            inside = "inside" if np.all(within[ok]) else \
                f"leaves it ({pct(float(np.mean(~within[ok])))} of samples outside)"
        cls = lambda bad: ' class="warn"' if bad else ""  # noqa: E731
        f_lam = frac(lam, strict=False)
        f_xdx, f_vd = frac(tr["xDx"]), frac(tr["Vdot"])
        out.append(
            f'<tr><td class="l">{esc(name)}</td><td>{tr["t"].size}</td>'
            f'<td>{tr["t"][-1]:.4g}</td><td>{fmt_number(float(tr["V"][0]))}</td>'
            f'<td>{fmt_number(float(tr["V"][-1]))}</td>'
            f'<td{cls(lam_max is not None and lam_max >= 0)}>{fmt_number(lam_max)}</td>'
            f'<td{cls(f_lam)}>{pct(f_lam)}</td><td{cls(f_xdx)}>{pct(f_xdx)}</td>'
            f'<td{cls(f_vd)}>{pct(f_vd)}</td><td>{fmt_number(rel, 3)}</td>'
            f'<td class="l">{esc(inside)}</td></tr>')
    out.append("</table>")
    return "\n".join(out)


def experiment_section(cert):
    exp = cert.get("experiment") or {}
    pairs = []
    arm = exp.get("arm")
    arm_text = fmt_value(arm) if arm is not None else "—"
    if exp.get("arm_name"):
        arm_text = f"{esc(exp['arm_name'])} ({arm_text})"
    pairs.append(("arm", arm_text))
    plant = exp.get("plant")
    if isinstance(plant, dict):
        rest = {k: v for k, v in plant.items() if k != "model"}
        pairs.append(("plant of the runs", esc(plant.get("model", "—")) +
                      (" " + fmt_value(rest) if rest else "")))
    scenario = exp.get("scenario") if isinstance(exp.get("scenario"), dict) else {}
    for key, value in scenario.items():
        pairs.append((f"scenario.{key}", fmt_value(value)))
    ctrls = exp.get("controllers") or []
    names = [c.get("name") if isinstance(c, dict) else str(c) for c in ctrls]
    pairs.append(("controllers", esc(", ".join(str(n) for n in names)) or "—"))
    pairs.append(("certified controller", esc(cert.get("controller", "—"))))
    pairs.append(("Riccati backend", esc(cert.get("backend", "—"))))
    for key in ("Q", "R"):
        if key in cert:
            pairs.append((key, fmt_matrix(cert[key])))
    full = esc(json.dumps(exp, indent=2, ensure_ascii=False))
    return (f"{key_value_table(pairs, 'experiment')}\n<details><summary>Resolved experiment "
            f"configuration (JSON)</summary><pre>{full}</pre></details>")


def caveats(cert, region):
    exp = cert.get("experiment") or {}
    plant = (exp.get("plant") or {}).get("model") if isinstance(exp.get("plant"), dict) else None
    scenario = exp.get("scenario") if isinstance(exp.get("scenario"), dict) else {}
    ts = scenario.get("sample_time")
    ts_text = f" (here {fmt_number(ts)} s)" if _is_number(ts) else ""
    items = []
    if plant == "bilinear":
        items.append("Model and plant: the certificate is for the bilinear model ẋ = Ax + (E + "
                     "Fx)u (eq. 37) that the SDRE is built on. The runs here use that model as "
                     "the plant, so it says nothing about the real, nonlinear arm.")
    else:
        items.append("Model and plant: the certificate is for the bilinear model ẋ = Ax + (E + "
                     "Fx)u (eq. 37) that the SDRE is built on, not for the plant. The runs use "
                     f"the {esc(plant or 'unknown')} plant: V̇ from the plant and the model's "
                     "xᵀΔXx differ by the modelling error (figs. 8–9), and a certificate of the "
                     "model is not one of the plant.")
    items.append("Sample-and-hold: Theorem 2.1 is for continuous feedback u = −R⁻¹BᵀX(x)x; the "
                 f"controller holds u for one sample{ts_text}, which the theorem does not cover "
                 "and which is not bounded here.")
    if region is not None:
        search = (region.get("worst_search") or {}).get("method", "a local search")
        grid = " × ".join(map(str, region["grid"]))
        items.append(f"Sampled grid and local search: ΔX &lt; 0 was checked at the {grid} grid "
                     f"points and by {esc(search)}; a violation between grid points or away from "
                     "the search's starts can be missed. This is evidence, not a proof (that would "
                     "need interval arithmetic or an SOS/LMI certificate).")
        if not region["exact"]:
            items.append("Slice: the maps fix the states not named in the box at zero, so they "
                         "show a slice of the state space; ΔX may be worse off the slice. "
                         + esc(region["exact_reason"]))
        if not region["spans_state"]:
            items.append("The decay-rate map and the region-of-attraction level are of the slice "
                         "(the states not named in the box at zero): xᵀΔXx depends on those "
                         "states through x itself, and a motion leaves the slice, so the level is "
                         "not a region of attraction of the system.")
    else:
        items.append("Sampled grid and local search: the region was not computed, so nothing "
                     "was sampled or searched.")
    items += [esc(c) for c in cert.get("caveats", [])]
    return '<div class="caveats" id="caveats"><b>Caveats</b><ul>' + \
        "".join(f"<li>{c}</li>" for c in items) + "</ul></div>"


def write_html(cert_dir, cert, region, names, trajs, figures, notes):
    status = cert["status"]
    reason = cert.get("reason") or ""
    title = f"sdre stability certificate — {os.path.basename(os.path.abspath(cert_dir))}"
    if status == "complete":
        banner = (f'<div class="status ok" id="status">Status: <b>complete</b>'
                  f'{" — " + esc(reason) if reason else ""}</div>')
    else:
        banner = (f'<div class="status bad" id="status">&#9888; Status: <b>{esc(status)}</b> — '
                  f'{esc(reason) if reason else "no reason given"}. `sdre certify` did not '
                  f"finish: the verdict, maps and figures below cover only what it wrote before "
                  f"it stopped, and are not a certificate.</div>")
    if region is not None:
        vrows = "".join(f'<tr><th class="l">{esc(h)}</th><td class="l {c}">{t}</td></tr>'
                        for h, t, c in verdict_rows(cert, region))
        verdict = f'<table id="verdict" class="verdict">{vrows}</table>'
        states = esc(", ".join(f"{s} ∈ [{lo:g}, {hi:g}] ({label})" for s, (lo, hi), label in
                               zip(region["states"], region["bounds"], region["labels"])))
        verdict = f"<p>Box: {states}.</p>\n" + verdict
    else:
        verdict = '<p class="status bad">No region in certificate.json: nothing to judge.</p>'
    versions = cert.get("versions") or {}
    version_pairs = [(k, fmt_value(v)) for k, v in versions.items()]
    version_pairs.append(("git revision", f"<code>{esc(cert.get('git_revision', '—'))}</code>"))
    fig_html = []
    for k, (stem, fig_title, caption, png) in enumerate(figures, start=1):
        data = base64.b64encode(png).decode("ascii")
        fig_html.append(
            f'<figure id="fig-{esc(stem)}"><img alt="{esc(fig_title)}" '
            f'src="data:image/png;base64,{data}">'
            f"<figcaption><b>Figure {k}.</b> {esc(caption)} "
            f'<span class="muted">(vector: <code>figures/{esc(stem)}.svg</code>)</span>'
            f"</figcaption></figure>")
    fig_html += [f'<p class="muted" id="note-{i}">{esc(n)}</p>' for i, n in enumerate(notes)]
    traj_html = trajectory_table(names, trajs, region) if trajs else \
        "<p>No trajectories in certificate.json.</p>"
    generated = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{esc(title)}</title><style>{CSS}{EXTRA_CSS}</style></head>
<body>
<h1>{esc(title)}</h1>
<p class="muted">Theorem 2.1 of Nakayama (2015): if X(x) &gt; 0 solves the SDRE and
ΔX = Ẋ − Q − XBR⁻¹BᵀX &lt; 0 (eq. 5), then V = xᵀX(x)x is a Lyapunov function of the closed loop
with V̇ = xᵀΔX(x)x. This report shows where that was checked, what was found, and what it does not
show. Directory <code>{esc(os.path.abspath(cert_dir))}</code>; report generated {generated}.</p>
{banner}
<h2>Verdict</h2>
{verdict}
{caveats(cert, region)}
<h2>Experiment</h2>
{experiment_section(cert)}
<h2>Well-posedness over the grid</h2>
{well_posedness_table(cert.get("well_posedness") or {})}
<h2>Along the runs</h2>
{traj_html}
<p class="muted">V̇ is xᵀẊx + 2xᵀXẋ with ẋ from the plant (what happened); xᵀΔXx is the bilinear
model's prediction of it. Their gap is the modelling error (and sample-and-hold).</p>
<h2>Figures</h2>
{"".join(fig_html)}
<h2>Versions</h2>
{key_value_table(version_pairs, "versions")}
</body></html>
"""
    path = os.path.join(cert_dir, "certificate.html")
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(page)
    os.replace(tmp, path)
    return path


# --------------------------------------------------------------------------------------------

def make_report(cert_dir):
    try:
        import numpy  # noqa: F401
    except ImportError as e:
        raise EnvironmentError_(f"cannot import numpy under {sys.executable} ({e}); install "
                                f"python3-numpy and run the script with /usr/bin/python3")
    cert, region, trajectories = load_certificate(cert_dir)
    names, indices = controller_order(cert, trajectories)
    trajs = [trajectories[n] for n in names]
    try:
        figs = Figures(os.path.join(cert_dir, "figures"))
    except ImportError as e:
        raise EnvironmentError_(f"cannot import matplotlib under {sys.executable} ({e}); install "
                                f"python3-matplotlib and run the script with /usr/bin/python3")
    exp = cert.get("experiment") or {}
    plant = (exp.get("plant") or {}).get("model", "unknown") \
        if isinstance(exp.get("plant"), dict) else "unknown"
    notes = []
    if trajs:
        draw_lyapunov(figs, [{"name": n} for n in names], trajs, indices)
        draw_decrease(figs, names, trajs, plant)
        draw_lambda_trajectory(figs, names, indices, trajs)
    if region is not None:
        k = len(region["states"])
        if k == 2:
            draw_region_map(
                figs, region, names, indices, trajs, "lambda_max", "region_lambda_max",
                "λ_max(ΔX) over the box", r"$\lambda_{max}$",
                r"largest eigenvalue $\lambda_{max}(\Delta X(x))$", "worst_state_named",
                region["worst_lambda_max"],
                "Where it is negative ΔX < 0 (eq. 5) holds; the hatched part is where the "
                "theorem does not apply.", plot_title=r"$\lambda_{max}(\Delta X)$ over the box",
                caption_quantity="The largest eigenvalue λ_max(ΔX(x))",
                controller=cert.get("controller"))
            draw_region_map(
                figs, region, names, indices, trajs, "normalised_decrease",
                "region_decrease", "Relative decay rate of V over the box",
                r"$x^{T}\Delta X x / x^{T}Xx$",
                r"$x^{T}\Delta X x\ /\ x^{T} X x$ [1/s]", "worst_decrease_state_named",
                region.get("worst_decrease"),
                "Negative where the model's V decreases (at that relative rate, 1/s); it can be "
                "negative where ΔX < 0 fails, because xᵀΔXx < 0 needs ΔX < 0 only along x.",
                caption_quantity="The relative decay rate xᵀΔXx / xᵀXx of V (1/s)",
                controller=cert.get("controller"))
        elif k == 1:
            draw_region_curves(figs, region)
        else:
            notes.append(f"The box has {k} named states ({', '.join(region['states'])}): no "
                         f"region maps are drawn for more than two, see the verdict for the "
                         f"worst states found.")
    return write_html(cert_dir, cert, region, names, trajs, figs.items, notes)


def main(argv):
    return script_main(argv, make_report, "certificate_report", __doc__)


if __name__ == "__main__":
    sys.exit(main(sys.argv))
