"""The C engine's leapfrog (docs/physics.md 11.3) on the dissipation-free
sound wave (alpha = beta = alpha_u = 0, periodic): time reversibility and
energy over 100 periods against rk2.  (The twin's reversibility:
tests/test_reference.py.)"""

import math
import warnings

import numpy as np
import pytest

import sphpy

NO_DISSIPATION = dict(alpha=0.0, beta=0.0, alpha_u=0.0)


def wave(integrator, eos, n, amplitude, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return sphpy.Simulation("sound_wave", n=n, eos=eos, integrator=integrator,
                                amplitude=amplitude, **NO_DISSIPATION, **kw)


def there_and_back(integrator, eos, smoothing_length=None, steps=150):
    """150 fixed steps of 0.002 forward, v -> -v (a new simulation of the
    reached state), 150 back: the distance from the start in x, v, u."""
    kw = dict(timestep=0.002, smoothing_length=smoothing_length)
    a = wave(integrator, eos, 50, 0.05, **kw)
    x0, v0, u0 = a.x.copy(), a.v.copy(), a.u.copy()
    for _ in range(steps):
        a.step()
    assert np.max(np.abs(a.x - x0)) > 0.03  # it went somewhere: 1.7 spacings
    b = sphpy.Simulation.from_arrays(a.x, -a.v, a.u, a.m, 1.0, boundary="periodic", eos=eos,
                                     integrator=integrator, **NO_DISSIPATION, **kw)
    for _ in range(steps):
        b.step()
    return (np.max(np.abs(b.x - x0)), np.max(np.abs(-b.v - v0)), np.max(np.abs(b.u - u0)))


@pytest.mark.parametrize("smoothing_length", [None, 0.05])
def test_leapfrog_is_time_reversible(smoothing_length):
    """Isothermal: the forces do not depend on v, and kick-drift-kick is
    time-symmetric.  Measured (A = 0.05, N = 50): leapfrog |dx| 2.2e-16 and
    |dv| 2.0e-14 (variable h), 1.7e-16 and 2.3e-15 (fixed h); rk2 9e-9 and 6e-8.
    Bounds as the twin's test: 100 ulps of x, 1e-12 in v (300 kicks of ~2e-14
    of round-off each, and 5e4 below rk2's truncation error)."""
    dx, dv, du = there_and_back("leapfrog", "isothermal", smoothing_length)
    assert dx < 1e-14 and dv < 1e-12 and du == 0
    dx, dv, _ = there_and_back("rk2", "isothermal", smoothing_length)
    assert dx > 1e-12 and dv > 1e-10  # the test tells reversible from merely accurate


def test_ideal_gas_leapfrog_is_not_reversible():
    """The ideal gas's du/dt depends on v, so the drift's predicted v enters
    (11.3) and the scheme is no longer symmetric: measured |dx| 2.2e-8, |dv|
    2.1e-7, |du| 2.0e-7, rk2's size (2.9e-8, 2.7e-7, 1.9e-7), so the returns
    are second-order accurate, not reversible.  The bounds (1e-6) are 4x the
    measured values; the floor (1e-10) tells them from round-off."""
    for integrator in ("leapfrog", "rk2"):
        distance = there_and_back(integrator, "ideal")
        assert all(1e-10 < d < 1e-6 for d in distance), (integrator, distance)


def isothermal_energy(sim):
    """sum m v^2/2 + sum m c_s^2 ln rho (c_s = 1): the energy the isothermal
    equations conserve (u(rho) = c_s^2 ln rho with P = c_s^2 rho); the engine's
    energy() holds the carried u instead, which is constant."""
    return 0.5 * float(np.sum(sim.m * sim.v ** 2)) + float(np.sum(sim.m * np.log(sim.rho)))


def energy_errors(integrator, periods=100):
    """The energy error after each period (period 1: L / c_s), over the wave's
    energy rho0 L (A c_s)^2 / 2; stops at a failure."""
    sim = wave(integrator, "isothermal", 64, 1e-4)
    e0, scale = isothermal_energy(sim), 0.5 * float(np.sum(sim.m)) * 1e-8
    errors = []
    try:
        for k in range(1, periods + 1):
            sim.run(float(k))
            errors.append((isothermal_energy(sim) - e0) / scale)
    except sphpy.NumericalError:
        pass
    return np.array(errors)


def test_leapfrog_energy_is_bounded_over_100_periods():
    """N = 64, A = 1e-4, cfl 0.25: leapfrog's energy error stays bounded, without
    drift (measured: at most 9.1e-7 of the wave's energy, -1.2e-7 at 10 periods,
    -8.8e-7 at 50, -1.0e-7 at 100; 0.9 s); rk2's explicit midpoint amplifies
    every undamped oscillation (|1 + z + z^2/2| > 1 for z = i omega dt) and
    blows up (measured: 2.7e-4 at 5 periods, the particles scrambled at 9.4).
    The bound 1e-5 is 10x the measured error; the same bound at 5 periods
    separates rk2."""
    leapfrog = energy_errors("leapfrog")
    assert len(leapfrog) == 100 and np.max(np.abs(leapfrog)) < 1e-5
    # bounded: the last ten periods no worse than the first half's largest
    assert np.max(np.abs(leapfrog[-10:])) <= np.max(np.abs(leapfrog[:50]))
    rk2 = energy_errors("rk2", periods=20)
    assert len(rk2) < 20 or abs(rk2[4]) > 1e-5
