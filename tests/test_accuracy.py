"""Accuracy against exact solutions, conservation and convergence (issue 7).

Every bound below was measured with the C engine at the commit that added it
(values in the comments); a bound sits a little above the measurement so
that round-off and compiler differences pass while a change of the numerics
that costs accuracy fails.  The targets of issue 7 are quoted where they
apply.
"""

import warnings

import numpy as np
import pytest

import sphpy
from sphpy import exact


def crossing(x, y, level, lo, hi):
    """First x in (lo, hi) where y crosses `level`, linearly interpolated."""
    inside = (x > lo) & (x < hi)
    x, y = x[inside], y[inside]
    i = np.flatnonzero((y[:-1] - level) * (y[1:] - level) <= 0)[0]
    return x[i] + (level - y[i]) * (x[i + 1] - x[i]) / (y[i + 1] - y[i])


@pytest.fixture(scope="module", params=[1.4, 5 / 3], ids=["gamma1.4", "gamma5/3"])
def sod(request):
    """Sod, 400|50 particles, eta 1.2 (issue 7's set-up), at t = 0.2."""
    sim = sphpy.Simulation("shock_tube", n=450, eos="ideal", gamma=request.param, eta=1.2)
    sim.run(0.2)
    return sim, exact.sod(sim.x, 0.2, gamma=request.param)


def test_sod_density_error(sod):
    sim, solution = sod
    error = exact.l1(sim.rho, solution.rho, exact.window(sim.x, -0.4, 0.4))
    # Issue 12's target with the lattice masses (gamma 1.4): 3.7e-3; measured
    # 3.666e-3 (gamma 1.4) and 3.632e-3 (5/3), against 4.047e-3 and 4.097e-3
    # with the original's masses.
    assert error < 3.7e-3


def test_sod_pressure_blip(sod):
    sim, solution = sod
    near = np.abs(sim.x - solution.contact_position) < 0.05
    # Issue 7's target (gamma 1.4): at most 0.01; measured 0.0078 (0.0080
    # with the original's masses). For gamma 5/3 (no target) measured 0.0121:
    # p* is lower and the jump in u at the contact larger.
    bound = 0.01 if sim.params["gamma"] == 1.4 else 0.013
    assert np.max(np.abs(sim.P[near] - solution.p_star)) < bound


def test_sod_plateaus(sod):
    sim, s = sod
    right = (sim.x > s.contact_position + 0.03) & (sim.x < s.right_shock_position - 0.03)
    left = (sim.x > s.left_tail_speed * 0.2 + 0.02) & (sim.x < s.contact_position - 0.03)
    # With the lattice masses (the states start at their densities) measured
    # within 0.09% (P), 0.07% (v), 0.29% (rho*_R), 0.19% (rho*_L) for the
    # two gammas; the bounds allow about 1.5 times that.
    assert sim.P[right].mean() == pytest.approx(s.p_star, rel=1.5e-3)
    assert sim.v[right].mean() == pytest.approx(s.v_star, rel=1e-3)
    assert sim.rho[right].mean() == pytest.approx(s.rho_star_right, rel=4.5e-3)
    assert sim.rho[left].mean() == pytest.approx(s.rho_star_left, rel=3e-3)


def test_sod_wave_positions(sod):
    sim, s = sod
    dx_right = 0.5 / 50  # particle spacing ahead of the shock
    shock = crossing(sim.x, sim.rho, (s.rho_star_right + 0.125) / 2,
                     s.contact_position + 0.02, 0.45)
    contact = crossing(sim.x, sim.rho, (s.rho_star_left + s.rho_star_right) / 2,
                       s.left_tail_speed * 0.2 + 0.01, s.right_shock_position - 0.02)
    # Measured offsets: shock +0.19 and +0.25 spacings, contact -0.15 and
    # -0.18 spacings (gamma 1.4, 5/3): half a spacing bounds both.
    assert abs(shock - s.right_shock_position) < 0.5 * dx_right
    assert abs(contact - s.contact_position) < 0.5 * dx_right


@pytest.mark.parametrize("eos", ["isothermal", "ideal"])
def test_colliding_streams_plateau(eos):
    sim = sphpy.Simulation("colliding_streams", n=300, width=15, eos=eos)
    v0 = 1.0 if eos == "isothermal" else np.sqrt(5 / 3)
    sim.run(1.0)
    s = exact.colliding_streams(sim.x, 1.0, 1.0, v0, 1.0, gamma=None if eos == "isothermal" else 5 / 3)
    plateau = np.abs(sim.x) < 0.5 * s.shock_position
    # Issue 2: within 2% of 2.618 (isothermal) and 2.151 (ideal); measured
    # +0.34% and -0.76%.
    assert sim.rho[plateau].mean() == pytest.approx(s.rho_plateau, rel=0.02)
    # Total momentum stays zero by symmetry and exact pair antisymmetry:
    # measured ~1e-16 of N m v0 (issue 2 asks 1e-12).
    assert abs(sim.momentum()) < 1e-12 * sim.n * sim.m[0] * v0
    # The shock sits where the jump conditions put it, within 2 spacings
    # (the shock is spread over ~4 smoothing lengths).
    shock = crossing(sim.x, sim.rho, (1 + s.rho_plateau) / 2, 0.0, 4.0)
    assert abs(shock - s.shock_position) < 2 * 15 / 300


@pytest.mark.parametrize("integrator,bound", [("rk2", 1e-4), ("euler", 5e-3)])
def test_energy_conservation(integrator, bound):
    # Measured |dE/E| over Sod N = 360 to t = 0.2: rk2 1.3e-5 (issue 2 asks
    # 1e-4), euler 3.6e-3 (first order: the error is the integrator's).
    sim = sphpy.Simulation("shock_tube", n=360, eos="ideal", integrator=integrator)
    mass, energy = sim.m.sum(), sim.energy()[2]
    sim.run(0.2)
    assert sim.m.sum() == mass  # masses never change: exactly
    assert abs(sim.energy()[2] / energy - 1) < bound


def test_isothermal_energy_is_dissipated():
    # Isothermal: du/dt = 0, so the kinetic energy lost at the shocks is not
    # turned into heat (Figure 5 of the report).
    sim = sphpy.Simulation("colliding_streams", n=300, width=15, eos="isothermal")
    u0, k0 = sim.u.copy(), sim.energy()[0]
    sim.run(1.0)
    np.testing.assert_array_equal(np.sort(sim.u), np.sort(u0))
    assert sim.energy()[0] < 0.9 * k0


def test_convergence_order():
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # 225 ... 1800 are multiples of 9: no warning
        result = sphpy.convergence("shock_tube", [225, 450, 900, 1800], gamma=1.4, eta=1.2)
    assert np.all(np.diff(result.errors) < 0)
    # Issue 12's target with the lattice masses: order >= 0.9 over 225 ...
    # 1800; measured 0.926 (errors 6.91e-3, 3.67e-3, 1.90e-3, 1.01e-3),
    # against 0.660 with the original's masses, whose bias floors the error.
    assert result.order >= 0.9
    # The name stays the function after a call (importing the submodule
    # once rebound it to the module).
    assert callable(sphpy.convergence)


def test_convergence_of_a_scene_with_its_own_solution():
    # Noh's problem at its end time t = 0.6 against sphpy.exact.solution, in
    # the solution's window (|x| < 0.35, the free surfaces still beyond it).
    result = sphpy.convergence("noh", [100, 200, 400])
    assert result.t == 0.6 and result.window == (-0.35, 0.35)
    assert np.all(np.diff(result.errors) < 0)
    # A shock's L1 error falls at first order in SPH; measured 1.00 (errors
    # 0.148, 0.0732, 0.0370).
    assert result.order >= 0.9
    with pytest.raises(sphpy.InvalidParameterError, match="uniform: the state does not change"):
        sphpy.convergence("uniform", [10, 20])


# Regression pins: exact numbers that catch any unintended change of the
# numerics. Regenerate (after an intended change, saying why in the commit)
# with:  .venv/bin/python tests/test_accuracy.py
PIN_SETUPS = {
    "sod_rk2_variable": dict(scene="shock_tube", n=90, eos="ideal", integrator="rk2"),
    "sod_euler_fixed": dict(scene="shock_tube", n=90, eos="ideal", integrator="euler",
                            smoothing_length=0.02),
    "streams_isothermal": dict(scene="colliding_streams", n=60, width=15, eos="isothermal"),
}
PIN_PARTICLES = (0, 30, 79, 80, 89)
PIN_STEPS = 20
PINS = {
    "sod_euler_fixed": [0.07026507156909276, 0.9999999999999993, 1.0000000001867622, 0.25323877486640595, 0.1882415920328863, 0.12499999999999997, 1.7603670374387556e-15, -2.5539060546239023e-10, 0.910345916584051, 1.4512701555208913, 0.0],
    "sod_rk2_variable": [0.030122432292536246, 0.9999999999999957, 0.999999999999999, 0.36470539433959076, 0.273511825185351, 0.12500013457765305, 2.1648981373590697e-15, 5.376933031168952e-15, 0.9136958248163467, 0.9574941956954295, 1.1777812264281534e-06],
    "streams_isothermal": [0.8075614887228019, 0.41456355964395863, 2.444062880821796, -0.19259291803189588, -0.016613853943896265],
}


def pinned_values(setup, engine="c"):
    kw = dict(PIN_SETUPS[setup])
    scene = kw.pop("scene")
    sim = sphpy.Simulation(scene, engine=engine, **kw)
    for _ in range(PIN_STEPS):
        sim.step()
    idx = [i for i in PIN_PARTICLES if i < sim.n]
    return [sim.t] + [float(sim.rho[i]) for i in idx] + [float(sim.v[i]) for i in idx]


@pytest.mark.parametrize("setup", sorted(PIN_SETUPS))
@pytest.mark.parametrize("engine", ["c", "python"])
def test_regression_pins(setup, engine):
    # 1e-12 relative: the two engines agree to ~1e-15 after 20 steps, and
    # other compilers may reorder sums; any change of the equations, the
    # timestep or the h solve moves these by 1e-6 or more.
    np.testing.assert_allclose(pinned_values(setup, engine), PINS[setup], rtol=1e-12, atol=1e-14)


if __name__ == "__main__":
    for name in sorted(PIN_SETUPS):
        print(f'    "{name}": {pinned_values(name)!r},')
