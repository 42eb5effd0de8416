// particlebox run on a scene whose generated particles the [[wall]]
// obstacles leave no room for (issue #12): one line naming the key, exit 2,
// nothing run; with room, the run starts with no particle touching a wall.
#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <fstream>

using namespace pbtest;
namespace fs = std::filesystem;

TEST_CASE("run: a group the obstacles leave no room for exits 2 with one line naming it") {
    const auto dir = scratch_dir("generator_obstacles");
    const fs::path scene = dir / "trapped.toml";
    std::ofstream(scene) << R"(name = "trapped"
[box]
width = 0.5
height = 0.5
[particles]
count = 0
[[group]]
name = "inside"
count = 4
radius = 0.01
layout = "random"
region = [0.11, 0.11, 0.29, 0.29]
[[wall]]
kind = "polygon"
points = [[0.1, 0.1], [0.3, 0.1], [0.3, 0.3], [0.1, 0.3]]
)";
    const auto r = run_particlebox("run " + scene.string() + " --tmax 0.01 -q --out " + (dir / "out").string());
    CHECK(r.exit_code == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find("[[group]] #1 (\"inside\") count = 4 does not fit its region: placed 0") != std::string::npos);
    CHECK(r.err.find("[[wall]] obstacle") != std::string::npos);
    CHECK(!fs::exists(dir / "out" / "timeseries.csv"));
    fs::remove_all(dir);
}
