"""Figure helpers shared by the plots: matplotlib without a display (importing this module
selects the Agg backend), time and SI-prefixed axes, a titled figure, saving, and attempt(),
which makes one optional plot and turns its failure into a warning."""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .readers import Skip, need, warn  # noqa: E402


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


def impact_tag(summary):
    perforated = summary.get("perforated")
    return "" if perforated is None else (" (perforated)" if perforated else " (not perforated)")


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
