"""Sums the seed-1 full-fidelity screens by object: python compare.py NAME... (NAME: a screen prefix in this
folder, e.g. shipped, mpr_full_1200). Uses session 21's compare."""
import os
import runpy
import sys

here = os.path.dirname(os.path.abspath(__file__))
compare = runpy.run_path(os.path.join(here, "..", "..", "2026-12-19-s21", "mpr-crouch", "compare.py"))["compare"]
compare(here, sys.argv[1:], "_seed1_full40.json")
