"""The figures of a sweep (tools/plot_sweep.py) and of several sweeps on one axis
(tools/compare_sweeps.py, the paper's Fig. 14).

Each outcome of sweep.csv is plotted against the first varied key, one line per value
of the others. When the sweep is of impacts and its first key is the missile's mass or
velocity, the penetration plot also shows the slab's thickness and the empirical
formulae the engine wrote into each point's summary.json (SPEC 8): Li & Chen's
penetration depth, and the side of Fullard's ballistic limit where the slab is
perforated (shaded)."""
import csv
import json
import os

from .figures import plt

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
IMPACT_AXES = ("missile.mass_kg", "missile.velocity_m_s")
SEED_EQ13_RANGE = 5.0  # x/d below which the paper states its Eq. 13 (analysis/formulae.hpp)


def number(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return None


class Sweep:
    """sweep.json (a sweep's) or ballistic.json (a ballistic-limit search's), the completed
    rows of sweep.csv, and each row's summary.json."""

    def __init__(self, folder):
        self.folder = folder
        manifest = os.path.join(folder, "sweep.json")
        if os.path.isfile(manifest):
            self.keys = [v.split("=", 1)[0] for v in json.load(open(manifest))["vary"]]
        else:
            self.keys = [json.load(open(os.path.join(folder, "ballistic.json")))["key"]]
        self.rows = [r for r in csv.DictReader(open(os.path.join(folder, "sweep.csv"))) if r["status"] == "completed"]
        self.x_key = self.keys[0]
        for r in self.rows:
            path = os.path.join(folder, r.get("folder", ""), "summary.json")
            try:
                r["summary"] = json.load(open(path))
            except (OSError, ValueError):
                r["summary"] = {}

    def numeric(self):
        return bool(self.rows) and all(number(r[self.x_key]) is not None for r in self.rows)

    def groups(self):
        """{values of the other keys: rows sorted by the first key}."""
        out = {}
        for r in self.rows:
            out.setdefault(tuple(r[k] for k in self.keys[1:]), []).append(r)
        for members in out.values():
            members.sort(key=lambda r: number(r[self.x_key]))
        return out

    def is_impact_axis(self):
        return self.x_key in IMPACT_AXES and all(r["summary"].get("type") == "impact" for r in self.rows)


def empirical(rows, x_key):
    """Li & Chen's depth (m) at each row by SPEC 8, the same by the seed's Eq. 13 as
    printed where it holds (x/d < 5; None elsewhere or when the summary has none), the
    slab's thickness (m), and the x where Fullard's limit is met (None if not in the
    range), interpolated linearly between rows: the striking velocity over the limit
    crosses 1 there; and whether the perforated side is the larger x."""
    xs, li_chen, eq13, ratio, thickness = [], [], [], [], None
    for r in rows:
        s = r["summary"]
        f = s.get("formulae", {})
        v = s.get("missile", {}).get("velocity_m_s")
        if "li_chen_x_m" not in f or not f.get("fullard_ballistic_limit_m_s") or v is None:
            continue
        xs.append(number(r[x_key]))
        li_chen.append(f["li_chen_x_m"])
        d = s.get("missile", {}).get("diameter_m")
        seed = f.get("li_chen_seed_eq13_x_m")
        eq13.append(seed if seed is not None and d and seed / d < SEED_EQ13_RANGE else None)
        ratio.append(v / f["fullard_ballistic_limit_m_s"])
        thickness = s.get("slab", {}).get("thickness_m", thickness)
    limit = None
    for k in range(1, len(xs)):
        if (ratio[k - 1] - 1.0) * (ratio[k] - 1.0) <= 0.0 and ratio[k] != ratio[k - 1]:
            limit = xs[k - 1] + (1.0 - ratio[k - 1]) * (xs[k] - xs[k - 1]) / (ratio[k] - ratio[k - 1])
            break
    perforated_above = len(ratio) > 1 and ratio[-1] > ratio[0]
    return xs, li_chen, eq13, thickness, limit, perforated_above


def draw_empirical(ax, rows, x_key, scale):
    xs, li_chen, eq13, thickness, limit, above = empirical(rows, x_key)
    if not xs:
        return
    ax.plot(xs, [y * scale for y in li_chen], "-.", color="0.3", label="Li & Chen (SPEC 8)")
    seed = [(x, y * scale) for x, y in zip(xs, eq13) if y is not None]
    if seed:
        ax.plot(*zip(*seed), "--", color="0.55", label="Li & Chen, the paper's Eq. 13 as printed (x/d < 5)")
    if thickness:
        ax.axhline(thickness * scale, color="0.2", linewidth=2.5)
        ax.text(xs[0], thickness * scale, " slab thickness", va="bottom", fontsize=8)
    if limit is not None:
        lo, hi = ax.get_xlim()
        span = (limit, max(hi, xs[-1])) if above else (min(lo, xs[0]), limit)
        ax.axvspan(*span, color="0.85", zorder=0, label="perforated by Fullard")
        ax.set_xlim(lo, hi)


def still_moving_in(row):
    """The run reached its end (no stop rule fired) with the missile still moving into
    the slab faster than the rest threshold (1 % of V0): its maximum penetration is a
    lower bound: summary.json's outcome "undecided" (the same rule, for summaries
    written before it)."""
    s = row["summary"]
    if "outcome" in s:
        return bool(s.get("completed")) and s["outcome"] == "undecided"
    v0 = s.get("missile", {}).get("velocity_m_s")
    v = s.get("missile_final_velocity_m_s")
    return (s.get("completed") and not s.get("perforated") and not s.get("stop_reason")
            and v0 is not None and v is not None and v > 0.01 * v0)


def draw_points(ax, members, x_key, column, scale, label, style="-"):
    pts = [(number(r[x_key]), number(r.get(column)) * scale, r.get("perforated") == "true")
           for r in members if number(r.get(column)) is not None]
    if not pts:
        return
    xs, ys, perforated = zip(*pts)
    (line,) = ax.plot(xs, ys, style + "o", label=label)
    ringed = [(x, y) for x, y, p in pts if p]
    if ringed:
        ax.plot(*zip(*ringed), "o", markersize=11, markerfacecolor="none", color=line.get_color())
    moving = [(number(r[x_key]), number(r.get(column)) * scale) for r in members
              if column == "max_penetration_m" and still_moving_in(r) and number(r.get(column)) is not None]
    if moving:
        ax.plot(*zip(*moving), "v", markersize=12, markerfacecolor="none", color=line.get_color())


def plot_sweep(folder, quiet=False):
    """DIR/plots/sweep_<column>.png for each outcome the sweep has; returns the paths."""
    sweep = Sweep(folder)
    if not sweep.numeric():
        return []  # nothing numeric to put on an axis
    os.makedirs(os.path.join(folder, "plots"), exist_ok=True)
    made = []
    for column, label, scale in OUTCOMES:
        if not any(number(r.get(column)) is not None for r in sweep.rows):
            continue
        fig, ax = plt.subplots(figsize=(7, 4.5))
        for group, members in sorted(sweep.groups().items()):
            name = ", ".join(f"{k} = {v}" for k, v in zip(sweep.keys[1:], group)) or "demcrete"
            draw_points(ax, members, sweep.x_key, column, scale, name)
        if column == "max_penetration_m" and sweep.is_impact_axis() and len(sweep.keys) == 1:
            draw_empirical(ax, sweep.rows, sweep.x_key, scale)
        ax.set_xlabel(sweep.x_key)
        ax.set_ylabel(label)
        title = os.path.basename(os.path.abspath(folder))
        notes = []
        if any(r.get("perforated") == "true" for r in sweep.rows):
            notes.append("ringed: perforated")
        if column == "max_penetration_m" and any(still_moving_in(r) for r in sweep.rows):
            notes.append("open triangle: still moving in at the run's end")
        if notes:
            title += " (" + "; ".join(notes) + ")"
        ax.set_title(title)
        if len(ax.get_legend_handles_labels()[0]) > 1:
            ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        out = os.path.join(folder, "plots", f"sweep_{column}.png")
        fig.savefig(out, dpi=120)
        plt.close(fig)
        made.append(out)
    if made and not quiet:
        print("plots: " + " ".join(made))
    return made


def compare_sweeps(out, labelled, column="max_penetration_m", title=None):
    """One figure of `column` against the first varied key of each sweep ((folder,
    label) pairs, the same first key), with the empirical formulae of the first."""
    sweeps = [(Sweep(folder), label) for folder, label in labelled]
    x_key = sweeps[0][0].x_key
    for sweep, _ in sweeps:
        if sweep.x_key != x_key or not sweep.numeric():
            raise ValueError(f"{sweep.folder}: its first varied key is {sweep.x_key}, expected numeric {x_key}")
    scale, label = next((s, l) for c, l, s in OUTCOMES if c == column)
    fig, ax = plt.subplots(figsize=(7.5, 5))
    styles = ["-", ":", "--"]
    for k, (sweep, name) in enumerate(sweeps):
        draw_points(ax, sorted(sweep.rows, key=lambda r: number(r[x_key])), x_key, column, scale, name,
                    styles[k % len(styles)])
    if column == "max_penetration_m" and sweeps[0][0].is_impact_axis():
        draw_empirical(ax, sweeps[0][0].rows, x_key, scale)
    ax.set_xlabel(x_key)
    ax.set_ylabel(label)
    ax.set_title(title or "ringed: perforated; open triangle: still moving in at the run's end", fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    plt.close(fig)
    return out
