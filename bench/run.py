"""Benchmarks of the sphpy engine (issues 5 and 14): speed, scaling, memory
and the time to reach an accuracy.

    .venv/bin/python bench/run.py            # or: make bench
    .venv/bin/python bench/run.py --quick    # N up to 1e5, 3 repeats, no 1e7
    .venv/bin/python bench/run.py --tiny     # seconds: the script's own test
    .venv/bin/python bench/run.py --compare REV [--ours BINARY ...]   # against commit REV

Prints a table of each measurement and writes them all to
bench/results/bench-<date>.json and bench/results/latest.json:

1. density estimation (`Simulation.density()`: the h solve, rho and Omega)
   against N on the t = 0 shock tube, variable h and fixed h = 1.3 L / N;
2. nanoseconds per particle per step, CPU and wall, of the Sod shock tube
   (ideal gas, gamma 1.4, eta 1.2, variable h, one thread) for every
   integrator and kernel at N = 1e3 ... 1e6 (median of the repeats) and
   1e7 (once), with the spread over N;
3. one thread against two at N = 1e5 and 1e6, rk2 and leapfrog, on an idle
   machine and with the other core busy (a busy loop this script starts);
4. bytes per particle: the library's allocation (sph_sim_memory) and the
   peak resident memory of the binary `build/SPH` at N = 1e6;
5. time to accuracy: for each configuration the smallest N whose whole
   binary run (`build/SPH ... -t 0.2 -d 0.2`, one dump at the end, Sod with
   gamma 1.4) reaches L1(rho) <= 4e-3, 2.5e-3 and 1e-3 in |x| < 0.4
   against sphpy.exact.sod, and the wall and CPU time of that run; plus the
   binary's start-up (the same run with -t 0).

Steps (2., 3.) run in build/bench_steps (bench/steps.c): a fresh simulation,
3 untimed steps, then K timed ones, K = 1e7 / N, at least 3 and at most
200: an early stretch of the problem at every N (at N = 1e3 200 steps reach
t = 0.03), and a repeat lasts at most about a second (3 s at N = 1e7).  Every case runs in a
process of its own, with OMP_NUM_THREADS set to its thread count; the
repeats run in rounds, one repeat of every case per round, so that the slow
minutes of a shared machine fall on all cases alike.  The JSON keeps every
repeat ("all") besides the median and the minimum.

Every table and results file names the machine: the CPU model, its vector
flags and the version of the density and pair walks that ran (AVX-512, AVX2
or baseline x86-64: the dispatch's choice, bench/machine.py).

--compare REV builds commit REV beside the working tree and prints the ratio
of per-step CPU times, this tree's binaries (--ours: build/SPH by default;
build/versions/SPH-x86-64-v3 and build/versions/SPH-x86-64 are the AVX2 and
baseline versions alone) over REV's, in interleaved rounds (bench/compare.py),
into bench/results/compare-<date>.json.
"""

import argparse
import datetime
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import compare
import machine

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
RESULTS = HERE / "results"
STEPS = ROOT / "build" / "bench_steps"
SPH = ROOT / "build" / "SPH"
INTEGRATORS = ("euler", "rk2", "leapfrog")
KERNELS = ("cubic_spline", "quartic", "quintic", "wendland_c2", "wendland_c4", "wendland_c6")
SOD = ["-i", "shock_tube", "-e", "ideal", "--gamma", "1.4"]
THRESHOLDS = (4e-3, 2.5e-3, 1e-3)
# The configurations of the time-to-accuracy table: binary options.
CONFIGURATIONS = {
    "rk2, cubic, eta 1.2": ["-m", "rk2", "--eta", "1.2"],
    "rk2, cubic, eta 1.0": ["-m", "rk2", "--eta", "1.0"],
    "leapfrog, cubic, eta 1.2": ["-m", "leapfrog", "--eta", "1.2"],
    "leapfrog, cubic, eta 1.0, cfl 0.4": ["-m", "leapfrog", "--eta", "1.0", "--cfl", "0.4"],
    "leapfrog, cubic, eta 1.0, cfl 0.4, masses spacing":
        ["-m", "leapfrog", "--eta", "1.0", "--cfl", "0.4", "--mass", "spacing"],
    "leapfrog, quintic, eta 1.0, cfl 0.4": ["-m", "leapfrog", "-k", "quintic", "--eta", "1.0",
                                           "--cfl", "0.4"],
    "leapfrog, cubic, eta 1.0, cfl 0.4, cd10":
        ["-m", "leapfrog", "--eta", "1.0", "--cfl", "0.4", "--viscosity", "cd10"],
    # Wendland C2's lattice bias is smallest near eta 0.95 (a scan of eta 0.8 ... 1.3 at
    # N = 351 ... 567): the lowest L1 at a given N of every kernel and eta tried.
    "leapfrog, wendland_c2, eta 0.95, cfl 0.4":
        ["-m", "leapfrog", "-k", "wendland_c2", "--eta", "0.95", "--cfl", "0.4"],
    "leapfrog, wendland_c2, eta 0.95, cfl 0.4, cd10":
        ["-m", "leapfrog", "-k", "wendland_c2", "--eta", "0.95", "--cfl", "0.4",
         "--viscosity", "cd10"],
    "leapfrog, wendland_c2, eta 0.95, cfl 0.4, mm97":
        ["-m", "leapfrog", "-k", "wendland_c2", "--eta", "0.95", "--cfl", "0.4",
         "--viscosity", "mm97"],
}


steps_for = compare.steps_for


# ----------------------------------------------------------------------------
# Processes
# ----------------------------------------------------------------------------

def run_steps(n, integrator, kernel, threads=1, steps=None):
    """One build/bench_steps run: its JSON line."""
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    done = subprocess.run([str(STEPS), str(n), integrator, kernel, str(steps or steps_for(n))],
                          env=env, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise RuntimeError(f"bench_steps {n} {integrator} {kernel} failed:\n{done.stderr}")
    return json.loads(done.stdout)


def run_binary(args):
    """build/SPH with `args` on one thread: (wall seconds, CPU seconds)."""
    env = dict(os.environ, OMP_NUM_THREADS="1")
    start = time.perf_counter()
    child = subprocess.Popen([str(SPH), "-q", *args], env=env, stdout=subprocess.DEVNULL,
                             stderr=subprocess.PIPE)
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(f"SPH {' '.join(args)} failed: {child.stderr.read().decode()}")
    child.stderr.close()
    return wall, usage.ru_utime + usage.ru_stime


class BusyCore:
    """A busy loop in a process of its own while the block runs."""

    def __enter__(self):
        self.proc = subprocess.Popen([sys.executable, "-c", "while True: pass"])
        time.sleep(0.2)
        return self

    def __exit__(self, *exc):
        self.proc.kill()
        self.proc.wait()


def summary(values):
    return {"median": statistics.median(values), "min": min(values), "all": values}


# ----------------------------------------------------------------------------
# The measurements
# ----------------------------------------------------------------------------

def density_case(n, mode, repeats):
    """CPU ns per particle of a density estimation at the t = 0 shock tube
    (in this process: one thread, OMP_NUM_THREADS unset)."""
    import sphpy
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "N is not a multiple of 9"
        sim = sphpy.Simulation("shock_tube", n=n, eos="ideal",
                               smoothing_length=1.3 / n if mode == "fixed" else None)
    sim.density()
    inner = max(1, int(2e5 / n))
    times = []
    for _ in range(repeats):
        start = time.process_time()
        for _ in range(inner):
            sim.density()
        times.append((time.process_time() - start) / inner)
    return statistics.median(times) / n * 1e9


def measure_density(sizes, repeats):
    rows, out = [], []
    for n in sizes:
        r = {"n": n, **{m: density_case(n, m, repeats) for m in ("variable", "fixed")}}
        out.append(r)
        rows.append([n, fmt(r["variable"]), fmt(r["fixed"])])
    table("1. density estimation, t = 0 shock tube, 1 thread: CPU ns per particle (median)",
          ["N", "variable h", "fixed h"], rows)
    return out


def measure_steps(sizes, kernels, repeats, big):
    samples = {}
    for _ in range(repeats):
        for n in sizes:
            for integrator in INTEGRATORS:
                for kernel in kernels:
                    samples.setdefault((n, integrator, kernel), []).append(
                        run_steps(n, integrator, kernel))
    started = time.perf_counter()
    if big:
        for integrator in INTEGRATORS:
            for kernel in kernels:
                samples[(big, integrator, kernel)] = [run_steps(big, integrator, kernel)]
    big_seconds = time.perf_counter() - started
    out, rows = [], []
    for integrator in INTEGRATORS:
        for kernel in kernels:
            cpu = {}
            for n in sizes + ([big] if big else []):
                runs = samples[(n, integrator, kernel)]
                entry = {"n": n, "integrator": integrator, "kernel": kernel,
                         "steps_timed": runs[0]["steps"],
                         "cpu_ns": summary([r["cpu_ns"] for r in runs]),
                         "wall_ns": summary([r["wall_ns"] for r in runs]),
                         "h_sums_per_solve": runs[0]["h_sums_per_solve"],
                         "walks": runs[0]["walks"]}
                out.append(entry)
                cpu[n] = entry["cpu_ns"]["median"]
            spread = max(cpu.values()) / min(cpu.values())
            rows.append([integrator, kernel, *(fmt(cpu[n], 4) for n in cpu), fmt(spread)])
    table(f"2. Sod (gamma 1.4, eta 1.2, variable h), 1 thread: CPU ns per particle per step "
          f"(median of {repeats}; N = {big:.0e} once, {big_seconds:.0f} s)" if big else
          f"2. Sod, 1 thread: CPU ns per particle per step (median of {repeats})",
          ["method", "kernel", *(f"{n:.0e}" for n in sizes + ([big] if big else [])),
           "max/min"], rows)
    return {"cases": out, "seconds_at_largest_n": big_seconds}


def measure_threads(sizes, repeats):
    samples = {}
    for _ in range(repeats):
        for load in ("idle", "busy"):
            for n in sizes:
                for integrator in ("rk2", "leapfrog"):
                    for threads in (1, 2):
                        key = (load, n, integrator, threads)
                        if load == "busy":
                            with BusyCore():
                                r = run_steps(n, integrator, "cubic_spline", threads)
                        else:
                            r = run_steps(n, integrator, "cubic_spline", threads)
                        samples.setdefault(key, []).append(r["wall_ns"])
    out, rows = [], []
    for load in ("idle", "busy"):
        for n in sizes:
            for integrator in ("rk2", "leapfrog"):
                one = summary(samples[(load, n, integrator, 1)])
                two = summary(samples[(load, n, integrator, 2)])
                speedup = one["median"] / two["median"]
                out.append({"load": load, "n": n, "integrator": integrator,
                            "wall_ns_1_thread": one, "wall_ns_2_threads": two,
                            "speedup": speedup})
                rows.append([load, n, integrator, fmt(one["median"], 4), fmt(two["median"], 4),
                             fmt(speedup)])
    table(f"3. threads: wall ns per particle per step (median of {repeats}); busy = the other "
          "core running a busy loop", ["load", "N", "method", "1 thread", "2 threads",
                                       "speed-up"], rows)
    return out


def peak_memory(args):
    """Peak resident bytes of build/SPH with `args`, from /usr/bin/time: a
    child of this script would inherit its high-water mark across exec
    (Linux keeps ru_maxrss through execve), so the count must come from a
    small parent."""
    with tempfile.NamedTemporaryFile("r") as out:
        subprocess.run(["/usr/bin/time", "-f", "%M", "-o", out.name, str(SPH), "-q", *args],
                       env=dict(os.environ, OMP_NUM_THREADS="1"), check=True,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return int(out.read().split()[-1]) * 1024


def measure_memory(n):
    engine = run_steps(n, "rk2", "cubic_spline", steps=1)
    with tempfile.TemporaryDirectory() as tmp:
        run = [*SOD, "-t", "1e-6", "-d", "1e-6", "-f", os.path.join(tmp, "m.tsv")]
        peak, small = peak_memory([*run, "-N", str(n)]), peak_memory([*run, "-N", "1000"])
    out = {"n": n, "engine_bytes_per_particle": engine["engine_bytes"],
           "binary_peak_bytes_per_particle": peak / n,
           "binary_peak_above_n_1000_per_particle": (peak - small) / (n - 1000)}
    table("4. memory, bytes per particle", ["N", "engine (allocated)", "binary peak",
                                           "binary peak - peak at N = 1000"],
          [[n, fmt(out["engine_bytes_per_particle"], 4),
            fmt(out["binary_peak_bytes_per_particle"], 4),
            fmt(out["binary_peak_above_n_1000_per_particle"], 4)]])
    return out


def sod_l1(n, options, tmp):
    """L1(rho) in |x| < 0.4 of the whole binary run at N = n, and its wall
    time."""
    from sphpy import exact, io
    path = os.path.join(tmp, "sod.tsv")
    wall, cpu = run_binary([*SOD, *options, "-N", str(n), "-t", "0.2", "-d", "0.2", "-f", path])
    frame = io.read_tsv(path).frame(-1)
    sol = exact.sod(frame["x"], 0.2, gamma=1.4)
    return exact.errors(frame["x"], frame["rho"], sol.rho, mask=(-0.4, 0.4))["l1"], wall, cpu


def smallest_n(options, threshold, cache, tmp, n_max):
    """The smallest N (a multiple of 9, so that the lattice masses fit both
    states) reaching L1 <= threshold: bisection between an N that fails and
    one that passes (L1 falls with N; checked on the points it visits)."""
    def l1(n):
        if n not in cache:
            cache[n] = sod_l1(n, options, tmp)[0]
        return cache[n]
    lo, hi = 9, 9 * 20
    while l1(hi) > threshold:
        lo, hi = hi, 2 * hi
        if hi > n_max:
            return None
    while hi - lo > 9:
        mid = (lo + hi) // 18 * 9
        if l1(mid) <= threshold:
            hi = mid
        else:
            lo = mid
    return hi


def measure_accuracy(configurations, thresholds, repeats, n_max):
    found = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, options in configurations.items():
            cache = {}
            for thr in thresholds:
                found[(name, thr)] = smallest_n(options, thr, cache, tmp, n_max)
        times = {}
        for _ in range(repeats):  # interleaved: one run of every case per round
            for (name, thr), n in found.items():
                if n is not None:
                    l1, wall, cpu = sod_l1(n, configurations[name], tmp)
                    times.setdefault((name, thr), []).append((wall, cpu, l1))
            for n in sorted({n for n in found.values() if n}):
                path = os.path.join(tmp, "start.tsv")
                wall, cpu = run_binary([*SOD, "-N", str(n), "-t", "0", "-f", path])
                times.setdefault(("start-up", n), []).append((wall, cpu, None))
    out, rows = [], []
    for (name, thr), n in found.items():
        entry = {"configuration": name, "options": configurations[name], "threshold": thr, "n": n}
        if n is not None:
            runs = times[(name, thr)]
            entry.update(l1=runs[0][2], wall_s=summary([r[0] for r in runs]),
                         cpu_s=summary([r[1] for r in runs]),
                         start_up_wall_s=summary([r[0] for r in times[("start-up", n)]]))
        out.append(entry)
        rows.append([f"{thr:g}", name, n or f"> {n_max}",
                     fmt(entry.get("l1")), fmt(entry["wall_s"]["median"]) if n else "-",
                     fmt(entry["cpu_s"]["median"]) if n else "-",
                     fmt(entry["start_up_wall_s"]["median"]) if n else "-"])
    table(f"5. time to accuracy: Sod gamma 1.4, t = 0.2, the whole binary run (median of "
          f"{repeats}, interleaved)", ["L1 <=", "configuration", "N", "L1", "wall [s]",
                                       "CPU [s]", "start-up (-t 0) [s]"], rows)
    return out


# ----------------------------------------------------------------------------
# The report
# ----------------------------------------------------------------------------

MACHINE = {}  # machine.describe(), for every table (main sets it)


def table(title, header, rows):
    widths = [max(len(str(h)), *(len(str(r[i])) for r in rows)) for i, h in enumerate(header)]
    print(f"\n{title}")
    if MACHINE:
        print(f"  [{machine.line(MACHINE)}]")
    print("  " + "  ".join(str(h).rjust(w) for h, w in zip(header, widths)))
    for r in rows:
        print("  " + "  ".join(str(c).rjust(w) for c, w in zip(r, widths)))
    sys.stdout.flush()


def fmt(x, digits=3):
    return "-" if x is None else f"{x:.{digits}g}"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--quick", action="store_true", help="N up to 1e5, 3 repeats, no 1e7")
    mode.add_argument("--tiny", action="store_true", help="a few seconds: N = 1e3, 1 repeat")
    mode.add_argument("--accuracy", action="store_true",
                      help="the time-to-accuracy table alone, into accuracy-<date>.json")
    mode.add_argument("--compare", metavar="REV",
                      help="per-step CPU time against commit REV (ratios, interleaved rounds)")
    parser.add_argument("--ours", nargs="+", default=[str(SPH)], metavar="BINARY",
                        help="--compare: this tree's binaries to time (default build/SPH)")
    parser.add_argument("--rounds", type=int, default=5, help="--compare: rounds (5)")
    parser.add_argument("--sizes", type=float, nargs="+", default=[1e4, 1e5],
                        help="--compare: N (1e4 1e5)")
    parser.add_argument("--integrators", nargs="+", default=["rk2", "leapfrog"],
                        help="--compare: integrators (rk2 leapfrog)")
    parser.add_argument("--kernels", nargs="+", default=["cubic_spline", "wendland_c2"],
                        help="--compare: kernels (cubic_spline wendland_c2)")
    parser.add_argument("--out", type=Path, default=RESULTS, help="directory of the JSON")
    args = parser.parse_args(argv)
    subprocess.run(["make", "-s", "-C", str(ROOT), "build/SPH", "build/bench_steps"], check=True)
    MACHINE.update(machine.describe())
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    if args.compare:
        cases = [(int(n), i, k) for n in args.sizes for i in args.integrators for k in args.kernels]
        results = compare.compare(args.compare, args.ours, cases, args.rounds, table)
        args.out.mkdir(parents=True, exist_ok=True)
        path = args.out / f"compare-{stamp}.json"
        path.write_text(json.dumps(results, indent=1) + "\n")
        print(f"\nwrote {path}")
        return 0
    if args.tiny:
        sizes, kernels, repeats, big, thread_sizes, memory_n = [1000], KERNELS[:1], 1, None, [], 10_000
        configurations, thresholds, n_max = dict(list(CONFIGURATIONS.items())[:1]), THRESHOLDS[:1], 2000
    elif args.quick:
        sizes, kernels, repeats, big, thread_sizes, memory_n = [10**3, 10**4, 10**5], KERNELS, 3, None, [10**5], 10**6
        configurations, thresholds, n_max = CONFIGURATIONS, THRESHOLDS, 20_000
    else:
        sizes, kernels, repeats, big, thread_sizes, memory_n = [10**3, 10**4, 10**5, 10**6], KERNELS, 5, 10**7, [10**5, 10**6], 10**6
        configurations, thresholds, n_max = CONFIGURATIONS, THRESHOLDS, 20_000
    started = time.time()
    if args.accuracy:
        results = {"machine": MACHINE, "load_before": machine.load(),
                   "accuracy": measure_accuracy(CONFIGURATIONS, THRESHOLDS, 5, 20_000),
                   "load_after": machine.load(), "seconds": time.time() - started}
        args.out.mkdir(parents=True, exist_ok=True)
        path = args.out / f"accuracy-{stamp}.json"
        path.write_text(json.dumps(results, indent=1) + "\n")
        print(f"\nwrote {path} ({results['seconds']:.0f} s)")
        return 0
    results = {"machine": {**MACHINE, "python": sys.version.split()[0],
                           "load_before": machine.load()},
               "protocol": {"repeats": repeats, "statistic": "median",
                            "step_counts": {str(n): steps_for(n) for n in sizes}}}
    results["density"] = measure_density([n for n in (100, *sizes) if n <= 10**6], repeats)
    results["steps"] = measure_steps(sizes, list(kernels), repeats, big)
    results["threads"] = measure_threads(thread_sizes, repeats) if thread_sizes else []
    results["memory"] = measure_memory(memory_n)
    results["accuracy"] = measure_accuracy(configurations, thresholds, max(repeats, 5), n_max)
    results["machine"]["load_after"] = machine.load()
    results["seconds"] = time.time() - started
    args.out.mkdir(parents=True, exist_ok=True)
    for path in (args.out / f"bench-{stamp}.json", args.out / "latest.json"):
        path.write_text(json.dumps(results, indent=1) + "\n")
    print(f"\nwrote {args.out / f'bench-{stamp}.json'} ({results['seconds']:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
