"""The stability maps (stability_cfl.png, stability_viscosity.png: stable / oscillating / failed
over cfl and N, and over alpha and beta) and the stability atlas drawn from any sweep table
(`fig_atlas`); the classification rules are `sphpy.studies.classification`'s.
"""

from __future__ import annotations

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.patches import Patch

from ..engine.simulation import INTEGRATORS
from ..studies.classification import ENERGY_TOL, FAILED, OSCILLATING, STABLE, TV_TOL, WINDOW
from ..studies.sweeps import STATUSES, TIMEOUT_STATUS
from ..studies.work_precision import configuration, varying_names

from .style import CLASS_COLOURS, blank_figure, finish, panel_title


def _map_panel(ax, grid_rows, xs, ys, xlabel, ylabel, title):
    """One categorical map: grid_rows[(iy, ix)] -> sweep row."""
    z = np.full((len(ys), len(xs)), np.nan)
    for (iy, ix), r in grid_rows.items():
        z[iy, ix] = STATUSES.index(r["status"])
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
    if r["status"] == TIMEOUT_STATUS:
        return "t/o"
    return r["failure"] if r["status"] == FAILED else r["flags"]


def _rules_caption(limit="Step limit: 20x the nominal steps."):
    return ("Classified by code (sphpy/studies/classification.py), never by eye: failed (red) = the engine raised a "
            "NumericalError, the cell names the failing quantity (u: negative internal energy, dt: "
            "timestep collapse or step limit, h: h solve, rho, x, ...); oscillating (orange) = completed but "
            "X: particles changed order (order_changes > 0), E: max over steps of |E - E(0)|/E(0) > "
            f"{ENERGY_TOL:g}, M: excess total variation of rho over |x| < {WINDOW:g} L, "
            f"(TV(rho) - TV(rho_exact))/TV(rho_exact) > {TV_TOL:g}; stable (green) otherwise. "
            + limit)


def _legend(fig):
    fig.legend(handles=[Patch(color=c, label=l) for c, l in zip(CLASS_COLOURS, STATUSES)],
               loc="upper left", fontsize=8, ncol=1, bbox_to_anchor=(0.003, 0.997))


def fig_stability_cfl(path, rows, grid):
    fig = blank_figure(5 * len(INTEGRATORS), 8.5)
    scenes = ("shock_tube", "colliding_streams")
    for si, scene in enumerate(scenes):
        ns = grid["n"][scene]
        for ii, integ in enumerate(INTEGRATORS):
            cells = {}
            for r in rows:
                if r["scene"] == scene and r["integrator"] == integ:
                    cells[(ns.index(r["n"]), grid["cfl"].index(r["cfl"]))] = r
            ax = fig.add_subplot(2, len(INTEGRATORS), len(INTEGRATORS) * si + ii + 1)
            c0 = next(iter(cells.values()))
            _map_panel(ax, cells, grid["cfl"], ns, "timestep factor cfl", "N",
                       f"{integ}: " + panel_title(c0, ["N", "cfl"]))
    _legend(fig)
    title = ("Stability map: timestep factor cfl against N, " + ", ".join(INTEGRATORS) + "; all runs alpha_u = 1, eta = 1.3, "
             "variable h, adaptive dt, C engine")
    return finish(fig, path, title, _rules_caption(), top=0.9, bottom=0.12)


def fig_stability_viscosity(path, rows, grid):
    fig = blank_figure(5 * len(INTEGRATORS), 9)
    scenes = ("shock_tube", "colliding_streams")
    for si, scene in enumerate(scenes):
        for ii, integ in enumerate(INTEGRATORS):
            cells = {}
            for r in rows:
                if r["scene"] == scene and r["integrator"] == integ:
                    cells[(grid["alpha"].index(r["alpha"]), grid["beta"].index(r["beta"]))] = r
            ax = fig.add_subplot(2, len(INTEGRATORS), len(INTEGRATORS) * si + ii + 1)
            c0 = next(iter(cells.values()))
            _map_panel(ax, cells, grid["beta"], grid["alpha"], r"viscosity $\beta$", r"viscosity $\alpha$",
                       f"{integ}: " + panel_title(c0, ["$\\alpha$", "$\\beta$"]))
    _legend(fig)
    title = (r"Stability map: viscosity $\alpha$ against $\beta$ (down to 0), " + ", ".join(INTEGRATORS) + "; all runs "
             r"$\alpha_u$ = 1, $\eta$ = 1.3, variable h, adaptive dt, C engine. $\beta$ acts only through "
             r"$\alpha$ (the viscous term is $\propto \alpha v_{sig}$)")
    return finish(fig, path, title, _rules_caption(), top=0.9, bottom=0.11)


#: How bad each class is, for an atlas cell of several rows (the worst shown).
_SEVERITY = (STABLE, OSCILLATING, TIMEOUT_STATUS, FAILED)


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
    column_names = (varying_names(rows, exclude=row_names + panel_names + ["n"]) if column_names is None
                    else list(column_names))
    cells = {}
    for r in rows:
        key = (configuration(r, panel_names), configuration(r, row_names), configuration(r, column_names))
        cells.setdefault(key, []).append(r)
    panels = list(dict.fromkeys(k[0] for k in cells))
    ys = list(dict.fromkeys(k[1] for k in cells))
    xs = list(dict.fromkeys(k[2] for k in cells))
    ticks = [" ".join(str(r.get(k)) for k in column_names)
             for r in (next(r for r in rows if configuration(r, column_names) == x) for x in xs)]
    # in inches: the title and the legend above, each panel's cells, the gap
    # under each (its rotated tick labels, axis label and the next title), the caption
    head, axes_height, gap, foot = 1.5, 0.27 * len(ys) + 0.3, 1.7, 2.1
    width = max(6.0, 0.32 * len(xs) + 2.5)
    height = head + len(panels) * axes_height + (len(panels) - 1) * gap + foot
    fig = blank_figure(width, height)
    texts = {}
    for ip, panel in enumerate(panels):
        ax = fig.add_subplot(len(panels), 1, ip + 1)
        z = np.full((len(ys), len(xs)), np.nan)
        for (p, y, x), mine in cells.items():
            if p != panel:
                continue
            worst = max(mine, key=lambda r: _SEVERITY.index(r["status"]))
            z[ys.index(y), xs.index(x)] = STATUSES.index(worst["status"])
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
    fig.legend(handles=[Patch(color=c, label=l) for c, l in zip(CLASS_COLOURS, STATUSES)],
               loc="upper center", fontsize=8, ncol=len(CLASS_COLOURS), bbox_to_anchor=(0.5, 1 - 1.0 / height))
    caption = _rules_caption("order: particles changed order more than N times in one update; t/o: stopped "
                             "at the time limit.")
    return finish(fig, path, title, caption, top=1 - head / height, bottom=foot / height,
                   hspace=gap / axes_height), texts
