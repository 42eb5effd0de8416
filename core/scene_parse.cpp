// Reading scene files: TOML in, --set overrides, the keys applied through the
// key table (scene_keys.cpp), then validation (scene_validate.cpp).
#include "scene_file.hpp"

#include "builtin_scenes.hpp"
#include "format.hpp"
#include "flow_field.hpp"
#include "scene_keys.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <fstream>
#include <optional>
#include <sstream>

namespace pb {

using namespace scene_detail;

namespace {

// Where the node of `key` came from, while reading: its --set, else its line.
std::string where_of_node(const Origins& origins, const std::string& key, const toml::node& node) {
    const std::string o = origins.override_of(key);
    if (!o.empty()) return o;
    const auto line = node.source().begin.line;
    return line > 0 ? origins.source + ":" + std::to_string(line) : origins.source;
}

std::string describe_node(const toml::node& node) {
    switch (node.type()) {
        case toml::node_type::string: return "a string " + quoted_string(std::string(*node.value<std::string_view>()));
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

// An array of numbers as doubles; empty if any element is not a number.
std::optional<std::vector<double>> numbers_of(const toml::array& a) {
    std::vector<double> out;
    for (const auto& element : a) {
        const auto x = number_of(element);
        if (!x) return std::nullopt;
        out.push_back(*x);
    }
    return out;
}

std::string elements(std::size_t n) { return std::to_string(n) + (n == 1 ? " element" : " elements"); }

// Reads one value of a key (`key` as messages name it) from the TOML node
// (type checks only; ranges are checked by validate).
Value read_value(const std::string& key, Kind kind, const std::string& accepted, const toml::node& node,
                 const std::string& where) {
    const std::string got = describe_node(node);
    switch (kind) {
        case Kind::Float:
            if (const auto x = number_of(node)) return *x;
            fail(where, key + " must be a number, got " + got);
        case Kind::Integer:
            if (node.is_integer()) return *node.value<std::int64_t>();
            if (node.is_floating_point()) {
                // an integral float (200.0) is accepted
                const double x = *node.value<double>();
                if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 9.0e18)
                    return static_cast<std::int64_t>(x);
            }
            fail(where, key + " must be an integer, got " + got);
        case Kind::Boolean:
            if (node.is_boolean()) return *node.value<bool>();
            fail(where, key + " must be true or false, got " + got);
        case Kind::String:
            if (node.is_string()) return std::string(*node.value<std::string_view>());
            fail(where, key + " must be a string, got " + got);
        case Kind::Choice:
            if (node.is_string()) return std::string(*node.value<std::string_view>());
            fail(where, key + " must be a string, got " + got + ": accepted " + accepted);
        case Kind::Vector: {
            const toml::array* a = node.as_array();
            if (a && a->size() == 2) {
                const auto x = number_of(*a->get(0)), y = number_of(*a->get(1));
                if (x && y) return Vec2(*x, *y);
            }
            if (a)
                fail(where, key + " must be an array of 2 numbers [x, y], got an array of " + elements(a->size()) +
                                (a->size() == 2 ? " that are not both numbers" : ""));
            fail(where, key + " must be an array of 2 numbers [x, y], got " + got);
        }
        case Kind::Points: {
            const toml::array* a = node.as_array();
            if (!a) fail(where, key + " must be an array of points [[x, y], ...], got " + got);
            std::vector<Vec2> points;
            for (std::size_t i = 0; i < a->size(); ++i) {
                const toml::array* p = a->get(i)->as_array();
                const auto xy = p ? numbers_of(*p) : std::nullopt;
                if (!xy || xy->size() != 2)
                    fail(where, key + " must be an array of points [[x, y], ...]: point " + std::to_string(i + 1) +
                                    " is " + (p ? "an array of " + elements(p->size()) +
                                                      (xy ? "" : " that are not all numbers")
                                                : describe_node(*a->get(i))));
                points.emplace_back((*xy)[0], (*xy)[1]);
            }
            return points;
        }
        case Kind::Region: {
            const toml::array* a = node.as_array();
            const auto numbers = a ? numbers_of(*a) : std::nullopt;
            if (numbers && numbers->size() == 4) return *numbers;
            if (a)
                fail(where, key + " must be an array of 4 numbers [x0, y0, x1, y1], got an array of " +
                                elements(a->size()) + (numbers ? "" : " that are not all numbers"));
            fail(where, key + " must be an array of 4 numbers [x0, y0, x1, y1], got " + got);
        }
        case Kind::Names: {
            const toml::array* a = node.as_array();
            Names names;
            if (a)
                for (const auto& element : *a)
                    if (element.is_string()) names.emplace_back(*element.value<std::string_view>());
            if (a && names.size() == a->size()) return names;
            fail(where, key + " must be an array of strings [\"a\", \"b\"], got " +
                            (a ? "an array of " + elements(a->size()) + " that are not all strings" : got));
        }
        case Kind::Numbers: {
            const toml::array* a = node.as_array();
            const auto numbers = a ? numbers_of(*a) : std::nullopt;
            if (numbers) return *numbers;
            fail(where, key + " must be an array of numbers [a, b, ...], got " +
                            (a ? "an array of " + elements(a->size()) + " that are not all numbers" : got));
        }
    }
    fail(where, key + ": unsupported kind");
}

Value read_value(const KeySpec& spec, const toml::node& node, const std::string& where) {
    // a Choice key with a range takes a number too (run.ubar_reference)
    if (spec.kind == Kind::Choice && spec.range.symbol && !node.is_string())
        return read_value(spec.key, Kind::Float, accepted_text(spec), node, where);
    return read_value(spec.key, spec.kind, accepted_text(spec), node, where);
}

std::string keys_of_section(const std::string& section) {
    std::vector<std::string> names;
    for (const auto& k : key_table())
        if (section_of(k.key) == section) names.push_back(leaf_of(k.key));
    std::vector<std::string> tables;  // [box.floor], ...
    for (const auto& s : sections())
        if (!section.empty() && section_of(s) == section) tables.push_back("[" + s + "]");
    return join(names, ", ") + (tables.empty() ? "" : ", and the tables " + join(tables, ", "));
}

// The arrays of tables, as [[name]].
const std::vector<std::string>& array_names() {
    static const std::vector<std::string> names = {"particle", "wall", "outlet", "inlet", "group", "contact"};
    return names;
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
    for (const auto& a : array_names()) names.push_back(a);
    return names;
}

[[noreturn]] void unknown_key(const std::string& key, bool is_table, const std::string& where) {
    const std::string what = std::string(is_table ? "unknown table '" : "unknown key '") + key + "'";
    const std::string section = section_of(key);
    // a table is most likely a misspelt table, a key a misspelt key
    std::vector<std::string> candidates = is_table ? table_names() : all_key_names();
    const std::string guess = nearest(key, candidates);
    if (!guess.empty()) fail(where, what + " (did you mean '" + guess + "'?)");
    if (is_section(section)) fail(where, what + ": accepted keys in [" + section + "]: " + keys_of_section(section));
    std::vector<std::string> top;
    for (const auto& s : sections())
        if (!s.empty() && section_of(s).empty()) top.push_back("[" + s + "]");
    for (const auto& a : array_names()) top.push_back("[[" + a + "]]");
    fail(where, what + ": accepted top-level keys: " + keys_of_section("") + ", and the tables " + join(top, ", "));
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
    auto where_of = [&](const toml::node& n) { return where_of_node(origins, "particle", n); };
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

// One array of tables ([[wall]], [[outlet]], [[inlet]]) read through its
// entry keys; `given` gets the names each entry gave.
template <class T>
std::vector<T> read_entries(const toml::node& node, const char* array, const std::vector<EntryKey<T>>& keys,
                            Origins& origins, std::vector<std::vector<std::string>>& given,
                            const std::function<T(const toml::table&)>& prototype = {}) {
    auto where_of = [&](const toml::node& n) { return where_of_node(origins, array, n); };
    const toml::array* entries = node.as_array();
    if (!entries || !entries->is_array_of_tables())
        fail(where_of(node), std::string("'") + array + "' must be an array of tables ([[" + array +
                                 "]] entries), got " +
                                 (entries ? std::string("an array of other values") : describe_node(node)));
    std::vector<std::string> names;
    for (const auto& k : keys) names.emplace_back(k.name);
    std::vector<T> out;
    for (std::size_t i = 0; i < entries->size(); ++i) {
        const toml::table& table = *entries->get(i)->as_table();
        const std::string entry = entry_name(array, i);
        T e = prototype ? prototype(table) : T{};
        given.emplace_back();
        for (auto&& [k, value] : table) {
            const std::string name(k.str());
            const std::string where = where_of(value);
            const auto spec = std::find_if(keys.begin(), keys.end(), [&](const auto& c) { return name == c.name; });
            if (spec == keys.end()) {
                const std::string guess = nearest(name, names);
                fail(where, "unknown key '" + name + "' in " + entry +
                                (guess.empty() ? ": accepted " + join(names, ", ") : " (did you mean '" + guess + "'?)"));
            }
            const std::vector<std::string> choices = spec->choices ? spec->choices() : std::vector<std::string>{};
            const std::string what = entry + " " + name;
            const Value v = read_value(what, spec->kind, accepted_text(spec->kind, spec->range, choices), value, where);
            if (spec->kind == Kind::Integer && !spec->range.contains(static_cast<double>(std::get<std::int64_t>(v))))
                fail(where, what + " = " + show(v) + " is out of range: accepted " + spec->range.describe());
            if (!spec->set(e, v))
                fail(where, what + " = " + show(v) + " is not accepted: accepted " +
                                accepted_text(spec->kind, spec->range, choices));
            origins.where[Origins::entry_key(array, i, name)] = where;
            given.back().push_back(name);
        }
        origins.entry_where[array].push_back(where_of(*entries->get(i)));
        out.push_back(std::move(e));
    }
    return out;
}

// A segment takes a and b, a polyline or polygon points: not the other.
void check_wall_keys_given(const std::vector<WallParams>& walls, const std::vector<std::vector<std::string>>& given,
                           const Origins& origins) {
    for (std::size_t i = 0; i < walls.size(); ++i) {
        const auto& g = given[i];
        auto has = [&](const char* k) { return std::find(g.begin(), g.end(), k) != g.end(); };
        const std::string entry = entry_name("wall", i);
        const std::string where = origins.entry_at("wall", i);
        if (walls[i].kind == WallShape::Segment) {
            if (has("points"))
                fail(origins.entry_at("wall", i, "points"),
                     entry + " is a segment and takes a and b, not points: accepted kind = \"polyline\" or "
                             "\"polygon\" for points");
            if (!has("a") || !has("b"))
                fail(where, entry + " is a segment and needs both a and b (end points [x, y], m)");
        } else {
            for (const char* k : {"a", "b"})
                if (has(k))
                    fail(origins.entry_at("wall", i, k),
                         entry + " is a " + to_string(walls[i].kind) + " and takes points, not " + k +
                             ": accepted points = [[x, y], ...] (or kind = \"segment\")");
        }
    }
}

// ---- --set overrides ----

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
    const bool takes_number = spec && spec->kind == Kind::Choice && spec->range.symbol;
    if (!parsed || (wants_string && !o.holder.get("v")->is_string() &&
                    !(takes_number && o.holder.get("v")->is_number()))) {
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
                                         ? ": set it whole, e.g. --set '" + prefix +
                                               (prefix == "particle" ? "=[{x = 0.1, y = 0.2}]'" : "=[{...}]'")
                                         : "";
            fail(o.text, "'" + prefix + "' is " + describe_node(*n) + ", not a table" + hint);
        }
        table = n->as_table();
    }
    o.holder.get("v")->visit([&](auto&& value) { table->insert_or_assign(o.path.back(), value); });
    origins.overridden[o.key] = o.text;
}

// ---- parsing ----

// fluid.flow = "file": the grid is read with the scene, a relative path from
// the scene file's folder (a built-in scene's from the working directory);
// the scene keeps the absolute path, so its scene.toml reads it from anywhere.
void read_flow_file(Scene& scene, const Origins& origins) {
    if (scene.fluid.flow != FlowKind::File) return;
    const std::string where = origins.at_any({"fluid.flow_file", "fluid.flow"});
    if (scene.fluid.flow_file.empty())
        fail(where, "fluid.flow = \"file\" needs fluid.flow_file: accepted the path of a CSV file x,y,ux,uy[,t]");
    namespace fs = std::filesystem;
    fs::path path(scene.fluid.flow_file);
    const bool from_file = !scene.source.empty() && scene.source.rfind("builtin:", 0) != 0 &&
                           scene.source.rfind("--", 0) != 0;
    if (path.is_relative() && from_file) path = fs::path(scene.source).parent_path() / path;
    std::error_code ec;
    const fs::path absolute = fs::absolute(path, ec);
    scene.fluid.flow_file = (ec ? path : absolute).lexically_normal().string();
    scene.fluid.flow_grid = read_flow_grid(scene.fluid.flow_file, where);
}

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
        const std::string where = where_of_node(origins, key, node);
        origins.level[key] = origins.override_of(key).empty() ? 1 : 2;
        const KeySpec* spec = find_key(key);
        if (!spec) unknown_key(key, node.is_table() || node.is_array_of_tables(), where);
        apply(*spec, node, where, scene);
        origins.where[key] = where;
    };

    // a table and the tables inside it ([box] and [box.floor])
    std::function<void(const std::string&, const toml::node&)> read_table = [&](const std::string& name,
                                                                                 const toml::node& node) {
        const toml::table* table = node.as_table();
        if (!table)
            fail(where_of_node(origins, name, node),
                 "'" + name + "' must be a table ([" + name + "]), got " + describe_node(node));
        for (auto&& [k2, node2] : *table) {
            const std::string key = name + "." + std::string(k2.str());
            if (is_section(key) && !find_key(key))
                read_table(key, node2);
            else
                take(key, node2);
        }
    };
    std::vector<std::vector<std::string>> walls_given, unused_given;
    const toml::node* group_node = nullptr;
    for (auto&& [k, node] : root) {
        const std::string name(k.str());
        if (name == "particle") {
            entries = read_particles(node, origins);
        } else if (name == "wall") {
            scene.walls = read_entries(node, "wall", wall_keys(), origins, walls_given);
            check_wall_keys_given(scene.walls, walls_given, origins);
        } else if (name == "outlet") {
            scene.outlets = read_entries(node, "outlet", outlet_keys(), origins, unused_given);
        } else if (name == "inlet") {
            scene.inlets = read_entries(node, "inlet", inlet_keys(), origins, unused_given);
        } else if (name == "group") {
            group_node = &node;  // read once [particles] is known: groups start from it
        } else if (name == "contact") {
            scene.contacts = read_entries(node, "contact", contact_keys(), origins, unused_given);
        } else if (is_section(name)) {
            read_table(name, node);
        } else {
            take(name, node);
        }
    }

    // box.boundary gives each side its kind unless the side's kind is given at
    // its level or a later one (as fluid.preset does below)
    for (int i = 0; i < BoxParams::kSides; ++i) {
        const int level = origins.level_of(std::string("box.") + BoxParams::side_name(i) + ".kind");
        if (level == 0 || level < origins.level_of("box.boundary"))
            scene.box.side(i).kind = default_side_kind(scene.box.boundary);
    }

    // a preset fills density and viscosity not given at its level or later
    if (origins.level_of("fluid.preset") > 0) {
        const FluidPreset preset = *find_fluid_preset(scene.fluid.preset);
        if (origins.level_of("fluid.density") < origins.level_of("fluid.preset")) scene.fluid.density = preset.density;
        if (origins.level_of("fluid.viscosity") < origins.level_of("fluid.preset"))
            scene.fluid.viscosity = preset.viscosity;
    }

    // a [[group]] is a copy of [particles] with the keys it gives; its size
    // keys as a block (given any, the others are the defaults)
    if (group_node) {
        auto prototype = [&scene](const toml::table& table) {
            GroupParams g;
            g.particles = scene.particles;
            bool sizes = false;
            for (auto&& [k, value] : table) sizes |= is_size_key(std::string(k.str()));
            if (sizes) {
                const ParticleParams defaults;
                auto& p = g.particles;
                p.size_distribution = defaults.size_distribution;
                p.radius = defaults.radius;
                p.radius_min = defaults.radius_min;
                p.radius_max = defaults.radius_max;
                p.radii = defaults.radii;
                p.fractions = defaults.fractions;
                p.fraction_by = defaults.fraction_by;
                p.radius_median = defaults.radius_median;
                p.radius_sigma = defaults.radius_sigma;
            }
            return g;
        };
        scene.groups = read_entries<GroupParams>(*group_node, "group", group_keys(), origins, unused_given, prototype);
    }

    // explicit particles: fill in the defaults
    for (auto& e : entries) {
        if (!e.has_radius) e.p.radius = scene.particles.radius;
        if (!e.has_density && !e.has_mass) e.p.density = scene.particles.density;
        scene.explicit_particles.push_back(e.p);
    }

    // rows come at most once a step: a shorter output interval is the step
    // (resolved here, so that scene.toml and summary.json say what was done)
    if (scene.integrator.dt > 0.0 && scene.run.output_interval > 0.0 && scene.run.output_interval < scene.integrator.dt)
        scene.run.output_interval = scene.integrator.dt;

    read_flow_file(scene, origins);
    validate_with_origins(scene, origins);
    return scene;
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

}  // namespace pb
