// Helpers shared by the render tests: one off-screen renderer for the suite,
// pixel access and colour comparison.
#pragma once

#include "render/offscreen_renderer.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

namespace pbtest {

// Context creation compiles shaders (llvmpipe JIT): share one per suite.
inline pb::render::OffscreenRenderer& renderer() {
    static pb::render::OffscreenRenderer r(320, 240);
    return r;
}

struct Image {
    int w = 0, h = 0;
    std::vector<std::uint8_t> rgba;  // top row first
    std::array<int, 3> at(int x, int y) const {
        const std::size_t i = (static_cast<std::size_t>(y) * w + x) * 4;
        return {rgba[i], rgba[i + 1], rgba[i + 2]};
    }
    // the pixel containing continuous pixel coordinates (x, y)
    std::array<int, 3> at(double x, double y) const {
        return at(static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y)));
    }
};

inline std::array<int, 3> to8(const pb::render::Rgb& c) {
    return {static_cast<int>(std::lround(c.r * 255)), static_cast<int>(std::lround(c.g * 255)),
            static_cast<int>(std::lround(c.b * 255))};
}

inline int distance(const std::array<int, 3>& a, const std::array<int, 3>& b) {
    return std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]);
}

inline bool near(const std::array<int, 3>& a, const std::array<int, 3>& b, int tolerance = 6) {
    return distance(a, b) <= tolerance;
}

inline int brightness(const std::array<int, 3>& a) { return a[0] + a[1] + a[2]; }

}  // namespace pbtest
