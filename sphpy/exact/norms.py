"""Error norms (docs/physics.md 17.3): per-entry (per-particle) means.

L1 = mean |d|, L2 = sqrt(mean d^2), Linf = max |d|, over an optional boolean mask; `window` and
`interior` make the masks.
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidParameterError


def _diff(values, exact, mask=None):
    a = np.asarray(values, dtype=float)
    b = np.asarray(exact, dtype=float)
    if a.shape != b.shape:
        raise InvalidParameterError(f"values and exact have different shapes {a.shape} and {b.shape}")
    d = (a - b).ravel()
    if mask is not None:
        m = np.asarray(mask)
        if m.dtype != bool:
            raise InvalidParameterError(f"mask must be a boolean array, got dtype {m.dtype}")
        if m.shape != a.shape:
            raise InvalidParameterError(f"mask shape {m.shape} differs from the values' shape {a.shape}")
        d = d[m.ravel()]
    if d.size == 0:
        raise InvalidParameterError("no entries to compare (empty array or empty mask)")
    return d


def l1(values, exact, mask=None) -> float:
    """Mean absolute difference over the (masked) entries."""
    return float(np.mean(np.abs(_diff(values, exact, mask))))


def l2(values, exact, mask=None) -> float:
    """Root mean square difference over the (masked) entries."""
    d = _diff(values, exact, mask)
    return float(np.sqrt(np.mean(d * d)))


def linf(values, exact, mask=None) -> float:
    """Largest absolute difference over the (masked) entries."""
    return float(np.max(np.abs(_diff(values, exact, mask))))


def errors(x, values, exact_values, mask=None) -> dict:
    """{'l1', 'l2', 'linf', 'n'} of values - exact_values at positions x.

    mask: None (all entries), a boolean array of x's shape, or a (lo, hi)
    tuple meaning `window(x, lo, hi)`.  Non-finite values propagate as nan.
    'n' is the number of entries compared.
    """
    xa = np.asarray(x, dtype=float)
    if xa.shape != np.shape(values):
        raise InvalidParameterError(f"x has shape {xa.shape} but values have shape {np.shape(values)}")
    if isinstance(mask, tuple):
        if len(mask) != 2:
            raise InvalidParameterError(f"a window mask is a (lo, hi) pair, got {mask!r}")
        mask = window(xa, mask[0], mask[1])
    d = _diff(values, exact_values, mask)
    ad = np.abs(d)
    return dict(l1=float(np.mean(ad)), l2=float(np.sqrt(np.mean(d * d))), linf=float(np.max(ad)), n=int(d.size))


def window(x, lo, hi) -> np.ndarray:
    """Boolean mask lo < x < hi (open interval)."""
    xa = np.asarray(x, dtype=float)
    return (xa > lo) & (xa < hi)


def interior(x, width, margin) -> np.ndarray:
    """Mask excluding `margin` next to both walls of the box [-width/2, width/2]."""
    if not margin >= 0.0 or not 2.0 * margin < width:
        raise InvalidParameterError(f"need 0 <= margin < width/2, got margin = {margin}, width = {width}")
    return window(x, -0.5 * width + margin, 0.5 * width - margin)
