"""Robustness (issue 6): bad input is refused clearly by both front ends,
every failure mode is detected and named, interrupts keep a valid file, and
memory stays flat and clean."""

import _thread
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import sphpy
from sphpy import InvalidParameterError, NumericalError, TimestepError

from conftest import ROOT, current_rss_kib

SPHPY = [sys.executable, "-m", "sphpy", "run"]

# Bad options and the option each front end's one error line names: one
# name for both, or {front end: name} where they differ (the binary names
# the parameter, not the option, for the checks of sph_params_check; None:
# the front end has no such option), a tuple when two must be named.
BAD = [
    (["-N", "abc"], "-N"), (["-N", "-5"], "-N"), (["-N", "0"], "-N"),
    (["-N", "1000000000000"], "-N"),  # above SPH_N_MAX = 1e10 (csrc/sph_sim.h)
    (["-N", ""], "-N"), (["-N", "100abc"], "-N"),
    # What Python's int() and float() read but the binary's strtoll and strtod do
    # not: digit separators (read as 10 and 13), non-ASCII digits, trailing blanks.
    (["-N", "1_0"], "-N"), (["--eta", "1_3"], "--eta"), (["-N", "\u0661\u0660"], "-N"),
    (["-t", "0.1 "], "-t"), (["--left", "1_0,0,1"], "--left"),
    (["-t", "nan"], "-t"), (["-t", "inf"], "-t"), (["-t", "-1"], "-t"), (["-d", "-1"], "-d"),
    (["-d", "0"], "-d"), (["-w", "inf"], "-w"), (["-w", "0"], "-w"), (["-s", "-0.1"], "-s"),
    (["-h", "nan"], "-h"), (["-h", "0"], "-h"),
    # 1 + 1e-300 == 1: the run would stall at t = 2 dt / epsilon, after 9e15 steps.
    (["-h", "1e-300"], "-h"), (["-i", ""], "-i"), (["-i", "foo"], "-i"),
    (["-e", "gas"], "-e"), (["-m", "rk4"], "-m"), (["-k", "nope"], "-k"),
    (["-N", "9", "-N", "9"], "-N"), (["--nope"], "--nope"),
    (["-s", "0.9"], {"binary": "smoothing length", "sphpy": "-s"}),  # h <= L/2 = 0.5
    (["-w", "0.01", "-s", "0.1"], {"binary": "smoothing length", "sphpy": "-s"}),  # L/2 = 0.005
    (["--eta", "0"], {"binary": "eta", "sphpy": "--eta"}),
    (["--eta", "0.5"], {"binary": "eta", "sphpy": "--eta"}),  # below sigma w(0) = 2/3: C's check
    # Above 3 N sigma w(0) = 400 for N = 200: no h solves h = eta m / rho; the mass
    # rule's lattice sums (about 2 eta terms each) used to run for ever.
    (["--eta", "1e20"], {"binary": "eta", "sphpy": "--eta"}),
    (["--gamma", "1"], {"binary": "gamma", "sphpy": "--gamma"}),  # gamma > 1
    (["--gamma", "x"], "--gamma"), (["--cs", "0"], {"binary": "cs", "sphpy": "--cs"}),
    (["--cfl", "-0.1"], {"binary": "cfl", "sphpy": "--cfl"}),
    (["--alpha", "-1"], {"binary": "alpha", "sphpy": "--alpha"}),
    (["--beta", "-1"], {"binary": "beta", "sphpy": "--beta"}),
    (["--alpha-u", "-1"], {"binary": "alpha_u", "sphpy": "--alpha-u"}),
    (["--viscosity", "nope"], "--viscosity"), (["--alpha-min", "x"], "--alpha-min"),
    (["--alpha-min", "-1"], {"binary": "alpha_min", "sphpy": "--alpha-min"}),
    (["--viscosity", "mm97", "--alpha-min", "2"], {"binary": "alpha_min", "sphpy": "--alpha-min"}),
    (["-t", "1e300", "-d", "1e-10"], ("-t", "-d")),  # more than 1e8 dumps
    # sphpy's long forms of the binary's short options: named as typed.
    (["--init", "foo"], {"binary": None, "sphpy": "--init"}),
    (["--n", "0"], {"binary": None, "sphpy": "--n"}),
    (["--duration", "-1"], {"binary": None, "sphpy": "--duration"}),
    (["--smoothing-length", "0.9"], {"binary": None, "sphpy": "--smoothing-length"}),
    (["--engine", "nope"], {"binary": None, "sphpy": "--engine"}),
]
BAD_PATHS = ["missing/o.tsv", "/sys/sphpy_test.tsv", "."]


def _front_ends(binary):
    return {"binary": [str(binary)], "sphpy": SPHPY}


def _names(named, front_end):
    named = named.get(front_end) if isinstance(named, dict) else named
    return (named,) if isinstance(named, str) else named


def _mentions(line, name):
    """`name` in `line` as a whole word or option (so -s is not found in
    --smoothing-length, nor eta in --eta)."""
    return re.search(rf"(?<![\w-]){re.escape(name)}(?![\w-])", line) is not None


@pytest.mark.parametrize("front_end", ["binary", "sphpy"])
@pytest.mark.parametrize("args,named", [pytest.param(a, n, id=" ".join(a) or "empty")
                                         for a, n in BAD])
def test_bad_options(binary, tmp_path, front_end, args, named):
    names = _names(named, front_end)
    if names is None:
        pytest.skip(f"the {front_end} has no such option")
    target = tmp_path / "o.tsv"
    target.write_text("keep\n")
    result = subprocess.run(_front_ends(binary)[front_end] + args + ["-f", str(target)],
                            capture_output=True, text=True, cwd=tmp_path, timeout=60)
    assert result.returncode == 2, result.stderr  # never a signal (negative)
    lines = result.stderr.splitlines()  # no warning either: the set-up is not reached
    assert len(lines) == 1, result.stderr
    assert all(_mentions(lines[0], name) for name in names), lines[0]
    assert target.read_text() == "keep\n"


@pytest.mark.parametrize("front_end", ["binary", "sphpy"])
@pytest.mark.parametrize("path", BAD_PATHS)
def test_bad_output_paths(binary, tmp_path, front_end, path):
    result = subprocess.run(_front_ends(binary)[front_end] + ["-N", "90", "-q", "-f", path],
                            capture_output=True, text=True, cwd=tmp_path, timeout=60)
    assert result.returncode == 2 and path.rstrip(".") in result.stderr
    assert not (tmp_path / "missing").exists()


def test_sigint_binary_keeps_a_valid_file(binary, tmp_path):
    proc = subprocess.Popen([str(binary), "-N", "18000", "-t", "100", "-d", "0.5", "-q",
                             "-f", "o.tsv"], cwd=tmp_path, stderr=subprocess.PIPE, text=True)
    time.sleep(1.0)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130 and "interrupted" in stderr
    data = sphpy.read_tsv(tmp_path / "o.tsv")  # raises on half a dump block
    assert data.x.shape[0] == 2 and 0 < data.times[-1] < 100


def test_keyboard_interrupt_in_run_keeps_a_valid_file(tmp_path):
    sim = sphpy.Simulation("shock_tube", n=18000)
    # Python's own SIGINT handler for the test: where pytest was started with SIGINT ignored
    # (a background job of a script), interrupt_main would do nothing and the run would go on
    # towards t = 100
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    timer = threading.Timer(0.5, _thread.interrupt_main)
    timer.start()
    try:
        with pytest.raises(KeyboardInterrupt):
            sim.run(100.0, dump_interval=50.0, output=tmp_path / "o.tsv")
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, previous)
    data = sphpy.read_tsv(tmp_path / "o.tsv")
    assert data.times[-1] == sim.t and 0 < sim.t < 50
    np.testing.assert_array_equal(data.rho[-1], sim.rho)


@pytest.mark.parametrize("engine", ["c", "python"])
def test_particle_leaving_the_box(engine):
    sim = sphpy.Simulation.from_arrays([-0.2, 0.0, 0.45], [0.0, 0.0, 100.0], [1.0] * 3,
                                       [0.3] * 3, 1.0, eos="isothermal", smoothing_length=0.3,
                                       engine=engine)
    with pytest.raises(NumericalError) as info:
        sim.step(dt=0.01)
    assert info.value.quantity == "x" and info.value.particle == 2
    assert sim.t == 0 and sim.x[2] == 0.45


def test_order_changes_past_the_threshold():
    kw = dict(eos="isothermal", smoothing_length=0.1, max_order_changes=2, integrator="euler")
    sim = sphpy.Simulation.from_arrays([-0.1, 0.0, 0.1], [10.0, 0.0, -10.0], [1.0] * 3,
                                       [0.1] * 3, 1.0, **kw)
    with pytest.raises(NumericalError) as info:
        sim.step(dt=0.02)  # the three particles reverse their order: 3 swaps
    assert info.value.quantity == "order" and sim.order_changes == 0


def test_order_changes_are_counted():
    sim = sphpy.Simulation.from_arrays([-0.1, 0.1], [5.0, -5.0], [1.0] * 2, [0.1] * 2, 1.0,
                                       eos="isothermal", smoothing_length=0.01, alpha=0.0)
    sim.step(dt=0.03)
    assert sim.order_changes == 1 and np.all(np.diff(sim.x) >= 0)


def _restart_file_at(run_binary, tmp_path, t):
    """A run's file whose header says it started at t (no energy log: the
    time is the header's)."""
    assert run_binary("-N", "30", "-t", "0.01", "-q", "-f", "a.tsv").returncode == 0
    (tmp_path / "a.ev").unlink()
    path = tmp_path / "a.tsv"
    lines = path.read_text().split("\n")
    path.write_text("\n".join([lines[0] + f"\tstart_time={t!r}"] + lines[1:]))
    return path


def test_binary_fixed_step_that_does_not_advance_t(run_binary, tmp_path):
    # At t = 1e5 half the rounding unit of t is 7.3e-12 (2^-37): t + 1e-12 == t,
    # and the run used to repeat that step for ever.
    _restart_file_at(run_binary, tmp_path, 1e5)
    result = run_binary("--restart", "a.tsv", "-h", "1e-12", "-t", "100000.02", "-q",
                        "-f", "b.tsv", timeout=60)
    assert result.returncode == 2 and "too small to go from" in result.stderr, result.stderr
    assert len(result.stderr.splitlines()) == 1 and not (tmp_path / "b.tsv").exists()


@pytest.mark.parametrize("engine", ["c", "python"])
def test_step_that_does_not_advance_t(run_binary, tmp_path, engine):
    path = _restart_file_at(run_binary, tmp_path, 1e5)
    sim = sphpy.Simulation.from_tsv(path, timestep=1e-12, engine=engine)
    with pytest.raises(InvalidParameterError, match="timestep.*too small|large enough"):
        sim.run(sim.t + 0.01, output=tmp_path / "b.tsv")
    assert not (tmp_path / "b.tsv").exists()
    x = sim.x.copy()
    with pytest.raises(TimestepError) as info:
        sim.step(t_stop=sim.t + 0.01)
    assert info.value.quantity == "dt" and info.value.value == 1e-12
    np.testing.assert_array_equal(sim.x, x)  # refused before the step
    # A step of one's own too.
    sim = sphpy.Simulation.from_tsv(path, dt_min=0.0, engine=engine)
    with pytest.raises(TimestepError, match="does not advance t"):
        sim.step(dt=1e-13)


def test_step_limit():
    sim = sphpy.Simulation("shock_tube", n=90, max_steps=3)
    with pytest.raises(TimestepError) as info:
        sim.run(1.0)
    assert sim.steps == 3 and info.value.quantity == "steps"


# Mostly valid values, so that most examples run physics: each parameter is
# drawn from its bad strategy one time in twenty (hypothesis draws the
# first and last entries of a list more often than the rest, so in practice
# more often: measured, 76% of the examples run).
_CASES = {"valid": 0, "all": 0}


@st.composite
def _mostly(draw, good, bad):
    return draw(bad) if draw(st.sampled_from([False] * 19 + [True])) else draw(good)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scene=_mostly(st.sampled_from(["uniform", "colliding_streams", "shock_tube"]),
                     st.sampled_from(["x", ""])),
       n=_mostly(st.integers(10, 60), st.one_of(st.integers(-3, 9), st.floats(allow_nan=True))),
       width=_mostly(st.floats(0.5, 20), st.floats(allow_nan=True, allow_infinity=True)),
       eos=_mostly(st.sampled_from(["ideal", "isothermal"]), st.sampled_from(["vdw", None])),
       integrator=_mostly(st.sampled_from(["euler", "rk2"]), st.just(3)),
       h=_mostly(st.one_of(st.none(), st.floats(0.05, 0.2)), st.floats(-1, 2)),
       dt=_mostly(st.one_of(st.none(), st.floats(1e-5, 1e-4)), st.floats(-1e-3, 1.0)),
       alpha=_mostly(st.floats(0.5, 5), st.floats(-1, 10)),
       cfl=_mostly(st.floats(0.05, 0.5), st.floats(-0.5, 3)),
       gamma=_mostly(st.floats(1.1, 3), st.floats(0.5, 3)),
       engine=st.sampled_from(["c", "python"]))
def _constructor_case(scene, n, width, eos, integrator, h, dt, alpha, cfl, gamma, engine):
    _CASES["all"] += 1
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            sim = sphpy.Simulation(scene, n=n, width=width, eos=eos, integrator=integrator,
                                   smoothing_length=h, timestep=dt, alpha=alpha, cfl=cfl,
                                   gamma=gamma, engine=engine, max_steps=None)
        for _ in range(3):
            sim.step()
    except (InvalidParameterError, NumericalError):
        return
    _CASES["valid"] += 1
    for field in (sim.x, sim.v, sim.u, sim.rho, sim.h, sim.P):
        assert np.all(np.isfinite(field))


def test_constructor_runs_or_raises_documented_errors():
    """Any arguments: a run of three steps or a documented exception, never
    another error or a non-finite state; at least half the examples run."""
    _CASES.update(valid=0, all=0)
    _constructor_case()
    assert _CASES["valid"] >= _CASES["all"] / 2, _CASES


def test_ten_thousand_dumps(tmp_path):
    sim = sphpy.Simulation("colliding_streams", n=30, width=15, eos="isothermal")
    sim.run(0.01, dump_interval=0.01)  # warm up
    before = current_rss_kib() / 1024
    sim.run(1.01, dump_interval=1e-4, output=tmp_path / "o.tsv")
    # Output is streamed: 10^4 dumps of 30 particles are ~9 MB on disk and
    # must cost no memory; 5 MiB allows allocator noise.
    assert current_rss_kib() / 1024 - before < 5
    data = sphpy.read_tsv(tmp_path / "o.tsv")
    assert data.x.shape == (10001, 30) and data.times[-1] == 1.01


needs_valgrind = pytest.mark.skipif(shutil.which("valgrind") is None, reason="no valgrind")
# The OpenMP runtime's own lifetime allocations are not the engine's leaks.
SUPPRESSIONS = "--suppressions=" + str(ROOT / "tests" / "valgrind-libgomp.supp")


@needs_valgrind
@pytest.mark.parametrize("args,status", [
    (["-N", "45", "-e", "ideal", "-t", "0.005", "-q"], 0),
    (["-N", "90", "-e", "ideal", "-h", "0.01", "-t", "0.2", "-q"], 3),
    (["-N", "2", "-i", "uniform", "-q"], 3),
    (["-N", "abc"], 2),
])
def test_valgrind_binary(binary, tmp_path, args, status):
    result = subprocess.run(["valgrind", "-q", "--leak-check=full", "--errors-for-leak-kinds=all",
                             "--error-exitcode=99", SUPPRESSIONS, str(binary), *args, "-f", "o.tsv"],
                            cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert result.returncode == status, result.stderr


@needs_valgrind
def test_valgrind_c_tests():
    subprocess.run(["make", "-C", str(ROOT), "build/test_engine"], check=True, capture_output=True)
    result = subprocess.run(["valgrind", "-q", "--leak-check=full", "--errors-for-leak-kinds=all",
                             "--error-exitcode=99", SUPPRESSIONS, str(ROOT / "build" / "test_engine")],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr + result.stdout


def test_sanitizers():
    result = subprocess.run(["make", "-C", str(ROOT), "sanitize"], capture_output=True,
                            text=True, timeout=600)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]


THREADS_SCRIPT = """
import sys, numpy as np, sphpy
sim = sphpy.Simulation("shock_tube", n=19998, eos="ideal")
threads = []
for _ in range(50):
    sim.step()
    threads.append(sim.threads)
np.save(sys.argv[1], np.concatenate([sim.x, sim.v, sim.u, sim.rho, sim.h, sim.dvdt, sim.dudt]))
print(min(threads), max(threads))
"""


def assert_same_bits_on_1_and_2_threads(tmp_path, script):
    """Run `script` (it saves its arrays to argv[1] and prints the fewest and
    the most threads its steps ran on) with SPH_THREADS = 1 and 2: the same
    bits.  SPH_THREADS fixes the count of every step, which the tuner would
    otherwise keep at one while the other core is busy (csrc/sph_tuner.h):
    this runs two threads whatever the load."""
    results = {}
    for threads in (1, 2):
        out = tmp_path / f"t{threads}.npy"
        env = dict(os.environ, SPH_THREADS=str(threads))
        result = subprocess.run([sys.executable, "-c", script, str(out)], env=env,
                                capture_output=True, text=True, timeout=300)
        assert result.returncode == 0, result.stderr
        assert result.stdout.split() == [str(threads)] * 2, result.stdout
        results[threads] = np.load(out)
    np.testing.assert_array_equal(results[1], results[2])


def test_threads_give_bit_identical_results(tmp_path):
    """N = 19998 (the parallel loops start at 4096) on 2 threads against 1:
    the same bits."""
    assert_same_bits_on_1_and_2_threads(tmp_path, THREADS_SCRIPT)


@pytest.mark.parametrize("value", ["0", "two", "2.5", "-1", "1025"])
def test_a_bad_thread_count_is_refused(run_binary, value, monkeypatch):
    monkeypatch.setenv("SPH_THREADS", value)
    with pytest.raises(InvalidParameterError, match=f'SPH_THREADS = "{value}"'):
        sphpy.Simulation("uniform", n=10)
    result = run_binary("-N", "10", "-t", "0.01", "-q", "-f", "a.tsv")
    assert result.returncode == 2 and result.stderr.count("\n") == 1
    assert f'SPH_THREADS = "{value}"' in result.stderr


def test_rollback_after_a_sort_that_gave_up():
    """rk2 with at most one order change per update: the half step swaps
    particles 0 and 1; the full step reverses 2, 3, 4 (three swaps) and the
    sort gives up after one.  The restored state is then two swaps from
    sorted: the rollback must still sort it (it used to stop at the limit,
    leaving the state unsorted and its own message in place of the
    failure's)."""
    x = [-0.1, -0.05, 0.1, 0.15, 0.2]
    v = [10.0, -10.0, 8.0, 0.0, -8.0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # h = 1e-4 sees no neighbour: no forces
        sim = sphpy.Simulation.from_arrays(x, v, [1.0] * 5, [0.1] * 5, 1.0, eos="isothermal",
                                           smoothing_length=1e-4, alpha=0.0,
                                           max_order_changes=1, integrator="rk2")
    with pytest.raises(NumericalError, match="changed order more than 1 times") as info:
        sim.step(dt=0.01)
    assert info.value.quantity == "order" and info.value.t == 0
    np.testing.assert_array_equal(sim.x, x)
    np.testing.assert_array_equal(sim.v, v)
    assert sim.t == 0 and sim.order_changes == 0


def _peak_rss_bytes(args, cwd):
    """Peak resident memory of a child process (its own, from wait4)."""
    proc = subprocess.Popen(args, cwd=cwd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(proc.pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0, proc.stderr.read()
    proc.stderr.close()
    return usage.ru_maxrss * 1024


def test_binary_memory_per_particle(binary, tmp_path):
    """The binary streams its output: its peak memory beyond that of a tiny
    run stays under 200 bytes per particle (the engine holds 144; it used to
    peak at 255, buffering a whole frame of text)."""
    n = 300_000
    base = _peak_rss_bytes([str(binary), "-N", "999", "-t", "0.0001", "-q", "-f", "a.tsv"], tmp_path)
    peak = _peak_rss_bytes([str(binary), "-N", str(n), "-t", "1e-6", "-q", "-f", "b.tsv"], tmp_path)
    assert (peak - base) / n < 200
    assert sphpy.read_tsv(tmp_path / "b.tsv").x.shape == (2, n)
