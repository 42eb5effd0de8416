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

    // the boundaries; an unset restitution or friction is written resolved, so
    // it comes back set to the value it stood for: compare what they resolve to
    CHECK(a.box.shear_rate == b.box.shear_rate);
    for (int i = 0; i < BoxParams::kSides; ++i) {
        CAPTURE(BoxParams::side_name(i));
        const SideParams &p = a.box.side(i), &q = b.box.side(i);
        CHECK(p.kind == q.kind);
        CHECK(a.restitution_of(p) == b.restitution_of(q));
        CHECK(a.friction_of(p) == b.friction_of(q));
        CHECK(p.surface_speed == q.surface_speed);
        CHECK(p.amplitude == q.amplitude);
        CHECK(p.frequency == q.frequency);
    }
    REQUIRE(a.walls.size() == b.walls.size());
    for (std::size_t i = 0; i < a.walls.size(); ++i) {
        const WallParams &p = a.walls[i], &q = b.walls[i];
        CHECK(p.kind == q.kind);
        CHECK(p.points == q.points);
        CHECK(p.thickness == q.thickness);
        CHECK(a.restitution_of(p) == b.restitution_of(q));
        CHECK(a.friction_of(p) == b.friction_of(q));
        CHECK(p.velocity == q.velocity);
        CHECK(p.surface_speed == q.surface_speed);
        CHECK(p.amplitude == q.amplitude);
        CHECK(p.frequency == q.frequency);
    }
    REQUIRE(a.outlets.size() == b.outlets.size());
    for (std::size_t i = 0; i < a.outlets.size(); ++i) {
        CHECK(a.outlets[i].a == b.outlets[i].a);
        CHECK(a.outlets[i].b == b.outlets[i].b);
        CHECK(a.outlets[i].reinsert == b.outlets[i].reinsert);
    }
    REQUIRE(a.inlets.size() == b.inlets.size());
    for (std::size_t i = 0; i < a.inlets.size(); ++i) {
        const InletParams &p = a.inlets[i], &q = b.inlets[i];
        CHECK(p.name == q.name);
        CHECK(p.region_lo == q.region_lo);
        CHECK(p.region_hi == q.region_hi);
        CHECK(p.rate == q.rate);
        CHECK(p.count == q.count);
        CHECK(p.t_start == q.t_start);
        CHECK(p.t_stop == q.t_stop);
        CHECK(p.velocity == q.velocity);
        CHECK(p.group == q.group);
    }
}

std::filesystem::path source_dir() {
    // the repository, from CMake (__FILE__ can be relative to the build folder, e.g. under ccache's base_dir)
    return std::filesystem::path(PB_SOURCE_DIR);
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
                                               "pile",           "bounce",      "silo",            "hopper",
                                               "incline",        "vibrated-bed", "conveyor",       "couette",
                                               "simple-shear",   "sediment",    "taylor-green",   "settling-cells",
                                               "channel",        "shear-flow",  "eos",            "brazil-nut",
                                               "bidisperse"};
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
        {"[particles]\ncount = 0", "particles.count", "count >= 1, [[particle]] entries, or an [[inlet]]"},
        {"[particles]\ncount = -1", "particles.count", "count >= 0"},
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

// ---- boundaries: sides, obstacles, outlets, inlets ----

TEST_CASE("boundary keys parse to what they say") {
    const Scene s = parse_scene(R"(
[box]
width = 1.0
height = 0.6
[box.left]
kind = "periodic"
[box.right]
kind = "periodic"
[box.floor]
restitution = 0.3
friction = 0.1
surface_speed = 0.25
amplitude = 0.002
frequency = 30
[box.ceiling]
kind = "open"

[[wall]]
a = [0.1, 0.5]
b = [0.35, 0.3]
thickness = 0.01
restitution = 0.6
friction = 0.2
velocity = [0.01, 0.0]
surface_speed = 0.05
amplitude = [0.001, 0.002]
frequency = 2
[[wall]]
kind = "polyline"
points = [[0.5, 0.1], [0.6, 0.2], [0.7, 0.1]]
[[wall]]
kind = "polygon"
points = [[0.8, 0.3], [0.9, 0.3], [0.85, 0.4]]

[[outlet]]
a = [0.4, 0.0]
b = [0.5, 0.0]
reinsert = "top"

[[inlet]]
name = "top"
region = [0.0, 0.5, 1.0, 0.6]
rate = 200
count = 50
t_start = 1.5
t_stop = 9
velocity = [0.0, -0.5]
)", "b.toml");
    CHECK(s.box.left.kind == SideKind::Periodic);
    CHECK(s.box.right.kind == SideKind::Periodic);
    CHECK(s.box.floor.kind == SideKind::Wall);
    CHECK(s.box.ceiling.kind == SideKind::Open);
    CHECK(s.box.floor.restitution == 0.3);
    CHECK(s.box.floor.friction == 0.1);
    CHECK(s.box.floor.surface_speed == 0.25);
    CHECK(s.box.floor.amplitude == 0.002);
    CHECK(s.box.floor.frequency == 30.0);
    // unset in the struct; resolved through the accessors
    CHECK_FALSE(s.box.left.restitution.has_value());
    CHECK_FALSE(s.box.left.friction.has_value());
    CHECK(s.restitution_of(s.box.left) == s.collision.wall_restitution);
    CHECK(s.friction_of(s.box.ceiling) == s.collision.wall_friction);
    CHECK(&s.box.side(2) == &s.box.floor);
    CHECK(s.box.periodic_axis(0));
    CHECK_FALSE(s.box.periodic_axis(1));

    REQUIRE(s.walls.size() == 3);
    const WallParams& w = s.walls[0];
    CHECK(w.kind == WallShape::Segment);
    REQUIRE(w.points.size() == 2);
    CHECK(w.points[0] == Vec2(0.1, 0.5));
    CHECK(w.points[1] == Vec2(0.35, 0.3));
    CHECK(w.thickness == 0.01);
    CHECK(w.restitution == 0.6);
    CHECK(w.friction == 0.2);
    CHECK(w.velocity == Vec2(0.01, 0.0));
    CHECK(w.surface_speed == 0.05);
    CHECK(w.amplitude == Vec2(0.001, 0.002));
    CHECK(w.frequency == 2.0);
    CHECK(s.walls[1].kind == WallShape::Polyline);
    CHECK(s.walls[1].points.size() == 3);
    CHECK(s.walls[2].kind == WallShape::Polygon);
    CHECK(s.walls[2].points[2] == Vec2(0.85, 0.4));
    CHECK_FALSE(s.walls[1].restitution.has_value());

    REQUIRE(s.outlets.size() == 1);
    CHECK(s.outlets[0].a == Vec2(0.4, 0.0));
    CHECK(s.outlets[0].b == Vec2(0.5, 0.0));
    CHECK(s.outlets[0].reinsert == "top");
    REQUIRE(s.inlets.size() == 1);
    const InletParams& in = s.inlets[0];
    CHECK(in.name == "top");
    CHECK(in.region_lo == Vec2(0.0, 0.5));
    CHECK(in.region_hi == Vec2(1.0, 0.6));
    CHECK(in.rate == 200.0);
    CHECK(in.count == 50);
    CHECK(in.t_start == 1.5);
    CHECK(in.t_stop == 9.0);
    CHECK(in.velocity == Vec2(0.0, -0.5));
    CHECK(in.group.empty());

    // the defaults of an empty file
    const Scene d = parse_scene("", "d.toml");
    CHECK(d.walls.empty());
    CHECK(d.outlets.empty());
    CHECK(d.inlets.empty());
    for (int i = 0; i < BoxParams::kSides; ++i) CHECK(d.box.side(i).kind == SideKind::Wall);
}

TEST_CASE("box.boundary sets every side's kind unless the side says otherwise") {
    auto kinds = [](const Scene& s) {
        std::string out;
        for (int i = 0; i < BoxParams::kSides; ++i) out += to_string(s.box.side(i).kind) + std::string(" ");
        return out;
    };
    CHECK(kinds(parse_scene("", "t.toml")) == "wall wall wall wall ");
    CHECK(kinds(parse_scene("[box]\nboundary = \"periodic\"\n", "t.toml")) == "periodic periodic periodic periodic ");
    // lees-edwards: periodic all round, the floor and ceiling being the sheared images
    const Scene sheared = parse_scene("[box]\nboundary = \"lees-edwards\"\nshear_rate = 2.0\n", "t.toml");
    CHECK(kinds(sheared) == "periodic periodic periodic periodic ");
    CHECK(sheared.box.shear_rate == 2.0);
    // ... images that move less than a radius per step
    CHECK_THROWS_WITH_AS(parse_scene("[box]\nboundary = \"lees-edwards\"\nshear_rate = 1e6\n", "t.toml"),
                         doctest::Contains("t.toml:3: box.shear_rate = 1e6 moves the sheared images 80 m per step, "
                                           "more than the smallest radius (0.02 m): accepted |shear_rate| height dt <= radius"),
                         SceneError);
    // ... with no floor to fall on, no inlets, and Crowe contacts
    CHECK_THROWS_WITH_AS(parse_scene("[box]\nboundary = \"lees-edwards\"\n[forces]\ngravity = [0, -9.81]\n", "t.toml"),
                         doctest::Contains("t.toml:4: forces.gravity = [0, -9.81] with box.boundary = \"lees-edwards\": "
                                           "a sheared periodic box has no floor: accepted gravity = [0, 0]"),
                         SceneError);
    CHECK_THROWS_WITH_AS(parse_scene("[box]\nboundary = \"lees-edwards\"\n[collision]\nmodel = \"report-original\"\n",
                                     "t.toml"),
                         doctest::Contains("t.toml:4: collision.model = \"report-original\" with box.boundary = "
                                           "\"lees-edwards\": accepted model = \"crowe\""),
                         SceneError);
    CHECK_THROWS_WITH_AS(parse_scene("[box]\nboundary = \"lees-edwards\"\n[[inlet]]\nregion = [0.1, 0.1, 0.5, 0.5]\n",
                                     "t.toml"),
                         doctest::Contains("t.toml:4: [[inlet]] with box.boundary = \"lees-edwards\""), SceneError);
    // a chute: periodic along x, a floor and an open top
    const std::string chute = "[box]\nboundary = \"periodic\"\n[box.floor]\nkind = \"wall\"\n[box.ceiling]\nkind = \"open\"\n";
    CHECK(kinds(parse_scene(chute, "t.toml")) == "periodic periodic wall open ");
    // a --set of the boundary sets every side again; a --set of a side beats it
    CHECK(kinds(parse_scene(chute, "t.toml", {"box.boundary=walls"})) == "wall wall wall wall ");
    CHECK(kinds(parse_scene(chute, "t.toml", {"box.boundary=walls", "box.ceiling.kind=open"})) ==
          "wall wall wall open ");
    // code: set_boundary does what a file does
    Scene s;
    s.box.set_boundary(Boundary::Periodic);
    CHECK(kinds(s) == "periodic periodic periodic periodic ");
    CHECK_NOTHROW(validate_scene(s));
}

TEST_CASE("--set works on side keys and on the new arrays") {
    Scene s = parse_scene("", "t.toml", {"box.floor.amplitude=0.001", "box.floor.frequency=30"});
    CHECK(s.box.floor.amplitude == 0.001);
    CHECK(s.box.floor.frequency == 30.0);
    // into a table the file has
    s = parse_scene("[box.floor]\namplitude = 0.5\n", "t.toml", {"box.floor.amplitude=0.001", "box.floor.restitution=0.2"});
    CHECK(s.box.floor.amplitude == 0.001);
    CHECK(s.box.floor.restitution == 0.2);
    s = parse_scene("", "t.toml", {"box.left.kind=periodic", "box.right.kind=periodic", "box.ceiling.kind=open"});
    CHECK(s.box.left.kind == SideKind::Periodic);
    CHECK(s.box.ceiling.kind == SideKind::Open);
    s = parse_scene("", "t.toml", {"box.boundary=lees-edwards", "box.shear_rate=1.5"});
    CHECK(s.box.boundary == Boundary::LeesEdwards);
    CHECK(s.box.shear_rate == 1.5);
    CHECK(s.box.floor.kind == SideKind::Periodic);
    s = parse_scene("", "t.toml",
                    {"wall=[{a = [0.1, 0.1], b = [0.3, 0.2]}]", "outlet=[{a = [0.3, 0.0], b = [0.5, 0.0]}]",
                     "inlet=[{name = \"in\", region = [0.1, 0.6, 0.7, 0.8], rate = 10}]"});
    REQUIRE(s.walls.size() == 1);
    CHECK(s.walls[0].points[1] == Vec2(0.3, 0.2));
    REQUIRE(s.outlets.size() == 1);
    REQUIRE(s.inlets.size() == 1);
    CHECK(s.inlets[0].rate == 10.0);

    std::string m = error_of("", {"box.floor.amplitude=-1"});
    CHECK(m == "--set box.floor.amplitude=-1: box.floor.amplitude = -1 is out of range: accepted amplitude >= 0");
    m = error_of("", {"box.floor.kind=sticky"});
    CHECK(m == "--set box.floor.kind=sticky: box.floor.kind = \"sticky\" is not accepted: accepted wall | open | periodic");
    m = error_of("", {"box.flor.kind=open"});
    CHECK_HAS(m, "unknown table 'box.flor' (did you mean 'box.floor'?)");
}

TEST_CASE("unknown keys in the boundary tables are suggested") {
    std::string m = error_of("[box.floor]\namplitud = 0.1\n");
    CHECK(m == "test.toml:2: unknown key 'box.floor.amplitud' (did you mean 'box.floor.amplitude'?)");
    m = error_of("[box.flor]\namplitude = 0.1\n");
    CHECK(m == "test.toml:1: unknown table 'box.flor' (did you mean 'box.floor'?)");
    m = error_of("[box.floor]\nzzzzzzzzzz = 0.1\n");
    CHECK_HAS(m, "unknown key 'box.floor.zzzzzzzzzz': accepted keys in [box.floor]: kind, restitution, friction,");
    m = error_of("[box]\nzzzzzzzzzz = 0.1\n");
    CHECK_HAS(m, "accepted keys in [box]: width, height, boundary, wall_model, shear_rate, and the tables [box.left], "
                 "[box.right], [box.floor], [box.ceiling]");
    m = error_of("[[wall]]\na = [0.1, 0.1]\nb = [0.2, 0.2]\nthikness = 0.01\n");
    CHECK(m == "test.toml:4: unknown key 'thikness' in [[wall]] #1 (did you mean 'thickness'?)");
    m = error_of("[[outlet]]\na = [0.1, 0.0]\nb = [0.2, 0.0]\nzzzzzzzz = 1\n");
    CHECK(m == "test.toml:4: unknown key 'zzzzzzzz' in [[outlet]] #1: accepted a, b, reinsert");
    m = error_of("[[inlet]]\nregion = [0.1, 0.1, 0.5, 0.5]\n[[inlet]]\nrat = 2\n");
    CHECK(m == "test.toml:4: unknown key 'rat' in [[inlet]] #2 (did you mean 'rate'?)");
    m = error_of("[[wal]]\na = [0.1, 0.1]\n");
    CHECK_HAS(m, "unknown table 'wal' (did you mean 'wall'?)");
    m = error_of("[wall]\na = [0.1, 0.1]\n");
    CHECK_HAS(m, "'wall' must be an array of tables ([[wall]] entries), got a table");
}

TEST_CASE("boundary values of the wrong type are rejected") {
    std::string m = error_of("[[wall]]\nkind = \"polygon\"\npoints = [[0.1, 0.1], [0.2]]\n");
    CHECK(m == "test.toml:3: [[wall]] #1 points must be an array of points [[x, y], ...]: point 2 is an array of 1 element");
    m = error_of("[[wall]]\nkind = \"polygon\"\npoints = [0.1, 0.1]\n");
    CHECK_HAS(m, "test.toml:3: [[wall]] #1 points must be an array of points [[x, y], ...]: point 1 is a float 0.1");
    m = error_of("[[inlet]]\nregion = [0.1, 0.1, 0.5]\n");
    CHECK(m == "test.toml:2: [[inlet]] #1 region must be an array of 4 numbers [x0, y0, x1, y1], got an array of 3 elements");
    m = error_of("[[wall]]\nkind = \"circle\"\n");
    CHECK(m == "test.toml:2: [[wall]] #1 kind = \"circle\" is not accepted: accepted segment | polyline | polygon");
    m = error_of("[[inlet]]\nregion = [0.1, 0.1, 0.5, 0.5]\ncount = 2.5\n");
    CHECK(m == "test.toml:3: [[inlet]] #1 count must be an integer, got a float 2.5");
    m = error_of("[[outlet]]\na = [0.1, 0.0]\nb = [0.2, 0.0]\nreinsert = 3\n");
    CHECK(m == "test.toml:4: [[outlet]] #1 reinsert must be a string, got an integer 3");
    m = error_of("[box.floor]\nkind = 1\n");
    CHECK_HAS(m, "test.toml:2: box.floor.kind must be a string, got an integer 1: accepted wall | open | periodic");
    // a segment takes a and b; polylines and polygons take points
    m = error_of("[[wall]]\npoints = [[0.1, 0.1], [0.2, 0.2]]\n");
    CHECK_HAS(m, "test.toml:2: [[wall]] #1 is a segment and takes a and b, not points");
    m = error_of("[[wall]]\nkind = \"polyline\"\na = [0.1, 0.1]\n");
    CHECK_HAS(m, "test.toml:3: [[wall]] #1 is a polyline and takes points, not a");
    m = error_of("[[wall]]\na = [0.1, 0.1]\n");
    CHECK_HAS(m, "test.toml:1: [[wall]] #1 is a segment and needs both a and b");
}

TEST_CASE("invalid boundaries are rejected with the key and what is accepted") {
    struct Case {
        const char* text;
        const char* message;  // the whole message, or its start
    };
    const Case cases[] = {
        // obstacles
        {"[[wall]]\na = [0.1, 0.1]\nb = [0.9, 0.1]\n",
         "test.toml:3: [[wall]] #1 b = [0.9, 0.1] is outside the box (0.8 m x 0.8 m): accepted thickness <= x <= "
         "box.width - thickness and likewise y"},
        {"[[wall]]\na = [0.005, 0.1]\nb = [0.2, 0.1]\nthickness = 0.01\n",
         "test.toml:2: [[wall]] #1 a = [0.005, 0.1] with thickness 0.01 is outside the box"},
        {"[[wall]]\nkind = \"polygon\"\npoints = [[0.1, 0.1], [0.3, 0.1], [0.3, 0.9]]\n",
         "test.toml:3: [[wall]] #1 points[3] = [0.3, 0.9] is outside the box"},
        {"[[wall]]\nkind = \"polygon\"\npoints = [[0.1, 0.1], [0.3, 0.3], [0.3, 0.1], [0.1, 0.3]]\n",
         "test.toml:3: [[wall]] #1 points: the polygon crosses itself (edge [0.1, 0.1]-[0.3, 0.3] crosses edge "
         "[0.3, 0.1]-[0.1, 0.3]): accepted a simple polygon"},
        {"[[wall]]\nkind = \"polygon\"\npoints = [[0.1, 0.1], [0.3, 0.3]]\n",
         "test.toml:3: [[wall]] #1 points: a polygon needs at least 3 points, got 2"},
        {"[[wall]]\nkind = \"polyline\"\npoints = [[0.1, 0.1]]\n",
         "test.toml:3: [[wall]] #1 points: a polyline needs at least 2 points, got 1"},
        {"[[wall]]\nkind = \"polyline\"\n", "test.toml:1: [[wall]] #1 points: a polyline needs at least 2 points, got 0"},
        {"[[wall]]\nkind = \"polyline\"\npoints = [[0.1, 0.1], [0.2, 0.1], [0.2, 0.1]]\n",
         "test.toml:3: [[wall]] #1 points[2] and points[3] are both [0.2, 0.1]: an edge of zero length"},
        {"[[wall]]\na = [0.1, 0.1]\nb = [0.1, 0.1]\n",
         "test.toml:3: [[wall]] #1 a = b = [0.1, 0.1]: a segment of zero length; accepted a != b"},
        {"[[wall]]\na = [0.1, 0.1]\nb = [0.2, 0.1]\nthickness = -0.01\n",
         "test.toml:4: [[wall]] #1 thickness = -0.01 is out of range: accepted thickness >= 0"},
        {"[[wall]]\na = [0.1, 0.1]\nb = [0.2, 0.1]\nrestitution = 1.5\n",
         "test.toml:4: [[wall]] #1 restitution = 1.5 is out of range: accepted 0 <= e_w <= 1"},
        {"[[wall]]\na = [0.1, 0.1]\nb = [0.2, 0.1]\nfriction = -0.5\n",
         "test.toml:4: [[wall]] #1 friction = -0.5 is out of range: accepted f_w >= 0"},
        {"[[wall]]\na = [0.1, 0.1]\nb = [0.2, 0.1]\nfrequency = -1\n",
         "test.toml:4: [[wall]] #1 frequency = -1 is out of range: accepted frequency >= 0"},
        // sides
        {"[box.floor]\nrestitution = 1.5\n",
         "test.toml:2: box.floor.restitution = 1.5 is out of range: accepted 0 <= e_w <= 1"},
        {"[box.ceiling]\nfriction = -1\n", "test.toml:2: box.ceiling.friction = -1 is out of range: accepted f_w >= 0"},
        {"[box.floor]\namplitude = -0.001\n",
         "test.toml:2: box.floor.amplitude = -0.001 is out of range: accepted amplitude >= 0"},
        {"[box.left]\nfrequency = -2\n", "test.toml:2: box.left.frequency = -2 is out of range: accepted frequency >= 0"},
        {"[box.left]\nkind = \"periodic\"\n",
         "test.toml:2: box.left.kind = \"periodic\" but box.right.kind = \"wall\": accepted periodic on both left and "
         "right, or on neither"},
        {"[box]\nboundary = \"periodic\"\n[box.ceiling]\nkind = \"wall\"\n",
         "test.toml:4: box.floor.kind = \"periodic\" but box.ceiling.kind = \"wall\""},
        {"[box]\nshear_rate = 1.0\n",
         "test.toml:2: box.shear_rate = 1 needs box.boundary = \"lees-edwards\" (it is \"walls\")"},
        {"[box]\nboundary = \"lees-edwards\"\n[integrator]\nmethod = \"event-driven\"\n",
         "test.toml:2: box.boundary = \"lees-edwards\" cannot be stepped event-driven"},
        {"[box]\nboundary = \"lees-edwards\"\n[box.floor]\nkind = \"wall\"\n",
         "test.toml:4: box.floor.kind = \"wall\" with box.boundary = \"lees-edwards\": the four sides are periodic"},
        // motion under event-driven stepping
        {"[integrator]\nmethod = \"event-driven\"\n[box.floor]\namplitude = 0.001\nfrequency = 20\n",
         "test.toml:4: box.floor.amplitude = 0.001 moves the floor but integrator.method = \"event-driven\": the "
         "event-driven stepper predicts only static walls exactly; use a time-stepped integrator"},
        {"[integrator]\nmethod = \"event-driven\"\n[box.floor]\nsurface_speed = 0.1\n",
         "test.toml:4: box.floor.surface_speed = 0.1 moves the floor but integrator.method = \"event-driven\""},
        {"[integrator]\nmethod = \"event-driven\"\n[[wall]]\na = [0.1, 0.1]\nb = [0.2, 0.1]\nvelocity = [0.1, 0]\n",
         "test.toml:6: [[wall]] #1 velocity moves the wall but integrator.method = \"event-driven\": the event-driven "
         "stepper predicts only static walls exactly; use a time-stepped integrator"},
        {"[integrator]\nmethod = \"event-driven\"\n[[wall]]\na = [0.1, 0.1]\nb = [0.2, 0.1]\nsurface_speed = 1\n",
         "test.toml:6: [[wall]] #1 surface_speed moves the wall"},
        {"[integrator]\nmethod = \"event-driven\"\n[[wall]]\na = [0.1, 0.1]\nb = [0.2, 0.1]\namplitude = [0, 0.01]\n",
         "test.toml:6: [[wall]] #1 amplitude moves the wall"},
        // outlets
        {"[[outlet]]\na = [0.3, 0.0]\nb = [0.3, 0.0]\n",
         "test.toml:3: [[outlet]] #1 a = b = [0.3, 0]: an outlet of zero length; accepted a != b"},
        {"[[outlet]]\na = [0.3, 0.0]\nb = [0.3, -0.1]\n",
         "test.toml:3: [[outlet]] #1 b = [0.3, -0.1] is outside the box (0.8 m x 0.8 m)"},
        {"[[outlet]]\na = [0.3, 0.0]\nb = [0.4, 0.0]\nreinsert = \"top\"\n",
         "test.toml:4: [[outlet]] #1 reinsert = \"top\" names no [[inlet]]: accepted \"\" (there are no named inlets)"},
        {"[[outlet]]\na = [0.3, 0.0]\nb = [0.4, 0.0]\nreinsert = \"tpo\"\n[[inlet]]\nname = \"top\"\n"
         "region = [0.0, 0.6, 0.8, 0.8]\n",
         "test.toml:4: [[outlet]] #1 reinsert = \"tpo\" names no [[inlet]]: accepted \"\" or \"top\""},
        // inlets
        {"[[inlet]]\nregion = [0.0, 0.7, 0.8, 0.9]\n",
         "test.toml:2: [[inlet]] #1 region = [0, 0.7, 0.8, 0.9] is not inside the box (0.8 m x 0.8 m): accepted "
         "0 <= x0 < x1 <= box.width and 0 <= y0 < y1 <= box.height"},
        {"[[inlet]]\nregion = [0.5, 0.1, 0.5, 0.3]\n",
         "test.toml:2: [[inlet]] #1 region = [0.5, 0.1, 0.5, 0.3] has x1 <= x0: accepted x0 < x1 and y0 < y1"},
        {"[[inlet]]\nregion = [0.1, 0.3, 0.5, 0.2]\n",
         "test.toml:2: [[inlet]] #1 region = [0.1, 0.3, 0.5, 0.2] has y1 <= y0"},
        {"[[inlet]]\nregion = [0.1, 0.1, 0.5, 0.13]\n",
         "test.toml:2: [[inlet]] #1 region = [0.1, 0.1, 0.5, 0.13] is too small for one particle of radius 0.02 m "
         "(particles.radius): accepted x1 - x0 >= 2 r and y1 - y0 >= 2 r"},
        {"[particles]\nradius_min = 0.01\nradius_max = 0.03\n[[inlet]]\nregion = [0.1, 0.1, 0.5, 0.15]\n",
         "test.toml:5: [[inlet]] #1 region = [0.1, 0.1, 0.5, 0.15] is too small for one particle of radius 0.03 m "
         "(particles.radius_max)"},
        {"[[inlet]]\nregion = [0.1, 0.1, 0.5, 0.5]\nrate = -1\n",
         "test.toml:3: [[inlet]] #1 rate = -1 is out of range: accepted rate >= 0"},
        {"[[inlet]]\nregion = [0.1, 0.1, 0.5, 0.5]\ncount = -1\n",
         "test.toml:3: [[inlet]] #1 count = -1 is out of range: accepted count >= 0"},
        {"[[inlet]]\nregion = [0.1, 0.1, 0.5, 0.5]\nt_start = 5\nt_stop = 2\n",
         "test.toml:4: [[inlet]] #1 t_stop = 2 is before t_start = 5: accepted t_stop >= t_start"},
        {"[[inlet]]\nname = \"a\"\nregion = [0.1, 0.1, 0.5, 0.5]\n[[inlet]]\nname = \"a\"\nregion = [0.1, 0.5, 0.5, 0.7]\n",
         "test.toml:5: [[inlet]] #2 name = \"a\" is also [[inlet]] #1's: accepted unique names"},
        {"[[inlet]]\nregion = [0.1, 0.1, 0.5, 0.5]\ngroup = \"large\"\n",
         "test.toml:3: [[inlet]] #1 group = \"large\" names no [[group]]: accepted \"\" | \"particles\""},
    };
    for (const auto& c : cases) {
        CAPTURE(c.text);
        const std::string m = error_of(c.text);
        CHECK_MESSAGE(m.rfind(c.message, 0) == 0, "'" << m << "' does not start with '" << c.message << "'");
    }
    // the same scenes are fine once the offending value is gone
    CHECK_NOTHROW(parse_scene("[[wall]]\nkind = \"polygon\"\npoints = [[0.1, 0.1], [0.3, 0.1], [0.3, 0.3], [0.1, 0.3]]\n",
                              "t.toml"));
    CHECK_NOTHROW(parse_scene("[[inlet]]\nregion = [0.1, 0.1, 0.5, 0.14]\n", "t.toml"));  // exactly 2 r
    CHECK_NOTHROW(parse_scene("[integrator]\nmethod = \"event-driven\"\n[box.floor]\nrestitution = 0.5\n[[wall]]\n"
                              "a = [0.1, 0.1]\nb = [0.2, 0.1]\n",
                              "t.toml"));
    // a --set of the box is blamed for an obstacle that no longer fits
    const std::string m = error_of("[[wall]]\na = [0.1, 0.1]\nb = [0.7, 0.1]\n", {"box.width=0.5"});
    CHECK_HAS(m, "--set box.width=0.5: [[wall]] #1 b = [0.7, 0.1] is outside the box (0.5 m x 0.8 m)");
}

TEST_CASE("the polygon test finds crossings of non-adjacent edges only") {
    auto polygon = [](const std::string& points) {
        return "[[wall]]\nkind = \"polygon\"\npoints = " + points + "\n";
    };
    // convex and concave simple polygons are fine, as is a shared vertex of adjacent edges
    CHECK_NOTHROW(parse_scene(polygon("[[0.1, 0.1], [0.5, 0.1], [0.3, 0.2], [0.5, 0.4], [0.1, 0.4]]"), "t.toml"));
    CHECK_NOTHROW(parse_scene(polygon("[[0.1, 0.1], [0.5, 0.1], [0.3, 0.4]]"), "t.toml"));
    // the third edge crossing the first; the closing edge crossing the second
    std::string m = error_of(polygon("[[0.1, 0.1], [0.5, 0.1], [0.5, 0.5], [0.3, 0.05]]"));
    CHECK_HAS(m, "edge [0.1, 0.1]-[0.5, 0.1] crosses edge [0.5, 0.5]-[0.3, 0.05]");
    m = error_of(polygon("[[0.1, 0.1], [0.5, 0.1], [0.5, 0.5], [0.6, 0.3]]"));
    CHECK_HAS(m, "edge [0.5, 0.1]-[0.5, 0.5] crosses edge [0.6, 0.3]-[0.1, 0.1]");
    // a star drawn in one stroke (pentagram)
    m = error_of(polygon("[[0.4, 0.7], [0.58, 0.15], [0.12, 0.5], [0.68, 0.5], [0.22, 0.15]]"));
    CHECK_HAS(m, "crosses itself");
    // the same outline as a polyline may cross itself (a chain of baffles)
    CHECK_NOTHROW(parse_scene("[[wall]]\nkind = \"polyline\"\npoints = [[0.1, 0.1], [0.5, 0.1], [0.5, 0.5], [0.3, 0.05]]\n",
                              "t.toml"));
}

TEST_CASE("scene_to_toml round-trips every boundary field") {
    // every new field away from its default (an inlet's group has no other
    // accepted value yet)
    const char* const texts[] = {
        R"(
[box]
width = 1.2
height = 0.7
[box.left]
restitution = 0.11
friction = 0.12
surface_speed = 0.13
amplitude = 0.014
frequency = 15
[box.right]
restitution = 0.21
friction = 0.22
surface_speed = -0.23
amplitude = 0.024
frequency = 25
[box.floor]
restitution = 0.31
friction = 0.32
surface_speed = 0.33
amplitude = 0.034
frequency = 35
[box.ceiling]
restitution = 0.41
friction = 0.42
surface_speed = 0.43
amplitude = 0.044
frequency = 45
)",
        R"(
[box]
width = 1.2
height = 0.7
[box.left]
kind = "periodic"
[box.right]
kind = "periodic"
[box.floor]
kind = "open"
[collision]
wall_restitution = 0.61
wall_friction = 0.62
[[wall]]
a = [0.1, 0.5]
b = [0.35, 0.3]
thickness = 0.0123
restitution = 0.3
friction = 0.7
velocity = [0.01, -0.02]
surface_speed = 0.05
amplitude = [0.001, -0.002]
frequency = 2.5
[[wall]]
kind = "polyline"
points = [[0.5, 0.1], [0.6, 0.2], [0.7, 0.1], [0.8, 0.25]]
[[wall]]
kind = "polygon"
points = [[0.9, 0.3], [1.0, 0.3], [0.95, 0.4]]
thickness = 0.001
[[outlet]]
a = [0.4, 0.0]
b = [0.5, 0.0]
reinsert = "top"
[[outlet]]
a = [1.2, 0.1]
b = [1.2, 0.3]
[[inlet]]
name = "top"
region = [0.0, 0.5, 1.2, 0.7]
rate = 123.5
count = 77
t_start = 0.25
t_stop = 8.75
velocity = [0.1, -0.5]
[[inlet]]
name = "side"
region = [0.1, 0.1, 0.3, 0.3]
)"};
    for (const char* text : texts) {
        const Scene s = parse_scene(text, "rt.toml");
        const std::string toml = scene_to_toml(s);
        CAPTURE(toml);
        const Scene again = parse_scene(toml, "rt.toml");
        check_same(again, s);
        CHECK(scene_to_toml(again) == toml);
    }
    // an unset side restitution is written resolved
    const Scene s = parse_scene(texts[1], "rt.toml");
    const std::string toml = scene_to_toml(s);
    CHECK_HAS(toml, "\n[box.ceiling]\nkind = \"wall\"\nrestitution = 0.61\nfriction = 0.62\n");
    CHECK_HAS(toml, "\n[[wall]]\nkind = \"polyline\"\npoints = [[0.5, 0.1], [0.6, 0.2], [0.7, 0.1], [0.8, 0.25]]\n"
                    "thickness = 0.0\nrestitution = 0.61\n");
    CHECK_HAS(toml, "\n[[wall]]\nkind = \"segment\"\na = [0.1, 0.5]\nb = [0.35, 0.3]\n");
    CHECK_HAS(toml, "\n[[inlet]]\nname = \"side\"\nregion = [0.1, 0.1, 0.3, 0.3]\nrate = 0.0\ncount = 0\n"
                    "t_start = 0.0\nt_stop = 1e300\n");
    CHECK_HAS(toml, "\n[[outlet]]\na = [1.2, 0.1]\nb = [1.2, 0.3]\nreinsert = \"\"\n");
}

TEST_CASE("scene_to_json has the boundaries") {
    const Scene s = parse_scene(R"(
[box.floor]
amplitude = 0.002
[[wall]]
kind = "polygon"
points = [[0.1, 0.1], [0.3, 0.1], [0.2, 0.3]]
[[outlet]]
a = [0.3, 0.0]
b = [0.4, 0.0]
[[inlet]]
name = "in"
region = [0.1, 0.6, 0.7, 0.8]
)", "j.toml");
    const std::string json = scene_to_json(s);
    CHECK_HAS(json, "\"shear_rate\": 0.0,\n    \"left\": {\n      \"kind\": \"wall\",\n      \"restitution\": 0.8,");
    CHECK_HAS(json, "\"floor\": {\n      \"kind\": \"wall\",\n      \"restitution\": 0.8,\n      \"friction\": 0.5,\n"
                    "      \"surface_speed\": 0.0,\n      \"amplitude\": 0.002,");
    CHECK_HAS(json, "\"wall\": [\n    {\"kind\": \"polygon\", \"points\": [[0.1, 0.1], [0.3, 0.1], [0.2, 0.3]], "
                    "\"thickness\": 0.0, \"restitution\": 0.8, \"friction\": 0.5,");
    CHECK_HAS(json, "\"outlet\": [\n    {\"a\": [0.3, 0.0], \"b\": [0.4, 0.0], \"reinsert\": \"\"}\n  ]");
    CHECK_HAS(json, "\"inlet\": [\n    {\"name\": \"in\", \"region\": [0.1, 0.6, 0.7, 0.8], \"rate\": 0.0, \"count\": 0,");
    CHECK(json.find("\"box\": {") < json.find("\"floor\": {"));
    CHECK(json.find("\"floor\": {") < json.find("\"particles\": {"));
    // none: empty arrays
    const std::string plain = scene_to_json(parse_scene("", "p.toml"));
    CHECK_HAS(plain, "\"wall\": [],\n  \"outlet\": [],\n  \"inlet\": []\n}");
}

TEST_CASE("validate_scene checks boundaries built in code") {
    Scene s;
    s.walls.push_back({});
    s.walls[0].points = {Vec2(0.1, 0.1), Vec2(0.2, 0.2)};
    CHECK_NOTHROW(validate_scene(s));
    s.walls[0].kind = WallShape::Polygon;
    CHECK_THROWS_WITH_AS(validate_scene(s), "[[wall]] #1 points: a polygon needs at least 3 points, got 2", SceneError);
    s.walls[0].kind = WallShape::Segment;
    s.walls[0].restitution = -0.1;
    CHECK_THROWS_WITH_AS(validate_scene(s), "[[wall]] #1 restitution = -0.1 is out of range: accepted 0 <= e_w <= 1",
                         SceneError);
    s.walls[0].restitution.reset();
    s.walls[0].points[1] = Vec2(0.2, std::nan(""));
    CHECK_THROWS_WITH_AS(validate_scene(s), doctest::Contains("[[wall]] #1 b = [0.2, nan] is not accepted"), SceneError);
    s.walls.clear();
    // Lees-Edwards set in code needs the sides too: set_boundary does that
    s.box.boundary = Boundary::LeesEdwards;
    CHECK_THROWS_WITH_AS(validate_scene(s), doctest::Contains("box.left.kind = \"wall\" with box.boundary = \"lees-edwards\""),
                         SceneError);
    s.box.set_boundary(Boundary::LeesEdwards);
    s.box.shear_rate = 1.0;
    CHECK_NOTHROW(validate_scene(s));
    s.box.set_boundary(Boundary::Walls);
    s.box.shear_rate = 0.0;
    CHECK_NOTHROW(validate_scene(s));
    s.inlets.push_back({});
    CHECK_THROWS_WITH_AS(validate_scene(s), doctest::Contains("[[inlet]] #1 region = [0, 0, 0, 0] has x1 <= x0"),
                         SceneError);
}

TEST_CASE("the README's boundary example is a valid scene") {
    const std::string readme = read_text(source_dir() / "assets/scenes/README.md");
    const auto section = readme.find("## Boundaries");
    REQUIRE(section != std::string::npos);
    const auto begin = readme.find("```toml\n", section);
    REQUIRE(begin != std::string::npos);
    const auto end = readme.find("```", begin + 8);
    const Scene s = parse_scene(readme.substr(begin + 8, end - begin - 8), "README.md");
    CHECK(s.walls.size() == 2);
    CHECK(s.outlets.size() == 1);
    REQUIRE(s.inlets.size() == 1);
    CHECK(s.outlets[0].reinsert == s.inlets[0].name);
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
