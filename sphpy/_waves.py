"""What the Riemann solutions (sphpy.exact, sphpy.exact_isothermal) say of their waves alike."""

import math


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
