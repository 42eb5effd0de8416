// Colour maps for particle colouring and colour bars, evaluated on the CPU
// from published control points (the GPU samples a 256-entry table of them).
#pragma once

#include <array>

namespace pb::render {

struct Rgb {
    float r = 0, g = 0, b = 0;  // [0, 1], sRGB-encoded
};

enum class Colormap {
    Viridis,   // perceptually uniform sequential (matplotlib's default): speed
    BlueRed,   // diverging blue - white - red (ColorBrewer RdBu): signed spin
    Groups,    // categorical (Okabe-Ito, colour-blind safe): population k at t = (k + 1/2) / kGroupColors
};

// Distinct colours of the group palette; population k takes colour k mod this.
constexpr int kGroupColors = 8;

// The colour at t in [0, 1] (clamped): piecewise linear between control points.
Rgb colormap(Colormap map, double t);

// 256 RGBA8 entries of the map, for a GL texture.
std::array<unsigned char, 256 * 4> colormap_table(Colormap map);

}  // namespace pb::render
