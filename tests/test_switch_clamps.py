"""The clamp of a switch's alpha into [alpha_min, alpha_max] (docs/physics.md 7.2, 16.1;
csrc/sph_switch.h) on the C engine and the binary, where no other test meets it: in a run
with sane steps alpha decays towards alpha_min and rises towards alpha_max without
reaching either.  Met here by a step several decay times long (alpha_min) and by restarts
whose options move the bounds past the file's alpha (both).  scripts/mutation_test.py
runs these tests against a clamp at 0 instead of alpha_min and at 1 instead of alpha_max.

The compression source cannot carry alpha past alpha_max in one step without a step
longer than 1/|div v|, which inverts the flow between neighbours (alpha + dt C (alpha_max -
alpha) > alpha_max needs dt C > 1), and cd10's raise never exceeds alpha_max (its target
is below it): so alpha_max is met through restarts only.
"""

import warnings

import numpy as np
import pytest

import sphpy

SWITCHES = ("mm97", "cd10")
N = 40
# The decay times on the lattice at rest (vsig = c there): tau = h / (0.1 c) under mm97,
# H / (2 0.05 vsig) = 20 h / c under cd10 (the cubic spline's R = 2; 7.3, 7.4).
TAU_PER_H_OVER_C = {"mm97": 10.0, "cd10": 20.0}
ALPHA_MIN, ALPHA_MAX = 0.1, 1.0  # the defaults


def lattice(viscosity, **kw):
    return sphpy.Simulation("uniform", n=N, viscosity=viscosity, **kw)


def decay_time(sim, viscosity):
    return TAU_PER_H_OVER_C[viscosity] * float(np.max(sim.h / sim.c))


@pytest.mark.parametrize("viscosity", SWITCHES)
@pytest.mark.parametrize("integrator", ["euler", "leapfrog"])
def test_a_step_beyond_tau_stops_at_alpha_min(viscosity, integrator):
    """One step of 3 tau from alpha_max: euler's update alpha - 3 (alpha - alpha_min), and
    leapfrog's half kick (1.5 tau), go below alpha_min, where the clamp stops them exactly.
    (rk2's midpoint sees d alpha/dt = 0 at the clamped half step and keeps alpha_max.)"""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # euler's timestep factor
        sim = lattice(viscosity, integrator=integrator)
    assert np.all(sim.alpha == ALPHA_MAX)
    sim.step(3.0 * decay_time(sim, viscosity))
    if integrator == "euler":
        assert np.all(sim.alpha == ALPHA_MIN), sim.alpha
    else:
        # leapfrog's last kick adds dt/2 of d alpha/dt at the predicted state, where the
        # lattice's round-off motion over a step this long (3 tau = 30 h/c and more) is a
        # compression: measured 2.6e-12 above alpha_min under mm97 (0 under cd10, whose
        # rate is 0 at its target).  1e-9 is 400 times that and 5e7 times below the 0.05
        # above alpha_min that a clamp at 0 leaves (0 + 1.5 tau alpha_min / tau).
        assert np.all((sim.alpha >= ALPHA_MIN) & (sim.alpha - ALPHA_MIN < 1e-9)), sim.alpha


@pytest.fixture(scope="module", params=SWITCHES)
def decayed(request, tmp_path_factory):
    """A lattice run for 12 decay times under each switch: alpha within 1e-5 of alpha_min
    (0.9 exp(-12) = 5.5e-6 above it); its TSV file and the switch."""
    viscosity = request.param
    path = tmp_path_factory.mktemp("decayed") / f"{viscosity}.tsv"
    sim = lattice(viscosity)
    until = 12.0 * decay_time(sim, viscosity)
    sim.run(until, dump_interval=until, output=path)
    alpha = sphpy.read_tsv(path).alpha[-1]
    assert np.all((alpha > ALPHA_MIN) & (alpha < ALPHA_MIN + 1e-5)), alpha
    return path, viscosity


def assert_restarted_within(alpha, low, high, moved):
    """`alpha` (frames x particles, frame 0 the restart's) in [low, high] throughout, and
    the file's alpha that the new bound excluded (`moved`) exactly on it at the restart."""
    assert np.all((alpha >= low) & (alpha <= high)), alpha
    bound = low if moved == "low" else high
    assert np.all(alpha[0] == bound), alpha[0]


def test_a_restart_with_a_higher_alpha_min_lifts_alpha_to_it(decayed, run_binary, tmp_path):
    """Restarted with alpha_min 0.5 above the file's alpha (~0.1): alpha_min at once (the
    restart's clamp), and no lower in the steps after (mm97 raises it from below only at
    the rate (alpha_min - alpha) / tau; cd10 at its raise)."""
    path, viscosity = decayed
    until = sphpy.read_tsv(path).times[-1] + 0.05
    result = run_binary("--restart", path, "--alpha-min", "0.5", "-t", until, "-d", 0.01, "-q",
                        "-f", "b.tsv")
    assert result.returncode == 0, result.stderr
    assert_restarted_within(sphpy.read_tsv(tmp_path / "b.tsv").alpha, 0.5, ALPHA_MAX, "low")
    sim = sphpy.Simulation.from_tsv(path, alpha_min=0.5)
    assert np.all(sim.alpha == 0.5)
    sim.run(until, dump_interval=0.01, output=tmp_path / "c.tsv")
    assert_restarted_within(sphpy.read_tsv(tmp_path / "c.tsv").alpha, 0.5, ALPHA_MAX, "low")


@pytest.mark.parametrize("viscosity", SWITCHES)
def test_a_restart_with_a_lower_alpha_max_brings_alpha_down_to_it(viscosity, run_binary,
                                                                  tmp_path):
    """A fresh run (alpha > 0.95: t = 0.01 is 0.03 of tau) restarted with alpha 0.5:
    alpha_max at once, and no higher after (it only decays on the lattice at rest)."""
    sim = lattice(viscosity)
    sim.run(0.01, dump_interval=0.01, output=tmp_path / "a.tsv")
    assert np.all(sphpy.read_tsv(tmp_path / "a.tsv").alpha[-1] > 0.95)
    result = run_binary("--restart", "a.tsv", "--alpha", "0.5", "-t", 0.06, "-d", 0.01, "-q",
                        "-f", "b.tsv")
    assert result.returncode == 0, result.stderr
    assert_restarted_within(sphpy.read_tsv(tmp_path / "b.tsv").alpha, ALPHA_MIN, 0.5, "high")
    restarted = sphpy.Simulation.from_tsv(tmp_path / "a.tsv", alpha=0.5)
    assert np.all(restarted.alpha == 0.5)
    restarted.run(0.06, dump_interval=0.01, output=tmp_path / "c.tsv")
    assert_restarted_within(sphpy.read_tsv(tmp_path / "c.tsv").alpha, ALPHA_MIN, 0.5, "high")
