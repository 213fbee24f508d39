"""Exact solution of the Riemann problem for the isothermal gas (docs/physics.md 17.5).

Pure numpy; `sphpy.exact.isothermal_riemann` is this module's `isothermal_riemann`.

With P = c^2 rho (c the isothermal sound speed) the Euler equations lose their
energy equation: a Riemann problem has two waves (each a shock or a
rarefaction) around one star state (rho*, v*), and no contact.  Toro (2009),
chapter 3 (sec. 3.1.3 Rankine-Hugoniot conditions, sec. 3.1.4 rarefactions
and Riemann invariants) and chapter 4's construction of the pressure function
(eqs. 4.5-4.9), written here for P = c^2 rho:

* across a shock of side K (rho* > rho_K), mass and momentum fluxes continuous
  in the shock's frame give the mass flux through it m = c sqrt(rho_K rho*),
  so v* = v_K -+ c (rho*/rho_K - 1)/sqrt(rho*/rho_K) (- for K = L, + for R)
  and the shock moves at S_L = v_L - c sqrt(rho*/rho_L),
  S_R = v_R + c sqrt(rho*/rho_R) (the same speed as mass conservation's
  (rho* v* - rho_K v_K)/(rho* - rho_K), without its cancellation for weak shocks);
* across a rarefaction (rho* <= rho_K) the Riemann invariant v +- c ln rho is
  constant: v* = v_K -+ c ln(rho*/rho_K); the left fan spans
  v_L - c <= (x - x0)/t <= v* - c, inside it v = (x - x0)/t + c and
  rho = rho_L exp((v_L - v)/c); the right fan mirrors it.

In z_K = ln(rho*/rho_K) both forms are f_K = c g(z_K), with g(z) = z for
z <= 0 and 2 sinh(z/2) beyond: g is increasing, convex, g' >= 1, and g and its
first two derivatives are continuous at 0.  The star density solves
F(y) = f_L + f_R + v_R - v_L = 0 in y = ln rho*: F is increasing and convex
with F' >= 2c.  Since g(z) = max(z, 2 sinh(z/2)), F is at least both its
two-rarefaction form (linear in y, root y_rr = (ln rho_L + ln rho_R)/2 -
(v_R - v_L)/(2c)) and its two-shock form (root y_ss = 2 ln a, a the positive
root of a^2 (1/s_L + 1/s_R) - a (v_L - v_R)/c - (s_L + s_R) = 0, s_K =
sqrt(rho_K)), so both roots lie right of (or on) F's, and Newton's method
starts from the smaller.  From the right of the root a convex increasing F's
Newton iterates decrease monotonically to it: [root, iterate] is a bracket
that shrinks at every step, and a step that would leave it (a step >= 0) can
only be round-off and ends the iteration.  No vacuum forms for finite
velocities (ln rho* is finite).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameterError, NumericalError
from .sampling import WavePositions, sample_points

__all__ = ["IsothermalRiemannSolution", "isothermal_riemann", "isothermal_star_state"]

#: Newton stops when a step in ln rho* is below this (a relative change of rho*).
LNRHO_TOL = 1e-14
_MAX_ITER = 200


@dataclass(frozen=True)
class IsothermalRiemannSolution(WavePositions):
    """The isothermal Riemann solution sampled at x, t (arrays of x's shape: rho, v, P).

    Star state: rho_star, v_star (P_star = cs^2 rho_star).  left_wave /
    right_wave: 'shock' or 'rarefaction'.  A shock's head and tail speeds are
    both the shock speed; a rarefaction's head faces the undisturbed state and
    its tail the star state.  `position(speed)` is x0 + speed t.
    """

    x: np.ndarray
    t: float
    rho: np.ndarray
    v: np.ndarray
    P: np.ndarray
    cs: float
    x0: float
    rho_star: float
    v_star: float
    left_wave: str
    right_wave: str
    left_head_speed: float
    left_tail_speed: float
    right_tail_speed: float
    right_head_speed: float
    iterations: int

    @property
    def P_star(self) -> float:
        return self.cs**2 * self.rho_star



def _g(z):
    """The wave function g(z) and g'(z) (module header)."""
    if z <= 0.0:
        return z, 1.0
    return 2.0 * math.sinh(0.5 * z), math.cosh(0.5 * z)


def _check_state(name, state):
    try:
        rho, v = (float(q) for q in state)
    except (TypeError, ValueError) as exc:
        raise InvalidParameterError(f"{name} must be a (rho, v) pair of numbers, got {state!r}") from exc
    if not (math.isfinite(rho) and math.isfinite(v)):
        raise InvalidParameterError(f"{name} state ({rho}, {v}) is not finite")
    if rho <= 0.0:
        raise InvalidParameterError(f"{name} rho = {rho} must be > 0")
    return rho, v


def _check_cs(cs):
    cs = float(cs)
    if not (math.isfinite(cs) and cs > 0.0):
        raise InvalidParameterError(f"cs must be a finite number > 0, got {cs}")
    return cs


def _solve_ln_rho_star(L, R, c):
    """Newton on F(y) = c g(y - ln rho_L) + c g(y - ln rho_R) + v_R - v_L; returns (y*, iterations)."""
    (rhoL, vL), (rhoR, vR) = L, R
    yL, yR = math.log(rhoL), math.log(rhoR)
    dv = vR - vL
    y_rr = 0.5 * (yL + yR) - 0.5 * dv / c
    sL, sR = math.sqrt(rhoL), math.sqrt(rhoR)
    A, B, D = 1.0 / sL + 1.0 / sR, sL + sR, -dv / c
    root = math.sqrt(D * D + 4.0 * A * B)
    a = (D + root) / (2.0 * A) if D >= 0.0 else 2.0 * B / (root - D)  # the form without cancellation
    y = min(y_rr, 2.0 * math.log(a))  # both never left of the root (module header)
    for it in range(1, _MAX_ITER + 1):
        gl, dl = _g(y - yL)
        gr, dr = _g(y - yR)
        F = c * (gl + gr) + dv
        step = -F / (c * (dl + dr))
        if not step < 0.0:  # F(y) <= 0: the root, up to round-off
            return y, it
        y += step
        if -step <= LNRHO_TOL:
            return y, it
    raise NumericalError(f"isothermal Riemann solver: rho* did not converge in {_MAX_ITER} iterations",
                         quantity="rho_star", value=math.exp(y))


def isothermal_star_state(left, right, cs) -> dict:
    """rho*, v* and the two waves' kinds and speeds, without sampling (a dict)."""
    L, R, c = _check_state("left", left), _check_state("right", right), _check_cs(cs)
    return _structure(L, R, c)


def _structure(L, R, c):
    (rhoL, vL), (rhoR, vR) = L, R
    y, it = _solve_ln_rho_star(L, R, c)
    rho = math.exp(y)
    gl, _ = _g(y - math.log(rhoL))
    gr, _ = _g(y - math.log(rhoR))
    v = 0.5 * (vL + vR) + 0.5 * c * (gr - gl)  # the two sides' v*, averaged (Toro eq. 4.9's form)
    out = dict(rho_star=rho, v_star=v, iterations=it)
    if rho > rhoL:
        s = vL - c * math.sqrt(rho / rhoL)
        out.update(left_wave="shock", left_head_speed=s, left_tail_speed=s)
    else:
        out.update(left_wave="rarefaction", left_head_speed=vL - c, left_tail_speed=v - c)
    if rho > rhoR:
        s = vR + c * math.sqrt(rho / rhoR)
        out.update(right_wave="shock", right_head_speed=s, right_tail_speed=s)
    else:
        out.update(right_wave="rarefaction", right_head_speed=vR + c, right_tail_speed=v + c)
    return out


def isothermal_riemann(x, t, left, right, cs, x0=0.0) -> IsothermalRiemannSolution:
    """The isothermal Riemann problem (left = (rho, v) for x < x0, right for x > x0) at x, t.

    cs: the isothermal sound speed (P = cs^2 rho).  At t = 0 the initial
    discontinuity (x < x0 left, else right).  For t > 0 a point exactly on a
    shock gets the undisturbed state, on a fan edge the adjacent constant state.
    """
    L, R, c = _check_state("left", left), _check_state("right", right), _check_cs(cs)
    xa, t, x0 = sample_points(x, t, x0)
    info = _structure(L, R, c)
    (rhoL, vL), (rhoR, vR) = L, R
    if t == 0.0:
        left_side = xa < x0
        rho = np.where(left_side, rhoL, rhoR)
        v = np.where(left_side, vL, vR)
    else:
        S = (xa - x0) / t
        rho = np.full(xa.shape, info["rho_star"])
        v = np.full(xa.shape, info["v_star"])
        head, tail = info["left_head_speed"], info["left_tail_speed"]
        outside = S <= head
        rho[outside], v[outside] = rhoL, vL
        fan = (S > head) & (S < tail)
        v[fan] = S[fan] + c
        rho[fan] = rhoL * np.exp((vL - v[fan]) / c)
        head, tail = info["right_head_speed"], info["right_tail_speed"]
        outside = S >= head
        rho[outside], v[outside] = rhoR, vR
        fan = (S > tail) & (S < head)
        v[fan] = S[fan] - c
        rho[fan] = rhoR * np.exp((v[fan] - vR) / c)
    return IsothermalRiemannSolution(x=xa, t=t, rho=rho, v=v + 0.0, P=c * c * rho, cs=c, x0=x0, **info)
