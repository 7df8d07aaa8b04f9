"""demcrete.law_history: the numbers `demcrete law` prints, row for row."""
import numpy as np
import pytest

import demcrete


def history():
    # Compression into hardening, back through unloading, then pulled to rupture, with shear and rotation.
    u = np.concatenate([np.linspace(0, -4e-5, 40), np.linspace(-4e-5, 2e-5, 60)])
    s = np.linspace(0, 1e-5, u.size)
    theta = np.linspace(0, 1e-3, u.size)
    return u, s, theta


@pytest.mark.parametrize("sets", [{}, {"link.material": "steel"}, {"concrete.young_pa": 30e9,
                                                                    "link.r1_m": 0.004}])
def test_same_numbers_as_the_cli(cli, tmp_path, sets):
    u, s, theta = history()
    csv = tmp_path / "history.csv"
    csv.write_text("u_m,s_m,theta_rad\n" + "".join(f"{a!r},{b!r},{c!r}\n" for a, b, c in zip(u, s, theta)))
    args = ["law", "--history", csv]
    for key, value in sets.items():
        args += ["--set", f"{key}={value}"]
    rows = [line.split(",") for line in cli(*args).stdout.splitlines()[1:]]
    got = demcrete.law_history(u, s, theta, set=sets)
    assert set(got) == {"u_m", "F_n", "F_s", "M", "state"}
    for k, name in enumerate(["u_m", "F_n", "F_s", "M"]):
        assert got[name].dtype == np.float64
        assert np.array_equal(got[name], np.array([float(r[k]) for r in rows])), name
    names = [demcrete.LinkState(int(c)).name for c in got["state"]]
    assert names == [r[4] for r in rows]


def test_bad_histories_and_sets():
    with pytest.raises(demcrete.InputError) as e:
        demcrete.law_history([0.0, 1e-6], [0.0], [0.0, 0.0])
    assert e.value.key == "s_m"
    with pytest.raises(demcrete.InputError):
        demcrete.law_history([np.nan], [0.0], [0.0])
    with pytest.raises(demcrete.InputError):
        demcrete.law_history([], [], [])
    with pytest.raises(demcrete.InputError) as e:
        demcrete.law_history([0.0], [0.0], [0.0], set={"missile.mass_kg": 1.0})
    assert e.value.key == "missile.mass_kg" and e.value.file == "--set"
