"""The plots of the specimen tests: uniaxial compression and tension (stress-strain,
lateral and volumetric strain) and hydrostatic compression (mean stress versus
volumetric strain)."""
import numpy as np

from .figures import attempt, new_figure, save
from .readers import Skip, need, number


def plot_stress_strain(series, summary, name, path):
    strain, stress = need(series, "axial_strain", "axial_stress_pa")
    loading = "tension" if summary.get("type") == "tension" else "compression"
    fig, ax = new_figure(f"{name}: uniaxial {loading}")
    gauge = series.get("gauge_strain")
    ax.plot(strain * 100, stress * 1e-6, color="tab:blue", lw=1.6,
            label="axial stress, strain from the platens" if gauge is not None else "axial stress")
    if gauge is not None:
        ax.plot(gauge * 100, stress * 1e-6, color="tab:cyan", lw=1.2,
                label="strain on the middle half (gauge)")
    i_peak = int(np.argmax(stress))
    peak = number(summary, "peak_stress_pa")
    at_peak = number(summary, "strain_at_peak")
    if peak is None:
        peak = float(stress[i_peak])
    if at_peak is None:
        at_peak = float(strain[i_peak])
    ax.plot([at_peak * 100], [peak * 1e-6], "o", color="tab:red", ms=7,
            label=f"peak {peak * 1e-6:.3g} MPa at {at_peak * 100:.3g} %")
    young = number(summary, "young_modulus_pa")
    if young is None:
        # Secant through the first sample at 40 % of the peak.
        rising = np.nonzero((stress >= 0.4 * peak) & (np.arange(len(stress)) <= i_peak))[0]
        if len(rising) and strain[rising[0]] > 0:
            young = float(stress[rising[0]] / strain[rising[0]])
    if young is not None and young > 0 and peak > 0:
        # With a gauge column, the summary's modulus is the middle half's.
        e40 = 0.4 * peak / young
        nu = number(summary, "poisson_ratio")
        label = f"secant 0-40 % of peak{' (gauge)' if gauge is not None else ''}: E = {young * 1e-9:.3g} GPa"
        if nu is not None:
            label += f", ν = {nu:.3g}"
        ax.plot([0, e40 * 100], [0, 0.4 * peak * 1e-6], color="tab:green", lw=2.2, ls="--", label=label)
        ax.plot([e40 * 100], [0.4 * peak * 1e-6], "s", color="tab:green", ms=5)
    ax.set_xlabel("axial strain (%)")
    ax.set_ylabel("axial stress (MPa)")
    ax.set_xlim(left=min(0.0, float(np.min(strain)) * 100))
    ax.set_ylim(bottom=min(0.0, float(np.min(stress)) * 1e-6))
    ax.legend(fontsize=9, loc="lower right")
    save(fig, path)


def plot_lateral_strain(series, summary, name, path):
    (stress,) = need(series, "axial_stress_pa")
    curves = [(c, label, colour) for c, label, colour in [
        ("lateral_strain", "lateral strain (expansion +)", "tab:orange"),
        ("volumetric_strain", "volumetric strain (compaction +)", "tab:purple"),
    ] if c in series]
    if not curves:
        raise Skip("series.csv lacks lateral_strain and volumetric_strain")
    fig, ax = new_figure(f"{name}: lateral and volumetric strain")
    for column, label, colour in curves:
        ax.plot(series[column] * 100, stress * 1e-6, color=colour, lw=1.6, label=label)
    if "axial_strain" in series:
        ax.plot(series["axial_strain"] * 100, stress * 1e-6, color="grey", lw=1.0, ls=":",
                label="axial strain (for reference)")
    ax.axvline(0, color="black", lw=0.6)
    nu = number(summary, "poisson_ratio")
    if nu is not None:
        ax.plot([], [], ls="none", label=f"ν = {nu:.3g}")
    ax.set_xlabel("strain (%)")
    ax.set_ylabel("axial stress (MPa)")
    ax.set_ylim(bottom=min(0.0, float(np.min(stress)) * 1e-6))
    ax.legend(fontsize=9)
    save(fig, path)


def plot_hydrostatic(series, summary, name, path):
    ev, p = need(series, "volumetric_strain", "mean_stress_pa")
    x, y = ev * 100, p * 1e-6
    fig, ax = new_figure(f"{name}: hydrostatic compression")
    # Each segment is loading or unloading by the sign of its mean stress
    # increment; a zero increment keeps the previous direction.
    loading = np.empty(max(len(p) - 1, 0), dtype=bool)
    state = True
    for i, d in enumerate(np.diff(p)):
        if d > 0:
            state = True
        elif d < 0:
            state = False
        loading[i] = state
    colours = {True: "tab:red", False: "tab:blue"}
    start = 0
    for i in range(1, len(loading) + 1):
        if i == len(loading) or loading[i] != loading[start]:
            ax.plot(x[start:i + 1], y[start:i + 1], color=colours[bool(loading[start])], lw=1.6)
            start = i
    if len(p) == 1:
        ax.plot(x, y, "o", color=colours[True])
    ax.plot([], [], color=colours[True], lw=1.6, label="loading (mean stress rising)")
    ax.plot([], [], color=colours[False], lw=1.6, label="unloading (mean stress falling)")
    pmax = number(summary, "max_mean_stress_pa")
    evmax = number(summary, "volumetric_strain_at_max")
    if pmax is not None and evmax is not None:
        ax.plot([evmax * 100], [pmax * 1e-6], "o", color="black", ms=6,
                label=f"max {pmax * 1e-6:.3g} MPa at {evmax * 100:.3g} %")
    perm = number(summary, "permanent_volumetric_strain")
    if perm is not None:
        ax.plot([perm * 100], [0.0], "v", color="black", ms=7, label=f"permanent strain {perm * 100:.3g} %")
    ax.set_xlabel("volumetric strain (%, compaction +)")
    ax.set_ylabel("mean stress (MPa, compression +)")
    ax.legend(fontsize=9)
    save(fig, path)


def plot_oedometric(series, summary, name, path):
    ez, sx, sy, sz = need(series, "volumetric_strain", "stress_x_pa", "stress_y_pa", "stress_z_pa")
    fig, ax = new_figure(f"{name}: oedometric compression (lateral faces held)")
    ax.plot(ez * 100, sz * 1e-6, color="tab:red", lw=1.6, label="axial stress (z)")
    ax.plot(ez * 100, 0.5 * (sx + sy) * 1e-6, color="tab:blue", lw=1.6, label="lateral stress (mean of x and y)")
    ax.set_xlabel("axial strain (%, shortening +)")
    ax.set_ylabel("stress (MPa, compression +)")
    ax.legend(fontsize=9, loc="upper left")
    if "broken_fraction" in series:
        twin = ax.twinx()
        twin.plot(ez * 100, series["broken_fraction"] * 100, color="0.3", lw=1.2, ls="--",
                  label="links broken (% of the initial)")
        if "broken_in_shear_fraction" in series:
            twin.plot(ez * 100, series["broken_in_shear_fraction"] * 100, color="0.6", lw=1.2, ls=":",
                      label="of them in shear")
        twin.set_ylabel("links broken (%)")
        twin.set_ylim(0, 100)
        twin.legend(fontsize=9, loc="lower right")
    save(fig, path)


def plot_uniaxial(out, series, summary, name, plots_dir, made):
    """The plots of a uniaxial (compression) or tension run."""
    attempt(lambda p: plot_stress_strain(series, summary, name, p), plots_dir, "stress_strain.png", made)
    attempt(lambda p: plot_lateral_strain(series, summary, name, p), plots_dir, "lateral_strain.png", made)


def plot_hydrostatic_run(out, series, summary, name, plots_dir, made):
    """The plots of a hydrostatic run."""
    attempt(lambda p: plot_hydrostatic(series, summary, name, p), plots_dir,
            "mean_stress_volumetric_strain.png", made)


def plot_oedometric_run(out, series, summary, name, plots_dir, made):
    """The plots of an oedometric run."""
    attempt(lambda p: plot_oedometric(series, summary, name, p), plots_dir, "stress_axial_strain.png", made)
