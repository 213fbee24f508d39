"""Exceptions raised by sphpy, for both engines.

The hierarchy follows the C engine's status codes (csrc/sph_error.h): every
exception is an `SPHError`; bad input is also a `ValueError`; a run that
fails numerically is a `NumericalError` (also a `RuntimeError`) that carries
the simulation time, the particle index and the quantity that failed.  Each
class's `code` is the library's own status code (GSL's), read from the
compiled engine; without it (the numpy twin alone) the codes are None.
`show_warning` is how the command-line front ends print a warning.
"""

from __future__ import annotations

import sys

try:
    from ._libsph import lib as _lib
except ImportError:  # no compiled engine
    _lib = None


def _status(name):
    return getattr(_lib, name) if _lib is not None else None


class SPHError(Exception):
    """Base class of every sphpy error. `code` is the engine's status code."""

    code = None

    def __init__(self, message: str, code: int | None = None):
        super().__init__(message)
        if code is not None:
            self.code = code


class InvalidParameterError(SPHError, ValueError):
    """A parameter or input array was rejected before any computation."""

    code = _status("GSL_EINVAL")


class NumericalError(SPHError, RuntimeError):
    """A run failed numerically; the state is rolled back to the last good step.

    Attributes: `t` (time of the last good state), `particle` (index in
    position order, or None), `quantity` (name such as "rho", "u", "h", "dt")
    and `value` (the offending value, or None).
    """

    code = _status("GSL_ERUNAWAY")

    def __init__(self, message, code=None, t=None, particle=None, quantity=None, value=None):
        super().__init__(message, code)
        self.t = t
        self.particle = particle
        self.quantity = quantity
        self.value = value


class ConvergenceError(NumericalError):
    """The smoothing-length solve did not converge or left (0, L/2]."""

    code = _status("GSL_EMAXITER")


class TimestepError(NumericalError):
    """The timestep fell below its floor or the step limit was reached."""

    code = _status("GSL_ETOL")


class OutputError(SPHError, OSError):
    """An output file could not be opened or written."""

    code = _status("GSL_EFAILED")


class FormatError(SPHError, ValueError):
    """A TSV output file or energy log is truncated, corrupt or not ours.

    Raised by `sphpy.io.read_tsv` and `sphpy.io.read_energy_log` for every
    kind of bad content (never another exception type). The message names
    the file, the 1-based line number and what was expected there; the same
    facts are kept as the attributes `path` (str or None) and `line` (int or
    None).
    """

    code = _status("GSL_EFAILED")

    def __init__(self, message, code=None, path=None, line=None):
        super().__init__(message, code)
        self.path = path
        self.line = line


class EngineMemoryError(SPHError, MemoryError):
    """The engine could not allocate its particles."""

    code = _status("GSL_ENOMEM")


def show_warning(message, category, filename, lineno, file=None, line=None):
    """Each line of a warning as one line `sphpy: warning: ...` on stderr (a `warnings.showwarning`)."""
    for text in str(message).splitlines() or [""]:
        print(f"sphpy: warning: {text}", file=sys.stderr if file is None else file)
