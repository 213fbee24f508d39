"""The linear sound wave (docs/physics.md 14.5 and 17.4).

rho = 1 + A sin k(x - ct), v = A c sin k(x - ct), to first order in A.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InvalidParameterError
from .ideal import check_gamma
from .sampling import Profiles


@dataclass(frozen=True)
class SoundWaveSolution(Profiles):
    """The linear sound wave of the `sound_wave` scene (docs/physics.md 14.5, 17.4) at x, t."""

    sound_speed: float
    amplitude: float
    width: float

    @property
    def period(self) -> float:
        return self.width / self.sound_speed


def sound_wave(x, t, width=1.0, amplitude=1e-4, gamma=5.0 / 3.0, eos="isothermal", cs=1.0) -> SoundWaveSolution:
    """The wave rho = 1 + A sin k(x - c t), v = A c sin k(x - c t), k = 2 pi/width (first order in A).

    Ideal gas: c = sqrt(gamma) (rho0 = P0 = 1), P = 1 + gamma A sin(...), u =
    P/((gamma - 1) rho).  Isothermal: c = cs, P = cs^2 rho, u = 1/(gamma - 1)
    (carried unchanged).
    """
    g = check_gamma(gamma)
    width, A, t = float(width), float(amplitude), float(t)
    for name, q in (("width", width), ("amplitude", A), ("t", t)):
        if not math.isfinite(q):
            raise InvalidParameterError(f"{name} = {q} is not finite")
    if width <= 0.0:
        raise InvalidParameterError(f"width must be > 0, got {width}")
    xa = np.asarray(x, dtype=float)
    if eos == "ideal":
        c = math.sqrt(g)
    elif eos == "isothermal":
        c = float(cs)
        if not (math.isfinite(c) and c > 0.0):
            raise InvalidParameterError(f"cs must be a finite number > 0, got {cs}")
    else:
        raise InvalidParameterError(f"eos must be 'ideal' or 'isothermal', got {eos!r}")
    phase = A * np.sin(2.0 * math.pi / width * (xa - c * t))
    rho = 1.0 + phase
    if eos == "ideal":
        P = 1.0 + g * phase
        u = P / ((g - 1.0) * rho)
    else:
        P = c * c * rho
        u = np.full(xa.shape, 1.0 / (g - 1.0))
    return SoundWaveSolution(x=xa, t=t, rho=rho, v=c * phase, P=P, u=u, sound_speed=c, amplitude=A, width=width)
