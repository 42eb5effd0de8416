// Mixtures and measurements through the real binary: bad mixtures are exit 2
// with one line naming the key; a scene with groups writes their column; a
// run with [measure] its columns and summary means, one without neither.
#include "app_helpers.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>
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

TEST_CASE("mixtures app: groups.csv's last rows are the statistics of final_state.csv") {
    // Independent of the run: count, mean height, mean speed and kT (about
    // the group's own mean velocity) recomputed from the final state's rows;
    // groups.csv writes 9 significant digits, so they agree to 1e-8.
    const auto out = pbtest::scratch_dir("groups_out");
    const pbtest::CommandResult r = pbtest::run_particlebox(
        "run brazil-nut --tmax 0.2 --threads 1 --set measure.groups=true --out " + (out / "bn").string(), "groups");
    REQUIRE(r.exit_code == 0);
    struct Acc {
        long n = 0;
        double y = 0, speed = 0, m = 0, px = 0, py = 0;
        std::vector<std::array<double, 3>> mv;  // m, vx, vy
    };
    std::map<int, Acc> acc;
    std::istringstream rows(pbtest::read_text(out / "bn" / "final_state.csv"));
    std::string line;
    std::getline(rows, line);
    while (std::getline(rows, line)) {
        std::vector<double> f;
        std::istringstream cells(line);
        std::string cell;
        while (std::getline(cells, cell, ',')) f.push_back(std::stod(cell));
        REQUIRE(f.size() == 10);
        Acc& a = acc[static_cast<int>(f[9])];
        ++a.n;
        a.y += f[2];
        a.speed += std::hypot(f[3], f[4]);
        a.m += f[8];
        a.px += f[8] * f[3];
        a.py += f[8] * f[4];
        a.mv.push_back({f[8], f[3], f[4]});
    }
    std::istringstream groups(pbtest::read_text(out / "bn" / "groups.csv"));
    std::getline(groups, line);
    CHECK(line == "t,group,count,mean_height,mean_speed,kT");
    std::vector<std::string> all;
    while (std::getline(groups, line)) all.push_back(line);
    REQUIRE(all.size() >= 3);
    const char* names[] = {"particles", "intruder", "bed"};
    for (int g = 0; g < 3; ++g) {
        CAPTURE(g);
        std::istringstream cells(all[all.size() - 3 + g]);
        std::string t, name, count, height, speed, kT;
        std::getline(cells, t, ',');
        std::getline(cells, name, ',');
        std::getline(cells, count, ',');
        std::getline(cells, height, ',');
        std::getline(cells, speed, ',');
        std::getline(cells, kT, ',');
        CHECK(std::stod(t) == doctest::Approx(0.2).epsilon(1e-9));
        CHECK(name == names[g]);
        const Acc& a = acc[g];
        CHECK(std::stol(count) == a.n);
        if (a.n == 0) continue;
        double k = 0.0, ke = 0.0;  // ke: the scale a rounding error of kT is measured against
        for (const auto& mv : a.mv) {
            ke += 0.5 * mv[0] * (mv[1] * mv[1] + mv[2] * mv[2]) / double(a.n);
            const double dx = mv[1] - a.px / a.m, dy = mv[2] - a.py / a.m;
            k += 0.5 * mv[0] * (dx * dx + dy * dy);
        }
        CHECK(std::stod(height) == doctest::Approx(a.y / a.n).epsilon(1e-8));
        CHECK(std::stod(speed) == doctest::Approx(a.speed / a.n).epsilon(1e-8));
        CHECK(std::stod(kT) == doctest::Approx(k / a.n).epsilon(1e-8).scale(ke));
    }
}
