"""Colliding streams (docs/physics.md 17.2): the shock jump conditions.

Two equal streams meeting at x = 0 are the symmetric Riemann problem (rho0, +v0, P0) | (rho0, -v0,
P0): by symmetry the gas between the two shocks is at rest.  Seen from the upstream gas, the
plateau is a piston moving at v0 into gas at rest, and the Rankine-Hugoniot conditions (Toro 2009
sec. 3.1.3; mass and momentum fluxes continuous across the shock, plus the energy flux for the
ideal gas) give
* isothermal (P = c^2 rho): mass rho0 (v0 + s) = rho1 s and momentum give (v0 + s) s = c^2, i.e.
  s = (sqrt(v0^2 + 4 c^2) - v0)/2 and rho1 = rho0 (v0 + s)/s  (for v0 = c: rho1/rho0 =
  (3 + sqrt 5)/2);
* ideal gas: the shock speed D relative to the upstream gas solves
  D^2 - (gamma+1) v0 D/2 - c0^2 = 0 (mass, momentum and energy combined), so
  D = (gamma+1) v0/4 + sqrt(((gamma+1) v0/4)^2 + c0^2), rho1 = rho0 D/(D - v0),
  P1 = P0 + rho0 D v0 and the lab-frame shock speed is s = D - v0.
Both assume infinite streams: in a box with reflective walls a rarefaction runs inward from each
wall at v0 + c0, see `CollidingStreamsSolution.wall_signal_speed`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameterError
from .ideal import check_gamma
from .sampling import Profiles


@dataclass(frozen=True)
class CollidingStreamsSolution(Profiles):
    """Two symmetric streams colliding at x = 0 (exact, infinite streams).

    Arrays (shape of x): rho, v, P, u.  For |x| <= shock_speed t (t > 0) the
    plateau (rho_plateau, v = 0, P_plateau); outside, the upstream state
    (rho0, +v0 for x < 0, -v0 for x > 0, P0).  At t = 0 the initial streams
    (v = 0 at x == 0 exactly, as in the scene).

    Ideal gas: u = P/((gamma-1) rho).  Isothermal: the internal energy is not
    evolved, so u is the constant `u0` passed in (nan if None).

    shock_speed: lab-frame speed of the right-moving shock (> 0; the left one
    moves at -shock_speed).  sound_speed: upstream c0.  wall_signal_speed =
    v0 + c0: in a box with reflective walls the gas leaves each wall and a
    rarefaction head runs inward at this speed, so the exact solution holds
    only farther than wall_signal_speed * t from the walls (use it as the
    `margin` of `interior`).
    """

    isothermal: bool
    gamma: float | None
    rho0: float
    v0: float
    P0: float
    shock_speed: float
    rho_plateau: float
    P_plateau: float
    u_plateau: float
    sound_speed: float
    wall_signal_speed: float

    @property
    def shock_position(self) -> float:
        """Position of the right-moving shock at time t (the left one is at minus this)."""
        return self.shock_speed * self.t


def colliding_streams(x, t, rho0, v0, P0, gamma=None, u0=None) -> CollidingStreamsSolution:
    """Exact solution of the colliding-streams scene (see the module header).

    gamma=None: isothermal, c^2 = P0/rho0, u = u0 everywhere (nan if u0 is
    None).  Otherwise ideal gas with that gamma (u0 is then ignored); P0 = 0
    is Noh's cold gas (see `noh`).
    v0 >= 0 is the speed of each stream towards x = 0 (v0 = 0 gives the
    zero-amplitude limit: an acoustic wave at c0 and no jump).
    """
    rho0, v0, P0 = float(rho0), float(v0), float(P0)
    t = float(t)
    for name, q in (("rho0", rho0), ("v0", v0), ("P0", P0), ("t", t)):
        if not math.isfinite(q):
            raise InvalidParameterError(f"{name} = {q} is not finite")
    if rho0 <= 0.0 or P0 < 0.0 or (P0 == 0.0 and gamma is None):
        raise InvalidParameterError(f"need rho0 > 0 and P0 > 0 (P0 >= 0 for the ideal gas: Noh's cold gas), "
                                    f"got rho0 = {rho0}, P0 = {P0}")
    if v0 < 0.0:
        raise InvalidParameterError(
            f"v0 = {v0} < 0: the streams move apart (rarefactions, not shocks); use riemann()"
        )
    if t < 0.0:
        raise InvalidParameterError(f"t must be >= 0, got {t}")
    xa = np.asarray(x, dtype=float)
    if not np.all(np.isfinite(xa)):
        raise InvalidParameterError("x contains non-finite positions")

    if gamma is None:
        c2 = P0 / rho0
        c0 = math.sqrt(c2)
        s = 0.5 * (math.sqrt(v0 * v0 + 4.0 * c2) - v0)
        rho1 = rho0 * (v0 + s) / s
        P1 = c2 * rho1
        u_up = math.nan if u0 is None else float(u0)
        u1 = u_up
        g = None
    else:
        g = check_gamma(gamma)
        if P0 == 0.0 and v0 == 0.0:
            raise InvalidParameterError("cold gas at rest (P0 = 0, v0 = 0): no shock, nothing to solve")
        c0 = math.sqrt(g * P0 / rho0)
        a = 0.25 * (g + 1.0) * v0
        D = a + math.sqrt(a * a + c0 * c0)  # shock speed relative to upstream gas
        s = D - v0
        rho1 = rho0 * D / s
        P1 = P0 + rho0 * D * v0
        u_up = P0 / ((g - 1.0) * rho0)
        u1 = P1 / ((g - 1.0) * rho1)

    rho = np.full(xa.shape, rho0)
    P = np.full(xa.shape, P0)
    u = np.full(xa.shape, u_up)
    v = np.where(xa < 0.0, v0, -v0)
    if t == 0.0:
        v[xa == 0.0] = 0.0
    else:
        plateau = np.abs(xa) <= s * t
        rho[plateau] = rho1
        P[plateau] = P1
        u[plateau] = u1
        v[plateau] = 0.0
    v = v.astype(float) + 0.0  # no negative zeros
    return CollidingStreamsSolution(
        x=xa, t=t, rho=rho, v=v, P=P, u=u, isothermal=gamma is None, gamma=g,
        rho0=rho0, v0=v0, P0=P0, shock_speed=s, rho_plateau=rho1, P_plateau=P1,
        u_plateau=u1, sound_speed=c0, wall_signal_speed=v0 + c0,
    )
