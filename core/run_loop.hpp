// A headless run: step until t_max or until Ubar reaches run.stop_at_ubar,
// tracking tau every step and handing a Sample to the caller at t = 0, every
// output interval and at the end.
#pragma once

#include "metrics.hpp"
#include "simulation.hpp"

#include <functional>
#include <optional>

namespace pb {

struct RunResult {
    std::optional<double> tau;    // s; empty if Ubar never reached the threshold (or is undefined)
    double u_initial = 0.0;       // m/s
    double t_end = 0.0;           // s
    std::int64_t steps = 0;
    bool stopped_at_ubar = false; // ended early because Ubar reached stop_at_ubar
    bool interrupted = false;     // should_stop() said so
    double stepping_seconds = 0.0;  // wall time inside the steps (set-up and output excluded)
};

// The metrics of the current state.
Sample take_sample(const Simulation& sim, const TauTracker& tracker);

RunResult run_simulation(Simulation& sim, const std::function<void(const Sample&)>& on_sample,
                         const std::function<bool()>& should_stop = {});

}  // namespace pb
