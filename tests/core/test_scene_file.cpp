// Scene files: parsing, --set overrides, validation messages, the writers and
// the built-in scenes.
#include "core/builtin_scenes.hpp"
#include "core/scene_file.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace pb;

constexpr double kPi = 3.14159265358979323846;

namespace {

// The message of the SceneError that parsing throws ("" if none: a failure).
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {},
                     const std::string& source = "test.toml") {
    try {
        parse_scene(text, source, overrides);
    } catch (const SceneError& e) {
        const std::string message = e.what();
        CHECK_MESSAGE(message.find('\n') == std::string::npos, "not one line: " << message);
        return message;
    }
    FAIL_CHECK("no SceneError for:\n" << text);
    return "";
}

bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

#define CHECK_HAS(message, part) CHECK_MESSAGE(contains(message, part), "'" << (message) << "' lacks '" << (part) << "'")

void check_same(const Scene& a, const Scene& b) {
    CHECK(a.name == b.name);
    CHECK(a.description == b.description);
    CHECK(a.box.width == b.box.width);
    CHECK(a.box.height == b.box.height);
    CHECK(a.box.boundary == b.box.boundary);
    CHECK(a.box.wall_model == b.box.wall_model);
    CHECK(a.particles.count == b.particles.count);
    CHECK(a.particles.radius == b.particles.radius);
    CHECK(a.particles.radius_min == b.particles.radius_min);
    CHECK(a.particles.radius_max == b.particles.radius_max);
    CHECK(a.particles.density == b.particles.density);
    CHECK(a.particles.shape == b.particles.shape);
    CHECK(a.particles.layout == b.particles.layout);
    CHECK(a.particles.velocity_distribution == b.particles.velocity_distribution);
    CHECK(a.particles.max_speed == b.particles.max_speed);
    CHECK(a.particles.max_omega == b.particles.max_omega);
    CHECK(a.particles.seed == b.particles.seed);
    REQUIRE(a.explicit_particles.size() == b.explicit_particles.size());
    for (std::size_t i = 0; i < a.explicit_particles.size(); ++i) {
        const auto &p = a.explicit_particles[i], &q = b.explicit_particles[i];
        CHECK(p.x == q.x);
        CHECK(p.y == q.y);
        CHECK(p.vx == q.vx);
        CHECK(p.vy == q.vy);
        CHECK(p.omega == q.omega);
        CHECK(p.angle == q.angle);
        CHECK(p.radius == q.radius);
        CHECK(p.density == q.density);
        CHECK(p.mass == q.mass);
    }
    CHECK(a.collision.restitution == b.collision.restitution);
    CHECK(a.collision.friction == b.collision.friction);
    CHECK(a.collision.wall_restitution == b.collision.wall_restitution);
    CHECK(a.collision.wall_friction == b.collision.wall_friction);
    CHECK(a.collision.model == b.collision.model);
    CHECK(a.collision.rest_velocity == b.collision.rest_velocity);
    CHECK(a.collision.iterations == b.collision.iterations);
    CHECK(a.collision.position_iterations == b.collision.position_iterations);
    CHECK(a.collision.allowed_overlap == b.collision.allowed_overlap);
    CHECK(a.fluid.preset == b.fluid.preset);
    CHECK(a.fluid.density == b.fluid.density);
    CHECK(a.fluid.viscosity == b.fluid.viscosity);
    CHECK(a.fluid.drag == b.fluid.drag);
    CHECK(a.fluid.drag_coefficient == b.fluid.drag_coefficient);
    CHECK(a.fluid.buoyancy == b.fluid.buoyancy);
    CHECK(a.fluid.added_mass == b.fluid.added_mass);
    CHECK(a.fluid.added_mass_coefficient == b.fluid.added_mass_coefficient);
    CHECK(a.fluid.lift == b.fluid.lift);
    CHECK(a.fluid.lift_coefficient_max == b.fluid.lift_coefficient_max);
    CHECK(a.fluid.spin_drag == b.fluid.spin_drag);
    CHECK(a.forces.gravity == b.forces.gravity);
    CHECK(a.integrator.method == b.integrator.method);
    CHECK(a.integrator.dt == b.integrator.dt);
    CHECK(a.integrator.substeps == b.integrator.substeps);
    CHECK(a.run.t_max == b.run.t_max);
    CHECK(a.run.stop_at_ubar == b.run.stop_at_ubar);
    CHECK(a.run.output_interval == b.run.output_interval);
    CHECK(a.run.tau_threshold == b.run.tau_threshold);
}

std::filesystem::path source_dir() {
    // tests/core/test_scene_file.cpp -> the repository
    return std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
}

std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

}  // namespace

TEST_SUITE("scene_file") {

TEST_CASE("an empty file gives the Scene defaults") {
    const Scene s = parse_scene("", "empty.toml");
    Scene expected;
    expected.source = "empty.toml";
    check_same(s, expected);
    CHECK(s.source == "empty.toml");
    CHECK(s.name == "untitled");
}

TEST_CASE("the default scene example parses to what it says") {
    const Scene s = parse_scene(R"(
name = "example"
[box]
width = 1.2
height = 0.6
boundary = "periodic"
wall_model = "report"
[particles]
count = 12
radius = 0.01
density = 7800
shape = "disk"
layout = "random"
velocity_distribution = "maxwell"
max_speed = 0.3
max_omega = 2
seed = 42
[collision]
restitution = 0.9
friction = 0.1
wall_restitution = 0.7
wall_friction = 0.2
model = "report-original"
[fluid]
preset = "glycerol"
drag = "schiller-naumann"
buoyancy = true
added_mass = true
lift = "magnus"
spin_drag = true
[forces]
gravity = [0, -9.81]
[integrator]
method = "velocity-verlet"
dt = 2e-4
substeps = 4
[run]
t_max = 10
stop_at_ubar = 0
output_interval = 0.05
)", "example.toml");
    CHECK(s.name == "example");
    CHECK(s.box.width == 1.2);
    CHECK(s.box.boundary == Boundary::Periodic);
    CHECK(s.box.wall_model == WallModel::Report);
    CHECK(s.particles.count == 12);
    CHECK(s.particles.density == 7800.0);  // an integer where a float is expected is fine
    CHECK(s.particles.shape == Shape::Disk);
    CHECK(s.particles.layout == Layout::Random);
    CHECK(s.particles.velocity_distribution == VelocityDistribution::Maxwell);
    CHECK(s.particles.seed == 42u);
    CHECK(s.collision.model == CollisionModel::ReportOriginal);
    CHECK(s.fluid.density == 1261.0);
    CHECK(s.fluid.viscosity == 1.41);
    CHECK(s.fluid.drag == DragModel::SchillerNaumann);
    CHECK(s.fluid.lift == LiftModel::Magnus);
    CHECK(s.forces.gravity == Vec2(0.0, -9.81));
    CHECK(s.integrator.method == Integrator::VelocityVerlet);
    CHECK(s.integrator.substeps == 4);
    CHECK(s.run.stop_at_ubar == 0.0);
}

TEST_CASE("--set overrides numbers, integers, unquoted strings, arrays and booleans") {
    const Scene s = parse_scene("[collision]\nrestitution = 0.5\n", "o.toml",
                                {"collision.restitution=0.9", "particles.count=200", "box.width = 3",
                                 "box.height=3", "fluid.preset=water", "forces.gravity=[0,-9.81]", "name=foo",
                                 "description=\"quoted text\"", "fluid.buoyancy=true", "particles.count=20",
                                 "particles.seed=7", "particles.layout=random"});
    CHECK(s.collision.restitution == 0.9);
    CHECK(s.particles.count == 20);  // the later --set wins
    CHECK(s.box.width == 3.0);
    CHECK(s.fluid.preset == "water");
    CHECK(s.fluid.density == 998.2);
    CHECK(s.forces.gravity == Vec2(0.0, -9.81));
    CHECK(s.name == "foo");
    CHECK(s.description == "quoted text");
    CHECK(s.fluid.buoyancy);
    CHECK(s.particles.seed == 7u);
    CHECK(s.particles.layout == Layout::Random);

    // a string key takes the text as it is, even if it reads as a number
    CHECK(parse_scene("", "o.toml", {"name=2024"}).name == "2024");

    // a whole table and the [[particle]] array can be set too
    const Scene t = parse_scene("", "o.toml", {"run={t_max = 5.0}", "particle=[{x = 0.1, y = 0.2}]"});
    CHECK(t.run.t_max == 5.0);
    REQUIRE(t.explicit_particles.size() == 1);
    CHECK(t.explicit_particles[0].x == 0.1);
}

TEST_CASE("a fluid preset sets density and viscosity; an explicit value wins") {
    const Scene water = parse_scene("[fluid]\npreset = \"water\"\n", "f.toml");
    CHECK(water.fluid.density == 998.2);
    CHECK(water.fluid.viscosity == 1.002e-3);

    const Scene explicit_density = parse_scene("[fluid]\npreset = \"water\"\ndensity = 1000\n", "f.toml");
    CHECK(explicit_density.fluid.density == 1000.0);
    CHECK(explicit_density.fluid.viscosity == 1.002e-3);

    const Scene set_density = parse_scene("[fluid]\npreset = \"water\"\n", "f.toml", {"fluid.viscosity=2e-3"});
    CHECK(set_density.fluid.density == 998.2);
    CHECK(set_density.fluid.viscosity == 2e-3);

    // a --set preset replaces the file's fluid, an explicit --set still wins
    const Scene set_preset =
        parse_scene("[fluid]\npreset = \"water\"\ndensity = 1000\n", "f.toml", {"fluid.preset=glycerol"});
    CHECK(set_preset.fluid.density == 1261.0);
    CHECK(set_preset.fluid.viscosity == 1.41);
    const Scene both = parse_scene("", "f.toml", {"fluid.density=1300", "fluid.preset=air"});
    CHECK(both.fluid.density == 1300.0);
    CHECK(both.fluid.viscosity == 1.81e-5);
}

TEST_CASE("[[particle]] entries take their defaults from [particles]") {
    const Scene s = parse_scene(R"(
[particles]
radius = 0.03
density = 1050
[[particle]]
x = 0.2
y = 0.4
vx = 0.1
[[particle]]
x = 0.6
y = 0.4
radius = 0.01
mass = 0.5
)", "p.toml");
    REQUIRE(s.explicit_particles.size() == 2);
    CHECK(s.explicit_particles[0].radius == 0.03);
    CHECK(s.explicit_particles[0].density == 1050.0);
    CHECK(s.explicit_particles[0].mass == 0.0);
    CHECK(s.explicit_particles[0].vx == 0.1);
    CHECK(s.explicit_particles[1].radius == 0.01);
    CHECK(s.explicit_particles[1].density == 0.0);
    CHECK(s.explicit_particles[1].mass == 0.5);
}

TEST_CASE("scene_to_toml round-trips") {
    const Scene s = parse_scene(R"(
name = "round \"trip\""
description = "tab\there, back\\slash"
[box]
width = 0.7
boundary = "periodic"
[particles]
radius_min = 0.005
radius_max = 0.01
max_speed = 0.123456789
seed = 123456789012
[collision]
restitution = 0.33
rest_velocity = 0.001
iterations = 3
position_iterations = 0
[fluid]
preset = "corn-syrup"
drag = "quadratic"
drag_coefficient = 0.47
lift = "magnus"
lift_coefficient_max = 0.3
added_mass_coefficient = 0.6
[forces]
gravity = [0.1, -1e-7]
[integrator]
method = "euler"
dt = 3e-5
[run]
tau_threshold = 0.3
[[particle]]
x = 0.1
y = 0.1
omega = -3
angle = 1
[[particle]]
x = 0.3
y = 0.3
mass = 0.02
)", "rt.toml");
    const std::string text = scene_to_toml(s);
    const Scene again = parse_scene(text, "rt.toml");
    check_same(again, s);
    CHECK(scene_to_toml(again) == text);

    for (const auto& b : builtin_scenes()) {
        CAPTURE(b.name);
        const Scene one = load_scene(b.name);
        check_same(parse_scene(scene_to_toml(one), "x.toml"), one);
    }
}

TEST_CASE("scene_to_json has every key") {
    const Scene s = load_scene("bounce");
    const std::string json = scene_to_json(s);
    CHECK(json.front() == '{');
    CHECK_HAS(json, "\"name\": \"bounce\"");
    CHECK_HAS(json, "\"collision\": {");
    CHECK_HAS(json, "\"wall_friction\": 0.0");
    CHECK_HAS(json, "\"gravity\": [0.0, -9.81]");
    CHECK_HAS(json, "\"particle\": [");
    CHECK_HAS(json, "\"x\": 0.4");
    CHECK_HAS(json, "\"seed\": 1");
    CHECK_HAS(json, "\"dt\": 1e-4");
    CHECK(json.find("\"run\": {") < json.find("\"particle\": ["));
}

TEST_CASE("every built-in scene parses, validates and is named after its file") {
    const std::vector<std::string> expected = {"friction",       "restitution", "report-original", "passive-forces",
                                               "particle-count", "fluid",       "haff",            "gas",
                                               "pile",           "bounce"};
    REQUIRE(builtin_scenes().size() == expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
        const BuiltinScene& b = builtin_scenes()[i];
        CAPTURE(b.name);
        CHECK(b.name == expected[i]);
        const Scene s = load_scene(b.name);
        CHECK(s.name == b.name);
        CHECK(s.source == "builtin:" + b.name);
        CHECK(!s.description.empty());
        CHECK_NOTHROW(validate_scene(s));
        // the embedded text is the file's
        CHECK(read_text(source_dir() / "assets/scenes" / (b.name + ".toml")) == b.toml);
    }
}

TEST_CASE("built-in scenes say what they set up") {
    const Scene friction = load_scene("friction");
    check_same(friction, [] {
        Scene d;
        d.name = "friction";
        d.description = load_scene("friction").description;
        d.source = "builtin:friction";
        return d;
    }());
    CHECK(load_scene("restitution").collision.friction == 0.0);
    CHECK(load_scene("restitution").collision.wall_friction == 0.0);
    CHECK(load_scene("report-original").collision.model == CollisionModel::ReportOriginal);
    CHECK(load_scene("report-original").box.wall_model == WallModel::Report);
    const Scene passive = load_scene("passive-forces");
    CHECK(passive.forces.gravity == Vec2(0.0, -0.00981));
    CHECK(passive.fluid.drag == DragModel::Quadratic);
    CHECK(passive.fluid.density == 998.2);
    const Scene fluid = load_scene("fluid");
    CHECK(fluid.fluid.drag == DragModel::SchillerNaumann);
    CHECK(fluid.forces.gravity == Vec2(0.0, 0.0));
    const Scene haff = load_scene("haff");
    const double phi = haff.particles.count * kPi * std::pow(haff.particles.radius, 2) /
                       (haff.box.width * haff.box.height);
    CHECK(phi == doctest::Approx(0.05).epsilon(1e-9));
    CHECK(haff.box.boundary == Boundary::Periodic);
    const Scene gas = load_scene("gas");
    CHECK(gas.particles.count * kPi * std::pow(gas.particles.radius, 2) / (gas.box.width * gas.box.height) ==
          doctest::Approx(0.1).epsilon(1e-9));
    const Scene pile = load_scene("pile");
    CHECK(pile.forces.gravity == Vec2(0.0, -9.81));
    CHECK(pile.run.stop_at_ubar == 0.0);
    const Scene bounce = load_scene("bounce");
    REQUIRE(bounce.explicit_particles.size() == 1);
    CHECK(bounce.explicit_particles[0].vy == 0.0);
    CHECK(bounce.collision.wall_restitution == 0.8);
}

TEST_CASE("load_scene: files, built-in names, and neither") {
    const auto path = std::filesystem::temp_directory_path() / "pb_test_scene_file_my-scene.toml";
    {
        std::ofstream out(path);
        out << "[collision]\nrestitution = 0.5\n";
    }
    const Scene s = load_scene(path.string(), {"collision.friction=0.25"});
    CHECK(s.name == "pb_test_scene_file_my-scene");  // no name key: the file's stem
    CHECK(s.collision.restitution == 0.5);
    CHECK(s.collision.friction == 0.25);
    CHECK(s.source == path.string());
    std::filesystem::remove(path);

    try {
        load_scene("frictoin");
        FAIL("no error");
    } catch (const SceneError& e) {
        const std::string m = e.what();
        CHECK_HAS(m, "scene 'frictoin' not found: not a file, and not a built-in scene (friction, restitution, ");
        CHECK_HAS(m, "did you mean 'friction'?");
    }
    try {
        load_scene_file("/nonexistent/dir/x.toml");
        FAIL("no error");
    } catch (const SceneError& e) {
        CHECK_HAS(std::string(e.what()), "/nonexistent/dir/x.toml");
    }
}

TEST_CASE("file errors name the file, the line and the key") {
    std::string m = error_of("name = \"x\"\n\n[collision]\nrestitution = 1.5\n", {}, "friction.toml");
    CHECK(m == "friction.toml:4: collision.restitution = 1.5 is out of range: accepted 0 <= e <= 1");

    m = error_of("[particles]\ncount = 3\nradus = 0.1\n", {}, "friction.toml");
    CHECK(m == "friction.toml:3: unknown key 'particles.radus' (did you mean 'particles.radius'?)");

    m = error_of("[partcles]\ncount = 3\n");
    CHECK(m == "test.toml:1: unknown table 'partcles' (did you mean 'particles'?)");

    m = error_of("count = 3\n");  // a key outside its table
    CHECK_HAS(m, "test.toml:1: unknown key 'count' (did you mean 'particles.count'?)");

    m = error_of("[particles]\nzzzzzzzz = 3\n");  // nothing close: list the table's keys
    CHECK_HAS(m, "unknown key 'particles.zzzzzzzz': accepted keys in [particles]: count, radius,");

    m = error_of("[particles]\n\ncount = \"many\"\n", {}, "friction.toml");
    CHECK(m == "friction.toml:3: particles.count must be an integer, got a string \"many\"");

    m = error_of("[particles]\ncount = 2.5\n");
    CHECK(m == "test.toml:2: particles.count must be an integer, got a float 2.5");
    CHECK(parse_scene("[particles]\ncount = 20.0\n", "t.toml").particles.count == 20);

    m = error_of("a = 1\nb = 2\n[x]\nc = = 3\n", {}, "bad.toml");
    CHECK_HAS(m, "bad.toml:4:");
    CHECK_HAS(m, ": TOML parse error: ");

    m = error_of("box = 3\n");
    CHECK_HAS(m, "test.toml:1: 'box' must be a table");
}

TEST_CASE("--set errors name the override") {
    std::string m = error_of("", {"collision.friction=-1"});
    CHECK(m == "--set collision.friction=-1: collision.friction = -1 is out of range: accepted f >= 0");

    m = error_of("", {"colision.restitution=0.9"});
    CHECK(m == "--set colision.restitution=0.9: unknown table 'colision' (did you mean 'collision'?)");

    m = error_of("", {"particles.count=many"});
    CHECK(m == "--set particles.count=many: particles.count must be an integer, got a string \"many\"");

    // a check across keys blames the --set rather than the file
    m = error_of("[particles]\nradius = 0.02\n", {"box.width=0.03"});
    CHECK(m == "--set box.width=0.03: particles.radius = 0.02 does not fit in the box (0.03 m x 0.8 m): "
               "accepted 2 r <= box.width and 2 r <= box.height");
    m = error_of("[fluid]\npreset = \"water\"\ndrag = \"quadratic\"\n", {"fluid.preset=none"});
    CHECK_HAS(m, "--set fluid.preset=none: fluid.drag = \"quadratic\" needs a fluid");

    m = error_of("", {"collision.restitution"});
    CHECK_HAS(m, "--set collision.restitution: expected key=value");

    m = error_of("name = \"x\"\n", {"name.first=1"});
    CHECK(m == "--set name.first=1: 'name' is a string \"x\", not a table");
    m = error_of("", {"name.first=1"});
    CHECK(m == "--set name.first=1: name must be a string, got a table");
}

TEST_CASE("out-of-range values are rejected with what is accepted") {
    struct Case {
        const char* text;
        const char* key;
        const char* accepted;
    };
    const Case cases[] = {
        {"[collision]\nrestitution = -0.1", "collision.restitution", "0 <= e <= 1"},
        {"[collision]\nwall_restitution = 1.2", "collision.wall_restitution", "0 <= e_w <= 1"},
        {"[collision]\nfriction = -0.5", "collision.friction", "f >= 0"},
        {"[collision]\nwall_friction = -0.1", "collision.wall_friction", "f_w >= 0"},
        {"[collision]\niterations = 0", "collision.iterations", "iterations >= 1"},
        {"[particles]\nradius = 0", "particles.radius", "r > 0"},
        {"[particles]\nradius = -0.01", "particles.radius", "r > 0"},
        {"[particles]\ndensity = 0", "particles.density", "density > 0"},
        {"[particles]\ncount = 0", "particles.count", "count >= 1"},
        {"[particles]\nseed = -1", "particles.seed", "seed >= 0"},
        {"[particles]\nmax_speed = -1", "particles.max_speed", "max_speed >= 0"},
        {"[box]\nwidth = 0", "box.width", "width > 0"},
        {"[box]\nheight = -1", "box.height", "height > 0"},
        {"[integrator]\ndt = 0", "integrator.dt", "dt >= 1e-12"},
        {"[integrator]\nsubsteps = 0", "integrator.substeps", "substeps >= 1"},
        {"[run]\noutput_interval = 0", "run.output_interval", "output_interval > 0"},
        {"[run]\nt_max = 0", "run.t_max", "t_max > 0"},
        {"[run]\nstop_at_ubar = 1", "run.stop_at_ubar", "0 <= stop_at_ubar < 1"},
        {"[run]\nstop_at_ubar = -0.1", "run.stop_at_ubar", "0 <= stop_at_ubar < 1"},
        {"[fluid]\ndensity = -1", "fluid.density", "density >= 0"},
        {"[fluid]\nviscosity = -1", "fluid.viscosity", "viscosity >= 0"},
    };
    for (const auto& c : cases) {
        CAPTURE(c.text);
        const std::string m = error_of(c.text);
        CHECK_HAS(m, std::string("test.toml:2: ") + c.key + " = ");
        CHECK_HAS(m, std::string("accepted ") + c.accepted);
    }
}

TEST_CASE("NaN and infinity are rejected anywhere") {
    std::string m = error_of("[collision]\nrestitution = nan\n");
    CHECK_HAS(m, "test.toml:2: collision.restitution = nan is not a finite number");
    m = error_of("[integrator]\ndt = inf\n");
    CHECK_HAS(m, "test.toml:2: integrator.dt = inf is not a finite number");
    m = error_of("[forces]\ngravity = [nan, 0]\n");
    CHECK_HAS(m, "test.toml:2: forces.gravity = [nan, 0] is not finite");
    m = error_of("[collision]\nrest_velocity = -inf\n");
    CHECK_HAS(m, "collision.rest_velocity = -inf is not a finite number");
    m = error_of("[[particle]]\nx = inf\ny = 0.4\n");
    CHECK_HAS(m, "test.toml:2: [[particle]] #1 x = inf is out of range: accepted a finite number");
    m = error_of("", {"particles.max_omega=nan"});
    CHECK_HAS(m, "--set particles.max_omega=nan: particles.max_omega = nan is not a finite number");
}

TEST_CASE("wrong types are rejected") {
    std::string m = error_of("[fluid]\nbuoyancy = 1\n");
    CHECK(m == "test.toml:2: fluid.buoyancy must be true or false, got an integer 1");
    m = error_of("[collision]\nrestitution = \"high\"\n");
    CHECK(m == "test.toml:2: collision.restitution must be a number, got a string \"high\"");
    m = error_of("[forces]\ngravity = [0, -9.81, 0]\n");
    CHECK_HAS(m, "test.toml:2: forces.gravity must be an array of 2 numbers [x, y], got an array of 3 elements");
    m = error_of("[forces]\ngravity = \"down\"\n");
    CHECK_HAS(m, "forces.gravity must be an array of 2 numbers [x, y], got a string \"down\"");
    m = error_of("name = 3\n");
    CHECK(m == "test.toml:1: name must be a string, got an integer 3");
    m = error_of("[particles]\nlayout = 1\n");
    CHECK_HAS(m, "particles.layout must be a string, got an integer 1: accepted grid | random");
}

TEST_CASE("unknown names list the accepted ones") {
    std::string m = error_of("[particles]\nlayout = \"hex\"\n");
    CHECK(m == "test.toml:2: particles.layout = \"hex\" is not accepted: accepted grid | random");
    m = error_of("[fluid]\ndrag = \"stokes\"\n");
    CHECK_HAS(m, "fluid.drag = \"stokes\" is not accepted: accepted " + enum_choices<DragModel>());
    m = error_of("[integrator]\nmethod = \"rk4\"\n");
    CHECK_HAS(m, "accepted " + enum_choices<Integrator>());
    m = error_of("", {"fluid.preset=honey"});
    CHECK(m == "--set fluid.preset=honey: fluid.preset = \"honey\" is not a known fluid: accepted none | air | "
               "water | glycerol | corn-syrup | molasses");
}

TEST_CASE("inconsistent fluid settings are rejected") {
    std::string m = error_of("[fluid]\ndrag = \"quadratic\"\n");
    CHECK_HAS(m, "test.toml:2: fluid.drag = \"quadratic\" needs a fluid");
    CHECK_HAS(m, "set fluid.preset or fluid.density");
    m = error_of("[fluid]\ndensity = 1000\ndrag = \"schiller-naumann\"\n");
    CHECK_HAS(m, "test.toml:3: fluid.drag = \"schiller-naumann\" needs a viscosity");
    CHECK_HAS(m, "fluid.viscosity");
    m = error_of("[fluid]\ndensity = 1000\nspin_drag = true\n");
    CHECK_HAS(m, "test.toml:3: fluid.spin_drag = true needs a viscosity");
    // the same drag with a preset is fine
    CHECK_NOTHROW(parse_scene("[fluid]\npreset = \"air\"\ndrag = \"schiller-naumann\"\nspin_drag = true\n", "t"));
}

TEST_CASE("event-driven stepping refuses velocity-dependent forces") {
    const std::string m = error_of("[fluid]\npreset = \"water\"\ndrag = \"quadratic\"\n[integrator]\n"
                                   "method = \"event-driven\"\n");
    CHECK_HAS(m, "test.toml:5: integrator.method = \"event-driven\" cannot model velocity-dependent forces "
                 "(fluid.drag on)");
    CHECK_NOTHROW(parse_scene("[forces]\ngravity = [0, -9.81]\n[integrator]\nmethod = \"event-driven\"\n", "t"));
    CHECK_HAS(error_of("[fluid]\nlift = \"magnus\"\n[integrator]\nmethod = \"event-driven\"\n"), "fluid.lift on");
}

TEST_CASE("particle sizes must fit") {
    std::string m = error_of("[particles]\nradius_min = 0.03\nradius_max = 0.02\n");
    CHECK_HAS(m, "test.toml:2: particles.radius_min = 0.03 is larger than particles.radius_max = 0.02");
    m = error_of("[particles]\nradius_max = 0.02\n");
    CHECK_HAS(m, "test.toml:2: particles.radius_max is given without particles.radius_min");
    m = error_of("[particles]\nradius = 0.5\n");
    CHECK_HAS(m, "test.toml:2: particles.radius = 0.5 does not fit in the box (0.8 m x 0.8 m)");
    m = error_of("[particles]\ncount = 1000\n");
    CHECK_HAS(m, "test.toml:2: particles.count = 1000 particles of radius 0.02 m cannot fit in the box");
}

TEST_CASE("[[particle]] entries: keys, inside the box, no overlaps") {
    std::string m = error_of("[[particle]]\nx = 0.2\ny = 0.4\nvz = 1\n");
    CHECK(m == "test.toml:4: unknown key 'vz' in [[particle]] #1 (did you mean 'vx'?)");
    m = error_of("[[particle]]\nx = 0.2\ny = 0.4\ndensity = 1000\nmass = 0.1\n");
    CHECK_HAS(m, "test.toml:1: [[particle]] #1 gives both density and mass");
    m = error_of("[[particle]]\nx = 0.2\ny = 0.4\nradius = 0\n");
    CHECK_HAS(m, "test.toml:4: [[particle]] #1 radius = 0 is out of range: accepted r > 0");
    m = error_of("[[particle]]\nx = 0.2\ny = 0.4\nmass = -1\n");
    CHECK_HAS(m, "[[particle]] #1 mass = -1 is out of range: accepted mass > 0");
    m = error_of("[[particle]]\nx = 0.2\ny = 0.4\n[[particle]]\nx = 0.01\ny = 0.4\n");
    CHECK_HAS(m, "test.toml:4: [[particle]] #2 at (0.01, 0.4) with radius 0.02 is not inside the box");
    m = error_of("[[particle]]\nx = 0.2\ny = 0.4\n[[particle]]\nx = 0.5\ny = 0.5\n[[particle]]\nx = 0.23\ny = 0.4\n");
    CHECK_HAS(m, "test.toml:7: [[particle]] #1 and [[particle]] #3 overlap");
    // periodic: the overlap is found across the boundary
    m = error_of("[box]\nboundary = \"periodic\"\n[[particle]]\nx = 0.01\ny = 0.4\n[[particle]]\nx = 0.79\ny = 0.4\n");
    CHECK_HAS(m, "[[particle]] #1 and [[particle]] #2 overlap");
    m = error_of("[particle]\nx = 0.2\n");
    CHECK_HAS(m, "'particle' must be an array of tables ([[particle]] entries), got a table");
}

TEST_CASE("validate_scene checks a Scene edited in code") {
    Scene s;
    CHECK_NOTHROW(validate_scene(s));
    s.collision.restitution = 2.0;
    CHECK_THROWS_WITH_AS(validate_scene(s),
                         "collision.restitution = 2 is out of range: accepted 0 <= e <= 1", SceneError);
    s.collision.restitution = 0.5;
    s.source = "edited.toml";
    s.fluid.preset = "honey";
    CHECK_THROWS_WITH_AS(validate_scene(s), doctest::Contains("edited.toml: fluid.preset = \"honey\""), SceneError);
    s.fluid.preset = "none";
    s.explicit_particles.push_back({});  // at the corner: outside
    CHECK_THROWS_WITH_AS(validate_scene(s), doctest::Contains("[[particle]] #1 at (0, 0)"), SceneError);
}

TEST_CASE("README.md documents every key and every built-in scene") {
    const std::string readme = read_text(source_dir() / "assets/scenes/README.md");
    const std::string keys = scene_keys_markdown();
    if (!contains(readme, keys)) {
        std::ofstream("scene_keys.md") << keys;
        FAIL_CHECK("assets/scenes/README.md does not contain the generated key reference; "
                   "it was written to scene_keys.md in the working directory");
    }
    for (const auto& b : builtin_scenes()) CHECK_HAS(readme, "| `" + b.name + "` |");
}

}  // TEST_SUITE
