"""demcrete.formula: the dicts `demcrete formula` prints, and SPEC 8's check values."""
import json

import pytest

import demcrete


def test_fullard_spec8_check_value():
    # SPEC 8: V_p = 90 m/s for 317 kg, d = 0.2 m, H0 = 0.8 m, plain concrete.
    r = demcrete.formula.fullard(mass_kg=317.0, diameter_m=0.2, thickness_m=0.8)
    assert r["ballistic_limit_m_s"] == pytest.approx(90.0, abs=0.1)
    with_v = demcrete.formula.fullard(mass_kg=317.0, diameter_m=0.2, thickness_m=0.8, velocity_m_s=90.0)
    assert with_v["mass_at_ballistic_limit_kg"] == pytest.approx(317.0, abs=0.5)


def test_li_chen_spec8_check_value():
    # SPEC 8: x/d = 0.46 for 100 kg at 90 m/s, d = 0.2 m, f_c 40 MPa, a flat nose.
    r = demcrete.formula.li_chen(mass_kg=100.0, velocity_m_s=90.0, diameter_m=0.2)
    assert r["x_over_d"] == pytest.approx(0.46, abs=0.005)
    assert r["x_m"] == pytest.approx(0.2 * r["x_over_d"], rel=1e-12)


@pytest.mark.parametrize("kwargs,args", [
    (dict(mass_kg=100.0, velocity_m_s=90.0, diameter_m=0.2), []),
    (dict(mass_kg=34.5, velocity_m_s=151.0, diameter_m=0.2, fc_pa=35e6, density_kg_m3=2300.0, nose="ogive",
          crh=2.5), ["--fc_pa", "35e6", "--density_kg_m3", "2300", "--nose", "ogive", "--crh", "2.5"]),
    (dict(mass_kg=10.0, velocity_m_s=300.0, diameter_m=0.05, nose="hemispherical", nose_length_m=0.03),
     ["--nose", "hemispherical", "--nose_length_m", "0.03"]),
])
def test_li_chen_equals_cli(cli, kwargs, args):
    base = ["--mass_kg", kwargs["mass_kg"], "--velocity_m_s", kwargs["velocity_m_s"], "--diameter_m",
            kwargs["diameter_m"]]
    printed = json.loads(cli("formula", "li-chen", *base, *args).stdout)
    got = demcrete.formula.li_chen(**kwargs)
    assert list(got) == list(printed)  # the same keys in the same order
    assert got == printed


@pytest.mark.parametrize("velocity", [None, 120.0])
def test_fullard_equals_cli(cli, velocity):
    args = ["--mass_kg", "34.5", "--diameter_m", "0.2", "--thickness_m", "0.208", "--reinforcement_pct", "0.42"]
    if velocity is not None:
        args += ["--velocity_m_s", velocity]
    printed = json.loads(cli("formula", "fullard", *args).stdout)
    got = demcrete.formula.fullard(mass_kg=34.5, diameter_m=0.2, thickness_m=0.208, reinforcement_pct=0.42,
                                   velocity_m_s=velocity)
    assert list(got) == list(printed)
    assert got == printed


def test_bad_input_is_input_error_with_the_cli_line(cli):
    with pytest.raises(demcrete.InputError) as e:
        demcrete.formula.li_chen(mass_kg=-1.0, velocity_m_s=90.0, diameter_m=0.2)
    line = cli("formula", "li-chen", "--mass_kg", "-1", "--velocity_m_s", "90", "--diameter_m", "0.2",
               check=False).stderr.strip()
    assert str(e.value) == line
    assert e.value.key == "mass_kg" and e.value.line is None
    with pytest.raises(demcrete.InputError) as e:
        demcrete.formula.li_chen(mass_kg=1.0, velocity_m_s=90.0, diameter_m=0.2, nose="pointy")
    assert e.value.key == "nose"
    with pytest.raises(demcrete.InputError):
        demcrete.formula.li_chen(mass_kg=1.0, velocity_m_s=90.0, diameter_m=0.2, crh=3.0)  # not an ogive
    with pytest.raises(TypeError):
        demcrete.formula.fullard(mass_kg=1.0, diameter_m=0.2)  # thickness_m is required
