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
