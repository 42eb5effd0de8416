#include "scene_file.hpp"

#include "builtin_scenes.hpp"
#include "format.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <variant>

namespace pb {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;
// Densest packing of equal disks in the plane (hexagonal): pi / (2 sqrt 3).
constexpr double kMaxAreaFraction = 0.9069;

// ---------------------------------------------------------------------------
// numbers and strings: format.hpp

std::string quote(const std::string& s) { return quoted_string(s); }

}  // namespace

namespace {

std::string join(const std::vector<std::string>& items, const char* sep) {
    std::string out;
    for (const auto& item : items) {
        if (!out.empty()) out += sep;
        out += item;
    }
    return out;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

std::string leaf_of(const std::string& key) {
    const auto dot = key.rfind('.');
    return dot == std::string::npos ? key : key.substr(dot + 1);
}

// The candidate nearest to `name`, if it is near enough to be a typo. A
// candidate whose last component equals name's counts as near (a key written
// in the wrong table).
std::string nearest(const std::string& name, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t best_distance = std::numeric_limits<std::size_t>::max();
    for (const auto& c : candidates) {
        std::size_t d = edit_distance(name, c);
        if (leaf_of(c) == leaf_of(name)) d = std::min<std::size_t>(d, 1);
        if (d < best_distance) {
            best_distance = d;
            best = c;
        }
    }
    const std::size_t limit = std::max<std::size_t>(2, name.size() / 3);
    return best_distance <= limit ? best : std::string();
}

[[noreturn]] void fail(const std::string& where, const std::string& what) {
    throw SceneError(where.empty() ? what : where + ": " + what);
}

// ---------------------------------------------------------------------------
// the key table

enum class Kind { Float, Integer, Boolean, String, Choice, Vector };
using Value = std::variant<double, std::int64_t, bool, std::string, Vec2>;

std::string show(const Value& v) {
    struct {
        std::string operator()(double x) const { return format_number(x); }
        std::string operator()(std::int64_t x) const { return std::to_string(x); }
        std::string operator()(bool x) const { return x ? "true" : "false"; }
        std::string operator()(const std::string& x) const { return quote(x); }
        std::string operator()(const Vec2& x) const {
            return "[" + format_number(x.x()) + ", " + format_number(x.y()) + "]";
        }
    } visitor;
    return std::visit(visitor, v);
}

// An interval of accepted numbers; `symbol` names the quantity in messages.
struct Range {
    const char* symbol = nullptr;
    double lo = -kInf;
    double hi = kInf;
    bool lo_open = false;
    bool hi_open = false;

    bool contains(double x) const {
        if (std::isnan(x)) return false;
        if (lo_open ? !(x > lo) : !(x >= lo)) return false;
        if (hi_open ? !(x < hi) : !(x <= hi)) return false;
        return true;
    }
    // "0 <= e <= 1", "f >= 0", "r > 0", "any finite number"
    std::string describe() const {
        const std::string s = symbol;
        // an integer's type limit is not worth printing
        const bool has_lo = lo > -kInf, has_hi = hi < static_cast<double>(INT_MAX);
        if (has_lo && has_hi)
            return format_number(lo) + (lo_open ? " < " : " <= ") + s + (hi_open ? " < " : " <= ") +
                   format_number(hi);
        if (has_lo) return s + (lo_open ? " > " : " >= ") + format_number(lo);
        if (has_hi) return s + (hi_open ? " < " : " <= ") + format_number(hi);
        return "any finite number";
    }
};

Range at_least(const char* symbol, double lo) { return {symbol, lo, kInf, false, false}; }
Range above(const char* symbol, double lo) { return {symbol, lo, kInf, true, false}; }
Range between(const char* symbol, double lo, double hi, bool hi_open = false) {
    return {symbol, lo, hi, false, hi_open};
}
Range any(const char* symbol) { return {symbol, -kInf, kInf, false, false}; }

struct KeySpec {
    std::string key;      // dotted: "collision.restitution"
    Kind kind;
    const char* unit;     // "" if none
    const char* meaning;
    Range range;          // Float, Integer
    std::function<std::vector<std::string>()> choices;  // Choice
    std::function<Value(const Scene&)> get;
    std::function<bool(Scene&, const Value&)> set;       // false: not accepted
};

// A reference to a Scene member, usable on const and non-const scenes.
#define PB_MEMBER(member) [](auto& scene) -> auto& { return scene.member; }

template <class Ref>
KeySpec real_key(const char* key, Ref ref, const char* unit, Range range, const char* meaning) {
    KeySpec k{key, Kind::Float, unit, meaning, range, {}, {}, {}};
    k.get = [ref](const Scene& s) { return Value(ref(s)); };
    k.set = [ref](Scene& s, const Value& v) {
        ref(s) = std::get<double>(v);
        return true;
    };
    return k;
}

template <class T, class Ref>
KeySpec integer_key(const char* key, Ref ref, Range range, const char* meaning) {
    KeySpec k{key, Kind::Integer, "", meaning, range, {}, {}, {}};
    k.get = [ref](const Scene& s) { return Value(static_cast<std::int64_t>(ref(s))); };
    k.set = [ref](Scene& s, const Value& v) {
        const std::int64_t x = std::get<std::int64_t>(v);
        if (x < static_cast<std::int64_t>(std::numeric_limits<T>::min())) return false;
        if (static_cast<std::uint64_t>(x) > static_cast<std::uint64_t>(std::numeric_limits<T>::max()))
            return false;
        ref(s) = static_cast<T>(x);
        return true;
    };
    return k;
}

template <class Ref>
KeySpec bool_key(const char* key, Ref ref, const char* meaning) {
    KeySpec k{key, Kind::Boolean, "", meaning, {}, {}, {}, {}};
    k.get = [ref](const Scene& s) { return Value(ref(s)); };
    k.set = [ref](Scene& s, const Value& v) {
        ref(s) = std::get<bool>(v);
        return true;
    };
    return k;
}

template <class Ref>
KeySpec string_key(const char* key, Ref ref, const char* meaning) {
    KeySpec k{key, Kind::String, "", meaning, {}, {}, {}, {}};
    k.get = [ref](const Scene& s) { return Value(ref(s)); };
    k.set = [ref](Scene& s, const Value& v) {
        ref(s) = std::get<std::string>(v);
        return true;
    };
    return k;
}

template <class E, class Ref>
KeySpec enum_key(const char* key, Ref ref, const char* meaning) {
    KeySpec k{key, Kind::Choice, "", meaning, {}, {}, {}, {}};
    k.choices = [] {
        std::vector<std::string> names;
        for (const auto& entry : enum_names<E>()) names.emplace_back(entry.name);
        return names;
    };
    k.get = [ref](const Scene& s) { return Value(std::string(to_string(ref(s)))); };
    k.set = [ref](Scene& s, const Value& v) {
        const auto e = enum_from_string<E>(std::get<std::string>(v));
        if (!e) return false;
        ref(s) = *e;
        return true;
    };
    return k;
}

KeySpec preset_key() {
    KeySpec k{"fluid.preset", Kind::Choice, "",
              "a fluid of physics.md 6.1 (about 20 C): sets fluid.density and fluid.viscosity "
              "unless they are given explicitly (an explicit value wins); none = vacuum",
              {}, {}, {}, {}};
    k.choices = [] {
        std::vector<std::string> names;
        for (const auto& p : fluid_presets()) names.emplace_back(p.name);
        return names;
    };
    k.get = [](const Scene& s) { return Value(s.fluid.preset); };
    k.set = [](Scene& s, const Value& v) {
        const std::string& name = std::get<std::string>(v);
        if (!find_fluid_preset(name)) return false;
        s.fluid.preset = name;
        return true;
    };
    return k;
}

template <class Ref>
KeySpec vector_key(const char* key, Ref ref, const char* unit, const char* meaning) {
    KeySpec k{key, Kind::Vector, unit, meaning, {}, {}, {}, {}};
    k.get = [ref](const Scene& s) { return Value(ref(s)); };
    k.set = [ref](Scene& s, const Value& v) {
        ref(s) = std::get<Vec2>(v);
        return true;
    };
    return k;
}

// Every key of a scene file except [[particle]]'s, in the order of the
// writers and the README. Sections ([box], ...) are the keys' first parts.
const std::vector<KeySpec>& key_table() {
    static const std::vector<KeySpec> table = {
        string_key("name", PB_MEMBER(name),
                   "scene name; run writes to out/<name> by default (a file without it is named after the file)"),
        string_key("description", PB_MEMBER(description), "what the scene shows or reproduces"),

        real_key("box.width", PB_MEMBER(box.width), "m", above("width", 0), "box width (x from 0 to width)"),
        real_key("box.height", PB_MEMBER(box.height), "m", above("height", 0), "box height (y from 0 to height, y up)"),
        enum_key<Boundary>("box.boundary", PB_MEMBER(box.boundary),
                           "walls: particles bounce off the four walls; periodic: they leave on one side and "
                           "come back on the other"),
        enum_key<WallModel>("box.wall_model", PB_MEMBER(box.wall_model),
                            "crowe: the wall is a particle of infinite mass (physics.md 3.1); report: the "
                            "report's rule (physics.md 3.3)"),

        integer_key<int>("particles.count", PB_MEMBER(particles.count), between("count", 1, INT_MAX),
                         "number of generated particles (ignored when [[particle]] entries are given)"),
        real_key("particles.radius", PB_MEMBER(particles.radius), "m", above("r", 0),
                 "particle radius (unless radius_min and radius_max are both given)"),
        real_key("particles.radius_min", PB_MEMBER(particles.radius_min), "m", at_least("radius_min", 0),
                 "with radius_max: radii uniform in [radius_min, radius_max]; 0 = not used (give both or neither)"),
        real_key("particles.radius_max", PB_MEMBER(particles.radius_max), "m", at_least("radius_max", 0),
                 "see radius_min; radius_min <= radius_max"),
        real_key("particles.density", PB_MEMBER(particles.density), "kg/m^3", above("density", 0),
                 "particle material density; mass = density x volume (glass 2500, steel 7800, polystyrene 1050)"),
        enum_key<Shape>("particles.shape", PB_MEMBER(particles.shape),
                        "sphere: volume 4/3 pi r^3, I = 2/5 m r^2; disk: a cylinder of length 2r seen end-on, "
                        "volume 2 pi r^3, I = 1/2 m r^2"),
        enum_key<Layout>("particles.layout", PB_MEMBER(particles.layout),
                         "grid: the report's grid, at least one diameter from the walls; random: uniform "
                         "positions without overlaps"),
        enum_key<VelocityDistribution>("particles.velocity_distribution",
                                       PB_MEMBER(particles.velocity_distribution),
                                       "uniform: speed uniform in [0, max_speed] at a uniform random angle "
                                       "(the report's); maxwell: 2D Maxwellian with mean speed max_speed"),
        real_key("particles.max_speed", PB_MEMBER(particles.max_speed), "m/s", at_least("max_speed", 0),
                 "uniform: largest initial speed; maxwell: initial mean speed (0: start at rest, Ubar undefined)"),
        real_key("particles.max_omega", PB_MEMBER(particles.max_omega), "rad/s", at_least("max_omega", 0),
                 "initial spins uniform in [-max_omega, max_omega]"),
        integer_key<std::uint64_t>("particles.seed", PB_MEMBER(particles.seed), at_least("seed", 0),
                                   "random seed of the layout and velocities (same scene and seed: same run)"),

        real_key("collision.restitution", PB_MEMBER(collision.restitution), "", between("e", 0, 1),
                 "particle-particle coefficient of restitution e"),
        real_key("collision.friction", PB_MEMBER(collision.friction), "", at_least("f", 0),
                 "particle-particle coefficient of (Coulomb) friction f"),
        real_key("collision.wall_restitution", PB_MEMBER(collision.wall_restitution), "", between("e_w", 0, 1),
                 "particle-wall coefficient of restitution"),
        real_key("collision.wall_friction", PB_MEMBER(collision.wall_friction), "", at_least("f_w", 0),
                 "particle-wall coefficient of friction"),
        enum_key<CollisionModel>("collision.model", PB_MEMBER(collision.model),
                                 "crowe: Crowe et al. hard-sphere impulses (physics.md 2); report-original: the "
                                 "report's frictionless eq. 2 exchange (physics.md 2.7)"),
        real_key("collision.rest_velocity", PB_MEMBER(collision.rest_velocity), "m/s", any("rest_velocity"),
                 "normal impacts slower than this are perfectly inelastic, so resting contacts do not "
                 "jitter (physics.md 7.3); negative = automatic, 4 |g| dt/substeps"),
        integer_key<int>("collision.iterations", PB_MEMBER(collision.iterations), between("iterations", 1, INT_MAX),
                         "velocity passes over the contacts per step (sequential impulses, Gauss-Seidel)"),
        integer_key<int>("collision.position_iterations", PB_MEMBER(collision.position_iterations),
                         between("position_iterations", 0, INT_MAX),
                         "overlap-removal passes per step (positions only, no energy added)"),
        real_key("collision.allowed_overlap", PB_MEMBER(collision.allowed_overlap), "",
                 between("allowed_overlap", 0, 1, true),
                 "overlap left unremoved, as a fraction of the smaller radius (keeps resting contacts detected)"),
        real_key("collision.tc_time", PB_MEMBER(collision.tc_time), "s", at_least("tc_time", 0),
                 "event-driven only, the TC model against inelastic collapse (physics.md 7.4): a pair "
                 "collision of a particle that collided less than this ago is elastic (e = 1, f = 0); 0 = off"),

        preset_key(),
        real_key("fluid.density", PB_MEMBER(fluid.density), "kg/m^3", at_least("density", 0),
                 "fluid density; 0 = no fluid (set by fluid.preset unless given)"),
        real_key("fluid.viscosity", PB_MEMBER(fluid.viscosity), "Pa s", at_least("viscosity", 0),
                 "dynamic viscosity (set by fluid.preset unless given)"),
        enum_key<DragModel>("fluid.drag", PB_MEMBER(fluid.drag),
                            "off; quadratic: -1/2 rho_f C_D A |v| v with constant C_D; schiller-naumann: C_D(Re) "
                            "(physics.md 5.1, needs a viscosity). Needs a fluid density"),
        real_key("fluid.drag_coefficient", PB_MEMBER(fluid.drag_coefficient), "", at_least("C_D", 0),
                 "C_D of quadratic drag (the report's 0.5)"),
        bool_key("fluid.buoyancy", PB_MEMBER(fluid.buoyancy), "buoyancy -rho_f V g (physics.md 5.2)"),
        bool_key("fluid.added_mass", PB_MEMBER(fluid.added_mass),
                 "added mass: translational inertia m + C_A rho_f V (physics.md 5.3)"),
        real_key("fluid.added_mass_coefficient", PB_MEMBER(fluid.added_mass_coefficient), "", at_least("C_A", 0),
                 "C_A (1/2 for a sphere)"),
        enum_key<LiftModel>("fluid.lift", PB_MEMBER(fluid.lift),
                            "off; magnus: spin lift 1/2 rho_f C_L A |v| v-perp with C_L = min(spin ratio, "
                            "lift_coefficient_max) (physics.md 5.4; a model choice)"),
        real_key("fluid.lift_coefficient_max", PB_MEMBER(fluid.lift_coefficient_max), "", at_least("C_L_max", 0),
                 "saturation of the lift coefficient (measured: a few tenths)"),
        bool_key("fluid.spin_drag", PB_MEMBER(fluid.spin_drag),
                 "spin drag torque -8 pi mu r^3 omega (physics.md 5.5, needs a viscosity)"),

        vector_key("forces.gravity", PB_MEMBER(forces.gravity), "m/s^2",
                   "gravity vector [gx, gy] (y up; Earth: [0, -9.81]; the report's literal value in SI: "
                   "[0, -0.00981], physics.md 6.2)"),

        enum_key<Integrator>("integrator.method", PB_MEMBER(integrator.method),
                             "time stepping (physics.md 7); event-driven needs free flight between events: no "
                             "drag, lift or spin drag"),
        real_key("integrator.dt", PB_MEMBER(integrator.dt), "s", at_least("dt", 1e-12), "time step"),
        integer_key<int>("integrator.substeps", PB_MEMBER(integrator.substeps), between("substeps", 1, INT_MAX),
                         "steps of dt/substeps per step"),

        real_key("run.t_max", PB_MEMBER(run.t_max), "s", above("t_max", 0), "simulated time at which a run stops"),
        real_key("run.stop_at_ubar", PB_MEMBER(run.stop_at_ubar), "", between("stop_at_ubar", 0, 1, true),
                 "stop once Ubar = U_avg/U_initial reaches this (0 = never stop early)"),
        real_key("run.output_interval", PB_MEMBER(run.output_interval), "s", above("output_interval", 0),
                 "simulated time between timeseries rows"),
        real_key("run.tau_threshold", PB_MEMBER(run.tau_threshold), "", {"tau_threshold", 0, 1, true, true},
                 "the Ubar level that defines the decay time tau"),
    };
    return table;
}

#undef PB_MEMBER

const KeySpec* find_key(const std::string& key) {
    for (const auto& k : key_table())
        if (k.key == key) return &k;
    return nullptr;
}

std::string section_of(const std::string& key) {
    const auto dot = key.find('.');
    return dot == std::string::npos ? std::string() : key.substr(0, dot);
}

// The tables, in order ("" for the top level).
const std::vector<std::string>& sections() {
    static const std::vector<std::string> out = [] {
        std::vector<std::string> s;
        for (const auto& k : key_table()) {
            const std::string sec = section_of(k.key);
            if (std::find(s.begin(), s.end(), sec) == s.end()) s.push_back(sec);
        }
        return s;
    }();
    return out;
}

bool is_section(const std::string& name) {
    return !name.empty() && std::find(sections().begin(), sections().end(), name) != sections().end();
}

// Keys of one [[particle]] entry.
struct ParticleKey {
    const char* name;
    double ExplicitParticle::*field;
    const char* unit;
    Range range;  // for a value given in a file
    const char* default_text;
    const char* meaning;
};

const std::vector<ParticleKey>& particle_keys() {
    static const std::vector<ParticleKey> keys = {
        {"x", &ExplicitParticle::x, "m", any("x"), "0.0", "centre x (walls: r <= x <= width - r; periodic: 0 <= x < width)"},
        {"y", &ExplicitParticle::y, "m", any("y"), "0.0", "centre y (likewise)"},
        {"vx", &ExplicitParticle::vx, "m/s", any("vx"), "0.0", "velocity x"},
        {"vy", &ExplicitParticle::vy, "m/s", any("vy"), "0.0", "velocity y"},
        {"omega", &ExplicitParticle::omega, "rad/s", any("omega"), "0.0", "spin, + counter-clockwise"},
        {"angle", &ExplicitParticle::angle, "rad", any("angle"), "0.0", "orientation, counter-clockwise"},
        {"radius", &ExplicitParticle::radius, "m", above("r", 0), "particles.radius", "radius"},
        {"density", &ExplicitParticle::density, "kg/m^3", above("density", 0), "particles.density",
         "material density (give density or mass, not both)"},
        {"mass", &ExplicitParticle::mass, "kg", above("mass", 0), "from density and shape",
         "mass (instead of density)"},
    };
    return keys;
}

const ParticleKey* find_particle_key(const std::string& name) {
    for (const auto& k : particle_keys())
        if (name == k.name) return &k;
    return nullptr;
}

// ---------------------------------------------------------------------------
// where values came from, for messages

struct Origins {
    std::string source;                        // the file, no line
    std::map<std::string, std::string> overridden;  // key or table -> "--set key=value"
    std::map<std::string, std::string> where;       // key -> "file:12" or "--set key=value", once read
    std::map<std::string, int> level;               // key -> 1 file, 2 --set (for fluid.preset precedence)
    std::vector<std::string> particle_where;        // per [[particle]] entry

    // The --set that gave `key` or a table containing it; empty if none.
    std::string override_of(const std::string& key) const {
        std::string k = key;
        while (true) {
            const auto it = overridden.find(k);
            if (it != overridden.end()) return it->second;
            const auto dot = k.rfind('.');
            if (dot == std::string::npos) return "";
            k.erase(dot);
        }
    }
    // Where `key` was given: its line or --set; the file alone if not given.
    std::string at(const std::string& key) const {
        const auto it = where.find(key);
        if (it != where.end()) return it->second;
        const std::string o = override_of(key);
        return o.empty() ? source : o;
    }
    // Where a check involving several keys points: a --set of any of them
    // (the likely culprit), else the first given in the file, else the file.
    std::string at_any(std::initializer_list<const char*> keys) const {
        for (const char* k : keys)
            if (const std::string o = override_of(k); !o.empty()) return o;
        for (const char* k : keys)
            if (const auto it = where.find(k); it != where.end()) return it->second;
        return source;
    }
    // Where the node of `key` came from, while reading.
    std::string of_node(const std::string& key, const toml::node& node) const {
        const std::string o = override_of(key);
        if (!o.empty()) return o;
        const auto line = node.source().begin.line;
        return line > 0 ? source + ":" + std::to_string(line) : source;
    }
    int level_of(const std::string& key) const {
        const auto it = level.find(key);
        return it == level.end() ? 0 : it->second;
    }
};

std::string describe_node(const toml::node& node) {
    switch (node.type()) {
        case toml::node_type::string: return "a string " + quote(std::string(*node.value<std::string_view>()));
        case toml::node_type::integer: return "an integer " + std::to_string(*node.value<std::int64_t>());
        case toml::node_type::floating_point: return "a float " + format_number(*node.value<double>());
        case toml::node_type::boolean: return std::string("a boolean ") + (*node.value<bool>() ? "true" : "false");
        case toml::node_type::array: return "an array";
        case toml::node_type::table: return "a table";
        case toml::node_type::date: return "a date";
        case toml::node_type::time: return "a time";
        case toml::node_type::date_time: return "a date-time";
        default: return "nothing";
    }
}

// A number node (integer or float) as a double.
std::optional<double> number_of(const toml::node& node) {
    if (node.is_floating_point()) return *node.value<double>();
    if (node.is_integer()) return static_cast<double>(*node.value<std::int64_t>());
    return std::nullopt;
}

std::string accepted_text(const KeySpec& spec) {
    switch (spec.kind) {
        case Kind::Float:
        case Kind::Integer: return spec.range.describe();
        case Kind::Boolean: return "true | false";
        case Kind::String: return "any string";
        case Kind::Choice: return join(spec.choices(), " | ");
        case Kind::Vector: return "[x, y], finite";
    }
    return "";
}

// Reads one value of `spec` from the TOML node (type checks only; ranges
// are checked by validate).
Value read_value(const KeySpec& spec, const toml::node& node, const std::string& where) {
    const std::string got = describe_node(node);
    switch (spec.kind) {
        case Kind::Float:
            if (const auto x = number_of(node)) return *x;
            fail(where, spec.key + " must be a number, got " + got);
        case Kind::Integer:
            if (node.is_integer()) return *node.value<std::int64_t>();
            if (node.is_floating_point()) {
                // an integral float (200.0) is accepted
                const double x = *node.value<double>();
                if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 9.0e18)
                    return static_cast<std::int64_t>(x);
            }
            fail(where, spec.key + " must be an integer, got " + got);
        case Kind::Boolean:
            if (node.is_boolean()) return *node.value<bool>();
            fail(where, spec.key + " must be true or false, got " + got);
        case Kind::String:
            if (node.is_string()) return std::string(*node.value<std::string_view>());
            fail(where, spec.key + " must be a string, got " + got);
        case Kind::Choice:
            if (node.is_string()) return std::string(*node.value<std::string_view>());
            fail(where, spec.key + " must be a string, got " + got + ": accepted " + accepted_text(spec));
        case Kind::Vector: {
            const toml::array* a = node.as_array();
            if (a && a->size() == 2) {
                const auto x = number_of(*a->get(0)), y = number_of(*a->get(1));
                if (x && y) return Vec2(*x, *y);
            }
            if (a)
                fail(where, spec.key + " must be an array of 2 numbers [x, y], got an array of " +
                                std::to_string(a->size()) + (a->size() == 1 ? " element" : " elements") +
                                (a->size() == 2 ? " that are not both numbers" : ""));
            fail(where, spec.key + " must be an array of 2 numbers [x, y], got " + got);
        }
    }
    fail(where, spec.key + ": unsupported kind");
}

std::string keys_of_section(const std::string& section) {
    std::vector<std::string> names;
    for (const auto& k : key_table())
        if (section_of(k.key) == section) names.push_back(leaf_of(k.key));
    return join(names, ", ");
}

std::vector<std::string> all_key_names() {
    std::vector<std::string> names;
    for (const auto& k : key_table()) names.push_back(k.key);
    return names;
}

std::vector<std::string> table_names() {
    std::vector<std::string> names;
    for (const auto& s : sections())
        if (!s.empty()) names.push_back(s);
    names.push_back("particle");
    return names;
}

[[noreturn]] void unknown_key(const std::string& key, bool is_table, const std::string& where) {
    const std::string what = std::string(is_table ? "unknown table '" : "unknown key '") + key + "'";
    const std::string section = section_of(key);
    // a table is most likely a misspelt table, a key a misspelt key
    std::vector<std::string> candidates = is_table && section.empty() ? table_names() : all_key_names();
    const std::string guess = nearest(key, candidates);
    if (!guess.empty()) fail(where, what + " (did you mean '" + guess + "'?)");
    if (is_section(section)) fail(where, what + ": accepted keys in [" + section + "]: " + keys_of_section(section));
    fail(where, what + ": accepted top-level keys: " + keys_of_section("") + ", and the tables [" +
                    join(table_names(), "], [") + "]");
}

// Applies one key's value; checks the type and, for names and integers, that
// the value is accepted.
void apply(const KeySpec& spec, const toml::node& node, const std::string& where, Scene& scene) {
    const Value v = read_value(spec, node, where);
    if (spec.kind == Kind::Integer && !spec.range.contains(static_cast<double>(std::get<std::int64_t>(v))))
        fail(where, spec.key + " = " + show(v) + " is out of range: accepted " + spec.range.describe());
    if (!spec.set(scene, v)) {
        if (spec.kind == Kind::Choice) {
            const std::string what = spec.key == "fluid.preset" ? " is not a known fluid" : " is not accepted";
            fail(where, spec.key + " = " + show(v) + what + ": accepted " + accepted_text(spec));
        }
        fail(where, spec.key + " = " + show(v) + " is out of range: accepted " + accepted_text(spec));
    }
}

struct ParticleEntry {
    ExplicitParticle p;
    bool has_radius = false, has_density = false, has_mass = false;
};

std::vector<ParticleEntry> read_particles(const toml::node& node, Origins& origins) {
    auto where_of = [&](const toml::node& n) { return origins.of_node("particle", n); };
    const toml::array* entries = node.as_array();
    if (!entries || !entries->is_array_of_tables())
        fail(where_of(node), "'particle' must be an array of tables ([[particle]] entries), got " +
                                 (entries ? std::string("an array of other values") : describe_node(node)));
    std::vector<ParticleEntry> out;
    for (std::size_t i = 0; i < entries->size(); ++i) {
        const toml::table& table = *entries->get(i)->as_table();
        const std::string entry = "[[particle]] #" + std::to_string(i + 1);
        ParticleEntry e;
        for (auto&& [k, value] : table) {
            const std::string name(k.str());
            const std::string where = where_of(value);
            const ParticleKey* pk = find_particle_key(name);
            if (!pk) {
                std::vector<std::string> names;
                for (const auto& c : particle_keys()) names.emplace_back(c.name);
                const std::string guess = nearest(name, names);
                fail(where, "unknown key '" + name + "' in " + entry +
                                (guess.empty() ? ": accepted " + join(names, ", ") : " (did you mean '" + guess + "'?)"));
            }
            const auto x = number_of(value);
            if (!x) fail(where, entry + " " + name + " must be a number, got " + describe_node(value));
            if (!std::isfinite(*x) || !pk->range.contains(*x))
                fail(where, entry + " " + name + " = " + format_number(*x) + " is out of range: accepted " +
                                (pk->range.lo > -kInf ? pk->range.describe() : "a finite number"));
            e.p.*(pk->field) = *x;
            if (name == "radius") e.has_radius = true;
            if (name == "density") e.has_density = true;
            if (name == "mass") e.has_mass = true;
        }
        const std::string where = where_of(*entries->get(i));
        if (e.has_density && e.has_mass)
            fail(where, entry + " gives both density and mass: accepted one of them");
        origins.particle_where.push_back(where);
        out.push_back(e);
    }
    return out;
}

// ---------------------------------------------------------------------------
// --set overrides

struct Override {
    std::string text;  // "--set key=value"
    std::string key;
    std::vector<std::string> path;
    toml::table holder;  // {v = value}
};

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t");
    return s.substr(b, e - b + 1);
}

Override parse_override(const std::string& text) {
    Override o;
    o.text = "--set " + text;
    const auto eq = text.find('=');
    if (eq == std::string::npos)
        fail(o.text, "expected key=value, e.g. --set collision.restitution=0.9");
    o.key = trim(text.substr(0, eq));
    const std::string value = trim(text.substr(eq + 1));
    std::string part;
    std::istringstream parts(o.key);
    while (std::getline(parts, part, '.')) {
        const bool ok = !part.empty() && std::all_of(part.begin(), part.end(), [](char c) {
            return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
        });
        if (!ok) fail(o.text, "'" + o.key + "' is not a dotted key: accepted e.g. collision.restitution");
        o.path.push_back(part);
    }
    if (o.path.empty() || o.key.back() == '.')
        fail(o.text, "'" + o.key + "' is not a dotted key: accepted e.g. collision.restitution");
    // a TOML value if it is one, else the text as a string
    bool parsed = false;
    try {
        toml::table t = toml::parse(std::string_view("v = " + value), std::string_view(o.text));
        if (t.size() == 1 && t.contains("v")) {
            o.holder = std::move(t);
            parsed = true;
        }
    } catch (const toml::parse_error&) {
    }
    // a string key takes the text as it is (--set name=2024)
    const KeySpec* spec = find_key(o.key);
    const bool wants_string = spec && (spec->kind == Kind::String || spec->kind == Kind::Choice);
    if (!parsed || (wants_string && !o.holder.get("v")->is_string())) {
        o.holder = toml::table{};
        o.holder.insert("v", value);
    }
    return o;
}

void apply_override(toml::table& root, const Override& o, Origins& origins) {
    toml::table* table = &root;
    std::string prefix;
    for (std::size_t i = 0; i + 1 < o.path.size(); ++i) {
        prefix += (prefix.empty() ? "" : ".") + o.path[i];
        toml::node* n = table->get(o.path[i]);
        if (!n) {
            table->insert(o.path[i], toml::table{});
            n = table->get(o.path[i]);
            origins.overridden[prefix] = o.text;
        }
        if (!n->is_table()) {
            const std::string hint = n->is_array_of_tables()
                                         ? ": set it whole, e.g. --set '" + prefix + "=[{x = 0.1, y = 0.2}]'"
                                         : "";
            fail(o.text, "'" + prefix + "' is " + describe_node(*n) + ", not a table" + hint);
        }
        table = n->as_table();
    }
    o.holder.get("v")->visit([&](auto&& value) { table->insert_or_assign(o.path.back(), value); });
    origins.overridden[o.key] = o.text;
}

// ---------------------------------------------------------------------------
// validation

void validate_impl(const Scene& s, const Origins& o) {
    // every key on its own
    for (const auto& spec : key_table()) {
        const Value v = spec.get(s);
        const std::string where = o.at(spec.key);
        switch (spec.kind) {
            case Kind::Float: {
                const double x = std::get<double>(v);
                if (!std::isfinite(x))
                    fail(where, spec.key + " = " + show(v) + " is not a finite number: accepted " +
                                    spec.range.describe());
                if (!spec.range.contains(x))
                    fail(where, spec.key + " = " + show(v) + " is out of range: accepted " + spec.range.describe());
                break;
            }
            case Kind::Integer:
                if (!spec.range.contains(static_cast<double>(std::get<std::int64_t>(v))))
                    fail(where, spec.key + " = " + show(v) + " is out of range: accepted " + spec.range.describe());
                break;
            case Kind::Choice: {
                const auto names = spec.choices();
                if (std::find(names.begin(), names.end(), std::get<std::string>(v)) == names.end())
                    fail(where, spec.key + " = " + show(v) + " is not accepted: accepted " + join(names, " | "));
                break;
            }
            case Kind::Vector: {
                const Vec2& g = std::get<Vec2>(v);
                if (!std::isfinite(g.x()) || !std::isfinite(g.y()))
                    fail(where, spec.key + " = " + show(v) + " is not finite: accepted [x, y], finite");
                break;
            }
            case Kind::Boolean:
            case Kind::String: break;
        }
    }

    const auto& box = s.box;
    const auto& pp = s.particles;
    const std::string box_text = format_rounded(box.width) + " m x " + format_rounded(box.height) + " m";

    // generated particles: size spread, fit in the box
    const bool spread = pp.radius_min > 0.0 || pp.radius_max > 0.0;
    if (spread && !(pp.radius_min > 0.0 && pp.radius_max > 0.0)) {
        const std::string given = pp.radius_min > 0.0 ? "particles.radius_min" : "particles.radius_max";
        fail(o.at_any({given.c_str()}), given + " is given without " +
                              (pp.radius_min > 0.0 ? "particles.radius_max" : "particles.radius_min") +
                              ": accepted both > 0 (a uniform spread of radii) or neither");
    }
    // a run must end: at most 1e12 steps (a year of a fast machine)
    if (s.run.t_max / s.integrator.dt > 1e12)
        fail(o.at_any({"run.t_max", "integrator.dt"}), "run.t_max / integrator.dt = " +
                                                           format_number(s.run.t_max / s.integrator.dt) +
                                                           " steps: accepted at most 1e12");
    if (spread && pp.radius_min > pp.radius_max)
        fail(o.at_any({"particles.radius_min", "particles.radius_max"}), "particles.radius_min = " + format_number(pp.radius_min) +
                                               " is larger than particles.radius_max = " +
                                               format_number(pp.radius_max) + ": accepted radius_min <= radius_max");
    if (s.explicit_particles.empty()) {
        const std::string rkey = spread ? "particles.radius_max" : "particles.radius";
        const double r = spread ? pp.radius_max : pp.radius;
        if (2.0 * r > box.width || 2.0 * r > box.height)
            fail(o.at_any({rkey.c_str(), "box.width", "box.height"}), rkey + " = " + format_number(r) + " does not fit in the box (" + box_text +
                                 "): accepted 2 r <= box.width and 2 r <= box.height");
        const double r_small = spread ? pp.radius_min : pp.radius;
        const double fraction = pp.count * kPi * r_small * r_small / (box.width * box.height);
        if (fraction > kMaxAreaFraction)
            fail(o.at_any({"particles.count", "particles.radius", "particles.radius_min", "box.width", "box.height"}),
                 "particles.count = " + std::to_string(pp.count) + " particles of radius " +
                                              format_number(r_small) + " m cannot fit in the box (" + box_text +
                                              "): area fraction " + format_rounded(fraction) +
                                              ", accepted at most " + format_number(kMaxAreaFraction) +
                                              " (densest packing)");
    }

    // fluid forces need the fluid properties they use
    const auto& fl = s.fluid;
    if (fl.drag != DragModel::Off && !(fl.density > 0.0))
        fail(o.at_any({"fluid.drag", "fluid.density", "fluid.preset"}), std::string("fluid.drag = \"") + to_string(fl.drag) +
                                     "\" needs a fluid, but fluid.density is 0: set fluid.preset or fluid.density "
                                     "(or fluid.drag = \"off\")");
    if (fl.drag == DragModel::SchillerNaumann && !(fl.viscosity > 0.0))
        fail(o.at_any({"fluid.drag", "fluid.viscosity", "fluid.preset"}), "fluid.drag = \"schiller-naumann\" needs a viscosity, but fluid.viscosity is 0: "
                                 "set fluid.preset or fluid.viscosity (or use \"quadratic\")");
    if (fl.spin_drag && !(fl.viscosity > 0.0))
        fail(o.at_any({"fluid.spin_drag", "fluid.viscosity", "fluid.preset"}), "fluid.spin_drag = true needs a viscosity, but fluid.viscosity is 0: set "
                                      "fluid.preset or fluid.viscosity (or fluid.spin_drag = false)");

    // event-driven stepping needs free flight (constant acceleration) between events
    if (s.integrator.method == Integrator::EventDriven) {
        std::vector<std::string> on;
        if (fl.drag != DragModel::Off) on.push_back("fluid.drag");
        if (fl.lift != LiftModel::Off) on.push_back("fluid.lift");
        if (fl.spin_drag) on.push_back("fluid.spin_drag");
        if (!on.empty()) {
            std::vector<std::string> others;
            for (const auto& e : enum_names<Integrator>())
                if (e.value != Integrator::EventDriven) others.emplace_back(e.name);
            fail(o.at_any({"integrator.method", "fluid.drag", "fluid.lift", "fluid.spin_drag"}),
                 "integrator.method = \"event-driven\" cannot model velocity-dependent forces (" + join(on, ", ") +
                     " on): accepted " + join(others, " | ") + ", or turn them off");
        }
    }

    // explicit particles: finite, positive sizes, inside the box, no overlaps
    const auto& ps = s.explicit_particles;
    // a --set of the box is the likely culprit if an entry does not fit
    const bool box_overridden = !o.override_of("box.width").empty() || !o.override_of("box.height").empty() ||
                                !o.override_of("box.boundary").empty();
    auto entry_where = [&](std::size_t i) {
        if (box_overridden) return o.at_any({"box.width", "box.height", "box.boundary"});
        return i < o.particle_where.size() ? o.particle_where[i] : o.at("particle");
    };
    auto entry_name = [](std::size_t i) { return "[[particle]] #" + std::to_string(i + 1); };
    std::vector<double> radii(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i) {
        const auto& p = ps[i];
        const std::string where = entry_where(i), entry = entry_name(i);
        for (const auto& pk : particle_keys()) {
            const double x = p.*(pk.field);
            if (!std::isfinite(x)) fail(where, entry + " " + pk.name + " = " + format_number(x) + " is not finite");
            // 0 means the default for radius, density and mass
            if (pk.range.lo == 0.0 && x < 0.0)
                fail(where, entry + " " + pk.name + " = " + format_number(x) + " is out of range: accepted " +
                                pk.range.describe());
        }
        if (p.density > 0.0 && p.mass > 0.0)
            fail(where, entry + " gives both density and mass: accepted one of them");
        const double r = p.radius > 0.0 ? p.radius : pp.radius;
        radii[i] = r;
        const std::string at = entry + " at (" + format_number(p.x) + ", " + format_number(p.y) + ") with radius " +
                               format_number(r);
        if (box.boundary == Boundary::Walls) {
            if (p.x < r || p.x > box.width - r || p.y < r || p.y > box.height - r)
                fail(where, at + " is not inside the box (" + box_text +
                                "): accepted r <= x <= box.width - r and r <= y <= box.height - r");
        } else {
            if (p.x < 0.0 || p.x >= box.width || p.y < 0.0 || p.y >= box.height)
                fail(where, at + " is not inside the box (" + box_text +
                                "): accepted 0 <= x < box.width and 0 <= y < box.height (periodic)");
            if (2.0 * r > box.width || 2.0 * r > box.height)
                fail(where, at + " does not fit in the box (" + box_text +
                                "): accepted 2 r <= box.width and 2 r <= box.height");
        }
    }
    for (std::size_t i = 0; i < ps.size(); ++i) {
        for (std::size_t j = i + 1; j < ps.size(); ++j) {
            double dx = ps[j].x - ps[i].x, dy = ps[j].y - ps[i].y;
            if (box.boundary == Boundary::Periodic) {
                dx -= box.width * std::round(dx / box.width);
                dy -= box.height * std::round(dy / box.height);
            }
            const double distance = std::sqrt(dx * dx + dy * dy);
            const double contact = radii[i] + radii[j];
            if (distance < contact * (1.0 - 1e-12))
                fail(entry_where(j), entry_name(i) + " and " + entry_name(j) + " overlap: centres " +
                                         format_rounded(distance) + " m apart, less than the sum of their radii " +
                                         format_rounded(contact) + " m (accepted: no overlap)");
        }
    }
}

// ---------------------------------------------------------------------------
// parsing

Scene parse_impl(const std::string& text, const std::string& source, const std::vector<std::string>& overrides,
                 const std::string& fallback_name) {
    toml::table root;
    try {
        root = toml::parse(std::string_view(text), std::string_view(source));
    } catch (const toml::parse_error& e) {
        const auto& at = e.source().begin;
        throw SceneError(source + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) +
                         ": TOML parse error: " + std::string(e.description()));
    }

    Origins origins;
    origins.source = source;
    for (const auto& text_of_override : overrides) apply_override(root, parse_override(text_of_override), origins);

    Scene scene;
    scene.source = source;
    if (!fallback_name.empty() && !root.contains("name")) scene.name = fallback_name;
    std::vector<ParticleEntry> entries;

    auto take = [&](const std::string& key, const toml::node& node) {
        const std::string where = origins.of_node(key, node);
        origins.level[key] = origins.override_of(key).empty() ? 1 : 2;
        const KeySpec* spec = find_key(key);
        if (!spec) unknown_key(key, node.is_table(), where);
        apply(*spec, node, where, scene);
        origins.where[key] = where;
    };

    for (auto&& [k, node] : root) {
        const std::string name(k.str());
        const std::string where = origins.of_node(name, node);
        if (name == "particle") {
            entries = read_particles(node, origins);
        } else if (is_section(name)) {
            const toml::table* table = node.as_table();
            if (!table) fail(where, "'" + name + "' must be a table ([" + name + "]), got " + describe_node(node));
            for (auto&& [k2, node2] : *table) take(name + "." + std::string(k2.str()), node2);
        } else {
            take(name, node);
        }
    }

    // a preset fills density and viscosity not given at its level or later
    if (origins.level_of("fluid.preset") > 0) {
        const FluidPreset preset = *find_fluid_preset(scene.fluid.preset);
        if (origins.level_of("fluid.density") < origins.level_of("fluid.preset")) scene.fluid.density = preset.density;
        if (origins.level_of("fluid.viscosity") < origins.level_of("fluid.preset"))
            scene.fluid.viscosity = preset.viscosity;
    }

    // explicit particles: fill in the defaults
    for (auto& e : entries) {
        if (!e.has_radius) e.p.radius = scene.particles.radius;
        if (!e.has_density && !e.has_mass) e.p.density = scene.particles.density;
        scene.explicit_particles.push_back(e.p);
    }

    validate_impl(scene, origins);
    return scene;
}

// ---------------------------------------------------------------------------
// writers

std::string value_text(const Value& v) {
    if (const double* x = std::get_if<double>(&v)) return std::isfinite(*x) ? format_float(*x) : "nan";
    if (const Vec2* g = std::get_if<Vec2>(&v)) return "[" + format_float(g->x()) + ", " + format_float(g->y()) + "]";
    return show(v);
}

// The [[particle]] fields of an entry as written out: all explicit.
std::vector<std::pair<std::string, double>> particle_fields(const Scene& s, const ExplicitParticle& p) {
    std::vector<std::pair<std::string, double>> out;
    for (const auto& pk : particle_keys()) {
        const std::string name = pk.name;
        double x = p.*(pk.field);
        if (name == "radius" && x == 0.0) x = s.particles.radius;
        if (name == "density") {
            if (p.mass > 0.0) continue;
            if (x == 0.0) x = s.particles.density;
        }
        if (name == "mass" && !(x > 0.0)) continue;
        out.emplace_back(name, x);
    }
    return out;
}

}  // namespace

Scene parse_scene(const std::string& toml_text, const std::string& source, const std::vector<std::string>& overrides) {
    return parse_impl(toml_text, source, overrides, "");
}

Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(path, ec)) throw SceneError("scene file '" + path + "' not found");
    if (fs::is_directory(path, ec)) throw SceneError("scene file '" + path + "' is a directory, not a file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw SceneError("scene file '" + path + "' cannot be read: " + std::strerror(errno));
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw SceneError("scene file '" + path + "' cannot be read: " + std::strerror(errno));
    return parse_impl(text.str(), path, overrides, fs::path(path).stem().string());
}

Scene load_scene(const std::string& name_or_path, const std::vector<std::string>& overrides) {
    // A path (it has a '/' or ends in .toml) is a file; a bare word is a
    // built-in name first, so a stray file or folder called "pile" in the
    // working directory does not shadow the built-in scene.
    std::error_code ec;
    const bool looks_like_path = name_or_path.find('/') != std::string::npos ||
                                 std::filesystem::path(name_or_path).extension() == ".toml";
    if (looks_like_path) return load_scene_file(name_or_path, overrides);
    std::vector<std::string> names;
    for (const auto& b : builtin_scenes()) {
        if (b.name == name_or_path) return parse_impl(b.toml, "builtin:" + b.name, overrides, b.name);
        names.push_back(b.name);
    }
    if (std::filesystem::is_regular_file(name_or_path, ec)) return load_scene_file(name_or_path, overrides);
    const std::string guess = nearest(name_or_path, names);
    throw SceneError("scene '" + name_or_path + "' not found: not a file, and not a built-in scene (" +
                     join(names, ", ") + ")" + (guess.empty() ? "" : "; did you mean '" + guess + "'?"));
}

void validate_scene(const Scene& scene) {
    Origins origins;
    origins.source = scene.source;
    validate_impl(scene, origins);
}

std::string scene_to_toml(const Scene& scene) {
    std::string out;
    for (const auto& section : sections()) {
        if (!section.empty()) out += "\n[" + section + "]\n";
        for (const auto& spec : key_table())
            if (section_of(spec.key) == section) out += leaf_of(spec.key) + " = " + value_text(spec.get(scene)) + "\n";
    }
    for (const auto& p : scene.explicit_particles) {
        out += "\n[[particle]]\n";
        for (const auto& [name, x] : particle_fields(scene, p)) out += name + " = " + format_float(x) + "\n";
    }
    return out;
}

std::string scene_to_json(const Scene& scene) {
    auto number = [](double x) { return std::isfinite(x) ? format_float(x) : std::string("null"); };
    auto json_value = [&](const Value& v) -> std::string {
        if (const double* x = std::get_if<double>(&v)) return number(*x);
        if (const Vec2* g = std::get_if<Vec2>(&v)) return "[" + number(g->x()) + ", " + number(g->y()) + "]";
        return show(v);
    };
    std::vector<std::string> members;
    for (const auto& section : sections()) {
        std::vector<std::string> fields;
        for (const auto& spec : key_table())
            if (section_of(spec.key) == section)
                fields.push_back(quote(leaf_of(spec.key)) + ": " + json_value(spec.get(scene)));
        if (section.empty())
            members.insert(members.end(), fields.begin(), fields.end());
        else
            members.push_back(quote(section) + ": {\n    " + join(fields, ",\n    ") + "\n  }");
    }
    std::vector<std::string> entries;
    for (const auto& p : scene.explicit_particles) {
        std::vector<std::string> fields;
        for (const auto& [name, x] : particle_fields(scene, p)) fields.push_back(quote(name) + ": " + number(x));
        entries.push_back("{" + join(fields, ", ") + "}");
    }
    members.push_back("\"particle\": [" + (entries.empty() ? "" : "\n    " + join(entries, ",\n    ") + "\n  ") + "]");
    return "{\n  " + join(members, ",\n  ") + "\n}\n";
}

std::string scene_keys_markdown() {
    const Scene defaults;
    std::string out;
    auto cell = [](const std::string& s) {
        // a '|' inside a cell must not end it
        std::string out;
        for (const char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
        return out;
    };
    for (const auto& section : sections()) {
        out += section.empty() ? "### Top level\n\n" : "### [" + section + "]\n\n";
        out += "| key | type | unit | default | accepted | meaning |\n| --- | --- | --- | --- | --- | --- |\n";
        for (const auto& spec : key_table()) {
            if (section_of(spec.key) != section) continue;
            static const char* const kind_names[] = {"float", "integer", "boolean", "string", "string", "[float, float]"};
            std::string def = "`" + value_text(spec.get(defaults)) + "`";
            if (spec.key == "name") def += " (or the file's stem)";
            out += "| `" + spec.key + "` | " + kind_names[static_cast<int>(spec.kind)] + " | " + spec.unit + " | " +
                   def + " | " + cell(accepted_text(spec)) + " | " + cell(spec.meaning) + " |\n";
        }
        out += "\n";
    }
    out += "### [[particle]] (each entry)\n\n";
    out += "| key | type | unit | default | accepted | meaning |\n| --- | --- | --- | --- | --- | --- |\n";
    for (const auto& pk : particle_keys()) {
        const std::string accepted = pk.range.lo > -kInf ? pk.range.describe() : "any finite number";
        out += std::string("| `") + pk.name + "` | float | " + pk.unit + " | " + pk.default_text + " | " +
               cell(accepted) + " | " + cell(pk.meaning) + " |\n";
    }
    return out;
}

}  // namespace pb
