// Obstacles inside the box (physics.md 10.1): segments, polylines and polygons
// as chains of segments, met by their nearest point, in the time-stepped
// stepper. Checked against the closed forms of physics.md 10.3 (incline) and
// 3.1 (a bounce off a tilted segment and off a corner), for the absence of
// ghost collisions at the joints of a chain, and for the swept test: no centre
// ever passes through a segment, whatever the speed and dt.

#include "test_helpers.hpp"

#include "core/boundary.hpp"
#include "core/simulation.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <vector>

using pb::Vec2;
using pbtest::kPi;

namespace {

pb::WallParams segment(const Vec2& a, const Vec2& b) {
    pb::WallParams w;
    w.kind = pb::WallShape::Segment;
    w.points = {a, b};
    return w;
}

// The velocity along the unit vector t (m/s).
double along(const pb::Simulation& sim, const Vec2& t) { return sim.state().velocity[0].dot(t); }

// A particle released at rest on a segment sloping down at angle theta,
// time-stepped with dt = 1e-5 s; returns the acceleration along the slope,
// measured between t = 0.05 s and 0.15 s (away from the first step), m/s^2.
double incline_acceleration(pb::Shape shape, double theta, double friction) {
    const double r = 0.01;
    const Vec2 a(0.05, 0.9), t(std::cos(theta), -std::sin(theta));
    const Vec2 b = a + 1.2 * t;
    const Vec2 up(std::sin(theta), std::cos(theta));  // the segment's left normal, a -> b
    const Vec2 x0 = a + 0.05 * t + r * up;
    pb::Scene scene = pbtest::single_particle_scene(r, 2500.0, x0, Vec2::Zero(), 0.0, 2.0);
    scene.particles.shape = shape;
    scene.forces.gravity = Vec2(0.0, -9.81);
    scene.integrator.dt = 1e-5;
    scene.walls.push_back(segment(a, b));
    scene.walls.back().friction = friction;
    scene.walls.back().restitution = 0.5;
    pb::Simulation sim(scene);
    double v1 = 0.0;
    for (int k = 1; k <= 15000; ++k) {
        sim.step();
        if (k == 5000) v1 = along(sim, t);
    }
    // it stayed on the slope: the centre at contact distance from the line
    REQUIRE(std::abs((sim.state().position[0] - a).dot(up) - r) < 1e-6);
    return (along(sim, t) - v1) / 0.1;
}

// Does the straight path p -> q cross the segment a-b (touching its line at a
// point of the segment counts)?
bool path_crosses(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
    const double dp = pbtest::cross(b - a, p - a), dq = pbtest::cross(b - a, q - a);
    if ((dp > 0.0 && dq > 0.0) || (dp < 0.0 && dq < 0.0) || dp == dq) return false;
    const double da = pbtest::cross(q - p, a - p), db = pbtest::cross(q - p, b - p);
    return !((da > 0.0 && db > 0.0) || (da < 0.0 && db < 0.0));
}

}  // namespace

TEST_CASE("obstacles: a sphere and a disk on an incline roll below and slide above tan(theta) = (7/2) f [3 f]") {
    // physics.md 10.3. Every step the normal impulse is m g cos(theta) dt and
    // friction removes the slip gravity added (rolling) or gives at most f
    // times the normal impulse (sliding): the impulse model reaches the closed
    // forms up to the first steps' transient, which the measurement window
    // skips. Tolerance 0.5 % (the brief's), ~100 x what the residual
    // position corrections change.
    const double g = 9.81, theta = 30.0 * kPi / 180.0;
    SUBCASE("sphere rolls (tan 30 deg = 0.58 < 7/2 x 0.5)") {
        const double a = incline_acceleration(pb::Shape::Sphere, theta, 0.5);
        CHECK(a == doctest::Approx(5.0 / 7.0 * g * std::sin(theta)).epsilon(0.005));
    }
    SUBCASE("sphere slides (tan 30 deg > 7/2 x 0.1)") {
        const double a = incline_acceleration(pb::Shape::Sphere, theta, 0.1);
        CHECK(a == doctest::Approx(g * (std::sin(theta) - 0.1 * std::cos(theta))).epsilon(0.005));
    }
    SUBCASE("disk rolls (tan 30 deg < 3 x 0.5)") {
        const double a = incline_acceleration(pb::Shape::Disk, theta, 0.5);
        CHECK(a == doctest::Approx(2.0 / 3.0 * g * std::sin(theta)).epsilon(0.005));
    }
    SUBCASE("disk slides (tan 30 deg > 3 x 0.1)") {
        const double a = incline_acceleration(pb::Shape::Disk, theta, 0.1);
        CHECK(a == doctest::Approx(g * (std::sin(theta) - 0.1 * std::cos(theta))).epsilon(0.005));
    }
}

TEST_CASE("obstacles: a bounce off a tilted segment is the infinite-mass collision of physics.md 3.1") {
    // No gravity: the velocity is constant until the step that finds the
    // contact, so the time-stepped bounce is the closed form to round-off
    // (1e-12 of the speed). The closed form is written out here: reflection of
    // the normal component with e, the tangential impulse limited by f |J_n|.
    const double r = 0.01, e = 0.7, f = 0.3, phi = 0.4;  // the segment tilted by phi
    const Vec2 t(std::cos(phi), std::sin(phi)), up(-std::sin(phi), std::cos(phi));
    const Vec2 centre(0.5, 0.5);
    const Vec2 v0 = Vec2(0.3, -1.0), x0 = centre + 0.05 * up;
    const double w0 = 20.0;
    pb::Scene scene = pbtest::single_particle_scene(r, 2500.0, x0, v0, w0, 1.0);
    scene.integrator.dt = 1e-5;
    scene.walls.push_back(segment(centre - 0.3 * t, centre + 0.3 * t));
    scene.walls.back().restitution = e;
    scene.walls.back().friction = f;
    pb::Simulation sim(scene);
    while (sim.state().velocity[0].dot(up) < 0.0 && sim.state().time < 0.2) sim.step();
    const auto& s = sim.state();
    // closed form: n from the centre towards the wall is -up, t0 = z x n = t
    const Vec2 n = -up, t0(-n.y(), n.x());
    const double m = s.mass[0], I = s.inertia[0];
    const double gn = n.dot(v0), jn = -(1.0 + e) * m * gn;
    const double u = v0.dot(t0) + r * w0, kt = 1.0 / m + r * r / I;
    const double jt = -pbtest::sign_of(u) * std::min(std::abs(u) / kt, f * std::abs(jn));
    const Vec2 v1 = v0 + (jn * n + jt * t0) / m;
    const double w1 = w0 + r * jt / I;
    CHECK(pbtest::close(s.velocity[0], v1, v0.norm(), 1e-12));
    CHECK(pbtest::close(s.omega[0] * r, w1 * r, v0.norm(), 1e-12));
    CHECK(sim.counters().wall_hits == 1);
}

TEST_CASE("obstacles: a particle hitting the tip of a segment is deflected along the line to the corner") {
    // physics.md 10.1: an end point is a corner of infinite mass; the normal
    // points from the centre at contact to the tip. Frictionless, elastic: the
    // normal component of v is reversed. The time-stepped contact is found a
    // fraction of a step late: the centre is then at most |v| dt = 1e-6 m past
    // the exact contact, which turns the normal by about that over the
    // lateral offset's sine term; 1e-3 of the speed bounds it with margin.
    const double r = 0.01;
    const Vec2 tip(0.5, 0.5), v0(1.0, 0.0);
    const double offset = 0.006;  // impact parameter: the centre's line passes 6 mm above the tip
    const Vec2 x0(0.4, 0.5 + offset);
    pb::Scene scene = pbtest::single_particle_scene(r, 2500.0, x0, v0, 0.0, 1.0);
    scene.integrator.dt = 1e-6;
    scene.walls.push_back(segment(tip, Vec2(0.5, 0.2)));  // a vertical baffle below the tip
    scene.walls.back().restitution = 1.0;
    scene.walls.back().friction = 0.0;
    pb::Simulation sim(scene);
    while (sim.counters().wall_hits == 0 && sim.state().time < 0.2) sim.step();
    REQUIRE(sim.counters().wall_hits == 1);
    // exact contact: the centre at distance r from the tip on its line
    const double dx = std::sqrt(r * r - offset * offset);
    const Vec2 n = (tip - Vec2(tip.x() - dx, x0.y())) / r;
    const Vec2 v1 = v0 - 2.0 * n.dot(v0) * n;
    CHECK(pbtest::close(sim.state().velocity[0], v1, v0.norm(), 1e-3));
    CHECK(sim.state().velocity[0].y() > 0.5);  // deflected upwards, over the tip (not the segment's normal, +-x)
}

TEST_CASE("obstacles: rolling along a polyline of collinear segments keeps the speed (no ghost collisions)") {
    // Ten collinear segments at y = 0.3 under gravity; a sphere rolling at
    // 0.5 m/s crosses nine joints. A coarse step (dt = 1e-3 s) sinks it
    // g dt^2 = 1e-5 m a step, so a vertex reported as a corner as well as the
    // neighbour's interior would be met at a joint with the normal tilted by up
    // to sqrt(2 r g dt^2)/r ~ 0.04 and knock ~1e-3 m/s off the speed; with one
    // contact per vertex the motion is the level floor's, so the speed is kept
    // to round-off (1e-9).
    const double r = 0.01, v0 = 0.5;
    // started so that a step ends 0.27 mm before each joint (inside that
    // window), not on it, where any normal would be vertical
    pb::Scene scene = pbtest::single_particle_scene(r, 2500.0, Vec2(0.10023, 0.3 + r), Vec2(v0, 0.0), -v0 / r, 1.2);
    scene.forces.gravity = Vec2(0.0, -9.81);
    scene.integrator.dt = 1e-3;
    pb::WallParams chain;
    chain.kind = pb::WallShape::Polyline;
    for (int k = 0; k <= 10; ++k) chain.points.push_back(Vec2(0.05 + 0.1 * k, 0.3));
    chain.friction = 0.5;
    chain.restitution = 0.5;
    scene.walls.push_back(chain);
    pb::Simulation sim(scene);
    const pb::Vec2 start = sim.state().position[0];
    while (sim.state().position[0].x() < 0.95 && sim.state().time < 3.0) sim.step();
    REQUIRE(sim.state().position[0].x() - start.x() > 0.8);  // it crossed the joints
    CHECK(std::abs(sim.state().velocity[0].x() - v0) < 1e-9 * v0);
    CHECK(std::abs(sim.state().velocity[0].y()) < 1e-9 * v0 + 9.81 * 1e-3);
    CHECK(std::abs(sim.state().position[0].y() - (0.3 + r)) < 1e-6);
}

TEST_CASE("obstacles: a concave corner gives two contacts, a convex vertex one") {
    // BoundaryModel's chain rule read directly: a particle in the crook of an
    // L touches both legs (two interior normals); one outside the convex
    // corner of the same chain touches the vertex once (the owner's corner).
    pb::Scene scene;
    scene.box.width = scene.box.height = 1.0;
    pb::WallParams l;
    l.kind = pb::WallShape::Polyline;
    l.points = {Vec2(0.2, 0.5), Vec2(0.5, 0.5), Vec2(0.5, 0.8)};
    scene.walls.push_back(l);
    pb::BoundaryModel boundary(scene);
    const double r = 0.01;
    auto contacts = [&](const Vec2& x) {
        std::vector<pb::WallGap> found;
        boundary.for_each_obstacle_contact(x, x, r, [&](std::size_t, const pb::WallGap& c) { found.push_back(c); });
        return found;
    };
    const auto crook = contacts(Vec2(0.5 - 0.009, 0.5 + 0.009));
    REQUIRE(crook.size() == 2);
    CHECK(crook[0].normal.isApprox(Vec2(0.0, -1.0)));
    CHECK(crook[1].normal.isApprox(Vec2(1.0, 0.0)));
    const Vec2 outside(0.5 + 0.006, 0.5 - 0.006);
    const auto corner = contacts(outside);
    REQUIRE(corner.size() == 1);
    CHECK(corner[0].normal.isApprox((Vec2(0.5, 0.5) - outside).normalized()));
    CHECK(corner[0].gap == doctest::Approx(0.006 * std::sqrt(2.0) - r));
    // beside the joint of two collinear pieces: one contact, the level normal
    pb::WallParams line;
    line.kind = pb::WallShape::Polyline;
    line.points = {Vec2(0.1, 0.2), Vec2(0.3, 0.2), Vec2(0.5, 0.2)};
    scene.walls = {line};
    boundary.build(scene);
    for (double dx : {-1e-3, -1e-7, 0.0, 1e-7, 1e-3}) {
        const auto joint = contacts(Vec2(0.3 + dx, 0.2 + r - 1e-8));
        REQUIRE(joint.size() == 1);
        CHECK(joint[0].normal.isApprox(Vec2(0.0, -1.0), 1e-12));
    }
}

TEST_CASE("obstacles: no centre crosses a wall or leaves the box in random obstacle scenes") {
    // Random segments, capsules, polylines and polygons; particles thrown at up
    // to 40 m/s with dt up to 1e-3 s (4 cm a step: four radii), under gravity,
    // with and without friction. After every step the path of every centre
    // from its previous position must cross no segment, and the centre must
    // be in the box. The swept test allows any speed, so there is no limit to
    // respect here.
    pb::Rng rng(20240611);
    for (int scene_index = 0; scene_index < 12; ++scene_index) {
        pb::Scene scene;
        scene.name = "obstacle-soak";
        scene.box.width = scene.box.height = 1.0;
        scene.particles.count = 40;
        scene.particles.radius = 0.01;
        scene.particles.layout = pb::Layout::Random;
        scene.particles.max_speed = rng.uniform(1.0, 40.0);
        scene.particles.seed = 100 + scene_index;
        scene.forces.gravity = scene_index % 2 ? Vec2(0.0, -9.81) : Vec2(0.0, 0.0);
        scene.collision.wall_friction = scene_index % 3 ? 0.5 : 0.0;
        scene.integrator.dt = std::pow(10.0, rng.uniform(-5.0, -3.0));
        scene.run.stop_at_ubar = 0.0;
        for (int k = 0; k < 4; ++k) {
            pb::WallParams w;
            const int kind = static_cast<int>(rng.uniform(0.0, 3.0));
            w.kind = kind == 0 ? pb::WallShape::Segment : kind == 1 ? pb::WallShape::Polyline : pb::WallShape::Polygon;
            const int points = kind == 0 ? 2 : 3 + static_cast<int>(rng.uniform(0.0, 3.0));
            const Vec2 centre(rng.uniform(0.2, 0.8), rng.uniform(0.2, 0.8));
            for (int p = 0; p < points; ++p) {
                const double angle = 2.0 * kPi * p / points + rng.uniform(0.0, 0.5);
                w.points.push_back(centre + rng.uniform(0.05, 0.2) * Vec2(std::cos(angle), std::sin(angle)));
            }
            w.thickness = rng.uniform(0.0, 1.0) < 0.3 ? rng.uniform(0.0, 0.01) : 0.0;
            scene.walls.push_back(w);
        }
        pb::Simulation sim(scene);
        const pb::BoundaryModel& boundary = sim.boundary();
        std::vector<Vec2> before = sim.state().position;
        const int steps = 1500;
        int crossings = 0, outside = 0;
        for (int k = 0; k < steps; ++k) {
            sim.step();
            const auto& s = sim.state();
            for (std::size_t i = 0; i < s.size(); ++i) {
                outside += !boundary.inside(s.position[i]);
                for (std::size_t e = boundary.first_obstacle(); e < boundary.wall_count(); ++e) {
                    const auto& w = boundary.walls()[e];
                    crossings += path_crosses(before[i], s.position[i], w.a, w.b);
                }
            }
            before = s.position;
        }
        INFO("scene " << scene_index << ", dt = " << scene.integrator.dt << ", speed " << scene.particles.max_speed);
        CHECK(crossings == 0);
        CHECK(outside == 0);
        CHECK(pbtest::all_finite(sim.state()));
    }
}
