// Checkpoints and the run guard: a run saved and restored continues bit for
// bit, and a run whose state turns invalid stops before writing it.
#include "test_helpers.hpp"

#include "core/checkpoint.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <limits>

TEST_CASE("checkpoint: saved and restored mid-run, the run continues bit for bit") {
    // A checkpoint holds every double in hexadecimal, the particles in their
    // current order, the counters and the loop's progress: a run cut in two
    // at a checkpoint must end exactly where the uninterrupted run ends. The
    // dense friction scene exercises contacts, spins and walls; the periodic
    // frictionless one the lazily advanced angles.
    for (const std::vector<std::string>& overrides :
         {std::vector<std::string>{"particles.count=200", "particles.max_speed=1", "run.t_max=0.5"},
          std::vector<std::string>{"particles.count=200", "particles.max_speed=1", "run.t_max=0.5",
                                   "collision.friction=0", "box.boundary=\"periodic\"", "particles.layout=\"random\""}}) {
        const pb::Scene scene = pb::load_scene("friction", overrides);
        pb::Simulation whole(scene);
        std::vector<pb::Sample> rows_whole;
        pb::run_simulation(whole, [&](const pb::Sample& s) { rows_whole.push_back(s); });

        // first half: checkpoint at t = 0.2 s, then stop
        pb::Simulation first(scene);
        std::string saved;
        pb::RunHooks hooks;
        hooks.checkpoint_interval = 0.2;
        hooks.on_checkpoint = [&](const pb::Simulation& s, const pb::RunProgress& p) {
            if (saved.empty()) saved = pb::checkpoint_to_text(s, p, 123);
        };
        hooks.should_stop = [&] { return !saved.empty(); };
        const pb::RunResult stopped = pb::run_simulation_with_hooks(first, hooks);
        REQUIRE(stopped.interrupted);
        REQUIRE(!saved.empty());

        // second half from the text alone
        pb::Checkpoint cp = pb::checkpoint_from_text(saved, "test");
        CHECK(cp.timeseries_bytes == 123);
        CHECK(cp.state.time == doctest::Approx(0.2).epsilon(1e-9));
        pb::Simulation second(scene, cp.state);
        const pb::RunProgress progress = cp.progress;
        pb::restore_checkpoint(second, std::move(cp));
        std::vector<pb::Sample> rows_second;
        pb::RunHooks rest;
        rest.on_sample = [&](const pb::Sample& s) { rows_second.push_back(s); };
        const pb::RunResult finished = pb::run_simulation_with_hooks(second, rest, &progress);
        CHECK(!finished.interrupted);
        CHECK(pbtest::identical(whole.state(), second.state()));
        CHECK(whole.counters().collisions == second.counters().collisions);
        CHECK(whole.counters().wall_hits == second.counters().wall_hits);
        // the resumed rows are the uninterrupted run's rows after t = 0.2 s
        REQUIRE(rows_second.size() >= 2);
        const pb::Sample& last_whole = rows_whole.back();
        const pb::Sample& last_second = rows_second.back();
        CHECK(last_whole.t == last_second.t);
        CHECK(last_whole.u_avg == last_second.u_avg);
        CHECK(last_whole.kinetic.total() == last_second.kinetic.total());
    }
}

TEST_CASE("checkpoint: malformed text is a SceneError naming the line") {
    pb::Simulation sim(pb::load_scene("friction"));
    const std::string good = pb::checkpoint_to_text(sim, pb::RunProgress{}, 0);
    CHECK_NOTHROW(pb::checkpoint_from_text(good, "cp.txt"));
    CHECK_THROWS_AS(pb::checkpoint_from_text("hello", "cp.txt"), pb::SceneError);
    std::string broken = good;
    broken.replace(broken.find("counters ") + 9, 1, "x");
    try {
        pb::checkpoint_from_text(broken, "cp.txt");
        FAIL("no error");
    } catch (const pb::SceneError& e) {
        CHECK(std::string(e.what()).find("cp.txt:2") != std::string::npos);
    }
    CHECK_THROWS_AS(pb::checkpoint_from_text(good.substr(0, good.size() / 2), "cp.txt"), pb::SceneError);
}

TEST_CASE("guard: a state that turns invalid stops the run before it is written") {
    // Nothing in the physics makes a NaN or an escape (walls put a particle
    // back at contact, a periodic box wraps it); the guard is for what nothing
    // foresaw. Corrupt one particle from the sample hook (t = 0.05 s) and the
    // next interval must not be written: the run stops with a message that
    // names the particle, and the rows before stay.
    const pb::Scene scene = pb::load_scene("friction", {"run.t_max=1"});
    for (const char* what : {"velocity", "position"}) {
        pb::Simulation sim(scene);
        std::vector<double> times;
        pb::RunHooks hooks;
        hooks.on_sample = [&](const pb::Sample& s) {
            times.push_back(s.t);
            if (times.size() == 6) {
                pb::State& st = sim.edit_state();
                const double nan = std::numeric_limits<double>::quiet_NaN();
                if (std::string(what) == "velocity") st.velocity[3].x() = nan;
                else st.position[3].y() = nan;
                sim.state_changed();
            }
        };
        const pb::RunResult r = pb::run_simulation_with_hooks(sim, hooks);
        INFO(what, ": ", r.failure);
        CHECK(!r.failure.empty());
        CHECK(r.failure.find("particle 3") != std::string::npos);
        CHECK(times.size() == 6);  // nothing after the corruption was sampled
        CHECK(pb::find_invalid_particle(sim) == r.failure);
    }
}
