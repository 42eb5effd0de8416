// What scripts depend on in `particlebox run` and `particlebox plot` (README
// "Command line"): trajectories.csv, extending a finished run with --resume
// --tmax, exports on a resume, plot DIR, run.ubar_reference in summary.json,
// and the one-line refusals of options that would do nothing.
#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace pbtest;

namespace {

std::vector<std::vector<std::string>> csv_rows(const std::string& text) {
    std::vector<std::vector<std::string>> rows;
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);  // header
    while (std::getline(lines, line)) {
        std::vector<std::string> cells;
        std::istringstream in(line);
        for (std::string c; std::getline(in, c, ',');) cells.push_back(c);
        rows.push_back(cells);
    }
    return rows;
}

void check_one_line(const CommandResult& r, const std::string& expected) {
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.find(expected) != std::string::npos);
}

// the number after "key": in a summary.json
double json_number(const std::string& json, const std::string& key) {
    const auto at = json.find("\"" + key + "\": ");
    REQUIRE(at != std::string::npos);
    return std::strtod(json.c_str() + at + key.size() + 4, nullptr);
}

}  // namespace

TEST_CASE("run --trajectories: the chosen ids every interval, the last rows equal to final_state.csv") {
    const auto dir = scratch_dir("trajectories");
    const auto r = run_particlebox("run friction --tmax 0.5 -q --trajectories 17,0,5 --trajectory-every 0.05 --out " +
                                   (dir / "a").string());
    REQUIRE(r.exit_code == 0);
    const std::string text = read_text(dir / "a" / "trajectories.csv");
    REQUIRE(text.rfind("t,id,x,y,vx,vy,omega\n", 0) == 0);
    const auto rows = csv_rows(text);
    // t = 0, 0.05, ..., 0.5: 11 times (the step on or after each), 3 ids each, in id order
    REQUIRE(rows.size() == 33);
    for (std::size_t k = 0; k < rows.size(); ++k) {
        CHECK(rows[k][1] == std::to_string(std::vector<int>{0, 5, 17}[k % 3]));
        // dt = 1e-4: each row within one step after its time
        const double t = std::strtod(rows[k][0].c_str(), nullptr), due = 0.05 * double(k / 3);
        CHECK(t >= due - 1e-9);
        CHECK(t < due + 1e-4 + 1e-9);
    }
    // the last rows are the final state, digit for digit (both %.17g)
    std::map<std::string, std::vector<std::string>> final_rows;
    for (const auto& row : csv_rows(read_text(dir / "a" / "final_state.csv"))) final_rows[row[0]] = row;
    for (std::size_t k = rows.size() - 3; k < rows.size(); ++k) {
        const auto& f = final_rows.at(rows[k][1]);  // id,x,y,vx,vy,angle,omega,...
        CHECK(rows[k][2] == f[1]);
        CHECK(rows[k][3] == f[2]);
        CHECK(rows[k][4] == f[3]);
        CHECK(rows[k][5] == f[4]);
        CHECK(rows[k][6] == f[6]);
    }
    // an id that is not a particle id is refused with the key
    check_one_line(run_particlebox("run friction -q --trajectories 1.5 --out " + (dir / "b").string()),
                   "measure.trajectories = [1.5]: 1.5 is not a particle id: accepted whole numbers >= 0");
    fs::remove_all(dir);
}

TEST_CASE("run --trajectories: a particle that leaves through an outlet stops appearing") {
    const auto dir = scratch_dir("trajectories_outlet");
    // conveyor: particles leave through the open right side; follow the first few
    const auto r = run_particlebox("run conveyor --tmax 6 -q --trajectories 0,1,2,3 --out " + (dir / "a").string());
    REQUIRE(r.exit_code == 0);
    std::map<std::string, double> last_seen;
    for (const auto& row : csv_rows(read_text(dir / "a" / "trajectories.csv")))
        last_seen[row[1]] = std::strtod(row[0].c_str(), nullptr);
    std::map<std::string, bool> in_final;
    for (const auto& row : csv_rows(read_text(dir / "a" / "final_state.csv"))) in_final[row[0]] = true;
    const std::string summary = read_text(dir / "a" / "summary.json");
    REQUIRE(json_number(summary, "discharged") > 0);
    int gone = 0;
    for (const auto& [id, t] : last_seen) {
        INFO("id " << id);
        if (in_final.count(id)) {
            CHECK(t == doctest::Approx(json_number(summary, "t_end")));
        } else {
            ++gone;  // left: its rows end before the run does
            CHECK(t < json_number(summary, "t_end") - 1e-3);
        }
    }
    CHECK(gone > 0);  // the belt carries the first particles off well within 6 s
    fs::remove_all(dir);
}

TEST_CASE("run --resume DIR --tmax T extends a finished run to the bytes of one long run") {
    const auto dir = scratch_dir("extend");
    const std::string opts = " -q --trajectories 3 --trajectory-every 0.05";
    REQUIRE(run_particlebox("run friction --tmax 0.4" + opts + " --out " + (dir / "short").string()).exit_code == 0);
    REQUIRE(fs::exists(dir / "short" / "final_checkpoint.txt"));
    const auto ext = run_particlebox("run --resume " + (dir / "short").string() + " --tmax 0.8 -q --plot");
    INFO(ext.err);
    REQUIRE(ext.exit_code == 0);
    REQUIRE(run_particlebox("run friction --tmax 0.8" + opts + " --out " + (dir / "long").string()).exit_code == 0);
    for (const char* f : {"timeseries.csv", "final_state.csv", "trajectories.csv", "scene.toml"}) {
        INFO(f);
        CHECK(read_text(dir / "short" / f) == read_text(dir / "long" / f));
    }
    // the plots of a resumed run are of the whole run (drawn from the rows on disk too)
    CHECK(fs::exists(dir / "short" / "ubar.png"));
    CHECK(fs::exists(dir / "short" / "energy.png"));
    fs::remove_all(dir);
}

TEST_CASE("run --resume with --frames numbers the frames on; plot DIR draws a finished run again") {
    const auto dir = scratch_dir("resume_frames");
    const auto a = (dir / "a").string();
    REQUIRE(run_particlebox("run friction --tmax 0.3 -q --frames --size 160x120 --frame-every 0.1 --out " + a)
                .exit_code == 0);
    // t = 0, 0.1, 0.2, 0.3
    CHECK(fs::exists(dir / "a" / "frames" / "frame_00003.png"));
    CHECK(!fs::exists(dir / "a" / "frames" / "frame_00004.png"));
    const auto ext = run_particlebox("run --resume " + a + " --tmax 0.5 -q --frames --size 160x120 --frame-every 0.1");
    INFO(ext.err);
    REQUIRE(ext.exit_code == 0);
    CHECK(fs::exists(dir / "a" / "frames" / "frame_00000.png"));  // kept
    CHECK(fs::exists(dir / "a" / "frames" / "frame_00005.png"));  // t = 0.4, 0.5 after them
    CHECK(!fs::exists(dir / "a" / "frames" / "frame_00006.png"));

    const auto p = run_particlebox("plot " + a + " --frames --color spin --plot-log y");
    INFO(p.err);
    REQUIRE(p.exit_code == 0);
    CHECK(p.out.find("(log y axes)") != std::string::npos);
    for (const char* f : {"ubar.png", "energy.png", "final_frame.png"}) {
        INFO(f);
        CHECK(fs::file_size(dir / "a" / f) > 1000);
    }
    check_one_line(run_particlebox("plot " + (dir / "none").string()), "plot " + (dir / "none").string() + ": no such directory");
    check_one_line(run_particlebox("plot " + a + " --plot-log z"), "--plot-log z: accepted auto, none, x, y or xy");
    fs::remove_all(dir / "a" / "summary.json");
    check_one_line(run_particlebox("plot " + a), "no summary.json there");
    fs::remove_all(dir);
}

TEST_CASE("plot DIR --frames draws every state of a --vtk series again, as the run drew it") {
    const auto dir = scratch_dir("plot_vtk_frames");
    const auto a = (dir / "a").string();
    // a gas whose speed scale moves while it cools: the redrawn frames must follow it as the run's did
    REQUIRE(run_particlebox("run gas --tmax 0.4 -q --frames --vtk --size 200x150 --frame-every 0.1 --out " + a)
                .exit_code == 0);
    std::vector<std::string> original;
    for (int k = 0; k <= 4; ++k) {
        const fs::path f = dir / "a" / "frames" / ("frame_0000" + std::to_string(k) + ".png");
        REQUIRE(fs::exists(f));
        original.push_back(read_text(f));
    }
    CHECK(!fs::exists(dir / "a" / "frames" / "frame_00005.png"));
    const auto same = run_particlebox("plot " + a + " --frames --size 200x150");
    INFO(same.err);
    REQUIRE(same.exit_code == 0);
    CHECK(same.out.find("frame_00004.png (5, the states of the run's vtk series)") != std::string::npos);
    // the states round-trip exactly (%.17g), the overlay and the scale are the run's: byte for byte
    for (int k = 0; k <= 4; ++k) {
        INFO(k);
        CHECK(read_text(dir / "a" / "frames" / ("frame_0000" + std::to_string(k) + ".png")) == original[k]);
    }
    // other options: other pixels, the same number of frames
    REQUIRE(run_particlebox("plot " + a + " --frames --size 200x150 --color spin -q").exit_code == 0);
    CHECK(read_text(dir / "a" / "frames" / "frame_00002.png") != original[2]);
    CHECK(!fs::exists(dir / "a" / "frames" / "frame_00005.png"));
    // without a series: said, and only the final state drawn
    REQUIRE(run_particlebox("run gas --tmax 0.1 -q --out " + (dir / "b").string()).exit_code == 0);
    const auto bare = run_particlebox("plot " + (dir / "b").string() + " --frames --size 200x150");
    CHECK(bare.exit_code == 0);
    CHECK(bare.out.find("frames: only the final state (the run kept no vtk series") != std::string::npos);
    CHECK(fs::exists(dir / "b" / "final_frame.png"));
    CHECK(!fs::exists(dir / "b" / "frames"));
    // a series with a file missing: one line, exit 2
    fs::remove(dir / "a" / "vtk" / "particles_00003.vtp");
    check_one_line(run_particlebox("plot " + a + " --frames"), "lists particles_00003.vtp, which is missing");
    fs::remove_all(dir);
}

TEST_CASE("run.ubar_reference: peak for a scene that starts at rest, a value, and the default unchanged") {
    const auto dir = scratch_dir("ubar_reference");
    // bounce starts at rest: Ubar is undefined with the default
    REQUIRE(run_particlebox("run bounce --tmax 0.5 -q --out " + (dir / "initial").string()).exit_code == 0);
    const std::string initial = read_text(dir / "initial" / "summary.json");
    CHECK(initial.find("\"ubar_reference\": \"initial\"") != std::string::npos);
    CHECK(initial.find("\"tau\": null") != std::string::npos);
    // peak: the reference is the largest speed, just before the first impact (fall of 0.48 m:
    // sqrt(2 g h) = 3.069 m/s at t = 0.313 s, physics.md 5.8); after it Ubar = e_w = 0.8 at once,
    // then the apex brings it below 0.2: tau within the first flight after the impact
    REQUIRE(run_particlebox("run bounce --tmax 0.8 -q --set run.ubar_reference=peak --out " + (dir / "peak").string())
                .exit_code == 0);
    const std::string peak = read_text(dir / "peak" / "summary.json");
    CHECK(peak.find("\"ubar_reference\": \"peak\"") != std::string::npos);
    // within a step of the impact: |g| dt = 9.81e-4 m/s ... the step is 1e-4 s here
    CHECK(json_number(peak, "u_reference") == doctest::Approx(std::sqrt(2 * 9.81 * 0.48)).epsilon(2e-3));
    const double tau = json_number(peak, "tau");
    CHECK(tau > 0.313);
    CHECK(tau < 0.313 + 0.8 * 3.069 / 9.81);  // before the apex of the first rebound
    // a value: Ubar = U / 2 m/s in every row
    REQUIRE(run_particlebox("run friction --tmax 0.1 -q --set run.ubar_reference=2 --out " + (dir / "value").string())
                .exit_code == 0);
    const std::string value = read_text(dir / "value" / "summary.json");
    CHECK(value.find("\"ubar_reference\": \"value\"") != std::string::npos);
    CHECK(json_number(value, "u_reference") == 2.0);
    for (const auto& row : csv_rows(read_text(dir / "value" / "timeseries.csv")))
        CHECK(std::strtod(row[1].c_str(), nullptr) == doctest::Approx(std::strtod(row[2].c_str(), nullptr) / 2).epsilon(1e-8));
    check_one_line(run_particlebox("run friction --set run.ubar_reference=highest --out " + (dir / "bad").string()),
                   "run.ubar_reference = \"highest\" is not accepted: accepted initial | peak | a number, U_ref > 0");
    check_one_line(run_particlebox("run friction --set run.ubar_reference=-1 --out " + (dir / "bad").string()),
                   "run.ubar_reference = -1 is out of range: accepted initial | peak | a number, U_ref > 0");
    fs::remove_all(dir);
}

TEST_CASE("command line: options that would do nothing, or be changed silently, say so") {
    const auto dir = scratch_dir("leftovers");
    check_one_line(run_particlebox("run friction --frame-every 0.1 --out " + (dir / "a").string()),
                   "--frame-every 0.1 sets the cadence of --frames and --vtk; add one of them");
    // 1 step is far below the output interval (100 steps): said on stderr, the run goes on
    const auto r = run_particlebox("run friction --tmax 0.05 -q --vtk --frame-every 1 --out " + (dir / "b").string());
    CHECK(r.exit_code == 0);
    CHECK(r.err.find("warning: --frame-every 1 = 0.0001 s is rounded to 1 output interval(s) = 0.01 s (100 steps)") !=
          std::string::npos);
    // an output interval below the step is the step, and says so in scene.toml
    REQUIRE(run_particlebox("run friction --tmax 0.001 -q --set run.output_interval=1e-9 --out " + (dir / "c").string())
                .exit_code == 0);
    CHECK(read_text(dir / "c" / "scene.toml").find("output_interval = 1e-4") != std::string::npos);
    CHECK(count_lines(read_text(dir / "c" / "timeseries.csv")) == 1 + 11);  // t = 0 and each of 10 steps
    // bench: a CSV that cannot be written fails before the timing; sizes are checked as options
    check_one_line(run_particlebox("bench --csv /nonexistent/x.csv"),
                   "bench --csv /nonexistent/x.csv: the directory /nonexistent does not exist");
    check_one_line(run_particlebox("bench --sizes 0"), "--sizes: Value 0 not in range");
    const auto bench_help = run_particlebox("bench --help");
    CHECK(bench_help.out.find("[35,1000,10000,100000,1000000]") != std::string::npos);
    const auto sweep_help = run_particlebox("sweep --help");
    CHECK(sweep_help.out.find("K1+K2=V1,V2") != std::string::npos);
    CHECK(sweep_help.out.find("commas inside brackets") != std::string::npos);
    // a count that does not fit the grid names the --set it came from, and advice that works
    check_one_line(run_particlebox("run friction --set particles.count=400 --out " + (dir / "d").string()),
                   "--set particles.count=400: particles.count = 400 does not fit the grid layout: at most 324");
    // (area fraction 0.79: random placement would jam too, so it is not offered)
    CHECK(run_particlebox("run friction --set particles.count=400 --out " + (dir / "d").string()).err.find("random") ==
          std::string::npos);
    // at area fraction 0.25 it is, and it works
    const auto grid = run_particlebox("run friction --set particles.radius=0.1 --set particles.count=5 --out " +
                                      (dir / "e").string());
    check_one_line(grid, "at most 4 particles of radius 0.1 m fit a 0.8 m x 0.8 m box (centres one diameter from the "
                         "walls): accepted count <= 4, or a smaller particles.radius or a larger box.width and "
                         "box.height, or particles.layout = \"random\"");
    CHECK(run_particlebox("run friction --set particles.radius=0.1 --set particles.count=5 --set "
                          "particles.layout=random --tmax 0.01 -q --out " + (dir / "e").string())
              .exit_code == 0);
    fs::remove_all(dir);
}
