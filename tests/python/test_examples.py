"""The examples in examples/, each in its short version (--short), so they never rot."""
import pathlib
import subprocess
import sys

import pytest

from conftest import ROOT, python_env

pytest.importorskip("matplotlib")
pytest.importorskip("pandas")

EXAMPLES = {
    "tau_study.py": ["tau_vs_e.png", "runs.csv"],
    "central_force.py": ["trap.png", "trap_frame.png"],
    "silo_discharge.py": ["silo.png", "silo_frame.png"],
}


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_example_runs(name, tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "examples" / name), "--short", "--out", str(tmp_path)],
                       capture_output=True, text=True, env=python_env(), cwd=tmp_path, timeout=600)
    assert r.returncode == 0, r.stdout + r.stderr
    for f in EXAMPLES[name]:
        p = pathlib.Path(tmp_path) / f
        assert p.exists(), f
        if f.endswith(".png"):
            assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and p.stat().st_size > 5000, f  # not blank
        else:
            assert len(p.read_text().splitlines()) > 1, f  # a header and rows
