"""How long the quick figures take (`sphpy figures --quick`, the set
tests/test_figures.py checks): wall and CPU time, with the machine's load,
a number to compare, never a test's limit (issue 26: a 120 s limit in the
test failed a correct change when a loaded machine took 206 s).

    .venv/bin/python bench/figures_time.py [--jobs 2] [--out bench/results]

Prints the times and writes bench/results/figures_time-<date>.json: wall
seconds of `make_figures(quick=True)`, CPU seconds of this process and its
children (the jobs' processes and the sweeps' cells), the phases the
figures' own summary records (sweeps, computations, front and atlas) and
`uptime` and `top` before and after.
"""

import argparse
import datetime
import json
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

from run import RESULTS, machine_load

from sphpy.pictures import figures


def cpu_seconds():
    """CPU time (user + system) of this process and its waited-for children."""
    return sum(u.ru_utime + u.ru_stime for u in (resource.getrusage(resource.RUSAGE_SELF),
                                                 resource.getrusage(resource.RUSAGE_CHILDREN)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--jobs", type=int, default=2, help="processes of the figures (2, as the test)")
    parser.add_argument("--out", type=Path, default=RESULTS, help="where the JSON goes")
    args = parser.parse_args()
    load_before = machine_load()
    cpu0, wall0 = cpu_seconds(), time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        figures.make_figures(tmp, quick=True, jobs=args.jobs)
        wall, cpu = time.perf_counter() - wall0, cpu_seconds() - cpu0
        summary = json.loads((Path(tmp) / figures.SUMMARY).read_text())
    phases = {k: summary[k] for k in ("sweep_seconds", "compute_seconds", "front_atlas_seconds",
                                      "total_seconds")}
    results = {"jobs": args.jobs, "wall_seconds": wall, "cpu_seconds": cpu, "phases": phases,
               "cpus": os.cpu_count(), "load_before": load_before, "load_after": machine_load()}
    print(f"quick figures, {args.jobs} jobs: {wall:.1f} s wall, {cpu:.1f} s CPU "
          f"(sweeps {phases['sweep_seconds']:.1f} s, all computations {phases['compute_seconds']:.1f} s, "
          f"front and atlas {phases['front_atlas_seconds']:.1f} s)")
    print(f"load before: {load_before['uptime']}\nload after:  {results['load_after']['uptime']}")
    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / f"figures_time-{datetime.datetime.now().strftime('%Y%m%d-%H%M%S')}.json"
    path.write_text(json.dumps(results, indent=1) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
