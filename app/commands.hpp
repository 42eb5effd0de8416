// The subcommands of particlebox. Each returns the process exit code:
// 0 success, 2 bad usage or input, 1 a failure while running.
#pragma once

#include <string>
#include <vector>

namespace pb {

struct RunOptions {
    std::string scene;                  // a .toml path or a built-in name
    std::vector<std::string> overrides; // --set key=value, then --seed / --tmax
    std::string out_dir;                // empty: out/<scene name>
    bool quiet = false;
};

int run_command(const RunOptions& options);
int scenes_command();

struct BenchOptions {
    std::vector<long> sizes = {35, 1000, 10000, 100000};
    long pile_size = 10000;
    int repeats = 5;
    double seconds = 0.4;   // wall time aimed at per repeat
    std::string csv_path;   // also write the table as CSV
};
int bench_command(const BenchOptions& options);

}  // namespace pb
