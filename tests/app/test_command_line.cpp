// The command line's own messages (README "Command line"): a mistyped command
// or option is one line with the nearest name and exit code 2; --version,
// help, scenes NAME; the resume and tradeoff refusals a script can depend on.
#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using namespace pbtest;

namespace {
// exactly one line on stderr, with the prefix, and the exit code 2
void check_one_line(const CommandResult& r, const std::string& expected) {
    INFO(r.err);
    CHECK(r.exit_code == 2);
    CHECK(count_lines(r.err) == 1);
    CHECK(r.err.rfind("particlebox: ", 0) == 0);
    CHECK(r.err.find(expected) != std::string::npos);
    CHECK(r.out.empty());
}
}  // namespace

TEST_CASE("command line: usage errors are one line with a suggestion and exit 2") {
    check_one_line(run_particlebox("run --threds 2 friction"),
                   "unknown option --threds for run (did you mean --threads?); see particlebox run --help");
    check_one_line(run_particlebox("rn friction"), "unknown command rn: accepted run | scenes | help | sweep | plot | "
                                                   "gui | bench | tradeoff (did you mean run?)");
    check_one_line(run_particlebox("--unknown-flag"), "unknown option --unknown-flag; see particlebox --help");
    check_one_line(run_particlebox("run friction --threads 0"), "--threads: Value 0 not in range 1 to 1024");
    check_one_line(run_particlebox("help nothing"), "help nothing: no such command");
    check_one_line(run_particlebox("scenes nope"), "scenes nope: no built-in scene of that name: accepted friction");
}

TEST_CASE("command line: --version, help and scenes NAME") {
    const auto version = run_particlebox("--version");
    CHECK(version.exit_code == 0);
    CHECK(version.out.rfind("particlebox ", 0) == 0);
    const auto help = run_particlebox("help");
    CHECK(help.exit_code == 0);
    CHECK(help.out.find("tradeoff") != std::string::npos);
    const auto help_run = run_particlebox("help run");
    CHECK(help_run.exit_code == 0);
    CHECK(help_run.out.find("--checkpoint-every") != std::string::npos);
    // a built-in scene's TOML is a template that runs as the built-in does
    const auto dir = scratch_dir("scenes_name");
    const auto toml = run_particlebox("scenes bounce");
    REQUIRE(toml.exit_code == 0);
    CHECK(toml.out.find("name = \"bounce\"") != std::string::npos);
    {
        std::ofstream f(dir / "bounce.toml");
        f << toml.out;
    }
    REQUIRE(run_particlebox("run " + (dir / "bounce.toml").string() + " --tmax 0.5 -q --out " + (dir / "a").string())
                .exit_code == 0);
    REQUIRE(run_particlebox("run bounce --tmax 0.5 -q --out " + (dir / "b").string()).exit_code == 0);
    CHECK(read_text(dir / "a" / "final_state.csv") == read_text(dir / "b" / "final_state.csv"));
    fs::remove_all(dir);
}

TEST_CASE("command line: --resume says what is wrong with the directory") {
    const auto dir = scratch_dir("resume_messages");
    check_one_line(run_particlebox("run friction --resume " + (dir / "x").string()),
                   "--resume takes its scene from DIR/scene.toml: give SCENE or --resume DIR, not both");
    check_one_line(run_particlebox("run --resume " + (dir / "missing").string()), "no such directory");
    REQUIRE(run_particlebox("run bounce --tmax 0.2 -q --out " + (dir / "done").string()).exit_code == 0);
    check_one_line(run_particlebox("run --resume " + (dir / "done").string()),
                   "that run is complete (t = 0.2 s); extend it from its final_checkpoint.txt with --resume " +
                       (dir / "done").string() + " --tmax T, T > 0.2");
    check_one_line(run_particlebox("run --resume " + (dir / "done").string() + " --tmax 0.1"),
                   "the run is already at t = 0.2 s; accepted --tmax T with T > 0.2");
    check_one_line(run_particlebox("run --resume " + (dir / "done").string() + " --tmax 1 --set collision.restitution=0.5"),
                   "--set and --seed are not accepted (--tmax T extends the run to T)");
    // the exports that cannot go on say why
    check_one_line(run_particlebox("run --resume " + (dir / "done").string() + " --tmax 1 --video"),
                   "--resume --video: an MP4 cannot be continued");
    check_one_line(run_particlebox("run --resume " + (dir / "done").string() + " --tmax 1 --vtk"),
                   "--resume --vtk: the .vtp series and particles.pvd are not continued");
    // a run without its final checkpoint (older, or a sweep's) cannot be extended
    fs::remove(dir / "done" / "final_checkpoint.txt");
    check_one_line(run_particlebox("run --resume " + (dir / "done").string() + " --tmax 1"),
                   "that run is complete and keeps no final_checkpoint.txt to go on from");
    // a run that stopped at Ubar = stop_at_ubar would stop again at once
    REQUIRE(run_particlebox("run friction --tmax 100 -q --set run.stop_at_ubar=0.9 --out " + (dir / "stopped").string())
                .exit_code == 0);
    check_one_line(run_particlebox("run --resume " + (dir / "stopped").string() + " --tmax 200"),
                   "that run stopped when Ubar reached run.stop_at_ubar");
    fs::remove_all(dir);
}

TEST_CASE("command line: tradeoff has its own directory, refuses a full one, and needs two seeds") {
    const auto dir = scratch_dir("tradeoff_refusals");
    check_one_line(run_particlebox("tradeoff friction --seeds 1 --out " + (dir / "t").string()),
                   "tradeoff --seeds 1: every error is a difference of means over seeds");
    {
        std::ofstream f(dir / "note.txt");
        f << "something\n";
    }
    check_one_line(run_particlebox("tradeoff friction --out " + dir.string()),
                   "--out " + dir.string() + " is not empty: add --force to overwrite it");
    fs::remove_all(dir);
}
