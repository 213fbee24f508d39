"""Tests of sphpy.exact.isothermal_riemann (docs/physics.md 17.5).

The checks use only the conservation laws of the isothermal gas (P = c^2 rho):
the Rankine-Hugoniot conditions across each shock, the Riemann invariants of
each fan, the mirror symmetry of the equations, the colliding-streams
plateau of sphpy.exact.colliding_streams (an independent formula), and the
balance of the mass and momentum in a box with the fluxes through its ends,
integrated exactly (Gauss-Legendre on each smooth piece).
"""

import math

import numpy as np
import pytest

from sphpy import exact
from sphpy.errors import InvalidParameterError
from sphpy.exact import isothermal_riemann, isothermal_star_state

C = 1.3
# (left (rho, v), right (rho, v)): every pair of wave kinds, weak and strong waves
PROBLEMS = [
    ((1.0, 0.0), (0.125, 0.0)),      # isothermal Sod: rarefaction | shock
    ((0.125, 0.0), (1.0, 0.0)),      # shock | rarefaction
    ((1.0, 2.0), (1.0, -2.0)),       # two shocks
    ((1.0, -2.0), (1.0, 2.0)),       # two rarefactions
    ((2.0, 5.0), (0.5, -40.0)),      # strong two shocks, unequal densities
    ((1.0, -30.0), (3.0, 30.0)),     # deep two rarefactions
    ((1.0, 1e-6), (1.0, -1e-6)),     # acoustic-weak shocks
    ((5.0, 0.3), (4.9, 0.1)),        # weak, mixed
]
# Round-off bound of the jump conditions: a few ulps of the terms compared,
# times the handful of operations (sqrt, products) that make each term.
RH_RTOL = 1e-13


def star(left, right):
    return isothermal_star_state(left, right, C)


@pytest.mark.parametrize("left,right", PROBLEMS)
def test_rankine_hugoniot_across_each_shock(left, right):
    s = star(left, right)
    rs, vs = s["rho_star"], s["v_star"]
    shocks = [(left, s["left_head_speed"], s["left_wave"]),
              (right, s["right_head_speed"], s["right_wave"])]
    n_shocks = 0
    for (rk, vk), S, kind in shocks:
        if kind != "shock":
            continue
        n_shocks += 1
        mass_k, mass_s = rk * (vk - S), rs * (vs - S)
        mom_k = rk * vk * (vk - S) + C * C * rk
        mom_s = rs * vs * (vs - S) + C * C * rs
        assert abs(mass_s - mass_k) <= RH_RTOL * (abs(mass_k) + abs(rs * vs) + abs(rs * S))
        scale = abs(mom_k) + abs(mom_s) + rs * (vs * vs + abs(vs * S))
        assert abs(mom_s - mom_k) <= RH_RTOL * scale
        assert rs > rk  # an admissible (compressive) shock
    assert n_shocks == sum(k == "shock" for k in (s["left_wave"], s["right_wave"]))


@pytest.mark.parametrize("left,right", PROBLEMS)
def test_rarefaction_invariants(left, right):
    """Inside a fan: v = S +- c (the characteristic through x0) and v +- c ln rho is that of the outer state."""
    t = 0.7
    s = star(left, right)
    for side, (rk, vk), sign in (("left", left, 1.0), ("right", right, -1.0)):
        if s[f"{side}_wave"] != "rarefaction":
            continue
        head, tail = s[f"{side}_head_speed"], s[f"{side}_tail_speed"]
        S = np.linspace(min(head, tail), max(head, tail), 41)[1:-1]
        sol = isothermal_riemann(S * t, t, left, right, C)
        # v - S is exactly the sound speed up to the round-off of S = x/t
        assert np.allclose(sol.v - S, sign * C, rtol=0, atol=1e-13 * (1 + np.max(np.abs(S))))
        invariant = sol.v + sign * C * np.log(sol.rho)
        expect = vk + sign * C * math.log(rk)
        # ln and exp of O(1) arguments: a few ulps of the larger of v and c ln rho
        assert np.allclose(invariant, expect, rtol=0, atol=1e-13 * (abs(expect) + np.max(np.abs(sol.v))))
        # the fan meets the star state continuously at its tail (exp of an O(10) argument: 1e-13)
        assert abs(rk * math.exp(sign * (vk - s["v_star"]) / C) - s["rho_star"]) <= 1e-13 * s["rho_star"] * 10


@pytest.mark.parametrize("left,right", PROBLEMS)
def test_mirror_symmetry(left, right):
    """x -> -x, v -> -v maps the problem (L, R) to (R', L'): the solution mirrors."""
    t, x = 0.4, np.linspace(-3, 3, 257)
    a = isothermal_riemann(x, t, left, right, C)
    b = isothermal_riemann(-x, t, (right[0], -right[1]), (left[0], -left[1]), C)
    assert np.allclose(b.rho, a.rho, rtol=1e-13, atol=0)  # round-off of the two Newton solves
    assert np.allclose(b.v, -a.v, rtol=0, atol=1e-13 * (1 + np.max(np.abs(a.v))))


@pytest.mark.parametrize("rho,v", [(1.0, 1.0), (2.0, 0.3), (0.5, 7.0)])
def test_symmetric_collision_is_at_rest_and_matches_colliding_streams(rho, v):
    s = star((rho, v), (rho, -v))
    assert s["v_star"] == 0.0  # exact: the two sides' formulas cancel term by term
    assert s["left_head_speed"] == -s["right_head_speed"]
    cs = exact.colliding_streams(0.0, 1.0, rho, v, C * C * rho, gamma=None)
    # two independent closed forms of the same plateau: a few ulps
    assert s["rho_star"] == pytest.approx(cs.rho_plateau, rel=1e-14)
    assert s["right_head_speed"] == pytest.approx(cs.shock_speed, rel=1e-12, abs=1e-15 * v)


def _integrals(sol_fn, breaks, a, b):
    """Exact integrals of rho and rho v over [a, b]: Gauss-Legendre (32 nodes) on each smooth piece."""
    nodes, weights = np.polynomial.legendre.leggauss(32)
    pts = np.unique(np.clip(np.concatenate([[a, b], breaks]), a, b))
    mass = mom = 0.0
    for lo, hi in zip(pts[:-1], pts[1:]):
        x = 0.5 * (hi - lo) * nodes + 0.5 * (hi + lo)
        s = sol_fn(x)
        w = 0.5 * (hi - lo) * weights
        mass += float(np.sum(w * s.rho))
        mom += float(np.sum(w * s.rho * s.v))
    return mass, mom


@pytest.mark.parametrize("left,right", PROBLEMS)
def test_mass_and_momentum_fluxes_balance(left, right):
    """d/dt of the integrals over a box holding every wave = the fluxes in at its ends."""
    t = 0.3
    s = star(left, right)
    speeds = [s[k] for k in ("left_head_speed", "left_tail_speed", "right_tail_speed", "right_head_speed")]
    breaks = np.array(speeds + [0.0]) * t  # the waves at t, and the diaphragm (the box holds them all along)
    a, b = breaks.min() - 1.0, breaks.max() + 1.0
    m_t, p_t = _integrals(lambda x: isothermal_riemann(x, t, left, right, C), breaks, a, b)
    m_0, p_0 = _integrals(lambda x: isothermal_riemann(x, 0.0, left, right, C), np.array([0.0]), a, b)
    (rl, vl), (rr, vr) = left, right
    mass_in = t * (rl * vl - rr * vr)
    mom_in = t * ((rl * vl * vl + C * C * rl) - (rr * vr * vr + C * C * rr))
    # each integral is exact to round-off: the sums of O(100) terms of the size of the box's content
    scale_m = (b - a) * max(rl, rr, s["rho_star"])
    scale_p = scale_m * max(abs(vl), abs(vr), C) + abs(mom_in)
    assert abs((m_t - m_0) - mass_in) <= 1e-13 * scale_m
    assert abs((p_t - p_0) - mom_in) <= 1e-13 * scale_p


def test_star_density_converges_to_round_off():
    """F(ln rho*) = 0 to a few ulps of its terms (the Newton stop, 17.5)."""
    for left, right in PROBLEMS:
        s = star(left, right)
        y = math.log(s["rho_star"])

        def f(rk, vk):
            z = y - math.log(rk)
            return C * (z if z <= 0 else 2 * math.sinh(z / 2))

        F = f(*left) + f(*right) + right[1] - left[1]
        # the terms' sizes, plus F' ~ 2c times the rounding of rho* to a double (1 ulp in ln rho*, ~1e-16)
        scale = abs(f(*left)) + abs(f(*right)) + abs(right[1]) + abs(left[1]) + 2 * C * max(1.0, abs(y))
        assert abs(F) <= 1e-14 * scale * 8  # 8 ulps: exp/log/sinh round-off and the sum of four terms
        assert s["iterations"] <= 12  # quadratic convergence from a right-side start (measured <= 5)


def test_t_zero_and_shapes():
    x = np.array([[-1.0, 0.0], [0.5, 2.0]])
    s = isothermal_riemann(x, 0.0, (1.0, 0.5), (0.2, -0.1), C)
    assert s.rho.shape == x.shape
    assert s.rho.tolist() == [[1.0, 0.2], [0.2, 0.2]]
    assert s.P.tolist() == (C * C * s.rho).tolist()


@pytest.mark.parametrize("kwargs", [dict(left=(0.0, 1.0)), dict(right=(1.0, math.inf)), dict(cs=0.0),
                                    dict(left=(1.0,)), dict(cs=math.nan)])
def test_bad_input_raises(kwargs):
    args = dict(left=(1.0, 0.0), right=(0.5, 0.0), cs=1.0) | kwargs
    with pytest.raises(InvalidParameterError):
        isothermal_riemann(np.zeros(3), 0.1, **args)
