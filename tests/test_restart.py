"""Restarts (docs/physics.md section 16.1): `SPH --restart FILE`,
`Simulation.from_tsv`, `sphpy run --restart`, and the masses line of files
whose masses are not all equal.

Restart equality, measured (Sod, ideal gas, 0 -> 0.125 then -> 0.25 against
0 -> 0.25, dump interval 1/64 so that the dump times t0 + k D of both runs
are the same doubles):

* fixed h: bit-identical (rk2, euler; binary, C engine, twin): x, v, u are
  written with %.17g and read back exactly, and with a fixed h everything
  else is a function of them.
* variable h: the restored state's h is re-solved from the dump's (already
  converged) h; the solve takes one more Newton step of size <= 1e-12 h, so
  h and rho differ from the uninterrupted run's by a few ulps (measured
  <= 7e-16 relative) and so do the derivatives and, through them, the
  first adaptive dt.  After 0.125 more of the run the fields differ by
  <= 2e-13 (v, u, rho, absolute, O(1) values): round-off.
* leapfrog: the uninterrupted run's derivatives after a step belong to the
  predicted state (x_{n+1}, v_pred, u_pred) (section 11.3); a restart
  evaluates them at the state itself (there is no v_pred in a dump), so the
  first kick differs by O(dt) in a, and the runs agree to the scheme's
  truncation error (measured ~5e-6 in v, u, rho), not to round-off.
"""

import shutil
import warnings

import numpy as np
import pytest

import sphpy
from sphpy.errors import FormatError, InvalidParameterError

D = 0.015625  # 1/64: t0 + k D exact, the same doubles as k D
T1, T2 = 0.125, 0.25
# Variable h: a few ulps at the restart (the h solve's last Newton step,
# see above), grown by 0.125 of Sod to the measured <= 2e-13; 1e-11 leaves
# a margin of 50.
ROUND_OFF = 1e-11
FIELDS = ("x", "v", "u", "rho", "h", "P")


def last_state(path):
    data = sphpy.read_tsv(path)
    return data, {f: getattr(data, f)[-1] for f in FIELDS + ("m",)}


def assert_same(a, b, atol):
    for f in FIELDS + ("m",):
        if atol == 0:
            np.testing.assert_array_equal(a[f], b[f], err_msg=f)
        else:
            np.testing.assert_allclose(a[f], b[f], rtol=0, atol=atol, err_msg=f)


# --- binary ------------------------------------------------------------------

@pytest.mark.parametrize("options, atol", [
    (("-m", "rk2", "-s", "0.01"), 0),            # fixed h: bit-identical
    (("-m", "euler", "-s", "0.01"), 0),
    (("-m", "rk2", "-s", "0.01", "-h", "0.0009765625"), 0),  # fixed dt = 1/1024
    (("-m", "rk2"), ROUND_OFF),                   # variable h: round-off
    (("-m", "rk2", "-h", "0.0009765625"), ROUND_OFF),
])
def test_binary_restart_equals_the_whole_run(run_binary, tmp_path, options, atol):
    common = ("-N", "200", "-e", "ideal", "-d", D, "-q", *options)
    assert run_binary("-f", "whole.tsv", "-t", T2, *common).returncode == 0
    assert run_binary("-f", "first.tsv", "-t", T1, *common).returncode == 0
    result = run_binary("-f", "second.tsv", "--restart", "first.tsv", "-t", T2, "-q")
    assert result.returncode == 0, result.stderr
    whole, a = last_state(tmp_path / "whole.tsv")
    second, b = last_state(tmp_path / "second.tsv")
    assert second.times[-1] == whole.times[-1] == T2
    assert_same(a, b, atol)
    # The continued run says what it began as, and when it was restarted.
    h = second.header
    assert h["init"] == "shock_tube" and h["start_time"] == T1 and h["duration"] == T2 - T1
    assert h["boundary"] == "walls" and h["method"] == whole.header["method"]
    # Its dumps are at the whole run's dump times from T1 on.
    np.testing.assert_array_equal(second.times, whole.times[whole.times >= T1])


def test_binary_restart_defaults_to_the_file_s_end_and_interval(run_binary, tmp_path):
    assert run_binary("-f", "a.tsv", "-N", "60", "-t", "0.05", "-d", "0.025", "-q").returncode == 0
    # The run is complete: without -t the restart writes its last state only.
    result = run_binary("-f", "b.tsv", "--restart", "a.tsv", "-q")
    assert result.returncode == 0, result.stderr
    b = sphpy.read_tsv(tmp_path / "b.tsv")
    assert b.n_frames == 1 and b.times[0] == 0.05
    a = sphpy.read_tsv(tmp_path / "a.tsv")
    np.testing.assert_array_equal(b.x[0], a.x[-1])
    # -d defaults to the file's.
    assert run_binary("-f", "c.tsv", "--restart", "a.tsv", "-t", "0.1", "-q").returncode == 0
    assert sphpy.read_tsv(tmp_path / "c.tsv").header["dump_interval"] == 0.025


def test_binary_restart_options_override_the_header(run_binary, tmp_path):
    assert run_binary("-f", "a.tsv", "-N", "60", "-t", "0.02", "-q").returncode == 0
    result = run_binary("-f", "b.tsv", "--restart", "a.tsv", "-t", "0.04", "--cfl", "0.1",
                        "-m", "euler", "-q")
    assert result.returncode == 0, result.stderr
    h = sphpy.read_tsv(tmp_path / "b.tsv").header
    assert h["cfl"] == 0.1 and h["method"] == "euler" and h["EOS"] == "isothermal"


@pytest.mark.parametrize("option", [("-N", "10"), ("-i", "uniform"), ("--mass", "spacing"),
                                    ("--amplitude", "0.1"), ("-T",)])
def test_binary_restart_refuses_initial_condition_options(run_binary, tmp_path, option):
    assert run_binary("-f", "a.tsv", "-N", "30", "-t", "0.01", "-q").returncode == 0
    result = run_binary("-f", "b.tsv", "--restart", "a.tsv", *option)
    assert result.returncode == 2
    assert "cannot be given with --restart" in result.stderr


def test_binary_restart_bad_end_time_and_same_file(run_binary, tmp_path):
    assert run_binary("-f", "a.tsv", "-N", "30", "-t", "0.02", "-q").returncode == 0
    result = run_binary("-f", "b.tsv", "--restart", "a.tsv", "-t", "0.01")
    assert result.returncode == 2 and "before the restart time" in result.stderr
    result = run_binary("-f", "a.tsv", "--restart", "a.tsv", "-t", "0.05")
    assert result.returncode == 2 and "is the restart file" in result.stderr


def cut(path, keep_bytes):
    data = path.read_bytes()
    path.write_bytes(data[:keep_bytes])


def test_binary_restart_from_a_truncated_file(run_binary, tmp_path):
    assert run_binary("-f", "a.tsv", "-N", "40", "-t", "0.03", "-q").returncode == 0
    path = tmp_path / "a.tsv"
    whole = sphpy.read_tsv(path)
    lines = path.read_bytes().splitlines(keepends=True)
    # Cut in the middle of the last dump's u line (header + 3 dumps + 3 lines of the 4th,
    # then half a line); the energy log still has a row for the cut dump.
    keep = sum(map(len, lines[:1 + 6 * 3 + 3])) + len(lines[1 + 6 * 3 + 3]) // 2
    cut(path, keep)
    result = run_binary("-f", "b.tsv", "--restart", "a.tsv", "-t", "0.04", "-q")
    assert result.returncode == 0, result.stderr
    b = sphpy.read_tsv(tmp_path / "b.tsv")
    # Dump 2 of 0 ... 3 was the last complete one: t = 0.02 (from the header now, since
    # the log has one row more than the file has dumps).
    assert b.times[0] == whole.times[2]
    for f in ("x", "v", "u"):
        np.testing.assert_array_equal(getattr(b, f)[0], getattr(whole, f)[2])
    # Cut just after a whole line: the dump is incomplete, dropped too.
    cut(path, sum(map(len, lines[:1 + 6 * 2 + 2])))
    assert run_binary("-f", "c.tsv", "--restart", "a.tsv", "-t", "0.04", "-q").returncode == 0
    assert sphpy.read_tsv(tmp_path / "c.tsv").times[0] == whole.times[1]


@pytest.mark.parametrize("damage, where", [
    (lambda lines: [lines[0]], "line 2: expected 6 lines"),                     # no dump
    (lambda lines: [b"N=abc\tbox_width=1\n"] + lines[1:], "line 1: expected a particle count"),
    (lambda lines: [lines[0].replace(b"kernel=cubic_spline", b"kernel=nope")] + lines[1:],
     "line 1: unknown kernel 'nope'"),
    (lambda lines: lines[:3] + [b"1\t2\n"] + lines[4:], "line 4: expected 40 numbers for 'v'"),
    (lambda lines: lines[:2] + [lines[2].replace(b"\t", b"\tx", 1)] + lines[3:],
     "line 3: expected a number for 'rho' in column 2"),
    (lambda lines: lines[:5] + [b"\n"] + lines[5:], "line 6: expected a line of numbers"),
    (lambda lines: [], "line 1: expected a header"),
])
def test_binary_restart_from_a_bad_file(run_binary, tmp_path, damage, where):
    assert run_binary("-f", "a.tsv", "-N", "40", "-t", "0.02", "-q").returncode == 0
    path = tmp_path / "a.tsv"
    path.write_bytes(b"".join(damage(path.read_bytes().splitlines(keepends=True))))
    result = run_binary("-f", "b.tsv", "--restart", "a.tsv", "-t", "0.05")
    assert result.returncode == 2, result.stderr
    assert "a.tsv " + where in result.stderr, result.stderr
    assert not (tmp_path / "b.tsv").exists()


def test_binary_restart_missing_file(run_binary):
    result = run_binary("-f", "b.tsv", "--restart", "nothing.tsv")
    assert result.returncode == 2 and "cannot open restart file 'nothing.tsv'" in result.stderr


def test_binary_restart_from_a_failed_run(run_binary, tmp_path):
    # A fixed dt far too large blows up (exit 3); the file ends with the last good state.
    result = run_binary("-f", "a.tsv", "-N", "90", "-e", "ideal", "-h", "0.01", "-t", "0.2", "-q")
    assert result.returncode == 3
    a = sphpy.read_tsv(tmp_path / "a.tsv")
    result = run_binary("-f", "b.tsv", "--restart", "a.tsv", "-h", "0.0005",
                        "-t", a.times[-1] + 0.01, "-q")
    assert result.returncode == 0, result.stderr
    b = sphpy.read_tsv(tmp_path / "b.tsv")
    assert b.times[0] == a.times[-1]   # the energy log's time of the last good state
    np.testing.assert_array_equal(b.v[0], a.v[-1])


# --- Python ------------------------------------------------------------------

@pytest.mark.parametrize("engine", ["c", "python"])
@pytest.mark.parametrize("integrator, smoothing_length, atol", [
    ("rk2", 0.01, 0), ("euler", 0.01, 0),      # fixed h: bit-identical
    ("rk2", None, ROUND_OFF), ("euler", None, ROUND_OFF),
    # leapfrog: the uninterrupted run's derivatives are those of the predicted
    # state; a restart's, those of the state (module docstring); measured ~5e-6.
    ("leapfrog", None, 1e-4),
])
def test_from_tsv_restart_equals_the_whole_run(tmp_path, engine, integrator, smoothing_length,
                                                atol):
    kw = dict(n=90, eos="ideal", integrator=integrator, engine=engine,
              smoothing_length=smoothing_length)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # set-up warnings are not the subject here
        whole = sphpy.Simulation("shock_tube", **kw)
        whole.run(T2, dump_interval=D, output=tmp_path / "whole.tsv", progress=False)
        first = sphpy.Simulation("shock_tube", **kw)
        first.run(T1, dump_interval=D, output=tmp_path / "first.tsv", progress=False)
        sim = sphpy.Simulation.from_tsv(tmp_path / "first.tsv", engine=engine)
    assert sim.t == T1 and sim.scene == "shock_tube" and sim.params["integrator"] == integrator
    for f in ("x", "v", "u", "m"):
        np.testing.assert_array_equal(getattr(sim, f), getattr(first, f))
    sim.run(T2, dump_interval=D, output=tmp_path / "second.tsv", progress=False)
    assert_same(last_state(tmp_path / "whole.tsv")[1], last_state(tmp_path / "second.tsv")[1], atol)


def test_c_engine_and_binary_restart_write_the_same_bytes(run_binary, tmp_path):
    assert run_binary("-f", "a.tsv", "-N", "60", "-t", "0.02", "-q").returncode == 0
    assert run_binary("-f", "bin.tsv", "--restart", "a.tsv", "-t", "0.04", "-q").returncode == 0
    sim = sphpy.Simulation.from_tsv(tmp_path / "a.tsv")
    sim.run(0.04, dump_interval=0.01, output=tmp_path / "c.tsv", progress=False)
    assert (tmp_path / "c.tsv").read_bytes() == (tmp_path / "bin.tsv").read_bytes()
    assert (tmp_path / "c.ev").read_bytes() == (tmp_path / "bin.ev").read_bytes()


def test_from_tsv_frame_and_overrides(tmp_path):
    sim = sphpy.Simulation("uniform", n=40)
    sim.run(0.02, dump_interval=0.01, output=tmp_path / "a.tsv", progress=False)
    data = sphpy.read_tsv(tmp_path / "a.tsv")
    again = sphpy.Simulation.from_tsv(tmp_path / "a.tsv", frame=1, cfl=0.1, engine="python")
    assert again.t == data.times[1] and again.params["cfl"] == 0.1
    np.testing.assert_array_equal(again.x, data.x[1])
    with pytest.raises(InvalidParameterError, match="frame=3"):
        sphpy.Simulation.from_tsv(tmp_path / "a.tsv", frame=3)
    with pytest.raises(InvalidParameterError, match="n cannot be given"):
        sphpy.Simulation.from_tsv(tmp_path / "a.tsv", n=10)


def test_from_tsv_truncated_and_bad(tmp_path):
    sim = sphpy.Simulation("uniform", n=40)
    sim.run(0.02, dump_interval=0.01, output=tmp_path / "a.tsv", progress=False)
    path = tmp_path / "a.tsv"
    whole = sphpy.read_tsv(path)
    cut(path, len(path.read_bytes()) - 100)
    sim = sphpy.Simulation.from_tsv(path)
    assert sim.t == whole.times[1]
    np.testing.assert_array_equal(sim.x, whole.x[1])
    path.write_text(path.read_text().splitlines()[0] + "\n")
    with pytest.raises(FormatError, match="line 2"):
        sphpy.Simulation.from_tsv(path)


# --- unequal masses ------------------------------------------------------------

def unequal(n=40):
    x = (np.arange(n) + 0.5) / n - 0.5
    m = np.where(x < 0, 1.0, 0.5) / n
    return x, np.zeros(n), np.full(n, 1.0), m


@pytest.mark.parametrize("engine", ["c", "python"])
def test_unequal_masses_round_trip(tmp_path, engine):
    x, v, u, m = unequal()
    sim = sphpy.Simulation.from_arrays(x, v, u, m, width=1.0, eos="ideal", engine=engine)
    sim.run(0.02, dump_interval=0.01, output=tmp_path / "a.tsv", progress=False)
    lines = (tmp_path / "a.tsv").read_text().splitlines()
    assert lines[0].endswith("\tmasses=per_dump")
    assert len(lines) == 1 + 7 * 3
    data = sphpy.read_tsv(tmp_path / "a.tsv")
    np.testing.assert_array_equal(data.m, np.broadcast_to(m, data.m.shape))
    np.testing.assert_array_equal(data.frame(-1)["m"], m)
    again = sphpy.Simulation.from_tsv(tmp_path / "a.tsv", engine=engine)
    assert again.scene == "custom" and again.t == 0.02
    np.testing.assert_array_equal(again.m, m)
    for f in ("x", "v", "u"):
        np.testing.assert_array_equal(getattr(again, f), getattr(sim, f))
    sim.run(0.04)
    again.run(0.04)
    for f in ("x", "v", "u"):
        np.testing.assert_allclose(getattr(again, f), getattr(sim, f), rtol=0, atol=ROUND_OFF)


def test_unequal_masses_c_and_python_writers_agree(run_binary, tmp_path):
    x, v, u, m = unequal()
    for engine in ("c", "python"):
        sim = sphpy.Simulation.from_arrays(x, v, u, m, width=1.0, engine=engine)
        sim.run(0.0, dump_interval=0.01, output=tmp_path / f"{engine}.tsv", progress=False)
    c, py = ((tmp_path / f"{e}.tsv").read_text().splitlines() for e in ("c", "python"))
    assert c[0] == py[0] and c[7] == py[7]      # header and the masses line: same bytes
    # The binary continues it, carrying the masses.
    result = run_binary("-f", "b.tsv", "--restart", "c.tsv", "-t", "0.01", "-q")
    assert result.returncode == 0, result.stderr
    np.testing.assert_array_equal(sphpy.read_tsv(tmp_path / "b.tsv").m[-1], m)


def test_equal_masses_have_six_lines(run_binary, tmp_path):
    assert run_binary("-f", "a.tsv", "-N", "30", "-t", "0.01", "-q").returncode == 0
    lines = (tmp_path / "a.tsv").read_text().splitlines()
    assert "masses=" not in lines[0] and len(lines) == 1 + 6 * 2
    data = sphpy.read_tsv(tmp_path / "a.tsv")
    assert np.all(data.m == data.header["mass"])


def test_seventh_line_read_by_header_key(tmp_path):
    # A seven-line file whose header lacks the key reads as a bad six-line one.
    x, v, u, m = unequal(10)
    sim = sphpy.Simulation.from_arrays(x, v, u, m, width=1.0)
    sim.run(0.0, output=tmp_path / "a.tsv", progress=False)
    path = tmp_path / "a.tsv"
    text = path.read_text().replace("\tmasses=per_dump", "")
    path.write_text(text + text.split("\n", 1)[1])
    with pytest.raises(FormatError):
        sphpy.read_tsv(path)


# --- sphpy run --restart -------------------------------------------------------

def test_cli_restart_matches_the_binary(run_binary, tmp_path, monkeypatch):
    from sphpy.cli import main
    assert run_binary("-f", "a.tsv", "-N", "60", "-t", "0.02", "-q").returncode == 0
    assert run_binary("-f", "bin.tsv", "--restart", "a.tsv", "-t", "0.04", "-q").returncode == 0
    monkeypatch.chdir(tmp_path)
    assert main(["run", "-f", "cli.tsv", "--restart", "a.tsv", "-t", "0.04", "-q"]) == 0
    assert (tmp_path / "cli.tsv").read_bytes() == (tmp_path / "bin.tsv").read_bytes()
    assert main(["run", "-f", "x.tsv", "--restart", "a.tsv", "-N", "4"]) == 2
    assert main(["run", "-f", "x.tsv", "--restart", "nothing.tsv"]) == 2
    shutil.copy(tmp_path / "a.tsv", tmp_path / "p.tsv")
    assert main(["run", "-f", "py.tsv", "--restart", "p.tsv", "-t", "0.03", "--engine",
                 "python", "-q"]) == 0
    assert sphpy.read_tsv(tmp_path / "py.tsv").times[-1] == 0.03


def test_restart_from_a_header_with_a_zero_dump_interval(run_binary, tmp_path, monkeypatch):
    # The energy log gives the time; dump_interval=0 is as none (sph_input.c
    # header_time, sphpy.io): 0.01 then.  `sphpy run` used to divide by it
    # (a ZeroDivisionError traceback, exit 1), the binary to refuse "-d 0".
    from sphpy.cli import main
    assert run_binary("-f", "a.tsv", "-N", "30", "-t", "0.02", "-q").returncode == 0
    path = tmp_path / "a.tsv"
    path.write_text(path.read_text().replace("dump_interval=0.01", "dump_interval=0", 1))
    assert run_binary("-f", "bin.tsv", "--restart", "a.tsv", "-t", "0.04", "-q").returncode == 0
    monkeypatch.chdir(tmp_path)
    assert main(["run", "-f", "cli.tsv", "--restart", "a.tsv", "-t", "0.04", "-q"]) == 0
    assert (tmp_path / "cli.tsv").read_bytes() == (tmp_path / "bin.tsv").read_bytes()
    np.testing.assert_allclose(sphpy.read_tsv(tmp_path / "cli.tsv").times, [0.02, 0.03, 0.04],
                               rtol=0, atol=1e-15)  # 0.02 + k 0.01: rounding of the sums
