// Writing scenes: TOML and JSON of the fully resolved scene, and the key
// reference in Markdown, all from the key table (scene_keys.cpp).
#include "scene_file.hpp"

#include "format.hpp"
#include "scene_keys.hpp"

#include <cmath>

namespace pb {

using namespace scene_detail;

namespace {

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
                fields.push_back(quoted_string(leaf_of(spec.key)) + ": " + json_value(spec.get(scene)));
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
