"""The C engine against its numpy twin (sphpy.engine.twin), which was written
independently from docs/physics.md: after one step, after whole runs, and
through the files that the binary and Simulation write (issue 3).

Every field is compared against its own scale (`field_errors`), including
Omega, dv/dt and du/dt.  Beside the scenes (equal masses on a lattice), the
states built with `from_arrays` have unequal masses (a factor of 2.4 to 3.7
between neighbours), random velocities and perturbed positions, one with
particles crowded at the walls, so that a term with the wrong mass, sign or
Omega no longer cancels out.  scripts/mutation_test.py checks that these
tests catch such mutations of the engine.
"""

import itertools
import warnings

import numpy as np
import pytest

import sphpy
import sphpy.engine.simulation

FIELDS = ("x", "v", "u", "m", "rho", "h", "P", "omega", "dvdt", "dudt")
EOS_X_INTEGRATOR_X_H = list(itertools.product(("isothermal", "ideal"), ("euler", "rk2"),
                                              ("variable", "fixed")))
CASES = list(itertools.product(("uniform", "colliding_streams", "shock_tube"),
                               ("isothermal", "ideal"), ("euler", "rk2"),
                               ("variable", "fixed")))


def scales(ref):
    """The scale of each field of the reference state `ref`: max |field|,
    with a floor for the fields that can be round-off noise or zero.  With
    c the largest sound speed (c^2 = max P/rho, times gamma for the ideal
    gas) and h the largest smoothing length, the floors are the natural
    units of the state: c for v (a lattice at rest has v ~ 1e-17, noise),
    c^2 for u, c^2/h for dv/dt and c^3/h for du/dt (a lattice at rest has
    both at round-off of pair terms of that size).  x, m, rho, h, P and
    Omega are positive or span the box, so max |field| is their scale; h in
    particular is measured against h (~0.01), not against 1."""
    c2 = float(np.max(ref.P / ref.rho))
    if ref.params["eos"] == "ideal":
        c2 *= ref.params["gamma"]
    c, h = np.sqrt(c2), float(np.max(ref.h))
    floor = dict(v=c, u=c2, dvdt=c2 / h, dudt=c * c2 / h)
    return {f: max(float(np.max(np.abs(getattr(ref, f)))), floor.get(f, 0.0)) for f in FIELDS}


def field_errors(c, ref):
    """max |field_c - field_ref| / scale, for each field."""
    s = scales(ref)
    return {f: float(np.max(np.abs(getattr(c, f) - getattr(ref, f)))) / s[f] for f in FIELDS}


def assert_agree(c, ref, tol, when, derivative_tol=None):
    """Every field of c agrees with ref within tol of its scale (dv/dt and
    du/dt within derivative_tol, default tol); the message names the failing
    fields.  Isothermal: du/dt is exactly 0 in both."""
    errors = field_errors(c, ref)
    limit = {f: tol for f in FIELDS}
    if derivative_tol is not None:
        limit.update(dvdt=derivative_tol, dudt=derivative_tol)
    bad = {f: e for f, e in errors.items() if not e <= limit[f]}  # also NaN
    assert not bad, (f"{when}: fields differ beyond their tolerance (relative to their "
                     "scales): " + ", ".join(f"{f} {e:.3g} > {limit[f]:g}" for f, e in bad.items()))
    if ref.params["eos"] == "isothermal":
        assert not np.any(c.dudt) and not np.any(ref.dudt), f"{when}: isothermal du/dt is not 0"


def pair(scene, eos, integrator, h_mode, n, width):
    kw = dict(n=n, eos=eos, integrator=integrator, width=width,
              smoothing_length=0.02 * width if h_mode == "fixed" else None)
    return (sphpy.Simulation(scene, engine="c", **kw),
            sphpy.Simulation(scene, engine="python", **kw))


# One step is a fixed sequence of sums whose order alone differs between
# the engines.  Measured over the 40 scene cases and the 32 array states
# below, at t = 0 and after one step (gcc 12, numpy 2): at most 3e-14 of a
# field's scale (dv/dt of the uniform lattice at rest, round-off of 2e-12
# against its floor c^2/h = 70; h, rho, P, Omega at most 9e-15; the array
# states at most 1.2e-14, dv/dt).  Issue 3 set 1e-12: a factor 30 for other
# compilers and numpy builds, while every change of the equations tried
# shows at 1e-4 or more (scripts/mutation_test.py).
ONE_STEP = 1e-12

# Whole runs: round-off differences grow with the steps, most at the shock
# of Sod (euler, variable h, 336 steps).  Measured: x, v, u, m, rho, h, P
# and Omega at most 3.7e-12 of their scales (v, Sod; the array states to
# t = 0.05 at most 1.7e-14), so 1e-10, the bound of issue 3, leaves a factor
# 27.  dv/dt and du/dt are derivatives of the state: at the shock they
# amplify its differences, measured at most 1.9e-11 (dv/dt, the same Sod
# run; array states at most 6e-14), so 1e-9 leaves them the factor 50.
WHOLE_RUN = 1e-10
WHOLE_RUN_DERIVATIVES = 1e-9


@pytest.mark.parametrize("scene,eos,integrator,h_mode", CASES)
def test_one_step_agrees_to_round_off(scene, eos, integrator, h_mode):
    c, py = pair(scene, eos, integrator, h_mode, n=90, width=1.0)
    assert_agree(c, py, ONE_STEP, "t = 0")  # the h solve and the scenes
    dt_c, dt_py = c.step(), py.step()
    # The same sums as the fields: the same bound.
    assert dt_c == pytest.approx(dt_py, rel=ONE_STEP, abs=0)
    assert_agree(c, py, ONE_STEP, "one step")


RUNS = [("shock_tube", 198, 0.2, 1.0), ("colliding_streams", 100, 0.5, 15.0)]


@pytest.mark.parametrize("scene,n,t_end,width", RUNS)
@pytest.mark.parametrize("eos,integrator,h_mode", EOS_X_INTEGRATOR_X_H)
def test_whole_runs_agree(scene, n, t_end, width, eos, integrator, h_mode):
    c, py = pair(scene, eos, integrator, h_mode, n=n, width=width)
    c.run(t_end)
    py.run(t_end)
    assert c.t == py.t == t_end
    assert_agree(c, py, WHOLE_RUN, f"t = {t_end}", WHOLE_RUN_DERIVATIVES)
    assert (c.steps, c.order_changes) == (py.steps, py.order_changes)


# --- states of one's own: unequal masses, random velocities -------------

def noisy_state(n=90, width=1.0, seed=0):
    """A lattice of spacing dx = width/n perturbed by up to 0.25 dx, masses
    alternating ~1 and ~3 (times dx/2, so that rho ~ 1) with 10% jitter
    (neighbours differ by a factor 2.4 to 3.7), velocities uniform in
    [-0.5, 0.5] (half the isothermal sound speed: no pair crosses in a step),
    u uniform in [0.5, 2].  Its end particles lie within dx of the walls."""
    rng = np.random.default_rng(seed)
    dx = width / n
    x = (np.arange(n) + 0.5 + rng.uniform(-0.25, 0.25, n)) * dx - width / 2
    m = np.where(np.arange(n) % 2 == 0, 1.0, 3.0) * rng.uniform(0.9, 1.1, n) * dx / 2
    v = rng.uniform(-0.5, 0.5, n)
    u = rng.uniform(0.5, 2.0, n)
    return x, v, u, m


def wall_state(n=80, width=1.0, seed=1):
    """Particles crowded at both walls: the first and last four at 0.1,
    0.35, 0.6, 0.85 dx from the wall, light and heavy in turn (a factor 4,
    continuing the alternation of the rest: light at the left wall, heavy at
    the right), so that the wall images meet particles of other masses.  They move slowly towards the wall
    (their images then approach them: viscosity on the image pairs) and are
    hot, u = 2 (with the noisy state's u, the ideal gas with fixed h pushes
    the last particle through the right wall before t = 0.05); the rest as
    in noisy_state."""
    x, v, u, m = noisy_state(n, width, seed)
    dx = width / n
    gap = np.array([0.1, 0.35, 0.6, 0.85]) * dx
    x[:4], x[-4:] = -width / 2 + gap, (width / 2 - gap)[::-1]
    m[:4] = m[-4:] = np.array([1.0, 4.0, 1.0, 4.0]) * dx / 2
    v[:4], v[-4:] = -0.05, 0.05
    u[:4], u[-4:] = 2.0, 2.0
    assert np.all(np.diff(x) > 0)  # still sorted: the masses stay with their x
    return x, v, u, m


STATES = {"noisy": noisy_state, "walls": wall_state}
ARRAY_CASES = [(state, *case) for state in STATES for case in EOS_X_INTEGRATOR_X_H]


def array_pair(state, eos, integrator, h_mode):
    x, v, u, m = STATES[state]()
    width = 1.0
    # Fixed h: 3 spacings (the variable h is 1.3 to 2.5 spacings here).
    kw = dict(eos=eos, integrator=integrator, gamma=5 / 3, cs=1.0,
              smoothing_length=3 * width / x.size if h_mode == "fixed" else None)
    return (sphpy.Simulation.from_arrays(x, v, u, m, width, engine="c", **kw),
            sphpy.Simulation.from_arrays(x, v, u, m, width, engine="python", **kw))


def test_array_states_have_unequal_masses_and_wall_images():
    for make in STATES.values():
        x, v, u, m = make()
        assert np.min(np.maximum(m[1:] / m[:-1], m[:-1] / m[1:])) >= 2.0
        assert np.max(np.abs(v)) > 0.0
    x, v, u, m = wall_state()
    dx = 1.0 / x.size
    assert x[0] + 0.5 == pytest.approx(0.1 * dx) and 0.5 - x[-1] == pytest.approx(0.1 * dx)


@pytest.mark.parametrize("state,eos,integrator,h_mode", ARRAY_CASES)
def test_array_states_one_step(state, eos, integrator, h_mode):
    c, py = array_pair(state, eos, integrator, h_mode)
    assert_agree(c, py, ONE_STEP, "t = 0")  # the derivatives at construction
    dt_c, dt_py = c.step(), py.step()
    assert dt_c == pytest.approx(dt_py, rel=ONE_STEP, abs=0)
    assert_agree(c, py, ONE_STEP, "one step")


ARRAY_T_END = 0.05  # 27-56 adaptive steps with variable h, 6-9 with fixed h


@pytest.mark.parametrize("state,eos,integrator,h_mode", ARRAY_CASES)
def test_array_states_whole_run(state, eos, integrator, h_mode):
    c, py = array_pair(state, eos, integrator, h_mode)
    c.run(ARRAY_T_END)
    py.run(ARRAY_T_END)
    assert c.t == py.t == ARRAY_T_END
    assert_agree(c, py, WHOLE_RUN, f"t = {ARRAY_T_END}", WHOLE_RUN_DERIVATIVES)
    assert (c.steps, c.order_changes) == (py.steps, py.order_changes)


def test_binary_and_both_engines_write_the_same_tsv(run_binary, tmp_path):
    args = dict(n=90, eos="ideal", integrator="rk2")
    result = run_binary("-N", "90", "-e", "ideal", "-t", "0.05", "-f", "bin.tsv")
    assert result.returncode == 0, result.stderr
    for engine in ("c", "python"):
        sim = sphpy.Simulation("shock_tube", engine=engine, **args)
        sim.run(0.05, dump_interval=0.01, output=tmp_path / f"{engine}.tsv")
    binary = sphpy.read_tsv(tmp_path / "bin.tsv")
    # The C engine through Python writes the very same bytes as the binary.
    assert (tmp_path / "c.tsv").read_bytes() == (tmp_path / "bin.tsv").read_bytes()
    assert (tmp_path / "c.ev").read_bytes() == (tmp_path / "bin.ev").read_bytes()
    twin = sphpy.read_tsv(tmp_path / "python.tsv")
    assert twin.header == binary.header
    np.testing.assert_array_equal(twin.times, binary.times)
    twin_log = sphpy.io.read_energy_log(tmp_path / "python.ev")
    binary_log = sphpy.io.read_energy_log(tmp_path / "bin.ev")
    np.testing.assert_array_equal(twin_log["steps"], binary_log["steps"])
    for column in ("t", "dt", "kinetic", "internal", "total", "momentum"):
        # The same bound as the whole runs above (energies are O(1)).
        np.testing.assert_allclose(twin_log[column], binary_log[column], rtol=0, atol=WHOLE_RUN)
    for field in ("x", "v", "u", "rho", "h", "P"):
        # The same bound as the whole runs above, against each field's
        # scale over the dumps (v's floor: the sound speed, ~1).
        scale = max(np.abs(getattr(binary, field)).max(), 1.0 if field == "v" else 0.0)
        np.testing.assert_allclose(getattr(twin, field), getattr(binary, field),
                                   rtol=0, atol=WHOLE_RUN * scale)


# --- kernels and mass rules ------------------------------------------------

KERNELS = ("cubic_spline", "quartic", "quintic", "wendland_c2", "wendland_c4", "wendland_c6")


def test_both_engines_hold_the_same_names():
    """The C registries (the one list the binary and Simulation take their
    names from) and the twin's own tables, written from docs/physics.md."""
    from sphpy.engine import twin
    from sphpy.engine.c_engine import registry
    assert registry("kernels") == tuple(twin.KERNELS) == KERNELS
    assert registry("integrators") == twin.INTEGRATORS
    assert registry("eoses") == twin.EOS_NAMES
    assert registry("scenes") == twin.SCENES
    assert registry("mass_rules") == twin.MASS_RULES


@pytest.mark.parametrize("kernel", KERNELS)
@pytest.mark.parametrize("mass", ["lattice", "spacing"])
@pytest.mark.parametrize("h_mode", ["variable", "fixed"])
def test_kernels_and_masses_on_the_shock_tube(kernel, mass, h_mode):
    kw = dict(n=90, eos="ideal", integrator="rk2", kernel=kernel, mass=mass,
              smoothing_length=0.02 if h_mode == "fixed" else None)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # fixed h: the right side's particles see none
        c, py = (sphpy.Simulation("shock_tube", engine=e, **kw) for e in ("c", "python"))
    # The scenes' masses come from each engine's own lattice sum: the same
    # bound as every other t = 0 state (ONE_STEP).
    assert_agree(c, py, ONE_STEP, "t = 0")
    c.step(), py.step()
    assert_agree(c, py, ONE_STEP, "one step")


@pytest.mark.parametrize("kernel", KERNELS[1:])  # the cubic spline: the cases above
@pytest.mark.parametrize("state", sorted(STATES))
@pytest.mark.parametrize("h_mode", ["variable", "fixed"])
def test_kernels_on_unequal_masses(kernel, state, h_mode):
    x, v, u, m = STATES[state]()
    kw = dict(eos="ideal", integrator="rk2", kernel=kernel,
              smoothing_length=3 / x.size if h_mode == "fixed" else None)
    c, py = (sphpy.Simulation.from_arrays(x, v, u, m, 1.0, engine=e, **kw) for e in ("c", "python"))
    assert_agree(c, py, ONE_STEP, "t = 0")
    c.run(ARRAY_T_END)
    py.run(ARRAY_T_END)
    assert_agree(c, py, WHOLE_RUN, f"t = {ARRAY_T_END}", WHOLE_RUN_DERIVATIVES)
    assert (c.steps, c.order_changes) == (py.steps, py.order_changes)


# --- the periodic box (docs/physics.md 12.2) and the sound wave (14.5) -----

def test_both_engines_hold_the_same_boundaries():
    from sphpy.engine import twin
    from sphpy.engine.c_engine import registry
    assert registry("boundaries") == twin.BOUNDARIES
    assert all(sphpy.Simulation(s, n=18, engine="c").params["boundary"] ==
               twin.SCENE_BOUNDARY[s] for s in twin.SCENES)


SOUND_CASES = list(itertools.product(("isothermal", "ideal"), ("euler", "rk2", "leapfrog"),
                                     ("variable", "fixed")))


@pytest.mark.parametrize("eos,integrator,h_mode", SOUND_CASES)
def test_sound_wave_one_step(eos, integrator, h_mode):
    # Measured (n = 90): at most 1.5e-15 of a field's scale at t = 0 and
    # after one step (the positions of 14.5 by Newton, the periodic images).
    c, py = pair("sound_wave", eos, integrator, h_mode, n=90, width=1.0)
    assert c.params["boundary"] == py.params["boundary"] == "periodic"
    assert_agree(c, py, ONE_STEP, "t = 0")
    dt_c, dt_py = c.step(), py.step()
    assert dt_c == pytest.approx(dt_py, rel=ONE_STEP, abs=0)
    assert_agree(c, py, ONE_STEP, "one step")


@pytest.mark.parametrize("eos,integrator,h_mode", SOUND_CASES)
def test_sound_wave_quarter_period(eos, integrator, h_mode):
    # A quarter period L/(4c): 70 steps (variable h), 50-51 (fixed h).
    # Measured: x ... Omega at most 2.6e-14 of their scales, dv/dt and du/dt
    # 5.3e-14, except euler with variable h (its factor 0.25 is above its
    # stable 0.05, so round-off grows): 8.5e-12 and 2.8e-11 (isothermal).
    c, py = pair("sound_wave", eos, integrator, h_mode, n=90, width=1.0)
    t_end = 0.25 / (np.sqrt(5 / 3) if eos == "ideal" else 1.0)
    c.run(t_end)
    py.run(t_end)
    assert c.t == py.t == t_end
    assert_agree(c, py, WHOLE_RUN, f"t = {t_end}", WHOLE_RUN_DERIVATIVES)
    assert (c.steps, c.order_changes) == (py.steps, py.order_changes)


def seam_state(n=90, width=1.0, seed=0, on_seam=False):
    """noisy_state in the periodic box, the three particles at each end
    moving towards the seam at 0.5 and everything drifting at +0.2, so that
    particles cross the seam during the run in every case below (1 to 3
    wraps), and the images beyond each end meet particles of other masses.
    on_seam: the first particle exactly on the seam, x = -L/2 (in the box;
    L/2 is not)."""
    x, v, u, m = noisy_state(n, width, seed)
    if on_seam:
        x[0] = -width / 2
    v[:3], v[-3:] = -0.5, 0.5
    return x, v + 0.2, u, m


def seam_pair(eos, integrator, h_mode):
    x, v, u, m = seam_state()
    kw = dict(eos=eos, integrator=integrator, boundary="periodic",
              smoothing_length=3 / x.size if h_mode == "fixed" else None)
    return (sphpy.Simulation.from_arrays(x, v, u, m, 1.0, engine="c", **kw),
            sphpy.Simulation.from_arrays(x, v, u, m, 1.0, engine="python", **kw))


def seam_crossings(x0, m0, sim):
    """How many particles are on the other side of the seam than at the
    start (x0, m0: the masses, all different, label the particles; no
    particle moves by L/2 in these runs)."""
    start = np.array([x0[np.flatnonzero(m0 == mass)[0]] for mass in sim.m])
    return int(np.count_nonzero(np.abs(sim.x - start) > 0.5 * sim.width))


@pytest.mark.parametrize("eos,integrator,h_mode", SOUND_CASES)
def test_periodic_array_state_one_step(eos, integrator, h_mode):
    # Measured: at most 9.2e-16 at t = 0, 4.1e-15 after one step.
    c, py = seam_pair(eos, integrator, h_mode)
    assert_agree(c, py, ONE_STEP, "t = 0")
    dt_c, dt_py = c.step(), py.step()
    assert dt_c == pytest.approx(dt_py, rel=ONE_STEP, abs=0)
    assert_agree(c, py, ONE_STEP, "one step")


@pytest.mark.parametrize("eos,integrator,h_mode", SOUND_CASES)
def test_periodic_array_state_whole_run(eos, integrator, h_mode):
    # Measured to t = 0.05 (7-37 steps; one particle ends across the seam in
    # each case): x, v, u, m, rho, h, P, Omega at most 2.1e-14 of their
    # scales, dv/dt and du/dt at most 4.7e-14; the same steps and order
    # changes (rk2 counts 89-106 of them: the first limitation below).
    c, py = seam_pair(eos, integrator, h_mode)
    c.run(ARRAY_T_END)
    py.run(ARRAY_T_END)
    assert c.t == py.t == ARRAY_T_END
    assert_agree(c, py, WHOLE_RUN, f"t = {ARRAY_T_END}", WHOLE_RUN_DERIVATIVES)
    assert (c.steps, c.order_changes) == (py.steps, py.order_changes)
    x0, _, _, m0 = seam_state()
    assert seam_crossings(x0, m0, c) == seam_crossings(x0, m0, py) >= 1


# --- known limitations of the seam rule of docs/physics.md 12.2 (both engines) ---
#
# 12.2 rotates the arrays by (wraps at the right end) - (wraps at the left
# end) and then counts the sort's swaps.  That is right for an update from a
# sorted array, but (1) rk2's final stage starts from the saved y_n, which
# the midpoint's sort rotated but did not wrap: a particle that crossed the
# seam at the midpoint is at the front of the array with its old x near L/2,
# crosses "again", and the arrays are rotated a second time (N - 1 swaps per
# such particle; two of them exceed the C engine's default max_order_changes
# = N, and it fails); and (2) two particles that pass each other through the
# seam (one wraps at each end, r = 0) cost ~2N swaps, not 1.

def drift_lattice(n=20, width=1.0):
    dx = width / n
    x = (np.arange(n) + 0.5) * dx - width / 2
    return x, np.ones(n), np.ones(n), np.full(n, dx)


@pytest.mark.parametrize("engine", ["c", "python"])
def test_rk2_midpoint_seam_crossing_is_no_order_change(engine):
    x, v, u, m = drift_lattice()
    sim = sphpy.Simulation.from_arrays(x, v, u, m, 1.0, boundary="periodic", engine=engine,
                                       integrator="rk2")
    sim.step(2.2 / x.size)       # the midpoint (1.1 dx) takes the last particle over the seam
    # The saved x0 wraps with its particle (docs/physics.md 12.2); before,
    # the last stage re-rotated it: 19 (N - 1) order changes in both engines.
    assert sim.order_changes == 0


def test_a_particle_on_the_seam():
    """x = -L/2 is a place like any other in the periodic box (the C engine
    used to refuse it)."""
    x, v, u, m = seam_state(on_seam=True)
    kw = dict(eos="ideal", boundary="periodic")
    py = sphpy.Simulation.from_arrays(x, v, u, m, 1.0, engine="python", **kw)
    assert py.x[0] == -0.5
    c = sphpy.Simulation.from_arrays(x, v, u, m, 1.0, engine="c", **kw)
    assert_agree(c, py, ONE_STEP, "t = 0")
    c.step(), py.step()
    assert_agree(c, py, ONE_STEP, "one step")


@pytest.mark.xfail(strict=True, reason="docs/physics.md 12.2: two particles that pass each other "
                   "through the seam in one update wrap at both ends, are moved to the "
                   "other ends of the arrays and need no swap: the exchange is not counted "
                   "(measured 0; before the reordering rule, 2N - 3 and a failure in C)")
@pytest.mark.parametrize("engine", ["c", "python"])
def test_an_exchange_through_the_seam_is_one_order_change(engine):
    x, v, u, m = drift_lattice()
    v[:] = 0.0
    v[0], v[-1] = -1.0, 1.0
    sim = sphpy.Simulation.from_arrays(x, v, u, m, 1.0, boundary="periodic", engine=engine,
                                       integrator="euler", alpha=0.0, beta=0.0)
    sim.step(0.04)               # the end particles (0.025 from the seam) pass each other
    assert sim.order_changes == 1
