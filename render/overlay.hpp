// The frame's info panel (scene, time, N, Ū, e, f, fluid, playback speed, a
// length scale bar and what the light spot on a disk means) and the colour
// bar, drawn through an ImGui draw list over a ParticleRenderer frame. The
// panel goes outside the box -- beside it where the letterbox has room, else
// in a band above or below -- so it never covers particles or the colour bar.
#pragma once

#include "particle_renderer.hpp"

#include <imgui.h>

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace pb::render {

enum class OverlayPlace {
    Auto,    // beside the box (left) if there is room, else above it
    Side,    // left of the box; above it if it does not fit
    Top,     // a band above the box
    Bottom,  // a band below the box
    Off,     // no panel
};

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
    std::string playback;                // e.g. "video: 1× real time"
    std::vector<std::string> extra;      // more lines, drawn as given
    OverlayPlace place = OverlayPlace::Auto;
    bool scale_bar = true;               // a 1-2-5 length bar in box units
    bool spot_note = true;               // "spot = rotation angle", with a sample disk
};

// Where the panel goes and what it holds; from plan_overlay.
struct OverlayPlan {
    enum Kind { None, Side, Top, Bottom } kind = None;
    bool compact = false;                // small image: t, N, Ū, playback and the scale bar only
    float px = 13.0f;                    // text size
    float line_h = 16.0f;                // px per row
    struct Item {
        enum Type { Title, Text, Scale, Spot } type = Text;
        std::string text;
        float width = 0;                 // px
    };
    std::vector<Item> items;
    std::vector<std::vector<std::size_t>> rows;  // bands: item indices per row; side: one item per row
    float width = 0, height = 0;         // the panel, px
};

// Decides the panel's place and reserves its room in `options` (the
// reserve_* fields), before the frame is drawn. Measures text, so it needs a
// current ImGui context with a built font atlas.
OverlayPlan plan_overlay(const pb::BoxParams& box, int width_px, int height_px, const OverlayInfo& info,
                         DrawOptions& options);
// The panel's rectangle in a frame drawn with the planned options (all zero
// for None): x0, y0, x1, y1 in px.
void overlay_rect(const BoxView& view, const OverlayPlan& plan, float rect[4]);
// Draws the planned panel next to view's box.
void draw_overlay(ImDrawList* dl, const BoxView& view, const OverlayInfo& info, const OverlayPlan& plan);

// A vertical colour bar in view's bar rect: the map, 1-2-5 ticks with
// uniformly formatted numbers, labelled "<label>" / "(<unit>)" above it.
// Nothing if the view has no bar.
void draw_color_bar(ImDrawList* dl, const BoxView& view, const ColorRange& range);

// The length of the scale bar for `scale` px per metre: the largest 1-2-5
// multiple of a power of ten that is at most max_px long.
double scale_bar_length(double scale_px_per_m, double max_px);
// "5 cm", "1 m", "200 mm", "2 km": a length in the unit that keeps it >= 1.
std::string format_length(double metres);

// The top of an automatic colour scale: the `fraction` quantile of the
// values (e.g. 0.98 of the speeds; outliers saturate instead of squashing the
// rest), rounded up to 1, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 x 10^k. 0 if all are 0.
double robust_top(std::vector<double> values, double fraction = 0.98);
double round_up_nice(double v);

// "12.3", "0.0456", "1.2e-05": compact numbers for labels.
std::string format_number(double value, int significant = 3);

}  // namespace pb::render
