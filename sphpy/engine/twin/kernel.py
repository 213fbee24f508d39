"""The smoothing kernels of the numpy twin (csrc/sph_kernel.c; docs/physics.md section 3;
P12 sect. 2) and the kernel sum of the infinite lattice behind the lattice-consistent masses
(sections 18, 18.1).

Each kernel is a shape w(q) of compact support q < R with its 1D normalisation sigma,
registered in KERNELS by name:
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

The lattice (18.1): 1 + b = lattice_sum(kernel, s) = (sigma/s) sum_k w(|k|/s) over all
integers k, the kernel sum of the infinite lattice at h = s dx in units of m/dx; and
s = lattice_ratio(kernel, eta), the root of s (1 + b(s)) = eta (the lattice fixed point of the
h solve, the same for every state). The scenes' masses use both (scenes.py).

P12: D. J. Price, J. Comput. Phys. 231 (2012) 759 (arXiv:1012.1885); see the package's
docstring for how it is cited.
"""

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ...errors import InvalidParameterError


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


def lookup(kernel):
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
    K = lookup(kernel)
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
    K = lookup(kernel)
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
