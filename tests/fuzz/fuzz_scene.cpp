// libFuzzer target for the scene parser and validator: whatever the bytes,
// the result is a scene or one SceneError -- no crash, no hang, no other
// exception. A scene that parses is also built and stepped briefly, so the
// validator's promises (everything it accepts can run) are fuzzed too.
#include "core/scene_file.hpp"
#include "core/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

namespace {

constexpr int kSteps = 20;

// The smallest radius any particle of the input can have.
double smallest_radius(const pb::Scene& scene) {
    double r = scene.particles.smallest_radius();
    for (const auto& g : scene.groups) r = std::min(r, g.particles.smallest_radius());
    for (const auto& p : scene.explicit_particles)
        if (p.radius > 0.0) r = std::min(r, p.radius);
    return std::max(r, 1e-300);
}

// The particles an input can hold within its kSteps steps: the generated or
// listed ones, every group's, and what the inlets can insert by then (no
// more than their rate and count allow, nor than fit in their regions: an
// absurd rate into a small region is cheap, and stays fuzzed).
double particle_bound(const pb::Scene& scene) {
    double n = scene.explicit_particles.empty() ? double(scene.particles.count) : double(scene.explicit_particles.size());
    for (const auto& g : scene.groups) n += g.particles.count;
    const double t = kSteps * scene.integrator.dt, r = smallest_radius(scene);
    for (const auto& inlet : scene.inlets) {
        const pb::Vec2 size = inlet.region_hi - inlet.region_lo;
        const double fits = std::abs(size.x() * size.y()) / (3.14159 * r * r) + 1.0;
        double made = std::min(inlet.rate * t + 1.0, fits);
        if (inlet.count > 0) made = std::min(made, double(inlet.count));
        n += made;
    }
    return n;
}

// Keep each input cheap, so that a "timeout" is a hang and not a scene that
// asked for a great deal of work (a scene may ask for 1e9 substeps or
// velocity passes: that is slow, not wrong). The work of a time step grows as
// particles x substeps x passes; an event-driven step's as the impacts, which
// grow as the distance a particle can cover in radii.
bool cheap_enough(const pb::Scene& scene) {
    const double n = particle_bound(scene);
    if (!(n <= 200.0)) return false;
    const double passes = double(scene.integrator.substeps) *
                          (double(scene.collision.iterations) + double(scene.collision.position_iterations) + 2.0);
    if (n * passes > 2e5) return false;
    if (scene.integrator.method == pb::Integrator::EventDriven) {
        const double t = kSteps * scene.integrator.dt;
        double speed = 4.0 * scene.particles.max_speed + scene.forces.gravity.norm() * t;
        for (const auto& g : scene.groups) speed = std::max(speed, 4.0 * g.particles.max_speed);
        for (const auto& inlet : scene.inlets) speed = std::max(speed, inlet.velocity.norm());
        for (const auto& p : scene.explicit_particles) speed = std::max(speed, std::hypot(p.vx, p.vy));
        const double radii = speed * t / smallest_radius(scene);
        if (n * std::max(radii, 1.0) > 1e6) return false;
    }
    return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    pb::Scene scene;
    try {
        scene = pb::parse_scene(text, "fuzz.toml");
    } catch (const pb::SceneError&) {
        return 0;  // a clear error is a correct answer
    }
    if (!cheap_enough(scene)) return 0;
    try {
        pb::Simulation sim(scene);
        for (int k = 0; k < kSteps; ++k) sim.step();
        for (std::size_t i = 0; i < sim.state().size(); ++i)
            if (!std::isfinite(sim.state().position[i].x()) || !std::isfinite(sim.state().velocity[i].y()))
                __builtin_trap();  // an accepted scene must not blow up
    } catch (const pb::SceneError&) {
        // e.g. the particles do not fit the layout: also a clear error
    }
    return 0;
}
