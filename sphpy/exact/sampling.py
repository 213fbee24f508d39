"""What the exact solutions share: a solution sampled at positions x and time t (`Profiles`), the
checked arguments of a Riemann solution's sampling and its waves' positions (`WavePositions`)."""

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameterError


@dataclass(frozen=True)
class Profiles:
    """A solution sampled at positions x, time t: the arrays rho, v, P, u (x's shape)."""

    x: np.ndarray
    t: float
    rho: np.ndarray
    v: np.ndarray
    P: np.ndarray
    u: np.ndarray


def sample_points(x, t, x0):
    """The checked arguments of a Riemann solution's sampling: x as a finite
    float array, t >= 0 and x0 finite, as floats."""
    t, x0 = float(t), float(x0)
    if not (math.isfinite(t) and t >= 0.0):
        raise InvalidParameterError(f"t must be finite and >= 0, got {t}")
    if not math.isfinite(x0):
        raise InvalidParameterError(f"x0 must be finite, got {x0}")
    xa = np.asarray(x, dtype=float)
    if not np.all(np.isfinite(xa)):
        raise InvalidParameterError("x contains non-finite positions")
    return xa, t, x0


class WavePositions:
    """For a solution with left_/right_wave, their head speeds, x0 and t (a mixin of the dataclasses)."""

    @property
    def left_shock_speed(self) -> float:
        return self.left_head_speed if self.left_wave == "shock" else math.nan

    @property
    def right_shock_speed(self) -> float:
        return self.right_head_speed if self.right_wave == "shock" else math.nan

    def position(self, speed: float) -> float:
        """Position at time t of a wave moving at `speed` from x0."""
        return self.x0 + speed * self.t
