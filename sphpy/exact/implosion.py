"""Noh's planar implosion (docs/physics.md 17.6).

The colliding streams of cold gas (P0 = 0): the ideal-gas formulas of `streams` with c0 = 0 give
D = (gamma+1) v0/2, s = (gamma-1) v0/2, rho1 = rho0 (gamma+1)/(gamma-1) and
P1 = rho0 v0^2 (gamma+1)/2.
"""

from __future__ import annotations

import math

from ..errors import InvalidParameterError
from .streams import CollidingStreamsSolution, colliding_streams


def noh(x, t, gamma=5.0 / 3.0, v0=1.0, rho0=1.0) -> CollidingStreamsSolution:
    """Noh's planar problem (docs/physics.md 17.6): cold gas (P = 0) colliding at +-v0.

    The colliding streams with P0 = 0: shocks at +-v0 (gamma - 1) t/2, behind
    them rho0 (gamma + 1)/(gamma - 1), v = 0, P = rho0 v0^2 (gamma + 1)/2 and
    u = v0^2/2.  wall_signal_speed = v0: in a box the free surfaces left by
    the gas are at |x| = L/2 - v0 t.
    """
    v0 = float(v0)
    if not (math.isfinite(v0) and v0 > 0.0):
        raise InvalidParameterError(f"Noh's problem needs v0 > 0, got {v0}")
    return colliding_streams(x, t, rho0, v0, 0.0, gamma=gamma)
