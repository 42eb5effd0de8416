// [measure] energy_budget (physics.md 11.3): the terms close the budget,
// ΔKE + ΔPE = w_walls + w_fluid - d_impacts - d_fluid + e_numerical + e_boundary,
// to rounding in every kind of run, and each term against what it must be on
// its own (closed forms, signs, the wall work counted from the impulses).
#include "core/run_loop.hpp"
#include "core/scene.hpp"
#include "core/scene_file.hpp"
#include "core/simulation.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace {

struct BudgetRun {
    std::vector<pb::Sample> samples;
    double scale = 0.0;         // J: the largest |KE| + |PE| + sum |term| of the run
    double worst_residual = 0.0;  // J
    double wall_work = 0.0;     // J: Counters::total_wall_work at the end
};

// Runs a built-in scene to t_max with the budget on and checks nothing yet.
BudgetRun run_budget(const std::string& scene_name, double t_max, std::vector<std::string> overrides = {}) {
    overrides.push_back("measure.energy_budget=true");
    overrides.push_back("run.t_max=" + std::to_string(t_max));
    overrides.push_back("run.stop_at_ubar=0");
    pb::Simulation sim(pb::load_scene(scene_name, overrides));
    BudgetRun out;
    pb::run_simulation(sim, [&](const pb::Sample& s) {
        REQUIRE(s.energy_budget);
        const pb::EnergyBudgetTerms& b = *s.energy_budget;
        const double size = std::abs(s.kinetic.total()) + std::abs(s.potential) + std::abs(b.w_walls) +
                            std::abs(b.w_fluid) + std::abs(b.d_fluid) + std::abs(b.d_impacts) +
                            std::abs(b.e_numerical) + std::abs(b.e_boundary);
        out.scale = std::max(out.scale, size);
        out.worst_residual = std::max(out.worst_residual, std::abs(b.residual));
        out.samples.push_back(s);
    });
    out.wall_work = sim.counters().total_wall_work();
    return out;
}

const pb::EnergyBudgetTerms& last(const BudgetRun& r) { return *r.samples.back().energy_budget; }

// The budget closes to 1e-9 of the run's energy scale: each stage's change is
// summed particle by particle in long double (64-bit mantissa), so over 10^4
// sub-steps the rounding left is of order 10^4 * 1e-19 * N relative; the
// double-precision sums of timeseries.csv's ke and pe are not involved.
void check_closes(const BudgetRun& r) {
    INFO("worst residual " << r.worst_residual << " J of scale " << r.scale << " J");
    CHECK(r.scale > 0.0);
    CHECK(r.worst_residual <= 1e-9 * r.scale);
}

}  // namespace

TEST_CASE("energy budget: off by default, and a run with it on has the same particles bit for bit") {
    pb::Scene plain = pb::load_scene("vibrated-bed", {"run.t_max=0.2", "fluid.preset=\"water\"", "fluid.drag=\"schiller-naumann\""});
    CHECK_FALSE(plain.measure.energy_budget);
    pb::Scene measured = plain;
    measured.measure.energy_budget = true;
    pb::Simulation a(plain), b(measured);
    CHECK(a.energy_budget() == nullptr);
    REQUIRE(b.energy_budget() != nullptr);
    for (int k = 0; k < 200; ++k) {
        a.step();
        b.step();
    }
    CHECK(a.state().position == b.state().position);
    CHECK(a.state().velocity == b.state().velocity);
    CHECK(a.state().omega == b.state().omega);
}

TEST_CASE("energy budget: a vibrated, driven bed in water closes, and each term has its sign") {
    // the vibrating floor, a belt on the left side, friction, e < 1, water
    // with drag, buoyancy and added mass
    const BudgetRun r = run_budget("vibrated-bed", 1.0,
                                   {"box.left.surface_speed=0.2", "fluid.preset=\"water\"",
                                    "fluid.drag=\"schiller-naumann\"", "fluid.buoyancy=true",
                                    "fluid.added_mass=true", "fluid.spin_drag=true", "particles.density=2500"});
    check_closes(r);
    const pb::EnergyBudgetTerms& b = last(r);
    // the walls' work is the one counted from the impulses (physics.md 10.2)
    CHECK(b.w_walls == doctest::Approx(r.wall_work).epsilon(1e-9));
    CHECK(b.w_walls > 0.0);
    CHECK(b.d_impacts > 0.0);
    CHECK(b.d_fluid > 0.0);         // a still fluid only takes energy
    CHECK(b.w_fluid == 0.0);        // and does no work of its own
    CHECK(b.e_boundary == 0.0);
}

TEST_CASE("energy budget: a flowing fluid's work and loss close the budget (taylor-green, channel)") {
    for (const char* name : {"taylor-green", "channel"}) {
        INFO(name);
        const BudgetRun r = run_budget(name, 2.0);
        check_closes(r);
        const pb::EnergyBudgetTerms& b = last(r);
        // released at rest, the particles are set moving by the flow: it works on them
        CHECK(b.w_fluid > 0.0);
        CHECK(b.d_fluid > 0.0);
        CHECK(b.w_walls == 0.0);
    }
}

TEST_CASE("energy budget: an elastic, frictionless gas loses nothing in its impacts") {
    const BudgetRun r = run_budget("gas", 2.0,
                                   {"collision.restitution=1", "collision.friction=0", "collision.wall_restitution=1",
                                    "collision.wall_friction=0", "particles.count=300", "box.width=2", "box.height=2"});
    check_closes(r);
    const pb::EnergyBudgetTerms& b = last(r);
    CHECK(r.samples.back().collisions > 100);
    // each Crowe impact with e = 1, f = 0 keeps the energy to rounding
    CHECK(std::abs(b.d_impacts) <= 1e-12 * r.scale);
    CHECK(b.e_numerical == 0.0);  // no gravity, no fluid: nothing else changes E
    // the inelastic gas of the scene: every joule it loses is an impact's
    const BudgetRun inelastic = run_budget("gas", 2.0, {"particles.count=300", "box.width=2", "box.height=2"});
    check_closes(inelastic);
    const auto& first = inelastic.samples.front();
    const auto& end = inelastic.samples.back();
    CHECK(last(inelastic).d_impacts == doctest::Approx(first.kinetic.total() - end.kinetic.total()).epsilon(1e-9));
}

TEST_CASE("energy budget: free fall under symplectic Euler adds exactly -1/2 m g^2 h^2 per step") {
    // one particle, no contacts: ΔKE of a kick is m v̄ . g h, the drift's ΔPE
    // is -m g . v' h, so e_numerical = m g . (v̄ - v') h = -1/2 m g^2 h^2 per step
    // the bounce scene's sphere, dropped from rest: its first impact is at 0.313 s
    const pb::Scene s = pb::load_scene("bounce", {"measure.energy_budget=true"});
    pb::Simulation sim(s);
    const double m = sim.state().mass[0], g = 9.81, h = s.step_dt();
    const int steps = int(0.25 / s.integrator.dt);  // before the first impact
    for (int k = 0; k < steps; ++k) sim.step();
    const pb::EnergyBudgetTerms b = sim.energy_budget()->terms(sim.state(), sim.forces());
    const double expected = -0.5 * m * g * g * h * h * steps * s.integrator.substeps;
    CHECK(b.e_numerical == doctest::Approx(expected).epsilon(1e-9));
    CHECK(std::abs(b.residual) <= 1e-12 * m * g * 0.5);
}

TEST_CASE("energy budget: Lees-Edwards images' work, open boundaries and the event-driven stepper close too") {
    SUBCASE("simple shear: the images heat the gas, the impacts cool it") {
        const BudgetRun r = run_budget("simple-shear", 0.2);
        check_closes(r);
        CHECK(last(r).w_walls > 0.0);
        CHECK(last(r).d_impacts > 0.0);
    }
    SUBCASE("a gas falling out through an open floor: what leaves is e_boundary") {
        const BudgetRun r = run_budget("gas", 1.0, {"particles.count=300", "box.width=2", "box.height=2",
                                                    "box.floor.kind=\"open\"", "forces.gravity=[0, -9.81]",
                                                    "integrator.dt=1e-3"});
        check_closes(r);
        CHECK(r.samples.back().outflow > 0);
        CHECK(last(r).e_boundary != 0.0);
    }
    SUBCASE("event-driven bouncing ball: the only loss is at its impacts") {
        const BudgetRun r = run_budget("bounce", 2.0, {"integrator.method=\"event-driven\""});
        check_closes(r);
        const auto& first = r.samples.front();
        const auto& end = r.samples.back();
        const double lost = first.kinetic.total() + first.potential - end.kinetic.total() - end.potential;
        CHECK(lost > 0.0);
        CHECK(last(r).d_impacts == doctest::Approx(lost).epsilon(1e-9));
        CHECK(last(r).e_numerical == 0.0);
    }
}
