// Writing scenes: TOML and JSON of the fully resolved scene, and the key
// reference in Markdown, all from the key table (scene_keys.cpp).
#include "scene_file.hpp"

#include "format.hpp"
#include "scene_keys.hpp"

#include <cmath>
#include <functional>

namespace pb {

using namespace scene_detail;

namespace {

// A value as TOML (number_text: "nan" there, "null" in JSON, for a value
// that validation would reject anyway).
std::string value_text(const Value& v, std::string (*number_text)(double)) {
    auto vec = [&](const Vec2& g) { return "[" + number_text(g.x()) + ", " + number_text(g.y()) + "]"; };
    if (const double* x = std::get_if<double>(&v)) return number_text(*x);
    if (const Vec2* g = std::get_if<Vec2>(&v)) return vec(*g);
    if (const auto* points = std::get_if<std::vector<Vec2>>(&v)) {
        std::vector<std::string> items;
        for (const auto& p : *points) items.push_back(vec(p));
        return "[" + join(items, ", ") + "]";
    }
    if (const auto* numbers = std::get_if<Region4>(&v)) {
        std::vector<std::string> items;
        for (const double x : *numbers) items.push_back(number_text(x));
        return "[" + join(items, ", ") + "]";
    }
    return show(v);
}
std::string toml_text_of(double x) { return std::isfinite(x) ? format_float(x) : "nan"; }
std::string json_text_of(double x) { return std::isfinite(x) ? format_float(x) : "null"; }
std::string value_text(const Value& v) { return value_text(v, toml_text_of); }

// One entry of [[wall]], [[outlet]] or [[inlet]] as (key, value) pairs:
// every key that applies to it, resolved.
template <class T>
std::vector<std::pair<std::string, Value>> entry_fields(const Scene& s, const T& e,
                                                        const std::vector<EntryKey<T>>& keys) {
    std::vector<std::pair<std::string, Value>> out;
    for (const auto& k : keys)
        if (!k.applies || k.applies(e)) out.emplace_back(k.name, k.get(s, e));
    return out;
}

template <class T>
void entries_toml(std::string& out, const Scene& s, const char* array, const std::vector<T>& entries,
                  const std::vector<EntryKey<T>>& keys) {
    for (const auto& e : entries) {
        out += std::string("\n[[") + array + "]]\n";
        for (const auto& [name, v] : entry_fields(s, e, keys)) out += name + " = " + value_text(v) + "\n";
    }
}

template <class T>
std::string entries_json(const Scene& s, const char* array, const std::vector<T>& entries,
                         const std::vector<EntryKey<T>>& keys) {
    std::vector<std::string> items;
    for (const auto& e : entries) {
        std::vector<std::string> fields;
        for (const auto& [name, v] : entry_fields(s, e, keys))
            fields.push_back(quoted_string(name) + ": " + value_text(v, json_text_of));
        items.push_back("{" + join(fields, ", ") + "}");
    }
    return quoted_string(array) + ": [" + (items.empty() ? "" : "\n    " + join(items, ",\n    ") + "\n  ") + "]";
}

// The README's type column.
const char* kind_name(Kind kind) {
    static const char* const names[] = {"float",  "integer", "boolean", "string", "string", "[float, float]",
                                        "[[float, float], ...]", "[float, float, float, float]", "[float, ...]",
                                        "[string, ...]"};
    return names[static_cast<int>(kind)];
}

template <class T>
std::string entries_markdown(const char* array, const std::vector<EntryKey<T>>& keys) {
    auto cell = [](const std::string& s) {
        std::string out;
        for (const char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
        return out;
    };
    std::string out = std::string("### [[") + array + "]] (each entry)\n\n";
    out += "| key | type | unit | default | accepted | meaning |\n| --- | --- | --- | --- | --- | --- |\n";
    for (const auto& k : keys) {
        const std::vector<std::string> choices = k.choices ? k.choices() : std::vector<std::string>{};
        out += std::string("| `") + k.name + "` | " + kind_name(k.kind) + " | " + k.unit + " | `" +
               k.default_text + "` | " + cell(accepted_text(k.kind, k.range, choices)) + " | " + cell(k.meaning) +
               " |\n";
    }
    return out;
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
    entries_toml(out, scene, "wall", scene.walls, wall_keys());
    entries_toml(out, scene, "outlet", scene.outlets, outlet_keys());
    entries_toml(out, scene, "inlet", scene.inlets, inlet_keys());
    entries_toml(out, scene, "group", scene.groups, group_keys());
    entries_toml(out, scene, "contact", scene.contacts, contact_keys());
    return out;
}

std::string scene_to_json(const Scene& scene) {
    auto number = json_text_of;
    // a section's members, its subsections ([box.floor]) nested as objects
    std::function<std::vector<std::string>(const std::string&, const std::string&)> fields_of =
        [&](const std::string& section, const std::string& indent) {
            std::vector<std::string> fields;
            for (const auto& spec : key_table())
                if (section_of(spec.key) == section)
                    fields.push_back(quoted_string(leaf_of(spec.key)) + ": " + value_text(spec.get(scene), json_text_of));
            for (const auto& sub : sections())
                if (!section.empty() && !sub.empty() && section_of(sub) == section)
                    fields.push_back(quoted_string(leaf_of(sub)) + ": {\n" + indent + "    " +
                                     join(fields_of(sub, indent + "  "), (",\n" + indent + "    ").c_str()) + "\n" + indent +
                                     "  }");
            return fields;
        };
    std::vector<std::string> members;
    for (const auto& section : sections()) {
        if (!section_of(section).empty()) continue;  // nested in its table
        const std::vector<std::string> fields = fields_of(section, "  ");
        if (section.empty())
            members.insert(members.end(), fields.begin(), fields.end());
        else
            members.push_back(quoted_string(section) + ": {\n    " + join(fields, ",\n    ") + "\n  }");
    }
    std::vector<std::string> entries;
    for (const auto& p : scene.explicit_particles) {
        std::vector<std::string> fields;
        for (const auto& [name, x] : particle_fields(scene, p)) fields.push_back(quoted_string(name) + ": " + number(x));
        entries.push_back("{" + join(fields, ", ") + "}");
    }
    members.push_back("\"particle\": [" + (entries.empty() ? "" : "\n    " + join(entries, ",\n    ") + "\n  ") + "]");
    members.push_back(entries_json(scene, "wall", scene.walls, wall_keys()));
    members.push_back(entries_json(scene, "outlet", scene.outlets, outlet_keys()));
    members.push_back(entries_json(scene, "inlet", scene.inlets, inlet_keys()));
    // only when there are some, so that summaries of other scenes stay as they were
    if (!scene.groups.empty()) members.push_back(entries_json(scene, "group", scene.groups, group_keys()));
    if (!scene.contacts.empty()) members.push_back(entries_json(scene, "contact", scene.contacts, contact_keys()));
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
            std::string def = spec.default_text ? std::string(spec.default_text)
                                                : "`" + value_text(spec.get(defaults)) + "`";
            if (spec.key == "name") def += " (or the file's stem)";
            out += "| `" + spec.key + "` | " + kind_name(spec.kind) + " | " + spec.unit + " | " +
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
    out += "\n" + entries_markdown("wall", wall_keys());
    out += "\n" + entries_markdown("outlet", outlet_keys());
    out += "\n" + entries_markdown("inlet", inlet_keys());
    out += "\n" + entries_markdown("group", group_keys());
    out += "\n" + entries_markdown("contact", contact_keys());
    return out;
}


}  // namespace pb
