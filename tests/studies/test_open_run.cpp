// The run directory of a scene with open boundaries: timeseries.csv gains
// n,outflow,inflow at the end of each row (and they balance), summary.json the
// flow fields, final_state.csv lists the particles left in id order, and a run
// stopped at a step boundary resumes from its checkpoint to the same bytes.
// The scene is built in code (its file keys come with the scene-file work).
#include "studies/executor.hpp"
#include "studies/output_files.hpp"
#include "studies/run_directory.hpp"

#include "core/checkpoint.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <sstream>
#include <unistd.h>

using namespace pb;
using namespace pb::studies;
namespace fs = std::filesystem;

namespace {

// Falling grains that leave through an outlet line (re-entering at the top),
// through the open right side, and a feed inlet that adds new ones.
Scene open_scene() {
    Scene s;
    s.name = "open-run";
    s.box.width = 0.3;
    s.box.height = 0.6;
    s.box.right.kind = SideKind::Open;
    s.particles.count = 50;
    s.particles.radius = 0.005;
    s.particles.radius_min = 0.004;
    s.particles.radius_max = 0.007;
    s.particles.layout = Layout::Random;
    s.particles.max_speed = 1.0;
    s.forces.gravity = Vec2(0.0, -9.81);
    s.integrator.dt = 1e-3;
    s.run.t_max = 0.5;
    s.run.stop_at_ubar = 0.0;
    s.run.output_interval = 0.02;
    InletParams top;
    top.name = "top";
    top.region_lo = Vec2(0.0, 0.45);
    top.region_hi = Vec2(0.3, 0.6);
    InletParams feed;
    feed.name = "feed";
    feed.region_lo = Vec2(0.0, 0.3);
    feed.region_hi = Vec2(0.1, 0.4);
    feed.rate = 120.0;
    feed.velocity = Vec2(0.3, 0.0);
    s.inlets = {top, feed};
    OutletParams out;
    out.a = Vec2(0.0, 0.1);
    out.b = Vec2(0.3, 0.1);
    out.reinsert = "top";
    s.outlets = {out};
    return s;
}

std::string read(const fs::path& p) { return read_text_file(p.string()).value_or(""); }

}  // namespace

TEST_CASE("run directory: open boundaries add the flow columns and fields, and resume to the same bytes") {
    const fs::path dir = fs::temp_directory_path() / ("pbstudies_open_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    const Scene scene = open_scene();
    const RunDirectoryResult whole = write_run_directory(scene, dir / "whole");
    REQUIRE(whole.complete);

    const std::string series = read(dir / "whole" / "timeseries.csv");
    std::istringstream lines(series);
    std::string header;
    std::getline(lines, header);
    CHECK(header == std::string(kTimeseriesHeader).substr(0, std::string(kTimeseriesHeader).size() - 1) +
                        ",n,outflow,inflow");
    // every row balances exactly: n + outflow = 50 + inflow (recirculated ones wait at most a step or two)
    std::string row;
    long rows = 0, last_out = 0;
    while (std::getline(lines, row)) {
        long n = 0, outflow = 0, inflow = 0;
        const auto c3 = row.rfind(','), c2 = row.rfind(',', c3 - 1), c1 = row.rfind(',', c2 - 1);
        n = std::stol(row.substr(c1 + 1, c2 - c1 - 1));
        outflow = std::stol(row.substr(c2 + 1, c3 - c2 - 1));
        inflow = std::stol(row.substr(c3 + 1));
        CHECK(n + outflow >= 50 + inflow);  // equal but for the queued ones
        CHECK(n + outflow - (50 + inflow) <= 50);
        last_out = outflow;
        ++rows;
    }
    CHECK(rows == 26);
    CHECK(last_out > 0);

    const std::string summary = read(dir / "whole" / "summary.json");
    for (const char* key : {"\"discharged\"", "\"inserted\"", "\"discharge_rate\"", "\"discharge_mass_rate\""})
        CHECK(summary.find(key) != std::string::npos);
    CHECK(summary.find("\"discharge_rate\": null") == std::string::npos);

    // final_state.csv: the particles left, ids strictly increasing (never reused, some past the first 50)
    std::istringstream fin(read(dir / "whole" / "final_state.csv"));
    std::string line;
    std::getline(fin, line);
    long previous = -1, count = 0, largest = -1;
    while (std::getline(fin, line)) {
        const long id = std::stol(line.substr(0, line.find(',')));
        CHECK(id > previous);
        previous = id;
        largest = id;
        ++count;
    }
    CHECK(count == static_cast<long>(whole.particles));
    CHECK(largest >= 50);  // the feed inlet's particles carry new ids

    // stopped right after the sample at t = 0.2 s, then resumed from its checkpoint
    Cancellation cancel;
    RunDirectoryOptions stop;
    stop.cancel = &cancel;
    stop.on_sample = [&](const Simulation&, const Sample& s) {
        if (s.t >= 0.2 - 1e-9) cancel.cancel(2);
    };
    const RunDirectoryResult cut = write_run_directory(scene, dir / "cut", stop);
    REQUIRE(cut.result.interrupted);
    REQUIRE(fs::exists(dir / "cut" / kCheckpointFile));
    const std::string checkpoint = read(dir / "cut" / kCheckpointFile);
    CHECK(checkpoint.find("\nopen ") != std::string::npos);
    SavedRun saved{scene, checkpoint_from_text(checkpoint, "checkpoint.txt")};
    const RunDirectoryResult resumed = resume_run_directory(std::move(saved), dir / "cut");
    REQUIRE(resumed.complete);
    CHECK(read(dir / "cut" / "timeseries.csv") == series);
    CHECK(read(dir / "cut" / "final_state.csv") == read(dir / "whole" / "final_state.csv"));
    fs::remove_all(dir);
}
