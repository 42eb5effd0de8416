"""The Simulation against the command line: the same scene and seed give the
same state bit for bit; the views alias the state; the setters validate."""
import csv
import gc

import numpy as np
import pytest

import particlebox as pb


def read_final_state(path):
    """final_state.csv (%.17g: every double exact) as arrays by column, rows in id order."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def in_id_order(sim):
    order = np.argsort(sim.ids, kind="stable")
    return order


@pytest.mark.parametrize("scene,overrides", [
    ("friction", {"run.t_max": 3.0, "particles.seed": 7}),
    # stops at Ubar = 0.2 (run.stop_at_ubar), as the command line does
    ("friction", {"collision.restitution": 0.5, "collision.friction": 0.0, "particles.seed": 3}),
    # open boundaries: N changes while it runs
    ("silo", {"run.t_max": 0.3}),
])
def test_same_final_state_as_particlebox_run(cli, tmp_path, scene, overrides):
    args = ["run", scene, "--out", tmp_path / "cli", "--quiet", "--threads", "1"]
    for k, v in overrides.items():
        args += ["--set", pb.override_text(k, v)]
    cli(*args)
    want = read_final_state(tmp_path / "cli" / "final_state.csv")

    sim = pb.Simulation(pb.load_scene(scene, overrides), threads=2)  # any thread count: same bits
    sim.run()
    o = in_id_order(sim)
    got = {"id": sim.ids[o], "x": sim.positions[o, 0], "y": sim.positions[o, 1], "vx": sim.velocities[o, 0],
           "vy": sim.velocities[o, 1], "angle": sim.angles[o], "omega": sim.omega[o], "radius": sim.radii[o],
           "mass": sim.masses[o]}
    for k in want:
        # exact: %.17g round-trips every double, so equal text means equal bits
        np.testing.assert_array_equal(got[k], want[k], err_msg=f"column {k}")


def test_pb_run_writes_the_cli_run_directory(cli, tmp_path):
    cli("run", "friction", "--out", tmp_path / "cli", "--quiet", "--tmax", "2", "--seed", "5")
    summary = pb.run("friction", out=tmp_path / "py", overrides={"run.t_max": 2, "particles.seed": 5})
    for name in ["final_state.csv", "timeseries.csv", "scene.toml"]:
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name
    assert summary["complete"] is True
    assert summary["t_end"] == pytest.approx(2.0, abs=1e-9)
    # a second run into the same directory needs force, as --force
    with pytest.raises(pb.SceneError, match="is not empty"):
        pb.run("friction", out=tmp_path / "py", overrides={"run.t_max": 2})


def test_scene_errors_are_the_cli_lines(cli):
    r = cli("run", "friction", "--set", "collision.restitution=1.5", "--out", "/nonexistent/x", check=False)
    assert r.returncode == 2
    with pytest.raises(pb.SceneError) as e:
        pb.load_scene("friction", {"collision.restitution": 1.5})
    assert isinstance(e.value, ValueError)
    assert r.stderr.strip() == f"particlebox: {e.value}"
    with pytest.raises(pb.SceneError) as e:
        pb.Simulation("no-such-scene")
    r = cli("run", "no-such-scene", check=False)
    assert r.stderr.strip() == f"particlebox: {e.value}"
    with pytest.raises(pb.SceneError, match="collision.restitutio"):  # unknown key: the CLI's suggestion
        pb.load_scene("friction", {"collision.restitutio": 0.5})


def test_overrides_take_python_values():
    s = pb.load_scene("friction", {"forces.gravity": [0.0, -9.81], "collision.restitution": np.float64(0.25),
                                   "particles.count": 10, "fluid.preset": "water"})
    toml = s.to_toml()
    assert "restitution = 0.25" in toml
    assert "preset = \"water\"" in toml
    assert pb.Simulation(s).count == 10


def test_views_alias_the_live_state():
    sim = pb.Simulation("friction")
    p, v, w = sim.positions, sim.velocities, sim.omega
    assert p.shape == (35, 2) and p.dtype == np.float64 and v.shape == (35, 2) and w.shape == (35,)
    assert sim.ids.dtype == np.int32 and sim.groups.dtype == np.int32
    assert not any(a.flags.writeable for a in (p, v, w, sim.radii, sim.masses, sim.ids, sim.groups))
    with pytest.raises(ValueError):
        p[0, 0] = 1.0
    before = p.copy()
    address = p.__array_interface__["data"][0]
    sim.step(50)
    # the same memory, now holding the new state: no copy was made
    assert sim.positions.__array_interface__["data"][0] == address
    assert np.shares_memory(p, sim.positions)
    assert not np.array_equal(p, before)  # moving particles: 50 steps changed them
    np.testing.assert_array_equal(p, sim.positions)
    assert p.flags.c_contiguous and p.strides == (16, 8)


def test_views_outlive_the_simulation():
    sim = pb.Simulation("friction")
    sim.step(10)
    p = sim.positions
    snapshot = p.copy()
    del sim
    gc.collect()
    for _ in range(5):  # churn the allocator: freed memory would be reused
        pb.Simulation("friction").step(10)
    np.testing.assert_array_equal(p, snapshot)


def test_views_stay_valid_when_n_changes():
    sim = pb.Simulation("silo")
    p = sim.positions
    n0 = sim.count
    snapshot = p.copy()
    while sim.count == n0:  # the inlet adds grains
        sim.step(20)
    gc.collect()
    # the old view keeps the storage it was taken from: a snapshot, never freed memory
    assert p.shape == (n0, 2)
    np.testing.assert_array_equal(p, snapshot)
    q = sim.positions
    assert q.shape == (sim.count, 2)
    assert not np.shares_memory(p, q)
    del p, q
    gc.collect()
    sim.step(20)
    assert sim.positions.shape == (sim.count, 2)


def test_setters_change_the_state_and_validate():
    sim = pb.Simulation("friction")
    v = sim.velocities
    new = np.tile([0.05, -0.02], (35, 1))
    sim.set_velocities(new)
    np.testing.assert_array_equal(v, new)  # the view sees it
    assert sim.u_initial == pytest.approx(np.hypot(0.05, 0.02))  # at step 0: the new U(0)
    sim.set_omega(np.zeros(35))
    assert not sim.omega.any()
    x = sim.positions.copy()
    x[0] = [0.4, 0.4]
    sim.set_positions(x)
    assert tuple(sim.positions[0]) == (0.4, 0.4)

    with pytest.raises(ValueError, match=r"set_velocities: expected shape \(35, 2\).*got \(34, 2\)"):
        sim.set_velocities(np.zeros((34, 2)))
    with pytest.raises(ValueError, match=r"expected shape \(35, 2\).*got \(70,\)"):
        sim.set_velocities(np.zeros(70))
    bad = np.zeros((35, 2))
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match="row 3 is not finite"):
        sim.set_velocities(bad)
    with pytest.raises(TypeError, match="expected numbers"):
        sim.set_velocities(np.full((35, 2), "a"))
    outside = x.copy()
    outside[5] = [0.9, 0.1]  # the box is 0.8 m wide
    with pytest.raises(ValueError, match="set_positions: row 5 .* outside the box"):
        sim.set_positions(outside)
    with pytest.raises(ValueError, match=r"set_omega: expected shape \(35,\)"):
        sim.set_omega(np.zeros((35, 1)))
    # nothing of a rejected array was applied
    np.testing.assert_array_equal(sim.velocities, new)
    with pytest.raises(ValueError):
        sim.step(-1)


def test_radius_and_mass_setters_keep_mass_inertia_and_density_consistent():
    sim = pb.Simulation("friction")
    r, m = sim.radii, sim.masses
    r0, m0 = r.copy(), m.copy()
    sim.set_radii(2.0 * r0)
    np.testing.assert_array_equal(r, 2.0 * r0)  # the views see it
    np.testing.assert_allclose(m, 8.0 * m0, rtol=1e-15)  # same density: m ~ r^3
    sim.set_masses(m0)
    np.testing.assert_array_equal(m, m0)
    sim.step(50)  # a valid state to step from
    assert np.isfinite(sim.positions).all()
    with pytest.raises(ValueError, match=r"set_radii: row 2 \(-0.010000\) is out of range"):
        bad = r.copy()
        bad[2] = -0.01
        sim.set_radii(bad)
    with pytest.raises(ValueError, match="set_radii: row 0 .*half the box"):
        sim.set_radii(np.full(35, 10.0))
    with pytest.raises(ValueError, match="set_masses: row 4 .* accepted m > 0"):
        bad = m.copy()
        bad[4] = 0.0
        sim.set_masses(bad)
    np.testing.assert_array_equal(m, m0)  # nothing of a rejected array was applied


def test_metrics_follow_the_state():
    sim = pb.Simulation(pb.load_scene("friction", {"collision.restitution": 0.5, "collision.friction": 0.0}))
    v, m = sim.velocities, sim.masses
    assert sim.ubar == 1.0 and sim.tau is None and sim.time == 0.0
    sim.run(t=1.0)
    assert sim.time == pytest.approx(1.0, abs=1e-9) and sim.steps == 10000
    speeds = np.hypot(v[:, 0], v[:, 1])
    assert sim.ubar == pytest.approx(speeds.mean() / sim.u_initial, rel=1e-12)
    ke = 0.5 * np.sum(m * (v ** 2).sum(axis=1))
    assert sim.kinetic_energy >= ke  # plus the rotational part
    row = sim.sample()
    assert row["t"] == sim.time and row["n"] == 35 and row["ubar"] == pytest.approx(sim.ubar, rel=1e-12)
    sim.run()  # to Ubar = 0.2 (stop_at_ubar)
    assert sim.tau is not None and sim.ubar <= 0.2 < 1.0
    assert sim.counters["collisions"] > 0


def test_docstrings_cover_every_method():
    public = [n for n in dir(pb.Simulation) if not n.startswith("_")]
    assert {"step", "run", "positions", "set_velocities", "render"} <= set(public)
    for name in public:
        doc = getattr(pb.Simulation, name).__doc__
        assert doc and len(doc.strip()) > 10, f"Simulation.{name} has no docstring"
    for f in (pb.load_scene, pb.run, pb.sweep, pb.tradeoff):
        assert f.__doc__ and len(f.__doc__) > 50


def test_groups_view_the_populations_of_a_mixture():
    # brazil-nut: no [particles] of its own, one intruder ([[group]] 1) and 300 bed grains ([[group]] 2)
    sim = pb.Simulation("brazil-nut")
    g = sim.groups
    assert g.dtype == np.int32 and g.shape == (sim.count,)
    assert (g == 1).sum() == 1 and (g == 2).sum() == 300 and (g == 0).sum() == 0
    # the intruder is the big one
    assert sim.radii[g == 1][0] > sim.radii[g == 2].max()
    # a view, like the other state arrays: it follows the particles as they are reordered
    sim.step(200)
    assert (sim.groups == 1).sum() == 1
