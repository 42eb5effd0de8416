#include "commands.hpp"

#include "core/builtin_scenes.hpp"
#include "core/scene_file.hpp"

#include <cstdio>

namespace pb {

int scenes_command() {
    for (const auto& builtin : builtin_scenes()) {
        const Scene scene = parse_scene(builtin.toml, "builtin:" + builtin.name);
        std::printf("%-16s %s\n", builtin.name.c_str(), scene.description.c_str());
    }
    return 0;
}

}  // namespace pb
