// A flowing fluid through the real binary: a file field read relative to the
// scene file, the flow columns and the Stokes number in the run directory,
// and every kind of bad input refused with exit 2 and one line naming the key.

#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

using namespace pbtest;
namespace fs = std::filesystem;

namespace {

long lines_in(const std::string& s) {
    long n = 0;
    for (const char c : s) n += c == '\n';
    return n;
}

// A 3 x 3 grid over [0, 1]^2 of a uniform flow (0.01, 0): enough to cover a 1 m box.
void write_grid(const fs::path& path, const std::string& extra_rows = "", bool skip_last = false) {
    std::ofstream out(path);
    out << "x,y,ux,uy\n";
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
            if (skip_last && i == 2 && j == 2) continue;
            out << 0.5 * i << "," << 0.5 * j << ",0.01,0\n";
        }
    out << extra_rows;
}

void write_scene(const fs::path& path, const std::string& flow_file) {
    std::ofstream(path) << "name = \"file-flow\"\n[box]\nwidth = 1.0\nheight = 1.0\n[particles]\ncount = 4\n"
                           "radius = 0.01\nmax_speed = 0.0\nmax_omega = 0.0\n[fluid]\npreset = \"water\"\n"
                           "drag = \"schiller-naumann\"\nflow = \"file\"\nflow_file = \"" +
                               flow_file + "\"\n[run]\nt_max = 0.2\nstop_at_ubar = 0.0\n";
}

}  // namespace

TEST_CASE("flow app: a file field is read from the scene file's folder and carries the particles") {
    const auto dir = scratch_dir("flow_file_ok");
    fs::create_directories(dir / "scenes");
    write_grid(dir / "scenes" / "grid.csv");
    write_scene(dir / "scenes" / "s.toml", "grid.csv");
    const auto r = run_particlebox("run " + (dir / "scenes" / "s.toml").string() + " --out " + (dir / "o").string());
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const std::string ts = read_text(dir / "o" / "timeseries.csv");
    CHECK(ts.substr(0, ts.find('\n')).find(",strain_fraction") != std::string::npos);
    CHECK(ts.find("settling") == std::string::npos);  // no gravity: no settling columns
    // the written scene names the file by its absolute path: it can be run from anywhere
    const std::string toml = read_text(dir / "o" / "scene.toml");
    CHECK(toml.find((dir / "scenes" / "grid.csv").string()) != std::string::npos);
    const std::string summary = read_text(dir / "o" / "summary.json");
    CHECK(summary.find("\"stokes_number\": null") != std::string::npos);  // a file flow has no time scale
    fs::remove_all(dir);
}

TEST_CASE("flow app: a taylor-green run writes the Stokes number; still scenes write no flow columns") {
    const auto dir = scratch_dir("flow_tg");
    REQUIRE(run_particlebox("run taylor-green --tmax 0.1 --out " + (dir / "tg").string()).exit_code == 0);
    CHECK(read_text(dir / "tg" / "summary.json").find("\"stokes_number\": 1.67") != std::string::npos);
    REQUIRE(run_particlebox("run fluid --tmax 0.1 --out " + (dir / "still").string()).exit_code == 0);
    CHECK(read_text(dir / "still" / "timeseries.csv").find("strain_fraction") == std::string::npos);
    CHECK(read_text(dir / "still" / "summary.json").find("stokes_number") == std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("flow app: bad flows exit 2 with one line naming the key") {
    const auto dir = scratch_dir("flow_bad");
    write_grid(dir / "ragged.csv", "", true);
    write_grid(dir / "nan.csv", "");
    {
        std::ofstream out(dir / "nan.csv");
        out << "x,y,ux,uy\n0,0,0,0\n1,0,nan,0\n0,1,0,0\n1,1,0,0\n";
    }
    {
        std::ofstream out(dir / "small.csv");  // covers [0, 0.5]^2 only
        out << "0,0,0,0\n0.5,0,0,0\n0,0.5,0,0\n0.5,0.5,0,0\n";
    }
    {
        std::ofstream out(dir / "fields.csv");
        out << "0,0,0,0\n0.5,0,0\n";
    }
    write_grid(dir / "twice.csv", "0.5,0.5,0.02,0\n");
    struct Case {
        std::string scene_file;  // a flow file for the scene; empty: args only
        std::string args, must_contain;
    };
    const Case cases[] = {
        {"", "run taylor-green --set fluid.flow=vortex", "fluid.flow"},
        {"", "run taylor-green --set fluid.flow_cells=[1.5,1]", "fluid.flow_cells"},
        {"", "run friction --set fluid.flow=uniform", "fluid.flow"},  // no fluid
        {"", "run taylor-green --set integrator.method=event-driven --set fluid.drag=off --set fluid.spin_drag=false",
         "fluid.flow"},
        {"", "run taylor-green --set fluid.flow=file", "fluid.flow_file"},
        {"missing.csv", "", "fluid.flow_file"},
        {"ragged.csv", "", "ragged grid"},
        {"twice.csv", "", "ragged grid"},
        {"nan.csv", "", "not finite"},
        {"small.csv", "", "not the box"},
        {"fields.csv", "", "fields"},
    };
    for (const auto& c : cases) {
        std::string args = c.args;
        if (!c.scene_file.empty()) {
            write_scene(dir / "s.toml", c.scene_file);
            args = "run " + (dir / "s.toml").string();
        }
        const auto r = run_particlebox(args + " --out " + (dir / "o").string(), "flow_bad");
        INFO(args, " -> ", r.err);
        CHECK(r.exit_code == 2);
        CHECK(r.err.find(c.must_contain) != std::string::npos);
        CHECK(r.err.find("fluid.flow") != std::string::npos);
        CHECK(lines_in(r.err) == 1);
        CHECK(!fs::exists(dir / "o" / "summary.json"));
    }
    fs::remove_all(dir);
}

TEST_CASE("flow app: a run in a flow cut by SIGINT resumes to the bytes of the uninterrupted run") {
    // the flow is a function of position and time only: the checkpoint's
    // state and time are all it needs, and scene.toml names the flow file by
    // its absolute path
    const auto dir = scratch_dir("flow_sigint");
    fs::create_directories(dir / "scenes");
    {
        std::ofstream out(dir / "scenes" / "cells.csv");  // a time-dependent field: two frames
        out << "x,y,ux,uy,t\n";
        for (const double t : {0.0, 4.0})
            for (int j = 0; j < 5; ++j)
                for (int i = 0; i < 5; ++i)
                    out << 0.025 * i << "," << 0.025 * j << "," << (t > 0 ? 0.02 : -0.01) * (j - 2) / 2.0 << ","
                        << 0.01 * (i - 2) / 2.0 << "," << t << "\n";
    }
    const std::string common = "--set fluid.flow_file=cells.csv --set particles.count=150 --tmax 6 --threads 1 -q";
    std::ofstream(dir / "scenes" / "s.toml") << "[box]\nwidth = 0.1\nheight = 0.1\n[particles]\nradius = 0.001\n"
                                                "layout = \"random\"\nmax_speed = 0.01\n[fluid]\npreset = \"water\"\n"
                                                "drag = \"schiller-naumann\"\nspin_drag = true\nlift = \"magnus\"\n"
                                                "flow = \"file\"\n[forces]\ngravity = [0.0, -9.81]\n"
                                                "[integrator]\nmethod = \"velocity-verlet\"\ndt = 0.0005\n"
                                                "[run]\nstop_at_ubar = 0.0\n";
    // --set paths are taken from the scene file's folder too
    const std::string args = "run " + (dir / "scenes" / "s.toml").string() + " " + common + " ";
    const auto whole = run_particlebox(args + "--out " + (dir / "whole").string());
    INFO(whole.err);
    REQUIRE(whole.exit_code == 0);
    REQUIRE(interrupt_after_first_checkpoint(args, dir / "cut", 1.0, dir / "cut.err") == 130);
    const auto resumed = run_particlebox("run --resume " + (dir / "cut").string() + " -q");
    INFO(resumed.err);
    CHECK(resumed.exit_code == 0);
    CHECK(read_text(dir / "cut" / "final_state.csv") == read_text(dir / "whole" / "final_state.csv"));
    CHECK(read_text(dir / "cut" / "timeseries.csv") == read_text(dir / "whole" / "timeseries.csv"));
    fs::remove_all(dir);
}
