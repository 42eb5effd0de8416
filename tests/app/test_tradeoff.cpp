// particlebox tradeoff (a fast smoke test on a tiny ladder), and the
// run-level fast_steps warning of particlebox run (tests/core/test_extremes.cpp
// covers the core side of dt = 1e-1).
#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <regex>
#include <string>

namespace fs = std::filesystem;
using namespace pbtest;

TEST_CASE("tradeoff: a tiny ladder writes tradeoff.csv and tradeoff.png and ends with the recommendation") {
    const auto dir = scratch_dir("tradeoff_friction");
    const auto r = run_particlebox("tradeoff friction --seeds 2 --dt 4e-3,1e-3 --methods symplectic-euler,euler "
                                   "--iterations 10 --out " + dir.string(),
                                   "tradeoff_friction");
    INFO(r.out);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    // the reference and the statistics are explained
    CHECK(r.out.find("reference: event-driven") != std::string::npos);
    CHECK(r.out.find("statistics:") != std::string::npos);
    CHECK(r.out.find("standard error") != std::string::npos);
    // without smooth forces the integrators coincide, and it says so
    CHECK(r.out.find("identical results for") != std::string::npos);
    // the recommendation: two lines, 1 % and 5 %, and it is the end of the table output
    CHECK(std::regex_search(r.out, std::regex("recommendation: tau within 1 %: ")));
    CHECK(std::regex_search(r.out, std::regex("recommendation: tau within 5 %: ")));
    const std::string csv = read_text(dir / "tradeoff.csv");
    CHECK(csv.rfind("method,iterations,dt,reference,seeds", 0) == 0);
    CHECK(count_lines(csv) == 1 + 1 + 4);  // header, event-driven reference, 2 methods x 2 dt
    CHECK(csv.find("\nevent-driven,") != std::string::npos);
    CHECK(csv.find("\nsymplectic-euler,10,0.001,") != std::string::npos);
    if (r.out.find("tradeoff.png not written") == std::string::npos) {
        REQUIRE(fs::exists(dir / "tradeoff.png"));
        CHECK(fs::file_size(dir / "tradeoff.png") > 10000);
    }
    fs::remove_all(dir);
}

TEST_CASE("tradeoff: with drag the reference is a Richardson extrapolation, and without tau the energy decides") {
    // passive-forces has drag: no event-driven reference. 3 s is far short of
    // tau, so errors are of the kinetic energy at t_fix = 1.5 s.
    const auto dir = scratch_dir("tradeoff_passive");
    const auto r = run_particlebox("tradeoff passive-forces --seeds 2 --tmax 3 --dt 4e-3,1e-3 --methods "
                                   "velocity-verlet --iterations 1 --out " + dir.string(),
                                   "tradeoff_passive");
    INFO(r.out);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("reference: Richardson extrapolation") != std::string::npos);
    CHECK(r.out.find("recommendation: the energy lost by t_fix within 1 %") != std::string::npos);
    const std::string csv = read_text(dir / "tradeoff.csv");
    CHECK(csv.find("\nrichardson,") != std::string::npos);
    fs::remove_all(dir);
}

TEST_CASE("tradeoff: bad options exit 2 with one line") {
    const auto r = run_particlebox("tradeoff friction --methods event-driven", "tradeoff_bad");
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("--methods event-driven") != std::string::npos);
    const auto r2 = run_particlebox("tradeoff passive-forces --reference event-driven", "tradeoff_bad2");
    CHECK(r2.exit_code == 2);
    CHECK(count_lines(r2.err) == 1);
}

TEST_CASE("run: steps in which a particle outruns the smallest radius are counted in summary.json and warned about") {
    // dt = 0.1 s at up to 1 m/s: 0.1 m = 5 r per step. Criterion: exit 0,
    // summary.json "fast_steps" > 0, one warning on stderr naming the count;
    // the same scene at its own dt (1e-4) has fast_steps 0 and no warning.
    const auto dir = scratch_dir("fast_steps");
    const auto r = run_particlebox("run friction --set integrator.dt=0.1 --set particles.max_speed=1 --tmax 5 --quiet --out " +
                                       (dir / "coarse").string(),
                                   "fast_steps");
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const std::string summary = read_text(dir / "coarse" / "summary.json");
    std::smatch m;
    REQUIRE(std::regex_search(summary, m, std::regex("\"fast_steps\": *([0-9]+)")));
    const long fast = std::stol(m[1]);
    CHECK(fast > 0);
    CHECK(fast <= 50);
    CHECK(r.err.find("warning: in " + std::to_string(fast) + " steps a particle moved more than the smallest radius") !=
          std::string::npos);

    const auto ok = run_particlebox("run friction --tmax 1 --quiet --out " + (dir / "fine").string(), "fast_steps_ok");
    REQUIRE(ok.exit_code == 0);
    const std::string summary_ok = read_text(dir / "fine" / "summary.json");
    CHECK(std::regex_search(summary_ok, std::regex("\"fast_steps\": *0\\b")));
    CHECK(ok.err.find("warning") == std::string::npos);
    fs::remove_all(dir);
}
