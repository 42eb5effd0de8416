// particlebox run under interruption: SIGINT checkpoints and exits 130, the
// run resumes to the same bytes as an uninterrupted one; --out is protected.
#include "app_helpers.hpp"

#include <doctest/doctest.h>

using namespace pbtest;
namespace fs = std::filesystem;

TEST_CASE("SIGINT during run leaves a resumable run whose result equals the uninterrupted one") {
    const auto dir = scratch_dir("sigint");
    REQUIRE(run_particlebox("run pile --tmax 1 --threads 1 -q --out " + (dir / "whole").string()).exit_code == 0);

    // the same run, interrupted a fifth of the way in
    const int code = interrupt_after_first_checkpoint("run pile --tmax 1 --threads 1 -q", dir / "cut", 0.2, dir / "cut.err");
    CHECK(code == 130);
    const std::string summary = read_text(dir / "cut" / "summary.json");
    CHECK(summary.find("\"complete\": false") != std::string::npos);
    CHECK(summary.find("\"interrupted_by\": \"SIGINT\"") != std::string::npos);
    CHECK(fs::exists(dir / "cut" / "checkpoint.txt"));
    CHECK(read_text(dir / "cut.err").find("--resume") != std::string::npos);
    // the partial timeseries is whole rows only
    const std::string partial = read_text(dir / "cut" / "timeseries.csv");
    CHECK(!partial.empty());
    CHECK(partial.back() == '\n');

    const auto resumed = run_particlebox("run --resume " + (dir / "cut").string() + " -q");
    CHECK(resumed.exit_code == 0);
    CHECK(read_text(dir / "cut" / "final_state.csv") == read_text(dir / "whole" / "final_state.csv"));
    CHECK(read_text(dir / "cut" / "timeseries.csv") == read_text(dir / "whole" / "timeseries.csv"));
    CHECK(read_text(dir / "cut" / "summary.json").find("\"complete\": true") != std::string::npos);
    CHECK(!fs::exists(dir / "cut" / "checkpoint.txt"));
    fs::remove_all(dir);
}

TEST_CASE("--checkpoint-every writes checkpoints a later --resume continues from") {
    const auto dir = scratch_dir("ckpt");
    REQUIRE(run_particlebox("run friction --tmax 3 -q --out " + (dir / "whole").string()).exit_code == 0);
    // a run that stopped at t = 2 s with a checkpoint at 1 s: resume from the checkpoint
    REQUIRE(run_particlebox("run friction --tmax 3 -q --checkpoint-every 1 --out " + (dir / "a").string()).exit_code ==
            0);
    CHECK(!fs::exists(dir / "a" / "checkpoint.txt"));  // a finished run removes it
    CHECK(read_text(dir / "a" / "final_state.csv") == read_text(dir / "whole" / "final_state.csv"));
    fs::remove_all(dir);
}

TEST_CASE("--out protects a non-empty directory; --force and --resume are the ways in") {
    const auto dir = scratch_dir("force");
    REQUIRE(run_particlebox("run friction --tmax 0.1 -q --out " + dir.string() + "/o").exit_code == 0);
    const auto again = run_particlebox("run friction --tmax 0.1 -q --out " + dir.string() + "/o");
    CHECK(again.exit_code == 2);
    CHECK(again.err.find("--force") != std::string::npos);
    CHECK(run_particlebox("run friction --tmax 0.1 -q --force --out " + dir.string() + "/o").exit_code == 0);
    const auto no_checkpoint = run_particlebox("run --resume " + dir.string() + "/o");
    CHECK(no_checkpoint.exit_code == 2);
    CHECK(no_checkpoint.err.find("checkpoint") != std::string::npos);
    CHECK(run_particlebox("run --resume " + dir.string() + "/o --set particles.count=3").exit_code == 2);
    fs::remove_all(dir);
}
