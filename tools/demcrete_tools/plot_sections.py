"""The links in an impact run's mid-plane sections (OUT/sections/links_<tag>.csv),
coloured by state, with the missile at the section's time."""
import numpy as np

from .figures import plt, save
from .readers import Skip, need_columns, nested_number, read_table, slab_geometry


LINK_CATEGORIES = [
    ("compression", "compression, elastic or unloading", "#9ecae1", 1.0),
    ("tension", "tension (normal force > 0), not broken", "tab:green", 1.0),
    ("rebar", "rebar links (steel)", "0.55", 1.0),
    ("broken", "broken", "black", 1.0),
    ("softening", "softening", "tab:orange", 1.6),
    ("hardening", "hardening (hardening1, hardening2)", "tab:red", 1.6),
    ("reached", "reached the hardening stage, carrying force (the paper's count)", "darkred", 1.8),
]


def link_categories(state, force, steel, reached=None):
    """The LINK_CATEGORIES key of each link: rebar first, then the interactions of the
    paper's hardening count (when the section has the column), broken, hardening,
    softening, tension (normal force > 0), and the rest in compression."""
    state = np.array([str(s) for s in state], dtype=object)
    out = np.where(force > 0, "tension", "compression").astype(object)
    out[state == "softening"] = "softening"
    out[(state == "hardening1") | (state == "hardening2")] = "hardening"
    out[state == "broken"] = "broken"
    if reached is not None:
        out[reached > 0.5] = "reached"
    out[steel > 0.5] = "rebar"
    return out


def missile_box(series, summary, t_section, x_centre, thickness):
    """The missile's outline in the section at time t_section: (x0, z0, width, height) or None."""
    diameter = nested_number(summary, "missile", "diameter_m")
    if diameter is None or thickness is None or "penetration_m" not in series or "t_s" not in series:
        return None
    length = nested_number(summary, "missile", "length_m") or 0.5 * diameter
    pen = float(np.interp(t_section, series["t_s"], series["penetration_m"]))
    return x_centre - 0.5 * diameter, thickness - pen, diameter, length


def draw_link_section(ax, x, z, category, dot, box, thickness, legend):
    """Link midpoints as dots by category, the slab's outline and the missile on one axes."""
    from matplotlib.patches import Rectangle
    for key, label, colour, factor in LINK_CATEGORIES:
        chosen = category == key
        count = int(np.count_nonzero(chosen))
        ax.scatter(x[chosen], z[chosen], s=dot * factor, color=colour, marker="o", linewidths=0,
                   label=f"{label}: {count}" if legend else None, rasterized=True)
    if thickness is not None:
        ax.axhline(thickness, color="0.3", lw=0.6)
        ax.axhline(0.0, color="0.3", lw=0.6)
    if box is not None:
        x0, z0, width, height = box
        ax.add_patch(Rectangle((x0, z0), width, height, facecolor=(0.5, 0.5, 0.5, 0.25), edgecolor="black",
                               hatch="//", lw=1.0, zorder=5, label="missile" if legend else None))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("z (m)")


def plot_link_section(series, summary, name, csv_path, path):
    """The links whose midpoints lie near the slab's mid-plane, coloured by state, with the
    missile at that time; a zoom on the central 0.6 m of a wide slab (the paper's Figs. 12, 13)."""
    meta, table = read_table(csv_path)
    x, z, state, force, steel = need_columns(table, csv_path, "x_m", "z_m", "state", "normal_force_n", "steel")
    if len(x) == 0:
        raise Skip(f"{csv_path}: no links")
    thickness, size, _ = slab_geometry(summary)
    category = link_categories(state, force, steel, table.get("reached_hardening"))
    x_lo, x_hi = (0.0, size[0]) if size is not None else (float(np.min(x)), float(np.max(x)))
    x_centre = 0.5 * (x_lo + x_hi)
    t_section = meta.get("t_s")
    box = missile_box(series, summary, t_section, x_centre, thickness) if isinstance(t_section, float) else None
    z_lo = min(float(np.min(z)), 0.0)
    z_hi = max(float(np.max(z)), thickness or 0.0)
    if box is not None:
        z_hi = max(z_hi, min(box[1] + box[3], z_hi + 0.3 * (z_hi - z_lo)))
    width = x_hi - x_lo
    zoomed = width > 0.9
    fig_w = 14.0
    full_h = max(fig_w * (z_hi - z_lo) / width, 1.2)
    heights = [full_h] + ([fig_w * (z_hi - z_lo) / 0.6] if zoomed else [])
    fig, axes = plt.subplots(len(heights), 1, figsize=(fig_w, sum(heights) + 0.8 * len(heights)), dpi=120,
                             gridspec_kw={"height_ratios": heights}, squeeze=False)
    axes = axes[:, 0]
    n = len(x)
    dot_full = float(np.clip(4.0e4 / max(n, 1) * (width / 1.46), 0.6, 8.0))
    draw_link_section(axes[0], x, z, category, dot_full, box, thickness, legend=True)
    axes[0].set_xlim(x_lo - 0.01 * width, x_hi + 0.01 * width)
    axes[0].set_ylim(z_lo - 0.01, z_hi + 0.01)
    when = f"t = {t_section * 1e3:.3g} ms" if isinstance(t_section, float) else "end of the run"
    where = meta.get("y_m")
    band = meta.get("band_m")
    plane = f"y = {where:.4g} m" if isinstance(where, float) else "mid-plane"
    if isinstance(band, float):
        plane += f" ± {band * 1e3:.3g} mm"
    axes[0].set_title(f"{name}: links and compacted contacts in the section {plane}, {when}\n"
                      f"{n} midpoints" + (", whole slab" if zoomed else ""), fontsize=10)
    if zoomed:
        half = 0.3
        keep = np.abs(x - x_centre) <= half + 0.01
        draw_link_section(axes[1], x[keep], z[keep], category[keep], dot_full * 4.0, box, thickness,
                          legend=False)
        axes[1].set_xlim(x_centre - half, x_centre + half)
        axes[1].set_ylim(z_lo - 0.005, z_hi + 0.005)
        axes[1].set_title("zoom on the central 0.6 m", fontsize=10)
        axes[0].axvspan(x_centre - half, x_centre + half, color="0.92", zorder=0)
    fig.tight_layout()
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=4, fontsize=8,
               markerscale=3.0, frameon=False)
    save(fig, path)
