"""The density-estimation timing of the report's Figure 2: seconds per density estimate against N,
fixed and variable h, for both engines and the binary (`build/SPH -T`).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
import time
import warnings

import numpy as np

from ..engine.simulation import Simulation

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
        sim = Simulation("shock_tube", n=n, eos="ideal", engine=engine,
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
