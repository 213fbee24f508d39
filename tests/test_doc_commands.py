"""Every command of the docs runs as written.

The fenced blocks of README.md, docs/usage.md and docs/python.md are ```sh
(shell commands, one line each, or several joined by a trailing backslash)
or ```python (a script), nothing else.  Each shell command and each Python
block is one test, run in a folder that looks like the checkout's root after
`make sod`, where the docs say to run them: `build` (build/SPH) and `.venv`
(the venv's python and `sphpy`) link to this checkout's, and `results/`,
where the examples write, is empty at the start.  A page's commands share its
folder and run in the page's order (a later one may read what an earlier one
wrote); a test picked alone runs the commands before it first.
"""

import os
import re
import subprocess
import sys

import pytest

from conftest import ROOT

PAGES = ("README.md", "docs/usage.md", "docs/python.md")

# The commands that cannot run here, each with the reason; nothing else is
# left out.
NOT_RUN = {
    # The set-up and the main job, and the whole suite this file is part of:
    # .ci/run runs both itself.
    "make sod",
    "make test",
    # About 9 minutes; tests/test_bench.py runs the bench on small sizes.
    "make bench",
    # Would install into the environment the tests run in.
    "pip install .",
    # Builds and installs a wheel through the package index, minutes;
    # tests/test_packaging.py runs it (test_sdist_wheel_fresh_venv).
    "bash scripts/check_sdist.sh",
}

FENCE = re.compile(r"^```(.*)$")


def fenced_blocks(page):
    """(language, line number of the first line, lines) of each fenced block."""
    lines = (ROOT / page).read_text().splitlines()
    blocks, k = [], 0
    while k < len(lines):
        opening = FENCE.match(lines[k])
        k += 1
        if opening is None:
            continue
        start = k
        while k < len(lines) and not lines[k].startswith("```"):
            k += 1
        assert k < len(lines), f"{page}:{start}: a fence that is never closed"
        blocks.append((opening.group(1).strip(), start + 1, lines[start:k]))
        k += 1
    return blocks


def commands(page):
    """(line number, language, text) of each command of the page, in order."""
    found = []
    for language, first, lines in fenced_blocks(page):
        if language == "python":
            found.append((first, language, "\n".join(lines) + "\n"))
            continue
        k = 0
        while k < len(lines):
            line, text = first + k, lines[k]
            while text.endswith("\\") and k + 1 < len(lines):
                k += 1
                text = text[:-1] + lines[k]
            k += 1
            if text.strip() and not text.lstrip().startswith("#"):
                found.append((line, language, text.strip()))
    return found


RUN = {page: [c for c in commands(page) if c[2] not in NOT_RUN] for page in PAGES}


class _Page:
    """A page's folder and the results of its commands run so far."""

    def __init__(self, folder):
        self.folder = folder
        (folder / "results").mkdir()
        os.symlink(ROOT / "build", folder / "build")
        os.symlink(sys.prefix, folder / ".venv")
        self.results = []

    def run(self, language, text):
        if language == "python":
            argv = [str(self.folder / ".venv" / "bin" / "python"), "-c", text]
        else:
            argv = ["bash", "-o", "pipefail", "-c", text]
        return subprocess.run(argv, cwd=self.folder, capture_output=True, text=True)


@pytest.fixture(scope="module")
def pages(tmp_path_factory):
    made = {}

    def get(page):
        if page not in made:
            made[page] = _Page(tmp_path_factory.mktemp(page.replace("/", "_")))
        return made[page]

    return get


@pytest.mark.parametrize("page, index", [
    pytest.param(page, index, id=f"{page}:{line}")
    for page in PAGES for index, (line, _, _) in enumerate(RUN[page])])
def test_doc_command_runs_as_written(pages, page, index):
    folder = pages(page)
    while len(folder.results) <= index:  # this command and any before it not yet run
        _, language, text = RUN[page][len(folder.results)]
        folder.results.append(folder.run(language, text))
    line, _, text = RUN[page][index]
    result = folder.results[index]
    assert result.returncode == 0, (
        f"{page}:{line}: {text}\nexit status {result.returncode}\n"
        f"stdout:\n{result.stdout}\nstderr:\n{result.stderr}")


def test_every_block_is_sh_or_python():
    """One fence for shell commands (```sh, not ```bash or ```console) and
    one for Python, so that this file finds every command."""
    for page in PAGES:
        for language, line, _ in fenced_blocks(page):
            assert language in ("sh", "python"), f"{page}:{line}: a ```{language} block"


def test_each_command_left_out_is_in_the_docs():
    """The list of commands not run names only commands the docs hold."""
    written = {text for page in PAGES for _, _, text in commands(page)}
    assert NOT_RUN <= written, NOT_RUN - written


def anchor(heading):
    """The anchor a heading gets on GitHub: lower case, without punctuation
    but hyphens, each space a hyphen."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


LINK = re.compile(r"\]\(([^)\s]+)\)")


@pytest.mark.parametrize("page", PAGES + ("docs/physics.md", "docs/studies.md"))
def test_every_relative_link_resolves(page):
    """Each link to a file of the checkout names one that exists, and its
    #anchor one of that file's headings."""
    path = ROOT / page
    for target in LINK.findall(path.read_text()):
        if re.match(r"[a-z]+:", target):
            continue
        name, _, fragment = target.partition("#")
        linked = (path.parent / name).resolve() if name else path
        assert linked.exists(), f"{page}: {target}"
        if fragment:
            headings = [anchor(line.lstrip("#")) for line in linked.read_text().splitlines()
                        if line.startswith("#")]
            assert fragment in headings, f"{page}: {target}"
