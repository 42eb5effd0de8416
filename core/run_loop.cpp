#include "run_loop.hpp"

#include <chrono>
#include <cmath>

namespace pb {

Sample take_sample(const Simulation& sim, const TauTracker& tracker) {
    const State& s = sim.state();
    Sample out;
    out.t = s.time;
    out.u_avg = mean_speed(s);
    out.ubar = tracker.ubar(out.u_avg);
    out.kinetic = kinetic_energy(s);
    out.potential = sim.potential_energy();
    out.collisions = sim.counters().collisions;
    out.wall_hits = sim.counters().wall_hits;
    out.max_overlap = sim.counters().interval_max_overlap;
    return out;
}

RunResult run_simulation(Simulation& sim, const std::function<void(const Sample&)>& on_sample,
                         const std::function<bool()>& should_stop) {
    using Clock = std::chrono::steady_clock;
    const RunParams& run = sim.scene().run;
    RunResult result;
    TauTracker tracker(run.tau_threshold);
    tracker.start(sim.state().time, mean_speed(sim.state()));
    result.u_initial = tracker.u_initial();

    auto emit = [&]() {
        if (on_sample) on_sample(take_sample(sim, tracker));
        sim.reset_interval();
    };
    emit();

    const double dt = sim.scene().integrator.dt;
    const double t_stop = run.t_max - 0.5 * dt;  // no extra step for round-off
    const double interval = run.output_interval;
    double next_output = sim.state().time + interval;
    double last_output = sim.state().time;
    const bool stop_early = run.stop_at_ubar > 0.0 && tracker.defined();
    double stepping = 0.0;
    auto started = Clock::now();

    while (sim.state().time < t_stop) {
        if (should_stop && should_stop()) {
            result.interrupted = true;
            break;
        }
        sim.step();
        const double t = sim.state().time;
        // the mean speed is needed every step only until tau (and the stop) are known
        if (!tracker.reached() || stop_early) {
            const double u = mean_speed(sim.state(), sim.threads());
            tracker.update(t, u);
            if (stop_early && u / tracker.u_initial() <= run.stop_at_ubar) {
                result.stopped_at_ubar = true;
                break;
            }
        }
        if (t >= next_output - 1e-9 * interval) {
            const auto now = Clock::now();
            stepping += std::chrono::duration<double>(now - started).count();
            emit();
            last_output = t;
            next_output = interval * (std::floor(t / interval + 1e-9) + 1.0);
            started = Clock::now();
        }
    }
    stepping += std::chrono::duration<double>(Clock::now() - started).count();
    if (sim.state().time != last_output) emit();

    result.tau = tracker.tau();
    result.t_end = sim.state().time;
    result.steps = sim.state().steps;
    result.stepping_seconds = stepping;
    return result;
}

}  // namespace pb
