"""The plots of one run into OUT/plots/ (the command tools/plot_results.py): the plots
common to every run, then those of its run type, chosen in RUN_TYPE_PLOTS by the type
in summary.json (or guessed from the columns of series.csv)."""
import argparse
import os
import sys

from .figures import attempt
from .plot_common import LINK_COLUMNS, plot_damage_section, plot_energy, plot_link_states
from .plot_impact import plot_impact
from .plot_specimens import plot_hydrostatic_run, plot_oedometric_run, plot_uniaxial
from .readers import InputError, read_series, read_summary

# The plots of each run type: a function (out, series, summary, name, plots_dir, made)
# that appends the path of each PNG it writes to made. A type not listed (free) gets
# the common plots only.
RUN_TYPE_PLOTS = {
    "uniaxial": plot_uniaxial,
    "tension": plot_uniaxial,
    "hydrostatic": plot_hydrostatic_run,
    "oedometric": plot_oedometric_run,
    "impact": plot_impact,
}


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


def make_plots(out):
    """Writes the plots of the run in OUT into OUT/plots/; returns their paths."""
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
    plots = RUN_TYPE_PLOTS.get(kind) if isinstance(kind, str) else None
    if plots is not None:
        plots(out, series, summary, name, plots_dir, made)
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
