// Determinism: a run is a pure function of its scene (and seed). Two runs of
// the same scene agree bit for bit, a run restarted from a copy of its state
// continues bit for bit, and the final state of the built-in `friction` scene
// after 20000 steps has a pinned hash.

#include "test_helpers.hpp"

#include "core/parallel.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <cstdint>
#include <tuple>
#include <iomanip>
#include <sstream>

namespace {

std::string hex(std::uint64_t h) {
    std::ostringstream out;
    out << "0x" << std::hex << std::setw(16) << std::setfill('0') << h;
    return out.str();
}

}  // namespace

TEST_CASE("determinism: the same scene and seed twice give bit-identical states") {
    // Nothing in a step may depend on addresses, timing or uninitialised
    // memory: two Simulations of one scene (friction with 100 particles at up
    // to 1 m/s: collisions with friction, spins, walls) and of a denser periodic gas with a radius
    // spread must agree in every bit after thousands of steps, and so must
    // their counters.
    for (const std::vector<std::string>& overrides :
         {std::vector<std::string>{"particles.count=100", "particles.max_speed=1"},
          std::vector<std::string>{"particles.count=400", "particles.radius_min=0.005", "particles.radius_max=0.015",
                                   "particles.layout=\"random\"", "box.boundary=\"periodic\"",
                                   "particles.max_speed=1"}}) {
        const pb::Scene s = pb::load_scene("friction", overrides);
        pb::Simulation a(s), b(s);
        REQUIRE(pbtest::identical(a.state(), b.state()));
        for (int k = 0; k < 3000; ++k) {
            a.step();
            b.step();
        }
        CHECK(a.counters().collisions > 0);
        CHECK(pbtest::identical(a.state(), b.state()));
        CHECK(a.counters().collisions == b.counters().collisions);
        CHECK(a.counters().wall_hits == b.counters().wall_hits);
        CHECK(pbtest::state_hash(a.state()) == pbtest::state_hash(b.state()));
    }
}

TEST_CASE("determinism: different seeds give different runs") {
    // The seed reaches the initial state (otherwise the test above proves little).
    const pb::Scene s1 = pb::load_scene("friction", {"particles.seed=1"});
    const pb::Scene s2 = pb::load_scene("friction", {"particles.seed=2"});
    CHECK(pbtest::state_hash(pb::Simulation(s1).state()) != pbtest::state_hash(pb::Simulation(s2).state()));
}

TEST_CASE("determinism: a run restarted from a copy of its state continues bit for bit") {
    // The state (with the scene) is everything: no hidden memory carried
    // from one step to the next may change the continuation.
    const pb::Scene s = pb::load_scene("friction", {"particles.count=100", "particles.max_speed=1"});
    pb::Simulation a(s);
    for (int k = 0; k < 1500; ++k) a.step();
    pb::Simulation b(s, a.state());
    for (int k = 0; k < 1500; ++k) {
        a.step();
        b.step();
    }
    CHECK(pbtest::identical(a.state(), b.state()));
}

TEST_CASE("determinism: pinned hash of the friction scene after 20000 steps") {
    // FNV-1a (64 bit) over the bytes of every position, velocity and spin, in
    // particle order, of the built-in `friction` scene (35 glass spheres,
    // e = 0.8, f = 0.5, walls alike, dt = 1e-4 s) after 20000 steps (2 s).
    //
    // A change of this value means the physics (or the order of its
    // floating-point operations) changed. That may be intended -- then check
    // the other tests, and update the value deliberately, saying why in the
    // commit -- but never just to make the test pass. The build uses
    // -ffp-contract=off and no -ffast-math, and the initial velocities' cos,
    // sin and log are core/det_math's, not the C library's, so the value is
    // the same on any compiler that honours IEEE double arithmetic (the
    // WebAssembly build included).
    constexpr std::uint64_t kPinned = 0xff8201d972b8b272ull;  // re-pinned 2026-12: det_math's cos/sin/log in the generator
    const pb::Scene s = pb::load_scene("friction");
    REQUIRE(s.integrator.dt == 1e-4);
    REQUIRE(s.particles.count == 35);
    pb::Simulation sim(s);
    for (int k = 0; k < 20000; ++k) sim.step();
    const std::uint64_t h = pbtest::state_hash(sim.state());
    MESSAGE("friction scene after 20000 steps: hash " << hex(h) << ", " << sim.counters().collisions
                                                       << " pair impacts, " << sim.counters().wall_hits
                                                       << " wall hits, t = " << sim.state().time << " s");
    CHECK(pbtest::all_finite(sim.state()));
    CHECK(sim.state().steps == 20000);
    CHECK(hex(h) == hex(kPinned));
}

TEST_CASE("determinism: pinned hash of a dense friction run (300 particles, 1 m/s, 3000 steps)") {
    // The friction scene itself is dilute (a handful of impacts in 2 s); this
    // variant pins the contact solver under load: ~10 impacts per particle,
    // many simultaneous contacts, friction and walls. Same rules as above for
    // changing the value.
    constexpr std::uint64_t kPinned = 0xd757a0dbe1013005ull;  // re-pinned 2026-12, with the one above
    const pb::Scene s = pb::load_scene("friction", {"particles.count=300", "particles.max_speed=1"});
    pb::Simulation sim(s);
    for (int k = 0; k < 3000; ++k) sim.step();
    const std::uint64_t h = pbtest::state_hash(sim.state());
    MESSAGE("dense friction run after 3000 steps: hash " << hex(h) << ", " << sim.counters().collisions
                                                          << " pair impacts, " << sim.counters().wall_hits
                                                          << " wall hits");
    CHECK(sim.counters().collisions > 1000);
    CHECK(hex(h) == hex(kPinned));
}

TEST_CASE("determinism: 1 and 2 threads give the same run bit for bit") {
    // The particle loops run in parallel above pb::kParallelMin particles; each
    // writes only its own particles, and sums go over fixed chunks in order,
    // so the thread count must not change a single bit. A gas of 20000 (above
    // the threshold) with collisions, walls and gravity, and a periodic one.
    for (const std::vector<std::string>& overrides :
         {std::vector<std::string>{"particles.count=20000", "box.width=3", "box.height=3", "particles.radius=0.005",
                                   "particles.layout=\"random\"", "particles.max_speed=1",
                                   "forces.gravity=[0,-1]"},
          std::vector<std::string>{"particles.count=20000", "box.width=3", "box.height=3", "particles.radius=0.005",
                                   "particles.layout=\"random\"", "particles.max_speed=1",
                                   "box.boundary=\"periodic\""}}) {
        const pb::Scene s = pb::load_scene("friction", overrides);
        pb::Simulation one(s), two(s), chosen(s);
        two.set_threads(2);
        chosen.set_threads(pb::kAutoThreads);  // switches between 1 and 2 as it measures
        for (int k = 0; k < 150; ++k) {
            one.step();
            two.step();
            chosen.step();
        }
        CHECK(one.counters().collisions > 50);
        CHECK(one.counters().collisions == two.counters().collisions);
        CHECK(pbtest::identical(one.state(), two.state()));
        CHECK(pbtest::identical(one.state(), chosen.state()));
        CHECK(pb::mean_speed(one.state(), 1) == pb::mean_speed(one.state(), 2));
    }
}

TEST_CASE("determinism: a dense bed's coloured contact passes give the same result on 1 and 2 threads") {
    // 900 grains on a grid 5 % of r apart fall into a bed: the passes run
    // colour by colour, each colour split among the threads. Colours share no
    // particle, so the split cannot change a bit. (Beds of at least
    // Simulation::kColourMinContacts contacts are coloured; this one is
    // coloured from 256 on, to keep the test short.)
    const double r = 0.01, side = 4.0 * r + 2.1 * r * 30;
    const pb::Scene s = pb::load_scene(
        "pile", {"particles.count=900", "box.width=" + std::to_string(side), "box.height=" + std::to_string(side),
                 "particles.layout=\"grid\"", "particles.max_speed=0.0", "particles.max_omega=0.0"});
    pb::Simulation one(s), two(s);
    one.set_colouring(true, 256);
    two.set_colouring(true, 256);
    two.set_threads(2);
    long coloured_steps = 0;
    for (int k = 0; k < 1200; ++k) {
        one.step();
        two.step();
        coloured_steps += one.colours_active();
    }
    MESSAGE("coloured steps " << coloured_steps << ", contacts " << one.pair_contacts().size());
    CHECK(coloured_steps > 300);
    CHECK(one.counters().collisions == two.counters().collisions);
    CHECK(pbtest::identical(one.state(), two.state()));
}

TEST_CASE("determinism: what a step keeps from the last (colouring, support order, the drift's checks) changes nothing") {
    // 900 grains thrown at random (area fraction 0.28, speeds to 0.5 m/s) fall
    // into a bed, once stepped on (the colouring and the support pass's order
    // kept or taken over while the contacts stand, the drift's sweep doing the
    // neighbour list's check and the wall contacts), once rebuilt from its
    // state before every step with the per-step grid (nothing kept: coloured
    // and sorted from scratch, walls found apart).
    const pb::Scene s = pb::load_scene("pile", {"particles.count=900", "particles.layout=\"random\"",
                                                "particles.max_speed=0.5"});
    pb::Simulation kept(s);
    kept.set_colouring(true, 256);
    pb::State state = kept.state();
    long coloured_steps = 0;
    for (int k = 0; k < 4000; ++k) {
        pb::Simulation fresh(s, state);
        fresh.set_colouring(true, 256);
        fresh.set_pair_search(pb::PairSearch::Grid);
        fresh.step();
        fresh.advance_angles();
        state = fresh.state();
        kept.step();
        coloured_steps += kept.colours_active();
    }
    kept.advance_angles();
    MESSAGE("coloured steps " << coloured_steps << ", contacts " << kept.pair_contacts().size());
    CHECK(coloured_steps > 300);
    CHECK(kept.last_pair_search() == pb::PairSearch::NeighborList);
    CHECK(pbtest::identical(kept.state(), state));
}

TEST_CASE("determinism: parallel_passes holds every worker at each phase's end") {
    // 2000 phases over one array of 64 values: phase c's item q reads the
    // values the other worker wrote in phase c - 1 (the array's other half)
    // and writes its own; a worker let through early would read stale values.
    // Two workers and one give the same array.
    std::vector<std::int32_t> starts;
    for (int c = 0; c <= 2000; ++c) starts.push_back(64 * c);
    auto run = [&](int threads) {
        std::vector<double> a(64, 1.0), b(64, 0.0);
        pb::parallel_passes(starts, threads, 1, [&](std::size_t begin, std::size_t end, int) {
            const std::size_t phase = begin / 64;
            std::vector<double>& from = phase % 2 ? b : a;
            std::vector<double>& to = phase % 2 ? a : b;
            for (std::size_t q = begin; q < end; ++q) {
                const std::size_t k = q % 64;
                to[k] = from[(k + 32) % 64] * 1.0001 + from[(k + 33) % 64] * 0.5 + double(phase % 7);
            }
        }, [](int) { return false; });  // (one pass)
        return a;
    };
    CHECK(run(2) == run(1));
}

TEST_CASE("determinism: parallel_passes runs each pass's phases, then its after_pass on one worker") {
    // 50 phases a pass, as in the test above; after_pass sums the array (every
    // worker's writes must be in), and the passes go on while the sum is below
    // a bound, at most 9. Two workers and one give the same arrays, the same
    // sums and the same number of passes.
    std::vector<std::int32_t> starts;
    for (int c = 0; c <= 50; ++c) starts.push_back(64 * c);
    auto run = [&](int threads, int max_passes) {
        std::vector<double> a(64, 1.0), b(64, 0.0), sums;
        std::vector<int> seen;
        const int passes = pb::parallel_passes(
            starts, threads, max_passes,
            [&](std::size_t begin, std::size_t end, int) {
                const std::size_t phase = begin / 64;
                std::vector<double>& from = phase % 2 ? b : a;
                std::vector<double>& to = phase % 2 ? a : b;
                for (std::size_t q = begin; q < end; ++q) {
                    const std::size_t k = q % 64;
                    to[k] = from[(k + 32) % 64] * 0.75 + from[(k + 33) % 64] * 0.5;
                }
            },
            [&](int pass) {
                seen.push_back(pass);
                double sum = 0.0;
                for (double x : a) sum += x;
                sums.push_back(sum);
                return sum < 1e20;
            });
        return std::make_tuple(passes, seen, sums, a);
    };
    const auto one = run(1, 9), two = run(2, 9);
    CHECK(one == two);
    // the sum grows 1.25^50 = 7e4 a pass from 64: past 1e20 in the fourth
    CHECK(std::get<0>(one) == 4);
    CHECK(std::get<1>(one) == std::vector<int>{0, 1, 2, 3});
    CHECK(std::get<0>(run(2, 3)) == 3);
    CHECK(std::get<0>(run(2, 0)) == 0);
}

TEST_CASE("determinism: PerWorker::copy_into puts every worker's items in worker order") {
    // each worker copies its own items: out holds exactly every worker's
    // items in worker order, whatever out held before, and the workers'
    // vectors are left empty
    // (2000 items: below kParallelMin, one worker copies them all)
    for (int n : {2000, 20000})
    for (int threads : {1, 2, 3}) {
        for (std::size_t before : {std::size_t(0), std::size_t(5), std::size_t(100000)}) {
            pb::PerWorker<int> items;
            items.resize(std::size_t(threads));
            pb::parallel_ranges(
                std::size_t(n), threads,
                [&](std::size_t begin, std::size_t end, int w) {
                    for (std::size_t i = begin; i < end; ++i)
                        if (i % 3 != 0) items[std::size_t(w)].push_back(int(i));
                },
                0);
            std::vector<int> out(before, -7), expected;
            for (int i = 0; i < n; ++i)
                if (i % 3 != 0) expected.push_back(i);
            items.copy_into(out, threads);
            CHECK(out == expected);
            CHECK(items.total() == 0);
        }
    }
}
