#!/usr/bin/python3
"""Figures of a sweep (demcrete sweep): each outcome of sweep.csv against the first
varied key, one line per value of the others. Writes DIR/plots/sweep_<column>.png.

usage: tools/plot_sweep.py SWEEP_DIR [--quiet]
"""
import csv, json, os, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

# column, axis label, scale to the plotted unit
OUTCOMES = [
    ("max_penetration_m", "maximum penetration (mm)", 1e3),
    ("residual_velocity_m_s", "residual velocity (m/s)", 1.0),
    ("hardening_fraction_max", "hardening fraction, max (%)", 100.0),
    ("scabbed_mass_kg", "mass off the rear face (kg)", 1.0),
    ("peak_stress_pa", "peak stress (MPa)", 1e-6),
    ("tensile_strength_pa", "tensile strength (MPa)", 1e-6),
    ("young_modulus_pa", "Young's modulus (GPa)", 1e-9),
]


def number(s):
    try:
        return float(s)
    except ValueError:
        return None


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    folder, quiet = argv[1], "--quiet" in argv[2:]
    keys = [v.split("=", 1)[0] for v in json.load(open(os.path.join(folder, "sweep.json")))["vary"]]
    rows = [r for r in csv.DictReader(open(os.path.join(folder, "sweep.csv"))) if r["status"] == "completed"]
    x_key, others = keys[0], keys[1:]
    if not rows or any(number(r[x_key]) is None for r in rows):
        return 0  # nothing numeric to put on an axis
    os.makedirs(os.path.join(folder, "plots"), exist_ok=True)
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r[k] for k in others), []).append(r)
    for column, label, scale in OUTCOMES:
        if not any(number(r.get(column, "")) is not None for r in rows):
            continue
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for group, members in sorted(groups.items()):
            members.sort(key=lambda r: number(r[x_key]))
            xs = [number(r[x_key]) for r in members if number(r.get(column, "")) is not None]
            ys = [number(r[column]) * scale for r in members if number(r.get(column, "")) is not None]
            name = ", ".join(f"{k} = {v}" for k, v in zip(others, group)) or None
            (line,) = ax.plot(xs, ys, "-", label=name)
            perforated = [(x, y) for r, x, y in zip(members, xs, ys) if r.get("perforated") == "true"]
            ax.plot(xs, ys, "o", color=line.get_color())
            if perforated:
                ax.plot(*zip(*perforated), "o", markersize=11, markerfacecolor="none", color=line.get_color())
        ax.set_xlabel(x_key)
        ax.set_ylabel(label)
        title = os.path.basename(os.path.abspath(folder))
        if any(r.get("perforated") == "true" for r in rows):
            title += " (ringed: perforated)"
        ax.set_title(title)
        if others:
            ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        out = os.path.join(folder, "plots", f"sweep_{column}.png")
        fig.savefig(out, dpi=120)
        plt.close(fig)
        if not quiet:
            print(f"plot: {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
