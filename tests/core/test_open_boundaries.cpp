// Open boundaries (physics.md 10.4): open sides and outlets discharge
// particles (counted, ids never reused), inlets insert them at their rate
// without overlap, recirculation keeps N constant, and the counts balance
// exactly at every step. Scenes are built in code.
#include "test_helpers.hpp"

#include "core/checkpoint.hpp"
#include "core/open_boundaries.hpp"
#include "core/run_loop.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <set>

namespace {

using pb::Vec2;

// A box under gravity with randomly placed particles of radius 5 mm.
pb::Scene falling_scene(int count) {
    pb::Scene s;
    s.name = "open-test";
    s.box.width = 0.3;
    s.box.height = 0.6;
    s.particles.count = count;
    s.particles.radius = 0.005;
    s.particles.layout = pb::Layout::Random;
    s.particles.max_speed = 0.2;
    s.particles.seed = 7;
    s.forces.gravity = Vec2(0.0, -9.81);
    s.integrator.dt = 1e-3;
    s.run.t_max = 0.6;
    s.run.stop_at_ubar = 0.0;
    s.run.output_interval = 0.05;
    return s;
}

// A silo-like loop: everything that falls through a line at y = 0.1 m re-enters at the top.
pb::Scene recirculating_scene() {
    pb::Scene s = falling_scene(60);
    pb::InletParams top;
    top.name = "top";
    top.region_lo = Vec2(0.0, 0.45);
    top.region_hi = Vec2(0.3, 0.6);
    top.velocity = Vec2(0.0, -0.5);
    s.inlets.push_back(top);
    pb::OutletParams out;
    out.a = Vec2(0.0, 0.1);
    out.b = Vec2(0.3, 0.1);
    out.reinsert = "top";
    s.outlets.push_back(out);
    return s;
}

double total_mass(const pb::State& s) {
    double m = 0.0;
    for (double x : s.mass) m += x;
    return m;
}

// The particles appended by the last step's insertions (the last `added` of
// the state) overlap nothing and lie inside the region.
void check_inserted(const pb::State& s, std::size_t added, const pb::InletParams& inlet) {
    for (std::size_t k = s.size() - added; k < s.size(); ++k) {
        const Vec2& x = s.position[k];
        const double r = s.radius[k];
        CHECK(x.x() - r >= inlet.region_lo.x());
        CHECK(x.x() + r <= inlet.region_hi.x());
        CHECK(x.y() - r >= inlet.region_lo.y());
        CHECK(x.y() + r <= inlet.region_hi.y());
        CHECK(s.velocity[k] == inlet.velocity);
        for (std::size_t j = 0; j < s.size(); ++j)
            if (j != k) CHECK((s.position[j] - x).norm() >= s.radius[j] + r);  // not even touching
    }
}

}  // namespace

TEST_CASE("open boundaries: recirculation through an outlet keeps N constant, the counts balance at every step") {
    const pb::Scene scene = recirculating_scene();
    pb::Simulation sim(scene);
    const auto& open = sim.open_boundaries();
    REQUIRE(open.active());
    const std::int64_t initial = static_cast<std::int64_t>(sim.state().size());
    REQUIRE(initial == 60);
    std::int64_t inserted_before = 0;
    for (int step = 0; step < 600; ++step) {
        sim.step();
        const auto& flow = open.state();
        const auto n = static_cast<std::int64_t>(sim.state().size());
        // exact identities, integers: in box + discharged = initial + inserted; queued ones are the difference
        REQUIRE(n + flow.discharged == initial + flow.inserted);
        REQUIRE(n + static_cast<std::int64_t>(open.queued()) == initial);
        check_inserted(sim.state(), static_cast<std::size_t>(flow.inserted - inserted_before), scene.inlets[0]);
        inserted_before = flow.inserted;
        // ids: unique, and all from the initial set (recirculated particles keep theirs)
        std::set<std::int32_t> ids(sim.state().id.begin(), sim.state().id.end());
        REQUIRE(ids.size() == sim.state().size());
        REQUIRE(*ids.rbegin() < initial);
        REQUIRE(pbtest::all_finite(sim.state()));
    }
    // a particle at rest 0.5 m up falls through y = 0.1 m in about 0.3 s: many went round by 0.6 s
    CHECK(open.state().discharged >= 30);
    CHECK(open.state().inserted >= 30);
    CHECK(open.state().made[0] == 0);  // rate 0: only re-inserted particles
    CHECK(sim.state().next_id == initial);
}

TEST_CASE("open boundaries: an open floor discharges particles, counted with their mass; ids stay unique") {
    pb::Scene scene = falling_scene(80);
    scene.box.floor.kind = pb::SideKind::Open;
    pb::Simulation sim(scene);
    const double mass0 = total_mass(sim.state());
    const std::int64_t initial = static_cast<std::int64_t>(sim.state().size());
    std::set<std::int32_t> gone;
    for (int step = 0; step < 500; ++step) {
        const std::vector<std::int32_t> before = sim.state().id;
        sim.step();
        const auto& flow = sim.open_boundaries().state();
        REQUIRE(static_cast<std::int64_t>(sim.state().size()) + flow.discharged == initial);
        REQUIRE(flow.inserted == 0);
        // the mass that left is the mass missing (sums in different orders: 1e-12 relative)
        REQUIRE(flow.discharged_mass == doctest::Approx(mass0 - total_mass(sim.state())).epsilon(1e-12).scale(mass0));
        std::set<std::int32_t> now(sim.state().id.begin(), sim.state().id.end());
        for (std::int32_t id : before)
            if (!now.count(id)) gone.insert(id);
        for (std::int32_t id : now) REQUIRE(!gone.count(id));
        // nobody is held back by the open floor, nobody passes a wall
        for (const Vec2& x : sim.state().position) {
            REQUIRE(x.y() >= 0.0);
            REQUIRE(x.x() >= 0.0);
            REQUIRE(x.x() <= scene.box.width);
        }
        REQUIRE(pb::find_invalid_particle(sim).empty());
    }
    // from at most 0.6 m, free fall takes at most 0.35 s: by 0.5 s (nearly) all have left
    CHECK(sim.open_boundaries().state().discharged >= initial - 5);
    CHECK(static_cast<std::int64_t>(gone.size()) == sim.open_boundaries().state().discharged);
    REQUIRE(sim.open_boundaries().state().first_outflow.has_value());
    CHECK(*sim.open_boundaries().state().first_outflow > 0.0);
}

TEST_CASE("open boundaries: an inlet inserts floor(rate (t - t_start)) particles, count in all, none overlapping") {
    // rate 250/s and dt = 1 ms: a quarter particle per step, so after step k
    // (t = k ms) floor((k - 20) / 4) have entered, exactly, while there is room
    pb::Scene scene = falling_scene(1);
    pb::InletParams in;
    in.name = "feed";
    in.region_lo = Vec2(0.0, 0.3);
    in.region_hi = Vec2(0.3, 0.6);
    in.rate = 250.0;
    in.count = 30;
    in.t_start = 0.02;
    in.velocity = Vec2(0.1, -0.2);
    scene.inlets.push_back(in);
    // a second inlet that stops at t = 50 ms: (50 - 20) / 4 = 7.5, so 7 particles
    pb::InletParams late = in;
    late.name = "short";
    late.region_lo = Vec2(0.0, 0.0);
    late.region_hi = Vec2(0.3, 0.3);
    late.count = 0;
    late.t_stop = 0.05;
    scene.inlets.push_back(late);
    pb::Simulation sim(scene);
    std::int64_t short_before = 0;
    for (int k = 1; k <= 300; ++k) {
        sim.step();
        const auto& flow = sim.open_boundaries().state();
        const std::int64_t due = k < 20 ? 0 : (k - 20) / 4;
        CHECK(flow.made[0] == std::min<std::int64_t>(30, due));
        CHECK(flow.made[1] == std::min<std::int64_t>(7, due));
        REQUIRE(static_cast<std::int64_t>(sim.state().size()) == 1 + flow.inserted);
        // the inlets insert in scene order, so those of "short" are the last appended
        check_inserted(sim.state(), static_cast<std::size_t>(flow.made[1] - short_before), late);
        short_before = flow.made[1];
        for (std::size_t i = 0; i < sim.state().size(); ++i) REQUIRE(sim.state().id[i] == std::int32_t(i));
    }
    CHECK(sim.open_boundaries().state().inserted == 37);
    CHECK(sim.state().size() == 38);
    CHECK(sim.state().next_id == 38);
}

TEST_CASE("open boundaries: each insertion overlaps nothing and lies inside the inlet's region") {
    // a crowded inlet with a size spread: particles must wait for room, never overlap
    pb::Scene scene = falling_scene(40);
    scene.particles.radius_min = 0.004;
    scene.particles.radius_max = 0.008;
    pb::InletParams in;
    in.name = "feed";
    in.region_lo = Vec2(0.1, 0.5);
    in.region_hi = Vec2(0.2, 0.56);
    in.rate = 2000.0;  // two a step: the region fills, the rest wait
    in.count = 200;
    scene.inlets.push_back(in);
    scene.box.floor.kind = pb::SideKind::Open;
    pb::Simulation sim(scene);
    std::int64_t before = 0;
    for (int k = 0; k < 400; ++k) {
        sim.step();
        const auto& flow = sim.open_boundaries().state();
        check_inserted(sim.state(), static_cast<std::size_t>(flow.inserted - before), in);
        before = flow.inserted;
        REQUIRE(static_cast<std::int64_t>(sim.state().size()) + flow.discharged == 40 + flow.inserted);
        REQUIRE(flow.made[0] <= 200);
    }
    // 0.4 s at 2000/s is 800 due, capped at 200; the small region delays them but the open floor drains it
    CHECK(sim.open_boundaries().state().made[0] > 20);
}

TEST_CASE("open boundaries: an inlet sees the particles around its region, not only those in it") {
    // a ring of particles at rest whose centres lie just outside the region,
    // reaching into it: the insertions must stay clear of them (placement
    // looks only at particles within reach of the region)
    pb::Scene scene = falling_scene(0);
    scene.forces.gravity = Vec2::Zero();
    const double r = scene.particles.radius;
    pb::InletParams in;
    in.name = "feed";
    in.region_lo = Vec2(0.1, 0.3);
    in.region_hi = Vec2(0.16, 0.36);
    in.rate = 1e5;  // far more than fit: the region is filled at once
    in.count = 1000;
    scene.inlets.push_back(in);
    for (double t = 0.0; t < 0.06; t += 2.1 * r) {
        scene.explicit_particles.push_back({0.1 + t, 0.3 - 0.5 * r, 0.0, 0.0});
        scene.explicit_particles.push_back({0.1 + t, 0.36 + 0.5 * r, 0.0, 0.0});
        scene.explicit_particles.push_back({0.1 - 0.5 * r, 0.3 + t, 0.0, 0.0});
        scene.explicit_particles.push_back({0.16 + 0.5 * r, 0.3 + t, 0.0, 0.0});
    }
    pb::Simulation sim(scene);
    const std::size_t ring = sim.state().size();
    REQUIRE(ring == scene.explicit_particles.size());
    sim.step();
    const std::size_t added = sim.state().size() - ring;
    CHECK(added > 3);  // some fit between the ring's reach and each other
    check_inserted(sim.state(), added, in);
}

TEST_CASE("open boundaries: the run guard does not report a particle leaving through an open side") {
    pb::Scene scene = falling_scene(1);
    scene.explicit_particles.push_back({0.15, -0.001, 0.0, -1.0});
    scene.box.floor.kind = pb::SideKind::Open;
    pb::Simulation leaving(scene);
    CHECK(pb::find_invalid_particle(leaving).empty());
    scene.box.floor.kind = pb::SideKind::Wall;
    pb::Simulation walled(scene);
    CHECK(pb::find_invalid_particle(walled).find("left the box") != std::string::npos);
    // and it is gone after one step
    leaving.step();
    CHECK(leaving.state().size() == 0);
    CHECK(leaving.open_boundaries().state().discharged == 1);
}

TEST_CASE("open boundaries: the event-driven stepper refuses them") {
    pb::Scene scene = falling_scene(10);
    scene.integrator.method = pb::Integrator::EventDriven;
    scene.box.floor.kind = pb::SideKind::Open;
    CHECK_THROWS_AS(pb::Simulation{scene}, pb::SceneError);
}

TEST_CASE("open boundaries: a run with inlets, outlets and recirculation resumes from a checkpoint bit for bit") {
    pb::Scene scene = recirculating_scene();
    scene.particles.radius_min = 0.004;  // the inlet draws radii: its random stream matters
    scene.particles.radius_max = 0.007;
    scene.box.right.kind = pb::SideKind::Open;
    scene.particles.max_speed = 1.0;
    pb::InletParams feed;
    feed.name = "feed";
    feed.region_lo = Vec2(0.0, 0.3);
    feed.region_hi = Vec2(0.1, 0.4);
    feed.rate = 120.0;
    feed.velocity = Vec2(0.3, 0.0);
    scene.inlets.push_back(feed);
    scene.run.t_max = 0.5;

    pb::Simulation whole(scene);
    std::vector<pb::Sample> rows_whole;
    pb::run_simulation(whole, [&](const pb::Sample& s) { rows_whole.push_back(s); });

    pb::Simulation first(scene);
    const std::string saved = pbtest::run_to_first_checkpoint(first, 0.2);
    REQUIRE(!saved.empty());  // the run stopped at its first checkpoint
    REQUIRE(saved.find("\nopen ") != std::string::npos);
    REQUIRE(first.open_boundaries().state().discharged > 0);  // something left before the cut

    pb::Checkpoint cp = pb::checkpoint_from_text(saved, "test");
    REQUIRE(cp.open_boundaries.has_value());
    pb::Simulation second(scene, cp.state);
    const pb::RunProgress progress = cp.progress;
    pb::restore_checkpoint(second, std::move(cp));
    CHECK(second.inlet_rng() == first.inlet_rng());
    // what it restores is what was saved: the same text again
    CHECK(pb::checkpoint_to_text(second, progress, 0) == saved);
    pb::RunHooks rest;
    std::vector<pb::Sample> rows_second;
    rest.on_sample = [&](const pb::Sample& s) { rows_second.push_back(s); };
    pb::run_simulation_with_hooks(second, rest, &progress);

    CHECK(pbtest::identical(whole.state(), second.state()));
    CHECK(whole.state().next_id == second.state().next_id);
    CHECK(whole.inlet_rng() == second.inlet_rng());
    const auto& a = whole.open_boundaries().state();
    const auto& b = second.open_boundaries().state();
    CHECK(a.discharged == b.discharged);
    CHECK(a.discharged_mass == b.discharged_mass);
    CHECK(a.inserted == b.inserted);
    CHECK(a.made == b.made);
    CHECK(a.queue.size() == b.queue.size());
    REQUIRE(!rows_second.empty());
    CHECK(rows_whole.back().n == rows_second.back().n);
    CHECK(rows_whole.back().outflow == rows_second.back().outflow);
    CHECK(rows_whole.back().u_avg == rows_second.back().u_avg);
    CHECK(a.made[1] == 60);  // 120/s over 0.5 s, room permitting (the feed region drains sideways)
}

TEST_CASE("open boundaries: a closed scene has none, and its checkpoint has no open lines") {
    pb::Scene scene = falling_scene(20);
    pb::Simulation sim(scene);
    CHECK(!sim.open_boundaries().active());
    CHECK(sim.inlet_rng().empty());
    pb::RunProgress progress;
    const std::string text = pb::checkpoint_to_text(sim, progress, 0);
    CHECK(text.find("\nopen ") == std::string::npos);
    const pb::Checkpoint cp = pb::checkpoint_from_text(text, "test");
    CHECK(!cp.open_boundaries);
    CHECK(cp.state.next_id == 20);
}
