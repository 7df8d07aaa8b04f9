"""Tables of an impact run printed for the docs (docs/validation.md, What does not
match): when and where its concrete leaves the rear face (rear_face_mass.py), and a
section's concrete links by state (section_states.py)."""
import csv
import math
import os
import sys
import xml.etree.ElementTree as ET
from collections import Counter

import numpy as np

from demcrete_tools.readers import InputError, read_series, read_summary, vtk_snapshot_reader


def for_each(argv, usage, report):
    """report(argument) for each command-line argument; usage and exit 2 without one,
    "error: ..." and exit 2 on a bad input."""
    if len(argv) < 2:
        print(usage, file=sys.stderr)
        return 2
    try:
        for argument in argv[1:]:
            report(argument)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    return 0


# rear_face_mass.py
BANDS_M = (0.139, 0.25, 0.4)  # beyond the missile's radius: to the reference's radius, then wider
MOVING_M_S = 1.0


def snapshots(out):
    pvd = os.path.join(out, "vtk", "particles.pvd")
    if not os.path.isfile(pvd):
        raise InputError(f"{pvd}:0", "no particle snapshots (run with simulation.vtk_every > 0)")
    for ds in ET.parse(pvd).getroot().findall(".//DataSet"):
        yield float(ds.get("timestep")), os.path.join(out, "vtk", ds.get("file"))


def read_des(vtu):
    from vtk.util.numpy_support import vtk_to_numpy

    reader = vtk_snapshot_reader(vtu)
    reader.SetFileName(vtu)
    reader.Update()
    grid = reader.GetOutput()
    data = grid.GetPointData()
    xyz = vtk_to_numpy(grid.GetPoints().GetData()).reshape(-1, 3)
    radius = vtk_to_numpy(data.GetArray("radius_m")).astype(float)
    concrete = vtk_to_numpy(data.GetArray("material")) == 0
    velocity = vtk_to_numpy(data.GetArray("velocity_m_s")).reshape(-1, 3)
    return xyz, radius, concrete, velocity


def rear_face_mass(out):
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



# section_states.py
STATES = ("elastic", "hardening1", "hardening2", "unloading", "softening", "broken")


def read_links(path):
    if not os.path.isfile(path):
        raise InputError(f"{path}:0", "no such section file")
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    rows = list(csv.DictReader(lines))
    for name in ("state", "ever_hardened", "steel"):
        if rows and name not in rows[0]:
            raise InputError(f"{path}:1", f"no column {name}: not a links section")
    return [r for r in rows if r["steel"] != "1"]


def section_states(path):
    links = read_links(path)
    count = Counter((r["state"], r["ever_hardened"] == "1") for r in links)
    ever = sum(v for (_, e), v in count.items() if e)
    print(f"{path}: {len(links)} concrete links, {ever} ever hardened")
    print(f"{'state':>12} {'links':>7} {'of them ever hardened':>22}")
    for state in STATES + tuple(sorted({s for s, _ in count} - set(STATES))):
        total = count[(state, False)] + count[(state, True)]
        if total:
            print(f"{state:>12} {total:7d} {count[(state, True)]:22d}")
    broken = count[("broken", True)]
    share = f"{100.0 * broken / ever:.1f} %" if ever else "-"
    line = f"ever hardened and broken now: {broken} of {ever} ({share})"
    if links and "broke_in_shear" in links[0]:
        shear = sum(1 for r in links if r["ever_hardened"] == "1" and r["state"] == "broken" and r["broke_in_shear"] == "1")
        line += f", {shear} of them by sliding"
    print(line + "\n")
