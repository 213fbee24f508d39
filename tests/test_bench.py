"""The benchmark script runs (bench/run.py --tiny: N = 1e3, one repeat, a
few seconds) and writes every measurement of issue 14.  No timing is
asserted: the numbers depend on the machine and its load."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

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
    # Every table and the results file name the machine: the CPU, its vector flags and the
    # version of the walks that ran (the dispatch's choice; bench/machine.py).
    machine = results["machine"]
    assert machine["cpu"] and machine["walks"] in {"x86-64-v4", "x86-64-v3", "x86-64", "one version"}
    flags = set(machine["vector_flags"])
    if "avx512f" not in flags:
        assert machine["walks"] != "x86-64-v4"
    if "avx2" not in flags:
        assert machine["walks"] not in {"x86-64-v4", "x86-64-v3"}
    assert {case["walks"] for case in results["steps"]["cases"]} == {machine["walks"]}
    titles = [line for line in done.stdout.splitlines() if line and line[0].isdigit()]
    assert done.stdout.count("[machine: ") == len(titles) == 4  # --tiny: no threads table


def test_compare_times_a_binary_per_step(tmp_path):
    """bench/compare.py's timing of one binary: the step count from the energy log, a
    per-step CPU time from the difference of a short and a long run; an integrator the
    binary refuses (exit 2) is None, a case left out of the comparison."""
    sys.path.insert(0, str(ROOT / "bench"))
    import compare
    binary = ROOT / "build" / "SPH"
    ends = compare.durations(binary, 1000, "rk2", "cubic_spline", tmp_path)
    assert 0 < ends[0] < ends[1]
    short = compare.run(binary, 1000, "rk2", "cubic_spline", ends[0], tmp_path)
    assert short[1] >= 3 and compare.per_step_ns(binary, 1000, "rk2", "cubic_spline", ends,
                                                  tmp_path) > 0
    assert compare.run(binary, 100, "leapfrg", "cubic_spline", 1e-4, tmp_path) is None


@pytest.mark.slow
def test_compare_against_a_commit(tmp_path):
    """--compare HEAD builds HEAD beside the tree and writes one ratio per case and binary."""
    done = subprocess.run([sys.executable, str(ROOT / "bench" / "run.py"), "--compare", "HEAD",
                           "--sizes", "2000", "--integrators", "rk2", "--kernels", "wendland_c2",
                           "--rounds", "1", "--out", str(tmp_path)],
                          capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, done.stderr
    record = json.loads(next(tmp_path.glob("compare-*.json")).read_text())
    assert [c["ratio"]["median"] > 0 for c in record["cases"]] == [True]
    assert record["walks"]["HEAD"] == record["machine"]["walks"]
