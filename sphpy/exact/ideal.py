"""The exact Riemann solver for the ideal gas (docs/physics.md 17.1).

E. F. Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*, 3rd ed. (Springer 2009),
chapter 4:
* pressure function f(p) = f_L(p) + f_R(p) + (u_R - u_L), with f_K the shock branch (p > p_K) or
  the rarefaction branch (p <= p_K), eqs. 4.6-4.8; its derivative, eq. 4.37;
* star velocity u* = (u_L + u_R)/2 + (f_R(p*) - f_L(p*))/2, eq. 4.9;
* pressure positivity condition (no vacuum is generated iff
  2 c_L/(gamma-1) + 2 c_R/(gamma-1) > u_R - u_L), eq. 4.40;
* Newton iteration and its relative-change stopping test, eqs. 4.44-4.45, started from the
  adaptive choice among the two-rarefaction (4.46), primitive-variable (4.47) and two-shock (4.48)
  guesses.  Here the Newton iteration is safeguarded: f(0) < 0 when no vacuum forms and an upper
  end with f > 0 is found by doubling, so the root stays bracketed; f is increasing, concave in p
  (Toro sec. 4.3.1) and convex in ln p (true of each branch of f_K: p f' + p^2 f'' > 0), so Newton
  steps in ln p from above the root and in p from below it never cross the root; the iteration
  takes the ln p step (the p step from below when the ln p step would leave the bracket), with a
  bisection as a last resort against round-off;
* star densities, shock speeds, rarefaction head/tail speeds and the state inside a fan, sec. 4.4
  (e.g. eq. 4.50 density behind a left shock, eq. 4.56 the left fan; the right-wave formulas are
  the mirror images given in the same section);
* sampling at S = (x - x0)/t, sec. 4.5 and Figs. 4.14 (left of the contact) and 4.15 (right of
  the contact);
* vacuum: right vacuum, left vacuum and vacuum generation, sec. 4.6.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameterError, NumericalError
from .sampling import Profiles, WavePositions, sample_points

#: Relative change of p* between Newton iterates at which the iteration stops
#: (Toro's CHA test, eq. 4.45).  The brief asks for 1e-14; quadratic
#: convergence makes the converged p* exact to round-off.
PSTAR_RTOL = 1e-14
#: p* below this fraction of max(p_L, p_R) is returned as 0 (see _solve_pstar).
_P_TINY = 1e-290
_MAX_ITER = 200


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


def check_gamma(gamma):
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
    return _structure(_check_state("left", left), _check_state("right", right), check_gamma(gamma))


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
    g = check_gamma(gamma)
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
