"""The standalone binary: the report's examples, its output files, -T, and
the clear refusal of bad input (issue 2)."""

import os
import pty
import re
import select
import signal
import subprocess

import numpy as np
import pytest

import sphpy
from sphpy import exact


def test_report_examples_run(run_binary, tmp_path):
    streams = run_binary("-i", "colliding_streams", "-w", "15", "-e", "isothermal",
                         "-N", "300", "-f", "streams.tsv")
    shock = run_binary("-i", "shock_tube", "-w", "1", "-t", "0.2", "-e", "ideal",
                       "-N", "360", "-f", "shock.tsv")
    assert streams.returncode == 0, streams.stderr
    assert shock.returncode == 0, shock.stderr
    data = sphpy.read_tsv(tmp_path / "shock.tsv")
    # Frames at t = 0, 0.01, ..., 0.2, the last at 0.2 exactly.
    assert data.x.shape == (21, 360)
    np.testing.assert_allclose(data.times, np.arange(21) * 0.01, rtol=0, atol=1e-15)
    assert data.times[-1] == 0.2
    assert data.header["N"] == 360 and data.header["EOS"] == "ideal"
    # The lattice masses: 0.5 / 320 (the spacing) over the kernel sum's
    # 1.0034014831 at eta 1.3 (docs/physics.md section 18.1).
    assert data.header["mass"] == pytest.approx(0.5 / 320 / 1.0034014831, rel=1e-10)
    assert data.header["mass_rule"] == "lattice"
    ev = sphpy.io.read_energy_log(tmp_path / "shock.ev")
    assert ev["t"][-1] == 0.2 and ev["steps"][-1] > 0
    assert sphpy.read_tsv(tmp_path / "streams.tsv").times[-1] == 1.0


def test_sod_against_exact(run_binary, tmp_path):
    run_binary("-i", "shock_tube", "-t", "0.2", "-e", "ideal", "-N", "360",
               "-f", "shock.tsv", "-q")
    data = sphpy.read_tsv(tmp_path / "shock.tsv")
    x, rho = data.x[-1], data.rho[-1]
    inside = exact.window(x, -0.4, 0.4)
    error = exact.l1(rho, exact.sod(x, 0.2, gamma=5 / 3).rho, inside)
    # Issue 2 sets 1e-2; measured 5.63e-3 (N = 360, eta 1.3, rk2).
    assert error < 1e-2


def test_fixed_h_and_dt_header(run_binary, tmp_path):
    result = run_binary("-s", "0.01", "-h", "1e-3", "-t", "0.01", "-N", "90",
                        "-e", "ideal", "-m", "euler", "-f", "o.tsv")
    assert result.returncode == 0, result.stderr
    header = sphpy.read_tsv(tmp_path / "o.tsv").header
    assert header["var_smoothlength"] == 0 and header["adap_timestep"] == 0
    assert header["smoothlength"] == 0.01 and header["timestep"] == 1e-3
    assert header["method"] == "euler" and header["gamma"] == pytest.approx(5 / 3)


def _progress_lines(binary, tmp_path, args, wanted):
    """Run the binary with stderr on a terminal (a pty: progress is shown
    only there) until its progress line has been rewritten `wanted` times,
    then interrupt it; the (t, steps) of each rewrite and the exit status.
    A line counts once the next one (or the end of the line) follows it, so
    that no line is read half written."""
    master, terminal = pty.openpty()
    proc = subprocess.Popen([str(binary), *args], cwd=tmp_path, stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=terminal)
    os.close(terminal)
    seen, lines = b"", []
    try:
        while len(lines) < wanted:
            ready, _, _ = select.select([master], [], [], 60)  # hang guard
            assert ready, f"{len(lines)} progress lines after 60 s: {seen!r}"
            seen += os.read(master, 4096)
            lines = re.findall(rb"\rt = ([0-9.]+) / [0-9.]+  steps (\d+)(?=[\r\n])", seen)
        proc.send_signal(signal.SIGINT)
        proc.wait(timeout=60)  # hang guard
    finally:
        proc.kill()
        os.close(master)
    return [(float(t), int(steps)) for t, steps in lines], proc.returncode


def test_progress_between_dumps(binary, tmp_path):
    """A run with one dump, at its end (D4 of issue 26: 7.5 minutes without a
    line): the progress line is rewritten between dumps, about every second
    (csrc/sph_run.c), each time further on.  1e8 fixed steps of 50 particles
    would take minutes; the run is interrupted after the second rewrite."""
    lines, code = _progress_lines(binary, tmp_path, ["-i", "uniform", "-N", "50", "-h", "1e-5",
                                                     "-t", "1000", "-d", "1000", "-f", "o.tsv"], 2)
    assert code == 130
    (t1, steps1), (t2, steps2) = lines[:2]
    assert 0 < steps1 < steps2 and 0 < t1 < t2 < 1000
    # Two frames: t = 0 and the interrupted state, which is past the lines.
    assert sphpy.read_tsv(tmp_path / "o.tsv").x.shape == (2, 50)
    assert sphpy.io.read_energy_log(tmp_path / "o.ev")["steps"].tolist()[0] == 0
    assert sphpy.io.read_energy_log(tmp_path / "o.ev")["steps"][-1] > steps2


def test_help(run_binary):
    for flag in ("-?", "--help"):
        result = run_binary(flag)
        assert result.returncode == 0 and "usage: SPH" in result.stdout


def test_performance_mode(run_binary, tmp_path):
    result = run_binary("-T", "-q", "-f", "perf.tsv", timeout=300)
    assert result.returncode == 0, result.stderr
    timing = np.loadtxt(tmp_path / "perf_density_timing.tsv", skiprows=1)
    # The report's sizes, N = 100 ... 2000 in steps of 100.
    np.testing.assert_array_equal(timing[:, 0], np.arange(100, 2001, 100))
    assert timing.shape == (20, 3) and np.all(timing[:, 1:] > 0)
    # The whole h solve from h = eta L/N (about 7 kernel sums per particle
    # on the Sod state) costs several kernel sums: measured 8 times the
    # fixed-h sum; re-solving from the converged h costs about 2.
    assert np.median(timing[:, 2] / timing[:, 1]) > 3
    sod = sphpy.read_tsv(tmp_path / "perf_sod_t0.tsv")
    assert sod.x.shape == (1, 200) and not (tmp_path / "perf.tsv").exists()
    # Its energy log, documented beside it (docs/usage.md, -T).
    assert sphpy.io.read_energy_log(tmp_path / "perf_sod_t0.ev")["t"].tolist() == [0.0]
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "perf_density_timing.tsv", "perf_sod_t0.ev", "perf_sod_t0.tsv"]


BAD_INPUTS = [
    (["-N", "abc"], "-N"), (["-N", "0"], "-N"), (["-N", "100abc"], "-N"),
    (["-N", "1000000000000"], "-N"), (["-N", ""], "-N"), (["-t", "-1"], "-t"),
    (["-t", "nan"], "-t"), (["-d", "inf"], "-d"), (["-w", "0"], "-w"),
    (["-s", "0.9"], "smoothing length"), (["-h", "0"], "-h"),
    (["-x"], "-x"), (["--bogus"], "--bogus"), (["-i", "nope"], "-i"),
    (["-e", "nope"], "-e"), (["-m", "nope"], "-m"), (["-k", "nope"], "-k"),
    (["-N", "5", "-N", "6"], "-N"), (["--gamma", "1"], "gamma"),
    (["--cfl", "-0.1"], "cfl"), (["extra"], "extra"),
]


@pytest.mark.parametrize("args,named", BAD_INPUTS)
def test_bad_input_is_refused(run_binary, tmp_path, args, named):
    target = tmp_path / "keep.tsv"
    target.write_text("precious\n")
    result = run_binary(*args, "-f", "keep.tsv")
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and named in lines[0], result.stderr
    assert target.read_text() == "precious\n"  # never truncated


def test_missing_output_directory(run_binary, tmp_path):
    result = run_binary("-N", "90", "-f", "missing/out.tsv")
    assert result.returncode == 2 and "missing/out.tsv" in result.stderr
    assert not (tmp_path / "missing").exists()


def test_blow_up_keeps_last_good_state(run_binary, tmp_path):
    # A fixed step of 0.01 is ~30 times the stable one at N = 90: u < 0 soon.
    result = run_binary("-N", "90", "-e", "ideal", "-h", "0.01", "-t", "0.2",
                        "-f", "b.tsv")
    assert result.returncode == 3
    assert "particle" in result.stderr and "t = " in result.stderr
    data = sphpy.read_tsv(tmp_path / "b.tsv")
    assert data.x.shape[0] >= 2 and np.all(np.isfinite(data.rho))
    assert np.all(data.u[-1] >= 0)
