"""The defects of the hardening issue (issue 10) on the Python side and the
binary's command line: one test each, every one failing before its fix."""

import subprocess
import sys
import threading
import warnings

import numpy as np
import pytest

import sphpy
from sphpy import EngineMemoryError, InvalidParameterError, NumericalError, SPHError

ENGINES = ("c", "python")


def test_defaults_are_the_binary_s(run_binary, tmp_path):
    """`SPH -f a.tsv` and `Simulation().run(1.0, output="b.tsv")` are the
    same run (the original's defaults: shock_tube, N 200, isothermal)."""
    result = run_binary("-q", "-f", "a.tsv")
    assert result.returncode == 0, result.stderr
    with pytest.warns(UserWarning, match="multiple of 9"):
        sim = sphpy.Simulation()
    sim.run(1.0, output=tmp_path / "b.tsv")
    assert (tmp_path / "a.tsv").read_bytes() == (tmp_path / "b.tsv").read_bytes()
    assert (tmp_path / "a.ev").read_bytes() == (tmp_path / "b.ev").read_bytes()


@pytest.mark.parametrize("engine", ENGINES)
def test_with_closes(engine):
    with sphpy.Simulation("uniform", n=90, engine=engine) as sim:
        rho = sim.rho
        sim.step()
        assert sim.dt_last > 0 and np.all(sim.c == 1.0)  # isothermal: c = cs
    with pytest.raises(SPHError, match="closed"):
        sim.step()
    assert "closed" in repr(sim) and np.all(np.isfinite(rho))  # views stay valid


@pytest.mark.parametrize("engine", ENGINES)
def test_sound_speed_is_readable(engine):
    sim = sphpy.Simulation("shock_tube", n=90, eos="ideal", gamma=1.4, engine=engine)
    # c = sqrt(gamma P / rho), the EOS of docs/physics.md section 5.
    np.testing.assert_allclose(sim.c, np.sqrt(1.4 * sim.P / sim.rho), rtol=1e-15)


def test_messages_show_plain_numbers():
    with pytest.raises(InvalidParameterError) as info:
        sphpy.Simulation.from_arrays(np.array([-0.1, 0.1]), [0, 0], [1, -1.0], [1, 1], 1.0)
    assert "np.float64" not in str(info.value) and "-1.0" in str(info.value)
    with pytest.raises(InvalidParameterError) as info:
        sphpy.Simulation(gamma=np.float64(0.5))
    assert "np.float64" not in str(info.value) and "gamma=0.5" in str(info.value)


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("x,why", [([-0.5, 0.1], "mirror image"), ([0.1, 0.1], "one position")])
def test_from_arrays_refuses_walls_and_duplicates(engine, x, why):
    with pytest.raises(InvalidParameterError, match=why):
        sphpy.Simulation.from_arrays(x, [0, 0], [1, 1], [0.5, 0.5], 1.0, engine=engine)


@pytest.mark.parametrize("engine", ENGINES)
def test_eta_too_small_for_the_kernel(engine):
    # Below sigma w(0) = 2/3 the h solve has no root: it used to fail at
    # t = 0 with "did not converge (h = 8.8e-32)".
    with pytest.raises(InvalidParameterError, match="eta"):
        sphpy.Simulation("uniform", n=90, eta=0.6, engine=engine)


@pytest.mark.parametrize("engine", ENGINES)
def test_eta_too_large_for_any_h(engine):
    # 3 N sigma w(0) = 3 * 30 * 2/3 = 60: above it no h solves h rho = eta m
    # for the heaviest particle (csrc/sph_sim.c eta_max); eta = 1e20 used to
    # hang the C engine in the mass rule's lattice sums and raise numpy's
    # "Maximum allowed size exceeded" ValueError in the twin.
    with pytest.raises(InvalidParameterError, match="eta.*at most 60"):
        sphpy.Simulation("uniform", n=30, eta=1e20, engine=engine)
    with pytest.raises(InvalidParameterError, match="eta.*at most 60"):
        sphpy.Simulation("uniform", n=30, eta=60.5, engine=engine)
    # At the bound the set-up is tried, and fails in the h solve (h > L/R).
    with pytest.raises(NumericalError):
        sphpy.Simulation("uniform", n=30, eta=60, engine=engine)
    # A fixed h has no such bound.
    sphpy.Simulation("uniform", n=30, eta=1e20, smoothing_length=0.1, engine=engine)


@pytest.mark.parametrize("engine", ENGINES)
def test_step_and_run_refuse_arguments_of_the_wrong_type(engine, tmp_path, monkeypatch):
    # t_stop used to reach a bare comparison (TypeError, or numpy's ValueError
    # for an array); output=123 made the C engine write a file "123" and the
    # twin raise TypeError.
    monkeypatch.chdir(tmp_path)
    sim = sphpy.Simulation("uniform", n=30, engine=engine)
    for t_stop in ("1", None, [1.0], np.array([1.0, 2.0]), True):
        with pytest.raises(InvalidParameterError, match="t_stop"):
            sim.step(t_stop=t_stop)
    with pytest.raises(InvalidParameterError, match="output"):
        sim.run(0.01, output=123)
    assert list(tmp_path.iterdir()) == [] and sim.t == 0
    sim.run(0.01, output=bytes(tmp_path / "b.tsv"))  # a bytes path is a path
    assert sphpy.read_tsv(tmp_path / "b.tsv").times[-1] == 0.01


def test_binary_restart_refuses_an_eta_too_large(run_binary, tmp_path):
    assert run_binary("-N", "20", "-t", "0.01", "-q", "-f", "a.tsv").returncode == 0
    path = tmp_path / "a.tsv"
    lines = path.read_text().split("\n")
    path.write_text("\n".join([lines[0].replace("eta=1.3", "eta=1e300")] + lines[1:]))
    result = run_binary("--restart", "a.tsv", "-f", "b.tsv", timeout=60)
    assert result.returncode == 2 and "line 1: invalid eta" in result.stderr, result.stderr
    assert not (tmp_path / "b.tsv").exists()


@pytest.mark.parametrize("engine", ENGINES)
def test_warnings(engine):
    with pytest.warns(UserWarning, match="see no neighbour"):
        sphpy.Simulation("uniform", n=90, smoothing_length=1e-6, engine=engine)
    with pytest.warns(UserWarning, match="stability map"):
        sphpy.Simulation("uniform", n=90, integrator="euler", engine=engine)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sphpy.Simulation("uniform", n=90, integrator="euler", cfl=0.05, engine=engine)
        sphpy.Simulation("uniform", n=90, integrator="euler", timestep=1e-3, engine=engine)


def test_both_engines_warn_alike():
    texts = {}
    for engine in ENGINES:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            sphpy.Simulation("uniform", n=90, smoothing_length=1e-3, integrator="euler",
                             engine=engine)
        texts[engine] = [str(w.message) for w in caught]
    assert texts["c"] == texts["python"] and len(texts["c"]) == 2


def test_binary_warnings_and_quiet(run_binary):
    loud = run_binary("-N", "90", "-s", "1e-6", "-m", "euler", "-t", "0", "-f", "o.tsv")
    quiet = run_binary("-N", "90", "-s", "1e-6", "-m", "euler", "-t", "0", "-q", "-f", "o.tsv")
    assert loud.returncode == quiet.returncode == 0
    assert loud.stderr.count("warning") == 2 and quiet.stderr == ""


@pytest.mark.parametrize("engine", ENGINES)
def test_custom_runs_are_labelled_custom(engine, tmp_path):
    sim = sphpy.Simulation.from_arrays(np.linspace(-0.4, 0.4, 40), np.zeros(40), np.ones(40),
                                       np.full(40, 0.02), 1.0, engine=engine)
    sim.run(0.01, output=tmp_path / "o.tsv")
    assert sphpy.read_tsv(tmp_path / "o.tsv").header["init"] == "custom"


@pytest.mark.parametrize("engine", ENGINES)
def test_continued_run_records_its_start(engine, tmp_path):
    sim = sphpy.Simulation("shock_tube", n=90, eos="ideal", engine=engine)
    sim.run(0.05)
    sim.run(0.1, dump_interval=0.01, output=tmp_path / "o.tsv")
    data = sphpy.read_tsv(tmp_path / "o.tsv")
    # The original's plot.py rebuilds the times as k * dump_interval from 0,
    # up to `duration`: the span of the run; start_time gives the rest.
    assert data.header["duration"] == pytest.approx(0.05, rel=1e-12)
    assert data.header["start_time"] == 0.05
    np.testing.assert_allclose(data.times, 0.05 + 0.01 * np.arange(6), rtol=0, atol=1e-15)


def test_continued_runs_agree_between_engines(tmp_path):
    for engine in ENGINES:
        sim = sphpy.Simulation("shock_tube", n=90, eos="ideal", engine=engine)
        sim.run(0.02)
        sim.run(0.04, dump_interval=0.01, output=tmp_path / f"{engine}.tsv")
    c, py = (sphpy.read_tsv(tmp_path / f"{e}.tsv") for e in ENGINES)
    assert c.header == py.header
    np.testing.assert_array_equal(c.times, py.times)


@pytest.mark.parametrize("engine", ENGINES)
def test_zero_duration_writes_the_first_state(engine, tmp_path):
    sim = sphpy.Simulation("uniform", n=90, engine=engine)
    sim.run(0.0, output=tmp_path / "o.tsv")
    assert sphpy.read_tsv(tmp_path / "o.tsv").x.shape == (1, 90) and sim.steps == 0


def test_binary_zero_duration(run_binary, tmp_path):
    result = run_binary("-N", "90", "-t", "0", "-q", "-f", "o.tsv")
    assert result.returncode == 0, result.stderr
    data = sphpy.read_tsv(tmp_path / "o.tsv")
    assert data.x.shape == (1, 90) and data.times[0] == 0


@pytest.mark.parametrize("engine", ENGINES)
def test_too_many_dumps_are_refused(engine, tmp_path):
    sim = sphpy.Simulation("uniform", n=90, engine=engine)
    with pytest.raises(InvalidParameterError, match="until.*dump_interval"):
        sim.run(1e300, dump_interval=1e-10, output=tmp_path / "o.tsv")
    assert not (tmp_path / "o.tsv").exists() and sim.t == 0


def test_binary_refuses_too_many_dumps(run_binary, tmp_path):
    result = run_binary("-t", "1e300", "-d", "1e-10", "-f", "o.tsv")
    assert result.returncode == 2 and "-t" in result.stderr and "-d" in result.stderr
    assert not (tmp_path / "o.tsv").exists()


def test_more_than_the_machine_holds(run_binary, tmp_path):
    # 1e9 particles of 144 bytes are 144 GB: refused before any allocation.
    with pytest.raises(EngineMemoryError, match="physical memory"):
        sphpy.Simulation("uniform", n=10**9)
    result = run_binary("-N", "1000000000", "-f", "o.tsv")
    assert result.returncode == 1 and "physical memory" in result.stderr
    assert result.stderr.count("\n") == 1 and not (tmp_path / "o.tsv").exists()


def test_the_twin_refuses_more_than_the_machine_holds():
    # 1e9 particles of the twin's 1300 bytes are 1.3 TB; this machine has far
    # less, so it is refused before numpy allocates anything.
    with pytest.raises(EngineMemoryError, match="numpy engine.*physical memory"):
        sphpy.Simulation("uniform", n=10**9, engine="python")


def test_error_codes_come_from_the_library():
    from sphpy._libsph import lib
    assert InvalidParameterError.code == lib.GSL_EINVAL
    assert NumericalError.code == lib.GSL_ERUNAWAY
    assert sphpy.TimestepError.code == lib.GSL_ETOL


def test_python_engine_needs_no_compiled_extension(tmp_path):
    """With sphpy._libsph unimportable, the numpy twin still runs."""
    script = """
import sys
class Block:
    def find_spec(self, name, path=None, target=None):
        if name == "sphpy._libsph":
            raise ImportError("blocked for this test")
sys.meta_path.insert(0, Block())
import sphpy
sim = sphpy.Simulation("shock_tube", n=90, eos="ideal", engine="python")
sim.run(0.01, output="o.tsv")
print(sim.steps, sphpy.read_tsv("o.tsv").x.shape, sphpy.InvalidParameterError.code)
"""
    result = subprocess.run([sys.executable, "-c", script], cwd=tmp_path,
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    steps, *_, code = result.stdout.split()
    assert int(steps) > 0 and code == "None"


def test_two_threads_keep_their_own_errors():
    """cffi releases the GIL: a failure in one thread must never raise the
    other thread's message (the record used to be one per process)."""
    slow = sphpy.Simulation("shock_tube", n=19998, eos="ideal")
    quick = sphpy.Simulation("shock_tube", n=90, eos="ideal", max_steps=1)
    quick.step()
    messages = {"slow": [], "quick": []}

    def fail_often(sim, name, dt):
        for _ in range(40 if name == "slow" else 4000):
            try:
                sim.step(dt=dt)
            except NumericalError as error:
                messages[name].append(str(error))

    threads = [threading.Thread(target=fail_often, args=(slow, "slow", 1.0)),
               threading.Thread(target=fail_often, args=(quick, "quick", None))]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert len(messages["slow"]) == 40 and len(messages["quick"]) == 4000
    assert not any("step limit" in m for m in messages["slow"])
    assert all("step limit" in m for m in messages["quick"])


def test_the_fixed_h_warning_looks_across_the_seam():
    """In a periodic box the end particles 0.002 apart across the seam see
    each other (2h = 0.02): only the three inner ones are alone, in both
    engines (with walls the ends would be alone too)."""
    x = np.array([-0.499, -0.2, 0.0, 0.2, 0.499])
    texts = {}
    for engine in ENGINES:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            sphpy.Simulation.from_arrays(x, np.zeros(5), np.ones(5), np.full(5, 0.2), 1.0,
                                         boundary="periodic", smoothing_length=0.01,
                                         engine=engine)
        texts[engine] = [str(w.message) for w in caught]
    assert texts["c"] == texts["python"] and "3 particles" in texts["c"][0]
