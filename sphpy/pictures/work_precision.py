"""The work-precision chart (work_precision.png): Sod's L1 density error against wall time and
against N (fitted order), both mass rules and the kernel study's best kernel, with the lattice
bias table.
"""

from __future__ import annotations

import math

import numpy as np

from ..studies.runs import fit_order
from ..studies.work_precision import COMPLETED, series_key
from .style import blank_figure, finish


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
        k = series_key(r)
        d = out.setdefault(k, dict(n=[], l1=[], wall=[], steps=[], status=[]))
        d["n"].append(r["n"])
        d["l1"].append(r["l1_rho"] if r["status"] in COMPLETED else math.nan)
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
        d["order"], d["const"] = fit_order(d["fit_n"], [d["l1"][i] for i in sel])
    # agreement of the two engines: largest relative difference of the L1 errors
    for integ in ("euler", "rk2"):
        c, py = out.get(_wp_key(integ)), out.get(_wp_key(integ, "python"))
        if c and py:
            pairs = [(a, b) for n, a in zip(c["n"], c["l1"]) for m, b in zip(py["n"], py["l1"]) if n == m]
            py["engine_rel_diff"] = max(abs(a - b) / abs(a) for a, b in pairs)
    return out


def fig_work_precision(path, series, bias_table):
    fig = blank_figure(13, 5.6)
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
               "step, in a sweep worker process (sphpy.studies.sweeps: 2 workers on 2 cores, shared with other jobs), "
               "one run per point: the smallest are noisy. The numpy "
               f"twin's errors agree with the C engine's to {agree['rk2']:.1e} (relative, rk2) and "
               f"{agree['euler']:.1e} (euler, whose growing instability amplifies round-off). Masses: the "
               "lattice rule m = rho0 dx/(1+b) (the default) starts every uniform state at its density; the "
               f"original m = rho0 dx (orange) starts it 1+b = {bias:.6f} times too dense at eta = 1.3 (the "
               "kernel sum's bias on the lattice, independent of N), which floors its error at large N. "
               "Purple: rk2 with the kernel and eta that the kernel study (kernels.png, gamma = 1.4) found "
               "most accurate at N = 1800.")
    return finish(fig, path, title, caption, top=0.88, bottom=0.2)
