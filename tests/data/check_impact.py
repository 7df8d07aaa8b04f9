#!/usr/bin/python3
"""Physics and outputs of a small impact run (tests/cli/test_impact.sh).
usage: check_impact.py OUT MASS_KG V0_M_S STANDOFF_M  (series.csv sampled every step)"""
import csv, json, math, os, sys
import xml.etree.ElementTree as ET
import vtk

out, mass, v0, standoff = sys.argv[1], float(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
failures = []
def check(cond, what):
    if not cond:
        failures.append(what)

s = json.load(open(os.path.join(out, "summary.json")))
for key in ["max_penetration_m", "perforated", "residual_velocity_m_s", "hardening_fraction_max",
            "hardening_fraction_ever", "tension_fraction_max", "broken_fraction", "formulae", "slab", "missile"]:
    check(key in s, f"summary.json lacks {key}")
rows = list(csv.DictReader(open(os.path.join(out, "series.csv"))))
col = lambda name: [float(r[name]) for r in rows]
t, pen, v, force = col("t_s"), col("penetration_m"), col("missile_velocity_m_s"), col("missile_force_n")
ke, ke_missile = col("kinetic_energy_j"), col("missile_kinetic_energy_j")
dt = s["dt_s"]

# Before contact: free flight. The nose covers the stand-off at v0 with no force,
# the missile keeps v0 exactly, and the slab does not move (no gravity).
contact = standoff / v0
free = [k for k in range(len(t)) if t[k] < contact - 2 * dt]
check(len(free) > 10, f"{len(free)} samples before contact")
for k in free:
    check(v[k] == v0, f"t = {t[k]:.3g} s: missile velocity {v[k]} != {v0} before contact")
    check(abs(pen[k] - (v0 * t[k] - standoff)) < 1e-9, f"t = {t[k]:.3g} s: nose at {pen[k]}, expected {v0 * t[k] - standoff}")
    check(abs(ke[k] - 0.5 * mass * v0 * v0) <= 1e-9 * ke[k], f"t = {t[k]:.3g} s: DEs moving before contact")

# Impulse: with the series sampled every step, the sum of F dt equals M (v0 - v_end)
# (leapfrog: v(n+1/2) = v(n-1/2) - F(n) dt / M along the axis).
impulse = sum(force[1:]) * dt
lost = mass * (v0 - v[-1])
check(abs(impulse - lost) <= 1e-6 * mass * v0, f"impulse {impulse} N s != momentum lost {lost} kg m/s")
# The missile decelerates, is pushed back (force > 0) after contact, and links break.
check(v[-1] < 0.95 * v0, f"missile not decelerating: {v[-1]} m/s")
check(all(v[k + 1] <= v[k] + 1e-12 for k in range(len(v) - 1) if force[k + 1] >= 0), "velocity rises under a braking force")
check(s["broken_fraction"] > 0.0, "no link broke")
check(s["max_penetration_m"] > 0.0, "no penetration")
# Kinematic bound: the nose cannot travel more than v0 t_end (60 mm) < the thickness (100 mm).
check(s["max_penetration_m"] <= v0 * t[-1] - standoff + 1e-9, "penetration beyond v0 t")
check(s["perforated"] is False, "perforated although v0 t is less than the thickness")
# Not through, and still moving in faster than the rest threshold (1 % of v0) when
# the run ended, or not: a longer run may yet perforate, or cannot.
expected = "undecided" if v[-1] > 0.01 * v0 else "not_perforated"
check(s["outcome"] == expected, f"outcome {s['outcome']}, expected {expected} (final velocity {v[-1]} m/s)")
check(s["slab"]["max_concrete_steel_overlap_ratio"] <= 1e-3 + 1e-12, "concrete overlapping a bar")
check(s["slab"]["n_rebar_des"] == 4 * 6 * 36, "rebar DEs")
# SPEC 1: the slab weighs what the real one does: the concrete's bulk density
# (2400 kg/m^3) over the slab less its bars, plus the bars (steel, 7850 kg/m^3)
# as cylinders of 5 mm radius one diameter long per rebar DE.
size = s["slab"]["size_m"]
bars = s["slab"]["n_rebar_des"] * math.pi * 0.005 ** 2 * 0.010
real = 2400.0 * (size[0] * size[1] * size[2] - bars) + 7850.0 * bars
check(abs(s["slab_mass_kg"] - real) <= 1e-9 * real, f"slab mass {s['slab_mass_kg']} kg, expected {real} kg")

# Sections, damage per DE, missile surface.
n = s["n_particles"]
damage = list(csv.DictReader(open(os.path.join(out, "damage.csv"))))
check(len(damage) == n and all(0.0 <= float(d["damage"]) <= 1.0 for d in damage), "damage.csv")
for tag in ["t0.350ms", "final"]:
    for kind in ["des", "links"]:
        path = os.path.join(out, "sections", f"{kind}_{tag}.csv")
        check(os.path.isfile(path), f"{path} missing")
        if os.path.isfile(path):
            lines = [l for l in open(path) if not l.startswith("#")]
            check(len(lines) > 10, f"{path}: {len(lines)} lines")
bodies = ET.parse(os.path.join(out, "vtk", "bodies.pvd")).getroot().findall(".//DataSet")
check(len(bodies) >= 2, "bodies.pvd lists the missile snapshots")
for d in bodies:
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.path.join(out, "vtk", d.get("file")))
    reader.Update()
    grid = reader.GetOutput()
    check(reader.GetErrorCode() == 0 and grid.GetNumberOfCells() > 10, f"{d.get('file')}: missile surface")
    # The first ring of the surface: point 0 and the point half a turn later are
    # a diameter apart, whatever the missile's orientation.
    half = grid.GetNumberOfPoints() and 24
    p0, p1 = grid.GetPoint(0), grid.GetPoint(half)
    width = math.dist(p0, p1)
    check(abs(width - s["missile"]["diameter_m"]) < 1e-9, f"{d.get('file')}: missile diameter {width}")
for png in ["penetration.png", "missile_velocity.png", "link_states.png"]:
    check(os.path.isfile(os.path.join(out, "plots", png)), f"plots/{png} missing")

if failures:
    print("\n".join("FAIL: " + f for f in failures))
    sys.exit(1)
print(f"impact checks passed: {len(rows)} rows, max penetration {s['max_penetration_m'] * 1e3:.3g} mm, "
      f"v_end {v[-1]:.4g} m/s, impulse {impulse:.6g} N s vs {lost:.6g}, broken {s['broken_fraction']:.4f}")
