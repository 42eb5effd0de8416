"""pb.sweep and pb.tradeoff against the command line's tables."""
import csv
import math

import pytest

import particlebox as pb

SWEEP = dict(vary={"collision.restitution": [0.4, 0.6]}, seeds=2, overrides={"collision.friction": 0.0})


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def test_sweep_records_match_the_cli_tables(cli, tmp_path):
    cli("sweep", "friction", "--vary", "collision.restitution=0.4,0.6", "--seeds", 2, "--set",
        "collision.friction=0", "--jobs", 2, "--out", tmp_path / "cli", "--quiet")
    rows = pb.sweep("friction", jobs=2, **SWEEP)
    runs = read_csv(tmp_path / "cli" / "runs.csv")
    assert [r["run"] for r in rows] == [r["run"] for r in runs]
    for mine, theirs in zip(rows, runs):
        assert mine["seed"] == int(theirs["seed"])
        assert mine["collision.restitution"] == float(theirs["collision.restitution"])
        assert mine["complete"] and theirs["complete"] == "1"
        # runs.csv has tau to 9 significant digits (%.9g): the same number printed
        assert f"{mine['tau']:.9g}" == theirs["tau"]
        assert mine["steps"] == int(theirs["steps"])
    # tau.csv: the mean over the seeds of each combination
    for combo in read_csv(tmp_path / "cli" / "tau.csv"):
        e = float(combo["collision.restitution"])
        taus = [r["tau"] for r in rows if r["collision.restitution"] == e and r["tau"] is not None]
        assert len(taus) == int(combo["n"])
        assert f"{math.fsum(taus) / len(taus):.9g}" == combo["tau_mean"]


def test_sweep_into_a_directory_writes_the_cli_tables(cli, tmp_path):
    cli("sweep", "friction", "--vary", "collision.restitution=0.4,0.6", "--seeds", 2, "--set",
        "collision.friction=0", "--jobs", 2, "--out", tmp_path / "cli", "--quiet")
    pb.sweep("friction", jobs=2, out=tmp_path / "py", **SWEEP)
    assert (tmp_path / "py" / "tau.csv").read_bytes() == (tmp_path / "cli" / "tau.csv").read_bytes()
    for run in ["c01_s01", "c02_s02"]:
        a = (tmp_path / "py" / "runs" / run / "final_state.csv").read_bytes()
        assert a == (tmp_path / "cli" / "runs" / run / "final_state.csv").read_bytes()


def test_sweep_rejects_bad_specs_with_the_cli_message(cli):
    r = cli("sweep", "friction", "--vary", "collision.restitution=0.4,1.6", check=False)
    assert r.returncode == 2
    with pytest.raises(pb.SceneError) as e:
        pb.sweep("friction", vary={"collision.restitution": [0.4, 1.6]})
    assert r.stderr.strip() == f"particlebox: {e.value}"


def test_tradeoff_rows():
    rows = pb.tradeoff("friction", {"collision.friction": 0.0, "collision.restitution": 0.4}, seeds=2,
                       dts=[4e-4, 1e-4], methods=["symplectic-euler"], iterations=[10], reference_seeds=2, jobs=2)
    settings = [r for r in rows if not r["reference"]]
    refs = [r for r in rows if r["reference"]]
    assert [r["dt"] for r in settings] == [4e-4, 1e-4]
    assert refs and refs[0]["method"] == "event-driven"  # frictionless: the exact stepper is the reference
    assert all(r["runs_ok"] == 2 for r in settings)
    # every setting reached tau in every run: its error against the reference is a number
    assert all(r["tau_err"] is not None and math.isfinite(r["tau_err"]) for r in settings)
    assert all("recommended" in r for r in rows)
