"""The rule of a run's dump times (docs/physics.md 16), as csrc/sph_run.c's sph_dump_count and
sph_dump_time: the twin has no run loop of its own (`Simulation.run` drives both engines), only
the schedule it is given.
"""

import math

from ...errors import InvalidParameterError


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
