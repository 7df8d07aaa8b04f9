"""Impact runs for compare_impacts: Run (a run's label, series, summary and the numbers of
the table), their labels, the velocity sweeps among them and their ballistic limits."""
import math
import os

import numpy as np

from .readers import InputError, concrete_law, nested, nested_number, number, read_series, read_summary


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
