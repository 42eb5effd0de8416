// Lees-Edwards sheared periodic images (physics.md 10.4): the row of images
// above the box is displaced along x by shear_rate * height * t and moves at
// +shear_rate * height. Tested: the sheared minimum image, a particle crossing
// the ceiling, the pair search across the moving edge against brute force, a
// collision with an image against its closed form, the linear mean velocity
// profile of steady simple shear, and that a zero shear rate is exactly the
// periodic box.
#include "core/pair_search.hpp"
#include "core/scene_file.hpp"
#include "test_helpers.hpp"

#include <doctest/doctest.h>

#include <vector>

using namespace pbtest;

namespace {

pb::Scene sheared_box(double width, double height, double shear_rate) {
    pb::Scene scene;
    scene.box.width = width;
    scene.box.height = height;
    scene.box.set_boundary(pb::Boundary::LeesEdwards);
    scene.box.shear_rate = shear_rate;
    scene.collision.restitution = 1.0;
    scene.collision.friction = 0.0;
    scene.integrator.dt = 1e-5;
    return scene;
}

}  // namespace

TEST_CASE("lees-edwards: the separation through the nearest sheared image") {
    const double W = 1.0, H = 2.0, offset = 0.3;
    // same row: plain periodic along x
    CHECK(pb::minimum_image_sheared(Vec2(0.9, 0.1), W, H, offset).isApprox(Vec2(-0.1, 0.1)));
    // j near the ceiling, i near the floor: j's image below is displaced by -offset
    // x_j - x_i = 0.2 -> image at 0.2 - 0.3 = -0.1
    CHECK(pb::minimum_image_sheared(Vec2(0.2, 1.9), W, H, offset).isApprox(Vec2(-0.1, -0.1)));
    // and the reverse pair: +offset, then the nearest image along x
    CHECK(pb::minimum_image_sheared(Vec2(-0.2, -1.9), W, H, offset).isApprox(Vec2(0.1, 0.1)));
    CHECK(pb::minimum_image_sheared(Vec2(0.9, -1.9), W, H, offset).isApprox(Vec2(0.2, 0.1)));
    // antisymmetric, as a separation must be
    for (const Vec2& d : {Vec2(0.45, 1.2), Vec2(-0.7, 1.6), Vec2(0.05, -1.01)})
        CHECK(pb::minimum_image_sheared(d, W, H, offset).isApprox(-pb::minimum_image_sheared(-d, W, H, offset)));
    // the image row's velocity: j above (raw) is seen through the row below (-U)
    CHECK(pb::sheared_image_velocity(1.9, H, 0.5) == -0.5);
    CHECK(pb::sheared_image_velocity(-1.9, H, 0.5) == 0.5);
    CHECK(pb::sheared_image_velocity(0.9, H, 0.5) == 0.0);
}

TEST_CASE("lees-edwards: a particle leaving through the ceiling comes back displaced and slowed") {
    const double shear_rate = 2.0, W = 0.5, H = 0.4, U = shear_rate * H;
    pb::Scene scene = sheared_box(W, H, shear_rate);
    scene.particles.count = 0;
    scene.particles.radius = 0.01;
    pb::State s;
    const double t0 = 0.13;  // offset U t = 0.104 m
    s.time = s.angle_time = t0;
    s.add(Vec2(0.2, H - 1e-6), Vec2(0.05, 1.0), 0.01, 1.0, 0.4);
    pb::Simulation sim(scene, s);
    sim.step();
    const double t1 = t0 + scene.integrator.dt;
    const pb::State& after = sim.state();
    // it crossed at t1 (the wrap happens at the end of the drift)
    const double x_free = 0.2 + 0.05 * scene.integrator.dt;
    const double y_free = H - 1e-6 + 1.0 * scene.integrator.dt;
    CHECK(after.position[0].y() == doctest::Approx(y_free - H).epsilon(1e-12));
    CHECK(x_free - U * t1 > 0.0);  // (no wrap along x needed)
    CHECK(after.position[0].x() == doctest::Approx(x_free - U * t1).epsilon(1e-12));
    CHECK(after.velocity[0].x() == doctest::Approx(0.05 - U).epsilon(1e-12));
    CHECK(after.velocity[0].y() == 1.0);
}

TEST_CASE("lees-edwards: the pair search finds the pairs across the moving edge as brute force does") {
    // a dense random configuration, every method at several offsets; the
    // neighbour list kept across offset changes (its skin must cover the drift)
    pb::BoxParams box;
    box.width = 0.5;
    box.height = 0.45;
    box.set_boundary(pb::Boundary::LeesEdwards);
    pb::Rng rng(41);
    pb::State s;
    for (int i = 0; i < 800; ++i) {
        const double r = rng.uniform(0.005, 0.015);
        s.add(Vec2(rng.uniform(0.0, box.width), rng.uniform(0.0, box.height)), Vec2::Zero(), r, 1.0, 0.4);
    }
    pb::PairFinder list;
    int across = 0;
    for (const double offset : {0.0, 0.0007, 0.0014, 0.013, 0.25, 0.4999, 0.3}) {
        pb::PairFinder brute, grid;
        std::vector<pb::PairContact> a, b, c;
        brute.find(s, box, a, pb::PairSearch::BruteForce, offset);
        grid.find(s, box, b, pb::PairSearch::Grid, offset);
        list.find(s, box, c, pb::PairSearch::NeighborList, offset);
        REQUIRE(grid.last_method() == pb::PairSearch::Grid);
        INFO("offset " << offset);
        CHECK(a.size() > 500);
        REQUIRE(a.size() == b.size());
        REQUIRE(a.size() == c.size());
        bool same = true;
        for (std::size_t k = 0; k < a.size(); ++k) {
            same = same && a[k].i == b[k].i && a[k].j == b[k].j && a[k].normal == b[k].normal &&
                   a[k].overlap == b[k].overlap && a[k].i == c[k].i && a[k].j == c[k].j && a[k].overlap == c[k].overlap;
            across += std::abs(s.position[a[k].i].y() - s.position[a[k].j].y()) > 0.5 * box.height;
        }
        CHECK(same);
    }
    CHECK(across > 20);  // the edge was crossed: the test saw sheared pairs
}

TEST_CASE("lees-edwards: a particle hit by an image gets the image's velocity (elastic, equal masses)") {
    // A at rest near the floor; B at rest near the ceiling, placed so that its
    // image below touches A from the right: the image moves at -U, so in A's
    // frame it arrives head-on (along the normal n) at -U n_x and, e = 1, f = 0,
    // equal masses, hands A its normal velocity: v_A = -U n_x n, v_B = +U n_x n.
    const double shear_rate = 1.0, W = 1.0, H = 1.0, U = shear_rate * H, r = 0.05;
    pb::Scene scene = sheared_box(W, H, shear_rate);
    scene.particles.count = 0;
    scene.particles.radius = r;
    scene.collision.rest_velocity = 0.0;
    const double t0 = 0.25;  // offset 0.25 m
    pb::State s;
    s.time = s.angle_time = t0;
    s.add(Vec2(0.5, 0.005), Vec2::Zero(), r, 1.0, 0.4);
    s.add(Vec2(0.5 + 0.099 + U * t0, H - 0.005), Vec2::Zero(), r, 1.0, 0.4);
    pb::Simulation sim(scene, s);
    sim.step();
    const double t1 = t0 + scene.integrator.dt;
    const pb::State& after = sim.state();
    const Vec2 d = pb::minimum_image_sheared(s.position[1] - s.position[0], W, H, U * t1);
    const Vec2 n = d.normalized();
    CHECK(d.norm() < 2 * r);
    CHECK(sim.counters().collisions == 1);
    CHECK(close(after.velocity[0], Vec2(-U * n.x() * n), U, 1e-9));
    CHECK(close(after.velocity[1], Vec2(U * n.x() * n), U, 1e-9));
    // the lab-frame momentum is conserved by the impact; the energy comes from the shear
    CHECK(close(after.velocity[0] + after.velocity[1], Vec2::Zero(), U, 1e-12));
}

TEST_CASE("lees-edwards: steady simple shear of an inelastic gas has the linear profile u_x = shear_rate (y - H/2)") {
    // 600 spheres of r = 8 mm in a 0.5 m box (area fraction 0.48), e = 0.9, sheared at 2/s,
    // started in the profile with a small random part. Over 4 s each particle
    // has ~30 impacts: the profile is carried by the images, and the mean
    // velocity in five horizontal slabs, averaged over 20 snapshots of the
    // second half, is U (y - H/2) within 0.02 m/s. (Slab noise: the velocity
    // spread grows to ~0.06 m/s, ~120 particles per slab, 20 correlated
    // snapshots: a standard error of ~0.005 m/s; 0.02 is four of those.)
    const double shear_rate = 2.0, W = 0.5, H = 0.5;
    pb::Scene scene = sheared_box(W, H, shear_rate);
    scene.particles.count = 600;
    scene.particles.radius = 0.008;
    scene.particles.max_speed = 0.01;
    scene.collision.restitution = 0.9;
    scene.integrator.dt = 1e-4;
    pb::Simulation sim(scene);
    constexpr int kSlabs = 5;
    std::vector<double> sum(kSlabs, 0.0), count(kSlabs, 0.0);
    double max_overlap = 0.0;
    for (int k = 1; k <= 40000; ++k) {
        sim.step();
        if (k > 20000 && k % 1000 == 0) {
            const pb::State& s = sim.state();
            for (std::size_t i = 0; i < s.size(); ++i) {
                const int slab = std::min(kSlabs - 1, static_cast<int>(s.position[i].y() / H * kSlabs));
                sum[slab] += s.velocity[i].x();
                count[slab] += 1.0;
            }
        }
    }
    max_overlap = sim.counters().max_overlap;
    REQUIRE(all_finite(sim.state()));
    CHECK(sim.counters().collisions > 600 * 20);
    for (int slab = 0; slab < kSlabs; ++slab) {
        const double y = (slab + 0.5) * H / kSlabs;
        INFO("slab " << slab << " mean u_x " << sum[slab] / count[slab]);
        CHECK(close(sum[slab] / count[slab], shear_rate * (y - 0.5 * H), 1.0, 0.02));
    }
    CHECK(max_overlap < 0.05);  // per-impact overlap of a time-stepped hard sphere: a few % of r at most
    // every centre inside the box
    for (const Vec2& x : sim.state().position)
        CHECK((x.x() >= 0.0 && x.x() < W && x.y() >= 0.0 && x.y() < H));
}

TEST_CASE("lees-edwards at zero shear rate is the periodic box, bit for bit") {
    pb::Scene sheared = sheared_box(0.5, 0.5, 0.0);
    sheared.particles.count = 300;
    sheared.particles.radius = 0.01;
    sheared.particles.max_speed = 0.5;
    sheared.collision.restitution = 0.8;
    sheared.collision.friction = 0.3;
    sheared.integrator.dt = 1e-4;
    pb::Scene periodic = sheared;
    periodic.box.set_boundary(pb::Boundary::Periodic);
    pb::Simulation a(sheared), b(periodic);
    for (int k = 0; k < 2000; ++k) {
        a.step();
        b.step();
    }
    CHECK(a.counters().collisions > 100);
    CHECK(identical(a.state(), b.state()));
}
