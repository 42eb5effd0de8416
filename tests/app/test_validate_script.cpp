// scripts/validate --quick: every case of the validation report (docs/validation.md)
// on short runs through the real binary, so that the script keeps working and
// its cases keep passing. The full report is not part of the suite (about 10
// minutes); this runs in about a minute and a half.
#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace fs = std::filesystem;
using namespace pbtest;

TEST_CASE("scripts/validate --quick: every validation case runs and passes") {
    const char* source = std::getenv("PARTICLEBOX_SOURCE_DIR");
    REQUIRE(source != nullptr);
    const auto dir = scratch_dir("validate_quick");
    const auto log = dir / "log.txt";
    const std::string cmd = "PB_BIN=" + binary() + " OUT=" + (dir / "runs").string() + " JOBS=2 " +
                            (fs::path(source) / "scripts" / "validate").string() + " --quick >" + log.string() +
                            " 2>&1";
    const int status = std::system(cmd.c_str());
    const std::string out = read_text(log);
    INFO(out);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    CHECK(out.find("FAIL") == std::string::npos);
    // one line per check and the count at the end: at least one check per case (10 cases)
    CHECK(out.find(" checks pass (") != std::string::npos);
    CHECK(count_lines(out) >= 11);
    // --quick writes no docs: its figures go to OUT
    CHECK(fs::exists(dir / "runs" / "validation-bounce.png"));
    fs::remove_all(dir);
}
