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
# The last snapshot is the final state: its positions in full (Float64: final.csv's
# 17 digits, bit for bit), velocity and radius in Float32 (7 digits), the codes in
# UInt8, all through zlib-compressed appended data (what ParaView writes).
last_file = os.path.join(out, "vtk", datasets[-1].get("file"))
check('compressor="vtkZLibDataCompressor"' in open(last_file, "rb").read(2000).decode("latin-1"),
      "snapshots are zlib-compressed")
reader = vtk.vtkXMLUnstructuredGridReader()
reader.SetFileName(last_file)
reader.Update()
grid = reader.GetOutput()
pd = grid.GetPointData()
points = grid.GetPoints()
check(points.GetDataType() == vtk.VTK_DOUBLE, "positions in Float64")
check(pd.GetArray("velocity_m_s").GetDataType() == vtk.VTK_FLOAT, "velocity in Float32")
check(pd.GetArray("material").GetDataType() == vtk.VTK_UNSIGNED_CHAR, "material in UInt8")
codes = {"concrete": 0, "steel": 1}
for i in range(0, n, max(1, n // 200)):
    row = final[i + 1]
    check(list(points.GetPoint(i)) == [float(v) for v in row[0:3]], f"DE {i}: position as in final.csv")
    check(abs(pd.GetArray("radius_m").GetValue(i) - float(row[3])) <= 1e-7 * float(row[3]), f"DE {i}: radius")
    v = pd.GetArray("velocity_m_s").GetTuple3(i)
    check(all(abs(v[a] - float(row[4 + a])) <= 1e-7 * abs(float(row[4 + a])) + 1e-30 for a in range(3)),
          f"DE {i}: velocity to 7 digits")
    check(pd.GetArray("material").GetValue(i) == codes[row[7]], f"DE {i}: material")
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
