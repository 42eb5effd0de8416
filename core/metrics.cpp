#include "metrics.hpp"

#include "parallel.hpp"

#include <algorithm>
#include <vector>

#include <cmath>

namespace pb {

double mean_speed(const State& s, int threads) {
    const std::size_t n = s.size();
    if (n == 0) return 0.0;
    // partial sums over fixed chunks, added in chunk order: the same result
    // with any number of threads
    constexpr std::size_t chunk = 4096;
    const std::size_t chunks = (n + chunk - 1) / chunk;
    std::vector<double> partial(chunks, 0.0);
    parallel_for(chunks, chunks * chunk >= kParallelMin ? threads : 1, [&](std::size_t c) {
        double sum = 0.0;
        const std::size_t end = std::min(n, (c + 1) * chunk);
        for (std::size_t i = c * chunk; i < end; ++i) sum += s.velocity[i].norm();
        partial[c] = sum;
    });
    double sum = 0.0;
    for (double p : partial) sum += p;
    return sum / double(n);
}

Energies kinetic_energy(const State& s) {
    Energies e;
    for (std::size_t i = 0; i < s.size(); ++i) {
        e.translational += 0.5 * s.mass[i] * s.velocity[i].squaredNorm();
        e.rotational += 0.5 * s.inertia[i] * s.omega[i] * s.omega[i];
    }
    return e;
}

Vec2 centre_of_mass_velocity(const State& s) {
    Vec2 momentum = Vec2::Zero();
    double mass = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        momentum += s.mass[i] * s.velocity[i];
        mass += s.mass[i];
    }
    return mass > 0.0 ? Vec2(momentum / mass) : Vec2::Zero();
}

double granular_temperature(const State& s) {
    if (s.size() == 0) return 0.0;
    const Vec2 u = centre_of_mass_velocity(s);
    double sum = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) sum += 0.5 * s.mass[i] * (s.velocity[i] - u).squaredNorm();
    return sum / double(s.size());
}

std::vector<GroupStatistics> group_statistics(const State& s, int populations) {
    std::vector<GroupStatistics> out(static_cast<std::size_t>(std::max(populations, 1)));
    std::vector<Vec2> momentum(out.size(), Vec2::Zero());
    std::vector<double> mass(out.size(), 0.0);
    auto group_of = [&](std::size_t i) {
        const std::int32_t g = i < s.group.size() ? s.group[i] : 0;
        return g >= 0 && std::size_t(g) < out.size() ? std::size_t(g) : std::size_t(0);
    };
    for (std::size_t i = 0; i < s.size(); ++i) {
        GroupStatistics& g = out[group_of(i)];
        ++g.count;
        g.mean_height += s.position[i].y();
        g.mean_speed += s.velocity[i].norm();
        momentum[group_of(i)] += s.mass[i] * s.velocity[i];
        mass[group_of(i)] += s.mass[i];
    }
    for (std::size_t i = 0; i < s.size(); ++i) {
        const std::size_t k = group_of(i);
        out[k].kT += 0.5 * s.mass[i] * (s.velocity[i] - momentum[k] / mass[k]).squaredNorm();
    }
    for (auto& g : out)
        if (g.count > 0) {
            g.mean_height /= double(g.count);
            g.mean_speed /= double(g.count);
            g.kT /= double(g.count);
        }
    return out;
}

Vec2 total_momentum(const State& s) {
    Vec2 p = Vec2::Zero();
    for (std::size_t i = 0; i < s.size(); ++i) p += s.mass[i] * s.velocity[i];
    return p;
}

double angular_momentum(const State& s) {
    double L = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const Vec2& x = s.position[i];
        const Vec2& v = s.velocity[i];
        L += s.inertia[i] * s.omega[i] + s.mass[i] * (x.x() * v.y() - x.y() * v.x());
    }
    return L;
}

TauTracker::TauTracker(const RunParams& run)
    : threshold_(run.tau_threshold), reference_(run.ubar_reference), fixed_speed_(run.ubar_reference_speed) {}

void TauTracker::start(double t0, double u_initial) {
    u_initial_ = reference_ == RunParams::UbarReference::Value ? fixed_speed_ : u_initial;
    t_prev_ = t0;
    ubar_prev_ = 1.0;
    tau_.reset();
}

bool TauTracker::update(double t, double u_avg) {
    if (follows_peak() && u_avg > u_initial_) {
        // a new peak: Ubar = 1 here, and tau can only come after it
        u_initial_ = u_avg;
        t_prev_ = t;
        ubar_prev_ = 1.0;
        return false;
    }
    if (!defined() || tau_) return false;
    const double ubar = u_avg / u_initial_;
    bool crossed = false;
    if (ubar <= threshold_) {
        // linear interpolation between the two steps that bracket the crossing
        const double drop = ubar_prev_ - ubar;
        const double frac = drop > 0.0 ? (ubar_prev_ - threshold_) / drop : 1.0;
        tau_ = t_prev_ + frac * (t - t_prev_);
        crossed = true;
    }
    t_prev_ = t;
    ubar_prev_ = ubar;
    return crossed;
}

}  // namespace pb
