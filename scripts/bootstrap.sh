#!/usr/bin/env bash
# Install what sphpy needs on a fresh Debian machine, in three parts:
#
#   bash scripts/bootstrap.sh system   GSL and a C toolchain (apt), what the
#                                      C build needs
#   bash scripts/bootstrap.sh          those, then a virtual environment at
#                                      .venv with the package installed
#                                      editable (this compiles the cffi
#                                      extension): what `make sod` needs
#   bash scripts/bootstrap.sh test     on top of that, valgrind (apt) and the
#                                      package's `test` and `dask` extras (the
#                                      sweep tests start a LocalCluster): what
#                                      `make test` needs
set -euo pipefail
cd "$(dirname "$0")/.."
part="${1:-package}"

# apt-get install the packages named, as root or through sudo.
apt_install() {
  ((${#@})) || return 0
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "$@"
}

case "$part" in
  system | package)
    missing=()
    pkg-config --exists gsl 2>/dev/null || missing+=(libgsl-dev pkg-config)
    command -v cc >/dev/null || missing+=(gcc)
    command -v make >/dev/null || missing+=(make)
    python3 -c "import venv, ensurepip" 2>/dev/null || missing+=(python3-venv)
    apt_install "${missing[@]}"
    [ "$part" = system ] && exit 0
    [ -x .venv/bin/python ] || python3 -m venv .venv
    .venv/bin/python -m pip install -q --upgrade pip
    # Without debug information, as the Makefile's objects: Python's own
    # flags add -g, which costs a quarter of the extension's compile
    # (measured: 84 s of CPU with it, 61 without) and changes no instruction.
    CFLAGS="${CFLAGS:-} -g0" .venv/bin/python -m pip install -q -e .
    ;;
  test)
    command -v valgrind >/dev/null || apt_install valgrind
    # The extras' requirements as the installed package declares them:
    # `pip install -e '.[test,dask]'` would compile the extension again.
    mapfile -t extras < <(.venv/bin/python - <<'EOF'
import re
from importlib.metadata import requires

for requirement in requires("sphpy") or []:
    spec, _, marker = requirement.partition(";")
    if re.search(r"""extra\s*==\s*["'](test|dask)["']""", marker):
        print(spec.strip())
EOF
    )
    .venv/bin/python -m pip install -q "${extras[@]}"
    ;;
  *)
    echo "usage: bash scripts/bootstrap.sh [system | test]" >&2
    exit 2
    ;;
esac
