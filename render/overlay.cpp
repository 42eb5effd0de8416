#include "overlay.hpp"

#include "plot.hpp"
#include "text.hpp"

#include <algorithm>
#include <cstdio>

namespace pb::render {

namespace {

ImU32 to_u32(const Rgb& c, float alpha = 1.0f) {
    return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, alpha));
}

constexpr ImU32 kText = IM_COL32(235, 235, 235, 255);
constexpr ImU32 kTitle = IM_COL32(255, 225, 150, 255);
constexpr ImU32 kDim = IM_COL32(185, 185, 190, 255);

// Below this image side the panel is compact (320x240 has room for one or
// two rows, not seven).
constexpr int kCompactSide = 400;

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

// What the scale bar item reserves: a bar of up to 5 em and its label.
float scale_item_width(float px) { return 5.0f * px + 0.5f * px + text_size(px, "500 mm").x; }
// The sample disk of the spot note and the text after it.
const char* kSpotText = "spot: rotation angle";
float spot_item_width(float px) { return 1.3f * px + text_size(px, kSpotText).x; }

}  // namespace

std::string format_number(double value, int significant) {
    if (!std::isfinite(value)) return "-";
    char buf[64];
    const double a = std::abs(value);
    if (a != 0.0 && (a < 1e-3 || a >= 1e5))
        std::snprintf(buf, sizeof buf, "%.*e", std::max(0, significant - 1), value);
    else
        std::snprintf(buf, sizeof buf, "%.*g", significant, value);
    return buf;
}

double scale_bar_length(double scale, double max_px) {
    if (!(scale > 0) || !(max_px > 0)) return 0.0;
    const double max_m = max_px / scale;
    const double mag = std::pow(10.0, std::floor(std::log10(max_m)));
    for (double m : {5.0, 2.0, 1.0})
        if (m * mag <= max_m * (1 + 1e-9)) return m * mag;
    return mag;
}

std::string format_length(double m) {
    if (!(m > 0)) return "0 m";
    if (m >= 1000) return fmt("%g km", m / 1000);
    if (m >= 1) return fmt("%g m", m);
    if (m >= 0.01) return fmt("%g cm", std::round(m * 1e4) / 100);
    if (m >= 0.001) return fmt("%g mm", std::round(m * 1e6) / 1000);
    return fmt("%g \xC2\xB5m", std::round(m * 1e9) / 1000);
}

double round_up_nice(double v) {
    if (!(v > 0) || !std::isfinite(v)) return 0.0;
    const double mag = std::pow(10.0, std::floor(std::log10(v)));
    for (double m : {1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0})
        if (m * mag >= v * (1 - 1e-12)) return m * mag;
    return 10 * mag;
}

double robust_top(std::vector<double> values, double fraction) {
    values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }),
                 values.end());
    if (values.empty()) return 0.0;
    const std::size_t k = std::min(values.size() - 1,
                                   static_cast<std::size_t>(std::ceil(fraction * values.size())) - (fraction > 0 ? 1 : 0));
    std::nth_element(values.begin(), values.begin() + k, values.end());
    return round_up_nice(values[k]);
}

OverlayPlan plan_overlay(const pb::BoxParams& box, int w, int h, const OverlayInfo& info, DrawOptions& options) {
    OverlayPlan plan;
    options.reserve_left = options.reserve_top = options.reserve_bottom = 0.0;
    if (info.place == OverlayPlace::Off) return plan;
    plan.compact = std::min(w, h) < kCompactSide;
    const float px = frame_font_px(w, h);
    plan.px = px;
    plan.line_h = std::round(px * 1.3f);
    const bool compact = plan.compact;

    using Item = OverlayPlan::Item;
    auto text = [&](Item::Type type, const std::string& s) { plan.items.push_back({type, s, text_size(px, s).x}); };
    if (!compact && !info.title.empty()) text(Item::Title, info.title);
    if (std::isfinite(info.time_s)) text(Item::Text, fmt(compact ? "t = %.2f s" : "t = %.3f s", info.time_s));
    if (info.particles >= 0) text(Item::Text, "N = " + std::to_string(info.particles));
    if (info.show_ubar)
        text(Item::Text, std::isfinite(info.ubar) ? "\xC5\xAA = " + fmt("%.3f", info.ubar) : "\xC5\xAA undefined");
    if (!compact) {
        std::string params;
        if (std::isfinite(info.restitution)) params += "e = " + format_number(info.restitution);
        if (std::isfinite(info.friction))
            params += (params.empty() ? "" : "   ") + std::string("f = ") + format_number(info.friction);
        if (!params.empty()) text(Item::Text, params);
        if (!info.fluid.empty()) text(Item::Text, info.fluid == "none" ? "no fluid" : "fluid: " + info.fluid);
        for (const auto& e : info.extra) text(Item::Text, e);
    }
    if (!info.playback.empty()) text(Item::Text, info.playback);  // also compact: a video's speed is always stated
    if (info.scale_bar) plan.items.push_back({Item::Scale, "", scale_item_width(px)});
    if (info.spot_note && !compact && options.show_spot) plan.items.push_back({Item::Spot, "", spot_item_width(px)});
    if (plan.items.empty()) return plan;

    float widest = 0;
    for (const auto& it : plan.items) widest = std::max(widest, it.width);
    const float gap = std::round(px);  // panel to box wall

    // Beside the box when the letterbox is wide enough (typical: a square box
    // in a 16:9 frame); the base fit tells how much is left over.
    DrawOptions base = options;
    const BoxView v0 = fit_box(box, w, h, base);
    // fit_box centres the box in what the margins and the colour bar leave,
    // so twice the left gap is the spare width
    const double free_w = 2.0 * (v0.left - v0.margin);
    const double side_need = widest + gap + v0.wall_px;
    const float side_h = plan.line_h * plan.items.size();
    const bool side_fits = free_w >= side_need && side_h <= h - 2 * v0.margin;
    const bool want_side = info.place == OverlayPlace::Auto || info.place == OverlayPlace::Side;
    if (want_side && side_fits) {
        plan.kind = OverlayPlan::Side;
        for (std::size_t i = 0; i < plan.items.size(); ++i) plan.rows.push_back({i});
        plan.width = widest;
        plan.height = side_h;
        options.reserve_left = side_need;
        return plan;
    }
    // A band: items left to right, wrapped to the image width.
    plan.kind = info.place == OverlayPlace::Bottom ? OverlayPlan::Bottom : OverlayPlan::Top;
    const float sep = std::round(px * 1.4f);
    const float avail = static_cast<float>(w - 2 * v0.margin);
    float x = 0;
    for (std::size_t i = 0; i < plan.items.size(); ++i) {
        const float iw = plan.items[i].width;
        if (plan.rows.empty() || x + sep + iw > avail) {
            plan.rows.push_back({i});
            x = iw;
        } else {
            plan.rows.back().push_back(i);
            x += sep + iw;
        }
        plan.width = std::max(plan.width, x);
    }
    plan.height = plan.line_h * plan.rows.size();
    const double reserve = plan.height + std::round(px * 0.4f) + v0.wall_px;
    if (plan.kind == OverlayPlan::Top) options.reserve_top = reserve;
    else options.reserve_bottom = reserve;
    return plan;
}

void overlay_rect(const BoxView& view, const OverlayPlan& plan, float r[4]) {
    r[0] = r[1] = r[2] = r[3] = 0;
    const float gap = std::round(plan.px);
    const float wall = static_cast<float>(view.wall_px);
    switch (plan.kind) {
        case OverlayPlan::None:
            return;
        case OverlayPlan::Side:
            r[2] = static_cast<float>(view.left) - wall - gap;
            r[0] = r[2] - plan.width;
            r[1] = static_cast<float>(view.top) - wall;
            r[3] = r[1] + plan.height;
            return;
        case OverlayPlan::Top:
        case OverlayPlan::Bottom: {
            // starts at the box's left edge, or further left if a row needs it
            r[0] = std::max(static_cast<float>(view.margin),
                            std::min(static_cast<float>(view.left) - wall,
                                     static_cast<float>(view.width - view.margin) - plan.width));
            r[2] = r[0] + plan.width;
            const float lift = std::round(plan.px * 0.4f);
            if (plan.kind == OverlayPlan::Top) {
                r[3] = static_cast<float>(view.top) - wall - lift;
                r[1] = r[3] - plan.height;
            } else {
                r[1] = static_cast<float>(view.bottom) + wall + lift;
                r[3] = r[1] + plan.height;
            }
            return;
        }
    }
}

void draw_overlay(ImDrawList* dl, const BoxView& view, const OverlayInfo& info, const OverlayPlan& plan) {
    (void)info;
    float r[4];
    overlay_rect(view, plan, r);
    if (plan.kind == OverlayPlan::None) return;
    const float px = plan.px;
    const float sep = std::round(px * 1.4f);
    using Item = OverlayPlan::Item;
    for (std::size_t row = 0; row < plan.rows.size(); ++row) {
        float x = r[0];
        const float y = r[1] + plan.line_h * row + (plan.line_h - px) * 0.5f;
        for (std::size_t idx : plan.rows[row]) {
            const Item& it = plan.items[idx];
            switch (it.type) {
                case Item::Title:
                    add_text(dl, px, ImVec2(x, y), kTitle, it.text);
                    break;
                case Item::Text:
                    add_text(dl, px, ImVec2(x, y), kText, it.text);
                    break;
                case Item::Scale: {
                    // |-----| 5 cm : a 1-2-5 length at the frame's scale
                    const double len_m = scale_bar_length(view.scale, 5.0 * px);
                    const float len = static_cast<float>(len_m * view.scale);
                    const float yb = std::floor(y + px * 0.55f) + 0.5f;
                    const float x0 = std::floor(x) + 0.5f, x1 = x0 + std::round(len);
                    const ImVec2 bar[2] = {ImVec2(x0, yb), ImVec2(x1, yb)};
                    dl->AddPolyline(bar, 2, kText, 0, 2.0f);
                    for (float xe : {x0, x1}) {
                        const ImVec2 t[2] = {ImVec2(xe, yb - px * 0.35f), ImVec2(xe, yb + px * 0.35f)};
                        dl->AddPolyline(t, 2, kText, 0, 1.5f);
                    }
                    add_text(dl, px, ImVec2(x1 + px * 0.5f, y), kText, format_length(len_m));
                    break;
                }
                case Item::Spot: {
                    // a sample disk with its light spot, as the renderer draws it
                    const float rad = px * 0.5f;
                    const ImVec2 c(x + rad, y + px * 0.55f);
                    dl->AddCircleFilled(c, rad, IM_COL32(77, 158, 235, 255), 24);
                    dl->AddCircleFilled(ImVec2(c.x + rad * 0.5f, c.y), rad * 0.28f, IM_COL32(190, 222, 250, 255), 12);
                    add_text(dl, px, ImVec2(x + 1.3f * px, y), kDim, kSpotText);
                    break;
                }
            }
            x += it.width + sep;
        }
    }
}

void draw_color_bar(ImDrawList* dl, const BoxView& view, const ColorRange& range) {
    if (!view.has_color_bar) return;
    const float px = view.font_px;
    if (range.map == Colormap::Groups) {
        // a legend: one swatch and name per population, from the top of the strip
        const ImU32 ink = IM_COL32(225, 225, 225, 255);
        const float x0 = static_cast<float>(view.bar_x0), w = static_cast<float>(view.bar_x1 - view.bar_x0);
        const float line_h = std::round(px * 1.5f);
        float y = static_cast<float>(view.top);
        add_text(dl, px, ImVec2(x0, y), ink, range.label);
        for (std::size_t k = 0; k < range.categories.size(); ++k) {
            if (range.categories[k].empty()) continue;  // a population left out of the legend
            y += line_h;
            const Rgb c = colormap(Colormap::Groups, (double(k % kGroupColors) + 0.5) / kGroupColors);
            dl->AddRectFilled(ImVec2(x0, y + px * 0.15f), ImVec2(x0 + w, y + px * 0.15f + w), to_u32(c));
            add_text(dl, px, ImVec2(x0 + w + px * 0.4f, y), ink, range.categories[k]);
        }
        return;
    }
    const float x0 = static_cast<float>(view.bar_x0), x1 = static_cast<float>(view.bar_x1);
    const float y0 = static_cast<float>(view.bar_y0), y1 = static_cast<float>(view.bar_y1);
    // the map in thin bands, top = hi
    const int bands = std::max(2, static_cast<int>(y1 - y0));
    for (int i = 0; i < bands; ++i) {
        const float a = y0 + (y1 - y0) * i / bands, b = y0 + (y1 - y0) * (i + 1) / bands;
        const double t_top = 1.0 - static_cast<double>(i) / bands;
        const double t_bottom = 1.0 - static_cast<double>(i + 1) / bands;
        dl->AddRectFilledMultiColor(ImVec2(x0, a), ImVec2(x1, b),
                                    to_u32(colormap(range.map, t_top)), to_u32(colormap(range.map, t_top)),
                                    to_u32(colormap(range.map, t_bottom)),
                                    to_u32(colormap(range.map, t_bottom)));
    }
    const ImU32 ink = IM_COL32(225, 225, 225, 255);
    dl->AddRect(ImVec2(x0 - 1, y0 - 1), ImVec2(x1, y1), IM_COL32(200, 200, 200, 255));
    // 1-2-5 ticks, one number format for all of them
    const int target = std::clamp(static_cast<int>((y1 - y0) / (px * 2.5f)), 2, 6);
    std::vector<double> ticks = nice_ticks(range.lo, range.hi, target, false);
    // the scale's ends are labelled too when they are not ticks and have room
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : range.hi - range.lo;
    if (!ticks.empty() && range.hi - ticks.back() > 0.45 * step) ticks.push_back(range.hi);
    if (!ticks.empty() && ticks.front() - range.lo > 0.45 * step) ticks.insert(ticks.begin(), range.lo);
    const std::vector<std::string> labels = format_ticks(ticks, false);
    for (std::size_t i = 0; i < ticks.size(); ++i) {
        const float y = static_cast<float>(y1 - (ticks[i] - range.lo) / (range.hi - range.lo) * (y1 - y0));
        const ImVec2 size = text_size(px, labels[i]);
        const ImVec2 tick[2] = {ImVec2(x1, y), ImVec2(x1 + px * 0.3f, y)};
        dl->AddPolyline(tick, 2, ink, 0, 1.0f);
        add_text(dl, px, ImVec2(x1 + px * 0.45f, y - size.y / 2), ink, labels[i]);
    }
    // caption above the bar, two lines so it fits the strip
    const float line_h = std::round(px * 1.2f);
    add_text(dl, px, ImVec2(x0, y0 - 2 * line_h - px * 0.3f), ink, range.label);
    add_text(dl, px, ImVec2(x0, y0 - line_h - px * 0.3f), ink, "(" + range.unit + ")");
}

}  // namespace pb::render
