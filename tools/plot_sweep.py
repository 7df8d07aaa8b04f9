#!/usr/bin/python3
"""Figures of a sweep (demcrete sweep, demcrete ballistic-limit): each outcome of
sweep.csv against the first varied key, one line per value of the others; for a sweep
of impacts over the missile's mass or velocity, the penetration with Li & Chen's depth,
the slab's thickness and Fullard's perforation side. Writes DIR/plots/sweep_<column>.png
and prints one line "plots: <files>" (nothing with --quiet).

usage: tools/plot_sweep.py SWEEP_DIR [--quiet]
The plots are in the package demcrete_tools (demcrete_tools/plot_sweep.py).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from demcrete_tools.plot_sweep import plot_sweep  # noqa: E402


def main(argv):
    if len(argv) < 2 or argv[1].startswith("-"):
        print(__doc__, file=sys.stderr)
        return 2
    plot_sweep(argv[1], quiet="--quiet" in argv[2:])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
