"""Shared fixtures: the module, the CLI binary and the source folder (set by ctest)."""
import os
import pathlib
import subprocess

import pytest

SOURCE = pathlib.Path(os.environ.get("DEMCRETE_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BINARY = os.environ.get("DEMCRETE_BINARY", str(SOURCE / "build" / "app" / "demcrete"))


@pytest.fixture(scope="session")
def source():
    return SOURCE


@pytest.fixture(scope="session")
def cli():
    """Runs the demcrete binary with a list of arguments (no shell); returns the CompletedProcess."""
    if not os.path.exists(BINARY):
        pytest.skip(f"no demcrete binary at {BINARY}")

    def run(*args, cwd=None, check=True):
        done = subprocess.run([BINARY, *map(str, args)], capture_output=True, text=True, cwd=cwd,
                              env={**os.environ, "DEMCRETE_TOOLS": "/nonexistent"})
        if check and done.returncode != 0:
            raise AssertionError(f"demcrete {args} exited {done.returncode}: {done.stderr}")
        return done

    return run
