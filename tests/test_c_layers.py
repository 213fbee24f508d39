"""csrc/ in layers (issue 23): no circle among its modules.

A module is a .c/.h pair (sph_sim.c and sph_sim.h; a .c without a header of
its own, as sph_scenes_riemann.c, belongs to the module whose name starts
its own; main.c is `main`).  Two graphs between modules are read from the
sources, comments and strings left out:

* includes: module A -> B when a file of A has `#include "B.h"`;
* uses: A -> B when a file of A names a function or a table (an `extern`)
  that B's header declares: the owner of a name is the header that declares
  it, whatever its prefix (sph_dump_count is sph_run's).

Neither may have a circle, and the run loop sits above the simulation and the
writer: sph_sim reaches neither sph_output nor sph_run, sph_output does not
reach sph_run.  `pytest -s` prints both graphs.
"""

import re
import shutil
from pathlib import Path

CSRC = Path(__file__).resolve().parent.parent / "csrc"

# (from, to): `from` must not reach `to` in either graph.
FORBIDDEN = [("sph_sim", "sph_output"), ("sph_sim", "sph_run"), ("sph_output", "sph_run")]

_COMMENT_OR_STRING = re.compile(
    r"/\*.*?\*/|//[^\n]*|\"(?:\\.|[^\"\\\n])*\"|'(?:\\.|[^'\\\n])*'", re.S)
_INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.M)
_DIRECTIVE = re.compile(r"^\s*#(?:[^\n]*\\\n)*[^\n]*", re.M)  # with its continuation lines
_NAME = re.compile(r"\bsph_\w+")


def _without_comments_and_strings(text):
    return _COMMENT_OR_STRING.sub(lambda m: " " if m.group(0)[0] == "/" else '""', text)


def _without_comments(text):
    return _COMMENT_OR_STRING.sub(lambda m: " " if m.group(0)[0] == "/" else m.group(0), text)


def _top_level(code):
    """The statements of code outside every brace (bodies dropped), directives left out."""
    code = _DIRECTIVE.sub(" ", code)
    depth, kept = 0, []
    for c in code:
        if c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
            if depth == 0:
                kept.append(";")  # a body ends a definition as ';' ends a declaration
        elif depth == 0:
            kept.append(c)
    return [s.strip() for s in "".join(kept).split(";") if s.strip()]


def declared(header_text):
    """The functions and tables a header declares (or defines inline)."""
    names = set()
    for statement in _top_level(_without_comments_and_strings(header_text)):
        if statement.startswith("typedef"):
            continue
        if statement.startswith("extern"):
            names |= set(re.findall(r"\b(sph_\w+)\s*(?=[\[,=]|$)", statement))
            continue
        function = re.search(r"\b(sph_\w+)\s*\(", statement)
        if function:
            names.add(function.group(1))
    return names


def module_of(path, headers):
    """The module of a source file: its own header's, the longest header name
    that starts its name, or its name (main)."""
    stem = path.stem
    if stem in headers:
        return stem
    owners = [h for h in headers if stem.startswith(h + "_")]
    return max(owners, key=len) if owners else stem


def graphs(csrc):
    """(includes, uses): module -> set of modules, self-edges left out."""
    files = sorted(csrc.glob("*.c")) + sorted(csrc.glob("*.h"))
    headers = {p.stem for p in files if p.suffix == ".h"}
    owner = {}
    for h in sorted(headers):
        for name in declared((csrc / f"{h}.h").read_text()):
            assert name not in owner, f"{name} is declared in {owner[name]}.h and {h}.h"
            owner[name] = h
    includes, uses = {}, {}
    for path in files:
        module = module_of(path, headers)
        text = path.read_text()
        included = {Path(f).stem for f in _INCLUDE.findall(_without_comments(text))}
        named = set(_NAME.findall(_without_comments_and_strings(text)))
        includes.setdefault(module, set()).update(m for m in included if m in headers)
        uses.setdefault(module, set()).update(owner[n] for n in named if n in owner)
    for graph in (includes, uses):
        for module, targets in graph.items():
            targets.discard(module)
    return includes, uses


def circles(graph):
    """The sets of two or more modules that reach each other (the strongly
    connected components of graph, Tarjan's algorithm), each sorted."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(module):
        index[module] = low[module] = len(index)
        stack.append(module)
        on_stack.add(module)
        for target in sorted(graph.get(module, ())):
            if target not in index:
                visit(target)
                low[module] = min(low[module], low[target])
            elif target in on_stack:
                low[module] = min(low[module], index[target])
        if low[module] == index[module]:
            component = []
            while not component or component[-1] != module:
                component.append(stack.pop())
                on_stack.discard(component[-1])
            if len(component) > 1:
                found.append(sorted(component))

    for module in sorted(graph):
        if module not in index:
            visit(module)
    return sorted(found)


def reaches(graph, start, goal):
    seen, todo = set(), [start]
    while todo:
        module = todo.pop()
        if module == goal:
            return True
        if module not in seen:
            seen.add(module)
            todo.extend(graph.get(module, ()))
    return False


def problems(csrc):
    """What breaks the layers of the tree csrc, one line each (none: [])."""
    found = []
    for kind, graph in zip(("includes", "uses"), graphs(csrc)):
        found += [f"{kind}: a circle among {', '.join(c)}" for c in circles(graph)]
        found += [f"{kind}: {a} reaches {b}" for a, b in FORBIDDEN if reaches(graph, a, b)]
    return found


def show(csrc):
    """Both graphs, a module a line."""
    lines = []
    for kind, graph in zip(("#include", "uses (functions and tables)"), graphs(csrc)):
        lines.append(f"{kind} graph of {csrc.name}/, module -> modules:")
        lines += [f"  {m} -> {', '.join(sorted(graph[m])) or '(none)'}" for m in sorted(graph)]
    return "\n".join(lines)


def test_csrc_has_no_circle():
    print("\n" + show(CSRC))
    assert problems(CSRC) == []


def _write(tree, files):
    tree.mkdir(exist_ok=True)
    for name, text in files.items():
        (tree / name).write_text(text)
    return tree


# Two modules in a circle, once through the includes only (the names in a
# comment and a string are no calls), once through the calls only.
SIM_H = "int sph_sim_step(void);\n"
OUTPUT_H = "/* calls sph_sim_step() */\nint sph_output_write(void);\n"
INCLUDE_CIRCLE = {
    "sph_sim.h": '#include "sph_output.h"\n' + SIM_H,
    "sph_sim.c": '#include "sph_sim.h"\nconst char *name = "sph_output_write()";\n',
    "sph_output.h": '#include "sph_sim.h"\n' + OUTPUT_H, "sph_output.c": '#include "sph_output.h"\n',
}
CALL_CIRCLE = {
    "sph_sim.h": SIM_H, "sph_output.h": OUTPUT_H,
    "sph_sim.c": "int sph_sim_step(void) { return sph_output_write(); }\n",
    "sph_output.c": "int sph_output_write(void) { return sph_sim_step(); }\n",
}


def test_the_check_sees_a_circle_in_either_graph(tmp_path):
    assert problems(_write(tmp_path / "includes", INCLUDE_CIRCLE)) == [
        "includes: a circle among sph_output, sph_sim", "includes: sph_sim reaches sph_output"]
    assert problems(_write(tmp_path / "calls", CALL_CIRCLE)) == [
        "uses: a circle among sph_output, sph_sim", "uses: sph_sim reaches sph_output"]


def test_the_check_sees_the_writer_call_the_run_loop(tmp_path):
    """A copy of csrc/ in which sph_output.c calls sph_run (declared in
    sph_run.h, which it includes): the writer would reach the loop, and the
    loop, which calls the writer, would close a circle."""
    tree = tmp_path / "csrc"
    shutil.copytree(CSRC, tree)
    output = tree / "sph_output.c"
    output.write_text(output.read_text().replace(
        '#include "sph_output.h"\n', '#include "sph_output.h"\n#include "sph_run.h"\n', 1)
        + "void sph_output_again(sph_sim *sim) { sph_run(sim, 0, 1, \"a\", NULL, NULL, NULL); }\n")
    found = problems(tree)
    assert "includes: sph_output reaches sph_run" in found, found
    assert "uses: sph_output reaches sph_run" in found, found
    assert "includes: a circle among sph_output, sph_run" in found, found
    assert "uses: a circle among sph_output, sph_run" in found, found
