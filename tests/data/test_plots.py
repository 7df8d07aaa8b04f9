#!/usr/bin/python3
"""Self-test of tools/plot_results.py, tools/compare_curves.py and tools/compare_impacts.py.

usage: test_plots.py [--keep]

Fabricates small run folders (series.csv, summary.json and, for some, a tiny
particles .vtu written by VTK's own writer with its .pvd; for impacts also the
mid-plane sections/, final.csv and damage.csv) for each run type in a
temporary folder, runs the tools as subprocesses and checks their PNGs and
messages. Prints "N passed, M failed"; exit 1 on any failure. With --keep the
folder is kept and its path printed, to look at the plots."""
import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import vtk

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(os.path.dirname(os.path.dirname(HERE)), "tools")
PLOT = os.path.join(TOOLS, "plot_results.py")
COMPARE = os.path.join(TOOLS, "compare_curves.py")
COMPARE_IMPACTS = os.path.join(TOOLS, "compare_impacts.py")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
MIN_PNG_BYTES = 8000

passed = 0
failures = []


def check(cond, what):
    global passed
    if cond:
        passed += 1
    else:
        failures.append(what)
        print(f"FAIL: {what}")


# --- fabricated runs -------------------------------------------------------

LINK_COLUMNS = ["hardening_fraction", "hardening_ever_fraction", "tension_fraction", "broken_fraction",
                "elastic_fraction", "hardening1_fraction", "hardening2_fraction", "unloading_fraction",
                "softening_fraction"]


def energy_columns(t, e0, work=None):
    """Plausible energies: the kinetic energy is dissipated over the run."""
    s = t / t[-1]
    gone = e0 * (1 - np.exp(-4 * s))
    work = np.zeros_like(t) if work is None else work
    cols = {
        "kinetic_energy_j": e0 - gone + 0.3 * work,
        "elastic_energy_j": 0.2 * e0 * s * np.exp(-3 * s) + 0.2 * work,
        "damping_dissipation_j": 0.05 * gone,
        "friction_dissipation_j": 0.25 * gone + 0.2 * work,
        "plastic_dissipation_j": 0.4 * gone + 0.2 * work,
        "rupture_dissipation_j": 0.3 * gone + 0.1 * work,
        "boundary_work_j": work,
        "gravity_work_j": np.full_like(t, 0.0),
    }
    now = sum(v for k, v in cols.items() if not k.endswith("work_j"))
    cols["energy_balance_error"] = (now - work - e0) / max(e0 + float(np.max(np.abs(work))), 1e-300) \
        + 2e-4 * np.sin(40 * s)
    return cols


def link_columns(s):
    broken = 0.3 / (1 + np.exp(-12 * (s - 0.5)))
    ever = np.minimum(0.6 * s / 0.4, 0.6)
    hardening = 0.35 * np.exp(-((s - 0.3) / 0.15) ** 2)
    tension = 0.25 + 0.1 * np.sin(6 * s)
    return {
        "hardening_fraction": hardening,
        "hardening_ever_fraction": ever,
        "tension_fraction": tension,
        "broken_fraction": broken,
        "elastic_fraction": 1 - hardening - broken - 0.05 * s,
        "hardening1_fraction": 0.6 * hardening,
        "hardening2_fraction": 0.4 * hardening,
        "unloading_fraction": 0.03 * s,
        "softening_fraction": 0.02 * s,
    }


def work_done(stress, strain, volume=1e-3):
    """Boundary work (J) into a specimen of volume m^3: the integral of stress d(strain)."""
    return np.concatenate([[0.0], np.cumsum(0.5 * (stress[1:] + stress[:-1]) * np.diff(strain))]) * volume


def write_series(folder, columns):
    names = list(columns)
    table = np.column_stack([columns[n] for n in names])
    with open(os.path.join(folder, "series.csv"), "w") as f:
        f.write(",".join(names) + "\n")
        for row in table:
            f.write(",".join(f"{v:.9g}" for v in row) + "\n")


def write_summary(folder, summary):
    with open(os.path.join(folder, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)


def write_vtu(path, xyz, radius, damage=None):
    """DEs as vertex cells with the point fields of a demcrete snapshot."""
    n = len(radius)
    points = vtk.vtkPoints()
    points.SetDataTypeToDouble()
    for p in xyz:
        points.InsertNextPoint(*p)
    grid = vtk.vtkUnstructuredGrid()
    grid.SetPoints(points)
    grid.Allocate(n)
    for i in range(n):
        grid.InsertNextCell(vtk.VTK_VERTEX, 1, [i])

    def field(name, values, comps=1):
        arr = vtk.vtkDoubleArray()
        arr.SetName(name)
        arr.SetNumberOfComponents(comps)
        arr.SetNumberOfTuples(n)
        for i in range(n):
            if comps == 1:
                arr.SetValue(i, float(values[i]))
            else:
                arr.SetTuple(i, [float(v) for v in values[i]])
        grid.GetPointData().AddArray(arr)

    field("radius_m", radius)
    field("velocity_m_s", np.zeros((n, 3)), 3)
    field("material", np.zeros(n))
    field("fixed", np.zeros(n))
    if damage is not None:
        field("damage", damage)
    writer = vtk.vtkXMLUnstructuredGridWriter()
    writer.SetFileName(path)
    writer.SetInputData(grid)
    writer.SetDataModeToAppended()
    if writer.Write() != 1:
        raise RuntimeError(f"vtk could not write {path}")


def write_snapshots(folder, with_damage=True):
    """A small hexagonal-ish block of DEs, 0.1 x 0.05 x 0.2 m, in two snapshots;
    the last has damage growing towards the top middle, as under a missile."""
    vtk_dir = os.path.join(folder, "vtk")
    os.makedirs(vtk_dir)
    r = 0.005
    xyz, radius = [], []
    for k in range(20):
        for j in range(5):
            for i in range(10):
                shift = 0.5 * r * ((j + k) % 2)
                xyz.append(((2 * i + 1) * r + shift, (2 * j + 1) * r, (2 * k + 1) * r))
                radius.append(r * (0.85 + 0.15 * ((i * 7 + j * 3 + k * 5) % 5) / 4))
    xyz = np.array(xyz)
    radius = np.array(radius)
    centre = np.array([0.05, 0.025, 0.2])
    distance = np.linalg.norm((xyz - centre) * [1.0, 1.0, 0.7], axis=1)
    damage = np.clip(1.2 - distance / 0.09, 0.0, 1.0)
    write_vtu(os.path.join(vtk_dir, "particles_00000000.vtu"), xyz, radius, np.zeros(len(radius)) if with_damage
              else None)
    write_vtu(os.path.join(vtk_dir, "particles_00001000.vtu"), xyz, radius, damage if with_damage else None)
    with open(os.path.join(vtk_dir, "particles.pvd"), "w") as f:
        f.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="1.0" byte_order="LittleEndian">\n'
                '<Collection>\n'
                '<DataSet timestep="0" part="0" file="particles_00000000.vtu"/>\n'
                '<DataSet timestep="0.002" part="0" file="particles_00001000.vtu"/>\n'
                '</Collection>\n</VTKFile>\n')


def base_columns(t, e0, work=None, links=True):
    cols = {"t_s": t, "step": np.arange(len(t)) * 10.0}
    cols.update(energy_columns(t, e0, work))
    if links:
        cols.update(link_columns(t / t[-1]))
    return cols


def make_uniaxial(folder, name, n=200, peak=36e6, young=30e9):
    os.makedirs(folder)
    strain_peak = 0.0022
    strain = np.linspace(0.0, 0.005, n)
    eta = strain / strain_peak
    k = young * strain_peak / peak
    stress = peak * (k * eta - eta ** 2) / (1 + (k - 2) * eta)
    stress = np.where(eta > 1.0, np.maximum(stress, 0.15 * peak), stress)
    lateral = 0.2 * strain + 0.25 * np.maximum(eta - 0.7, 0.0) ** 2 * strain_peak
    t = strain / 0.5
    cols = base_columns(t, 0.0, work=work_done(stress, strain))
    cols.update({"axial_strain": strain, "axial_stress_pa": stress, "lateral_strain": lateral,
                 "volumetric_strain": strain - 2 * lateral})
    write_series(folder, cols)
    i = int(np.argmax(stress))
    write_summary(folder, {"scenario": name, "type": "uniaxial", "peak_stress_pa": float(stress[i]),
                           "young_modulus_pa": young * 0.97, "poisson_ratio": 0.2,
                           "strain_at_peak": float(strain[i])})
    write_snapshots(folder)


def make_hydrostatic(folder):
    os.makedirs(folder)
    ev_load = np.linspace(0.0, 0.12, 150)
    p_load = 2.2e9 * ev_load * (1 - 3 * ev_load) + 3.5e10 * np.maximum(ev_load - 0.06, 0) ** 2
    p_max = float(p_load[-1])
    p_unload = np.linspace(p_max, 0.0, 60)[1:]
    ev_unload = ev_load[-1] - (p_max - p_unload) / 8e9
    ev = np.concatenate([ev_load, ev_unload])
    p = np.concatenate([p_load, p_unload])
    t = np.linspace(0.0, 0.01, len(p))
    cols = base_columns(t, 0.0, work=work_done(p, ev))
    cols.update({"mean_stress_pa": p, "volumetric_strain": ev, "stress_x_pa": p * 1.01, "stress_y_pa": p * 0.99,
                 "stress_z_pa": p})
    write_series(folder, cols)
    write_summary(folder, {"scenario": "hydro-test", "type": "hydrostatic", "max_mean_stress_pa": p_max,
                           "volumetric_strain_at_max": float(ev_load[-1]),
                           "permanent_volumetric_strain": float(ev_unload[-1])})
    write_snapshots(folder)


def impact_columns(t, v0, v_res, mass=40.0):
    """Series of an impact: penetration, missile velocity and force, energies and link fractions."""
    s = t / t[-1]
    velocity = v_res + (v0 - v_res) * np.exp(-((s / 0.35) ** 2))
    penetration = np.concatenate([[0.0], np.cumsum(0.5 * (velocity[1:] + velocity[:-1]) * np.diff(t))])
    force = 2.0 * mass * (v0 - v_res) / 0.35 ** 2 * s * np.exp(-((s / 0.35) ** 2)) / t[-1]
    cols = base_columns(t, 0.5 * mass * v0 ** 2)
    cols.update({"penetration_m": penetration, "missile_velocity_m_s": velocity, "missile_force_n": force})
    return cols


SLAB = [0.6, 0.6, 0.2]


def impact_summary(name, cols, v0, v_res, law=None, mass=40.0):
    """A summary.json of an impact run on the SLAB, with its formulae and missile."""
    perforated = v_res > 0
    summary = {"scenario": name, "type": "impact", "max_penetration_m": float(np.max(cols["penetration_m"])),
               "residual_velocity_m_s": v_res, "perforated": perforated,
               "hardening_fraction_max": float(np.max(cols["hardening_fraction"])),
               "time_of_hardening_fraction_max_s": float(cols["t_s"][int(np.argmax(cols["hardening_fraction"]))]),
               "slab": {"size_m": SLAB, "thickness_m": SLAB[2], "rebar_layer_depths_m": [0.02, 0.03, 0.17, 0.18]},
               "packing": {"r_max_m": 0.01},
               "formulae": {"li_chen_x_m": 0.07, "fullard_ballistic_limit_m_s": 110.0},
               "missile": {"diameter_m": 0.1, "length_m": 0.3, "velocity_m_s": v0, "mass_kg": mass, "nose": "flat"}}
    if law:
        summary["concrete_law"] = law
    return summary


def write_sections(folder, times):
    """sections/links_<tag>.csv and des_<tag>.csv of a mid-plane y = Ly/2: links crushed
    under the missile, in tension around, broken at the rear face, rebar near both faces."""
    sections = os.path.join(folder, "sections")
    os.makedirs(sections)
    rng = np.random.default_rng(5)
    lx, ly, h = SLAB
    for t in times:
        tag = "final" if t is None else f"t{t * 1e3:.3f}ms"
        t_s = 0.003 if t is None else t
        n = 3000
        x, z = rng.uniform(0, lx, n), rng.uniform(0, h, n)
        near = np.hypot(x - lx / 2, (z - h) * 2) < 0.12
        rear = (np.abs(x - lx / 2) < 0.15) & (z < 0.05)
        state = np.where(near, np.where(rng.random(n) < 0.6, "hardening1", "hardening2"), "elastic").astype(object)
        state[rear] = "broken"
        state[(~near) & (~rear) & (rng.random(n) < 0.05)] = "softening"
        state[(~near) & (~rear) & (rng.random(n) < 0.05)] = "unloading"
        force = rng.normal(0.0, 1000.0, n)
        steel = ((np.abs(z - 0.025) < 0.005) | (np.abs(z - 0.175) < 0.005)).astype(int)
        with open(os.path.join(sections, f"links_{tag}.csv"), "w") as f:
            f.write(f"# t_s={t_s:.9g} section y_m={ly / 2} band_m=0.01\n")
            f.write("x_m,z_m,state,ever_hardened,normal_force_n,steel\n")
            for i in range(n):
                f.write(f"{x[i]:.6g},{z[i]:.6g},{state[i]},{int(near[i])},{force[i]:.6g},{steel[i]}\n")
        with open(os.path.join(sections, f"des_{tag}.csv"), "w") as f:
            f.write(f"# t_s={t_s:.9g} section y_m={ly / 2}\n")
            f.write("x_m,y_m,z_m,radius_m,material,damage,speed_m_s\n")
            for i in range(200):
                f.write(f"{x[i]:.6g},{ly / 2:.6g},{z[i]:.6g},0.008,concrete,{float(near[i]):.3g},1.5\n")


def write_final(folder, numeric_material=False):
    """final.csv (a lattice of DEs with two rebar grids) and damage.csv, damage high around
    the crater under the missile and at the rear face."""
    lx, ly, h = SLAB
    r = 0.01
    g = np.arange(r, lx, 2 * r)
    x, y, z = np.meshgrid(g, np.arange(r, ly, 2 * r), np.arange(r, h, 2 * r), indexing="ij")
    x, y, z = x.ravel(), y.ravel(), z.ravel()
    radius = np.full(len(x), r * 0.95)
    steel = np.zeros(len(x), dtype=bool)
    bars = np.arange(0.05, lx, 0.1)
    bx, by = np.meshgrid(bars, np.arange(0.0025, ly, 0.005), indexing="ij")
    rebar = [(bx.ravel(), by.ravel()), (by.ravel(), bx.ravel())]
    for depth in (0.025, 0.175):
        for a, b in rebar:
            x, y, z = np.concatenate([x, a]), np.concatenate([y, b]), np.concatenate([z, np.full(len(a), depth)])
            radius = np.concatenate([radius, np.full(len(a), 0.0025)])
            steel = np.concatenate([steel, np.ones(len(a), dtype=bool)])
    distance = np.sqrt((x - lx / 2) ** 2 + (y - ly / 2) ** 2)
    damage = np.where(steel, 0.0, np.clip(1.0 - distance / 0.2, 0.0, 1.0) * np.where(z > 0.1, 1.0, 0.7))
    if numeric_material:
        material = np.where(steel, "1", "0")
    else:
        material = np.where(steel, "steel", "concrete")
    with open(os.path.join(folder, "final.csv"), "w") as f:
        f.write("x,y,z,radius,vx,vy,vz,material,fixed\n")
        for i in range(len(x)):
            fixed = int(min(x[i], y[i], lx - x[i], ly - y[i]) < 0.05)
            f.write(f"{x[i]:.6g},{y[i]:.6g},{z[i]:.6g},{radius[i]:.6g},0,0,0,{material[i]},{fixed}\n")
    with open(os.path.join(folder, "damage.csv"), "w") as f:
        f.write("damage\n")
        for d in damage:
            f.write(f"{d:.6g}\n")


def make_impact(folder, name="impact-test", v0=120.0, v_res=35.0, law=None, full=True, numeric_material=False):
    """An impact run; with full, also its sections/, final.csv, damage.csv and snapshots."""
    os.makedirs(folder)
    t = np.linspace(0.0, 0.003, 300)
    cols = impact_columns(t, v0, v_res)
    write_series(folder, cols)
    write_summary(folder, impact_summary(name, cols, v0, v_res, law))
    if full:
        write_sections(folder, [0.35e-3, 0.5e-3, None])
        write_final(folder, numeric_material)
        write_snapshots(folder)


def make_impact_minimal(folder):
    """An impact run of an older code: series and a summary without slab or formulae."""
    os.makedirs(folder)
    t = np.linspace(0.0, 0.003, 300)
    cols = impact_columns(t, 120.0, 0.0)
    write_series(folder, cols)
    write_summary(folder, {"scenario": "impact-old", "type": "impact", "perforated": False,
                           "max_penetration_m": float(np.max(cols["penetration_m"]))})


def make_free_plain(folder):
    """A free run without links or snapshots: only energy.png."""
    os.makedirs(folder)
    t = np.linspace(0.0, 0.5, 100)
    write_series(folder, base_columns(t, 10.0, links=False))
    write_summary(folder, {"scenario": "free-test", "type": "free"})


# --- running the tools ----------------------------------------------------

def run(args):
    p = subprocess.run([sys.executable] + args, capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def check_png(path, what):
    ok = os.path.isfile(path)
    check(ok, f"{what}: {path} exists")
    if not ok:
        return
    with open(path, "rb") as f:
        head = f.read(24)
    check(head[:8] == PNG_SIGNATURE, f"{what}: {os.path.basename(path)} has the PNG signature")
    size = os.path.getsize(path)
    check(size >= MIN_PNG_BYTES, f"{what}: {os.path.basename(path)} is {size} bytes, expected >= {MIN_PNG_BYTES}")
    if head[12:16] == b"IHDR":
        width, height = int.from_bytes(head[16:20], "big"), int.from_bytes(head[20:24], "big")
        check(width >= 300 and height >= 200, f"{what}: {os.path.basename(path)} is {width}x{height} pixels")


def check_plot_results(folder, expected, what):
    rc, out, err = run([PLOT, folder])
    check(rc == 0, f"{what}: exit status {rc} (stderr: {err.strip()})")
    check(err.strip() == "", f"{what}: no warnings, got {err.strip()!r}")
    lines = out.splitlines()
    check(len(lines) == 1 and lines[0].startswith("plots: "), f"{what}: one 'plots:' line, got {out!r}")
    listed = sorted(os.path.basename(p) for p in lines[0].split()[1:]) if lines else []
    check(listed == sorted(expected), f"{what}: listed {listed}, expected {sorted(expected)}")
    for name in expected:
        check_png(os.path.join(folder, "plots", name), what)
    made = sorted(os.listdir(os.path.join(folder, "plots"))) if os.path.isdir(os.path.join(folder, "plots")) else []
    check(made == sorted(expected), f"{what}: plots/ holds {made}")


def check_compare_impacts(root, impact):
    """compare_impacts.py on a velocity sweep of the hardening law plus one brittle run."""
    runs = []
    for v0, v_res in ((80.0, 0.0), (100.0, 0.0), (140.0, 60.0), (200.0, 150.0)):
        folder = os.path.join(root, f"sweep_{v0:.0f}")
        make_impact(folder, name="impact-sweep", v0=v0, v_res=v_res, law="hardening", full=False)
        runs.append(folder)
    brittle = os.path.join(root, "sweep_brittle")
    make_impact(brittle, name="impact-sweep", v0=100.0, v_res=20.0, law="brittle", full=False)
    out_dir = os.path.join(root, "compare_impacts")
    rc, out, err = run([COMPARE_IMPACTS] + runs + [brittle, "--out", out_dir])
    check(rc == 0, f"compare_impacts: exit status {rc} (stderr: {err.strip()})")
    check(err.strip() == "", f"compare_impacts: no warnings, got {err.strip()!r}")
    lines = out.splitlines()
    check(len(lines) >= 7 and lines[0].split()[:2] == ["name", "velocity_m_s"],
          f"compare_impacts: a table with a header, got {out!r}")
    rows = [l for l in lines if l.startswith("impact-sweep")]
    check(len(rows) == 5, f"compare_impacts: five table rows, got {rows}")
    check(any("(hardening), 140 m/s" in l and " yes " in l and "60" in l for l in rows),
          f"compare_impacts: the 140 m/s row perforated with 60 m/s, got {rows}")
    check(any(l.startswith("impact-sweep (brittle)") for l in rows), f"compare_impacts: brittle row, got {rows}")
    limit = [l for l in lines if l.startswith("ballistic limit")]
    check(len(limit) == 1 and "between 100 and 140 m/s" in limit[0] and "Fullard: 110" in limit[0],
          f"compare_impacts: the hardening sweep's ballistic limit, got {limit}")
    expected = ["compare_penetration.png", "compare_hardening.png", "residual_velocity.png"]
    check(lines[-1] == "plots: " + " ".join(os.path.join(out_dir, n) for n in expected),
          f"compare_impacts: plots line, got {lines[-1]!r}")
    for name in expected:
        check_png(os.path.join(out_dir, name), "compare_impacts")

    # Two runs, no sweep (one velocity each of different laws), --quiet: no residual_velocity.png.
    quiet_dir = os.path.join(root, "compare_impacts_quiet")
    rc, out, err = run([COMPARE_IMPACTS, f"hardening={runs[1]}", impact, "--out", quiet_dir, "--quiet"])
    check(rc == 0 and out == "" and err == "", f"compare_impacts --quiet: rc {rc}, {out!r}, {err!r}")
    made = sorted(os.listdir(quiet_dir)) if os.path.isdir(quiet_dir) else []
    check(made == ["compare_hardening.png", "compare_penetration.png"], f"compare_impacts --quiet: made {made}")

    # A missing folder, and a folder without summary.json: one line "error: ..." and exit 2.
    for bad, what in ((os.path.join(root, "no_such_run"), "no such folder"),
                      (os.path.join(root, "free"), "no summary.json")):
        if what == "no summary.json":
            os.makedirs(bad + "_nosummary")
            shutil.copy(os.path.join(runs[0], "series.csv"), bad + "_nosummary")
            bad = bad + "_nosummary"
        rc, out, err = run([COMPARE_IMPACTS, runs[0], bad, "--out", os.path.join(root, "compare_bad")])
        check(rc == 2 and out == "" and len(err.splitlines()) == 1 and err.startswith(f"error: {bad}:0: ")
              and what in err, f"compare_impacts with {what}: rc {rc}, stderr {err!r}")


def main():
    keep = "--keep" in sys.argv[1:]
    root = tempfile.mkdtemp(prefix="demcrete_plots_")
    try:
        common = ["energy.png", "link_states.png", "damage_section.png"]

        small, large = os.path.join(root, "uniaxial_small"), os.path.join(root, "uniaxial_large")
        make_uniaxial(small, "uniaxial-2400", n=120, peak=34e6)
        make_uniaxial(large, "uniaxial-24000", n=300, peak=38e6, young=32e9)
        check_plot_results(small, common + ["stress_strain.png", "lateral_strain.png"], "uniaxial")

        hydro = os.path.join(root, "hydrostatic")
        make_hydrostatic(hydro)
        check_plot_results(hydro, common + ["mean_stress_volumetric_strain.png"], "hydrostatic")

        impact = os.path.join(root, "impact")
        make_impact(impact)
        impact_plots = ["penetration.png", "missile_velocity.png", "missile_force.png", "link_fractions.png",
                        "section_links_t0.350ms.png", "section_links_t0.500ms.png", "section_links_final.png",
                        "slab_final.png"]
        check_plot_results(impact, common + impact_plots, "impact")

        numeric = os.path.join(root, "impact_numeric_material")
        make_impact(numeric, numeric_material=True)
        check_plot_results(numeric, common + impact_plots, "impact, material as 0/1")

        minimal = os.path.join(root, "impact_minimal")
        make_impact_minimal(minimal)
        check_plot_results(minimal, ["energy.png", "link_states.png", "penetration.png", "missile_velocity.png",
                                     "missile_force.png", "link_fractions.png"], "impact without sections")

        # A damage.csv that does not match final.csv: one warning, the other plots made.
        mismatch = os.path.join(root, "impact_mismatch")
        make_impact(mismatch)
        with open(os.path.join(mismatch, "damage.csv"), "a") as f:
            f.write("0.5\n")
        rc, out, err = run([PLOT, mismatch])
        check(rc == 0, f"damage.csv mismatch: exit status {rc}")
        check(err.count("warning:") == 1 and "slab_final.png" in err, f"damage.csv mismatch: one warning, {err!r}")
        check("section_links_final.png" in out and "slab_final.png" not in out,
              f"damage.csv mismatch: the other plots listed, got {out!r}")

        check_compare_impacts(root, impact)

        plain = os.path.join(root, "free")
        make_free_plain(plain)
        check_plot_results(plain, ["energy.png"], "free without links")

        # --quiet prints nothing.
        rc, out, err = run([PLOT, small, "--quiet"])
        check(rc == 0 and out == "" and err == "", f"--quiet: rc {rc}, stdout {out!r}, stderr {err!r}")

        # A snapshot without damage: no damage_section.png, no warning.
        nodamage = os.path.join(root, "nodamage")
        os.makedirs(nodamage)
        shutil.copy(os.path.join(plain, "series.csv"), nodamage)
        write_snapshots(nodamage, with_damage=False)
        check_plot_results(nodamage, ["energy.png"], "snapshot without damage")

        # A uniaxial summary whose series lacks the uniaxial columns: warnings, exit 0, energy.png made.
        lacking = os.path.join(root, "lacking")
        os.makedirs(lacking)
        shutil.copy(os.path.join(plain, "series.csv"), lacking)
        write_summary(lacking, {"scenario": "lacking", "type": "uniaxial"})
        rc, out, err = run([PLOT, lacking])
        check(rc == 0, f"missing columns: exit status {rc}")
        check(err.count("warning:") == 2, f"missing columns: two warning lines, got {err!r}")
        check(out.startswith("plots: ") and "energy.png" in out, f"missing columns: energy.png listed, got {out!r}")
        check_png(os.path.join(lacking, "plots", "energy.png"), "missing columns")

        # No series.csv: exit 2 and one line "error: OUT:0: ...".
        empty = os.path.join(root, "empty")
        os.makedirs(empty)
        rc, out, err = run([PLOT, empty])
        check(rc == 2, f"no series.csv: exit status {rc}, expected 2")
        check(out == "", f"no series.csv: nothing on stdout, got {out!r}")
        lines = err.splitlines()
        check(len(lines) == 1 and lines[0].startswith(f"error: {empty}:0: "),
              f"no series.csv: one line 'error: {empty}:0: ...', got {err!r}")
        check(not os.path.exists(os.path.join(empty, "plots")), "no series.csv: no plots/ made")

        # compare_curves: two runs on one plot, and a folder without series.csv.
        cmp_png = os.path.join(root, "compare", "uniaxial.png")
        rc, out, err = run([COMPARE, "--x", "axial_strain", "--y", "axial_stress_pa", "--xscale", "100",
                            "--yscale", "1e-6", "--out", cmp_png, f"2400 DEs={small}", f"24000 DEs={large}"])
        check(rc == 0, f"compare_curves: exit status {rc} (stderr: {err.strip()})")
        check(out.strip() == f"plots: {cmp_png}", f"compare_curves: stdout {out!r}")
        check_png(cmp_png, "compare_curves")
        cmp_png2 = os.path.join(root, "compare", "labels.png")
        rc, out, err = run([COMPARE, "--x", "volumetric_strain", "--y", "mean_stress_pa", "--out", cmp_png2,
                            "--xlabel", "volumetric strain (-)", "--ylabel", "mean stress (Pa)", "--quiet",
                            hydro, f"uniaxial={small}"])
        check(rc == 0 and out == "", f"compare_curves --quiet: rc {rc}, stdout {out!r}")
        check("warning:" in err and "mean_stress_pa" in err, f"compare_curves: run without the column warned, {err!r}")
        check_png(cmp_png2, "compare_curves with labels")
        rc, out, err = run([COMPARE, "--x", "t_s", "--y", "kinetic_energy_j", "--out",
                            os.path.join(root, "compare", "bad.png"), f"a={small}", f"b={empty}"])
        check(rc == 2 and len(err.splitlines()) == 1 and err.startswith(f"error: {empty}:0: "),
              f"compare_curves without series.csv: rc {rc}, stderr {err!r}")
        rc, out, err = run([COMPARE, "--x", "t_s", "--y", "nonexistent_j", "--out",
                            os.path.join(root, "compare", "bad.png"), small])
        check(rc == 2 and err.splitlines()[-1].startswith("error: "),
              f"compare_curves with an absent column: rc {rc}, stderr {err!r}")
    finally:
        if keep:
            print(f"kept: {root}")
        else:
            shutil.rmtree(root, ignore_errors=True)
    print(f"{passed} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
