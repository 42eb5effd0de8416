#include "colormap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace pb::render {

namespace {

// Viridis at t = 0, 1/8, ..., 1 (the 9-step sampling of matplotlib's map,
// as commonly published in hex). Linear interpolation between them stays
// within a few units of the full 256-entry map.
constexpr std::uint32_t kViridis[] = {0x440154, 0x472d7b, 0x3b528b, 0x2c728e, 0x21918c,
                                      0x28ae80, 0x5ec962, 0xaddc30, 0xfde725};
// ColorBrewer RdBu, 7 classes, ordered blue (t = 0) to red (t = 1).
constexpr std::uint32_t kBlueRed[] = {0x2166ac, 0x67a9cf, 0xd1e5f0, 0xf7f7f7,
                                      0xfddbc7, 0xef8a62, 0xb2182b};

template <std::size_t N>
Rgb interpolate(const std::uint32_t (&stops)[N], double t) {
    t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
    const double x = t * (N - 1);
    const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(x), N - 2);
    const float f = static_cast<float>(x - i);
    auto channel = [](std::uint32_t c, int shift) { return ((c >> shift) & 0xff) / 255.0f; };
    const std::uint32_t a = stops[i], b = stops[i + 1];
    return {channel(a, 16) + f * (channel(b, 16) - channel(a, 16)),
            channel(a, 8) + f * (channel(b, 8) - channel(a, 8)),
            channel(a, 0) + f * (channel(b, 0) - channel(a, 0))};
}

// Okabe & Ito's colour-blind safe palette, most distinct first, then grey.
constexpr std::uint32_t kGroups[kGroupColors] = {0x56b4e9, 0xe69f00, 0x009e73, 0xf0e442,
                                                 0xcc79a7, 0xd55e00, 0x0072b2, 0xbbbbbb};

}  // namespace

Rgb colormap(Colormap map, double t) {
    switch (map) {
        case Colormap::Groups: {
            // constant blocks, no blending between neighbours
            t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0);
            const int k = std::min(kGroupColors - 1, static_cast<int>(t * kGroupColors));
            const std::uint32_t c = kGroups[k];
            return {((c >> 16) & 0xff) / 255.0f, ((c >> 8) & 0xff) / 255.0f, (c & 0xff) / 255.0f};
        }
        case Colormap::BlueRed: return interpolate(kBlueRed, t);
        case Colormap::Viridis: break;
    }
    return interpolate(kViridis, t);
}

std::array<unsigned char, 256 * 4> colormap_table(Colormap map) {
    std::array<unsigned char, 256 * 4> table{};
    for (int i = 0; i < 256; ++i) {
        const Rgb c = colormap(map, i / 255.0);
        table[i * 4 + 0] = static_cast<unsigned char>(std::lround(c.r * 255.0f));
        table[i * 4 + 1] = static_cast<unsigned char>(std::lround(c.g * 255.0f));
        table[i * 4 + 2] = static_cast<unsigned char>(std::lround(c.b * 255.0f));
        table[i * 4 + 3] = 255;
    }
    return table;
}

}  // namespace pb::render
