#!/usr/bin/python3
"""Several demcrete runs' series on one plot.

usage: compare_curves.py --x COLUMN --y COLUMN --out FILE.png [--xscale F] [--yscale F]
                         [--xlabel TEXT] [--ylabel TEXT] [--title TEXT] [--quiet]
                         LABEL=OUT [LABEL=OUT ...]

Each LABEL=OUT is a run's output folder (holding series.csv) and its legend
label; a bare OUT is labelled with the folder's name. The plotted values are
column * scale, e.g. the uniaxial curves of two specimens in % and MPa:
  compare_curves.py --x axial_strain --y axial_stress_pa --xscale 100 --yscale 1e-6 \\
      --out cmp.png small=out/uniaxial-2400 large=out/uniaxial-24000
A run lacking one of the columns is left out with a warning on stderr; when no
run has both, or a folder has no series.csv: "error: ..." and exit 2.
Prints "plots: FILE" unless --quiet.
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from demcrete_tools.compare_curves import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
