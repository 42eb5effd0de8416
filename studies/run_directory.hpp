// The run directory, as `particlebox run` writes it (README, "Command
// line"): timeseries.csv, summary.json, final_state.csv, scene.toml, and
// checkpoint.txt while a run is unfinished. Every file is written atomically;
// summary.json last, and "complete": true only for a run that reached its end.
#pragma once

#include "studies/executor.hpp"

#include "core/checkpoint.hpp"
#include "core/run_loop.hpp"
#include "core/scene.hpp"
#include "core/simulation.hpp"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace pb::studies {

extern const char* const kCheckpointFile;  // "checkpoint.txt"
// A complete run's state at its end, kept so that it can be extended
// (particlebox run --resume DIR --tmax T)
extern const char* const kFinalCheckpointFile;  // "final_checkpoint.txt"

// One row of timeseries.csv, and its header. A scene with open sides, outlets
// or inlets (OpenBoundaries::in_scene) adds the columns n,outflow,inflow at
// the end of each row; every other scene's file is as it always was.
extern const char* const kTimeseriesHeader;
// The optional columns at the end of each row, by what the scene has.
struct TimeseriesColumns {
    bool wall_work = false;  // moving walls: wall_work (J, physics.md 10.2)
    bool flow = false;       // open sides, outlets, inlets: n, outflow, inflow (physics.md 10.4)
    // a flowing fluid (physics.md 12): strain_fraction; with gravity also
    // settling_speed (m/s) and, where the still fluid has a terminal speed,
    // settling_ratio = settling_speed / terminal speed
    bool fluid_flow = false;
    bool settling = false;
    double terminal_speed = 0.0;  // m/s, 0: no settling_ratio column
    // [measure] (physics.md 11.2)
    bool pressure = false;   // pressure, p_left, p_right, p_floor, p_ceiling, p_wall1, ... (N/m)
    int obstacles = 0;       // how many p_wallK columns
    bool temperature = false;  // kT (J)
    bool energy_budget = false;  // the energy budget's terms (physics.md 11.3)
};
TimeseriesColumns timeseries_columns(const Scene& scene);
std::string timeseries_header(const TimeseriesColumns& columns = {});
std::string timeseries_row(const Sample& s, const TimeseriesColumns& columns = {});
// final_state.csv: one row per particle in id order, every double exact (%.17g).
// with_groups (scenes with [[group]]): a last column, group (0 [particles], 1 + k group k)
std::string final_state_csv(const State& s, bool with_groups = false);
void write_final_state(const std::string& path, const State& s, bool with_groups = false);

struct RunDirectoryOptions {
    int threads = 1;
    double checkpoint_every = 0.0;         // s of simulated time; 0: only when stopped
    const Cancellation* cancel = nullptr;  // stops the run at a step boundary: checkpointed, resumable
    bool keep_final_checkpoint = true;     // a complete run leaves final_checkpoint.txt (to extend it)
    // extra outputs driven by the run (the command line's exports); all optional
    std::function<void(const Simulation&)> on_start;                     // before the first step
    std::function<void(const Simulation&, const Sample&)> on_sample;     // each row as it is written
    std::function<void(const Simulation&, const RunResult&)> on_complete;  // only for a complete run
};

struct RunDirectoryResult {
    RunResult result;
    Counters counters;
    std::size_t particles = 0;
    int threads = 1;
    double wall_seconds = 0.0;
    std::optional<double> energy_drift;
    bool complete = false;
};

// A run saved with a checkpoint: its scene.toml and checkpoint.txt.
struct SavedRun {
    Scene scene;
    Checkpoint checkpoint;
};
// Throws SceneError naming the file when either is missing or malformed.
// With t_max, the run goes on to that time: an unfinished run from its
// checkpoint, a complete one from its final_checkpoint.txt (t_max beyond its
// end; refused for a run that stopped at run.stop_at_ubar).
SavedRun load_saved_run(const std::filesystem::path& dir, std::optional<double> t_max = std::nullopt);
// What a resume of `saved` should warn about ("" for nothing): a checkpoint
// written before checkpoints carried the energy budget's sums, of a run that
// measures the budget, restarts the budget's terms at the checkpoint.
std::string resume_warning(const SavedRun& saved);

// Where a run goes when no directory is given: out/<scene name>.
std::filesystem::path default_run_dir(const Scene& scene);
// A fresh run may go into `dir` if it is missing or empty, or if `overwrite`
// (the command line's --force); else SceneError with the one-line message.
void check_run_dir_free(const std::filesystem::path& dir, bool overwrite,
                        const std::string& remedy = "add --force to overwrite it, or --resume it to continue a run "
                                                    "saved there");

// A fresh run into `dir` (created; its files are replaced).
RunDirectoryResult write_run_directory(const Scene& scene, const std::filesystem::path& dir,
                                       const RunDirectoryOptions& options = {});
// Continues the run saved in `dir` to the same bytes as an uninterrupted run.
RunDirectoryResult resume_run_directory(SavedRun saved, const std::filesystem::path& dir,
                                        const RunDirectoryOptions& options = {});

}  // namespace pb::studies
