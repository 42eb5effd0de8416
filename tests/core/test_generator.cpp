// The particle generator (core/generator.hpp): placement without overlaps in
// a region, radii, velocity draws, and its random-number state.
#include "core/generator.hpp"
#include "core/init.hpp"
#include "core/scene.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using pb::Vec2;

struct Disk {
    Vec2 x;
    double r;
};

pb::Scene box_scene(double width, double height, pb::Boundary boundary) {
    pb::Scene scene;
    scene.box.width = width;
    scene.box.height = height;
    scene.box.set_boundary(boundary);
    return scene;
}

pb::Scene motion_scene(pb::VelocityDistribution distribution, double max_speed, double max_omega) {
    pb::Scene scene;
    scene.particles.velocity_distribution = distribution;
    scene.particles.max_speed = max_speed;
    scene.particles.max_omega = max_omega;
    return scene;
}

// The closest approach of any two disks, relative to the sum of their radii
// (>= 1: none overlaps), through the periodic images when asked.
double closest_relative_distance(const std::vector<Disk>& disks, const pb::BoxParams& box) {
    double closest = INFINITY;
    for (std::size_t i = 0; i < disks.size(); ++i)
        for (std::size_t j = i + 1; j < disks.size(); ++j) {
            Vec2 d = disks[j].x - disks[i].x;
            if (box.boundary == pb::Boundary::Periodic) {
                d.x() -= box.width * std::round(d.x() / box.width);
                d.y() -= box.height * std::round(d.y() / box.height);
            }
            closest = std::min(closest, d.norm() / (disks[i].r + disks[j].r));
        }
    return closest;
}

}  // namespace

TEST_CASE("generator: places in a region, inside it and overlapping nothing already there") {
    pb::Scene scene = box_scene(1.0, 1.0, pb::Boundary::Walls);
    scene.particles.radius_min = 0.01;
    scene.particles.radius_max = 0.03;
    pb::ParticleGenerator generator(scene, 42);
    const pb::Region region{Vec2(0.2, 0.3), Vec2(0.7, 0.6)};

    // particles already present, some inside the region
    std::vector<Disk> disks = {{Vec2(0.3, 0.4), 0.05}, {Vec2(0.6, 0.5), 0.04}, {Vec2(0.1, 0.1), 0.05}};
    pb::Occupancy occupied(scene.box, 0.05, 100);
    for (const auto& d : disks) occupied.add(d.x, d.r);

    const int wanted = 30;
    for (int i = 0; i < wanted; ++i) {
        const double r = generator.draw_radius();
        CHECK(r >= 0.01);
        CHECK(r <= 0.03);
        const auto x = generator.place_in_region(region, r, occupied);
        REQUIRE(x.has_value());
        // the whole disk inside the region
        CHECK(x->x() - r >= 0.2);
        CHECK(x->x() + r <= 0.7);
        CHECK(x->y() - r >= 0.3);
        CHECK(x->y() + r <= 0.6);
        disks.push_back({*x, r});
    }
    CHECK(occupied.size() == 3 + wanted);
    CHECK(closest_relative_distance(disks, scene.box) >= 1.0);
}

TEST_CASE("generator: a periodic box is filled whole, without overlaps through the images") {
    const pb::Scene scene = box_scene(0.5, 0.3, pb::Boundary::Periodic);
    pb::ParticleGenerator generator(scene, 7);
    pb::Occupancy occupied(scene.box, 0.02, 40);
    std::vector<Disk> disks;
    bool near_an_edge = false;
    for (int i = 0; i < 40; ++i) {
        const auto x = generator.place_in_region(pb::whole_box(scene.box), 0.02, occupied);
        REQUIRE(x.has_value());
        CHECK(x->x() >= 0.0);
        CHECK(x->x() < 0.5);
        CHECK(x->y() >= 0.0);
        CHECK(x->y() < 0.3);
        near_an_edge = near_an_edge || x->x() < 0.02 || x->y() < 0.02;
        disks.push_back({*x, 0.02});
    }
    CHECK(near_an_edge);  // centres may lie closer than r to an edge: the disk wraps
    CHECK(closest_relative_distance(disks, scene.box) >= 1.0);
}

TEST_CASE("generator: a region too small or too full is a clear failure") {
    const pb::Scene scene = box_scene(1.0, 1.0, pb::Boundary::Walls);
    pb::ParticleGenerator generator(scene, 3);
    pb::Occupancy occupied(scene.box, 0.05, 10);

    SUBCASE("narrower than the disk: empty, without a draw") {
        const pb::Rng before = generator.rng();
        CHECK_FALSE(generator.place_in_region({Vec2(0.1, 0.1), Vec2(0.18, 0.9)}, 0.05, occupied).has_value());
        CHECK_FALSE(generator.place_in_region({Vec2(0.9, 0.1), Vec2(1.5, 0.9)}, 0.06, occupied).has_value());
        CHECK(generator.rng() == before);
        CHECK(occupied.size() == 0);
    }
    SUBCASE("room for one disk only: the second gives up after its tries") {
        const pb::Region cell{Vec2(0.0, 0.0), Vec2(0.1, 0.1)};
        CHECK(generator.place_in_region(cell, 0.05, occupied, 100).has_value());
        CHECK_FALSE(generator.place_in_region(cell, 0.05, occupied, 100).has_value());
        CHECK(occupied.size() == 1);
    }
    SUBCASE("a batch stops at the first particle without a place: the count says how many fitted") {
        pb::Scene large = scene;
        large.particles.radius = 0.05;
        pb::ParticleGenerator large_generator(large, 3);
        const pb::Region cell{Vec2(0.0, 0.0), Vec2(0.1, 0.1)};  // room for one of r = 0.05
        const auto placed = large_generator.place_particles(cell, 5, occupied, 2000);
        CHECK(placed.centres.size() == 1);
        CHECK(placed.radii.size() == 1);
        CHECK(occupied.size() == 1);
        const auto more = large_generator.place_particles(pb::whole_box(scene.box), 20, occupied);
        CHECK(more.centres.size() == 20);
        CHECK(occupied.size() == 21);
    }
    SUBCASE("make_initial_state names the layout that did not fit") {
        pb::Scene full = scene;
        full.source = "full.toml";
        full.particles.layout = pb::Layout::Random;
        full.particles.count = 700;
        full.particles.radius = 0.02;  // area fraction 0.88: random placement jams near 0.5
        try {
            pb::make_initial_state(full);
            FAIL("no error");
        } catch (const pb::SceneError& e) {
            const std::string what = e.what();
            CHECK(what.rfind("full.toml: particles.count = 700 does not fit the random layout: placed ", 0) == 0);
        }
    }
}

TEST_CASE("generator: a larger disk than the cells were made for is still seen") {
    const pb::Scene scene = box_scene(1.0, 1.0, pb::Boundary::Walls);
    pb::Occupancy occupied(scene.box, 0.01, 1000);  // small cells
    occupied.add(Vec2(0.5, 0.5), 0.2);
    CHECK(occupied.overlaps(Vec2(0.5, 0.74), 0.05));
    CHECK(occupied.overlaps(Vec2(0.5, 0.5 + 0.29), 0.1));
    CHECK_FALSE(occupied.overlaps(Vec2(0.5, 0.76), 0.05));
}

TEST_CASE("generator: Maxwellian velocities have zero momentum and the asked mean speed") {
    const pb::Scene scene = motion_scene(pb::VelocityDistribution::Maxwell, 0.37, 2.0);
    pb::ParticleGenerator generator(scene, 11);
    std::vector<double> masses;
    for (int i = 0; i < 400; ++i) masses.push_back(1e-3 * (1.0 + (i % 7)));
    const auto motions = generator.draw_motions(masses);
    REQUIRE(motions.size() == masses.size());

    Vec2 momentum = Vec2::Zero();
    double momentum_scale = 0.0, mean_speed = 0.0, slowest = INFINITY, fastest = 0.0;
    for (std::size_t i = 0; i < motions.size(); ++i) {
        const double speed = motions[i].velocity.norm();
        momentum += masses[i] * motions[i].velocity;
        momentum_scale += masses[i] * speed;
        mean_speed += speed;
        slowest = std::min(slowest, speed);
        fastest = std::max(fastest, speed);
        CHECK(std::abs(motions[i].omega) <= 2.0);
    }
    mean_speed /= double(motions.size());
    CHECK(momentum.norm() <= 1e-12 * momentum_scale);
    CHECK(std::abs(mean_speed - 0.37) <= 1e-12 * 0.37);
    // a distribution, not one speed: a 2D Maxwellian spreads well beyond 2x the mean
    CHECK(slowest < 0.2 * 0.37);
    CHECK(fastest > 2.0 * 0.37);
}

TEST_CASE("generator: uniform velocities are within the asked speed and spin") {
    const pb::Scene scene = motion_scene(pb::VelocityDistribution::Uniform, 0.2, 0.5);
    pb::ParticleGenerator generator(scene, 5);
    const auto motions = generator.draw_motions(std::vector<double>(300, 1e-3));
    double fastest = 0.0;
    for (const auto& m : motions) {
        CHECK(m.velocity.norm() <= 0.2 * (1 + 1e-12));
        CHECK(std::abs(m.omega) <= 0.5);
        fastest = std::max(fastest, m.velocity.norm());
    }
    CHECK(fastest > 0.19);
}

TEST_CASE("generator: the same seed gives the same particles, another seed others") {
    pb::Scene scene = box_scene(1.0, 1.0, pb::Boundary::Walls);
    scene.particles.radius_min = 0.01;
    scene.particles.radius_max = 0.02;
    scene.particles.velocity_distribution = pb::VelocityDistribution::Maxwell;
    auto draw = [&](pb::ParticleGenerator generator) {
        pb::Occupancy occupied(scene.box, 0.02, 50);
        std::vector<double> values, masses;
        for (int i = 0; i < 50; ++i) {
            const double r = generator.draw_radius();
            const Vec2 x = *generator.place_in_region(pb::whole_box(scene.box), r, occupied);
            values.insert(values.end(), {r, x.x(), x.y()});
            masses.push_back(r * r);
        }
        for (const auto& m : generator.draw_motions(masses))
            values.insert(values.end(), {m.velocity.x(), m.velocity.y(), m.omega});
        return values;
    };
    const auto nine = draw(pb::ParticleGenerator(scene, 9));
    CHECK(draw(pb::ParticleGenerator(scene, 9)) == nine);
    CHECK(draw(pb::ParticleGenerator(scene.box, scene.particles, pb::Rng(9))) == nine);
    CHECK(draw(pb::ParticleGenerator(scene, 10)) != nine);
}

TEST_CASE("generator: a saved random-number state continues the same sequence") {
    pb::Scene scene;
    scene.particles.velocity_distribution = pb::VelocityDistribution::Maxwell;
    pb::ParticleGenerator generator(scene, 2024);
    // an odd number of normal draws leaves one kept for the next call: the
    // saved state must carry it
    generator.rng().normal();
    generator.rng().uniform();
    const std::string saved = generator.rng().save_state();

    auto continue_from = [&](pb::ParticleGenerator& g) {
        std::vector<double> values;
        for (const auto& m : g.draw_motions(std::vector<double>(9, 1.0)))
            values.insert(values.end(), {m.velocity.x(), m.velocity.y(), m.omega});
        values.push_back(g.rng().uniform());
        return values;
    };
    const std::vector<double> original = continue_from(generator);

    pb::Rng restored(1);
    restored.restore_state(saved);
    pb::ParticleGenerator resumed(scene, restored);
    CHECK(continue_from(resumed) == original);

    // a fresh generator of the same seed differs (the state is what carries on)
    pb::ParticleGenerator fresh(scene, 2024);
    CHECK(continue_from(fresh) != original);

    // not a state: refused, the old state kept
    pb::Rng kept(5);
    const pb::Rng copy = kept;
    CHECK_THROWS_AS(kept.restore_state("12 34"), std::invalid_argument);
    CHECK_THROWS_AS(kept.restore_state(saved + " 1"), std::invalid_argument);
    CHECK(kept == copy);
}

TEST_CASE("generator: make_initial_state is the generator's radii, places and motions in order") {
    pb::Scene scene = box_scene(0.6, 0.4, pb::Boundary::Walls);
    scene.particles.layout = pb::Layout::Random;
    scene.particles.count = 80;
    scene.particles.radius_min = 0.008;
    scene.particles.radius_max = 0.015;
    scene.particles.velocity_distribution = pb::VelocityDistribution::Maxwell;
    scene.particles.seed = 77;
    const pb::State state = pb::make_initial_state(scene);
    REQUIRE(state.size() == 80);

    pb::ParticleGenerator generator(scene);
    std::vector<double> radii(80), masses(80);
    for (auto& r : radii) r = generator.draw_radius();
    pb::Occupancy occupied(scene.box, 0.015, 80);
    std::vector<Vec2> centres;
    for (double r : radii) centres.push_back(*generator.place_in_region(pb::whole_box(scene.box), r, occupied));
    for (int i = 0; i < 80; ++i) masses[i] = pb::particle_mass(scene, radii[i], scene.particles.density);
    const auto motions = generator.draw_motions(masses);
    for (std::size_t i = 0; i < state.size(); ++i) {
        const auto k = static_cast<std::size_t>(state.id[i]);  // State::add may order by size
        CHECK(state.radius[i] == radii[k]);
        CHECK(state.position[i] == centres[k]);
        CHECK(state.velocity[i] == motions[k].velocity);
        CHECK(state.omega[i] == motions[k].omega);
    }
}
