// The event-driven stepper against [[wall]] obstacles at rest (physics.md
// 10.1, 7.4): the exact instant and outcome of a face impact under gravity and
// of a corner impact, no ghost collisions along a chain of collinear segments,
// nothing ever inside a polygon with energy conserved to round-off in an
// elastic gas, a grain on a slope that slides down at g sin(theta) without
// the bounces piling up, and a checkpoint with obstacle events in its queue
// resuming bit for bit.
#include "test_helpers.hpp"

#include "core/checkpoint.hpp"
#include "core/event_driven.hpp"
#include "core/run_loop.hpp"
#include "core/scene_file.hpp"
#include "core/simulation.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using pb::Vec2;

namespace {

pb::WallParams chain(pb::WallShape shape, std::vector<Vec2> points, double e, double f) {
    pb::WallParams w;
    w.kind = shape;
    w.points = std::move(points);
    w.restitution = e;
    w.friction = f;
    return w;
}

pb::Scene event_driven(pb::Scene scene) {
    scene.integrator.method = pb::Integrator::EventDriven;
    return scene;
}

}  // namespace

TEST_CASE("event-driven obstacles: a ball dropped onto a tilted segment bounces at the exact instant, as physics.md 3.1 says") {
    // Free fall from rest at height h above the segment's line (measured along
    // the vertical through the centre): the centre meets the line's parallel at
    // distance r when y drops by (dist - r)/cos(phi), at t* = sqrt(2 drop/g);
    // then the infinite-mass collision with e, f.
    const double r = 0.01, e = 0.7, f = 0.3, phi = 0.4, g = 9.81;
    const Vec2 t(std::cos(phi), std::sin(phi)), up(-std::sin(phi), std::cos(phi));
    const Vec2 centre(0.5, 0.4), x0 = centre + Vec2(0.0, 0.2);
    pb::Scene scene = event_driven(pbtest::single_particle_scene(r, 2500.0, x0, Vec2::Zero(), 0.0, 1.0));
    scene.forces.gravity = Vec2(0.0, -g);
    scene.integrator.dt = 1e-3;
    scene.walls.push_back(chain(pb::WallShape::Segment, {centre - 0.3 * t, centre + 0.3 * t}, e, f));
    pb::Simulation sim(scene);
    std::vector<pb::EventRecord> log;
    sim.event_driven_stepper()->set_event_log(&log);
    while (log.empty() && sim.state().time < 1.0) sim.step();
    REQUIRE(log.size() == 1);
    const double dist = (x0 - centre).dot(up);  // the centre's distance from the line at rest
    const double drop = (dist - r) / std::cos(phi);
    const double t_hit = std::sqrt(2.0 * drop / g);
    CHECK(log[0].time == doctest::Approx(t_hit).epsilon(1e-12));
    // closed form of the impact: n = -up, the tangent t0 = z x n = t
    const Vec2 v0(0.0, -g * t_hit), n = -up, t0(-n.y(), n.x());
    const pb::State& s = sim.state();
    const double m = s.mass[0], I = s.inertia[0];
    const double jn = -(1.0 + e) * m * n.dot(v0);
    const double u = v0.dot(t0), kt = 1.0 / m + r * r / I;
    const double jt = -pbtest::sign_of(u) * std::min(std::abs(u) / kt, f * std::abs(jn));
    const Vec2 v1 = v0 + (jn * n + jt * t0) / m;
    // bring the state back to the impact: v(t) = v1 + g (t - t_hit) along -y
    const Vec2 v_now = s.velocity[0] - Vec2(0.0, -g) * (s.time - t_hit);
    CHECK(pbtest::close(v_now, v1, v0.norm(), 1e-12));
    CHECK(s.omega[0] * r == doctest::Approx(r * r * jt / I).epsilon(1e-12));
}

TEST_CASE("event-driven obstacles: the tip of a segment is a corner, hit at the exact distance") {
    // the time-stepped test of the same impact needs 1e-3 (the contact is found
    // late by a step); the event-driven one is exact to round-off
    const double r = 0.01, offset = 0.006;
    const Vec2 tip(0.5, 0.5), v0(1.0, 0.0), x0(0.4, 0.5 + offset);
    pb::Scene scene = event_driven(pbtest::single_particle_scene(r, 2500.0, x0, v0, 0.0, 1.0));
    scene.integrator.dt = 1e-3;
    scene.walls.push_back(chain(pb::WallShape::Segment, {tip, Vec2(0.5, 0.2)}, 1.0, 0.0));
    pb::Simulation sim(scene);
    std::vector<pb::EventRecord> log;
    sim.event_driven_stepper()->set_event_log(&log);
    for (int k = 0; k < 200; ++k) sim.step();
    REQUIRE(log.size() == 1);
    const double dx = std::sqrt(r * r - offset * offset);
    const double t_hit = (tip.x() - dx - x0.x()) / v0.x();
    CHECK(log[0].time == doctest::Approx(t_hit).epsilon(1e-12));
    const Vec2 n = (tip - Vec2(tip.x() - dx, x0.y())) / r;
    const Vec2 v1 = v0 - 2.0 * n.dot(v0) * n;
    CHECK(pbtest::close(sim.state().velocity[0], v1, v0.norm(), 1e-12));
}

TEST_CASE("event-driven obstacles: a ball bouncing along collinear segments never meets a joint as a corner") {
    // ten collinear pieces at y = 0.3, e = 1, f = 0: every impact has the
    // vertical normal, so the horizontal speed stays exactly what it was and
    // each bounce returns to the same height
    const double r = 0.01;
    std::vector<Vec2> points;
    for (int k = 0; k <= 10; ++k) points.emplace_back(0.05 + 0.09 * k, 0.3);
    const Vec2 x0(0.07, 0.35), v0(0.4, 0.0);
    pb::Scene scene = event_driven(pbtest::single_particle_scene(r, 2500.0, x0, v0, 0.0, 1.0));
    scene.forces.gravity = Vec2(0.0, -9.81);
    scene.integrator.dt = 1e-3;
    scene.walls.push_back(chain(pb::WallShape::Polyline, points, 1.0, 0.0));
    pb::Simulation sim(scene);
    std::vector<pb::EventRecord> log;
    sim.event_driven_stepper()->set_event_log(&log);
    while (sim.state().position[0].x() < 0.9) sim.step();
    CHECK(log.size() >= 10);
    CHECK(sim.state().velocity[0].x() == v0.x());  // exactly: no impact had a horizontal component
    for (const auto& rec : log) CHECK(rec.normal_speed == doctest::Approx(std::sqrt(2.0 * 9.81 * 0.04)).epsilon(1e-9));
}

TEST_CASE("event-driven obstacles: an elastic gas around a polygon keeps its energy and stays outside") {
    // 200 spheres, e = 1, f = 0 everywhere, a pentagon and a thick baffle in
    // the box: after ~1e4 impacts the kinetic energy is the initial one to
    // 1e-12, and no centre is ever nearer than r + thickness to an obstacle
    // (checked at the end of every step, to the contact slack).
    pb::Scene scene = pb::load_scene(
        "gas", {"box.width=0.6", "box.height=0.6", "particles.count=200", "particles.radius=0.01", "particles.max_speed=2", "collision.restitution=1",
                "collision.friction=0", "collision.wall_restitution=1", "collision.wall_friction=0",
                "integrator.method=\"event-driven\"", "integrator.dt=0.01"});
    std::vector<Vec2> pentagon;
    const Vec2 centre(0.5 * scene.box.width, 0.5 * scene.box.height);
    for (int k = 0; k < 5; ++k)
        pentagon.push_back(centre + 0.12 * Vec2(std::cos(2.0 * pbtest::kPi * k / 5), std::sin(2.0 * pbtest::kPi * k / 5)));
    scene.walls.push_back(chain(pb::WallShape::Polygon, pentagon, 1.0, 0.0));
    pb::WallParams baffle = chain(pb::WallShape::Segment, {Vec2(0.1, 0.1), Vec2(0.3, 0.25)}, 1.0, 0.0);
    baffle.thickness = 0.005;
    scene.walls.push_back(baffle);
    // keep the initial particles clear of the obstacles (the generator does not know them)
    pb::Simulation probe(scene);
    pb::State s = probe.state();
    const pb::BoundaryModel boundary(scene);
    auto clear = [&](const Vec2& x, double r) {
        for (std::size_t k = boundary.first_obstacle(); k < boundary.wall_count(); ++k) {
            pb::WallGap g;
            if (boundary.segment_contact(k, x, x, r * 1.01, g)) return false;
        }
        // and not inside the pentagon
        return (x - centre).norm() > 0.12;
    };
    pb::State kept;
    for (std::size_t i = 0; i < s.size(); ++i)
        if (clear(s.position[i], s.radius[i]))
            kept.add(s.position[i], s.velocity[i], s.radius[i], s.mass[i], 0.4, 0.0, s.omega[i]);
    REQUIRE(kept.size() > 150);
    pb::Simulation sim(scene, kept);
    const double ke0 = pb::kinetic_energy(sim.state()).total();
    double worst = 0.0;
    for (int k = 0; k < 500; ++k) {
        sim.step();
        for (std::size_t i = 0; i < sim.state().size(); ++i) {
            const Vec2& x = sim.state().position[i];
            for (std::size_t e = boundary.first_obstacle(); e < boundary.wall_count(); ++e) {
                pb::WallGap g;
                if (boundary.segment_contact(e, x, x, sim.state().radius[i], g))
                    worst = std::max(worst, -g.gap / sim.state().radius[i]);
            }
            CHECK((x - centre).norm() > 0.1);
        }
    }
    CHECK(sim.counters().wall_hits > 1000);
    CHECK(worst < 1e-8);  // at most the contact slack (1e-9 of the reach) plus round-off
    CHECK(pb::kinetic_energy(sim.state()).total() == doctest::Approx(ke0).epsilon(1e-12));
}

TEST_CASE("event-driven obstacles: a grain on a frictionless slope slides at g sin(theta) and the bounces stay finite") {
    // Released just above a 30-degree slope with e = 0.5: it settles into
    // bounces of ~1e-9 r (the floor on the rebound, physics.md 7.4) and slides
    // down; over 0.3 s its speed along the slope grows at g sin(theta) to
    // 1e-6 (the bounces' tilt of the path is of order sqrt(1e-9)) and the
    // number of events stays bounded (the run would not end otherwise).
    const double r = 0.01, theta = pbtest::kPi / 6.0, g = 9.81;
    const Vec2 a(0.05, 0.9), t(std::cos(theta), -std::sin(theta)), up(std::sin(theta), std::cos(theta));
    const Vec2 x0 = a + 0.05 * t + (r + 1e-6) * up;
    pb::Scene scene = event_driven(pbtest::single_particle_scene(r, 2500.0, x0, Vec2::Zero(), 0.0, 2.0));
    scene.forces.gravity = Vec2(0.0, -g);
    scene.integrator.dt = 1e-3;
    scene.walls.push_back(chain(pb::WallShape::Segment, {a, a + 1.2 * t}, 0.5, 0.0));
    pb::Simulation sim(scene);
    for (int k = 0; k < 300; ++k) sim.step();
    const double speed = sim.state().velocity[0].dot(t);
    CHECK(speed == doctest::Approx(g * std::sin(theta) * sim.state().time).epsilon(1e-6));
    CHECK(std::abs((sim.state().position[0] - a).dot(up) - r) < 1e-6);  // on the slope
    CHECK(sim.counters().wall_hits < 2000000);
}

TEST_CASE("event-driven obstacles: a checkpoint with obstacle events in the queue resumes bit for bit") {
    pb::Scene scene = pb::load_scene("gas", {"box.width=0.4", "box.height=0.4", "particles.count=60", "particles.radius=0.01", "particles.max_speed=1",
                                             "integrator.method=\"event-driven\"", "integrator.dt=0.01",
                                             "run.t_max=1", "run.stop_at_ubar=0", "run.output_interval=0.05"});
    scene.walls.push_back(chain(pb::WallShape::Polyline, {Vec2(0.05, 0.05), Vec2(0.2, 0.1), Vec2(0.3, 0.05)}, 0.9, 0.2));
    pb::Simulation whole(scene);
    pb::run_simulation(whole, [](const pb::Sample&) {});

    pb::Simulation first(scene);
    std::string saved;
    pb::RunHooks hooks;
    hooks.checkpoint_interval = 0.5;
    hooks.on_checkpoint = [&](const pb::Simulation& s, const pb::RunProgress& p) {
        if (saved.empty()) saved = pb::checkpoint_to_text(s, p, 0);
    };
    hooks.should_stop = [&] { return !saved.empty(); };
    REQUIRE(pb::run_simulation_with_hooks(first, hooks).interrupted);
    pb::Checkpoint cp = pb::checkpoint_from_text(saved, "test");
    pb::Simulation second(scene, cp.state);
    const pb::RunProgress progress = cp.progress;
    pb::restore_checkpoint(second, std::move(cp));
    pb::RunHooks rest;
    CHECK(!pb::run_simulation_with_hooks(second, rest, &progress).interrupted);
    CHECK(whole.counters().wall_hits > 10);
    CHECK(pbtest::identical(whole.state(), second.state()));
    CHECK(whole.counters().wall_hits == second.counters().wall_hits);
}
