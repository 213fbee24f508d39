"""Shared fixtures: the built binary and a runner for it."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
BINARY = ROOT / "build" / "SPH"

# Toro (2009) table 4.1: the five Riemann problems' (rho, v, P) left and
# right and their output times (gamma 1.4; Toro puts the diaphragm at 0.5).
TORO = {
    1: ((1.0, 0.0, 1.0), (0.125, 0.0, 0.1), 0.25),
    2: ((1.0, -2.0, 0.4), (1.0, 2.0, 0.4), 0.15),
    3: ((1.0, 0.0, 1000.0), (1.0, 0.0, 0.01), 0.012),
    4: ((1.0, 0.0, 0.01), (1.0, 0.0, 100.0), 0.035),
    5: ((5.99924, 19.5975, 460.894), (5.99242, -6.19633, 46.0950), 0.035),
}


@pytest.fixture(scope="session")
def binary():
    """Path of build/SPH, built by `make` (the test command runs it first)."""
    if not BINARY.exists():
        subprocess.run(["make", "-C", str(ROOT), "build/SPH"], check=True,
                       capture_output=True)
    return BINARY


@pytest.fixture
def run_binary(binary, tmp_path):
    """Run build/SPH with arguments in tmp_path; returns CompletedProcess."""

    def run(*args, timeout=120):
        return subprocess.run([str(binary), *map(str, args)], cwd=tmp_path,
                              capture_output=True, text=True, timeout=timeout)

    return run


def current_rss_kib():
    """This process's resident memory now (not its lifetime high-water mark,
    which an earlier, larger run would hold up and hide any leak under)."""
    with open("/proc/self/statm") as f:
        resident_pages = int(f.read().split()[1])
    return resident_pages * os.sysconf("SC_PAGE_SIZE") // 1024
