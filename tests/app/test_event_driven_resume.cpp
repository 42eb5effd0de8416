// particlebox run with the event-driven integrator, interrupted by a real
// SIGINT and resumed with --resume: the checkpoint carries the stepper's whole
// state (its event queue included), so the resumed run writes the same bytes
// as an uninterrupted one.
#include "app_helpers.hpp"

#include <doctest/doctest.h>

using namespace pbtest;
namespace fs = std::filesystem;

TEST_CASE("an event-driven run cut by SIGINT resumes to the bytes of the uninterrupted run") {
    const auto dir = scratch_dir("ed_sigint");
    // the periodic cooling gas, event-driven: a few seconds of wall time
    const std::string args =
        "run haff --set integrator.method=\\\"event-driven\\\" --tmax 8 ";
    REQUIRE(run_particlebox(args + "--threads 1 -q --out " + (dir / "whole").string()).exit_code == 0);

    const int code = interrupt_after_first_checkpoint(args + "--threads 1 -q", dir / "cut", 1.0, dir / "cut.err");
    // 130: interrupted and checkpointed (0 would mean the run ended before the signal)
    REQUIRE(code == 130);
    REQUIRE(fs::exists(dir / "cut" / "checkpoint.txt"));
    CHECK(read_text(dir / "cut" / "checkpoint.txt").find("\nevent_driven 1\n") != std::string::npos);
    CHECK(read_text(dir / "cut" / "timeseries.csv") != read_text(dir / "whole" / "timeseries.csv"));

    const auto resumed = run_particlebox("run --resume " + (dir / "cut").string() + " -q");
    INFO(resumed.err);
    CHECK(resumed.exit_code == 0);
    CHECK(read_text(dir / "cut" / "final_state.csv") == read_text(dir / "whole" / "final_state.csv"));
    CHECK(read_text(dir / "cut" / "timeseries.csv") == read_text(dir / "whole" / "timeseries.csv"));
    CHECK(!fs::exists(dir / "cut" / "checkpoint.txt"));
    fs::remove_all(dir);
}
