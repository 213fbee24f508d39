"""The Godunov references of `shu_osher` and `blast_wave` (docs/physics.md 14.9, 14.11, 17.7).

Their resolutions (sphpy.exact.REFERENCE_CELLS_*) were chosen by halving dx,
L1(rho) over the window at the end time, MC limiter; and SPH's L1(rho)
against them (build/SPH of the scenes branch, defaults, rk2, alpha = 1):

    shu_osher (t = 1.8, [-5, 5], transmissive)
        1000 vs 2000 cells 6.50e-3, 2000 vs 4000 2.65e-3, 4000 vs 8000 1.12e-3 (order 1.2)
        run times 0.4, 1.3, 6.8, 28.9 s (2 busy cores)
        SPH: N = 1000 7.07e-2, N = 4000 1.48e-2 (against 4000 cells): 13x-60x the
        reference's own difference -> 4000 cells
    blast_wave (t = 0.038, the box, reflecting)
        1000 vs 2000 2.27e-2, 2000 vs 4000 1.38e-2, 4000 vs 8000 8.22e-3 (order 0.75)
        run times 2.3, 7.8, 34, 183 s (2 busy cores; 8000 cells, 16064 steps, took
        257 s with the cores shared by other jobs, ~0.35 us per cell and step unloaded)
        SPH: N = 1000 9.55e-2, N = 4000 3.26e-2 (against 8000 cells) -> 8000
        cells, the most this numpy solver affords: its own difference is 1/12 of
        SPH's error at N = 1000 but only 1/4 at N = 4000.

The fast tests below check what a reference must get right at any resolution
at early times (the exact solution while the waves are still apart); the
resolution studies are marked slow.
"""

import numpy as np
import pytest

from sphpy import exact
from sphpy.exact import godunov
from sphpy.errors import InvalidParameterError


def test_shu_osher_reference_is_the_window_and_keeps_the_unshocked_field():
    x = np.linspace(-6.0, 6.0, 13)
    s = exact.solution("shu_osher", x, 0.1)
    assert s.kind == "reference" and s.window == (-5.0, 5.0)
    assert f"{exact.REFERENCE_CELLS_SHU_OSHER} cells" in s.label
    assert np.isnan(s.rho[0]) and np.isnan(s.rho[-1])  # outside the classic domain: no reference
    edge = exact.solution("shu_osher", [-5.0, -4.9999, 4.9999, 5.0], 0.1)
    assert np.all(np.isfinite(edge.rho))  # up to the domain's edges (beyond the outer cell centres)
    ref = s.detail
    ahead = ref.x > -3.0  # the shock has moved 0.36 from x0 = -4
    # gas at rest at uniform pressure: HLLC's fluxes vanish there up to round-off
    assert np.max(np.abs(ref.rho[ahead] - (1 + 0.2 * np.sin(5 * ref.x[ahead])))) <= 1e-12
    behind = ref.x < -4.5
    assert np.max(np.abs(ref.rho[behind] - 3.857143)) <= 1e-12  # the supersonic inflow, transmissive end


def test_references_are_cached():
    a = exact.reference("shu_osher", 0.1)
    assert exact.reference("shu_osher", 0.1) is a
    assert exact.solution("shu_osher", [0.0], 0.1).detail is a


def test_blast_wave_early_is_two_riemann_problems_and_conserves():
    """At t = 0.002 the two blast waves are apart and the walls untouched (the left fan's head,
    at 37.4, reaches x = -0.5 at t = 0.0027): the exact solutions of the two discontinuities."""
    t, n = 0.002, 2000
    ref = exact.reference("blast_wave", t, ncells=n)
    x = ref.x
    left = exact.riemann(x, t, (1, 0, 1000), (1, 0, 0.01), 1.4, x0=-0.4)
    right = exact.riemann(x, t, (1, 0, 0.01), (1, 0, 100), 1.4, x0=0.4)
    err = exact.l1(ref.rho, np.where(x < 0, left.rho, right.rho))
    assert err <= 2e-2  # measured 1.26e-2 at 2000 cells (4.0e-3 at 8000)
    start = exact.reference("blast_wave", 0.0, ncells=n)
    (m0, _, e0), (m1, _, e1) = start.totals(), ref.totals()
    assert abs(m1 - m0) <= 1e-13 * m0 and abs(e1 - e0) <= 1e-13 * e0  # reflecting ends: round-off


def test_snapshots_of_a_reference_come_from_one_run():
    times = (0.0, 0.05, 0.1)
    refs = exact.references("shu_osher", times, ncells=400)
    assert [r.t for r in refs] == list(times)
    assert refs[-1].steps > refs[1].steps > refs[0].steps == 0
    sols = exact.solutions("shu_osher", np.zeros(1), times)
    assert [s.t for s in sols] == list(times)


def test_no_reference_for_other_scenes():
    with pytest.raises(InvalidParameterError):
        exact.reference("noh", 0.1)


def _self_difference(scene, n):
    t = exact.SCENES[scene]["end_time"]
    fine = exact.reference(scene, t, ncells=n)
    coarse = exact.reference(scene, t, ncells=n // 2)
    # the fine cells averaged in pairs are the coarse cells: the L1 of their difference
    return float(np.mean(np.abs(fine.rho.reshape(-1, 2).mean(axis=1) - coarse.rho)))


@pytest.mark.slow
@pytest.mark.parametrize("scene, cells, measured", [
    ("shu_osher", exact.REFERENCE_CELLS_SHU_OSHER, 2.65e-3),
    ("blast_wave", exact.REFERENCE_CELLS_BLAST_WAVE, 8.22e-3),
])
def test_reference_resolution(scene, cells, measured):
    """Halving dx at the shipped resolution changes L1(rho) by the measured amount (module header)."""
    diff = _self_difference(scene, cells)
    assert diff <= 1.2 * measured  # the measurement, plus 20% for another machine's round-off paths
    # and it converges: the difference at half the resolution is larger
    assert _self_difference(scene, cells // 2) > diff


def test_godunov_reference_matches_the_scene_table():
    """The reference starts from the scene's states of physics.md 14.9 / 14.11."""
    shu = exact.reference("shu_osher", 0.0, ncells=200)
    x = godunov.cell_centres((-5.0, 5.0, 200))
    assert np.array_equal(shu.x, x)
    assert np.allclose(shu.rho, np.where(x < -4, 3.857143, 1 + 0.2 * np.sin(5 * x)), rtol=1e-15)
    assert np.allclose(shu.P, np.where(x < -4, 10.33333, 1.0), rtol=1e-14)  # P from E: round-off
    blast = exact.reference("blast_wave", 0.0, ncells=200)
    assert np.allclose(blast.P, np.where(blast.x < -0.4, 1000, np.where(blast.x > 0.4, 100, 0.01)), rtol=1e-13)
