// The frame overlay (a text box with time, N, Ubar and key parameters) and the
// colour bar, drawn through an ImGui draw list over a ParticleRenderer frame.
#pragma once

#include "particle_renderer.hpp"

#include <imgui.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace pb::render {

// What the caller knows about the run; NaN / empty fields are left out.
struct OverlayInfo {
    std::string title;                   // e.g. the scene name
    double time_s = NAN;                 // simulated time, s
    long long particles = -1;            // N (-1: not shown)
    double ubar = NAN;                   // mean-speed ratio (NaN: undefined, shown as "-")
    bool show_ubar = true;
    double restitution = NAN;            // e
    double friction = NAN;               // f
    std::string fluid;                   // e.g. "water"
    std::vector<std::string> extra;      // more lines, drawn as given
};

// The text box, top-left inside the box.
void draw_overlay(ImDrawList* dl, const BoxView& view, const OverlayInfo& info);
// A vertical colour bar in view's bar rect: the map, min and max and a middle
// tick, labelled "<label> (<unit>)". Nothing if the view has no bar.
void draw_color_bar(ImDrawList* dl, const BoxView& view, const ColorRange& range);

// "12.3", "0.0456", "1.2e-05": compact numbers for labels.
std::string format_number(double value, int significant = 3);

}  // namespace pb::render
