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

namespace {

bool same_stats(const pb::EventDrivenStats& a, const pb::EventDrivenStats& b) {
    return a.collisions == b.collisions && a.wall_hits == b.wall_hits && a.cell_crossings == b.cell_crossings &&
           a.rests == b.rests && a.elastic_tc == b.elastic_tc && a.stale == b.stale &&
           a.repredictions == b.repredictions;
}

}  // namespace

TEST_CASE("checkpoint: an event-driven run resumes bit for bit") {
    // The event-driven stepper's state -- the queue as laid out, the cell
    // lists, rest masks, TC clocks, local times, counters -- is in the
    // checkpoint, so a resumed run processes the very events of the
    // uninterrupted one: same state, same counts, even of stale events (a
    // queue predicted again at the resume would discard others). Scenes: the
    // periodic cooling gas (TC rule, cell crossings and wraps), the walled
    // friction box, and the bouncing ball checkpointed after it came to rest
    // on the floor (its rest mask: without it the ball would settle again
    // with an extra wall hit).
    struct Case {
        const char* scene;
        std::vector<std::string> overrides;
        double checkpoint_at;  // s
    };
    const Case cases[] = {
        {"haff", {"integrator.method=\"event-driven\"", "run.t_max=0.4"}, 0.2},
        {"friction", {"integrator.method=\"event-driven\"", "integrator.dt=0.01", "run.t_max=2"}, 1.0},
        {"bounce", {"integrator.method=\"event-driven\"", "run.t_max=3"}, 2.9},
    };
    for (const Case& c : cases) {
        INFO(c.scene);
        const pb::Scene scene = pb::load_scene(c.scene, c.overrides);
        pb::Simulation whole(scene);
        std::vector<pb::Sample> rows_whole;
        pb::run_simulation(whole, [&](const pb::Sample& s) { rows_whole.push_back(s); });

        pb::Simulation first(scene);
        std::string saved;
        pb::RunHooks hooks;
        hooks.checkpoint_interval = c.checkpoint_at;
        hooks.on_checkpoint = [&](const pb::Simulation& s, const pb::RunProgress& p) {
            if (saved.empty()) saved = pb::checkpoint_to_text(s, p, 0);
        };
        hooks.should_stop = [&] { return !saved.empty(); };
        REQUIRE(pb::run_simulation_with_hooks(first, hooks).interrupted);

        pb::Checkpoint cp = pb::checkpoint_from_text(saved, "test");
        REQUIRE(cp.event_driven.has_value());
        CHECK(cp.state.time == doctest::Approx(c.checkpoint_at).epsilon(1e-9));
        // the text holds the stepper's state exactly
        const pb::EventDrivenState& at_save = *first.event_driven_state();
        CHECK(cp.event_driven->heap.size() == at_save.heap.size());
        CHECK(cp.event_driven->now == at_save.now);
        CHECK(cp.event_driven->last_collision == at_save.last_collision);
        CHECK(cp.event_driven->rest == at_save.rest);
        CHECK(same_stats(cp.event_driven->stats, at_save.stats));

        pb::Simulation second(scene, cp.state);
        const pb::RunProgress progress = cp.progress;
        pb::restore_checkpoint(second, std::move(cp));
        std::vector<pb::Sample> rows_second;
        pb::RunHooks rest;
        rest.on_sample = [&](const pb::Sample& s) { rows_second.push_back(s); };
        CHECK(!pb::run_simulation_with_hooks(second, rest, &progress).interrupted);

        CHECK(pbtest::identical(whole.state(), second.state()));
        CHECK(whole.state().angle_time == second.state().angle_time);
        CHECK(whole.counters().collisions == second.counters().collisions);
        CHECK(whole.counters().wall_hits == second.counters().wall_hits);
        CHECK(same_stats(whole.event_driven_state()->stats, second.event_driven_state()->stats));
        const pb::EventDrivenState& a = *whole.event_driven_state();
        const pb::EventDrivenState& b = *second.event_driven_state();
        CHECK(a.seq == b.seq);
        CHECK(a.count == b.count);
        CHECK(a.rest == b.rest);
        CHECK(a.heap.size() == b.heap.size());
        REQUIRE(!rows_second.empty());
        CHECK(rows_whole.back().t == rows_second.back().t);
        CHECK(rows_whole.back().kinetic.total() == rows_second.back().kinetic.total());
        CHECK(rows_whole.back().collisions == rows_second.back().collisions);
    }
}

TEST_CASE("checkpoint: the stored angles keep the time they refer to") {
    // Frictionless, no spin forces: angles are advanced lazily, so the
    // stored angle belongs to angle_time and angle_at gives the angle now.
    // state() does not change them (a pure getter); the checkpoint keeps
    // both, so the restored simulation reports the same angles.
    const pb::Scene scene = pb::load_scene("friction", {"collision.friction=0", "collision.wall_friction=0"});
    pb::Simulation sim(scene);
    for (int k = 0; k < 50; ++k) sim.step();
    const pb::State& s = sim.state();
    CHECK(s.angle_time == 0.0);
    CHECK(s.time > 0.0);
    const std::vector<double> stored = s.angle;
    for (std::size_t i = 0; i < s.size(); ++i)
        CHECK(pb::angle_at(s, i) == doctest::Approx(s.angle[i] + s.omega[i] * s.time).epsilon(1e-15));
    CHECK(sim.state().angle == stored);  // reading did not advance them

    const pb::Checkpoint cp = pb::checkpoint_from_text(pb::checkpoint_to_text(sim, pb::RunProgress{}, 0), "cp");
    CHECK(cp.state.angle_time == 0.0);
    pb::Simulation back(scene, cp.state);
    pb::restore_checkpoint(back, cp);
    for (std::size_t i = 0; i < s.size(); ++i) CHECK(pb::angle_at(back.state(), i) == pb::angle_at(s, i));
    // advancing them explicitly moves angle_time to now and keeps angle_at
    const double before = pb::angle_at(s, 3);
    sim.advance_angles();
    CHECK(sim.state().angle_time == sim.state().time);
    CHECK(pb::angle_at(sim.state(), 3) == before);
}

TEST_CASE("checkpoint: an old version or a mismatched stepper is refused with a clear message") {
    pb::Simulation sim(pb::load_scene("friction"));
    std::string old = pb::checkpoint_to_text(sim, pb::RunProgress{}, 0);
    old.replace(0, old.find('\n'), "particlebox-checkpoint 1");
    try {
        pb::checkpoint_from_text(old, "cp.txt");
        FAIL("no error");
    } catch (const pb::SceneError& e) {
        CHECK(std::string(e.what()).find("another version") != std::string::npos);
    }
    // a time-stepped checkpoint cannot feed an event-driven simulation, nor the reverse
    const pb::Scene ed_scene = pb::load_scene("friction", {"integrator.method=\"event-driven\""});
    pb::Simulation ed(ed_scene);
    const pb::Checkpoint stepped = pb::checkpoint_from_text(pb::checkpoint_to_text(sim, pb::RunProgress{}, 0), "a");
    CHECK_THROWS_AS(pb::restore_checkpoint(ed, stepped), pb::SceneError);
    const pb::Checkpoint event = pb::checkpoint_from_text(pb::checkpoint_to_text(ed, pb::RunProgress{}, 0), "b");
    REQUIRE(event.event_driven.has_value());
    CHECK_THROWS_AS(pb::restore_checkpoint(sim, event), pb::SceneError);
    // an event-driven state for other particles does not fit
    pb::Checkpoint bad = event;
    bad.event_driven->heap.push_back({0.0, 100000, 0, 0, 0, pb::EventDrivenEvent::Pair});
    CHECK_THROWS_AS(pb::restore_checkpoint(ed, bad), pb::SceneError);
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

TEST_CASE("checkpoint: the work of moving walls carries over a resume") {
    // A vibrated floor and a belt floor do work on the particles (physics.md
    // 10.2); the running total is part of the counters, so a run resumed from
    // a checkpoint reports the same wall_work as one that never stopped.
    pb::Scene scene = pb::load_scene("pile", {"particles.count=60", "run.t_max=0.3"});
    scene.box.floor.amplitude = 0.002;
    scene.box.floor.frequency = 20.0;
    scene.box.floor.surface_speed = 0.3;
    pb::Simulation whole(scene);
    pb::run_simulation(whole, [](const pb::Sample&) {});
    REQUIRE(whole.counters().total_wall_work() != 0.0);

    pb::Simulation first(scene);
    const std::string saved = pbtest::run_to_first_checkpoint(first, 0.1);
    REQUIRE(!saved.empty());
    pb::Checkpoint cp = pb::checkpoint_from_text(saved, "test");
    CHECK(cp.counters.total_wall_work() == first.counters().total_wall_work());
    pb::Simulation second(scene, cp.state);
    const pb::RunProgress progress = cp.progress;
    pb::restore_checkpoint(second, std::move(cp));
    pb::run_simulation_with_hooks(second, pb::RunHooks{}, &progress);
    CHECK(pbtest::identical(whole.state(), second.state()));
    CHECK(second.counters().total_wall_work() == whole.counters().total_wall_work());
}
