"""The run engine: `Simulation` (the one class a user drives), the cffi binding of the C
engine in csrc/, and `twin`, the independent pure-numpy twin of that engine which cross-checks it."""
