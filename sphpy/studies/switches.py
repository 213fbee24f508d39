"""The measurements of the leapfrog and viscosity-switch issue (docs/physics.md 7.2-7.4,
11.3-11.4): Sod for every integrator x switch, the damping of a linear sound wave, and a search for
the best configuration.  Run them with scripts/switch_study.py (one thread: OMP_NUM_THREADS=1).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..engine.simulation import INTEGRATORS, VISCOSITIES, Simulation
from ..errors import InvalidParameterError
from .kernels import KERNEL_NAMES
from .runs import case, run_case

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
    viscosities = viscosities or tuple(VISCOSITIES)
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
    sim = Simulation("sound_wave", n=n, eos="ideal", integrator=integrator,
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
    viscosities = viscosities or tuple(VISCOSITIES)
    first = []
    for kernel in kernels:
        for eta in etas:
            for mass in masses:
                for viscosity in viscosities:
                    try:
                        r = run_case(sod_case(ns[0], "leapfrog", viscosity, kernel=kernel,
                                              eta=eta, mass=mass))
                    except InvalidParameterError:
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
