"""sphpy: one-dimensional smoothed particle hydrodynamics.

A C engine written against GSL (`Simulation(engine="c")`), an independent
numpy twin of the same equations (`engine="python"`), exact solutions to test
both against (`sphpy.exact`) and the TSV output format of the 2022 report
(`read_tsv`).  `Simulation` and `convergence` load the compiled engine on
first use, so `sphpy.exact` and `sphpy.io` work without it.
"""

from . import exact
from .errors import (ConvergenceError, EngineMemoryError, FormatError,
                     InvalidParameterError, NumericalError, OutputError,
                     SPHError, TimestepError)
from .io import read_tsv

__version__ = "0.1.0"

__all__ = ["Simulation", "scene_defaults", "convergence", "sweep", "read_tsv", "exact", "SPHError",
           "InvalidParameterError", "NumericalError", "ConvergenceError",
           "TimestepError", "OutputError", "FormatError", "EngineMemoryError",
           "__version__"]


def __getattr__(name):
    if name == "Simulation":
        from .engine.simulation import Simulation
        return Simulation
    if name == "scene_defaults":
        from .engine.simulation import scene_defaults
        return scene_defaults
    if name == "sweep":
        from .studies.sweeps import sweep
        return sweep
    if name == "convergence":
        from .studies.convergence import convergence
        return convergence
    raise AttributeError(f"module 'sphpy' has no attribute {name!r}")
