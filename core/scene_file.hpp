// Scene files: TOML in (with --set overrides), validation, TOML and JSON out.
// The keys, their meanings and accepted values are listed in one table in
// scene_keys.cpp, which drives parsing, unknown-key suggestions, validation,
// the writers and the key reference in assets/scenes/README.md.
//
// Every error is a SceneError whose message is one line: where (file:line,
// "--set key=value", or the file alone), the key, what was wrong and what is
// accepted.
#pragma once

#include "format.hpp"  // quoted_string, for callers that quote scene values
#include "scene.hpp"

#include <string>
#include <vector>

namespace pb {

// Parses TOML text; `source` is the file name used in messages. Then applies
// `overrides`, each "key=value" with a dotted key ("collision.restitution=0.9",
// "forces.gravity=[0,-9.81]", "fluid.preset=water"): the value is read as a
// TOML value, and if that fails, as a string. Then validates.
//
// fluid.preset sets fluid.density and fluid.viscosity unless they are given
// explicitly at the same level or a later one: in the file, an explicit
// density beats the file's preset; a --set preset beats the file's density;
// a --set density beats everything.
//
// [[particle]] entries come out resolved: radius is particles.radius unless
// given; density is particles.density unless density or mass is given; mass
// stays 0 (meaning: from density and shape) unless given.
//
// box.boundary sets every side's kind ([box.left] ... [box.ceiling]) unless
// the side's kind is given at its level or a later one (walls -> wall,
// periodic and lees-edwards -> periodic): a file's side kind beats the file's
// boundary; a --set boundary sets every side again. A side's or a [[wall]]'s
// restitution and friction stay empty unless given (read them through
// Scene::restitution_of / friction_of).
Scene parse_scene(const std::string& toml_text, const std::string& source,
                  const std::vector<std::string>& overrides = {});

// Reads a file (missing or unreadable: SceneError naming it), then parse_scene.
// A file without a `name` key is named after the file's stem.
Scene load_scene_file(const std::string& path, const std::vector<std::string>& overrides = {});

// SCENE on the command line: a path (with a '/' or ending in .toml) is a file;
// a bare word is the name of a built-in scene (builtin_scenes.hpp), else a file
// of that name. Neither: SceneError listing the built-in names. A built-in
// scene's source is "builtin:<name>".
Scene load_scene(const std::string& name_or_path, const std::vector<std::string>& overrides = {});

// Checks ranges and consistency (also after GUI edits). Throws SceneError;
// messages name scene.source when it is set.
void validate_scene(const Scene& scene);

// The fully resolved scene as TOML: every key, fluid density and viscosity
// explicit, every [[particle]], [[wall]], [[outlet]] and [[inlet]] field
// explicit, restitution and friction of sides and walls resolved. parse_scene
// of it gives the same Scene (source aside; an empty restitution or friction
// comes back set to the value it resolved to).
std::string scene_to_toml(const Scene& scene);

// The same as a JSON object (for summary.json).
std::string scene_to_json(const Scene& scene);

// The key reference (Markdown tables: key, type, unit, default, accepted,
// meaning), generated from the key table; assets/scenes/README.md contains it
// verbatim (a test checks).
std::string scene_keys_markdown();

}  // namespace pb
