"""The run engine: `Simulation` (simulation.py, the one class a user drives) over either engine: the
compiled C engine of csrc/ through cffi (c_engine.py), or `twin`, the independent pure-numpy twin of
that engine which cross-checks it (twin/, one module per file of csrc/)."""
