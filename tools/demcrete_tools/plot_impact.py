"""The plots of an impact run: penetration, missile velocity and force, the paper's
link counts, the mid-plane link sections (plot_sections) and the final slab (plot_slab)."""
import numpy as np

from .figures import attempt, impact_tag, new_figure, plot_time_curve, plt, save, si_scale
from .plot_sections import plot_link_section
from .plot_slab import plot_slab_final
from .readers import Skip, need, nested_number, number, section_files, slab_geometry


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
