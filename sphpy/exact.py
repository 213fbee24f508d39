"""Exact solutions for the 1D test scenes and the error norms used against them.

Pure numpy; no compiled code and no scipy.

Exact Riemann solver for the ideal gas (`riemann`, `sod`)
    E. F. Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*,
    3rd ed. (Springer 2009), chapter 4:
    * pressure function f(p) = f_L(p) + f_R(p) + (u_R - u_L), with f_K the
      shock branch (p > p_K) or the rarefaction branch (p <= p_K), eqs. 4.6-4.8;
      its derivative, eq. 4.37;
    * star velocity u* = (u_L + u_R)/2 + (f_R(p*) - f_L(p*))/2, eq. 4.9;
    * pressure positivity condition (no vacuum is generated iff
      2 c_L/(gamma-1) + 2 c_R/(gamma-1) > u_R - u_L), eq. 4.40;
    * Newton iteration and its relative-change stopping test, eqs. 4.44-4.45,
      started from the adaptive choice among the two-rarefaction (4.46),
      primitive-variable (4.47) and two-shock (4.48) guesses.  Here the Newton
      iteration is safeguarded: f(0) < 0 when no vacuum forms and an upper
      end with f > 0 is found by doubling, so the root stays bracketed; f is
      increasing, concave in p (Toro sec. 4.3.1) and convex in ln p (true of
      each branch of f_K: p f' + p^2 f'' > 0), so Newton steps in ln p from
      above the root and in p from below it never cross the root; the
      iteration takes the ln p step (the p step from below when the ln p step
      would leave the bracket), with a bisection as a last resort against
      round-off;
    * star densities, shock speeds, rarefaction head/tail speeds and the
      state inside a fan, sec. 4.4 (e.g. eq. 4.50 density behind a left
      shock, eq. 4.56 the left fan; the right-wave formulas are the mirror
      images given in the same section);
    * sampling at S = (x - x0)/t, sec. 4.5 and Figs. 4.14 (left of the
      contact) and 4.15 (right of the contact);
    * vacuum: right vacuum, left vacuum and vacuum generation, sec. 4.6.

Colliding streams (`colliding_streams`)
    Two equal streams meeting at x = 0 are the symmetric Riemann problem
    (rho0, +v0, P0) | (rho0, -v0, P0): by symmetry the gas between the two
    shocks is at rest.  Seen from the upstream gas, the plateau is a piston
    moving at v0 into gas at rest, and the Rankine-Hugoniot conditions (Toro
    sec. 3.1.3; mass and momentum fluxes continuous across the shock, plus the
    energy flux for the ideal gas) give
    * isothermal (P = c^2 rho): mass rho0 (v0 + s) = rho1 s and momentum give
      (v0 + s) s = c^2, i.e. s = (sqrt(v0^2 + 4 c^2) - v0)/2 and
      rho1 = rho0 (v0 + s)/s  (for v0 = c: rho1/rho0 = (3 + sqrt 5)/2);
    * ideal gas: the shock speed D relative to the upstream gas solves
      D^2 - (gamma+1) v0 D/2 - c0^2 = 0 (mass, momentum and energy combined),
      so D = (gamma+1) v0/4 + sqrt(((gamma+1) v0/4)^2 + c0^2),
      rho1 = rho0 D/(D - v0), P1 = P0 + rho0 D v0 and the lab-frame shock
      speed is s = D - v0.
    Both assume infinite streams: in a box with reflective walls a
    rarefaction runs inward from each wall at v0 + c0, see
    `CollidingStreamsSolution.wall_signal_speed`.

Isothermal Riemann problem (`isothermal_riemann`, docs/physics.md 17.5)
    In sphpy/exact_isothermal.py (its header gives the equations).

Noh's planar problem (`noh`, 17.6)
    The colliding streams of cold gas (P0 = 0): the ideal-gas formulas above
    with c0 = 0 give D = (gamma+1) v0/2, s = (gamma-1) v0/2, rho1 =
    rho0 (gamma+1)/(gamma-1) and P1 = rho0 v0^2 (gamma+1)/2.

Linear sound wave (`sound_wave`, 14.5 and 17.4)
    rho = 1 + A sin k(x - ct), v = A c sin k(x - ct), to first order in A.

A scene's solution (`solution`, `SCENES`, `reference`, 17.8)
    `SCENES` holds each scene's defaults, states and window, written from
    physics.md 14.6-14.12; `solution(scene, x, t, **params)` picks the exact
    solution, the linear wave or the Godunov reference (sphpy/godunov.py,
    17.7; cached in-process, `reference`) and the comparison window.

Error norms (`errors`, `l1`, `l2`, `linf`, `window`, `interior`)
    Per-entry (per-particle) means: L1 = mean |d|, L2 = sqrt(mean d^2),
    Linf = max |d|, over an optional boolean mask.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from ._waves import WavePositions, sample_points
from .errors import InvalidParameterError, NumericalError

__all__ = [
    "RiemannSolution",
    "CollidingStreamsSolution",
    "IsothermalRiemannSolution",
    "SoundWaveSolution",
    "SceneSolution",
    "NoSolution",
    "SCENES",
    "isothermal_riemann",
    "isothermal_star_state",
    "noh",
    "sound_wave",
    "solution",
    "solutions",
    "reference",
    "references",
    "riemann",
    "sod",
    "star_state",
    "colliding_streams",
    "l1",
    "l2",
    "linf",
    "errors",
    "window",
    "interior",
    "PSTAR_RTOL",
]

#: Relative change of p* between Newton iterates at which the iteration stops
#: (Toro's CHA test, eq. 4.45).  The brief asks for 1e-14; quadratic
#: convergence makes the converged p* exact to round-off.
PSTAR_RTOL = 1e-14
#: p* below this fraction of max(p_L, p_R) is returned as 0 (see _solve_pstar).
_P_TINY = 1e-290
_MAX_ITER = 200


# --------------------------------------------------------------------------
# Riemann problem
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class Profiles:
    """A solution sampled at positions x, time t: the arrays rho, v, P, u (x's shape)."""

    x: np.ndarray
    t: float
    rho: np.ndarray
    v: np.ndarray
    P: np.ndarray
    u: np.ndarray


@dataclass(frozen=True)
class RiemannSolution(WavePositions, Profiles):
    """Exact solution of an ideal-gas Riemann problem sampled at x, t.

    Arrays (the shape of x): rho, v, P, u (u = P/((gamma-1) rho), 0 in vacuum;
    v and P are 0 in vacuum too).

    Star region: p_star, v_star, rho_star_left, rho_star_right.  When a vacuum
    forms or one initial state is vacuum there is no star region:
    p_star = rho_star_* = 0 and v_star = nan.

    Waves: left_wave / right_wave are 'shock', 'rarefaction' or 'none' (no
    wave on the side of a vacuum initial state).  For a shock, head and tail
    speed are both the shock speed; for a rarefaction the head faces the
    undisturbed state and the tail faces the contact (or the vacuum, whose
    front then is the tail).  Speeds are nan where a wave does not exist.
    contact_speed = v_star (nan when there is no contact).  vacuum_left_speed /
    vacuum_right_speed bound the vacuum region (-inf / +inf for a vacuum
    initial state; nan when there is no vacuum).  Positions at time t:
    `position(speed)` = x0 + speed t.
    """

    gamma: float
    x0: float
    p_star: float
    v_star: float
    rho_star_left: float
    rho_star_right: float
    left_wave: str
    right_wave: str
    left_head_speed: float
    left_tail_speed: float
    right_tail_speed: float
    right_head_speed: float
    contact_speed: float
    vacuum_left_speed: float
    vacuum_right_speed: float
    iterations: int

    @property
    def vacuum(self) -> bool:
        """True when the solution contains a vacuum region."""
        return not math.isnan(self.vacuum_left_speed)

    @property
    def contact_position(self) -> float:
        return self.position(self.contact_speed)

    @property
    def left_shock_position(self) -> float:
        return self.position(self.left_shock_speed)

    @property
    def right_shock_position(self) -> float:
        return self.position(self.right_shock_speed)


def _check_state(name, state):
    try:
        rho, v, P = (float(q) for q in state)
    except (TypeError, ValueError) as exc:
        raise InvalidParameterError(f"{name} must be a (rho, v, P) triple of numbers, got {state!r}") from exc
    for qname, q in (("rho", rho), ("v", v), ("P", P)):
        if not math.isfinite(q):
            raise InvalidParameterError(f"{name} {qname} = {q} is not finite")
    if rho < 0.0 or P < 0.0:
        raise InvalidParameterError(f"{name} state needs rho >= 0 and P >= 0, got rho = {rho}, P = {P}")
    if (rho == 0.0) != (P == 0.0):
        raise InvalidParameterError(
            f"{name} state must be either vacuum (rho = P = 0) or have rho > 0 and P > 0, "
            f"got rho = {rho}, P = {P}"
        )
    return rho, v, P


def _check_gamma(gamma):
    gamma = float(gamma)
    if not (math.isfinite(gamma) and gamma > 1.0):
        raise InvalidParameterError(f"gamma must be a finite number > 1, got {gamma}")
    return gamma


def _f_K(p, rho_K, p_K, c_K, g):
    """Toro's f_K(p) and its derivative (eqs. 4.6-4.8, 4.37), for p > 0."""
    if p > p_K:  # shock branch
        A = 2.0 / ((g + 1.0) * rho_K)
        B = (g - 1.0) / (g + 1.0) * p_K
        q = math.sqrt(A / (p + B))
        return (p - p_K) * q, q * (1.0 - 0.5 * (p - p_K) / (p + B))
    # rarefaction branch
    r = p / p_K
    return (
        2.0 * c_K / (g - 1.0) * (r ** ((g - 1.0) / (2.0 * g)) - 1.0),
        r ** (-(g + 1.0) / (2.0 * g)) / (rho_K * c_K),
    )


def _guess(L, R, cL, cR, g):
    """Starting p for Newton: Toro's adaptive choice among the primitive-variable
    (eq. 4.47), two-rarefaction (eq. 4.46) and two-shock (eq. 4.48) guesses."""
    rhoL, uL, pL = L
    rhoR, uR, pR = R
    du = uR - uL
    pmin, pmax = min(pL, pR), max(pL, pR)
    p_pv = 0.5 * (pL + pR) - 0.125 * du * (rhoL + rhoR) * (cL + cR)
    p_pv = max(p_pv, 1e-8 * pmin)
    if pmax <= 2.0 * pmin and pmin <= p_pv <= pmax:
        return p_pv
    try:
        if p_pv < pmin:  # two rarefactions expected
            z = (g - 1.0) / (2.0 * g)
            num = cL + cR - 0.5 * (g - 1.0) * du
            p = (num / (cL / pL**z + cR / pR**z)) ** (1.0 / z)
        else:  # at least one shock expected
            gL = math.sqrt(2.0 / ((g + 1.0) * rhoL) / (p_pv + (g - 1.0) / (g + 1.0) * pL))
            gR = math.sqrt(2.0 / ((g + 1.0) * rhoR) / (p_pv + (g - 1.0) / (g + 1.0) * pR))
            p = (gL * pL + gR * pR - du) / (gL + gR)
    except (OverflowError, ZeroDivisionError):
        p = math.nan
    if not (p > 0.0 and math.isfinite(p)):
        p = max(p_pv, 0.5 * pmin)
    return p


def _solve_pstar(L, R, cL, cR, g):
    """Safeguarded Newton for f(p) = 0; returns (p*, u*, iterations)."""
    rhoL, uL, pL = L
    rhoR, uR, pR = R
    du = uR - uL

    def f(p):
        fl, dl = _f_K(p, rhoL, pL, cL, g)
        fr, dr = _f_K(p, rhoR, pR, cR, g)
        return fl + fr + du, dl + dr, fl, fr

    # Bracket: f(0) = du - (2cL + 2cR)/(g-1) < 0 (checked by the caller).
    # A p* below P_TINY max(pL, pR) (only near vacuum and for gamma close to
    # 1, where p* ~ (...)^(2 gamma/(gamma-1)) can leave the double range) is
    # returned as 0; above it, f and f' are evaluated without under/overflow.
    lo = _P_TINY * max(pL, pR)
    if f(lo)[0] >= 0.0:
        fl, fr = -2.0 * cL / (g - 1.0), -2.0 * cR / (g - 1.0)  # f_K(0)
        return 0.0, 0.5 * (uL + uR) + 0.5 * (fr - fl), 0
    p = max(_guess(L, R, cL, cR, g), 2.0 * lo)
    hi = max(pL, pR, p)
    for _ in range(1100):  # f grows like sqrt(p): doubling ends quickly
        if f(hi)[0] >= 0.0:
            break
        hi *= 2.0
    else:  # pragma: no cover - unreachable for finite input
        raise NumericalError("exact Riemann solver: no upper bracket for p*", quantity="p_star", value=hi)

    for it in range(1, _MAX_ITER + 1):
        fp, dfp, _, _ = f(p)
        if fp == 0.0:
            break
        if fp < 0.0:
            lo = p
        else:
            hi = p
        # f is increasing, concave in p and convex in ln p (each f_K is), so
        # a Newton step in ln p never crosses the root from the right, and a
        # Newton step in p never crosses it from the left.  From the right
        # take the ln p step; from the left the ln p step (which overshoots
        # to the right but stays bracketed) if it stays below hi, else the
        # p step.
        arg = -fp / (p * dfp)
        p_new = p * math.exp(arg) if arg < 700.0 else math.inf
        if fp < 0.0 and not p_new < hi:
            p_new = p - fp / dfp
        if not dfp < math.inf:  # f' overflowed: no Newton step
            p_new = lo
        if p_new == p:  # the step is below one ulp of p: converged
            break
        if not (lo < p_new < hi):  # only round-off (or overflow) can get here
            if hi > 4.0 * lo:
                p_new = math.sqrt(lo) * math.sqrt(hi)
            else:
                p_new = 0.5 * (lo + hi)
        change = 2.0 * abs(p_new - p) / (p_new + p)  # Toro's CHA, eq. 4.45
        p = p_new
        if change <= PSTAR_RTOL:
            break
    else:
        raise NumericalError(
            f"exact Riemann solver: p* did not converge in {_MAX_ITER} iterations "
            f"(last p = {p!r}, bracket [{lo!r}, {hi!r}])",
            quantity="p_star",
            value=p,
        )
    _, _, fl, fr = f(p)
    u = 0.5 * (uL + uR) + 0.5 * (fr - fl)  # eq. 4.9
    return p, u, it


def star_state(left, right, gamma):
    """p*, v*, rho*_L, rho*_R and the wave structure, without sampling.

    Same conventions as `RiemannSolution` (see there); returns a dict.
    """
    return _structure(_check_state("left", left), _check_state("right", right), _check_gamma(gamma))


def _structure(L, R, g):
    rhoL, uL, pL = L
    rhoR, uR, pR = R
    nan = math.nan
    out = dict(
        p_star=0.0, v_star=nan, rho_star_left=0.0, rho_star_right=0.0,
        left_wave="none", right_wave="none",
        left_head_speed=nan, left_tail_speed=nan, right_tail_speed=nan, right_head_speed=nan,
        contact_speed=nan, vacuum_left_speed=nan, vacuum_right_speed=nan, iterations=0,
    )
    if rhoL == 0.0 and rhoR == 0.0:
        raise InvalidParameterError("both Riemann states are vacuum: there is nothing to solve")
    cL = math.sqrt(g * pL / rhoL) if rhoL > 0.0 else 0.0
    cR = math.sqrt(g * pR / rhoR) if rhoR > 0.0 else 0.0

    if rhoR == 0.0:  # right vacuum: one left rarefaction to the vacuum front
        front = uL + 2.0 * cL / (g - 1.0)
        out.update(left_wave="rarefaction", left_head_speed=uL - cL, left_tail_speed=front,
                   vacuum_left_speed=front, vacuum_right_speed=math.inf)
        return out
    if rhoL == 0.0:  # left vacuum
        front = uR - 2.0 * cR / (g - 1.0)
        out.update(right_wave="rarefaction", right_head_speed=uR + cR, right_tail_speed=front,
                   vacuum_left_speed=-math.inf, vacuum_right_speed=front)
        return out
    if 2.0 * (cL + cR) / (g - 1.0) <= uR - uL:  # eq. 4.40 violated: vacuum generated
        fl_ = uL + 2.0 * cL / (g - 1.0)
        fr_ = uR - 2.0 * cR / (g - 1.0)
        out.update(left_wave="rarefaction", right_wave="rarefaction",
                   left_head_speed=uL - cL, left_tail_speed=fl_,
                   right_tail_speed=fr_, right_head_speed=uR + cR,
                   vacuum_left_speed=fl_, vacuum_right_speed=fr_)
        return out

    p, u, it = _solve_pstar(L, R, cL, cR, g)
    gm = (g - 1.0) / (g + 1.0)
    out.update(p_star=p, v_star=u, contact_speed=u, iterations=it)
    # left wave (sec. 4.4)
    if p > pL:
        r = p / pL
        out.update(left_wave="shock", rho_star_left=rhoL * (r + gm) / (gm * r + 1.0))
        s = uL - cL * math.sqrt((g + 1.0) / (2.0 * g) * r + (g - 1.0) / (2.0 * g))
        out.update(left_head_speed=s, left_tail_speed=s)
    else:
        r = p / pL
        out.update(left_wave="rarefaction", rho_star_left=rhoL * r ** (1.0 / g),
                   left_head_speed=uL - cL,
                   left_tail_speed=u - cL * r ** ((g - 1.0) / (2.0 * g)))
    # right wave
    if p > pR:
        r = p / pR
        out.update(right_wave="shock", rho_star_right=rhoR * (r + gm) / (gm * r + 1.0))
        s = uR + cR * math.sqrt((g + 1.0) / (2.0 * g) * r + (g - 1.0) / (2.0 * g))
        out.update(right_head_speed=s, right_tail_speed=s)
    else:
        r = p / pR
        out.update(right_wave="rarefaction", rho_star_right=rhoR * r ** (1.0 / g),
                   right_head_speed=uR + cR,
                   right_tail_speed=u + cR * r ** ((g - 1.0) / (2.0 * g)))
    return out


def _left_fan(S, rhoL, uL, pL, cL, g):
    """State inside a left rarefaction at S = x/t (sec. 4.4, eq. 4.56)."""
    base = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * cL) * (uL - S)
    base = np.maximum(base, 0.0)  # only round-off can make it negative
    return (rhoL * base ** (2.0 / (g - 1.0)),
            2.0 / (g + 1.0) * (cL + 0.5 * (g - 1.0) * uL + S),
            pL * base ** (2.0 * g / (g - 1.0)))


def _right_fan(S, rhoR, uR, pR, cR, g):
    """State inside a right rarefaction (mirror image of `_left_fan`)."""
    base = 2.0 / (g + 1.0) - (g - 1.0) / ((g + 1.0) * cR) * (uR - S)
    base = np.maximum(base, 0.0)
    return (rhoR * base ** (2.0 / (g - 1.0)),
            2.0 / (g + 1.0) * (-cR + 0.5 * (g - 1.0) * uR + S),
            pR * base ** (2.0 * g / (g - 1.0)))


def riemann(x, t, left, right, gamma, x0=0.0) -> RiemannSolution:
    """Exact solution of the ideal-gas Riemann problem at positions x, time t.

    left, right: (rho, v, P) for x < x0 and x > x0 at t = 0; a vacuum state is
    (0, anything, 0).  x: array or scalar (the returned arrays have x's
    shape).  t >= 0; at t = 0 the initial discontinuity is returned (x < x0
    left state, x >= x0 right state).  For t > 0 a point exactly on a shock
    gets the undisturbed state, on the contact the left star state, on a fan
    edge the adjacent constant state (Toro's sampling, Figs. 4.14-4.15).
    """
    g = _check_gamma(gamma)
    L = _check_state("left", left)
    R = _check_state("right", right)
    xa, t, x0 = sample_points(x, t, x0)
    info = _structure(L, R, g)

    rhoL, uL, pL = L
    rhoR, uR, pR = R
    rho = np.zeros(xa.shape)
    v = np.zeros(xa.shape)
    P = np.zeros(xa.shape)

    def put(mask, r, vv, pp):
        rho[mask] = r
        v[mask] = vv
        P[mask] = pp

    def put_fan(mask, fan, *state):
        # evaluate the fan only where it applies (elsewhere its powers can overflow)
        r, vv, pp = fan(S[mask], *state)
        put(mask, r, vv, pp)

    if t == 0.0:
        left_side = xa < x0
        if rhoL > 0.0:
            put(left_side, rhoL, uL, pL)
        if rhoR > 0.0:
            put(~left_side, rhoR, uR, pR)
    else:
        S = (xa - x0) / t
        cL = math.sqrt(g * pL / rhoL) if rhoL > 0.0 else 0.0
        cR = math.sqrt(g * pR / rhoR) if rhoR > 0.0 else 0.0
        if info["vacuum_left_speed"] == info["vacuum_left_speed"]:  # some vacuum (not nan)
            vl, vr = info["vacuum_left_speed"], info["vacuum_right_speed"]
            if rhoL > 0.0:
                hl = info["left_head_speed"]
                put(S <= hl, rhoL, uL, pL)
                fan = (S > hl) & (S < vl)
                put_fan(fan, _left_fan, rhoL, uL, pL, cL, g)
            if rhoR > 0.0:
                hr = info["right_head_speed"]
                put(S >= hr, rhoR, uR, pR)
                fan = (S > vr) & (S < hr)
                put_fan(fan, _right_fan, rhoR, uR, pR, cR, g)
            # vl <= S <= vr stays vacuum (zeros)
        else:
            p, us = info["p_star"], info["v_star"]
            lhs = S <= us
            # left of the contact, Fig. 4.14
            if info["left_wave"] == "shock":
                sL = info["left_head_speed"]
                put(lhs & (S <= sL), rhoL, uL, pL)
                put(lhs & (S > sL), info["rho_star_left"], us, p)
            else:
                hl, tl = info["left_head_speed"], info["left_tail_speed"]
                put(lhs & (S <= hl), rhoL, uL, pL)
                put(lhs & (S >= tl), info["rho_star_left"], us, p)
                put_fan(lhs & (S > hl) & (S < tl), _left_fan, rhoL, uL, pL, cL, g)
            # right of the contact, Fig. 4.15
            rhs = ~lhs
            if info["right_wave"] == "shock":
                sR = info["right_head_speed"]
                put(rhs & (S >= sR), rhoR, uR, pR)
                put(rhs & (S < sR), info["rho_star_right"], us, p)
            else:
                hr, tr = info["right_head_speed"], info["right_tail_speed"]
                put(rhs & (S >= hr), rhoR, uR, pR)
                put(rhs & (S <= tr), info["rho_star_right"], us, p)
                put_fan(rhs & (S > tr) & (S < hr), _right_fan, rhoR, uR, pR, cR, g)

    u = np.zeros(xa.shape)
    pos = rho > 0.0
    u[pos] = P[pos] / ((g - 1.0) * rho[pos])
    return RiemannSolution(x=xa, t=t, rho=rho, v=v, P=P, u=u, gamma=g, x0=x0, **info)


#: Sod's states (rho, v, P), as in docs/physics.md section 14.4 (`shock_tube` scene).
SOD_LEFT = (1.0, 0.0, 1.0)
SOD_RIGHT = (0.125, 0.0, 0.1)


def sod(x, t, gamma=5.0 / 3.0, x0=0.0) -> RiemannSolution:
    """Sod's shock tube: left (1, 0, 1), right (0.125, 0, 0.1), diaphragm at x0."""
    return riemann(x, t, SOD_LEFT, SOD_RIGHT, gamma, x0=x0)


# --------------------------------------------------------------------------
# Colliding streams
# --------------------------------------------------------------------------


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
        g = _check_gamma(gamma)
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


# --------------------------------------------------------------------------
# Error norms
# --------------------------------------------------------------------------


def _diff(values, exact, mask=None):
    a = np.asarray(values, dtype=float)
    b = np.asarray(exact, dtype=float)
    if a.shape != b.shape:
        raise InvalidParameterError(f"values and exact have different shapes {a.shape} and {b.shape}")
    d = (a - b).ravel()
    if mask is not None:
        m = np.asarray(mask)
        if m.dtype != bool:
            raise InvalidParameterError(f"mask must be a boolean array, got dtype {m.dtype}")
        if m.shape != a.shape:
            raise InvalidParameterError(f"mask shape {m.shape} differs from the values' shape {a.shape}")
        d = d[m.ravel()]
    if d.size == 0:
        raise InvalidParameterError("no entries to compare (empty array or empty mask)")
    return d


def l1(values, exact, mask=None) -> float:
    """Mean absolute difference over the (masked) entries."""
    return float(np.mean(np.abs(_diff(values, exact, mask))))


def l2(values, exact, mask=None) -> float:
    """Root mean square difference over the (masked) entries."""
    d = _diff(values, exact, mask)
    return float(np.sqrt(np.mean(d * d)))


def linf(values, exact, mask=None) -> float:
    """Largest absolute difference over the (masked) entries."""
    return float(np.max(np.abs(_diff(values, exact, mask))))


def errors(x, values, exact_values, mask=None) -> dict:
    """{'l1', 'l2', 'linf', 'n'} of values - exact_values at positions x.

    mask: None (all entries), a boolean array of x's shape, or a (lo, hi)
    tuple meaning `window(x, lo, hi)`.  Non-finite values propagate as nan.
    'n' is the number of entries compared.
    """
    xa = np.asarray(x, dtype=float)
    if xa.shape != np.shape(values):
        raise InvalidParameterError(f"x has shape {xa.shape} but values have shape {np.shape(values)}")
    if isinstance(mask, tuple):
        if len(mask) != 2:
            raise InvalidParameterError(f"a window mask is a (lo, hi) pair, got {mask!r}")
        mask = window(xa, mask[0], mask[1])
    d = _diff(values, exact_values, mask)
    ad = np.abs(d)
    return dict(l1=float(np.mean(ad)), l2=float(np.sqrt(np.mean(d * d))), linf=float(np.max(ad)), n=int(d.size))


def window(x, lo, hi) -> np.ndarray:
    """Boolean mask lo < x < hi (open interval)."""
    xa = np.asarray(x, dtype=float)
    return (xa > lo) & (xa < hi)


def interior(x, width, margin) -> np.ndarray:
    """Mask excluding `margin` next to both walls of the box [-width/2, width/2]."""
    if not margin >= 0.0 or not 2.0 * margin < width:
        raise InvalidParameterError(f"need 0 <= margin < width/2, got margin = {margin}, width = {width}")
    return window(x, -0.5 * width + margin, 0.5 * width - margin)


# --------------------------------------------------------------------------
# Noh's planar problem and the linear sound wave
# --------------------------------------------------------------------------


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


@dataclass(frozen=True)
class SoundWaveSolution(Profiles):
    """The linear sound wave of the `sound_wave` scene (docs/physics.md 14.5, 17.4) at x, t."""

    sound_speed: float
    amplitude: float
    width: float

    @property
    def period(self) -> float:
        return self.width / self.sound_speed


def sound_wave(x, t, width=1.0, amplitude=1e-4, gamma=5.0 / 3.0, eos="isothermal", cs=1.0) -> SoundWaveSolution:
    """The wave rho = 1 + A sin k(x - c t), v = A c sin k(x - c t), k = 2 pi/width (first order in A).

    Ideal gas: c = sqrt(gamma) (rho0 = P0 = 1), P = 1 + gamma A sin(...), u =
    P/((gamma - 1) rho).  Isothermal: c = cs, P = cs^2 rho, u = 1/(gamma - 1)
    (carried unchanged).
    """
    g = _check_gamma(gamma)
    width, A, t = float(width), float(amplitude), float(t)
    for name, q in (("width", width), ("amplitude", A), ("t", t)):
        if not math.isfinite(q):
            raise InvalidParameterError(f"{name} = {q} is not finite")
    if width <= 0.0:
        raise InvalidParameterError(f"width must be > 0, got {width}")
    xa = np.asarray(x, dtype=float)
    if eos == "ideal":
        c = math.sqrt(g)
    elif eos == "isothermal":
        c = float(cs)
        if not (math.isfinite(c) and c > 0.0):
            raise InvalidParameterError(f"cs must be a finite number > 0, got {cs}")
    else:
        raise InvalidParameterError(f"eos must be 'ideal' or 'isothermal', got {eos!r}")
    phase = A * np.sin(2.0 * math.pi / width * (xa - c * t))
    rho = 1.0 + phase
    if eos == "ideal":
        P = 1.0 + g * phase
        u = P / ((g - 1.0) * rho)
    else:
        P = c * c * rho
        u = np.full(xa.shape, 1.0 / (g - 1.0))
    return SoundWaveSolution(x=xa, t=t, rho=rho, v=c * phase, P=P, u=u, sound_speed=c, amplitude=A, width=width)


from .exact_isothermal import IsothermalRiemannSolution, isothermal_riemann, isothermal_star_state  # noqa: E402
from . import godunov  # noqa: E402

# --------------------------------------------------------------------------
# The scenes and their solutions (docs/physics.md 14.6-14.12, 17.8)
# --------------------------------------------------------------------------

#: Cells of the Godunov references (17.7), chosen by halving dx: the L1(rho)
#: difference between a reference and one at twice its dx is far below SPH's
#: L1 error at N = 1000-4000 (numbers in tests/test_reference_solutions.py).
REFERENCE_CELLS_SHU_OSHER = 4000
REFERENCE_CELLS_BLAST_WAVE = 8000

#: Each scene's defaults (docs/physics.md 14.6): box width, boundary, equation of
#: state, gamma, end time and window ((lo, hi), or None: the box), and the
#: states it starts from (14.7-14.12): `left`/`right` (rho, v, P) and `x0` for
#: the Riemann scenes (`leblanc`: (rho, v, u), its P being (gamma - 1) rho u);
#: `reference_cells`, the resolution of a Godunov reference (17.7; chosen by
#: halving dx, see tests/test_godunov.py and the scene's comment).  Written from
#: physics.md, independently of both engines' tables.
SCENES = {
    "uniform": dict(width=1.0, boundary="walls", eos="isothermal", gamma=5.0 / 3.0, end_time=1.0, window=None),
    "colliding_streams": dict(width=1.0, boundary="walls", eos="isothermal", gamma=5.0 / 3.0, end_time=1.0,
                              window=None),
    "shock_tube": dict(width=1.0, boundary="walls", eos="isothermal", gamma=5.0 / 3.0, end_time=1.0, window=None,
                       left=SOD_LEFT, right=SOD_RIGHT, x0=0.0),
    "sound_wave": dict(width=1.0, boundary="periodic", eos="isothermal", gamma=5.0 / 3.0, end_time=1.0,
                       window=None, amplitude=1e-4),
    "riemann": dict(width=1.0, boundary="walls", eos="ideal", gamma=1.4, end_time=0.2, window=None,
                    left=SOD_LEFT, right=SOD_RIGHT, x0=0.0),
    "toro1": dict(width=1.0, boundary="walls", eos="ideal", gamma=1.4, end_time=0.25, window=(-0.5, 0.5),
                  left=(1.0, 0.0, 1.0), right=(0.125, 0.0, 0.1), x0=0.0),
    "toro2": dict(width=1.4, boundary="walls", eos="ideal", gamma=1.4, end_time=0.15, window=(-0.5, 0.5),
                  left=(1.0, -2.0, 0.4), right=(1.0, 2.0, 0.4), x0=0.0),
    "toro3": dict(width=1.0, boundary="walls", eos="ideal", gamma=1.4, end_time=0.012, window=(-0.5, 0.5),
                  left=(1.0, 0.0, 1000.0), right=(1.0, 0.0, 0.01), x0=0.0),
    "toro4": dict(width=1.0, boundary="walls", eos="ideal", gamma=1.4, end_time=0.035, window=(-0.5, 0.5),
                  left=(1.0, 0.0, 0.01), right=(1.0, 0.0, 100.0), x0=0.0),
    "toro5": dict(width=3.6, boundary="walls", eos="ideal", gamma=1.4, end_time=0.035, window=(-0.5, 0.5),
                  left=(5.99924, 19.5975, 460.894), right=(5.99242, -6.19633, 46.0950), x0=0.0),
    "shu_osher": dict(width=29.8, boundary="walls", eos="ideal", gamma=1.4, end_time=1.8, window=(-5.0, 5.0),
                      left=(3.857143, 2.629369, 10.33333), x0=-4.0, reference_cells=REFERENCE_CELLS_SHU_OSHER),
    "blast_wave": dict(width=1.0, boundary="walls", eos="ideal", gamma=1.4, end_time=0.038, window=None,
                       reference_cells=REFERENCE_CELLS_BLAST_WAVE),
    "noh": dict(width=2.0, boundary="walls", eos="ideal", gamma=5.0 / 3.0, end_time=0.6, window=(-0.35, 0.35),
                v0=1.0),
    "leblanc": dict(width=9.0, boundary="walls", eos="ideal", gamma=5.0 / 3.0, end_time=6.0, window=None,
                    left_u=(1.0, 0.0, 1e-1), right_u=(1e-3, 0.0, 1e-7), x0=-1.5),
}
#: Scenes whose solution is the Riemann problem of their left and right states.
RIEMANN_SCENES = ("shock_tube", "riemann", "toro1", "toro2", "toro3", "toro4", "toro5", "leblanc")
#: Particles given by the user (`from_arrays`): a solution only when states are given.
CUSTOM = "custom"
#: The keyword parameters `solution` takes.
PARAMETERS = ("gamma", "eos", "cs", "width", "left", "right", "x0", "amplitude")


@dataclass(frozen=True)
class NoSolution:
    """What `solution` returns for a scene without one; false in a boolean context."""

    scene: str
    reason: str

    def __bool__(self) -> bool:
        return False


@dataclass(frozen=True)
class SceneSolution:
    """A scene's solution at x, t: rho, v, P and u (None where it is not defined) arrays.

    window: (lo, hi), the open interval in which comparisons are made.  kind:
    "exact", "linear" (the sound wave, first order in its amplitude) or
    "reference" (a Godunov solution, 17.7).  label: what it is, for plots.
    detail: the underlying solution object (RiemannSolution, ...,
    godunov.GodunovSolution).
    """

    scene: str
    x: np.ndarray
    t: float
    rho: np.ndarray
    v: np.ndarray
    P: np.ndarray
    u: np.ndarray | None
    window: tuple
    kind: str
    label: str
    detail: object

    def mask(self, x=None) -> np.ndarray:
        """Boolean mask of the positions (x, or the solution's own) inside the window."""
        return window(self.x if x is None else x, *self.window)


def _param(params, entry, name):
    return params[name] if params.get(name) is not None else entry.get(name)


def _riemann_states(scene, entry, params, gamma):
    """(left, right, x0) of a Riemann scene: given states for `riemann`/custom, else the table's."""
    if scene in ("riemann", CUSTOM):
        left, right, x0 = (_param(params, entry, k) for k in ("left", "right", "x0"))
        return tuple(left), tuple(right), float(0.0 if x0 is None else x0)
    if "left_u" in entry:  # leblanc: (rho, v, u), P = (gamma - 1) rho u
        left, right = ((r, v, (gamma - 1.0) * r * u) for r, v, u in (entry["left_u"], entry["right_u"]))
        return left, right, entry["x0"]
    return entry["left"], entry["right"], entry["x0"]


def _from(scene, sol, window_, kind, label):
    return SceneSolution(scene=scene, x=sol.x, t=sol.t, rho=sol.rho, v=sol.v, P=sol.P, u=getattr(sol, "u", None),
                         window=window_, kind=kind, label=label, detail=sol)


def solution(scene, x, t, **params):
    """The solution of `scene` at positions x and time t (docs/physics.md 17.8).

    params (each optional; the scene's defaults of `SCENES` otherwise): gamma,
    eos ("ideal" or "isothermal"), cs, width (the box), left, right ((rho, v,
    P) for the ideal gas, (rho, v) or (rho, v, P) for the isothermal one, whose
    P is then ignored), x0 (these three used by `riemann` and custom runs
    only), amplitude (`sound_wave`).  A None value counts as not given.
    Returns a `SceneSolution`, or a `NoSolution` (false) saying why there is
    none: `uniform`, custom particles without states, the isothermal gas in a
    scene with an ideal-gas solution only.  Raises InvalidParameterError for an
    unknown scene or parameter.
    """
    return solutions(scene, x, [t], **params)[0]


def solutions(scene, x, times, **params) -> list:
    """`solution` at each of the non-decreasing `times` (a list); a Godunov reference makes one run for all."""
    unknown = sorted(set(params) - set(PARAMETERS))
    if unknown:
        raise InvalidParameterError(f"solution() got unknown parameter(s) {', '.join(unknown)}; "
                                    f"known: {', '.join(PARAMETERS)}")
    times = [float(t) for t in times]
    if scene == CUSTOM:
        if params.get("left") is None or params.get("right") is None:
            return [NoSolution(scene, "custom particles: no exact solution unless left and right states are given")
                    ] * len(times)
        entry = SCENES["riemann"]
    elif scene in SCENES:
        entry = SCENES[scene]
    else:
        raise InvalidParameterError(f"unknown scene {scene!r}; known: {', '.join(SCENES)} and {CUSTOM!r}")
    gamma = _check_gamma(_param(params, entry, "gamma"))
    eos = _param(params, entry, "eos")
    if eos not in ("ideal", "isothermal"):
        raise InvalidParameterError(f"eos must be 'ideal' or 'isothermal', got {eos!r}")
    isothermal = eos == "isothermal"
    cs = float(params["cs"]) if params.get("cs") is not None else 1.0
    width = float(_param(params, entry, "width"))
    if not (math.isfinite(width) and width > 0.0):
        raise InvalidParameterError(f"width must be a finite number > 0, got {width}")
    xa = np.asarray(x, dtype=float)
    gas = f"$c_s$={cs:.4g}" if isothermal else f"$\\gamma$={gamma:.4g}"
    if scene == "uniform":
        return [NoSolution(scene, "uniform: the state does not change")] * len(times)
    if isothermal and scene in ("shu_osher", "blast_wave", "noh"):
        return [NoSolution(scene, f"{scene}: no exact or reference solution for the isothermal gas")] * len(times)
    if scene in ("shu_osher", "blast_wave"):
        win = entry["window"] or (-0.5 * width, 0.5 * width)
        out = []
        for ref in references(scene, times, gamma=gamma, width=width):
            # linear between cell centres; the end cells' values out to the domain's edges; nan beyond
            edges = np.concatenate([[ref.lo], ref.x, [ref.hi]])
            rho, v, P, u = (np.interp(xa, edges, np.concatenate([q[:1], q, q[-1:]]), left=np.nan, right=np.nan)
                            for q in (ref.rho, ref.v, ref.P, ref.u))
            out.append(SceneSolution(scene=scene, x=xa, t=ref.t, rho=rho, v=v, P=P, u=u, window=win,
                                     kind="reference", label=f"reference (Godunov, {ref.x.size} cells, {gas})",
                                     detail=ref))
        return out
    return [_exact(scene, entry, xa, t, params, gamma, eos, cs, width, gas) for t in times]


def _exact(scene, entry, x, t, params, gamma, eos, cs, width, gas):
    """The exact (or linear) solution of a scene that has one, at one time."""
    box = (-0.5 * width, 0.5 * width)
    win = entry["window"] or box
    isothermal = eos == "isothermal"
    if scene in RIEMANN_SCENES or scene == CUSTOM:
        left, right, x0 = _riemann_states(scene, entry, params, gamma)
        if isothermal:
            sol = isothermal_riemann(x, t, left[:2], right[:2], cs, x0=x0)
            return _from(scene, sol, win, "exact", f"exact (isothermal Riemann, {gas})")
        sol = riemann(x, t, left, right, gamma, x0=x0)
        return _from(scene, sol, win, "exact", f"exact (Riemann, {gas})")
    if scene == "colliding_streams":
        if isothermal:
            sol = colliding_streams(x, t, 1.0, cs, cs * cs, gamma=None, u0=1.0 / (gamma - 1.0))
        else:
            sol = colliding_streams(x, t, 1.0, math.sqrt(gamma), 1.0, gamma=gamma)
        margin = min(sol.wall_signal_speed * t, 0.5 * width)  # 17.2: the walls' rarefactions
        return _from(scene, sol, (box[0] + margin, box[1] - margin), "exact", f"exact (colliding streams, {gas})")
    if scene == "sound_wave":
        sol = sound_wave(x, t, width=width, amplitude=_param(params, entry, "amplitude"),
                         gamma=gamma, eos=eos, cs=cs)
        return _from(scene, sol, win, "linear", f"linear wave ({gas})")
    # noh
    sol = noh(x, t, gamma=gamma, v0=entry["v0"])
    reach = max(0.5 * width - entry["v0"] * t, 0.0)  # the free surfaces (14.10)
    return _from(scene, sol, (max(win[0], -reach), min(win[1], reach)), "exact", f"exact (Noh, {gas})")


def reference(scene, t, gamma=1.4, width=1.0, ncells=None) -> godunov.GodunovSolution:
    """The Godunov reference of `shu_osher` or `blast_wave` at time t (17.7; cached in-process).

    shu_osher on its classic domain [-5, 5] with transmissive ends (its walls
    are out of reach); blast_wave on the box [-width/2, width/2] with
    reflecting ends.  ncells: the scene's `reference_cells` unless given.
    """
    return references(scene, [t], gamma=gamma, width=width, ncells=ncells)[0]


def references(scene, times, gamma=1.4, width=1.0, ncells=None) -> tuple:
    """`reference` at each of the non-decreasing times, from one run (`godunov.snapshots`; cached)."""
    if scene not in ("shu_osher", "blast_wave"):
        raise InvalidParameterError(f"no Godunov reference for scene {scene!r} (shu_osher and blast_wave have one)")
    n = SCENES[scene]["reference_cells"] if ncells is None else ncells
    box = float(width) if scene == "blast_wave" else None  # shu_osher's domain is fixed: one cache entry
    return _references(scene, tuple(float(t) for t in times), float(gamma), box, n)


@functools.lru_cache(maxsize=16)
def _references(scene, times, gamma, width, ncells):
    if scene == "shu_osher":
        entry = SCENES[scene]
        lo, hi = entry["window"]
        x = godunov.cell_centres((lo, hi, ncells))
        behind = x < entry["x0"]
        rho_L, v_L, P_L = entry["left"]
        rho = np.where(behind, rho_L, 1.0 + 0.2 * np.sin(5.0 * x))
        return tuple(godunov.snapshots(rho, np.where(behind, v_L, 0.0), np.where(behind, P_L, 1.0),
                                       (lo, hi, ncells), times, gamma))
    lo, hi = -0.5 * width, 0.5 * width
    x = godunov.cell_centres((lo, hi, ncells))
    P = np.where(x < -0.4, 1000.0, np.where(x > 0.4, 100.0, 0.01))
    return tuple(godunov.snapshots(1.0, 0.0, P, (lo, hi, ncells), times, gamma, ends=("reflecting", "reflecting")))
