#!/usr/bin/python3
"""Several sweeps on one figure: an outcome of each sweep.csv against their common
first varied key (the paper's Fig. 14: the thick slab's maximum penetration against the
missile's mass, both laws, with Li & Chen's depth, the slab's thickness and the side of
Fullard's limit where the slab is perforated, shaded, from the first sweep's points).

usage: tools/compare_sweeps.py OUT.png SWEEP_DIR[=LABEL]... [--column max_penetration_m] [--title TEXT]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from demcrete_tools.plot_sweep import OUTCOMES, compare_sweeps  # noqa: E402


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("out", help="the PNG to write")
    parser.add_argument("sweeps", nargs="+", help="SWEEP_DIR or SWEEP_DIR=LABEL")
    parser.add_argument("--column", default="max_penetration_m", choices=[c for c, _, _ in OUTCOMES])
    parser.add_argument("--title")
    args = parser.parse_args(argv[1:])
    labelled = []
    for item in args.sweeps:
        folder, _, label = item.partition("=")
        labelled.append((folder, label or os.path.basename(os.path.abspath(folder))))
    try:
        compare_sweeps(args.out, labelled, args.column, args.title)
    except (OSError, ValueError, KeyError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(f"plot: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
