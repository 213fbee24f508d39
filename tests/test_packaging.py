"""Packaging: what the sdist and the wheel carry, the build requirements, the
plotting modules inside the package, and builds without OpenMP.

The sdist -> wheel -> fresh virtual environment check is slow (it builds
twice in isolated environments and installs numpy, cffi, matplotlib and tqdm
from the package index) and is marked slow: `pytest -m slow tests/test_packaging.py`.
It is scripts/check_sdist.sh, which prints a transcript.
"""

import os
import re
import shutil
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

try:
    import tomllib
except ModuleNotFoundError:  # Python < 3.11
    tomllib = pytest.importorskip("tomli")

from sphpy.io import read_tsv  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


# --------------------------------------------------------------------------- metadata


def test_build_requires_setuptools_that_reads_pep639_license():
    """`license = "GPL-3.0-or-later"` (PEP 639) needs setuptools 77 or later."""
    assert isinstance(PYPROJECT["project"]["license"], str)
    reqs = PYPROJECT["build-system"]["requires"]
    setuptools = [r for r in reqs if re.match(r"setuptools\b", r)]
    assert len(setuptools) == 1, reqs
    m = re.fullmatch(r"setuptools\s*>=\s*(\d+)(\.\d+)*", setuptools[0].replace(" ", ""))
    assert m and int(m.group(1)) >= 77, setuptools[0]


def test_py_typed_is_package_data():
    assert (ROOT / "sphpy" / "py.typed").is_file()
    data = PYPROJECT["tool"]["setuptools"].get("package-data", {})
    assert "py.typed" in data.get("sphpy", []), data


def test_manifest_names_what_the_build_and_tests_need():
    """The sdist's extra files (checked for real by the slow test below)."""
    text = (ROOT / "MANIFEST.in").read_text()
    for needed in ("csrc", "*.h", "*.c", "_cdef.h", "Makefile", "tests", "LICENSE", "README.md"):
        assert needed in text, needed


# --------------------------------------------------------------------------- plotting in the package


def test_import_sphpy_imports_no_matplotlib():
    code = ("import sys, sphpy, sphpy.cli, sphpy.io, sphpy.exact, sphpy.studies.runs, sphpy.studies.sweeps, "
            "sphpy.studies.convergence, sphpy.engine.simulation; "
            "bad = sorted(m for m in sys.modules if m.split('.')[0] == 'matplotlib'); "
            "assert not bad, bad")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr


@pytest.mark.parametrize("command, name", [("plot", "pictures.plot"), ("figures", "pictures.figures"),
                                           ("sweep", "studies.sweeps")])
def test_cli_dispatches_to_the_package(command, name, monkeypatch):
    """`sphpy plot`, `sphpy figures` and `sphpy sweep` call sphpy.pictures.plot.main,
    sphpy.pictures.figures.main and sphpy.studies.sweeps.main, without touching sys.path (so
    they work from an installed wheel)."""
    import importlib

    from sphpy import cli

    module = importlib.import_module(f"sphpy.{name}")
    seen = []
    monkeypatch.setattr(module, "main", lambda argv=None: seen.append(argv) or 7)
    path = list(sys.path)
    assert cli.main([command, "--some", "args"]) == 7
    assert seen == [["--some", "args"]]
    assert sys.path == path
    assert command not in sys.modules  # no top-level module of a plotting/ folder


def test_plot_through_the_command(tmp_path):
    """`python -m sphpy plot FILE` from a directory outside the checkout."""
    from sphpy.io import TsvWriter

    path = tmp_path / "u.tsv"
    with TsvWriter(path, {"N": 3, "init": "uniform", "EOS": "ideal", "box_width": 1.0,
                          "duration": 0.1, "dump_interval": 0.1}) as w:
        w.write_frame([-0.3, 0.0, 0.3], [1, 1, 1], [0, 0, 0], [1, 1, 1], [0.4] * 3, [1] * 3)
    env = dict(os.environ, MPLBACKEND="Agg")
    r = subprocess.run([sys.executable, "-m", "sphpy", "plot", str(path)], cwd=tmp_path,
                       capture_output=True, text=True, env=env, timeout=120)
    assert r.returncode == 0, r.stderr
    assert (tmp_path / "u.png").read_bytes()[:8] == PNG_MAGIC


@pytest.mark.parametrize("script, prog", [("plot", "plot.py"), ("figures", "figures.py")])
def test_checkout_scripts_call_the_package(script, prog):
    """plotting/plot.py and plotting/figures.py are thin scripts over sphpy.pictures.plot / sphpy.pictures.figures."""
    path = ROOT / "plotting" / f"{script}.py"
    assert len(path.read_text().splitlines()) <= 10
    r = subprocess.run([sys.executable, str(path), "--help"], capture_output=True, text=True,
                       timeout=60)
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(f"usage: {prog}")


# --------------------------------------------------------------------------- OpenMP detection


def _fake_compiler(tmp_path):
    """A compiler without OpenMP: the system's, refusing -fopenmp."""
    real = shutil.which("cc") or shutil.which("gcc")
    if real is None:
        pytest.skip("no C compiler")
    fake = tmp_path / "cc-no-openmp"
    fake.write_text("#!/bin/sh\n"
                    'for a in "$@"; do\n'
                    '  case "$a" in -fopenmp*) echo "cc-no-openmp: unsupported option $a" >&2; exit 1;; esac\n'
                    "done\n"
                    f'exec {real} "$@"\n')
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    return real, str(fake)


def _copy_c_tree(dest):
    shutil.copy2(ROOT / "Makefile", dest / "Makefile")
    shutil.copytree(ROOT / "csrc", dest / "csrc")
    shutil.copytree(ROOT / "tests" / "c", dest / "tests" / "c")


def _make(cwd, *args):
    return subprocess.run(["make", "--no-print-directory", *args], cwd=cwd, capture_output=True,
                          text=True, timeout=300)


def _needs_libgomp(path):
    readelf = shutil.which("readelf")
    if readelf is None:
        pytest.skip("no readelf")
    out = subprocess.run([readelf, "-d", str(path)], capture_output=True, text=True, check=True).stdout
    return "libgomp" in out


def test_makefile_detects_openmp(tmp_path):
    real, fake = _fake_compiler(tmp_path)
    dry = _make(ROOT, "-n", "-B", "build/SPH", f"CC={fake}")
    assert dry.returncode == 0, dry.stderr
    assert "-fopenmp" not in dry.stdout, dry.stdout
    assert "-fopenmp" not in _make(ROOT, "-n", "-B", "build/SPH", "OPENMP=").stdout
    with_real = _make(ROOT, "-n", "-B", "build/SPH", f"CC={real}").stdout
    probe = subprocess.run([real, "-fopenmp", "-x", "c", "-", "-o", str(tmp_path / "probe")],
                           input="int main(void){return 0;}\n", capture_output=True, text=True)
    assert ("-fopenmp" in with_real) == (probe.returncode == 0), with_real


def test_engine_builds_and_runs_without_openmp(tmp_path, binary):
    """A copy of the C tree built by make with a compiler that has no OpenMP:
    single-threaded, no libgomp, the C tests pass and a short Sod run gives
    the same numbers as the OpenMP build (N = 90 is below the parallel size)."""
    _, fake = _fake_compiler(tmp_path)
    tree = tmp_path / "tree"
    (tree / "tests").mkdir(parents=True)
    _copy_c_tree(tree)
    r = _make(tree, f"CC={fake}", "CFLAGS=-O1", "build/SPH", "check")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "-fopenmp" not in r.stdout
    sph = tree / "build" / "SPH"
    assert not _needs_libgomp(sph)
    args = ["-i", "shock_tube", "-e", "ideal", "-N", "90", "-t", "0.05", "-d", "0.01", "-q"]
    for exe, name in ((sph, "noomp.tsv"), (binary, "omp.tsv")):
        run = subprocess.run([str(exe), *args, "-f", str(tmp_path / name)], capture_output=True,
                             text=True, timeout=60)
        assert run.returncode == 0, run.stderr
    a, b = read_tsv(tmp_path / "noomp.tsv"), read_tsv(tmp_path / "omp.tsv")
    assert a.n_frames == b.n_frames == 6
    for name in ("x", "v", "u", "rho", "h", "P"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_cffi_build_detects_openmp(tmp_path, monkeypatch):
    """sphpy/_build.py asks the compiler setuptools will use (CC) whether it
    links an OpenMP program, and builds single-threaded if not."""
    from sphpy import _build

    real, fake = _fake_compiler(tmp_path)
    monkeypatch.setenv("CC", fake)
    assert _build.openmp_flags() == []
    monkeypatch.setenv("CC", real)
    probe = subprocess.run([real, "-fopenmp", "-x", "c", "-", "-o", str(tmp_path / "probe")],
                           input="#include <omp.h>\nint main(void){return omp_get_max_threads() < 1;}\n",
                           capture_output=True, text=True)
    assert _build.openmp_flags() == (["-fopenmp"] if probe.returncode == 0 else [])


# --------------------------------------------------------------------------- sdist -> wheel -> fresh venv


@pytest.mark.slow
def test_sdist_wheel_fresh_venv(tmp_path):
    """scripts/check_sdist.sh: the sdist holds the sources, a wheel built from
    it installs in a new virtual environment outside the checkout, and there
    the engine runs a Sod step and `sphpy plot` draws a file."""
    env = dict(os.environ, CHECK_SDIST_DIR=str(tmp_path), PYTHON=sys.executable)
    r = subprocess.run(["bash", str(ROOT / "scripts" / "check_sdist.sh")], capture_output=True,
                       text=True, env=env, timeout=1800)
    assert r.returncode == 0, r.stdout[-5000:] + r.stderr[-5000:]
    assert "check_sdist: OK" in r.stdout
    venv_python = tmp_path / "venv" / "bin" / "python"
    site = subprocess.run([str(venv_python), "-c", "import sphpy; print(sphpy.__file__)"],
                          cwd=tmp_path, capture_output=True, text=True, check=True).stdout.strip()
    assert Path(site).is_relative_to(tmp_path / "venv"), site
    assert (Path(site).parent / "py.typed").is_file()
    assert (tmp_path / "run" / "sod.png").read_bytes()[:8] == PNG_MAGIC
