#!/usr/bin/python3
"""Several demcrete impact runs compared.

usage: compare_impacts.py OUT [OUT ...] [--out DIR] [--quiet]

Each OUT is an impact run's output folder (series.csv and summary.json), or
LABEL=OUT to choose its legend label; otherwise a run is labelled by its
summary's scenario name and concrete law (when the summary has them), else by
its folder's name. Writes into DIR (default: the current folder):
  compare_penetration.png   penetration versus time of every run
  compare_hardening.png     fraction of links in hardening (and ever hardened) versus time
  residual_velocity.png     when runs of one slab and missile differ only by the impact
                            velocity: residual versus impact velocity, Fullard's ballistic
                            limit and the model's one, bracketed by the fastest run that
                            does not perforate and the slowest that does
Prints a table (name, impact velocity, perforated, residual velocity, maximum
penetration), the model's ballistic limits, then "plots: <files>"; nothing
with --quiet. A missing folder, series.csv or
summary.json: one line "error: ..." on stderr and exit 2.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from demcrete_tools.compare_impacts import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
