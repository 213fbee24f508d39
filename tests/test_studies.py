"""Tests of the kernel study's measures in sphpy.studies: the contact blip of
Sod, the pairing measure of a perturbed lattice, the rule that recommends an
eta, and the lattice bias table.  All cheap (about a second in all)."""

import math

import numpy as np
import pytest

import sphpy
from sphpy import exact
from sphpy.engine import twin
from sphpy.studies.classification import OSCILLATING, STABLE, contact_blip
from sphpy.studies.kernels import (PAIRING_THRESHOLD, displaced_lattice, kernel_case, lattice_bias_table,
                                   min_separation, pairing_case, pairing_summary, recommend_eta, run_pairing)
from sphpy.studies.runs import case, run_case
from sphpy.studies.switches import best_configuration_search, sod_switch_table, wave_amplitude

# --------------------------------------------------------------------------- the contact blip

def test_contact_blip_is_the_largest_pressure_error_near_the_contact():
    t, gamma = 0.2, 1.4
    s = exact.sod(np.zeros(1), t, gamma)
    xc = s.contact_position
    x = np.linspace(-0.5, 0.5, 2001)
    P = exact.sod(x, t, gamma).P.copy()
    assert contact_blip(x, P, t, gamma) == pytest.approx(0.0, abs=1e-12)
    near = np.argmin(np.abs(x - (xc + 0.03)))        # inside |x - xc| < 0.05
    far = np.argmin(np.abs(x - (xc + 0.08)))         # outside: not counted
    P[near] += 0.004
    P[far] += 0.5
    assert contact_blip(x, P, t, gamma) == pytest.approx(0.004, rel=1e-9)
    assert contact_blip(x, P, t, gamma, half_width=0.1) == pytest.approx(0.5, rel=1e-9)
    assert math.isnan(contact_blip(np.array([-0.4, 0.45]), np.ones(2), t, gamma))


def test_run_case_reports_the_blip_of_sod():
    r = run_case(kernel_case("cubic_spline", 1.2, 90))
    assert r["status"] == "completed"
    # N = 90: a smeared contact with a blip of a few percent of p* = 0.303
    assert 0.0 < r["blip"] < 0.1
    assert r["l1"] < 0.03
    streams = run_case(case("colliding_streams", 50, until=0.1))
    assert "blip" not in streams


# --------------------------------------------------------------------------- pairing

def test_displaced_lattice():
    p = pairing_case("wendland_c2", 1.5, n=100)
    x, v, u, m = displaced_lattice(p)
    with sphpy.Simulation("uniform", n=100, eos="ideal", gamma=1.4, kernel="wendland_c2", eta=1.5) as u0:
        assert np.array_equal(m, u0.m) and np.array_equal(u, u0.u)
        shift = (x - u0.x) / 0.01
    assert np.all(v == 0)
    assert 0.0 < np.max(np.abs(shift)) <= 0.01          # 1 % of dx at most
    assert np.array_equal(x, displaced_lattice(p)[0])   # the fixed seed
    assert min_separation(x, 0.01) > 0.98


def test_pairing_measure_on_a_tiny_case():
    # the quartic (M5) pairs at h/dx = 2.4 within t = 0.5, the cubic spline does not
    quartic = run_pairing(pairing_case("quartic", 2.4, until=0.5))
    cubic = run_pairing(pairing_case("cubic_spline", 2.4, until=0.5))
    assert quartic["status"] == cubic["status"] == "completed"
    assert quartic["paired"] and quartic["min_sep"] < PAIRING_THRESHOLD
    assert 0.0 < quartic["t_min"] <= 0.5
    assert not cubic["paired"] and cubic["min_sep"] > 0.97
    assert cubic["final_sep"] >= cubic["min_sep"]
    summary = pairing_summary([quartic, cubic], dict(n=200, until=0.5))
    assert summary["first_pairing_eta"] == {"quartic": 2.4, "cubic_spline": None}
    assert summary["min_sep"]["cubic_spline"]["2.4"] == cubic["min_sep"]


# --------------------------------------------------------------------------- the rule

def test_recommended_eta_skips_pairing_and_unstable_etas():
    grid = dict(kernels=["k"], etas=[1.0, 1.1, 1.2, 1.3], ns=[450, 1800], masses=["lattice", "spacing"])
    l1 = {1.0: 3e-3, 1.1: 1e-3, 1.2: 2e-3, 1.3: 2.5e-3}
    rows = [dict(kernel="k", eta=eta, n=n, mass=mass, status="completed", cls=STABLE,
                 l1=l1[eta] * (4 if n == 450 else 1))
            for eta in grid["etas"] for n in grid["ns"] for mass in grid["masses"]]
    pairing = dict(paired={"k": {"1": False, "1.1": True, "1.2": False, "1.3": False}})
    assert recommend_eta(rows, pairing, grid) == {"k": 1.2}
    for r in rows:
        if r["eta"] == 1.2 and r["n"] == 1800 and r["mass"] == "spacing":
            r["cls"] = OSCILLATING
    rec, best = recommend_eta(rows, pairing, grid, with_best=True)
    assert rec == {"k": 1.3} and best == ("k", 1.3)


def test_lattice_bias_table():
    table = lattice_bias_table()
    assert table["etas"] == [1.0, 1.2, 1.3, 1.5, 2.0]
    assert set(table["one_plus_b"]) == set(twin.KERNELS)
    assert round(table["one_plus_b"]["cubic_spline"]["1.3"], 10) == 1.0034014831   # section 18
    assert table["one_plus_b"]["cubic_spline"]["1"] == pytest.approx(1.0, abs=1e-15)
    assert table["c_engine_max_rel_diff"] < 1e-14


# --------------------------------------------------------------------------- the switch study

def test_sod_switch_table_rows():
    """scripts/switch_study.py's table at a small N: one row per integrator x
    viscosity, the fixed-alpha rk2 row the plain Sod run's L1."""
    rows = sod_switch_table(ns=(90,), rounds=2)
    assert [(r["integrator"], r["viscosity"]) for r in rows] == [
        (i, v) for i in ("euler", "rk2", "leapfrog") for v in ("fixed", "mm97", "cd10")]
    assert all(r["status"] == "completed" and math.isfinite(r["blip"]) for r in rows)
    plain = run_case(case("shock_tube", 90, gamma=1.4, eta=1.2))
    assert rows[3]["l1"] == plain["l1"]  # rk2, fixed: the same run


def test_wave_amplitude_projects_on_the_mode():
    x = np.linspace(-0.5, 0.5, 128, endpoint=False)
    k = 2 * np.pi
    v = 3e-4 * np.sin(k * x + 0.7) + 1e-4 * np.sin(3 * k * x)  # another mode: not counted
    assert wave_amplitude(x, v, 1.0) == pytest.approx(3e-4, rel=1e-12)


@pytest.mark.slow
def test_best_configuration_search_small():
    result = best_configuration_search(ns=(90, 180), kernels=("cubic_spline", "wendland_c2"),
                                               etas=(1.0, 1.2), masses=("lattice",),
                                               viscosities=("fixed", "cd10"), keep=2, rounds=1)
    # wendland_c2 at eta 1.0 is left out only if eta <= sigma w(0); every other cell is a row
    assert 6 <= len(result["first"]) <= 8
    l1 = [r["l1_180"] for r in result["best"]]
    assert len(result["best"]) == 4 and l1 == sorted(l1)
