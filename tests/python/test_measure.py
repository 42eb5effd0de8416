"""The measurements of physics.md 11 as NumPy arrays: kT from the velocities,
the ideal-gas pressure, the fields' sums, the speed histogram and the energy
budget's closure, each against what it must equal."""
import math

import numpy as np
import pytest

import particlebox as pb


def test_kT_is_the_fluctuation_energy_per_particle():
    sim = pb.Simulation(pb.load_scene("gas", {"run.t_max": 1.0}))
    sim.step(50)
    v, m = sim.velocities, sim.masses
    u = (m[:, None] * v).sum(axis=0) / m.sum()
    expected = 0.5 * (m * ((v - u) ** 2).sum(axis=1)).sum() / len(m)
    assert sim.kT == pytest.approx(expected, rel=1e-12)


def test_an_ideal_gas_has_P_A_equal_to_N_kT():
    # 50 tiny disks in a 1 m periodic box: no pair meets in 20 steps, so the
    # virial term is zero and P A = N kT to rounding
    scene = pb.load_scene("eos", {"particles.count": 50, "particles.radius": 1e-5, "box.width": 1.0,
                                  "box.height": 1.0, "particles.layout": "random"})
    sim = pb.Simulation(scene)
    assert sim.energy_budget is None  # off unless asked for
    sim.step(20)
    assert sim.counters["collisions"] == 0
    assert sim.pressure == pytest.approx(50 * sim.kT / 1.0, rel=1e-12)
    assert sim.wall_pressure.shape == (4,)
    assert pb.Simulation("gas").pressure is None  # without measure.pressure


def test_fields_sum_to_N_and_the_histogram_holds_every_speed():
    sim = pb.Simulation(pb.load_scene("eos", {"measure.fields": [4, 3]}))
    sim.step(30)
    f = sim.fields()
    assert f["number_density"].shape == (3, 4)
    assert f["collisional"]
    cell_area = f["cell_width"] * f["cell_height"]
    assert (f["number_density"] * cell_area).sum() == pytest.approx(sim.count, rel=1e-12)
    disks = (math.pi * sim.radii ** 2).sum()
    assert (f["area_fraction"] * cell_area).sum() == pytest.approx(disks, rel=1e-12)
    # other cells than the scene's: no collisional part, same sums
    g = sim.fields(7, 5)
    assert not g["collisional"]
    assert (g["number_density"] * g["cell_width"] * g["cell_height"]).sum() == pytest.approx(sim.count, rel=1e-12)
    with pytest.raises(ValueError, match="fields"):
        sim.fields(0, 5)
    h = sim.speed_histogram(bins=25)
    assert h["count"].sum() == sim.count
    width = h["upper"] - h["lower"]
    assert (h["density"] * width).sum() == pytest.approx(1.0, rel=1e-12)
    assert h["kT"] == pytest.approx(sim.kT, rel=1e-15)


def test_the_energy_budget_closes_in_a_vibrated_bed():
    sim = pb.Simulation(pb.load_scene("vibrated-bed", {"measure.energy_budget": True, "particles.count": 100}))
    e0 = sim.kinetic_energy + sim.potential_energy
    sim.run(0.5)  # settled onto the floor, which has worked on them
    b = sim.energy_budget
    scale = abs(sim.kinetic_energy) + abs(sim.potential_energy) + sum(abs(x) for k, x in b.items() if k != "residual")
    assert abs(b["residual"]) <= 1e-9 * scale
    assert b["w_walls"] > 0 and b["d_impacts"] > 0
    change = sim.kinetic_energy + sim.potential_energy - e0
    terms = b["w_walls"] + b["w_fluid"] - b["d_impacts"] - b["d_fluid"] + b["e_numerical"] + b["e_boundary"]
    assert change == pytest.approx(terms, abs=1e-9 * scale)
