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
import math
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from demcrete_tools.readers import InputError, read_series, read_summary  # noqa: E402

BANDS_M = (0.139, 0.25, 0.4)  # beyond the missile's radius: to the reference's radius, then wider
MOVING_M_S = 1.0


def snapshots(out):
    pvd = os.path.join(out, "vtk", "particles.pvd")
    if not os.path.isfile(pvd):
        raise InputError(f"{pvd}:0", "no particle snapshots (run with simulation.vtk_every > 0)")
    for ds in ET.parse(pvd).getroot().findall(".//DataSet"):
        yield float(ds.get("timestep")), os.path.join(out, "vtk", ds.get("file"))


def read_des(vtu):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(vtu)
    reader.Update()
    grid = reader.GetOutput()
    data = grid.GetPointData()
    xyz = vtk_to_numpy(grid.GetPoints().GetData()).reshape(-1, 3)
    radius = vtk_to_numpy(data.GetArray("radius_m")).astype(float)
    concrete = vtk_to_numpy(data.GetArray("material")) == 0
    velocity = vtk_to_numpy(data.GetArray("velocity_m_s")).reshape(-1, 3)
    return xyz, radius, concrete, velocity


def report(out):
    summary = read_summary(out)
    series = read_series(out)
    slab, missile = summary["slab"], summary["missile"]
    lx, ly, thickness = slab["size_m"]
    density = slab["concrete_de_density_kg_m3"]
    r_max = summary["packing"]["r_max_m"]
    radius_missile = 0.5 * missile["diameter_m"]
    edges = (0.0, radius_missile) + tuple(b for b in BANDS_M if b > radius_missile) + (math.inf,)
    print(f"{out}: missile d = {missile['diameter_m']} m, {missile['mass_kg']} kg at {missile['velocity_m_s']} m/s; "
          f"outcome {summary.get('outcome')}, scabbed_mass_kg {summary.get('scabbed_mass_kg', float('nan')):.1f}")
    bands = "  ".join(f"{lo:.3f}-{hi:.3f} m" if hi < math.inf else f"> {lo:.3f} m" for lo, hi in zip(edges, edges[1:]))
    print(f"{'t (ms)':>7} {'pen. (mm)':>9} {'v (m/s)':>8} {'beyond rear (kg)':>16}   by distance from the axis: {bands}"
          f"   {'rear half moving out (kg)':>25}")
    for t, vtu in snapshots(out):
        xyz, radius, concrete, velocity = read_des(vtu)
        mass = density * 4.0 / 3.0 * math.pi * radius**3
        axis = np.hypot(xyz[:, 0] - 0.5 * lx, xyz[:, 1] - 0.5 * ly)
        beyond = concrete & (xyz[:, 2] < -r_max)
        moving = concrete & (xyz[:, 2] < 0.5 * thickness) & (velocity[:, 2] < -MOVING_M_S)
        k = min(np.searchsorted(series["t_s"], t), len(series["t_s"]) - 1)
        parts = [mass[beyond & (axis >= lo) & (axis < hi)].sum() for lo, hi in zip(edges, edges[1:])]
        print(f"{t * 1e3:7.2f} {series['penetration_m'][k] * 1e3:9.1f} {series['missile_velocity_m_s'][k]:8.1f} "
              f"{mass[beyond].sum():16.1f}   " + "  ".join(f"{p:13.1f}" for p in parts) +
              f"   {mass[moving].sum():25.1f}")
    print()


def main(argv):
    if len(argv) < 2:
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    try:
        for out in argv[1:]:
            report(out)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
