"""The benchmark script runs (bench/run.py --tiny: N = 1e3, one repeat, a
few seconds) and writes every measurement of issue 14.  No timing is
asserted: the numbers depend on the machine and its load."""
import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def test_bench_runs_and_writes_every_measurement(tmp_path):
    done = subprocess.run([sys.executable, str(ROOT / "bench" / "run.py"), "--tiny",
                           "--out", str(tmp_path)], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    results = json.loads((tmp_path / "latest.json").read_text())
    assert {"density", "steps", "threads", "memory", "accuracy"} <= results.keys()
    methods = {case["integrator"] for case in results["steps"]["cases"]}
    assert methods == {"euler", "rk2", "leapfrog"}
    assert all(case["cpu_ns"]["median"] > 0 for case in results["steps"]["cases"])
    assert results["memory"]["engine_bytes_per_particle"] > 0
    row = results["accuracy"][0]
    # The tiny run's one threshold, L1 <= 4e-3, is reached below its N cap of 2000.
    assert row["n"] is not None and row["l1"] <= row["threshold"]
