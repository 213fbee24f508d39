"""The work-precision front drawn from any sweep table (`fig_front`): every configuration's L1
against wall time, the Pareto front and the winner at each accuracy level (after Hairer & Wanner,
"Solving ODEs II" (1996), section IV.10).
"""

from __future__ import annotations

from matplotlib.lines import Line2D

from ..studies.work_precision import COMPLETED, configuration, front_winners, pareto_front, varying_names
from .style import blank_figure, finish

#: The accuracies at which the front names its winner (issue 15).
FRONT_LEVELS = (4e-3, 2.5e-3, 1e-3)


#: The channels `fig_front` can show a parameter by, each with its styles in order.
FRONT_CHANNELS = {"color": [f"C{i}" for i in range(10)], "marker": list("os^vDP<>*X"),
                  "linestyle": ["-", "--", ":", "-."], "fill": ["full", "none"]}


def _front_styles(rows, encode):
    """{parameter: {value: style}} for each parameter of `encode` ({name:
    channel}), the values in sorted order taking the channel's styles in turn."""
    styles = {}
    for name, channel in encode.items():
        values = sorted({r.get(name) for r in rows}, key=repr)
        options = FRONT_CHANNELS[channel]
        styles[name] = {v: options[i % len(options)] for i, v in enumerate(values)}
    return styles


def _front_line(r, styles, encode, index):
    """The line keywords of a configuration (its row `r`): by `encode`, or
    colour and marker by the curve's index without one."""
    if not encode:
        return dict(marker="os^vDP"[index % 6], color=f"C{index % 10}", ms=4, lw=0.8)
    style = dict(marker="o", color="0.3", ls="-", fillstyle="full", ms=4, lw=0.7, alpha=0.75)
    keys = {"color": "color", "marker": "marker", "linestyle": "ls", "fill": "fillstyle"}
    for name, channel in encode.items():
        style[keys[channel]] = styles[name][r.get(name)]
    return style


def _front_legend(ax, styles, encode):
    """One legend entry per value of each encoded parameter."""
    handles = []
    for name, channel in encode.items():
        for value, style in styles[name].items():
            kw = dict(color="0.3", marker="o" if channel in ("fill", "color") else None, ls="-")
            kw.update({"color": dict(color=style), "marker": dict(marker=style, ls="none"),
                       "linestyle": dict(ls=style, marker=None), "fill": dict(fillstyle=style, ls="none")}[channel])
            handles.append(Line2D([], [], label=f"{name}={value}", **kw))
    handles.append(Line2D([], [], color="k", lw=2.5, alpha=0.4, label="Pareto front"))
    ax.legend(handles=handles, fontsize=7, loc="upper right", ncol=2)


def fig_front(path, rows, title, names=None, levels=FRONT_LEVELS, encode=None):
    """The work-precision front of sweep rows: L1 of rho against wall time,
    one curve per configuration (the parameters `names`, default every
    varying one but n) over N, the Pareto front (`pareto_front`) and
    the winner at each accuracy of `levels`.  `encode` ({parameter: channel
    of `FRONT_CHANNELS`}) styles each curve by its parameters (for many
    configurations: one legend entry per value); without it each curve has
    its own colour and legend entry.  Returns (path, {level: winning row or None})."""
    names = varying_names(rows, exclude=("n",)) if names is None else list(names)
    configs = {}
    for r in rows:
        if r["status"] in COMPLETED:
            configs.setdefault(configuration(r, names), []).append(r)
    styles = _front_styles(rows, encode) if encode else {}
    fig = blank_figure(13, 8.5)
    ax = fig.add_subplot(1, 1, 1)
    for i, (label, mine) in enumerate(sorted(configs.items())):
        mine.sort(key=lambda r: r["n"])
        ax.loglog([r["wall_time"] for r in mine], [r["l1_rho"] for r in mine],
                  label=None if encode else label, **_front_line(mine[0], styles, encode, i))
    front = pareto_front(rows)
    ax.step([r["wall_time"] for r in front], [r["l1_rho"] for r in front], where="post", color="k", lw=2.5,
            alpha=0.4, zorder=1, label=None if encode else "Pareto front")
    winners = front_winners(rows, levels)
    for level, r in winners.items():
        ax.axhline(level, color="0.5", lw=0.6, ls=":")
        text = "none" if r is None else f"{configuration(r, names)}, N={r['n']}: {r['wall_time']:.3g} s"
        ax.annotate(f"L1 <= {level:g}: {text}", (0.01, level), xycoords=("axes fraction", "data"),
                    xytext=(0, 2), textcoords="offset points", fontsize=7)
        if r is not None:
            ax.plot([r["wall_time"]], [r["l1_rho"]], marker="o", ms=11, mfc="none", mec="k", mew=1.5, zorder=4)
    ax.set_xlabel("wall time of one run [s]")
    ax.set_ylabel("L1 density error")
    ax.grid(True, which="both", alpha=0.3)
    if encode:
        _front_legend(ax, styles, encode)
    else:
        ax.legend(fontsize=6, loc="upper right", ncol=2)
    caption = ("Each point one sweep row that ran to its end time (stable or oscillating); the front: the "
               "rows no other row beats on both wall time and L1; at each dotted level the fastest row "
               "reaching it (circled).")
    return finish(fig, path, title, caption, top=0.9, bottom=0.1), winners
