// libFuzzer target for the scene parser and validator: whatever the bytes,
// the result is a scene or one SceneError -- no crash, no hang, no other
// exception. A scene that parses is also built and stepped briefly, so the
// validator's promises (everything it accepts can run) are fuzzed too.
#include "core/scene_file.hpp"
#include "core/simulation.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    pb::Scene scene;
    try {
        scene = pb::parse_scene(text, "fuzz.toml");
    } catch (const pb::SceneError&) {
        return 0;  // a clear error is a correct answer
    }
    // keep each input cheap: few particles, few steps
    if (scene.particles.count > 200 && scene.explicit_particles.empty()) return 0;
    if (scene.explicit_particles.size() > 200) return 0;
    try {
        pb::Simulation sim(scene);
        for (int k = 0; k < 20; ++k) sim.step();
        for (std::size_t i = 0; i < sim.state().size(); ++i)
            if (!std::isfinite(sim.state().position[i].x()) || !std::isfinite(sim.state().velocity[i].y()))
                __builtin_trap();  // an accepted scene must not blow up
    } catch (const pb::SceneError&) {
        // e.g. the particles do not fit the layout: also a clear error
    }
    return 0;
}
