"""The kernel study's figures: kernels.png (Sod gamma = 1.4, L1 and the contact blip against eta for
the six kernels, both mass rules; L1 against wall time) and pairing.png (the smallest neighbour
separation of a perturbed lattice against eta).
"""

from __future__ import annotations

import numpy as np
from matplotlib.lines import Line2D

from ..studies.classification import BLIP_HALF_WIDTH, STABLE
from ..studies.kernels import PAIRING_THRESHOLD, RECOMMENDATION_RULE, lookup_row
from .style import blank_figure, finish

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
    fig = blank_figure(13, 10.4)
    axes = [fig.add_subplot(2, 2, i + 1) for i in range(4)]
    panels = ((axes[0], n_lo, "l1", f"(a) L1 against $\\eta$, N = {n_lo}"),
              (axes[1], n_hi, "l1", f"(b) L1 against $\\eta$, N = {n_hi}"),
              (axes[2], n_lo, "blip", f"(c) contact blip max |P - p*| (|x - x$_c$| < {BLIP_HALF_WIDTH:g}), "
                                      f"N = {n_lo}"))
    for ax, n, field, title in panels:
        for k in grid["kernels"]:
            colour, marker = KERNEL_COLOURS.get(k, "0.5"), KERNEL_MARKERS.get(k, "o")
            for mass, ls, mfc in (("lattice", "-", colour), ("spacing", "--", "none")):
                etas, vals = _kernel_curve(rows, k, n, mass, field)
                ax.plot(etas, vals, ls=ls, marker=marker, ms=4, color=colour, mfc=mfc, lw=1,
                        label=k if mass == "lattice" else None)
            eta = study["recommended"].get(k)
            r = lookup_row(rows, kernel=k, eta=eta, n=n, mass="lattice") if eta is not None else None
            if r is not None:
                ax.plot([eta], [r[field]], marker="*", ms=15, color=colour, mec="k", mew=0.6, zorder=5)
            # the etas at which the kernel's lattice pairs, and the Sod runs that are not stable
            for e, paired in pairing["paired"].get(k, {}).items():
                r = lookup_row(rows, kernel=k, eta=float(e), n=n, mass="lattice")
                if paired and r is not None:
                    ax.plot([float(e)], [r[field]], marker="x", ms=9, mew=1.5, color="r", zorder=6)
            for r in rows:
                if r["kernel"] == k and r["n"] == n and r["cls"] != STABLE and r["status"] == "completed":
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
               f"Recommended eta ({rec}): {RECOMMENDATION_RULE}. Red crosses: etas at which the perturbed "
               f"uniform lattice pairs (min separation < {PAIRING_THRESHOLD:g} dx, pairing.png). "
               + (f"Best: {best['kernel']} at eta = {best['eta']:g}. " if best else "")
               + "Red circles: Sod runs that complete but are not stable by the stability maps' rules "
               "(here: particles change order, X). Wall times: one run in a worker process (2 workers on 2 "
               f"shared cores), the median of repeats for {grid['order_repeat_for']:g} s in (d).")
    return finish(fig, path, title, caption, top=0.84, bottom=0.13)


def fig_pairing(path, pairing, runs):
    """Smallest neighbour separation against eta per kernel, and the gaps of a paired lattice."""
    grid = pairing["grid"]
    fig = blank_figure(13, 5.4)
    ax1 = fig.add_subplot(1, 2, 1)
    ax2 = fig.add_subplot(1, 2, 2)
    for k in grid["kernels"]:
        rows = sorted((r["eta"], r["min_sep"]) for r in pairing["runs"] if r["kernel"] == k)
        ax1.plot([e for e, _ in rows], [v for _, v in rows], marker=KERNEL_MARKERS.get(k, "o"), ms=4,
                 color=KERNEL_COLOURS.get(k, "0.5"), lw=1, label=k)
    ax1.axhline(PAIRING_THRESHOLD, color="r", lw=0.8, ls="--",
                label=f"pairs below {PAIRING_THRESHOLD:g} dx")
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
    ax2.axhline(PAIRING_THRESHOLD, color="r", lw=0.8, ls="--")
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
               f"{PAIRING_THRESHOLD:g} dx: the displaced lattice starts at 0.98 dx and a stable one stays "
               "there (curves on top of each other), a paired one collapses to a few percent of dx or less "
               "(two particles on top of each other). "
               + (f"Pairs: {onset}." if onset else "No kernel pairs on this grid."))
    return finish(fig, path, title, caption, top=0.86, bottom=0.2)
