"""demcrete.Simulation: the CLI's bits, NumPy views of the engine's arrays, and no crash from any call order."""
import os

import numpy as np
import pytest

import demcrete

STEPS = 600  # of the bonded block's 4,000: links into hardening and contacts with the walls
SETS = {"simulation.steps": STEPS, "simulation.vtk_every": -1, "simulation.checkpoint_every_steps": 0}


@pytest.fixture
def block(source):
    return demcrete.Scenario.load(str(source / "tests/data/bonded-block.toml"), set=SETS)


def test_same_bits_as_the_cli(cli, source, block, tmp_path):
    args = ["run", source / "tests/data/bonded-block.toml", "--quiet", "--threads", "1"]
    for key, value in SETS.items():
        args += ["--set", f"{key}={value}"]
    cli(*args, "--out", tmp_path / "cli")
    sim = demcrete.Simulation(block, threads=2)
    # In uneven pieces, with a callback between them: the same steps.
    assert sim.step(7) == 7
    assert sim.run(duration_s=50 * sim.dt_s, every=13, callback=lambda s: False) == 50
    assert sim.run() == STEPS - 57 and sim.done and sim.step_count == STEPS
    summary = sim.write(str(tmp_path / "py"))
    for name in ["final.csv", "series.csv"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert summary["steps"] == STEPS and summary["type"] == "free" and summary["completed"]


def test_views_share_the_engine_memory_and_are_read_only(block):
    sim = demcrete.Simulation(block)
    p = sim.particles
    x = p.position
    assert x.shape == (len(p), 3) and x.dtype == np.float64 and not x.flags.writeable
    assert np.shares_memory(x, sim.particles.position)  # the same memory, not a fresh copy each time
    with pytest.raises(ValueError):
        x[0, 0] = 1.0
    z0 = x[:, 2].copy()
    sim.step(100)
    assert not np.array_equal(x[:, 2], z0)  # live: the view follows the engine
    assert np.all(p.radius == 0.005) and p.mass.shape == (len(p),)
    assert set(np.unique(p.material)) == {0} and p.fixed.dtype == np.uint8
    assert p.velocity.shape == (len(p), 3) and p.damage.shape == (len(p),)
    # Mass from the radius and the concrete's density.
    rho = float(block.parameters["concrete.density_kg_m3"])
    assert p.mass == pytest.approx(rho * 4.0 / 3.0 * np.pi * p.radius ** 3, rel=1e-12)
    links = sim.links
    assert len(links.i) == len(links.j) == len(links.state) == len(links.normal_force_n) == len(links)
    assert np.all(links.i < links.j)
    assert {demcrete.LinkState(int(c)) for c in np.unique(links.state)} <= set(demcrete.LinkState.__members__.values())
    assert sim.missile is None


def test_energies_and_summary(block):
    sim = demcrete.Simulation(block)
    sim.step(50)
    e = sim.energies()
    assert e["t_s"] == sim.t_s and e["step"] == 50
    assert e["kinetic_energy_j"] > 0
    header = open(sim.out + "/series.csv").readline().strip().split(",")
    assert set(e) <= set(header)
    # series(): the last row series.csv has, unrounded, by the same headers.
    row = sim.series()
    assert list(row) == header
    last = open(sim.out + "/series.csv").read().splitlines()[-1].split(",")
    assert [float(v) for v in last] == [float(f"{v:.9g}") for v in row.values()]
    before = sim.wall_s
    assert before > 0.0
    s = sim.summary()
    assert s["steps"] == 50 and s["simulated_time_s"] == sim.t_s
    assert s["wall_s"] >= before
    assert sim.step(10) == 10  # a summary does not end the run


def test_bad_call_orders_do_not_crash(block, tmp_path):
    sim = demcrete.Simulation(block, out=str(tmp_path / "run"))
    assert sim.step(0) == 0
    with pytest.raises(ValueError):
        sim.step(-1)
    with pytest.raises(ValueError):
        sim.run(every=0)
    x = sim.particles.position
    sim.summary()
    assert sim.step(10 * STEPS) == STEPS  # no further than the run's end
    assert sim.step(5) == 0 and sim.run() == 0 and sim.done
    assert np.isfinite(x).all() and x.shape[1] == 3  # a view taken early is still the engine's memory
    sim.write()
    with pytest.raises(demcrete.InputError) as e:
        sim.write(str(tmp_path / "run"))  # not empty
    assert e.value.key == "out"
    with pytest.raises(demcrete.InputError):
        demcrete.Simulation(block, out=str(tmp_path / "run"))
    with pytest.raises(ValueError):
        demcrete.Simulation(block, threads=0)
    stop = demcrete.Simulation(block)
    assert stop.run(every=20, callback=lambda s: s.step_count >= 40) == 40


def test_a_checkpoint_continues_to_the_same_bits(block, tmp_path):
    import shutil
    whole = demcrete.Simulation(block, threads=1, out=str(tmp_path / "whole"))
    assert whole.step(233) == 233
    path = whole.save_checkpoint()
    assert path.startswith(whole.out) and path.endswith(".h5")
    shutil.copytree(whole.out, tmp_path / "kept")  # the folder as it was at the checkpoint
    assert whole.step(17) == 17
    saved = whole.save_checkpoint(str(tmp_path / "saved"))  # the same, copied by the module
    assert saved.startswith(str(tmp_path / "saved")) and os.path.isfile(saved)
    with pytest.raises(demcrete.InputError):
        whole.save_checkpoint(str(tmp_path / "saved"))  # not empty now: nothing overwritten
    whole.run()
    whole.write()
    # Continued from the copy, on another thread count: the same rows and final state.
    again = demcrete.Simulation.load_checkpoint(str(tmp_path / "kept"), threads=2)
    assert again.step_count == 233 and again.steps_left == STEPS - 233
    again.run()
    again.write()
    for name in ["final.csv", "series.csv"]:
        assert (tmp_path / "kept" / name).read_bytes() == (tmp_path / "whole" / name).read_bytes(), name
    later = demcrete.Simulation.load_checkpoint(saved, threads=1)
    assert later.step_count == 250
    later.run()
    later.write()
    for name in ["final.csv", "series.csv"]:
        assert (tmp_path / "saved" / name).read_bytes() == (tmp_path / "whole" / name).read_bytes(), name
    with pytest.raises(demcrete.InputError):
        demcrete.Simulation.load_checkpoint(str(tmp_path / "no-such-folder"))
