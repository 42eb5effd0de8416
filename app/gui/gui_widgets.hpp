// Small ImGui helpers and colours shared by the panel, plots and status
// files of the window. Private to app/gui.
#pragma once

#include "gui_app.hpp"

#include "render/text.hpp"

#include <imgui.h>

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

inline const char* kColorModes[] = {"flat", "speed", "spin"};

// "Ū" and "τ" when the font has them (DejaVu), else ASCII.
inline std::string ubar_name() { return render::has_glyph(ImGui::GetFont(), 0x16A) ? "\xC5\xAA" : "Ubar"; }
inline std::string tau_name() { return render::has_glyph(ImGui::GetFont(), 0x3C4) ? "\xCF\x84" : "tau"; }

inline std::string num(double v, const char* fmt = "%.4g") {
    char buf[64];
    std::snprintf(buf, sizeof buf, fmt, v);
    return buf;
}

inline bool slider_double(const char* label, double* v, double lo, double hi, const char* fmt, bool log_scale) {
    ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp;
    if (log_scale) flags |= ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_NoRoundToFormat;
    return ImGui::SliderScalar(label, ImGuiDataType_Double, v, &lo, &hi, fmt, flags);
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
