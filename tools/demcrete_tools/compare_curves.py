"""Several runs' series on one plot (the command tools/compare_curves.py)."""
import argparse
import os
import sys

from .figures import plt
from .readers import InputError, read_summary, read_series, warn

UNITS = [("_m_s", "m/s"), ("_pa", "Pa"), ("_j", "J"), ("_n", "N"), ("_m", "m"), ("_s", "s")]
PREFIXES = {1e-9: "G", 1e-6: "M", 1e-3: "k", 1e3: "m", 1e6: "µ", 1e9: "n"}


def close(a, b):
    return abs(a - b) <= 1e-9 * max(abs(a), abs(b))


def words(column):
    """The quantity of a column, without its unit: 'axial_stress_pa' -> 'axial stress'."""
    for suffix, _ in UNITS:
        if column.endswith(suffix) and len(column) > len(suffix):
            column = column[: -len(suffix)]
            break
    return column.replace("_", " ")


def default_label(column, scale):
    """'axial_stress_pa' with 1e-6 -> 'axial stress (MPa)'; a dimensionless
    column with 100 -> '(%)'; otherwise the scale is written out."""
    for suffix, unit in UNITS:
        if column.endswith(suffix) and len(column) > len(suffix):
            words = column[: -len(suffix)].replace("_", " ")
            if close(scale, 1.0):
                return f"{words} ({unit})"
            for factor, prefix in PREFIXES.items():
                if close(scale, factor):
                    return f"{words} ({prefix}{unit})"
            return f"{words} ({unit} × {scale:g})"
    words = column.replace("_", " ")
    if close(scale, 1.0):
        return f"{words} (-)"
    if close(scale, 100.0):
        return f"{words} (%)"
    return f"{words} (× {scale:g})"


def parse_run(text):
    label, sep, out = text.partition("=")
    if not sep:
        out = text
        label = os.path.basename(os.path.normpath(text))
    if not out or not label:
        raise argparse.ArgumentTypeError(f"expected LABEL=OUT, got {text!r}")
    return label, out


def main(argv=None):
    parser = argparse.ArgumentParser(description="Several runs' series.csv columns on one plot.")
    parser.add_argument("--x", required=True, metavar="COLUMN", help="series.csv column for the x axis")
    parser.add_argument("--y", required=True, metavar="COLUMN", help="series.csv column for the y axis")
    parser.add_argument("--out", required=True, metavar="FILE.png", help="PNG to write")
    parser.add_argument("--xscale", type=float, default=1.0, metavar="F", help="x values are multiplied by F")
    parser.add_argument("--yscale", type=float, default=1.0, metavar="F", help="y values are multiplied by F")
    parser.add_argument("--xlabel", help="x axis label (default from the column name and scale)")
    parser.add_argument("--ylabel", help="y axis label (default from the column name and scale)")
    parser.add_argument("--title", help="plot title (default: the scenario names)")
    parser.add_argument("--quiet", action="store_true", help="print nothing on success")
    parser.add_argument("runs", nargs="+", type=parse_run, metavar="LABEL=OUT", help="a run's output folder")
    args = parser.parse_args(argv)

    curves, names = [], []
    try:
        for label, out in args.runs:
            series = read_series(out)
            missing = [c for c in (args.x, args.y) if c not in series]
            if missing:
                warn(f"{out}/series.csv:1: no column {', '.join(missing)}; run {label!r} left out")
                continue
            curves.append((label, series[args.x] * args.xscale, series[args.y] * args.yscale))
            name = read_summary(out).get("scenario")
            if name and name not in names:
                names.append(str(name))
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if not curves:
        print(f"error: {args.runs[0][1]}/series.csv:1: no run has both columns {args.x} and {args.y}",
              file=sys.stderr)
        return 2

    fig, ax = plt.subplots(figsize=(7.5, 5.0), dpi=120)
    for label, x, y in curves:
        ax.plot(x, y, lw=1.6, label=label)
    ax.set_xlabel(args.xlabel or default_label(args.x, args.xscale))
    ax.set_ylabel(args.ylabel or default_label(args.y, args.yscale))
    title = args.title or (", ".join(names) + ": " if names else "") + f"{words(args.y)} vs {words(args.x)}"
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=9)
    try:
        folder = os.path.dirname(os.path.abspath(args.out))
        os.makedirs(folder, exist_ok=True)
        fig.savefig(args.out, bbox_inches="tight", pad_inches=0.15)
    except OSError as e:
        print(f"error: {args.out}:0: cannot write ({e.strerror or e})", file=sys.stderr)
        return 2
    plt.close(fig)
    if not args.quiet:
        print(f"plots: {args.out}")
    return 0
