"""The slab of an impact run at its end (OUT/final.csv with OUT/damage.csv): the DEs of
the mid-plane section, the impact face and the rear face, coloured by damage."""
import numpy as np

from .figures import impact_tag, plt, save
from .readers import Skip, nested_number, read_final_des, slab_geometry


STEEL_COLOUR = "tab:blue"


def draw_des(ax, a, b, radius, damage, steel, norm, cmap, depth=None):
    """DEs as circles of their true size in the (a, b) plane: concrete coloured by damage,
    steel in STEEL_COLOUR. With depth (distance from the viewer), the nearest are drawn on top."""
    from matplotlib.collections import EllipseCollection
    from matplotlib.colors import to_rgba
    order = np.argsort(-depth, kind="stable") if depth is not None else np.arange(len(radius))
    colours = cmap(norm(np.clip(damage[order], 0.0, 1.0)))
    colours[steel[order]] = to_rgba(STEEL_COLOUR)
    d = 2.0 * radius[order]
    circles = EllipseCollection(d, d, np.zeros(len(d)), units="xy", offsets=np.column_stack([a[order], b[order]]),
                                offset_transform=ax.transData, facecolors=colours, edgecolors="0.45",
                                linewidths=0.15)
    ax.add_collection(circles)
    pad = float(np.max(radius)) if len(radius) else 0.0
    ax.set_xlim(float(np.min(a)) - pad, float(np.max(a)) + pad)
    ax.set_ylim(float(np.min(b)) - pad, float(np.max(b)) + pad)
    ax.set_aspect("equal")


def plot_slab_final(out, summary, name, path):
    """The slab at the end of the run: the mid-plane section, the impact face seen from above
    and the rear face seen from below, DEs coloured by damage (the paper's Fig. 8)."""
    found = read_final_des(out)
    if found is None:
        return False
    xyz, radius, steel, damage = found
    if len(radius) == 0:
        raise Skip("final.csv has no DEs")
    from matplotlib.colors import Normalize
    from matplotlib.patches import Patch
    thickness, size, _ = slab_geometry(summary)
    if thickness is None:
        thickness = float(np.percentile(xyz[:, 2], 99.5))
    concrete = ~steel
    r_max = nested_number(summary, "packing", "r_max_m") or float(np.max(radius[concrete] if np.any(concrete)
                                                                          else radius))
    y_mid = 0.5 * size[1] if size is not None else 0.5 * (float(np.min(xyz[:, 1])) + float(np.max(xyz[:, 1])))
    norm, cmap = Normalize(0.0, 1.0), plt.get_cmap("magma_r")
    cut = np.abs(xyz[:, 1] - y_mid) <= radius
    top = xyz[:, 2] >= thickness - 2.0 * r_max
    rear = xyz[:, 2] <= 2.0 * r_max
    width = float(np.ptp(xyz[:, 0])) + 2 * r_max
    section_h = max(11.0 * (float(np.ptp(xyz[cut, 2])) + 2 * r_max) / width, 1.0) if np.any(cut) else 1.0
    fig = plt.figure(figsize=(14.0, section_h + 8.2), dpi=120)
    grid = fig.add_gridspec(2, 2, height_ratios=[section_h, 6.6])
    ax_cut = fig.add_subplot(grid[0, :])
    ax_top, ax_rear = fig.add_subplot(grid[1, 0]), fig.add_subplot(grid[1, 1])
    for ax, chosen, a_axis, depth, title in (
            (ax_cut, cut, 2, None, f"section y = {y_mid:.4g} m (DEs cut by the mid-plane)"),
            (ax_top, top, 1, -xyz[:, 2],
             f"impact face seen from above (DEs with z > H - 2 r_max = {thickness - 2 * r_max:.3g} m)"),
            (ax_rear, rear, 1, xyz[:, 2], f"rear face seen from below (DEs with z < 2 r_max = {2 * r_max:.3g} m)")):
        if not np.any(chosen):
            ax.text(0.5, 0.5, "no DEs", transform=ax.transAxes, ha="center")
            ax.set_title(title, fontsize=9)
            continue
        draw_des(ax, xyz[chosen, 0], xyz[chosen, a_axis], radius[chosen], damage[chosen], steel[chosen],
                 norm, cmap, None if depth is None else depth[chosen])
        ax.set_xlabel("x (m)")
        ax.set_ylabel("z (m)" if a_axis == 2 else "y (m)")
        mean = float(np.mean(damage[chosen & concrete])) if np.any(chosen & concrete) else 0.0
        ax.set_title(f"{title}\n{int(np.count_nonzero(chosen))} DEs, mean concrete damage {mean:.3f}", fontsize=9)
    ax_rear.invert_xaxis()  # seen from below, x runs the other way
    ax_cut.axhline(thickness, color="0.3", lw=0.5)
    ax_cut.axhline(0.0, color="0.3", lw=0.5)
    fig.suptitle(f"{name}: the slab at the end of the run{impact_tag(summary)}")
    from matplotlib.cm import ScalarMappable
    bar = fig.colorbar(ScalarMappable(norm=norm, cmap=cmap), ax=[ax_top, ax_rear], shrink=0.8, pad=0.02)
    bar.set_label("damage of concrete DEs (broken / initial cohesive links)")
    if np.any(steel):
        ax_cut.legend(handles=[Patch(facecolor=STEEL_COLOUR, edgecolor="0.45", label="rebar (steel DEs)")],
                      loc="upper right", fontsize=8)
    save(fig, path)
    return True
