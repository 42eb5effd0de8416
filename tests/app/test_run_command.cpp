// particlebox run / scenes: the file contract of the README and the exit codes.
#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace pbtest;
namespace fs = std::filesystem;

TEST_CASE("run friction writes the README run files and prints tau") {
    const auto dir = scratch_dir("friction");
    const auto r = run_particlebox("run friction --out " + dir.string(), "friction");
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("tau = ") != std::string::npos);
    for (const char* f : {"timeseries.csv", "summary.json", "final_state.csv", "scene.toml"})
        CHECK_MESSAGE(fs::exists(dir / f), f);
    // no temporary file is left behind
    for (const auto& entry : fs::directory_iterator(dir)) CHECK(entry.path().extension() != ".tmp");

    const std::string ts = read_text(dir / "timeseries.csv");
    CHECK(ts.rfind("t,ubar,u_avg,ke_trans,ke_rot,ke_total,collisions,max_overlap", 0) == 0);
    const std::string fin = read_text(dir / "final_state.csv");
    CHECK(fin.rfind("id,x,y,vx,vy,angle,omega,radius,mass\n", 0) == 0);
    CHECK(count_lines(fin) == 36);  // header + 35 particles, in id order
    CHECK(fin.find("\n0,") != std::string::npos);

    const std::string summary = read_text(dir / "summary.json");
    for (const char* key : {"\"tau\"", "\"t_end\"", "\"steps\"", "\"wall_seconds\"", "\"particle_steps_per_second\"",
                            "\"collisions\"", "\"wall_hits\"", "\"max_overlap\"", "\"parameters\"", "\"shape\": \"sphere\""})
        CHECK_MESSAGE(summary.find(key) != std::string::npos, key);
    // the friction scene decays: tau is a number, and the run stopped at Ubar = 0.2
    CHECK(summary.find("\"tau\": null") == std::string::npos);
    CHECK(summary.find("\"stopped_at_ubar\": true") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("same scene and seed give a byte-identical final_state.csv") {
    const auto a = scratch_dir("det_a"), b = scratch_dir("det_b");
    REQUIRE(run_particlebox("run friction --tmax 5 --out " + a.string()).exit_code == 0);
    REQUIRE(run_particlebox("run friction --tmax 5 --out " + b.string()).exit_code == 0);
    CHECK(read_text(a / "final_state.csv") == read_text(b / "final_state.csv"));
    // another seed gives another state
    const auto c = scratch_dir("det_c");
    REQUIRE(run_particlebox("run friction --tmax 5 --seed 7 --out " + c.string()).exit_code == 0);
    CHECK(read_text(a / "final_state.csv") != read_text(c / "final_state.csv"));
    for (const auto& d : {a, b, c}) fs::remove_all(d);
}

TEST_CASE("a scene that starts at rest has an empty ubar column and tau null") {
    const auto dir = scratch_dir("rest");
    const auto r = run_particlebox("run bounce --tmax 0.05 --out " + dir.string());
    REQUIRE(r.exit_code == 0);
    const std::string ts = read_text(dir / "timeseries.csv");
    const auto second_line = ts.substr(ts.find('\n') + 1);
    CHECK(second_line.rfind("0,,", 0) == 0);
    CHECK(read_text(dir / "summary.json").find("\"tau\": null") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("--set overrides reach the run") {
    const auto dir = scratch_dir("set");
    const auto r = run_particlebox(
        "run friction --tmax 0.1 --set particles.count=12 --set collision.restitution=1 --out " + dir.string());
    REQUIRE(r.exit_code == 0);
    CHECK(count_lines(read_text(dir / "final_state.csv")) == 13);
    CHECK(read_text(dir / "summary.json").find("\"restitution\": 1") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("bad input exits 2 with one line naming the key, and writes nothing") {
    const auto dir = scratch_dir("bad");
    struct Case {
        std::string args, must_contain;
    };
    const Case cases[] = {
        {"run friction --set collision.restitution=1.5", "collision.restitution"},
        {"run friction --set collision.friction=-1", "collision.friction"},
        {"run friction --set particles.radus=0.01", "particles.radius"},  // the suggestion
        {"run friction --set integrator.dt=0", "integrator.dt"},
        {"run friction --set particles.radius=nan", "particles.radius"},
        {"run friction --set particles.count=100000", "particles.count"},
        {"run no-such-scene", "no-such-scene"},
        {"run friction --no-such-option", "no-such-option"},
        {"run", "scene"},
        {"frobnicate", "frobnicate"},
    };
    for (const auto& c : cases) {
        const auto r = run_particlebox(c.args + " --out " + (dir / "o").string(), "bad");
        INFO(c.args, " -> ", r.err);
        CHECK(r.exit_code == 2);
        CHECK(r.err.find(c.must_contain) != std::string::npos);
        CHECK(!fs::exists(dir / "o" / "summary.json"));
    }
    // a malformed TOML file: the message names the file and the line
    std::ofstream(dir / "broken.toml") << "name = \"x\"\n[box\nwidth = 1\n";
    const auto r = run_particlebox("run " + (dir / "broken.toml").string() + " --out " + (dir / "o").string());
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("broken.toml:2") != std::string::npos);
    CHECK(count_lines(r.err) == 1);
    fs::remove_all(dir);
}

TEST_CASE("scenes lists every built-in scene") {
    const auto r = run_particlebox("scenes");
    REQUIRE(r.exit_code == 0);
    for (const char* name : {"friction", "restitution", "report-original", "passive-forces", "fluid", "pile"})
        CHECK_MESSAGE(r.out.find(name) != std::string::npos, name);
}

TEST_CASE("no subcommand without a display prints help and exits 2") {
    const auto r = run_particlebox("", "nodisplay");
    // the test environment may have a display; only the headless case is checked
    if (!std::getenv("DISPLAY")) CHECK(r.exit_code == 2);
    CHECK(r.out.find("run") != std::string::npos);
}

TEST_CASE("examples/silo-10000.toml runs: the widened silo fills at its inlet with the study's solver settings") {
    // docs/performance.md times its 10 s; here 0.2 s (500 steps): the inlet
    // owes 4000 of the 10 000 grains by then and places what its region has
    // room for (about 3200), none has reached the outlet yet
    const char* source = std::getenv("PARTICLEBOX_SOURCE_DIR");
    REQUIRE(source != nullptr);
    const auto dir = scratch_dir("silo10000");
    const auto r = run_particlebox(
        "run " + (fs::path(source) / "examples" / "silo-10000.toml").string() + " --tmax 0.2 --out " + dir.string());
    REQUIRE(r.exit_code == 0);
    const std::string summary = read_text(dir / "summary.json");
    CHECK(summary.find("\"scene\": \"silo-10000\"") != std::string::npos);
    CHECK(summary.find("\"steps\": 500,") != std::string::npos);  // dt = 4e-4 s
    CHECK(summary.find("\"fast_steps\": 0,") != std::string::npos);
    const std::string scene = read_text(dir / "scene.toml");
    CHECK(scene.find("iterations = 5") != std::string::npos);
    const int grains = count_lines(read_text(dir / "final_state.csv")) - 1;
    CHECK(grains >= 3000);
    CHECK(grains <= 4000);
    CHECK(summary.find("\"inserted\": " + std::to_string(grains) + ",") != std::string::npos);
    CHECK(summary.find("\"discharged\": 0,") != std::string::npos);
    fs::remove_all(dir);
}
