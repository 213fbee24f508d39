"""The studies of sphpy.studies.scenes (issues 11 and 13, "What it must show"):
the sound wave's convergence order, shu_osher and blast_wave against their
Godunov references, the switches' peak alpha at strong shocks, and total
momentum in periodic boxes.  (The Riemann scenes' and Noh's L1 at two N are
in tests/test_scenes.py, restart equality in tests/test_restart.py.)

Sound wave (ideal gas, alpha = beta = alpha_u = 0, one period, L1 of v over
A c), measured:

    N             32        64        128       256       512       order
    rk2 A=1e-4    3.688e-2  9.338e-3  2.342e-3  5.859e-4  2.905e-4  1.797
    lf  A=1e-4    3.688e-2  9.338e-3  2.342e-3  5.859e-4  2.872e-4  1.800
    lf  A=1e-6    3.688e-2  9.338e-3  2.342e-3  5.859e-4  1.481e-4  1.991
    rk2 A=1e-6    3.688e-2  9.338e-3  2.342e-3  5.859e-4  4.583e-3  1.001
    rk2 A=3e-5    3.688e-2  9.338e-3  2.342e-3  5.859e-4  2.106e-4  1.890

At A = 1e-4 the floor at N = 512 is the wave's second harmonic (its Fourier
amplitude 4.19e-4 of A c = (gamma + 1) pi A / 2, the steepening of the
simple wave, against the first harmonic's 2.3e-4: the discretisation).  A
is chosen so that the harmonic is a tenth of that or less: A <= 5.6e-6, so
A = 1e-6 (harmonic 4e-6).  rk2 then meets another floor: without dissipation
the midpoint rule amplifies a mode of k dx ~ 1.7 by 1 + (omega dt)^4 / 8 per
step, grown from round-off to 3e-9 of c at N = 512 (1581 steps; none at 256),
4.6e-3 of A c at A = 1e-6 and 3e-5 at 1e-4; leapfrog (symplectic) has none.
For rk2 the two floors (4.19 A and 3.3e-9 / A) are smallest together at
A = 2.8e-5: A = 3e-5, order 1.89.
"""

import math
import warnings

import numpy as np
import pytest

import sphpy
from sphpy import exact
from sphpy.studies.scenes import (colliding_streams_states, scene_error, shock_peak_alpha,
                                 sound_wave_convergence)


# --- the sound wave ------------------------------------------------------------

@pytest.mark.parametrize("integrator", ["rk2", "leapfrog"])
def test_sound_wave_converges_second_order(integrator):
    """N = 32, 64, 128 at A = 1e-4 (before either floor): measured 3.688e-2,
    9.338e-3, 2.342e-3 for both integrators, order 1.99.  The issue asks >= 1.8."""
    study = sound_wave_convergence((32, 64, 128), integrator, amplitude=1e-4)
    assert study["order"] >= 1.8
    # The errors themselves: measured 2.342e-3 at N = 128; 10% above it.
    assert study["rows"][-1]["l1"] < 2.6e-3


@pytest.mark.slow
@pytest.mark.parametrize("integrator, amplitude", [("leapfrog", 1e-6), ("rk2", 3e-5)])
def test_sound_wave_order_to_512(integrator, amplitude):
    """The full study at each integrator's amplitude (module docstring): measured
    order 1.991 (leapfrog) and 1.890 (rk2); the issue asks >= 1.8."""
    assert sound_wave_convergence((32, 64, 128, 256, 512), integrator, amplitude)["order"] >= 1.8


# --- shu_osher and blast_wave against their references ---------------------------

@pytest.mark.parametrize("scene", ["shu_osher", "blast_wave"])
def test_reference_comparison_runs_and_is_finite(scene):
    """At N = 200 against a 400-cell reference (the shipped ones take 7 s and 3 min):
    a finite L1 below the scale of the field (rho is 1-6 in both)."""
    r = scene_error(scene, 200, reference_cells=400)
    assert r["t"] == sphpy.scene_defaults(scene)["end_time"]
    assert math.isfinite(r["l1"]) and 0 < r["l1"] < 1.0
    assert r["solution"].kind == "reference"


# Measured (defaults: rk2, alpha 1, cfl 0.25; the shipped references), two busy cores:
#   shu_osher  N = 1000 7.070e-2 (0.13 s), N = 4000 1.475e-2 (2.2 s)
#   blast_wave N = 1000 9.547e-2 (1.4 s),  N = 4000 3.255e-2 (37 s)
# bounds: the measurements plus 10%; the ratio 4000/1000 measured 0.21 and 0.34.
REFERENCE_L1 = {"shu_osher": (7.8e-2, 1.7e-2, 0.3), "blast_wave": (1.05e-1, 3.6e-2, 0.4)}


@pytest.mark.slow
@pytest.mark.parametrize("scene", sorted(REFERENCE_L1))
def test_reference_scenes_converge(scene):
    coarse, fine = scene_error(scene, 1000)["l1"], scene_error(scene, 4000)["l1"]
    bound_coarse, bound_fine, ratio = REFERENCE_L1[scene]
    assert coarse < bound_coarse and fine < bound_fine
    assert fine < ratio * coarse


# --- the switches at strong shocks ----------------------------------------------

def test_cd10_reaches_nine_tenths_of_alpha_max_at_a_strong_shock():
    """Issue 13: "at a shock alpha rises to at least 0.9 alpha_max".  toro3 (pressure
    ratio 1e5, shock Mach ~200), every alpha set to alpha_min = 0.1 at t = 0, so any
    rise is the switch's own: measured peak 0.9501 at N = 200, 400 and 800, within
    0.012 of the exact shock (SPH's shock leads it by about a smoothing length).
    At the weaker shocks it does not: Sod 0.35, colliding streams at Mach 3, 5, 10
    0.55, 0.66, 0.74 (docs/physics.md 7.4)."""
    peak, t, x = shock_peak_alpha("toro3", "cd10", n=400, from_alpha_min=True)
    assert peak >= 0.9
    shock = exact.riemann(np.zeros(1), t, (1, 0, 1000), (1, 0, 0.01), 1.4).right_head_speed * t
    assert abs(x - shock) < 0.03  # at the shock: 3 smoothing lengths (h ~ 0.0033 at N = 400)


def test_mm97_stays_below_its_bound_at_a_strong_shock():
    """docs/physics.md 7.3: across one shock mm97 closes alpha_max - alpha by at most
    rho1/rho2; toro3's shock compresses 5.99x (the exact solver), so from alpha_min
    = 0.1 alpha <= 1 - 0.9 / 5.99 = 0.85.  Measured 0.740 (the decay acts meanwhile)."""
    s = exact.riemann(np.zeros(1), 0.012, (1, 0, 1000), (1, 0, 0.01), 1.4)
    compression = s.rho_star_right / 1.0
    peak, _, _ = shock_peak_alpha("toro3", "mm97", n=400, from_alpha_min=True)
    assert 0.5 < peak <= 1 - 0.9 / compression


def test_colliding_streams_states():
    left, right = colliding_streams_states(3.0)
    assert left == (1.0, 3.0 * math.sqrt(1.4), 1.0) and right == (1.0, -left[1], 1.0)


# --- periodic momentum -----------------------------------------------------------

def random_periodic_state(n=100, seed=11):
    """A perturbed lattice with random v (0.3 rms), u and masses differing up to 4x."""
    rng = np.random.default_rng(seed)
    dx = 1.0 / n
    x = (np.arange(n) + 0.5) * dx - 0.5 + rng.uniform(-0.2, 0.2, n) * dx
    return x, rng.normal(0.0, 0.3, n), rng.uniform(0.5, 1.5, n), dx * rng.uniform(0.5, 2.0, n)


@pytest.mark.parametrize("engine, steps", [("c", 2000), ("python", 200)])
@pytest.mark.parametrize("viscosity", ["fixed", "cd10"])
def test_periodic_box_conserves_momentum(engine, steps, viscosity):
    """No walls push: every pair's terms are opposite.  Measured worst |p - p0| over
    the run, relative to sum m |v|: C 1.8e-15 (fixed), 2.3e-15 (cd10) over 2000 steps;
    twin 3.7e-16, 5.7e-16 over 200.  Bound 1e-13: round-off of O(N) sums (1e-16 each)
    over the steps, with a margin of 40."""
    x, v, u, m = random_periodic_state()
    sim = sphpy.Simulation.from_arrays(x, v, u, m, 1.0, boundary="periodic", engine=engine,
                                       eos="ideal", viscosity=viscosity)
    p0, scale = sim.momentum(), float(np.sum(m * np.abs(v)))
    worst = 0.0
    for _ in range(steps):
        sim.step()
        worst = max(worst, abs(sim.momentum() - p0))
    assert worst < 1e-13 * scale


def test_sound_wave_conserves_momentum_on_the_c_engine():
    """The twin's test (tests/test_reference.py) on the C engine, 2000 steps (3.9 periods of
    t, A = 1e-2, default dissipation): measured 9.5e-16 of sum m c; bound 1e-13 as above."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        sim = sphpy.Simulation("sound_wave", n=128, eos="ideal", amplitude=1e-2)
    p0, scale = sim.momentum(), float(np.sum(sim.m * sim.c))
    worst = 0.0
    for _ in range(2000):
        sim.step()
        worst = max(worst, abs(sim.momentum() - p0))
    assert worst < 1e-13 * scale
