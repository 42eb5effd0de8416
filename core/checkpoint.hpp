// Checkpoints: everything a run needs to continue exactly as if it had never
// stopped -- the state arrays in their current order, the counters, the run
// loop's progress -- as text with every double in hexadecimal (%a), so that
// nothing is rounded. No random numbers are drawn after t = 0, so there is no
// generator state to keep. The scene itself is kept beside it (scene.toml).
#pragma once

#include "run_loop.hpp"
#include "simulation.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace pb {

struct Checkpoint {
    State state;
    double angle_time = 0.0;
    Counters counters;
    std::vector<std::uint64_t> report_contacts;
    RunProgress progress;
    std::int64_t timeseries_bytes = 0;  // length of timeseries.csv when it was taken
};

std::string checkpoint_to_text(const Simulation& sim, const RunProgress& progress, std::int64_t timeseries_bytes);
// Throws SceneError (naming `source` and the line) on anything malformed.
Checkpoint checkpoint_from_text(const std::string& text, const std::string& source);
void restore_checkpoint(Simulation& sim, Checkpoint checkpoint);

}  // namespace pb
