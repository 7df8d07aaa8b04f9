"""demcrete.Scenario, demcrete.keys and demcrete.InputError: the CLI's checks and its one-line errors."""
import pytest

import demcrete


def test_load_default_and_properties(source):
    sc = demcrete.Scenario.load(str(source / "tests/data/bonded-block.toml"))
    assert (sc.type, sc.name) == ("free", "block")
    assert sc.file.endswith("bonded-block.toml")
    d = demcrete.Scenario.default()
    assert d.type == "impact" and d.name == "impact-reference" and d.file == "<embedded:impact-reference>"


def test_set_values_become_the_cli_overrides(source):
    sc = demcrete.Scenario.default(set={"missile.velocity_m_s": 200.0, "simulation.steps": 7,
                                        "concrete.contact_hardening": False, "simulation.gravity": [0, 0, -9.81]})
    assert sc.sets == ["missile.velocity_m_s=200.0", "simulation.steps=7", "concrete.contact_hardening=false",
                       "simulation.gravity=[0, 0, -9.81]"]
    p = sc.parameters
    assert float(p["missile.velocity_m_s"]) == 200.0
    assert p["simulation.steps"] == "7"
    # A float keeps every bit through its text.
    v = 0.1 + 0.2
    assert float(demcrete.Scenario.default(set={"missile.velocity_m_s": v}).parameters["missile.velocity_m_s"]) == v


def test_keys_is_the_cli_list(cli):
    assert demcrete.keys() == cli("run", "--keys").stdout


def test_unknown_key_in_set(cli, source):
    block = str(source / "tests/data/bonded-block.toml")
    with pytest.raises(demcrete.InputError) as e:
        demcrete.Scenario.load(block, set={"simulation.nonsense": 1})
    assert (e.value.file, e.value.line, e.value.key) == ("--set", None, "simulation.nonsense")
    printed = cli("run", "--check", block, "--set", "simulation.nonsense=1", check=False)
    assert printed.returncode == 2 and str(e.value) == printed.stderr.strip()


def test_bad_value_in_set_and_in_file(cli, tmp_path):
    with pytest.raises(demcrete.InputError) as e:
        demcrete.Scenario.default(set={"missile.velocity_m_s": "fast"})
    assert (e.value.file, e.value.key) == ("--set", "missile.velocity_m_s")
    bad = tmp_path / "bad.toml"
    bad.write_text('[simulation]\ntype = "free"\nsteps = -3\n[particles]\nfcc_block_m = [0.02, 0.02, 0.02]\n'
                   'fcc_radius_m = 0.005\n')
    with pytest.raises(demcrete.InputError) as e:
        demcrete.Scenario.load(str(bad))
    assert (e.value.file, e.value.line, e.value.key) == (str(bad), 3, "simulation.steps")
    assert str(e.value) == cli("run", "--check", bad, check=False).stderr.strip()
    assert isinstance(e.value, ValueError)


def test_missing_file_and_bad_set_types():
    with pytest.raises(demcrete.InputError) as e:
        demcrete.Scenario.load("/nonexistent/scenario.toml")
    assert e.value.file == "/nonexistent/scenario.toml"
    with pytest.raises(TypeError):
        demcrete.Scenario.default(set={"missile.velocity_m_s": object()})
    with pytest.raises(TypeError):
        demcrete.Scenario.default(set=["missile.velocity_m_s=1"])
