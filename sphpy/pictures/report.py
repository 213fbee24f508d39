"""The figures of the seed report (Figures 1-9) and the runs behind them.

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

Every run is described in its figure's title or caption (scene, EOS, N, box, end time, integrator
and parameters).
"""

from __future__ import annotations

import os

import numpy as np

from ..studies.classification import WINDOW, exact_state, excess_tv, stream_speed, window_mask
from ..studies.density_timing import H_STARTS, TIMING_NS, binary_density_timing, density_timing
from .. import exact
from ..studies.runs import case, description
from .style import EXACT, LABELS, SPH, blank_figure, common_description, finish

#: The checkout's binary (for Figure 2's `build/SPH -T` timing): the package's
#: parent is the checkout for an editable install; an installed wheel has no
#: binary and Figure 2 leaves that curve out.
BINARY = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "build", "SPH")


def _fine_x(c, t):
    half = 0.5 * c["width"]
    return np.linspace(-half, half, 4001)


def _draw_exact(ax, c, field, t, label=True):
    """The exact `field` (rho, v, u, P) as the report's thick blue line."""
    if c["eos"] != "ideal" and field == "u":
        return None
    xs = _fine_x(c, t)
    y = exact_state(c, xs, t)[field]
    ax.plot(xs, y, label="exact" if label else None, **EXACT)
    return xs, y


def _wall_note(c, t):
    if c["scene"] != "colliding_streams":
        return ""
    s = exact.colliding_streams(np.zeros(1), t, 1.0, stream_speed(c),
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
                ex = exact_state(c, xs, t)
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


def figure_cases(quick):
    """The runs of Figures 1, 3-9 (the report's parameters; cheap, so the
    same in quick mode, except fewer energy samples)."""
    streams = case("colliding_streams", 300)
    series = 20 if quick else 100
    cases = {
        "fig1": (case("shock_tube", 360, until=0.0), {}),
        "fig3": (streams, dict(series=series)),
        "fig5": (case("colliding_streams", 300, eos="isothermal"), dict(series=series)),
        "fig6": (case("shock_tube", 360), dict(series=series)),
    }
    for n in (50, 100, 200, 300):
        cases[f"fig4_{n}"] = (case("colliding_streams", n), {})
    for a in (1.0, 3.0, 5.0):
        cases[f"fig7_{a:g}"] = (case("colliding_streams", 300, alpha=a, beta=0.0), {})
    for b in (2.0, 10.0):
        cases[f"fig8_{b:g}"] = (case("colliding_streams", 300, alpha=1.0, beta=b), {})
    cases["fig9_0.2"] = (case("colliding_streams", 300, alpha=0.2, beta=2.0), {})
    cases["fig9_1"] = (case("colliding_streams", 300, alpha=1.0, beta=2.0), {})
    return cases


def _timing_ns(quick):
    """Figure 2's sizes for the C engine and the numpy twin: the report's
    (N = 100 ... 2000 in steps of 100), or three of them."""
    ns = [100, 1000, 2000] if quick else list(TIMING_NS)
    return ns, ns


def timing_tasks(quick):
    """Figure 2's timings, as `_tasks` entries."""
    ns_c, ns_py = _timing_ns(quick)
    budget = 0.002 if quick else 0.02
    tasks = [("timing_c", density_timing, (ns_c, "c", budget),
              dict(starts=H_STARTS), 1e6 if not quick else 1e4),
             ("timing_python", density_timing, (ns_py, "python", budget), {},
              1e7 if not quick else 1e5)]
    if not quick:
        tasks.append(("timing_binary", binary_density_timing, (BINARY,), {}, 2e6))
    return tasks


def fig1(path, r):
    c, st = r["case"], r["state"]
    n_left = int(np.sum(st["x"] < 0))
    fig = blank_figure(8, 6)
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
    return finish(fig, path, title, caption, top=0.9, bottom=0.14)


def _slope(ns, ts):
    """Least-squares seconds per particle of t = a N (through the origin)."""
    ns, ts = np.asarray(ns, float), np.asarray(ts, float)
    return float(np.dot(ns, ts) / np.dot(ns, ns))


def fig2(path, timings):
    """Figure 2 from `density_timing` results (C engine, numpy twin, and
    build/SPH -T when there is a binary): a) fixed h, b) variable h, with
    the report's experiment and, for the C engine, the other starts of the
    h solve; c) the numpy twin.  Linear axes, as the O(N) of the report."""
    fig = blank_figure(13.0, 5.2)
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
    return finish(fig, path, title, caption, top=0.88, bottom=0.3)


def _main_figure(path, r, title, caption):
    """State panels plus energy and momentum against time (Figures 3, 5, 6)."""
    c = r["case"]
    fields = _fields(c)
    ncols = 4 if len(fields) == 5 else 3
    fig = blank_figure(4.0 * ncols, 7.2)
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
    wall_dp = np.array([np.subtract(*exact_state(c, np.array([-half, half]), t)["P"]) for t in ser[:, 0]])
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
    return finish(fig, path, title + "\n" + description(c), caption, top=0.88, bottom=0.13)


def _compare_figure(path, results, labels, styles, title, caption, fields=("rho", "v", "u")):
    """Several runs of one scene against the exact solution (Figures 4, 7-9)."""
    fig = blank_figure(4.2 * len(fields), 5.2)
    axes = [fig.add_subplot(1, len(fields), i + 1) for i in range(len(fields))]
    for i, (r, label, style) in enumerate(zip(results, labels, styles)):
        mask = window_mask(r["case"], r["state"]["x"])
        ex = exact_state(r["case"], r["state"]["x"], r["t"])
        l1 = exact.l1(r["state"]["rho"], ex["rho"], mask)
        _state_panels(axes, fields, r, style=style, label=f"{label} (L1 $\\rho$ {l1:.3g})", exact=(i == 0))
    handles, labels_ = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels_, loc="lower center", ncol=min(5, len(labels_)), fontsize=7,
               bbox_to_anchor=(0.5, 0.1))
    c = results[0]["case"]
    caption = (caption + " L1 = mean |rho - rho_exact| over the particles with |x| < "
               f"{WINDOW * c['width']:g}. " + _wall_note(c, results[0]["t"]))
    return finish(fig, path, title, caption, top=0.84, bottom=0.3)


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
             + common_description(c, ["N"]))
    return _compare_figure(path, results, labels, styles, title,
                           "Convergence towards the exact solution with N.")


def fig7(path, results):
    styles = [dict(ls="-", lw=1.2), dict(ls="--", lw=1.2), dict(ls=":", lw=1.5)]
    labels = [f"$\\alpha$={r['case']['alpha']:g}, $\\beta$={r['case']['beta']:g}" for r in results]
    title = ("Figure 7: viscosity $\\alpha$ = 1, 3, 5 with $\\beta$ = 0\n"
             + common_description(results[0]["case"], ["$\\alpha$", "$\\beta$"]))
    return _compare_figure(path, results, labels, styles, title,
                           "Larger alpha smooths the profile and deepens the overestimate of u "
                           "(density dip) at the centre.")


def fig8(path, results):
    styles = [dict(ls="-", lw=1.2), dict(ls="--", lw=1.2)]
    labels = [f"$\\alpha$={r['case']['alpha']:g}, $\\beta$={r['case']['beta']:g}" for r in results]
    title = ("Figure 8: viscosity $\\beta$ = 2, 10 with $\\alpha$ = 1\n"
             + common_description(results[0]["case"], ["$\\alpha$", "$\\beta$"]))
    return _compare_figure(path, results, labels, styles, title,
                           "beta multiplies the term of v_sig quadratic in the approach speed.")


def fig9(path, results):
    styles = [dict(ls="-", lw=1.0, marker=".", ms=3), dict(ls="-", lw=0.8, color="0.6")]
    labels = [f"$\\alpha$={r['case']['alpha']:g}, $\\beta$={r['case']['beta']:g}" for r in results]
    title = ("Figure 9: low viscosity, $\\alpha$ = 0.2, $\\beta$ = 2 (grey: $\\alpha$ = 1 for reference)\n"
             + common_description(results[0]["case"], ["$\\alpha$", "$\\beta$"]))
    r0 = results[0]
    st = excess_tv(r0["state"]["rho"][window_mask(r0["case"], r0["state"]["x"])],
                     exact_state(r0["case"], r0["state"]["x"], r0["t"])["rho"][
                         window_mask(r0["case"], r0["state"]["x"])])
    return _compare_figure(path, results, labels, styles, title,
                           f"Small alpha leaves post-shock density oscillations (excess total "
                           f"variation of rho {st:.2f} for alpha = 0.2, see the stability map).")
