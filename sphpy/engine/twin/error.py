"""The twin's record of a failed check (as csrc/sph_error.c's sph_error_failure): the
quantity, the particle and the value, and what failed (docs/physics.md 15.2). The engine
(sim.py) turns it into a NumericalError with the time of the step."""


class Failure(Exception):
    """Internal: a failed check, turned into a NumericalError with the right time."""

    def __init__(self, quantity, particle, value, what):
        super().__init__(what)
        self.quantity, self.particle, self.value, self.what = quantity, particle, value, what
