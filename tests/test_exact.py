"""Tests of sphpy.exact: the exact Riemann solver, colliding streams, error norms.

Reference numbers:
* Toro, Riemann Solvers and Numerical Methods for Fluid Dynamics, 3rd ed.,
  ch. 4: Table 4.1 (initial states of tests 1-5, gamma = 1.4, diaphragm
  x0 = 0.5, output times) and Table 4.2/4.3 (p*, u*, rho*_L, rho*_R, printed
  with 5-6 significant digits).
* An independent oracle in this file: bisection on Toro's pressure function
  evaluated in 40-digit decimal arithmetic (`_oracle`), sharing no code with
  sphpy.exact.
"""

import math
import warnings
from decimal import Decimal, localcontext

import numpy as np
import pytest

from sphpy import exact
from sphpy.errors import InvalidParameterError
from sphpy.exact import ideal
from sphpy.exact import colliding_streams, errors, interior, l1, l2, linf, riemann, sod, star_state, window

from conftest import TORO

G14 = 1.4

# Toro Table 4.1 (conftest.TORO); x0 = 0.5 in every test.
X0 = 0.5

# Toro Table 4.2/4.3 as printed: p*, u*, rho*_L, rho*_R (strings keep the digits).
TORO_STAR = {
    1: ("0.30313", "0.92745", "0.42632", "0.26557"),
    2: ("0.00189", "0.00000", "0.02185", "0.02185"),
    3: ("460.894", "19.5975", "0.57506", "5.99924"),
    4: ("46.0950", "-6.19633", "5.99242", "0.57511"),
    5: ("1691.64", "8.68975", "14.2823", "31.0426"),
}

TORO_WAVES = {
    1: ("rarefaction", "shock"),
    2: ("rarefaction", "rarefaction"),
    3: ("rarefaction", "shock"),
    4: ("shock", "rarefaction"),
    5: ("shock", "shock"),
}


def assert_rounds_to(value, printed):
    """`value` rounds to the decimal string `printed` (within half a unit of its last digit)."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    half_unit = 0.5 * 10.0 ** (-decimals)
    assert abs(value - float(printed)) <= half_unit * (1 + 1e-9), (value, printed)


def _toro5_unrounded():
    """Test 5 built from the unrounded star states of tests 3 and 4.

    Table 4.1 prints test 5's states to 6 digits; they are the right star
    state of test 3 and the left star state of test 4.  Toro's Table 4.2
    values for test 5 are those of the unrounded states (see test below)."""
    s3 = star_state(TORO[3][0], TORO[3][1], G14)
    s4 = star_state(TORO[4][0], TORO[4][1], G14)
    left = (s3["rho_star_right"], s3["v_star"], s3["p_star"])
    right = (s4["rho_star_left"], s4["v_star"], s4["p_star"])
    return left, right


# ---------------------------------------------------------------- oracle


def _oracle(left, right, gamma, digits=40):
    """p*, u* by bisection on Toro's f(p) (eqs. 4.6-4.9) in 40-digit decimal arithmetic."""
    with localcontext() as ctx:  # 40 digits here only, not process-wide
        ctx.prec = digits
        return _oracle_solve(left, right, Decimal(gamma))


def _oracle_solve(left, right, g):
    one, two = Decimal(1), Decimal(2)

    def f_K(p, rho, pk):
        rho, pk = Decimal(rho), Decimal(pk)
        if p > pk:
            A = two / ((g + one) * rho)
            B = (g - one) / (g + one) * pk
            return (p - pk) * (A / (p + B)).sqrt()
        c = (g * pk / rho).sqrt()
        return two * c / (g - one) * (((p / pk).ln() * (g - one) / (two * g)).exp() - one)

    def f(p):
        return f_K(p, left[0], left[2]) + f_K(p, right[0], right[2]) + Decimal(right[1]) - Decimal(left[1])

    hi = Decimal(1)
    while f(hi) < 0:
        hi *= 2
    lo = Decimal("1e-400")  # f(lo) < 0 when no vacuum forms
    for _ in range(400):  # geometric bisection: ln(hi/lo) < 2000 shrinks to < 2000/2^400
        mid = (lo * hi).sqrt()
        if f(mid) < 0:
            lo = mid
        else:
            hi = mid
    p = (lo + hi) / 2
    u = (Decimal(left[1]) + Decimal(right[1])) / 2 + (f_K(p, right[0], right[2]) - f_K(p, left[0], left[2])) / 2
    return float(p), float(u)


# ---------------------------------------------------------------- Toro's tests


@pytest.mark.parametrize("test", [1, 2, 3, 4])
def test_toro_star_values_as_published(test):
    left, right, _ = TORO[test]
    s = riemann(0.0, 1.0, left, right, G14, x0=X0)
    p, u, rl, rr = TORO_STAR[test]
    # Tolerance: half a unit of the last digit Toro prints (his Table 4.2).
    assert_rounds_to(s.p_star, p)
    assert_rounds_to(s.v_star, u)
    assert_rounds_to(s.rho_star_left, rl)
    assert_rounds_to(s.rho_star_right, rr)
    assert (s.left_wave, s.right_wave) == TORO_WAVES[test]


def test_toro5_star_values_as_published():
    # Toro's test 5 row is reproduced to every printed digit by the unrounded
    # states (test 3's right star state | test 4's left star state).
    left, right = _toro5_unrounded()
    s = riemann(0.0, 1.0, left, right, G14, x0=X0)
    p, u, rl, rr = TORO_STAR[5]
    assert_rounds_to(s.p_star, p)  # half a unit of the last printed digit
    assert_rounds_to(s.v_star, u)
    assert_rounds_to(s.rho_star_left, rl)
    assert_rounds_to(s.rho_star_right, rr)
    assert (s.left_wave, s.right_wave) == ("shock", "shock")


def test_toro5_rounded_inputs_are_close_to_published():
    # With Table 4.1's 6-digit states the colliding strong shocks amplify the
    # input rounding (<= 2.5e-6 relative, in u_L) to 3.1e-6 in p* (1691.6470)
    # and 2.2e-6 in u* (8.689774), measured; so the printed row is met to
    # 1e-5 relative, not to its last digit.  The oracle confirms that ours is
    # the exact answer for those inputs.
    left, right, _ = TORO[5]
    s = riemann(0.0, 1.0, left, right, G14, x0=X0)
    p, u, rl, rr = (float(q) for q in TORO_STAR[5])
    assert s.p_star == pytest.approx(p, rel=1e-5)
    assert s.v_star == pytest.approx(u, rel=1e-5)
    assert s.rho_star_left == pytest.approx(rl, rel=1e-5)
    assert s.rho_star_right == pytest.approx(rr, rel=1e-5)
    po, uo = _oracle(left, right, G14)
    assert s.p_star == pytest.approx(po, rel=1e-13)  # see test_matches_oracle
    assert abs(s.p_star - p) > 5e-3  # the published 1691.64 is NOT this problem's p* to 6 digits


ORACLE_CASES = [
    (TORO[1][0], TORO[1][1], G14),
    (TORO[2][0], TORO[2][1], G14),
    (TORO[3][0], TORO[3][1], G14),
    (TORO[4][0], TORO[4][1], G14),
    (TORO[5][0], TORO[5][1], G14),
    ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 5.0 / 3.0),  # Sod 5/3
    ((1.0, math.sqrt(5 / 3), 1.0), (1.0, -math.sqrt(5 / 3), 1.0), 5.0 / 3.0),  # colliding streams
    ((1.0, 0.0, 1e-6), (1.0, 0.0, 1e6), 1.4),  # 12 decades of pressure ratio
    ((1.0, -3.0, 1.0), (1.0, 3.0, 1.0), 1.4),  # close to vacuum generation
]


@pytest.mark.parametrize("left,right,gamma", ORACLE_CASES)
def test_matches_oracle(left, right, gamma):
    s = star_state(left, right, gamma)
    po, uo = _oracle(left, right, gamma)
    # p* is iterated to a relative change of 1e-14 (exact.PSTAR_RTOL) and f is
    # evaluated in doubles; 1e-13 leaves a factor 10 for the round-off in f
    # (measured worst: 1.7e-15, test 2).
    assert s["p_star"] == pytest.approx(po, rel=1e-13)
    # u* = (uL+uR)/2 + (fR-fL)/2 loses digits by cancellation when u* ~ 0:
    # compare on the scale of the velocities in the problem.
    c_max = max(math.sqrt(gamma * left[2] / left[0]), math.sqrt(gamma * right[2] / right[0]))
    scale = max(abs(left[1]), abs(right[1]), c_max)
    assert abs(s["v_star"] - uo) <= 1e-13 * scale
    assert s["iterations"] <= 10  # Newton from the adaptive guess: 1-5 measured


def test_pstar_converged_to_round_off():
    # One more Newton step from the returned p* changes it by less than 1e-14 relative.
    for left, right, gamma in ORACLE_CASES:
        s = star_state(left, right, gamma)
        p = s["p_star"]
        cl = math.sqrt(gamma * left[2] / left[0])
        cr = math.sqrt(gamma * right[2] / right[0])
        fl, dl = ideal._f_K(p, left[0], left[2], cl, gamma)
        fr, dr = ideal._f_K(p, right[0], right[2], cr, gamma)
        step = (fl + fr + right[1] - left[1]) / (dl + dr)
        assert abs(step) <= exact.PSTAR_RTOL * p


# ---------------------------------------------------------------- Rankine-Hugoniot


def _fluxes(rho, v, P, u, S):
    """Mass, momentum and energy fluxes in the frame of a wave moving at S."""
    w = v - S
    return np.array([rho * w, rho * w * w + P, w * (rho * (u + 0.5 * w * w) + P)])


def _shock_sides(sol, side, t):
    """(upstream, downstream) sample positions either side of a shock."""
    S = sol.left_shock_speed if side == "left" else sol.right_shock_speed
    xs = sol.x0 + S * t
    d = 0.01 * abs(S - sol.contact_speed) * t  # 1% of the way to the contact
    return (xs - d, xs + d) if side == "left" else (xs + d, xs - d)


SHOCKS = [(1, "right"), (3, "right"), (4, "left"), (5, "left"), (5, "right")]


@pytest.mark.parametrize("test,side", SHOCKS)
def test_rankine_hugoniot(test, side):
    left, right, t = TORO[test]
    pre = riemann(0.0, t, left, right, G14, x0=X0)
    xu, xd = _shock_sides(pre, side, t)
    s = riemann(np.array([xu, xd]), t, left, right, G14, x0=X0)
    S = s.left_shock_speed if side == "left" else s.right_shock_speed
    up = _fluxes(s.rho[0], s.v[0], s.P[0], s.u[0], S)
    down = _fluxes(s.rho[1], s.v[1], s.P[1], s.u[1], S)
    # the upstream sample is the initial state untouched:
    assert (s.rho[0], s.v[0], s.P[0]) == (left if side == "left" else right)
    # 1e-10 relative (the brief's bound); measured worst 1.8e-15 (test 4).
    np.testing.assert_allclose(down, up, rtol=1e-10, atol=0)


def test_rankine_hugoniot_sod53():
    t = 0.2
    pre = sod(0.0, t)
    xu, xd = _shock_sides(pre, "right", t)
    s = sod(np.array([xu, xd]), t)
    S = s.right_shock_speed
    np.testing.assert_allclose(  # 1e-10 as above
        _fluxes(s.rho[1], s.v[1], s.P[1], s.u[1], S), _fluxes(s.rho[0], s.v[0], s.P[0], s.u[0], S), rtol=1e-10
    )


@pytest.mark.parametrize("test", [1, 2, 3, 4, 5])
def test_contact_has_continuous_pressure_and_velocity(test):
    left, right, t = TORO[test]
    pre = riemann(0.0, t, left, right, G14, x0=X0)
    xc = pre.contact_position
    eps = 1e-9 * t * max(1.0, abs(pre.contact_speed))
    s = riemann(np.array([xc - eps, xc + eps]), t, left, right, G14, x0=X0)
    assert s.P[0] == s.P[1] == s.p_star  # both sides are the star state, set from the same number
    assert s.v[0] == s.v[1] == s.v_star
    assert (s.rho[0], s.rho[1]) == (s.rho_star_left, s.rho_star_right)


# ---------------------------------------------------------------- Sod


def test_sod_gamma53():
    s = sod(0.0, 0.2)
    # The brief quotes p* = 0.29394, v* = 0.84120: the decimal oracle gives
    # p* = 0.2939451877 and v* = 0.8411948522, which round to 0.29395 and
    # 0.84119; the quoted values are one unit off in the last digit.
    po, uo = _oracle((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 5.0 / 3.0)
    assert s.p_star == pytest.approx(po, rel=1e-13)  # as in test_matches_oracle
    assert abs(s.v_star - uo) <= 1e-13 * math.sqrt(5 / 3)
    assert_rounds_to(s.p_star, "0.29395")
    assert_rounds_to(s.v_star, "0.84119")
    assert abs(s.p_star - 0.29394) < 1e-5 and abs(s.v_star - 0.84120) < 1e-5  # the brief's, to one unit
    assert_rounds_to(s.rho_star_left, "0.47969")  # the brief's digits, half a unit
    assert_rounds_to(s.rho_star_right, "0.22981")
    assert (s.left_wave, s.right_wave) == ("rarefaction", "shock")


def test_sod_profile_regions():
    t = 0.2
    x = np.linspace(-0.5, 0.5, 2001)
    s = sod(x, t)
    assert s.x0 == 0.0 and s.gamma == 5.0 / 3.0
    left = x < s.position(s.left_head_speed)
    right = x > s.right_shock_position
    np.testing.assert_array_equal(s.rho[left], 1.0)
    np.testing.assert_array_equal(s.P[left], 1.0)
    np.testing.assert_array_equal(s.rho[right], 0.125)
    np.testing.assert_array_equal(s.P[right], 0.1)
    plateau_l = (x > s.position(s.left_tail_speed)) & (x < s.contact_position)
    plateau_r = (x > s.contact_position) & (x < s.right_shock_position)
    np.testing.assert_array_equal(s.rho[plateau_l], s.rho_star_left)
    np.testing.assert_array_equal(s.rho[plateau_r], s.rho_star_right)
    np.testing.assert_array_equal(s.P[plateau_l | plateau_r], s.p_star)
    assert np.all(np.diff(s.rho) <= 0)  # Sod's density falls monotonically left to right
    np.testing.assert_allclose(s.u, s.P / ((s.gamma - 1) * s.rho), rtol=1e-15)  # definition


def test_sod_gamma14_is_toro1():
    a = sod(np.linspace(-0.5, 0.5, 101), 0.2, gamma=1.4)
    b = riemann(np.linspace(-0.5, 0.5, 101), 0.2, (1, 0, 1), (0.125, 0, 0.1), 1.4)
    np.testing.assert_array_equal(a.rho, b.rho)
    assert_rounds_to(a.p_star, TORO_STAR[1][0])


def test_sod_x0_shifts_the_solution():
    x = np.linspace(-0.5, 0.5, 257)
    a = sod(x, 0.1)
    b = sod(x + 0.25, 0.1, x0=0.25)
    # S = (x - x0)/t is recomputed from shifted positions: 1e-12 covers the
    # round-off of the shift (measured 0 for these dyadic-ish points).
    np.testing.assert_allclose(b.rho, a.rho, rtol=1e-12)


# ---------------------------------------------------------------- rarefactions


def _fan_points(sol, side, n=50):
    if side == "left":
        a, b = sol.left_head_speed, sol.left_tail_speed
    else:
        a, b = sol.right_tail_speed, sol.right_head_speed
    # strictly inside the fan
    return sol.x0 + sol.t * np.linspace(a, b, n + 2)[1:-1]


@pytest.mark.parametrize(
    "left,right,gamma,t,side",
    [
        ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 5 / 3, 0.2, "left"),  # Sod 5/3
        (TORO[1][0], TORO[1][1], G14, 0.25, "left"),
        (TORO[2][0], TORO[2][1], G14, 0.15, "left"),
        (TORO[2][0], TORO[2][1], G14, 0.15, "right"),
        (TORO[3][0], TORO[3][1], G14, 0.012, "left"),
        (TORO[4][0], TORO[4][1], G14, 0.035, "right"),
        ((1.0, -4.0, 0.4), (1.0, 4.0, 0.4), G14, 0.1, "left"),  # fan into vacuum
        ((1.0, -4.0, 0.4), (1.0, 4.0, 0.4), G14, 0.1, "right"),
    ],
)
def test_rarefaction_fan(left, right, gamma, t, side):
    s0 = riemann(0.0, t, left, right, gamma, x0=0.0)
    x = _fan_points(s0, side)
    s = riemann(x, t, left, right, gamma, x0=0.0)
    K = left if side == "left" else right
    c = np.sqrt(gamma * s.P / s.rho)
    cK = math.sqrt(gamma * K[2] / K[0])
    # Isentropic: P/rho^gamma is the undisturbed state's.  1e-12 relative
    # allows the round-off of the powers in the fan formula (measured 4e-16).
    np.testing.assert_allclose(s.P / s.rho**gamma, K[2] / K[0] ** gamma, rtol=1e-12)
    S = (x - s.x0) / t
    if side == "left":
        # Riemann invariant across a left fan: v + 2c/(gamma-1); the fan is
        # centred, so the left-going characteristic speed v - c equals x/t.
        # Absolute tolerance 1e-12 of the velocity scale (round-off, measured 1.5e-15).
        scale = abs(K[1]) + cK
        np.testing.assert_allclose(s.v + 2 * c / (gamma - 1), K[1] + 2 * cK / (gamma - 1), rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(s.v - c, S, rtol=0, atol=1e-12 * scale)
    else:
        scale = abs(K[1]) + cK
        np.testing.assert_allclose(s.v - 2 * c / (gamma - 1), K[1] - 2 * cK / (gamma - 1), rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(s.v + c, S, rtol=0, atol=1e-12 * scale)


def test_rarefaction_fan_is_continuous_at_head_and_tail():
    t = 0.2
    s0 = sod(0.0, t)
    eps = 1e-10
    xs = s0.position(np.array([s0.left_head_speed, s0.left_tail_speed]))
    a = sod(xs - eps, t)
    b = sod(xs + eps, t)
    # a jump over 2e-10 in x inside a fan of slope |drho/dx| ~ 3 moves rho by
    # ~1e-9; 1e-8 absolute means "continuous", a real jump would be >= 1e-2.
    np.testing.assert_allclose(a.rho, b.rho, rtol=0, atol=1e-8)
    np.testing.assert_allclose(a.v, b.v, rtol=0, atol=1e-8)
    np.testing.assert_allclose(a.P, b.P, rtol=0, atol=1e-8)


# ---------------------------------------------------------------- vacuum


def test_vacuum_generation():
    left, right, g, t = (1.0, -4.0, 0.4), (1.0, 4.0, 0.4), G14, 0.1
    x = np.arange(-1024, 1025) / 1024.0  # dyadic, exactly symmetric about 0
    s = riemann(x, t, left, right, g)
    c = math.sqrt(g * 0.4)
    front = 4.0 - 2 * c / (g - 1)  # Toro sec. 4.6: S*_R = u_R - 2c_R/(gamma-1), S*_L = -S*_R here
    assert s.vacuum
    assert s.vacuum_left_speed == pytest.approx(-front, rel=1e-15)
    assert s.vacuum_right_speed == pytest.approx(front, rel=1e-15)
    for a in (s.rho, s.v, s.P, s.u):
        assert np.all(np.isfinite(a))
    inside = np.abs(x) < front * t
    assert inside.sum() > 10
    np.testing.assert_array_equal(s.rho[inside], 0.0)  # exactly vacuum
    np.testing.assert_array_equal(s.P[inside], 0.0)
    np.testing.assert_array_equal(s.u[inside], 0.0)
    np.testing.assert_array_equal(s.v[inside], 0.0)
    assert np.all(s.rho[~inside] > 0) and np.all(s.P[~inside] > 0)
    assert s.p_star == 0.0 and math.isnan(s.v_star) and math.isnan(s.contact_speed)
    assert (s.left_wave, s.right_wave) == ("rarefaction", "rarefaction")
    # symmetric problem: exactly symmetric profile
    np.testing.assert_array_equal(s.rho, s.rho[::-1])


def test_vacuum_generation_threshold():
    # eq. 4.40: a vacuum forms iff 2(cL+cR)/(gamma-1) <= uR - uL.  Just below
    # the threshold there is a tiny positive p*; at and above it, none.
    g = 1.4
    c = math.sqrt(g * 0.4)
    ucrit = 2 * c / (g - 1)  # each side moves away at ucrit: du = 2*ucrit
    below = star_state((1.0, -ucrit * (1 - 1e-3), 0.4), (1.0, ucrit * (1 - 1e-3), 0.4), g)
    assert below["p_star"] > 0 and math.isnan(below["vacuum_left_speed"])
    at = star_state((1.0, -ucrit, 0.4), (1.0, ucrit, 0.4), g)
    assert at["p_star"] == 0.0 and at["vacuum_left_speed"] == at["vacuum_right_speed"] == 0.0


@pytest.mark.parametrize("side", ["left", "right"])
def test_vacuum_initial_state(side):
    g, t = G14, 0.1
    gas = (1.0, 0.5, 1.0)
    c = math.sqrt(g)
    x = np.linspace(-1.5, 1.5, 3001)
    if side == "right":  # gas | vacuum
        s = riemann(x, t, gas, (0.0, 0.0, 0.0), g)
        front = 0.5 + 2 * c / (g - 1)  # Toro sec. 4.6, front of a right vacuum
        assert s.vacuum_left_speed == pytest.approx(front, rel=1e-15) and s.vacuum_right_speed == math.inf
        assert (s.left_wave, s.right_wave) == ("rarefaction", "none")
        vac = x >= front * t
        untouched = x <= (0.5 - c) * t
    else:  # vacuum | gas (the mirror image)
        s = riemann(x, t, (0.0, 0.0, 0.0), (1.0, -0.5, 1.0), g)
        front = -0.5 - 2 * c / (g - 1)
        assert s.vacuum_right_speed == pytest.approx(front, rel=1e-15) and s.vacuum_left_speed == -math.inf
        assert (s.left_wave, s.right_wave) == ("none", "rarefaction")
        vac = x <= front * t
        untouched = x >= (-0.5 + c) * t
    for a in (s.rho, s.v, s.P, s.u):
        assert np.all(np.isfinite(a))
    np.testing.assert_array_equal(s.rho[vac], 0.0)
    assert np.all(s.rho[~vac] > 0)
    np.testing.assert_array_equal(s.rho[untouched], 1.0)
    if side == "left":
        return
    m = riemann(-x, t, (0.0, 0.0, 0.0), (1.0, -0.5, 1.0), g)  # mirror of the right-vacuum problem
    np.testing.assert_allclose(m.rho, s.rho, rtol=1e-14, atol=1e-300)  # same formulas mirrored: round-off only
    np.testing.assert_allclose(m.v, -s.v, rtol=1e-14, atol=1e-14)


# ---------------------------------------------------------------- test 2 and test 5


def test_toro2_symmetric_and_finite():
    left, right, t = TORO[2]
    d = np.arange(0, 33) / 64.0  # dyadic offsets: x0 +- d and (x - x0) are exact
    a = riemann(X0 + d, t, left, right, G14, x0=X0)
    b = riemann(X0 - d, t, left, right, G14, x0=X0)
    for s in (a, b):
        for q in (s.rho, s.v, s.P, s.u):
            assert np.all(np.isfinite(q))
        assert np.all(s.rho > 0) and np.all(s.P > 0)  # near vacuum, never vacuum
    np.testing.assert_array_equal(a.rho, b.rho)  # the problem is exactly mirror symmetric
    np.testing.assert_array_equal(a.P, b.P)
    np.testing.assert_array_equal(a.v, -b.v)
    assert a.v_star == 0.0
    assert a.rho[0] == a.rho_star_left == a.rho_star_right
    assert_rounds_to(a.rho[0], "0.02185")  # Toro Table 4.2


@pytest.mark.parametrize("test", [1, 2, 3, 4, 5])
def test_mirror_symmetry(test):
    # Reflecting x -> 2 x0 - x and swapping/negating the states gives the
    # mirrored solution.  The solver is written so that this is exact: same
    # sums in the same order, dyadic sample points.
    left, right, t = TORO[test]
    x = X0 + np.arange(-64, 65) / 128.0
    a = riemann(x, t, left, right, G14, x0=X0)
    mleft, mright = (right[0], -right[1], right[2]), (left[0], -left[1], left[2])
    b = riemann(2 * X0 - x, t, mleft, mright, G14, x0=X0)
    for q in (a.rho, a.v, a.P, a.u):
        assert np.all(np.isfinite(q))
    np.testing.assert_array_equal(a.rho, b.rho)
    np.testing.assert_array_equal(a.P, b.P)
    np.testing.assert_array_equal(a.v, -b.v)
    assert a.p_star == b.p_star and a.v_star == -b.v_star


def test_toro5_left_shock_moves_right():
    # The feature simple shock-tube codes miss: both waves are shocks and the
    # "left" shock travels to the right (Toro: S_L = 0.79 for test 5).
    left, right, t = TORO[5]
    s = riemann(np.array([X0 + 0.5 * 0.7896 * t, X0 + 1.5 * 0.7896 * t]), t, left, right, G14, x0=X0)
    assert s.left_wave == "shock" and s.left_shock_speed > 0
    assert s.left_shock_speed == pytest.approx(0.7896, rel=1e-4)  # measured 0.789594; 4 digits
    assert (s.rho[0], s.v[0], s.P[0]) == left  # right of x0, still the left state
    assert s.rho[1] == s.rho_star_left and s.P[1] == s.p_star


def test_t_zero_and_scalar_input():
    s = riemann(np.array([-0.1, 0.0, 0.1]), 0.0, (1, 0, 1), (0.125, 0, 0.1), 1.4)
    np.testing.assert_array_equal(s.rho, [1.0, 0.125, 0.125])  # x < x0 left, x >= x0 right
    np.testing.assert_array_equal(s.P, [1.0, 0.1, 0.1])
    assert s.p_star == star_state((1, 0, 1), (0.125, 0, 0.1), 1.4)["p_star"]
    s = sod(0.1, 0.2)
    assert s.rho.shape == () and float(s.rho) == s.rho_star_left
    s = sod([[-0.4, 0.4]], 0.2)
    assert s.rho.shape == (1, 2)


@pytest.mark.parametrize(
    "kwargs",
    [
        dict(left=(1, 0, 1), right=(1, 0, 1), gamma=1.0),
        dict(left=(1, 0, 1), right=(1, 0, 1), gamma=float("nan")),
        dict(left=(-1, 0, 1), right=(1, 0, 1), gamma=1.4),
        dict(left=(1, 0, -1), right=(1, 0, 1), gamma=1.4),
        dict(left=(0, 0, 1), right=(1, 0, 1), gamma=1.4),
        dict(left=(1, 0, 0), right=(1, 0, 1), gamma=1.4),
        dict(left=(1, float("inf"), 1), right=(1, 0, 1), gamma=1.4),
        dict(left=(1, 0), right=(1, 0, 1), gamma=1.4),
        dict(left=(0, 0, 0), right=(0, 0, 0), gamma=1.4),
        dict(left=(1, 0, 1), right=(1, 0, 1), gamma=1.4, t=-1.0),
        dict(left=(1, 0, 1), right=(1, 0, 1), gamma=1.4, x=[0.0, float("nan")]),
    ],
)
def test_riemann_rejects_bad_input(kwargs):
    kwargs = dict(kwargs)
    x = kwargs.pop("x", [0.0])
    t = kwargs.pop("t", 0.1)
    with pytest.raises(InvalidParameterError):
        riemann(x, t, **kwargs)
    with pytest.raises(ValueError):  # InvalidParameterError is a ValueError
        riemann(x, t, **kwargs)


# ---------------------------------------------------------------- colliding streams


def test_colliding_streams_isothermal_plateau():
    s = colliding_streams(np.linspace(-3, 3, 601), 1.0, 1.0, 1.0, 1.0)
    # v0 = c = 1: rho1 = (3 + sqrt 5)/2 = 2.618..., s = (sqrt 5 - 1)/2 (module header).
    assert s.rho_plateau == pytest.approx((3 + math.sqrt(5)) / 2, rel=1e-15)  # closed form, round-off
    assert s.shock_speed == pytest.approx((math.sqrt(5) - 1) / 2, rel=1e-15)
    assert_rounds_to(s.rho_plateau, "2.618")  # the brief's number
    assert s.P_plateau == s.rho_plateau  # c^2 = 1
    assert s.isothermal and s.gamma is None
    assert np.all(np.isnan(s.u))  # no u0 given
    assert s.wall_signal_speed == 2.0


def test_colliding_streams_ideal_plateau():
    g = 5 / 3
    v0 = math.sqrt(g)
    s = colliding_streams(np.linspace(-3, 3, 601), 1.0, 1.0, v0, 1.0, gamma=g)
    assert_rounds_to(s.rho_plateau, "2.151")  # the brief's number (2.1513878 computed)
    # The same problem through the Riemann solver: two shocks, v* = 0.
    r = riemann(0.0, 1.0, (1.0, v0, 1.0), (1.0, -v0, 1.0), g)
    assert (r.left_wave, r.right_wave) == ("shock", "shock")
    # Two independent routes (closed form vs Newton on f): agree to the
    # iteration's 1e-14 plus round-off, 1e-13.
    assert r.p_star == pytest.approx(s.P_plateau, rel=1e-13)
    assert r.rho_star_right == pytest.approx(s.rho_plateau, rel=1e-13)
    assert r.right_shock_speed == pytest.approx(s.shock_speed, rel=1e-13)
    assert r.left_shock_speed == pytest.approx(-s.shock_speed, rel=1e-13)
    assert r.v_star == 0.0  # exactly: the problem is mirror symmetric
    assert s.u_plateau == pytest.approx(s.P_plateau / ((g - 1) * s.rho_plateau), rel=1e-15)


@pytest.mark.parametrize(
    "rho0,v0,P0,gamma",
    [
        (1.0, 1.0, 1.0, None),
        (1.0, 3.0, 1.0, None),
        (2.0, 0.1, 0.5, None),
        (1.0, math.sqrt(5 / 3), 1.0, 5 / 3),
        (1.0, 10.0, 1.0, 5 / 3),
        (0.5, 0.3, 2.0, 1.4),
    ],
)
def test_colliding_streams_jump_conditions(rho0, v0, P0, gamma):
    t = 1.0
    s0 = colliding_streams(0.0, t, rho0, v0, P0, gamma=gamma, u0=1.0)
    xs = s0.shock_position
    x = np.array([xs + 0.01, xs - 0.01, -xs - 0.01, -xs + 0.01])
    s = colliding_streams(x, t, rho0, v0, P0, gamma=gamma, u0=1.0)
    assert (s.rho[0], s.v[0], s.P[0]) == (rho0, -v0, P0)  # upstream of the right shock
    assert (s.rho[1], s.v[1], s.P[1]) == (s.rho_plateau, 0.0, s.P_plateau)
    S = s.shock_speed
    if gamma is None:
        u_up = u_dn = 0.0  # energy is not conserved across an isothermal shock
    else:
        u_up, u_dn = s.u[0], s.u[1]
    up = _fluxes(s.rho[0], s.v[0], s.P[0], u_up, S)
    dn = _fluxes(s.rho[1], s.v[1], s.P[1], u_dn, S)
    n = 2 if gamma is None else 3
    # mass, momentum (and energy for the ideal gas) fluxes balance: 1e-12
    # relative (closed forms, round-off only; measured 2e-16).
    np.testing.assert_allclose(dn[:n], up[:n], rtol=1e-12)
    # left shock: the mirror image
    assert (s.rho[2], s.v[2]) == (rho0, v0) and s.rho[3] == s.rho_plateau
    assert S > 0 and s.rho_plateau > rho0 and s.P_plateau > P0


def test_colliding_streams_profile():
    x = np.linspace(-3, 3, 601)
    s = colliding_streams(x, 1.0, 1.0, 1.0, 1.0, u0=1.5)
    plateau = np.abs(x) <= s.shock_speed
    np.testing.assert_array_equal(s.rho[plateau], s.rho_plateau)
    np.testing.assert_array_equal(s.v[plateau], 0.0)
    np.testing.assert_array_equal(s.rho[~plateau], 1.0)
    np.testing.assert_array_equal(s.v[~plateau & (x < 0)], 1.0)
    np.testing.assert_array_equal(s.v[~plateau & (x > 0)], -1.0)
    np.testing.assert_array_equal(s.u, 1.5)  # isothermal: u stays u0
    np.testing.assert_array_equal(s.rho, s.rho[::-1])
    np.testing.assert_array_equal(s.v, -s.v[::-1])
    # t = 0: the initial streams, v = 0 for a particle exactly at 0 (docs/physics.md section 14.3)
    s = colliding_streams(np.array([-0.1, 0.0, 0.1]), 0.0, 1.0, 1.0, 1.0)
    np.testing.assert_array_equal(s.v, [1.0, 0.0, -1.0])
    np.testing.assert_array_equal(s.rho, 1.0)
    # ideal gas: u from the EOS on both sides
    g = 5 / 3
    s = colliding_streams(x, 1.0, 1.0, math.sqrt(g), 1.0, gamma=g)
    np.testing.assert_allclose(s.u, s.P / ((g - 1) * s.rho), rtol=1e-15)
    assert s.u[0] == 1.0 / (g - 1)


def test_colliding_streams_weak_limit():
    # v0 -> 0: the shocks become sound waves (speed c) of vanishing amplitude.
    s = colliding_streams(0.0, 1.0, 1.0, 1e-8, 1.0)
    assert s.shock_speed == pytest.approx(1.0, rel=1e-7)  # s = c - v0/2 + O(v0^2)
    s = colliding_streams(0.0, 1.0, 1.0, 1e-8, 1.0, gamma=1.4)
    assert s.shock_speed == pytest.approx(math.sqrt(1.4), rel=1e-7)


@pytest.mark.parametrize(
    "args,kwargs",
    [
        ((1.0, -1.0, 1.0), {}),
        ((0.0, 1.0, 1.0), {}),
        ((1.0, 1.0, 0.0), {}),
        ((1.0, 1.0, 1.0), dict(gamma=1.0)),
        ((1.0, float("nan"), 1.0), {}),
    ],
)
def test_colliding_streams_rejects_bad_input(args, kwargs):
    with pytest.raises(InvalidParameterError):
        colliding_streams([0.0], 1.0, *args, **kwargs)


# ---------------------------------------------------------------- norms


def test_norms_on_simple_arrays():
    values = np.array([1.0, 2.0, 3.0, 4.0])
    ref = np.ones(4)  # differences 0, 1, 2, 3
    assert l1(values, ref) == 1.5  # (0+1+2+3)/4, exact in binary
    assert l2(values, ref) == math.sqrt(3.5)  # sqrt((0+1+4+9)/4)
    assert linf(values, ref) == 3.0
    assert l1(ref, values) == 1.5  # symmetric
    m = np.array([True, True, False, False])
    assert (l1(values, ref, m), l2(values, ref, m), linf(values, ref, m)) == (0.5, math.sqrt(0.5), 1.0)
    x = np.array([-1.0, -0.5, 0.5, 1.0])
    e = errors(x, values, ref)
    assert e == dict(l1=1.5, l2=math.sqrt(3.5), linf=3.0, n=4)
    e = errors(x, values, ref, mask=(-0.75, 0.75))  # tuple: window
    assert e == dict(l1=1.5, l2=math.sqrt(2.5), linf=2.0, n=2)
    e = errors(x, values, ref, mask=window(x, -2, 0))
    assert e["n"] == 2 and e["linf"] == 1.0
    assert math.isnan(l1([1.0, float("nan")], [1.0, 1.0]))  # non-finite propagates


def test_window_and_interior():
    x = np.array([-0.5, -0.4, -0.3, 0.0, 0.3, 0.4, 0.5])
    np.testing.assert_array_equal(window(x, -0.4, 0.4), [False, False, True, True, True, False, False])  # open
    np.testing.assert_array_equal(interior(x, 1.0, 0.1), window(x, -0.4, 0.4))
    np.testing.assert_array_equal(interior(x, 1.0, 0.0), [False, True, True, True, True, True, False])


def test_norms_reject_bad_input():
    with pytest.raises(InvalidParameterError):
        l1([1.0, 2.0], [1.0])
    with pytest.raises(InvalidParameterError):
        l1([1.0, 2.0], [1.0, 2.0], mask=[False, False])
    with pytest.raises(InvalidParameterError):
        l1([1.0, 2.0], [1.0, 2.0], mask=[1, 0])
    with pytest.raises(InvalidParameterError):
        l1([1.0, 2.0], [1.0, 2.0], mask=[True])
    with pytest.raises(InvalidParameterError):
        errors([0.0], [1.0, 2.0], [1.0, 2.0])
    with pytest.raises(InvalidParameterError):
        errors([0.0, 1.0], [1.0, 2.0], [1.0, 2.0], mask=(0.0, 1.0, 2.0))
    with pytest.raises(InvalidParameterError):
        interior([0.0], 1.0, 0.5)
    with pytest.raises(InvalidParameterError):
        interior([0.0], 1.0, -0.1)


def test_sod_density_error_of_exact_is_zero_and_of_shift_is_small():
    # End-to-end use as the SPH tests will: an interior window, L1 of density.
    x = (np.arange(400) + 0.5) / 400 - 0.5
    ex = sod(x, 0.2)
    mask = interior(x, 1.0, 0.1)
    assert errors(x, ex.rho, ex.rho, mask) == dict(l1=0.0, l2=0.0, linf=0.0, n=int(mask.sum()))
    shifted = sod(x - 0.01, 0.2).rho
    e = errors(x, shifted, ex.rho, mask)
    assert 0 < e["l1"] < e["l2"] < e["linf"] < 1  # ordering of the norms for a localized error


@pytest.mark.parametrize("seed", range(4))
def test_random_states_against_oracle(seed):
    # Random states over 8 decades of density and 12 of pressure, speeds up
    # to ~100: every wave pattern, including vacuum generation, shows up.
    rng = np.random.default_rng(seed)
    for _ in range(25):
        g = float(rng.choice([1.1, 1.4, 5 / 3, 3.0]))
        left = (10 ** rng.uniform(-4, 4), rng.normal() * 10 ** rng.uniform(-2, 2), 10 ** rng.uniform(-6, 6))
        right = (10 ** rng.uniform(-4, 4), rng.normal() * 10 ** rng.uniform(-2, 2), 10 ** rng.uniform(-6, 6))
        c_max = max(math.sqrt(g * left[2] / left[0]), math.sqrt(g * right[2] / right[0]))
        scale = max(abs(left[1]), abs(right[1]), c_max)
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # no overflow / invalid-value warnings while sampling
            s = riemann(np.linspace(-2, 2, 101) * scale, 1.0, left, right, g)
        for q in (s.rho, s.v, s.P, s.u):
            assert np.all(np.isfinite(q))
        assert np.all(s.rho >= 0) and np.all(s.P >= 0)
        if s.vacuum:
            continue
        po, uo = _oracle(left, right, g)
        if s.p_star == 0.0:  # p* below exact._P_TINY max(pL, pR), returned as 0
            assert po < ideal._P_TINY * max(left[2], right[2])
            continue
        # Near vacuum p* is ill-conditioned: the round-off in f (eps times its
        # largest term) moves the root by that over p f'(p).  Allow 10 times
        # that on top of the 1e-13 of test_matches_oracle (worst measured over
        # 1300 wider-range cases, gamma down to 1.01: 0.11 of this bound).
        cl = math.sqrt(g * left[2] / left[0])
        cr = math.sqrt(g * right[2] / right[0])
        fl, dl = ideal._f_K(po, left[0], left[2], cl, g)
        fr, dr = ideal._f_K(po, right[0], right[2], cr, g)
        eps = np.finfo(float).eps
        cond = (abs(fl) + abs(fr) + abs(right[1] - left[1])) / (po * (dl + dr))
        assert s.p_star == pytest.approx(po, rel=1e-13 + 10 * eps * cond)
        # u*: f_K is at most ~2c/(gamma-1) = 20 c here, so round-off stays below
        # 1e-13 scale (worst measured over the same cases: 1.2e-14 scale).
        assert abs(s.v_star - uo) <= 1e-13 * scale
        # worst measured over 16000 wider-range cases (gamma 1.01-3): 17 iterations
        assert s.iterations <= 20


def test_pstar_below_double_range_is_zero():
    # gamma = 1.01 near cavitation: p* ~ (...)^(2 gamma/(gamma-1)) = (...)^202
    # is below 1e-290 max(pL, pR); it is returned as 0 (exact._P_TINY) with u*
    # from f_K(0) = -2 c_K/(gamma-1) in eq. 4.9, and the profile stays finite.
    left = (735.205911820562, -93.3621950421237, 1507.6082374415446)
    right = (1.5387764510809978, 501.909332902456, 3.905087595376884)
    g = 1.01
    cl, cr = math.sqrt(g * left[2] / left[0]), math.sqrt(g * right[2] / right[0])
    assert 2 * (cl + cr) / (g - 1) > right[1] - left[1]  # eq. 4.40 holds: no vacuum in exact arithmetic
    s = riemann(np.linspace(-1000, 1000, 201), 1.0, left, right, g)
    assert s.p_star == 0.0 and not s.vacuum
    assert s.v_star == pytest.approx(0.5 * (left[1] + right[1]) + (cl - cr) / (g - 1), rel=1e-15)  # eq. 4.9, round-off
    for q in (s.rho, s.v, s.P, s.u):
        assert np.all(np.isfinite(q))
    assert np.all(s.rho >= 0) and s.rho[0] == left[0] and s.rho[-1] == right[0]
