"""The density estimation that -T and Figure 2 time: with a variable h the
whole h solve from a fresh guess (`Simulation.density(from_scratch=True,
h0=...)`, C `sph_sim_density_from_scratch`), as the report's test did,
not a re-solve from the converged h (one Newton iteration)."""

import numpy as np
import pytest

import sphpy
from sphpy.engine.c_engine import ffi, lib

ENGINES = ["c", "python"]


def _sim(engine, **kw):
    # Masses by "spacing": the same particles for both engines whichever
    # rule is the default.
    return sphpy.Simulation("shock_tube", n=90, eos="ideal", engine=engine, mass="spacing", **kw)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("kwargs", [dict(), dict(from_scratch=True),
                                    dict(from_scratch=True, h0=1.3 / 90),
                                    dict(from_scratch=True, h0=10.0)])   # capped at L / support
def test_every_start_solves_to_the_same_h(engine, kwargs):
    sim = _sim(engine)
    h, rho = sim.h.copy(), sim.rho.copy()
    sim.density(**kwargs)
    np.testing.assert_allclose(sim.h, h, rtol=1e-12, atol=0)
    np.testing.assert_allclose(sim.rho, rho, rtol=1e-12, atol=0)


@pytest.mark.parametrize("engine", ENGINES)
def test_fixed_h_is_the_kernel_sum(engine):
    sim = _sim(engine, smoothing_length=0.05)
    rho = sim.rho.copy()
    sim.density(from_scratch=True, h0=0.02)
    assert np.all(sim.h == 0.05)
    np.testing.assert_array_equal(sim.rho, rho)


@pytest.mark.parametrize("engine", ENGINES)
def test_bad_h0(engine):
    sim = _sim(engine)
    with pytest.raises(sphpy.InvalidParameterError, match="h0 needs from_scratch"):
        sim.density(h0=0.01)
    for bad in (0.0, -1.0, float("nan"), float("inf")):
        with pytest.raises(sphpy.InvalidParameterError, match="h0"):
            sim.density(from_scratch=True, h0=bad)


def _sums_per_particle(sim, **kwargs):
    sums, solves = ffi.new("unsigned long *"), ffi.new("unsigned long *")
    lib.sph_sim_h_counts(sim._engine._sim, sums, solves)
    before = sums[0], solves[0]
    sim.density(**kwargs)
    lib.sph_sim_h_counts(sim._engine._sim, sums, solves)
    return (sums[0] - before[0]) / (solves[0] - before[1])


def test_from_scratch_is_the_whole_solve():
    """From the converged h the solve takes one kernel sum per particle;
    from h = eta L/N (the report's start) on the Sod state, 7 (measured
    6.998 at N = 900); from a run's own first guess, eta times each
    particle's spacing, 3."""
    sim = sphpy.Simulation("shock_tube", n=900, mass="spacing")
    assert _sums_per_particle(sim) == 1.0
    assert _sums_per_particle(sim, from_scratch=True, h0=1.3 / 900) > 6
    assert 2.5 < _sums_per_particle(sim, from_scratch=True) < 4


def test_c_refuses_a_bad_h0():
    sim = _sim("c")
    assert lib.sph_sim_density_from_scratch(sim._engine._sim, -1.0) == lib.GSL_EINVAL
    assert b"h0" in ffi.string(lib.sph_sim_error(sim._engine._sim).message)
    assert lib.sph_sim_density_from_scratch(sim._engine._sim, 0.0) == lib.GSL_SUCCESS
