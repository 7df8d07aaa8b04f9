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
