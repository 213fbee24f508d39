#!/usr/bin/env bash
# The sdist is complete: build it, check what it holds, build a wheel from the
# unpacked sdist (outside the checkout), install that wheel in a new virtual
# environment and, from a directory outside the checkout, run a Sod step,
# `sphpy run` and `sphpy plot`.  Prints a transcript; exits non-zero on the
# first failure.  Needs the package index (the build requirements and
# numpy, cffi, matplotlib and tqdm for the new environment).
#
#   bash scripts/check_sdist.sh              # in a new temporary directory
#   CHECK_SDIST_DIR=DIR bash scripts/check_sdist.sh   # in DIR (kept)
#   PYTHON=python3 bash scripts/check_sdist.sh        # another interpreter
set -euo pipefail
REPO="$(cd "$(dirname "$0")/.." && pwd)"
PYTHON="${PYTHON:-$REPO/.venv/bin/python}"
if [ -n "${CHECK_SDIST_DIR:-}" ]; then
  WORK="$CHECK_SDIST_DIR"
  mkdir -p "$WORK"
else
  WORK="$(mktemp -d "${TMPDIR:-/tmp}/sphpy-sdist.XXXXXX")"
fi
case "$WORK/" in "$REPO"/*) echo "check_sdist: $WORK is inside the checkout" >&2; exit 2;; esac

step() { printf '\n$ %s\n' "$*"; "$@"; }
# Run a build or an install into the log $WORK/NAME.log: print its last line
# (or, if it fails, its last 40), without the package index's noise about
# unreachable extra indexes.
logged() {
  local log="$WORK/$1.log" status=0
  shift
  "$@" >"$log" 2>&1 || status=$?
  if [ "$status" -eq 0 ]; then
    grep -v -e '^WARNING: Location' -e '^[[:space:]]*$' "$log" | tail -n 1 | sed 's/^/  /'
  else
    grep -v -e '^WARNING: Location' "$log" | tail -n 40
    echo "check_sdist: FAILED (status $status): $*"
    exit 1
  fi
}

echo "check_sdist: checkout $REPO ($(git -C "$REPO" rev-parse --short HEAD 2>/dev/null || echo '?'))"
echo "check_sdist: working in $WORK"
"$PYTHON" -c "import build" 2>/dev/null || logged pip-build "$PYTHON" -m pip install build

# 1. The sdist, and what it must hold.  Built from a copy of the checkout's
# files that git tracks or would track (as a fresh clone with these changes
# would have them): setuptools would otherwise also take the files listed in
# a stale sphpy.egg-info/SOURCES.txt, and it writes one into its source.
TREE="$REPO"
if git -C "$REPO" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  TREE="$WORK/checkout"
  rm -rf "$TREE"
  mkdir -p "$TREE"
  printf '\n$ git ls-files -co --exclude-standard | tar ...  (a copy of the checkout in %s)\n' "$TREE"
  (cd "$REPO" && git ls-files -co --exclude-standard | while IFS= read -r f; do [ -e "$f" ] && printf '%s\n' "$f"; done \
     | tar -cf - -T -) | tar -xf - -C "$TREE"
  echo "  $(find "$TREE" -type f | wc -l) files"
fi
printf '\n$ %s\n' "$PYTHON -m build --sdist --outdir $WORK/dist $TREE"
logged sdist "$PYTHON" -m build --sdist --outdir "$WORK/dist" "$TREE"
SDIST="$(ls "$WORK"/dist/sphpy-*.tar.gz)"
printf '\n$ tar tzf %s  (the files that matter)\n' "$(basename "$SDIST")"
LISTING="$(tar tzf "$SDIST")"
missing=0
for f in LICENSE README.md pyproject.toml setup.py MANIFEST.in Makefile \
         sphpy/_cdef.h sphpy/_build.py sphpy/py.typed sphpy/pictures/plot.py sphpy/pictures/figures.py sphpy/studies/runs.py sphpy/exact/ideal.py \
         tests/c/test_engine.c plotting/plot.py scripts/bootstrap.sh; do
  if grep -qx "sphpy-[^/]*/$f" <<<"$LISTING"; then echo "  have $f"; else echo "  MISSING $f"; missing=1; fi
done
for ext in c h; do
  for src in "$REPO"/csrc/*."$ext"; do
    f="csrc/$(basename "$src")"
    grep -qx "sphpy-[^/]*/$f" <<<"$LISTING" || { echo "  MISSING $f"; missing=1; }
  done
done
echo "  csrc: $(grep -c '/csrc/.*\.c$' <<<"$LISTING") .c and $(grep -c '/csrc/.*\.h$' <<<"$LISTING") .h files; $(wc -l <<<"$LISTING") entries in all"
[ "$missing" -eq 0 ] || { echo "check_sdist: FAILED: the sdist lacks files"; exit 1; }

# 2. A wheel from the unpacked sdist, away from the checkout.
step tar xzf "$SDIST" -C "$WORK"
SRC="$WORK/$(basename "$SDIST" .tar.gz)"
printf '\n$ (cd %s && %s -m build --wheel --outdir %s/wheel .)\n' "$SRC" "$PYTHON" "$WORK"
(cd "$SRC" && logged wheel "$PYTHON" -m build --wheel --outdir "$WORK/wheel" .)
echo "  build requirements: $(grep -A4 'Installing packages in isolated' "$WORK/wheel.log" | sed -n 's/^  - //p' | sort -u | paste -sd ' ')"
grep -h '^sphpy: building' "$WORK/wheel.log" | sort -u | sed 's/^/  /' || true
WHEEL="$(ls "$WORK"/wheel/sphpy-*.whl)"
printf '\n$ unzip -l %s  (sphpy/ entries)\n' "$(basename "$WHEEL")"
"$PYTHON" - "$WHEEL" <<'EOF'
import sys, zipfile
wheel = zipfile.ZipFile(sys.argv[1])
names = wheel.namelist()
for n in sorted(names):
    if n.startswith("sphpy/"):
        print("  " + n)
for meta in ("WHEEL", "METADATA"):
    text = wheel.read(next(n for n in names if n.endswith(".dist-info/" + meta))).decode()
    for line in text.splitlines():
        if line.startswith(("Generator:", "License-Expression:", "License-File:")):
            print(f"  dist-info/{meta}: {line}")
need = ["sphpy/py.typed", "sphpy/pictures/plot.py", "sphpy/pictures/figures.py", "sphpy/studies/runs.py",
        "sphpy/exact/ideal.py", "sphpy/engine/simulation.py"]
need_ext = [n for n in names if n.startswith("sphpy/_libsph") and n.endswith(".so")]
missing = [n for n in need if n not in names] + ([] if need_ext else ["sphpy/_libsph*.so"])
if missing:
    sys.exit(f"check_sdist: FAILED: the wheel lacks {missing}")
EOF

# 3. A new virtual environment with that wheel (its dependencies from the index).
step "$PYTHON" -m venv --clear "$WORK/venv"
VPY="$WORK/venv/bin/python"
printf '\n$ %s -m pip install %s\n' "$VPY" "$(basename "$WHEEL")"
logged install "$VPY" -m pip install "$WHEEL"
"$VPY" -m pip list 2>/dev/null | grep -E '^(sphpy|numpy|cffi|matplotlib|tqdm) '

# 4. From a directory outside the checkout.
mkdir -p "$WORK/run"
cd "$WORK/run"
export MPLBACKEND=Agg
printf '\n$ cd %s\n' "$PWD"
step "$VPY" -c '
import sys
import numpy as np
import sphpy
assert not any(m.split(".")[0] == "matplotlib" for m in sys.modules), "import sphpy imported matplotlib"
sim = sphpy.Simulation("shock_tube", n=90, eos="ideal")
sim.step()
print("sphpy", sphpy.__version__, "from", sphpy.__file__)
assert sim.t > 0 and np.all(np.isfinite(sim.rho))
print(f"one Sod step: t = {sim.t:.3e}, rho in [{sim.rho.min():.4f}, {sim.rho.max():.4f}]")
'
step "$WORK/venv/bin/sphpy" run -f sod.tsv -i shock_tube -e ideal -N 90 -t 0.05 -q
step "$WORK/venv/bin/sphpy" plot sod.tsv
step "$WORK/venv/bin/sphpy" figures --help
printf '\n$ ls -l %s\n' "$PWD"
ls -l
"$VPY" -c 'import sys; d = open("sod.png", "rb").read(8); sys.exit(d != b"\x89PNG\r\n\x1a\n")' \
  || { echo "check_sdist: FAILED: sod.png is not a PNG"; exit 1; }
echo
echo "check_sdist: OK"
