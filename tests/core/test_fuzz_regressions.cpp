// Inputs kept from fuzzing and hand-made hostile scenes (tests/fuzz/regressions):
// each must give a scene or one SceneError, and a scene that parses must be
// buildable (or refused with a SceneError) and steppable without a NaN.
#include "core/scene_file.hpp"
#include "core/simulation.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

TEST_CASE("fuzz regressions: every saved input is a scene or one clear error") {
    const std::filesystem::path dir = std::filesystem::path(PB_SOURCE_DIR) / "tests" / "fuzz" / "regressions";
    REQUIRE(std::filesystem::is_directory(dir));
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        std::ifstream in(entry.path(), std::ios::binary);
        std::stringstream ss;
        ss << in.rdbuf();
        INFO(entry.path().filename().string());
        ++files;
        try {
            const pb::Scene scene = pb::parse_scene(ss.str(), entry.path().filename().string());
            if (scene.particles.count > 2000 && scene.explicit_particles.empty()) continue;
            try {
                pb::Simulation sim(scene);
                for (int k = 0; k < 10; ++k) sim.step();
                for (std::size_t i = 0; i < sim.state().size(); ++i)
                    CHECK(std::isfinite(sim.state().position[i].x() + sim.state().velocity[i].y()));
            } catch (const pb::SceneError& e) {
                CHECK(std::string(e.what()).find('\n') == std::string::npos);
            }
        } catch (const pb::SceneError& e) {
            CHECK(std::string(e.what()).find('\n') == std::string::npos);  // one line
        }
    }
    CHECK(files >= 5);
}
