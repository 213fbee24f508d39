"""The kernel study (docs/physics.md 3, 18): every kernel x eta x N x mass rule on Sod, the
recommended eta of each kernel, the pairing of a perturbed lattice, and the lattice bias table.
"""

from __future__ import annotations

import math
import time
import warnings

import numpy as np

from ..engine import twin
from ..engine.simulation import Simulation
from ..errors import NumericalError
from .classification import BLIP_HALF_WIDTH, STABLE, WINDOW, classify
from .runs import case, error_info, fit_order

#: The kernels, in the registry's order (docs/physics.md section 3.2).
KERNEL_NAMES = tuple(twin.KERNELS)
#: The kernel study's Sod: Sod's own gamma (the report's runs use 5/3).
KERNEL_GAMMA = 1.4
#: A pairing run "pairs" when its smallest neighbour separation falls below this
#: many initial spacings dx at any sampled step.  The 1 % displacements start
#: the lattice at min(diff x)/dx = 0.98; a stable lattice stays there (its
#: sound waves are damped by the viscosity), a paired one drops to a few
#: percent of dx (two particles sitting on each other).  0.5 is halfway:
#: far from both, so that the verdict does not depend on the exact value
#: (studies.json keeps every minimum).
PAIRING_THRESHOLD = 0.5
#: The seed of the pairing runs' displacements: the same pattern for every kernel and eta.
PAIRING_SEED = 2012
#: The rule that picks a kernel's recommended eta (`recommend_eta`).
RECOMMENDATION_RULE = (
    "the eta of the grid with the lowest L1 at the larger N (1800) with the lattice masses, "
    "among the etas at which the kernel's perturbed lattice does not pair and every Sod run of "
    "the kernel at that eta (both N, both mass rules) is stable by the stability maps' rules "
    "(completed, no order change, energy error and excess total variation below their limits)")


def kernel_grid(quick):
    """The kernel study's grid: kernels x eta x N x mass rule, and the N of the order fit."""
    if quick:
        return dict(kernels=list(KERNEL_NAMES), etas=[1.0, 1.2, 2.2], ns=[90, 180],
                    masses=["lattice", "spacing"], order_ns=[45, 90, 180], repeat_for=0.0,
                    order_repeat_for=0.0)
    return dict(kernels=list(KERNEL_NAMES), etas=[round(1.0 + 0.1 * i, 1) for i in range(13)],
                ns=[450, 1800], masses=["lattice", "spacing"], order_ns=[225, 450, 900, 1800],
                repeat_for=0.2, order_repeat_for=2.0)


def kernel_case(kernel, eta, n, mass="lattice", repeat_for=0.0):
    """Sod, gamma 1.4, t = 0.2, rk2, cfl 0.25, alpha 1, beta 2, alpha_u 1 (the
    report's parameters otherwise), C engine, with this kernel, eta and mass rule.
    `repeat_for`: seconds to repeat the run for its wall time (`run_case`)."""
    return case("shock_tube", n, gamma=KERNEL_GAMMA, kernel=kernel, eta=float(eta), mass=mass,
                repeat_for=repeat_for)


def kernel_study_cases(quick):
    """Every kernel x eta x N x mass rule (`kernel_grid`): (cases, grid)."""
    grid = kernel_grid(quick)
    cases = [kernel_case(k, eta, n, mass, grid["repeat_for"] if n <= 450 else 0.0)
             for k in grid["kernels"] for eta in grid["etas"] for n in grid["ns"]
             for mass in grid["masses"]]
    return cases, grid


def kernel_order_cases(recommended, quick):
    """The runs of the order fits and of the cost comparison: each kernel at
    its recommended eta, and the cubic spline at eta 1.2 (the issue's
    reference), with the lattice masses, at every N of `order_ns`, each
    repeated for `order_repeat_for` seconds (the median wall time: steadier
    than the grid's single runs on shared cores; the L1 are the grid's)."""
    grid = kernel_grid(quick)
    pairs = [(k, recommended[k]) for k in grid["kernels"] if recommended.get(k) is not None]
    if ("cubic_spline", 1.2) not in pairs:
        pairs.append(("cubic_spline", 1.2))
    return [kernel_case(k, eta, n, "lattice", grid["order_repeat_for"])
            for k, eta in pairs for n in grid["order_ns"]]


def sod_row(r):
    c = r["case"]
    cls, flags = classify(r)
    return dict(kernel=c["kernel"], eta=c["eta"], n=c["n"], mass=c["mass"], status=r["status"],
                cls=cls, flags=flags,
                l1=r.get("l1", math.nan), blip=r.get("blip", math.nan), wall_time=r["wall_time"],
                steps=r.get("steps"), repeats=r.get("repeats"), order_changes=r.get("order_changes"),
                energy_error=r.get("energy_error"))


def recommend_eta(rows, pairing, grid, with_best=False):
    """{kernel: recommended eta or None} by `RECOMMENDATION_RULE`; rows from
    `sod_row`, pairing from `pairing_summary`.  with_best: also (kernel, eta)
    of the lowest of those L1 (None if no kernel has one)."""
    n_max = max(grid["ns"])
    out, lows = {}, {}
    for k in grid["kernels"]:
        best = None
        for eta in grid["etas"]:
            mine = [r for r in rows if r["kernel"] == k and r["eta"] == eta]
            if not mine or any(r["cls"] != STABLE for r in mine):
                continue
            if pairing["paired"].get(k, {}).get(_eta_key(eta), False):
                continue
            l1 = [r["l1"] for r in mine if r["n"] == n_max and r["mass"] == "lattice"]
            if l1 and math.isfinite(l1[0]) and (best is None or l1[0] < best[1]):
                best = (eta, l1[0])
        out[k] = None if best is None else best[0]
        if best is not None:
            lows[k] = best[1]
    if not with_best:
        return out
    k = min(lows, key=lows.get) if lows else None
    return out, (None if k is None else (k, out[k]))


def _eta_key(eta):
    return f"{eta:g}"


def lookup_row(rows, **kw):
    for r in rows:
        if all(r[key] == value for key, value in kw.items()):
            return r
    return None


def kernel_study_summary(runs, order_runs, pairing, quick):
    """The numbers of the kernel study: every run, each kernel's recommended
    eta with its L1, blip, wall time and fitted order, and the best kernel."""
    grid = kernel_grid(quick)
    rows = [sod_row(r) for r in runs]
    extra = [sod_row(r) for r in order_runs]
    recommended = recommend_eta(rows, pairing, grid)
    n_lo, n_hi = min(grid["ns"]), max(grid["ns"])
    per_kernel = {}
    for k in grid["kernels"]:
        d = dict(recommended_eta=recommended[k])
        for label, eta in (("recommended", recommended[k]), ("eta_1.2", 1.2)):
            if eta is None:
                continue
            row = dict(eta=eta)
            for n in grid["ns"]:
                for mass in grid["masses"]:
                    r = lookup_row(rows, kernel=k, eta=eta, n=n, mass=mass)
                    if r is not None:
                        row[f"l1_{n}_{mass}"] = r["l1"]
                        row[f"wall_{n}_{mass}"] = r["wall_time"]
                        row[f"steps_{n}_{mass}"] = r["steps"]
            r = lookup_row(rows, kernel=k, eta=eta, n=n_lo, mass="lattice")
            row[f"blip_{n_lo}"] = r["blip"] if r else math.nan
            if len(row) > 1:
                d[label] = row
        if recommended[k] is not None:
            d["order"] = _order(extra, k, recommended[k], grid["order_ns"])
        per_kernel[k] = d
    per_kernel["cubic_spline"]["order_eta_1.2"] = _order(extra, "cubic_spline", 1.2, grid["order_ns"])
    ranked = sorted((d["recommended"][f"l1_{n_hi}_lattice"], k) for k, d in per_kernel.items()
                    if "recommended" in d and math.isfinite(d["recommended"][f"l1_{n_hi}_lattice"]))
    best = None
    if ranked:
        k = ranked[0][1]
        best = dict(kernel=k, eta=recommended[k], ranking=[kk for _, kk in ranked],
                    **{key: v for key, v in per_kernel[k]["recommended"].items() if key != "eta"})
    # equal cost: each kernel's L1-against-wall-time fit (over order_ns, at its
    # recommended eta) at the wall time of the cubic spline's run at N = n_hi
    cubic = per_kernel["cubic_spline"].get("order")
    if cubic and cubic["n"] and n_hi in cubic["n"]:
        w_ref = cubic["wall"][cubic["n"].index(n_hi)]
        for k, d in per_kernel.items():
            o = d.get("order")
            if o and math.isfinite(o["cost_order"]):
                o["l1_at_cubic_cost"] = o["cost_const"] * w_ref ** -o["cost_order"]
        for d in per_kernel.values():
            if d.get("order"):
                d["order"]["reference_wall"] = w_ref
    return dict(description=("Sod shock tube, ideal gas gamma=1.4, L=1, t=0.2, rk2, cfl=0.25, alpha=1, "
                             "beta=2, alpha_u=1, variable h, adaptive dt, C engine; L1 of rho over "
                             f"|x| < {WINDOW:g}; blip = max |P - p*| over |x - x_contact| < "
                             f"{BLIP_HALF_WIDTH:g} at N = {n_lo}; wall time: construction and run of "
                             "one simulation in a worker process (2 workers on 2 shared cores), the "
                             f"median of repeats for {grid['repeat_for']:g} s (grid, N <= 450; one run at "
                             f"N = 1800) or {grid['order_repeat_for']:g} s (the order and cost runs)"),
                grid=grid, rule=RECOMMENDATION_RULE, recommended=recommended, kernels=per_kernel,
                best=best, runs=rows, order_runs=extra)


def _order(rows, kernel, eta, ns):
    """Fitted order of L1 against N and against wall time at (kernel, eta), lattice masses."""
    sel = [lookup_row(rows, kernel=kernel, eta=eta, n=n, mass="lattice") for n in ns]
    sel = [r for r in sel if r is not None and r["status"] == "completed"]
    n = [r["n"] for r in sel]
    l1 = [r["l1"] for r in sel]
    wall = [r["wall_time"] for r in sel]
    p, const = fit_order(n, l1)
    q, qconst = fit_order(wall, l1)
    return dict(eta=eta, n=n, l1=l1, wall=wall, steps=[r["steps"] for r in sel], order=p, const=const,
                cost_order=q, cost_const=qconst)


def pairing_grid(quick):
    if quick:
        return dict(kernels=list(KERNEL_NAMES), etas=[1.0, 1.2, 2.2], n=50, until=0.2)
    return dict(kernels=list(KERNEL_NAMES), etas=[round(1.0 + 0.1 * i, 1) for i in range(21)],
                n=200, until=1.0)


def pairing_case(kernel, eta, n=200, until=1.0, noise=0.01, seed=PAIRING_SEED, width=1.0,
                 sample_every=1):
    """A uniform lattice (the `uniform` scene: rho = 1, P = 1, v = 0, ideal gas,
    gamma 1.4, lattice masses, walls at +-L/2) with each particle displaced by
    noise * dx * U(-1, 1) (fixed seed), run to `until` with the report's rk2,
    cfl 0.25, alpha 1, beta 2, alpha_u 1; the smallest neighbour separation is
    sampled every `sample_every` steps."""
    return dict(kind="pairing", kernel=kernel, eta=float(eta), n=int(n), width=float(width),
                until=float(until), noise=float(noise), seed=int(seed), eos="ideal",
                gamma=KERNEL_GAMMA, integrator="rk2", cfl=0.25, alpha=1.0, beta=2.0, alpha_u=1.0,
                sample_every=int(sample_every))


def pairing_cases(quick):
    grid = pairing_grid(quick)
    cases = [pairing_case(k, eta, n=grid["n"], until=grid["until"])
             for k in grid["kernels"] for eta in grid["etas"]]
    return cases, grid


def displaced_lattice(p):
    """(x, v, u, m) of a pairing case: the uniform scene's lattice, u and
    masses (m = rho dx / (1 + b) of its kernel and eta), x displaced, v = 0."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        with Simulation("uniform", n=p["n"], width=p["width"], eos=p["eos"], gamma=p["gamma"],
                              kernel=p["kernel"], eta=p["eta"]) as u0:
            x, u, m = np.array(u0.x), np.array(u0.u), np.array(u0.m)
    dx = p["width"] / p["n"]
    rng = np.random.default_rng(p["seed"])
    x = x + p["noise"] * dx * rng.uniform(-1.0, 1.0, p["n"])
    return x, np.zeros_like(x), u, m


def min_separation(x, dx):
    """The smallest neighbour separation min(diff x) in units of dx."""
    return float(np.min(np.diff(np.asarray(x, float)))) / dx


def run_pairing(p):
    """Run one pairing case: the minimum over the sampled steps (and t = 0 and
    the end) of min(diff x)/dx, when it happened, its final value, and whether
    the run pairs (`PAIRING_THRESHOLD`)."""
    x, v, u, m = displaced_lattice(p)
    dx = p["width"] / p["n"]
    out = dict(case=dict(p), status="completed", error=None)
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        sim = Simulation.from_arrays(
            x, v, u, m, width=p["width"], eos=p["eos"], gamma=p["gamma"], kernel=p["kernel"],
            eta=p["eta"], integrator=p["integrator"], cfl=p["cfl"], alpha=p["alpha"], beta=p["beta"],
            alpha_u=p["alpha_u"])
    e0 = sim.energy()[2]
    smin, tmin = min_separation(sim.x, dx), 0.0
    try:
        while sim.t < p["until"]:
            sim.step(t_stop=p["until"])
            if sim.steps % p["sample_every"] == 0 or sim.t >= p["until"]:
                s = min_separation(sim.x, dx)
                if s < smin:
                    smin, tmin = s, sim.t
    except NumericalError as e:
        out.update(status="failed", error=error_info(e))
    out["wall_time"] = time.perf_counter() - t0
    final = np.diff(np.array(sim.x)) / dx
    out.update(t=sim.t, steps=sim.steps, min_sep=smin, t_min=tmin, final_sep=float(final.min()),
               paired=bool(smin < PAIRING_THRESHOLD), order_changes=sim.order_changes,
               energy_error=abs(sim.energy()[2] - e0) / abs(e0),
               state=dict(x=np.array(sim.x), gaps=final))
    sim.close()
    return out


def pairing_summary(results, grid):
    """min(diff x)/dx per kernel and eta, which pair, and each kernel's smallest pairing eta."""
    table, paired, rows = {}, {}, []
    for r in results:
        c = r["case"]
        table.setdefault(c["kernel"], {})[_eta_key(c["eta"])] = r["min_sep"]
        paired.setdefault(c["kernel"], {})[_eta_key(c["eta"])] = r["paired"] or r["status"] != "completed"
        rows.append(dict(kernel=c["kernel"], eta=c["eta"], status=r["status"], min_sep=r["min_sep"],
                         t_min=r["t_min"], final_sep=r["final_sep"], paired=r["paired"],
                         steps=r["steps"], order_changes=r["order_changes"],
                         energy_error=r["energy_error"], wall_time=r["wall_time"],
                         error=r.get("error")))
    onset = {k: min((float(e) for e, p in v.items() if p), default=None) for k, v in paired.items()}
    p0 = pairing_case("cubic_spline", 1.0, n=grid["n"], until=grid["until"])
    return dict(description=(f"uniform lattice N={grid['n']}, L=1 (walls at +-0.5), each particle displaced "
                             f"by {p0['noise']:g} dx U(-1,1) (seed {p0['seed']}), v=0, rho=P=1, ideal gas "
                             f"gamma={p0['gamma']:g}, lattice masses, rk2, cfl=0.25, alpha=1, beta=2, "
                             f"alpha_u=1, to t={grid['until']:g}; min_sep = min over every step of "
                             "min(diff x)/dx"),
                threshold=PAIRING_THRESHOLD, grid=grid, min_sep=table, paired=paired,
                first_pairing_eta=onset, runs=rows)


def lattice_bias_table(etas=(1.0, 1.2, 1.3, 1.5, 2.0)):
    """1 + b (the uniform lattice's kernel sum in units of m/dx, docs/physics.md
    section 18.1) and s = h/dx at each eta for every kernel, from
    `sphpy.engine.twin`; `c_engine_max_rel_diff`: the largest relative difference
    from the C engine's `sph_lattice_sum`/`sph_lattice_ratio` (None without it)."""
    table = {k: {_eta_key(eta): twin.lattice_sum(k, twin.lattice_ratio(k, eta)) for eta in etas}
             for k in KERNEL_NAMES}
    ratio = {k: {_eta_key(eta): twin.lattice_ratio(k, eta) for eta in etas} for k in KERNEL_NAMES}
    diff = None
    try:
        from .._libsph import ffi, lib
    except ImportError:  # pragma: no cover - the engine is built for the figures
        pass
    else:
        diff = 0.0
        s = ffi.new("double *")
        for k in KERNEL_NAMES:
            for eta in etas:
                if lib.sph_lattice_ratio(k.encode(), eta, s) != 0:
                    diff = math.inf
                    continue
                value = lib.sph_lattice_sum(k.encode(), s[0])
                diff = max(diff, abs(value / table[k][_eta_key(eta)] - 1.0))
    return dict(etas=list(etas), one_plus_b=table, h_over_dx=ratio, c_engine_max_rel_diff=diff)
