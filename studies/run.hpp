// A run as data: a scene in, its samples (the rows of timeseries.csv), the
// loop's result, the counters and the final state out. No files.
#pragma once

#include "studies/executor.hpp"

#include "core/run_loop.hpp"
#include "core/scene.hpp"
#include "core/simulation.hpp"

#include <functional>
#include <optional>
#include <vector>

namespace pb::studies {

struct RunRequest {
    int threads = 1;                     // for the particle loops
    bool keep_samples = true;            // RunRecord::samples
    const Cancellation* cancel = nullptr;  // stops the run at a step boundary
    std::function<void(const Simulation&, const Sample&)> on_sample;  // each sample as it is taken
};

struct RunRecord {
    std::vector<Sample> samples;
    RunResult result;
    Counters counters;
    State final_state;
    std::size_t particles = 0;
    int threads = 1;
    double energy_start = 0.0, energy_end = 0.0;  // J, KE + PE
    double wall_seconds = 0.0;  // the loop, from the first sample to the last
    double cpu_seconds = 0.0;   // CPU time of the calling thread in the loop (threads = 1: the run's cost)

    bool complete() const { return !result.interrupted && result.failure.empty(); }
};

// Runs the scene from t = 0. Throws SceneError for a scene that cannot be set up.
RunRecord run_scene(const Scene& scene, const RunRequest& request = {});

// Energy is conserved only by elastic, frictionless contacts without
// dissipative forces; then the relative drift of KE + PE checks a run.
bool conserves_energy(const Scene& scene);
// (end - start) / start where the scene conserves energy, else empty.
std::optional<double> energy_drift(const Scene& scene, double energy_start, double energy_end);

// Mechanical energy, KE + PE, J.
double mechanical_energy(const Simulation& sim);

// CPU seconds of the calling thread.
double thread_cpu_seconds();

}  // namespace pb::studies
