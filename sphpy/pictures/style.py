"""What every figure of the package shares: the report's line styles, labels, the class colours of
the stability maps, and the figure's frame (an Agg canvas: no global matplotlib state is touched).
"""

from __future__ import annotations

import textwrap

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..studies.runs import description

EXACT = dict(color="C0", lw=4, alpha=0.55, solid_capstyle="butt", zorder=1)  # the report's thick blue line
SPH = dict(color="k", zorder=3)
DPI = 110
LABELS = {"rho": r"density $\rho$", "v": "velocity $v$", "u": "internal energy $u$",
          "P": "pressure $P$", "h": "smoothing length $h$"}
CLASS_COLOURS = ("#4daf4a", "#ff9f1c", "#d7191c", "#7f7f7f")  # stable, oscillating, failed, timeout


def blank_figure(width, height):
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig


def wrap_text(text, fig, fontsize):
    """Wrap text to the figure's width (about 0.55 em per character)."""
    width = int(fig.get_figwidth() * 72 / (0.55 * fontsize))
    # never break inside $...$ (mathtext): protect its spaces while wrapping
    parts = text.split("$")
    text = "$".join(p.replace(" ", "\0") if i % 2 else p for i, p in enumerate(parts))
    lines = (textwrap.fill(line, width) for line in text.split("\n"))
    return "\n".join(lines).replace("\0", " ")


def finish(fig, path, title, caption=None, top=0.9, bottom=0.08, left=None, hspace=0.38):
    fig.suptitle(wrap_text(title, fig, 10), fontsize=10)
    if caption:
        fig.text(0.01, 0.008, wrap_text(caption, fig, 7), fontsize=7, va="bottom", ha="left")
    if left is None:  # about 0.75 inch for the tick and axis labels
        left = min(0.12, 0.75 / fig.get_figwidth())
    fig.subplots_adjust(top=top, bottom=bottom, left=left, right=0.98, hspace=hspace, wspace=0.3)
    keep_labels_inside(fig, left, 0.98)
    fig.savefig(path, dpi=DPI)
    return path


def keep_labels_inside(fig, left, right, pad=0.05):
    """Move the left and right edges of the subplots in until every axes'
    tick labels, axis labels, titles and legends lie inside the figure, at
    least `pad` inches from its sides (wide log-axis tick labels such as
    4x10^-2 need more than the 0.75 inch `finish` gives).  Figures whose
    labels fit already are left as they are."""
    width = fig.get_figwidth()
    for _ in range(4):  # the labels keep their size, so this settles at once
        renderer = fig.canvas.get_renderer()
        boxes = [ax.get_tightbbox(renderer) for ax in fig.axes if ax.get_visible()]
        if not boxes:
            return
        over_left = pad - min(b.x0 for b in boxes) / fig.dpi
        over_right = max(b.x1 for b in boxes) / fig.dpi - (width - pad)
        if over_left <= 1e-3 and over_right <= 1e-3:
            return
        left += max(over_left, 0.0) / width
        right -= max(over_right, 0.0) / width
        fig.subplots_adjust(left=left, right=right)


def common_description(c, vary, drop=()):
    """`description` without the varied parameters (for a figure of several
    runs) and without the parts in `drop`."""
    d = description(c)
    parts = [p for p in d.split(", ")
             if not any(p.startswith(v + "=") for v in vary) and p not in drop]
    return ", ".join(parts)


def panel_title(c, vary):
    """A panel title: integrator, scene and the fixed parameters that matter."""
    return common_description(c, vary, drop=(c["integrator"], "variable h", "adaptive dt", "C engine",
                                  f"$\\eta$={c['eta']:g}", f"$\\alpha_u$={c['alpha_u']:g}"))
