#!/usr/bin/python3
"""The VTK snapshots of a run on several MPI ranks against one rank's: every snapshot
the one-rank run lists, listed at the same time; the DEs (read whole, from the pieces
of a .pvtu) with the same points and fields bit for bit, in the same order; the links
the same set of lines (the two ends' positions, state, normal force, kind), whichever
piece holds each. Every snapshot, the first (before the first step) included, is
in pieces, each rank's from the set-up on.
usage: same_snapshots.py ONE_RANK_OUT MANY_RANKS_OUT"""
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
from vtk.util.numpy_support import vtk_to_numpy

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
from demcrete_tools.readers import vtk_snapshot_reader  # noqa: E402

one, many = sys.argv[1], sys.argv[2]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


def listed(out, pvd):
    sets = ET.parse(os.path.join(out, "vtk", pvd)).getroot().findall(".//DataSet")
    return [(float(d.get("timestep")), os.path.join(out, "vtk", d.get("file"))) for d in sets]


def grid(path):
    reader = vtk_snapshot_reader(path)
    reader.SetFileName(path)
    reader.Update()
    check(reader.GetErrorCode() == 0, f"{path} reads")
    return reader.GetOutput()


def arrays(data):
    return {data.GetArrayName(a): vtk_to_numpy(data.GetArray(a)) for a in range(data.GetNumberOfArrays())}


def points(g):
    return vtk_to_numpy(g.GetPoints().GetData()) if g.GetPoints() is not None else np.zeros((0, 3))


def link_rows(g):
    """One row a line: its ends' coordinates, then its cell fields, sorted."""
    xyz = points(g).astype(np.float64)
    cells = g.GetCells()
    ends = vtk_to_numpy(cells.GetConnectivityArray()).reshape(-1, 2) if g.GetNumberOfCells() else np.zeros((0, 2), int)
    fields = arrays(g.GetCellData())
    columns = [xyz[ends[:, 0]], xyz[ends[:, 1]]] + [fields[n].reshape(len(ends), -1).astype(np.float64)
                                                    for n in sorted(fields)]
    rows = np.hstack(columns) if len(ends) else np.zeros((0, 6 + len(fields)))
    return rows[np.lexsort(rows.T[::-1])] if len(rows) else rows, sorted(fields)


for pvd in ["particles.pvd", "links.pvd"]:
    a, b = listed(one, pvd), listed(many, pvd)
    check([t for t, _ in a] == [t for t, _ in b], f"{pvd}: the same snapshot times")
    for (_, fa), (_, fb) in zip(a, b):
        name = os.path.basename(fb)
        check(name.endswith(".pvtu"), f"{pvd}: {name} (parallel files, the first included)")
        ga, gb = grid(fa), grid(fb)
        if pvd == "particles.pvd":
            check(np.array_equal(points(ga), points(gb)), f"{name}: the DEs' positions")
            pa, pb = arrays(ga.GetPointData()), arrays(gb.GetPointData())
            check(sorted(pa) == sorted(pb), f"{name}: the same fields ({sorted(pa)} against {sorted(pb)})")
            for field in pa:
                check(field in pb and np.array_equal(pa[field], pb[field]), f"{name}: field {field}")
        else:
            (ra, na), (rb, nb) = link_rows(ga), link_rows(gb)
            check(na == nb, f"{name}: the same fields")
            check(len(ra) > 0, f"{name}: links")
            check(ra.shape == rb.shape and np.array_equal(ra, rb), f"{name}: the same links ({len(ra)} against {len(rb)})")

if failures:
    print("FAIL:", "; ".join(failures))
    sys.exit(1)
print(f"same snapshots: {len(listed(one, 'particles.pvd'))} of DEs and links")
