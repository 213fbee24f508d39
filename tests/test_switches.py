"""The viscosity switches `fixed`, `mm97` and `cd10` (docs/physics.md 7.2-7.4,
11.4, 15.2, 16.1) on the C engine, the binary and the Python API: options and
their errors, `fixed` unchanged, the alpha line of the TSV files, restarts,
the rollback, and what the switches do at shocks.  (The twin's switches and
their cross-validation are tested with the twin.)
"""

import math
import warnings

import numpy as np
import pytest

import sphpy
from sphpy import exact
from sphpy.errors import InvalidParameterError, NumericalError
from sphpy.io import TsvWriter
from sphpy.engine.simulation import VISCOSITIES
from test_robustness import assert_same_bits_on_1_and_2_threads

SWITCHES = ("mm97", "cd10")
SOD = dict(eos="ideal", gamma=1.4, eta=1.2)
SOD_SHOCK_SPEED = exact.sod(np.zeros(1), 0.2, 1.4).right_head_speed


def sod(viscosity, n=450, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # N not a multiple of 9
        return sphpy.Simulation("shock_tube", n=n, viscosity=viscosity, **dict(SOD, **kw))


# --- options -----------------------------------------------------------------

def test_the_names_come_from_the_registry():
    assert VISCOSITIES == ("fixed", "mm97", "cd10")


@pytest.mark.parametrize("kw, named", [
    (dict(viscosity="nope"), "viscosity"),
    (dict(viscosity=3), "viscosity"),
    (dict(alpha_min=-0.1), "alpha_min"),
    (dict(alpha_min=math.nan), "alpha_min"),
    (dict(alpha_min=math.inf, viscosity="mm97"), "alpha_min"),
    (dict(alpha_min=1.5, viscosity="mm97"), "alpha_min"),       # above alpha = 1
    (dict(alpha=0.05, viscosity="cd10"), "alpha_min"),          # the default 0.1 > alpha
])
def test_bad_switch_parameters(kw, named):
    with pytest.raises(InvalidParameterError, match=f"invalid {named}="):
        sphpy.Simulation("uniform", n=20, **kw)


def test_fixed_ignores_alpha_min():
    # Under fixed, alpha_min is not used: alpha = 0 (a dissipation-free run) is fine.
    sim = sphpy.Simulation("uniform", n=20, alpha=0.0)
    np.testing.assert_array_equal(sim.alpha, 0.0)


@pytest.mark.parametrize("args, named", [
    (["--viscosity", "nope"], "--viscosity"),
    (["--alpha-min", "-1"], "alpha_min"),
    (["--alpha-min", "nan"], "--alpha-min"),
    (["--viscosity", "mm97", "--alpha-min", "2"], "alpha_min"),
])
def test_binary_bad_switch_options(run_binary, args, named):
    result = run_binary("-f", "o.tsv", "-N", "20", *args)
    assert result.returncode == 2 and named in result.stderr
    assert result.stderr.count("\n") == 1


def test_usage_names_the_options(run_binary):
    usage = run_binary("-?").stdout
    assert "--viscosity V" in usage and "fixed | mm97 | cd10" in usage and "--alpha-min A" in usage


# --- fields ------------------------------------------------------------------

def test_fixed_fields_are_the_parameter():
    sim = sphpy.Simulation("shock_tube", n=90, alpha=0.7)
    np.testing.assert_array_equal(sim.alpha, 0.7)
    np.testing.assert_array_equal(sim.dalphadt, 0.0)
    for field in (sim.alpha, sim.dalphadt):
        assert not field.flags.writeable and field.shape == (90,)


@pytest.mark.parametrize("viscosity", SWITCHES)
def test_switch_fields_are_live_views(viscosity):
    sim = sod(viscosity, n=90)
    alpha = sim.alpha
    np.testing.assert_array_equal(alpha, 1.0)          # a switch starts at alpha_max
    assert not alpha.flags.writeable
    sim.run(0.02)
    assert alpha.min() < 1.0 and np.all(alpha >= 0.1)  # the view shows the live state
    assert np.all(np.isfinite(sim.dalphadt))


def test_switch_memory():
    """`fixed` stores nothing per particle for alpha: the library's 144 bytes
    per particle (issue 14 allows 150); a switch adds its six arrays (48 B)."""
    import sphpy.engine.c_engine as engine
    lib, ffi = engine.lib, engine.ffi
    per = {}
    for viscosity in VISCOSITIES:
        par = ffi.new("sph_params *")
        lib.sph_params_init(par)
        par.n, par.viscosity = 10**6, viscosity.encode()
        per[viscosity] = lib.sph_sim_memory(par) / 10**6
    # 18 arrays of 8 bytes, each padded by under 4 kB + 3 cache lines: < 0.1 B each at 1e6;
    # and the forces' image depths, 2 doubles per SPH_IMAGE_BLOCK = 64 particles: 0.25 B.
    assert 144.25 <= per["fixed"] < 144.35
    assert 192.25 <= per["mm97"] == per["cd10"] < 192.35


# --- fixed is unchanged --------------------------------------------------------

@pytest.mark.parametrize("integrator", ["euler", "rk2", "leapfrog"])
def test_fixed_is_the_default(integrator):
    """Passing viscosity="fixed" is the default run, bit for bit."""
    a = sod("fixed", n=90, integrator=integrator)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        b = sphpy.Simulation("shock_tube", n=90, integrator=integrator, **SOD)
    a.run(0.05)
    b.run(0.05)
    for f in ("x", "v", "u", "rho", "h"):
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f))


def test_fixed_file_has_six_lines_per_dump(run_binary, tmp_path):
    assert run_binary("-f", "a.tsv", "-N", "30", "-t", "0.02", "-d", "0.01", "-q").returncode == 0
    lines = (tmp_path / "a.tsv").read_text().splitlines()
    assert len(lines) == 1 + 6 * 3
    header = lines[0].split("\t")
    assert "viscosity=fixed" in header and "alpha_min=0.10000000000000001" in header
    assert not any(k.startswith("alphas=") for k in header)
    data = sphpy.read_tsv(tmp_path / "a.tsv")
    assert data.alpha is None and "alpha" not in data.frame(-1)


# --- the alpha line ----------------------------------------------------------

@pytest.mark.parametrize("viscosity", SWITCHES)
def test_alpha_line(run_binary, tmp_path, viscosity):
    args = ("-N", "45", "-e", "ideal", "-t", "0.02", "-d", "0.01", "-q", "--viscosity", viscosity,
            "--alpha-min", "0.2")
    assert run_binary("-f", "a.tsv", *args).returncode == 0
    lines = (tmp_path / "a.tsv").read_text().splitlines()
    assert len(lines) == 1 + 7 * 3                        # equal masses: six lines and alpha
    assert lines[0].endswith(f"viscosity={viscosity}\talpha_min=0.20000000000000001\t"
                             "alphas=per_dump")
    data = sphpy.read_tsv(tmp_path / "a.tsv")
    assert data.header["alphas"] == "per_dump" and data.alpha.shape == (3, 45)
    # The same run in Python: the C writer from Simulation.run, and the file's alpha.
    sim = sphpy.Simulation("shock_tube", n=45, eos="ideal", viscosity=viscosity, alpha_min=0.2)
    sim.run(0.02, dump_interval=0.01, output=tmp_path / "b.tsv")
    assert (tmp_path / "b.tsv").read_bytes() == (tmp_path / "a.tsv").read_bytes()
    np.testing.assert_array_equal(data.alpha[-1], sim.alpha)
    np.testing.assert_array_equal(data.frame(-1)["alpha"], sim.alpha)


def test_sphpy_run_takes_the_switch_options(run_binary, tmp_path):
    """`sphpy run --viscosity --alpha-min` writes the binary's bytes (restart too)."""
    from sphpy import cli
    args = ["-N", "45", "-e", "ideal", "-t", "0.02", "-q", "--viscosity", "cd10",
            "--alpha-min", "0.25"]
    assert run_binary("-f", "a.tsv", *args).returncode == 0
    assert cli.main(["run", "-f", str(tmp_path / "b.tsv"), *args]) == 0
    assert (tmp_path / "b.tsv").read_bytes() == (tmp_path / "a.tsv").read_bytes()
    more = ["-t", "0.03", "-q", "--viscosity", "mm97"]
    assert run_binary("-f", "c.tsv", "--restart", "a.tsv", *more).returncode == 0
    assert cli.main(["run", "-f", str(tmp_path / "d.tsv"), "--restart", str(tmp_path / "a.tsv"),
                     *more]) == 0
    assert (tmp_path / "d.tsv").read_bytes() == (tmp_path / "c.tsv").read_bytes()


@pytest.mark.parametrize("masses", [False, True])
def test_python_writer_writes_the_c_writer_s_bytes(tmp_path, masses):
    """sphpy.io.TsvWriter (the twin's writer) against csrc/sph_output.c for the
    same state and header: the alpha line after the masses line."""
    if masses:
        x = np.linspace(-0.4, 0.4, 20)
        sim = sphpy.Simulation.from_arrays(x, np.zeros(20), np.ones(20), 0.04 + 0.001 * np.arange(20),
                                           1.0, eos="ideal", viscosity="cd10")
    else:
        sim = sod("mm97", n=45)
    sim.run(0.0, output=tmp_path / "c.tsv")
    with TsvWriter(tmp_path / "p.tsv", sim.header(0.0, 0.01)) as w:
        w.write_frame(sim.x, sim.rho, sim.v, sim.u, sim.h, sim.P, sim.m, sim.alpha)
    assert (tmp_path / "p.tsv").read_bytes() == (tmp_path / "c.tsv").read_bytes()
    first = (tmp_path / "c.tsv").read_text().splitlines()[0]
    assert first.endswith(("\tmasses=per_dump\talphas=per_dump" if masses else
                           "\talpha_min=0.10000000000000001\talphas=per_dump"))


def test_writer_needs_alpha(tmp_path):
    sim = sod("mm97", n=45)
    with TsvWriter(tmp_path / "p.tsv", sim.header(0.0, 0.01)) as w:
        with pytest.raises(InvalidParameterError, match="alphas=per_dump: alpha is required"):
            w.write_frame(sim.x, sim.rho, sim.v, sim.u, sim.h, sim.P, sim.m)


# --- restarts ----------------------------------------------------------------

D = 0.015625  # 1/64: the dump times t0 + k D of both runs are the same doubles
T1, T2 = 0.125, 0.25
FIELDS = ("x", "v", "u", "rho", "h", "P", "alpha")


@pytest.mark.parametrize("viscosity", SWITCHES)
@pytest.mark.parametrize("integrator", ["rk2", "euler"])
def test_binary_restart_with_a_switch_equals_the_whole_run(run_binary, tmp_path, viscosity,
                                                           integrator):
    """Fixed h (0.03: R h spans 2.6 spacings of the right state; with test_restart.py's 0.01
    its particles see no neighbour, and with little viscosity the shock pushes one through
    the wall): bit for bit, alpha included (it is read back exactly, %.17g)."""
    common = ("-N", "200", "-e", "ideal", "-d", D, "-q", "-s", "0.03", "-m", integrator,
              "--viscosity", viscosity)
    assert run_binary("-f", "whole.tsv", "-t", T2, *common).returncode == 0
    assert run_binary("-f", "first.tsv", "-t", T1, *common).returncode == 0
    result = run_binary("-f", "second.tsv", "--restart", "first.tsv", "-t", T2, "-q")
    assert result.returncode == 0, result.stderr
    whole, second = sphpy.read_tsv(tmp_path / "whole.tsv"), sphpy.read_tsv(tmp_path / "second.tsv")
    assert second.header["viscosity"] == viscosity and second.times[-1] == T2
    for f in FIELDS:
        np.testing.assert_array_equal(getattr(whole, f)[-1], getattr(second, f)[-1], err_msg=f)


@pytest.mark.parametrize("viscosity", SWITCHES)
def test_c_engine_restart_with_a_switch_equals_the_whole_run(tmp_path, viscosity):
    kw = dict(n=200, eos="ideal", smoothing_length=0.03, viscosity=viscosity)
    whole = sphpy.Simulation("shock_tube", **kw)
    whole.run(T2, dump_interval=D)
    first = sphpy.Simulation("shock_tube", **kw)
    first.run(T1, dump_interval=D, output=tmp_path / "first.tsv")
    second = sphpy.Simulation.from_tsv(tmp_path / "first.tsv")
    np.testing.assert_array_equal(second.alpha, first.alpha)
    second.run(T2, dump_interval=D)
    for f in FIELDS + ("dalphadt",):
        np.testing.assert_array_equal(getattr(whole, f), getattr(second, f), err_msg=f)


def test_restart_options_override_the_switch(run_binary, tmp_path):
    assert run_binary("-f", "a.tsv", "-N", "45", "-e", "ideal", "-t", "0.02", "-q",
                      "--viscosity", "mm97").returncode == 0
    result = run_binary("-f", "b.tsv", "--restart", "a.tsv", "-t", "0.03", "-q",
                        "--viscosity", "cd10", "--alpha-min", "0.3")
    assert result.returncode == 0, result.stderr
    b, a = sphpy.read_tsv(tmp_path / "b.tsv"), sphpy.read_tsv(tmp_path / "a.tsv")
    assert b.header["viscosity"] == "cd10" and b.header["alpha_min"] == 0.3
    # The file's alpha, clamped into the new [alpha_min, alpha].
    np.testing.assert_array_equal(b.alpha[0], np.maximum(a.alpha[-1], 0.3))
    # A switched file continued with fixed alpha: no alpha line.
    assert run_binary("-f", "c.tsv", "--restart", "a.tsv", "-t", "0.03", "-q",
                      "--viscosity", "fixed").returncode == 0
    assert sphpy.read_tsv(tmp_path / "c.tsv").alpha is None
    sim = sphpy.Simulation.from_tsv(tmp_path / "a.tsv", viscosity="cd10", alpha_min=0.3)
    np.testing.assert_array_equal(sim.alpha, b.alpha[0])


def test_restart_refuses_a_switched_file_without_alpha(run_binary, tmp_path):
    assert run_binary("-f", "a.tsv", "-N", "45", "-t", "0.02", "-q").returncode == 0
    path = tmp_path / "a.tsv"
    text = path.read_text().replace("viscosity=fixed", "viscosity=mm97", 1)
    path.write_text(text)
    result = run_binary("-f", "b.tsv", "--restart", "a.tsv", "-q")
    assert result.returncode == 2 and "a.tsv line 1" in result.stderr
    assert "alphas=per_dump" in result.stderr and result.stderr.count("\n") == 1
    with pytest.raises(InvalidParameterError, match="without alphas=per_dump"):
        sphpy.Simulation.from_tsv(path)


# --- rollback ----------------------------------------------------------------

@pytest.mark.parametrize("viscosity", SWITCHES)
@pytest.mark.parametrize("integrator", ["euler", "rk2", "leapfrog"])
def test_rollback_restores_alpha(viscosity, integrator):
    """A step that fails (a forced dt = 1 throws particles out of the box)
    leaves the state as before it, alpha included (fixed h: the rollback's
    evaluation repeats the last one exactly)."""
    sim = sod(viscosity, n=90, integrator=integrator, cfl=0.05, smoothing_length=0.03)
    sim.run(0.05)
    state = {f: getattr(sim, f).copy() for f in ("x", "v", "u", "alpha", "dalphadt")}
    assert np.ptp(state["alpha"]) > 0.02  # alpha varies (measured 0.04): the test can tell
    with pytest.raises(NumericalError):
        sim.step(dt=1.0)
    assert sim.t == 0.05
    for f in ("x", "v", "u", "alpha"):
        np.testing.assert_array_equal(getattr(sim, f), state[f], err_msg=f)
    # d alpha/dt is that of the restored state; before the step it was that of the last
    # evaluation, the same for mm97 under euler and rk2, but of the predicted state for
    # leapfrog (11.3), and of alpha before the raise for cd10 (7.4).
    if viscosity == "mm97" and integrator != "leapfrog":
        np.testing.assert_array_equal(sim.dalphadt, state["dalphadt"])


# --- what the switches do ----------------------------------------------------

def _sod_regions(sim):
    s = exact.sod(sim.x, sim.t, 1.4)
    x, shock, contact = sim.x, s.right_head_speed * sim.t, s.contact_speed * sim.t
    fan = (x > s.left_head_speed * sim.t + 0.02) & (x < s.left_tail_speed * sim.t - 0.02)
    return dict(shock=np.abs(x - shock) < 0.02, fan=fan,
                behind=(x > contact + 0.03) & (x < shock - 0.05))


@pytest.mark.parametrize("viscosity", SWITCHES)
def test_alpha_decays_away_from_the_sod_shock(viscosity):
    """From alpha_max at t = 0: at t = 0.2 alpha is highest at the shock and has
    decayed toward alpha_min behind it and in the rarefaction."""
    sim = sod(viscosity)
    sim.run(0.2)
    r = _sod_regions(sim)
    a = sim.alpha
    peak = a[r["shock"]].max()
    # Measured (N = 450, eta 1.2): the rarefaction 0.1000 ... 0.1045 (mm97), ... 0.1034 (cd10):
    # within 10% of alpha_min; alpha starts at 1 there, so decay is what brings it down.
    assert a[r["fan"]].max() < 1.1 * 0.1
    # Behind the shock (contact + 0.03 ... shock - 0.05): mm97 0.127 ... 0.263, cd10 0.214 ...
    # 0.318, against the shock's 0.544 and 0.476: below the peak, decaying away from it.
    assert a[r["behind"]].max() < 0.7 * peak
    assert peak > 0.4


def _decayed_restart(tmp_path, viscosity, n=450, t=0.1):
    """Sod at t with every alpha set to alpha_min (a restart file rewritten), so
    that any rise at the shock is the switch's own."""
    sim = sod(viscosity, n=n)
    sim.run(t, dump_interval=t, output=tmp_path / "a.tsv")
    data = sphpy.read_tsv(tmp_path / "a.tsv")
    (tmp_path / "a.ev").unlink()  # the time from the header: t = 1 dump interval
    with TsvWriter(tmp_path / "b.tsv", data.header) as w:
        f = data.frame(-1)
        for _ in range(2):
            w.write_frame(f["x"], f["rho"], f["v"], f["u"], f["h"], f["P"], None,
                          np.full(n, 0.1))
    return sphpy.Simulation.from_tsv(tmp_path / "b.tsv")


@pytest.mark.parametrize("viscosity, rise", [("mm97", 0.3), ("cd10", 0.3)])
def test_alpha_rises_at_the_sod_shock(tmp_path, viscosity, rise):
    """From alpha_min everywhere at t = 0.1, 40 steps later (about 0.015 in t,
    1.3 shock widths) the shock has raised alpha: measured 0.414 (mm97) and
    0.349 (cd10) at most within 0.03 of the exact shock, 0.111 ... 0.101 elsewhere
    in front of it; 0.3 is three times alpha_min."""
    sim = _decayed_restart(tmp_path, viscosity)
    for _ in range(40):
        sim.step()
    near = np.abs(sim.x - SOD_SHOCK_SPEED * sim.t) < 0.03
    assert sim.alpha[near].max() > rise
    ahead = sim.x > SOD_SHOCK_SPEED * sim.t + 0.05
    assert sim.alpha[ahead].max() < 0.11  # only the shock raises it


@pytest.mark.xfail(strict=True, reason=(
    "issue 13 asks alpha >= 0.9 alpha_max at the Sod shock; the switches of docs/physics.md "
    "7.3-7.4 cannot: mm97's source integrates to ln(rho2/rho1) = 0.75 across Sod's shock, so "
    "from alpha_min alpha reaches at most 1 - 0.9 rho1/rho2 = 0.58; cd10's alpha_loc = "
    "alpha_max H^2 A / (vsig^2 + H^2 A) is 0.32-0.35 there (measured)"))
@pytest.mark.parametrize("viscosity", SWITCHES)
def test_alpha_reaches_nine_tenths_of_alpha_max_at_the_sod_shock(tmp_path, viscosity):
    sim = _decayed_restart(tmp_path, viscosity)
    peak = 0.0
    for _ in range(200):
        sim.step()
        near = np.abs(sim.x - SOD_SHOCK_SPEED * sim.t) < 0.03
        peak = max(peak, sim.alpha[near].max())
    assert peak >= 0.9


@pytest.mark.parametrize("viscosity", SWITCHES)
def test_colliding_streams_plateau_with_a_switch(viscosity):
    """The plateau between the two shocks (ideal gas, N = 300, L = 15, t = 1):
    its mean density within 1% of the jump conditions' 2.151.  Measured: mm97
    -0.71%, cd10 -0.78% (fixed alpha -1.09%; the central wall-heating dip,
    -6% deep, pulls the mean down, less so with less viscosity)."""
    sim = sphpy.Simulation("colliding_streams", n=300, width=15, eos="ideal",
                           viscosity=viscosity)
    sim.run(1.0)
    s = exact.colliding_streams(sim.x, 1.0, 1.0, np.sqrt(5 / 3), 1.0, gamma=5 / 3)
    plateau = np.abs(sim.x) < 0.5 * s.shock_position
    assert sim.rho[plateau].mean() == pytest.approx(s.rho_plateau, rel=0.01)
    # Momentum: zero by symmetry, each pair's terms exact negatives with alpha_ab (issue 2's
    # 1e-12 of N m v0, as for fixed alpha).
    assert abs(sim.momentum()) < 1e-12 * sim.n * sim.m[0] * np.sqrt(5 / 3)


THREADS_SCRIPT = """
import sys, numpy as np, sphpy
sim = sphpy.Simulation("shock_tube", n=19998, eos="ideal", viscosity="cd10")
threads = []
for _ in range(50):
    sim.step()
    threads.append(sim.threads)
np.save(sys.argv[1], np.concatenate([sim.x, sim.v, sim.u, sim.alpha, sim.dalphadt]))
print(min(threads), max(threads))
"""


def test_threads_give_bit_identical_results_with_cd10(tmp_path):
    """Both pair passes of cd10 on 2 threads against 1 (N = 19998: the parallel
    loops start at 4096): the same bits."""
    assert_same_bits_on_1_and_2_threads(tmp_path, THREADS_SCRIPT)


@pytest.mark.parametrize("integrator", ["rk2", "leapfrog"])
def test_a_switch_damps_the_sound_wave_less(integrator):
    """Issue 13: N = 128, A = 1e-4, beta 2, alpha_max 1, ideal gas; the v
    amplitude lost per period (periods 3 to 8, sphpy.studies.switches.sound_wave_damping)
    is at least 5 times smaller with a switch than with fixed alpha.  Measured:
    rk2 4.06e-2 (fixed), 4.26e-3 (mm97), 4.38e-3 (cd10): 9.5 and 9.3 times;
    leapfrog 4.09e-2, 4.86e-3, 4.85e-3: 8.4 times; alpha has decayed to
    alpha_min (mean 0.1000) by period 3."""
    from sphpy.studies.switches import sound_wave_damping
    fixed = sound_wave_damping("fixed", integrator)["loss_per_period"]
    assert 0.03 < fixed < 0.05  # measured 4.06e-2 (rk2), 4.09e-2 (leapfrog): the test sees damping
    for viscosity in SWITCHES:
        r = sound_wave_damping(viscosity, integrator)
        assert 5 * r["loss_per_period"] <= fixed, (viscosity, r)
        assert r["mean_alpha"][0] < 0.101
