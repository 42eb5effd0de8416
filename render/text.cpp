#include "text.hpp"

#include <cctype>
#include <cmath>
#include <fstream>

namespace pb::render {

namespace {

// Text font: DejaVu Sans if the system has it (fonts-dejavu-core), at a few
// sizes so that text is rasterised near the size it is drawn; else ImGui's
// built-in ProggyClean.
const char* kFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
constexpr float kFontSizes[] = {13, 16, 20, 26, 34};

// Latin-1 (plus-minus, superscripts 1-3, times), Latin Extended-A (U macron),
// Greek (tau, omega), superscript digits and minus (tick multipliers), the
// en dash and the minus sign.
const ImWchar kGlyphRanges[] = {0x0020, 0x00FF, 0x0100, 0x017F, 0x0370, 0x03FF, 0x2070, 0x207F,
                                0x2013, 0x2013, 0x2212, 0x2212, 0};

// Unicode spellings and their ASCII stand-ins, for fonts without the glyph.
struct Spelling {
    const char* unicode;
    const char* ascii;
};
constexpr Spelling kSpellings[] = {
    {"\xC5\xAA", "Ubar"}, {"\xC2\xB1", "+-"},  {"\xC2\xB2", "^2"}, {"\xC2\xB3", "^3"},
    {"\xCF\x84", "tau"},  {"\xC3\x97", "x"},   {"\xE2\x81\xBB", "^-"}, {"\xE2\x81\xB0", "0"},
    {"\xC2\xB9", "1"},    {"\xE2\x81\xB4", "4"}, {"\xE2\x81\xB5", "5"}, {"\xE2\x81\xB6", "6"},
    {"\xE2\x81\xB7", "7"}, {"\xE2\x81\xB8", "8"}, {"\xE2\x81\xB9", "9"}, {"\xE2\x80\x93", "-"},
    {"\xE2\x88\x92", "-"}, {"\xCF\x89", "omega"}, {"\xE2\x89\xA5", ">="},
};

void replace_all(std::string& s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
}

bool word_char(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

// Replaces `from` where it stands as a whole word (not "Ubarx", not "status").
void replace_word(std::string& s, const std::string& from, const std::string& to) {
    for (std::size_t at = s.find(from); at != std::string::npos;) {
        const bool left = at == 0 || !word_char(s[at - 1]);
        const std::size_t end = at + from.size();
        const bool right = end >= s.size() || !word_char(s[end]);
        if (left && right) {
            s.replace(at, from.size(), to);
            at = s.find(from, at + to.size());
        } else {
            at = s.find(from, at + 1);
        }
    }
}

// Decodes one UTF-8 code point at s[i] and advances i (bad bytes: U+FFFD).
unsigned int next_codepoint(const std::string& s, std::size_t& i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const int n = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (n < 0 || i + n >= s.size()) {
        ++i;
        return 0xFFFD;
    }
    unsigned int cp = n == 0 ? c : c & (0x3F >> n);
    for (int k = 1; k <= n; ++k) cp = (cp << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3F);
    i += n + 1;
    return cp;
}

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

std::string typeset(const std::string& ascii) {
    std::string s = ascii;
    replace_all(s, "+-", "\xC2\xB1");
    replace_all(s, "m/s^2", "m/s\xC2\xB2");
    replace_all(s, "kg/m^3", "kg/m\xC2\xB3");
    replace_word(s, "m/s2", "m/s\xC2\xB2");
    replace_word(s, "kg/m3", "kg/m\xC2\xB3");
    replace_word(s, "Ubar", "\xC5\xAA");
    replace_word(s, "tau", "\xCF\x84");
    return s;
}

std::string displayable(const ImFont* font, const std::string& text) {
    bool ascii = true;
    for (char c : text) ascii = ascii && static_cast<unsigned char>(c) < 0x80;
    if (ascii || !font) return text;
    bool missing = false;
    for (std::size_t i = 0; i < text.size() && !missing;) missing = !has_glyph(font, next_codepoint(text, i));
    if (!missing) return text;
    std::string s = text;
    for (const auto& sp : kSpellings) {
        std::size_t at = 0;
        if (!has_glyph(font, next_codepoint(sp.unicode, at))) replace_all(s, sp.unicode, sp.ascii);
    }
    return s;
}

ImVec2 text_size(float px, const std::string& text) {
    ImFont* font = font_for_px(px);
    const std::string s = displayable(font, text);
    return font->CalcTextSizeA(px, 1e30f, 0.0f, s.c_str(), s.c_str() + s.size());
}

void add_text(ImDrawList* dl, float px, ImVec2 pos, ImU32 color, const std::string& text) {
    // whole pixels keep small text crisp
    pos = ImVec2(std::round(pos.x), std::round(pos.y));
    ImFont* font = font_for_px(px);
    const std::string s = displayable(font, text);
    dl->AddText(font, px, pos, color, s.c_str(), s.c_str() + s.size());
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
