// The sweep model: axes (lists, ranges, linked keys, bracketed commas, the
// errors), the grid, run ids and sweep.json.
#include "studies/sweep.hpp"

#include "core/scene.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include <vector>

using namespace pb;
using namespace pb::studies;
using Values = std::vector<std::string>;

TEST_CASE("axes: a list, trimmed, with commas inside brackets belonging to the value") {
    Axis a = parse_axis("collision.restitution = 0.5, 0.8 ,0.9");
    CHECK(a.key == "collision.restitution");
    CHECK(a.values == Values{"0.5", "0.8", "0.9"});
    a = parse_axis("forces.gravity=[0,0],[0,-0.00981]");
    CHECK(a.values == Values{"[0,0]", "[0,-0.00981]"});
    a = parse_axis("fluid.preset=\"water, cold\",'air'");
    CHECK(a.values == Values{"\"water, cold\"", "'air'"});
    CHECK(split_values("{a=1,b=2},3") == Values{"{a=1,b=2}", "3"});
}

TEST_CASE("axes: ranges include STOP; whole numbers stay whole, others print with 12 digits") {
    CHECK(parse_axis("particles.count=5:35:10").values == Values{"5", "15", "25", "35"});
    CHECK(parse_axis("particles.count=5:34:10").values == Values{"5", "15", "25"});
    CHECK(parse_axis("collision.restitution=0.5:0.8:0.1").values == Values{"0.5", "0.6", "0.7", "0.8"});
    // a value that lands on zero by rounding is written 0
    CHECK(parse_axis("forces.x=-0.2:0.2:0.1").values == Values{"-0.2", "-0.1", "0", "0.1", "0.2"});
    CHECK(parse_axis("a=3:3:1").values == Values{"3"});
}

TEST_CASE("axes: linked keys are set together; each key once") {
    const Axis a = parse_axis(" collision.restitution + collision.wall_restitution =0.5,0.9");
    CHECK(a.key == "collision.restitution+collision.wall_restitution");
    CHECK(a.keys() == Values{"collision.restitution", "collision.wall_restitution"});
    CHECK(a.values == Values{"0.5", "0.9"});
}

TEST_CASE("axes: malformed specs throw SceneError naming --vary and the key") {
    struct Case {
        const char* spec;
        const char* says;
    };
    const Case cases[] = {
        {"particles.count", "no '='"},
        {"=1,2", "key before '=' is empty"},
        {"particles.count=", "empty list"},
        {"particles.count=10,,20", "empty value"},
        {"particles.count=5:1:2", "below its start"},
        {"particles.count=1:5:0", "step must be > 0"},
        {"particles.count=1:5", "three numbers"},
        {"particles.count=1:x:2", "three numbers"},
        {"particles.seed=1,2", "sets particles.seed itself"},
        {"a+a=1", "linked twice"},
        {"a+=1", "an empty key"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.spec);
        try {
            parse_axis(c.spec);
            FAIL("no error");
        } catch (const SceneError& e) {
            const std::string msg = e.what();
            CHECK(msg.rfind(std::string("--vary ") + c.spec, 0) == 0);
            CHECK(msg.find(c.says) != std::string::npos);
        }
    }
}

TEST_CASE("grid: first axis outermost, ids c<combination>_s<seed> zero-padded, seed overrides last") {
    Sweep sw;
    sw.scene = "friction";
    sw.overrides = {"run.t_max=2"};
    sw.axes = {parse_axis("a=1,2,3"), parse_axis("b+c=x,y")};
    sw.seeds = 10;
    CHECK(sw.combos() == 6);
    CHECK(sw.combo_values(0) == Values{"1", "x"});
    CHECK(sw.combo_values(1) == Values{"1", "y"});
    CHECK(sw.combo_values(5) == Values{"3", "y"});
    CHECK(sw.combo_overrides(3) == Values{"run.t_max=2", "a=2", "b=y", "c=y"});
    const auto runs = sw.runs();
    REQUIRE(runs.size() == 60);
    CHECK(runs.front().id == "c01_s01");
    CHECK(runs[9].id == "c01_s10");
    CHECK(runs[10].id == "c02_s01");
    CHECK(runs.back().id == "c06_s10");
    CHECK(runs[10].combo == 1);
    CHECK(runs[10].values == Values{"1", "y"});
    CHECK(sw.run_overrides(runs[13]).back() == "particles.seed=4");
    CHECK(sw.combo_label(runs[13].values) == "a = 1, b+c = y");
    CHECK(sw.combo_label(runs[13].values, 1) == "b+c = y");

    sw.seeds = 100;
    sw.axes = {parse_axis("a=1:150:1")};
    CHECK(sw.runs().back().id == "c150_s100");
    CHECK(sw.runs().front().id == "c001_s001");
}

TEST_CASE("build_sweep: every combination's scene is checked; errors name the varied key") {
    SweepSpec spec;
    spec.scene = "friction";
    spec.vary = {"collision.restitution=0.5,0.8", "collision.friction=0,0.5"};
    spec.seeds = 3;
    spec.tmax = "4";
    const Sweep sw = build_sweep(spec);
    CHECK(sw.scene_name == "friction");
    CHECK(sw.overrides == Values{"run.t_max=4"});
    CHECK(sw.runs().size() == 12);

    auto error_of = [](SweepSpec s) {
        try {
            build_sweep(s);
        } catch (const SceneError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    SweepSpec bad = spec;
    bad.vary = {"collision.restitution=0.5,1.5"};
    CHECK(error_of(bad).rfind("--vary collision.restitution=1.5", 0) == 0);
    bad.vary = {"particles.count=5,10", "particles.count=20"};
    CHECK(error_of(bad).find("varied twice") != std::string::npos);
    bad = spec;
    bad.overrides = {"particles.seed=3"};
    CHECK(error_of(bad).find("sets particles.seed itself") != std::string::npos);
    bad = spec;
    bad.scene = "";
    CHECK(error_of(bad).find("SCENE is required") != std::string::npos);
}

TEST_CASE("sweep.json: read back, it describes the same sweep") {
    SweepSpec spec;
    spec.scene = "friction";
    spec.vary = {"forces.gravity=[0,0],[0,-0.00981]", "collision.restitution+collision.wall_restitution=0.5,0.9"};
    spec.seeds = 2;
    spec.overrides = {"particles.count=20"};
    const Sweep sw = build_sweep(spec);
    const auto dir = std::filesystem::temp_directory_path() / ("pbstudies_json_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    claim_sweep_dir(dir, sw, false);
    CHECK(std::filesystem::is_directory(dir / "runs"));
    const Sweep back = sweep_from_json(dir / "sweep.json");
    CHECK(back.json() == sw.json());
    CHECK(back.axes[0].values == Values{"[0,0]", "[0,-0.00981]"});
    // the same sweep again needs allow_existing; another sweep is refused
    CHECK_THROWS_AS(claim_sweep_dir(dir, sw, false), SceneError);
    CHECK_NOTHROW(claim_sweep_dir(dir, sw, true));
    Sweep other = sw;
    other.seeds = 3;
    CHECK_THROWS_AS(claim_sweep_dir(dir, other, true), SceneError);
    std::filesystem::remove_all(dir);
}
