// Checkpoints: everything a run needs to continue exactly as if it had never
// stopped -- the particle arrays in their current order (with the time their
// lazy angles refer to), the counters, the report-original model's contact
// memory, the event-driven stepper's whole state (its queue as laid out, cell
// lists, rest masks, TC clocks, local times), a slot for the inlets' generator
// state, and the run loop's progress -- as text with every double in
// hexadecimal (%a), so that nothing is rounded. The scene itself is kept
// beside it (scene.toml). Version 2 (the magic line); version 1 files, which
// had no event-driven state, are refused with a message that says so. Scenes
// with open sides, outlets or inlets add "open" lines before "end" (the next
// id, the flow counts, the inlets' counts and the recirculation queue); a file
// without them is read as before, its next id one past its largest. Scenes
// with [measure] energy_budget add a "budget" line (the budget's running sums
// as hexadecimal long doubles, %La) so that its terms go on across a resume;
// a file without it (written before the budget was saved) restores the
// budget started afresh at the checkpoint's state, and Checkpoint says so
// (energy_budget empty) for the caller to warn.
#pragma once

#include "run_loop.hpp"
#include "simulation.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace pb {

struct Checkpoint {
    State state;                                   // angle_time included
    Counters counters;
    std::vector<std::uint64_t> report_contacts;    // sorted id keys
    std::optional<EventDrivenState> event_driven;  // with integrator.method = "event-driven"
    std::vector<std::uint64_t> inlet_rng;          // Simulation::inlet_rng(): empty without inlets
    // with open sides, outlets or inlets (the "open" lines; next_id is in state)
    std::optional<OpenBoundaryState> open_boundaries;
    // the energy budget's sums ("budget" line); empty when the file has none
    std::optional<EnergyBudgetTotals> energy_budget;
    RunProgress progress;
    std::int64_t timeseries_bytes = 0;  // length of timeseries.csv when it was taken
};

std::string checkpoint_to_text(const Simulation& sim, const RunProgress& progress, std::int64_t timeseries_bytes);
// Throws SceneError (naming `source` and the line) on anything malformed.
Checkpoint checkpoint_from_text(const std::string& text, const std::string& source);
// The budget goes on from the checkpoint's sums when both the scene and the
// file have them; a scene with the budget and a file without it starts it
// afresh at the restored state (terms zero from there).
void restore_checkpoint(Simulation& sim, Checkpoint checkpoint);

}  // namespace pb
