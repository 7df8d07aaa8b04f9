#!/usr/bin/python3
"""When and where an impact's concrete leaves the slab's rear face, from its VTK
snapshots (docs/validation.md, What does not match).

usage: tools/rear_face_mass.py OUT [OUT...]

For each run folder OUT of an impact, one row per particle snapshot: the time, the
penetration and the missile's velocity (series.csv at that time), the concrete beyond
the rear face as summary.json's scabbed_mass_kg counts it (its centre more than R_max
past the face), split by the distance of the DE from the missile's axis (within the
missile's radius, then to 0.139, 0.25 and 0.4 m, then farther), and the concrete of the
slab's rear half moving away from the missile (out of the rear face) faster than 1 m/s.
The slab lies between z = 0 (its rear face) and its thickness, the missile on the axis
through its centre. Masses from the DEs' radii and the concrete DEs' density."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from demcrete_tools.impact_tables import for_each, rear_face_mass  # noqa: E402

if __name__ == "__main__":
    sys.exit(for_each(sys.argv, __doc__.split("\n\n")[1], rear_face_mass))
