"""Three impacts at different velocities on a small slab, the penetration of each (docs/python.md).

    PYTHONPATH=build/python python3 examples/python/velocity_study.py [DURATION_S]
"""
import pathlib
import sys

import demcrete

slab = pathlib.Path(__file__).resolve().parents[2] / "tests/data/small-impact.toml"
duration = float(sys.argv[1]) if len(sys.argv) > 1 else 4e-4
for velocity in (100.0, 150.0, 200.0):
    sc = demcrete.Scenario.load(str(slab), set={"missile.velocity_m_s": velocity, "simulation.duration_s": duration,
                                                "simulation.vtk_every": -1})
    sim = demcrete.Simulation(sc)
    sim.run()
    s = sim.summary()
    print(f"{velocity:5.0f} m/s: max penetration {1e3 * s['max_penetration_m']:.2f} mm at "
          f"{1e3 * s['time_of_max_penetration_s']:.3f} ms, missile at {s['missile_final_velocity_m_s']:.1f} m/s")
