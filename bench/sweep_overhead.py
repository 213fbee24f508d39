"""The per-cell overhead of a sweep (sphpy/studies/sweeps.py) against a bare
Simulation.run of the same cells, on the local pool and on a Dask
LocalCluster (issue 15: target <= 50 ms per cell).

    .venv/bin/python bench/sweep_overhead.py [--cells 40] [--n 90]

The cells: Sod, ideal gas, to t = 0.2, N = --n, cfl = 0.1 ... 0.25 (distinct
cells, the same work).  Bare: construction and `run` of each cell here, one
after the other.  Sweep: one worker (local) or one Dask worker process with
one thread, so that nothing runs in parallel; the overhead per cell is
(sweep time - bare time) / cells, and the machinery's alone (sweep time -
the cells' own wall_time column) / cells; the cells' wall time includes
the per-step energy and momentum checks that bare runs do not make.  The
machine is shared: run it twice.
"""

import argparse
import os
import tempfile
import time
import warnings

import sphpy
from sphpy.studies import sweeps


def bare(cells):
    t0 = time.perf_counter()
    for c in cells:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            sim = sphpy.Simulation(**{k: v for k, v in c.items() if k != "until"})
        sim.run(c["until"], progress=False)
    return time.perf_counter() - t0


def timed_sweep(path, grid, **kw):
    t0 = time.perf_counter()
    sphpy.sweep(path, **kw, **grid)
    return time.perf_counter() - t0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cells", type=int, default=40)
    parser.add_argument("--n", type=int, default=90)
    args = parser.parse_args()
    cfls = [round(0.1 + 0.15 * i / (args.cells - 1), 6) for i in range(args.cells)]
    grid = dict(scene="shock_tube", eos="ideal", until=0.2, n=args.n, cfl=cfls)
    cells = sweeps.grid_cells(grid)
    os.environ["OMP_NUM_THREADS"] = "1"  # as in the sweep's workers (read by the engine at load)
    b = bare(cells)
    tmp = tempfile.mkdtemp(prefix="sphpy-sweep-bench-")
    local = timed_sweep(os.path.join(tmp, "local.csv"), grid, workers=1)
    from dask.distributed import Client, LocalCluster
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        warm = timed_sweep(os.path.join(tmp, "warm.csv"), dict(grid, cfl=0.3), scheduler=client)
        dask = timed_sweep(os.path.join(tmp, "dask.csv"), grid, scheduler=client)
    in_cell = {name: sum(r["wall_time"] for r in sweeps.read_table(os.path.join(tmp, f"{name}.csv")))
               for name in ("local", "dask")}
    print(f"{len(cells)} cells, N = {args.n}: bare Simulation.run {1e3 * b / len(cells):.2f} ms per cell "
          f"(the sweep's wall_time column: local {1e3 * in_cell['local'] / len(cells):.2f} ms, "
          f"Dask {1e3 * in_cell['dask'] / len(cells):.2f} ms)")
    for name, total, note in (("local pool, 1 worker", local, "worker start included"),
                              ("Dask LocalCluster, 1 worker", dask,
                               f"its runner started by a first sweep of 1 cell, {warm:.2f} s")):
        key = "local" if name.startswith("local") else "dask"
        print(f"{name}: {1e3 * total / len(cells):.2f} ms per cell; overhead against bare "
              f"{1e3 * (total - b) / len(cells):.2f} ms, outside the cells' own wall time "
              f"{1e3 * (total - in_cell[key]) / len(cells):.2f} ms per cell ({note})")


if __name__ == "__main__":
    main()
