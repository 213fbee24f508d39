"""Tests of the kernels (docs/physics.md section 3) and of the lattice bias and the
lattice-consistent masses (sections 14, 18, 18.1) of the numpy twin, and a pointwise comparison
of the twin's kernels and lattice functions with the C engine's.

Every tolerance says where its number comes from. EPS = 2^-52 = 2.2e-16. The exact values the
twin is measured against are computed here, independently of sphpy.engine.twin: each kernel's
shape is rebuilt from the table of section 3.2 as exact piecewise polynomials with rational
coefficients (fractions.Fraction), differentiated and integrated exactly, and evaluated exactly
at the (exactly representable) float arguments.
"""

import functools
import math
import warnings
from fractions import Fraction as Fr

import numpy as np
import pytest

from sphpy.engine import twin as ref
from sphpy.errors import ConvergenceError, InvalidParameterError

EPS = np.finfo(float).eps
NAMES = ("cubic_spline", "quartic", "quintic", "wendland_c2", "wendland_c4", "wendland_c6")
ETAS = (1.0, 1.2, 1.3, 1.5, 2.0)


# ------------------------------------------------------------------------------- exact kernels
# Polynomials are lists of Fraction coefficients, lowest power first.

def _mul(a, b):
    out = [Fr(0)] * (len(a) + len(b) - 1)
    for i, x in enumerate(a):
        for j, y in enumerate(b):
            out[i + j] += x * y
    return out


def _add(a, b):
    n = max(len(a), len(b))
    a, b = a + [Fr(0)] * (n - len(a)), b + [Fr(0)] * (n - len(b))
    return [x + y for x, y in zip(a, b)]


def _scale(a, c):
    return [Fr(c) * x for x in a]


def _pow(a, k):
    out = [Fr(1)]
    for _ in range(k):
        out = _mul(out, a)
    return out


def _der(a):
    return [i * a[i] for i in range(1, len(a))] or [Fr(0)]


def _eval(a, q):
    q, out = Fr(q), Fr(0)
    for c in reversed(a):
        out = out * q + c
    return out


def _integral(a, lo, hi):
    return sum(c * (Fr(hi) ** (i + 1) - Fr(lo) ** (i + 1)) / (i + 1) for i, c in enumerate(a))


def _truncated(terms, breaks):
    """sum coef (c - q)_+^k as polynomial pieces on [breaks[i], breaks[i+1])."""
    pieces = []
    for lo, hi in zip(breaks[:-1], breaks[1:]):
        p = [Fr(0)]
        for coef, c, k in terms:
            if c >= hi:                        # (c - q)_+ = c - q on the whole piece
                p = _add(p, _scale(_pow([Fr(c), Fr(-1)], k), coef))
        pieces.append((Fr(lo), Fr(hi), p))
    return pieces


def _wendland(k, poly):
    """(1 - r)^k P(r), r = q/2, on [0, 2)."""
    half = Fr(1, 2)
    return [(Fr(0), Fr(2), _mul(_pow([Fr(1), -half], k),
                                [Fr(c) * half ** i for i, c in enumerate(poly)]))]


TRUNCATED = {"quartic": [(1, Fr(5, 2), 4), (-5, Fr(3, 2), 4), (10, Fr(1, 2), 4)],
             "quintic": [(1, 3, 5), (-6, 2, 5), (15, 1, 5)]}
WENDLAND = {"wendland_c2": (3, [1, 3]), "wendland_c4": (5, [1, 5, 8]),
            "wendland_c6": (7, [1, 7, 19, 21])}

#: name -> (R, sigma, pieces (lo, hi, polynomial of w on [lo, hi))), from section 3.2's table
SPEC = {
    "cubic_spline": (Fr(2), Fr(2, 3), [(Fr(0), Fr(1), [Fr(1), Fr(0), Fr(-3, 2), Fr(3, 4)]),
                                       (Fr(1), Fr(2), _scale(_pow([Fr(2), Fr(-1)], 3),
                                                             Fr(1, 4)))]),
    "quartic": (Fr(5, 2), Fr(1, 24), _truncated(TRUNCATED["quartic"],
                                                [0, Fr(1, 2), Fr(3, 2), Fr(5, 2)])),
    "quintic": (Fr(3), Fr(1, 120), _truncated(TRUNCATED["quintic"], [0, 1, 2, 3])),
    "wendland_c2": (Fr(2), Fr(5, 8), _wendland(*WENDLAND["wendland_c2"])),
    "wendland_c4": (Fr(2), Fr(3, 4), _wendland(*WENDLAND["wendland_c4"])),
    "wendland_c6": (Fr(2), Fr(55, 64), _wendland(*WENDLAND["wendland_c6"])),
}


def _pieces(name, j):
    """The pieces of the j-th derivative of w (exact)."""
    out = []
    for lo, hi, p in SPEC[name][2]:
        for _ in range(j):
            p = _der(p)
        out.append((lo, hi, p))
    return out


def exact(name, j, qs):
    """w^(j)(q) exactly (as Fractions) at the float points qs >= 0; 0 beyond the support."""
    pieces = _pieces(name, j)
    out = []
    for q in qs:
        value = Fr(0)
        for lo, hi, p in pieces:
            if lo <= Fr(q) < hi:
                value = _eval(p, q)
        out.append(value)
    return out


@functools.lru_cache(maxsize=None)
def sup_abs(name, j, n=4001):
    """max |w^(j)| over [0, R], from the exact pieces on a fine grid, with a 10% margin (the
    grid misses an interior extremum by at most a relative O((R/n)^2), far below 10%)."""
    best = Fr(0)
    for lo, hi, p in _pieces(name, j):
        for i in range(n + 1):
            best = max(best, abs(_eval(p, lo + (hi - lo) * Fr(i, n))))
    return 1.1 * float(best)


def term_scale(name, j, q):
    """S_j(q): the sum of the magnitudes of the terms of w^(j) as section 3.2 writes it (the
    truncated powers of M5 and M6; the monomials of M4's inner piece; for the Wendland kernels
    (1 - r)^k times the magnitudes of the terms of the polynomial factor). Evaluating a sum whose
    terms have magnitudes adding up to S, each term to a few ulps, rounds by a few EPS * S, so
    S is the natural scale of the rounding error of w^(j)(q); S = 0 at and beyond the support."""
    q = np.asarray(q, dtype=float)
    R = float(SPEC[name][0])
    if name in TRUNCATED:
        total = np.zeros_like(q)
        for coef, c, k in TRUNCATED[name]:
            total += abs(coef) * math.perm(k, j) * np.maximum(float(c) - q, 0.0) ** (k - j)
        return total
    if name == "cubic_spline":
        t = np.maximum(2.0 - q, 0.0)
        inner = (1.0 + 1.5 * q ** 2 + 0.75 * q ** 3, 3.0 * q + 2.25 * q ** 2, 3.0 + 4.5 * q)[j]
        outer = (0.25 * t ** 3, 0.75 * t ** 2, 1.5 * t)[j]
        return np.where(q < 1.0, inner, outer)
    r = np.minimum(q / 2.0, 1.0)
    t = 1.0 - r
    k, poly = WENDLAND[name]
    if j == 0:
        return t ** k * sum(c * r ** i for i, c in enumerate(poly))
    # w' and w'' as written in section 3.2: constant * r^a * (1 - r)^b * polynomial
    form = {("wendland_c2", 1): (6.0, 1, 2, [1.0]),
            ("wendland_c2", 2): (3.0, 0, 1, [1.0, 3.0]),
            ("wendland_c4", 1): (7.0, 1, 4, [1.0, 4.0]),
            ("wendland_c4", 2): (3.5, 0, 3, [1.0, 3.0, 24.0]),
            ("wendland_c6", 1): (3.0, 1, 6, [3.0, 18.0, 35.0]),
            ("wendland_c6", 2): (1.5, 0, 5, [3.0, 15.0, 39.0, 315.0])}[(name, j)]
    const, a, b, mags = form
    return np.where(q < R, const * r ** a * t ** b * sum(c * r ** i for i, c in enumerate(mags)),
                    0.0)


def twin(name, j):
    K = ref.KERNELS[name]
    return (K.w, K.dwdq, K.d2wdq2)[j]


def grid(name, n=397):
    """q in [0, R + 0.5]: a uniform grid, the breakpoints, the support and their float
    neighbours on either side (not those of 0, which are subnormal)."""
    R = float(SPEC[name][0])
    qs = set(np.linspace(0.0, R + 0.5, n).tolist())
    for lo, hi, _ in SPEC[name][2]:
        for b in (float(lo), float(hi)):
            qs.add(b)
            if b > 0.0:
                qs.update((float(np.nextafter(b, 0.0)), float(np.nextafter(b, 10.0))))
    return np.array(sorted(qs))


# ------------------------------------------------------------------------------- registry

def test_registry():
    assert tuple(ref.KERNELS) == NAMES
    for name in NAMES:
        K = ref.KERNELS[name]
        R, sigma, _ = SPEC[name]
        assert K.name == name
        # the float nearest each rational of the table (IEEE division is correctly rounded)
        assert K.support == float(R) and K.sigma == float(sigma)
        assert K.d2wdq2 is not None


def test_sigma_normalises_exactly():
    # exact rational integrals of the table's pieces: 2 sigma int_0^R w dq = 1 exactly, and
    # sigma w(0) is the lowest eta the h solve admits (section 3.2: 2/3, 0.59896, 0.55, 5/8,
    # 3/4, 55/64)
    eta_min = {"cubic_spline": Fr(2, 3), "quartic": Fr(115, 8 * 24), "quintic": Fr(66, 120),
               "wendland_c2": Fr(5, 8), "wendland_c4": Fr(3, 4), "wendland_c6": Fr(55, 64)}
    for name in NAMES:
        R, sigma, pieces = SPEC[name]
        assert 2 * sigma * sum(_integral(p, lo, hi) for lo, hi, p in pieces) == 1
        assert sigma * exact(name, 0, [0.0])[0] == eta_min[name]
        # the pieces join continuously, and w vanishes at R (compact support)
        for (_, hi, p), (lo, _, p2) in zip(pieces[:-1], pieces[1:]):
            assert _eval(p, hi) == _eval(p2, lo)
        assert _eval(pieces[-1][2], R) == 0


def second_moment_exact(name):
    """int x^2 W(x, 1) dx from the exact pieces."""
    R, sigma, pieces = SPEC[name]
    return 2 * sigma * sum(_integral(_mul(p, [0, 0, 1]), lo, hi) for lo, hi, p in pieces)


def second_moment_closed_form(name):
    """The same, derived independently of the pieces. M4, M5, M6 are the B-splines M_n, the
    densities of a sum of n independent uniform variables on (-1/2, 1/2), of variance n/12.
    Wendland: q = 2r, so int q^2 W dq = 2 sigma * 8 int_0^1 r^2 (1 - r)^k P(r) dr, and
    int_0^1 r^a (1 - r)^k dr = a! k! / (a + k + 1)! (the Beta function)."""
    if name in ("cubic_spline", "quartic", "quintic"):
        return Fr({"cubic_spline": 4, "quartic": 5, "quintic": 6}[name], 12)
    k, poly = WENDLAND[name]
    sigma = SPEC[name][1]
    beta = sum(Fr(c * math.factorial(i + 2) * math.factorial(k), math.factorial(i + k + 3))
               for i, c in enumerate(poly))
    return 16 * sigma * beta


@pytest.mark.parametrize("name", NAMES)
def test_second_moment_exact(name):
    assert second_moment_exact(name) == second_moment_closed_form(name)


# ------------------------------------------------------------------------------- quadrature

@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("h", [0.3, 1.0, 2.7])
def test_quadrature_normalisation_and_second_moment(name, h):
    # Gauss-Legendre with 12 nodes is exact for polynomials of degree <= 23; W and x^2 W are
    # polynomials of degree <= 12 on each piece between the breakpoints (mirrored onto x < 0),
    # so the quadrature is exact up to round-off: ~(number of terms) EPS ~ 1e-14 at most;
    # the bound 1e-12 is the one asked of the kernels (measured: below 1e-15).
    K = ref.KERNELS[name]
    nodes, weights = np.polynomial.legendre.leggauss(12)
    total = moment = 0.0
    for lo, hi, _ in SPEC[name][2]:
        for a, b in ((float(lo) * h, float(hi) * h), (-float(hi) * h, -float(lo) * h)):
            xs = 0.5 * (b - a) * nodes + 0.5 * (a + b)
            total += 0.5 * (b - a) * np.sum(weights * K.W(xs, h))
            moment += 0.5 * (b - a) * np.sum(weights * xs * xs * K.W(xs, h))
    assert abs(total - 1.0) <= 1e-12
    m2 = float(second_moment_exact(name)) * h * h       # int x^2 W(x, h) dx = h^2 int q^2 W(q, 1)
    assert abs(moment - m2) <= 1e-12 * m2


# ------------------------------------------------------------------------------- pointwise

#: rounding of the twin's w^(j)(q) in units of EPS * S_j(q) (term_scale). A term like a^5 or
#: (1 - r)^7 carries ~4-7 roundings and a sum of 3 terms 2 more, so ~8 is the a-priori bound.
#: Measured maxima over grid(): 5.0 (wendland_c6 w), 4.7 (its w'), 3.3 (wendland_c4), <= 2.6
#: for the others.
ROUNDING_ULPS = 8.0


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("j", [0, 1, 2])
def test_pointwise_against_exact(name, j):
    qs = grid(name)
    got = twin(name, j)(qs)
    want = np.array([float(v) for v in exact(name, j, qs)])
    err = np.abs(got - want)
    # the exact value itself is rounded to the nearest float: half an ulp of |want| more
    tol = ROUNDING_ULPS * EPS * term_scale(name, j, qs) + 0.5 * np.spacing(np.abs(want))
    assert np.all(err <= tol), (name, j, qs[np.argmax(err - tol)], float(np.max(err - tol)))
    # exact compact support: +0.0 (not -0.0, not a rounding residue) at and beyond R
    R = float(SPEC[name][0])
    out = got[qs >= R]
    assert out.size and np.all(out == 0.0) and not np.any(np.signbit(out))


@pytest.mark.parametrize("name", NAMES)
def test_zero_at_and_beyond_support(name):
    K = ref.KERNELS[name]
    R = K.support
    q = np.array([R, np.nextafter(R, np.inf), R + 1e-12, R + 0.5, 2 * R, 10 * R, 1e300])
    with warnings.catch_warnings():
        warnings.simplefilter("error")           # no overflow or invalid operation either
        for f in (K.w, K.dwdq, K.d2wdq2):
            v = f(q)
            assert np.all(v == 0.0) and not np.any(np.signbit(v))
        for h in (0.1, 1.0, 7.0):
            x = np.concatenate([q * h, -q * h])
            assert np.all(K.W(x, h) == 0.0)
            assert np.all(K.dWdx(x, h) == 0.0) and np.all(K.dWdh(x, h) == 0.0)
    # just inside, w and w' are still non-zero (so the support is not shorter than R)
    inside = np.nextafter(R, 0.0) - 1e-6
    assert K.w(inside) > 0.0 and K.dwdq(inside) < 0.0


# ------------------------------------------------------------------------------- finite differences

FD_STEP = 1e-5   # in units of h (q units); see fd_bound


def fd_bound(name, order):
    """(truncation, round-off): bounds on |central difference - derivative| at h = 1 with
    step d = FD_STEP, for w' and w'' (q units) and for dW/dh (sigma included). At another h
    the step is d h and both bounds scale by 1/h^2 (times sigma for dW/dx from w'):

        truncation: d^2/6 sup|f'''| for f = w (which is C2 for all six kernels, so the
                    Taylor remainder holds with the one-sided third derivatives);
                    for f = w' (only C1 at the breakpoints, where w''' jumps): d/2 sup|w'''|
                    (f' Lipschitz) near a breakpoint, d^2/6 sup|w''''| elsewhere;
                    for dW/dh, f(h) = (sigma/h) w(x/h): f''' = -(sigma/h^4)(6 w + 18 q w'
                    + 9 q^2 w'' + q^3 w'''), bounded term by term;
        round-off:  2 * ROUNDING_ULPS EPS S_max / (2 d), S_max = max of the term scale.

    d = 1e-5 is about the optimum d ~ (EPS S / sup|f'''|)^(1/3). The bounds (q units, h = 1)
    are 3e-10 (wendland_c2 w') to 2e-7 (quintic w'', whose terms reach S ~ 1000); the errors
    measured are 2-91% of them (the kink bound d/2 sup|w'''| is attained at q = 0 by M4 and
    Wendland C2, where the even extension's w''' jumps by 2 sup|w'''|)."""
    d = FD_STEP
    R = float(SPEC[name][0])
    qs = np.linspace(0.0, R, 2001)
    if order == "w'":
        trunc = d * d / 6.0 * sup_abs(name, 3)
        s_max = float(np.max(term_scale(name, 0, qs)))
    elif order == "w''":
        trunc = np.array([d * d / 6.0 * sup_abs(name, 4), d / 2.0 * sup_abs(name, 3)])
        s_max = float(np.max(term_scale(name, 1, qs)))
    else:  # dW/dh
        sup = (6 * sup_abs(name, 0) + 18 * R * sup_abs(name, 1) + 9 * R ** 2 * sup_abs(name, 2)
               + R ** 3 * sup_abs(name, 3)) * (1 - d) ** -4 * float(SPEC[name][1])
        trunc = d * d / 6.0 * sup
        s_max = float(np.max(term_scale(name, 0, qs))) * float(SPEC[name][1])
    rounding = ROUNDING_ULPS * EPS * s_max / d
    return trunc, rounding


def near_breakpoint(name, q, d):
    points = sorted({float(lo) for lo, _, _ in SPEC[name][2]} | {float(SPEC[name][0])})
    return np.min(np.abs(q[:, None] - np.array(points)[None, :]), axis=1) <= d


@pytest.mark.parametrize("name", NAMES)
def test_derivatives_against_finite_differences(name):
    K = ref.KERNELS[name]
    R = K.support
    q = np.linspace(0.0, R + 0.5, 1201)
    d = FD_STEP
    qp, qm = q + d, q - d
    step = qp - qm                         # the step actually taken (exact: Sterbenz)

    def even(f):                           # w(|q|): the even extension through q = 0
        return lambda y: f(np.abs(y))

    def odd(f):                            # w'(q) sign(q): the odd extension
        return lambda y: np.sign(y) * f(np.abs(y))

    # w' from w
    fd = (even(K.w)(qp) - even(K.w)(qm)) / step
    trunc, rounding = fd_bound(name, "w'")
    err = np.abs(fd - K.dwdq(q))
    assert np.max(err) <= trunc + rounding, (float(np.max(err)), trunc, rounding)
    # w'' from w'
    fd = (odd(K.dwdq)(qp) - odd(K.dwdq)(qm)) / step
    (smooth, kink), rounding = fd_bound(name, "w''")
    near = near_breakpoint(name, q, d)
    err = np.abs(fd - K.d2wdq2(q))
    assert np.all(err <= np.where(near, kink, smooth) + rounding), float(np.max(err))
    # dW/dx and dW/dh against differences in x and in h, at three h
    for h in (0.37, 1.0, 2.9):
        x = q * h
        dd = d * h
        scale = 1.0 / (h * h)                # every bound above scales as sigma/h^2 in x and h
        xp, xm = x + dd, x - dd
        fd_x = (K.W(xp, h) - K.W(xm, h)) / (xp - xm)
        trunc, rounding = fd_bound(name, "w'")
        tol = K.sigma * scale * (trunc + rounding)
        assert np.max(np.abs(fd_x - K.dWdx(x, h))) <= tol
        hp, hm = h + dd, h - dd
        fd_h = (K.W(x, hp) - K.W(x, hm)) / (hp - hm)
        trunc, rounding = fd_bound(name, "dW/dh")
        assert np.max(np.abs(fd_h - K.dWdh(x, h))) <= scale * (trunc + rounding)


# ------------------------------------------------------------------------------- lattice sums

def lattice_sum_exact(name, s):
    """(sigma/s) sum_k w(|k|/s), every term exact (s a float, k/s a rational)."""
    R, sigma, pieces = SPEC[name]
    s = Fr(s)
    total = Fr(0)
    k = 0
    while Fr(k) / s < R:
        q = Fr(k) / s
        for lo, hi, p in pieces:
            if lo <= q < hi:
                total += (1 if k == 0 else 2) * _eval(p, q)
        k += 1
    return sigma * total / s


@pytest.mark.parametrize("name", NAMES)
def test_lattice_sum_against_exact_sum(name):
    # the twin adds float terms with math.fsum; each term carries a few ulps, so the sum is
    # within a few EPS of the exact rational sum: 1e-15 relative (4.5 EPS) bounds it.
    for s in (0.3, 0.5, 0.77, 1.0, 1.2955930620948273, 1.5, 2.0, 3.3, 7.0):
        want = float(lattice_sum_exact(name, s))
        assert ref.lattice_sum(name, s) == pytest.approx(want, rel=1e-15, abs=0)
    # a Kernel is accepted as well as its name
    assert ref.lattice_sum(ref.KERNELS[name], 1.3) == ref.lattice_sum(name, 1.3)


def test_lattice_sum_partition_of_unity():
    # B-splines M_n on the integers sum to 1 exactly: at s = 1 and s = 2 (half-integer shifts
    # included) the lattice sum of M4, M5, M6 is exactly 1 (exact rational arithmetic)...
    for name in ("cubic_spline", "quartic", "quintic"):
        for s in (1.0, 2.0, 3.0):
            assert lattice_sum_exact(name, s) == 1
            assert ref.lattice_sum(name, s) == pytest.approx(1.0, rel=2 * EPS)  # ... a few ulps
    # ... and below s = 1/R only the self term is left: sigma w(0) / s
    for name in NAMES:
        K = ref.KERNELS[name]
        s = 0.9 / K.support
        assert ref.lattice_sum(name, s) == pytest.approx(K.sigma * float(K.w(0.0)) / s, rel=EPS)


@pytest.mark.parametrize("name", NAMES)
def test_lattice_ratio_solves(name):
    K = ref.KERNELS[name]
    for eta in ETAS + (0.9, 3.7, 10.0):
        s = ref.lattice_ratio(name, eta)
        # s (1 + b(s)) = eta: the root to round-off. The residual is the rounding of the sum
        # (a few EPS) plus |g'| times half an ulp of s, g' ~ 1: measured <= 2.5 EPS; 1e-15.
        assert s * ref.lattice_sum(name, s) == pytest.approx(eta, rel=1e-15, abs=0)
        assert s > 1.0 / K.support
        # the residual changes sign across the root (it is the root, not a nearby point):
        # 1e-9 relative moves g by ~1e-9 eta, far above the residual's round-off
        assert (1 - 1e-9) * s * ref.lattice_sum(name, (1 - 1e-9) * s) < eta
        assert (1 + 1e-9) * s * ref.lattice_sum(name, (1 + 1e-9) * s) > eta
    # just above the bound sigma w(0) the root exists and lies just above 1/R
    eta_min = K.sigma * float(K.w(0.0))
    s = ref.lattice_ratio(name, eta_min * (1 + 1e-6))
    assert 1.0 / K.support < s < 1.5 / K.support


@pytest.mark.parametrize("name", NAMES)
def test_lattice_ratio_refuses_eta_without_root(name):
    K = ref.KERNELS[name]
    eta_min = K.sigma * float(K.w(0.0))
    for eta in (eta_min, 0.5 * eta_min, 0.0, -1.0, math.nan, math.inf):
        with pytest.raises(InvalidParameterError, match="eta"):
            ref.lattice_ratio(name, eta)
    with pytest.raises(InvalidParameterError):
        ref.lattice_ratio("gaussian", 1.3)
    for s in (0.0, -1.0, math.nan, math.inf):
        with pytest.raises(InvalidParameterError):
            ref.lattice_sum(name, s)


def test_m4_values_quoted_in_section_18():
    # section 18 quotes 10 decimals: h = 1.2955930621 dx and rho = 1.0034014831 m/dx at
    # eta = 1.3; 1.0017642319 (1.2), 1.0041806244 (1.5), exactly 1 at eta = 1 and 2
    s = ref.lattice_ratio("cubic_spline", 1.3)
    assert round(s, 10) == 1.2955930621
    for eta, bias in ((1.2, 1.0017642319), (1.3, 1.0034014831), (1.5, 1.0041806244)):
        assert round(ref.lattice_sum("cubic_spline", ref.lattice_ratio("cubic_spline", eta)),
                     10) == bias
    for eta in (1.0, 2.0):
        s = ref.lattice_ratio("cubic_spline", eta)
        assert s == pytest.approx(eta, rel=2 * EPS)                     # s = 1, 2 exactly
        assert ref.lattice_sum("cubic_spline", s) == pytest.approx(1.0, rel=4 * EPS)


def bias_table():
    return {name: [ref.lattice_sum(name, ref.lattice_ratio(name, eta)) for eta in ETAS]
            for name in NAMES}


def test_bias_table():
    """1 + b for a variable h (section 18.1); printed (shown with pytest -s) for the record."""
    table = bias_table()
    print("\n1 + b (variable h)  eta = " + "  ".join(f"{eta:<12}" for eta in ETAS))
    for name, row in table.items():
        print(f"  {name:<18}" + "  ".join(f"{v:.10f}" for v in row))
    for name, row in table.items():
        for eta, value in zip(ETAS, row):
            # (eta/s) = 1 + b at the root, to the root's round-off (1e-15 above)
            assert value == pytest.approx(eta / ref.lattice_ratio(name, eta), rel=2e-15)
            assert abs(value - 1.0) < 0.03      # the biases are below 2.4% (the table)


# ------------------------------------------------------------------------------- engine

@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("eta", ETAS)
def test_lattice_bias_of_the_engine(name, eta):
    # a real uniform lattice of 200 particles in [-1/2, 1/2] with m = dx (mass = "spacing"):
    # the mirror walls continue the lattice, so every particle, the end ones included, sees
    # the infinite lattice, and the twin's h solve and density sum (an independent summation,
    # over particles and images) give h = s dx and rho = (1 + b) m/dx, s = lattice_ratio.
    # 1e-12: the solve's tolerance on h (Newton converges quadratically, so the final h is
    # in fact accurate to round-off; measured at most 1.0e-14) and the round-off of the sums.
    n, width = 200, 1.0
    dx = width / n
    x, v, u, m = ref.scene("uniform", n, width, kernel=name, eta=eta, mass="spacing")
    assert np.all(m == dx)
    e = ref.Engine(x, v, u, m, width, kernel=name, eta=eta)
    s = ref.lattice_ratio(name, eta)
    bias = ref.lattice_sum(name, s)
    for i in (0, 1, n // 2, n - 2, n - 1):          # the walls and the centre
        assert e.rho[i] / (m[i] / dx) == pytest.approx(bias, rel=1e-12)
        assert e.h[i] / dx == pytest.approx(s, rel=1e-12)
    np.testing.assert_allclose(e.rho, bias * m / dx, rtol=1e-12)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("eta", (1.0, 1.2, 1.5, 2.0))
def test_lattice_masses_give_nominal_density(name, eta):
    # mass = "lattice", variable h: rho = 1 on the uniform lattice (section 18.1), to the
    # solve's tolerance and round-off as above (1e-12); every particle, walls included
    for scene_name, n, width in (("uniform", 200, 1.0), ("colliding_streams", 150, 15.0)):
        x, v, u, m = ref.scene(scene_name, n, width, kernel=name, eta=eta)
        bias = ref.lattice_sum(name, ref.lattice_ratio(name, eta))
        np.testing.assert_array_equal(m, np.full(n, width / n) / bias)
        e = ref.Engine(x, v, u, m, width, kernel=name, eta=eta)
        np.testing.assert_allclose(e.rho, 1.0, rtol=1e-12)
        np.testing.assert_allclose(e.P, 1.0, rtol=1e-12)              # isothermal, cs = 1


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("h_dx", (1.5, 0.9, 3.0))
def test_lattice_masses_fixed_h(name, h_dx):
    # a fixed h = 1.5 dx (and 0.9 dx, 3 dx): b from s = h/dx; rho = 1 to round-off of the sums
    # (no solve: ~10 EPS; 1e-13)
    n, width = 120, 1.0
    h = h_dx * width / n
    x, v, u, m = ref.scene("uniform", n, width, kernel=name, smoothing_length=h)
    np.testing.assert_array_equal(m, np.full(n, width / n) / ref.lattice_sum(name, h / (width / n)))
    e = ref.Engine(x, v, u, m, width, kernel=name, smoothing_length=h)
    np.testing.assert_allclose(e.rho, 1.0, rtol=1e-13)


@pytest.mark.parametrize("name", NAMES)
def test_shock_tube_lattice_masses(name):
    n, width = 360, 1.0
    n_left, n_right = 320, 40
    dx_l, dx_r = 0.5 / n_left, 0.5 / n_right
    # variable h: one b for both states, so the masses stay equal, and the kernel sums give the
    # nominal densities 1 and N_R/N_L = 0.125 away from the contact (|x| > 0.1 > R h_right =
    # 3 * 1.3/80), to the solve's tolerance (1e-12)
    x, v, u, m = ref.scene("shock_tube", n, width, eos="ideal", kernel=name)
    bias = ref.lattice_sum(name, ref.lattice_ratio(name, 1.3))
    np.testing.assert_array_equal(m, np.full(n, (0.5 / n_left) / bias))
    e = ref.Engine(x, v, u, m, width, eos="ideal", kernel=name)
    far = np.abs(e.x) > 0.1
    np.testing.assert_allclose(e.rho[far & (e.x < 0)], 1.0, rtol=1e-12)
    np.testing.assert_allclose(e.rho[far & (e.x > 0)], n_right / n_left, rtol=1e-12)
    np.testing.assert_allclose(e.P[far & (e.x < 0)], 1.0, rtol=1e-12)
    np.testing.assert_allclose(e.P[far & (e.x > 0)], 0.1, rtol=1e-12)
    # fixed h: each side the b of its own s = h/dx, so the masses differ slightly (section 14.4);
    # rho to round-off of the sums (1e-13) beyond R h = 0.06 of the contact
    h = 0.02
    x, v, u, m = ref.scene("shock_tube", n, width, eos="ideal", kernel=name, smoothing_length=h)
    m_l = (0.5 / n_left) / ref.lattice_sum(name, h / dx_l)
    m_r = (n_right / n_left) * dx_r / ref.lattice_sum(name, h / dx_r)  # rho_R dx_R / (1 + b_R)
    np.testing.assert_array_equal(m[:n_left], m_l)
    # the same number as the scene's (L/2)/N_L / (1 + b_R), rounded differently: 2 EPS
    np.testing.assert_allclose(m[n_left:], m_r, rtol=2 * EPS)
    e = ref.Engine(x, v, u, m, width, eos="ideal", kernel=name, smoothing_length=h)
    far = np.abs(e.x) > 0.1
    np.testing.assert_allclose(e.rho[far & (e.x < 0)], 1.0, rtol=1e-13)
    np.testing.assert_allclose(e.rho[far & (e.x > 0)], n_right / n_left, rtol=1e-13)


def test_scene_mass_rules():
    assert ref.MASS_RULES == ("lattice", "spacing")
    # spacing: the original masses, bit for bit; eta and kernel then play no part
    x, v, u, m = ref.scene("uniform", 10, 2.0, mass="spacing", eta=0.1, kernel="quintic")
    assert np.all(m == 0.2)
    _, _, _, m = ref.scene("shock_tube", 360, 1.0, mass="spacing")
    assert np.all(m == 0.5 / 320)
    # the default is lattice, M4, eta = 1.3, variable h
    _, _, _, m = ref.scene("uniform", 10, 2.0)
    bias = ref.lattice_sum("cubic_spline", ref.lattice_ratio("cubic_spline", 1.3))
    assert np.all(m == 0.2 / bias)
    # a Kernel object works like its name
    _, _, _, m2 = ref.scene("uniform", 10, 2.0, kernel=ref.KERNELS["cubic_spline"])
    assert np.array_equal(m, m2)
    with pytest.raises(InvalidParameterError, match="mass rule"):
        ref.scene("uniform", 10, 1.0, mass="unit")
    with pytest.raises(InvalidParameterError, match="kernel"):
        ref.scene("uniform", 10, 1.0, kernel="gaussian")
    with pytest.raises(InvalidParameterError, match="eta"):           # no lattice fixed point
        ref.scene("uniform", 10, 1.0, eta=0.6)
    ref.scene("uniform", 10, 1.0, eta=0.6, smoothing_length=0.1)        # a fixed h needs none
    for h in (0.0, -0.1, math.nan):
        with pytest.raises(InvalidParameterError, match="smoothing length"):
            ref.scene("uniform", 10, 1.0, smoothing_length=h)
    with pytest.warns(UserWarning, match="not a multiple of 9"):
        ref.scene("shock_tube", 100, 1.0)


@pytest.mark.parametrize("name", NAMES)
def test_h_cap_is_L_over_R(name):
    K = ref.KERNELS[name]
    x, v, u, m = ref.scene("uniform", 10, 1.0, kernel=name)
    cap = 1.0 / K.support
    e = ref.Engine(x, v, u, m, 1.0, kernel=name, smoothing_length=cap)   # h = L/R allowed
    assert np.all(e.h == cap)
    with pytest.raises(InvalidParameterError, match="L/R"):
        ref.Engine(x, v, u, m, 1.0, kernel=name, smoothing_length=np.nextafter(cap, 1.0))
    # two particles: the lattice root h = s L/2 exceeds L/R (s > 2/R for eta = 1.3, every
    # kernel), so the solve fails naming the cap
    x, v, u, m = ref.scene("uniform", 2, 1.0, kernel=name)
    assert ref.lattice_ratio(name, 1.3) * 0.5 > cap
    with pytest.raises(ConvergenceError, match="L/R"):
        ref.Engine(x, v, u, m, 1.0, kernel=name)
    # a support R h = L still sees one image per wall only: at h = L/R on the 10-particle
    # lattice the density equals the brute-force sum over the particles and one image of
    # each in each wall (round-off, 1e-13)
    x, v, u, m = ref.scene("uniform", 10, 1.0, kernel=name, mass="spacing")
    e = ref.Engine(x, v, u, m, 1.0, kernel=name, smoothing_length=cap)
    images = np.concatenate([x, -1.0 - x, 1.0 - x])
    rho = np.array([np.sum(np.tile(m, 3) * K.W(xa - images, cap)) for xa in x])
    np.testing.assert_allclose(e.rho, rho, rtol=1e-13)


# ------------------------------------------------------------------------------- C engine

def c_library():
    from sphpy._libsph import ffi, lib
    if not hasattr(lib, "sph_kernel_eval"):
        pytest.skip("the C engine does not expose sph_kernel_eval yet")
    return ffi, lib


#: twin vs C, in units of EPS: each engine's rounding is within ROUNDING_ULPS * EPS * S_j(q) of
#: the exact value (measured for the twin above); if both write section 3.2's terms, their
#: difference is within twice that. The floor of 4 EPS times the function's maximum (about
#: 1e-15 of the kernel's scale) allows for a different but equally accurate arrangement of the
#: terms where the spec's terms cancel to a small value.
C_ULPS = 2 * ROUNDING_ULPS


@pytest.mark.parametrize("name", NAMES)
def test_c_kernels_match_twin(name):
    ffi, lib = c_library()
    K = ref.KERNELS[name]
    qs = grid(name, n=1001)
    w, dw, d2w = ffi.new("double *"), ffi.new("double *"), ffi.new("double *")
    got = np.empty((3, qs.size))
    for i, q in enumerate(qs):
        assert lib.sph_kernel_eval(name.encode(), float(q), w, dw, d2w) == 0
        got[:, i] = w[0], dw[0], d2w[0]
    for j, f in enumerate((K.w, K.dwdq, K.d2wdq2)):
        want = f(qs)
        floor = 4 * EPS * float(np.max(np.abs(want)))
        tol = C_ULPS * EPS * term_scale(name, j, qs) + floor
        err = np.abs(got[j] - want)
        assert np.all(err <= tol), (name, j, qs[np.argmax(err - tol)], float(np.max(err)))
        assert np.all(got[j][qs >= K.support] == 0.0)               # exact compact support
    assert lib.sph_kernel_eval(b"gaussian", 0.5, w, dw, d2w) != 0


@pytest.mark.parametrize("name", NAMES)
def test_c_lattice_functions_match_twin(name):
    # a sum of up to R s ~ 10 terms added in different orders: ~10 EPS apart; the root's
    # condition number s g'/g is ~1, so s differs by as little. 1e-13 leaves a wide margin.
    ffi, lib = c_library()
    s_out = ffi.new("double *")
    for s in (0.3, 0.77, 1.0, 1.3, 2.0, 3.3):
        assert lib.sph_lattice_sum(name.encode(), s) == pytest.approx(
            ref.lattice_sum(name, s), rel=1e-13)
    for eta in ETAS:
        assert lib.sph_lattice_ratio(name.encode(), eta, s_out) == 0
        assert s_out[0] == pytest.approx(ref.lattice_ratio(name, eta), rel=1e-13)
    K = ref.KERNELS[name]
    # no root below sigma w(0) (0.999 of it, so that the two engines' rounding of the bound
    # itself plays no part)
    for eta in (0.999 * K.sigma * float(K.w(0.0)), 0.0):
        assert lib.sph_lattice_ratio(name.encode(), eta, s_out) != 0
    assert math.isnan(lib.sph_lattice_sum(b"gaussian", 1.3))
