"""The examples in examples/python run, on short durations, and write what they say."""
import os
import subprocess
import sys


def test_velocity_study(source, tmp_path):
    figure = tmp_path / "study.png"
    done = subprocess.run([sys.executable, str(source / "examples/python/velocity_study.py"), "1e-4", str(figure)],
                          capture_output=True, text=True, env=dict(os.environ), timeout=120)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert [line.split()[0] for line in lines[:3]] == ["100", "150", "200"]
    # A faster missile of the same mass goes deeper in the same time.
    depths = [float(line.split()[4]) for line in lines[:3]]
    assert depths[0] < depths[1] < depths[2]
    assert figure.stat().st_size > 0


def test_uniaxial_live(source, tmp_path):
    figure = tmp_path / "live.png"
    done = subprocess.run([sys.executable, str(source / "examples/python/uniaxial_live.py"), "1.5e-4", str(figure)],
                          capture_output=True, text=True, env=dict(os.environ), timeout=300)
    assert done.returncode == 0, done.stderr
    words = done.stdout.splitlines()[0].split()
    points, strain_pct, stress_mpa = int(words[1]), float(words[3]), float(words[6])
    slope_gpa = float(words[-2])
    # One point per 50 steps up to the strain asked for, in compression.
    assert points > 10 and abs(strain_pct - 0.015) < 0.001 and stress_mpa > 0
    # Far below f_c the cylinder is elastic: the curve's slope is a concrete's Young's
    # modulus (tens of GPa), and the stress is about that modulus times the strain.
    assert 15 < slope_gpa < 60
    assert 0.7 < stress_mpa / (slope_gpa * 10 * strain_pct) < 1.5
    assert figure.stat().st_size > 0
