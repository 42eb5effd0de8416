// Internal to the scene-file code (scene_keys.cpp, scene_parse.cpp,
// scene_validate.cpp, scene_write.cpp); the public interface is
// scene_file.hpp.
//
// The key table: every key of a scene file with its type, unit, accepted
// values and meaning, and how to read it from and write it to a Scene. It
// drives parsing, unknown-key suggestions, validation, the writers and the
// key reference in assets/scenes/README.md.
#pragma once

#include "scene.hpp"

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace pb::scene_detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- text helpers -----------------------------------------------------------------

std::string join(const std::vector<std::string>& items, const char* sep);
// "box.floor.kind" -> "kind"; section_of: "box.floor" (the table the key is
// written in; "" for a top-level key)
std::string leaf_of(const std::string& key);
std::string section_of(const std::string& key);
// The candidate nearest to `name`, if it is near enough to be a typo; "" if none.
std::string nearest(const std::string& name, const std::vector<std::string>& candidates);
// Throws SceneError "where: what" ("what" alone when where is empty).
[[noreturn]] void fail(const std::string& where, const std::string& what);

// ---- values -------------------------------------------------------------------------

// Points: an array of [x, y] (polyline vertices); Region: [x0, y0, x1, y1];
// Numbers: an array of any length (a mixture's radii), held as a Region4.
// Names: an array of strings (the groups of a [[contact]]).
enum class Kind { Float, Integer, Boolean, String, Choice, Vector, Points, Region, Numbers, Names };
using Region4 = std::vector<double>;  // 4 numbers (Kind::Region), or any (Kind::Numbers)
using Names = std::vector<std::string>;
using Value = std::variant<double, std::int64_t, bool, std::string, Vec2, std::vector<Vec2>, Region4, Names>;

// A value as messages show it: shortest numbers, quoted strings.
std::string show(const Value& v);

// An interval of accepted numbers; `symbol` names the quantity in messages.
struct Range {
    const char* symbol = nullptr;
    double lo = -kInf;
    double hi = kInf;
    bool lo_open = false;
    bool hi_open = false;

    bool contains(double x) const;
    // "0 <= e <= 1", "f >= 0", "r > 0", "any finite number"
    std::string describe() const;
};

// ---- the keys -----------------------------------------------------------------------

struct KeySpec {
    std::string key;      // dotted: "collision.restitution"
    Kind kind;
    const char* unit;     // "" if none
    const char* meaning;
    Range range;          // Float, Integer
    std::function<std::vector<std::string>()> choices;  // Choice
    std::function<Value(const Scene&)> get;
    std::function<bool(Scene&, const Value&)> set;       // false: not accepted
    const char* default_text = nullptr;  // the README's default when it is not a value (e.g. another key)
};

// Every key of a scene file except those of the arrays of tables ([[particle]],
// [[wall]], ...), in the order of the writers and the README. Sections ([box],
// [box.floor], ...) are the keys without their last part.
const std::vector<KeySpec>& key_table();
const KeySpec* find_key(const std::string& key);
// The tables, in order ("" for the top level).
const std::vector<std::string>& sections();
bool is_section(const std::string& name);
// What a key accepts, as messages and the README say it.
std::string accepted_text(const KeySpec& spec);

// Keys of one [[particle]] entry.
struct ParticleKey {
    const char* name;
    double ExplicitParticle::*field;
    const char* unit;
    Range range;  // for a value given in a file
    const char* default_text;
    const char* meaning;
};
const std::vector<ParticleKey>& particle_keys();
const ParticleKey* find_particle_key(const std::string& name);

// Keys of one entry of [[wall]], [[outlet]] or [[inlet]] (T: WallParams, ...).
template <class T>
struct EntryKey {
    const char* name;
    Kind kind;
    const char* unit;
    Range range;                // Float, Integer
    const char* default_text;   // as the README says it
    const char* meaning;
    std::function<std::vector<std::string>()> choices;  // Choice
    std::function<Value(const Scene&, const T&)> get;   // resolved (e.g. restitution from collision)
    std::function<bool(T&, const Value&)> set;          // false: not accepted
    std::function<bool(const T&)> applies;              // empty: always; else the writers skip it
};
const std::vector<EntryKey<WallParams>>& wall_keys();
const std::vector<EntryKey<OutletParams>>& outlet_keys();
const std::vector<EntryKey<InletParams>>& inlet_keys();
// [[group]]: its own keys (name, region, restitution, friction), then every
// [particles] key but shape (one shape per scene); [[contact]].
const std::vector<EntryKey<GroupParams>>& group_keys();
const std::vector<EntryKey<ContactParams>>& contact_keys();
// The [[group]] keys of the size distribution (given any, the others take
// their defaults rather than [particles]').
bool is_size_key(const std::string& name);
// "[[wall]] #2", for messages (i from 0)
std::string entry_name(const char* array, std::size_t i);
// The accepted text of a kind and range (the README and messages).
std::string accepted_text(Kind kind, const Range& range, const std::vector<std::string>& choices);

// ---- where values came from, for messages -------------------------------------------

struct Origins {
    std::string source;                             // the file, no line
    std::map<std::string, std::string> overridden;  // key or table -> "--set key=value"
    std::map<std::string, std::string> where;       // key -> "file:12" or "--set key=value", once read
    std::map<std::string, int> level;               // key -> 1 file, 2 --set (for fluid.preset precedence)
    std::vector<std::string> particle_where;        // per [[particle]] entry
    std::map<std::string, std::vector<std::string>> entry_where;  // "wall" -> where each entry is

    // Where entry i of an array ("wall") or one of its keys was given; with
    // box_first, a --set of the box size beats it (the likely culprit of a
    // check against the box).
    std::string entry_at(const std::string& array, std::size_t i, const std::string& key = "",
                         bool box_first = false) const;
    static std::string entry_key(const std::string& array, std::size_t i, const std::string& key) {
        return array + "#" + std::to_string(i + 1) + "." + key;
    }

    // The --set that gave `key` or a table containing it; empty if none.
    std::string override_of(const std::string& key) const;
    // Where `key` was given: its line or --set; the file alone if not given.
    std::string at(const std::string& key) const;
    // Where a check involving several keys points: a --set of any of them
    // (the likely culprit), else the first given in the file, else the file.
    std::string at_any(std::initializer_list<const char*> keys) const;
    int level_of(const std::string& key) const;
};

// ---- validation (scene_validate.cpp) ------------------------------------------------

void validate_with_origins(const Scene& scene, const Origins& origins);

// ---- mixtures (scene_validate_mix.cpp) ------------------------------------------------

// How messages name a population's keys and where they point: [particles]
// ("particles.radii") or one [[group]] ("[[group]] #2 radii").
struct PopulationKeys {
    std::function<std::string(const std::string&)> name;   // leaf -> the key as messages say it
    std::function<std::string(const std::string&)> where;  // leaf -> its line or --set
};
// A size distribution that can be drawn: what it needs given, fractions
// summing to 1, a truncation that keeps part of a lognormal.
void check_size_distribution(const Scene& scene, const ParticleParams& population, const PopulationKeys& keys);
// [[group]] entries (names, regions that hold them, sizes, a time-stepped
// integrator), [[contact]] entries (two known groups) and an inlet's group.
void check_groups(const Scene& scene, const Origins& origins);

}  // namespace pb::scene_detail
