// Extremes of the time-stepped Simulation that tests/core/test_simulation.cpp
// does not cover (it has e = 0 and 1, f = 0 and 10, molasses with tau_p << dt,
// N = 1, 2 and at grid capacity, dt = 1e-6 and 1e-2, speeds x1000):
//   * dt = 1e-7 (accurate: agrees with the event-driven run) and dt = 1e-1
//     (sane: finite, in the box at any speed, fast steps counted);
//   * radii differing by 100x (a head-on impact against the analytic result,
//     and a mixed gas);
//   * the densest (hexagonal) packing, without and with gravity;
//   * a dense pile at rest under gravity for a long time (no energy gain, no
//     creeping overlap or sinking).
// The run-level fast_steps warning of `particlebox run` is checked through the
// binary in tests/app/test_tradeoff.cpp. Each case states its pass criterion.

#include "test_helpers.hpp"

#include "core/run_loop.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using pb::Vec2;
using pbtest::kPi;

namespace {

double total_kinetic(const pb::State& s) { return pb::kinetic_energy(s).total(); }

// Crowe walls: every centre in [r, W - r] x [r, H - r]; periodic: [0, W) x [0, H).
bool inside_box(const pb::State& s, const pb::BoxParams& box) {
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec2& x = s.position[i];
        if (box.boundary == pb::Boundary::Periodic) {
            if (!(x.x() >= 0.0 && x.x() < box.width && x.y() >= 0.0 && x.y() < box.height)) return false;
        } else {
            const double r = s.radius[i];
            if (!(x.x() >= r && x.x() <= box.width - r && x.y() >= r && x.y() <= box.height - r)) return false;
        }
    }
    return true;
}

// Steps n times; tracks finiteness, the box, the largest rise of kinetic
// energy between steps (relative to E0) and the largest overlap after the
// step (brute force, relative to the smaller radius).
struct Watch {
    bool finite = true, inside = true;
    double worst_rise = 0.0, worst_residual = 0.0, worst_before = 0.0;
};
Watch run_watched(pb::Simulation& sim, long steps, bool overlap_every_step = true) {
    Watch w;
    const double E0 = std::max(total_kinetic(sim.state()), 1e-300);
    double E_prev = total_kinetic(sim.state());
    for (long k = 0; k < steps; ++k) {
        sim.reset_interval();
        sim.step();
        const pb::State& st = sim.state();
        w.finite = w.finite && pbtest::all_finite(st);
        w.inside = w.inside && inside_box(st, sim.scene().box);
        const double E = total_kinetic(st);
        w.worst_rise = std::max(w.worst_rise, (E - E_prev) / E0);
        E_prev = E;
        w.worst_before = std::max(w.worst_before, sim.counters().interval_max_overlap);
        if (overlap_every_step || k == steps - 1)
            w.worst_residual = std::max(w.worst_residual, pbtest::max_pair_overlap(st, sim.scene().box));
    }
    return w;
}

pb::Scene empty_scene(double width, double height) {
    pb::Scene s;
    s.name = "test-extremes";
    s.box.width = width;
    s.box.height = height;
    s.run.stop_at_ubar = 0.0;
    return s;
}

}  // namespace

// ---------------------------------------------------------------- dt extremes

TEST_CASE("extremes: dt = 1e-7 is accurate -- it follows the event-driven run through its impacts") {
    // The friction scene (35 spheres, e = e_w = 0.8, f = f_w = 0.5, spins, no
    // forces) with speeds x100 (up to 10 m/s) for 0.03 s: the same geometry
    // as its first 3 s at 0.1 m/s (test_event_driven.cpp: ~9 pair impacts,
    // ~12 wall hits). 300000 steps of 1e-7 s: a particle moves at most 1e-6 m
    // (5e-5 r) per step. The reference is the event-driven run with the TC
    // model off (exact hard-sphere impacts). Criteria: finite, in the box,
    // no kinetic energy gained in a step, no fast step; the same impacts and
    // wall hits as the exact run; every position within 1e-4 m (measured
    // 3e-6 m: each impact found up to one step late, 1e-6 m, amplified by the
    // impacts after it) and the kinetic energy within 1e-4 relative.
    const std::vector<std::string> base = {"particles.max_speed=10", "particles.max_omega=50"};
    auto ts_over = base;
    ts_over.push_back("integrator.dt=1e-7");
    pb::Simulation ts(pb::load_scene("friction", ts_over));
    const Watch w = run_watched(ts, 300000, false);
    auto ed_over = base;
    ed_over.push_back("integrator.method=\"event-driven\"");
    ed_over.push_back("integrator.dt=0.03");
    ed_over.push_back("collision.tc_time=0");
    pb::Simulation ed(pb::load_scene("friction", ed_over));
    ed.step();
    const pb::State &a = ts.state(), &b = ed.state();
    REQUIRE(a.size() == b.size());
    double dx = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) dx = std::max(dx, (a.position[i] - b.position[i]).norm());
    const double ka = total_kinetic(a), kb = total_kinetic(b);
    MESSAGE("dt = 1e-7: t = " << a.time << " s, impacts " << ts.counters().collisions << " / "
                              << ed.counters().collisions << " (event-driven), wall hits " << ts.counters().wall_hits
                              << " / " << ed.counters().wall_hits << ", max |dx| " << dx << " m, KE ratio - 1 "
                              << ka / kb - 1.0 << ", overlap after the last step " << w.worst_residual
                              << ", fast steps " << ts.counters().fast_steps);
    CHECK(a.time == doctest::Approx(0.03).epsilon(1e-9));
    CHECK(w.finite);
    CHECK(w.inside);
    CHECK(w.worst_rise <= 1e-12);
    CHECK(ts.counters().fast_steps == 0);
    CHECK(ed.counters().collisions >= 5);
    CHECK(ts.counters().collisions == ed.counters().collisions);
    CHECK(ts.counters().wall_hits == ed.counters().wall_hits);
    CHECK(dx < 1e-4);
    CHECK(std::abs(ka / kb - 1.0) < 1e-4);
}

TEST_CASE("extremes: dt = 1e-7 under gravity -- the first bounce of the bounce scene to 1e-6") {
    // The bounce scene (one sphere, r = 2 cm, dropped from rest from 0.48 m
    // above contact, g = 9.81, e_w = 0.8, f_w = 0) at dt = 1e-7 s: 3.1 million
    // steps to the floor. The rest velocity is 4 g dt = 3.9e-6 m/s, far below
    // the impact speed. physics.md 5.8: impact at t1 = sqrt(2h/g) = 0.31282 s
    // with v1 = sqrt(2 g h) = 3.0689 m/s, rebound at e_w v1. The impact is
    // found at most one step late. Criteria: the step where v_y turns
    // positive lies within 2 dt of t1, the rebound speed is e_w v1 to 2e-6
    // relative, and the centre is never below the floor contact (y >= r).
    pb::Simulation sim(pb::load_scene("bounce", {"integrator.dt=1e-7"}));
    const double g = 9.81, r = 0.02, h = sim.state().position[0].y() - r, e = 0.8;
    const double t1 = std::sqrt(2.0 * h / g), v1 = std::sqrt(2.0 * g * h);
    double t_bounce = -1.0, v_up = 0.0, y_min = 1e9;
    while (sim.state().time < t1 + 1e-4) {
        sim.step();
        const pb::State& st = sim.state();
        y_min = std::min(y_min, st.position[0].y());
        if (t_bounce < 0.0 && st.velocity[0].y() > 0.0) {
            t_bounce = st.time;
            v_up = st.velocity[0].y();
        }
    }
    MESSAGE("bounce at dt = 1e-7: impact at " << t_bounce << " s (analytic " << t1 << "), rebound " << v_up
                                              << " m/s (analytic " << e * v1 << ", relative error "
                                              << v_up / (e * v1) - 1.0 << ")");
    CHECK(std::abs(t_bounce - t1) <= 2e-7);
    CHECK(v_up == doctest::Approx(e * v1).epsilon(2e-6));
    CHECK(y_min >= r);
}

TEST_CASE("extremes: dt = 1e-1 is sane -- finite, in the box, no energy gain, fast steps counted") {
    // Accuracy is gone at dt = 0.1 s: at 1 m/s a particle flies 0.1 m = 5 r
    // per step and passes through others unseen. What must hold:
    //  * a gas (the friction scene, 100 particles at up to 1 m/s, 300 steps):
    //    finite, every centre in the box after every step, no kinetic energy
    //    gained in any step (no forces), and fast_steps counts the steps in
    //    which a particle moved more than the smallest radius: at least the
    //    first step, at most all of them;
    //  * a pile under real gravity (300 glass spheres, r = 1 cm, 0.3 x 0.6 m,
    //    100 steps = 10 s): finite, in the box after every step, and the
    //    total energy KE + PE never above its start by more than the
    //    floor clamps can add (each step's clamp lifts a particle by at most
    //    the depth it reached, one step's fall, g dt^2 + v dt: we require
    //    E <= E0 + N m g H, the energy of lifting every particle by the box
    //    height, a bound for a run that must not blow up).
    SUBCASE("gas") {
        pb::Simulation sim(pb::load_scene("friction", {"particles.count=100", "particles.max_speed=1",
                                                       "integrator.dt=0.1"}));
        const Watch w = run_watched(sim, 300);
        MESSAGE("gas at dt = 0.1: fast steps " << sim.counters().fast_steps << " of 300, KE/KE0 "
                                               << total_kinetic(sim.state()) << ", overlap after steps "
                                               << w.worst_residual << ", before " << w.worst_before);
        CHECK(w.finite);
        CHECK(w.inside);
        CHECK(w.worst_rise <= 1e-12);
        CHECK(sim.counters().fast_steps >= 1);
        CHECK(sim.counters().fast_steps <= 300);
    }
    SUBCASE("pile under gravity") {
        pb::Simulation sim(pb::load_scene("pile", {"particles.count=300", "box.width=0.3", "box.height=0.6",
                                                   "integrator.dt=0.1"}));
        const pb::State& s0 = sim.state();
        const double m = s0.mass[0], E0 = total_kinetic(s0) + sim.potential_energy();
        const double bound = double(s0.size()) * m * 9.81 * 0.6;
        bool finite = true, inside = true;
        double worst = -1e300;
        for (int k = 0; k < 100; ++k) {
            sim.step();
            finite = finite && pbtest::all_finite(sim.state());
            inside = inside && inside_box(sim.state(), sim.scene().box);
            worst = std::max(worst, total_kinetic(sim.state()) + sim.potential_energy() - E0);
        }
        MESSAGE("pile at dt = 0.1: largest rise of KE + PE " << worst / bound << " N m g H, fast steps "
                                                            << sim.counters().fast_steps << " of 100, max overlap "
                                                            << sim.counters().max_overlap);
        CHECK(finite);
        CHECK(inside);
        CHECK(worst <= bound);
        CHECK(sim.counters().fast_steps >= 1);
    }
}

TEST_CASE("extremes: no escape through a wall at any speed, at dt = 0.1") {
    // One sphere (r = 2 cm) in the 0.8 m box, thrown at 1 ... 1e6 m/s in
    // directions towards a side wall, a corner and the floor, dt = 0.1 s: a
    // step flies up to 1e5 m, i.e. 1e5 box widths. Criterion: after every
    // one of 50 steps the centre is in [r, W - r] x [r, H - r] and finite,
    // and the speed never grows (e_w = 0.8, f_w = 0.5: walls only
    // dissipate); every step is a fast step.
    for (double speed : {1.0, 1e2, 1e4, 1e6}) {
        for (const Vec2& dir : {Vec2(1.0, 0.0), Vec2(-0.6, -0.8), Vec2(0.0, -1.0)}) {
            pb::Scene s = pb::load_scene("friction", {"integrator.dt=0.1"});
            pb::ExplicitParticle p;
            p.x = 0.4, p.y = 0.4;
            p.vx = speed * dir.x(), p.vy = speed * dir.y();
            p.omega = 3.0;
            p.radius = 0.02;
            p.density = 2500.0;
            s.explicit_particles = {p};
            pb::Simulation sim(s);
            bool ok = true, slower = true;
            double v_prev = speed * (1.0 + 1e-12);
            for (int k = 0; k < 50; ++k) {
                sim.step();
                ok = ok && pbtest::all_finite(sim.state()) && inside_box(sim.state(), s.box);
                const double v = sim.state().velocity[0].norm();
                slower = slower && v <= v_prev * (1.0 + 1e-12);
                v_prev = v;
            }
            CAPTURE(speed);
            CAPTURE(dir.transpose());
            CHECK(ok);
            CHECK(slower);
            CHECK(sim.counters().fast_steps == (speed * 0.1 > 0.02 ? 50 : sim.counters().fast_steps));
        }
    }
}

// ---------------------------------------------------------------- radii 100x

TEST_CASE("extremes: radii 100x apart -- a head-on impact matches the two-body result") {
    // A sand grain (r = 1 mm) hits a boulder (r = 0.1 m, at rest) head-on at
    // 1 m/s, glass both, e = 0.8, f = 0.5 (no tangential velocity, so friction
    // does nothing), dt = 1e-4, in a large box. Mass ratio mu = m1/m2 = 1e-6.
    // Two-body result (physics.md 2.5, normal only):
    //   v1' = (mu - e) / (1 + mu) v1,  v2' = (1 + e) mu / (1 + mu) v1
    // Criterion: both within 1e-9 relative (of v1), spins stay 0, momentum
    // conserved to round-off, after the impact the pair separates.
    const double r1 = 0.001, r2 = 0.1, v1 = 1.0, e = 0.8;
    pb::Scene s = empty_scene(10.0, 10.0);
    s.collision.restitution = e;
    s.collision.friction = 0.5;
    pb::ExplicitParticle a, b;
    a.x = 5.0 - r2 - r1 - 0.01, a.y = 5.0, a.vx = v1, a.radius = r1, a.density = 2500.0;
    b.x = 5.0, b.y = 5.0, b.radius = r2, b.density = 2500.0;
    s.explicit_particles = {a, b};
    pb::Simulation sim(s);
    const double m1 = sim.state().mass[0], m2 = sim.state().mass[1], mu = m1 / m2;
    REQUIRE(mu == doctest::Approx(1e-6).epsilon(1e-9));
    const Vec2 p0 = m1 * sim.state().velocity[0] + m2 * sim.state().velocity[1];
    for (int k = 0; k < 400; ++k) sim.step();  // 0.04 s: the impact at ~0.01 s, then 0.03 s apart
    const pb::State& st = sim.state();
    const Vec2 p1 = st.mass[0] * st.velocity[0] + st.mass[1] * st.velocity[1];
    MESSAGE("grain v' = " << st.velocity[0].x() << " (expected " << (mu - e) / (1 + mu) * v1 << "), boulder v' = "
                          << st.velocity[1].x() << " (expected " << (1 + e) * mu / (1 + mu) * v1 << ")");
    CHECK(sim.counters().collisions == 1);
    CHECK(st.velocity[0].x() == doctest::Approx((mu - e) / (1 + mu) * v1).epsilon(1e-9));
    CHECK(std::abs(st.velocity[1].x() - (1 + e) * mu / (1 + mu) * v1) <= 1e-9 * v1 * mu);
    CHECK(std::abs(st.velocity[0].y()) + std::abs(st.velocity[1].y()) == 0.0);
    CHECK(std::abs(st.omega[0]) + std::abs(st.omega[1]) == 0.0);
    CHECK((p1 - p0).norm() <= 1e-12 * m1 * v1);
    CHECK(pbtest::max_pair_overlap(st, s.box) == 0.0);
}

TEST_CASE("extremes: radii 100x apart -- a mixed gas stays finite, in the box, dissipative, nearly overlap-free") {
    // 8 boulders (r = 5 cm) and 300 grains (r = 0.5 mm, 100x smaller, mass
    // 1e-6) at random, non-overlapping, in a 1 m walled box; speeds up to
    // 0.5 m/s, spins up to 5 rad/s, e = 0.8, f = 0.5 (walls likewise), no
    // forces; dt = 1e-4 (a grain flies 0.1 of its radius per step); 5000
    // steps (0.5 s: every boulder crosses a good part of the box through the
    // grains). Criteria: finite and in the box after every step; no kinetic
    // energy gained in any step (impulses only dissipate); the overlap left
    // after the step below 1e-2 of the smaller radius (the contact model's
    // allowance is 1e-4); no fast step.
    pb::Scene s = empty_scene(1.0, 1.0);
    s.particles.density = 2500.0;
    pb::Rng rng(12345);
    std::vector<pb::ExplicitParticle> ps;
    auto fits = [&](double x, double y, double r) {
        if (x < r || x > 1.0 - r || y < r || y > 1.0 - r) return false;
        for (const auto& q : ps)
            if (std::hypot(q.x - x, q.y - y) < q.radius + r + 1e-6) return false;
        return true;
    };
    auto place = [&](double r, int count) {
        for (int placed = 0, tries = 0; placed < count && tries < 100000; ++tries) {
            const double x = rng.uniform(0.0, 1.0), y = rng.uniform(0.0, 1.0);
            if (!fits(x, y, r)) continue;
            pb::ExplicitParticle p;
            p.x = x, p.y = y, p.radius = r, p.density = 2500.0;
            const double speed = rng.uniform(0.0, 0.5), angle = rng.uniform(0.0, 2.0 * kPi);
            p.vx = speed * std::cos(angle), p.vy = speed * std::sin(angle);
            p.omega = rng.uniform(-5.0, 5.0);
            ps.push_back(p);
            ++placed;
        }
    };
    place(0.05, 8);
    place(0.0005, 300);
    REQUIRE(ps.size() == 308);
    s.explicit_particles = ps;
    pb::Simulation sim(s);
    const Watch w = run_watched(sim, 5000, false);
    double worst_after = 0.0;
    {
        // the residual overlap, sampled every 50 steps (brute force is O(N^2))
        pb::Simulation again(s);
        for (int k = 0; k < 5000; ++k) {
            again.step();
            if (k % 50 == 49) worst_after = std::max(worst_after, pbtest::max_pair_overlap(again.state(), s.box));
        }
    }
    MESSAGE("mixed radii: impacts " << sim.counters().collisions << ", wall hits " << sim.counters().wall_hits
                                    << ", KE/KE0 " << total_kinetic(sim.state()) / total_kinetic(pb::Simulation(s).state())
                                    << ", largest overlap before correction " << w.worst_before
                                    << ", after (sampled) " << worst_after << ", fast steps "
                                    << sim.counters().fast_steps);
    CHECK(w.finite);
    CHECK(w.inside);
    CHECK(w.worst_rise <= 1e-12);
    CHECK(worst_after <= 1e-2);
    CHECK(sim.counters().fast_steps == 0);
}

// Reported (core limitation, see docs/accuracy.md "Bugs and limitations"):
// the grain ends up entirely inside the boulder (overlap 2.0 of its radius)
// for many steps. The overlap pass moves a pair apart mass-weighted, so the
// grain (mass 1e-6) takes all of it, is clamped back by the wall, and the
// pair overlap is never removed; and ten Gauss-Seidel passes move only ~1e-5
// of the boulder's momentum through the grain, so the boulder reaches the
// wall itself and only then bounces.
TEST_CASE("extremes: radii 100x apart -- a grain squeezed between a boulder and a wall" * doctest::may_fail()) {
    // A boulder (r = 5 cm) moves at 0.5 m/s towards the right wall; a grain
    // (r = 0.5 mm, mass 1e-6 of it) sits at rest against that wall in its
    // path; e = 0.8, f = 0 (walls likewise), dt = 1e-4. Hard spheres: the
    // grain is caught, the boulder-grain-wall chain is rigid, and the
    // boulder rebounds (with an effective restitution near e) without ever
    // overlapping the grain by more than the contact model allows.
    // Criteria: finite, both in the box after every step; the boulder ends up
    // moving away from the wall; the overlap left after each step stays
    // below 0.1 of the grain's radius.
    pb::Scene s = empty_scene(1.0, 1.0);
    s.collision.friction = 0.0;
    s.collision.wall_friction = 0.0;
    pb::ExplicitParticle boulder, grain;
    boulder.x = 0.5, boulder.y = 0.5, boulder.vx = 0.5, boulder.radius = 0.05, boulder.density = 2500.0;
    grain.x = 1.0 - 0.0005, grain.y = 0.5, grain.radius = 0.0005, grain.density = 2500.0;
    s.explicit_particles = {boulder, grain};
    pb::Simulation sim(s);
    bool ok = true;
    double worst_after = 0.0;
    for (int k = 0; k < 20000; ++k) {
        sim.step();
        ok = ok && pbtest::all_finite(sim.state()) && inside_box(sim.state(), s.box);
        worst_after = std::max(worst_after, pbtest::max_pair_overlap(sim.state(), s.box));
    }
    const pb::State& st = sim.state();
    const std::size_t ib = st.radius[0] > st.radius[1] ? 0 : 1;
    MESSAGE("squeeze: boulder v = " << st.velocity[ib].x() << " m/s at x = " << st.position[ib].x()
                                    << ", largest overlap after a step " << worst_after
                                    << " of the grain radius, before correction " << sim.counters().max_overlap);
    CHECK(ok);
    CHECK(st.velocity[ib].x() < 0.0);
    CHECK(worst_after <= 0.1);
}

// ---------------------------------------------------------------- densest packing

namespace {

// Hexagonal packing of radius r in a W x H walled box, centre gap `gap` (relative).
std::vector<pb::ExplicitParticle> hex_packing(double W, double H, double r, double gap) {
    std::vector<pb::ExplicitParticle> out;
    const double dx = 2.0 * r * (1.0 + gap), dy = std::sqrt(3.0) * r * (1.0 + gap);
    int row = 0;
    for (double y = r * (1.0 + gap); y <= H - r * (1.0 + gap); y += dy, ++row) {
        for (double x = r * (1.0 + gap) + (row % 2 ? 0.5 * dx : 0.0); x <= W - r * (1.0 + gap); x += dx) {
            pb::ExplicitParticle p;
            p.x = x, p.y = y, p.radius = r, p.density = 2500.0;
            out.push_back(p);
        }
    }
    return out;
}

}  // namespace

// Regression: with restitution targets kept over all passes, the kinetic
// energy of this packing rose in a step by up to 0.24 % of its start; fresh
// binary collisions per pass can only lose energy.
TEST_CASE("extremes: the densest packing (hexagonal, 418 spheres in the friction box) stays sane") {
    // The 0.8 m box filled with r = 2 cm spheres on a hexagonal lattice,
    // centres 1e-6 r apart: 418 spheres, area fraction 0.82 (the infinite
    // lattice has 0.907; the box edges cost the rest). The grid layout's
    // capacity, test_simulation's "N at grid capacity", is 361 (square, with
    // a diameter kept from the walls).
    //  * no forces, random velocities up to 0.1 m/s: every particle is in
    //    contact within a step; 1000 steps. Criteria: finite, in the box, no
    //    kinetic energy gained in a step, the overlap left after a step below
    //    1e-2 r;
    //  * under real gravity, from rest, 3000 steps (0.3 s): the packing is
    //    already a resting bed. Criteria: finite, in the box, the kinetic
    //    energy per particle at the end below 1e-3 m g r, the overlap left
    //    below 1e-2 r, and KE + PE at the end not above the start (the bed
    //    cannot rise).
    const double W = 0.8, H = 0.8, r = 0.02;
    const auto packing = hex_packing(W, H, r, 1e-6);
    const double fraction = double(packing.size()) * kPi * r * r / (W * H);
    MESSAGE("hexagonal packing: " << packing.size() << " particles, area fraction " << fraction);
    REQUIRE(fraction > 0.8);
    SUBCASE("no forces, moving") {
        pb::Scene s = empty_scene(W, H);
        s.explicit_particles = packing;
        pb::Rng rng(7);
        for (auto& p : s.explicit_particles) {
            const double speed = rng.uniform(0.0, 0.1), angle = rng.uniform(0.0, 2.0 * kPi);
            p.vx = speed * std::cos(angle), p.vy = speed * std::sin(angle);
            p.omega = rng.uniform(-0.5, 0.5);
        }
        pb::Simulation sim(s);
        const Watch w = run_watched(sim, 1000, false);
        double worst_after = 0.0;
        {
            pb::Simulation again(s);
            for (int k = 0; k < 1000; ++k) {
                again.step();
                if (k % 25 == 24) worst_after = std::max(worst_after, pbtest::max_pair_overlap(again.state(), s.box));
            }
        }
        MESSAGE("densest, moving: KE/KE0 " << total_kinetic(sim.state()) / total_kinetic(pb::Simulation(s).state())
                                           << ", overlap before correction " << w.worst_before << ", after (sampled) "
                                           << worst_after);
        CHECK(w.finite);
        CHECK(w.inside);
        CHECK(w.worst_rise <= 1e-12);
        CHECK(worst_after <= 1e-2);
    }
    SUBCASE("under gravity, from rest") {
        pb::Scene s = empty_scene(W, H);
        s.explicit_particles = packing;
        s.forces.gravity = Vec2(0.0, -9.81);
        pb::Simulation sim(s);
        const double m = sim.state().mass[0], mgr = m * 9.81 * r;
        const double E0 = total_kinetic(sim.state()) + sim.potential_energy();
        bool ok = true;
        for (int k = 0; k < 3000; ++k) {
            sim.step();
            ok = ok && pbtest::all_finite(sim.state()) && inside_box(sim.state(), s.box);
        }
        const double E1 = total_kinetic(sim.state()) + sim.potential_energy();
        const double ke = total_kinetic(sim.state()) / double(sim.state().size());
        const double after = pbtest::max_pair_overlap(sim.state(), s.box);
        MESSAGE("densest under gravity: KE per particle " << ke / mgr << " m g r, overlap left " << after
                                                          << ", max before correction " << sim.counters().max_overlap
                                                          << ", (E1 - E0)/(N m g r) " << (E1 - E0) / (mgr * sim.state().size()));
        CHECK(ok);
        CHECK(ke < 1e-3 * mgr);
        CHECK(after <= 1e-2);
        CHECK(E1 <= E0);
    }
}

// Regression: the solver once kept each contact's restitution target
// (separate at e times the first approach speed) for all its passes; in a
// touching chain the later passes pushed the first pair apart again, energy
// from nothing (KE x 2.33 for three balls at e = 1). Each pass now gives an
// approaching contact a fresh binary collision.
TEST_CASE("extremes: a touching chain (Newton's cradle) gains no kinetic energy in a step") {
    // n = 3 and 5 equal glass spheres (r = 2 cm) in a row along x, each pair
    // overlapping by 1e-6 m (a resting contact, within the 1e-4 r allowance,
    // so it stays detected), the first one 5e-5 m short of contact and moving
    // at 1 m/s into the row; no forces, f = 0, e = 1, 0.8, 0.5; one step of
    // dt = 1e-4. Hard spheres: a sequence of binary impacts (for e = 1 the
    // last ball leaves at 1 m/s, the others at rest) -- impulses can only
    // keep or remove kinetic energy. Criterion: KE after the step <= KE
    // before (1 + 1e-12), for every n and e.
    // Measured: e = 1, n = 3 gives velocities (-2/3, 1/3, 4/3) m/s, KE x 2.33;
    // n = 5: KE x 9.8; e = 0.8: x 1.49 (n = 3), x 4.75 (n = 5); e = 0.5,
    // n = 5: x 1.33.
    for (double e : {1.0, 0.8, 0.5}) {
        for (int n : {3, 5}) {
            pb::Scene s = empty_scene(0.8, 0.8);
            s.collision.restitution = e;
            s.collision.friction = 0.0;
            const double r = 0.02;
            for (int k = 0; k < n; ++k) {
                pb::ExplicitParticle p;
                p.radius = r, p.density = 2500.0, p.y = 0.4;
                p.x = 0.2 + (k == 0 ? -5e-5 : 0.0) + k * (2.0 * r - 1e-6);
                if (k == 0) p.vx = 1.0;
                s.explicit_particles.push_back(p);
            }
            pb::Simulation sim(s);
            const double E0 = total_kinetic(sim.state());
            sim.step();
            const double E1 = total_kinetic(sim.state());
            CAPTURE(e);
            CAPTURE(n);
            MESSAGE("cradle e = " << e << ", n = " << n << ": KE after / before = " << E1 / E0 << ", contacts "
                                  << sim.pair_contacts().size());
            CHECK(sim.pair_contacts().size() == std::size_t(n - 1));
            CHECK(E1 <= E0 * (1.0 + 1e-12));
        }
    }
}

// ---------------------------------------------------------------- long resting pile

TEST_CASE("extremes: a dense pile at rest under gravity for a long time gains no energy and does not creep") {
    // 10 rows of 8 glass spheres (r = 1 cm) on a hexagonal lattice (gaps
    // 1e-6 r) that exactly fills a 0.17 m wide box, at rest, under real
    // gravity, e = 0.5, f = 0.5 (walls likewise), dt = 1e-4: a resting bed
    // from the first step. 4 s (40000 steps). Windows: A = [0.5, 1.5] s,
    // B = [3, 4] s. Criteria:
    //  * no energy gain: KE + PE at 4 s not above its value at 0.5 s by more
    //    than 1e-5 N m g r (measured: it wanders by ~1e-6, the floor clamps);
    //  * no creeping overlap: the largest overlap (before correction) in B
    //    at most that in A + 1e-4 (relative to r; measured 1.7e-4 in both);
    //  * no sinking: the mean height of the centres in B not below that in A
    //    by more than 1e-4 r;
    //  * quiet: the kinetic energy per particle in B below 1e-4 m g r
    //    (measured 1e-6: the g dt of a step, removed by the contacts).
    const double r = 0.01, gap = 1e-6;
    const double dx = 2.0 * r * (1.0 + gap), dy = std::sqrt(3.0) * r * (1.0 + gap);
    const int cols = 8, rows = 10;
    pb::Scene s = pb::load_scene("pile", {"particles.count=1"});
    s.box.width = cols * dx + r * (1.0 + gap) + 1e-9;
    s.box.height = rows * dy + 4.0 * r;
    s.explicit_particles.clear();
    for (int row = 0; row < rows; ++row)
        for (int c = 0; c < cols; ++c) {
            pb::ExplicitParticle p;
            p.x = r * (1.0 + gap) + c * dx + (row % 2 ? r * (1.0 + gap) : 0.0);
            p.y = r * (1.0 + gap) + row * dy;
            p.radius = r, p.density = 2500.0;
            s.explicit_particles.push_back(p);
        }
    const int n = rows * cols;
    pb::Simulation sim(s);
    const double m = sim.state().mass[0], mgr = m * 9.81 * r;
    double E1 = 0.0, ovl_a = 0.0, ovl_b = 0.0, y_a = 0.0, y_b = 0.0, ke_b = 0.0;
    int n_a = 0, n_b = 0;
    bool ok = true;
    auto mean_y = [](const pb::State& st) {
        double y = 0.0;
        for (const auto& x : st.position) y += x.y();
        return y / double(st.size());
    };
    const long steps = 40000;
    for (long k = 1; k <= steps; ++k) {
        sim.reset_interval();
        sim.step();
        const pb::State& st = sim.state();
        if (k % 100 == 0) ok = ok && pbtest::all_finite(st) && inside_box(st, s.box);
        if (k == 5000) E1 = total_kinetic(st) + sim.potential_energy();
        if (k > 5000 && k <= 15000) {
            ovl_a = std::max(ovl_a, sim.counters().interval_max_overlap);
            if (k % 100 == 0) y_a += mean_y(st), ++n_a;
        }
        if (k > 30000) {
            ovl_b = std::max(ovl_b, sim.counters().interval_max_overlap);
            if (k % 100 == 0) y_b += mean_y(st), ++n_b, ke_b = std::max(ke_b, total_kinetic(st) / n);
        }
    }
    y_a /= n_a, y_b /= n_b;
    const double E4 = total_kinetic(sim.state()) + sim.potential_energy();
    MESSAGE("long pile: (E(4 s) - E(0.5 s)) / (N m g r) = " << (E4 - E1) / (n * mgr) << ", overlap A " << ovl_a
                                                           << ", B " << ovl_b << ", mean height B - A "
                                                           << (y_b - y_a) / r << " r, KE per particle in B "
                                                           << ke_b / mgr << " m g r");
    CHECK(ok);
    CHECK(E4 - E1 <= 1e-5 * n * mgr);
    CHECK(ovl_b <= ovl_a + 1e-4);
    CHECK(y_b >= y_a - 1e-4 * r);
    CHECK(ke_b < 1e-4 * mgr);
}
