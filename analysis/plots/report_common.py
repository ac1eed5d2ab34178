"""Pieces the sdre reports share: errors, the figure style and controller colours, figure
saving (PNG + SVG), the V figures of the paper's figs. 6-7, and HTML helpers.

run_report.py (`sdre run`) and certificate_report.py (`sdre certify`) import this module from
their own directory; run both with /usr/bin/python3 (Debian's numpy and matplotlib import only
under that interpreter).
"""

import html
import io
import json
import math
import os
import sys

EXIT_INPUT = 2
EXIT_ENVIRONMENT = 3
V_SPLIT_S = 0.1  # the paper splits V and x'dXx at 0.1 s (figs 6/7 and 8/9)


class ReportError(Exception):
    """An expected input error: reported as one line, no traceback."""


class EnvironmentError_(Exception):
    """numpy or matplotlib missing under this interpreter."""


def script_main(argv, make_report, program, doc):
    """The command line every report script has: `program DIR` prints the page it wrote; bad input
    exits EXIT_INPUT and a missing library EXIT_ENVIRONMENT, each with one line on stderr."""
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(doc.strip().splitlines()[2], file=sys.stderr)
        return EXIT_INPUT
    try:
        path = make_report(argv[1])
    except ReportError as e:
        print(f"{program}: {e}", file=sys.stderr)
        return EXIT_INPUT
    except EnvironmentError_ as e:
        print(f"{program}: {e}", file=sys.stderr)
        return EXIT_ENVIRONMENT
    print(path)
    return 0


# One colour and one line style per controller, the same in every figure and in both reports,
# distinguishable in greyscale print.
CONTROLLER_COLOURS = ("#1f4e9c", "#c0392b", "#2e8b57", "#8e44ad", "#d68910", "#17a2b8",
                      "#555555", "#a0522d")
CONTROLLER_STYLES = ("-", "--", "-.", ":")


def style():
    import matplotlib

    matplotlib.rcParams.update({
        "font.size": 10, "axes.titlesize": 10.5, "axes.labelsize": 10, "legend.fontsize": 8.5,
        "xtick.labelsize": 9, "ytick.labelsize": 9, "axes.grid": True, "grid.alpha": 0.3,
        "grid.linewidth": 0.6, "axes.spines.top": False, "axes.spines.right": False,
        "lines.linewidth": 1.4, "legend.framealpha": 0.9, "figure.dpi": 120,
        "savefig.dpi": 120, "svg.fonttype": "path", "mathtext.default": "regular",
        "axes.formatter.useoffset": False,
    })


def controller_line(i):
    return {"color": CONTROLLER_COLOURS[i % len(CONTROLLER_COLOURS)],
            "linestyle": CONTROLLER_STYLES[i % len(CONTROLLER_STYLES)]}


def window(t, lo, hi):
    return (t >= lo - 1e-12) & (t <= hi + 1e-12) if hi is not None else (t >= lo - 1e-12)


class Figures:
    """Draws the figures into DIR/figures and remembers them for the HTML page."""

    def __init__(self, out_dir):
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        self.plt = plt
        self.out_dir = out_dir
        self.items = []  # (stem, title, caption, png bytes)
        os.makedirs(out_dir, exist_ok=True)
        style()

    def save(self, fig, stem, title, caption):
        # The tight bounding box (shared legends included) computed once for both formats:
        # bbox_inches="tight" would draw every figure twice per format.
        renderer = fig.canvas.get_renderer()
        box = fig.get_tightbbox(renderer).padded(0.05)
        options = {"bbox_inches": box}
        fig.savefig(os.path.join(self.out_dir, stem + ".svg"), metadata={"Date": None}, **options)
        buffer = io.BytesIO()
        fig.savefig(buffer, format="png", metadata={"Software": None}, **options)
        png = buffer.getvalue()
        with open(os.path.join(self.out_dir, stem + ".png"), "wb") as f:
            f.write(png)
        self.plt.close(fig)
        self.items.append((stem, title, caption, png))


def log_decades(values):
    """Decades spanned by the positive finite values, or None if any value is <= 0."""
    import numpy as np
    v = np.concatenate([np.asarray(x) for x in values]) if values else np.array([])
    v = v[np.isfinite(v)]
    if v.size == 0 or np.any(v <= 0):
        return None
    return math.log10(v.max() / v.min()) if v.min() > 0 else None


def draw_lyapunov(figs, controllers, trajs, indices=None):
    """Figs. 6-7: V over 0-0.1 s and 0.1 s-end. indices[k] is the colour slot of controllers[k]
    (default: its position), so a report drawing a subset keeps each controller's colour."""
    if indices is None:
        indices = range(len(controllers))
    t_end = max(tr["t"][-1] for tr in trajs)
    windows = [(0.0, min(V_SPLIT_S, t_end), "early", "fig. 6")]
    if t_end > V_SPLIT_S:
        windows.append((V_SPLIT_S, t_end, "late", "fig. 7"))
    for lo, hi, stem, ref in windows:
        fig, ax = figs.plt.subplots(figsize=(6.2, 3.4))
        shown = []
        for i, c, tr in zip(indices, controllers, trajs):
            w = window(tr["t"], lo, hi)
            if w.any():
                ax.plot(tr["t"][w], tr["V"][w], label=c["name"], **controller_line(i))
                shown.append(tr["V"][w])
        decades = log_decades(shown)
        # A decaying V is exponential after the transient: on a log axis both controllers' tails
        # stay visible and the decay rate is a slope. Early on V changes by less, linear reads better.
        use_log = stem == "late" and decades is not None and decades >= 2.0
        if use_log:
            ax.set_yscale("log")
            scale = (f"logarithmic axis, because V spans {decades:.1f} decades in this window and "
                     f"a linear axis would flatten its tail to zero")
        elif stem == "late":
            scale = ("linear axis, because V " + ("spans under two decades in this window"
                                                  if decades is not None else
                                                  "has zeros or no positive values here"))
        else:
            scale = "linear axis"
        ax.set_xlim(lo, hi)
        ax.set_xlabel("time t [s]")
        ax.set_ylabel(r"$V = x^{T} X(x)\, x$")
        ax.set_title(f"Lyapunov function V, {lo:g}–{hi:.3g} s")
        ax.legend(loc="best")
        fig.tight_layout()
        figs.save(fig, f"lyapunov_{stem}", f"Lyapunov function V, {lo:g}–{hi:.3g} s",
                  f"V = xᵀX(x)x of every controller on {lo:g}–{hi:.3g} s, {scale} "
                  f"(the analogue of the paper's {ref}).")


CSS = """
body{font-family:-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;max-width:980px;margin:2em auto;
padding:0 1em;color:#222;line-height:1.45}
h1{font-size:1.6em;margin-bottom:.2em}h2{font-size:1.2em;margin-top:1.8em;border-bottom:1px solid #ddd}
table{border-collapse:collapse;margin:.6em 0;font-size:.92em}
th,td{border:1px solid #ccc;padding:.3em .6em;text-align:right}
th{background:#f3f3f3}td.l,th.l{text-align:left}
td.warn{background:#fdecea;color:#922}
.status{padding:.8em 1em;border-radius:4px;margin:1em 0;font-size:1.05em}
.ok{background:#e8f5e9;border:1px solid #81c784}
.bad{background:#fdecea;border:2px solid #c0392b;color:#7b1f16;font-size:1.2em}
figure{margin:1.5em 0}figure img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{font-size:.92em;color:#333;margin-top:.3em}
code,pre{font-family:Menlo,Consolas,monospace;font-size:.88em}
pre{background:#f7f7f7;padding:.6em;overflow-x:auto}
.muted{color:#666;font-size:.9em}
"""


def esc(value):
    return html.escape(str(value), quote=True)


def fmt_number(value, digits=4):
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            return str(value)
        return f"{value:.{digits}g}"
    return esc(value)


def fmt_value(value):
    if isinstance(value, (dict, list)):
        return f"<code>{esc(json.dumps(value, ensure_ascii=False))}</code>"
    return fmt_number(value) if isinstance(value, (int, float)) or value is None else esc(value)


def key_value_table(pairs, table_id):
    rows = "".join(f'<tr><th class="l">{esc(k)}</th><td class="l">{v}</td></tr>' for k, v in pairs)
    return f'<table id="{table_id}">{rows}</table>'
