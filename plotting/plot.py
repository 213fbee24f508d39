#!/usr/bin/env python3
"""Plot an sphpy TSV file: `python plotting/plot.py FILE.tsv` is `sphpy plot FILE.tsv` (sphpy/pictures/plot.py)."""
import sys

from sphpy.pictures.plot import main

sys.exit(main(prog="plot.py"))
