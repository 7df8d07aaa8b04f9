#!/usr/bin/python3
"""Plots of one demcrete run.

usage: plot_results.py OUT [--quiet]

Reads OUT/summary.json, OUT/series.csv and the last snapshot listed in
OUT/vtk/particles.pvd, and writes PNGs into OUT/plots/:
  energy.png                          always
  link_states.png                     when series.csv has the link fractions
  stress_strain.png, lateral_strain.png            uniaxial, tension (signs of the loading)
  mean_stress_volumetric_strain.png                hydrostatic
  penetration.png, missile_velocity.png, missile_force.png   impact
  link_fractions.png                  impact, with the link fractions
  section_links_<tag>.png             impact, one per OUT/sections/links_<tag>.csv
  slab_final.png                      impact, from OUT/final.csv and OUT/damage.csv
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
    ("hardening_fraction", "reached hardening (of those carrying force)", "tab:orange", "-"),
    ("hardening_ever_fraction", "links ever hardened (of the initial links)", "tab:orange", "--"),
    ("tension_fraction", "in tension (of those carrying force)", "tab:blue", "-"),
    ("broken_fraction", "links broken (of the initial links)", "black", "-"),
]


def plot_link_states(series, summary, name, path):
    t, = need(series, "t_s")
    x, xlabel = time_axis(t)
    fig, ax = new_figure(f"{name}: the concrete's interactions")
    for column, label, colour, style in LINK_COLUMNS:
        if column in series:
            ax.plot(x, series[column] * 100, label=label, color=colour, ls=style, lw=1.6)
    ax.set_xlabel(xlabel)
    ax.set_ylabel("fraction (%)")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=9)
    save(fig, path)


# --- uniaxial ---------------------------------------------------------------

def plot_stress_strain(series, summary, name, path):
    strain, stress = need(series, "axial_strain", "axial_stress_pa")
    loading = "tension" if summary.get("type") == "tension" else "compression"
    fig, ax = new_figure(f"{name}: uniaxial {loading}")
    gauge = series.get("gauge_strain")
    ax.plot(strain * 100, stress * 1e-6, color="tab:blue", lw=1.6,
            label="axial stress, strain from the platens" if gauge is not None else "axial stress")
    if gauge is not None:
        ax.plot(gauge * 100, stress * 1e-6, color="tab:cyan", lw=1.2,
                label="strain on the middle half (gauge)")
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
        # With a gauge column, the summary's modulus is the middle half's.
        e40 = 0.4 * peak / young
        nu = number(summary, "poisson_ratio")
        label = f"secant 0-40 % of peak{' (gauge)' if gauge is not None else ''}: E = {young * 1e-9:.3g} GPa"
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


def nested(summary, *keys):
    """summary[k1][k2]... or None when a level is missing."""
    value = summary
    for key in keys:
        if not isinstance(value, dict) or key not in value:
            return None
        value = value[key]
    return value


def nested_number(summary, *keys):
    """A finite number at summary[k1][k2]..., else None."""
    value = nested(summary, *keys)
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    return float(value) if ok else None


def concrete_law(summary):
    """The concrete law of a run ("hardening", "brittle") when its summary names it, else None."""
    for keys in (("concrete_law",), ("concrete", "law"), ("law",), ("parameters", "concrete.law"),
                 ("parameters", "concrete", "law"), ("params", "concrete", "law")):
        value = nested(summary, *keys)
        if isinstance(value, str) and value:
            return value
    return None


def slab_geometry(summary):
    """(thickness H, [Lx, Ly, Lz] or None, rebar layer depths from the impact face) from the summary."""
    size = nested(summary, "slab", "size_m")
    if not (isinstance(size, list) and len(size) == 3
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in size)):
        size = None
    thickness = nested_number(summary, "slab", "thickness_m")
    if thickness is None and size is not None:
        thickness = float(size[2])
    depths = nested(summary, "slab", "rebar_layer_depths_m")
    depths = sorted(float(d) for d in depths if isinstance(d, (int, float)) and not isinstance(d, bool)) \
        if isinstance(depths, list) else []
    return thickness, ([float(v) for v in size] if size is not None else None), depths


def impact_tag(summary):
    perforated = summary.get("perforated")
    return "" if perforated is None else (" (perforated)" if perforated else " (not perforated)")


def plot_penetration(series, summary, name, path):
    """Penetration (mm) versus time (ms), depth axis pointing down into the slab, with the
    impact and rear faces, the rebar layers' axes and the Li & Chen depth (the paper's Fig. 9)."""
    t, pen = need(series, "t_s", "penetration_m")
    thickness, _, depths = slab_geometry(summary)
    fig, ax = new_figure(f"{name}: missile penetration{impact_tag(summary)}", size=(8.5, 5.5))
    ax.plot(t * 1e3, pen * 1e3, color="tab:blue", lw=2.0, label="penetration (nose depth below the impact face)")
    x_right = float(t[-1]) * 1e3
    ax.axhline(0.0, color="black", lw=1.0)
    ax.text(x_right, 0.0, " impact face", va="bottom", ha="right", fontsize=8)
    if thickness is not None:
        ax.axhline(thickness * 1e3, color="black", lw=1.6, label=f"rear face (slab thickness {thickness * 1e3:.4g} mm)")
        ax.text(x_right, thickness * 1e3, f" rear face, {thickness * 1e3:.4g} mm", va="top", ha="right", fontsize=8)
    for i, depth in enumerate(depths):
        ax.axhline(depth * 1e3, color="tab:brown", ls=":", lw=1.2,
                   label="rebar layers (bar axes)" if i == 0 else None)
        ax.text(x_right, depth * 1e3, f"rebar layer {i + 1}: {depth * 1e3:.3g} mm ", va="bottom", ha="right",
                fontsize=7.5, color="tab:brown")
    li_chen = nested_number(summary, "formulae", "li_chen_x_m")
    if li_chen is not None:
        ax.axhline(li_chen * 1e3, color="tab:red", ls="--", lw=1.4, label=f"Li & Chen depth {li_chen * 1e3:.3g} mm")
    pmax = number(summary, "max_penetration_m")
    if pmax is None:
        pmax = float(np.max(pen))
    i_max = int(np.argmax(pen))
    ax.plot([t[i_max] * 1e3], [pmax * 1e3], "v", color="tab:blue", ms=7, label=f"max {pmax * 1e3:.3g} mm")
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("penetration (mm, down into the slab)")
    values = [float(np.min(pen)), float(np.max(pen)), 0.0] + ([thickness] if thickness is not None else []) \
        + ([li_chen] if li_chen is not None else [])
    low, high = min(values) * 1e3, max(values) * 1e3
    pad = 0.06 * (high - low if high > low else 1.0)
    ax.set_ylim(high + pad, low - pad)  # inverted: depth grows downwards
    ax.set_xlim(float(t[0]) * 1e3, x_right)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, frameon=False)
    save(fig, path)


def zoom_span(t_end):
    """How much of the run's start the zoom of link_fractions.png shows (s): the first
    millisecond of a long run, the first quarter of a short one."""
    return 1e-3 if t_end > 2e-3 else 0.25 * t_end


def plot_link_fractions(series, summary, name, path):
    """The paper's counts (%) versus time, the whole run and a zoom on its start (its Fig. 10):
    the interactions carrying force that have reached the hardening stage and those in
    tension (docs/model.md), with the initial links ever hardened for comparison."""
    (t,) = need(series, "t_s")
    curves = [(c, label, colour, style) for c, label, colour, style in [
        ("hardening_fraction", "reached the hardening stage", "tab:red", "-"),
        ("tension_fraction", "in tension", "tab:blue", "-"),
        ("hardening_ever_fraction", "initial links ever hardened", "tab:red", "--"),
    ] if c in series]
    if not curves:
        raise Skip("series.csv lacks hardening_fraction, tension_fraction and hardening_ever_fraction")
    span = zoom_span(float(t[-1]))
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(12.0, 4.8), dpi=120, gridspec_kw={"width_ratios": [3, 2]})
    fig.suptitle(f"{name}: the concrete's interactions (the paper's counts)")
    inside = t <= span * 1.0000001
    for axis, keep in ((ax, slice(None)), (zoom, inside)):
        for column, label, colour, style in curves:
            axis.plot(t[keep] * 1e3, series[column][keep] * 100, color=colour, ls=style, lw=1.6, label=label)
        axis.grid(True, alpha=0.3)
        axis.set_xlabel("time (ms)")
        axis.set_ylabel("fraction (%)")
        axis.set_ylim(bottom=0)
    hmax, at = number(summary, "hardening_fraction_max"), number(summary, "time_of_hardening_fraction_max_s")
    if hmax is not None and at is not None:
        for axis in (ax, zoom):
            axis.plot([at * 1e3], [hmax * 100], "o", color="tab:red", ms=5,
                      label=f"max hardening {hmax * 100:.3g} % at {at * 1e3:.3g} ms" if axis is ax else None)
    ax.axvspan(0.0, span * 1e3, color="0.9", zorder=0, label=f"zoomed (first {span * 1e3:.3g} ms)")
    ax.set_xlim(float(t[0]) * 1e3, float(t[-1]) * 1e3)
    zoom.set_xlim(float(t[0]) * 1e3, span * 1e3)
    ax.set_title("whole run", fontsize=10)
    zoom.set_title(f"first {span * 1e3:.3g} ms", fontsize=10)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    save(fig, path)


def read_table(path, comment=True):
    """A CSV file with a header as ({comment key: value}, {column: array}); numeric columns as
    floats, the others as arrays of strings. A first line "# k=v k2=v2 ..." gives the dict."""
    meta = {}
    with open(path, newline="") as f:
        lines = f.read().splitlines()
    first = 0
    if comment and lines and lines[0].startswith("#"):
        for word in lines[0][1:].split():
            if "=" in word:
                key, value = word.split("=", 1)
                try:
                    meta[key] = float(value)
                except ValueError:
                    meta[key] = value
        first = 1
    rows = [r for r in csv.reader(lines[first:]) if r]
    if not rows:
        raise Skip(f"{path}: empty file")
    header = [h.strip() for h in rows[0]]
    body = [r for r in rows[1:] if len(r) == len(header)]
    columns = {}
    for i, column in enumerate(header):
        values = [r[i].strip() for r in body]
        try:
            columns[column] = np.array([float(v) for v in values], dtype=float)
        except ValueError:
            columns[column] = np.array(values, dtype=object)
    return meta, columns


def need_columns(table, path, *names):
    missing = [n for n in names if n not in table]
    if missing:
        raise Skip(f"{path} lacks " + ", ".join(missing))
    return [table[n] for n in names]


# Categories of the links in a section: (key, legend label, colour, dot size factor).
LINK_CATEGORIES = [
    ("compression", "compression, elastic or unloading", "#9ecae1", 1.0),
    ("tension", "tension (normal force > 0), not broken", "tab:green", 1.0),
    ("rebar", "rebar links (steel)", "0.55", 1.0),
    ("broken", "broken", "black", 1.0),
    ("softening", "softening", "tab:orange", 1.6),
    ("hardening", "hardening (hardening1, hardening2)", "tab:red", 1.6),
    ("reached", "reached the hardening stage, carrying force (the paper's count)", "darkred", 1.8),
]


def link_categories(state, force, steel, reached=None):
    """The LINK_CATEGORIES key of each link: rebar first, then the interactions of the
    paper's hardening count (when the section has the column), broken, hardening,
    softening, tension (normal force > 0), and the rest in compression."""
    state = np.array([str(s) for s in state], dtype=object)
    out = np.where(force > 0, "tension", "compression").astype(object)
    out[state == "softening"] = "softening"
    out[(state == "hardening1") | (state == "hardening2")] = "hardening"
    out[state == "broken"] = "broken"
    if reached is not None:
        out[reached > 0.5] = "reached"
    out[steel > 0.5] = "rebar"
    return out


def missile_box(series, summary, t_section, x_centre, thickness):
    """The missile's outline in the section at time t_section: (x0, z0, width, height) or None."""
    diameter = nested_number(summary, "missile", "diameter_m")
    if diameter is None or thickness is None or "penetration_m" not in series or "t_s" not in series:
        return None
    length = nested_number(summary, "missile", "length_m") or 0.5 * diameter
    pen = float(np.interp(t_section, series["t_s"], series["penetration_m"]))
    return x_centre - 0.5 * diameter, thickness - pen, diameter, length


def draw_link_section(ax, x, z, category, dot, box, thickness, legend):
    """Link midpoints as dots by category, the slab's outline and the missile on one axes."""
    from matplotlib.patches import Rectangle
    for key, label, colour, factor in LINK_CATEGORIES:
        chosen = category == key
        count = int(np.count_nonzero(chosen))
        ax.scatter(x[chosen], z[chosen], s=dot * factor, color=colour, marker="o", linewidths=0,
                   label=f"{label}: {count}" if legend else None, rasterized=True)
    if thickness is not None:
        ax.axhline(thickness, color="0.3", lw=0.6)
        ax.axhline(0.0, color="0.3", lw=0.6)
    if box is not None:
        x0, z0, width, height = box
        ax.add_patch(Rectangle((x0, z0), width, height, facecolor=(0.5, 0.5, 0.5, 0.25), edgecolor="black",
                               hatch="//", lw=1.0, zorder=5, label="missile" if legend else None))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")


def plot_link_section(series, summary, name, csv_path, path):
    """The links whose midpoints lie near the slab's mid-plane, coloured by state, with the
    missile at that time; a zoom on the central 0.6 m of a wide slab (the paper's Figs. 12, 13)."""
    meta, table = read_table(csv_path)
    x, z, state, force, steel = need_columns(table, csv_path, "x_m", "z_m", "state", "normal_force_n", "steel")
    if len(x) == 0:
        raise Skip(f"{csv_path}: no links")
    thickness, size, _ = slab_geometry(summary)
    category = link_categories(state, force, steel, table.get("reached_hardening"))
    x_lo, x_hi = (0.0, size[0]) if size is not None else (float(np.min(x)), float(np.max(x)))
    x_centre = 0.5 * (x_lo + x_hi)
    t_section = meta.get("t_s")
    box = missile_box(series, summary, t_section, x_centre, thickness) if isinstance(t_section, float) else None
    z_lo = min(float(np.min(z)), 0.0)
    z_hi = max(float(np.max(z)), thickness or 0.0)
    if box is not None:
        z_hi = max(z_hi, min(box[1] + box[3], z_hi + 0.3 * (z_hi - z_lo)))
    width = x_hi - x_lo
    zoomed = width > 0.9
    fig_w = 14.0
    full_h = max(fig_w * (z_hi - z_lo) / width, 1.2)
    heights = [full_h] + ([fig_w * (z_hi - z_lo) / 0.6] if zoomed else [])
    fig, axes = plt.subplots(len(heights), 1, figsize=(fig_w, sum(heights) + 0.8 * len(heights)), dpi=120,
                             gridspec_kw={"height_ratios": heights}, squeeze=False)
    axes = axes[:, 0]
    n = len(x)
    dot_full = float(np.clip(4.0e4 / max(n, 1) * (width / 1.46), 0.6, 8.0))
    draw_link_section(axes[0], x, z, category, dot_full, box, thickness, legend=True)
    axes[0].set_xlim(x_lo - 0.01 * width, x_hi + 0.01 * width)
    axes[0].set_ylim(z_lo - 0.01, z_hi + 0.01)
    when = f"t = {t_section * 1e3:.3g} ms" if isinstance(t_section, float) else "end of the run"
    where = meta.get("y_m")
    band = meta.get("band_m")
    plane = f"y = {where:.4g} m" if isinstance(where, float) else "mid-plane"
    if isinstance(band, float):
        plane += f" ± {band * 1e3:.3g} mm"
    axes[0].set_title(f"{name}: links and compacted contacts in the section {plane}, {when}\n"
                      f"{n} midpoints" + (", whole slab" if zoomed else ""), fontsize=10)
    if zoomed:
        half = 0.3
        keep = np.abs(x - x_centre) <= half + 0.01
        draw_link_section(axes[1], x[keep], z[keep], category[keep], dot_full * 4.0, box, thickness,
                          legend=False)
        axes[1].set_xlim(x_centre - half, x_centre + half)
        axes[1].set_ylim(z_lo - 0.005, z_hi + 0.005)
        axes[1].set_title("zoom on the central 0.6 m", fontsize=10)
        axes[0].axvspan(x_centre - half, x_centre + half, color="0.92", zorder=0)
    fig.tight_layout()
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=4, fontsize=8,
               markerscale=3.0, frameon=False)
    save(fig, path)


def read_final_des(out):
    """final.csv and damage.csv of a run: (xyz, radius, steel, damage) or None without final.csv."""
    final_path = os.path.join(out, "final.csv")
    damage_path = os.path.join(out, "damage.csv")
    if not os.path.isfile(final_path):
        return None
    if not os.path.isfile(damage_path):
        raise Skip(f"{damage_path} is missing")
    _, final = read_table(final_path, comment=False)
    x, y, z, radius, material = need_columns(final, final_path, "x", "y", "z", "radius", "material")
    _, dmg = read_table(damage_path, comment=False)
    (damage,) = need_columns(dmg, damage_path, "damage")
    if len(damage) != len(x):
        raise Skip(f"{damage_path} has {len(damage)} rows, {final_path} {len(x)} DEs")
    if material.dtype == object:
        steel = np.array([str(m).lower() in ("steel", "1") for m in material])
    else:
        steel = material > 0.5
    return np.column_stack([x, y, z]), radius, steel, damage


STEEL_COLOUR = "tab:blue"


def draw_des(ax, a, b, radius, damage, steel, norm, cmap, depth=None):
    """DEs as circles of their true size in the (a, b) plane: concrete coloured by damage,
    steel in STEEL_COLOUR. With depth (distance from the viewer), the nearest are drawn on top."""
    from matplotlib.collections import EllipseCollection
    from matplotlib.colors import to_rgba
    order = np.argsort(-depth, kind="stable") if depth is not None else np.arange(len(radius))
    colours = cmap(norm(np.clip(damage[order], 0.0, 1.0)))
    colours[steel[order]] = to_rgba(STEEL_COLOUR)
    d = 2.0 * radius[order]
    circles = EllipseCollection(d, d, np.zeros(len(d)), units="xy", offsets=np.column_stack([a[order], b[order]]),
                                offset_transform=ax.transData, facecolors=colours, edgecolors="0.45",
                                linewidths=0.15)
    ax.add_collection(circles)
    pad = float(np.max(radius)) if len(radius) else 0.0
    ax.set_xlim(float(np.min(a)) - pad, float(np.max(a)) + pad)
    ax.set_ylim(float(np.min(b)) - pad, float(np.max(b)) + pad)
    ax.set_aspect("equal")


def plot_slab_final(out, summary, name, path):
    """The slab at the end of the run: the mid-plane section, the impact face seen from above
    and the rear face seen from below, DEs coloured by damage (the paper's Fig. 8)."""
    found = read_final_des(out)
    if found is None:
        return False
    xyz, radius, steel, damage = found
    if len(radius) == 0:
        raise Skip("final.csv has no DEs")
    from matplotlib.colors import Normalize
    from matplotlib.patches import Patch
    thickness, size, _ = slab_geometry(summary)
    if thickness is None:
        thickness = float(np.percentile(xyz[:, 2], 99.5))
    concrete = ~steel
    r_max = nested_number(summary, "packing", "r_max_m") or float(np.max(radius[concrete] if np.any(concrete)
                                                                          else radius))
    y_mid = 0.5 * size[1] if size is not None else 0.5 * (float(np.min(xyz[:, 1])) + float(np.max(xyz[:, 1])))
    norm, cmap = Normalize(0.0, 1.0), plt.get_cmap("magma_r")
    cut = np.abs(xyz[:, 1] - y_mid) <= radius
    top = xyz[:, 2] >= thickness - 2.0 * r_max
    rear = xyz[:, 2] <= 2.0 * r_max
    width = float(np.ptp(xyz[:, 0])) + 2 * r_max
    section_h = max(11.0 * (float(np.ptp(xyz[cut, 2])) + 2 * r_max) / width, 1.0) if np.any(cut) else 1.0
    fig = plt.figure(figsize=(14.0, section_h + 8.2), dpi=120)
    grid = fig.add_gridspec(2, 2, height_ratios=[section_h, 6.6])
    ax_cut = fig.add_subplot(grid[0, :])
    ax_top, ax_rear = fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])
    for ax, chosen, a_axis, depth, title in (
            (ax_cut, cut, 2, None, f"section y = {y_mid:.4g} m (DEs cut by the mid-plane)"),
            (ax_top, top, 1, -xyz[:, 2],
             f"impact face seen from above (DEs with z > H - 2 r_max = {thickness - 2 * r_max:.3g} m)"),
            (ax_rear, rear, 1, xyz[:, 2], f"rear face seen from below (DEs with z < 2 r_max = {2 * r_max:.3g} m)")):
        if not np.any(chosen):
            ax.text(0.5, 0.5, "no DEs", transform=ax.transAxes, ha="center")
            ax.set_title(title, fontsize=9)
            continue
        draw_des(ax, xyz[chosen, 0], xyz[chosen, a_axis], radius[chosen], damage[chosen], steel[chosen],
                 norm, cmap, None if depth is None else depth[chosen])
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)" if a_axis == 2 else "y (m)")
        mean = float(np.mean(damage[chosen & concrete])) if np.any(chosen & concrete) else 0.0
        ax.set_title(f"{title}\n{int(np.count_nonzero(chosen))} DEs, mean concrete damage {mean:.3f}", fontsize=9)
    ax_rear.invert_xaxis()  # seen from below, x runs the other way
    ax_cut.axhline(thickness, color="0.3", lw=0.5)
    ax_cut.axhline(0.0, color="0.3", lw=0.5)
    fig.suptitle(f"{name}: the slab at the end of the run{impact_tag(summary)}")
    from matplotlib.cm import ScalarMappable
    bar = fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=[ax_top, ax_rear], shrink=0.8, pad=0.02)
    bar.set_label("damage of concrete DEs (broken / initial cohesive links)")
    if np.any(steel):
        ax_cut.legend(handles=[Patch(facecolor=STEEL_COLOUR, edgecolor="0.45", label="rebar (steel DEs)")],
                      loc="upper right", fontsize=8)
    save(fig, path)
    return True


def section_files(out):
    """(tag, path) of the link sections in OUT/sections/, in time order with 'final' last."""
    folder = os.path.join(out, "sections")
    if not os.path.isdir(folder):
        return []
    found = []
    for entry in os.listdir(folder):
        if entry.startswith("links_") and entry.endswith(".csv"):
            tag = entry[len("links_"):-len(".csv")]
            try:
                key = float(tag[1:-2]) if tag.startswith("t") and tag.endswith("ms") else math.inf
            except ValueError:
                key = math.inf
            found.append((key, tag, os.path.join(folder, entry)))
    return [(tag, p) for _, tag, p in sorted(found)]


def plot_impact(out, series, summary, name, plots_dir, made):
    """The plots of an impact run; each one that fails leaves a warning and the others are made."""
    tag = impact_tag(summary)
    attempt(lambda p: plot_penetration(series, summary, name, p), plots_dir, "penetration.png", made)
    vres = number(summary, "residual_velocity_m_s")
    attempt(lambda p: plot_time_curve(
        series, "missile_velocity_m_s", f"{name}: missile velocity{tag}", "missile velocity (m/s)", 1.0, p,
        [(f"residual {vres:.3g} m/s", vres, "--")] if vres is not None else []),
        plots_dir, "missile_velocity.png", made)

    def force(p):
        (f,) = need(series, "missile_force_n")
        scale, unit = si_scale(f, "N")
        plot_time_curve(series, "missile_force_n", f"{name}: force on the missile", f"missile force ({unit})",
                        scale, p)
    attempt(force, plots_dir, "missile_force.png", made)
    if any(c in series for c in ("hardening_fraction", "tension_fraction", "hardening_ever_fraction")):
        attempt(lambda p: plot_link_fractions(series, summary, name, p), plots_dir, "link_fractions.png", made)
    for section_tag, csv_path in section_files(out):
        attempt(lambda p, c=csv_path: plot_link_section(series, summary, name, c, p), plots_dir,
                f"section_links_{section_tag}.png", made)
    attempt(lambda p: plot_slab_final(out, summary, name, p), plots_dir, "slab_final.png", made)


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
    if kind in ("uniaxial", "tension"):
        attempt(lambda p: plot_stress_strain(series, summary, name, p), plots_dir, "stress_strain.png", made)
        attempt(lambda p: plot_lateral_strain(series, summary, name, p), plots_dir, "lateral_strain.png", made)
    elif kind == "hydrostatic":
        attempt(lambda p: plot_hydrostatic(series, summary, name, p), plots_dir,
                "mean_stress_volumetric_strain.png", made)
    elif kind == "impact":
        plot_impact(out, series, summary, name, plots_dir, made)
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
