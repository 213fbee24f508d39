"""Tests of sphpy.exact.godunov, the MUSCL-Hancock/HLLC reference solver (docs/physics.md 17.7).

Measured on this machine (2 cores, other jobs running), L1(rho) against
sphpy.exact.riemann on Toro's five tests (14.8, on [-0.5, 0.5], transmissive
ends), MC limiter, and the fitted order over 100-800 cells:

    test   100 cells  200       400       800       order   time at 800 cells
    1      4.50e-3    2.42e-3   1.31e-3   7.32e-4   0.87    0.17 s (549 steps)
    2      1.33e-2    7.72e-3   4.77e-3   2.82e-3   0.75    0.11 s
    3      1.18e-1    7.00e-2   3.30e-2   1.80e-2   0.91    0.14 s
    4      1.10e-1    6.40e-2   3.36e-2   2.04e-2   0.81    0.16 s
    5      3.69e-1    2.10e-1   1.24e-1   8.14e-2   0.73    0.37 s

A shock-capturing scheme converges at first order in L1 at a shock and at
order p/(p + 1) = 2/3 at a contact for a scheme of order p = 2 (the contact
is not steepened; Harten 1989, J. Comput. Phys. 83, 148): orders between
those two are the expected ones.
"""

import math

import numpy as np
import pytest

from sphpy import exact
from sphpy.exact import godunov
from sphpy.errors import InvalidParameterError

from conftest import TORO

G = 1.4
# physics.md 14.8 (Toro table 4.1: conftest.TORO), x0 = 0 here
CELLS = (100, 200, 400, 800)


def riemann_run(test, n, lo=-0.5, hi=0.5, ends=("transmissive", "transmissive"), t=None, limiter="mc"):
    left, right, t_end = TORO[test]
    x = godunov.cell_centres((lo, hi, n))
    state = [np.where(x < 0.0, a, b) for a, b in zip(left, right)]
    return godunov.solve(*state, (lo, hi, n), t_end if t is None else t, G, ends=ends, limiter=limiter)


@pytest.mark.parametrize("test", sorted(TORO))
def test_toro_tests_converge_at_about_first_order(test):
    left, right, t_end = TORO[test]
    errs = []
    for n in CELLS:
        s = riemann_run(test, n)
        assert s.t == t_end
        errs.append(exact.l1(s.rho, exact.riemann(s.x, t_end, left, right, G).rho))
    assert all(b < a for a, b in zip(errs, errs[1:])), errs  # decreasing at every halving of dx
    order = -np.polyfit(np.log(CELLS), np.log(errs), 1)[0]
    # between the contact's 2/3 and the shock's 1 (module header), with 0.1 for
    # the fit's scatter (measured 0.73-0.91)
    assert 0.6 <= order <= 1.1, (order, errs)


@pytest.mark.parametrize("limiter", godunov.LIMITERS)
def test_minmod_is_more_diffusive_than_mc(limiter):
    """Both limiters converge on Sod; minmod's error is the larger (it clips slopes MC keeps)."""
    left, right, t_end = TORO[1]
    s = riemann_run(1, 400, limiter=limiter)
    err = exact.l1(s.rho, exact.riemann(s.x, t_end, left, right, G).rho)
    mc = exact.l1(riemann_run(1, 400).rho, exact.riemann(s.x, t_end, left, right, G).rho)
    assert err <= 2.5e-3  # twice the measured 1.31e-3 (MC) / 1.7e-3 (minmod) at 400 cells
    assert err >= mc


def test_reflecting_ends_conserve_mass_and_energy_to_round_off():
    """Sod in a closed box, run until the waves have bounced off both walls several times."""
    n = 200
    left, right, _ = TORO[1]
    x = godunov.cell_centres((-0.5, 0.5, n))
    state = [np.where(x < 0.0, a, b) for a, b in zip(left, right)]
    ends = ("reflecting", "reflecting")
    s0 = godunov.solve(*state, (-0.5, 0.5, n), 0.0, G, ends=ends)
    s = godunov.solve(*state, (-0.5, 0.5, n), 2.0, G, ends=ends)
    assert s.steps > 500  # t = 2: about six crossings of the box by the shock
    (m0, _, e0), (m1, _, e1) = s0.totals(), s.totals()
    # the end fluxes are exactly 0: each step's sum changes by the round-off of
    # n additions, ~sqrt(steps) n ulps in a random walk: 1e-12 is ~100x that
    assert abs(m1 - m0) <= 1e-12 * m0
    assert abs(e1 - e0) <= 1e-12 * e0


def test_momentum_changes_by_the_wall_pressures():
    """Until the waves reach the walls, d(momentum)/dt = P_left - P_right (the walls' push), to round-off."""
    left, right, _ = TORO[1]
    t = 0.1  # the rarefaction head (c = 1.18) and the shock (1.75) are still 0.3 from the walls
    s = riemann_run(1, 400, ends=("reflecting", "reflecting"), t=t)
    s0 = riemann_run(1, 400, ends=("reflecting", "reflecting"), t=0.0)
    gained = s.totals()[1] - s0.totals()[1]
    # the wall flux is the HLLC momentum flux of the mirrored state at rest,
    # exactly P; the update adds round-off of n terms per step
    assert abs(gained - (left[2] - right[2]) * t) <= 1e-12


def test_symmetric_problem_stays_symmetric_and_at_zero_momentum():
    """Two blast waves of equal strength in a closed box: mirror symmetric, total momentum 0."""
    n = 300
    x = godunov.cell_centres((-0.5, 0.5, n))
    P = np.where(np.abs(x) > 0.4, 1000.0, 0.01)
    s = godunov.solve(1.0, 0.0, P, (-0.5, 0.5, n), 0.038, G, ends=("reflecting", "reflecting"))
    # round-off, grown over ~600 steps through the limiter's branches: 1e-9 of the field's scale
    assert np.allclose(s.rho, s.rho[::-1], rtol=0, atol=1e-9 * s.rho.max())
    assert np.allclose(s.v, -s.v[::-1], rtol=0, atol=1e-9 * np.abs(s.v).max())
    mass, mom, energy = s.totals()
    assert abs(mom) <= 1e-12 * math.sqrt(2 * mass * energy)  # momentum's natural scale


def test_mirrored_problem_gives_the_mirrored_solution():
    a = riemann_run(5, 200)
    left, right, t_end = TORO[5]
    x = a.x
    mirrored = [np.where(x < 0.0, q_r, q_l) for q_l, q_r in zip(left, right)]
    mirrored[1] = -mirrored[1]
    b = godunov.solve(*mirrored, (-0.5, 0.5, 200), t_end, G)
    # the same arithmetic in the mirrored order: round-off only
    assert np.allclose(b.rho[::-1], a.rho, rtol=1e-10, atol=0)
    assert np.allclose(b.v[::-1], -a.v, rtol=0, atol=1e-10 * np.abs(a.v).max())


def test_positive_on_the_123_problem():
    """Toro's test 2: the near-vacuum between two rarefactions (rho* = 0.0219, p* = 0.0019) stays positive."""
    for n in (100, 800):
        for limiter in godunov.LIMITERS:
            s = riemann_run(2, n, limiter=limiter)
            assert np.all(s.rho > 0.0) and np.all(s.P > 0.0)
            assert s.rho.min() < 0.1  # the dip is resolved (exact 0.0219)


def test_stronger_rarefactions_stay_positive():
    """v = -+3 and P = 0.4: p* = 2.6e-5, far below Toro's 2; the fallback to first order keeps it positive."""
    n = 400
    x = godunov.cell_centres((-0.5, 0.5, n))
    s = godunov.solve(1.0, np.where(x < 0, -3.0, 3.0), 0.4, (-0.5, 0.5, n), 0.1, G)
    assert np.all(s.rho > 0.0) and np.all(s.P > 0.0)


@pytest.mark.parametrize("v", [0.5, 5.0])  # subsonic, and supersonic (every wave one way: F_L itself)
def test_uniform_flow_is_kept_exactly(v):
    s = godunov.solve(2.0, v, 3.0, (0.0, 1.0, 50), 0.3, G)
    assert np.all(s.rho == pytest.approx(2.0, rel=1e-14)) and np.all(s.P == pytest.approx(3.0, rel=1e-13))
    assert np.all(s.v == pytest.approx(v, rel=1e-14))  # round-off of the updates and of E -> P


@pytest.mark.parametrize("kwargs", [
    dict(grid=(0.0, 1.0, 1)), dict(grid=(1.0, 0.0, 10)), dict(grid=(0.0, 1.0, 2.5)), dict(grid="x"),
    dict(rho=-1.0), dict(P=np.zeros(10)), dict(v=np.full(10, np.nan)), dict(rho=np.ones(9)),
    dict(t_end=-1.0), dict(gamma=1.0), dict(ends=("open", "reflecting")), dict(ends=("reflecting",)),
    dict(limiter="superbee"),
])
def test_bad_input_raises(kwargs):
    args = dict(rho=1.0, v=0.0, P=1.0, grid=(0.0, 1.0, 10), t_end=0.1, gamma=G) | kwargs
    with pytest.raises(InvalidParameterError):
        godunov.solve(**args)


def test_snapshots_land_on_each_time_and_end_as_solve():
    left, right, t_end = TORO[1]
    x = godunov.cell_centres((-0.5, 0.5, 200))
    state = [np.where(x < 0.0, a, b) for a, b in zip(left, right)]
    times = [0.0, 0.1, 0.1, t_end]
    snaps = godunov.snapshots(*state, (-0.5, 0.5, 200), times, G)
    assert [s.t for s in snaps] == times
    assert np.array_equal(snaps[0].rho, state[0])
    direct = godunov.solve(*state, (-0.5, 0.5, 200), t_end, G)
    # the cut steps differ: the difference is truncation error, far below the error itself (2.4e-3)
    assert exact.l1(snaps[-1].rho, direct.rho) <= 2e-4
    with pytest.raises(InvalidParameterError):
        godunov.snapshots(*state, (-0.5, 0.5, 200), [0.2, 0.1], G)
