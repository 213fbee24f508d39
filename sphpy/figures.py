"""Every figure of the seed report (Figures 1-9), a work-precision chart,
two stability maps and the kernel study (kernels.png, pairing.png), computed
from scratch and written as PNG files.

    sphpy figures [--quick] [--out DIR] [--jobs J] [--only fig2|front|atlas]
    python plotting/figures.py ...   (the same, from a checkout)

or, from Python, `make_figures(out_dir, quick=False, jobs=2)`.  Files
(`FIGURES`, all in out_dir):

    fig1_sod_t0_density.png      Sod at t = 0: density estimate and particle positions (variable h)
    fig2_density_timing.png      density-estimation time against N = 100 ... 2000, fixed and variable h
                                 (the report's experiment: the h solve from h = eta L/N)
    fig3_streams_ideal.png       colliding streams, ideal gas, N = 300, L = 15, t = 1, with energy and momentum
    fig4_streams_resolution.png  the same for N = 50, 100, 200, 300
    fig5_streams_isothermal.png  colliding streams, isothermal
    fig6_sod.png                 Sod at t = 0.2, N = 360, ideal gas gamma = 5/3
    fig7_viscosity_alpha.png     ideal streams, alpha = 1, 3, 5 with beta = 0
    fig8_viscosity_beta.png      ideal streams, beta = 2, 10 with alpha = 1
    fig9_viscosity_low_alpha.png ideal streams, alpha = 0.2, beta = 2
    work_precision.png           Sod: L1 density error against wall time and against N (fitted order),
                                 both mass rules and the kernel study's best kernel
    stability_cfl.png            stable / oscillating / failed over cfl and N, euler and rk2
    stability_viscosity.png      the same over alpha and beta (down to 0)
    kernels.png                  the kernel study: Sod gamma = 1.4, L1 and the contact blip against eta
                                 for the six kernels, both mass rules; L1 against wall time
    pairing.png                  the smallest neighbour separation of a perturbed lattice against eta
    front.png, front.csv         Sod gamma 1.4: the work-precision front of every integrator x kernel x
                                 switch x mass rule, its winners (sphpy.sweep_figures)
    atlas.png, atlas.csv         the stability atlas: every scene x integrator x switch x kernel x cfl
    studies.json                 the numbers behind the last five (and the run descriptions), the
                                 lattice bias table
    stability_cfl.csv, stability_viscosity.csv, work_precision.csv
                                 the sweep tables (sphpy.sweeps) the maps and the chart are drawn
                                 from, one row per run (run afresh; front.csv and atlas.csv are
                                 resumed: a committed table is only drawn)

Every run is described in its figure's title or caption (scene, EOS, N, box,
end time, integrator and parameters).  The runs, their diagnostics and the
classification rules of the stability maps are in `sphpy.studies`; the maps
and the work-precision chart are sweeps (`sphpy.sweeps`), and `fig_front` and
`fig_atlas` draw the work-precision front and a stability atlas from any
sweep table.
`quick=True` makes small versions of every figure (same files) for tests.
The runs go to `jobs` worker processes.  Matplotlib is used through its
object API with the Agg canvas, so no global matplotlib state is touched.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import textwrap
import time

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from . import studies as S
from . import sweep_figures, sweeps

__all__ = ["FIGURES", "SUMMARY", "TABLES", "make_figures", "make_density_timing_figure", "fig_front",
           "fig_atlas", "main"]

FIGURES = (
    "fig1_sod_t0_density.png",
    "fig2_density_timing.png",
    "fig3_streams_ideal.png",
    "fig4_streams_resolution.png",
    "fig5_streams_isothermal.png",
    "fig6_sod.png",
    "fig7_viscosity_alpha.png",
    "fig8_viscosity_beta.png",
    "fig9_viscosity_low_alpha.png",
    "work_precision.png",
    "stability_cfl.png",
    "stability_viscosity.png",
    "kernels.png",
    "pairing.png",
    "sound_wave_order.png", "scenes.png", "switches.png",  # sphpy.figures_scenes
    sweep_figures.FRONT_FIGURE,
    sweep_figures.ATLAS_FIGURE,
)
SUMMARY = "studies.json"

#: The checkout's binary (for Figure 2's `build/SPH -T` timing): the package's
#: parent is the checkout for an editable install; an installed wheel has no
#: binary and Figure 2 leaves that curve out.
BINARY = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "build", "SPH")
EXACT = dict(color="C0", lw=4, alpha=0.55, solid_capstyle="butt", zorder=1)  # the report's thick blue line
SPH = dict(color="k", zorder=3)
DPI = 110
LABELS = {"rho": r"density $\rho$", "v": "velocity $v$", "u": "internal energy $u$",
          "P": "pressure $P$", "h": "smoothing length $h$"}
CLASS_COLOURS = ("#4daf4a", "#ff9f1c", "#d7191c", "#7f7f7f")  # stable, oscillating, failed, timeout


# --------------------------------------------------------------------------- helpers


def _figure(width, height):
    fig = Figure(figsize=(width, height))
    FigureCanvasAgg(fig)
    return fig


def _wrap(text, fig, fontsize):
    """Wrap text to the figure's width (about 0.55 em per character)."""
    width = int(fig.get_figwidth() * 72 / (0.55 * fontsize))
    # never break inside $...$ (mathtext): protect its spaces while wrapping
    parts = text.split("$")
    text = "$".join(p.replace(" ", "\0") if i % 2 else p for i, p in enumerate(parts))
    lines = (textwrap.fill(line, width) for line in text.split("\n"))
    return "\n".join(lines).replace("\0", " ")


def _finish(fig, path, title, caption=None, top=0.9, bottom=0.08, left=None, hspace=0.38):
    fig.suptitle(_wrap(title, fig, 10), fontsize=10)
    if caption:
        fig.text(0.01, 0.008, _wrap(caption, fig, 7), fontsize=7, va="bottom", ha="left")
    if left is None:  # about 0.75 inch for the tick and axis labels
        left = min(0.12, 0.75 / fig.get_figwidth())
    fig.subplots_adjust(top=top, bottom=bottom, left=left, right=0.98, hspace=hspace, wspace=0.3)
    _keep_labels_inside(fig, left, 0.98)
    fig.savefig(path, dpi=DPI)
    return path


def _keep_labels_inside(fig, left, right, pad=0.05):
    """Move the left and right edges of the subplots in until every axes'
    tick labels, axis labels, titles and legends lie inside the figure, at
    least `pad` inches from its sides (wide log-axis tick labels such as
    4x10^-2 need more than the 0.75 inch `_finish` gives).  Figures whose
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


def _fine_x(c, t):
    half = 0.5 * c["width"]
    return np.linspace(-half, half, 4001)


def _draw_exact(ax, c, field, t, label=True):
    """The exact `field` (rho, v, u, P) as the report's thick blue line."""
    if c["eos"] != "ideal" and field == "u":
        return None
    xs = _fine_x(c, t)
    y = S.exact_state(c, xs, t)[field]
    ax.plot(xs, y, label="exact" if label else None, **EXACT)
    return xs, y


def _wall_note(c, t):
    if c["scene"] != "colliding_streams":
        return ""
    s = S.exact.colliding_streams(np.zeros(1), t, 1.0, S.stream_speed(c),
                                  1.0 if c["eos"] == "ideal" else c["cs"] ** 2,
                                  gamma=c["gamma"] if c["eos"] == "ideal" else None)
    return (f"Exact: two shocks at $\\pm${s.shock_speed:.4g}t (plateau $\\rho$={s.rho_plateau:.4g}) and, "
            f"from each wall, the rarefaction of the gas leaving it (head at {s.wall_signal_speed:.4g}t "
            "from the wall), valid until the waves meet.")


def _state_panels(axes, fields, r, style=None, label=None, exact=True):
    c, st = r["case"], r["state"]
    t = r["t"]
    for ax, f in zip(axes, fields):
        if exact:
            if f == "h":
                xs = _fine_x(c, t)
                ex = S.exact_state(c, xs, t)
                ax.plot(xs, c["eta"] * st["m"][0] / ex["rho"], label=r"$\eta m/\rho_{exact}$", **EXACT)
            else:
                _draw_exact(ax, c, f, t)
        kw = dict(SPH)
        kw.update(style or dict(marker=".", ms=2.5, lw=0))
        ax.plot(st["x"], st[f], label=label, **kw)
        ax.set_xlabel("position $x$")
        ax.set_ylabel(LABELS[f])


def _fields(c):
    return ["rho", "v"] + (["u"] if c["eos"] == "ideal" else []) + ["P", "h"]


# --------------------------------------------------------------------------- runs


def _figure_cases(quick):
    """The runs of Figures 1, 3-9 (the report's parameters; cheap, so the
    same in quick mode, except fewer energy samples)."""
    streams = S.case("colliding_streams", 300)
    series = 20 if quick else 100
    cases = {
        "fig1": (S.case("shock_tube", 360, until=0.0), {}),
        "fig3": (streams, dict(series=series)),
        "fig5": (S.case("colliding_streams", 300, eos="isothermal"), dict(series=series)),
        "fig6": (S.case("shock_tube", 360), dict(series=series)),
    }
    for n in (50, 100, 200, 300):
        cases[f"fig4_{n}"] = (S.case("colliding_streams", n), {})
    for a in (1.0, 3.0, 5.0):
        cases[f"fig7_{a:g}"] = (S.case("colliding_streams", 300, alpha=a, beta=0.0), {})
    for b in (2.0, 10.0):
        cases[f"fig8_{b:g}"] = (S.case("colliding_streams", 300, alpha=1.0, beta=b), {})
    cases["fig9_0.2"] = (S.case("colliding_streams", 300, alpha=0.2, beta=2.0), {})
    cases["fig9_1"] = (S.case("colliding_streams", 300, alpha=1.0, beta=2.0), {})
    return cases


def _timing_ns(quick):
    """Figure 2's sizes for the C engine and the numpy twin: the report's
    (N = 100 ... 2000 in steps of 100), or three of them."""
    ns = [100, 1000, 2000] if quick else list(S.TIMING_NS)
    return ns, ns


def _timing_tasks(quick):
    """Figure 2's timings, as `_tasks` entries."""
    ns_c, ns_py = _timing_ns(quick)
    budget = 0.002 if quick else 0.02
    tasks = [("timing_c", S.density_timing, (ns_c, "c", budget),
              dict(starts=S.H_STARTS), 1e6 if not quick else 1e4),
             ("timing_python", S.density_timing, (ns_py, "python", budget), {},
              1e7 if not quick else 1e5)]
    if not quick:
        tasks.append(("timing_binary", S.binary_density_timing, (BINARY,), {}, 2e6))
    return tasks


def _tasks(quick):
    """Every run, as (key, func, args, kwargs, cost) for `studies.run_tasks`
    (every func lives in sphpy.studies, so that the worker processes can
    find it by name)."""
    tasks = []
    for key, (c, kw) in _figure_cases(quick).items():
        if key == "fig1":
            tasks.append((key, S.initial_state, (c,), {}, 1.0))
        else:
            tasks.append((key, S.run_case, (c,), dict(keep_state=True, **kw), S._cost(c)))
    tasks += _timing_tasks(quick)
    ks_cases, ks_grid = S.kernel_study_cases(quick)
    for i, c in enumerate(ks_cases):
        tasks.append((("ks", i), S.run_case, (c,), {}, S._cost(c)))
    pair_cases, pair_grid = S.pairing_cases(quick)
    for i, c in enumerate(pair_cases):
        tasks.append((("pair", i), S.run_pairing, (c,), {}, 1e3 * c["n"] * c["until"]))
    return tasks, dict(ks=ks_grid, pair=pair_grid)


def _second_tasks(quick, recommended):
    """The runs that need the kernel study's answers: the order fits at each
    kernel's recommended eta."""
    return [(("ko", i), S.run_case, (c,), {}, S._cost(c))
            for i, c in enumerate(S.kernel_order_cases(recommended, quick))]


#: The sweep tables of the stability maps and the work-precision chart (in out_dir).
TABLES = {"cfl": "stability_cfl.csv", "visc": "stability_viscosity.csv", "wp": "work_precision.csv"}
#: The tables of the front and the atlas: resumed, never removed (`sphpy.sweep_figures`).
RESUMED_TABLES = (sweep_figures.FRONT_TABLE, sweep_figures.ATLAS_TABLE)


def _sweep(path, cases, jobs):
    """The cases as one sweep (`sphpy.sweeps`) into the table at `path`, the
    most expensive first (for the balance of the pool); returns its rows."""
    cells = [S.sweep_cell(c) for c in sorted(cases, key=lambda c: -S._cost(c))]
    return sweeps.sweep(path, workers=jobs, cells=cells)


def _runs(res, tag):
    return [res[k] for k in sorted((k for k in res if isinstance(k, tuple) and k[0] == tag), key=lambda k: k[1])]


# --------------------------------------------------------------------------- Figures 1-9


def fig1(path, r):
    c, st = r["case"], r["state"]
    n_left = int(np.sum(st["x"] < 0))
    fig = _figure(8, 6)
    gs = fig.add_gridspec(3, 1, height_ratios=[3, 1.4, 0.8])
    ax = fig.add_subplot(gs[0])
    _draw_exact(ax, c, "rho", 0.0)
    ax.plot(st["x"], st["rho"], ".", ms=3, label="SPH density estimate", **SPH)
    ax.set_ylabel(LABELS["rho"])
    ax.legend(fontsize=8)
    ax2 = fig.add_subplot(gs[1], sharex=ax)
    ax2.plot(st["x"], st["h"], ".", ms=3, **SPH)
    ax2.set_ylabel("h")
    ax3 = fig.add_subplot(gs[2], sharex=ax)
    ax3.eventplot(st["x"], lineoffsets=0.5, linelengths=0.8, linewidths=0.6, colors="k")
    ax3.set_yticks([])
    ax3.set_ylabel("particles")
    ax3.set_xlabel("position $x$")
    title = (f"Figure 1: Sod shock tube at t = 0, N={c['n']} ({n_left} left, {c['n'] - n_left} right, "
             f"equal masses m={st['m'][0]:.4g}), L={c['width']:g}, variable h ($\\eta$={c['eta']:g}), "
             "C engine")
    caption = ("Density from the kernel sum with h = eta m / rho solved per particle (top), the smoothing "
               "lengths (middle) and the particle positions (bottom). The left half holds 8 times as many "
               "particles as the right; the pressure ratio is 10 (P_L = 1, P_R = 0.1). Thick blue: the "
               "initial discontinuity.")
    return _finish(fig, path, title, caption, top=0.9, bottom=0.14)


#: The report's Figure 2 values.  The text of the report (seed/) describes
#: the figure (a: fixed h, b: variable h, against N, O(N)) but gives no
#: numbers, and the plot itself is not part of it: there is nothing to read
#: off, so none are drawn (and none invented).
REPORT_FIG2 = None


def _slope(ns, ts):
    """Least-squares seconds per particle of t = a N (through the origin)."""
    ns, ts = np.asarray(ns, float), np.asarray(ts, float)
    return float(np.dot(ns, ts) / np.dot(ns, ns))


def fig2(path, timings):
    """Figure 2 from `density_timing` results (C engine, numpy twin, and
    build/SPH -T when there is a binary): a) fixed h, b) variable h, with
    the report's experiment and, for the C engine, the other starts of the
    h solve; c) the numpy twin.  Linear axes, as the O(N) of the report."""
    fig = _figure(13.0, 5.2)
    axes = [fig.add_subplot(1, 3, i + 1) for i in range(3)]
    us = 1e6
    by_engine = {t["engine"]: t for t in timings if t is not None and "error" not in t}
    c, binary, twin = by_engine.get("c"), by_engine.get("binary"), by_engine.get("python")
    rates = {}
    for t, name, marker, ls in ((c, "C engine (Simulation.density)", "o", "-"),
                                (binary, "build/SPH -T", "^", ":")):
        if t is None:
            continue
        ns = np.asarray(t["n"], float)
        axes[0].plot(ns, us * np.asarray(t["fixed"]), marker=marker, ms=3.5, ls=ls, color="C0",
                     label=name)
        axes[1].plot(ns, us * np.asarray(t["variable"]), marker=marker, ms=3.5, ls=ls, color="C3",
                     label=f"{name}, from h = $\\eta$ L/N (the report's)")
        rates[t["engine"]] = (_slope(ns, t["fixed"]), _slope(ns, t["variable"]))
    if c is not None:
        ns = np.asarray(c["n"], float)
        for key, colour, what in (("variable_start", "C1", "from $\\eta\\times$ local spacing (a run's start)"),
                                  ("variable_converged", "C2", "from the converged h")):
            if key in c:
                axes[1].plot(ns, us * np.asarray(c[key]), marker="s", ms=3, ls="--", color=colour,
                             mfc="none", label=f"C engine, {what}")
    if twin is not None:
        ns = np.asarray(twin["n"], float)
        axes[2].plot(ns, us * np.asarray(twin["fixed"]), marker="s", ms=3.5, color="C0",
                     label="fixed h")
        axes[2].plot(ns, us * np.asarray(twin["variable"]), marker="s", ms=3.5, color="C3",
                     mfc="none", label="variable h, from h = $\\eta$ L/N")
    for ax, title in zip(axes, ("a) fixed h = 1.3 L/N", "b) variable h = $\\eta$ m/$\\rho$, $\\eta$ = 1.3",
                                "c) numpy twin (Simulation(engine='python'))")):
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("number of particles N")
        ax.set_ylabel("$\\mu$s per density estimation")
        ax.set_xlim(left=0)
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7, loc="upper left")
        ax.grid(True, alpha=0.3)
    quick = bool(c and c.get("quick"))
    rate = "; ".join(f"{'C engine' if e == 'c' else 'build/SPH -T'}: {us * 1e3 * f:.3g} $\\mu$s (fixed), "
                     f"{us * 1e3 * v:.3g} $\\mu$s (variable) per 1000 particles"
                     for e, (f, v) in rates.items())
    title = "Figure 2: density-estimation time against N (Sod initial state, L = 1), the report's experiment"
    caption = ("What is timed: one density estimation of every particle on the t = 0 Sod shock tube. "
               "Fixed h (a): the kernel sum rho_a = sum_b m_b W(x_ab, h) with h = 1.3 L/N. Variable h (b): "
               "the whole Newton-Raphson solve of h = eta m/rho(h), each repetition starting again from "
               "h = eta L/N for every particle, as the report's test did (it reset h to 1.3 L/N and "
               "re-initialised the particles before each repetition; the particles do not move, so "
               "resetting h is the same), then rho at the solved h. The dashed curves start the same "
               "solve from a run's own first guess (eta times each particle's spacing) and from the "
               "already converged h (the timing this figure used to show). Sizes: the report's, N = 100 "
               "... 2000 in steps of 100"
               + (" (three of them here, quick mode)" if quick else "")
               + ". Each point: the median of 5 timings, each averaging enough repetitions to last ~"
               + ("2" if quick else "20") + " ms (build/SPH -T uses the same rule in C); one core. "
               + (rate + ". " if rate else "")
               + "The report's own values are not drawn: its text (seed/) gives none and its plot is not "
               "available, so there is nothing to read off.")
    return _finish(fig, path, title, caption, top=0.88, bottom=0.3)


def _main_figure(path, r, title, caption):
    """State panels plus energy and momentum against time (Figures 3, 5, 6)."""
    c = r["case"]
    fields = _fields(c)
    ncols = 4 if len(fields) == 5 else 3
    fig = _figure(4.0 * ncols, 7.2)
    axes = [fig.add_subplot(2, ncols, i + 1) for i in range(len(fields) + 2)]
    _state_panels(axes, fields, r, label="SPH")
    axes[0].legend(fontsize=7)
    ser = r["series"]
    ax = axes[len(fields)]
    for col, name, colour in ((1, "kinetic", "C1"), (2, "internal", "C2"), (3, "total", "k")):
        ax.plot(ser[:, 0], ser[:, col], color=colour, label=name)
    e0 = ser[0, 3]
    drift = np.max(np.abs(ser[:, 3] - e0)) / abs(e0)
    ax.set_title(f"max |E - E(0)|/E(0) = {drift:.2e}", fontsize=8)
    ax.set_xlabel("time t")
    ax.set_ylabel("energy")
    ax.legend(fontsize=7)
    ax = axes[len(fields) + 1]
    ax.plot(ser[:, 0], ser[:, 4], color="k", label="SPH")
    # The walls push: dp/dt = P(left wall) - P(right wall), from the exact solution
    half = 0.5 * c["width"]
    wall_dp = np.array([np.subtract(*S.exact_state(c, np.array([-half, half]), t)["P"]) for t in ser[:, 0]])
    expected = np.concatenate([[0.0], np.cumsum(0.5 * (wall_dp[1:] + wall_dp[:-1]) * np.diff(ser[:, 0]))])
    ax.plot(ser[:, 0], expected, color="C0", lw=3, alpha=0.5, zorder=1,
            label=r"$\int (P_{wall,left} - P_{wall,right})\,dt$ (exact)")
    ax.legend(fontsize=7)
    ax.set_xlabel("time t")
    ax.set_ylabel("total momentum")
    ax.set_title(f"max |p - expected| = {np.max(np.abs(ser[:, 4] - expected)):.2e}", fontsize=8)
    ax.ticklabel_format(axis="y", style="sci", scilimits=(0, 0))
    caption = (caption + " " + _wall_note(c, r["t"])).strip()
    caption += (f" Energies sampled at {len(ser) - 1} equal intervals (the run stops exactly there);"
                f" {r['steps']} steps, {r['order_changes']} order changes.")
    return _finish(fig, path, title + "\n" + S.description(c), caption, top=0.88, bottom=0.13)


def _compare_figure(path, results, labels, styles, title, caption, fields=("rho", "v", "u")):
    """Several runs of one scene against the exact solution (Figures 4, 7-9)."""
    fig = _figure(4.2 * len(fields), 5.2)
    axes = [fig.add_subplot(1, len(fields), i + 1) for i in range(len(fields))]
    for i, (r, label, style) in enumerate(zip(results, labels, styles)):
        mask = S.window_mask(r["case"], r["state"]["x"])
        ex = S.exact_state(r["case"], r["state"]["x"], r["t"])
        l1 = S.exact.l1(r["state"]["rho"], ex["rho"], mask)
        _state_panels(axes, fields, r, style=style, label=f"{label} (L1 $\\rho$ {l1:.3g})", exact=(i == 0))
    handles, labels_ = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels_, loc="lower center", ncol=min(5, len(labels_)), fontsize=7,
               bbox_to_anchor=(0.5, 0.1))
    c = results[0]["case"]
    caption = (caption + " L1 = mean |rho - rho_exact| over the particles with |x| < "
               f"{S.WINDOW * c['width']:g}. " + _wall_note(c, results[0]["t"]))
    return _finish(fig, path, title, caption, top=0.84, bottom=0.3)


def _common(c, vary, drop=()):
    """`description` without the varied parameters (for a figure of several
    runs) and without the parts in `drop`."""
    d = S.description(c)
    parts = [p for p in d.split(", ")
             if not any(p.startswith(v + "=") for v in vary) and p not in drop]
    return ", ".join(parts)


def _short(c, vary):
    """A panel title: integrator, scene and the fixed parameters that matter."""
    return _common(c, vary, drop=(c["integrator"], "variable h", "adaptive dt", "C engine",
                                  f"$\\eta$={c['eta']:g}", f"$\\alpha_u$={c['alpha_u']:g}"))


def fig3(path, r):
    return _main_figure(path, r, "Figure 3: colliding streams, ideal gas, against the exact solution",
                        "Streams of v0 = c_s = sqrt(gamma) meet at x = 0; u0 = 1/(gamma-1), rho0 = P0 = 1.")


def fig5(path, r):
    return _main_figure(path, r, "Figure 5: colliding streams, isothermal, against the exact solution",
                        "Streams of v0 = c_s = 1; u is not evolved (du/dt = 0), so total energy is "
                        "not conserved: kinetic energy of the gas stopped in the plateau is lost.")


def fig6(path, r):
    return _main_figure(path, r, "Figure 6: Sod shock tube against the exact Riemann solution",
                        "Left (rho, v, P) = (1, 0, 1), right (0.125, 0, 0.1), equal-mass particles. Total "
                        "momentum is not conserved: the reflecting walls push with the pressures next to "
                        "them, dp/dt = P_L - P_R = 0.9 until a wave reaches a wall.")


def fig4(path, results):
    ns = [r["case"]["n"] for r in results]
    styles = [dict(ls=":", lw=1.2), dict(ls="--", lw=1.2), dict(ls="-.", lw=1.2), dict(ls="-", lw=1.2)]
    labels = [f"N={n} ({n / results[0]['case']['width']:.3g}/unit length)" for n in ns]
    c = results[0]["case"]
    title = ("Figure 4: colliding streams for N = " + ", ".join(map(str, ns)) + "\n"
             + _common(c, ["N"]))
    return _compare_figure(path, results, labels, styles, title,
                           "Convergence towards the exact solution with N.")


def fig7(path, results):
    styles = [dict(ls="-", lw=1.2), dict(ls="--", lw=1.2), dict(ls=":", lw=1.5)]
    labels = [f"$\\alpha$={r['case']['alpha']:g}, $\\beta$={r['case']['beta']:g}" for r in results]
    title = ("Figure 7: viscosity $\\alpha$ = 1, 3, 5 with $\\beta$ = 0\n"
             + _common(results[0]["case"], ["$\\alpha$", "$\\beta$"]))
    return _compare_figure(path, results, labels, styles, title,
                           "Larger alpha smooths the profile and deepens the overestimate of u "
                           "(density dip) at the centre.")


def fig8(path, results):
    styles = [dict(ls="-", lw=1.2), dict(ls="--", lw=1.2)]
    labels = [f"$\\alpha$={r['case']['alpha']:g}, $\\beta$={r['case']['beta']:g}" for r in results]
    title = ("Figure 8: viscosity $\\beta$ = 2, 10 with $\\alpha$ = 1\n"
             + _common(results[0]["case"], ["$\\alpha$", "$\\beta$"]))
    return _compare_figure(path, results, labels, styles, title,
                           "beta multiplies the term of v_sig quadratic in the approach speed.")


def fig9(path, results):
    styles = [dict(ls="-", lw=1.0, marker=".", ms=3), dict(ls="-", lw=0.8, color="0.6")]
    labels = [f"$\\alpha$={r['case']['alpha']:g}, $\\beta$={r['case']['beta']:g}" for r in results]
    title = ("Figure 9: low viscosity, $\\alpha$ = 0.2, $\\beta$ = 2 (grey: $\\alpha$ = 1 for reference)\n"
             + _common(results[0]["case"], ["$\\alpha$", "$\\beta$"]))
    r0 = results[0]
    st = S.excess_tv(r0["state"]["rho"][S.window_mask(r0["case"], r0["state"]["x"])],
                     S.exact_state(r0["case"], r0["state"]["x"], r0["t"])["rho"][
                         S.window_mask(r0["case"], r0["state"]["x"])])
    return _compare_figure(path, results, labels, styles, title,
                           f"Small alpha leaves post-shock density oscillations (excess total "
                           f"variation of rho {st:.2f} for alpha = 0.2, see the stability map).")


# --------------------------------------------------------------------------- work-precision


def _wp_key(integ, engine="c", cfl=0.25, mass="lattice", kernel="cubic_spline", eta=1.3):
    return (integ, engine, cfl, mass, kernel, eta)


#: The fixed series of the work-precision chart: label, colour, marker, line style.
WP_STYLES = {
    _wp_key("rk2"): ("rk2, C engine", "C0", "o", "-"),
    _wp_key("rk2", "python"): ("rk2, numpy twin", "C0", "s", "--"),
    _wp_key("euler"): ("euler, C engine", "C3", "o", "-"),
    _wp_key("euler", "python"): ("euler, numpy twin", "C3", "s", "--"),
    _wp_key("leapfrog"): ("leapfrog, C engine", "C5", "P", "-"),
    _wp_key("euler", cfl=0.05): ("euler cfl=0.05, C engine", "C2", "D", "-"),
    _wp_key("rk2", mass="spacing"): ("rk2, C engine, masses m = $\\rho_0$ dx (spacing)", "C1", "v", ":"),
}


def _wp_style(key):
    """Label, colour, marker, line style of a series (the best kernel's is not fixed)."""
    if key in WP_STYLES:
        return WP_STYLES[key]
    integ, engine, cfl, mass, kernel, eta = key
    return (f"{integ}, C engine, {kernel} $\\eta$={eta:g} (the kernel study's best)", "C4", "^", "-")


def work_precision_series(rows):
    """{series key: dict(n, l1, wall, steps, order, ...)} from the rows of
    the work-precision sweep.  The orders are least-squares fits over the N
    that every series has (so that the C and numpy series are fitted over
    the same range)."""
    out = {}
    for r in rows:
        k = S.series_key(r)
        d = out.setdefault(k, dict(n=[], l1=[], wall=[], steps=[], status=[]))
        d["n"].append(r["n"])
        d["l1"].append(r["l1_rho"] if r["status"] in S.COMPLETED else math.nan)
        d["wall"].append(r["wall_time"])
        d["steps"].append(r["steps"])
        d["status"].append(r["status"])
    common = sorted(set.intersection(*(set(d["n"]) for d in out.values()))) if out else []
    for d in out.values():
        order = np.argsort(d["n"])
        for key in ("n", "l1", "wall", "steps", "status"):
            d[key] = [d[key][i] for i in order]
        sel = [i for i, n in enumerate(d["n"]) if n in common]
        d["fit_n"] = [d["n"][i] for i in sel]
        d["order"], d["const"] = S.fit_order(d["fit_n"], [d["l1"][i] for i in sel])
    # agreement of the two engines: largest relative difference of the L1 errors
    for integ in ("euler", "rk2"):
        c, py = out.get(_wp_key(integ)), out.get(_wp_key(integ, "python"))
        if c and py:
            pairs = [(a, b) for n, a in zip(c["n"], c["l1"]) for m, b in zip(py["n"], py["l1"]) if n == m]
            py["engine_rel_diff"] = max(abs(a - b) / abs(a) for a, b in pairs)
    return out


def fig_work_precision(path, series, bias_table):
    fig = _figure(13, 5.6)
    ax1 = fig.add_subplot(1, 2, 1)
    ax2 = fig.add_subplot(1, 2, 2)
    keys = list(WP_STYLES) + [k for k in series if k not in WP_STYLES]
    for key in keys:
        d = series.get(key)
        if d is None:
            continue
        label, colour, marker, ls = _wp_style(key)
        mfc = "none" if key[1] == "python" else colour
        ax1.loglog(d["wall"], d["l1"], marker=marker, ls=ls, color=colour, mfc=mfc, label=label)
        if key == _wp_key("rk2") or key == _wp_key("euler", "python"):
            for n, w, e in zip(d["n"], d["wall"], d["l1"]):
                ax1.annotate(str(n), (w, e), textcoords="offset points", xytext=(3, 3), fontsize=6)
        ns = np.asarray(d["n"], float)
        ax2.loglog(ns, d["l1"], marker=marker, ls="none", color=colour, mfc=mfc,
                   label=f"{label}: order {d['order']:.2f}")
        if key[1] == "c" and math.isfinite(d["order"]):
            fn = np.asarray(d["fit_n"], float)
            ax2.loglog(fn, d["const"] * fn ** -d["order"], ls=ls, color=colour, lw=0.8)
    ax1.set_xlabel("wall time of one run [s]")
    ax1.set_ylabel(r"L1 density error, $-0.4 < x < 0.4$")
    ax1.set_title("(a) error against cost (labels: N)", fontsize=9)
    ax2.set_xlabel("number of particles N")
    ax2.set_ylabel(r"L1 density error, $-0.4 < x < 0.4$")
    fit_n = next(iter(series.values()))["fit_n"] if series else [0]
    ax2.set_title(f"(b) error against N; order p: least-squares fit err = C N$^{{-p}}$ over "
                  f"N = {fit_n[0]}...{fit_n[-1]}", fontsize=9)
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    all_n = sorted({n for d in series.values() for n in d["n"]})
    title = ("Work-precision: Sod shock tube, ideal gas $\\gamma$=5/3, L=1, t=0.2, $\\alpha$=1, $\\beta$=2, "
             f"$\\alpha_u$=1, cubic spline $\\eta$=1.3 and lattice masses unless stated, variable h, adaptive dt "
             f"(cfl 0.25 unless stated), N = {all_n[0]}...{all_n[-1]}")
    agree = {i: series.get(_wp_key(i, "python"), {}).get("engine_rel_diff", math.nan) for i in ("rk2", "euler")}
    bias = bias_table["one_plus_b"]["cubic_spline"]["1.3"]
    caption = ("L1 = mean |rho - rho_exact| over the particles with -0.4 < x < 0.4 at t = 0.2 (exact Riemann "
               "solution). Wall time: construction and run of one simulation, with the energy checked after every "
               "step, in a sweep worker process (sphpy.sweeps: 2 workers on 2 cores, shared with other jobs), "
               "one run per point: the smallest are noisy. The numpy "
               f"twin's errors agree with the C engine's to {agree['rk2']:.1e} (relative, rk2) and "
               f"{agree['euler']:.1e} (euler, whose growing instability amplifies round-off). Masses: the "
               "lattice rule m = rho0 dx/(1+b) (the default) starts every uniform state at its density; the "
               f"original m = rho0 dx (orange) starts it 1+b = {bias:.6f} times too dense at eta = 1.3 (the "
               "kernel sum's bias on the lattice, independent of N), which floors its error at large N. "
               "Purple: rk2 with the kernel and eta that the kernel study (kernels.png, gamma = 1.4) found "
               "most accurate at N = 1800.")
    return _finish(fig, path, title, caption, top=0.88, bottom=0.2)


# --------------------------------------------------------------------------- the kernel study


KERNEL_COLOURS = {"cubic_spline": "k", "quartic": "C1", "quintic": "C2", "wendland_c2": "C0",
                  "wendland_c4": "C4", "wendland_c6": "C3"}
KERNEL_MARKERS = {"cubic_spline": "o", "quartic": "s", "quintic": "D", "wendland_c2": "^",
                  "wendland_c4": "v", "wendland_c6": "P"}


def _kernel_curve(rows, kernel, n, mass, field):
    sel = sorted((r["eta"], r[field]) for r in rows
                 if r["kernel"] == kernel and r["n"] == n and r["mass"] == mass and r["status"] == "completed")
    return [e for e, _ in sel], [v for _, v in sel]


def fig_kernels(path, study, pairing):
    """L1 against eta per kernel at the two N (both mass rules), the contact
    blip against eta, and L1 against wall time at each kernel's recommended eta."""
    grid, rows = study["grid"], study["runs"]
    n_lo, n_hi = min(grid["ns"]), max(grid["ns"])
    fig = _figure(13, 10.4)
    axes = [fig.add_subplot(2, 2, i + 1) for i in range(4)]
    panels = ((axes[0], n_lo, "l1", f"(a) L1 against $\\eta$, N = {n_lo}"),
              (axes[1], n_hi, "l1", f"(b) L1 against $\\eta$, N = {n_hi}"),
              (axes[2], n_lo, "blip", f"(c) contact blip max |P - p*| (|x - x$_c$| < {S.BLIP_HALF_WIDTH:g}), "
                                      f"N = {n_lo}"))
    for ax, n, field, title in panels:
        for k in grid["kernels"]:
            colour, marker = KERNEL_COLOURS.get(k, "0.5"), KERNEL_MARKERS.get(k, "o")
            for mass, ls, mfc in (("lattice", "-", colour), ("spacing", "--", "none")):
                etas, vals = _kernel_curve(rows, k, n, mass, field)
                ax.plot(etas, vals, ls=ls, marker=marker, ms=4, color=colour, mfc=mfc, lw=1,
                        label=k if mass == "lattice" else None)
            eta = study["recommended"].get(k)
            r = S._lookup(rows, kernel=k, eta=eta, n=n, mass="lattice") if eta is not None else None
            if r is not None:
                ax.plot([eta], [r[field]], marker="*", ms=15, color=colour, mec="k", mew=0.6, zorder=5)
            # the etas at which the kernel's lattice pairs, and the Sod runs that are not stable
            for e, paired in pairing["paired"].get(k, {}).items():
                r = S._lookup(rows, kernel=k, eta=float(e), n=n, mass="lattice")
                if paired and r is not None:
                    ax.plot([float(e)], [r[field]], marker="x", ms=9, mew=1.5, color="r", zorder=6)
            for r in rows:
                if r["kernel"] == k and r["n"] == n and r["cls"] != S.STABLE and r["status"] == "completed":
                    ax.plot([r["eta"]], [r[field]], marker="o", ms=11, mfc="none", mew=1.2, color="r",
                            zorder=6)
        ax.set_yscale("log")
        ax.set_xlabel("$\\eta$ (h = $\\eta$ m/$\\rho$)")
        ax.set_ylabel(r"L1 density error, $|x| < 0.4$" if field == "l1" else "max |P - p*| near the contact")
        ax.set_title(title, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    style = [Line2D([], [], color="0.3", ls="-", marker="o", label="lattice masses m = $\\rho_0$dx/(1+b)"),
             Line2D([], [], color="0.3", ls="--", marker="o", mfc="none", label="spacing masses m = $\\rho_0$dx"),
             Line2D([], [], color="0.3", ls="none", marker="*", ms=12, label="recommended $\\eta$"),
             Line2D([], [], color="r", ls="none", marker="x", ms=8, mew=1.5,
                    label="the lattice pairs (pairing.png)"),
             Line2D([], [], color="r", ls="none", marker="o", ms=9, mfc="none", mew=1.2,
                    label="Sod run not stable (order changes)")]
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles + style, labels + [h.get_label() for h in style], fontsize=7, ncol=6,
               loc="upper center", bbox_to_anchor=(0.5, 0.915))
    ax = axes[3]
    for k in grid["kernels"]:
        o = study["kernels"][k].get("order")
        if not o:
            continue
        colour, marker = KERNEL_COLOURS.get(k, "0.5"), KERNEL_MARKERS.get(k, "o")
        ax.loglog(o["wall"], o["l1"], marker=marker, color=colour, ms=5,
                  label=f"{k} $\\eta$={o['eta']:g}: order {o['order']:.2f} in N")
    o = study["kernels"]["cubic_spline"].get("order_eta_1.2")
    if o and o["n"]:
        ax.loglog(o["wall"], o["l1"], marker="o", mfc="none", ls=":", color="0.5", ms=5,
                  label=f"cubic_spline $\\eta$=1.2: order {o['order']:.2f} in N")
    o = study["kernels"]["cubic_spline"].get("order")
    if o:
        for n, w, e in zip(o["n"], o["wall"], o["l1"]):
            ax.annotate(f"N={n}", (w, e), textcoords="offset points", xytext=(4, 4), fontsize=6)
    ax.set_xlabel("wall time of one run [s]")
    ax.set_ylabel(r"L1 density error, $|x| < 0.4$")
    ax.set_title(f"(d) error against cost at each kernel's recommended $\\eta$, lattice masses, "
                 f"N = {grid['order_ns'][0]}...{grid['order_ns'][-1]}", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    best = study.get("best") or {}
    title = ("Kernel study: Sod shock tube, ideal gas $\\gamma$=1.4, L=1, t=0.2, rk2, cfl=0.25, $\\alpha$=1, "
             "$\\beta$=2, $\\alpha_u$=1, variable h, adaptive dt, C engine; six kernels, $\\eta$ = "
             f"{grid['etas'][0]:g}...{grid['etas'][-1]:g}, N = {n_lo} and {n_hi}")
    rec = ", ".join(f"{k} {e:g}" for k, e in study["recommended"].items() if e is not None)
    caption = ("L1 = mean |rho - rho_exact| over the particles with |x| < 0.4 at t = 0.2 (exact Riemann "
               "solution). Solid: lattice masses (the default: each uniform state starts at its density); "
               "dashed: the original m = rho0 dx (the state starts 1+b too dense, lattice_bias_table in "
               "studies.json). "
               f"Recommended eta ({rec}): {S.RECOMMENDATION_RULE}. Red crosses: etas at which the perturbed "
               f"uniform lattice pairs (min separation < {S.PAIRING_THRESHOLD:g} dx, pairing.png). "
               + (f"Best: {best['kernel']} at eta = {best['eta']:g}. " if best else "")
               + "Red circles: Sod runs that complete but are not stable by the stability maps' rules "
               "(here: particles change order, X). Wall times: one run in a worker process (2 workers on 2 "
               f"shared cores), the median of repeats for {grid['order_repeat_for']:g} s in (d).")
    return _finish(fig, path, title, caption, top=0.84, bottom=0.13)


def fig_pairing(path, pairing, runs):
    """Smallest neighbour separation against eta per kernel, and the gaps of a paired lattice."""
    grid = pairing["grid"]
    fig = _figure(13, 5.4)
    ax1 = fig.add_subplot(1, 2, 1)
    ax2 = fig.add_subplot(1, 2, 2)
    for k in grid["kernels"]:
        rows = sorted((r["eta"], r["min_sep"]) for r in pairing["runs"] if r["kernel"] == k)
        ax1.plot([e for e, _ in rows], [v for _, v in rows], marker=KERNEL_MARKERS.get(k, "o"), ms=4,
                 color=KERNEL_COLOURS.get(k, "0.5"), lw=1, label=k)
    ax1.axhline(S.PAIRING_THRESHOLD, color="r", lw=0.8, ls="--",
                label=f"pairs below {S.PAIRING_THRESHOLD:g} dx")
    ax1.set_ylim(-0.03, 1.05)
    ax1.set_xlabel("$\\eta$ (h = $\\eta$ m/$\\rho$)")
    ax1.set_ylabel("min over t of min(diff x) / dx")
    ax1.set_title("(a) smallest neighbour separation up to t = " f"{grid['until']:g}", fontsize=9)
    ax1.grid(True, alpha=0.3)
    ax1.legend(fontsize=7, loc="lower left")
    # (b) the gaps at the end: the run with the smallest separation and the
    # cubic spline at the same eta
    worst = min(runs, key=lambda r: r["min_sep"])
    eta = worst["case"]["eta"]
    shown = [worst] + [r for r in runs if r["case"]["eta"] == eta and r["case"]["kernel"] == "cubic_spline"
                       and r is not worst]
    for r in shown:
        st, k = r["state"], r["case"]["kernel"]
        xm = 0.5 * (st["x"][1:] + st["x"][:-1])
        ax2.plot(xm, st["gaps"], marker=".", ms=3, lw=0.6, color=KERNEL_COLOURS.get(k, "0.5"),
                 label=f"{k}, $\\eta$={eta:g}: min {r['min_sep']:.3f}")
    ax2.axhline(S.PAIRING_THRESHOLD, color="r", lw=0.8, ls="--")
    ax2.set_xlabel("position $x$ (midpoint of the pair)")
    ax2.set_ylabel("diff x / dx at the end")
    ax2.set_title(f"(b) neighbour separations at t = {worst['t']:g}", fontsize=9)
    ax2.grid(True, alpha=0.3)
    ax2.set_ylim(-0.05, max(1.2, 1.25 * max(float(np.max(r["state"]["gaps"])) for r in shown)))
    ax2.legend(fontsize=7, loc="upper right", ncol=2)
    onset = ", ".join(f"{k} from eta = {e:g}" for k, e in pairing["first_pairing_eta"].items() if e is not None)
    title = ("Pairing: a uniform lattice with 1% random displacements, N = " f"{grid['n']}, L = 1, ideal gas "
             "$\\gamma$=1.4, rk2, cfl=0.25, $\\alpha$=1, $\\beta$=2, $\\alpha_u$=1, lattice masses, "
             f"variable h, to t = {grid['until']:g}, C engine")
    d = pairing["description"]
    caption = (f"{d[0].upper() + d[1:]}, sampled after every step. A lattice pairs when min separation < "
               f"{S.PAIRING_THRESHOLD:g} dx: the displaced lattice starts at 0.98 dx and a stable one stays "
               "there (curves on top of each other), a paired one collapses to a few percent of dx or less "
               "(two particles on top of each other). "
               + (f"Pairs: {onset}." if onset else "No kernel pairs on this grid."))
    return _finish(fig, path, title, caption, top=0.86, bottom=0.2)


# --------------------------------------------------------------------------- stability maps


def _map_panel(ax, grid_rows, xs, ys, xlabel, ylabel, title):
    """One categorical map: grid_rows[(iy, ix)] -> sweep row."""
    z = np.full((len(ys), len(xs)), np.nan)
    for (iy, ix), r in grid_rows.items():
        z[iy, ix] = sweeps.STATUSES.index(r["status"])
    cmap = ListedColormap(CLASS_COLOURS)
    ax.pcolormesh(np.arange(len(xs) + 1) - 0.5, np.arange(len(ys) + 1) - 0.5, z, cmap=cmap,
                  vmin=-0.5, vmax=len(CLASS_COLOURS) - 0.5, edgecolors="w", linewidth=0.5)
    for (iy, ix), r in grid_rows.items():
        text = _cell_text(r)
        if text:
            ax.text(ix, iy, text, ha="center", va="center", fontsize=6 if len(xs) > 8 else 8)
    ax.set_xticks(range(len(xs)))
    ax.set_xticklabels([f"{x:g}" for x in xs], fontsize=7, rotation=60 if len(xs) > 8 else 0)
    ax.set_yticks(range(len(ys)))
    ax.set_yticklabels([f"{y:g}" for y in ys], fontsize=7)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=8)


def _cell_text(r):
    """What a map cell says: the failing quantity, the oscillation checks
    that fired, or "t/o" for a timeout."""
    if r["status"] == sweeps.TIMEOUT_STATUS:
        return "t/o"
    return r["failure"] if r["status"] == S.FAILED else r["flags"]


def _rules_caption(limit="Step limit: 20x the nominal steps."):
    return ("Classified by code (sphpy/studies.py), never by eye: failed (red) = the engine raised a "
            "NumericalError, the cell names the failing quantity (u: negative internal energy, dt: "
            "timestep collapse or step limit, h: h solve, rho, x, ...); oscillating (orange) = completed but "
            "X: particles changed order (order_changes > 0), E: max over steps of |E - E(0)|/E(0) > "
            f"{S.ENERGY_TOL:g}, M: excess total variation of rho over |x| < {S.WINDOW:g} L, "
            f"(TV(rho) - TV(rho_exact))/TV(rho_exact) > {S.TV_TOL:g}; stable (green) otherwise. "
            + limit)


def _legend(fig):
    fig.legend(handles=[Patch(color=c, label=l) for c, l in zip(CLASS_COLOURS, sweeps.STATUSES)],
               loc="upper left", fontsize=8, ncol=1, bbox_to_anchor=(0.003, 0.997))


def fig_stability_cfl(path, rows, grid):
    fig = _figure(5 * len(S.INTEGRATORS), 8.5)
    scenes = ("shock_tube", "colliding_streams")
    for si, scene in enumerate(scenes):
        ns = grid["n"][scene]
        for ii, integ in enumerate(S.INTEGRATORS):
            cells = {}
            for r in rows:
                if r["scene"] == scene and r["integrator"] == integ:
                    cells[(ns.index(r["n"]), grid["cfl"].index(r["cfl"]))] = r
            ax = fig.add_subplot(2, len(S.INTEGRATORS), len(S.INTEGRATORS) * si + ii + 1)
            c0 = next(iter(cells.values()))
            _map_panel(ax, cells, grid["cfl"], ns, "timestep factor cfl", "N",
                       f"{integ}: " + _short(c0, ["N", "cfl"]))
    _legend(fig)
    title = ("Stability map: timestep factor cfl against N, " + ", ".join(S.INTEGRATORS) + "; all runs alpha_u = 1, eta = 1.3, "
             "variable h, adaptive dt, C engine")
    return _finish(fig, path, title, _rules_caption(), top=0.9, bottom=0.12)


def fig_stability_viscosity(path, rows, grid):
    fig = _figure(5 * len(S.INTEGRATORS), 9)
    scenes = ("shock_tube", "colliding_streams")
    for si, scene in enumerate(scenes):
        for ii, integ in enumerate(S.INTEGRATORS):
            cells = {}
            for r in rows:
                if r["scene"] == scene and r["integrator"] == integ:
                    cells[(grid["alpha"].index(r["alpha"]), grid["beta"].index(r["beta"]))] = r
            ax = fig.add_subplot(2, len(S.INTEGRATORS), len(S.INTEGRATORS) * si + ii + 1)
            c0 = next(iter(cells.values()))
            _map_panel(ax, cells, grid["beta"], grid["alpha"], r"viscosity $\beta$", r"viscosity $\alpha$",
                       f"{integ}: " + _short(c0, ["$\\alpha$", "$\\beta$"]))
    _legend(fig)
    title = (r"Stability map: viscosity $\alpha$ against $\beta$ (down to 0), " + ", ".join(S.INTEGRATORS) + "; all runs "
             r"$\alpha_u$ = 1, $\eta$ = 1.3, variable h, adaptive dt, C engine. $\beta$ acts only through "
             r"$\alpha$ (the viscous term is $\propto \alpha v_{sig}$)")
    return _finish(fig, path, title, _rules_caption(), top=0.9, bottom=0.11)


# --------------------------------------------------------------------------- summary


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items() if k not in ("state", "series")}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, float)):
        return None if not math.isfinite(value) else float(value)
    if isinstance(value, np.integer):
        return int(value)
    return value


# --------------------------------------------------------------------------- from any sweep table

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
    varying one but n) over N, the Pareto front (`studies.pareto_front`) and
    the winner at each accuracy of `levels`.  `encode` ({parameter: channel
    of `FRONT_CHANNELS`}) styles each curve by its parameters (for many
    configurations: one legend entry per value); without it each curve has
    its own colour and legend entry.  Returns (path, {level: winning row or None})."""
    names = S.varying_names(rows, exclude=("n",)) if names is None else list(names)
    configs = {}
    for r in rows:
        if r["status"] in S.COMPLETED:
            configs.setdefault(S.configuration(r, names), []).append(r)
    styles = _front_styles(rows, encode) if encode else {}
    fig = _figure(13, 8.5)
    ax = fig.add_subplot(1, 1, 1)
    for i, (label, mine) in enumerate(sorted(configs.items())):
        mine.sort(key=lambda r: r["n"])
        ax.loglog([r["wall_time"] for r in mine], [r["l1_rho"] for r in mine],
                  label=None if encode else label, **_front_line(mine[0], styles, encode, i))
    front = S.pareto_front(rows)
    ax.step([r["wall_time"] for r in front], [r["l1_rho"] for r in front], where="post", color="k", lw=2.5,
            alpha=0.4, zorder=1, label=None if encode else "Pareto front")
    winners = S.front_winners(rows, levels)
    for level, r in winners.items():
        ax.axhline(level, color="0.5", lw=0.6, ls=":")
        text = "none" if r is None else f"{S.configuration(r, names)}, N={r['n']}: {r['wall_time']:.3g} s"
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
    return _finish(fig, path, title, caption, top=0.9, bottom=0.1), winners


#: How bad each class is, for an atlas cell of several rows (the worst shown).
_SEVERITY = (S.STABLE, S.OSCILLATING, sweeps.TIMEOUT_STATUS, S.FAILED)


def fig_atlas(path, rows, title, row_names=("scene",), column_names=None, panel_names=()):
    """A stability atlas of sweep rows: one row of cells per value of
    `row_names` (scenes), one column per method (the values of
    `column_names`, default every other varying parameter but those of
    `panel_names`), one panel per value of `panel_names` (none: one panel),
    each cell coloured by its worst class over the rows it holds (several N,
    say) and saying what failed: the failing quantities, the oscillation
    checks, t/o.  Rows, columns and panels in the order the rows first give
    them.  Returns (path, {(row label, method label): text}), the method
    label naming the panel's and the column's parameters."""
    row_names, panel_names = list(row_names), list(panel_names)
    column_names = (S.varying_names(rows, exclude=row_names + panel_names + ["n"]) if column_names is None
                    else list(column_names))
    cells = {}
    for r in rows:
        key = (S.configuration(r, panel_names), S.configuration(r, row_names), S.configuration(r, column_names))
        cells.setdefault(key, []).append(r)
    panels = list(dict.fromkeys(k[0] for k in cells))
    ys = list(dict.fromkeys(k[1] for k in cells))
    xs = list(dict.fromkeys(k[2] for k in cells))
    ticks = [" ".join(str(r.get(k)) for k in column_names)
             for r in (next(r for r in rows if S.configuration(r, column_names) == x) for x in xs)]
    # in inches: the title and the legend above, each panel's cells, the gap
    # under each (its rotated tick labels, axis label and the next title), the caption
    head, axes_height, gap, foot = 1.5, 0.27 * len(ys) + 0.3, 1.7, 2.1
    width = max(6.0, 0.32 * len(xs) + 2.5)
    height = head + len(panels) * axes_height + (len(panels) - 1) * gap + foot
    fig = _figure(width, height)
    texts = {}
    for ip, panel in enumerate(panels):
        ax = fig.add_subplot(len(panels), 1, ip + 1)
        z = np.full((len(ys), len(xs)), np.nan)
        for (p, y, x), mine in cells.items():
            if p != panel:
                continue
            worst = max(mine, key=lambda r: _SEVERITY.index(r["status"]))
            z[ys.index(y), xs.index(x)] = sweeps.STATUSES.index(worst["status"])
            text = " ".join(sorted({_cell_text(r) for r in mine if _cell_text(r)}))
            texts[(y, ", ".join(filter(None, (p, x))))] = text
            ax.text(xs.index(x), ys.index(y), text, ha="center", va="center", fontsize=6)
        ax.pcolormesh(np.arange(len(xs) + 1) - 0.5, np.arange(len(ys) + 1) - 0.5, z,
                      cmap=ListedColormap(CLASS_COLOURS), vmin=-0.5, vmax=len(CLASS_COLOURS) - 0.5,
                      edgecolors="w", linewidth=0.5)
        ax.set_xticks(range(len(xs)))
        ax.set_xticklabels(ticks, fontsize=6, rotation=90 if len(xs) > 8 else 0)
        ax.set_yticks(range(len(ys)))
        ax.set_yticklabels([y.split("=", 1)[1] if len(row_names) == 1 else y for y in ys], fontsize=7)
        ax.invert_yaxis()
        ax.set_title(panel or None, fontsize=9)
        ax.set_xlabel(" ".join(column_names), fontsize=7)
    fig.legend(handles=[Patch(color=c, label=l) for c, l in zip(CLASS_COLOURS, sweeps.STATUSES)],
               loc="upper center", fontsize=8, ncol=len(CLASS_COLOURS), bbox_to_anchor=(0.5, 1 - 1.0 / height))
    caption = _rules_caption("order: particles changed order more than N times in one update; t/o: stopped "
                             "at the time limit.")
    return _finish(fig, path, title, caption, top=1 - head / height, bottom=foot / height,
                   hspace=gap / axes_height), texts


# --------------------------------------------------------------------------- driver


def _timings(res, quick):
    timings = [res["timing_c"], res["timing_python"], res.get("timing_binary")]
    if timings[0] is not None:
        timings[0]["quick"] = quick
    return timings


def make_density_timing_figure(out_dir, quick=False, jobs=1):
    """Only Figure 2: time the density estimation (one timing at a time by
    default, so that they do not share the cores), write
    fig2_density_timing.png and replace the `density_timing` entry of
    out_dir/studies.json (the other entries are kept; a new file holds only
    this one).  Returns {file name: path}."""
    os.makedirs(out_dir, exist_ok=True)
    tasks = _timing_tasks(quick)
    raw = S.run_tasks([(f, a, kw, cost) for _, f, a, kw, cost in tasks], jobs=jobs)
    res = {key: r for (key, *_), r in zip(tasks, raw)}
    timings = _timings(res, quick)
    path = os.path.join(out_dir, FIGURES[1])
    written = {FIGURES[1]: fig2(path, timings)}
    summary_path = os.path.join(out_dir, SUMMARY)
    summary = {}
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            summary = json.load(f)
    summary["density_timing"] = [t for t in timings if t is not None]
    with open(summary_path, "w") as f:
        json.dump(_jsonable(summary), f, indent=1)
    written[SUMMARY] = summary_path
    return written


def make_figures(out_dir, quick=False, jobs=2):
    """Compute and write every file of `FIGURES` (and `SUMMARY`) into out_dir.
    Returns {file name: path}."""
    start = time.perf_counter()
    os.makedirs(out_dir, exist_ok=True)
    # the stability maps and the work-precision chart: sweeps, their tables fresh in out_dir
    tables = {key: os.path.join(out_dir, name) for key, name in TABLES.items()}
    for path in tables.values():
        if os.path.exists(path):
            os.remove(path)
    cfl_cases, cfl_grid = S.stability_cfl_cases(quick)
    visc_cases, visc_grid = S.stability_viscosity_cases(quick)
    wp_cases = S.work_precision_cases(quick)[0]
    cfl = _sweep(tables["cfl"], cfl_cases, jobs)
    visc = _sweep(tables["visc"], visc_cases, jobs)
    wp = _sweep(tables["wp"], wp_cases, jobs)
    sweep_time = time.perf_counter() - start
    tasks, grids = _tasks(quick)
    raw = S.run_tasks([(f, a, kw, cost) for _, f, a, kw, cost in tasks], jobs=jobs)
    res = {key: r for (key, *_), r in zip(tasks, raw)}
    # the second pass: what needs the kernel study's recommended etas
    pairing = S.pairing_summary(_runs(res, "pair"), grids["pair"])
    recommended, best = S.recommend_eta([S._sod_row(r) for r in _runs(res, "ks")], pairing, grids["ks"],
                                        with_best=True)
    more = _second_tasks(quick, recommended)
    raw2 = S.run_tasks([(f, a, kw, cost) for _, f, a, kw, cost in more], jobs=jobs)
    res.update({key: r for (key, *_), r in zip(more, raw2)})
    raw = raw + raw2
    if best is not None:  # the best kernel's curve, into the same table
        wp += _sweep(tables["wp"], S.work_precision_cases(quick, best=best)[0], jobs)
    compute_time = time.perf_counter() - start

    crashes = [r for r in raw if isinstance(r, dict) and r.get("status") == "crash"]
    if crashes:  # a bug in the engine or the bindings: never draw over it
        raise RuntimeError(f"{len(crashes)} runs crashed, first: {crashes[0]['case']} {crashes[0]['error']}")

    p = lambda name: os.path.join(out_dir, name)  # noqa: E731
    written = {}
    written[FIGURES[0]] = fig1(p(FIGURES[0]), res["fig1"])
    timings = _timings(res, quick)
    written[FIGURES[1]] = fig2(p(FIGURES[1]), timings)
    written[FIGURES[2]] = fig3(p(FIGURES[2]), res["fig3"])
    written[FIGURES[3]] = fig4(p(FIGURES[3]), [res[f"fig4_{n}"] for n in (50, 100, 200, 300)])
    written[FIGURES[4]] = fig5(p(FIGURES[4]), res["fig5"])
    written[FIGURES[5]] = fig6(p(FIGURES[5]), res["fig6"])
    written[FIGURES[6]] = fig7(p(FIGURES[6]), [res[f"fig7_{a}"] for a in ("1", "3", "5")])
    written[FIGURES[7]] = fig8(p(FIGURES[7]), [res[f"fig8_{b}"] for b in ("2", "10")])
    written[FIGURES[8]] = fig9(p(FIGURES[8]), [res["fig9_0.2"], res["fig9_1"]])

    bias_table = S.lattice_bias_table()
    series = work_precision_series(wp)
    written[FIGURES[9]] = fig_work_precision(p(FIGURES[9]), series, bias_table)
    written[FIGURES[10]] = fig_stability_cfl(p(FIGURES[10]), cfl, cfl_grid)
    written[FIGURES[11]] = fig_stability_viscosity(p(FIGURES[11]), visc, visc_grid)
    study = S.kernel_study_summary(_runs(res, "ks"), _runs(res, "ko"), pairing, quick)
    written["kernels.png"] = fig_kernels(p("kernels.png"), study, pairing)
    written["pairing.png"] = fig_pairing(p("pairing.png"), pairing, _runs(res, "pair"))
    from . import figures_scenes  # it draws with this module's helpers
    written.update(figures_scenes.make_figures(out_dir, quick=quick))
    front_start = time.perf_counter()
    front = make_front(out_dir, quick, jobs)
    atlas = make_atlas(out_dir, quick, jobs)
    written.update(front.pop("written"))
    written.update(atlas.pop("written"))
    front_atlas_time = time.perf_counter() - front_start

    summary = dict(
        quick=quick, jobs=jobs, compute_seconds=compute_time, sweep_seconds=sweep_time,
        front_atlas_seconds=front_atlas_time, total_seconds=time.perf_counter() - start,
        rules=dict(energy_tol=S.ENERGY_TOL, tv_tol=S.TV_TOL, window=S.WINDOW),
        density_timing=[t for t in timings if t is not None],
        work_precision={S.series_name(k): v for k, v in series.items()},
        lattice_bias_table=bias_table,
        kernel_study=study,
        pairing=pairing,
        stability_cfl=dict(grid=cfl_grid, table=TABLES["cfl"]),
        stability_viscosity=dict(grid=visc_grid, table=TABLES["visc"]),
        work_precision_table=TABLES["wp"],
        front=front, atlas=atlas,
        figure_runs={k: dict(description=S.description(r["case"]), steps=r.get("steps"),
                             status=r.get("status"), l1=r.get("l1"), energy_error=r.get("energy_error"))
                     for k, r in res.items() if isinstance(k, str) and k.startswith("fig")},
    )
    with open(p(SUMMARY), "w") as f:
        json.dump(_jsonable(summary), f, indent=1)
    written[SUMMARY] = p(SUMMARY)
    written.update({name: p(name) for name in TABLES.values()})
    return written


def _winner(r):
    return None if r is None else {k: r.get(k) for k in ("integrator", "kernel", "eta", "viscosity", "mass",
                                                          "n", "wall_time", "l1_rho")}


def make_front(out_dir, quick=False, jobs=2):
    """The front (resuming front.csv): {"written": {name: path}, "winners":
    [{level, winning configuration}], "table"}."""
    path, winners, _ = sweep_figures.make_front(out_dir, quick, workers=jobs)
    return dict(written={sweep_figures.FRONT_FIGURE: path,
                         sweep_figures.FRONT_TABLE: os.path.join(out_dir, sweep_figures.FRONT_TABLE)},
                winners=[dict(level=level, winner=_winner(r)) for level, r in winners.items()],
                table=sweep_figures.FRONT_TABLE)


def make_atlas(out_dir, quick=False, jobs=2):
    """The atlas (resuming atlas.csv): {"written": {name: path}, "runs",
    "timeouts", "cell_seconds" (the sum of the runs' wall times),
    "failures" (`sweep_figures.failure_list`), "table"}."""
    path, _, rows = sweep_figures.make_atlas(out_dir, quick, workers=jobs)
    return dict(written={sweep_figures.ATLAS_FIGURE: path,
                         sweep_figures.ATLAS_TABLE: os.path.join(out_dir, sweep_figures.ATLAS_TABLE)},
                runs=len(rows), timeouts=sum(r["status"] == sweeps.TIMEOUT_STATUS for r in rows),
                cell_seconds=sum(r["wall_time"] for r in rows),
                failures=sweep_figures.failure_list(rows), table=sweep_figures.ATLAS_TABLE)


def main(argv=None, prog="sphpy figures"):
    parser = argparse.ArgumentParser(prog=prog, description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="small versions of every figure (for tests)")
    parser.add_argument("--out", default="figures", metavar="DIR", help="output directory (figures/)")
    parser.add_argument("--jobs", type=int, default=2, metavar="J", help="worker processes (2)")
    parser.add_argument("--only", choices=["fig2", "front", "atlas"],
                        help="only the front or the atlas (resuming their tables), or only Figure 2 "
                             "(fig2_density_timing.png and the density_timing "
                             "entry of studies.json), its timings one at a time")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error("--jobs must be >= 1")
    t0 = time.perf_counter()
    if args.only == "fig2":
        written = make_density_timing_figure(args.out, quick=args.quick)
    elif args.only in ("front", "atlas"):
        os.makedirs(args.out, exist_ok=True)
        made = (make_front if args.only == "front" else make_atlas)(args.out, args.quick, args.jobs)
        written = made["written"]
    else:
        written = make_figures(args.out, quick=args.quick, jobs=args.jobs)
    for path in written.values():
        print(path)
    print(f"{len(written)} files in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
