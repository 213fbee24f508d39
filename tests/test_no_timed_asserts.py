"""No test asserts how long something took: on a busy machine (CI's, or 2
cores shared by several jobs) a correct change would fail.  Timings belong in
bench/; a guard against a hang is a timeout (subprocess's `timeout=`, a
thread's join), generous and marked `# hang guard`, never an assert.

The scan parses tests/*.py: an `assert` is timed when a comparison in its
test has on one side a clock reading (a call of perf_counter, monotonic,
process_time or time.time, or a name assigned from one anywhere in the file,
as a fixture's `elapsed` is) and on the other side none (a constant).
"""

import ast
from pathlib import Path

TESTS = Path(__file__).resolve().parent

#: Clocks called by their own name or as an attribute (time.perf_counter, perf_counter).
CLOCKS = {"perf_counter", "perf_counter_ns", "monotonic", "monotonic_ns", "process_time",
          "process_time_ns"}
#: Clocks recognised only as an attribute of the time module (a bare time() is too common).
TIME_MODULE_CLOCKS = {"time", "time_ns"}


def _reads_clock(node, timed_names):
    for sub in ast.walk(node):
        if isinstance(sub, ast.Call):
            f = sub.func
            if isinstance(f, ast.Name) and f.id in CLOCKS:
                return True
            if isinstance(f, ast.Attribute) and (f.attr in CLOCKS or (
                    f.attr in TIME_MODULE_CLOCKS and isinstance(f.value, ast.Name)
                    and f.value.id == "time")):
                return True
        if isinstance(sub, ast.Name) and sub.id in timed_names:
            return True
    return False


def _assigned_names(target):
    return {n.id for n in ast.walk(target) if isinstance(n, ast.Name)}


def _timed_names(tree):
    """Names assigned, anywhere in the module, from a clock reading or from
    another such name (to a fixed point: t0 = clock(); elapsed = clock() - t0)."""
    names = set()
    while True:
        before = len(names)
        for node in ast.walk(tree):
            if isinstance(node, (ast.Assign, ast.AnnAssign, ast.AugAssign)) and \
                    node.value is not None and _reads_clock(node.value, names):
                targets = node.targets if isinstance(node, ast.Assign) else [node.target]
                for target in targets:
                    names |= _assigned_names(target)
        if len(names) == before:
            return names


def timed_asserts(source, filename="<test>"):
    """The lines (filename:line) of the asserts in `source` that compare a
    clock reading with a constant."""
    tree = ast.parse(source, filename)
    names = _timed_names(tree)
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Assert):
            continue
        for cmp in (n for n in ast.walk(node.test) if isinstance(n, ast.Compare)):
            sides = [_reads_clock(side, names) for side in [cmp.left, *cmp.comparators]]
            if any(sides) and not all(sides):
                found.append(f"{filename}:{node.lineno}")
                break
    return found


def test_the_scan_finds_timed_asserts_and_only_them():
    flagged = """
import time
from time import perf_counter
LIMIT = 120.0
t0 = time.perf_counter()
assert time.perf_counter() - t0 < 20
elapsed = time.perf_counter() - t0
assert elapsed < LIMIT, f"took {elapsed:.1f} s"
start = perf_counter()
assert 5 > perf_counter() - start
assert ok and time.monotonic() < 3
"""
    assert timed_asserts(flagged) == ["<test>:6", "<test>:8", "<test>:10", "<test>:11"]
    clean = """
import time
deadline = time.time() + 60
while time.time() < deadline:
    time.sleep(0.05)
fast, slow = time.perf_counter(), time.perf_counter()
assert fast <= slow
assert n < 20
print(f"took {time.perf_counter() - deadline:.1f} s")
"""
    assert timed_asserts(clean) == []


def test_no_test_asserts_a_duration():
    found = []
    for path in sorted(TESTS.glob("*.py")):
        found += timed_asserts(path.read_text(), str(path.relative_to(TESTS.parent)))
    assert not found, "timed assertions (a duration compared with a constant): " + ", ".join(found)
