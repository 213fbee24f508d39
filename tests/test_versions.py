"""The walks over lanes of particles are compiled in three versions (AVX-512,
AVX2, baseline x86-64; SPH_VECTOR_CLONES in csrc/sph_kernel.h) and the
machine's widest is picked when the library loads.  docs/physics.md 13.5
promises the same results from each: here the binary built with one version
alone, baseline or AVX2, writes the default build's output byte for byte.
Each runs what the lanes touch: the density solve, the pair walks of both
force passes, walls and a periodic box, a switch, two threads."""

import os
import platform
import subprocess

import pytest

from conftest import ROOT

RUNS = {
    "sod_rk2": ["-N", "900", "-e", "ideal", "--gamma", "1.4", "-t", "0.05", "-m", "rk2"],
    "sod_leapfrog_wendland": ["-N", "900", "-e", "ideal", "--gamma", "1.4", "-t", "0.05",
                              "-m", "leapfrog", "-k", "wendland_c2", "--eta", "0.95"],
    "wave_quartic": ["-N", "500", "-i", "sound_wave", "-e", "ideal", "-m", "leapfrog",
                     "-k", "quartic", "-t", "0.1"],
    "leblanc_mm97": ["-N", "400", "-i", "leblanc", "-t", "0.05", "--viscosity", "mm97"],
    # Two threads (loops of 4096 particles and more run in parallel) and cd10's pass.
    "threads_cd10": ["-N", "20007", "-e", "ideal", "-t", "0.002", "--viscosity", "cd10"],
}


def cpu_flags():
    try:
        with open("/proc/cpuinfo") as f:
            return next((line.split(":", 1)[1].split() for line in f
                         if line.startswith("flags")), [])
    except OSError:
        return []


LEVELS = [pytest.param("x86-64", id="baseline"),
          pytest.param("x86-64-v3", id="avx2", marks=pytest.mark.skipif(
              "avx2" not in cpu_flags() or "fma" not in cpu_flags(),
              reason="this machine cannot run AVX2 code"))]


@pytest.mark.skipif(platform.machine() != "x86_64", reason="the versions are x86-64's")
@pytest.mark.parametrize("level", LEVELS)
def test_each_version_writes_the_default_builds_output(level, tmp_path):
    one = ROOT / "build" / "versions" / f"SPH-{level}"
    subprocess.run(["make", "-s", "-C", str(ROOT), "build/SPH", str(one.relative_to(ROOT))],
                   check=True, capture_output=True)
    env = dict(os.environ, SPH_THREADS="2")  # two threads whatever the load (13.6)
    for name, args in RUNS.items():
        outputs = []
        for binary in (ROOT / "build" / "SPH", one):
            out = tmp_path / f"{name}-{binary.name}.tsv"
            subprocess.run([str(binary), *args, "-q", "-f", str(out)], check=True, env=env)
            outputs.append(out.read_bytes())
        assert outputs[0] == outputs[1], f"{name}: {level} differs from the default build"
