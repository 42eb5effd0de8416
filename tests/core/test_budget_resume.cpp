// The energy budget across a resume (issue #13): its running sums are part of
// the checkpoint, so a run cut at a checkpoint and resumed reports the same
// terms, bit for bit, as the run that never stopped -- in the time-stepped
// stepper (a vibrated, belt-driven floor in a shear flow of water: every term
// moves) and the event-driven one (impacts). A file without the sums (an
// older particlebox) restores the budget started afresh at its state.
#include "test_helpers.hpp"

#include "core/checkpoint.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <cstring>
#include <string>
#include <vector>

namespace {

// Bit for bit, NaN or not.
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void check_same_terms(const pb::EnergyBudgetTerms& a, const pb::EnergyBudgetTerms& b) {
    CHECK(same_bits(a.w_walls, b.w_walls));
    CHECK(same_bits(a.w_fluid, b.w_fluid));
    CHECK(same_bits(a.d_fluid, b.d_fluid));
    CHECK(same_bits(a.d_impacts, b.d_impacts));
    CHECK(same_bits(a.e_numerical, b.e_numerical));
    CHECK(same_bits(a.e_boundary, b.e_boundary));
    CHECK(same_bits(a.residual, b.residual));
}

pb::EnergyBudgetTerms terms_of(const pb::Simulation& sim) {
    REQUIRE(sim.energy_budget() != nullptr);
    return sim.energy_budget()->terms(sim.state(), sim.forces());
}

// The scene run whole, and cut at its first checkpoint (at `interval`) and
// resumed from the text: the final terms of both; `strip_budget` removes the
// budget's line from the text first (a file of an older particlebox).
struct Halves {
    pb::EnergyBudgetTerms whole, resumed, at_restore;
    std::string text;
};
Halves run_in_halves(const pb::Scene& scene, double interval, bool strip_budget = false) {
    Halves h;
    pb::Simulation whole(scene);
    pb::run_simulation(whole, [](const pb::Sample&) {});
    h.whole = terms_of(whole);

    pb::Simulation first(scene);
    h.text = pbtest::run_to_first_checkpoint(first, interval);
    REQUIRE(!h.text.empty());
    std::string text = h.text;
    if (strip_budget) {
        const auto at = text.find("\nbudget ");
        REQUIRE(at != std::string::npos);
        text.erase(at + 1, text.find('\n', at + 1) - at);
    }
    pb::Checkpoint cp = pb::checkpoint_from_text(text, "test");
    CHECK(cp.energy_budget.has_value() == !strip_budget);
    pb::Simulation second(scene, cp.state);
    const pb::RunProgress progress = cp.progress;
    pb::restore_checkpoint(second, std::move(cp));
    h.at_restore = terms_of(second);
    if (!strip_budget) check_same_terms(h.at_restore, terms_of(first));
    pb::run_simulation_with_hooks(second, pb::RunHooks{}, &progress);
    CHECK(pbtest::identical(whole.state(), second.state()));
    h.resumed = terms_of(second);
    return h;
}

}  // namespace

TEST_CASE("budget: a time-stepped run resumed from a checkpoint has the uninterrupted run's terms, bit for bit") {
    // a vibrated belt floor (w_walls), water in a shear flow (w_fluid, d_fluid),
    // impacts, gravity (e_numerical)
    pb::Scene scene = pb::load_scene(
        "pile", {"particles.count=60", "run.t_max=0.3", "measure.energy_budget=true", "fluid.preset=\"water\"",
                 "fluid.drag=\"schiller-naumann\"", "fluid.flow=\"shear\"", "fluid.flow_shear_rate=2"});
    scene.box.floor.amplitude = 0.002;
    scene.box.floor.frequency = 20.0;
    scene.box.floor.surface_speed = 0.3;
    const Halves h = run_in_halves(scene, 0.1);
    CHECK(h.text.find("\nbudget 0x") != std::string::npos);
    // the terms the test is about are not zero: a budget restarted at the
    // checkpoint would differ in each
    CHECK(h.whole.w_walls != 0.0);
    CHECK(h.whole.w_fluid != 0.0);
    CHECK(h.whole.d_fluid != 0.0);
    CHECK(h.whole.d_impacts != 0.0);
    CHECK(h.whole.e_numerical != 0.0);
    check_same_terms(h.whole, h.resumed);
}

TEST_CASE("budget: an event-driven run resumed from a checkpoint has the uninterrupted run's terms, bit for bit") {
    const pb::Scene scene = pb::load_scene(
        "haff", {"integrator.method=\"event-driven\"", "run.t_max=0.3", "measure.energy_budget=true"});
    const Halves h = run_in_halves(scene, 0.1);
    CHECK(h.whole.d_impacts > 0.0);
    check_same_terms(h.whole, h.resumed);
}

TEST_CASE("budget: a checkpoint without the budget's sums restores the budget started at its state") {
    pb::Scene scene = pb::load_scene("pile", {"particles.count=60", "run.t_max=0.3", "measure.energy_budget=true"});
    const Halves h = run_in_halves(scene, 0.1, true);
    // from zero at the checkpoint: fewer impacts counted than in the whole run
    CHECK(h.at_restore.d_impacts == 0.0);
    CHECK(h.at_restore.e_numerical == 0.0);
    CHECK(h.at_restore.residual == 0.0);
    CHECK(h.resumed.d_impacts > 0.0);
    CHECK(h.resumed.d_impacts < h.whole.d_impacts);
    // and it still balances
    CHECK(std::abs(h.resumed.residual) < 1e-9 * h.resumed.d_impacts + 1e-15);
}

TEST_CASE("budget: scenes without it write no budget line, and a broken one is refused naming its line") {
    const pb::Scene plain = pb::load_scene("pile", {"particles.count=20", "run.t_max=0.2"});
    pb::Simulation sim(plain);
    const std::string text = pbtest::run_to_first_checkpoint(sim, 0.1);
    CHECK(text.find("\nbudget ") == std::string::npos);
    CHECK_FALSE(pb::checkpoint_from_text(text, "cp").energy_budget.has_value());

    pb::Scene with = plain;
    with.measure.energy_budget = true;
    pb::Simulation budgeted(with);
    std::string good = pbtest::run_to_first_checkpoint(budgeted, 0.1);
    const auto at = good.find("\nbudget ");
    REQUIRE(at != std::string::npos);
    std::string broken = good;
    broken.replace(at + 8, 2, "zz");
    try {
        pb::checkpoint_from_text(broken, "cp.txt");
        FAIL("no error");
    } catch (const pb::SceneError& e) {
        const std::string what = e.what();
        CHECK(what.rfind("cp.txt:", 0) == 0);
        CHECK(what.find("is not a number") != std::string::npos);
    }
    std::string short_line = good;
    short_line.erase(at + 8, good.find('\n', at + 1) - at - 8);
    CHECK_THROWS_AS(pb::checkpoint_from_text(short_line, "cp.txt"), pb::SceneError);
}
