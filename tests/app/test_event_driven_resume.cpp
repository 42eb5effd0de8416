// particlebox run with the event-driven integrator, interrupted by a real
// SIGINT and resumed with --resume: the checkpoint carries the stepper's whole
// state (its event queue included), so the resumed run writes the same bytes
// as an uninterrupted one -- the energy budget's columns included, whose
// running sums the checkpoint carries (issue #13).
#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <fstream>
#include <sstream>

using namespace pbtest;
namespace fs = std::filesystem;

namespace {
// summary.json without the lines that say how the run ran rather than what it
// computed: its timings (wall and stepping seconds, the rate) and the thread
// count (the resume takes the default; results are the same for any)
std::string summary_without_timings(const fs::path& file) {
    std::istringstream in(read_text(file));
    std::string out, line;
    while (std::getline(in, line))
        if (line.find("_seconds\"") == std::string::npos && line.find("\"particle_steps_per_second\"") == std::string::npos &&
            line.find("\"threads\"") == std::string::npos)
            out += line + "\n";
    return out;
}
}  // namespace

TEST_CASE("an event-driven run cut by SIGINT resumes to the bytes of the uninterrupted run") {
    const auto dir = scratch_dir("ed_sigint");
    // the periodic cooling gas, event-driven: a few seconds of wall time
    const std::string args =
        "run haff --set integrator.method=\\\"event-driven\\\" --set measure.energy_budget=true --tmax 8 ";
    REQUIRE(run_particlebox(args + "--threads 1 -q --out " + (dir / "whole").string()).exit_code == 0);
    CHECK(read_text(dir / "whole" / "timeseries.csv").find(",d_impacts,e_numerical,e_boundary,budget_residual\n") !=
          std::string::npos);

    const int code = interrupt_after_first_checkpoint(args + "--threads 1 -q", dir / "cut", 1.0, dir / "cut.err");
    // 130: interrupted and checkpointed (0 would mean the run ended before the signal)
    REQUIRE(code == 130);
    REQUIRE(fs::exists(dir / "cut" / "checkpoint.txt"));
    CHECK(read_text(dir / "cut" / "checkpoint.txt").find("\nevent_driven 1\n") != std::string::npos);
    CHECK(read_text(dir / "cut" / "timeseries.csv") != read_text(dir / "whole" / "timeseries.csv"));
    CHECK(read_text(dir / "cut" / "checkpoint.txt").find("\nbudget 0x") != std::string::npos);

    // the same checkpoint without the budget's sums (as an older particlebox
    // wrote it): resumed with one warning, the budget started again there
    fs::copy(dir / "cut", dir / "old", fs::copy_options::recursive);
    {
        std::string text = read_text(dir / "old" / "checkpoint.txt");
        const auto at = text.find("\nbudget ");
        text.erase(at + 1, text.find('\n', at + 1) - at);
        std::ofstream(dir / "old" / "checkpoint.txt", std::ios::trunc) << text;
    }
    const auto old_resumed = run_particlebox("run --resume " + (dir / "old").string() + " -q");
    CHECK(old_resumed.exit_code == 0);
    CHECK(old_resumed.err.find("particlebox: warning: --resume ") != std::string::npos);
    CHECK(old_resumed.err.find("no energy-budget sums") != std::string::npos);
    CHECK(count_lines(old_resumed.err) == 1);
    // the particles go on exactly; only the budget's columns differ
    CHECK(read_text(dir / "old" / "final_state.csv") == read_text(dir / "whole" / "final_state.csv"));
    CHECK(read_text(dir / "old" / "timeseries.csv") != read_text(dir / "whole" / "timeseries.csv"));

    const auto resumed = run_particlebox("run --resume " + (dir / "cut").string() + " -q");
    INFO(resumed.err);
    CHECK(resumed.exit_code == 0);
    CHECK(read_text(dir / "cut" / "final_state.csv") == read_text(dir / "whole" / "final_state.csv"));
    CHECK(read_text(dir / "cut" / "timeseries.csv") == read_text(dir / "whole" / "timeseries.csv"));
    CHECK(summary_without_timings(dir / "cut" / "summary.json") == summary_without_timings(dir / "whole" / "summary.json"));
    CHECK(read_text(dir / "whole" / "summary.json").find("\"budget_d_impacts\"") != std::string::npos);
    CHECK(!fs::exists(dir / "cut" / "checkpoint.txt"));
    fs::remove_all(dir);
}
