// Small ImGui helpers and colours shared by the panel, plots and status
// files of the window. Private to app/gui.
#pragma once

#include "gui_app.hpp"

#include "render/text.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace pb::gui {

constexpr ImU32 kChangeMark = IM_COL32(60, 100, 170, 255);
inline const ImVec4 kErrorColor(1.0f, 0.35f, 0.30f, 1.0f);
inline const ImVec4 kWarnColor(1.0f, 0.72f, 0.25f, 1.0f);
inline const ImVec4 kDimColor(0.62f, 0.64f, 0.68f, 1.0f);

struct HistoryChoice {
    const char* label;
    double seconds;  // 0: all
};
inline const HistoryChoice kHistory[] = {{"last 10 s", 10}, {"last 30 s", 30}, {"last 100 s", 100},
                                  {"last 300 s", 300}, {"whole run", 0}};
inline constexpr int kHistoryCount = static_cast<int>(sizeof kHistory / sizeof kHistory[0]);

inline const char* kColorModes[] = {"flat", "speed", "spin", "group"};  // render::ColorMode order

// "Ū" and "τ" when the font has them (DejaVu), else ASCII.
inline std::string ubar_name() { return render::has_glyph(ImGui::GetFont(), 0x16A) ? "\xC5\xAA" : "Ubar"; }
inline std::string tau_name() { return render::has_glyph(ImGui::GetFont(), 0x3C4) ? "\xCF\x84" : "tau"; }

inline std::string num(double v, const char* fmt = "%.4g") {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

// Slider positions: t in [0, 1] <-> value, linear or logarithmic. A log
// slider whose low end is 0 keeps t = 0 for 0 and maps (0, 1] onto
// [hi * 1e-6, hi] (six decades), so small values (air's viscosity) stay reachable.
inline double slider_low_end(double lo, double hi) { return lo > 0 ? lo : hi * 1e-6; }
inline double slider_fraction(double v, double lo, double hi, bool log_scale) {
    if (!(hi > lo)) return 0.0;
    if (!log_scale || hi <= 0) return std::clamp((v - lo) / (hi - lo), 0.0, 1.0);
    const double a = slider_low_end(lo, hi);
    if (v <= a) return 0.0;
    return std::clamp(std::log(v / a) / std::log(hi / a), 0.0, 1.0);
}
inline double slider_value(double t, double lo, double hi, bool log_scale) {
    t = std::clamp(t, 0.0, 1.0);
    if (!log_scale || hi <= 0) return lo + t * (hi - lo);
    if (lo <= 0 && t <= 0) return lo;
    const double a = slider_low_end(lo, hi);
    return a * std::pow(hi / a, t);
}

// A slider whose position is drawn as a translucent fill from the left edge
// beneath the digits, not as ImGui's handle, which hid a digit ("0.5|00").
// Ctrl+click opens a field to type the value.
// The text is the value printed with fmt (printf; "%%" for a percent sign).
// *committed (if given): the value is final, the drag released or a value typed.
inline bool fill_slider(const char* label, double* v, double lo, double hi, const char* fmt, bool log_scale,
                        bool* committed = nullptr) {
    ImDrawList* dl = ImGui::GetWindowDrawList();
    double t = slider_fraction(*v, lo, hi, log_scale);
    float tf = static_cast<float>(t);
    char text[96];
    std::snprintf(text, sizeof text, fmt, *v);
    // the text as a literal format: ImGui prints it through printf
    std::string literal;
    for (const char* c = text; *c; ++c) literal += (*c == '%') ? std::string("%%") : std::string(1, *c);
    dl->ChannelsSplit(2);
    dl->ChannelsSetCurrent(1);
    ImGui::PushStyleColor(ImGuiCol_FrameBg, IM_COL32(0, 0, 0, 0));
    ImGui::PushStyleColor(ImGuiCol_FrameBgHovered, IM_COL32(0, 0, 0, 0));
    ImGui::PushStyleColor(ImGuiCol_FrameBgActive, IM_COL32(0, 0, 0, 0));
    ImGui::PushStyleColor(ImGuiCol_SliderGrab, IM_COL32(0, 0, 0, 0));
    ImGui::PushStyleColor(ImGuiCol_SliderGrabActive, IM_COL32(0, 0, 0, 0));
    const bool changed = ImGui::SliderFloat(label, &tf, 0.0f, 1.0f, literal.c_str(),
                                            ImGuiSliderFlags_AlwaysClamp | ImGuiSliderFlags_NoInput |
                                                ImGuiSliderFlags_NoRoundToFormat);
    ImGui::PopStyleColor(5);
    const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
    const bool ctrl = ImGui::GetIO().KeyCtrl;
    if (committed) *committed = ImGui::IsItemDeactivatedAfterEdit();
    bool edited = changed && !ctrl;  // ctrl+click types a value instead (below)
    if (edited) {
        *v = slider_value(tf, lo, hi, log_scale);
        t = tf;
    }
    // beneath the text: the frame and the fill up to the value
    dl->ChannelsSetCurrent(0);
    const ImVec2 a = ImGui::GetItemRectMin();
    const float w = std::max(ImGui::CalcItemWidth(), 1.0f);
    const ImVec2 b(a.x + w, ImGui::GetItemRectMax().y);
    const ImGuiStyle& st = ImGui::GetStyle();
    const ImU32 bg = ImGui::GetColorU32(active ? ImGuiCol_FrameBgActive : hovered ? ImGuiCol_FrameBgHovered : ImGuiCol_FrameBg);
    dl->AddRectFilled(a, b, bg, st.FrameRounding);
    // where ImGui puts t = 0 and 1 (its grab padding of 2 px and half the grab)
    const float inset = 2.0f + 0.5f * st.GrabMinSize;
    const float x = a.x + inset + static_cast<float>(t) * (b.x - a.x - 2 * inset);
    if (t > 0) {
        ImVec4 fill = st.Colors[active ? ImGuiCol_SliderGrabActive : ImGuiCol_SliderGrab];
        fill.w *= 0.45f;
        dl->AddRectFilled(a, ImVec2(x, b.y), ImGui::GetColorU32(fill), st.FrameRounding);
    }
    // the position as a thin line along the bottom edge, clear of the digits
    dl->AddRectFilled(ImVec2(std::max(a.x, x - 1.0f), b.y - 3.0f), ImVec2(std::min(b.x, x + 1.0f), b.y),
                      ImGui::GetColorU32(ImGuiCol_SliderGrabActive));
    dl->ChannelsMerge();
    // ctrl+click: type the value (ImGui's own text input would edit the position)
    const std::string popup = std::string("##type ") + label;
    if (hovered && ctrl && ImGui::IsMouseClicked(0)) ImGui::OpenPopup(popup.c_str());
    if (ImGui::BeginPopup(popup.c_str())) {
        double x = *v;
        if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
        ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8);
        if (ImGui::InputDouble("##value", &x, 0.0, 0.0, "%.6g", ImGuiInputTextFlags_EnterReturnsTrue)) {
            if (std::isfinite(x)) {
                *v = std::clamp(x, lo, hi);
                edited = true;
                if (committed) *committed = true;
            }
            ImGui::CloseCurrentPopup();
        }
        ImGui::SameLine();
        ImGui::TextDisabled("[%g, %g], Enter", lo, hi);
        ImGui::EndPopup();
    }
    return edited;
}

inline bool slider_double(const char* label, double* v, double lo, double hi, const char* fmt, bool log_scale,
                          bool* committed = nullptr) {
    return fill_slider(label, v, lo, hi, fmt, log_scale, committed);
}

// An integer slider drawn the same way.
inline bool slider_int(const char* label, int* v, int lo, int hi, bool log_scale) {
    double x = *v;
    if (!fill_slider(label, &x, lo, hi, "%.0f", log_scale)) return false;
    const int n = std::clamp(static_cast<int>(std::lround(x)), lo, hi);
    if (n == *v) return false;
    *v = n;
    return true;
}

template <class E>
bool enum_combo(const char* label, E* value) {
    bool changed = false;
    if (ImGui::BeginCombo(label, to_string(*value))) {
        for (const auto& entry : enum_names<E>()) {
            const bool selected = entry.value == *value;
            if (ImGui::Selectable(entry.name, selected) && !selected) {
                *value = entry.value;
                changed = true;
            }
        }
        ImGui::EndCombo();
    }
    return changed;
}

// A window fixed at R, without title or decorations; `extra` adds flags.
inline void begin_fixed_window(const char* name, const Rect& R, ImGuiWindowFlags extra) {
    ImGui::SetNextWindowPos(ImVec2(R.x0, R.y0), ImGuiCond_Always);
    ImGui::SetNextWindowSize(ImVec2(R.w(), R.h()), ImGuiCond_Always);
    ImGui::Begin(name, nullptr,
                 ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                     ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoBringToFrontOnFocus | extra);
}

inline void help_marker(const char* text) {
    ImGui::SameLine();
    ImGui::TextDisabled("(?)");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

}  // namespace pb::gui
