"""One run of a study and the parallel map over runs.

Everything here returns plain data (dicts of numbers, strings and numpy arrays, picklable so that
the runs can be spread over worker processes); `sphpy.pictures` draws it.  Nothing here plots.

A case (`case`) is a run description with the report's defaults filled in; `run_case` runs one
`Simulation`, timed, with the run's own failure detection: a `NumericalError` (or
subclass) raised by the engine is caught and recorded (class, quantity, particle, time, value,
message), and the state the engine kept (rolled back to the last good step) is checked to be
finite.  Any other exception is a bug and is recorded as "crash".  The diagnostics against the
exact solution and the classification rules are in `sphpy.studies.classification`.
"""

from __future__ import annotations

import math
import time
import warnings

import numpy as np

from .. import exact
from ..engine import twin
from ..engine.simulation import Simulation
from ..errors import NumericalError
from .classification import contact_blip, exact_state, excess_tv, window_mask

SCENE_DEFAULTS = {
    # the report's runs (docs/physics.md section 14)
    "shock_tube": dict(width=1.0, until=0.2, eos="ideal"),
    "colliding_streams": dict(width=15.0, until=1.0, eos="ideal"),
}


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
    """The `Simulation` keywords of a case (its step limit included)."""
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
    """The `Simulation` of a case (warnings about N not divisible by 9 off)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return Simulation(c["scene"], **simulation_kwargs(c))


def sweep_cell(c):
    """A case as a cell of a sweep (`sphpy.studies.sweeps`): scene, end time and the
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
    except NumericalError as e:  # pragma: no cover - no scene fails at t = 0
        out.update(status="failed", error=error_info(e), wall_time=time.perf_counter() - t0)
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
    except NumericalError as e:
        out.update(status="failed", error=error_info(e))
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


def error_info(e):
    return dict(cls=type(e).__name__, quantity=e.quantity, particle=e.particle, t=e.t,
                value=e.value, message=str(e), numerical=isinstance(e, NumericalError))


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


def run_cost(c):
    """Rough relative cost of a run (for load balancing): steps x N x stages."""
    stages = 2 if c["integrator"] == "rk2" else 1
    per = 25.0 if c["engine"] == "python" else 1.0
    support = twin.KERNELS[c.get("kernel", "cubic_spline")].support / 2.0  # neighbours per step
    return (c["until"] / c["width"] * c["n"] ** 2 / c["cfl"] * stages * per * support
            * max(1, c.get("repeat_for", 0) * 10))


def fit_order(ns, errs):
    """Least-squares p, C of log err = log C - p log N."""
    ns, errs = np.asarray(ns, float), np.asarray(errs, float)
    ok = np.isfinite(errs) & (errs > 0)
    if ok.sum() < 2:
        return math.nan, math.nan
    slope, intercept = np.polyfit(np.log(ns[ok]), np.log(errs[ok]), 1)
    return float(-slope), float(math.exp(intercept))
