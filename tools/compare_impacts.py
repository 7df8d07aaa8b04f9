#!/usr/bin/python3
"""Several demcrete impact runs compared.

usage: compare_impacts.py OUT [OUT ...] [--out DIR] [--quiet]

Each OUT is an impact run's output folder (series.csv and summary.json), or
LABEL=OUT to choose its legend label; otherwise a run is labelled by its
summary's scenario name and concrete law (when the summary has them), else by
its folder's name. Writes into DIR (default: the current folder):
  compare_penetration.png   penetration versus time of every run
  compare_hardening.png     fraction of links in hardening (and ever hardened) versus time
  residual_velocity.png     when runs of one slab and missile differ only by the impact
                            velocity: residual versus impact velocity, Fullard's ballistic
                            limit and the model's one, bracketed by the fastest run that
                            does not perforate and the slowest that does
Prints a table (name, impact velocity, perforated, residual velocity, maximum
penetration), the model's ballistic limits, then "plots: <files>"; nothing
with --quiet. A missing folder, series.csv or
summary.json: one line "error: ..." on stderr and exit 2.
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from demcrete_tools.figures import plt, save  # noqa: E402
from demcrete_tools.readers import (InputError, concrete_law, nested, nested_number, number,  # noqa: E402
                                    read_series, read_summary, warn)


class Run:
    """One impact run: its label, series and summary, and the numbers of the table."""

    def __init__(self, folder, label=None):
        if not os.path.isdir(folder):
            raise InputError(f"{folder}:0", "no such folder")
        if not os.path.isfile(os.path.join(folder, "summary.json")):
            raise InputError(f"{folder}:0", "no summary.json in this folder")
        self.folder = folder
        self.series = read_series(folder)
        self.summary = read_summary(folder)
        self.law = concrete_law(self.summary)
        self.scenario = self.summary.get("scenario") if isinstance(self.summary.get("scenario"), str) else None
        self.label = label or self.default_label()
        self.velocity = nested_number(self.summary, "missile", "velocity_m_s")
        if self.velocity is None and "missile_velocity_m_s" in self.series:
            self.velocity = abs(float(self.series["missile_velocity_m_s"][0]))
        perforated = self.summary.get("perforated")
        self.perforated = perforated if isinstance(perforated, bool) else None
        self.residual = number(self.summary, "residual_velocity_m_s")
        self.max_penetration = number(self.summary, "max_penetration_m")
        if self.max_penetration is None and "penetration_m" in self.series:
            self.max_penetration = float(np.max(self.series["penetration_m"]))
        self.fullard = nested_number(self.summary, "formulae", "fullard_ballistic_limit_m_s")

    def default_label(self):
        name = self.scenario or os.path.basename(os.path.normpath(self.folder))
        return f"{name} ({self.law})" if self.law else name

    def sweep_key(self):
        """What must be equal for runs to belong to one velocity sweep: the slab, the
        missile's mass, diameter and nose, and the concrete law."""
        size = nested(self.summary, "slab", "size_m")
        size = tuple(round(float(v), 6) for v in size) if isinstance(size, list) else None
        thickness = nested_number(self.summary, "slab", "thickness_m")
        missile = tuple(nested_number(self.summary, "missile", k) for k in ("mass_kg", "diameter_m"))
        return (size, None if thickness is None else round(thickness, 6), missile,
                nested(self.summary, "missile", "nose"), self.law)


def parse_run(argument):
    """OUT or LABEL=OUT (an existing folder whose name holds '=' is taken whole)."""
    if "=" in argument and not os.path.isdir(argument):
        label, folder = argument.split("=", 1)
        return Run(folder, label or None)
    return Run(argument)


def unique_labels(runs):
    """Labels that repeat get the impact velocity appended when that tells the runs apart,
    else the folder's name."""
    def repeated():
        counts = {}
        for run in runs:
            counts[run.label] = counts.get(run.label, 0) + 1
        return [run for run in runs if counts[run.label] > 1]
    same = repeated()
    labels = {}
    for run in same:
        labels.setdefault(run.label, []).append(run)
    for group in labels.values():
        velocities = [r.velocity for r in group]
        if None not in velocities and len({round(v, 6) for v in velocities}) == len(group):
            for run in group:
                run.label = f"{run.label}, {run.velocity:.4g} m/s"
    for run in repeated():
        run.label = f"{run.label} [{os.path.basename(os.path.normpath(run.folder))}]"


def plot_penetrations(runs, path):
    """Penetration (mm, down into the slab) versus time (ms) of every run, with each slab's rear face."""
    fig, ax = plt.subplots(figsize=(8.5, 5.5), dpi=120)
    thicknesses = set()
    for run in runs:
        if "penetration_m" not in run.series:
            warn(f"{run.folder}: series.csv lacks penetration_m, left out of {os.path.basename(path)}")
            continue
        ax.plot(run.series["t_s"] * 1e3, run.series["penetration_m"] * 1e3, lw=1.7, label=run.label)
        h = nested_number(run.summary, "slab", "thickness_m")
        if h is not None:
            thicknesses.add(round(h, 6))
    for h in sorted(thicknesses):
        ax.axhline(h * 1e3, color="black", lw=1.2, ls="-")
        ax.text(ax.get_xlim()[1], h * 1e3, f"rear face {h * 1e3:.4g} mm ", ha="right", va="top", fontsize=8)
    ax.axhline(0.0, color="black", lw=0.8)
    ax.invert_yaxis()
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("penetration (mm, down into the slab)")
    ax.set_title("missile penetration")
    ax.legend(fontsize=8)
    save(fig, path)


def plot_hardening(runs, path):
    """The paper's hardening count (%, solid: the interactions carrying force that have reached the
    hardening stage, docs/model.md) and the initial links ever hardened (dashed) versus time."""
    fig, ax = plt.subplots(figsize=(8.5, 5.0), dpi=120)
    drawn = False
    for run in runs:
        if "hardening_fraction" not in run.series:
            warn(f"{run.folder}: series.csv lacks hardening_fraction, left out of {os.path.basename(path)}")
            continue
        t = run.series["t_s"] * 1e3
        (line,) = ax.plot(t, run.series["hardening_fraction"] * 100, lw=1.7, label=f"{run.label}: reached hardening")
        if "hardening_ever_fraction" in run.series:
            ax.plot(t, run.series["hardening_ever_fraction"] * 100, lw=1.2, ls="--", color=line.get_color(),
                    label=f"{run.label}: initial links ever hardened")
        drawn = True
    if not drawn:
        plt.close(fig)
        return False
    ax.grid(True, alpha=0.3)
    ax.set_ylim(bottom=0)
    ax.set_xlabel("time (ms)")
    ax.set_ylabel("fraction (%)")
    ax.set_title("the concrete's interactions in hardening")
    ax.legend(fontsize=8)
    save(fig, path)
    return True


def velocity_sweeps(runs):
    """Groups (lists sorted by impact velocity) of runs that differ only by their impact velocity."""
    groups = {}
    for run in runs:
        if run.velocity is not None and run.perforated is not None:
            groups.setdefault(run.sweep_key(), []).append(run)
    sweeps = []
    for group in groups.values():
        if len({round(r.velocity, 6) for r in group}) >= 2:
            sweeps.append(sorted(group, key=lambda r: r.velocity))
    return sweeps


def ballistic_limit(sweep):
    """(low, high): the fastest impact velocity that does not perforate and the slowest that
    does (None where there is none); the model's ballistic limit lies between."""
    stopped = [r.velocity for r in sweep if not r.perforated]
    through = [r.velocity for r in sweep if r.perforated]
    return (max(stopped) if stopped else None), (min(through) if through else None)


def describe_limit(low, high):
    if low is not None and high is not None:
        if low < high:
            return f"between {low:.4g} and {high:.4g} m/s (about {0.5 * (low + high):.4g} m/s)"
        return f"not bracketed: a run at {low:.4g} m/s stops the missile, one at {high:.4g} m/s perforates"
    if low is not None:
        return f"above {low:.4g} m/s (no run perforates)"
    return f"below {high:.4g} m/s (every run perforates)"


def sweep_name(sweep, several):
    law = sweep[0].law
    base = law or (sweep[0].scenario or "runs")
    if several:
        mass = nested_number(sweep[0].summary, "missile", "mass_kg")
        diameter = nested_number(sweep[0].summary, "missile", "diameter_m")
        if mass is not None and diameter is not None:
            base += f", {mass:.3g} kg, d = {diameter * 1e3:.3g} mm"
    return base


def plot_residual_velocity(sweeps, path):
    """Residual versus impact velocity of each sweep, Fullard's ballistic limit (dotted) and
    the model's (shaded between the fastest non-perforating and the slowest perforating run)."""
    fig, ax = plt.subplots(figsize=(8.0, 5.5), dpi=120)
    fullard_done = set()
    v_max = 0.0
    for sweep in sweeps:
        name = sweep_name(sweep, len(sweeps) > 1)
        v = np.array([r.velocity for r in sweep])
        res = np.array([r.residual if r.residual is not None else 0.0 for r in sweep])
        (line,) = ax.plot(v, res, "-o", lw=1.5, ms=6, label=f"{name}: model")
        colour = line.get_color()
        perforated = np.array([bool(r.perforated) for r in sweep])
        ax.plot(v[~perforated], res[~perforated], "o", mfc="white", mec=colour, ms=6)
        low, high = ballistic_limit(sweep)
        if low is not None and high is not None and low < high:
            ax.axvspan(low, high, color=colour, alpha=0.15,
                       label=f"{name}: model ballistic limit {low:.4g}-{high:.4g} m/s")
        fullard = sweep[0].fullard
        if fullard is not None and round(fullard, 3) not in fullard_done:
            fullard_done.add(round(fullard, 3))
            ax.axvline(fullard, color=colour, ls=":", lw=1.6, label=f"Fullard ballistic limit {fullard:.4g} m/s")
            v_max = max(v_max, fullard)
        v_max = max(v_max, float(np.max(v)))
    ax.plot([0.0, v_max * 1.05], [0.0, v_max * 1.05], color="0.6", lw=0.8, ls="--", label="residual = impact")
    ax.plot([], [], "o", mfc="white", mec="0.3", ls="none", label="not perforated (residual 0)")
    ax.set_xlim(0.0, v_max * 1.05)
    ax.set_ylim(bottom=0.0)
    ax.grid(True, alpha=0.3)
    ax.set_xlabel("impact velocity (m/s)")
    ax.set_ylabel("residual velocity (m/s)")
    ax.set_title("residual velocity of the missile")
    ax.legend(fontsize=8, loc="upper left")
    save(fig, path)


def table(runs):
    """The table of the runs as lines of text."""
    def fmt(value, scale=1.0, digits="8.4g"):
        return f"{value * scale:{digits}}" if value is not None and math.isfinite(value) else f"{'-':>8}"
    width = max([len("name")] + [len(r.label) for r in runs])
    lines = [f"{'name':<{width}}  velocity_m_s  perforated  residual_m_s  max_penetration_mm"]
    for r in runs:
        perforated = "-" if r.perforated is None else ("yes" if r.perforated else "no")
        lines.append(f"{r.label:<{width}}  {fmt(r.velocity):>12}  {perforated:>10}  {fmt(r.residual):>12}  "
                     f"{fmt(r.max_penetration, 1e3):>18}")
    return lines


def main(argv=None):
    parser = argparse.ArgumentParser(description="Penetration, hardening and residual velocity of several "
                                                 "demcrete impact runs.")
    parser.add_argument("runs", nargs="+", metavar="OUT", help="an impact run's folder, or LABEL=OUT")
    parser.add_argument("--out", default=".", metavar="DIR", help="folder for the PNGs (default: .)")
    parser.add_argument("--quiet", action="store_true", help="print nothing on success")
    args = parser.parse_args(argv)
    try:
        runs = [parse_run(a) for a in args.runs]
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except OSError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    unique_labels(runs)
    try:
        os.makedirs(args.out, exist_ok=True)
    except OSError as e:
        print(f"error: {args.out}:0: cannot make the folder ({e})", file=sys.stderr)
        return 2
    made = []
    path = os.path.join(args.out, "compare_penetration.png")
    plot_penetrations(runs, path)
    made.append(path)
    path = os.path.join(args.out, "compare_hardening.png")
    if plot_hardening(runs, path):
        made.append(path)
    sweeps = velocity_sweeps(runs)
    if sweeps:
        path = os.path.join(args.out, "residual_velocity.png")
        plot_residual_velocity(sweeps, path)
        made.append(path)
    if not args.quiet:
        print("\n".join(table(runs)))
        for sweep in sweeps:
            fullard = sweep[0].fullard
            extra = f"; Fullard: {fullard:.4g} m/s" if fullard is not None else ""
            print(f"ballistic limit ({sweep_name(sweep, len(sweeps) > 1)}): "
                  f"{describe_limit(*ballistic_limit(sweep))}{extra}")
        print("plots: " + " ".join(made))
    return 0


if __name__ == "__main__":
    sys.exit(main())
