// The built-in scenes: the files assets/scenes/<name>.toml, embedded into the
// binary at build time so the program works from any directory. The list and
// its order are set in one place, PB_BUILTIN_SCENES in core/CMakeLists.txt;
// the table is generated from it (core/embed_scenes.cmake).
#pragma once

#include <string>
#include <vector>

namespace pb {

struct BuiltinScene {
    std::string name;  // the file's stem, also its `name` key
    std::string toml;  // the file's text
};

// In the fixed order of PB_BUILTIN_SCENES.
const std::vector<BuiltinScene>& builtin_scenes();

}  // namespace pb
