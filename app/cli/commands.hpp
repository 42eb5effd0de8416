// The subcommands of particlebox. Each returns the process exit code:
// 0 success, 2 bad usage or input, 1 a failure while running.
#pragma once

#include "export.hpp"

#include <string>
#include <vector>

namespace pb {

struct RunOptions {
    std::string scene;                  // a .toml path or a built-in name
    std::vector<std::string> overrides; // --set key=value, then --seed / --tmax
    std::string out_dir;                // empty: out/<scene name>
    bool quiet = false;
    int threads = 0;                    // --threads (0: all cores)
    bool force = false;                 // --force: write into a non-empty --out
    double checkpoint_every = 0.0;      // --checkpoint-every DT (s of simulated time; 0: only on interruption)
    std::string resume_dir;             // --resume DIR: continue the run saved there
    std::string resume_tmax;            // with --resume, --tmax T: go on to T (a complete run is extended)
    ExportOptions exports;              // --frames, --plot, --video, --vtk (export.hpp)
};

int run_command(const RunOptions& options);

// particlebox plot DIR: the figures of a finished run from its files
// (timeseries.csv, summary.json, scene.toml; final_state.csv for --frames).
struct PlotOptions {
    std::string dir;
    bool frames = false;   // also final_frame.png, the final state drawn as the run's frames are
    ExportOptions exports; // the figure options: --plot-log, --size, --overlay, --color, --color-range
    bool quiet = false;
};
int plot_command(const PlotOptions& options);
// No name: every built-in scene with its description; a name: that scene's
// TOML, to copy as a template (SceneError for an unknown name).
int scenes_command(const std::string& name = "");

struct BenchOptions {
    std::vector<long> sizes = {35, 1000, 10000, 100000, 1000000};
    std::vector<long> fast_sizes = {1000, 10000, 100000, 1000000};  // the gas at dt = 1e-3, speeds to 1 m/s
    long pile_size = 10000;
    long settled_pile_size = 0;         // the pile settled once, then timed from that state (0: skip)
    bool silo = false;                  // the silo scene discharging (2000 grains)
    long silo_size = 0;                 // the silo widened to hold this many grains (0: skip)
    long vibrated_size = 0;             // grains in the vibrated bed, widened to fit (0: skip)
    long event_driven_size = 0;         // the elastic gas stepped event-driven (0: skip)
    bool contention = false;            // each case again beside a busy competing process
    std::string clock = "wall";         // wall | cpu (the process's CPU time: one thread on a busy machine)
    long flow_size = 10000;             // particles in the still / flowing fluid pair (0: skip)
    long measure_size = 0;  // the gas of this N sampled with [measure] pressure and temperature off and on (0: skip)
    std::vector<int> threads = {1, 2};  // each case with each thread count (0: the default policy)
    int repeats = 5;
    double seconds = 0.4;   // wall time aimed at per repeat
    std::string csv_path;   // also write the table as CSV
};
int bench_command(const BenchOptions& options);

// particlebox sweep (app/cli/sweep_command.cpp, studies/sweep_run.hpp): a grid of
// --vary values times K seeds, each run into OUT/runs/<id>/, then OUT/runs.csv,
// tau.csv, ubar.png, tau.png. README.md "Sweeps".
struct SweepOptions {
    std::string scene;                   // a .toml path or a built-in name
    std::vector<std::string> vary;       // KEY=V1,V2,... or KEY=START:STOP:STEP (STOP included)
    int seeds = 1;                       // seeds 1..K (particles.seed)
    int jobs = 0;                        // parallel runs (0: all cores), each single-threaded
    std::string out_dir;                 // empty: out/sweep-<scene name>
    std::vector<std::string> overrides;  // --set key=value
    std::string tmax;                    // --tmax (run.t_max), empty: the scene's
    bool resume = false;                 // skip runs whose summary.json exists
    bool quiet = false;                  // nothing on stdout
    std::string emit_jobs;               // FILE: write one `particlebox run` command per run instead
    std::string collect;                 // DIR: the tables and figures from a sweep's run directories
};
int sweep_command(const SweepOptions& options);

// particlebox tradeoff: accuracy against cost over a ladder of integrator
// settings (app/tradeoff_command.cpp, docs/accuracy.md).
struct TradeoffOptions {
    std::string scene;                   // a .toml path or a built-in name
    std::vector<std::string> overrides;  // --set key=value, then --tmax
    int seeds = 4;                       // K runs per setting (particles.seed, +1, ...)
    std::vector<double> dts;             // --dt (empty: 4e-3 down by 4x to a floor set by --budget)
    std::vector<std::string> methods;    // --methods (empty: euler, symplectic-euler, velocity-verlet)
    std::vector<int> iterations;         // --iterations, collision.iterations (empty: 1, 10)
    std::string out_dir;                 // empty: out/tradeoff-<scene name>
    bool force = false;                  // write into a non-empty out_dir
    int jobs = 0;                        // runs in parallel (0: all cores)
    double budget = 40.0;                // s of wall time the default ladder aims at
    std::string reference = "auto";      // auto | event-driven | finest
    int reference_seeds = 0;             // event-driven reference runs (0: 4 x seeds)
};
int tradeoff_command(const TradeoffOptions& options);

}  // namespace pb
