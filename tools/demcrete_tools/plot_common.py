"""The plots of every run type: energies, link states, and the damage in the mid-plane
section of the last VTK snapshot."""
import math

import numpy as np

from .figures import new_figure, plt, save, time_axis
from .readers import Skip, need, read_damage_snapshot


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


def plot_damage_section(out, name, path):
    """Returns False when the last snapshot has no damage field (nothing to plot)."""
    found = read_damage_snapshot(out)
    if found is None:
        return False
    xyz, radius, damage, time = found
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
