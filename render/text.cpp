#include "text.hpp"

#include <cmath>
#include <fstream>

namespace pb::render {

namespace {

// Text font: DejaVu Sans if the system has it (fonts-dejavu-core), at a few
// sizes so that text is rasterised near the size it is drawn; else ImGui's
// built-in ProggyClean.
const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr float kFontSizes[] = {13, 16, 20, 26, 34};

// Latin-1, Latin Extended-A (U macron), Greek (tau, omega), minus sign.
const ImWchar kGlyphRanges[] = {0x0020, 0x00FF, 0x0100, 0x017F, 0x0370, 0x03FF, 0x2212, 0x2212, 0};

}  // namespace

void add_text_fonts(ImFontAtlas* atlas) {
    if (std::ifstream(kFontPath).good()) {
        for (float size : kFontSizes) {
            ImFontConfig config;
            config.OversampleH = 2;
            config.OversampleV = 1;
            atlas->AddFontFromFileTTF(kFontPath, size, &config, kGlyphRanges);
        }
    }
    if (atlas->Fonts.empty()) atlas->AddFontDefault();
}

ImFont* font_for_px(float px) {
    ImFontAtlas* atlas = ImGui::GetIO().Fonts;
    ImFont* best = ImGui::GetFont();
    float best_cost = 1e30f;
    for (ImFont* f : atlas->Fonts) {
        // a larger font scaled down costs its size ratio, a smaller one twice that
        const float ratio = f->FontSize >= px ? f->FontSize / px : 2.0f * px / f->FontSize;
        if (ratio < best_cost) {
            best_cost = ratio;
            best = f;
        }
    }
    return best;
}

bool has_glyph(const ImFont* font, unsigned int codepoint) {
    return font && font->FindGlyphNoFallback(static_cast<ImWchar>(codepoint)) != nullptr;
}

ImVec2 text_size(float px, const std::string& text) {
    ImFont* font = font_for_px(px);
    return font->CalcTextSizeA(px, 1e30f, 0.0f, text.c_str(), text.c_str() + text.size());
}

void add_text(ImDrawList* dl, float px, ImVec2 pos, ImU32 color, const std::string& text) {
    // whole pixels keep small text crisp
    pos = ImVec2(std::round(pos.x), std::round(pos.y));
    dl->AddText(font_for_px(px), px, pos, color, text.c_str(), text.c_str() + text.size());
}

void add_text_vertical(ImDrawList* dl, float px, ImVec2 center, ImU32 color,
                       const std::string& text) {
    const ImVec2 size = text_size(px, text);
    const int first = dl->VtxBuffer.Size;
    // Laid out starting at the centre, not centred on it: ImGui drops glyphs
    // outside the clip rectangle before we rotate, and a label centred on a
    // point near the image's left edge would start left of it.
    add_text(dl, px, ImVec2(center.x, center.y - size.y / 2), color, text);
    // rotate the new vertices by -90 degrees (screen y is down) about the
    // centre, then shift by half the length so the label is centred
    for (int i = first; i < dl->VtxBuffer.Size; ++i) {
        ImVec2& p = dl->VtxBuffer[i].pos;
        const float dx = p.x - center.x, dy = p.y - center.y;
        p = ImVec2(center.x + dy, center.y - dx + size.x / 2);
    }
}

void add_dashed_line(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 color, float thickness,
                     float dash_px, float gap_px) {
    const float dx = b.x - a.x, dy = b.y - a.y;
    const float length = std::sqrt(dx * dx + dy * dy);
    if (length <= 0.0f) return;
    const float ux = dx / length, uy = dy / length;
    for (float s = 0.0f; s < length; s += dash_px + gap_px) {
        const float e = std::fmin(s + dash_px, length);
        // polyline, not AddLine: AddLine shifts by half a pixel
        const ImVec2 seg[2] = {ImVec2(a.x + ux * s, a.y + uy * s), ImVec2(a.x + ux * e, a.y + uy * e)};
        dl->AddPolyline(seg, 2, color, 0, thickness);
    }
}

}  // namespace pb::render
