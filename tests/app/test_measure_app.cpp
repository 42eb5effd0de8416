// [measure] fields, speed_histogram and energy_budget through the real
// binary: the files a run writes, what they must add up to, and the one-line
// refusal of a bad key.
#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {
std::vector<std::string> cells_of(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, ',')) out.push_back(cell);
    return out;
}
}  // namespace

TEST_CASE("measure app: fields, the speed histogram and the energy budget are written, and add up") {
    const auto out = pbtest::scratch_dir("measure_out");
    const auto dir = out / "gas";
    const pbtest::CommandResult r = pbtest::run_particlebox(
        "run gas --tmax 1 --threads 1 --set particles.count=200 --set measure.fields=[5,4] "
        "--set measure.field_interval=0.25 --set run.output_interval=0.05 --set measure.speed_histogram=true "
        "--set measure.energy_budget=true --set measure.pressure=true --set measure.temperature=true --plot --out " +
            dir.string(),
        "measure");
    REQUIRE(r.exit_code == 0);
    // four frames of 0.25 s (the first also holds the t = 0 row)
    for (const char* name : {"fields/fields_00000.vti", "fields/fields_00003.vti", "fields/fields.pvd",
                             "fields/fields.csv", "speed_histogram.csv", "speed.png", "pressure.png", "kT.png"})
        CHECK_MESSAGE(std::filesystem::exists(dir / name), name);
    CHECK_FALSE(std::filesystem::exists(dir / "fields/fields_00004.vti"));
    const std::string vti = pbtest::read_text(dir / "fields/fields_00000.vti");
    CHECK(vti.find("WholeExtent=\"0 5 0 4 0 0\"") != std::string::npos);
    CHECK(vti.find("Name=\"p_xy\"") != std::string::npos);
    CHECK(pbtest::read_text(dir / "fields/fields.pvd").find("fields_00003.vti") != std::string::npos);

    // fields.csv: per frame, the sum over cells of number density x cell area is N
    std::istringstream csv(pbtest::read_text(dir / "fields/fields.csv"));
    std::string line;
    std::getline(csv, line);
    const auto header = cells_of(line);
    REQUIRE(header.size() == 15u);
    CHECK(header[7] == "number_density");
    const double cell_area = (3.5449077018110318 / 5) * (3.5449077018110318 / 4);
    std::map<int, double> count;
    std::map<int, int> rows;
    while (std::getline(csv, line)) {
        const auto c = cells_of(line);
        REQUIRE(c.size() == 15u);
        count[std::atoi(c[0].c_str())] += std::strtod(c[7].c_str(), nullptr) * cell_area;
        ++rows[std::atoi(c[0].c_str())];
    }
    REQUIRE(count.size() == 4u);
    for (const auto& [frame, n] : count) {
        CAPTURE(frame);
        CHECK(rows[frame] == 20);
        CHECK(n == doctest::Approx(200.0).epsilon(1e-7));  // 9 significant digits per cell
    }

    // the histogram holds every speed of the rows in the second half: 10 rows of 200
    std::istringstream hist(pbtest::read_text(dir / "speed_histogram.csv"));
    std::getline(hist, line);
    CHECK(line == "v_lower,v_upper,v,count,density,maxwell_boltzmann");
    long total = 0;
    while (std::getline(hist, line)) total += std::atol(cells_of(line)[3].c_str());
    CHECK(total == 200 * 10);

    // the budget's residual column is zero to rounding
    std::istringstream ts(pbtest::read_text(dir / "timeseries.csv"));
    std::getline(ts, line);
    const auto names = cells_of(line);
    REQUIRE(names.back() == "budget_residual");
    std::size_t ke = 0;
    while (names[ke] != "ke_total") ++ke;
    while (std::getline(ts, line)) {
        const auto c = cells_of(line);
        CHECK(std::abs(std::strtod(c.back().c_str(), nullptr)) <= 1e-12 * std::strtod(c[ke].c_str(), nullptr) + 1e-300);
    }
}

TEST_CASE("measure app: fields on 0 x n cells are refused with one line naming the key") {
    const pbtest::CommandResult r = pbtest::run_particlebox("run gas --tmax 0.1 --set measure.fields=[0,8] --out " +
                                                                (pbtest::scratch_dir("measure_bad") / "x").string(),
                                                            "measure_bad");
    CHECK(r.exit_code == 2);
    CHECK(pbtest::count_lines(r.err) == 1);
    CHECK(r.err.find("measure.fields") != std::string::npos);
    CHECK(r.err.find("accepted") != std::string::npos);
}
