"""A finite-volume Godunov solver for the 1D Euler equations of the ideal gas (docs/physics.md 17.7).

Pure numpy.  It gives the reference solutions of the scenes without an exact
solution (`shu_osher`, `blast_wave`): a method that shares nothing with SPH.

    solve(rho, v, P, grid, t_end, gamma, ends=("transmissive", "transmissive"), limiter="mc")

`grid` = (lo, hi, ncells): ncells equal cells on [lo, hi]; rho, v, P are the
initial cell values (arrays of ncells, or numbers; `cell_centres(grid)` gives
the centres to evaluate them at).  Returns a `GodunovSolution` (cell centres
x, rho, v, P, u at t_end, and the number of steps).  `snapshots(..., times,
...)` makes one run through several times and returns the state at each.

The scheme, E. F. Toro, *Riemann Solvers and Numerical Methods for Fluid
Dynamics*, 3rd ed. (Springer 2009):

* conserved variables U = (rho, rho v, E), E = P/(gamma - 1) + rho v^2/2, and
  the conservative update U_i += dt/dx (F_{i-1/2} - F_{i+1/2}) (sec. 6.2);
* MUSCL-Hancock (sec. 14.4): a piecewise-linear reconstruction of the
  primitive variables W = (rho, v, P) in each cell with limited slopes
  (the monotonised-central limiter, minmod(2a, 2b, (a + b)/2) of the two
  one-sided differences a, b, or minmod(a, b); sec. 13.8 and 14.4's
  slope-limiter version), the boundary-extrapolated states evolved by half a
  step with the cell's own fluxes, U^{L,R} += dt/(2 dx) (F(U^L) - F(U^R)),
  and the Riemann problem between neighbouring evolved states.  A cell
  whose evolved states would have rho <= 0 or P <= 0 falls back to a zero
  slope (the first-order Godunov scheme, positive under the wave-speed
  bounds below): it keeps the 123 problem positive;
* the HLLC flux (sec. 10.4: the star speed S* from the two jump conditions,
  the star states U*_K = rho_K (S_K - v_K)/(S_K - S*) (1, S*, E_K/rho_K +
  (S* - v_K)(S* + P_K/(rho_K (S_K - v_K)))), the fluxes F*_K = F_K + S_K
  (U*_K - U_K) and the choice among F_L, F*_L, F*_R, F_R by the signs of
  S_L, S*, S_R), with the wave-speed bounds S_L = min(v_L - c_L, va - d),
  S_R = max(v_R + c_R, va + d), va and d Einfeldt's Roe-averaged speed and
  signal speed (sec. 10.5.1), the choice of Batten et al. (1997, SIAM J. Sci.
  Comput. 18, 1553) that makes HLLC positively conservative;
* timestep dt = CFL dx / max_i(|v_i| + c_i), CFL = 0.8 (sec. 14.4: the scheme
  is stable for CFL <= 1 in 1D), cut so that the run ends at t_end exactly;
* ends by two ghost cells each (sec. 14.2 / 6.3.3): transmissive (copies of
  the end cell: zero gradient) or reflecting (the mirror images of the two end
  cells with v -> -v); at a reflecting end the mass and energy fluxes are set
  to 0 exactly (the wall moves no gas and does no work; HLLC gives them to
  round-off), so with two reflecting ends mass and energy are conserved to
  round-off.

As a shock-capturing scheme its L1 error on a Riemann problem falls at first
order in dx (the discontinuities), although it is second order on smooth flow.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameterError, NumericalError

__all__ = ["GodunovSolution", "cell_centres", "solve", "snapshots", "CFL", "ENDS", "LIMITERS"]

#: The Courant number of the timestep (docs/physics.md 17.7).
CFL = 0.8
ENDS = ("transmissive", "reflecting")
LIMITERS = ("mc", "minmod")
#: Steps after which a run is refused as hung (a near-zero dt).
_MAX_STEPS = 10_000_000


@dataclass(frozen=True)
class GodunovSolution:
    """The state at time t on the cell centres x of the grid [lo, hi]: rho, v, P, u = P/((gamma - 1) rho)."""

    lo: float
    hi: float
    x: np.ndarray
    rho: np.ndarray
    v: np.ndarray
    P: np.ndarray
    u: np.ndarray
    t: float
    gamma: float
    dx: float
    steps: int

    def totals(self):
        """(mass, momentum, energy) of the cells: sums of rho, rho v, E times dx."""
        E = self.P / (self.gamma - 1.0) + 0.5 * self.rho * self.v**2
        return (float(np.sum(self.rho) * self.dx), float(np.sum(self.rho * self.v) * self.dx),
                float(np.sum(E) * self.dx))


def _check_grid(grid):
    try:
        lo, hi, n = grid
        lo, hi = float(lo), float(hi)
    except (TypeError, ValueError) as exc:
        raise InvalidParameterError(f"grid must be (lo, hi, ncells), got {grid!r}") from exc
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2:
        raise InvalidParameterError(f"ncells must be an integer >= 2, got {n!r}")
    if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
        raise InvalidParameterError(f"grid needs finite lo < hi, got lo = {lo}, hi = {hi}")
    return lo, hi, int(n)


def cell_centres(grid) -> np.ndarray:
    """The centres of the ncells equal cells of grid = (lo, hi, ncells)."""
    lo, hi, n = _check_grid(grid)
    return lo + (np.arange(n) + 0.5) * ((hi - lo) / n)


def _conserved(rho, v, P, g):
    m = rho * v
    return rho, m, P / (g - 1.0) + 0.5 * m * v


def _primitive(rho, m, E, g):
    v = m / rho
    return rho, v, (g - 1.0) * (E - 0.5 * m * v)


def _flux(rho, v, P, E):
    m = rho * v
    return m, m * v + P, (E + P) * v


def _hllc(left, right, g):
    """The HLLC flux between left and right states, each (rho, v, P, E) of arrays."""
    rL, vL, pL, EL = left
    rR, vR, pR, ER = right
    cL = np.sqrt(g * pL / rL)
    cR = np.sqrt(g * pR / rR)
    # Einfeldt's Roe-averaged bounds (Toro sec. 10.5.1)
    sqL, sqR = np.sqrt(rL), np.sqrt(rR)
    wsum = sqL + sqR
    v_roe = (sqL * vL + sqR * vR) / wsum
    d = np.sqrt((sqL * cL**2 + sqR * cR**2) / wsum + 0.5 * sqL * sqR / wsum**2 * (vR - vL) ** 2)
    SL = np.minimum(vL - cL, v_roe - d)
    SR = np.maximum(vR + cR, v_roe + d)
    qL = rL * (SL - vL)  # < 0: the mass flux into the left wave, in its frame
    qR = rR * (SR - vR)  # > 0
    S_star = (pR - pL + vL * qL - vR * qR) / (qL - qR)
    # The flux is F_K + s (U*_K - U_K) on the side K of the star speed (K = L for
    # S* >= 0), with s = min(S_L, 0) or max(S_R, 0): s = 0 gives F_K itself,
    # the flux when all waves move one way.
    left_side = S_star >= 0.0
    r, v, p, E = (np.where(left_side, a, b) for a, b in ((rL, rR), (vL, vR), (pL, pR), (EL, ER)))
    q = np.where(left_side, qL, qR)
    S = np.where(left_side, SL, SR)
    s = np.where(left_side, np.minimum(SL, 0.0), np.maximum(SR, 0.0))
    F0, F1, F2 = _flux(r, v, p, E)
    m = r * v
    # S_K - S* vanishes only where s = 0 (a wave speed of 0 on the side taken): F_K there
    with np.errstate(divide="ignore", invalid="ignore"):
        fac = q / (S - S_star)  # the star density
        star = (F0 + s * (fac - r),
                F1 + s * (fac * S_star - m),
                F2 + s * (fac * (E / r + (S_star - v) * (S_star + p / q)) - E))
    direct = s == 0.0
    return tuple(np.where(direct, F, Fs) for F, Fs in zip((F0, F1, F2), star))


def _limited_slope(w, limiter):
    a = w[1:-1] - w[:-2]
    b = w[2:] - w[1:-1]
    if limiter == "mc":
        mag = np.minimum(np.minimum(2.0 * np.abs(a), 2.0 * np.abs(b)), 0.5 * np.abs(a + b))
    else:
        mag = np.minimum(np.abs(a), np.abs(b))
    return np.where(a * b > 0.0, np.copysign(mag, a), 0.0)


def _fill_ghosts(U, ends):
    """Two ghost cells at each end (U has shape (3, ncells + 4))."""
    for side, kind in zip((0, 1), ends):
        inner = (2, 3) if side == 0 else (-3, -4)  # the end cell, then its neighbour
        ghost = (1, 0) if side == 0 else (-2, -1)  # the ghost next to the end, then the outer one
        if kind == "transmissive":
            U[:, ghost[0]] = U[:, inner[0]]
            U[:, ghost[1]] = U[:, inner[0]]
        else:
            for gi, ii in zip(ghost, inner):
                U[:, gi] = U[:, ii]
                U[1, gi] = -U[1, ii]


def _step(U, dx, dt, g, ends, limiter):
    _fill_ghosts(U, ends)
    W = _primitive(U[0], U[1], U[2], g)
    slopes = [_limited_slope(w, limiter) for w in W]  # cells -1 ... n (the inner ghosts included)
    faces = []
    for sign in (-1.0, 1.0):  # the left and the right face of each cell
        Wf = [w[1:-1] + (0.5 * sign) * dw for w, dw in zip(W, slopes)]
        faces.append((Wf, _conserved(*Wf, g)))
    (WL, UL), (WR, UR) = faces
    FL = _flux(*WL, UL[2])
    FR = _flux(*WR, UR[2])
    k = 0.5 * dt / dx
    UL = [u + k * (fl - fr) for u, fl, fr in zip(UL, FL, FR)]
    UR = [u + k * (fl - fr) for u, fl, fr in zip(UR, FL, FR)]
    WL, WR = _primitive(*UL, g), _primitive(*UR, g)
    bad = ~((WL[0] > 0.0) & (WL[2] > 0.0) & (WR[0] > 0.0) & (WR[2] > 0.0))
    if np.any(bad):  # first order where the evolved states are not physical
        Wc = [w[1:-1] for w in W]
        Uc = [u[1:-1] for u in U]
        WL, WR = ([np.where(bad, c, w) for c, w in zip(Wc, Wk)] for Wk in (WL, WR))
        UL, UR = ([np.where(bad, c, u) for c, u in zip(Uc, Uk)] for Uk in (UL, UR))
    # interface j + 1/2 (j = -1 ... n - 1): the right face of cell j, the left face of cell j + 1
    F = np.array(_hllc([w[:-1] for w in WR] + [UR[2][:-1]], [w[1:] for w in WL] + [UL[2][1:]], g))
    for i, kind in ((0, ends[0]), (-1, ends[1])):
        if kind == "reflecting":
            F[0, i] = 0.0
            F[2, i] = 0.0
    U[:, 2:-2] -= (dt / dx) * (F[:, 1:] - F[:, :-1])


def _initial(name, q, n):
    a = np.asarray(q, dtype=float)
    if a.ndim == 0:
        a = np.full(n, float(a))
    if a.shape != (n,):
        raise InvalidParameterError(f"{name} must be a number or an array of the {n} cells, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InvalidParameterError(f"{name} has non-finite values (first at cell {int(np.argmin(np.isfinite(a)))})")
    return a.copy()


def solve(rho, v, P, grid, t_end, gamma, ends=("transmissive", "transmissive"),
          limiter="mc") -> GodunovSolution:
    """Run the MUSCL-Hancock/HLLC scheme (module header) from the cell values rho, v, P to t_end.

    grid: (lo, hi, ncells).  ends: (left, right), each "transmissive" or
    "reflecting".  limiter: "mc" (monotonised central) or "minmod".
    Raises InvalidParameterError for bad input, NumericalError if the state
    stops being physical (rho or P not positive and finite).
    """
    return snapshots(rho, v, P, grid, [t_end], gamma, ends=ends, limiter=limiter)[0]


def snapshots(rho, v, P, grid, times, gamma, ends=("transmissive", "transmissive"),
              limiter="mc") -> list:
    """One run through the non-decreasing `times`, the state at each (a list of GodunovSolution).

    The steps are cut to land on each time (as SPH's dumps are), so a
    snapshot differs from `solve` to the same time by the truncation error
    only.  Arguments and errors as for `solve`.
    """
    lo, hi, n = _check_grid(grid)
    g = float(gamma)
    if not (math.isfinite(g) and g > 1.0):
        raise InvalidParameterError(f"gamma must be a finite number > 1, got {gamma!r}")
    times = [float(t) for t in times]
    if not times or not all(math.isfinite(t) and t >= 0.0 for t in times) or \
            any(b < a for a, b in zip(times, times[1:])):
        raise InvalidParameterError(f"times must be finite, >= 0 and non-decreasing, got {times!r}")
    ends = tuple(ends)
    if len(ends) != 2 or any(e not in ENDS for e in ends):
        raise InvalidParameterError(f"ends must be two of {ENDS}, got {ends!r}")
    if limiter not in LIMITERS:
        raise InvalidParameterError(f"limiter must be one of {LIMITERS}, got {limiter!r}")
    rho, v, P = (_initial(name, q, n) for name, q in (("rho", rho), ("v", v), ("P", P)))
    for name, q in (("rho", rho), ("P", P)):
        if np.any(q <= 0.0):
            i = int(np.argmax(q <= 0.0))
            raise InvalidParameterError(f"{name} must be > 0 in every cell, got {q[i]} in cell {i}")
    dx = (hi - lo) / n
    x = cell_centres((lo, hi, n))
    U = np.zeros((3, n + 4))
    U[:, 2:-2] = _conserved(rho, v, P, g)
    t, steps, out = 0.0, 0, []
    for t_out in times:
        while t < t_out:
            r, vv, p = _primitive(*U[:, 2:-2], g)
            if not (np.all(r > 0.0) and np.all(p > 0.0) and np.all(np.isfinite(vv))):
                i = int(np.argmax(~((r > 0.0) & (p > 0.0) & np.isfinite(vv))))
                raise NumericalError(f"Godunov solver: cell {i} unphysical at t = {t:.6g} "
                                     f"(rho = {r[i]:.6g}, P = {p[i]:.6g})", quantity="rho", value=float(r[i]))
            speed = float(np.max(np.abs(vv) + np.sqrt(g * p / r)))
            dt = min(CFL * dx / speed, t_out - t)
            _step(U, dx, dt, g, ends, limiter)
            steps += 1
            t = t_out if dt == t_out - t else t + dt
            if steps > _MAX_STEPS:
                raise NumericalError(f"Godunov solver: more than {_MAX_STEPS} steps (dt = {dt:.3g})",
                                     quantity="dt", value=dt)
        r, vv, p = _primitive(*U[:, 2:-2].copy(), g)  # a copy: U's rows are updated in place
        out.append(GodunovSolution(lo=lo, hi=hi, x=x, rho=r, v=vv, P=p, u=p / ((g - 1.0) * r), t=t_out, gamma=g, dx=dx,
                                   steps=steps))
    return out
