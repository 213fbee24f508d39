"""`sphpy run` against the binary it stands in for: -T, -t 0, warnings and
-q, and options the binary accepts (the CLI issue).  The refusal of bad
options, by both front ends, is in tests/test_robustness.py."""

import subprocess
import sys

import numpy as np
import pytest

import sphpy

SPHPY = [sys.executable, "-m", "sphpy", "run"]

# The t = 0 state of the twin and of the C engine agree to 1e-12 of each
# field's scale (tests/test_cross_validation.py ONE_STEP, measured at most
# 3e-14); the C engine through Simulation is the binary's own code: 0.
T0_TOLERANCE = {"c": 0.0, "python": 1e-12}


def _run(command, cwd, *args, timeout=120):
    return subprocess.run([*command, *map(str, args)], cwd=cwd, capture_output=True,
                          text=True, timeout=timeout)


def _files(root):
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file())


@pytest.mark.parametrize("engine", ["c", "python"])
def test_performance_mode_writes_the_binarys_files(binary, tmp_path, engine):
    """`sphpy run -T` writes the files of `SPH -T` (the same names from the
    same stem, the same shapes and sizes, the same t = 0 shock tube) and no
    file named FILE.  FILE is out.d/perf: its stem is the whole path (the
    dot is in a directory's name), the rule of csrc/sph_output.c."""
    ours, theirs = tmp_path / "sphpy", tmp_path / "binary"
    for root in (ours, theirs):
        (root / "out.d").mkdir(parents=True)
    result = _run([str(binary)], theirs, "-T", "-q", "-f", "out.d/perf", timeout=300)
    assert result.returncode == 0, result.stderr
    result = _run(SPHPY, ours, "-T", "-q", "--engine", engine, "-f", "out.d/perf", timeout=300)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""  # -q: no progress and no warnings (N = 200 is no multiple of 9)
    assert _files(ours) == _files(theirs) == [
        "out.d/perf_density_timing.tsv", "out.d/perf_sod_t0.ev", "out.d/perf_sod_t0.tsv"]
    timing = {}
    for name, root in (("sphpy", ours), ("binary", theirs)):
        path = root / "out.d" / "perf_density_timing.tsv"
        assert path.read_text().splitlines()[0] == "N\tfixed_h_seconds\tvariable_h_seconds"
        timing[name] = np.loadtxt(path, skiprows=1)
    # The report's 20 sizes, 100 ... 2000 (csrc/main.c perf_tests); N, fixed h, variable h.
    assert timing["sphpy"].shape == timing["binary"].shape == (20, 3)
    np.testing.assert_array_equal(timing["sphpy"][:, 0], timing["binary"][:, 0])
    assert np.all(timing["sphpy"][:, 1:] > 0)
    sod = {name: sphpy.read_tsv(root / "out.d" / "perf_sod_t0.tsv")
           for name, root in (("sphpy", ours), ("binary", theirs))}
    assert sod["sphpy"].header == sod["binary"].header
    assert sod["sphpy"].x.shape == sod["binary"].x.shape == (1, 200)  # one frame, default -N
    for field in ("x", "rho", "v", "u", "h", "P"):
        want = getattr(sod["binary"], field)
        np.testing.assert_allclose(getattr(sod["sphpy"], field), want, rtol=0,
                                   atol=T0_TOLERANCE[engine] * np.max(np.abs(want)))


def test_performance_mode_reports_progress(tmp_path):
    """Without -q, one line per size and the files written, as the binary."""
    result = _run(SPHPY, tmp_path, "-T", "-f", "perf.tsv", timeout=300)
    assert result.returncode == 0, result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 21 and lines[0].startswith("N = 100: fixed h ")  # 20 sizes, "wrote"
    assert lines[-1] == "wrote perf_density_timing.tsv, perf_sod_t0.tsv and perf_sod_t0.ev"
    assert not (tmp_path / "perf.tsv").exists()


def test_performance_mode_unwritable(tmp_path):
    result = _run(SPHPY, tmp_path, "-T", "-q", "-f", "missing/perf.tsv")
    assert result.returncode == 2
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and "missing/perf_density_timing.tsv" in lines[0]


@pytest.mark.parametrize("engine", ["c", "python"])
def test_zero_duration_writes_the_first_frame(binary, tmp_path, engine):
    """-t 0 (the original accepted it): the t = 0 frame only, as `SPH -t 0`."""
    args = ["-t", "0", "-N", "90", "-e", "ideal", "-q"]  # N = 90: a multiple of 9, no warning
    theirs = _run([str(binary)], tmp_path, *args, "-f", "b.tsv")
    ours = _run(SPHPY, tmp_path, *args, "--engine", engine, "-f", "s.tsv")
    assert theirs.returncode == 0 and ours.returncode == 0, ours.stderr
    s, b = sphpy.read_tsv(tmp_path / "s.tsv"), sphpy.read_tsv(tmp_path / "b.tsv")
    assert s.x.shape == b.x.shape == (1, 90) and s.times[0] == 0
    assert s.header == b.header and s.header["duration"] == 0
    np.testing.assert_allclose(s.rho, b.rho, rtol=0,
                               atol=T0_TOLERANCE[engine] * np.max(b.rho))
    assert len(sphpy.io.read_energy_log(tmp_path / "s.ev")["t"]) == 1


def test_gamma_with_isothermal_is_accepted(binary, tmp_path):
    """--gamma is unused by an isothermal run, and accepted, as by the binary."""
    # 1.4: any valid gamma other than the default; N = 90, t = 0.01: a quick run.
    args = ["--gamma", "1.4", "-e", "isothermal", "-N", "90", "-t", "0.01", "-q"]
    theirs = _run([str(binary)], tmp_path, *args, "-f", "b.tsv")
    ours = _run(SPHPY, tmp_path, *args, "-f", "s.tsv")
    assert theirs.returncode == 0, theirs.stderr
    assert ours.returncode == 0 and ours.stderr == "", ours.stderr
    assert sphpy.read_tsv(tmp_path / "s.tsv").header == sphpy.read_tsv(tmp_path / "b.tsv").header


@pytest.mark.parametrize("engine", ["c", "python"])
def test_warnings_are_one_line_each_and_quiet_hides_them(tmp_path, engine):
    """N = 100 is not a multiple of 9 (the shock tube's density ratio) and
    euler with timestep factor 0.9 is above its stable one: two warnings."""
    # The stable factor of euler is 0.05 (its warning); t = 0.001: a few steps.
    args = ["-N", "100", "-m", "euler", "--cfl", "0.9", "-t", "0.001", "--engine", engine]
    loud = _run(SPHPY, tmp_path, *args, "-f", "o.tsv")
    assert loud.returncode == 0, loud.stderr
    lines = loud.stderr.splitlines()
    assert len(lines) == 2 and all(line.startswith("sphpy: warning: ") for line in lines), lines
    assert "multiple of 9" in lines[0] and "euler with timestep factor 0.9" in lines[1]
    quiet = _run(SPHPY, tmp_path, *args, "-q", "-f", "o.tsv")
    assert quiet.returncode == 0 and quiet.stderr == ""


@pytest.mark.parametrize("states", [["--left", "1,0,3"], ["--right", "0.125,0,0.2"],
                                    ["--left", "1,0,3", "--right", "0.125,0,0.2"]])
def test_both_say_in_one_line_that_the_isothermal_gas_ignores_p(binary, tmp_path, states):
    """Under -e isothermal the P of --left/--right sets only u: the binary and
    `sphpy run` say so, in the same words, and -q silences it.  N = 90 with
    rho_L / rho_R = 8: no other warning (the lattices have their densities)."""
    base = ["-i", "riemann", "-N", "90", "-t", "0.001", *states]
    said = {}
    for name, command in (("SPH", [str(binary)]), ("sphpy", SPHPY)):
        loud = _run(command, tmp_path, *base, "-e", "isothermal", "-f", "o.tsv")
        assert loud.returncode == 0, loud.stderr
        lines = loud.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"{name}: warning: isothermal gas: "), lines
        said[name] = lines[0].removeprefix(f"{name}: warning: ")
        for quiet in (["-e", "isothermal", "-q"], ["-e", "ideal"]):   # silenced; the ideal gas uses P
            other = _run(command, tmp_path, *base, *quiet, "-f", "o.tsv")
            assert other.returncode == 0 and other.stderr == "", (quiet, other.stderr)
    assert said["SPH"] == said["sphpy"]
    assert "--left and --right" in said["SPH"] and "not used" in said["SPH"]


def test_main_leaves_the_warning_machinery_alone(tmp_path, capsys):
    """cli.main in a process (not a subprocess) restores warnings' state."""
    import warnings

    from sphpy import cli

    before = (warnings.showwarning, warnings.formatwarning, list(warnings.filters))
    assert cli.main(["run", "-N", "100", "-t", "0", "-f", str(tmp_path / "o.tsv")]) == 0
    assert cli.main(["run", "-N", "100", "-t", "0", "-q", "-f", str(tmp_path / "o.tsv")]) == 0
    assert (warnings.showwarning, warnings.formatwarning, list(warnings.filters)) == before
    # N = 100 (no multiple of 9) warns once, in the run without -q.
    assert capsys.readouterr().err.count("sphpy: warning: ") == 1


def _refusal(call):
    with pytest.raises(sphpy.InvalidParameterError) as info:
        call()
    return str(info.value)


TRANSLATED = [  # options; what Simulation is given for them; the options named
    (["-t", "1e300", "-d", "1e-10"],
     lambda: sphpy.Simulation(n=9).run(1e300, dump_interval=1e-10),  # 1e310 dumps > 1e8
     ("-t 1e300", "-d 1e-10")),
    # eta 0.5 < sigma w(0) = 2/3: refused by the engines, not by Simulation's checks.
    (["--eta", "0.5"], lambda: sphpy.Simulation(eta=0.5), ("'0.5' for --eta",)),
    (["--eta", "0.5", "--engine", "python"],
     lambda: sphpy.Simulation(n=9, eta=0.5, engine="python"), ("'0.5' for --eta",)),
    (["-N", "1000000000000"], lambda: sphpy.Simulation(n=10**12),  # above SPH_N_MAX
     ("'1000000000000' for -N",)),
    (["--smoothing-length", "0.9"], lambda: sphpy.Simulation(smoothing_length=0.9),  # > L/2
     ("'0.9' for --smoothing-length",)),
    (["-w", "2", "--alpha-u", "-1"], lambda: sphpy.Simulation(width=2, alpha_u=-1.0),
     ("'-1' for --alpha-u",)),
]


@pytest.mark.parametrize("options,call,named",
                         [pytest.param(*case, id=" ".join(case[0])) for case in TRANSLATED])
def test_simulations_refusals_name_the_options(options, call, named):
    """Simulation's own messages (`invalid NAME=VALUE: ...`, the C engine's
    `invalid NAME = VALUE: ...`, until with dump_interval) as `sphpy run`
    shows them: the option and the value as typed, the rule kept."""
    from sphpy import cli

    args = cli._parser().parse_args(["run", "-f", "o.tsv", *options])
    message = _refusal(call)
    shown = cli._name_options(args, message)
    assert all(name in shown for name in named), (message, shown)
    assert shown.split(": ", 1)[1] == message.split(": ", 1)[1]  # the rule, unchanged


def test_sound_wave_options_as_the_binary(run_binary, tmp_path):
    """-i sound_wave and --amplitude: `sphpy run` writes the binary's bytes;
    --amplitude is refused with --restart (the state comes from the file)."""
    args = ["-i", "sound_wave", "-N", "64", "-e", "ideal", "-m", "leapfrog", "-t", "0.05",
            "--amplitude", "1e-3", "-q"]
    assert run_binary(*args, "-f", "bin.tsv").returncode == 0
    result = subprocess.run([sys.executable, "-m", "sphpy", "run", *args, "-f", "py.tsv"],
                            cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "py.tsv").read_bytes() == (tmp_path / "bin.tsv").read_bytes()
    refused = subprocess.run([sys.executable, "-m", "sphpy", "run", "--restart", "py.tsv",
                              "--amplitude", "1e-3", "-f", "again.tsv"],
                             cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert refused.returncode == 2 and "--amplitude" in refused.stderr


def test_too_many_particles_exit_as_the_binary(binary, tmp_path):
    """N = 9e9 needs about 1.3 TB (144 bytes each): refused before anything is
    allocated, exit 1 from both, one line, no file."""
    args = ["-N", "9000000000", "-q"]
    theirs = _run([str(binary)], tmp_path, *args, "-f", "b.tsv")
    ours = _run(SPHPY, tmp_path, *args, "-f", "s.tsv")
    assert theirs.returncode == ours.returncode == 1, ours.stderr
    assert "physical memory" in ours.stderr and len(ours.stderr.splitlines()) == 1
    assert _files(tmp_path) == []
