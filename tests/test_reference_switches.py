"""The viscosity switches of the numpy twin (sphpy.engine.twin) against docs/physics.md 7.2-7.4
(mm97: Morris & Monaghan 1997 with the source of Rosswog et al. 2000; cd10: Cullen & Dehnen
2010 in 1D) and 11.4 (alpha in the integrators, the clamp, cd10's rise at the end of a step,
the rollback). The twin alone: its cross-validation with the C engine is in
tests/test_cross_validation_switches.py.
"""

import math

import numpy as np
import pytest

from sphpy import exact
from sphpy.engine import twin as ref
from sphpy.errors import InvalidParameterError, NumericalError

SWITCHES = ("mm97", "cd10")
M4_SUPPORT = 2.0


def noisy(n=60, width=1.0, seed=3):
    """A perturbed lattice with masses alternating ~1 and ~3 (times dx/2), random v and u."""
    rng = np.random.default_rng(seed)
    dx = width / n
    x = (np.arange(n) + 0.5 + rng.uniform(-0.25, 0.25, n)) * dx - width / 2
    m = np.where(np.arange(n) % 2 == 0, 1.0, 3.0) * rng.uniform(0.9, 1.1, n) * dx / 2
    return x, rng.uniform(-0.5, 0.5, n), rng.uniform(0.5, 2.0, n), m


def with_alpha(e, alpha):
    """e with the per-particle alpha given and evaluated again (the restart path of
    Simulation.from_tsv: engine.alpha[:] = values, then engine._evaluate())."""
    e.alpha[:] = alpha
    e._evaluate()
    return e


def sod(viscosity, n=450, integrator="leapfrog", **kw):
    x, v, u, m = ref.scene("shock_tube", n, 1.0, eos="ideal", gamma=1.4)
    return ref.Engine(x, v, u, m, 1.0, eos="ideal", gamma=1.4, integrator=integrator,
                      viscosity=viscosity, **kw)


# ------------------------------------------------------------------ parameters (7.2)

def test_names_and_validation():
    assert ref.VISCOSITIES == ("fixed", "mm97", "cd10")
    x, v, u, m = noisy()
    for bad, name in ((dict(viscosity="balsara"), "viscosity"),
                      (dict(viscosity="mm97", alpha_min=-0.1), "alpha_min"),
                      (dict(viscosity="cd10", alpha_min=math.nan), "alpha_min"),
                      (dict(viscosity="mm97", alpha=0.5, alpha_min=0.6), "alpha_min")):
        with pytest.raises(InvalidParameterError, match=name):
            ref.Engine(x, v, u, m, 1.0, **bad)
    # `fixed` stores no alpha_min: a dissipation-free run keeps the default 0.1 above alpha = 0
    e = ref.Engine(x, v, u, m, 1.0, alpha=0.0, beta=0.0, alpha_u=0.0)
    assert e.alpha_max == 0.0 and np.all(e.alpha == 0.0)
    ref.Engine(x, v, u, m, 1.0, viscosity="mm97", alpha=0.5, alpha_min=0.5)   # the bound itself


@pytest.mark.parametrize("viscosity", ref.VISCOSITIES)
def test_alpha_starts_at_alpha_max(viscosity):
    x, v, u, m = noisy()
    e = ref.Engine(x, v, u, m, 1.0, eos="ideal", alpha=0.8, viscosity=viscosity, alpha_min=0.2)
    assert e.alpha_max == 0.8 and e.alpha.dtype == np.float64 and np.all(e.alpha == 0.8)
    assert e.dalphadt.shape == (e.n,)


@pytest.mark.parametrize("integrator", ref.INTEGRATORS)
def test_fixed_never_changes_alpha(integrator):
    x, v, u, m = noisy()
    e = ref.Engine(x, v, u, m, 1.0, eos="ideal", alpha=0.7, integrator=integrator)
    for _ in range(5):
        e.step()
        assert np.all(e.alpha == 0.7) and np.all(e.dalphadt == 0.0)


# ------------------------------------------------------------------ fixed is unchanged

@pytest.mark.parametrize("viscosity", SWITCHES)
@pytest.mark.parametrize("integrator", ref.INTEGRATORS)
@pytest.mark.parametrize("eos", ["isothermal", "ideal"])
def test_a_switch_pinned_at_alpha_max_is_fixed(viscosity, integrator, eos):
    """alpha_min = alpha_max pins every alpha at alpha_max, so the switch must reproduce `fixed`
    bit for bit: the clamp returns alpha_max exactly, d alpha/dt is exactly 0 (mm97: both terms
    carry a factor alpha - alpha_min = alpha_max - alpha = 0; cd10: alpha <= target =
    max(alpha_loc, alpha_min) gives 0), alpha_ab = (alpha_max + alpha_max)/2 = alpha_max
    exactly, and the switch enters neither the timestep nor the other equations. So the pair
    viscosity sees the very numbers of `fixed`: the comparison needs no tolerance, and a switch
    that leaked into fixed runs, or an alpha_ab not symmetric in a and b, would show."""
    x, v, u, m = noisy()
    kw = dict(eos=eos, integrator=integrator, alpha=0.8)
    fixed = ref.Engine(x, v, u, m, 1.0, **kw)
    pinned = ref.Engine(x, v, u, m, 1.0, viscosity=viscosity, alpha_min=0.8, **kw)
    for _ in range(8):
        assert fixed.step() == pinned.step()
        for f in ("x", "v", "u", "rho", "h", "P", "dvdt", "dudt"):
            np.testing.assert_array_equal(getattr(pinned, f), getattr(fixed, f), err_msg=f)
        assert np.all(pinned.alpha == 0.8) and np.all(pinned.dalphadt == 0.0)


# ------------------------------------------------------------------ the derivatives (7.2-7.4)

def pair_sums(e):
    """Plain loops over every real particle and a mirror image of every particle in each wall
    (more than the engine makes; the kernel is 0 beyond its support): (div v)_a, (div a)_a and
    cd10's vsig_a (docs/physics.md 7.2, 7.4), written again from the text."""
    L, n, s = e.width, e.n, 2.0 / 3.0

    def dWdx(dx, h):
        q = abs(dx) / h
        w1 = -3.0 * q + 2.25 * q * q if q < 1.0 else (-0.75 * (2.0 - q) ** 2 if q < 2.0 else 0.0)
        return math.copysign(1.0, dx) * s / h ** 2 * w1

    others = [(e.x[j], 1.0, j) for j in range(n)]
    others += [(-L - e.x[j], -1.0, j) for j in range(n)] + [(L - e.x[j], -1.0, j) for j in range(n)]
    div_v, div_a, vsig = np.zeros(n), np.zeros(n), e.c.copy()
    for a in range(n):
        for k, (xb, sign, j) in enumerate(others):
            dx = e.x[a] - xb
            if k == a or not abs(dx) < M4_SUPPORT * max(e.h[a], e.h[j]):
                continue
            Wa = dWdx(dx, e.h[a])
            vab = e.v[a] - sign * e.v[j]
            div_v[a] += e.m[j] * vab * Wa
            div_a[a] += e.m[j] * (e.dvdt[a] - sign * e.dvdt[j]) * Wa
            vr = vab * math.copysign(1.0, dx)
            vsig[a] = max(vsig[a], 0.5 * (e.c[a] + e.c[j]) - min(0.0, vr))
    scale = -1.0 / (e.omega * e.rho)
    return scale * div_v, scale * div_a, vsig


@pytest.mark.parametrize("eos", ["isothermal", "ideal"])
def test_mm97_derivative(eos):
    x, v, u, m = noisy()
    rng = np.random.default_rng(7)
    e = with_alpha(ref.Engine(x, v, u, m, 1.0, eos=eos, viscosity="mm97", alpha=0.9,
                              alpha_min=0.15), rng.uniform(0.15, 0.9, x.size))
    div_v, _, _ = pair_sums(e)
    assert np.any(div_v < 0) and np.any(div_v > 0)     # both branches of max(-div v, 0)
    # 7.3: -(alpha - alpha_min)/tau + max(-div v, 0)(alpha_max - alpha), tau = h/(0.1 c)
    expected = -(e.alpha - 0.15) / (e.h / (0.1 * e.c)) + np.maximum(-div_v, 0) * (0.9 - e.alpha)
    # the same ~20-term sums in another order: round-off (1e-12 of the largest term, as the
    # derivatives of tests/test_reference.py)
    scale = np.max(np.abs(e.alpha - 0.15) * 0.1 * e.c / e.h)
    np.testing.assert_allclose(e.dalphadt, expected, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("eos", ["isothermal", "ideal"])
def test_cd10_derivative_and_target(eos):
    x, v, u, m = noisy()
    rng = np.random.default_rng(8)
    # alphas from alpha_min to about the targets, so that both branches of d alpha/dt occur
    e = with_alpha(ref.Engine(x, v, u, m, 1.0, eos=eos, viscosity="cd10", alpha=0.9,
                              alpha_min=0.15), rng.uniform(0.15, 0.5, x.size))
    div_v, div_a, vsig = pair_sums(e)
    A = np.maximum(-(div_a - div_v ** 2), 0.0)                       # CD10 eq. 13, xi = 1
    H = M4_SUPPORT * e.h
    alpha_loc = 0.9 * H ** 2 * A / (vsig ** 2 + H ** 2 * A)          # CD10 eq. 15
    target = np.maximum(alpha_loc, 0.15)
    tau = H / (2 * 0.05 * vsig)                                      # CD10 eq. 16
    expected = np.where(e.alpha > target, (target - e.alpha) / tau, 0.0)
    assert np.any(A > 0) and np.any(A == 0) and np.any(expected < 0) and np.any(expected == 0)
    # round-off of the sums, as above; alpha_loc is O(1), so 1e-12 absolute. (A particle
    # whose alpha is within round-off of its target could take the other branch: none here.)
    np.testing.assert_allclose(e.alpha_target, target, rtol=0, atol=1e-12)
    scale = np.max(np.abs(expected))
    np.testing.assert_allclose(e.dalphadt, expected, rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("viscosity", SWITCHES)
def test_unequal_alphas_conserve_momentum(viscosity):
    """alpha_ab = (alpha_a + alpha_b)/2 is symmetric, so the pair terms of a and b stay exact
    negatives with alphas of every size (13.4): in the periodic box (no wall pushes) the total
    force sum m dv/dt is 0 to round-off."""
    x, v, u, m = noisy()
    rng = np.random.default_rng(9)
    e = ref.Engine(x, v, u, m, 1.0, eos="ideal", viscosity=viscosity, boundary="periodic")
    for _ in range(3):
        with_alpha(e, rng.uniform(0.1, 1.0, e.n))
        force = e.m * e.dvdt
        # N = 60 terms of size |m dv/dt|: a few N eps of the largest; 1e-13 of the sum of |.|
        assert abs(force.sum()) <= 1e-13 * np.abs(force).sum()
        e.step()


# ------------------------------------------------------------------ decay (7.3, 7.4)

@pytest.mark.parametrize("viscosity", SWITCHES)
@pytest.mark.parametrize("eos", ["isothermal", "ideal"])
def test_alpha_decays_at_the_rate_of_its_switch(viscosity, eos):
    """A uniform lattice at rest: div v = 0 and A = 0 (up to round-off), so alpha decays from
    alpha_max to alpha_min as alpha_min + (alpha_max - alpha_min) exp(-t/tau), with tau =
    h/(0.1 c) (mm97) and H/(2 0.05 vsig) = 20 h/c (cd10: vsig = c at rest)."""
    x, v, u, m = ref.scene("uniform", 60, 1.0, eos=eos)
    e = ref.Engine(x, v, u, m, 1.0, eos=eos, viscosity=viscosity, integrator="rk2")
    tau = (10.0 if viscosity == "mm97" else 20.0) * e.h / e.c
    t_end = 2.0 * float(tau.max())
    while e.t < t_end:
        e.step(t_stop=t_end)
    expected = 0.1 + 0.9 * np.exp(-t_end / tau)
    # rk2's global error for y' = -y/tau: (dt/tau)^2 (t/tau)/6 relative, with dt/tau <= 0.025
    # (cfl 0.25 of h/c; tau >= 10 h/c) and t/tau = 2: 2e-4. The bound 1e-3 leaves a factor 5.
    np.testing.assert_allclose(e.alpha - 0.1, expected - 0.1, rtol=1e-3)


# ------------------------------------------------------------------ the Sod shock (gamma 1.4)

@pytest.mark.parametrize("viscosity", SWITCHES)
def test_alpha_rises_at_the_shock_and_decays_behind_it(viscosity):
    """Sod (gamma 1.4, N = 450) from alpha = alpha_min everywhere (the restart path), so that
    what alpha holds at t = 0.2 is the switch's doing."""
    e = with_alpha(sod(viscosity), 0.1)
    while e.t < 0.2:
        e.step(t_stop=0.2)
        assert np.all((e.alpha >= 0.1) & (e.alpha <= 1.0))        # the clamp (7.2)
        if viscosity == "cd10":                                      # the rise (7.4)
            assert np.all(e.alpha >= e.alpha_target)
    sol = exact.sod(e.x, 0.2, gamma=1.4)
    x_shock, x_contact = sol.right_shock_position, sol.contact_position
    peak = int(np.argmax(e.alpha))
    # The largest alpha sits at the shock: within 2 h (the shock spreads over ~3 h; cd10
    # anticipates it, measured 1.2 h ahead; mm97 0.1 h behind).
    assert abs(e.x[peak] - x_shock) < 2.0 * e.h[peak]
    # Its size. mm97 without decay: d ln rho/dt = -div v (7.2, 9), so crossing the shock takes
    # alpha_max - alpha from 0.9 to 0.9 rho_1/rho_2 = 0.9/2.125: alpha = 0.576; the decay
    # during the crossing lowers it (measured 0.478). cd10 measured 0.380. 0.3 for both.
    assert e.alpha[peak] >= 0.3
    # Behind it alpha decays: a particle shocked dt_s = (x_shock - x)/(S - v*) ago has had
    # dt_s / tau decay times (tau <= h/(0.1 c) mm97, 20 h/c cd10); where that is >= 1.5,
    # alpha - alpha_min is below exp(-0.5) of the peak's (a factor e above exp(-1.5)).
    tau = (10.0 if viscosity == "mm97" else 20.0) * e.h / e.c
    shocked_for = (x_shock - e.x) / (sol.right_shock_speed - sol.v_star)
    behind = (e.x > x_contact + 3 * e.h) & (shocked_for >= 1.5 * tau)
    assert np.count_nonzero(behind) >= 5          # of the ~35 between contact and shock
    assert np.all(e.alpha[behind] - 0.1 <= math.exp(-0.5) * (e.alpha[peak] - 0.1))
    # In the rarefaction and the left state alpha stays near alpha_min: only the start-up
    # pulse of the diaphragm compresses there (measured at most 0.028 above alpha_min).
    left = e.x < x_contact - 3 * e.h
    assert np.all(e.alpha[left] - 0.1 <= 0.05)


def test_alpha_decays_from_alpha_max_in_the_gas_the_shock_has_not_reached():
    """The spec's start, alpha = alpha_max: ahead of the shock the right state is at rest and
    uniform, and alpha decays as on the lattice above (mm97)."""
    e = sod("mm97", integrator="rk2")
    while e.t < 0.2:
        e.step(t_stop=0.2)
    # (6 h: the smoothed shock's foot reaches ~5 h ahead; the 7 particles beyond are untouched)
    ahead = e.x > exact.sod(e.x, 0.2, gamma=1.4).right_shock_position + 6 * e.h
    assert np.count_nonzero(ahead) >= 5
    tau = 10.0 * e.h / e.c
    # the bound of the lattice test (rk2, t/tau = 1.6 here)
    np.testing.assert_allclose(e.alpha[ahead] - 0.1, 0.9 * np.exp(-0.2 / tau[ahead]), rtol=1e-3)


# ------------------------------------------------------------------ integrators (11.4)

def at_state(e, x, v, u, alpha):
    """A new engine at the given state (its h solved from scratch: the same root to
    round-off), for the stage derivatives of a step."""
    f = ref.Engine(x, v, u, e.m, e.width, eos=e.eos, gamma=e.gamma, integrator=e.integrator,
                   viscosity=e.viscosity, alpha=e.alpha_max, alpha_min=e.alpha_min)
    return with_alpha(f, alpha)


@pytest.mark.parametrize("viscosity", SWITCHES)
@pytest.mark.parametrize("integrator", ref.INTEGRATORS)
def test_alpha_is_integrated_as_u(viscosity, integrator):
    """One step rebuilt from the text of 11.1-11.4 with engines made at each stage's state:
    alpha updated exactly as u (kicked as u by leapfrog), each update clamped, and under cd10
    raised at the end to the target of the step's last evaluation."""
    x, v, u, m = noisy()
    rng = np.random.default_rng(10)
    e = with_alpha(ref.Engine(x, v, u, m, 1.0, eos="ideal", integrator=integrator,
                              viscosity=viscosity), rng.uniform(0.1, 1.0, x.size))
    dt = 2e-3                        # moves particles by 1e-3, a tenth of a spacing: no reorder

    def clamp(a):
        return np.clip(a, 0.1, 1.0)

    y = (e.x.copy(), e.v.copy(), e.u.copy(), e.alpha.copy())
    f = (e.v.copy(), e.dvdt.copy(), e.dudt.copy(), e.dalphadt.copy())
    if integrator == "euler":
        new = [y[k] + dt * f[k] for k in range(3)] + [clamp(y[3] + dt * f[3])]
        last = at_state(e, *new)
    elif integrator == "rk2":
        mid = [y[k] + 0.5 * dt * f[k] for k in range(3)] + [clamp(y[3] + 0.5 * dt * f[3])]
        fm = at_state(e, *mid)
        new = [y[0] + dt * fm.v, y[1] + dt * fm.dvdt, y[2] + dt * fm.dudt,
               clamp(y[3] + dt * fm.dalphadt)]
        last = at_state(e, *new)
    else:
        vs, us, als = y[1] + dt / 2 * f[1], y[2] + dt / 2 * f[2], clamp(y[3] + dt / 2 * f[3])
        xn = y[0] + dt * vs
        last = at_state(e, xn, vs + dt / 2 * f[1], us + dt / 2 * f[2], clamp(als + dt / 2 * f[3]))
        new = [xn, vs + dt / 2 * last.dvdt, us + dt / 2 * last.dudt,
               clamp(als + dt / 2 * last.dalphadt)]
    if viscosity == "cd10":
        new[3] = clamp(np.maximum(new[3], last.alpha_target))
    e.step(dt)
    assert e.order_changes == 0
    clamped = (new[3] == 0.1) | (new[3] == 1.0)
    # The rebuilt step and the engine's differ by the round-off of the stage engines' fresh h
    # solves (converged to 1e-12 relative, tests/test_reference.py): 1e-10 of alpha's range,
    # which 2e-3 steps of d alpha/dt ~ 10 carry to 1e-12.
    np.testing.assert_allclose(e.alpha, new[3], rtol=0, atol=1e-10)
    np.testing.assert_allclose(e.u, new[2], rtol=1e-10)
    if viscosity == "mm97":
        assert np.all(e.alpha[clamped] == new[3][clamped])      # clamped exactly, no round-off


@pytest.mark.parametrize("viscosity", SWITCHES)
def test_a_step_beyond_tau_is_clamped_at_alpha_min(viscosity):
    """On the lattice at rest alpha only decays; an euler step of 3 tau would take it below
    alpha_min (alpha - 3 (alpha - alpha_min)): the clamp of 7.2 stops it there exactly."""
    x, v, u, m = ref.scene("uniform", 40, 1.0)
    e = ref.Engine(x, v, u, m, 1.0, viscosity=viscosity, integrator="euler")
    with_alpha(e, np.linspace(0.1, 1.0, e.n))
    tau = (10.0 if viscosity == "mm97" else 20.0) * float(np.max(e.h / e.c))
    e.step(3 * tau)
    assert np.all(e.alpha == 0.1)


@pytest.mark.parametrize("viscosity", SWITCHES)
@pytest.mark.parametrize("integrator", ref.INTEGRATORS)
def test_rollback_restores_alpha(viscosity, integrator):
    x, v, u, m = noisy()
    rng = np.random.default_rng(11)
    e = with_alpha(ref.Engine(x, v, u, m, 1.0, eos="ideal", integrator=integrator,
                              viscosity=viscosity), rng.uniform(0.1, 1.0, x.size))
    e.step()
    before = {k: getattr(e, k).copy() for k in ("alpha", "dalphadt", "alpha_target", "x")}
    with pytest.raises(NumericalError):
        e.step(10.0)                 # v ~ 0.5: particles leave the box
    for k, a in before.items():
        if integrator != "leapfrog" or k in ("alpha", "x"):
            # leapfrog's derivatives are evaluated again at the restored state (15.3)
            np.testing.assert_array_equal(getattr(e, k), a, err_msg=k)


def test_alpha_is_checked_finite():
    x, v, u, m = noisy()
    e = ref.Engine(x, v, u, m, 1.0, eos="ideal", viscosity="mm97")
    e.dalphadt = np.where(np.arange(e.n) == 7, math.nan, e.dalphadt)
    with pytest.raises(NumericalError, match="alpha of particle 7"):
        e.step(1e-4)


# ------------------------------------------------------------------ a cold gas (noh, c = 0)

@pytest.mark.parametrize("viscosity", ref.VISCOSITIES)
@pytest.mark.parametrize("integrator", ref.INTEGRATORS)
def test_cold_gas_runs_finite(viscosity, integrator):
    """noh: u = 0, so P = 0 and c = 0 (14.10): the Courant limit is infinite and the
    acceleration limit of the colliding particles sets dt (10); mm97 does not decay where
    c = 0 (1/tau = 0), and cd10's vsig is 0 between cold particles moving together."""
    d = ref.SCENE_DEFAULTS["noh"]
    x, v, u, m = ref.scene("noh", 60, d["width"], eos="ideal", gamma=d["gamma"])
    e = ref.Engine(x, v, u, m, d["width"], eos="ideal", gamma=d["gamma"], integrator=integrator,
                   viscosity=viscosity)
    assert np.all(e.P == 0.0) and np.all(e.c == 0.0) and np.isfinite(e.timestep_criterion()[0])
    for _ in range(5):
        e.step()
        for f in ("x", "v", "u", "rho", "P", "c", "dvdt", "dudt", "alpha", "dalphadt"):
            assert np.all(np.isfinite(getattr(e, f))), f
    assert e.momentum() == pytest.approx(0.0, abs=1e-14)   # symmetric: round-off of O(1) terms
    # Far from the collision the gas streams cold: c only from the heat that conduction carries
    # out of the collision (measured 1e-55 and less), so alpha neither decays nor rises there.
    streaming = np.abs(e.x) > 0.5
    assert np.all(e.c[streaming] < 1e-50)
    np.testing.assert_allclose(e.alpha[streaming], 1.0, rtol=0, atol=1e-40)
