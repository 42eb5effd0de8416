#include "commands.hpp"

#include "core/builtin_scenes.hpp"
#include "core/scene_file.hpp"

#include <cstdio>

namespace pb {

int scenes_command(const std::string& name) {
    if (!name.empty()) {
        std::string names;
        for (const auto& builtin : builtin_scenes()) {
            if (builtin.name == name) {
                std::fputs(builtin.toml.c_str(), stdout);
                return 0;
            }
            names += (names.empty() ? "" : " | ") + builtin.name;
        }
        throw SceneError("scenes " + name + ": no built-in scene of that name: accepted " + names);
    }
    for (const auto& builtin : builtin_scenes()) {
        const Scene scene = parse_scene(builtin.toml, "builtin:" + builtin.name);
        std::printf("%-16s %s\n", builtin.name.c_str(), scene.description.c_str());
    }
    return 0;
}

}  // namespace pb
