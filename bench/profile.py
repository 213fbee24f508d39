"""Where a step's time goes, pass by pass (issue 14): the Sod shock tube
(gamma 1.4, cubic spline, eta 1.2, variable h, one thread) at N = 1e5,
rk2 and leapfrog, under `perf record -e cpu-clock` (time) and
`valgrind --tool=callgrind` (instructions), steps only (build/bench_steps,
bench/steps.c: 3 untimed steps, then the timed ones).

    .venv/bin/python bench/profile.py OUT.txt [--n N] [--steps K] [--binary B]

(--binary: another build of bench/steps.c, e.g. of an older commit.)

The engine's static functions are its passes; they are mapped to passes by
name below.  Per pair: the density visits 4 neighbours besides itself per
kernel sum, the forces 2 pairs per particle (counted on this state: |x_ab|
< 2 h_a, and < 2 max(h_a, h_b), 3 steps in).
"""

import argparse
import collections
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import machine

ROOT = Path(__file__).resolve().parent.parent
STEPS = ROOT / "build" / "bench_steps"
PASSES = [  # (pass, symbols)
    ("density / h solve", ("solve_range", "fixed_range")),
    ("forces: pairs", ("visit_chunk", "visit_images", "visit_ends")),
    ("forces: prepare, finish", ("prepare_range", "sph_forces_prepare", "finish_range")),
    ("EOS", ("ideal_pressure", "isothermal_pressure")),
    ("checks", ("check_field", "check_state", "state_within", "all_within")),
    ("timestep", ("sph_timestep", "limits_range")),
    ("sort", ("sph_particles_sort",)),
    ("integrator updates, save", ("advance_range", "drift_range", "kick_range",
                                  "cblas_dcopy", "sph_particles_save")),
]
DENSITY_NEIGHBOURS, FORCE_PAIRS = 4, 2  # per particle (see the top)


def pass_of(symbol):
    base = symbol.split(".")[0]
    for name, symbols in PASSES:
        if base in symbols:
            return name
    return "other"


def perf_shares(args, tmp):
    """Per pass: the fraction of the samples of the steps' process."""
    if shutil.which("perf") is None:
        return None
    data = os.path.join(tmp, "perf.data")
    run = subprocess.run(["perf", "record", "-q", "-e", "cpu-clock", "-F", "4000", "-o", data,
                          *args], capture_output=True, text=True)
    if run.returncode != 0:
        return None
    report = subprocess.run(["perf", "report", "-i", data, "--stdio", "--sort", "symbol"],
                            capture_output=True, text=True).stdout
    shares = collections.Counter()
    for line in report.splitlines():
        m = re.match(r"\s*([\d.]+)%\s+\[[.k]\]\s+(\S+)", line)
        if m:
            shares[pass_of(m.group(2))] += float(m.group(1)) / 100
    return shares, run.stdout


def callgrind_instructions(args, tmp, n, steps):
    """Per pass: instructions per particle per step (the steps alone)."""
    out = os.path.join(tmp, "callgrind.out")
    subprocess.run(["valgrind", "--tool=callgrind", "--toggle-collect=sph_sim_step",
                    f"--callgrind-out-file={out}", *args], capture_output=True, check=True)
    text = subprocess.run(["callgrind_annotate", "--threshold=100", "--auto=no", out],
                          capture_output=True, text=True, check=True).stdout
    per = collections.Counter()
    for line in text.splitlines():
        m = re.match(r"\s*([\d,]+) \([ \d.]+%\)\s+(\S+)", line)
        if m and m.group(2) != "PROGRAM":
            symbol = m.group(2).split(":")[-1]
            per[pass_of(symbol)] += int(m.group(1).replace(",", "")) / n / (steps + 3)
    return per


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out")
    parser.add_argument("--n", type=int, default=100_000)
    parser.add_argument("--steps", type=int, default=100)
    parser.add_argument("--binary", type=Path)
    args = parser.parse_args(argv)
    if args.binary is None:
        subprocess.run(["make", "-s", "-C", str(ROOT), "build/bench_steps"], check=True)
    steps = args.binary or STEPS
    lines = [f"# bench/profile.py: Sod gamma 1.4, cubic spline, eta 1.2, variable h, "
             f"one thread, N = {args.n}",
             "# " + machine.line(machine.describe(steps)),
             "# " + subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()]
    for integrator in ("rk2", "leapfrog"):
        with tempfile.TemporaryDirectory() as tmp:
            cmd = [str(steps), str(args.n), integrator, "cubic_spline"]
            perf = perf_shares(cmd + [str(args.steps)], tmp)
            cg_steps = max(3, args.steps // 10)
            instr = callgrind_instructions(cmd + [str(cg_steps)], tmp, args.n, cg_steps)
        timing = perf[1].strip() if perf else "(no perf)"
        ns = float(re.search(r'"cpu_ns": ([\d.e+]+)', timing).group(1)) if perf else None
        evals = 2 if integrator == "rk2" else 1
        lines += ["", f"## {integrator}: {timing}",
                  f"{'pass':28s} {'time %':>7s} {'ns/particle/step':>17s} {'instr/particle/step':>20s}"]
        for name in [p for p, _ in PASSES] + ["other"]:
            share = perf[0].get(name, 0.0) if perf else None
            lines.append(f"{name:28s} {'-' if share is None else f'{100 * share:6.1f}':>7s} "
                         f"{'-' if ns is None else f'{share * ns:.1f}':>17s} "
                         f"{instr.get(name, 0.0):20.0f}")
        lines.append(f"{'total':28s} {'':7s} {'-' if ns is None else f'{ns:.1f}':>17s} "
                     f"{sum(instr.values()):20.0f}")
        if perf:
            d, f = perf[0]["density / h solve"] * ns, perf[0]["forces: pairs"] * ns
            lines.append(
                f"per neighbour of the density sum: {d / evals / DENSITY_NEIGHBOURS:.2f} ns, "
                f"{instr['density / h solve'] / evals / DENSITY_NEIGHBOURS:.0f} instructions "
                f"(the solve's logic included); per force pair: "
                f"{f / evals / FORCE_PAIRS:.2f} ns, "
                f"{instr['forces: pairs'] / evals / FORCE_PAIRS:.0f} instructions")
    text = "\n".join(lines) + "\n"
    Path(args.out).write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
