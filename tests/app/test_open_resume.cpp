// particlebox run on a scene with open boundaries (an open side, an outlet
// that recirculates, a feed inlet), interrupted by a real SIGINT and resumed
// with --resume: the checkpoint carries the open boundaries' whole state
// (counts, queue, the inlets' random stream, the next id), so the resumed run
// writes the same bytes as an uninterrupted one -- the energy budget's
// columns included (inlets and outlets: its e_boundary term).
//
// Written against the scene-file contract keys ([box.right] kind, [[inlet]],
// [[outlet]]); tests/CMakeLists.txt builds it only once core/scene_keys.cpp
// knows them. The same resume is tested without the binary in
// tests/studies/test_open_run.cpp and tests/core/test_open_boundaries.cpp.
#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <fstream>

using namespace pbtest;
namespace fs = std::filesystem;

TEST_CASE("a run with open boundaries cut by SIGINT resumes to the bytes of the uninterrupted run") {
    const auto dir = scratch_dir("open_sigint");
    const fs::path scene = dir / "open.toml";
    std::ofstream(scene) << R"(name = "open-resume"
[box]
width = 0.3
height = 0.6
[box.right]
kind = "open"
[particles]
count = 200
radius = 0.004
radius_min = 0.003
radius_max = 0.005
layout = "random"
max_speed = 1.0
[forces]
gravity = [0.0, -9.81]
[integrator]
dt = 1e-4
[run]
t_max = 8.0
stop_at_ubar = 0.0
output_interval = 0.01
[[inlet]]
name = "top"
region = [0.0, 0.45, 0.3, 0.6]
[[inlet]]
name = "feed"
region = [0.0, 0.3, 0.1, 0.4]
rate = 120.0
velocity = [0.3, 0.0]
[[outlet]]
a = [0.0, 0.1]
b = [0.3, 0.1]
reinsert = "top"
[measure]
energy_budget = true
)";
    const std::string args = "run " + scene.string() + " ";
    REQUIRE(run_particlebox(args + "--threads 1 -q --out " + (dir / "whole").string()).exit_code == 0);
    CHECK(read_text(dir / "whole" / "timeseries.csv").find(",n,outflow,inflow,w_walls,w_fluid,d_fluid,d_impacts,e_numerical,e_boundary,budget_residual\n") != std::string::npos);
    CHECK(read_text(dir / "whole" / "summary.json").find("\"discharge_rate\"") != std::string::npos);

    // 130: interrupted and checkpointed (0 would mean the run ended before the signal)
    REQUIRE(interrupt_after_first_checkpoint(args + "--threads 1 -q", dir / "cut", 1.0, dir / "cut.err") == 130);
    REQUIRE(read_text(dir / "cut" / "checkpoint.txt").find("\nopen ") != std::string::npos);
    CHECK(read_text(dir / "cut" / "checkpoint.txt").find("\nbudget 0x") != std::string::npos);

    const auto resumed = run_particlebox("run --resume " + (dir / "cut").string() + " -q");
    INFO(resumed.err);
    CHECK(resumed.exit_code == 0);
    CHECK(read_text(dir / "cut" / "final_state.csv") == read_text(dir / "whole" / "final_state.csv"));
    CHECK(read_text(dir / "cut" / "timeseries.csv") == read_text(dir / "whole" / "timeseries.csv"));
    fs::remove_all(dir);
}
