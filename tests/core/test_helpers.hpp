// Shared helpers of the core physics tests: a particle record for the pure
// collision functions, relative comparisons with an explicit scale, a state
// hash, and scenes built in code.
#pragma once

#include "core/checkpoint.hpp"
#include "core/init.hpp"
#include "core/metrics.hpp"
#include "core/rng.hpp"
#include "core/scene.hpp"
#include "core/simulation.hpp"
#include "core/state.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace pbtest {

using pb::Vec2;

constexpr double kPi = 3.14159265358979323846;

// 2D cross product a x b (z component).
inline double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

inline double sign_of(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }

inline Vec2 rotate(const Vec2& a, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return Vec2(c * a.x() - s * a.y(), s * a.x() + c * a.y());
}

// |a - b| <= tol * scale: "equal to a relative tolerance of the natural scale".
// The scale is passed explicitly so that a quantity that happens to be near
// zero (a slip after sticking, a momentum component) is not compared with
// itself.
inline bool close(double a, double b, double scale, double tol) {
    return std::abs(a - b) <= tol * scale;
}
inline bool close(const Vec2& a, const Vec2& b, double scale, double tol) {
    return (a - b).norm() <= tol * scale;
}

// Least-squares slope of log(err) against log(dt): an integrator's observed order.
inline double fitted_order(const std::vector<double>& dts, const std::vector<double>& errs) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const double n = double(dts.size());
    for (std::size_t i = 0; i < dts.size(); ++i) {
        const double x = std::log(dts[i]), y = std::log(errs[i]);
        sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// One particle for the pure collision functions.
struct Body {
    Vec2 x = Vec2::Zero();
    Vec2 v = Vec2::Zero();
    double w = 0.0;  // rad/s
    double r = 0.0;  // m
    double m = 0.0;  // kg
    double I = 0.0;  // kg m^2
    double kinetic() const { return 0.5 * m * v.squaredNorm() + 0.5 * I * w * w; }
};

inline Body make_body(const Vec2& x, const Vec2& v, double w, double r, double m, double kappa) {
    Body b;
    b.x = x;
    b.v = v;
    b.w = w;
    b.r = r;
    b.m = m;
    b.I = kappa * m * r * r;
    return b;
}

// FNV-1a (64 bit) over raw bytes.
inline void fnv1a(std::uint64_t& h, const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < n; ++k) {
        h ^= p[k];
        h *= 1099511628211ull;
    }
}

// Hash of the bytes of every position, velocity and spin, in particle order.
inline std::uint64_t state_hash(const pb::State& s) {
    std::uint64_t h = 14695981039346656037ull;
    for (std::size_t i = 0; i < s.size(); ++i) {
        const double q[5] = {s.position[i].x(), s.position[i].y(), s.velocity[i].x(), s.velocity[i].y(),
                             s.omega[i]};
        fnv1a(h, q, sizeof q);
    }
    return h;
}

// Bit-for-bit equality of the dynamic arrays of two states.
inline bool identical(const pb::State& a, const pb::State& b) {
    if (a.size() != b.size() || a.time != b.time || a.steps != b.steps) return false;
    auto same = [](const auto& x, const auto& y) {
        return std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
    };
    return same(a.position, b.position) && same(a.velocity, b.velocity) && same(a.omega, b.omega) &&
           same(a.angle, b.angle) && same(a.id, b.id);
}

inline bool all_finite(const pb::State& s) {
    for (std::size_t i = 0; i < s.size(); ++i)
        if (!s.position[i].allFinite() || !s.velocity[i].allFinite() || !std::isfinite(s.omega[i]) ||
            !std::isfinite(s.angle[i]))
            return false;
    return true;
}

// A scene with one explicit particle in a box so large that no wall is
// reached during the test (walls can be asked for with a smaller box).
inline pb::Scene single_particle_scene(double radius, double density, const Vec2& x, const Vec2& v,
                                       double omega = 0.0, double box = 1.0e4) {
    pb::Scene scene;
    scene.name = "test-single";
    scene.box.width = box;
    scene.box.height = box;
    scene.particles.radius = radius;
    scene.particles.density = density;
    pb::ExplicitParticle p;
    p.x = x.x();
    p.y = x.y();
    p.vx = v.x();
    p.vy = v.y();
    p.omega = omega;
    p.radius = radius;
    p.density = density;
    scene.explicit_particles.push_back(p);
    scene.collision.restitution = 1.0;
    scene.collision.friction = 0.0;
    scene.collision.wall_restitution = 1.0;
    scene.collision.wall_friction = 0.0;
    scene.run.stop_at_ubar = 0.0;
    return scene;
}

inline void set_fluid(pb::Scene& scene, const char* preset, pb::DragModel drag) {
    const auto fluid = pb::find_fluid_preset(preset);
    scene.fluid.preset = preset;
    scene.fluid.density = fluid->density;
    scene.fluid.viscosity = fluid->viscosity;
    scene.fluid.drag = drag;
}

// Largest overlap of any pair, relative to the smaller radius, by brute force
// over all pairs (minimum image in a periodic box).
inline double max_pair_overlap(const pb::State& s, const pb::BoxParams& box) {
    double worst = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j) {
            Vec2 d = s.position[j] - s.position[i];
            if (box.boundary == pb::Boundary::Periodic) {
                d.x() -= box.width * std::round(d.x() / box.width);
                d.y() -= box.height * std::round(d.y() / box.height);
            }
            const double ov = s.radius[i] + s.radius[j] - d.norm();
            if (ov > 0.0) worst = std::max(worst, ov / std::min(s.radius[i], s.radius[j]));
        }
    return worst;
}

// Runs sim until its first checkpoint falls due (every `interval` s of
// simulated time) and returns that checkpoint's text; empty if none did.
inline std::string run_to_first_checkpoint(pb::Simulation& sim, double interval) {
    std::string saved;
    pb::RunHooks hooks;
    hooks.checkpoint_interval = interval;
    hooks.on_checkpoint = [&](const pb::Simulation& s, const pb::RunProgress& p) {
        if (saved.empty()) saved = pb::checkpoint_to_text(s, p, 0);
    };
    hooks.should_stop = [&] { return !saved.empty(); };
    pb::run_simulation_with_hooks(sim, hooks);
    return saved;
}

}  // namespace pbtest
