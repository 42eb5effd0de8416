// Mixtures and measurements through the real binary: bad mixtures are exit 2
// with one line naming the key; a scene with groups writes their column; a
// run with [measure] its columns and summary means, one without neither.
#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

namespace {

std::filesystem::path write_scene(const std::string& name, const std::string& text) {
    const auto dir = pbtest::scratch_dir("scene_" + name);
    const auto path = dir / (name + ".toml");
    std::ofstream(path) << text;
    return path;
}

int lines(const std::string& s) { return static_cast<int>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST_CASE("mixtures app: a bad mixture, group or contact is exit 2 with one line naming the key") {
    const std::string base = "[particles]\ncount = 10\n";
    struct Case {
        const char* name;
        std::string text;
        const char* key;
    };
    const Case cases[] = {
        {"fractions", base + "size_distribution = \"discrete\"\nradii = [0.01, 0.02]\nfractions = [0.5, 0.4]\n",
         "particles.fractions"},
        {"region", base + "[[group]]\nname = \"big\"\ncount = 3\nradius = 0.2\nregion = [0.0, 0.0, 0.3, 0.3]\n",
         "[[group]] #1 region"},
        {"contact", base + "[[group]]\nname = \"big\"\ncount = 3\n[[contact]]\ngroups = [\"big\", \"huge\"]\n",
         "[[contact]] #1 groups"},
        {"inlet", base + "[[inlet]]\nregion = [0.1, 0.1, 0.5, 0.5]\ngroup = \"huge\"\n", "[[inlet]] #1 group"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.name);
        const auto path = write_scene(c.name, c.text);
        const auto out = pbtest::scratch_dir(std::string("out_") + c.name);
        const pbtest::CommandResult r =
            pbtest::run_particlebox("run " + path.string() + " --out " + out.string() + " --force", c.name);
        CHECK(r.exit_code == 2);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.find(path.string()) != std::string::npos);
        CHECK(r.err.find(c.key) != std::string::npos);
        CHECK(r.err.find("accepted") != std::string::npos);
    }
}

TEST_CASE("mixtures app: groups add a group column, [measure] its columns and means; neither otherwise") {
    const auto out = pbtest::scratch_dir("mix_out");
    const pbtest::CommandResult r = pbtest::run_particlebox(
        "run brazil-nut --tmax 0.1 --threads 1 --set measure.pressure=true --set measure.temperature=true --out " +
            (out / "bn").string(),
        "mix");
    REQUIRE(r.exit_code == 0);
    const std::string fs = pbtest::read_text(out / "bn" / "final_state.csv");
    CHECK(fs.rfind("id,x,y,vx,vy,angle,omega,radius,mass,group\n", 0) == 0);
    // one intruder (group 1) and 300 grains of the bed (group 2)
    int intruder = 0, bed = 0;
    std::istringstream rows(fs);
    std::string line;
    std::getline(rows, line);
    while (std::getline(rows, line)) {
        const std::string g = line.substr(line.rfind(',') + 1);
        intruder += g == "1";
        bed += g == "2";
    }
    CHECK(intruder == 1);
    CHECK(bed == 300);
    const std::string ts = pbtest::read_text(out / "bn" / "timeseries.csv");
    CHECK(ts.substr(0, ts.find('\n')).find(",wall_work,pressure,p_left,p_right,p_floor,p_ceiling,kT") != std::string::npos);
    const std::string summary = pbtest::read_text(out / "bn" / "summary.json");
    CHECK(summary.find("\"pressure_mean\": ") != std::string::npos);
    CHECK(summary.find("\"kT_mean\": ") != std::string::npos);

    const pbtest::CommandResult plain =
        pbtest::run_particlebox("run friction --tmax 0.05 --threads 1 --out " + (out / "plain").string(), "plain");
    REQUIRE(plain.exit_code == 0);
    CHECK(pbtest::read_text(out / "plain" / "final_state.csv").rfind("id,x,y,vx,vy,angle,omega,radius,mass\n", 0) == 0);
    CHECK(pbtest::read_text(out / "plain" / "timeseries.csv").find("pressure") == std::string::npos);
    CHECK(pbtest::read_text(out / "plain" / "summary.json").find("pressure_mean") == std::string::npos);
}
