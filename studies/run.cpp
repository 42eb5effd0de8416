#include "studies/run.hpp"

#include <chrono>
#include <ctime>

namespace pb::studies {

double thread_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

double mechanical_energy(const Simulation& sim) { return kinetic_energy(sim.state()).total() + sim.potential_energy(); }

bool conserves_energy(const Scene& sc) {
    const auto& c = sc.collision;
    const bool walls_elastic = sc.box.fully_periodic() ||
                               (c.wall_restitution == 1.0 && c.wall_friction == 0.0 &&
                                sc.box.wall_model == WallModel::Crowe);
    const bool fluid_off = !sc.has_fluid() || (sc.fluid.drag == DragModel::Off && !sc.fluid.spin_drag);
    return c.model == CollisionModel::Crowe && c.restitution == 1.0 && c.friction == 0.0 &&
           walls_elastic && fluid_off && sc.resolved_rest_velocity() == 0.0;
}

std::optional<double> energy_drift(const Scene& scene, double energy_start, double energy_end) {
    if (conserves_energy(scene) && energy_start > 0.0) return (energy_end - energy_start) / energy_start;
    return std::nullopt;
}

RunRecord run_scene(const Scene& scene, const RunRequest& request) {
    RunRecord out;
    Simulation sim(scene);
    sim.set_threads(request.threads);
    out.threads = sim.threads();
    out.particles = sim.state().size();
    out.energy_start = mechanical_energy(sim);
    const Cancellation* cancel = request.cancel;
    const double cpu0 = thread_cpu_seconds();
    const auto wall0 = std::chrono::steady_clock::now();
    out.result = run_simulation(
        sim,
        [&](const Sample& s) {
            if (request.keep_samples) out.samples.push_back(s);
            if (request.on_sample) request.on_sample(sim, s);
        },
        [cancel] { return cancel && cancel->cancelled(); });
    out.cpu_seconds = thread_cpu_seconds() - cpu0;
    out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    out.counters = sim.counters();
    out.energy_end = mechanical_energy(sim);
    out.final_state = sim.state();
    return out;
}

}  // namespace pb::studies
