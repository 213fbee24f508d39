"""The computations behind the figures: runs, their diagnostics and two studies.

Everything here returns plain data (dicts of numbers, strings and numpy
arrays, picklable so that the runs can be spread over worker processes);
`figures.py` draws it.  Nothing here plots.

Runs (`run_case`)
    One `sphpy.Simulation`, timed, with the run's own failure detection: a
    `sphpy.NumericalError` (or subclass) raised by the engine is caught and
    recorded (class, quantity, particle, time, value, message), and the state
    the engine kept (rolled back to the last good step) is checked to be
    finite.  Any other exception is a bug and is recorded as "crash".

Classification (`classify`): a completed run is checked against these rules,
    all measured by code, never by eye:

    failed       the engine raised a NumericalError (non-finite value, negative
                 internal energy, non-positive density, h solve not converged,
                 particle out of the box, timestep below dt_min or the step
                 limit reached);
    oscillating  the run completed but at least one of
                 X  particles changed order (order_changes > 0: in 1D the
                    exact flow never lets particles pass each other);
                 E  ideal gas only: the largest relative total-energy error
                    max_n |E(t_n) - E(0)| / |E(0)| over all steps n exceeds
                    `ENERGY_TOL` (the scheme conserves energy up to
                    the time-integration error);
                 M  the density is not monotone where the exact solution is:
                    the excess total variation
                       (TV(rho_SPH) - TV(rho_exact)) / TV(rho_exact),
                    TV(f) = sum_i |f_{i+1} - f_i| over the particles inside the
                    comparison window (in position order, the exact solution
                    sampled at the same positions), exceeds `TV_TOL`;
    stable       otherwise.

Exact solutions (`exact_state`): Sod from `sphpy.exact.sod`; colliding streams
    from `sphpy.exact.colliding_streams` in the centre and, next to each wall,
    the rarefaction the wall sends in (ideal gas: `sphpy.exact.riemann` of
    the gas against its mirror image; isothermal: the isothermal fan, see
    `_isothermal_wall`), valid until the wall rarefaction meets the shock.

The comparison window is the open interval |x| < WINDOW * L (Sod, L = 1:
-0.4 < x < 0.4, the window of the work-precision study).
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import tempfile
import time
import warnings

import numpy as np

import sphpy
from sphpy import exact
from sphpy.simulation import INTEGRATORS
from sphpy.engine import twin

#: Relative total-energy error above which a completed ideal-gas run is flagged (E).
#: 1e-2: rk2 at the default cfl = 0.25 stays below 1e-4 on the shock tube and
#: the streams; a 1 % drift means the step no longer resolves the dynamics.
ENERGY_TOL = 1e-2
#: Excess total variation of the density above which a run is flagged (M).
#: 0.2: twice the largest value of the report's default runs (rk2, cfl 0.25,
#: alpha 1, beta 2) over every N here: 0.10, the streams' central
#: "wall-heating" dip; Sod has 0.03-0.04 (the smeared shock and contact).
#: A deep single dip (the streams at alpha = 5) can exceed it too: the rule
#: measures non-monotonicity, of which ringing is the common kind.
TV_TOL = 0.2
#: Half-width of the comparison window as a fraction of the box width.
WINDOW = 0.4
#: Half-width of the neighbourhood of Sod's contact over which the pressure
#: blip max |P - p*| is measured (`contact_blip`); at N = 450 and gamma = 1.4
#: that is about 17 particle spacings on the left of the contact (rho* = 0.426)
#: and 10 on its right (0.266), wider than the contact's smearing.
BLIP_HALF_WIDTH = 0.05

STABLE, OSCILLATING, FAILED = "stable", "oscillating", "failed"
CLASSES = (STABLE, OSCILLATING, FAILED)

SCENE_DEFAULTS = {
    # the report's runs (docs/physics.md section 14)
    "shock_tube": dict(width=1.0, until=0.2, eos="ideal"),
    "colliding_streams": dict(width=15.0, until=1.0, eos="ideal"),
}


# --------------------------------------------------------------------------- cases


def case(scene, n, **kw):
    """A run description with the report's defaults for the scene filled in."""
    c = dict(scene=scene, n=int(n), width=1.0, until=1.0, eos="ideal", gamma=5 / 3,
             integrator="rk2", cfl=0.25, alpha=1.0, beta=2.0, alpha_u=1.0, eta=1.3,
             cs=1.0, engine="c", kernel="cubic_spline", mass="lattice", every_step=False,
             max_steps_factor=None, repeat_for=0.0, viscosity="fixed", alpha_min=0.1)
    c.update(SCENE_DEFAULTS.get(scene, {}))
    c.update(kw)
    return c


def simulation_kwargs(c):
    """The `sphpy.Simulation` keywords of a case (its step limit included)."""
    kw = dict(n=c["n"], width=c["width"], eos=c["eos"], gamma=c["gamma"],
              integrator=c["integrator"], cfl=c["cfl"], alpha=c["alpha"], beta=c["beta"],
              alpha_u=c["alpha_u"], eta=c["eta"], cs=c["cs"], engine=c["engine"],
              kernel=c["kernel"], mass=c["mass"])
    # Only a switch is passed on, so that fixed-alpha cases of either engine
    # are built exactly as before the switches.
    if c.get("viscosity", "fixed") != "fixed":
        kw.update(viscosity=c["viscosity"], alpha_min=c["alpha_min"])
    if c.get("max_steps_factor") and c["engine"] == "c":
        kw["max_steps"] = max_steps(c)
    return kw


def simulation(c):
    """The `sphpy.Simulation` of a case (warnings about N not divisible by 9 off)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return sphpy.Simulation(c["scene"], **simulation_kwargs(c))


def sweep_cell(c):
    """A case as a cell of a sweep (`sphpy.sweeps`): scene, end time and the
    Simulation keywords.  A sweep measures the energy error after every step
    (`every_step`) and times one run (no `repeat_for`)."""
    return dict(scene=c["scene"], until=c["until"], **simulation_kwargs(c))


def max_steps(c):
    """Step limit of a stability run: `max_steps_factor` times the steps the
    sound-speed criterion alone would need with the initial spacing
    (dx = L/N, c <= 2 in every scene here), so that a run whose timestep
    collapses ends as a TimestepError instead of running for ever."""
    nominal = c["until"] * 2.0 * c["n"] / (c["width"] * c["cfl"] * c["eta"])
    return int(c["max_steps_factor"] * nominal) + 100


def description(c, engine=True, t=None):
    """What was run, for titles: scene, EOS, N, L, t, integrator and parameters."""
    scene = {"shock_tube": "Sod shock tube", "colliding_streams": "colliding streams",
             "uniform": "uniform state"}[c["scene"]]
    eos = f"ideal gas $\\gamma$={c['gamma']:.4g}" if c["eos"] == "ideal" else f"isothermal $c_s$={c['cs']:g}"
    t = c["until"] if t is None else t
    s = (f"{scene}, {eos}, N={c['n']}, L={c['width']:g}, t={t:g}, {c['integrator']}, "
         f"cfl={c['cfl']:g}, $\\alpha$={c['alpha']:g}, $\\beta$={c['beta']:g}")
    if c["eos"] == "ideal":
        s += f", $\\alpha_u$={c['alpha_u']:g}"
    s += f", $\\eta$={c['eta']:g}, variable h, adaptive dt"
    if engine:
        s += ", " + ("C engine" if c["engine"] == "c" else "numpy twin")
    return s


# --------------------------------------------------------------------------- exact solutions


def stream_speed(c):
    """v0 of the colliding-streams scene: the upstream sound speed."""
    return math.sqrt(c["gamma"]) if c["eos"] == "ideal" else c["cs"]


def _isothermal_wall(xi, v0, cs, rho0):
    """Isothermal gas leaving a wall at speed v0, seen at xi = (distance from the
    wall)/t.  The C- invariant v - cs ln rho is constant across the fan, the fan
    has v + cs = xi, and the gas at the wall is at rest:
    rho_wall = rho0 exp(-v0/cs) for xi < cs; fan for cs < xi < v0 + cs.
    Returns (rho, |v|) (|v| towards the centre)."""
    v = np.clip(xi - cs, 0.0, v0)
    return rho0 * np.exp((v - v0) / cs), v


def exact_state(c, x, t):
    """Exact rho, v, u, P at positions x and time t for a case's scene."""
    x = np.asarray(x, dtype=float)
    if c["scene"] == "shock_tube":
        if c["eos"] != "ideal":
            raise ValueError("the exact shock tube is for the ideal gas only")
        s = exact.sod(x, t, c["gamma"])
        return dict(rho=s.rho, v=s.v, u=s.u, P=s.P)
    if c["scene"] == "uniform":
        P = 1.0 if c["eos"] == "ideal" else c["cs"] ** 2
        u = 1.0 / (c["gamma"] - 1.0)
        return dict(rho=np.ones_like(x), v=np.zeros_like(x), u=np.full_like(x, u), P=np.full_like(x, P))
    if c["scene"] != "colliding_streams":
        raise ValueError(f"no exact solution for scene {c['scene']!r}")
    v0, half = stream_speed(c), 0.5 * c["width"]
    ideal = c["eos"] == "ideal"
    u0 = 1.0 / (c["gamma"] - 1.0)
    P0 = 1.0 if ideal else c["cs"] ** 2
    s = exact.colliding_streams(x, t, 1.0, v0, P0, gamma=c["gamma"] if ideal else None, u0=u0)
    rho, v, u, P = s.rho.copy(), s.v.copy(), s.u.copy(), s.P.copy()
    if t > 0.0:
        reach = s.wall_signal_speed * t
        for side in (-1.0, 1.0):
            near = side * x > half - reach
            if not np.any(near):
                continue
            dist = half - side * x[near]           # distance from the wall
            if ideal:
                # the gas (moving away from the wall at v0) against its mirror image
                w = exact.riemann(dist, t, (1.0, -v0, P0), (1.0, v0, P0), c["gamma"])
                rho[near], v[near], u[near], P[near] = w.rho, -side * w.v, w.u, w.P
            else:
                r, speed = _isothermal_wall(dist / t, v0, c["cs"], 1.0)
                rho[near], v[near], P[near] = r, -side * speed, c["cs"] ** 2 * r
    return dict(rho=rho, v=v, u=u, P=P)


def exact_valid(c, t):
    """True while the exact solution in the box is the one `exact_state`
    gives: Sod until its outer waves reach the walls, the streams while the
    wall rarefactions have not met the central shocks."""
    if c["scene"] == "shock_tube":
        s = exact.sod(np.zeros(1), t, c["gamma"])
        half = 0.5 * c["width"]
        return s.position(s.left_head_speed) > -half and s.position(s.right_head_speed) < half
    if c["scene"] != "colliding_streams":
        return True
    s = exact.colliding_streams(np.zeros(1), t, 1.0, stream_speed(c),
                                1.0 if c["eos"] == "ideal" else c["cs"] ** 2,
                                gamma=c["gamma"] if c["eos"] == "ideal" else None)
    return s.shock_speed * t < 0.5 * c["width"] - s.wall_signal_speed * t


def window_mask(c, x):
    return exact.window(x, -WINDOW * c["width"], WINDOW * c["width"])


# --------------------------------------------------------------------------- one run


def contact_blip(x, P, t, gamma, half_width=None):
    """The pressure blip at Sod's contact: max |P - p*| over the particles with
    |x - x_contact(t)| < half_width (`BLIP_HALF_WIDTH`); p* and x_contact from the
    exact Riemann solution.  The exact pressure is p* on both sides of the
    contact, so any departure there is the scheme's own (the "blip" of SPH at a
    contact discontinuity, which the conductivity alpha_u smooths).  nan if no
    particle is that close."""
    half_width = BLIP_HALF_WIDTH if half_width is None else half_width
    x, P = np.asarray(x, float), np.asarray(P, float)
    s = exact.sod(x, t, gamma)
    near = np.abs(x - s.contact_position) < half_width
    if not np.any(near):
        return math.nan
    return float(np.max(np.abs(P[near] - s.p_star)))


def excess_tv(rho, rho_exact):
    """(TV(rho) - TV(rho_exact)) / TV(rho_exact), TV = sum |differences|."""
    tv_exact = float(np.sum(np.abs(np.diff(rho_exact))))
    tv = float(np.sum(np.abs(np.diff(rho))))
    return (tv - tv_exact) / tv_exact if tv_exact > 0 else tv


def _state(sim):
    return {k: np.array(getattr(sim, k)) for k in ("x", "v", "u", "m", "rho", "h", "P")}


def _finite(state):
    return bool(all(np.all(np.isfinite(a)) for a in state.values()))


def run_case(c, keep_state=False, series=0):
    """Run one case; returns a dict of diagnostics (see the module header).

    `series`: record (t, kinetic, internal, total, momentum) at that many
    equal intervals (the run stops exactly at each); otherwise with
    `every_step` (in the case) the energy error is measured after every step,
    else only at the end.  `repeat_for`
    (seconds, in the case): repeat the whole run until that much time has
    been spent and report the median wall time (for timing short runs).
    """
    wall_times = []
    while True:
        r = _run_once(c, keep_state, series)
        wall_times.append(r["wall_time"])
        if r["status"] != "completed" or sum(wall_times) >= c.get("repeat_for", 0.0) or len(wall_times) >= 50:
            break
    r["wall_time"] = float(np.median(wall_times))
    r["repeats"] = len(wall_times)
    return r


def _run_once(c, keep_state, series):
    out = dict(case=dict(c), status="completed", error=None)
    t0, cpu0 = time.perf_counter(), time.process_time()
    try:
        sim = simulation(c)
    except sphpy.NumericalError as e:  # pragma: no cover - no scene fails at t = 0
        out.update(status="failed", error=_error_info(e), wall_time=time.perf_counter() - t0)
        return out
    e0 = sim.energy()[2]
    rows = [(sim.t, *sim.energy(), sim.momentum())]
    energy_err = 0.0
    until = c["until"]
    try:
        if series:
            # stop exactly at `series` equal intervals and record the energies there
            for k in range(1, series + 1):
                sim.run(until if k == series else until * k / series, progress=False)
                e = sim.energy()
                energy_err = max(energy_err, abs(e[2] - e0) / abs(e0))
                rows.append((sim.t, *e, sim.momentum()))
        elif c.get("every_step"):
            # the energy error after every step (no stops: the steps are the run's own)
            while sim.t < until:
                sim.step(t_stop=until)
                energy_err = max(energy_err, abs(sim.energy()[2] - e0) / abs(e0))
        else:
            sim.run(until, progress=False)
            energy_err = abs(sim.energy()[2] - e0) / abs(e0)
    except sphpy.NumericalError as e:
        out.update(status="failed", error=_error_info(e))
    except Exception as e:  # a crash: a bug, reported as such (tests check it never happens)
        out.update(status="crash", error=dict(cls=type(e).__name__, message=str(e)))
    out["wall_time"] = time.perf_counter() - t0
    out["cpu_time"] = time.process_time() - cpu0  # less sensitive to a shared machine's load
    state = _state(sim)
    out.update(t=sim.t, steps=sim.steps, order_changes=sim.order_changes,
               state_finite=_finite(state), energy_error=energy_err)
    if c["scene"] in ("shock_tube", "colliding_streams") and not (
            c["scene"] == "shock_tube" and c["eos"] != "ideal") and out["state_finite"]:
        ex = exact_state(c, state["x"], sim.t)
        mask = window_mask(c, state["x"])
        out["l1"] = exact.l1(state["rho"], ex["rho"], mask)
        out["tv_excess"] = excess_tv(state["rho"][mask], ex["rho"][mask])
    if c["scene"] == "shock_tube" and c["eos"] == "ideal" and out["state_finite"] and sim.t > 0:
        out["blip"] = contact_blip(state["x"], state["P"], sim.t, c["gamma"])
    if keep_state:
        out["state"] = state
    if series:
        out["series"] = np.array(rows)
    return out


def initial_state(c):
    """The t = 0 state of a case (Figure 1)."""
    sim = simulation(c)
    return dict(case=dict(c), status="completed", t=0.0, state=_state(sim), steps=0)


def _error_info(e):
    return dict(cls=type(e).__name__, quantity=e.quantity, particle=e.particle, t=e.t,
                value=e.value, message=str(e), numerical=isinstance(e, sphpy.NumericalError))


def classify(r):
    """(class, flags) of a run result by the rules of the module header.
    flags: for a failed run the failing quantity; otherwise the letters of the
    checks that fired (X order change, E energy error, M non-monotone)."""
    if r["status"] != "completed":
        err = r.get("error") or {}
        return FAILED, str(err.get("quantity") or err.get("cls") or "?")
    flags = ""
    if r["order_changes"] > 0:
        flags += "X"
    if r["case"]["eos"] == "ideal" and r["energy_error"] > ENERGY_TOL:
        flags += "E"
    if r.get("tv_excess", 0.0) > TV_TOL:
        flags += "M"
    return (OSCILLATING if flags else STABLE), flags


# --------------------------------------------------------------------------- parallel map


def _call(task):
    index, func, args, kwargs = task
    return index, func(*args, **kwargs)


def run_tasks(tasks, jobs=2):
    """Run [(func, args, kwargs, cost)] and return the results in order.
    With jobs > 1 the tasks go to a fork-based process pool, most expensive
    first; otherwise (or without fork) they run here."""
    order = sorted(range(len(tasks)), key=lambda i: -tasks[i][3])
    payload = [(i, tasks[i][0], tasks[i][1], tasks[i][2]) for i in order]
    results = [None] * len(tasks)
    import multiprocessing as mp
    if jobs > 1 and len(tasks) > 1 and "fork" in mp.get_all_start_methods():
        with mp.get_context("fork").Pool(jobs) as pool:
            for i, res in pool.imap_unordered(_call, payload, chunksize=1):
                results[i] = res
    else:
        for item in payload:
            i, res = _call(item)
            results[i] = res
    return results


def _cost(c):
    """Rough relative cost of a run (for load balancing): steps x N x stages."""
    stages = 2 if c["integrator"] == "rk2" else 1
    per = 25.0 if c["engine"] == "python" else 1.0
    support = twin.KERNELS[c.get("kernel", "cubic_spline")].support / 2.0  # neighbours per step
    return (c["until"] / c["width"] * c["n"] ** 2 / c["cfl"] * stages * per * support
            * max(1, c.get("repeat_for", 0) * 10))


# --------------------------------------------------------------------------- studies


def stability_cfl_cases(quick):
    """cfl x N for every integrator, Sod and the ideal streams (report defaults otherwise)."""
    if quick:
        cfls = [0.05, 0.25, 0.5, 1.0, 2.0]
        ns = {"shock_tube": [90, 180], "colliding_streams": [100, 200]}
    else:
        cfls = [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5, 0.6, 0.7, 0.8, 1.0, 1.25, 1.5, 2.0]
        ns = {"shock_tube": [90, 180, 360, 720, 1440], "colliding_streams": [50, 100, 200, 300, 600]}
    out = []
    for scene in ("shock_tube", "colliding_streams"):
        for integ in INTEGRATORS:
            for n in ns[scene]:
                for cfl in cfls:
                    out.append(case(scene, n, integrator=integ, cfl=cfl,
                                    every_step=True, max_steps_factor=20))
    return out, dict(cfl=cfls, n=ns)


def stability_viscosity_cases(quick):
    """alpha x beta (down to 0) for every integrator at cfl 0.25, Sod N=360 and streams N=300."""
    if quick:
        alphas = [0.0, 0.2, 1.0, 5.0]
        betas = [0.0, 2.0, 10.0]
    else:
        alphas = [0.0, 0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1.0, 2.0, 3.0, 5.0]
        betas = [0.0, 0.5, 1.0, 2.0, 5.0, 10.0]
    ns = {"shock_tube": 360, "colliding_streams": 300}
    out = []
    for scene in ("shock_tube", "colliding_streams"):
        for integ in INTEGRATORS:
            for alpha in alphas:
                for beta in betas:
                    out.append(case(scene, ns[scene], integrator=integ, alpha=alpha, beta=beta,
                                    every_step=True, max_steps_factor=20))
    return out, dict(alpha=alphas, beta=betas, n=ns)


def work_precision_cases(quick, best=None):
    """Sod (report parameters: gamma 5/3, eta 1.3, lattice masses) over N, every
    integrator on the C engine, euler and rk2 on the numpy twin, plus euler at cfl = 0.05 and rk2 with the
    original masses (mass = "spacing"), on the C engine.  `best` = (kernel,
    eta): also rk2 with that kernel at that eta (the kernel study's best; a
    second pass, once the study has picked it)."""
    if quick:
        ns_c = ns_py = ns_small = [45, 90, 180]
    else:
        ns_c = [45, 90, 180, 360, 720, 1440, 2880, 5760]
        ns_py = [45, 90, 180, 360, 720, 1440, 2880]
        ns_small = [45, 90, 180, 360, 720, 1440, 2880]
    out = []
    if best is not None:
        kernel, eta = best
        for n in ns_c:
            out.append(case("shock_tube", n, kernel=kernel, eta=eta, repeat_for=0.05))
        return out, dict(best=dict(kernel=kernel, eta=eta))
    for integ in INTEGRATORS:
        for n in ns_c:
            out.append(case("shock_tube", n, integrator=integ, repeat_for=0.05))
    for integ in ("euler", "rk2"):
        for n in ns_py:
            out.append(case("shock_tube", n, integrator=integ, engine="python", repeat_for=0.05))
    for n in ns_small:
        out.append(case("shock_tube", n, integrator="euler", cfl=0.05, repeat_for=0.05))
    for n in ns_c:
        out.append(case("shock_tube", n, mass="spacing", repeat_for=0.05))
    return out, {}


def series_key(c):
    """(integrator, engine, cfl, mass, kernel, eta): one curve of the work-precision chart."""
    return (c["integrator"], c["engine"], c["cfl"], c["mass"], c["kernel"], c["eta"])


def series_name(key):
    """The key of a series in studies.json: integrator/engine/cfl=..., then the
    mass rule, kernel and eta where they are not the defaults (lattice,
    cubic_spline, 1.3)."""
    integ, engine, cfl, mass, kernel, eta = key
    name = f"{integ}/{engine}/cfl={cfl:g}"
    if mass != "lattice":
        name += f"/mass={mass}"
    if kernel != "cubic_spline" or eta != 1.3:
        name += f"/{kernel}/eta={eta:g}"
    return name


# --------------------------------------------------------------------------- sweep tables

#: The classes of a sweep row that ran to its end time (their errors are the end state's).
COMPLETED = (STABLE, OSCILLATING)


def varying_names(rows, exclude=()):
    """The parameter columns of sweep rows (`sphpy.sweeps.read_table`) whose
    value is not the same in every row, in column order, except `exclude`."""
    from sphpy.sweeps import RESULTS
    names = []
    for r in rows:
        names += [k for k in r if k not in RESULTS and k not in names and k not in exclude]
    return [k for k in names if len({repr(r.get(k)) for r in rows}) > 1]


def configuration(row, names):
    """The name of a row's configuration: NAME=value for each of `names`."""
    return ", ".join(f"{k}={row.get(k, 'default')}" for k in names)


def pareto_front(rows, cost="wall_time", error="l1_rho"):
    """The completed rows that no other completed row beats on both cost and
    error, by increasing cost (so by decreasing error)."""
    ok = [r for r in rows if r["status"] in COMPLETED and math.isfinite(r[cost])
          and r[error] is not None and math.isfinite(r[error])]
    front, lowest = [], math.inf
    for r in sorted(ok, key=lambda r: (r[cost], r[error])):
        if r[error] < lowest:
            front.append(r)
            lowest = r[error]
    return front


def front_winners(rows, levels, cost="wall_time", error="l1_rho"):
    """{level: the cheapest completed row with error <= level, or None}: the
    front's point at each accuracy."""
    front = pareto_front(rows, cost, error)
    return {level: next((r for r in front if r[error] <= level), None) for level in levels}


def fit_order(ns, errs):
    """Least-squares p, C of log err = log C - p log N."""
    ns, errs = np.asarray(ns, float), np.asarray(errs, float)
    ok = np.isfinite(errs) & (errs > 0)
    if ok.sum() < 2:
        return math.nan, math.nan
    slope, intercept = np.polyfit(np.log(ns[ok]), np.log(errs[ok]), 1)
    return float(-slope), float(math.exp(intercept))


# --------------------------------------------------------------------------- the kernel study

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


def _sod_row(r):
    c = r["case"]
    cls, flags = classify(r)
    return dict(kernel=c["kernel"], eta=c["eta"], n=c["n"], mass=c["mass"], status=r["status"],
                cls=cls, flags=flags,
                l1=r.get("l1", math.nan), blip=r.get("blip", math.nan), wall_time=r["wall_time"],
                steps=r.get("steps"), repeats=r.get("repeats"), order_changes=r.get("order_changes"),
                energy_error=r.get("energy_error"))


def recommend_eta(rows, pairing, grid, with_best=False):
    """{kernel: recommended eta or None} by `RECOMMENDATION_RULE`; rows from
    `_sod_row`, pairing from `pairing_summary`.  with_best: also (kernel, eta)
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


def _lookup(rows, **kw):
    for r in rows:
        if all(r[key] == value for key, value in kw.items()):
            return r
    return None


def kernel_study_summary(runs, order_runs, pairing, quick):
    """The numbers of the kernel study: every run, each kernel's recommended
    eta with its L1, blip, wall time and fitted order, and the best kernel."""
    grid = kernel_grid(quick)
    rows = [_sod_row(r) for r in runs]
    extra = [_sod_row(r) for r in order_runs]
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
                    r = _lookup(rows, kernel=k, eta=eta, n=n, mass=mass)
                    if r is not None:
                        row[f"l1_{n}_{mass}"] = r["l1"]
                        row[f"wall_{n}_{mass}"] = r["wall_time"]
                        row[f"steps_{n}_{mass}"] = r["steps"]
            r = _lookup(rows, kernel=k, eta=eta, n=n_lo, mass="lattice")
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
    sel = [_lookup(rows, kernel=kernel, eta=eta, n=n, mass="lattice") for n in ns]
    sel = [r for r in sel if r is not None and r["status"] == "completed"]
    n = [r["n"] for r in sel]
    l1 = [r["l1"] for r in sel]
    wall = [r["wall_time"] for r in sel]
    p, const = fit_order(n, l1)
    q, qconst = fit_order(wall, l1)
    return dict(eta=eta, n=n, l1=l1, wall=wall, steps=[r["steps"] for r in sel], order=p, const=const,
                cost_order=q, cost_const=qconst)


# --------------------------------------------------------------------------- pairing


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
        with sphpy.Simulation("uniform", n=p["n"], width=p["width"], eos=p["eos"], gamma=p["gamma"],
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
        sim = sphpy.Simulation.from_arrays(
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
    except sphpy.NumericalError as e:
        out.update(status="failed", error=_error_info(e))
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
        from sphpy._libsph import ffi, lib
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


# --------------------------------------------------------------------------- density timing


#: Figure 2's sizes: the report's, N = 100 ... 2000 in steps of 100 (build/SPH -T).
TIMING_NS = tuple(range(100, 2001, 100))

#: How a variable-h timing starts its h solve (`Simulation.density`):
#: "report" from h = eta L/N for every particle, the original's starting value
#: (the report's experiment, and build/SPH -T's); "start" from the guess a
#: simulation starts from (eta times each particle's local spacing);
#: "converged" from the h already solved for (one Newton iteration).
H_STARTS = ("report", "start", "converged")


def time_density(n, fixed, engine, budget=0.02, rounds=5, start="report"):
    """Seconds per density estimation on the Sod initial state (L = 1,
    eta = 1.3), the rule of `build/SPH -T`: the median of `rounds` timings,
    each averaging enough calls to last about `budget` seconds.  fixed: h =
    1.3 L/N (the kernel sum), else variable h, its solve started as `start`
    says (`H_STARTS`)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        sim = sphpy.Simulation("shock_tube", n=n, eos="ideal", engine=engine,
                               smoothing_length=1.3 / n if fixed else None)
    if fixed or start == "converged":
        kwargs = {}
    elif start == "report":
        kwargs = dict(from_scratch=True, h0=sim.params["eta"] * sim.width / n)
    elif start == "start":
        kwargs = dict(from_scratch=True)
    else:
        raise ValueError(f"unknown start {start!r}: expected one of {H_STARTS}")
    t0 = time.perf_counter()
    sim.density(**kwargs)
    once = time.perf_counter() - t0
    reps = int(budget / once) + 1 if once < budget else 1
    times = []
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(reps):
            sim.density(**kwargs)
        times.append((time.perf_counter() - t0) / reps)
    sim.close()
    return float(np.median(times))


def density_timing(ns, engine, budget=0.02, rounds=5, starts=("report",)):
    """Figure 2's timings of one engine: `fixed` (h = 1.3 L/N) and, for each
    of `starts`, the variable h from that start (`variable` is "report", the
    report's experiment; the others are `variable_<start>`)."""
    out = dict(n=list(ns), engine=engine,
               fixed=[time_density(n, True, engine, budget, rounds) for n in ns])
    for start in starts:
        key = "variable" if start == "report" else f"variable_{start}"
        out[key] = [time_density(n, False, engine, budget, rounds, start) for n in ns]
    return out


def binary_density_timing(binary):
    """Run `binary -T` in a temporary directory and read its timing table
    (columns N, fixed_h_seconds, variable_h_seconds); None if there is no binary."""
    if binary is None or not os.path.exists(binary):
        return None
    tmp = tempfile.mkdtemp(prefix="sphpy-T-")
    try:
        proc = subprocess.run([binary, "-T", "-q", "-f", os.path.join(tmp, "perf.tsv")],
                              capture_output=True, text=True, timeout=300)
        path = os.path.join(tmp, "perf_density_timing.tsv")
        if proc.returncode != 0 or not os.path.exists(path):
            return dict(error=f"exit {proc.returncode}: {proc.stderr.strip()}")
        table = np.loadtxt(path, skiprows=1, ndmin=2)
        return dict(n=table[:, 0].astype(int).tolist(), fixed=table[:, 1].tolist(),
                    variable=table[:, 2].tolist(), engine="binary")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


# --------------------------------------------------------------------------- switches
#
# The measurements of the leapfrog and viscosity-switch issue (docs/physics.md
# 7.2-7.4, 11.3-11.4): Sod for every integrator x switch, the damping of a
# linear sound wave, and a search for the best configuration.  Run them with
# scripts/switch_study.py (one thread: OMP_NUM_THREADS=1).

#: The adaptive timestep factor of each integrator in these studies: 0.25 (the
#: default) where it is stable, euler's largest stable factor (0.05,
#: figures/stability_cfl.png) otherwise.
STUDY_CFL = {"euler": 0.05, "rk2": 0.25, "leapfrog": 0.25}


def sod_case(n, integrator="rk2", viscosity="fixed", kernel="cubic_spline", eta=1.2,
             mass="lattice", repeat_for=0.0):
    """Sod, gamma 1.4, ideal gas, t = 0.2, with the studies' timestep factor."""
    return case("shock_tube", n, gamma=1.4, integrator=integrator, viscosity=viscosity,
                kernel=kernel, eta=eta, mass=mass, cfl=STUDY_CFL[integrator],
                repeat_for=repeat_for)


def _sod_summary(r):
    c = r["case"]
    return dict(n=c["n"], integrator=c["integrator"], viscosity=c["viscosity"],
                kernel=c["kernel"], eta=c["eta"], mass=c["mass"], status=r["status"],
                l1=r.get("l1", math.nan), blip=r.get("blip", math.nan),
                wall_time=r["wall_time"], cpu_time=r.get("cpu_time", math.nan),
                steps=r.get("steps"))


def sod_switch_table(ns=(450, 1800), integrators=None, viscosities=None, rounds=3, **kw):
    """L1 of rho over |x| < 0.4, the contact blip and the wall time of Sod for
    every integrator x viscosity: `rounds` interleaved rounds of one run of each
    configuration (so that a change in the machine's load falls on all alike),
    the median wall and CPU time of each."""
    integrators = integrators or tuple(INTEGRATORS)
    viscosities = viscosities or tuple(sphpy.simulation.VISCOSITIES)
    cases = [sod_case(n, i, v, **kw) for n in ns for i in integrators for v in viscosities]
    runs = [[run_case(c) for c in cases] for _ in range(rounds)]
    rows = []
    for k in range(len(cases)):
        row = _sod_summary(runs[0][k])
        for key in ("wall_time", "cpu_time"):
            row[key] = float(np.median([r[k][key] for r in runs]))
        rows.append(row)
    return rows


def wave_amplitude(x, v, width):
    """The amplitude of v's Fourier mode k = 2 pi / L: the projection of v on
    sin k x and cos k x (the particles sample the box nearly evenly: their
    spacing departs from L/N by the wave's relative amplitude A)."""
    k = 2.0 * math.pi / width
    x, v = np.asarray(x), np.asarray(v)
    return float(np.hypot(2.0 * np.mean(v * np.sin(k * x)), 2.0 * np.mean(v * np.cos(k * x))))


def sound_wave_damping(viscosity, integrator, n=128, amplitude=1e-4, alpha=1.0, beta=2.0,
                       periods=(3, 8), **kw):
    """The relative amplitude lost per period by the linear sound wave (ideal gas,
    periodic): the v amplitude (`wave_amplitude`) at periods[0] periods, once
    a switch has decayed from its start at alpha_max (its time scale is 10 h/c,
    about 0.1 of a period at N = 128), and at periods[1];
    loss = 1 - (A1 / A0)^(1 / (periods[1] - periods[0]))."""
    sim = sphpy.Simulation("sound_wave", n=n, eos="ideal", integrator=integrator,
                           viscosity=viscosity, alpha=alpha, beta=beta,
                           amplitude=amplitude, **kw)
    period = sim.width / math.sqrt(sim.params["gamma"])   # L / c with rho0 = P0 = 1
    t0 = time.perf_counter()
    sim.run(periods[0] * period, progress=False)
    a0, alpha0 = wave_amplitude(sim.x, sim.v, sim.width), float(np.mean(sim.alpha))
    sim.run(periods[1] * period, progress=False)
    a1 = wave_amplitude(sim.x, sim.v, sim.width)
    return dict(viscosity=viscosity, integrator=integrator, n=n,
                loss_per_period=1.0 - (a1 / a0) ** (1.0 / (periods[1] - periods[0])),
                amplitude=(a0, a1), mean_alpha=(alpha0, float(np.mean(sim.alpha))),
                wall_time=time.perf_counter() - t0)


def best_configuration_search(ns=(450, 1800), kernels=None, etas=(1.0, 1.1, 1.2, 1.3),
                              masses=("lattice", "spacing"), viscosities=None, keep=8,
                              rounds=3):
    """A search for the configuration with the smallest Sod L1: every kernel x eta
    x mass rule x viscosity with leapfrog at ns[0] (leapfrog's L1 is rk2's within
    2% at half the evaluations, `sod_switch_table`); the `keep` best of those
    again at every N with rk2 and leapfrog, timed over `rounds` interleaved
    rounds.  Rows sorted by the L1 at the largest N; etas at or below a kernel's
    sigma w(0) (no h solve) are left out."""
    kernels = kernels or KERNEL_NAMES
    viscosities = viscosities or tuple(sphpy.simulation.VISCOSITIES)
    first = []
    for kernel in kernels:
        for eta in etas:
            for mass in masses:
                for viscosity in viscosities:
                    try:
                        r = run_case(sod_case(ns[0], "leapfrog", viscosity, kernel=kernel,
                                              eta=eta, mass=mass))
                    except sphpy.InvalidParameterError:
                        continue  # an eta at or below the kernel's sigma w(0)
                    first.append(_sod_summary(r))
    first.sort(key=lambda r: (not math.isfinite(r["l1"]), r["l1"]))
    configurations = [(r["kernel"], r["eta"], r["mass"], r["viscosity"]) for r in first[:keep]]
    rows = []
    for kernel, eta, mass, viscosity in configurations:
        for integrator in ("rk2", "leapfrog"):
            cases = [sod_case(n, integrator, viscosity, kernel=kernel, eta=eta, mass=mass)
                     for n in ns]
            runs = [[run_case(c) for c in cases] for _ in range(rounds)]
            row = dict(kernel=kernel, eta=eta, mass=mass, integrator=integrator,
                       viscosity=viscosity)
            for k, n in enumerate(ns):
                row[f"l1_{n}"] = runs[0][k].get("l1", math.nan)
                for key in ("wall_time", "cpu_time"):
                    row[f"{key}_{n}"] = float(np.median([r[k][key] for r in runs]))
            rows.append(row)
    last = f"l1_{ns[-1]}"
    return dict(first=first, best=sorted(rows, key=lambda r: (not math.isfinite(r[last]), r[last])))
