"""cffi builder (out-of-line API mode): compiles csrc/ into sphpy._libsph,
linked to GSL through pkg-config.  Used by setup.py's cffi_modules.

OpenMP is used where the compiler has it: `openmp_flags()` compiles and
links a small OpenMP program with the compiler setuptools builds the
extension with (the CC environment variable, else Python's configured
compiler), and the extension is built single-threaded if that fails (the
sources' pragmas vanish without _OPENMP).  SPHPY_OPENMP=0 forces a
single-threaded build, SPHPY_OPENMP=1 skips the test.
"""

import os
import tempfile
from pathlib import Path

from cffi import FFI

ROOT = Path(__file__).resolve().parent.parent
CSRC = ROOT / "csrc"

_OPENMP_PROGRAM = """\
#include <omp.h>
int main(void) { return omp_get_max_threads() < 1; }
"""


def openmp_flags():
    """["-fopenmp"] if the build's C compiler compiles and links an OpenMP program, else []."""
    forced = os.environ.get("SPHPY_OPENMP", "").strip().lower()
    if forced in ("0", "no", "off", "false"):
        return []
    if forced in ("1", "yes", "on", "true"):
        return ["-fopenmp"]
    import setuptools  # noqa: F401  (first: it provides distutils where Python has none)
    from distutils import ccompiler, errors, sysconfig

    compiler = ccompiler.new_compiler()
    if compiler.compiler_type != "unix":  # MSVC spells it /openmp; not tried here
        return []
    sysconfig.customize_compiler(compiler)
    flags = ["-fopenmp"]
    with tempfile.TemporaryDirectory(prefix="sphpy-openmp-") as tmp:
        src = os.path.join(tmp, "openmp.c")
        with open(src, "w") as f:
            f.write(_OPENMP_PROGRAM)
        try:  # a compiler error printed here is an answer, not a failure of the build
            objects = compiler.compile([src], output_dir=tmp, extra_postargs=flags)
            compiler.link_executable(objects, os.path.join(tmp, "openmp"), extra_postargs=flags)
        except (errors.CompileError, errors.LinkError):
            return []
    return flags


OPENMP = openmp_flags()
print(f"sphpy: building the engine {'with OpenMP' if OPENMP else 'single-threaded (no OpenMP)'}")

ffibuilder = FFI()
ffibuilder.cdef((Path(__file__).parent / "_cdef.h").read_text())
ffibuilder.set_source_pkgconfig(
    "sphpy._libsph",
    ["gsl"],
    '#include "sph.h"',
    sources=sorted(
        str(p.relative_to(ROOT)) for p in CSRC.glob("*.c") if p.name != "main.c"
    ),
    include_dirs=[str(CSRC)],
    extra_compile_args=["-std=c99", "-O3", "-fno-math-errno", "-fno-trapping-math", "-ffp-contract=off", *OPENMP],  # as the Makefile
    extra_link_args=OPENMP,
)

if __name__ == "__main__":
    ffibuilder.compile(verbose=True)
