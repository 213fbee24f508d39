"""The Python API: construction, views, diagnostics, errors, lifetimes
(issue 3)."""

import gc
import math
import sys

import numpy as np
import pytest

import sphpy
from conftest import current_rss_kib
from sphpy import (ConvergenceError, InvalidParameterError, NumericalError,
                   OutputError, TimestepError)

ENGINES = ("c", "python")


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("mass,rho", [("spacing", 1.0034014831), ("lattice", 1.0)])
def test_uniform_lattice(engine, mass, rho):
    sim = sphpy.Simulation("uniform", n=100, eos="isothermal", engine=engine, mass=mass)
    dx = 1.0 / 100
    # rho = 1.0034 and h = 1.2956 dx solve rho(h) = 1.3 m / h on an infinite
    # lattice with m = dx (issue 2); the lattice masses m = dx / 1.0034 give
    # rho = 1 at the same h / dx (docs/physics.md section 18.1); both ends
    # equal the middle: the walls work.
    np.testing.assert_allclose(sim.rho, rho, rtol=1e-10)
    np.testing.assert_allclose(sim.h / dx, 1.2955930621, rtol=1e-10)


@pytest.mark.parametrize("engine", ENGINES)
def test_shock_tube_setup(engine):
    sim = sphpy.Simulation("shock_tube", n=360, engine=engine, eos="ideal")
    left = sim.x < 0
    assert left.sum() == 320 and (~left).sum() == 40
    # Ratios are exact by construction (equal masses, spacings 1:8); the
    # density sum is evaluated away from the contact (|x| > 0.1).
    rho_l, rho_r = sim.rho[sim.x < -0.1].mean(), sim.rho[sim.x > 0.1].mean()
    assert rho_l / rho_r == pytest.approx(8, rel=1e-12)
    assert sim.P[sim.x < -0.1].mean() / sim.P[sim.x > 0.1].mean() == pytest.approx(10, rel=1e-12)


def test_repr_and_properties():
    sim = sphpy.Simulation("colliding_streams", n=50, width=15, eos="isothermal")
    text = repr(sim)
    for word in ("n=50", "t=0", "colliding_streams", "isothermal", "rk2"):
        assert word in text
    assert sim.n == 50 and sim.t == 0 and sim.steps == 0
    dt = sim.step()
    assert dt > 0 and sim.t == dt and sim.steps == 1
    assert sim.step(dt=1e-3) == 1e-3
    kinetic, internal, total = sim.energy()
    assert total == pytest.approx(kinetic + internal, rel=1e-15)
    assert abs(sim.momentum()) < 1e-12


def test_step_is_clipped_to_t_stop():
    sim = sphpy.Simulation("shock_tube", n=90, eos="ideal")
    assert sim.step(t_stop=1e-5) == pytest.approx(1e-5) and sim.t == 1e-5


@pytest.mark.parametrize("engine", ENGINES)
def test_from_arrays_matches_scene(engine):
    ref = sphpy.Simulation("shock_tube", n=90, engine=engine, eos="ideal")
    sim = sphpy.Simulation.from_arrays(ref.x, ref.v, ref.u, ref.m, 1.0, engine=engine)
    np.testing.assert_array_equal(sim.rho, ref.rho)
    assert sim.scene == "custom"


def test_views_are_read_only_and_live():
    sim = sphpy.Simulation("colliding_streams", n=50, width=15)
    x = sim.x
    before = x.copy()
    with pytest.raises(ValueError):
        x[0] = 1.0
    sim.step()
    assert not np.array_equal(x, before)  # the view shows the live state
    assert np.shares_memory(x, sim.x)


def test_view_outlives_its_simulation():
    sim = sphpy.Simulation("shock_tube", n=90, eos="ideal")
    rho = sim.rho
    expected = rho.copy()
    del sim
    gc.collect()
    for _ in range(50):  # reuse the freed memory, if it was freed
        sphpy.Simulation("uniform", n=90)
    np.testing.assert_array_equal(rho, expected)


def test_many_simulations_do_not_grow_memory():
    for _ in range(200):  # warm up allocators and caches
        sphpy.Simulation("uniform", n=200, eos="isothermal")
    before = current_rss_kib()
    for _ in range(10_000):
        sim = sphpy.Simulation("uniform", n=200, eos="isothermal")
        sim.rho
    gc.collect()
    # One leaked simulation of n = 200 is ~37 kB, 10^4 of them ~370 MB;
    # 5 MB of growth of the resident memory allows allocator noise and
    # nothing else.
    assert current_rss_kib() - before < 5 * 1024


BAD_ARGS = [
    (dict(scene="nope"), "scene"), (dict(n=0), "n"), (dict(n=2.5), "n"),
    (dict(n=True), "n"), (dict(width=0), "width"), (dict(width=math.nan), "width"),
    (dict(eos="vdw"), "eos"), (dict(integrator="rk4"), "integrator"),
    (dict(gamma=1.0), "gamma"), (dict(smoothing_length=0.0), "smoothing_length"),
    (dict(smoothing_length=0.6), "smoothing_length"), (dict(timestep=-1), "timestep"),
    (dict(alpha=-1), "alpha"), (dict(cfl=math.inf), "cfl"), (dict(engine="gpu"), "engine"),
    (dict(kernel="septic"), "kernel"), (dict(mass="equal"), "mass"), (dict(eta="1.3"), "eta"),
]


@pytest.mark.parametrize("kwargs,name", BAD_ARGS)
def test_bad_arguments_name_themselves(kwargs, name):
    with pytest.raises(InvalidParameterError, match=name) as info:
        sphpy.Simulation(**kwargs)
    assert isinstance(info.value, ValueError)


BAD_ARRAYS = [
    (dict(x=[0.1, -0.1]), "sorted"), (dict(x=[-0.1, 0.7]), "not strictly inside"),
    (dict(x=[-0.1, 0.5]), "own mirror image"), (dict(x=[0.1, 0.1]), "one position"),
    (dict(x=[-0.1, np.nan]), "non-finite"), (dict(v=[0.0]), "length"),
    (dict(u=[1.0, -1.0]), "u"), (dict(m=[1.0, 0.0]), "m"),
    (dict(x=["a", "b"]), "x"), (dict(x=[[0.0, 0.1]]), "1-D"),
    (dict(v=np.array([1 + 1j, 0])), "v"),
]


@pytest.mark.parametrize("change,words", BAD_ARRAYS)
def test_bad_arrays_name_themselves(change, words):
    arrays = dict(x=[-0.1, 0.1], v=[0.0, 0.0], u=[1.0, 1.0], m=[0.1, 0.1])
    arrays.update(change)
    with pytest.raises(InvalidParameterError, match=words):
        sphpy.Simulation.from_arrays(width=1.0, **arrays)


@pytest.mark.parametrize("engine", ENGINES)
def test_h_solve_failure(engine):
    with pytest.raises(ConvergenceError) as info:
        sphpy.Simulation("uniform", n=2, engine=engine)
    assert info.value.quantity == "h" and info.value.particle == 0


@pytest.mark.parametrize("engine", ENGINES)
def test_blow_up_rolls_back(engine):
    sim = sphpy.Simulation("shock_tube", n=90, engine=engine, eos="ideal")
    x, t = sim.x.copy(), sim.t
    with pytest.raises(NumericalError) as info:
        sim.step(dt=1.0)
    assert isinstance(info.value, RuntimeError)
    assert info.value.t == 0.0 and info.value.quantity is not None
    assert sim.t == t and sim.steps == 0
    np.testing.assert_array_equal(sim.x, x)


@pytest.mark.parametrize("engine", ENGINES)
def test_timestep_floor(engine):
    sim = sphpy.Simulation("shock_tube", n=90, dt_min=1.0, engine=engine, eos="ideal")
    with pytest.raises(TimestepError):
        sim.step()


def test_output_errors(tmp_path):
    sim = sphpy.Simulation("shock_tube", n=90, eos="ideal")
    with pytest.raises(OutputError):
        sim.run(0.01, output=tmp_path / "missing" / "o.tsv")
    with pytest.raises(OutputError):
        sim.run(0.01, output=tmp_path)
    assert sim.t == 0.0


@pytest.mark.parametrize("engine", ENGINES)
def test_failed_run_keeps_last_good_state(engine, tmp_path):
    sim = sphpy.Simulation("shock_tube", n=90, timestep=0.01, engine=engine, eos="ideal")
    with pytest.raises(NumericalError):
        sim.run(0.2, dump_interval=0.01, output=tmp_path / "o.tsv")
    data = sphpy.read_tsv(tmp_path / "o.tsv")
    assert data.times[-1] == sim.t  # the last frame is the last good state
    np.testing.assert_array_equal(data.x[-1], sim.x)


def _clock_of_quarter_seconds(monkeypatch):
    """Simulation.run's progress clock advancing 0.25 s at each reading (one
    at the start, one after each step): the bar is due every 4th step."""
    import itertools
    from sphpy.engine import simulation
    readings = itertools.count()
    monkeypatch.setattr(simulation, "_progress_clock", lambda: next(readings) * 0.25)


def _rewrites(text):
    return text.count("%|")   # every rewrite of the bar draws its percentage and bar


@pytest.mark.parametrize("engine", ["c", "python"])
@pytest.mark.parametrize("timestep", [None, 1.5e-3], ids=["adaptive", "fixed"])
@pytest.mark.parametrize("dump_interval", [None, 0.002], ids=["one dump", "25 dumps"])
def test_progress_is_rewritten_every_second_whatever_the_dumps(monkeypatch, capsys, tmp_path, engine,
                                                              timestep, dump_interval):
    """D4 of issue 26: with one dump the bar used to show only at the end; now
    once per second of (here fake) wall time, and with many dumps not more."""
    _clock_of_quarter_seconds(monkeypatch)
    sim = sphpy.Simulation("shock_tube", n=90, eos="ideal", engine=engine, timestep=timestep)
    output = None if dump_interval is None else tmp_path / "o.tsv"
    sim.run(0.05, dump_interval=dump_interval, output=output, progress=True)
    assert sim.steps >= 20   # enough steps for several rewrites
    # The first drawing, then one every 4th step (a second of the fake clock).
    assert _rewrites(capsys.readouterr().err) == 1 + sim.steps // 4


def test_sphpy_run_rewrites_its_progress_every_second(monkeypatch, capsys, tmp_path):
    from sphpy import cli
    _clock_of_quarter_seconds(monkeypatch)
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)   # the bar shows on a terminal only
    assert cli.main(["run", "-N", "90", "-e", "ideal", "-t", "0.05", "-d", "0.05", "-f",
                     str(tmp_path / "o.tsv")]) == 0
    steps = sphpy.io.read_energy_log(tmp_path / "o.ev")["steps"][-1]
    assert steps >= 20 and _rewrites(capsys.readouterr().err) == 1 + steps // 4
