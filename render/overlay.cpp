#include "overlay.hpp"

#include "text.hpp"

#include <algorithm>
#include <cstdio>

namespace pb::render {

namespace {

ImU32 to_u32(const Rgb& c, float alpha = 1.0f) {
    return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, alpha));
}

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

void draw_overlay(ImDrawList* dl, const BoxView& view, const OverlayInfo& info) {
    const float px = view.font_px;
    ImFont* font = font_for_px(px);
    const bool unicode = has_glyph(font, 0x016A);  // "U macron"
    std::vector<std::string> lines;
    if (!info.title.empty()) lines.push_back(info.title);
    if (std::isfinite(info.time_s)) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "t = %.3f s", info.time_s);
        lines.push_back(buf);
    }
    if (info.particles >= 0) lines.push_back("N = " + std::to_string(info.particles));
    if (info.show_ubar) {
        char buf[64];
        if (std::isfinite(info.ubar))
            std::snprintf(buf, sizeof buf, "%s = %.3f", unicode ? "\xC5\xAA" : "Ubar", info.ubar);
        else
            std::snprintf(buf, sizeof buf, "%s = -", unicode ? "\xC5\xAA" : "Ubar");
        lines.push_back(buf);
    }
    std::string params;
    if (std::isfinite(info.restitution)) params += "e = " + format_number(info.restitution);
    if (std::isfinite(info.friction))
        params += (params.empty() ? "" : "   ") + std::string("f = ") + format_number(info.friction);
    if (!params.empty()) lines.push_back(params);
    if (!info.fluid.empty()) lines.push_back("fluid: " + info.fluid);
    lines.insert(lines.end(), info.extra.begin(), info.extra.end());
    if (lines.empty()) return;

    // size the box to the widest line
    const float pad = std::round(px * 0.5f);
    const float line_h = std::round(px * 1.2f);
    float w = 0;
    for (const auto& l : lines) w = std::max(w, text_size(px, l).x);
    const ImVec2 p0(static_cast<float>(view.left + view.wall_px + px * 0.5f),
                    static_cast<float>(view.top + view.wall_px + px * 0.5f));
    const ImVec2 p1(p0.x + w + 2 * pad, p0.y + line_h * lines.size() + 2 * pad - (line_h - px));
    dl->AddRectFilled(p0, p1, IM_COL32(0, 0, 0, 170), px * 0.3f);
    for (std::size_t i = 0; i < lines.size(); ++i)
        add_text(dl, px, ImVec2(p0.x + pad, p0.y + pad + line_h * i),
                 i == 0 && !info.title.empty() ? IM_COL32(255, 225, 150, 255)
                                               : IM_COL32(235, 235, 235, 255),
                 lines[i]);
}

void draw_color_bar(ImDrawList* dl, const BoxView& view, const ColorRange& range) {
    if (!view.has_color_bar) return;
    const float px = view.font_px;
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
    // ticks: hi, middle, lo
    const double values[] = {range.hi, 0.5 * (range.lo + range.hi), range.lo};
    const float ys[] = {y0, 0.5f * (y0 + y1), y1};
    for (int i = 0; i < 3; ++i) {
        const std::string label = format_number(values[i]);
        const ImVec2 size = text_size(px, label);
        const ImVec2 tick[2] = {ImVec2(x1, ys[i]), ImVec2(x1 + px * 0.3f, ys[i])};
        dl->AddPolyline(tick, 2, ink, 0, 1.0f);
        add_text(dl, px, ImVec2(x1 + px * 0.45f, ys[i] - size.y / 2), ink, label);
    }
    // caption above the bar, two lines so it fits the strip
    const float line_h = std::round(px * 1.2f);
    add_text(dl, px, ImVec2(x0, y0 - 2 * line_h - px * 0.3f), ink, range.label);
    add_text(dl, px, ImVec2(x0, y0 - line_h - px * 0.3f), ink, "(" + range.unit + ")");
}

}  // namespace pb::render
