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
            const double zl = (dmath::log(lo) - dmath::log(p.radius_median)) / p.radius_sigma;
            const double zh = (dmath::log(hi) - dmath::log(p.radius_median)) / p.radius_sigma;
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

void check_groups(const Scene& s, const Origins& o) {
    std::vector<std::string> known = {quoted_string(Scene::kParticlesGroup)};
    for (const auto& g : s.groups) known.push_back(quoted_string(g.name));
    for (std::size_t i = 0; i < s.groups.size(); ++i) {
        const GroupParams& g = s.groups[i];
        const std::string entry = entry_name("group", i);
        if (g.name.empty() || g.name == Scene::kParticlesGroup)
            fail(o.entry_at("group", i, "name"),
                 entry + " name = " + quoted_string(g.name) +
                     ": accepted a name that is not empty and not \"particles\" (the [particles] population's)");
        for (std::size_t j = 0; j < i; ++j)
            if (s.groups[j].name == g.name)
                fail(o.entry_at("group", i, "name"),
                     entry + " name = " + quoted_string(g.name) + " is also " + entry_name("group", j) +
                         "'s: accepted unique names");
        if (s.integrator.method == Integrator::EventDriven)
            fail(o.at_any({"integrator.method"}),
                 "integrator.method = \"event-driven\" does not take [[group]] materials: accepted a time-stepped "
                 "integrator with [[group]] entries");
        check_size_distribution(s, g.particles,
                                {[entry](const std::string& k) { return entry + " " + k; },
                                 [&o, i](const std::string& k) { return o.entry_at("group", i, k); }});
        const Vec2 lo = g.has_region() ? g.region_lo : Vec2(0.0, 0.0);
        const Vec2 hi = g.has_region() ? g.region_hi : Vec2(s.box.width, s.box.height);
        const std::string region = entry + " region = [" + format_number(lo.x()) + ", " + format_number(lo.y()) +
                                   ", " + format_number(hi.x()) + ", " + format_number(hi.y()) + "]";
        if (!(hi.x() > lo.x() && hi.y() > lo.y()))
            fail(o.entry_at("group", i, "region"), region + " is empty: accepted x0 < x1 and y0 < y1");
        if (lo.x() < 0.0 || lo.y() < 0.0 || hi.x() > s.box.width || hi.y() > s.box.height)
            fail(o.entry_at("group", i, "region", true),
                 region + " is not inside the box: accepted 0 <= x0 < x1 <= box.width and 0 <= y0 < y1 <= box.height");
        if (g.particles.count == 0) continue;
        const double r = g.particles.largest_radius(), r_small = g.particles.smallest_radius();
        const double w = hi.x() - lo.x(), h = hi.y() - lo.y();
        if (2.0 * r > w || 2.0 * r > h)
            fail(o.entry_at("group", i, "region", true),
                 region + " does not fit one particle of the group (radius " + format_number(r) +
                     " m): accepted a region at least 2 r wide and high");
        // densest packing of disks, pi / (2 sqrt 3)
        const double fraction = g.particles.count * 3.14159265358979323846 * r_small * r_small / (w * h);
        if (fraction > 0.9069)
            fail(o.entry_at("group", i, "count"),
                 entry + " count = " + std::to_string(g.particles.count) + " does not fit its region: area fraction " +
                     format_rounded(fraction) + " of " + region.substr(entry.size() + 1) +
                     ", accepted at most 0.9069 (densest packing)");
    }
    for (std::size_t i = 0; i < s.contacts.size(); ++i) {
        const ContactParams& c = s.contacts[i];
        const std::string entry = entry_name("contact", i);
        if (c.groups.size() != 2)
            fail(o.entry_at("contact", i, "groups"),
                 entry + " groups has " + std::to_string(c.groups.size()) +
                     " names: accepted two names of groups, e.g. groups = [\"large\", \"small\"]");
        for (const auto& name : c.groups)
            if (s.find_population(name) < 0 || name.empty())
                fail(o.entry_at("contact", i, "groups"),
                     entry + " groups names " + quoted_string(name) + ", which is no group: accepted " +
                         join(known, " | "));
    }
    for (std::size_t i = 0; i < s.inlets.size(); ++i) {
        const InletParams& in = s.inlets[i];
        if (s.find_population(in.group) < 0)
            fail(o.entry_at("inlet", i, "group"),
                 entry_name("inlet", i) + " group = " + quoted_string(in.group) + " names no [[group]]: accepted \"\" | " +
                     join(known, " | "));
    }
}

}  // namespace pb::scene_detail
