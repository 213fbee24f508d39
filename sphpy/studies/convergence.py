"""Error against a scene's solution as a function of N, and its fitted order.

    >>> result = convergence("shock_tube", [225, 450, 900, 1800], gamma=1.4, eta=1.2)
    >>> result.order, result.errors
    >>> convergence("toro3", [200, 400, 800]).order      # at toro3's end time

The solutions are those of `sphpy.exact.solution` (docs/physics.md 17.8):
exact, linear (the sound wave) or a Godunov reference (Shu-Osher, the blast
wave), each compared inside its window.  The report's two scenes keep the
report's set-up: the ideal gas unless `eos` is given, t = 0.2 (before
Sod's waves reach the walls), and the window |x| < 0.4 L (`studies.WINDOW`).
"""

import time
from dataclasses import dataclass

import numpy as np

from .. import exact
from ..engine.simulation import Simulation, scene_defaults
from ..errors import InvalidParameterError
from .classification import WINDOW
from .runs import fit_order
from .scenes import scene_solution

# The report's scenes, compared as the accuracy targets compare them.
_REPORT_SCENES = ("shock_tube", "colliding_streams")
_REPORT_TIME = 0.2


@dataclass(frozen=True)
class Convergence:
    """`errors[k]` is the `norm` of the density error of run k (N = ns[k]),
    over particles inside `window`; `order` is the least-squares slope p of
    log(error) = c - p log(N); `wall_times` in seconds."""

    scene: str
    ns: np.ndarray
    errors: np.ndarray
    wall_times: np.ndarray
    steps: np.ndarray
    order: float
    norm: str
    t: float
    window: tuple


def convergence(scene, ns, t=None, window=None, norm="l1", **params):
    """Run `scene` to time `t` for every N in `ns` (other parameters as for
    `Simulation`) and fit the order of the density error.  t: the scene's
    end time unless given (0.2 for the report's scenes); window: the solution's
    (|x| < 0.4 L for the report's scenes) unless given."""
    if norm not in ("l1", "l2", "linf"):
        raise InvalidParameterError(f"invalid norm={norm!r}: must be l1, l2 or linf")
    ns = np.asarray(ns, dtype=int)
    if ns.ndim != 1 or ns.size < 2:
        raise InvalidParameterError("ns must list at least two particle numbers")
    defaults = scene_defaults(scene)  # also refuses an unknown scene
    report = scene in _REPORT_SCENES
    if report:
        params.setdefault("eos", "ideal")
    if t is None:
        t = _REPORT_TIME if report else defaults["end_time"]
    if window is None and report:
        half = WINDOW * (params.get("width") or defaults["width"])
        window = (-half, half)
    errors, times, steps = [], [], []
    for n in ns:
        sim = Simulation(scene, n=int(n), **params)
        start = time.perf_counter()
        sim.run(t)
        times.append(time.perf_counter() - start)
        steps.append(sim.steps)
        solution = scene_solution(scene, sim)
        if not solution:
            raise InvalidParameterError(f"no solution to compare with: {solution.reason}")
        window = solution.window if window is None else window
        errors.append(getattr(exact, norm)(sim.rho, solution.rho, exact.window(sim.x, *window)))
    errors = np.array(errors)
    order, _ = fit_order(ns, errors)
    return Convergence(scene, ns, errors, np.array(times), np.array(steps), order, norm,
                       float(t), tuple(window))
