"""Three impacts at different velocities on a small slab: the penetration of each against
time on one figure, and its maximum printed (docs/python.md).

    PYTHONPATH=build/python python3 examples/python/velocity_study.py [DURATION_S] [FIGURE.png]
"""
import pathlib
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import demcrete

slab = pathlib.Path(__file__).resolve().parents[2] / "tests/data/small-impact.toml"
duration = float(sys.argv[1]) if len(sys.argv) > 1 else 4e-4
figure = sys.argv[2] if len(sys.argv) > 2 else "velocity_study.png"
fig, ax = plt.subplots()
for velocity in (100.0, 150.0, 200.0):
    sc = demcrete.Scenario.load(str(slab), set={"missile.velocity_m_s": velocity, "simulation.duration_s": duration,
                                                "simulation.vtk_every": -1})
    sim = demcrete.Simulation(sc)
    z0, t, depth = sim.missile.position_m[2], [], []  # the missile moves along -z
    sim.run(every=10, callback=lambda s: t.append(1e3 * s.t_s) or depth.append(1e3 * (z0 - s.missile.position_m[2])))
    ax.plot(t, depth, label=f"{velocity:.0f} m/s")
    print(f"{velocity:5.0f} m/s: max penetration {1e3 * sim.summary()['max_penetration_m']:.2f} mm")
ax.set(xlabel="time (ms)", ylabel="missile displacement into the slab (mm)", title=slab.stem)
ax.legend()
fig.savefig(figure, dpi=100)
print(f"plot: {figure}")
