"""The unconfined compression of examples/uniaxial.toml with its stress-strain curve
drawn while it runs, from a callback (docs/python.md): an interactive matplotlib window
when there is one, the figure file redrawn as the test goes otherwise.

    PYTHONPATH=build/python python3 examples/python/uniaxial_live.py [MAX_STRAIN] [FIGURE.png]
"""
import pathlib
import sys

import matplotlib
import matplotlib.pyplot as plt

import demcrete

every = 50  # steps between two points of the curve (and two rows of series.csv)
cylinder = pathlib.Path(__file__).resolve().parents[2] / "examples/uniaxial.toml"
max_strain = float(sys.argv[1]) if len(sys.argv) > 1 else 0.008
figure = sys.argv[2] if len(sys.argv) > 2 else "uniaxial_live.png"
sc = demcrete.Scenario.load(str(cylinder), set={"specimen.max_strain": max_strain, "simulation.vtk_every": -1,
                                                "simulation.series_every": every})
sim = demcrete.Simulation(sc)
fig, ax = plt.subplots()
curve, = ax.plot([], [], "-")
ax.set(xlabel="axial strain (%)", ylabel="axial stress (MPa)", title=cylinder.stem)
interactive = matplotlib.get_backend().lower() not in ("agg", "pdf", "svg", "ps", "cairo", "template")
strain, stress = [], []


def draw(s):
    row = s.series()  # the row just written to series.csv
    strain.append(100 * row["axial_strain"])
    stress.append(row["axial_stress_pa"] / 1e6)
    curve.set_data(strain, stress)
    ax.relim()
    ax.autoscale_view()
    if interactive:
        plt.pause(0.001)
    elif len(strain) % 20 == 0:
        fig.savefig(figure, dpi=100)  # follow it with an image viewer that reloads


sim.run(every=every, callback=draw)
fig.savefig(figure, dpi=100)
summary = sim.summary()
half = len(strain) // 2  # the slope of the curve's upper half, by least squares
n, sx, sy = len(strain) - half, sum(strain[half:]), sum(stress[half:])
sxx, sxy = sum(x * x for x in strain[half:]), sum(x * y for x, y in zip(strain[half:], stress[half:]))
slope_gpa = (n * sxy - sx * sy) / (n * sxx - sx * sx) / 10.0  # MPa per % to GPa
print(f"points {len(strain)}  strain {strain[-1]:.4f} %  stress {stress[-1]:.3f} MPa  "
      f"peak {summary['peak_stress_pa'] / 1e6:.3f} MPa  slope of the upper half {slope_gpa:.2f} GPa")
print(f"plot: {figure}")
