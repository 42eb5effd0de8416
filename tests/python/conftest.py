"""Shared set-up of the Python tests: the particlebox binary (PARTICLEBOX_BIN,
set by ctest) for comparisons with the command line, and the checkout."""
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(os.environ.get("PARTICLEBOX_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def _binary():
    b = os.environ.get("PARTICLEBOX_BIN")
    if b:
        return pathlib.Path(b)
    return ROOT / "build" / "app" / "particlebox"


@pytest.fixture(scope="session")
def cli():
    """Runs `particlebox ARGS...`; returns the CompletedProcess."""
    exe = _binary()
    assert exe.exists(), f"particlebox binary not found at {exe} (set PARTICLEBOX_BIN)"

    def run(*args, check=True):
        r = subprocess.run([str(exe), *map(str, args)], capture_output=True, text=True)
        if check:
            assert r.returncode == 0, f"particlebox {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}"
        return r

    return run


@pytest.fixture(scope="session")
def root():
    return ROOT


def python_env():
    """The environment for a child Python that imports particlebox as this one does."""
    env = dict(os.environ)
    import particlebox
    pkg_parent = str(pathlib.Path(particlebox.__file__).resolve().parents[1])
    env["PYTHONPATH"] = pkg_parent + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env

