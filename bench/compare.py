"""bench/run.py --compare REV: the engine of this working tree against the one
of commit REV, on this machine, as a ratio of per-step CPU times.

REV is exported (git archive) into build/compare/<commit>/ and its binary
built there with its own Makefile (`make build/SPH`; kept for the next
comparison).  The binaries are compared, not build/bench_steps, because the
binary's options have held since the first commits while the library's
interface has not (commit 85fb7ab has no bench/steps.c and another
sph_sim_alloc).  Each case (N, integrator, kernel; the Sod shock tube, gamma
1.4, eta 1.2, variable h, one thread) runs the same two durations with every
binary: a short one (3 steps) and a long one (3 + K steps, K = 1e7 / N, 3 to
200, as bench/run.py's step table); the CPU time of a step is the difference
of the two runs' CPU times (wait4) over the difference of their step counts
(the energy log's `steps` column), which leaves out the set-up, the first h
solve and the two frames written.  The binaries run in rounds, each round
every case once with every binary (their order rotating from round to round),
so that the slow minutes of a shared machine fall on all alike, and the
result of a case is the median over the rounds of the ratio ours / REV's in
that round, with its smallest and largest.
"""

import io
import os
import statistics
import subprocess
import tarfile
import tempfile
from pathlib import Path

import machine

ROOT = Path(__file__).resolve().parent.parent
SOD = ["-i", "shock_tube", "-e", "ideal", "--gamma", "1.4", "--eta", "1.2"]


def steps_for(n):
    return min(200, max(3, int(1e7 / n)))


def build_rev(rev):
    """REV's build/SPH (exported and built once into build/compare/<commit>/)."""
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--verify", f"{rev}^{{commit}}"],
                            capture_output=True, text=True, check=True).stdout.strip()
    where = ROOT / "build" / "compare" / commit
    if not (where / "Makefile").exists():
        archive = subprocess.run(["git", "-C", str(ROOT), "archive", "--format=tar", commit],
                                 capture_output=True, check=True).stdout
        where.mkdir(parents=True, exist_ok=True)
        with tarfile.open(fileobj=io.BytesIO(archive)) as tar:
            tar.extractall(where, filter="data")
    subprocess.run(["make", "-s", "-C", str(where), "build/SPH"], check=True,
                   capture_output=True)
    return commit, where / "build" / "SPH"


def walks_of_rev(where):
    """The version of the walks REV's binary runs: REV's own report if it has
    one (bench_steps with sph_walks_version), else what its sources say."""
    sources = " ".join(f.read_text() for f in (where / "csrc").glob("*.[ch]"))
    if "target_clones" not in sources:
        return "one version (REV has no clones)"
    if "sph_walks_version" in sources and subprocess.run(
            ["make", "-s", "-C", str(where), "build/bench_steps"], capture_output=True).returncode == 0:
        return machine.walks_of(where / "build" / "bench_steps")
    return "dispatched among REV's clones (REV does not report which)"


def build_ours(binary):
    """make the binary of this tree (build/SPH or build/versions/SPH-LEVEL)."""
    target = Path(binary).resolve().relative_to(ROOT)
    subprocess.run(["make", "-s", "-C", str(ROOT), str(target), "build/bench_steps"], check=True)


def run(binary, n, integrator, kernel, t, tmp):
    """One run of `binary` to time t: (CPU seconds, steps), or None if the binary
    does not have the integrator or kernel (an exit 2: refused options)."""
    out = Path(tmp) / "compare.tsv"
    env = dict(os.environ, OMP_NUM_THREADS="1", SPH_THREADS="1")
    child = subprocess.Popen([str(binary), "-q", *SOD, "-N", str(n), "-m", integrator,
                              "-k", kernel, "-t", repr(t), "-d", repr(t), "-f", str(out)],
                             env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(child.pid, 0)
    message = child.stderr.read().decode()
    child.stderr.close()
    code = os.waitstatus_to_exitcode(status)
    if code == 2:
        return None
    if code != 0:
        raise RuntimeError(f"{binary} N={n} {integrator} {kernel} t={t} failed: {message}")
    last = out.with_suffix(".ev").read_text().splitlines()[-1].split("\t")  # the energy log
    return usage.ru_utime + usage.ru_stime, int(last[1])


def durations(binary, n, integrator, kernel, tmp):
    """The short and long end times of a case, from a pilot run of `binary`:
    its mean step over a first stretch (the Sod steps barely change early on)."""
    pilot = 20.0 / n  # 20 steps or so: dt ~ 0.25 h / c ~ 0.3 / N
    _, steps = run(binary, n, integrator, kernel, pilot, tmp)
    dt = pilot / steps
    return 3 * dt, (3 + steps_for(n)) * dt


def per_step_ns(binary, n, integrator, kernel, ends, tmp):
    """CPU ns per particle per step of `binary` from its short and long runs."""
    short, long = (run(binary, n, integrator, kernel, t, tmp) for t in ends)
    return (long[0] - short[0]) / (long[1] - short[1]) / n * 1e9


def compare(rev, ours, cases, rounds, table):
    """Time every binary of `ours` (paths in this tree) against REV's on `cases`
    ((n, integrator, kernel)); print the table and return the record."""
    commit, theirs = build_rev(rev)
    for binary in ours:
        build_ours(binary)
    labels = [str(Path(b).resolve().relative_to(ROOT)) for b in ours]
    binaries = [Path(b).resolve() for b in ours] + [theirs]
    record = {"rev": rev, "commit": commit, "ours": labels, "rounds": rounds,
              "machine": machine.describe(), "load_before": machine.load(),
              "walks": {**{label: machine.walks_of(b) for label, b in zip(labels, binaries)},
                        rev: walks_of_rev(theirs.parent.parent)},
              "cases": []}
    with tempfile.TemporaryDirectory() as tmp:
        kept, missing = [], []
        for case in cases:
            probe = run(theirs, 100, case[1], case[2], 1e-4, tmp)
            (kept if probe is not None else missing).append(case)
        ends = {case: durations(binaries[0], *case, tmp) for case in kept}
        times = {}
        for r in range(rounds):
            for case in kept:
                order = binaries[r % len(binaries):] + binaries[:r % len(binaries)]
                for binary in order:
                    times.setdefault((case, binary), []).append(
                        per_step_ns(binary, *case, ends[case], tmp))
    record["load_after"] = machine.load()
    rows = []
    for case in kept:
        n, integrator, kernel = case
        theirs_ns = times[(case, theirs)]
        for label, binary in zip(labels, binaries):
            ratios = [a / b for a, b in zip(times[(case, binary)], theirs_ns)]
            entry = {"n": n, "integrator": integrator, "kernel": kernel, "ours": label,
                     "ratio": {"median": statistics.median(ratios), "min": min(ratios),
                               "max": max(ratios), "all": ratios},
                     "ours_ns": times[(case, binary)], "theirs_ns": theirs_ns}
            record["cases"].append(entry)
            rows.append([f"{n:.0e}", integrator, kernel, label,
                         f"{entry['ratio']['median']:.3f}",
                         f"{entry['ratio']['min']:.3f}-{entry['ratio']['max']:.3f}",
                         f"{statistics.median(times[(case, binary)]):.4g}",
                         f"{statistics.median(theirs_ns):.4g}"])
    record["not_in_rev"] = [list(c) for c in missing]
    walks = "; ".join(f"{k}: {v}" for k, v in record["walks"].items())
    table(f"compare: CPU time per step, ours / {rev} ({commit[:10]}), median of {rounds} "
          f"per-round ratios (Sod gamma 1.4, eta 1.2, one thread); walks: {walks}",
          ["N", "method", "kernel", "ours", "ratio", "min-max", "ours ns", f"{rev} ns"], rows)
    if missing:
        print(f"  not in {rev} (its binary refuses them): "
              + ", ".join(f"{i} {k}" for i, k in sorted({(i, k) for _, i, k in missing})))
    return record
