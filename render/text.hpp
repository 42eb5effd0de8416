// Small ImGui draw-list helpers shared by overlays and plots: text at a pixel
// size (picking the closest font of the current atlas), rotated text, dashed
// lines. They work in any ImGui context (off-screen or the window's).
#pragma once

#include <imgui.h>

#include <string>

namespace pb::render {

// Adds the fonts overlays and plots look for: DejaVu Sans (fonts-dejavu-core,
// if installed) at 13, 16, 20, 26 and 34 px with Latin, Latin Extended-A
// (U macron) and Greek (tau, omega); else ImGui's built-in 13 px font. Call
// before the atlas is built (before ImGuiGlRenderer::init). The first font
// added becomes the context's default.
void add_text_fonts(ImFontAtlas* atlas);

// The font of the current ImGui atlas whose size is closest to px (prefers
// the next larger one, since scaling down blurs less than scaling up).
ImFont* font_for_px(float px);
// True if the font has its own glyph for the code point (no fallback "?").
bool has_glyph(const ImFont* font, unsigned int codepoint);

// Plot and overlay text is written with Unicode (U+016A U-macron, plus-minus,
// superscripts, tau, times). typeset() upgrades the ASCII spellings callers
// may still use ("Ubar", "+-", "m/s2", "m/s^2", "kg/m3", "tau" as a word);
// displayable() turns what the font lacks back into ASCII ("Ubar", "+-",
// "^2") rather than drawing "?". text_size and add_text apply displayable.
std::string typeset(const std::string& ascii);
std::string displayable(const ImFont* font, const std::string& text);

ImVec2 text_size(float px, const std::string& text);
void add_text(ImDrawList* dl, float px, ImVec2 pos, ImU32 color, const std::string& text);
// Text turned 90 degrees counter-clockwise (reads bottom to top), its box's
// centre at `center`. For y-axis labels.
void add_text_vertical(ImDrawList* dl, float px, ImVec2 center, ImU32 color,
                       const std::string& text);
// Coordinates here are continuous pixels (pixel (i, j) covers [i, i+1) x
// [j, j+1)); note ImDrawList::AddLine and AddRect add half a pixel themselves.
void add_dashed_line(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 color, float thickness,
                     float dash_px, float gap_px);

}  // namespace pb::render
