"""The package's rooms and the one-way direction of its imports (issue 23).

Every import of every module of sphpy/ (at module level and inside functions: a lazy import is a
dependency too) is read with `ast`, relative imports resolved, and the graph is checked: no circle
anywhere, and each room imports only from the rooms below it:

    front     sphpy (the package's public names), sphpy.cli, sphpy.__main__
    pictures  sphpy.pictures.*      (matplotlib: `sphpy plot`, the figures)
    studies   sphpy.studies.*       (sweeps, convergence and the studies: plain data, no plotting)
    engine    sphpy.engine.*        (Simulation, the cffi engine, the numpy twin)
    exact     sphpy.exact.*         (the solutions; engine and exact never import each other)
    base      sphpy.io, sphpy.errors, sphpy._libsph, sphpy._build

`python -m pytest tests/test_layers.py -s` prints the graph, room by room.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "sphpy"

ROOMS = ("base", "exact", "engine", "studies", "pictures", "front")
#: The rooms each room may import from (besides its own).
ALLOWED = {
    "base": set(),
    "exact": {"base"},
    "engine": {"base"},
    "studies": {"base", "exact", "engine"},
    "pictures": {"base", "exact", "engine", "studies"},
    "front": {"base", "exact", "engine", "studies", "pictures"},
}


def module_name(path, root=PACKAGE):
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def room(module):
    parts = module.split(".")
    if len(parts) == 1 or parts[1] in ("cli", "__main__"):
        return "front"
    if parts[1] in ("pictures", "studies", "engine", "exact"):
        return parts[1]
    return "base"


def imports(path, modules, root=PACKAGE):
    """The package's modules that the file at `path` imports, anywhere in it."""
    name = module_name(path, root)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                origin = ".".join(base + ([node.module] if node.module else []))
            else:
                origin = node.module or ""
            # `from pkg import sub` imports the submodule sub when there is one
            targets = [f"{origin}.{a.name}" if f"{origin}.{a.name}" in modules else origin for a in node.names]
        else:
            continue
        found.update(t for t in targets if t in modules and t != name)
    return found


def package_graph(root=PACKAGE):
    files = {module_name(p, root): p for p in root.rglob("*.py")}
    modules = set(files) | {"sphpy._libsph"}
    return {m: imports(p, modules, root) for m, p in sorted(files.items())}


def cycles(graph):
    """Every cycle found by a depth-first search (as lists of modules), or []."""
    found, state = [], {}

    def visit(node, stack):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                found.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt, stack)
        stack.pop()
        state[node] = "done"

    for node in sorted(graph):
        if node not in state:
            visit(node, [])
    return found


@pytest.fixture(scope="module")
def graph():
    g = package_graph()
    print()
    for r in reversed(ROOMS):
        print(f"[{r}]")
        for m, deps in g.items():
            if room(m) == r:
                print(f"  {m} -> {', '.join(sorted(deps)) or '(nothing of the package)'}")
    return g


def test_every_module_has_a_room(graph):
    # the rooms' packages exist and hold modules (a rename would empty a room silently)
    for r in ("exact", "engine", "studies", "pictures"):
        assert any(room(m) == r for m in graph), r


def test_no_import_circle(graph):
    assert cycles(graph) == []


def test_imports_go_one_way(graph):
    wrong = [(m, d) for m, deps in graph.items() for d in deps
             if room(d) != room(m) and room(d) not in ALLOWED[room(m)]]
    assert wrong == []


def test_the_check_sees_a_circle():
    # the cycle finder itself: a -> b -> c -> a and a self-contained d
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": set()}) == [["a", "b", "c", "a"]]


def test_the_check_sees_a_lazy_import(tmp_path):
    # an import inside a function counts: a lazy import back up is the circle issue 23 removed
    pkg = tmp_path / "sphpy"
    (pkg / "studies").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "studies" / "__init__.py").write_text("")
    (pkg / "studies" / "a.py").write_text("def f():\n    from . import b\n")
    (pkg / "studies" / "b.py").write_text("from .a import f\n")
    g = package_graph(pkg)
    assert g["sphpy.studies.a"] == {"sphpy.studies.b"}
    assert cycles(g) == [["sphpy.studies.a", "sphpy.studies.b", "sphpy.studies.a"]]


def test_no_module_over_800_lines():
    # issue 23: no module over about 800 lines, so that a reader can hold one concern at once
    long = {module_name(p): n for p in PACKAGE.rglob("*.py")
            if (n := len(p.read_text().splitlines())) > 800}
    assert long == {}
