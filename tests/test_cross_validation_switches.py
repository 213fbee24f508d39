"""The C engine against its numpy twin under the viscosity switches (docs/physics.md 7.2-7.4,
11.4): every integrator x switch, both equations of state and both h modes, on the
unequal-mass states of tests/test_cross_validation.py ("noisy" and "walls", where alpha_ab
meets particles and wall images of other masses and alphas), in the periodic box across its
seam, and on Sod's shock, where alpha rises; after one step and after runs. alpha and
d alpha/dt are compared with the other fields, each against its own scale.
"""

import itertools

import numpy as np
import pytest

import sphpy
import sphpy.engine.simulation
from test_cross_validation import (ARRAY_T_END, ONE_STEP, STATES, WHOLE_RUN,
                                   WHOLE_RUN_DERIVATIVES, seam_state)

# Until the C engine's switches are merged (branch `switches`), Simulation takes no viscosity.
pytestmark = pytest.mark.skipif(not hasattr(sphpy.engine.simulation, "VISCOSITIES"),
                                reason="Simulation has no viscosity switches yet")

SWITCHES = ("mm97", "cd10")
INTEGRATORS = ("euler", "rk2", "leapfrog")
FIELDS = ("x", "v", "u", "m", "rho", "h", "P", "omega", "dvdt", "dudt", "alpha", "dalphadt")
DERIVATIVES = ("dvdt", "dudt", "dalphadt")


def switch_scales(ref):
    """The scale of each field of the reference state `ref`, as scales() of
    tests/test_cross_validation.py (max |field| with floors in the state's natural units: c for
    v, c^2 for u, c^2/h for dv/dt, c^3/h for du/dt), with two additions: a cold gas (noh, P = 0,
    c = 0) has the unit of its flow instead, w = max(c, max |v|), and P the floor rho w^2 of its
    ram pressure (0 for gas at rest); alpha is measured against alpha_max and d alpha/dt against
    alpha_max w/h (the decay rate of 7.3 with l = 1, a bound on every term of 7.3 and 7.4)."""
    c2 = float(np.max(ref.P / ref.rho))
    if ref.params["eos"] == "ideal":
        c2 *= ref.params["gamma"]
    vmax = float(np.max(np.abs(ref.v)))
    w2 = max(c2, vmax * vmax)
    w, h, alpha_max = np.sqrt(w2), float(np.max(ref.h)), ref.params["alpha"]
    floor = dict(v=w, u=w2, P=float(np.max(ref.rho)) * vmax * vmax, dvdt=w2 / h,
                 dudt=w * w2 / h, alpha=alpha_max, dalphadt=alpha_max * w / h)
    return {f: max(float(np.max(np.abs(getattr(ref, f)))), floor.get(f, 0.0)) for f in FIELDS}


def switch_errors(c, ref):
    """max |field_c - field_ref| / scale for each field, alpha and d alpha/dt included."""
    s = switch_scales(ref)
    return {f: float(np.max(np.abs(getattr(c, f) - getattr(ref, f)))) / s[f] for f in FIELDS}


def assert_agree(c, ref, tol, when, derivative_tol=None):
    errors = switch_errors(c, ref)
    limit = {f: derivative_tol if derivative_tol is not None and f in DERIVATIVES else tol
             for f in FIELDS}
    bad = {f: e for f, e in errors.items() if not e <= limit[f]}  # also NaN
    assert not bad, (f"{when}: fields differ beyond their tolerance (relative to their "
                     "scales): " + ", ".join(f"{f} {e:.3g} > {limit[f]:g}" for f, e in bad.items()))
    if ref.params["eos"] == "isothermal":
        assert not np.any(c.dudt) and not np.any(ref.dudt), f"{when}: isothermal du/dt is not 0"
    for sim in (c, ref):   # the clamp of 7.2
        assert np.all((sim.alpha >= sim.params["alpha_min"]) & (sim.alpha <= sim.params["alpha"]))


def both(make, **kw):
    return tuple(make(engine=engine, **kw) for engine in ("c", "python"))


# --- the unequal-mass states: every integrator x switch -------------------------------------

CASES = list(itertools.product(sorted(STATES), ("isothermal", "ideal"), INTEGRATORS, SWITCHES,
                               ("variable", "fixed")))


def array_pair(state, eos, integrator, viscosity, h_mode, boundary="walls"):
    x, v, u, m = seam_state() if boundary == "periodic" else STATES[state]()
    # alpha_min 0.2 and alpha_max 0.9: both bounds differ from the defaults, so that an engine
    # reading the wrong parameter shows
    kw = dict(eos=eos, integrator=integrator, gamma=5 / 3, cs=1.0, viscosity=viscosity,
              alpha=0.9, alpha_min=0.2, boundary=boundary,
              smoothing_length=3 / x.size if h_mode == "fixed" else None)
    return both(lambda **k: sphpy.Simulation.from_arrays(x, v, u, m, 1.0, **k), **kw)


@pytest.mark.parametrize("state,eos,integrator,viscosity,h_mode", CASES)
def test_one_step(state, eos, integrator, viscosity, h_mode):
    c, py = array_pair(state, eos, integrator, viscosity, h_mode)
    assert_agree(c, py, ONE_STEP, "t = 0")
    dt_c, dt_py = c.step(), py.step()
    assert dt_c == pytest.approx(dt_py, rel=ONE_STEP, abs=0)
    assert_agree(c, py, ONE_STEP, "one step")
    assert np.any(c.alpha != 0.9)          # the switch has acted


@pytest.mark.parametrize("state,eos,integrator,viscosity,h_mode", CASES)
def test_whole_run(state, eos, integrator, viscosity, h_mode):
    c, py = array_pair(state, eos, integrator, viscosity, h_mode)
    c.run(ARRAY_T_END)
    py.run(ARRAY_T_END)
    assert c.t == py.t == ARRAY_T_END
    assert_agree(c, py, WHOLE_RUN, f"t = {ARRAY_T_END}", WHOLE_RUN_DERIVATIVES)
    assert (c.steps, c.order_changes) == (py.steps, py.order_changes)


PERIODIC = list(itertools.product(INTEGRATORS, SWITCHES))


@pytest.mark.parametrize("integrator,viscosity", PERIODIC)
def test_periodic_box(integrator, viscosity):
    """Across the seam: the images beyond each end carry the alpha of their particles."""
    c, py = array_pair(None, "ideal", integrator, viscosity, "variable", boundary="periodic")
    assert_agree(c, py, ONE_STEP, "t = 0")
    c.step(), py.step()
    assert_agree(c, py, ONE_STEP, "one step")
    c.run(ARRAY_T_END)
    py.run(ARRAY_T_END)
    assert_agree(c, py, WHOLE_RUN, f"t = {ARRAY_T_END}", WHOLE_RUN_DERIVATIVES)
    assert (c.steps, c.order_changes) == (py.steps, py.order_changes)


@pytest.mark.parametrize("integrator,viscosity", PERIODIC)
def test_sod_shock(integrator, viscosity):
    """The shock tube at gamma 1.4 (N = 198) to t = 0.2: alpha rises at the shock."""
    c, py = both(sphpy.Simulation, scene="shock_tube", n=198, eos="ideal", gamma=1.4,
                 integrator=integrator, viscosity=viscosity,
                 cfl=0.05 if integrator == "euler" else 0.25)
    c.run(0.2)
    py.run(0.2)
    assert c.t == py.t == 0.2
    assert_agree(c, py, WHOLE_RUN, "t = 0.2", WHOLE_RUN_DERIVATIVES)
    assert (c.steps, c.order_changes) == (py.steps, py.order_changes)


@pytest.mark.parametrize("integrator", INTEGRATORS)
def test_fixed_alpha_fields(integrator):
    """Under `fixed`, alpha is the parameter and d alpha/dt 0 in both engines."""
    c, py = array_pair("noisy", "ideal", integrator, "fixed", "variable")
    for _ in range(3):
        c.step(), py.step()
        for sim in (c, py):
            assert np.all(sim.alpha == 0.9) and np.all(sim.dalphadt == 0.0)
