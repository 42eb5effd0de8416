// Event-driven stepping (core/event_driven.hpp, physics.md 7.4): impacts at
// the exact instant of contact, exact free flight (straight lines, parabolas
// under gravity) in between. The tests check the event times against closed
// forms, the conservation laws of elastic gases to round-off, the grid of cells
// against brute force, the resting and TC rules that keep inelastic collapse
// finite, Haff's law (physics.md 8), and the agreement with time stepping.

#include "test_helpers.hpp"

#include "core/event_driven.hpp"
#include "core/run_loop.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

using pb::Vec2;
using pbtest::kPi;

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

pb::ExplicitParticle particle_at(double x, double y, double vx = 0.0, double vy = 0.0, double omega = 0.0) {
    pb::ExplicitParticle p;
    p.x = x;
    p.y = y;
    p.vx = vx;
    p.vy = vy;
    p.omega = omega;
    return p;
}

// A box with the given explicit particles (radius 0.02 m, glass), elastic and
// frictionless unless a test says otherwise, event-driven.
pb::Scene explicit_scene(double width, double height, const std::vector<pb::ExplicitParticle>& ps) {
    pb::Scene s;
    s.name = "test-event-driven";
    s.box.width = width;
    s.box.height = height;
    s.particles.radius = 0.02;
    s.particles.density = 2500.0;
    for (auto p : ps) {
        p.radius = s.particles.radius;
        p.density = s.particles.density;
        s.explicit_particles.push_back(p);
    }
    s.collision.restitution = 1.0;
    s.collision.friction = 0.0;
    s.collision.wall_restitution = 1.0;
    s.collision.wall_friction = 0.0;
    s.integrator.method = pb::Integrator::EventDriven;
    s.run.stop_at_ubar = 0.0;
    return s;
}

// N generated particles: elastic, frictionless, random layout.
pb::Scene gas_scene(int n, double radius, double box, pb::Boundary boundary, std::uint64_t seed) {
    pb::Scene s;
    s.name = "test-gas";
    s.box.width = box;
    s.box.height = box;
    s.box.set_boundary(boundary);
    s.particles.count = n;
    s.particles.radius = radius;
    s.particles.layout = pb::Layout::Random;
    s.particles.velocity_distribution = pb::VelocityDistribution::Maxwell;
    s.particles.max_speed = 1.0;
    s.particles.seed = seed;
    s.collision.restitution = 1.0;
    s.collision.friction = 0.0;
    s.collision.wall_restitution = 1.0;
    s.collision.wall_friction = 0.0;
    s.integrator.method = pb::Integrator::EventDriven;
    s.run.stop_at_ubar = 0.0;
    return s;
}

double total_kinetic(const pb::State& s) { return pb::kinetic_energy(s).total(); }

double momentum_scale(const pb::State& s) {
    double p = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) p += s.mass[i] * s.velocity[i].norm();
    return p;
}

double potential(const pb::State& s, const Vec2& g) {
    double pe = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) pe -= s.mass[i] * g.dot(s.position[i]);
    return pe;
}

std::vector<pb::EventRecord> of_kind(const std::vector<pb::EventRecord>& log, pb::EventRecord::Kind kind) {
    std::vector<pb::EventRecord> out;
    for (const auto& r : log)
        if (r.kind == kind) out.push_back(r);
    return out;
}

}  // namespace

TEST_CASE("event-driven: a head-on pair meets at the analytic time and exchanges velocities") {
    // Two equal spheres on the line y = 0.5, centres 0.4 m apart, approaching
    // at 1 + 0.5 = 1.5 m/s: they touch when the gap 0.4 - 2r = 0.36 m has
    // closed, at t* = 0.36/1.5 = 0.24 s. With e = 1, f = 0 and equal masses a
    // head-on impact exchanges the velocities (physics.md 4, item 10).
    for (const Vec2& g : {Vec2(0.0, 0.0), Vec2(0.0, -9.81), Vec2(3.0, -7.0)}) {
        CAPTURE(g.transpose());
        // Under a uniform gravity both fall alike: the relative motion is
        // the same straight line, so the impact time is the same (the box is
        // tall, and centred high, so that no wall is reached).
        pb::Scene scene = explicit_scene(100.0, 100.0, {particle_at(50.3, 50.5, 1.0, 0.0), particle_at(50.7, 50.5, -0.5, 0.0)});
        scene.forces.gravity = g;
        pb::State s = pb::make_initial_state(scene);
        pb::EventDrivenStepper ed(scene, s);
        std::vector<pb::EventRecord> log;
        ed.set_event_log(&log);
        ed.advance_to(s, 0.3);
        REQUIRE(log.size() == 1);
        CHECK(log[0].kind == pb::EventRecord::Pair);
        CHECK(std::abs(log[0].time - 0.24) <= 1e-12 * 0.24);
        CHECK(log[0].normal_speed == doctest::Approx(1.5).epsilon(1e-12));
        // after the impact, 0.06 s of free flight with the exchanged velocities
        const double t = 0.3, dt = 0.06;
        CHECK(pbtest::close(s.velocity[0], Vec2(-0.5, 0.0) + g * t, 1.0, 1e-12));
        CHECK(pbtest::close(s.velocity[1], Vec2(1.0, 0.0) + g * t, 1.0, 1e-12));
        const Vec2 contact1 = Vec2(50.3 + 0.24, 50.5) + 0.5 * g * 0.24 * 0.24;
        CHECK(pbtest::close(s.position[0], contact1 + Vec2(-0.5, 0.0) * dt + g * 0.24 * dt + 0.5 * g * dt * dt, 1.0, 1e-12));
        CHECK(s.time == 0.3);
        CHECK(ed.collisions() == 1);
        CHECK(ed.wall_hits() == 0);
    }
}

TEST_CASE("event-driven: bounce times of a dropped ball follow physics.md 5.8, and it comes to rest at t_inf") {
    // The built-in bounce scene: r = 0.02 m dropped from rest at y = 0.5 m,
    // h0 = 0.48 m above its resting height, g = 9.81, e_w = 0.8, f_w = 0.
    // Impacts at t_k = t1 [1 + 2 (e + ... + e^(k-1))], t1 = sqrt(2 h0/g); the
    // geometric series ends at t_inf = t1 (1 + e)/(1 - e). Each flight is
    // computed in closed form (the floor root of physics.md 7.4), so the times
    // are exact to round-off. The resting rule ends the infinite series: once a
    // rebound would rise less than 1e-9 r (speed v_rest = sqrt(2 g 1e-9 r) =
    // 2e-5 m/s) the ball is put at rest, at most 2 v_rest/(g (1 - e)) = 2e-5 s
    // before t_inf, after about 50 bounces.
    pb::Scene scene = pb::load_scene("bounce", {"integrator.method=\"event-driven\""});
    REQUIRE(scene.integrator.method == pb::Integrator::EventDriven);
    const double e = scene.collision.wall_restitution, g = 9.81, r = scene.particles.radius;
    REQUIRE(e == 0.8);
    REQUIRE(scene.forces.gravity == Vec2(0.0, -g));
    pb::State s = pb::make_initial_state(scene);
    const double h0 = s.position[0].y() - r;
    const double t1 = std::sqrt(2.0 * h0 / g);
    const double t_inf = t1 * (1.0 + e) / (1.0 - e);
    CHECK(t_inf == doctest::Approx(2.815).epsilon(1e-3));

    pb::EventDrivenStepper ed(scene, s);
    std::vector<pb::EventRecord> log;
    ed.set_event_log(&log);
    ed.advance_to(s, scene.run.t_max);  // 3 s: the run completes
    const auto hits = of_kind(log, pb::EventRecord::Wall);
    REQUIRE(hits.size() >= 5);
    double sum = 0.0, ek = 1.0;
    for (int k = 1; k <= 5; ++k) {
        const double tk = t1 * (1.0 + 2.0 * sum);
        CAPTURE(k);
        CHECK(hits[k - 1].other == 2);  // the floor
        CHECK(std::abs(hits[k - 1].time - tk) <= 1e-9 * tk);
        // impact speeds e^(k-1) sqrt(2 g h0)
        CHECK(hits[k - 1].normal_speed == doctest::Approx(ek * std::sqrt(2.0 * g * h0)).epsilon(1e-9));
        ek *= e;
        sum += ek;
    }
    // a finite number of events, the last of which puts it at rest just before t_inf
    const double v_rest = std::sqrt(2.0 * g * pb::EventDrivenStepper::kRestHeight * r);
    CHECK(hits.size() < 100);
    CHECK(hits.back().rest);
    CHECK(ed.stats().rests == 1);
    CHECK(hits.back().time < t_inf);
    CHECK(t_inf - hits.back().time < 2.0 * v_rest / (g * (1.0 - e)) + 1e-9);
    MESSAGE("bounce: " << hits.size() << " impacts, at rest " << t_inf - hits.back().time << " s before t_inf");
    // then it lies still: exactly on the floor, not moving, no more events
    CHECK(ed.resting(0) == 4u);
    CHECK(s.position[0].y() == r);
    CHECK(s.velocity[0] == Vec2::Zero());
    CHECK(s.time == scene.run.t_max);
    const auto before = log.size();
    ed.advance_to(s, 10.0);
    CHECK(log.size() == before);
    CHECK(s.position[0].y() == r);
}

TEST_CASE("event-driven: a bouncing ball with horizontal speed rests on the floor and then slides") {
    // f_w = 0: the floor never changes v_x, so the ball bounces along, comes
    // to rest at t_inf (same series as above) and slides on at v_x, constrained
    // to y = r; the elastic side walls reflect it, still resting.
    pb::Scene scene = explicit_scene(1.0, 1.0, {particle_at(0.5, 0.3, 0.37, 0.0)});
    scene.forces.gravity = Vec2(0.0, -9.81);
    scene.collision.wall_restitution = 0.5;
    pb::State s = pb::make_initial_state(scene);
    pb::EventDrivenStepper ed(scene, s);
    const double t1 = std::sqrt(2.0 * 0.28 / 9.81), t_inf = t1 * 1.5 / 0.5;
    ed.advance_to(s, t_inf + 0.01);
    CHECK(ed.resting(0) == 4u);
    CHECK(s.position[0].y() == 0.02);
    CHECK(s.velocity[0].y() == 0.0);
    CHECK(std::abs(s.velocity[0].x()) == doctest::Approx(0.37).epsilon(1e-12));
    ed.advance_to(s, 20.0);  // several side-wall hits later (each halves v_x: e_w = 0.5)
    CHECK(ed.resting(0) == 4u);
    CHECK(s.position[0].y() == 0.02);
    CHECK(s.velocity[0].y() == 0.0);
    const double halvings = std::log2(0.37 / std::abs(s.velocity[0].x()));
    CHECK(halvings >= 2.0 - 1e-9);
    CHECK(std::abs(halvings - std::round(halvings)) < 1e-9);
    CHECK(s.position[0].x() >= 0.02);
    CHECK(s.position[0].x() <= 0.98);
    CHECK(ed.wall_hits() < 200);
}

TEST_CASE("event-driven: a ball falling onto a resting ball hits it at the analytic time") {
    // The lower ball starts on the floor at rest: it is put at rest at t = 0,
    // so it no longer accelerates, and the pair's relative motion is a parabola
    // (the quartic branch of the pair prediction). The upper one, dropped from
    // rest at height y0 with a horizontal offset dx, touches when its centre is
    // sqrt(s^2 - dx^2) above the lower one's: t = sqrt(2 (y0 - r - sqrt(s^2 - dx^2))/g).
    const double r = 0.02, g = 9.81, y0 = 0.4;
    for (double dx : {0.0, 0.013, 0.031}) {
        CAPTURE(dx);
        pb::Scene scene = explicit_scene(1.0, 1.0, {particle_at(0.5, r), particle_at(0.5 + dx, y0)});
        scene.forces.gravity = Vec2(0.0, -g);
        pb::State s = pb::make_initial_state(scene);
        pb::EventDrivenStepper ed(scene, s);
        std::vector<pb::EventRecord> log;
        ed.set_event_log(&log);
        const double sigma = 2.0 * r;
        const double t = std::sqrt(2.0 * (y0 - r - std::sqrt(sigma * sigma - dx * dx)) / g);
        ed.advance_to(s, t - 1e-6);
        CHECK(ed.resting(0) == 4u);  // put at rest at t = 0, without an impact
        CHECK(ed.wall_hits() == 0);
        CHECK(s.position[0] == Vec2(0.5, r));
        ed.advance_to(s, 0.3);
        const auto pairs = of_kind(log, pb::EventRecord::Pair);
        REQUIRE(!pairs.empty());
        CHECK(std::abs(pairs[0].time - t) <= 1e-12 * t);
        CHECK(pairs[0].normal_speed == doctest::Approx(g * t * std::sqrt(sigma * sigma - dx * dx) / sigma).epsilon(1e-9));
        CHECK(pbtest::all_finite(s));
        CHECK(pbtest::max_pair_overlap(s, scene.box) < 1e-9);
    }
}

TEST_CASE("event-driven: an elastic gas keeps its kinetic energy to round-off over 10^6 events") {
    // e = e_w = 1, f = f_w = 0, no forces: every impact conserves energy
    // exactly, free flight too, so only round-off changes it (1e-16 per
    // impact, a random walk: ~1e-13 after 10^6). Also a speed benchmark.
    pb::Scene scene = gas_scene(200, 0.01, 1.0, pb::Boundary::Walls, 7);
    pb::State s = pb::make_initial_state(scene);
    const double E0 = total_kinetic(s);
    pb::EventDrivenStepper ed(scene, s);
    const auto t0 = Clock::now();
    double t = 0.0;
    while (ed.collisions() + ed.wall_hits() < 1000000) ed.advance_to(s, t += 1.0);
    const double wall = seconds_since(t0);
    const auto& st = ed.stats();
    MESSAGE("elastic gas N = 200: " << st.collisions << " collisions, " << st.wall_hits << " wall hits, "
                                    << st.cell_crossings << " cell crossings (grid " << ed.cells_x() << " x "
                                    << ed.cells_y() << "), " << st.stale << " stale, in " << wall << " s: "
                                    << (st.collisions + st.wall_hits) / wall << " impacts/s, "
                                    << st.events() / wall << " events/s; t = " << s.time << " s");
    CHECK(std::abs(total_kinetic(s) - E0) <= 1e-10 * E0);
    CHECK(pbtest::all_finite(s));
    CHECK(pbtest::max_pair_overlap(s, scene.box) < 1e-9);
    // (the TC rule acts on the odd impact that follows another within 1e-5 s,
    // a triple encounter; with e = 1 and f = 0 it changes nothing)
    CHECK(st.elastic_tc < 1e-3 * st.collisions);
    for (std::size_t i = 0; i < s.size(); ++i) {
        CHECK(s.position[i].x() >= 0.01);
        CHECK(s.position[i].x() <= 0.99);
        CHECK(s.position[i].y() >= 0.01);
        CHECK(s.position[i].y() <= 0.99);
    }
}

TEST_CASE("event-driven: a periodic elastic gas conserves momentum and energy") {
    // No walls: nothing takes momentum, and pair impulses cancel exactly in
    // pairs (up to round-off). A dense gas (phi = 0.3) and a dilute one.
    for (double radius : {0.02, 0.005}) {
        CAPTURE(radius);
        pb::Scene scene = gas_scene(400, radius, 1.0, pb::Boundary::Periodic, 3);
        pb::State s = pb::make_initial_state(scene);
        const Vec2 P0 = pb::total_momentum(s);
        const double E0 = total_kinetic(s), scale = momentum_scale(s);
        pb::EventDrivenStepper ed(scene, s);
        double t = 0.0;
        while (ed.collisions() < 200000) ed.advance_to(s, t += 0.5);
        CHECK(pbtest::close(pb::total_momentum(s), P0, scale, 1e-12));
        CHECK(std::abs(total_kinetic(s) - E0) <= 1e-11 * E0);
        CHECK(pbtest::max_pair_overlap(s, scene.box) < 1e-9);
        for (const auto& x : s.position) {
            CHECK(x.x() >= 0.0);
            CHECK(x.x() < 1.0);
            CHECK(x.y() >= 0.0);
            CHECK(x.y() < 1.0);
        }
    }
}

TEST_CASE("event-driven: an elastic gas under gravity keeps kinetic plus potential energy") {
    // Parabolic flights, floor and ceiling roots (physics.md 7.4), pair times
    // of straight relative motion: E = K + m g y is constant to round-off as
    // long as nobody rests (the energy is far above that).
    for (const Vec2& g : {Vec2(0.0, -9.81), Vec2(2.0, -5.0)}) {
        CAPTURE(g.transpose());
        pb::Scene scene = gas_scene(150, 0.01, 1.0, pb::Boundary::Walls, 11);
        scene.particles.max_speed = 3.0;
        scene.forces.gravity = g;
        pb::State s = pb::make_initial_state(scene);
        const double E0 = total_kinetic(s) + potential(s, g);
        pb::EventDrivenStepper ed(scene, s);
        ed.advance_to(s, 20.0);
        MESSAGE("gravity gas: " << ed.collisions() << " collisions, " << ed.wall_hits() << " wall hits");
        CHECK(ed.collisions() > 10000);
        CHECK(ed.stats().rests == 0);
        const double E = total_kinetic(s) + potential(s, g);
        CHECK(std::abs(E - E0) <= 1e-10 * total_kinetic(s));
        CHECK(pbtest::max_pair_overlap(s, scene.box) < 1e-9);
    }
}

TEST_CASE("event-driven: the grid of cells gives the same events as brute force") {
    // The cells only decide which pairs are predicted; a correct grid finds
    // every impact brute force finds, at the same times. Chaos amplifies the
    // round-off of the different update histories (crossings bring particles
    // up to date at other instants): the times drift apart from 1e-17 s by a
    // factor ~10 per 50 impacts in the dilute gas, to ~1e-7 s after 500. So
    // compare the first 500 impacts (a few per particle): same partners in the
    // same order, times within 1e-6 s; walls and periodic, dilute and dense.
    for (auto boundary : {pb::Boundary::Walls, pb::Boundary::Periodic}) {
        for (double radius : {0.004, 0.02}) {
            CAPTURE(static_cast<int>(boundary));
            CAPTURE(radius);
            pb::Scene scene = gas_scene(300, radius, 1.0, boundary, 5);
            scene.collision.restitution = 0.9;
            scene.collision.friction = 0.3;
            scene.collision.wall_restitution = 0.7;
            scene.collision.wall_friction = 0.2;
            scene.particles.max_omega = 5.0;
            pb::State a = pb::make_initial_state(scene), b = a;
            pb::EventDrivenStepper grid(scene, a);
            pb::EventDrivenStepper brute(scene, b, pb::EventDrivenStepper::Options{true});
            REQUIRE(grid.cells_x() > 4);
            REQUIRE(brute.cells_x() == 1);
            std::vector<pb::EventRecord> la, lb;
            grid.set_event_log(&la);
            brute.set_event_log(&lb);
            const double T = radius == 0.02 ? 0.06 : 0.5;
            grid.advance_to(a, T);
            brute.advance_to(b, T);
            CHECK(grid.stats().cell_crossings > 0);
            REQUIRE(la.size() > 300);
            const std::size_t n = std::min<std::size_t>(500, std::min(la.size(), lb.size()));
            // a pair impact is logged under the particle that predicted it: compare unordered
            auto same = [](const pb::EventRecord& x, const pb::EventRecord& y) {
                if (x.kind != y.kind || std::abs(x.time - y.time) > 1e-6) return false;
                if (x.kind == pb::EventRecord::Wall) return x.i == y.i && x.other == y.other;
                return std::min(x.i, x.other) == std::min(y.i, y.other) && std::max(x.i, x.other) == std::max(y.i, y.other);
            };
            std::size_t agree = 0;
            while (agree < n && same(la[agree], lb[agree])) ++agree;
            MESSAGE("grid vs brute force: " << agree << " of " << la.size() << " / " << lb.size() << " impacts agree");
            CHECK(agree == n);
        }
    }
}

TEST_CASE("event-driven: the TC model keeps a collapsing triple finite") {
    // Three spheres on a line, the middle one at rest, the outer ones closing
    // in (at 1 and 0.5 m/s), e = 0.05 < 7 - 4 sqrt 3 = 0.072: with a constant e
    // the impacts 1-2, 2-3, 1-2, ... come ever faster, their intervals shrinking
    // geometrically, and the three would collide infinitely often before
    // t = 0.36 s (inelastic collapse, McNamara & Young). The TC rule makes an
    // impact within t_c = 1e-5 s of a particle's last one elastic, which ends
    // the cascade after a handful of impacts. Without it (tc_time = 0) the
    // cascade runs down to relative speeds of round-off and the three move on
    // as one, touching; the contact slack still lets the run complete.
    for (double tc : {1e-5, 0.0}) {
        CAPTURE(tc);
        pb::Scene scene = explicit_scene(
            10.0, 10.0, {particle_at(4.8, 5.0, 1.0, 0.0), particle_at(5.0, 5.0), particle_at(5.3, 5.0, -0.5, 0.0)});
        scene.collision.restitution = 0.05;
        scene.collision.tc_time = tc;
        pb::State s = pb::make_initial_state(scene);
        const double E0 = total_kinetic(s);
        const Vec2 P0 = pb::total_momentum(s);
        pb::EventDrivenStepper ed(scene, s);
        std::vector<pb::EventRecord> log;
        ed.set_event_log(&log);
        ed.advance_to(s, 1.0);
        MESSAGE("collapse, tc = " << tc << ": " << ed.collisions() << " impacts, " << ed.stats().elastic_tc
                                  << " made elastic by TC, last at t = " << log.back().time << " s");
        REQUIRE(log.size() >= 6);
        // the cascade: each interval well under half the one before
        for (int k = 3; k < 6; ++k) CHECK(log[k + 1].time - log[k].time < 0.5 * (log[k].time - log[k - 1].time));
        if (tc > 0.0) {
            CHECK(ed.collisions() < 20);
            CHECK(ed.stats().elastic_tc > 0);
            CHECK(log.back().time < 0.36);
        } else {
            CHECK(ed.collisions() < 200);
            CHECK(ed.stats().elastic_tc == 0);
            // the three move on together at the centre-of-mass velocity
            for (int i = 0; i < 3; ++i) CHECK(s.velocity[i].x() == doctest::Approx(0.5 / 3.0).epsilon(1e-9));
        }
        CHECK(total_kinetic(s) <= E0);
        CHECK(pbtest::close(pb::total_momentum(s), P0, 1.0, 1e-12));
        CHECK(pbtest::max_pair_overlap(s, scene.box) < 1e-9);
        CHECK(pbtest::all_finite(s));
    }
}

TEST_CASE("event-driven: a tilted gravity puts a ball to rest in the corner") {
    // Gravity (-3, -9): the ball ends up on the floor and against the left
    // wall, both rules of rest acting, and the run completes.
    pb::Scene scene = explicit_scene(1.0, 1.0, {particle_at(0.6, 0.5, 0.5, 0.0, 2.0)});
    scene.forces.gravity = Vec2(-3.0, -9.0);
    scene.collision.wall_restitution = 0.6;
    scene.collision.wall_friction = 0.3;
    pb::State s = pb::make_initial_state(scene);
    pb::EventDrivenStepper ed(scene, s);
    ed.advance_to(s, 30.0);
    CHECK(ed.resting(0) == (1u | 4u));
    CHECK(s.position[0] == Vec2(0.02, 0.02));
    CHECK(s.velocity[0] == Vec2::Zero());
    CHECK(ed.wall_hits() < 2000);
}

TEST_CASE("event-driven: Haff's law on a periodic box, tau = 1.022 x 4 tau_H (physics.md 8)") {
    // The built-in haff scene (N = 1000, phi = 0.05, e = 0.9, f = 0, periodic,
    // Maxwellian start with U0 = 1 m/s), event-driven, through Simulation and
    // run_simulation (dt = 1 ms only sets how often Ubar is looked at).
    // Kinetic theory: tau = 4 tau_H, tau_H = pi sigma/(2 sqrt 2 (1 - e^2) phi g2 U0);
    // reference event-driven runs (64 of them) measured 1.022 +- 0.002 times
    // that, the excess from velocity correlations and the non-Maxwellian HCS
    // (physics.md 8.3), with a run-to-run scatter of 1.5-2 %. 12 seeds here
    // (~2 s): the mean has sigma ~0.5 %, so 1.022 within 2 % (4 sigma); each
    // run within 7 %. The collision count at tau follows
    // C = (4/(1 - e^2)) ln(1 + tau/tau_H) per particle (within 5 %).
    const double e = 0.9, U0 = 1.0;
    std::vector<double> ratios;
    const auto t0 = Clock::now();
    std::int64_t events = 0;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        pb::Scene s = pb::load_scene("haff", {"particles.seed=" + std::to_string(seed), "integrator.dt=0.001",
                                              "integrator.method=\"event-driven\""});
        REQUIRE(s.collision.restitution == e);
        const int N = s.particles.count;
        const double r = s.particles.radius;
        const double phi = N * kPi * r * r / (s.box.width * s.box.height);
        const double g2 = (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi));
        const double tau_H = kPi * 2.0 * r / (2.0 * std::sqrt(2.0) * (1.0 - e * e) * phi * g2 * U0);
        pb::Simulation sim(s);
        const pb::RunResult res = pb::run_simulation(sim, {});
        REQUIRE(res.tau.has_value());
        ratios.push_back(*res.tau / (4.0 * tau_H));
        const double per_particle = 2.0 * sim.counters().collisions / N;
        const double expected_c = 4.0 / (1.0 - e * e) * std::log(1.0 + *res.tau / tau_H);
        CAPTURE(seed);
        CHECK(ratios.back() == doctest::Approx(1.022).epsilon(0.07));
        CHECK(per_particle == doctest::Approx(expected_c).epsilon(0.05));
        CHECK(sim.counters().wall_hits == 0);
        events += sim.counters().collisions;
    }
    double mean = 0.0, var = 0.0;
    for (double q : ratios) mean += q / ratios.size();
    for (double q : ratios) var += (q - mean) * (q - mean) / (ratios.size() - 1);
    MESSAGE("Haff (event-driven): tau / 4 tau_H = " << mean << " +- " << std::sqrt(var / ratios.size())
                                                    << " (scatter per run " << std::sqrt(var) << ", " << ratios.size()
                                                    << " seeds, " << events << " collisions), " << seconds_since(t0)
                                                    << " s");
    CHECK(mean == doctest::Approx(1.022).epsilon(0.02));
}

TEST_CASE("event-driven: time stepping converges to it at first order (friction scene, 3 s)") {
    // The built-in friction scene (35 spheres, e = e_w = 0.8, f = f_w = 0.5,
    // spins, no forces) over its first 3 s: 9 pair impacts and 12 wall hits,
    // about one per particle, before chaos amplifies differences. The
    // time-stepped code (symplectic Euler, sequential impulses) finds each
    // impact up to one step late, at an overlap of order v dt, which shifts
    // the contact normal, the impact time and so the state by O(dt)
    // (physics.md 7.3). So the largest difference of any position, velocity
    // and spin from the event-driven state must shrink in proportion to dt.
    // Measured (seed 1): positions 2.4e-4, 2.0e-5, 3.4e-6 m at dt = 1e-3,
    // 1e-4, 1e-5 s; seed 2 (17 impacts, more amplification by successive
    // impacts): velocities 7.7e-4, 1.7e-4, 1.5e-5 m/s. Checked: below
    // 3 dt (in m and m/s: speeds are ~0.1 m/s, so a step's worth of flight
    // is 0.1 dt, amplified by the impacts since), and a tenfold smaller dt
    // gains at least a factor 4 at every level (first order). The
    // same physics (Crowe pair and wall impulses with friction and spin) on
    // both sides; a wrong normal, tangent sign or missed impact would leave
    // an O(1) difference that does not shrink.
    const double T = 3.0;
    for (int seed : {1, 2}) {
        CAPTURE(seed);
        const std::string seed_set = "particles.seed=" + std::to_string(seed);
        pb::Simulation ed(pb::load_scene("friction", {seed_set, "integrator.method=\"event-driven\"", "integrator.dt=0.01"}));
        while (ed.state().time < T - 1e-9) ed.step();
        CHECK(ed.counters().collisions >= 5);
        CHECK(ed.counters().wall_hits >= 5);
        double previous = 0.0;
        for (double dt : {1e-3, 1e-4, 1e-5}) {
            CAPTURE(dt);
            pb::Simulation ts(pb::load_scene("friction", {seed_set, "integrator.dt=" + std::to_string(dt)}));
            REQUIRE(ts.scene().integrator.method == pb::Integrator::SymplecticEuler);
            const long steps = std::lround(T / dt);
            for (long k = 0; k < steps; ++k) ts.step();
            const pb::State &a = ts.state(), &b = ed.state();
            REQUIRE(a.size() == b.size());
            double dx = 0.0, dv = 0.0, dw = 0.0;
            for (std::size_t i = 0; i < a.size(); ++i) {
                dx = std::max(dx, (a.position[i] - b.position[i]).norm());
                dv = std::max(dv, (a.velocity[i] - b.velocity[i]).norm());
                dw = std::max(dw, std::abs(a.omega[i] - b.omega[i]) * a.radius[i]);
            }
            const double worst = std::max({dx, dv * 1.0, dw});  // m, m/s over 1 s, m/s
            MESSAGE("dt = " << dt << ": max |dx| = " << dx << " m, |dv| = " << dv << " m/s, r|dw| = " << dw
                            << " m/s; impacts " << ts.counters().collisions << " / " << ed.counters().collisions);
            CHECK(ts.counters().collisions == ed.counters().collisions);
            CHECK(ts.counters().wall_hits == ed.counters().wall_hits);
            CHECK(worst < 3.0 * dt);
            if (previous > 0.0) CHECK(worst < previous / 4.0);
            previous = worst;
            const double ka = pb::kinetic_energy(a).total(), kb = pb::kinetic_energy(b).total();
            CHECK(std::abs(ka - kb) < 1e-2 * kb * dt / 1e-3);
        }
    }
}

TEST_CASE("event-driven: tau of the friction scene agrees with time stepping, over 32 seeds" * doctest::skip()) {
    // Statistical (run with --no-skip, ~10 s): with 35 particles and ~120 pair
    // impacts before tau, each run's tau scatters by ~10 % between methods
    // (chaos), so only the mean over many seeds is comparable. Measured:
    // tau(ED)/tau(SE, dt = 1e-4) = 1.015 +- 0.019 over 32 seeds.
    std::vector<double> ratios;
    for (int seed = 1; seed <= 32; ++seed) {
        double tau[2];
        for (int m = 0; m < 2; ++m) {
            pb::Simulation sim(pb::load_scene(
                "friction", {"particles.seed=" + std::to_string(seed),
                             m ? "integrator.method=\"event-driven\"" : "integrator.method=\"symplectic-euler\""}));
            const auto res = pb::run_simulation(sim, {});
            REQUIRE(res.tau.has_value());
            tau[m] = *res.tau;
        }
        ratios.push_back(tau[1] / tau[0]);
    }
    double mean = 0.0, var = 0.0;
    for (double q : ratios) mean += q / ratios.size();
    for (double q : ratios) var += (q - mean) * (q - mean) / (ratios.size() - 1);
    const double sem = std::sqrt(var / ratios.size());
    MESSAGE("tau(ED)/tau(SE) = " << mean << " +- " << sem);
    CHECK(std::abs(mean - 1.0) < 3.0 * sem + 0.01);
}

TEST_CASE("event-driven: through Simulation, steps, counters, angles and scene changes") {
    // Simulation::step() with integrator.method = "event-driven" advances by
    // exactly dt per step, counts the stepper's impacts, and keeps the angles
    // once (they advance by omega t: f = f_w = 0 never changes a spin).
    pb::Scene scene = gas_scene(100, 0.01, 1.0, pb::Boundary::Walls, 9);
    scene.particles.max_omega = 3.0;
    scene.integrator.dt = 0.01;
    pb::Simulation sim(scene);
    const pb::State s0 = sim.state();
    for (int k = 0; k < 100; ++k) sim.step();
    const pb::State& s = sim.state();
    CHECK(s.steps == 100);
    CHECK(s.time == doctest::Approx(1.0).epsilon(1e-12));
    CHECK(sim.counters().collisions > 50);
    CHECK(sim.counters().wall_hits > 50);
    for (std::size_t i = 0; i < s.size(); ++i) {
        CHECK(s.omega[i] == s0.omega[i]);
        CHECK(s.angle[i] == doctest::Approx(s0.angle[i] + s0.omega[i] * s.time).epsilon(1e-12));
    }
    // a new scene rebuilds the stepper; the counters carry on
    const auto collisions = sim.counters().collisions;
    pb::Scene inelastic = scene;
    inelastic.collision.restitution = 0.5;
    sim.set_scene(inelastic);
    const double E1 = total_kinetic(sim.state());
    for (int k = 0; k < 100; ++k) sim.step();
    CHECK(sim.counters().collisions > collisions);
    CHECK(total_kinetic(sim.state()) < E1);
    CHECK(sim.state().time == doctest::Approx(2.0).epsilon(1e-12));
    // edits of the state: a particle removed, then state_changed()
    sim.edit_state().remove_swap(0);
    sim.state_changed();
    for (int k = 0; k < 10; ++k) sim.step();
    CHECK(sim.state().size() == 99);
    CHECK(pbtest::all_finite(sim.state()));
    CHECK(pbtest::max_pair_overlap(sim.state(), scene.box) < 1e-9);
}

TEST_CASE("event-driven: the end-of-step synchronisation does update()'s arithmetic, signed zeros included") {
    // The sweep at the end of advance_to skips what cannot change (angles of
    // particles that do not turn, velocities under a zero acceleration) and
    // takes one acceleration and radius for all when they agree. Whatever it
    // skips, every particle must come out with the bits of x + dt (v + (dt/2) a),
    // v + dt a, angle + omega dt -- a -0 angle or velocity component plus a +0
    // increment is +0. Two free particles that meet nothing, with and without
    // gravity, equal and unequal radii (the general and the shortcut sweeps),
    // the second particle spinning or not (the -0 angle is then the only turn).
    for (const bool gravity : {false, true}) {
        for (const bool equal_radii : {true, false}) {
            for (const double spin : {2.0, 0.0}) {
                CAPTURE(gravity);
                CAPTURE(equal_radii);
                CAPTURE(spin);
                pb::Scene scene =
                    explicit_scene(1.0, 1.0, {particle_at(0.3, 0.6, 0.3, -0.0), particle_at(0.7, 0.6, 0.0, 0.1, spin)});
                if (gravity) scene.forces.gravity = Vec2(0.0, -9.81);
                pb::State s = pb::make_initial_state(scene);
                s.angle[0] = -0.0;  // omega 0: still a turn, to +0
                s.angle[1] = 0.25;
                if (!equal_radii) s.radius[1] = 0.03;
                const pb::State s0 = s;
                const Vec2 a = gravity ? Vec2(0.0, -9.81) : Vec2::Zero();
                pb::EventDrivenStepper ed(scene, s);
                for (const double T : {0.01, 0.02}) {
                    const pb::State before = s;
                    const double dt = T - before.time;
                    ed.advance_to(s, T);
                    REQUIRE(ed.collisions() + ed.wall_hits() == 0);
                    for (std::size_t i = 0; i < 2; ++i) {
                        CAPTURE(i);
                        const Vec2 x = before.position[i] + dt * (before.velocity[i] + (0.5 * dt) * a);
                        const Vec2 v = before.velocity[i] + dt * a;
                        const double angle = before.angle[i] + before.omega[i] * dt;
                        CHECK(s.position[i].x() == x.x());
                        CHECK(s.position[i].y() == x.y());
                        CHECK(s.velocity[i].x() == v.x());
                        CHECK(s.velocity[i].y() == v.y());
                        CHECK(std::signbit(s.velocity[i].y()) == std::signbit(v.y()));
                        CHECK(s.angle[i] == angle);
                        CHECK(std::signbit(s.angle[i]) == std::signbit(angle));
                    }
                }
                // the -0 of the start became +0 at the first step
                CHECK(std::signbit(s0.angle[0]));
                CHECK(!std::signbit(s.angle[0]));
                if (!gravity) {
                    CHECK(std::signbit(s0.velocity[0].y()));
                    CHECK(!std::signbit(s.velocity[0].y()));
                }
            }
        }
    }
}

TEST_CASE("event-driven: velocity-dependent forces are refused") {
    pb::Scene scene = gas_scene(10, 0.01, 1.0, pb::Boundary::Walls, 1);
    pbtest::set_fluid(scene, "water", pb::DragModel::Quadratic);
    pb::State s = pb::make_initial_state(scene);
    CHECK_THROWS_AS(pb::EventDrivenStepper(scene, s), std::runtime_error);
}

TEST_CASE("event-driven: a saved queue with stale entries (older versions' heap) resumes as saved") {
    // Earlier versions saved their binary heap as laid out, older predictions
    // of an owner included. restore() keeps each owner's latest prediction
    // only, so such a state continues exactly as one saved without them.
    const pb::Scene scene = pb::load_scene("haff", {"integrator.method=\"event-driven\""});
    pb::State s = pb::make_initial_state(scene);
    pb::EventDrivenStepper ed(scene, s);
    ed.advance_to(s, 0.05);
    pb::EventDrivenState saved = ed.state();
    REQUIRE(!saved.heap.empty());
    pb::EventDrivenState with_stale = saved;
    for (const pb::EventDrivenEvent& e : saved.heap) {
        pb::EventDrivenEvent old = e;
        old.seq -= 1;  // an earlier prediction of the same owner, due sooner
        old.t = saved.now;
        with_stale.heap.push_back(old);
    }
    pb::State a = s, b = s;
    pb::EventDrivenStepper clean(scene, a), stale(scene, b);
    clean.restore(saved);
    stale.restore(with_stale);
    CHECK(stale.state().heap.size() == saved.heap.size());
    clean.advance_to(a, 0.1);
    stale.advance_to(b, 0.1);
    CHECK(pbtest::identical(a, b));
    CHECK(clean.collisions() == stale.collisions());
    // two current predictions for one particle are refused
    pb::EventDrivenState twice = saved;
    twice.heap.push_back(saved.heap.front());
    pb::State c = s;
    pb::EventDrivenStepper other(scene, c);
    CHECK_THROWS_AS(other.restore(twice), std::runtime_error);
}
