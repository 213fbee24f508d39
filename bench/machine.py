"""What a benchmark ran on, for every results file and table: the CPU model,
its vector flags, the version of the density and pair walks that the engine
runs there (csrc/sph_kernel.h: SPH_VECTOR_CLONES, one of AVX-512, AVX2 and
baseline x86-64 picked at load; sph_walks_version reports the choice, and
build/bench_steps prints it), and the load.
"""

import os
import platform
import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
STEPS = ROOT / "build" / "bench_steps"
# The flags that decide which version of the walks can run (x86-64-v3: AVX2, FMA, BMI2 and
# more; v4: AVX-512 F, BW, CD, DQ, VL), and ARM's vectors (NEON is "asimd").
VECTOR_FLAGS = ("sse2", "sse4_2", "avx", "avx2", "fma", "bmi2", "avx512f", "avx512bw",
                "avx512cd", "avx512dq", "avx512vl", "asimd", "sve", "sve2")


def cpu():
    """(model name, [vector flags]) from /proc/cpuinfo (platform's guess elsewhere)."""
    model, flags = platform.processor() or platform.machine(), set()
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return model, []
    names = re.findall(r"^(?:model name|Hardware|cpu model)\s*:\s*(.+)$", text, re.M)
    found = re.search(r"^(?:flags|Features)\s*:\s*(.+)$", text, re.M)
    if names:
        model = names[0].strip()
    if found:
        flags = set(found.group(1).split())
    return model, [f for f in VECTOR_FLAGS if f in flags]


def walks_of(binary):
    """The version of the walks that `binary` runs here: build/bench_steps says
    (sph_walks_version); a binary of build/versions has the one version its name
    gives (build/versions/SPH-LEVEL, compiled with -march=LEVEL); build/SPH has the
    library of build/bench_steps, so its choice."""
    binary = Path(binary)
    level = re.fullmatch(r"SPH-(.+)", binary.name)
    if binary.parent.name == "versions" and level:
        return f"{level.group(1)} (one version)"
    steps = binary if binary.name == "bench_steps" else binary.parent / "bench_steps"
    if not steps.exists():
        subprocess.run(["make", "-s", "-C", str(steps.parent.parent), "build/bench_steps"],
                       check=True)
    done = subprocess.run([str(steps), "100", "euler", "cubic_spline", "1"],
                          capture_output=True, text=True, check=True)
    found = re.search(r'"walks": "([^"]*)"', done.stdout)
    return found.group(1) if found else "unknown (no sph_walks_version in this build)"


def load():
    top = subprocess.run(["top", "-bn1"], capture_output=True, text=True).stdout.splitlines()
    return {"uptime": subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip(),
            "top": top[:15]}


def describe(binary=STEPS):
    """The machine's record: CPU model, vector flags, the walks `binary` runs, cores."""
    model, flags = cpu()
    return {"cpu": model, "vector_flags": flags, "walks": walks_of(binary),
            "cpus": os.cpu_count(), "platform": platform.platform()}


def line(info):
    """One line of `describe`'s record, for the tables."""
    return (f"machine: {info['cpu']}, {info['cpus']} CPUs; vector flags "
            f"{' '.join(info['vector_flags']) or 'none known'}; walks {info['walks']}")
