// A headless run: step until t_max or until Ubar reaches run.stop_at_ubar,
// tracking tau every step and handing a Sample to the caller at t = 0, every
// output interval and at the end. The loop can stop on request, checks the
// state at every output interval, and can be saved and resumed exactly.
#pragma once

#include "metrics.hpp"
#include "simulation.hpp"

#include <functional>
#include <optional>
#include <string>

namespace pb {

// What the loop carries between steps, beyond the simulation itself: enough
// to continue a run from a checkpoint as if it had never stopped.
struct RunProgress {
    TauTracker::Saved tracker{0.2, 0.0, 0.0, 1.0, std::nullopt};
    double next_output = 0.0;     // s
    double last_output = 0.0;     // s
    double stepping_seconds = 0.0;
    double initial_energy = 0.0;  // J, KE + PE at t = 0 (kept for energy_drift)
};

struct RunResult {
    std::optional<double> tau;    // s; empty if Ubar never reached the threshold (or is undefined)
    double u_initial = 0.0;       // m/s
    double u_reference = 0.0;     // m/s, what Ubar divided by at the end (U(0) unless run.ubar_reference says else)
    double t_end = 0.0;           // s
    std::int64_t steps = 0;
    bool stopped_at_ubar = false; // ended early because Ubar reached stop_at_ubar
    bool interrupted = false;     // should_stop() said so
    std::string failure;          // non-empty: the state became invalid (NaN, outside the box); says where
    double stepping_seconds = 0.0;  // wall time inside the steps (set-up and output excluded)
    RunProgress progress;         // where the loop stopped (to checkpoint an interrupted run)
};

struct RunHooks {
    std::function<void(const Sample&)> on_sample;  // t = 0, each output interval, the end
    std::function<bool()> should_stop;             // asked before every step
    std::function<void(const Simulation&)> on_step;  // after every step (before its sample, if one is due)
    // Called right after the sample at which a checkpoint falls due (every
    // checkpoint_interval of simulated time, rounded up to an output interval).
    double checkpoint_interval = 0.0;  // s; 0: never
    std::function<void(const Simulation&, const RunProgress&)> on_checkpoint;
};

// The metrics of the current state.
Sample take_sample(const Simulation& sim, const TauTracker& tracker);

// The first particle whose state is not finite or whose centre is outside its
// box (beyond the tolerance of the contact model), described in one line; empty
// if all are fine.
std::string find_invalid_particle(const Simulation& sim);

// A run from the simulation's current state (resume: the progress saved with it).
RunResult run_simulation_with_hooks(Simulation& sim, const RunHooks& hooks, const RunProgress* resume = nullptr);
RunResult run_simulation(Simulation& sim, const std::function<void(const Sample&)>& on_sample,
                         const std::function<bool()>& should_stop = {});

}  // namespace pb
