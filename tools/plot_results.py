#!/usr/bin/python3
"""Plots of one demcrete run.

usage: plot_results.py OUT [--quiet]

Reads OUT/summary.json, OUT/series.csv and the last snapshot listed in
OUT/vtk/particles.pvd, and writes PNGs into OUT/plots/:
  energy.png                          always
  link_states.png                     when series.csv has the link fractions
  stress_strain.png, lateral_strain.png            uniaxial
  mean_stress_volumetric_strain.png                hydrostatic
  penetration.png, missile_velocity.png, missile_force.png   impact
  damage_section.png                  when the last snapshot has a damage field
Prints one line "plots: <files>" (nothing with --quiet). A plot that cannot be
made gives a warning on stderr and the others are still made (exit 0). Without
OUT/series.csv: "error: OUT:0: ..." on stderr and exit 2.
"""
import argparse
import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


class InputError(Exception):
    """A bad input file: where (path:line) and what."""

    def __init__(self, where, what):
        super().__init__(f"{where}: {what}")
        self.where = where
        self.what = what


class Skip(Exception):
    """An optional plot that cannot be made from this run's data."""


def warn(msg):
    print(f"warning: {msg}", file=sys.stderr)


def read_series(out):
    """Columns of OUT/series.csv as {name: numpy array}, in file order.
    A truncated last row (a run still writing) is dropped with a warning."""
    path = os.path.join(out, "series.csv")
    if not os.path.isfile(path):
        raise InputError(f"{out}:0", "no series.csv in this folder")
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(f)]
    if not rows or not rows[0]:
        raise InputError(f"{path}:1", "empty file, expected a header line of column names")
    header = [h.strip() for h in rows[0]]
    data = []
    for number, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            if number == len(rows):
                warn(f"{path}:{number}: truncated last row dropped")
                continue
            raise InputError(f"{path}:{number}", f"{len(row)} fields, the header has {len(header)}")
        try:
            data.append([float(v) for v in row])
        except ValueError as e:
            raise InputError(f"{path}:{number}", f"not a number ({e})") from None
    if not data:
        raise InputError(f"{path}:2", "no data rows")
    table = np.array(data, dtype=float)
    return {name: table[:, i] for i, name in enumerate(header)}


def read_summary(out):
    path = os.path.join(out, "summary.json")
    if not os.path.isfile(path):
        return {}
    try:
        with open(path) as f:
            value = json.load(f)
        return value if isinstance(value, dict) else {}
    except (OSError, ValueError) as e:
        warn(f"{path}:0: unreadable summary ({e}), plotting without it")
        return {}


def run_type(summary, series):
    kind = summary.get("type")
    if kind:
        return kind
    if "axial_stress_pa" in series:
        return "uniaxial"
    if "mean_stress_pa" in series:
        return "hydrostatic"
    if "penetration_m" in series:
        return "impact"
    return "free"


def need(series, *names):
    missing = [n for n in names if n not in series]
    if missing:
        raise Skip("series.csv lacks " + ", ".join(missing))
    return [series[n] for n in names]


def number(summary, key):
    v = summary.get(key)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) else None


def time_axis(t):
    """Time in the unit that reads best: (values, label)."""
    span = float(np.max(np.abs(t))) if len(t) else 0.0
    if span >= 1.0:
        return t, "time (s)"
    if span >= 1e-3:
        return t * 1e3, "time (ms)"
    return t * 1e6, "time (µs)"


def si_scale(values, unit):
    """(factor, label unit) with an SI prefix fitting the largest |value|."""
    peak = float(np.nanmax(np.abs(values))) if len(values) else 0.0
    for factor, prefix in [(1e9, "G"), (1e6, "M"), (1e3, "k")]:
        if peak >= factor:
            return 1.0 / factor, prefix + unit
    return 1.0, unit


def new_figure(title, size=(7.5, 5.0)):
    fig, ax = plt.subplots(figsize=size, dpi=120)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    return fig, ax


def save(fig, path):
    fig.savefig(path, bbox_inches="tight", pad_inches=0.15)
    plt.close(fig)


# --- plots common to every run ---------------------------------------------

ENERGY_COLUMNS = [
    ("kinetic_energy_j", "kinetic"),
    ("elastic_energy_j", "elastic"),
    ("damping_dissipation_j", "damping dissipation"),
    ("friction_dissipation_j", "friction dissipation"),
    ("plastic_dissipation_j", "plastic dissipation"),
    ("rupture_dissipation_j", "rupture dissipation"),
    ("boundary_work_j", "boundary work"),
    ("gravity_work_j", "gravity work"),
]


def plot_energy(series, summary, name, path):
    (t,) = need(series, "t_s")
    x, xlabel = time_axis(t)
    fig, ax = new_figure(f"{name}: energies")
    zero = []
    for column, label in ENERGY_COLUMNS:
        if column not in series:
            continue
        if not np.any(series[column]):
            zero.append(label)
            continue
        ax.plot(x, series[column], label=label, lw=1.4)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("energy (J)")
    handles, labels = ax.get_legend_handles_labels()
    if "energy_balance_error" in series:
        ax2 = ax.twinx()
        (line,) = ax2.plot(x, series["energy_balance_error"] * 100, color="black", ls=":", lw=1.2,
                           label="balance error (right)")
        ax2.set_ylabel("energy balance error (% of total)")
        handles.append(line)
        labels.append(line.get_label())
    if zero:
        handles.append(plt.Line2D([], [], ls="none"))
        labels.append("zero throughout: " + ", ".join(zero))
    ax.legend(handles, labels, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=3,
              frameon=False)
    save(fig, path)


LINK_COLUMNS = [
    ("hardening_fraction", "hardening now", "tab:orange", "-"),
    ("hardening_ever_fraction", "hardening ever", "tab:orange", "--"),
    ("tension_fraction", "in tension", "tab:blue", "-"),
    ("broken_fraction", "broken", "black", "-"),
]


def plot_link_states(series, summary, name, path):
    t, = need(series, "t_s")
    x, xlabel = time_axis(t)
    fig, ax = new_figure(f"{name}: cohesive link states")
    for column, label, colour, style in LINK_COLUMNS:
        if column in series:
            ax.plot(x, series[column] * 100, label=label, color=colour, ls=style, lw=1.6)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("fraction of initial cohesive links (%)")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=9)
    save(fig, path)


# --- uniaxial ---------------------------------------------------------------

def plot_stress_strain(series, summary, name, path):
    strain, stress = need(series, "axial_strain", "axial_stress_pa")
    fig, ax = new_figure(f"{name}: uniaxial compression")
    ax.plot(strain * 100, stress * 1e-6, color="tab:blue", lw=1.6, label="axial stress")
    i_peak = int(np.argmax(stress))
    peak = number(summary, "peak_stress_pa")
    at_peak = number(summary, "strain_at_peak")
    if peak is None:
        peak = float(stress[i_peak])
    if at_peak is None:
        at_peak = float(strain[i_peak])
    ax.plot([at_peak * 100], [peak * 1e-6], "o", color="tab:red", ms=7,
            label=f"peak {peak * 1e-6:.3g} MPa at {at_peak * 100:.3g} %")
    young = number(summary, "young_modulus_pa")
    if young is None:
        # Secant through the first sample at 40 % of the peak.
        rising = np.nonzero((stress >= 0.4 * peak) & (np.arange(len(stress)) <= i_peak))[0]
        if len(rising) and strain[rising[0]] > 0:
            young = float(stress[rising[0]] / strain[rising[0]])
    if young is not None and young > 0 and peak > 0:
        e40 = 0.4 * peak / young
        nu = number(summary, "poisson_ratio")
        label = f"secant 0-40 % of peak: E = {young * 1e-9:.3g} GPa"
        if nu is not None:
            label += f", ν = {nu:.3g}"
        ax.plot([0, e40 * 100], [0, 0.4 * peak * 1e-6], color="tab:green", lw=2.2, ls="--", label=label)
        ax.plot([e40 * 100], [0.4 * peak * 1e-6], "s", color="tab:green", ms=5)
    ax.set_xlabel("axial strain (%)")
    ax.set_ylabel("axial stress (MPa)")
    ax.set_xlim(left=min(0.0, float(np.min(strain)) * 100))
    ax.set_ylim(bottom=min(0.0, float(np.min(stress)) * 1e-6))
    ax.legend(fontsize=9, loc="lower right")
    save(fig, path)


def plot_lateral_strain(series, summary, name, path):
    (stress,) = need(series, "axial_stress_pa")
    curves = [(c, label, colour) for c, label, colour in [
        ("lateral_strain", "lateral strain (expansion +)", "tab:orange"),
        ("volumetric_strain", "volumetric strain (compaction +)", "tab:purple"),
    ] if c in series]
    if not curves:
        raise Skip("series.csv lacks lateral_strain and volumetric_strain")
    fig, ax = new_figure(f"{name}: lateral and volumetric strain")
    for column, label, colour in curves:
        ax.plot(series[column] * 100, stress * 1e-6, color=colour, lw=1.6, label=label)
    if "axial_strain" in series:
        ax.plot(series["axial_strain"] * 100, stress * 1e-6, color="grey", lw=1.0, ls=":",
                label="axial strain (for reference)")
    ax.axvline(0, color="black", lw=0.6)
    nu = number(summary, "poisson_ratio")
    if nu is not None:
        ax.plot([], [], ls="none", label=f"ν = {nu:.3g}")
    ax.set_xlabel("strain (%)")
    ax.set_ylabel("axial stress (MPa)")
    ax.set_ylim(bottom=min(0.0, float(np.min(stress)) * 1e-6))
    ax.legend(fontsize=9)
    save(fig, path)


# --- hydrostatic ------------------------------------------------------------

def plot_hydrostatic(series, summary, name, path):
    ev, p = need(series, "volumetric_strain", "mean_stress_pa")
    x, y = ev * 100, p * 1e-6
    fig, ax = new_figure(f"{name}: hydrostatic compression")
    # Each segment is loading or unloading by the sign of its mean stress
    # increment; a zero increment keeps the previous direction.
    loading = np.empty(max(len(p) - 1, 0), dtype=bool)
    state = True
    for i, d in enumerate(np.diff(p)):
        if d > 0:
            state = True
        elif d < 0:
            state = False
        loading[i] = state
    colours = {True: "tab:red", False: "tab:blue"}
    start = 0
    for i in range(1, len(loading) + 1):
        if i == len(loading) or loading[i] != loading[start]:
            ax.plot(x[start:i + 1], y[start:i + 1], color=colours[bool(loading[start])], lw=1.6)
            start = i
    if len(p) == 1:
        ax.plot(x, y, "o", color=colours[True])
    ax.plot([], [], color=colours[True], lw=1.6, label="loading (mean stress rising)")
    ax.plot([], [], color=colours[False], lw=1.6, label="unloading (mean stress falling)")
    pmax = number(summary, "max_mean_stress_pa")
    evmax = number(summary, "volumetric_strain_at_max")
    if pmax is not None and evmax is not None:
        ax.plot([evmax * 100], [pmax * 1e-6], "o", color="black", ms=6,
                label=f"max {pmax * 1e-6:.3g} MPa at {evmax * 100:.3g} %")
    perm = number(summary, "permanent_volumetric_strain")
    if perm is not None:
        ax.plot([perm * 100], [0.0], "v", color="black", ms=7, label=f"permanent strain {perm * 100:.3g} %")
    ax.set_xlabel("volumetric strain (%, compaction +)")
    ax.set_ylabel("mean stress (MPa, compression +)")
    ax.legend(fontsize=9)
    save(fig, path)


# --- impact -----------------------------------------------------------------

def plot_time_curve(series, column, title, ylabel, scale, path, marks=()):
    t, values = need(series, "t_s", column)
    x, xlabel = time_axis(t)
    fig, ax = new_figure(title)
    ax.plot(x, values * scale, color="tab:blue", lw=1.6)
    for label, value, style in marks:
        ax.axhline(value * scale, color="tab:red", ls=style, lw=1.0, label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if marks:
        ax.legend(fontsize=9)
    save(fig, path)


def plot_impact(series, summary, name, plots_dir, made):
    perforated = summary.get("perforated")
    tag = "" if perforated is None else (" (perforated)" if perforated else " (not perforated)")
    jobs = []
    pmax = number(summary, "max_penetration_m")
    jobs.append(("penetration.png", lambda p: plot_time_curve(
        series, "penetration_m", f"{name}: missile penetration{tag}", "penetration (mm)", 1e3, p,
        [(f"max {pmax * 1e3:.3g} mm", pmax, "--")] if pmax is not None else [])))
    vres = number(summary, "residual_velocity_m_s")
    jobs.append(("missile_velocity.png", lambda p: plot_time_curve(
        series, "missile_velocity_m_s", f"{name}: missile velocity{tag}", "missile velocity (m/s)", 1.0, p,
        [(f"residual {vres:.3g} m/s", vres, "--")] if vres is not None else [])))

    def force(p):
        (f,) = need(series, "missile_force_n")
        scale, unit = si_scale(f, "N")
        plot_time_curve(series, "missile_force_n", f"{name}: force on the missile", f"missile force ({unit})",
                        scale, p)
    jobs.append(("missile_force.png", force))
    for filename, job in jobs:
        attempt(job, plots_dir, filename, made)


# --- damage section ---------------------------------------------------------

def last_snapshot(out):
    pvd = os.path.join(out, "vtk", "particles.pvd")
    if not os.path.isfile(pvd):
        return None
    try:
        sets = ET.parse(pvd).getroot().findall(".//DataSet")
    except ET.ParseError as e:
        raise Skip(f"{pvd}: unreadable ({e})") from None
    if not sets:
        return None
    last = max(enumerate(sets), key=lambda s: (float(s[1].get("timestep", "0")), s[0]))[1]
    return os.path.join(out, "vtk", last.get("file", "")), float(last.get("timestep", "nan"))


def plot_damage_section(out, name, path):
    """Returns False when the last snapshot has no damage field (nothing to plot)."""
    found = last_snapshot(out)
    if found is None:
        return False
    vtu, time = found
    if not os.path.isfile(vtu):
        raise Skip(f"{vtu} listed in particles.pvd is missing")
    try:
        import vtk
        from vtk.util.numpy_support import vtk_to_numpy
    except ImportError as e:
        raise Skip(f"cannot import vtk ({e})") from None
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(vtu)
    reader.Update()
    grid = reader.GetOutput()
    if reader.GetErrorCode() != 0 or grid is None or grid.GetPoints() is None:
        raise Skip(f"{vtu}: unreadable")
    data = grid.GetPointData()
    if data.GetArray("damage") is None:
        return False
    if data.GetArray("radius_m") is None:
        raise Skip(f"{vtu}: no radius_m field")
    xyz = vtk_to_numpy(grid.GetPoints().GetData()).reshape(-1, 3)
    radius = vtk_to_numpy(data.GetArray("radius_m")).reshape(-1)
    damage = vtk_to_numpy(data.GetArray("damage")).reshape(-1)
    y = xyz[:, 1]
    y_mid = 0.5 * (float(np.min(y - radius)) + float(np.max(y + radius)))
    cut = np.abs(y - y_mid) <= radius
    if not np.any(cut):
        raise Skip("no DE crosses the mid plane")
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Circle
    cx, cz, r, d = xyz[cut, 0], xyz[cut, 2], radius[cut], damage[cut]
    width = float(np.max(cx + r) - np.min(cx - r))
    height = float(np.max(cz + r) - np.min(cz - r))
    aspect = height / width if width > 0 else 1.0
    fig_w = 8.0
    fig_h = min(max(fig_w * aspect * 0.85 + 1.2, 3.0), 11.0)
    fig, ax = plt.subplots(figsize=(fig_w, fig_h), dpi=150)
    circles = PatchCollection([Circle((a, b), c) for a, b, c in zip(cx, cz, r)],
                              cmap="Greys", edgecolor="0.6", linewidth=0.25)
    circles.set_array(np.clip(d, 0.0, 1.0))
    circles.set_clim(0.0, 1.0)
    ax.add_collection(circles)
    pad = 0.02 * max(width, height)
    ax.set_xlim(float(np.min(cx - r)) - pad, float(np.max(cx + r)) + pad)
    ax.set_ylim(float(np.min(cz - r)) - pad, float(np.max(cz + r)) + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")
    when = f", t = {time * 1e3:.3g} ms" if math.isfinite(time) else ""
    ax.set_title(f"{name}: damage in the section y = {y_mid:.4g} m{when}\n"
                 f"{int(np.count_nonzero(cut))} DEs, mean damage {float(np.mean(d)):.3f}", fontsize=10)
    bar = fig.colorbar(circles, ax=ax, shrink=0.85)
    bar.set_label("damage (broken / initial cohesive links)")
    save(fig, path)
    return True


# --- driver -----------------------------------------------------------------

def attempt(job, plots_dir, filename, made):
    path = os.path.join(plots_dir, filename)
    try:
        result = job(path)
    except Skip as e:
        warn(f"{filename} not made: {e}")
        plt.close("all")
        return
    except Exception as e:  # an optional plot must never stop the others
        warn(f"{filename} not made: {type(e).__name__}: {e}")
        plt.close("all")
        return
    if result is not False:
        made.append(path)


def make_plots(out):
    series = read_series(out)
    summary = read_summary(out)
    name = str(summary.get("scenario") or os.path.basename(os.path.normpath(out)))
    kind = run_type(summary, series)
    plots_dir = os.path.join(out, "plots")
    os.makedirs(plots_dir, exist_ok=True)
    made = []
    attempt(lambda p: plot_energy(series, summary, name, p), plots_dir, "energy.png", made)
    if any(c in series for c, *_ in LINK_COLUMNS):
        attempt(lambda p: plot_link_states(series, summary, name, p), plots_dir, "link_states.png", made)
    if kind == "uniaxial":
        attempt(lambda p: plot_stress_strain(series, summary, name, p), plots_dir, "stress_strain.png", made)
        attempt(lambda p: plot_lateral_strain(series, summary, name, p), plots_dir, "lateral_strain.png", made)
    elif kind == "hydrostatic":
        attempt(lambda p: plot_hydrostatic(series, summary, name, p), plots_dir,
                "mean_stress_volumetric_strain.png", made)
    elif kind == "impact":
        plot_impact(series, summary, name, plots_dir, made)
    attempt(lambda p: plot_damage_section(out, name, p), plots_dir, "damage_section.png", made)
    return made


def main(argv=None):
    parser = argparse.ArgumentParser(description="Plots of one demcrete run into OUT/plots/.")
    parser.add_argument("out", metavar="OUT", help="output folder of a run (holds series.csv)")
    parser.add_argument("--quiet", action="store_true", help="print nothing on success")
    args = parser.parse_args(argv)
    try:
        made = make_plots(args.out)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"error: {args.out}:0: {e}", file=sys.stderr)
        return 2
    if not args.quiet:
        print("plots: " + " ".join(made))
    return 0


if __name__ == "__main__":
    sys.exit(main())
