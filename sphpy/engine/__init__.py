"""The run engine: `Simulation` (simulation.py) over either engine, the compiled C engine through
cffi (c_engine.py) or the numpy twin (twin/, one module per file of csrc/)."""
