// The frame's info panel (outside the box, never over the colour bar), its
// scale bar, the colour bar's caption and ticks, and plot legends that keep
// off the curves, checked on rendered pixels.
#include "render_test_util.hpp"

#include "render/text.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

using namespace pb::render;
using pbtest::Image;

namespace {

OverlayInfo full_info(OverlayPlace place) {
    OverlayInfo info;
    info.title = "friction";
    info.time_s = 1.25;
    info.particles = 35;
    info.ubar = 0.5;
    info.restitution = 0.8;
    info.friction = 0.5;
    info.fluid = "water";
    info.playback = "video: real time";
    info.place = place;
    return info;
}

struct Rect {
    double x0, y0, x1, y1;
    bool overlaps(const Rect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

// Light (text / scale bar) pixels in a rectangle.
int light_pixels(const Image& img, const Rect& r) {
    int n = 0;
    for (int y = std::max(0, int(r.y0)); y < std::min(img.h, int(std::ceil(r.y1))); ++y)
        for (int x = std::max(0, int(r.x0)); x < std::min(img.w, int(std::ceil(r.x1))); ++x)
            if (pbtest::brightness(img.at(x, y)) > 450) ++n;
    return n;
}

}  // namespace

TEST_CASE("the info panel stays outside the box and off the colour bar at every size and place") {
    pb::BoxParams box;  // 1 x 1 m, empty: any light pixel inside would be the panel's
    pb::State empty;
    DrawOptions o;
    o.color_mode = ColorMode::Speed;
    o.speed_max = 0.1;
    struct Case {
        int w, h;
        double box_h;
        OverlayPlace place;
    };
    const Case cases[] = {{1280, 720, 1.0, OverlayPlace::Auto}, {1280, 720, 2.0, OverlayPlace::Auto},
                          {320, 240, 1.0, OverlayPlace::Auto},  {320, 240, 2.0, OverlayPlace::Auto},
                          {1280, 720, 1.0, OverlayPlace::Top},  {1280, 720, 1.0, OverlayPlace::Bottom},
                          {720, 1280, 1.0, OverlayPlace::Side}, {640, 480, 1.0, OverlayPlace::Auto}};
    for (const Case& c : cases) {
        CAPTURE(c.w);
        CAPTURE(c.h);
        CAPTURE(c.box_h);
        CAPTURE(static_cast<int>(c.place));
        box.height = c.box_h;
        const OverlayInfo info = full_info(c.place);
        const Image img{c.w, c.h, pbtest::renderer().render_frame_rgba(empty, box, o, &info, c.w, c.h)};
        const BoxView v = pbtest::renderer().last_view();
        const OverlayPlan& plan = pbtest::renderer().last_overlay();
        REQUIRE(plan.kind != OverlayPlan::None);
        float r[4];
        overlay_rect(v, plan, r);
        const Rect panel{r[0], r[1], r[2], r[3]};
        // the box with its walls, and the colour bar strip with its caption and tick labels
        const Rect walls{v.left - v.wall_px, v.top - v.wall_px, v.right + v.wall_px, v.bottom + v.wall_px};
        const Rect bar{v.bar_x0, v.top, double(c.w), v.bar_y1 + v.font_px};
        CHECK_FALSE(panel.overlaps(walls));
        CHECK_FALSE(panel.overlaps(bar));
        CHECK(panel.x0 >= 0);
        CHECK(panel.y0 >= 0);
        CHECK(panel.x1 <= c.w);
        CHECK(panel.y1 <= c.h);
        // pixels: the box interior is untouched background, the panel has text
        const auto bg = pbtest::to8(o.background);
        int foreign = 0;
        for (int y = int(std::ceil(v.top)); y < int(v.bottom); ++y)
            for (int x = int(std::ceil(v.left)); x < int(v.right); ++x)
                if (!pbtest::near(img.at(x, y), bg)) ++foreign;
        CHECK(foreign == 0);
        CHECK(light_pixels(img, panel) > 100);
        // the colour bar keeps its caption ("speed" / "(m/s)") above the bar
        CHECK(light_pixels(img, Rect{v.bar_x0, v.top, v.bar_x0 + 5 * v.font_px, v.bar_y0 - 1}) > 20);
        // small frames get the compact panel, large ones the full one
        CHECK(plan.compact == (std::min(c.w, c.h) < 400));
        if (c.w == 1280 && c.h == 720 && c.place == OverlayPlace::Auto) CHECK(plan.kind == OverlayPlan::Side);
        if (c.place == OverlayPlace::Top) CHECK(plan.kind == OverlayPlan::Top);
        if (c.place == OverlayPlace::Bottom) CHECK(plan.kind == OverlayPlan::Bottom);
    }
    // off: no panel, the box as large as without one
    OverlayInfo off = full_info(OverlayPlace::Off);
    box.height = 1.0;
    pbtest::renderer().render_frame_rgba(empty, box, o, &off, 640, 480);
    CHECK(pbtest::renderer().last_overlay().kind == OverlayPlan::None);
    const BoxView plain = fit_box(box, 640, 480, o);
    CHECK(pbtest::renderer().last_view().scale == doctest::Approx(plain.scale));
}

TEST_CASE("the scale bar is drawn at the length it states") {
    CHECK(scale_bar_length(100.0, 50.0) == doctest::Approx(0.5));   // 100 px/m, 50 px: 0.5 m
    CHECK(scale_bar_length(1000.0, 65.0) == doctest::Approx(0.05));
    CHECK(scale_bar_length(1000.0, 250.0) == doctest::Approx(0.2));
    CHECK(format_length(0.05) == "5 cm");
    CHECK(format_length(0.2) == "20 cm");
    CHECK(format_length(1.0) == "1 m");
    CHECK(format_length(0.002) == "2 mm");

    pb::BoxParams box;
    pb::State empty;
    DrawOptions o;
    OverlayInfo info = full_info(OverlayPlace::Auto);
    const Image img{1280, 720, pbtest::renderer().render_frame_rgba(empty, box, o, &info, 1280, 720)};
    const BoxView v = pbtest::renderer().last_view();
    const OverlayPlan& plan = pbtest::renderer().last_overlay();
    float r[4];
    overlay_rect(v, plan, r);
    const double want = scale_bar_length(v.scale, 5.0 * plan.px) * v.scale;
    CHECK(want > 2 * plan.px);
    // the longest run of light pixels on a row of the panel is the bar
    int longest = 0;
    for (int y = int(r[1]); y < int(r[3]); ++y) {
        int run = 0;
        for (int x = int(r[0]); x < int(r[2]); ++x) {
            run = pbtest::brightness(img.at(x, y)) > 450 ? run + 1 : 0;
            longest = std::max(longest, run);
        }
    }
    CHECK(longest == doctest::Approx(want).epsilon(0.05));
    // without the bar no run is that long
    info.scale_bar = false;
    const Image none{1280, 720, pbtest::renderer().render_frame_rgba(empty, box, o, &info, 1280, 720)};
    int longest_none = 0;
    for (int y = int(r[1]); y < int(r[3]); ++y) {
        int run = 0;
        for (int x = int(r[0]); x < int(r[2]); ++x) {
            run = pbtest::brightness(none.at(x, y)) > 450 ? run + 1 : 0;
            longest_none = std::max(longest_none, run);
        }
    }
    CHECK(longest_none < want * 0.5);
}

TEST_CASE("the automatic colour scale: a quantile rounded up to a nice value") {
    CHECK(round_up_nice(0.123) == doctest::Approx(0.15));
    CHECK(round_up_nice(0.1) == doctest::Approx(0.1));
    CHECK(round_up_nice(7.0) == doctest::Approx(8.0));
    CHECK(round_up_nice(0.0) == 0.0);
    std::vector<double> v(1000, 0.01);
    v[0] = 50.0;  // one outlier does not set the scale
    CHECK(robust_top(v) == doctest::Approx(0.01));
    for (int i = 0; i < 1000; ++i) v[i] = i * 0.001;  // 0 .. 0.999
    CHECK(robust_top(v) == doctest::Approx(1.0));
    CHECK(robust_top({}) == 0.0);
}

TEST_CASE("tick labels: 1-2-5 steps and one format per axis") {
    auto is_125 = [](double step) {
        const double m = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
        return std::abs(m - 1) < 1e-6 || std::abs(m - 2) < 1e-6 || std::abs(m - 5) < 1e-6 || std::abs(m - 10) < 1e-6;
    };
    const double ranges[][2] = {{0, 0.0599}, {0, 0.119}, {0, 2.4e-9}, {-3.3, 17.2}, {1e5, 3.7e5}, {0.95, 1.02}};
    for (const auto& rg : ranges) {
        CAPTURE(rg[0]);
        CAPTURE(rg[1]);
        for (int target : {3, 5, 8}) {
            const auto t = nice_ticks(rg[0], rg[1], target, false);
            REQUIRE(t.size() >= 2);
            const double step = t[1] - t[0];
            CHECK(is_125(step));
            for (double x : t) CHECK(std::abs(x / step - std::round(x / step)) < 1e-6);  // multiples of the step
            int e = 0;
            const auto labels = format_ticks(t, false, &e);
            // same number of decimals on every label
            auto decimals = [](const std::string& s) {
                const auto dot = s.find('.');
                return dot == std::string::npos ? 0 : int(s.size() - dot - 1);
            };
            for (const auto& l : labels) {
                CAPTURE(l);
                CHECK(decimals(l) == decimals(labels.front()));
                CHECK(l.find('e') == std::string::npos);  // a common power of ten instead
                CHECK(l != "-0");
            }
            // the labels read back as the ticks
            for (std::size_t i = 0; i < t.size(); ++i)
                CHECK(std::stod(labels[i]) * std::pow(10.0, e) == doctest::Approx(t[i]).epsilon(1e-9).scale(step));
        }
    }
    // without a multiplier: scientific, all alike
    const auto sci = format_ticks({0, 1e-9, 2e-9}, false);
    CHECK(sci[0] == "0e-09");  // zero in the same form
    CHECK(sci[2] == "2e-09");
}

TEST_CASE("typography: Unicode where the font has it, ASCII stand-ins otherwise") {
    CHECK(typeset("Ubar = 0.2") == "\xC5\xAA = 0.2");
    CHECK(typeset("mean +- 1 sd") == "mean \xC2\xB1 1 sd");
    CHECK(typeset("g (m/s2), rho (kg/m3)") == "g (m/s\xC2\xB2), rho (kg/m\xC2\xB3)");
    CHECK(typeset("tau = 3 s, status") == "\xCF\x84 = 3 s, status");
    CHECK(typeset("Ubarx") == "Ubarx");  // whole words only
    // a font without U macron (ImGui's built-in one) gets "Ubar" back, not "?"
    ImFontAtlas atlas;
    ImFont* builtin = atlas.AddFontDefault();
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    atlas.GetTexDataAsAlpha8(&pixels, &w, &h);
    CHECK_FALSE(has_glyph(builtin, 0x016A));
    CHECK(displayable(builtin, "\xC5\xAA = 0.5 \xC2\xB1 0.1") == "Ubar = 0.5 \xC2\xB1 0.1");  // the built-in font has Latin-1
}

TEST_CASE("a legend never covers a curve: an empty corner, else outside the data area") {
    for (int layout_case = 0; layout_case < 2; ++layout_case) {
        CAPTURE(layout_case);
        PlotSpec spec;
        spec.title = "energy";
        spec.x.label = "t (s)";
        spec.y.label = "energy (J)";
        const ImU32 colors[] = {IM_COL32(200, 0, 0, 255), IM_COL32(0, 0, 200, 255), IM_COL32(0, 150, 0, 255)};
        for (int k = 0; k < 3; ++k) {
            PlotCurve c;
            c.name = k == 0 ? "total (kinetic + potential)" : k == 1 ? "potential" : "kinetic";
            c.color = colors[k];
            for (int i = 0; i <= 300; ++i) {
                const double t = i / 100.0;
                c.x.push_back(t);
                // case 0: curves fill the top corners, bottom-right is free;
                // case 1: curves pass through all four corners
                const double y = layout_case == 0 ? 10 - 3 * t * (k + 1) / 3 + (k == 2 ? -6 + 2 * t : 0)
                                                  : (k == 0 ? 10 - 10 * t / 3 : k == 1 ? 10 * t / 3 : 5 + 5 * std::cos(t * 3));
                c.y.push_back(std::max(layout_case == 0 ? 2.0 : -1.0, y));
            }
            spec.curves.push_back(c);
        }
        if (layout_case == 1) {
            spec.curves[2].x = {0.0, 3.0};
            spec.curves[2].y = {0.0, 10.0};
            PlotCurve d;
            d.name = "translational";
            d.dashed = true;
            d.x = {0.0, 3.0};
            d.y = {10.0, 0.0};
            d.color = IM_COL32(200, 0, 200, 255);
            spec.curves.push_back(d);
            PlotCurve bottom;
            bottom.name = "rotational";
            bottom.color = IM_COL32(230, 120, 0, 255);
            bottom.x = {0.0, 3.0};
            bottom.y = {-1.0, -1.0};
            spec.curves.push_back(bottom);
            PlotCurve top = bottom;
            top.name = "top";
            top.y = {11.0, 11.0};
            spec.curves.push_back(top);
        }
        PlotTransform T;
        const auto with = pbtest::renderer().render_plot_rgba(spec, 900, 600, &T);
        REQUIRE(T.legend.width() > 0);
        CHECK(T.legend_outside == (layout_case == 1));
        // outside: right of the data area (curves are clipped to it)
        if (T.legend_outside) CHECK(T.legend.x0 >= T.area.x1);
        // the same plot without the legend (inside, the layout is the same):
        // no curve pixel inside the legend's box
        spec.legend = false;
        if (!T.legend_outside) CHECK(plot_transform(PixelRect{0, 0, 900, 600}, spec).area.x1 == T.area.x1);
        const Image bare{900, 600, pbtest::renderer().render_plot_rgba(spec, 900, 600)};
        int curve_px = 0;
        for (int y = int(T.legend.y0); y < int(std::ceil(T.legend.y1)); ++y)
            for (int x = int(T.legend.x0); x < int(std::ceil(T.legend.x1)); ++x) {
                const auto p = bare.at(x, y);
                // curves are saturated; grid, frame and text are grey
                if (std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 60) ++curve_px;
            }
        if (!T.legend_outside) CHECK(curve_px == 0);
        // and the legend was drawn there (its samples in the curve colours)
        const Image img{900, 600, with};
        int drawn = 0;
        for (int y = int(T.legend.y0); y < int(T.legend.y1); ++y)
            for (int x = int(T.legend.x0); x < int(T.legend.x1); ++x)
                if (pbtest::distance(img.at(x, y), {200, 0, 0}) < 60) ++drawn;
        CHECK(drawn > 10);
    }
}

TEST_CASE("the threshold label moves off the tau line and the legend") {
    // tau near the right end, where the threshold's label used to sit
    PlotSpec spec;
    spec.x.label = "t (s)";
    spec.y.label = "Ubar";
    PlotCurve c;
    c.name = "Ubar";
    for (int i = 0; i <= 100; ++i) {
        c.x.push_back(i * 0.1);
        c.y.push_back(1.0 - 0.08 * i * 0.1);
    }
    spec.curves.push_back(c);
    spec.legend = false;
    spec.x.min = 0.0;
    spec.x.max = 10.6;
    for (double tau : {10.0, 10.3, 0.3, 5.0}) {
        CAPTURE(tau);
        spec.ref_lines = {{0.2, "Ubar = 0.2", 0}};
        spec.markers = {{tau, "tau = " + std::to_string(tau) + " s", 0}};
        PlotTransform T;
        pbtest::renderer().render_plot_rgba(spec, 900, 600, &T);
        REQUIRE(T.labels.size() == 2);
        const PixelRect& ref = T.labels[0];
        const double mx = T.pixel_x(tau);
        CHECK_FALSE((mx > ref.x0 - 2 && mx < ref.x1 + 2));  // the dashed tau line misses the label
        // the label sits next to its line
        const double ly = T.pixel_y(0.2);
        CHECK(std::min(std::abs(ref.y1 - ly), std::abs(ref.y0 - ly)) < 6);
        // and the two labels do not overlap
        const PixelRect& m = T.labels[1];
        CHECK_FALSE((ref.x0 < m.x1 && m.x0 < ref.x1 && ref.y0 < m.y1 && m.y0 < ref.y1));
    }
}
