// Whole runs of the time-stepped hard-sphere Simulation: conservation in
// elastic runs, robustness at the extremes of the parameters, a resting pile
// under gravity, pair search by brute force against the grid, and Haff's law
// of homogeneous cooling (physics.md 4, 7.3, 8).

#include "test_helpers.hpp"

#include "core/pair_search.hpp"
#include "core/run_loop.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

using pb::Vec2;
using pbtest::kPi;

namespace {

double total_kinetic(const pb::State& s) { return pb::kinetic_energy(s).total(); }

double max_speed(const pb::State& s) {
    double v = 0.0;
    for (const auto& x : s.velocity) v = std::max(v, x.norm());
    return v;
}

// Sum of m |v|: the natural scale of a momentum error.
double momentum_scale(const pb::State& s) {
    double p = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) p += s.mass[i] * s.velocity[i].norm();
    return p;
}

// Every centre within [r, W - r] x [r, H - r] (Crowe walls put a penetrating
// particle back at contact), or within [0, W) x [0, H) when periodic.
bool inside_box(const pb::State& s, const pb::BoxParams& box) {
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec2& x = s.position[i];
        const double r = box.boundary == pb::Boundary::Walls ? s.radius[i] : 0.0;
        const double hi_x = box.boundary == pb::Boundary::Walls ? box.width - r : box.width;
        const double hi_y = box.boundary == pb::Boundary::Walls ? box.height - r : box.height;
        const bool ok_x = x.x() >= r && (box.boundary == pb::Boundary::Walls ? x.x() <= hi_x : x.x() < hi_x);
        const bool ok_y = x.y() >= r && (box.boundary == pb::Boundary::Walls ? x.y() <= hi_y : x.y() < hi_y);
        if (!ok_x || !ok_y) return false;
    }
    return true;
}

}  // namespace

TEST_CASE("runs: a long elastic run keeps its kinetic energy to round-off and never reaches Ubar = 0.2") {
    // e = e_w = 1, f = f_w = 0, no forces: every impulse conserves energy
    // exactly and the position correction never touches velocities, so the
    // kinetic energy is constant up to the round-off of each impulse (~1e-16
    // relative, accumulating like a random walk over the ~800 impacts of the
    // run): we allow 1e-10 (measured 1e-15). Without gravity the rest velocity is 0, so
    // no impact is made inelastic. Ubar of an elastic gas only relaxes
    // towards the Maxwellian value (about 1.02, physics.md 8.3), never 0.2.
    // 100 particles, 10000 steps: 1e6 particle-steps, ~640 pair impacts and
    // ~130 wall hits.
    pb::Scene s = pb::load_scene("friction", {"particles.count=100", "particles.max_speed=1.0",
                                              "collision.restitution=1.0", "collision.friction=0.0",
                                              "collision.wall_restitution=1.0", "collision.wall_friction=0.0",
                                              "run.t_max=1.0", "run.stop_at_ubar=0.2",
                                              "run.output_interval=0.0001"});
    CHECK(s.resolved_rest_velocity() == 0.0);
    pb::Simulation sim(s);
    const double E0 = total_kinetic(sim.state());
    double worst = 0.0, ubar_min = 1.0;
    long samples = 0;
    const pb::RunResult res = pb::run_simulation(sim, [&](const pb::Sample& smp) {
        worst = std::max(worst, std::abs(smp.kinetic.total() / E0 - 1.0));
        if (smp.ubar) ubar_min = std::min(ubar_min, *smp.ubar);
        ++samples;
    });
    MESSAGE("elastic run: " << res.steps << " steps, " << sim.counters().collisions << " pair and "
                            << sim.counters().wall_hits << " wall impacts, max |E/E0 - 1| = " << worst
                            << ", min Ubar = " << ubar_min);
    CHECK(res.steps == 10000);
    CHECK(samples >= 10000);
    CHECK(sim.counters().collisions > 400);
    CHECK(worst < 1e-10);
    CHECK_FALSE(res.tau.has_value());
    CHECK_FALSE(res.stopped_at_ubar);
    CHECK(ubar_min > 0.8);
}

TEST_CASE("runs: a periodic elastic run keeps kinetic energy and momentum constant") {
    // With periodic boundaries nothing outside the particles takes momentum:
    // sum m v is conserved by every pair impulse (round-off ~1e-16 of
    // sum m|v| per impulse; we allow 1e-12 over the run), as is the energy.
    // Uniform start, so the momentum is not zero to begin with.
    pb::Scene s = pb::load_scene("friction", {"particles.count=150", "particles.max_speed=1.0",
                                              "box.boundary=\"periodic\"", "collision.restitution=1.0",
                                              "collision.friction=0.0"});
    pb::Simulation sim(s);
    const double E0 = total_kinetic(sim.state());
    const Vec2 P0 = pb::total_momentum(sim.state());
    const double p_scale = momentum_scale(sim.state());
    MESSAGE("periodic elastic: initial momentum " << P0.transpose() << " kg m/s, scale " << p_scale);
    CHECK(P0.norm() > 1e-3 * p_scale);
    double worst_E = 0.0, worst_P = 0.0;
    for (int k = 0; k < 4000; ++k) {
        sim.step();
        worst_E = std::max(worst_E, std::abs(total_kinetic(sim.state()) / E0 - 1.0));
        worst_P = std::max(worst_P, (pb::total_momentum(sim.state()) - P0).norm() / p_scale);
    }
    MESSAGE("periodic elastic: " << sim.counters().collisions << " impacts, max |E/E0 - 1| = " << worst_E
                                 << ", max |P - P0| / sum m|v| = " << worst_P);
    CHECK(sim.counters().collisions > 500);
    CHECK(worst_E < 1e-10);
    CHECK(worst_P < 1e-12);
    CHECK(inside_box(sim.state(), s.box));
}

TEST_CASE("runs: extremes of the parameters stay finite, in the box, dissipative and nearly overlap-free") {
    // Without gravity nothing does work on the particles (drag only removes
    // energy), and every impulse of the Gauss-Seidel passes is a physical
    // collision with Delta E <= 0, while position corrections leave velocities
    // alone: the kinetic energy must never rise from one step to the next
    // (round-off allowed: 1e-12 relative).
    //
    // Overlap bound. After the position passes a contact keeps at most the
    // allowance (1e-4 of the smaller radius) unless the passes run out; the
    // overlap seen before correction in the next step (interval_max_overlap)
    // can only have grown by the relative approach during the step:
    //   ovl_before(n) <= residual(n-1) + 2 v_max dt / r_min   (walls: v_max dt / r)
    // with v_max the largest speed at the start of the step (no forces speed
    // anything up). This is checked every step; the residual itself has a
    // bound per case, below.
    struct Case {
        const char* name;
        std::vector<std::string> overrides;
        int steps;
        double residual_bound;
    };
    // base: the friction scene with 100 particles at up to 1 m/s (0.1 m per
    // 1000 steps, several impacts per particle in the run)
    const std::vector<std::string> base = {"particles.count=100", "particles.max_speed=1"};
    // The residual bound: 1e-3 r (10 times the allowance) for a gas, 1e-2 r in
    // the jammed box at capacity (measured 1.3e-3: contact chains need more
    // than the 4 position passes). Where particles move r/2 per step (100 m/s
    // at 1e-4 s, or 1 m/s at 1e-2 s) overlaps before correction reach 0.6 r;
    // a particle pinned against a wall takes none of the pair correction and
    // each pass removes only half, so 4 passes leave ~1/16 of that (0.04 r),
    // a little more with three-body contacts: measured 0.056-0.068 r, we
    // allow 0.15 r. In the jammed box at 100 m/s contact chains defeat the 4
    // passes; we only require that no pair is more than half interpenetrated
    // (0.5 r; measured 0.28 r) -- see the report.
    std::vector<Case> cases = {
        {"e = 0 (walls too)", {"collision.restitution=0", "collision.wall_restitution=0"}, 2000, 1e-3},
        {"e = 1, f = 0 (walls too)",
         {"collision.restitution=1", "collision.friction=0", "collision.wall_restitution=1",
          "collision.wall_friction=0"},
         2000, 1e-3},
        {"f = 10 (walls too)", {"collision.friction=10", "collision.wall_friction=10"}, 2000, 1e-3},
        {"e = 1, f = 10", {"collision.restitution=1", "collision.friction=10", "collision.wall_restitution=1",
                           "collision.wall_friction=10"},
         2000, 1e-3},
        {"molasses, r = 1 mm (tau_p = 79 us << dt = 1 ms)",
         {"fluid.preset=\"molasses\"", "fluid.drag=\"schiller-naumann\"", "fluid.spin_drag=true",
          "particles.radius=0.001", "particles.count=200", "integrator.dt=0.001"},
         500, 1e-3},
        {"N = 1", {"particles.count=1"}, 2000, 1e-3},
        {"N = 2", {"particles.count=2"}, 2000, 1e-3},
        {"dt = 1e-6 (10 m/s)", {"integrator.dt=1e-6", "particles.max_speed=10"}, 10000, 1e-3},
        {"dt = 1e-2", {"integrator.dt=1e-2"}, 500, 0.15},
        {"speeds x1000 (100 m/s)", {"particles.max_speed=100"}, 2000, 0.15},
        {"periodic, speeds x1000", {"particles.max_speed=100", "box.boundary=\"periodic\""}, 2000, 0.15},
    };
    {
        // as many particles as the grid layout can place: a jammed box
        pb::Scene probe = pb::load_scene("friction");
        const long cap = pb::grid_capacity(probe, probe.particles.radius);
        MESSAGE("grid capacity of the friction box: " << cap);
        cases.push_back({"N at grid capacity", {"particles.count=" + std::to_string(cap)}, 1000, 1e-2});
        cases.push_back({"N at grid capacity, speeds x1000",
                         {"particles.count=" + std::to_string(cap), "particles.max_speed=100"}, 500, 0.5});
    }
    for (const Case& c : cases) {
        std::vector<std::string> overrides = base;
        overrides.insert(overrides.end(), c.overrides.begin(), c.overrides.end());
        const pb::Scene s = pb::load_scene("friction", overrides);
        pb::Simulation sim(s);
        const double dt = s.step_dt();
        const double r_min = *std::min_element(sim.state().radius.begin(), sim.state().radius.end());
        double E_prev = total_kinetic(sim.state());
        const double E0 = E_prev;
        double residual = pbtest::max_pair_overlap(sim.state(), s.box);
        double worst_rise = 0.0, worst_before = 0.0, worst_residual = 0.0;
        bool finite = true, inside = true, bound_ok = true;
        for (int k = 0; k < c.steps; ++k) {
            const double vmax = max_speed(sim.state());
            sim.reset_interval();
            sim.step();
            const pb::State& st = sim.state();
            finite = finite && pbtest::all_finite(st);
            inside = inside && inside_box(st, s.box);
            const double E = total_kinetic(st);
            worst_rise = std::max(worst_rise, (E - E_prev) / E0);
            E_prev = E;
            const double before = sim.counters().interval_max_overlap;
            worst_before = std::max(worst_before, before);
            if (before > residual + 2.0 * vmax * dt / r_min + 1e-12) bound_ok = false;
            residual = pbtest::max_pair_overlap(st, s.box);
            worst_residual = std::max(worst_residual, residual);
        }
        MESSAGE(std::string(c.name) << ": N = " << sim.state().size() << ", E/E0 = " << E_prev / E0 << ", largest rise "
                       << worst_rise << ", overlap before correction " << worst_before << ", after "
                       << worst_residual << ", fast steps " << sim.counters().fast_steps);
        INFO(std::string(c.name));
        CHECK(finite);
        CHECK(inside);
        CHECK(worst_rise <= 1e-12);
        CHECK(bound_ok);
        CHECK(worst_residual <= c.residual_bound);
    }
}

namespace {

// The settling pile of the two tests below: measured once, shared.
struct PileRun {
    double mgr = 0.0;               // J, m g r of one particle
    double ke_per_particle = 0.0;   // J, at the end
    double late_overlap = 0.0;      // largest overlap (before correction) over the last 0.2 s, / r
    double max_overlap = 0.0;       // of the whole run, / r
    bool above_floor = true, finite = true;
    double worst_excess = -1e300;   // J, largest (rise of KE + PE over a step) - (the budget bound)
    double worst_rise = 0.0;        // J, largest rise of KE + PE over a step
    int steps_over_budget = 0;
    double t_worst = 0.0;           // s, when the worst excess happened
};

const PileRun& pile_run() {
    static const PileRun run = [] {
        PileRun out;
        const pb::Scene s = pb::load_scene("pile", {"particles.count=300", "box.width=0.3", "box.height=0.6"});
        pb::Simulation sim(s);
        const double m = sim.state().mass[0], r = sim.state().radius[0], gmag = 9.81;
        out.mgr = m * gmag * r;
        double E_prev = total_kinetic(sim.state()) + sim.potential_energy();
        const int steps = 20000;  // 2 s at dt = 1e-4
        for (int k = 0; k < steps; ++k) {
            sim.reset_interval();
            sim.step();
            const pb::State& st = sim.state();
            out.finite = out.finite && pbtest::all_finite(st);
            int on_floor = 0;
            for (std::size_t i = 0; i < st.size(); ++i) {
                if (st.position[i].y() < r) out.above_floor = false;
                if (st.position[i].y() <= r * (1.0 + 1e-12)) ++on_floor;
            }
            const double E = total_kinetic(st) + sim.potential_energy();
            const double ovl = sim.counters().interval_max_overlap;
            // the budget: floor clamps raise PE by at most m g (2 ovl r) each
            const double bound = on_floor * m * gmag * 2.0 * ovl * r;
            // round-off of the total energy, ~1e-16 of N m g H, with room
            const double roundoff = 1e-12 * double(st.size()) * m * gmag * s.box.height;
            if ((E - E_prev) - bound > roundoff) ++out.steps_over_budget;
            if ((E - E_prev) - bound > out.worst_excess) {
                out.worst_excess = (E - E_prev) - bound;
                out.t_worst = st.time;
            }
            out.worst_rise = std::max(out.worst_rise, E - E_prev);
            E_prev = E;
            if (k >= steps - 2000) out.late_overlap = std::max(out.late_overlap, ovl);
        }
        out.ke_per_particle = total_kinetic(sim.state()) / double(sim.state().size());
        out.max_overlap = sim.counters().max_overlap;
        MESSAGE("pile: KE per particle / (m g r) = " << out.ke_per_particle / out.mgr
                << ", overlap over the last 0.2 s " << out.late_overlap << " r, max overlap of the run "
                << out.max_overlap << " r; largest rise of KE + PE in a step " << out.worst_rise / out.mgr
                << " m g r, beyond the budget " << out.worst_excess / out.mgr << " m g r at t = " << out.t_worst
                << " s, in " << out.steps_over_budget << " of " << steps << " steps");
        return out;
    }();
    return run;
}

}  // namespace

// The `pile` scene made smaller to keep the suite fast: 300 glass spheres
// (r = 1 cm) in a 0.3 m x 0.6 m box fall from a grid under real gravity onto
// the floor (e = 0.5, f = 0.5, walls likewise) and settle into a bed about 20
// layers deep, 2 s at dt = 1e-4. physics.md 7.3: iterated impulses carry the
// weight down to the floor each step, slow impacts are perfectly inelastic,
// and the overlap is removed by moving positions.

TEST_CASE("runs: a resting pile under gravity settles and stays out of the floor") {
    // After 2 s:
    //  * the mean kinetic energy per particle is far below m g r (the energy
    //    of lifting one by its radius): we require < 1e-3 m g r (measured 4e-5);
    //  * overlaps (before correction) stay below 1 % of r over the last 0.2 s;
    //  * no centre is below the floor (y >= r: clamped back to contact).
    const PileRun& run = pile_run();
    CHECK(run.finite);
    CHECK(run.above_floor);
    CHECK(run.ke_per_particle < 1e-3 * run.mgr);
    CHECK(run.late_overlap < 0.01);
}

// Regression: the support pass once held the lower particle of a contact fixed
// even while it moved up into the upper one -- a wall that does work -- and
// KE + PE rose by up to ~0.5 m g r in a step. Do not loosen the bound.
TEST_CASE("runs: a settling pile never gains energy beyond what position corrections can add") {
    // KE + PE never rises over a step by more than the position corrections
    // can add. Free flight with symplectic Euler loses (1/2) m g^2 dt^2 per
    // particle and step, impulses only dissipate (e <= 1, f >= 0), and a pair
    // correction is mass-weighted, keeping the pair's centre of mass and so
    // its PE. Only the clamp of a floor-touching particle back to y = r raises
    // PE, by m g times the depth removed; a depth is at most the step's
    // largest overlap (interval_max_overlap r) plus what a pair correction
    // pushed the particle down by (at most the same again), summed over the
    // particles on the floor (y = r after the step).
    const PileRun& run = pile_run();
    CHECK(run.steps_over_budget == 0);
    CHECK(run.worst_excess <= 1e-9 * run.mgr);
}

TEST_CASE("runs: brute-force and grid pair search give identical contact lists") {
    // Random dense configurations (overlaps allowed, radii 5-15 mm, 800
    // particles in a 0.5 m box: area fraction ~0.6), in a walled and a
    // periodic box: the same pairs, in the same (i, j) order, with the same
    // normals and overlaps, bit for bit (both call the same pair test).
    for (const pb::Boundary boundary : {pb::Boundary::Walls, pb::Boundary::Periodic}) {
        pb::BoxParams box;
        box.width = 0.5;
        box.height = 0.45;
        box.boundary = boundary;
        pb::Rng rng(boundary == pb::Boundary::Walls ? 31 : 32);
        for (int trial = 0; trial < 5; ++trial) {
            pb::State s;
            for (int i = 0; i < 800; ++i) {
                const double r = rng.uniform(0.005, 0.015);
                const Vec2 x = boundary == pb::Boundary::Walls
                                   ? Vec2(rng.uniform(r, box.width - r), rng.uniform(r, box.height - r))
                                   : Vec2(rng.uniform(0.0, box.width), rng.uniform(0.0, box.height));
                s.add(x, Vec2::Zero(), r, 1.0, 0.4);
            }
            pb::PairFinder brute, grid;
            std::vector<pb::PairContact> a, b;
            brute.find(s, box, a, pb::PairSearch::BruteForce);
            grid.find(s, box, b, pb::PairSearch::Grid);
            REQUIRE(grid.last_method() == pb::PairSearch::Grid);
            REQUIRE(brute.last_method() == pb::PairSearch::BruteForce);
            INFO("boundary " << pb::to_string(boundary) << " trial " << trial);
            CHECK(a.size() > 500);
            REQUIRE(a.size() == b.size());
            bool same = true;
            for (std::size_t k = 0; k < a.size(); ++k)
                same = same && a[k].i == b[k].i && a[k].j == b[k].j && a[k].normal == b[k].normal &&
                       a[k].overlap == b[k].overlap;
            CHECK(same);
        }
    }
}

TEST_CASE("runs: the neighbour list follows a drifting suspension exactly, and keeps its list") {
    // 600 particles (radii 5-10 mm, periodic box, area fraction ~0.45)
    // carried at 0.5 m/s -- 2.5 mm, a third of a radius, a step -- with
    // their own velocities to 5 % of that on top, so that gaps close and
    // open: the list, checked against the list's drift (the midrange of the
    // particles' displacements), finds the same contacts as brute force at
    // every step, and rebuilds far less often than the drift alone would make
    // it (without the shift every 4 steps at best).
    pb::BoxParams box;
    box.width = 0.6;
    box.height = 0.5;
    box.set_boundary(pb::Boundary::Periodic);
    pb::Rng rng(53);
    pb::State s;
    std::vector<Vec2> velocity;
    for (int i = 0; i < 600; ++i) {
        const double r = rng.uniform(0.005, 0.01);
        s.add(Vec2(rng.uniform(0.0, box.width), rng.uniform(0.0, box.height)), Vec2::Zero(), r, 1.0, 0.4);
        velocity.push_back(Vec2(0.4, -0.3) + Vec2(rng.uniform(-0.025, 0.025), rng.uniform(-0.025, 0.025)));
    }
    const double dt = 5e-3;
    pb::PairFinder list;
    long steps = 0, contacts = 0;
    bool same = true;
    for (int k = 0; k < 400; ++k) {
        for (std::size_t i = 0; i < s.size(); ++i) {
            Vec2& x = s.position[i];
            x += velocity[i] * dt;
            x.x() -= box.width * std::floor(x.x() / box.width);
            x.y() -= box.height * std::floor(x.y() / box.height);
        }
        pb::PairFinder brute;
        std::vector<pb::PairContact> a, c;
        brute.find(s, box, a, pb::PairSearch::BruteForce);
        list.find(s, box, c, pb::PairSearch::NeighborList);
        REQUIRE(list.last_method() == pb::PairSearch::NeighborList);
        same = same && a.size() == c.size();
        for (std::size_t q = 0; same && q < a.size(); ++q)
            same = a[q].i == c[q].i && a[q].j == c[q].j && a[q].normal == c[q].normal && a[q].overlap == c[q].overlap;
        contacts += long(a.size());
        ++steps;
    }
    MESSAGE("list builds " << list.list_builds() << " in " << steps << " steps, contacts " << contacts);
    CHECK(same);
    CHECK(contacts > 20000);  // the contacts did change: ~50 a step, made and broken
    CHECK(list.list_builds() < steps / 10);  // 20 here; without the shift at least 100 (skin at most 4 r)
}

TEST_CASE("runs: a settling suspension keeps its list and runs as with a fresh grid every step") {
    // Spheres in glycerol falling at their terminal speed in a walled box (the
    // drift's sweep does the list's check, against the list's drift) onto a
    // bed: the same states as a run rebuilt from its state with the per-step
    // grid before every step, and few list builds while they fall together.
    pb::Scene s = pb::load_scene("sediment", {"particles.count=200", "particles.layout=\"random\"",
                                              "particles.max_speed=0.0"});
    s.inlets.clear();
    pb::Simulation kept(s);
    pb::State state = kept.state();
    for (int k = 0; k < 3000; ++k) {
        pb::Simulation fresh(s, state);
        fresh.set_pair_search(pb::PairSearch::Grid);
        fresh.step();
        fresh.advance_angles();
        state = fresh.state();
        kept.step();
    }
    kept.advance_angles();
    MESSAGE("list builds " << kept.list_builds() << " in 3000 steps");
    CHECK(kept.last_pair_search() == pb::PairSearch::NeighborList);
    CHECK(kept.list_builds() < 60);
    CHECK(pbtest::identical(kept.state(), state));
}

TEST_CASE("runs: brute-force and grid pair search give identical final states") {
    // Same contacts in the same order means the same Gauss-Seidel sweeps: two
    // runs that differ only in the pair search end bit-for-bit equal.
    for (const char* boundary : {"\"walls\"", "\"periodic\""}) {
        const pb::Scene s = pb::load_scene(
            "friction", {"particles.count=250", "particles.max_speed=1", "particles.radius_min=0.01",
                         "particles.radius_max=0.02", std::string("box.boundary=") + boundary});
        pb::Simulation brute(s), grid(s);
        brute.set_pair_search(pb::PairSearch::BruteForce);
        grid.set_pair_search(pb::PairSearch::Grid);
        for (int k = 0; k < 400; ++k) {
            brute.step();
            grid.step();
        }
        INFO("boundary " << std::string(boundary));
        CHECK(grid.last_pair_search() == pb::PairSearch::Grid);
        CHECK(brute.last_pair_search() == pb::PairSearch::BruteForce);
        CHECK(brute.counters().collisions > 50);
        CHECK(brute.counters().collisions == grid.counters().collisions);
        CHECK(pbtest::identical(brute.state(), grid.state()));
    }
}

TEST_CASE("runs: Haff's law, tau = 4 tau_H within a few per cent (physics.md 8)") {
    // Free inelastic spheres (e = 0.9, f = 0) in a periodic box with a
    // Maxwellian start cool as U(t) = U0/(1 + t/tau_H), so Ubar = 0.2 at
    // 4 tau_H, with
    //   tau_H = pi sigma / (2 sqrt 2 (1 - e^2) phi g2 U0),
    //   g2 = (1 - 7 phi/16)/(1 - phi)^2       (Henderson, physics.md 8.1).
    // Event-driven reference runs (N = 1000, phi = 0.05) measured
    // tau = 1.022 +- 0.002 times 4 tau_H, with a run-to-run scatter of
    // 1.5-2 %. Here: the built-in haff scene (N = 1000, phi = 0.05,
    // 4 tau_H = 17.26 s), 4 seeds, dt = 1 ms (a particle moves at most ~r/10
    // per step; the mean free time is ~0.2 s).
    //
    // Time stepping adds a small first-order bias: impacts are found late, at
    // an overlap, and the briefest grazing contacts are missed, so cooling is
    // slightly slower. Measured with this code (seeds 1-4): 1.025 at
    // dt = 0.5 ms, 1.033 at 1 ms, 1.051 at 2 ms, i.e. +0.9 % per ms,
    // extrapolating to ~1.017 at dt = 0; seeds 1-12 at 1 ms: 1.033 +- 0.004
    // (scatter per run 1.4 %). So we expect 1.022 + 0.011 = 1.033 at 1 ms.
    // Tolerances from the quoted per-run scatter (up to 2 %): each run within
    // 7 % (3.5 sigma) of it, the mean of 4 seeds (sigma 1 %) within 3 %. That
    // still tells Haff's constant from, e.g., the 3D one or a sqrt(2) error.
    const double e = 0.9, U0 = 1.0;
    const double expected = 1.022 + 0.011;
    std::vector<double> ratios;
    const auto started = std::chrono::steady_clock::now();
    for (std::uint64_t seed : {1, 2, 3, 4}) {
        pb::Scene s = pb::load_scene("haff", {"particles.seed=" + std::to_string(seed), "integrator.dt=0.001"});
        REQUIRE(s.box.boundary == pb::Boundary::Periodic);
        REQUIRE(s.particles.velocity_distribution == pb::VelocityDistribution::Maxwell);
        REQUIRE(s.collision.friction == 0.0);
        REQUIRE(s.collision.restitution == e);
        REQUIRE(s.forces.gravity == Vec2::Zero());
        const int N = s.particles.count;
        const double r = s.particles.radius;
        const double phi = N * kPi * r * r / (s.box.width * s.box.height);
        const double g2 = (1.0 - 7.0 * phi / 16.0) / ((1.0 - phi) * (1.0 - phi));
        const double tau_H = kPi * 2.0 * r / (2.0 * std::sqrt(2.0) * (1.0 - e * e) * phi * g2 * U0);
        CHECK(4.0 * tau_H == doctest::Approx(17.26).epsilon(1e-3));
        pb::Simulation sim(s);
        CHECK(pb::mean_speed(sim.state()) == doctest::Approx(U0).epsilon(1e-12));
        const pb::RunResult res = pb::run_simulation(sim, {});
        REQUIRE(res.tau.has_value());
        CHECK(res.stopped_at_ubar);
        ratios.push_back(*res.tau / (4.0 * tau_H));
        MESSAGE("Haff seed " << seed << ": tau = " << *res.tau << " s = " << ratios.back() << " x 4 tau_H (4 tau_H = "
                             << 4.0 * tau_H << " s), " << sim.counters().collisions << " impacts");
        CHECK(ratios.back() == doctest::Approx(expected).epsilon(0.07));
    }
    double mean = 0.0, var = 0.0;
    for (double q : ratios) mean += q / ratios.size();
    for (double q : ratios) var += (q - mean) * (q - mean) / (ratios.size() - 1);
    MESSAGE("Haff: tau / 4 tau_H = " << mean << " (scatter per run " << std::sqrt(var) << ", " << ratios.size()
                                     << " seeds), "
                                     << std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()
                                     << " s");
    CHECK(mean == doctest::Approx(expected).epsilon(0.03));
}

// Regression, the minimal case of the pile's energy gain above.
TEST_CASE("runs: a two-ball stack hitting the floor gains no kinetic energy in the step") {
    // Ball A falls onto the floor at 1 m/s; ball B sits on it, touching, at
    // rest. One pass of sequential impulses (collision.iterations = 1) first
    // sees A-B separating and then bounces A off the floor (e_w = 0.8, so A
    // leaves at 0.8 m/s); the pass has not converged, so the support pass
    // runs. Physically A now hits B: with e = 0.8 (or e = 0 for an impact
    // found during the solve) the pair shares momentum and the kinetic energy
    // can only drop below the 1/2 m (1 m/s)^2 it had. The support pass instead
    // treats A as immovable and gives B all of A's 0.8 m/s, so the step ends
    // with 2 x 1/2 m (0.8)^2 = 1.28 times the energy it started with.
    pb::Scene scene = pb::load_scene("friction", {"collision.restitution=0.8", "collision.friction=0",
                                                  "collision.wall_restitution=0.8", "collision.wall_friction=0",
                                                  "collision.iterations=1", "forces.gravity=[0, -9.81]"});
    const double r = 0.02, m = pb::particle_mass(scene, r, 2500.0);
    // A 0.05 mm above contact with the floor, so the drift takes it 0.05 mm
    // into it; B on top, overlapping A by 0.2 mm so that they still touch
    // after A's drift (a state, not a scene file: scene files refuse overlaps)
    pb::State state;
    state.add(Vec2(0.4, r + 0.5e-4), Vec2(0.0, -1.0), r, m, 0.4);
    state.add(Vec2(0.4, r + 0.5e-4 + 2.0 * r - 2e-4), Vec2(0.0, 0.0), r, m, 0.4);
    pb::Simulation sim(scene, state);
    const double E0 = total_kinetic(sim.state()) + sim.potential_energy();
    const double K0 = total_kinetic(sim.state());
    sim.step();
    const double K1 = total_kinetic(sim.state());
    const double E1 = total_kinetic(sim.state()) + sim.potential_energy();
    MESSAGE("two-ball stack: KE " << K0 << " J -> " << K1 << " J (ratio " << K1 / K0 << "), velocities A "
                                  << sim.state().velocity[0].transpose() << ", B "
                                  << sim.state().velocity[1].transpose() << " m/s; KE + PE ratio " << E1 / E0);
    // the gravity kick adds at most m g v dt ~ 1e-3 of K0
    CHECK(K1 <= K0 * (1.0 + 2e-3));
}
