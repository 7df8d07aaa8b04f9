"""Several impact runs compared (the command tools/compare_impacts.py): penetration and
hardening versus time, and the residual velocity of each velocity sweep."""
import argparse
import os
import sys

import numpy as np

from .figures import plt, save
from .impact_runs import ballistic_limit, describe_limit, parse_run, sweep_name, table, unique_labels, velocity_sweeps
from .readers import InputError, nested_number, warn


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
