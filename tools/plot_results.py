#!/usr/bin/python3
"""Plots of one demcrete run.

usage: plot_results.py OUT [--quiet]

Reads OUT/summary.json, OUT/series.csv and the last snapshot listed in
OUT/vtk/particles.pvd, and writes PNGs into OUT/plots/:
  energy.png                          always
  link_states.png                     when series.csv has the link fractions
  stress_strain.png, lateral_strain.png            uniaxial, tension (signs of the loading)
  mean_stress_volumetric_strain.png                hydrostatic
  stress_axial_strain.png                          oedometric (with the links broken)
  penetration.png, missile_velocity.png, missile_force.png   impact
  link_fractions.png                  impact, with the link fractions
  section_links_<tag>.png             impact, one per OUT/sections/links_<tag>.csv
  slab_final.png                      impact, from OUT/final.csv and OUT/damage.csv
  damage_section.png                  when the last snapshot has a damage field
Prints one line "plots: <files>" (nothing with --quiet). A plot that cannot be
made gives a warning on stderr and the others are still made (exit 0). Without
OUT/series.csv: "error: OUT:0: ..." on stderr and exit 2.
The plots are in the package demcrete_tools (demcrete_tools/plots.py).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from demcrete_tools.plots import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
