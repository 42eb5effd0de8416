// Moving walls in the time-stepped stepper (physics.md 10.2): the impulse uses
// the velocity of the particle relative to the wall's surface point,
// G = v - V_w - s_w t_w, and each wall's work W = sum J . (V_w + s_w t_w) is
// counted. Checked against the closed forms of physics.md 10.3 (sliding to
// rolling, the belt) and the vibrated floor's Gamma = 1 threshold.

#include "test_helpers.hpp"

#include "core/boundary.hpp"
#include "core/simulation.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>

using pb::Vec2;
using pbtest::kPi;

namespace {

constexpr double kG = 9.81;

// One particle resting on the floor of a 1 m box, time-stepped with dt.
pb::Scene on_floor(pb::Shape shape, double vx, double friction, double dt) {
    const double r = 0.01;
    pb::Scene scene = pbtest::single_particle_scene(r, 2500.0, Vec2(0.2, r), Vec2(vx, 0.0), 0.0, 1.0);
    scene.particles.shape = shape;
    scene.forces.gravity = Vec2(0.0, -kG);
    scene.collision.wall_friction = friction;
    scene.collision.wall_restitution = 0.5;
    scene.integrator.dt = dt;
    return scene;
}

// Runs until the contact point stops slipping relative to a floor moving at
// belt (m/s along +x): returns that time (s).
double time_to_roll(pb::Simulation& sim, double belt, double t_max) {
    const auto& s = sim.state();
    const double scale = std::abs(s.velocity[0].x() - belt) + 1e-300;
    while (s.time < t_max) {
        sim.step();
        // the floor's slip, physics.md 3.1 table: u = v_x + r omega, relative to the belt
        if (std::abs(s.velocity[0].x() + s.radius[0] * s.omega[0] - belt) < 1e-9 * scale) break;
    }
    return s.time;
}

}  // namespace

TEST_CASE("moving walls: from sliding to rolling on a level floor, t = 2 v0/(7 f g) and v = 5/7 v0 [v0/(3 f g), 2/3 v0]") {
    // physics.md 10.3 with today's floor. Friction gives at most f m g dt a
    // step while sliding, so the deceleration is f g until the slip is gone;
    // the step at which it goes is within one dt (1e-5 s = 0.007 % of t) of
    // the closed form; the final speed is then exact to round-off. Tolerances:
    // 0.5 % for the time, 1e-6 for the speed.
    const double v0 = 1.0, f = 0.2, dt = 1e-5;
    SUBCASE("sphere") {
        pb::Simulation sim(on_floor(pb::Shape::Sphere, v0, f, dt));
        const double t = time_to_roll(sim, 0.0, 1.0);
        CHECK(t == doctest::Approx(2.0 * v0 / (7.0 * f * kG)).epsilon(0.005));
        CHECK(sim.state().velocity[0].x() == doctest::Approx(5.0 / 7.0 * v0).epsilon(1e-6));
    }
    SUBCASE("disk") {
        pb::Simulation sim(on_floor(pb::Shape::Disk, v0, f, dt));
        const double t = time_to_roll(sim, 0.0, 1.0);
        CHECK(t == doctest::Approx(v0 / (3.0 * f * kG)).epsilon(0.005));
        CHECK(sim.state().velocity[0].x() == doctest::Approx(2.0 / 3.0 * v0).epsilon(1e-6));
    }
}

TEST_CASE("moving walls: a particle on a belt reaches 2/7 V [V/3] and the belt's work is m v V") {
    // physics.md 10.3: the floor's surface moves at V along +x (its t0). The
    // particle slips until v + omega r = V, after t = 2 V/(7 f g) [V/(3 f g)],
    // then rolls at (2/7) V [V/3]. Tolerances as on the level floor. Only
    // the belt's friction changes v_x, so its total impulse is m v_x and its
    // work J . (V t0) is m v_x V to round-off (1e-9).
    const double V = 0.6, f = 0.3, dt = 1e-5;
    for (pb::Shape shape : {pb::Shape::Sphere, pb::Shape::Disk}) {
        pb::Scene scene = on_floor(shape, 0.0, f, dt);
        scene.box.floor.surface_speed = V;
        pb::Simulation sim(scene);
        CHECK(sim.boundary().moving());
        const double t = time_to_roll(sim, V, 1.0);
        const bool sphere = shape == pb::Shape::Sphere;
        INFO((sphere ? "sphere" : "disk"));
        CHECK(t == doctest::Approx(sphere ? 2.0 * V / (7.0 * f * kG) : V / (3.0 * f * kG)).epsilon(0.005));
        const auto& s = sim.state();
        CHECK(s.velocity[0].x() == doctest::Approx(sphere ? 2.0 / 7.0 * V : V / 3.0).epsilon(1e-6));
        for (int k = 0; k < 2000; ++k) sim.step();  // it keeps rolling with the belt
        CHECK(s.velocity[0].x() + s.radius[0] * s.omega[0] == doctest::Approx(V).epsilon(1e-9));
        const double work = sim.counters().total_wall_work();
        CHECK(work == doctest::Approx(s.mass[0] * s.velocity[0].x() * V).epsilon(1e-9));
        CHECK(work > 0.0);
    }
}

TEST_CASE("moving walls: a particle on a floor vibrated at Gamma = 0.8 stays on it, at Gamma = 2 it leaves") {
    // physics.md 10.2: the floor at A sin(2 pi f t) pulls away faster than g
    // only once Gamma = A (2 pi f)^2 / g > 1. Below, the particle follows the
    // floor: its gap stays at the time-stepped floor's scale, g dt^2 per step
    // (1e-9 m here), far below 1e-3 A; above, it flies clear (gap > 0.1 A).
    const double A = 1e-3, dt = 1e-5;
    for (double gamma : {0.8, 2.0}) {
        pb::Scene scene = on_floor(pb::Shape::Sphere, 0.0, 0.5, dt);
        scene.box.floor.amplitude = A;
        scene.box.floor.frequency = std::sqrt(gamma * kG / A) / (2.0 * kPi);
        REQUIRE(pb::vibration_gamma(A, scene.box.floor.frequency, kG) == doctest::Approx(gamma));
        // resting on the floor: moving with it (at t = 0 it rises at A 2 pi f)
        scene.explicit_particles[0].vy = pb::side_velocity(scene.box.floor, 0.0);
        pb::Simulation sim(scene);
        double widest_gap = 0.0;
        const double periods = 3.0 / scene.box.floor.frequency;
        while (sim.state().time < periods) {
            sim.step();
            const double floor = pb::side_displacement(scene.box.floor, sim.state().time);
            const double gap = sim.state().position[0].y() - sim.state().radius[0] - floor;
            REQUIRE(gap > -1e-12);  // never below the floor
            widest_gap = std::max(widest_gap, gap);
        }
        INFO("Gamma = " << gamma);
        if (gamma < 1.0) CHECK(widest_gap < 1e-3 * A);
        else CHECK(widest_gap > 0.1 * A);
        CHECK(pbtest::all_finite(sim.state()));
    }
}

TEST_CASE("moving walls: a translating obstacle pushes a particle, and the work it does is J . V_w") {
    // A segment moving up at 0.2 m/s under a resting particle, no gravity,
    // e_w = 0, f_w = 0: the particle is picked up at the segment's speed
    // (a perfectly inelastic impact with an infinite mass), and the work is
    // J . V_w = m V_w^2 (the impulse is m V_w), to round-off (1e-9).
    const double r = 0.01, V = 0.2;
    pb::Scene scene = pbtest::single_particle_scene(r, 2500.0, Vec2(0.5, 0.5), Vec2::Zero(), 0.0, 1.0);
    pb::WallParams w;
    w.kind = pb::WallShape::Segment;
    w.points = {Vec2(0.3, 0.4), Vec2(0.7, 0.4)};
    w.velocity = Vec2(0.0, V);
    w.restitution = 0.0;
    w.friction = 0.0;
    scene.walls.push_back(w);
    scene.integrator.dt = 1e-5;
    pb::Simulation sim(scene);
    for (int k = 0; k < 100000 && sim.state().velocity[0].y() == 0.0; ++k) sim.step();
    for (int k = 0; k < 100; ++k) sim.step();
    const auto& s = sim.state();
    CHECK(s.velocity[0].y() == doctest::Approx(V).epsilon(1e-9));
    CHECK(s.position[0].y() - (0.4 + pb::wall_displacement(w, s.time).y()) == doctest::Approx(r).epsilon(1e-6));
    CHECK(sim.counters().total_wall_work() == doctest::Approx(s.mass[0] * V * V).epsilon(1e-9));
}

TEST_CASE("moving walls: the event-driven stepper refuses them in one line, and takes obstacles at rest") {
    pb::Scene scene = on_floor(pb::Shape::Sphere, 0.0, 0.5, 1e-3);
    scene.integrator.method = pb::Integrator::EventDriven;
    scene.box.floor.surface_speed = 1.0;
    CHECK_THROWS_AS(pb::Simulation{scene}, std::runtime_error);
    scene.box.floor.surface_speed = 0.0;
    pb::WallParams w;
    w.points = {Vec2(0.1, 0.5), Vec2(0.9, 0.5)};
    scene.walls.push_back(w);
    CHECK_NOTHROW(pb::Simulation{scene});
    scene.walls.back().velocity = Vec2(0.1, 0.0);
    CHECK_THROWS_AS(pb::Simulation{scene}, std::runtime_error);
    scene.walls.clear();
    CHECK_NOTHROW(pb::Simulation{scene});
}

TEST_CASE("moving walls: without gravity the support pass is skipped, an explicit rest velocity notwithstanding") {
    // propagate_support orders contacts along gravity; with none it has no
    // order to use. A particle pushed against a wall at below the rest
    // velocity stops (inelastic), and no energy appears.
    const double r = 0.01;
    pb::Scene scene = pbtest::single_particle_scene(r, 2500.0, Vec2(0.5, r + 1e-4), Vec2(0.0, -0.01), 0.0, 1.0);
    scene.collision.rest_velocity = 0.1;
    scene.collision.wall_restitution = 0.9;
    pb::Simulation sim(scene);
    for (int k = 0; k < 200; ++k) sim.step();
    CHECK(sim.state().velocity[0].norm() == 0.0);
    CHECK(pbtest::all_finite(sim.state()));
}
