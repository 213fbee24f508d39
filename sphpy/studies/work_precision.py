"""The work-precision study and the front: error against cost, and who wins at each accuracy.

`work_precision_cases` are the runs of figures/work_precision.png; `pareto_front` and
`front_winners` read any sweep table (`sphpy.studies.sweeps.read_table`).
"""

from __future__ import annotations

import math

from ..engine.simulation import INTEGRATORS
from .classification import OSCILLATING, STABLE
from .runs import case
from .sweeps import RESULTS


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


#: The classes of a sweep row that ran to its end time (their errors are the end state's).
COMPLETED = (STABLE, OSCILLATING)


def varying_names(rows, exclude=()):
    """The parameter columns of sweep rows (`sphpy.studies.sweeps.read_table`) whose
    value is not the same in every row, in column order, except `exclude`."""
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
