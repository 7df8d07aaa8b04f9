#!/usr/bin/python3
"""Reads back every output of a run: summary.json, series.csv, final.csv, and the
VTK snapshots with VTK's own XML reader. usage: check_outputs.py OUT_DIR N_DES [links]
With "links": the run had cohesive links, so the link snapshots hold lines with
their state and normal force, the DEs a damage field, series.csv the link fractions."""
import csv, json, math, os, sys
import xml.etree.ElementTree as ET
import vtk

out, n = sys.argv[1], int(sys.argv[2])
with_links = len(sys.argv) > 3 and sys.argv[3] == "links"
failures = []
def check(cond, what):
    if not cond:
        failures.append(what)

summary = json.load(open(os.path.join(out, "summary.json")))
for key in ["scenario", "type", "n_particles", "n_links_initial", "mean_links_per_de", "dt_s", "steps",
            "threads", "wall_s", "particle_steps_per_s", "energy_balance_error"]:
    check(key in summary, f"summary.json lacks {key}")
check(summary.get("n_particles") == n, "n_particles")

rows = list(csv.reader(open(os.path.join(out, "series.csv"))))
header = rows[0]
check(header[0] == "t_s", "series.csv starts with t_s")
check(all("_" in h or h == "step" for h in header), "every series column carries a unit")
check(len(rows) > 2 and all(len(r) == len(header) for r in rows[1:]), "series.csv rows")
check(all(math.isfinite(float(v)) for r in rows[1:] for v in r), "series.csv values finite")

final = list(csv.reader(open(os.path.join(out, "final.csv"))))
check(final[0] == "x,y,z,radius,vx,vy,vz,material,fixed".split(","), "final.csv header")
check(len(final) == n + 1, "final.csv rows")

pvd = ET.parse(os.path.join(out, "vtk", "particles.pvd")).getroot()
datasets = pvd.findall(".//DataSet")
check(len(datasets) >= 2, "pvd lists the snapshots")
times = [float(d.get("timestep")) for d in datasets]
check(times == sorted(times), "pvd times increase")
for d in datasets:
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.path.join(out, "vtk", d.get("file")))
    reader.Update()
    grid = reader.GetOutput()
    check(grid.GetNumberOfPoints() == n, f"{d.get('file')}: {grid.GetNumberOfPoints()} points")
    pd = grid.GetPointData()
    for name, comps in [("radius_m", 1), ("velocity_m_s", 3), ("material", 1), ("fixed", 1)]:
        arr = pd.GetArray(name)
        check(arr is not None and arr.GetNumberOfComponents() == comps, f"{d.get('file')}: field {name}")
    radii = pd.GetArray("radius_m")
    if radii is not None:
        check(all(radii.GetValue(i) > 0 for i in range(n)), "radii positive")
links = ET.parse(os.path.join(out, "vtk", "links.pvd")).getroot().findall(".//DataSet")
check(len(links) == len(datasets), "links.pvd")
for d in links:
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.path.join(out, "vtk", d.get("file")))
    reader.Update()
    check(reader.GetErrorCode() == 0, f"{d.get('file')} readable")
    grid = reader.GetOutput()
    if with_links:
        check(grid.GetNumberOfCells() == summary["n_links_initial"], f"{d.get('file')}: one line per initial link")
        check(grid.GetCellType(0) == vtk.VTK_LINE, "links are lines")
        for name in ["state", "normal_force_n"]:
            check(grid.GetCellData().GetArray(name) is not None, f"{d.get('file')}: link field {name}")
if with_links:
    for name in ["hardening_fraction", "tension_fraction", "broken_fraction", "hardening_ever_fraction"]:
        check(name in header, f"series.csv has {name}")
    last = ET.parse(os.path.join(out, "vtk", "particles.pvd")).getroot().findall(".//DataSet")[-1]
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.path.join(out, "vtk", last.get("file")))
    reader.Update()
    damage = reader.GetOutput().GetPointData().GetArray("damage")
    check(damage is not None, "DEs carry a damage field")
    if damage is not None:
        values = [damage.GetValue(i) for i in range(n)]
        check(all(0.0 <= v <= 1.0 for v in values), "damage in [0, 1]")
        check(max(values) > 0.0, "some DE is damaged")

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    print(f"0 passed, {len(failures)} failed")
    sys.exit(1)
print("1 passed, 0 failed")
