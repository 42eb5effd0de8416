// Validation of mixtures (physics.md 11.1): size distributions of [particles]
// and of each [[group]]. Kept apart from scene_validate.cpp; called from
// validate_with_origins.
#include "format.hpp"
#include "scene_keys.hpp"

#include <cmath>

namespace pb::scene_detail {

namespace {

std::string numbers_text(const std::vector<double>& xs) {
    std::vector<std::string> items;
    for (double x : xs) items.push_back(format_number(x));
    return "[" + join(items, ", ") + "]";
}

}  // namespace

void check_size_distribution(const Scene& s, const ParticleParams& p, const PopulationKeys& keys) {
    (void)s;
    switch (p.distribution()) {
        case SizeDistribution::Single: break;
        case SizeDistribution::Uniform: {
            // (without size_distribution the rule before it applies: scene_validate.cpp)
            const bool has_min = p.radius_min > 0.0, has_max = p.radius_max > 0.0;
            if (p.size_distribution && (!has_min || !has_max)) {
                const char* missing = has_min ? "radius_max" : "radius_min";
                fail(keys.where(missing), keys.name("size_distribution") + " = \"uniform\" needs " +
                                              keys.name(missing) +
                                              ": accepted radius_min > 0 and radius_max > 0 (both given)");
            }
            if (p.radius_min > p.radius_max)
                fail(keys.where("radius_min"), keys.name("radius_min") + " = " + format_number(p.radius_min) +
                                                   " is larger than " + keys.name("radius_max") + " = " +
                                                   format_number(p.radius_max) + ": accepted radius_min <= radius_max");
            break;
        }
        case SizeDistribution::Discrete: {
            if (p.radii.empty())
                fail(keys.where("radii"), keys.name("size_distribution") +
                                              " = \"discrete\" needs radii: accepted an array of radii > 0, m");
            for (double r : p.radii)
                if (!(r > 0.0) || !std::isfinite(r))
                    fail(keys.where("radii"), keys.name("radii") + " = " + numbers_text(p.radii) +
                                                  ": accepted radii > 0, m");
            if (p.fractions.size() != p.radii.size())
                fail(keys.where("fractions"), keys.name("fractions") + " = " + numbers_text(p.fractions) + " has " +
                                                  std::to_string(p.fractions.size()) + " values for " +
                                                  std::to_string(p.radii.size()) +
                                                  " radii: accepted one fraction per radius");
            double sum = 0.0;
            for (double f : p.fractions) {
                if (!(f >= 0.0))
                    fail(keys.where("fractions"), keys.name("fractions") + " = " + numbers_text(p.fractions) +
                                                      ": accepted fractions >= 0 summing to 1");
                sum += f;
            }
            // fractions written to a few digits (1/3 as 0.333) sum to 1 within 1e-3
            if (!(std::abs(sum - 1.0) <= 1e-3))
                fail(keys.where("fractions"), keys.name("fractions") + " = " + numbers_text(p.fractions) +
                                                  " sum to " + format_number(sum) +
                                                  ": accepted fractions >= 0 summing to 1 (within 1e-3)");
            break;
        }
        case SizeDistribution::Lognormal: {
            const double lo = p.lognormal_min(), hi = p.lognormal_max();
            if (!(lo < hi))
                fail(keys.where("radius_min"), keys.name("size_distribution") + " = \"lognormal\" is truncated to [" +
                                                   format_number(lo) + ", " + format_number(hi) +
                                                   "] m: accepted radius_min < radius_max");
            // the truncation must keep a fair share of the distribution, or
            // drawing by rejection would take forever
            const double zl = (std::log(lo) - std::log(p.radius_median)) / p.radius_sigma;
            const double zh = (std::log(hi) - std::log(p.radius_median)) / p.radius_sigma;
            const double mass = p.radius_sigma > 0.0 ? 0.5 * (std::erfc(zl / std::sqrt(2.0)) - std::erfc(zh / std::sqrt(2.0)))
                                                     : (lo <= p.radius_median && p.radius_median <= hi ? 1.0 : 0.0);
            if (!(mass >= 1e-3))
                fail(keys.where("radius_median"),
                     keys.name("radius_median") + " = " + format_number(p.radius_median) + " with " +
                         keys.name("radius_sigma") + " = " + format_number(p.radius_sigma) +
                         " leaves a fraction " + format_number(mass) + " of the lognormal inside [" +
                         format_number(lo) + ", " + format_number(hi) +
                         "] m: accepted a median and sigma that put at least 1e-3 of it inside the truncation");
            break;
        }
    }
}

}  // namespace pb::scene_detail
