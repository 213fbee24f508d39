"""The classification of a run (stable, oscillating, failed) and the diagnostics it measures.

Classification (`classify`): a completed run is checked against these rules, all measured by code,
never by eye:

    failed       the engine raised a NumericalError (non-finite value, negative internal energy,
                 non-positive density, h solve not converged, particle out of the box, timestep
                 below dt_min or the step limit reached);
    oscillating  the run completed but at least one of
                 X  particles changed order (order_changes > 0: in 1D the exact flow never lets
                    particles pass each other);
                 E  ideal gas only: the largest relative total-energy error
                    max_n |E(t_n) - E(0)| / |E(0)| over all steps n exceeds `ENERGY_TOL` (the
                    scheme conserves energy up to the time-integration error);
                 M  the density is not monotone where the exact solution is: the excess total
                    variation (TV(rho_SPH) - TV(rho_exact)) / TV(rho_exact),
                    TV(f) = sum_i |f_{i+1} - f_i| over the particles inside the comparison window
                    (in position order, the exact solution sampled at the same positions),
                    exceeds `TV_TOL`;
    stable       otherwise.

Exact solutions (`exact_state`): Sod from `sphpy.exact.sod`; colliding streams from
`sphpy.exact.colliding_streams` in the centre and, next to each wall, the rarefaction the wall sends
in (ideal gas: `sphpy.exact.riemann` of the gas against its mirror image; isothermal: the
isothermal fan, see `_isothermal_wall`), valid until the wall rarefaction meets the shock.

The comparison window is the open interval |x| < WINDOW * L (Sod, L = 1: -0.4 < x < 0.4, the
window of the work-precision study).
"""

from __future__ import annotations

import math

import numpy as np

from .. import exact

#: Relative total-energy error above which a completed ideal-gas run is flagged (E).
#: 1e-2: rk2 at the default cfl = 0.25 stays below 1e-4 on the shock tube and
#: the streams; a 1 % drift means the step no longer resolves the dynamics.
ENERGY_TOL = 1e-2
#: Excess total variation of the density above which a run is flagged (M).
#: 0.2: twice the largest value of the report's default runs (rk2, cfl 0.25,
#: alpha 1, beta 2) over every N here: 0.10, the streams' central
#: "wall-heating" dip; Sod has 0.03-0.04 (the smeared shock and contact).
#: A deep single dip (the streams at alpha = 5) can exceed it too: the rule
#: measures non-monotonicity, of which ringing is the common kind.
TV_TOL = 0.2
#: Half-width of the comparison window as a fraction of the box width.
WINDOW = 0.4
#: Half-width of the neighbourhood of Sod's contact over which the pressure
#: blip max |P - p*| is measured (`contact_blip`); at N = 450 and gamma = 1.4
#: that is about 17 particle spacings on the left of the contact (rho* = 0.426)
#: and 10 on its right (0.266), wider than the contact's smearing.
BLIP_HALF_WIDTH = 0.05


STABLE, OSCILLATING, FAILED = "stable", "oscillating", "failed"
CLASSES = (STABLE, OSCILLATING, FAILED)


def stream_speed(c):
    """v0 of the colliding-streams scene: the upstream sound speed."""
    return math.sqrt(c["gamma"]) if c["eos"] == "ideal" else c["cs"]


def _isothermal_wall(xi, v0, cs, rho0):
    """Isothermal gas leaving a wall at speed v0, seen at xi = (distance from the
    wall)/t.  The C- invariant v - cs ln rho is constant across the fan, the fan
    has v + cs = xi, and the gas at the wall is at rest:
    rho_wall = rho0 exp(-v0/cs) for xi < cs; fan for cs < xi < v0 + cs.
    Returns (rho, |v|) (|v| towards the centre)."""
    v = np.clip(xi - cs, 0.0, v0)
    return rho0 * np.exp((v - v0) / cs), v


def exact_state(c, x, t):
    """Exact rho, v, u, P at positions x and time t for a case's scene."""
    x = np.asarray(x, dtype=float)
    if c["scene"] == "shock_tube":
        if c["eos"] != "ideal":
            raise ValueError("the exact shock tube is for the ideal gas only")
        s = exact.sod(x, t, c["gamma"])
        return dict(rho=s.rho, v=s.v, u=s.u, P=s.P)
    if c["scene"] == "uniform":
        P = 1.0 if c["eos"] == "ideal" else c["cs"] ** 2
        u = 1.0 / (c["gamma"] - 1.0)
        return dict(rho=np.ones_like(x), v=np.zeros_like(x), u=np.full_like(x, u), P=np.full_like(x, P))
    if c["scene"] != "colliding_streams":
        raise ValueError(f"no exact solution for scene {c['scene']!r}")
    v0, half = stream_speed(c), 0.5 * c["width"]
    ideal = c["eos"] == "ideal"
    u0 = 1.0 / (c["gamma"] - 1.0)
    P0 = 1.0 if ideal else c["cs"] ** 2
    s = exact.colliding_streams(x, t, 1.0, v0, P0, gamma=c["gamma"] if ideal else None, u0=u0)
    rho, v, u, P = s.rho.copy(), s.v.copy(), s.u.copy(), s.P.copy()
    if t > 0.0:
        reach = s.wall_signal_speed * t
        for side in (-1.0, 1.0):
            near = side * x > half - reach
            if not np.any(near):
                continue
            dist = half - side * x[near]           # distance from the wall
            if ideal:
                # the gas (moving away from the wall at v0) against its mirror image
                w = exact.riemann(dist, t, (1.0, -v0, P0), (1.0, v0, P0), c["gamma"])
                rho[near], v[near], u[near], P[near] = w.rho, -side * w.v, w.u, w.P
            else:
                r, speed = _isothermal_wall(dist / t, v0, c["cs"], 1.0)
                rho[near], v[near], P[near] = r, -side * speed, c["cs"] ** 2 * r
    return dict(rho=rho, v=v, u=u, P=P)


def exact_valid(c, t):
    """True while the exact solution in the box is the one `exact_state`
    gives: Sod until its outer waves reach the walls, the streams while the
    wall rarefactions have not met the central shocks."""
    if c["scene"] == "shock_tube":
        s = exact.sod(np.zeros(1), t, c["gamma"])
        half = 0.5 * c["width"]
        return s.position(s.left_head_speed) > -half and s.position(s.right_head_speed) < half
    if c["scene"] != "colliding_streams":
        return True
    s = exact.colliding_streams(np.zeros(1), t, 1.0, stream_speed(c),
                                1.0 if c["eos"] == "ideal" else c["cs"] ** 2,
                                gamma=c["gamma"] if c["eos"] == "ideal" else None)
    return s.shock_speed * t < 0.5 * c["width"] - s.wall_signal_speed * t


def window_mask(c, x):
    return exact.window(x, -WINDOW * c["width"], WINDOW * c["width"])


def contact_blip(x, P, t, gamma, half_width=None):
    """The pressure blip at Sod's contact: max |P - p*| over the particles with
    |x - x_contact(t)| < half_width (`BLIP_HALF_WIDTH`); p* and x_contact from the
    exact Riemann solution.  The exact pressure is p* on both sides of the
    contact, so any departure there is the scheme's own (the "blip" of SPH at a
    contact discontinuity, which the conductivity alpha_u smooths).  nan if no
    particle is that close."""
    half_width = BLIP_HALF_WIDTH if half_width is None else half_width
    x, P = np.asarray(x, float), np.asarray(P, float)
    s = exact.sod(x, t, gamma)
    near = np.abs(x - s.contact_position) < half_width
    if not np.any(near):
        return math.nan
    return float(np.max(np.abs(P[near] - s.p_star)))


def excess_tv(rho, rho_exact):
    """(TV(rho) - TV(rho_exact)) / TV(rho_exact), TV = sum |differences|."""
    tv_exact = float(np.sum(np.abs(np.diff(rho_exact))))
    tv = float(np.sum(np.abs(np.diff(rho))))
    return (tv - tv_exact) / tv_exact if tv_exact > 0 else tv


def classify(r):
    """(class, flags) of a run result by the rules of the module header.
    flags: for a failed run the failing quantity; otherwise the letters of the
    checks that fired (X order change, E energy error, M non-monotone)."""
    if r["status"] != "completed":
        err = r.get("error") or {}
        return FAILED, str(err.get("quantity") or err.get("cls") or "?")
    flags = ""
    if r["order_changes"] > 0:
        flags += "X"
    if r["case"]["eos"] == "ideal" and r["energy_error"] > ENERGY_TOL:
        flags += "E"
    if r.get("tv_excess", 0.0) > TV_TOL:
        flags += "M"
    return (OSCILLATING if flags else STABLE), flags
