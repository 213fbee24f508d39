"""The equations of state of the numpy twin (csrc/sph_eos.c; docs/physics.md section 5):
isothermal P = cs^2 rho, c = cs; ideal gas P = (gamma-1) rho u, c = sqrt(gamma P/rho)."""

import numpy as np

EOS_NAMES = ("isothermal", "ideal")


def pressure(sim):
    """P and c of every particle from rho (and u, for the ideal gas)."""
    if sim.eos == "isothermal":
        sim.P = sim.cs * sim.cs * sim.rho
        sim.c = np.full(sim.n, sim.cs)
    else:
        sim.P = (sim.gamma - 1.0) * sim.rho * sim.u
        with np.errstate(invalid="ignore"):
            sim.c = np.sqrt(sim.gamma * sim.P / sim.rho)
