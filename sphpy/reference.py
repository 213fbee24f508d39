"""Pure-numpy reference engine: the same equations as the C engine, written independently.

This module is the twin that cross-checks csrc/. It is written from docs/physics.md
(sections 2-18, the physics specification), never from the C sources, so that agreement between
the two engines (to ~1e-12 relative after one step) is evidence that both are right.

What it computes (1D, equal or unequal masses, box [-L/2, L/2]: reflective walls or periodic)
----------------------------------------------------------------------------------------------
Equations follow D. J. Price, "Smoothed particle hydrodynamics and magnetohydrodynamics",
J. Comput. Phys. 231 (2012) 759-794 (arXiv:1012.1885), in its 1D form; "P12" below. The
equation numbers could not be checked against the printed paper while writing this file, so
each formula is cited by the P12 topic it comes from and written out in full here; the
formulas written out are the specification.

* Kernels (docs/physics.md section 3; P12 sect. 2), each a shape w(q) of compact support
  q < R with its 1D normalisation sigma, registered in KERNELS by name:
      W(x, h) = (sigma/h) w(q),  q = |x|/h,
      dW/dx = sign(x) (sigma/h^2) w'(q),     dW/dh = -(sigma/h^2) (w(q) + q w'(q)).
  With (y)_+ = max(y, 0) and r = q/2 (section 3.2 gives w' and w'' too, both implemented):
      cubic_spline (M4)  R = 2,   sigma = 2/3,    1 - 3/2 q^2 + 3/4 q^3 (q < 1); 1/4 (2-q)^3 (q < 2)
      quartic (M5)       R = 5/2, sigma = 1/24,   (5/2-q)_+^4 - 5 (3/2-q)_+^4 + 10 (1/2-q)_+^4
      quintic (M6)       R = 3,   sigma = 1/120,  (3-q)_+^5 - 6 (2-q)_+^5 + 15 (1-q)_+^5
      wendland_c2        R = 2,   sigma = 5/8,    (1-r)_+^3 (1 + 3r)
      wendland_c4        R = 2,   sigma = 3/4,    (1-r)_+^5 (1 + 5r + 8r^2)
      wendland_c6        R = 2,   sigma = 55/64,  (1-r)_+^7 (1 + 7r + 19r^2 + 21r^3)
  Every w, w', w'' is exactly 0 at and beyond q = R.
* Density sum (P12 density estimate, evaluated with the particle's own h):
      rho_a = sum_b m_b W(x_ab, h_a),  self term and ghosts included.
* Smoothing length (P12 h-rho relation, 1D; sections 4.3-4.5): h_a = eta m_a / rho_a(h_a),
  solved per particle by safeguarded Newton-Raphson on f(h) = rho(h) - eta m/h,
  f'(h) = sum_b m_b dW/dh + eta m/h^2, in the bracket (0, h_cap] (R the kernel's support; walls:
  h_cap = L/R, R h <= L reaches at most one mirror image per wall; periodic: h_cap = L/(2R),
  R h <= L/2, so no particle meets itself or both a particle and its image); a root beyond
  h_cap is a ConvergenceError. A fixed h must lie in (0, h_cap]. eta <= sigma w(0) is refused.
* grad-h term (P12 Omega):  Omega_a = 1 + (h_a/rho_a) sum_b m_b dW(x_ab, h_a)/dh
  (Omega = 1 for a fixed smoothing length).
* Equation of state: isothermal P = cs^2 rho, c = cs; ideal gas P = (gamma-1) rho u,
  c = sqrt(gamma P/rho).
* Momentum equation with grad-h terms (P12 variable-h equations of motion) plus the
  signal-velocity artificial viscosity (P12 shock-capturing dissipation), with
  x_ab = x_a - x_b, v_ab = v_a - v_b, rhat_ab = sign(x_ab), rhobar = (rho_a + rho_b)/2,
  W'_ab(h) = dW/dx at x_ab and Wbar'_ab = (W'_ab(h_a) + W'_ab(h_b))/2:
      dv_a/dt = - sum_b m_b [P_a/(Omega_a rho_a^2) W'_ab(h_a) + P_b/(Omega_b rho_b^2) W'_ab(h_b)]
                + sum_b m_b alpha v_sig (v_ab rhat_ab)/rhobar Wbar'_ab
  the viscous term only for approaching pairs (v_ab rhat_ab < 0), with
      v_sig = (c_a + c_b)/2 - (beta/2) v_ab rhat_ab.
* Energy equation (ideal gas only; P12 thermal energy equation with the viscous heating and
  the artificial conductivity of the same dissipation section):
      du_a/dt = P_a/(Omega_a rho_a^2) sum_b m_b v_ab W'_ab(h_a)
                - sum_b m_b alpha v_sig (v_ab rhat_ab)^2/(2 rhobar) rhat_ab Wbar'_ab   (approaching)
                + sum_b m_b alpha_u v_sig_u (u_a - u_b)/rhobar rhat_ab Wbar'_ab        (every pair)
      v_sig_u = sqrt(|P_a - P_b|/rhobar).   Isothermal: du/dt = 0 exactly, u carried unchanged.
* Viscosity switches (sections 7.2-7.4, 11.4): `viscosity` "fixed" (one alpha), "mm97" (J. P.
  Morris & J. J. Monaghan, J. Comput. Phys. 136 (1997) 41, with the source of S. Rosswog et al.,
  A&A 360 (2000) 171) or "cd10" (L. Cullen & W. Dehnen, MNRAS 408 (2010) 669, eqs. 13-16 in 1D).
  Under a switch alpha_a is state in [alpha_min, alpha_max], the pairs use
  alpha_ab = (alpha_a + alpha_b)/2, and with (div v)_a = -(1/(Omega_a rho_a)) sum_b m_b v_ab W'_ab(h_a):
      mm97: d alpha/dt = -(alpha - alpha_min) 0.1 c/h + max(-div v, 0)(alpha_max - alpha);
      cd10: A = max(-(div a - (div v)^2), 0) (div a as div v with the accelerations),
            vsig_a = max(c_a, max_b [(c_a + c_b)/2 - min(0, v_ab rhat_ab)]), H = R h,
            target = max(alpha_max H^2 A/(vsig^2 + H^2 A), alpha_min),
            d alpha/dt = (target - alpha) 0.1 vsig/H where alpha > target, else 0,
            and alpha raised to the target at the end of every step.
  Every update of alpha is clamped into [alpha_min, alpha_max].
* Scenes and masses (sections 14, 18, 18.1): the lattice x_i = (i + 1/2) dx - L/2 (two
  lattices for the shock tube and every Riemann problem: riemann, toro1-5 of E. F. Toro's table
  4.1, leblanc) with m = rho0 dx / (1 + b); shu_osher and sound_wave place equal masses by the
  cumulative mass; blast_wave and noh are lattices (SCENE_DEFAULTS: each scene's row of 14.6). mass = "lattice" (the default):
  1 + b = lattice_sum(kernel, s) = (sigma/s) sum_k w(|k|/s) over all integers k, the kernel
  sum of the infinite lattice at h = s dx in units of m/dx; for a variable h,
  s = lattice_ratio(kernel, eta), the root of s (1 + b(s)) = eta (the lattice fixed point of
  the h solve, the same for every state), and for a fixed h, s = h/dx of each state. The
  kernel sum of every uniform state is then its nominal density. mass = "spacing": 1 + b = 1
  (the original's m = rho0 dx; densities come out 1 + b too high, section 18).
* Timestep: dt = cfl min_a min(sqrt(h_a/|dv_a/dt|), h_a/c_a), at the start of the step.
* Integrators (section 11), y = (x, v, u), dx/dt = v: euler y += dt f(y); rk2 (midpoint)
  y_{n+1} = y_n + dt f(y_n + dt/2 f(y_n)); leapfrog (kick-drift-kick with a predicted v, u;
  section 11.3)
      v* = v_n + (dt/2) a_n,  u* = u_n + (dt/2) (du/dt)_n;   x_{n+1} = x_n + dt v*;
      a_{n+1}, (du/dt)_{n+1} at (x_{n+1}, v* + (dt/2) a_n, u* + (dt/2) (du/dt)_n);
      v_{n+1} = v* + (dt/2) a_{n+1},  u_{n+1} = u* + (dt/2) (du/dt)_{n+1}
  (u kicked only for the ideal gas), the final state checked like an evaluated one.

Numerics
--------
* Boundaries (section 12), both built in one place (Engine._ghosts): walls: mirror ghosts
  x' = -L - x (left) or L - x (right), v' = -v; periodic: images x' = x - L (beyond the left
  end, of the rightmost particles) or x + L (beyond the right end, of the leftmost), v' = v.
  Every other field is copied; images are made for each real particle within R max(h) of an
  end. Since h <= h_cap is enforced, a single image per end covers every kernel support. In
  the periodic box x is wrapped into [-L/2, L/2) after every update (once), and the arrays are
  rotated by (wraps at the right end) - (wraps at the left end) before the sort, so that
  crossing the seam is no order change.
* Neighbours: particles are kept sorted by x (stable re-sort after every update of y, counting
  the inversions removed), so each particle's neighbours form a contiguous window of the sorted
  real+ghost positions, found with np.searchsorted. Pairs are stored flat (CSR-like: one entry
  per (a, b) pair, no N x N matrices and no padding) and reduced with np.bincount.
  Density: the window |x_ab| <= R h_a. Forces: every pair with |x_ab| < R max(h_a, h_b); the
  window for that is found with running maxima of x_b + R h_b (from the left) and running minima
  of x_b - R h_b (from the right), so the pair set is symmetric and momentum is conserved to
  round-off. Pairs outside the support contribute exactly zero, so neither the choice of extra
  ghosts nor the window's slack changes a result.
"""

import math
import warnings
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .errors import ConvergenceError, InvalidParameterError, NumericalError, TimestepError

__all__ = ["Kernel", "KERNELS", "SCENES", "EOS_NAMES", "INTEGRATORS", "CFL_STABLE", "MASS_RULES",
           "BOUNDARIES", "SCENE_BOUNDARY", "SCENE_DEFAULTS", "VISCOSITIES", "scene", "lattice_sum", "lattice_ratio", "dump_times",
           "Engine", "count_inversions"]


# --------------------------------------------------------------------------------------------
# Kernels
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Kernel:
    """A smoothing kernel W(x, h) = (sigma/h) w(|x|/h) with compact support `support` * h.

    `w(q)`, `dwdq(q)` and `d2wdq2(q)` are the dimensionless shape and its first two
    derivatives (arrays in, arrays out, exactly zero for q >= support); the methods give the
    dimensional W, dW/dx, dW/dh (docs/physics.md section 3.1).
    """

    name: str
    support: float
    sigma: float
    w: Callable
    dwdq: Callable
    doc: str = ""
    d2wdq2: Callable = None

    def W(self, x, h):
        """W(x, h) = (sigma/h) w(q)."""
        q = np.abs(x) / h
        return self.sigma / h * self.w(q)

    def dWdq(self, x, h):
        """dW/dq = (sigma/h) w'(q) at q = |x|/h."""
        q = np.abs(x) / h
        return self.sigma / h * self.dwdq(q)

    def dWdx(self, x, h):
        """dW/dx = sign(x) (sigma/h^2) w'(q): the gradient with respect to x_a for x = x_ab."""
        q = np.abs(x) / h
        return np.sign(x) * (self.sigma / (h * h)) * self.dwdq(q)

    def dWdh(self, x, h):
        """dW/dh = -(sigma/h^2) (w(q) + q w'(q))."""
        q = np.abs(x) / h
        return -(self.sigma / (h * h)) * (self.w(q) + q * self.dwdq(q))


# The shapes of docs/physics.md section 3.2, written from its table and its list of
# derivatives. (y)_+ = max(y, 0) makes every truncated power, and so every shape and
# derivative, exactly +0.0 at and beyond the support (the derivatives are arranged so that
# no -0.0 appears there). Powers are written as products, not with **.

def _pos(y):
    return np.maximum(y, 0.0)


def _cubic_w(q):
    q = np.minimum(np.asarray(q, dtype=float), 2.0)   # (no overflow far beyond the support)
    t = 2.0 - q
    return np.where(q < 1.0, 1.0 - 1.5 * q * q + 0.75 * q * q * q,
                    np.where(q < 2.0, 0.25 * t * t * t, 0.0))


def _cubic_dwdq(q):
    q = np.minimum(np.asarray(q, dtype=float), 2.0)
    t = 2.0 - q
    return np.where(q < 1.0, -3.0 * q + 2.25 * q * q,
                    np.where(q < 2.0, -0.75 * t * t, 0.0))


def _cubic_d2wdq2(q):
    q = np.minimum(np.asarray(q, dtype=float), 2.0)
    return np.where(q < 1.0, -3.0 + 4.5 * q, np.where(q < 2.0, 1.5 * (2.0 - q), 0.0))


def _quartic_abc(q):
    q = np.asarray(q, dtype=float)
    return _pos(2.5 - q), _pos(1.5 - q), _pos(0.5 - q)


def _quartic_w(q):
    """M5: (5/2 - q)_+^4 - 5 (3/2 - q)_+^4 + 10 (1/2 - q)_+^4."""
    a, b, c = _quartic_abc(q)
    a2, b2, c2 = a * a, b * b, c * c
    return a2 * a2 - 5.0 * (b2 * b2) + 10.0 * (c2 * c2)


def _quartic_dwdq(q):
    """M5: w' = -4 (a^3 - 5 b^3 + 10 c^3), written 4 ((5 b^3 - a^3) - 10 c^3)."""
    a, b, c = _quartic_abc(q)
    return 4.0 * ((5.0 * (b * b * b) - a * a * a) - 10.0 * (c * c * c))


def _quartic_d2wdq2(q):
    """M5: w'' = 12 (a^2 - 5 b^2 + 10 c^2)."""
    a, b, c = _quartic_abc(q)
    return 12.0 * (a * a - 5.0 * (b * b) + 10.0 * (c * c))


def _quintic_abc(q):
    q = np.asarray(q, dtype=float)
    return _pos(3.0 - q), _pos(2.0 - q), _pos(1.0 - q)


def _quintic_w(q):
    """M6: (3 - q)_+^5 - 6 (2 - q)_+^5 + 15 (1 - q)_+^5."""
    a, b, c = _quintic_abc(q)
    a2, b2, c2 = a * a, b * b, c * c
    return a2 * a2 * a - 6.0 * (b2 * b2 * b) + 15.0 * (c2 * c2 * c)


def _quintic_dwdq(q):
    """M6: w' = -5 (a^4 - 6 b^4 + 15 c^4), written 5 ((6 b^4 - a^4) - 15 c^4)."""
    a, b, c = _quintic_abc(q)
    a2, b2, c2 = a * a, b * b, c * c
    return 5.0 * ((6.0 * (b2 * b2) - a2 * a2) - 15.0 * (c2 * c2))


def _quintic_d2wdq2(q):
    """M6: w'' = 20 (a^3 - 6 b^3 + 15 c^3)."""
    a, b, c = _quintic_abc(q)
    return 20.0 * (a * a * a - 6.0 * (b * b * b) + 15.0 * (c * c * c))


def _wendland_rt(q):
    """r = q/2 and t = (1 - r)_+ of the Wendland kernels (support q < 2). r is clipped to 1,
    which changes nothing inside the support and keeps the polynomial factors finite far
    beyond it (t = 0 there, so every value is 0, never 0 * inf)."""
    r = np.minimum(0.5 * np.asarray(q, dtype=float), 1.0)
    return r, 1.0 - r


def _inside(q, value):
    """value where q < 2 (the Wendland support), +0.0 from q = 2 on (no -0.0 there)."""
    return np.where(np.asarray(q) < 2.0, value, 0.0)


def _wendland_c2_w(q):
    """(1 - r)_+^3 (1 + 3 r)."""
    r, t = _wendland_rt(q)
    return t * t * t * (1.0 + 3.0 * r)


def _wendland_c2_dwdq(q):
    """w' = -6 r (1 - r)^2."""
    r, t = _wendland_rt(q)
    return _inside(q, -6.0 * r * (t * t))


def _wendland_c2_d2wdq2(q):
    """w'' = -3 (1 - r)(1 - 3 r)."""
    r, t = _wendland_rt(q)
    return _inside(q, -3.0 * t * (1.0 - 3.0 * r))


def _wendland_c4_w(q):
    """(1 - r)_+^5 (1 + 5 r + 8 r^2)."""
    r, t = _wendland_rt(q)
    t2 = t * t
    return t2 * t2 * t * (1.0 + r * (5.0 + 8.0 * r))


def _wendland_c4_dwdq(q):
    """w' = -7 r (1 + 4 r)(1 - r)^4."""
    r, t = _wendland_rt(q)
    t2 = t * t
    return _inside(q, -7.0 * r * (1.0 + 4.0 * r) * (t2 * t2))


def _wendland_c4_d2wdq2(q):
    """w'' = -(7/2)(1 - r)^3 (1 + 3 r - 24 r^2)."""
    r, t = _wendland_rt(q)
    return _inside(q, -3.5 * (t * t * t) * (1.0 + r * (3.0 - 24.0 * r)))


def _wendland_c6_w(q):
    """(1 - r)_+^7 (1 + 7 r + 19 r^2 + 21 r^3)."""
    r, t = _wendland_rt(q)
    t2 = t * t
    return t2 * t2 * t2 * t * (1.0 + r * (7.0 + r * (19.0 + 21.0 * r)))


def _wendland_c6_dwdq(q):
    """w' = -3 r (1 - r)^6 (3 + 18 r + 35 r^2)."""
    r, t = _wendland_rt(q)
    t2 = t * t
    return _inside(q, -3.0 * r * (t2 * t2 * t2) * (3.0 + r * (18.0 + 35.0 * r)))


def _wendland_c6_d2wdq2(q):
    """w'' = -(3/2)(1 - r)^5 (3 + 15 r - 39 r^2 - 315 r^3)."""
    r, t = _wendland_rt(q)
    t2 = t * t
    return _inside(q, -1.5 * (t2 * t2 * t) * (3.0 + r * (15.0 + r * (-39.0 - 315.0 * r))))


KERNELS = {
    "cubic_spline": Kernel(
        name="cubic_spline", support=2.0, sigma=2.0 / 3.0, w=_cubic_w, dwdq=_cubic_dwdq,
        d2wdq2=_cubic_d2wdq2,
        doc="M4 cubic spline (Monaghan & Lattanzio 1985), 1D normalisation 2/3, support 2h."),
    "quartic": Kernel(
        name="quartic", support=2.5, sigma=1.0 / 24.0, w=_quartic_w, dwdq=_quartic_dwdq,
        d2wdq2=_quartic_d2wdq2,
        doc="M5 quartic B-spline (Schoenberg 1946), 1D normalisation 1/24, support 2.5h."),
    "quintic": Kernel(
        name="quintic", support=3.0, sigma=1.0 / 120.0, w=_quintic_w, dwdq=_quintic_dwdq,
        d2wdq2=_quintic_d2wdq2,
        doc="M6 quintic B-spline (Schoenberg 1946), 1D normalisation 1/120, support 3h."),
    "wendland_c2": Kernel(
        name="wendland_c2", support=2.0, sigma=5.0 / 8.0, w=_wendland_c2_w,
        dwdq=_wendland_c2_dwdq, d2wdq2=_wendland_c2_d2wdq2,
        doc="Wendland C2 (Wendland 1995; Dehnen & Aly 2012, 1D), normalisation 5/8, support 2h."),
    "wendland_c4": Kernel(
        name="wendland_c4", support=2.0, sigma=3.0 / 4.0, w=_wendland_c4_w,
        dwdq=_wendland_c4_dwdq, d2wdq2=_wendland_c4_d2wdq2,
        doc="Wendland C4 (Wendland 1995; Dehnen & Aly 2012, 1D), normalisation 3/4, support 2h."),
    "wendland_c6": Kernel(
        name="wendland_c6", support=2.0, sigma=55.0 / 64.0, w=_wendland_c6_w,
        dwdq=_wendland_c6_dwdq, d2wdq2=_wendland_c6_d2wdq2,
        doc="Wendland C6 (Wendland 1995; Dehnen & Aly 2012, 1D), normalisation 55/64, "
            "support 2h."),
}


def _kernel(kernel):
    """The Kernel called `kernel` (a name), or `kernel` itself if it is a Kernel."""
    if isinstance(kernel, Kernel):
        return kernel
    try:
        return KERNELS[kernel]
    except (KeyError, TypeError):
        raise InvalidParameterError(
            f"unknown kernel {kernel!r} (known: {', '.join(KERNELS)})") from None


# --------------------------------------------------------------------------------------------
# Lattice bias and lattice-consistent masses (docs/physics.md sections 18, 18.1)
# --------------------------------------------------------------------------------------------

def _lattice_g(K, s):
    """g(s) = s (1 + b(s)) = sigma sum_k w(|k|/s) and g'(s) = -(2 sigma/s) sum_k q_k w'(q_k),
    with q_k = k/s for k = 1 ... floor(R s) (the terms beyond the support are 0). The terms are
    added with math.fsum (correctly rounded): the only rounding is that of the terms
    themselves and of the final products."""
    kmax = int(math.floor(K.support * s))
    q = np.arange(1, kmax + 1, dtype=float) / s
    g = K.sigma * (float(K.w(0.0)) + 2.0 * math.fsum(K.w(q).tolist()))
    gp = -2.0 * K.sigma / s * math.fsum((q * K.dwdq(q)).tolist())
    return g, gp


def lattice_sum(kernel, s):
    """1 + b = (sigma/s) sum_k w(|k|/s) over all integers k: the kernel sum of an infinite
    uniform lattice of spacing dx and mass m, in units of m/dx, at h = s dx (section 18.1).
    `kernel` is a name of KERNELS or a Kernel."""
    K = _kernel(kernel)
    s = float(s)
    if not (math.isfinite(s) and s > 0.0):
        raise InvalidParameterError(
            f"invalid lattice ratio s = h/dx = {s!r}: must be finite and > 0")
    return _lattice_g(K, s)[0] / s


def lattice_ratio(kernel, eta):
    """The root s = h/dx of s (1 + b(s)) = eta: the fixed point of the h solve (4.3) on an
    infinite uniform lattice (section 18.1). It exists, and is unique, exactly when
    eta > sigma w(0); otherwise InvalidParameterError.

    g(s) = s (1 + b(s)) = sigma sum_k w(|k|/s) is continuous and non-decreasing, equal to
    sigma w(0) for s <= 1/R and strictly increasing beyond, so [1/R, hi] with g(hi) >= eta
    (hi found by doubling) brackets the root; Newton's method, safeguarded by bisection inside
    that bracket, then converges until a step moves s by at most 2 ulps (or the bracket
    closes to adjacent floats).
    """
    K = _kernel(kernel)
    eta = float(eta)
    eta_min = K.sigma * float(K.w(0.0))
    if not (math.isfinite(eta) and eta > eta_min):
        raise InvalidParameterError(
            f"invalid eta={eta!r}: must be finite and exceed {eta_min!r} (sigma w(0) of the "
            f"{K.name} kernel), below which s (1 + b(s)) = eta has no root")
    lo = 1.0 / K.support                       # g(lo) = sigma w(0) < eta
    hi = max(2.0 * lo, eta)
    while True:
        g, _ = _lattice_g(K, hi)
        if g >= eta:
            break
        lo, hi = hi, 2.0 * hi
    s = hi
    ulp = np.finfo(float).eps
    # Newton takes ~6 iterations; bisection alone reaches adjacent floats in ~60 + log2(hi/lo)
    for _ in range(400):
        g, gp = _lattice_g(K, s)
        f = g - eta
        if f == 0.0:
            return s
        if f < 0.0:
            lo = s
        else:
            hi = s
        s_new = s - f / gp if gp > 0.0 else math.inf
        # converged: a Newton step of at most 2 ulps (checked before the bracket test, since
        # such a step may round to s itself, which is an end of the bracket)
        if lo <= s_new <= hi and abs(s_new - s) <= 2.0 * ulp * s:
            return s_new
        if not lo < s_new < hi:
            s_new = 0.5 * (lo + hi)
            if not lo < s_new < hi:         # lo and hi are adjacent floats
                return s
        s = s_new
    return s


EOS_NAMES = ("isothermal", "ideal")
INTEGRATORS = ("euler", "rk2", "leapfrog")

#: How alpha is set (docs/physics.md 7.2-7.4): one alpha for every pair, or a per-particle alpha
#: driven by Morris & Monaghan's (1997) or Cullen & Dehnen's (2010) switch.
VISCOSITIES = ("fixed", "mm97", "cd10")
MM97_L = 0.1     # 7.3: tau = h / (l c)
CD10_L = 0.05    # 7.4: tau = H / (2 l vsig)
SCENES = ("uniform", "colliding_streams", "shock_tube", "sound_wave", "riemann", "toro1", "toro2",
          "toro3", "toro4", "toro5", "shu_osher", "blast_wave", "noh", "leblanc")

#: The boundaries (docs/physics.md section 12): reflecting walls by mirror images (12.1) and the
#: periodic box (12.2); and the one each scene names (12.2, last paragraph).
BOUNDARIES = ("walls", "periodic")
SCENE_BOUNDARY = {name: "periodic" if name == "sound_wave" else "walls" for name in SCENES}


def _defaults(width, eos, gamma, end_time, window=None):
    return dict(width=width, eos=eos, gamma=gamma, end_time=end_time, window=window)


#: What each scene declares (docs/physics.md 14.6): box width, boundary, equation of state,
#: gamma, end time, and the window (lo, hi) of its classic domain (None: the whole box).
SCENE_DEFAULTS = {name: dict(boundary=SCENE_BOUNDARY[name], **values) for name, values in {
    "uniform": _defaults(1.0, "isothermal", 5.0 / 3.0, 1.0),
    "colliding_streams": _defaults(1.0, "isothermal", 5.0 / 3.0, 1.0),
    "shock_tube": _defaults(1.0, "isothermal", 5.0 / 3.0, 1.0),
    "sound_wave": _defaults(1.0, "isothermal", 5.0 / 3.0, 1.0),
    "riemann": _defaults(1.0, "ideal", 1.4, 0.2),
    "toro1": _defaults(1.0, "ideal", 1.4, 0.25, (-0.5, 0.5)),
    "toro2": _defaults(1.4, "ideal", 1.4, 0.15, (-0.5, 0.5)),
    "toro3": _defaults(1.0, "ideal", 1.4, 0.012, (-0.5, 0.5)),
    "toro4": _defaults(1.0, "ideal", 1.4, 0.035, (-0.5, 0.5)),
    "toro5": _defaults(3.6, "ideal", 1.4, 0.035, (-0.5, 0.5)),
    "shu_osher": _defaults(29.8, "ideal", 1.4, 1.8, (-5.0, 5.0)),
    "blast_wave": _defaults(1.0, "ideal", 1.4, 0.038),
    "noh": _defaults(2.0, "ideal", 5.0 / 3.0, 0.6, (-0.35, 0.35)),
    "leblanc": _defaults(9.0, "ideal", 5.0 / 3.0, 6.0),
}.items()}

#: The largest adaptive timestep factor of each integrator found stable at every N and scene of
#: the stability map (figures/stability_cfl.png, docs/physics.md section 10); above it the
#: engine warns. docs/physics.md gives no such factor for leapfrog (the map predates it), so
#: no integrator without an entry here warns.
CFL_STABLE = {"euler": 0.05, "rk2": 0.6, "leapfrog": 0.4}


def dump_times(t0, until, interval):
    """The dump times of a run from t0 to `until` after its first dump at t0 (docs/physics.md
    section 16): every `interval` from t0, the last exactly at `until`; none when until == t0.
    The count, ceil((until - t0) / interval (1 - 1e-12)), is checked before it becomes an int.
    """
    span = until - t0
    if span == 0.0:
        return []
    ratio = span / interval * (1.0 - 1e-12)
    if not ratio <= 1e8:   # also NaN
        raise InvalidParameterError(
            f"invalid duration {span!r} and dump interval {interval!r}: more than 100000000 dumps")
    count = max(math.ceil(ratio), 1)
    return [t0 + k * interval for k in range(1, count)] + [until]


# --------------------------------------------------------------------------------------------
# Scenes (docs/physics.md section 14)
# --------------------------------------------------------------------------------------------

MASS_RULES = ("lattice", "spacing")


def _lattice_factor(K, mass, s_variable, smoothing_length, dx):
    """1 + b of a uniform state of spacing dx (section 18.1): 1 for mass = spacing; the b of
    the lattice fixed point s_variable for a variable h; the b of s = h/dx for a fixed h."""
    if mass == "spacing":
        return 1.0
    if smoothing_length is None:
        return lattice_sum(K, s_variable)
    return lattice_sum(K, smoothing_length / dx)


def scene(name, n, width, eos="isothermal", gamma=5.0 / 3.0, cs=1.0, *, kernel="cubic_spline",
          eta=1.3, smoothing_length=None, mass="lattice", amplitude=1e-4, left=None, right=None,
          x0=None):
    """Initial conditions (x, v, u, m), float64 arrays of length n, x sorted, box [-L/2, L/2]
    (docs/physics.md section 14). The boundary a scene runs with is SCENE_BOUNDARY[name], its
    defaults SCENE_DEFAULTS[name] (14.6).

    u is always set as for the ideal gas, u = P/((gamma-1) rho) with the scene's P and rho;
    an isothermal run simply carries it unchanged.

    Masses (sections 14.1, 14.4, 18.1): mass = "spacing" gives m = rho0 dx; mass = "lattice"
    (the default) gives m = rho0 dx / (1 + b), 1 + b = lattice_sum(kernel, s), so that the
    kernel sum of each uniform state is its nominal density. For a variable h
    (smoothing_length None) s = lattice_ratio(kernel, eta), the same for every state; for a
    fixed h each state has s = h/dx of its own spacing dx. kernel, eta and smoothing_length
    are used only for mass = "lattice" (and should be those of the run).

    sound_wave (14.5; periodic): rho = 1 + A sin kx, v = A c sin kx, k = 2 pi/L, A = `amplitude`
    (ignored by the other scenes). riemann (14.7): `left` and `right` states (rho, v, P), the
    diaphragm at `x0` (defaults Sod's states and 0; only this scene takes them); toro1 ... toro5
    (14.8) and leblanc (14.12) are riemann with their states; shock_tube (14.4) is riemann with
    Sod's states and its own N_L rule and warning. shu_osher (14.9), noh (14.10: the colliding
    streams of a cold gas), blast_wave (14.11).
    """
    n = int(n)
    L = float(width)
    if n < 1:
        raise InvalidParameterError(f"scene needs at least one particle, got n={n}")
    if eos not in EOS_NAMES:
        raise InvalidParameterError(f"unknown equation of state {eos!r}")
    if name not in SCENES:
        raise InvalidParameterError(f"unknown scene {name!r} (known: {', '.join(SCENES)})")
    if mass not in MASS_RULES:
        raise InvalidParameterError(f"unknown mass rule {mass!r} (known: {', '.join(MASS_RULES)})")
    for key, value in (("left", left), ("right", right), ("x0", x0)):
        if value is not None and name != "riemann":
            raise InvalidParameterError(
                f"invalid {key}={value!r}: only the riemann scene takes left, right and x0 "
                f"(not {name})")
    s_variable = None
    if mass == "lattice":
        K = _kernel(kernel)
        if smoothing_length is None:
            s_variable = lattice_ratio(K, eta)      # raises for eta <= sigma w(0)
        else:
            smoothing_length = float(smoothing_length)
            if not (math.isfinite(smoothing_length) and smoothing_length > 0.0):
                raise InvalidParameterError(
                    f"invalid smoothing length {smoothing_length!r}: must be finite and > 0")
    else:
        K = None

    def factor(dx):
        """1 + b of a uniform state of spacing dx."""
        return _lattice_factor(K, mass, s_variable, smoothing_length, dx)

    if name in ("uniform", "colliding_streams", "noh", "blast_wave"):
        return _lattice_scene(name, n, L, eos, gamma, cs, factor)
    if name == "sound_wave":
        return _sound_wave(n, L, eos, gamma, cs, float(amplitude), factor(L / n))
    if name == "shu_osher":
        return _shu_osher(n, L, gamma, factor)
    if name == "shock_tube":
        n_left = int(math.floor(8.0 * n / 9.0 + 0.5))   # round half up (not Python's banker's)
        if n % 9 != 0:
            warnings.warn(f"shock_tube: N={n} is not a multiple of 9, so the density ratio "
                          f"is {n_left}/{n - n_left} instead of 8", stacklevel=2)
        return _two_lattices(name, n, L, *SOD, 0.0, gamma, factor, n_left)
    if name == "riemann":
        states = _riemann_states(n, L, SOD[0] if left is None else left,
                                 SOD[1] if right is None else right, 0.0 if x0 is None else x0)
    else:
        states = RIEMANN_STATES[name](gamma)
    x, v, u, m = _two_lattices(name, n, L, *states, gamma, factor)
    if name == "leblanc":      # its states are given by u (14.12): exactly 0.1 and 1e-7
        u = np.where(x < states[2], LEBLANC_U[0], LEBLANC_U[1])
    return x, v, u, m


#: Sod's states (rho, v, P), left and right (14.4, 14.7; Toro's test 1).
SOD = ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1))

#: The states and diaphragm of the scenes built as `riemann` (14.8, 14.12), functions of gamma.
RIEMANN_STATES = {
    "toro1": lambda gamma: (*SOD, 0.0),
    "toro2": lambda gamma: ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4), 0.0),
    "toro3": lambda gamma: ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01), 0.0),
    "toro4": lambda gamma: ((1.0, 0.0, 0.01), (1.0, 0.0, 100.0), 0.0),
    "toro5": lambda gamma: ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950), 0.0),
    "leblanc": lambda gamma: ((1.0, 0.0, (gamma - 1.0) * 1.0 * LEBLANC_U[0]),
                              (1e-3, 0.0, (gamma - 1.0) * 1e-3 * LEBLANC_U[1]), -1.5),
}
LEBLANC_U = (0.1, 1e-7)       # u left and right; P = (gamma - 1) rho u

#: Shu & Osher's (1989) post-shock state (rho, v, P) left of x0 = -4 (14.9).
SHU_OSHER_LEFT = (3.857143, 2.629369, 10.33333)
SHU_OSHER_X0 = -4.0


def _riemann_states(n, L, left, right, x0):
    """The checked (left, right, x0) of the riemann scene (14.7): rho > 0, P >= 0, every value
    finite, -L/2 < x0 < L/2, N >= 2."""
    checked = []
    for key, state in (("left", left), ("right", right)):
        try:
            rho, v, P = (float(value) for value in state)
        except (TypeError, ValueError):
            raise InvalidParameterError(
                f"invalid {key}={state!r}: must be three numbers (rho, v, P)") from None
        if not (all(math.isfinite(value) for value in (rho, v, P)) and rho > 0.0 and P >= 0.0):
            raise InvalidParameterError(
                f"invalid {key}={state!r}: rho must be > 0, P >= 0, every value finite")
        checked.append((rho, v, P))
    try:
        x0 = float(x0)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"invalid x0={x0!r}: must be a real number") from None
    if not -L / 2 < x0 < L / 2:
        raise InvalidParameterError(f"invalid x0={x0!r}: must lie inside the box "
                                    f"(-{L / 2!r}, {L / 2!r})")
    if n < 2:
        raise InvalidParameterError(f"riemann needs at least 2 particles, got n={n}")
    return (*checked, x0)


def _two_lattices(name, n, L, left, right, x0, gamma, factor, n_left=None):
    """The riemann construction (14.7): equal masses on two lattices, [-L/2, x0] and [x0, L/2],
    whose spacings carry the density ratio. N_L = floor(N rho_L l_L / (rho_L l_L + rho_R l_R)
    + 1/2) in 1 ... N - 1 unless given (the shock tube's rule, 14.4); m = rho_L dx_L / (1 + b),
    with a fixed h each side its own b. Warns when the right lattice's density rho_L dx_L / dx_R
    is off rho_R by more than 1e-3 (relative), unless N_L was given."""
    (rho_l, v_l, p_l), (rho_r, v_r, p_r) = left, right
    half = L / 2
    l_left, l_right = x0 + half, half - x0
    warn = n_left is None
    if warn:
        share = n * rho_l * l_left / (rho_l * l_left + rho_r * l_right)
        n_left = min(max(int(math.floor(share + 0.5)), 1), n - 1)
    n_right = n - n_left
    dx_left = l_left / n_left
    x_left = -half + (np.arange(n_left) + 0.5) * l_left / n_left
    x_right = x0 + (np.arange(n_right) + 0.5) * l_right / max(n_right, 1)
    m_left = rho_l * dx_left / factor(dx_left)
    m = np.full(n, m_left)
    u = np.full(n, p_l / ((gamma - 1.0) * rho_l))
    v = np.full(n, v_l)
    if n_right:
        dx_right = l_right / n_right
        m[n_left:] = rho_l * dx_left / factor(dx_right)
        u[n_left:] = p_r / ((gamma - 1.0) * rho_r)
        v[n_left:] = v_r
        rho_lattice = rho_l * dx_left / dx_right
        off = abs(rho_lattice / rho_r - 1.0)
        if warn and off > 1e-3:
            # The C engine's text (csrc/sph_scenes_riemann.c), word for word.
            warnings.warn(f"the right lattice's density {rho_lattice:.6g} differs from rho_R "
                          f"= {rho_r:.6g} by a relative {off:.3g} (N_L = {n_left}, N_R = "
                          f"{n_right}, rounded): more particles bring it closer", stacklevel=3)
    return np.concatenate([x_left, x_right]), v, u, m


def _lattice_scene(name, n, L, eos, gamma, cs, factor):
    """The scenes on the lattice of 14.1 (rho0 = 1): uniform (14.2), colliding_streams (14.3),
    noh (14.10: the colliding streams of a cold gas, v0 = 1, u = 0) and blast_wave (14.11)."""
    dx = L / n
    x = (np.arange(n, dtype=float) + 0.5) * L / n - L / 2
    m = np.full(n, dx) / factor(dx)
    u = np.full(n, 1.0 / (gamma - 1.0))          # P = 1, rho = 1
    v = np.zeros(n)
    if name in ("colliding_streams", "noh"):
        if name == "noh":
            v0, u = 1.0, np.zeros(n)             # cold: P = 0, c = 0 exactly
        else:
            v0 = cs if eos == "isothermal" else math.sqrt(gamma)   # sqrt(gamma P/rho), P/rho = 1
        v = np.where(x < 0.0, v0, np.where(x > 0.0, -v0, 0.0))
    elif name == "blast_wave":
        P = np.where(x < -0.4, 1000.0, np.where(x > 0.4, 100.0, 0.01))
        u = P / ((gamma - 1.0) * 1.0)
    return x, v, u, m


def _shu_osher(n, L, gamma, factor):
    """The shu_osher scene (14.9): equal masses at the x_i where the cumulative mass from -L/2
    reaches (i + 1/2) M_total / N; the left state directly, the sinusoidal right one by Newton's
    method. With a fixed h, b is that of the mean spacing L/N."""
    (rho_l, v_l, p_l), x0, half = SHU_OSHER_LEFT, SHU_OSHER_X0, L / 2
    if not -half < x0:
        raise InvalidParameterError(f"invalid width={L!r}: shu_osher needs x0 = {x0!r} inside "
                                    "the box, a width above 8")
    mass_x0 = rho_l * (x0 + half)
    total = mass_x0 + (half - x0) - 0.04 * (math.cos(5.0 * half) - math.cos(5.0 * x0))
    target = (np.arange(n, dtype=float) + 0.5) * total / n
    left = target <= mass_x0
    x = np.where(left, target / rho_l - half, x0 + (target - mass_x0))
    tol = 1e-15 * L
    active = np.flatnonzero(~left)
    for _ in range(100):
        if active.size == 0:
            break
        xa = x[active]
        mass = mass_x0 + (xa - x0) - 0.04 * (np.cos(5.0 * xa) - math.cos(5.0 * x0))
        step = (mass - target[active]) / (1.0 + 0.2 * np.sin(5.0 * xa))
        x[active] = xa - step
        active = active[~(np.abs(step) < tol)]
    if active.size:
        raise InvalidParameterError("shu_osher: the positions did not converge")
    rho = np.where(left, rho_l, 1.0 + 0.2 * np.sin(5.0 * x))
    P = np.where(left, p_l, 1.0)
    v = np.where(left, v_l, 0.0)
    u = P / ((gamma - 1.0) * rho)
    m = np.full(n, total / n / factor(L / n))
    return x, v, u, m


def _sound_wave(n, L, eos, gamma, cs, A, lattice_factor):
    """The sound_wave scene of docs/physics.md section 14.5 (see `scene`)."""
    if not (math.isfinite(A) and -1.0 < A <= 1.0):
        raise InvalidParameterError(f"invalid amplitude={A!r}: must be finite and in (-1, 1]")
    k = 2.0 * math.pi / L
    dx = L / n
    target = (np.arange(n, dtype=float) + 0.5) * dx          # M(x_i) = (i + 1/2) rho0 dx
    x = target - L / 2                                       # the lattice: the start
    tol = 1e-15 * L
    active = np.arange(n)
    for _ in range(100):
        xa = x[active]
        mass_left = (xa + L / 2) - (A / k) * (np.cos(k * xa) + 1.0)   # M(x) / rho0
        step = (mass_left - target[active]) / (1.0 + A * np.sin(k * xa))
        x[active] = xa - step
        active = active[~(np.abs(step) < tol)]
        if active.size == 0:
            break
    else:
        raise InvalidParameterError(
            f"sound_wave: the positions did not converge for amplitude={A!r}")
    sin_kx = np.sin(k * x)
    c = math.sqrt(gamma) if eos == "ideal" else cs           # sqrt(gamma P0/rho0), P0 = rho0 = 1
    v = A * c * sin_kx
    if eos == "ideal":
        P = 1.0 + gamma * A * sin_kx
        rho = 1.0 + A * sin_kx
        u = P / ((gamma - 1.0) * rho)
    else:
        u = np.full(n, 1.0 / (gamma - 1.0))                  # P0 / ((gamma-1) rho0), carried
    m = np.full(n, dx / lattice_factor)                      # rho0 dx / (1 + b)
    return x, v, u, m


# --------------------------------------------------------------------------------------------
# Helpers
# --------------------------------------------------------------------------------------------

def _window_pairs(lo, hi):
    """Flat (a, b) pairs for the windows b in [lo[a], hi[a]) (CSR expansion)."""
    counts = hi - lo
    a = np.repeat(np.arange(lo.size), counts)
    start = np.cumsum(counts) - counts
    b = np.arange(a.size) + np.repeat(lo - start, counts)
    return a, b


def count_inversions(p):
    """Number of pairs i < j with p[i] > p[j], for a permutation p of 0..n-1.

    Used for `order_changes`: with p the stable argsort of the positions, this is the number of
    inversions the sort removes. Inversions can only occur inside the blocks where the prefix
    maximum of p runs ahead of the index, so only those elements are counted, by a vectorised
    bottom-up merge count (O(m log^2 m) for m displaced elements).
    """
    p = np.asarray(p, dtype=np.int64)
    n = p.size
    if n < 2:
        return 0
    block_end = np.maximum.accumulate(p) == np.arange(n)
    single = block_end & np.concatenate(([True], block_end[:-1]))
    s = p[~single]
    m = s.size
    if m == 0:
        return 0
    r = np.empty(m, dtype=np.int64)
    r[np.argsort(s, kind="stable")] = np.arange(m)
    pos = np.arange(m)
    count = 0
    width = 1
    while width < m:
        blk = pos // (2 * width)
        right = (pos % (2 * width)) >= width
        key = blk * m + r                 # r is sorted inside every chunk of `width`
        left_keys = key[~right]           # globally ascending
        right_keys = key[right]
        block_stop = np.searchsorted(left_keys, (blk[right] + 1) * m, side="left")
        not_greater = np.searchsorted(left_keys, right_keys, side="right")
        count += int((block_stop - not_greater).sum())
        r = np.sort(key) - blk * m        # now sorted inside every chunk of 2 * width
        width *= 2
    return count


@dataclass(frozen=True)
class _Pairs:
    """The ordered pairs (a, b) of one evaluation (13.3): a real, s the particle b is (or is the
    image of), sign_b the sign b's velocity and acceleration carry, vr = v_ab r_ab,
    Wa = W'_ab(h_a), mb = m_b."""

    a: np.ndarray
    s: np.ndarray
    sign_b: np.ndarray
    vr: np.ndarray
    Wa: np.ndarray
    mb: np.ndarray


class _Failure(Exception):
    """Internal: a failed check, turned into a NumericalError with the right time."""

    def __init__(self, quantity, particle, value, what):
        super().__init__(what)
        self.quantity, self.particle, self.value, self.what = quantity, particle, value, what


def _viscosity(viscosity, alpha_min, alpha_max):
    """The checked (viscosity, alpha_min) of docs/physics.md 7.2: a name of VISCOSITIES and
    0 <= alpha_min <= alpha_max. The upper bound binds only under a switch: `fixed` stores no
    alpha_min, so a dissipation-free run (alpha = 0) keeps the default alpha_min."""
    if viscosity not in VISCOSITIES:
        raise InvalidParameterError(
            f"invalid viscosity={viscosity!r}: must be one of {', '.join(VISCOSITIES)}")
    try:
        alpha_min = float(alpha_min)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"invalid alpha_min={alpha_min!r}: must be a real number") \
            from None
    if not (math.isfinite(alpha_min) and alpha_min >= 0.0):
        raise InvalidParameterError(f"invalid alpha_min={alpha_min!r}: must be finite and >= 0")
    if viscosity != "fixed" and not alpha_min <= alpha_max:
        raise InvalidParameterError(
            f"invalid alpha_min={alpha_min!r}: must be <= alpha = {alpha_max!r} (alpha_max) "
            f"under viscosity={viscosity!r}")
    return viscosity, alpha_min


def _first_bad(ok):
    bad = np.flatnonzero(~ok)
    return int(bad[0]) if bad.size else None


# --------------------------------------------------------------------------------------------
# The engine
# --------------------------------------------------------------------------------------------

class Engine:
    """State and time stepping of one 1D SPH simulation (numpy reference implementation).

    Arrays (float64, length n, in position order): x, v, u, m, rho, h, P, omega, c, dvdt, dudt.
    Scalars: t, steps, dt_last (the last step taken, 0 before any), order_changes, width, n. The derivatives dvdt, dudt always belong to the
    current state (they are f(y_n) of the next step), except after a leapfrog step: there they,
    and P and c (which depend on u), belong to the predicted state (x_{n+1}, v_pred, u_pred) of
    the step's evaluation, not to (x_{n+1}, v_{n+1}, u_{n+1}) (docs/physics.md section 11.3);
    h, rho and Omega depend on x alone.

    boundary: "walls" (mirror images, h <= L/R) or "periodic" (images x -+ L, h <= L/(2R),
    positions wrapped into [-L/2, L/2)); docs/physics.md section 12.
    """

    #: Newton-Raphson limits of the smoothing-length solve (instance-overridable, for tests).
    h_maxiter = 100
    h_rtol = 1e-12

    def __init__(self, x, v, u, m, width, *, eos="isothermal", gamma=5.0 / 3.0, cs=1.0,
                 integrator="rk2", kernel="cubic_spline", smoothing_length=None, timestep=None,
                 alpha=1.0, beta=2.0, alpha_u=1.0, eta=1.3, cfl=0.25, dt_min=1e-12,
                 boundary="walls", viscosity="fixed", alpha_min=0.1):
        if boundary not in BOUNDARIES:
            raise InvalidParameterError(
                f"unknown boundary {boundary!r} (known: {', '.join(BOUNDARIES)})")
        self.boundary = boundary
        self.periodic = boundary == "periodic"
        if kernel not in KERNELS:
            raise InvalidParameterError(f"unknown kernel {kernel!r} (known: {', '.join(KERNELS)})")
        if eos not in EOS_NAMES:
            raise InvalidParameterError(f"unknown equation of state {eos!r}")
        if integrator not in INTEGRATORS:
            raise InvalidParameterError(f"unknown integrator {integrator!r}")
        self.kernel = KERNELS[kernel]
        self.eos = eos
        self.integrator = integrator
        self.width = float(width)
        self.gamma, self.cs = float(gamma), float(cs)
        self.alpha_max, self.beta, self.alpha_u = float(alpha), float(beta), float(alpha_u)
        self.viscosity, self.alpha_min = _viscosity(viscosity, alpha_min, self.alpha_max)
        self.switched = self.viscosity != "fixed"
        self.eta, self.cfl, self.dt_min = float(eta), float(cfl), float(dt_min)
        self.smoothing_length = None if smoothing_length is None else float(smoothing_length)
        eta_min = self.kernel.sigma * float(self.kernel.w(0.0))
        if self.smoothing_length is None and not self.eta > eta_min:
            # As h -> 0 a particle sees only itself, rho -> sigma w(0) m / h: f(h) has no
            # negative end and the solve for h has no root (docs/physics.md section 4).
            raise InvalidParameterError(
                f"invalid eta={self.eta!r}: must exceed {eta_min!r} (sigma w(0) of the "
                f"{self.kernel.name} kernel), below which the smoothing-length solve has no root")
        self.timestep = None if timestep is None else float(timestep)

        self.x = np.array(x, dtype=float)
        self.v = np.array(v, dtype=float)
        self.u = np.array(u, dtype=float)
        self.m = np.array(m, dtype=float)
        self.n = self.x.size
        if self.n < 1 or not (self.v.size == self.u.size == self.m.size == self.n):
            raise InvalidParameterError("x, v, u, m must be non-empty and of equal length")
        hcap = self.h_cap
        if self.smoothing_length is not None and not 0.0 < self.smoothing_length <= hcap:
            # walls: a support R h <= L reaches at most one mirror image per wall (section 4.5);
            # periodic: R h <= L/2, so no particle meets itself or a particle and its image (12.2)
            raise InvalidParameterError(
                f"smoothing length {self.smoothing_length!r} must lie in (0, {self._cap_name} = "
                f"{hcap!r}] (R = {self.kernel.support:g} for the {self.kernel.name} kernel, "
                f"{self.boundary} boundary)")
        # The caller sorts; keep the invariant anyway (not counted as an order change).
        if np.any(self.x[1:] < self.x[:-1]):
            p = np.argsort(self.x, kind="stable")
            self.x, self.v, self.u, self.m = self.x[p], self.v[p], self.u[p], self.m[p]
        # alpha: the state of a switch (7.2), starting at alpha_max; under `fixed` the parameter,
        # never changed. target: cd10's max(alpha_loc, alpha_min) of the last evaluation (7.4).
        self.alpha = np.full(self.n, self.alpha_max)
        self.dalphadt = np.zeros(self.n)
        self.alpha_target = np.full(self.n, self.alpha_max)

        self.t = 0.0
        self.steps = 0
        self.dt_last = 0.0
        self.order_changes = 0
        self.h = self._initial_h()
        self.rho = np.zeros(self.n)
        self.omega = np.ones(self.n)
        self.P = np.zeros(self.n)
        self.c = np.zeros(self.n)
        self.dvdt = np.zeros(self.n)
        self.dudt = np.zeros(self.n)
        try:
            self._check_y()
            self._evaluate()
        except _Failure as f:
            raise self._error(f, self.t, None) from None
        self.warnings = self._warnings()
        self.threads = 1

    @property
    def h_cap(self):
        """The largest smoothing length: L/R with walls, L/(2R) in the periodic box (4.5, 12.2)."""
        return self.width / ((2.0 if self.periodic else 1.0) * self.kernel.support)

    @property
    def _cap_name(self):
        return "L/(2R)" if self.periodic else "L/R"

    def _warnings(self):
        """Warnings about the set-up (docs/physics.md section 15), one line each: a fixed h under
        which some particle sees no neighbour (nor an image: with walls the end particles' own
        images are 2 (distance to the wall) away; in the periodic box the nearest image of an end
        particle is the other end's), and an adaptive timestep factor above the
        integrator's stable one."""
        out = []
        if self.smoothing_length is not None:
            half = self.width / 2
            gaps = np.diff(self.x)
            if self.periodic:   # the nearest image: of the particle at the other end
                seam = self.x[0] + self.width - self.x[-1]
                first, last = seam, seam
            else:               # the end particles' own mirror images
                first, last = 2.0 * (self.x[0] + half), 2.0 * (half - self.x[-1])
            left = np.concatenate(([first], gaps))
            right = np.concatenate((gaps, [last]))
            reach = self.kernel.support * self.smoothing_length
            alone = np.flatnonzero((left >= reach) & (right >= reach))
            if alone.size:
                out.append(f"fixed smoothing length {self.smoothing_length:.3g}: {alone.size} "
                           f"particles (the first at x = {self.x[alone[0]]:.6g}) see no neighbour "
                           f"within the kernel support {reach:.3g}")
        stable = CFL_STABLE[self.integrator]
        if self.timestep is None and self.cfl > stable:
            out.append(f"{self.integrator} with timestep factor {self.cfl:.3g}: above {stable:.3g}, "
                       "the largest factor stable at every N of the stability map "
                       "(figures/stability_cfl.png); expect oscillations or a blow-up")
        return out

    # ---------------------------------------------------------------- public diagnostics

    def density(self, from_scratch=False, h0=None):
        """Recompute h, rho, Omega, P and c at the current positions (derivatives untouched).
        A variable h is solved for from the current h or, with `from_scratch`, from `h0` for
        every particle (capped at h_cap) if given, else from the first guess of a run
        (`_initial_h`) -- the C engine's sph_sim_density_from_scratch."""
        if from_scratch and self.smoothing_length is None:
            self.h = self._initial_h() if h0 is None else np.full(self.n, min(h0, self.h_cap))
        try:
            self._density()
            self._eos()
            self._check_density()
        except _Failure as f:
            raise self._error(f, self.t, None) from None

    def energy(self):
        """(kinetic, internal, total) = (sum m v^2/2, sum m u, their sum)."""
        kinetic = float(np.sum(0.5 * self.m * self.v * self.v))
        internal = float(np.sum(self.m * self.u))
        return kinetic, internal, kinetic + internal

    def momentum(self):
        """Total momentum sum m v."""
        return float(np.sum(self.m * self.v))

    def timestep_criterion(self):
        """(dt, particle): the adaptive criterion at the current state and the limiting particle."""
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            # zero acceleration -> inf; so does a tiny one (a cold gas's, 14.10) overflowing
            force = np.sqrt(self.h / np.abs(self.dvdt))
            courant = np.divide(self.h, self.c, out=np.full(self.n, np.inf), where=self.c > 0)
            both = np.minimum(force, courant)
        i = int(np.argmin(both))
        return self.cfl * float(both[i]), i

    # ---------------------------------------------------------------- stepping

    def step(self, dt=None, t_stop=float("inf")):
        """Advance one step and return the dt taken.

        dt: explicit step (overrides the fixed and adaptive timestep). The step is clipped to
        t_stop; if clipped, t becomes t_stop exactly. On any failure the state from before the
        step is restored and NumericalError (ConvergenceError, TimestepError) is raised.
        """
        t0 = self.t
        if dt is not None:
            dt, limiter, how = float(dt), None, "explicit"
        elif self.timestep is not None:
            dt, limiter, how = self.timestep, None, "fixed"
        else:
            (dt, limiter), how = self.timestep_criterion(), "adaptive"
        if how == "adaptive" and not dt >= self.dt_min:      # also catches NaN
            raise TimestepError(
                f"{how} timestep dt={dt!r} is below dt_min={self.dt_min!r} at t={t0!r}"
                + ("" if limiter is None else f" (limited by particle {limiter})"),
                t=t0, particle=limiter, quantity="dt", value=dt)
        remaining = float(t_stop) - t0
        if not remaining > 0.0:
            raise InvalidParameterError(f"t_stop={t_stop!r} is not after t={t0!r}")
        clipped = dt >= remaining
        if clipped:
            dt = remaining
        if not math.isfinite(dt):
            raise TimestepError(f"{how} timestep is infinite at t={t0!r} and no t_stop bounds it",
                                t=t0, particle=limiter, quantity="dt", value=dt)
        if not clipped and t0 + dt == t0:  # below half the rounding unit of t: for ever
            raise TimestepError(f"timestep dt = {dt!r} does not advance t = {t0!r} (it is "
                                "below half the rounding unit of t)", t=t0, quantity="dt", value=dt)

        saved = self._save()
        stage_t = t0
        try:
            if self.integrator == "euler":
                stage_t = t0 + dt
                self._advance(self._y(), dt, self._f(), ())
            elif self.integrator == "leapfrog":
                stage_t = t0 + dt
                self._leapfrog(dt)
            else:
                y0 = tuple(a.copy() for a in self._y())
                stage_t = t0 + 0.5 * dt
                y0 = self._advance(y0, 0.5 * dt, self._f(), y0, positions=1)
                stage_t = t0 + dt
                self._advance(y0, dt, self._f(), ())
            if self.viscosity == "cd10":
                # CD10's instantaneous rise, the last thing a step does (7.4, 11.4): to the
                # target of the evaluation just made, whose derivatives keep the alpha before it
                self.alpha = self._clamp(np.maximum(self.alpha, self.alpha_target))
        except _Failure as f:
            self._roll_back(saved)
            raise self._error(f, t0, stage_t, dt) from None
        except BaseException:          # anything else (KeyboardInterrupt too): keep the last good state
            self._roll_back(saved)
            raise
        self.t = float(t_stop) if clipped else t0 + dt
        self.steps += 1
        self.dt_last = dt
        return dt

    # ---------------------------------------------------------------- internals: stepping

    def _y(self):
        """The state y = (x, v, u, alpha) (alpha changes only under a switch, 11.4)."""
        return self.x, self.v, self.u, self.alpha

    def _f(self):
        """f(y) = (v, dv/dt, du/dt, d alpha/dt) of the last evaluation."""
        return self.v, self.dvdt, self.dudt, self.dalphadt

    def _clamp(self, alpha):
        """alpha into [alpha_min, alpha_max] (7.2): min(max(alpha, alpha_min), alpha_max). A NaN
        stays NaN, so that the check of the state (15.2) names it."""
        return np.minimum(np.maximum(alpha, self.alpha_min), self.alpha_max)

    def _advance(self, y0, dt, f, carry, positions=0):
        """y = y0 + dt f (y = (x, v, u, alpha), f = _f()); alpha clamped (7.2); then wrap (the
        first `positions` arrays of `carry` are positions, wrapped with x) and sort (moving
        `carry` along), recompute."""
        (x0, v0, u0, alpha0), (fx, fv, fu, falpha) = y0, f
        x = x0 + dt * fx
        v = v0 + dt * fv
        u = u0 + dt * fu if self.eos == "ideal" else u0.copy()
        self.alpha = self._clamp(alpha0 + dt * falpha) if self.switched else alpha0.copy()
        self.x, self.v, self.u = x, v, u
        carry = self._wrap(carry, positions)
        self._check_y()
        carry = self._sort(carry)
        self._evaluate()
        return carry

    def _leapfrog(self, dt):
        """One kick-drift-kick step (docs/physics.md section 11.3), with a_n = self.dvdt and
        (du/dt)_n = self.dudt evaluated at the end of the previous step. The operations are
        written in the order of the specification, so that they round as the C engine's do."""
        ideal, switched = self.eos == "ideal", self.switched
        half = 0.5 * dt                                   # dt/2 (exact: a power of 2)
        a_n, dudt_n, dalphadt_n = self.dvdt, self.dudt, self.dalphadt
        vstar = self.v + half * a_n                       # kick
        ustar = self.u + half * dudt_n if ideal else self.u.copy()
        # alpha is kicked as u (11.4), each update clamped (7.2)
        astar = self._clamp(self.alpha + half * dalphadt_n) if switched else self.alpha.copy()
        x = self.x + dt * vstar                           # drift
        vpred = vstar + half * a_n                        # predicted v (not v_n + dt a_n)
        upred = ustar + half * dudt_n if ideal else ustar.copy()
        apred = self._clamp(astar + half * dalphadt_n) if switched else astar.copy()
        self.x, self.v, self.u, self.alpha = x, vpred, upred, apred
        vstar, ustar, astar = self._wrap((vstar, ustar, astar))   # move with their particles
        self._check_y()
        vstar, ustar, astar = self._sort((vstar, ustar, astar))
        self._evaluate()                                  # a_{n+1}, (du/dt)_{n+1}
        self.v = vstar + half * self.dvdt                 # kick
        self.u = ustar + half * self.dudt if ideal else ustar
        self.alpha = self._clamp(astar + half * self.dalphadt) if switched else astar
        self._check_y()                                   # the kick can make u < 0 (or inf)

    def _wrap(self, carry, positions=0):
        """Periodic box (docs/physics.md section 12.2): wrap x into [-L/2, L/2) once
        (x >= L/2 -> x - L, x < -L/2 -> x + L), the first `positions` arrays of `carry` (saved
        positions: rk2's y0) by the same amount, then move the particles wrapped at the left end
        (the first entries) to the back and those wrapped at the right end (the last) to the
        front of every per-particle array (and `carry`), so that crossing the seam is no order
        change for the sort that follows. With walls nothing happens."""
        if not self.periodic:
            return carry
        L, half = self.width, self.width / 2
        right = self.x >= half
        left = self.x < -half
        if not (right.any() or left.any()):
            return carry
        shift = np.where(right, -L, np.where(left, L, 0.0))
        self.x = self.x + shift
        carry = tuple(a + shift if i < positions else a for i, a in enumerate(carry))
        n, nl, nr = self.n, int(np.count_nonzero(left)), int(np.count_nonzero(right))

        def reorder(a):
            a = np.roll(a, -nl)
            a[:n - nl] = np.roll(a[:n - nl], nr)
            return a
        self.x, self.v, self.u, self.m, self.h, self.alpha = (
            reorder(a) for a in (self.x, self.v, self.u, self.m, self.h, self.alpha))
        return tuple(reorder(a) for a in carry)

    def _sort(self, carry):
        """Stable re-sort by x; every per-particle array (and `carry`) moves with its particle."""
        x = self.x
        if not np.any(x[1:] < x[:-1]):
            return carry
        p = np.argsort(x, kind="stable")
        self.order_changes += count_inversions(p)
        self.x, self.v, self.u, self.m, self.h = x[p], self.v[p], self.u[p], self.m[p], self.h[p]
        self.alpha = self.alpha[p]
        return tuple(a[p] for a in carry)

    def _save(self):
        arrays = {k: getattr(self, k).copy() for k in
                  ("x", "v", "u", "m", "rho", "h", "P", "omega", "c", "dvdt", "dudt",
                   "alpha", "dalphadt", "alpha_target")}
        return arrays, self.t, self.steps, self.order_changes

    def _roll_back(self, saved):
        """Restore the state of before the step and evaluate it again (docs/physics.md 15.3):
        for euler and rk2 that gives the saved fields back; for leapfrog the saved derivatives
        were those of the previous step's predicted v, u, and are now those of (x, v, u)."""
        self._restore(saved)
        if self.integrator == "leapfrog":
            try:
                self._evaluate()
            except _Failure:           # it passed before the step; keep the saved fields if not
                self._restore(saved)

    def _restore(self, saved):
        arrays, self.t, self.steps, self.order_changes = saved
        for k, a in arrays.items():
            setattr(self, k, a)

    def _error(self, f, t_good, t_fail, dt=None):
        cls = ConvergenceError if f.quantity == "h_solve" else NumericalError
        quantity = "h" if f.quantity == "h_solve" else f.quantity
        if t_fail is None:             # construction or density(): no step to undo
            where = f" at t={t_good!r}"
        else:
            where = (f" at t={t_fail!r} (step of dt={dt!r} from t={t_good!r}); "
                     f"state kept at t={t_good!r}")
        msg = f"{f.what}: {quantity} of particle {f.particle} = {f.value!r}{where}"
        return cls(msg, t=t_good, particle=f.particle, quantity=quantity, value=f.value)

    # ---------------------------------------------------------------- internals: checks

    def _check_y(self):
        half = self.width / 2
        state = (("x", self.x), ("v", self.v), ("u", self.u))
        if self.switched:           # alpha is state under a switch (15.2)
            state += (("alpha", self.alpha),)
        for name, arr in state:
            i = _first_bad(np.isfinite(arr))
            if i is not None:
                raise _Failure(name, i, float(arr[i]), "non-finite value")
        if self.eos == "ideal":
            i = _first_bad(self.u >= 0.0)
            if i is not None:
                raise _Failure("u", i, float(self.u[i]), "negative internal energy")
        if self.periodic:   # after the wrap: a particle that moved by more than L left the box
            i = _first_bad((self.x >= -half) & (self.x < half))
            box = f"[-{half!r}, {half!r})"
        else:
            i = _first_bad((self.x >= -half) & (self.x <= half))
            box = f"[-{half!r}, {half!r}]"
        if i is not None:
            raise _Failure("x", i, float(self.x[i]), f"particle outside the box {box}")

    def _check_density(self):
        for name in ("rho", "h", "P"):
            arr = getattr(self, name)
            i = _first_bad(np.isfinite(arr))
            if i is not None:
                raise _Failure(name, i, float(arr[i]), "non-finite value")
        i = _first_bad(self.rho > 0.0)
        if i is not None:
            raise _Failure("rho", i, float(self.rho[i]), "non-positive density")
        i = _first_bad(np.isfinite(self.omega) & (self.omega > 0.0))
        if i is not None:  # a non-positive Omega would reverse the pressure force
            raise _Failure("omega", i, float(self.omega[i]), "non-finite or non-positive grad-h term")

    # ---------------------------------------------------------------- internals: physics

    def _evaluate(self):
        """Everything that depends on y: h, rho, Omega, P, c, then dv/dt and du/dt."""
        self._density()
        self._eos()
        self._check_density()
        self._derivatives()
        for name in ("dvdt", "dudt"):
            arr = getattr(self, name)
            i = _first_bad(np.isfinite(arr))
            if i is not None:
                raise _Failure(name, i, float(arr[i]), "non-finite derivative")

    def _initial_h(self):
        """Fixed h, or the Newton starting guess eta * local mean spacing (the end particles'
        outer neighbours: their mirror images with walls, the other end's periodic images),
        capped to h_cap."""
        if self.smoothing_length is not None:
            return np.full(self.n, self.smoothing_length)
        L = self.width
        if self.periodic:
            xe = np.concatenate(([self.x[-1] - L], self.x, [self.x[0] + L]))
        else:
            xe = np.concatenate(([-L - self.x[0]], self.x, [L - self.x[-1]]))
        spacing = 0.5 * (xe[2:] - xe[:-2])
        spacing = np.where(spacing > 0.0, spacing, L / self.n)
        return np.minimum(self.eta * spacing, self.h_cap)

    def _ghosts(self, x, reach):
        """The one place that builds the images of both boundaries (docs/physics.md 12.1, 12.2).

        Returns the real + image positions X (sorted), the source index of each, the image count
        on the left, and the sign each entry's velocity carries (+1 real, -1 mirror image,
        +1 periodic image). Every image within `reach` of an end of the box is made:
        walls: x' = -L - x_j (left, of the particles within reach of -L/2) and L - x_j (right),
        v' = -v_j; periodic: x' = x_j - L (left, of the rightmost particles, those within reach
        of L/2) and x_j + L (right, of the leftmost), v' = v_j."""
        n, L, half = self.n, self.width, self.width / 2
        real = np.arange(n)
        if self.periodic:
            left = np.arange(int(np.searchsorted(x, half - reach, side="left")), n)
            right = np.arange(int(np.searchsorted(x, -half + reach, side="right")))
            Xl, Xr, sign = x[left] - L, x[right] + L, 1.0
        else:
            left = np.arange(int(np.searchsorted(x, -half + reach, side="right")) - 1, -1, -1)
            right = np.arange(n - 1, int(np.searchsorted(x, half - reach, side="left")) - 1, -1)
            Xl, Xr, sign = -L - x[left], L - x[right], -1.0
        src = np.concatenate([left, real, right])
        X = np.concatenate([Xl, x, Xr])
        vsign = np.concatenate([np.full(left.size, sign), np.ones(n), np.full(right.size, sign)])
        return X, src, left.size, vsign

    def _density_sums(self, xq, hq, X, M, with_dh):
        """rho(xq; hq) = sum_b M_b W(xq - X_b, hq) and, optionally, sum_b M_b dW/dh."""
        k = self.kernel
        lo = np.searchsorted(X, xq - k.support * hq, side="left")
        hi = np.searchsorted(X, xq + k.support * hq, side="right")
        a, b = _window_pairs(lo, hi)
        ha = hq[a]
        q = np.abs(xq[a] - X[b]) / ha
        mb = M[b]
        w = k.w(q)
        rho = k.sigma / hq * np.bincount(a, weights=mb * w, minlength=xq.size)
        if not with_dh:
            return rho, None
        s = np.bincount(a, weights=mb * (w + q * k.dwdq(q)), minlength=xq.size)
        return rho, -(k.sigma / (hq * hq)) * s

    def _density(self):
        """h (fixed or solved), rho at that h, and Omega."""
        x, m = self.x, self.m
        reach = self.kernel.support
        if self.smoothing_length is not None:
            h = self.h
            X, src, _, _ = self._ghosts(x, reach * float(h.max()))
            self.rho, _ = self._density_sums(x, h, X, m[src], False)
            self.omega = np.ones(self.n)
            return
        h = self._solve_h()
        X, src, _, _ = self._ghosts(x, reach * float(h.max()))
        rho, drho_dh = self._density_sums(x, h, X, m[src], True)
        self.h, self.rho = h, rho
        self.omega = 1.0 + h / rho * drho_dh

    def _solve_h(self):
        """Safeguarded, vectorised Newton-Raphson for h_a = eta m_a / rho_a(h_a) in (0, h_cap]
        (h_cap = L/R with walls, L/(2R) in the periodic box)."""
        x, m, eta = self.x, self.m, self.eta
        reach = self.kernel.support
        hcap = self.h_cap                  # walls: R h <= L reaches one mirror image per wall
        h = np.array(self.h, dtype=float)
        h = np.where(np.isfinite(h) & (h > 0.0), np.minimum(h, hcap), min(eta * self.width / self.n, hcap))
        lo = np.zeros(self.n)              # f(lo) < 0 (f -> (sigma - eta) m/h < 0 as h -> 0)
        hi = np.full(self.n, np.inf)       # f(hi) > 0 once found
        act = np.arange(self.n)
        for _ in range(self.h_maxiter):
            X, src, _, _ = self._ghosts(x, reach * float(h.max()))
            ha, ma = h[act], m[act]
            rho, drho = self._density_sums(x[act], ha, X, m[src], True)
            f = rho - eta * ma / ha
            fp = drho + eta * ma / (ha * ha)
            la = np.where(f < 0.0, ha, lo[act])
            ua = np.where(f > 0.0, ha, hi[act])
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                hn = ha - f / fp
            # "leaves the bracket" means strictly outside [lo, hi]: at convergence the Newton
            # step can be below one ulp, so hn == h == hi, and must then be accepted, not bisected
            reject = ~np.isfinite(hn) | (hn <= 0.0) | (hn < la) | (hn > ua)
            hn = np.where(reject, np.where(np.isfinite(ua), 0.5 * (la + ua), 2.0 * ha), hn)
            above = hn > hcap
            stuck = above & (la >= hcap)   # f(L/R) < 0: the root lies beyond L/R
            if stuck.any():
                i = int(act[np.argmax(stuck)])
                raise _Failure("h_solve", i, float(hn[np.argmax(stuck)]),
                               f"smoothing length would exceed {self._cap_name} = {hcap!r} (R = "
                               f"{reach:g} for the {self.kernel.name} kernel; too few "
                               f"neighbours for eta={eta!r})")
            hn = np.where(above, hcap, hn)
            done = np.abs(hn - ha) <= self.h_rtol * ha
            h[act], lo[act], hi[act] = hn, la, ua
            act = act[~done]
            if act.size == 0:
                return h
        i = int(act[0])
        raise _Failure("h_solve", i, float(h[i]),
                       f"smoothing-length Newton-Raphson did not converge in {self.h_maxiter} iterations")

    def _eos(self):
        if self.eos == "isothermal":
            self.P = self.cs * self.cs * self.rho
            self.c = np.full(self.n, self.cs)
        else:
            self.P = (self.gamma - 1.0) * self.rho * self.u
            with np.errstate(invalid="ignore"):
                self.c = np.sqrt(self.gamma * self.P / self.rho)

    def _derivatives(self):
        """dv/dt and du/dt over every pair |x_ab| < R max(h_a, h_b) (reals with reals+ghosts)."""
        k = self.kernel
        n, x, h = self.n, self.x, self.h
        X, src, nl, vsign = self._ghosts(x, k.support * float(h.max()))
        H = h[src]
        # window: b within R h_a of a, or a within R h_b of b (running extrema), +-1 of slack
        reach_right = np.maximum.accumulate(X + k.support * H)
        reach_left = np.minimum.accumulate((X - k.support * H)[::-1])[::-1]
        lo = np.minimum(np.searchsorted(X, x - k.support * h, side="left"),
                        np.searchsorted(reach_right, x, side="left"))
        hi = np.maximum(np.searchsorted(X, x + k.support * h, side="right"),
                        np.searchsorted(reach_left, x, side="right"))
        lo = np.maximum(lo - 1, 0)
        hi = np.minimum(hi + 1, X.size)
        a, b = _window_pairs(lo, hi)
        dx = x[a] - X[b]
        keep = (b != a + nl) & (np.abs(dx) < k.support * np.maximum(h[a], H[b]))
        a, b, dx = a[keep], b[keep], dx[keep]
        s = src[b]                                        # source particle of b
        sign_b = vsign[b]                                 # mirror images carry -v

        Wa = k.dWdx(dx, h[a])
        Wb = k.dWdx(dx, h[s])
        mb = self.m[s]
        pterm = self.P / (self.omega * self.rho * self.rho)
        dv = -mb * (pterm[a] * Wa + pterm[s] * Wb)

        rhat = np.sign(dx)
        vab = self.v[a] - sign_b * self.v[s]
        vr = vab * rhat
        approaching = vr < 0.0
        rhobar = 0.5 * (self.rho[a] + self.rho[s])
        Wbar = 0.5 * (Wa + Wb)
        vsig = 0.5 * (self.c[a] + self.c[s]) - 0.5 * self.beta * vr
        # 7.2: alpha_ab = (alpha_a + alpha_b)/2, an image carrying its particle's alpha; under
        # `fixed` every alpha is the parameter, and (alpha + alpha)/2 is alpha exactly
        alpha_ab = 0.5 * (self.alpha[a] + self.alpha[s])
        visc = np.where(approaching, mb * alpha_ab * vsig * vr / rhobar * Wbar, 0.0)
        self.dvdt = np.bincount(a, weights=dv + visc, minlength=n)
        if self.eos != "ideal" and not self.switched:
            self.dudt = np.zeros(n)
            return
        # sum_b m_b v_ab W'_ab(h_a): the pressure work (8.1) and the velocity divergence (7.2)
        vsum = np.bincount(a, weights=mb * vab * Wa, minlength=n)
        if self.switched:
            self._switch(_Pairs(a, s, sign_b, vr, Wa, mb), vsum)
        if self.eos != "ideal":
            self.dudt = np.zeros(n)
            return
        work = pterm * vsum
        heat = np.where(approaching,
                        -mb * alpha_ab * vsig * vr * vr / (2.0 * rhobar) * rhat * Wbar, 0.0)
        du = self.u[a] - self.u[s]
        vsig_u = np.sqrt(np.abs(self.P[a] - self.P[s]) / rhobar)
        cond = mb * self.alpha_u * vsig_u * du / rhobar * rhat * Wbar
        self.dudt = work + np.bincount(a, weights=heat + cond, minlength=n)

    def _switch(self, pairs, vsum):
        """d alpha/dt of the switch (docs/physics.md 7.3, 7.4) and, under cd10, the target of
        its rise, from this evaluation's pair set and accelerations."""
        n, alpha, h, c = self.n, self.alpha, self.h, self.c
        alpha_min, alpha_max = self.alpha_min, self.alpha_max
        div_v = -vsum / (self.omega * self.rho)
        if self.viscosity == "mm97":
            # 7.3: -(alpha - alpha_min)/tau + max(-div v, 0)(alpha_max - alpha), 1/tau = l c/h
            # (0 for c = 0: no decay)
            self.dalphadt = (-(alpha - alpha_min) * (MM97_L * c / h)
                             + np.maximum(-div_v, 0.0) * (alpha_max - alpha))
            return
        # cd10 (7.4): a second pass over the pairs with this evaluation's accelerations,
        # an image's mirrored at a wall (its velocity's sign)
        a, s, mb = pairs.a, pairs.s, pairs.mb
        a_ab = self.dvdt[a] - pairs.sign_b * self.dvdt[s]
        div_a = -np.bincount(a, weights=mb * a_ab * pairs.Wa, minlength=n) / (self.omega * self.rho)
        A = np.maximum(-(div_a - div_v * div_v), 0.0)
        vsig = c.copy()                                   # max(c_a, max_b [...])
        np.maximum.at(vsig, a, 0.5 * (c[a] + c[s]) - np.minimum(0.0, pairs.vr))
        H = self.kernel.support * h
        H2A = H * H * A
        with np.errstate(divide="ignore", invalid="ignore"):
            alpha_loc = np.where(A > 0.0, alpha_max * H2A / (vsig * vsig + H2A), 0.0)
        target = np.maximum(alpha_loc, alpha_min)
        inv_tau = 2.0 * CD10_L * vsig / H                 # 0 for a cold gas at rest
        self.dalphadt = np.where(alpha > target, (target - alpha) * inv_tau, 0.0)
        self.alpha_target = target

