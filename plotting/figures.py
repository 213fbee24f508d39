#!/usr/bin/env python3
"""Make the figures: `python plotting/figures.py` is `sphpy figures` (sphpy/pictures/figures.py)."""
import sys

from sphpy.pictures.figures import main

sys.exit(main(prog="figures.py"))
