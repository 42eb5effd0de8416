// Mixtures (physics.md 11.1): size distributions drawn by the generator,
// exact counts of a discrete mixture, mass fractions, and their scene keys.
#include "core/generator.hpp"
#include "core/init.hpp"
#include "core/scene.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <vector>

namespace {

std::map<double, std::size_t> count_radii(const std::vector<double>& radii) {
    std::map<double, std::size_t> out;
    for (double r : radii) ++out[r];
    return out;
}

}  // namespace

TEST_CASE("mixture: largest remainders give counts that sum to n, each within 1 of n f") {
    // 10 x (1/3, 1/3, 1/3): 3 + 3 + 3 and one left over to the first
    // (ties go to the first radius)
    CHECK(pb::discrete_counts(10, {1.0 / 3, 1.0 / 3, 1.0 / 3}) == std::vector<std::size_t>{4, 3, 3});
    // 7 x (0.5, 0.3, 0.2) = 3.5, 2.1, 1.4: floors 3, 2, 1, the one left goes
    // to the largest remainder (0.5)
    CHECK(pb::discrete_counts(7, {0.5, 0.3, 0.2}) == std::vector<std::size_t>{4, 2, 1});
    // a zero fraction never gets a particle
    CHECK(pb::discrete_counts(5, {0.0, 1.0}) == std::vector<std::size_t>{0, 5});
    // many n and random fractions: the invariants
    pb::Rng rng(7);
    for (int trial = 0; trial < 200; ++trial) {
        std::vector<double> f(1 + trial % 5);
        for (double& x : f) x = rng.uniform();
        const double sum = std::accumulate(f.begin(), f.end(), 0.0);
        for (double& x : f) x /= sum;
        const std::size_t n = 1 + static_cast<std::size_t>(rng.uniform() * 1000);
        const auto counts = pb::discrete_counts(n, f);
        CHECK(std::accumulate(counts.begin(), counts.end(), std::size_t(0)) == n);
        for (std::size_t k = 0; k < f.size(); ++k) CHECK(std::abs(double(counts[k]) - n * f[k]) < 1.0);
    }
}

TEST_CASE("mixture: a generated discrete mixture has its counts exactly, well mixed") {
    pb::Scene scene;
    scene.box.width = scene.box.height = 1.0;
    auto& p = scene.particles;
    p.count = 101;
    p.size_distribution = pb::SizeDistribution::Discrete;
    p.radii = {0.01, 0.02, 0.015};
    p.fractions = {0.5, 0.25, 0.25};
    p.layout = pb::Layout::Random;
    const pb::State s = pb::make_initial_state(scene);
    REQUIRE(s.size() == 101);
    auto counts = count_radii(s.radius);
    // 50.5, 25.25, 25.25 -> 50, 25, 25 and the one left over to the largest remainder (0.5)
    CHECK(counts[0.01] == 51);
    CHECK(counts[0.02] == 25);
    CHECK(counts[0.015] == 25);
    // shuffled: the first half holds some of each (a sorted list would not)
    const auto first_half = count_radii(std::vector<double>(s.radius.begin(), s.radius.begin() + 50));
    CHECK(first_half.size() == 3);
    // masses follow the radii
    for (std::size_t i = 0; i < s.size(); ++i)
        CHECK(s.mass[i] == doctest::Approx(pb::particle_mass(scene, s.radius[i], p.density)).epsilon(1e-15));
}

TEST_CASE("mixture: mass fractions become number fractions n_k proportional to w_k / r_k^3") {
    pb::ParticleParams p;
    p.size_distribution = pb::SizeDistribution::Discrete;
    p.radii = {0.01, 0.02};
    p.fractions = {0.5, 0.5};
    p.fraction_by = pb::FractionBy::Mass;
    // equal masses of both sizes: 8 times as many small ones (volume ratio 2^3)
    const auto n = p.number_fractions();
    CHECK(n[0] == doctest::Approx(8.0 / 9.0).epsilon(1e-14));
    CHECK(n[1] == doctest::Approx(1.0 / 9.0).epsilon(1e-14));
    // and a generated population of 90 has 80 small and 10 large, whose
    // masses are equal in total (to rounding)
    pb::Scene scene;
    scene.box.width = scene.box.height = 1.0;
    scene.particles = p;
    scene.particles.count = 90;
    scene.particles.layout = pb::Layout::Random;
    const pb::State s = pb::make_initial_state(scene);
    auto counts = count_radii(s.radius);
    CHECK(counts[0.01] == 80);
    CHECK(counts[0.02] == 10);
    double small = 0.0, large = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) (s.radius[i] < 0.015 ? small : large) += s.mass[i];
    CHECK(small == doctest::Approx(large).epsilon(1e-12));
}

TEST_CASE("mixture: a truncated lognormal stays inside its bounds with the median it was given") {
    pb::ParticleParams p;
    p.size_distribution = pb::SizeDistribution::Lognormal;
    p.radius_median = 0.01;
    p.radius_sigma = 0.3;
    p.radius_min = 0.008;
    p.radius_max = 0.02;
    pb::ParticleGenerator generator(pb::BoxParams{}, p, pb::Rng(3));
    std::vector<double> r = generator.draw_radii(20000);
    for (double x : r) {
        REQUIRE(x >= 0.008);
        REQUIRE(x <= 0.02);
    }
    // The median of ln r truncated to [ln 0.008, ln 0.02] (z from -0.744 to
    // +2.310 around ln 0.01, sigma 0.3): the z with Phi(z) = (Phi(-0.744) +
    // Phi(2.310)) / 2 = (0.2285 + 0.9896) / 2 = 0.6090, z = 0.277, so the
    // median radius is 0.01 exp(0.3 x 0.277) = 0.01087 m. The sample median
    // of 20000 has a standard error of about 1.25 sigma_z / sqrt(n) (in z) ~
    // 0.01 in z, 0.3 % in r: 1 % is three of them.
    std::nth_element(r.begin(), r.begin() + r.size() / 2, r.end());
    CHECK(r[r.size() / 2] == doctest::Approx(0.01087).epsilon(0.01));
}

TEST_CASE("mixture: an inlet's stream draws a discrete mixture with its fractions on average") {
    pb::ParticleParams p;
    p.size_distribution = pb::SizeDistribution::Discrete;
    p.radii = {0.01, 0.03};
    p.fractions = {0.75, 0.25};
    pb::ParticleGenerator generator(pb::BoxParams{}, p, pb::Rng(11));
    std::size_t small = 0;
    const std::size_t n = 40000;
    for (std::size_t i = 0; i < n; ++i) small += generator.draw_radius() == 0.01;
    // binomial: sd sqrt(n f (1 - f)) = 87 of 30000; 4 sd
    CHECK(std::abs(double(small) - 30000.0) < 4 * 87.0);
}

TEST_CASE("mixture: scene keys read, write back and refuse bad mixtures with one line naming the key") {
    const std::string base = "[box]\nwidth = 1.0\nheight = 1.0\n[particles]\ncount = 40\nlayout = \"random\"\n";
    const pb::Scene s = pb::parse_scene(base + "size_distribution = \"discrete\"\nradii = [0.01, 0.02]\n"
                                               "fractions = [0.25, 0.75]\nfraction_by = \"mass\"\n",
                                        "mix.toml");
    CHECK(s.particles.distribution() == pb::SizeDistribution::Discrete);
    CHECK(s.particles.radii == std::vector<double>{0.01, 0.02});
    CHECK(s.particles.fraction_by == pb::FractionBy::Mass);
    // written and read back: the same mixture
    const pb::Scene again = pb::parse_scene(pb::scene_to_toml(s), "again.toml");
    CHECK(again.particles.radii == s.particles.radii);
    CHECK(again.particles.fractions == s.particles.fractions);
    CHECK(again.particles.fraction_by == pb::FractionBy::Mass);
    // the rule before the key: radius_min and radius_max alone are uniform
    const pb::Scene legacy = pb::parse_scene(base + "radius_min = 0.01\nradius_max = 0.02\n", "legacy.toml");
    CHECK(legacy.particles.distribution() == pb::SizeDistribution::Uniform);

    auto refused = [&](const std::string& extra) {
        try {
            pb::parse_scene(base + extra, "bad.toml");
        } catch (const pb::SceneError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    const std::string sum = refused("size_distribution = \"discrete\"\nradii = [0.01, 0.02]\nfractions = [0.5, 0.6]\n");
    CHECK(sum.find("particles.fractions") != std::string::npos);
    CHECK(sum.find("sum to 1.1") != std::string::npos);
    CHECK(sum.find('\n') == std::string::npos);
    const std::string length = refused("size_distribution = \"discrete\"\nradii = [0.01, 0.02]\nfractions = [1.0]\n");
    CHECK(length.find("one fraction per radius") != std::string::npos);
    CHECK(refused("size_distribution = \"discrete\"\n").find("needs radii") != std::string::npos);
    CHECK(refused("size_distribution = \"lognormal\"\nradius_median = 0.01\nradius_sigma = 0.1\nradius_min = "
                  "0.02\nradius_max = 0.03\n")
              .find("particles.radius_median") != std::string::npos);
    CHECK(refused("size_distribution = \"uniform\"\nradius_min = 0.01\n").find("particles.radius_max") !=
          std::string::npos);
    CHECK(refused("radii = [0.01, \"a\"]\n").find("particles.radii must be an array of numbers") != std::string::npos);
}

// ---- groups and materials ----

#include "core/checkpoint.hpp"
#include "core/simulation.hpp"

namespace {

using pb::Vec2;

const char* const kGroupScene = R"(
[box]
width = 1.0
height = 1.0
[particles]
count = 30
radius = 0.01
layout = "random"
[collision]
restitution = 0.9
friction = 0.2
[[group]]
name = "large"
count = 4
radius = 0.05
density = 7800.0
region = [0.0, 0.5, 1.0, 1.0]
restitution = 0.5
friction = 0.0
[[group]]
name = "small"
count = 20
size_distribution = "discrete"
radii = [0.008, 0.012]
fractions = [0.5, 0.5]
layout = "random"
region = [0.0, 0.0, 1.0, 0.4]
[[contact]]
groups = ["large", "particles"]
restitution = 0.3
)";

}  // namespace

TEST_CASE("groups: populations placed in their regions with their sizes, ids in the state") {
    const pb::Scene scene = pb::parse_scene(kGroupScene, "groups.toml");
    REQUIRE(scene.groups.size() == 2);
    CHECK(scene.population_count() == 3);
    CHECK(scene.find_population("small") == 2);
    CHECK(scene.find_population("particles") == 0);
    CHECK(scene.find_population("none") == -1);
    // a group gives radius: its sizes are its own, its speeds and layout [particles]'
    CHECK(scene.groups[0].particles.distribution() == pb::SizeDistribution::Single);
    CHECK(scene.groups[0].particles.layout == pb::Layout::Random);
    CHECK(scene.groups[0].particles.max_speed == scene.particles.max_speed);

    const pb::State s = pb::make_initial_state(scene);
    REQUIRE(s.size() == 54);
    std::map<int, int> count;
    for (std::size_t i = 0; i < s.size(); ++i) {
        ++count[s.group[i]];
        if (s.group[i] == 1) {
            CHECK(s.radius[i] == 0.05);
            CHECK(s.position[i].y() >= 0.5 + 0.05);  // inside its region
            CHECK(s.mass[i] == doctest::Approx(7800.0 * 4.0 / 3.0 * 3.141592653589793 * 0.05 * 0.05 * 0.05));
        }
        if (s.group[i] == 2) CHECK(s.position[i].y() <= 0.4 - s.radius[i]);
        for (std::size_t j = 0; j < i; ++j)
            REQUIRE((s.position[i] - s.position[j]).norm() >= s.radius[i] + s.radius[j]);
    }
    CHECK(count[0] == 30);
    CHECK(count[1] == 4);
    CHECK(count[2] == 20);
    // the discrete group's counts exact: 10 and 10
    int small = 0;
    for (std::size_t i = 0; i < s.size(); ++i) small += s.group[i] == 2 && s.radius[i] == 0.008;
    CHECK(small == 10);

    // written and read back: the same groups and contacts
    const pb::Scene again = pb::parse_scene(pb::scene_to_toml(scene), "again.toml");
    REQUIRE(again.groups.size() == 2);
    CHECK(again.groups[1].particles.radii == scene.groups[1].particles.radii);
    CHECK(again.groups[0].region_lo == scene.groups[0].region_lo);
    CHECK(again.contacts.size() == 1);
    CHECK(pb::make_initial_state(again).position == s.position);
}

TEST_CASE("groups: pair values from [[contact]], else the mean of the two materials") {
    const pb::Scene scene = pb::parse_scene(kGroupScene, "groups.toml");
    // listed: large-particles e = 0.3, f not given -> the rule (0.0 + 0.2) / 2
    CHECK(scene.pair_material(1, 0).restitution == 0.3);
    CHECK(scene.pair_material(0, 1).friction == doctest::Approx(0.1));
    // unlisted: large-small, the mean of 0.5 and small's 0.9 (collision.restitution)
    CHECK(scene.pair_material(1, 2).restitution == doctest::Approx(0.7));
    CHECK(scene.pair_material(2, 1).friction == doctest::Approx(0.1));
    // a material with itself: its own
    CHECK(scene.pair_material(1, 1).restitution == 0.5);
    CHECK(scene.pair_material(2, 2).restitution == 0.9);
}

TEST_CASE("groups: a head-on impact takes the pair's e, a wall impact the group's unless the wall has its own") {
    // Frictionless head-on impact of equal disks: the relative normal
    // velocity reverses times e exactly (physics.md 2.5).
    pb::Scene scene = pb::parse_scene(kGroupScene, "groups.toml");
    scene.forces.gravity = Vec2(0.0, 0.0);
    scene.collision.rest_velocity = 0.0;
    scene.box.left.restitution = 0.25;  // the left side's own value wins over a group's
    pb::State s;
    const double m = 1.0;
    s.add(Vec2(0.30, 0.5), Vec2(1.0, 0.0), 0.05, m, 0.4, 0.0, 0.0, 1);    // large
    s.add(Vec2(0.4001, 0.5), Vec2(-1.0, 0.0), 0.05, m, 0.4, 0.0, 0.0, 2);  // small
    s.add(Vec2(0.5, 0.0501), Vec2(0.0, -1.0), 0.05, m, 0.4, 0.0, 0.0, 1);  // large, towards the floor
    s.add(Vec2(0.0501, 0.8), Vec2(-1.0, 0.0), 0.05, m, 0.4, 0.0, 0.0, 1);  // large, towards the left side
    pb::Simulation sim(scene, s);
    sim.step();
    const pb::State& t = sim.state();
    // large-small: e = (0.5 + 0.9) / 2 = 0.7 -> each bounces back at 0.7
    CHECK(t.velocity[0].x() == doctest::Approx(-0.7).epsilon(1e-12));
    CHECK(t.velocity[1].x() == doctest::Approx(0.7).epsilon(1e-12));
    // the floor has no value of its own: the group's e = 0.5
    CHECK(t.velocity[2].y() == doctest::Approx(0.5).epsilon(1e-12));
    // the left side has its own e = 0.25
    CHECK(t.velocity[3].x() == doctest::Approx(0.25).epsilon(1e-12));
}

TEST_CASE("groups: a checkpoint keeps each particle's group") {
    pb::Scene scene = pb::parse_scene(kGroupScene, "groups.toml");
    pb::Simulation sim(scene);
    sim.step();
    const std::string text = pb::checkpoint_to_text(sim, pb::RunProgress{}, 0);
    CHECK(text.find("\ngroups 54 ") != std::string::npos);
    pb::Checkpoint cp = pb::checkpoint_from_text(text, "cp");
    CHECK(cp.state.group == sim.state().group);
    // a scene without groups writes no such line
    pb::Simulation plain(pb::parse_scene("[particles]\ncount = 5\n", "plain.toml"));
    CHECK(pb::checkpoint_to_text(plain, pb::RunProgress{}, 0).find("groups") == std::string::npos);
}

TEST_CASE("groups: bad groups and contacts are refused with one line naming the key") {
    auto refused = [&](const std::string& text) {
        try {
            pb::parse_scene(text, "bad.toml");
        } catch (const pb::SceneError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    const std::string base = "[particles]\ncount = 5\n";
    const std::string unknown = refused(base + "[[group]]\nname = \"a\"\ncount = 2\n[[contact]]\ngroups = [\"a\", \"b\"]\n");
    CHECK(unknown.find("bad.toml:7: [[contact]] #1 groups names \"b\", which is no group") == 0);
    const std::string big = refused(base + "[[group]]\nname = \"a\"\ncount = 2\nradius = 0.2\nregion = [0.0, 0.0, 0.3, 0.3]\n");
    CHECK(big.find("[[group]] #1 region = [0, 0, 0.3, 0.3] does not fit one particle") != std::string::npos);
    const std::string many = refused(base + "[[group]]\nname = \"a\"\ncount = 500\nradius = 0.02\nregion = [0.0, 0.0, 0.3, 0.3]\n");
    CHECK(many.find("[[group]] #1 count = 500 does not fit its region") != std::string::npos);
    CHECK(refused(base + "[[group]]\nname = \"particles\"\n").find("name = \"particles\"") != std::string::npos);
    CHECK(refused(base + "[[group]]\nname = \"a\"\n[[group]]\nname = \"a\"\n").find("unique") != std::string::npos);
    CHECK(refused(base + "[[group]]\nname = \"a\"\nfractions = [0.5]\nsize_distribution = \"discrete\"\nradii = [0.01, 0.02]\n")
              .find("[[group]] #1 fractions") != std::string::npos);
    CHECK(refused(base + "[[contact]]\ngroups = [\"particles\"]\n").find("groups has 1 names") != std::string::npos);
    CHECK(refused(base + "[[contact]]\ngroups = [1, 2]\n").find("must be an array of strings") != std::string::npos);
    CHECK(refused(base + "[[group]]\nname = \"a\"\nshape = \"disk\"\n").find("unknown key 'shape' in [[group]] #1") !=
          std::string::npos);
    // a random group that is accepted but jams: one line from the placement
    const std::string jam = refused(base + "[[group]]\nname = \"a\"\ncount = 60\nradius = 0.02\nlayout = \"random\"\n"
                                           "region = [0.0, 0.0, 0.3, 0.3]\n");
    CHECK(jam == "accepted");
    CHECK_THROWS_AS(pb::make_initial_state(pb::parse_scene(base + "[[group]]\nname = \"a\"\ncount = 60\nradius = 0.02\n"
                                                                  "layout = \"random\"\nregion = [0.0, 0.0, 0.3, 0.3]\n",
                                                           "jam.toml")),
                    pb::SceneError);
}

TEST_CASE("groups: an inlet of a group inserts that group's sizes, density and id") {
    const pb::Scene scene = pb::parse_scene(R"(
[particles]
count = 5
[[group]]
name = "big"
count = 0
radius = 0.03
density = 1000.0
[[inlet]]
region = [0.0, 0.5, 0.8, 0.8]
rate = 100.0
count = 6
velocity = [0.0, -0.5]
group = "big"
)",
                                            "inlet.toml");
    pb::Simulation sim(scene);
    for (int k = 0; k < 1000; ++k) sim.step();  // 0.1 s: the six are due after 0.06 s
    const pb::State& s = sim.state();
    int inserted = 0;
    for (std::size_t i = 0; i < s.size(); ++i)
        if (s.group[i] == 1) {
            ++inserted;
            CHECK(s.radius[i] == 0.03);
            CHECK(s.mass[i] == doctest::Approx(1000.0 * 4.0 / 3.0 * 3.141592653589793 * 0.03 * 0.03 * 0.03));
        }
    CHECK(inserted == 6);
    CHECK(s.size() == 11);
    // a region too small for the group's particles is refused, naming the group's sizes
    try {
        pb::parse_scene("[particles]\ncount = 5\n[[group]]\nname = \"big\"\ncount = 0\nradius = 0.1\n[[inlet]]\n"
                        "region = [0.1, 0.1, 0.25, 0.25]\nrate = 10.0\ngroup = \"big\"\n",
                        "small.toml");
        FAIL("accepted");
    } catch (const pb::SceneError& e) {
        CHECK(std::string(e.what()).find("too small for one particle of radius 0.1 m ([[group]] #1 sizes)") !=
              std::string::npos);
    }
}
