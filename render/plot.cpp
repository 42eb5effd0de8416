#include "plot.hpp"

#include "text.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace pb::render {

namespace {

// matplotlib's "tab10" cycle
constexpr ImU32 kPalette[] = {
    IM_COL32(31, 119, 180, 255), IM_COL32(255, 127, 14, 255), IM_COL32(44, 160, 44, 255),
    IM_COL32(214, 39, 40, 255),  IM_COL32(148, 103, 189, 255), IM_COL32(140, 86, 75, 255),
    IM_COL32(227, 119, 194, 255), IM_COL32(127, 127, 127, 255), IM_COL32(188, 189, 34, 255),
    IM_COL32(23, 190, 207, 255)};
constexpr ImU32 kInk = IM_COL32(40, 40, 40, 255);
constexpr ImU32 kGrid = IM_COL32(225, 225, 225, 255);
constexpr ImU32 kMinorGrid = IM_COL32(242, 242, 242, 255);
constexpr ImU32 kRefDefault = IM_COL32(90, 90, 90, 255);
constexpr ImU32 kMarkerDefault = IM_COL32(170, 30, 30, 255);

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double to_axis(double v, bool log) {
    if (!log) return v;
    return v > 0 ? std::log10(v) : kNaN;
}

struct Limits {
    double lo = kNaN, hi = kNaN;  // axis units (log10 on log axes)
    void add(double v) {
        if (!std::isfinite(v)) return;
        lo = std::isfinite(lo) ? std::min(lo, v) : v;
        hi = std::isfinite(hi) ? std::max(hi, v) : v;
    }
};

// The axis limits in axis units: the data (padded on y), or what the spec says.
void axis_limits(const PlotSpec& spec, double& x0, double& x1, double& y0, double& y1) {
    Limits lx, ly;
    for (const auto& c : spec.curves) {
        const std::size_t n = std::min(c.x.size(), c.y.size());
        for (std::size_t i = 0; i < n; ++i) {
            const double ax = to_axis(c.x[i], spec.x.log), ay = to_axis(c.y[i], spec.y.log);
            if (!std::isfinite(ax) || !std::isfinite(ay)) continue;
            lx.add(ax);
            ly.add(ay);
            if (i < c.lower.size()) ly.add(to_axis(c.lower[i], spec.y.log));
            if (i < c.upper.size()) ly.add(to_axis(c.upper[i], spec.y.log));
            if (i < c.err_low.size()) ly.add(to_axis(c.err_low[i], spec.y.log));
            if (i < c.err_high.size()) ly.add(to_axis(c.err_high[i], spec.y.log));
        }
    }
    for (const auto& r : spec.ref_lines) ly.add(to_axis(r.y, spec.y.log));
    for (const auto& m : spec.markers) lx.add(to_axis(m.x, spec.x.log));

    auto finish = [](Limits l, const PlotAxis& axis, double pad_fraction, double& lo, double& hi) {
        if (!std::isfinite(l.lo)) l = {axis.log ? 0.0 : 0.0, 1.0};
        if (l.hi - l.lo <= 0) {
            const double d = axis.log ? 1.0 : (l.lo != 0 ? std::abs(l.lo) * 0.5 : 1.0);
            l.lo -= d;
            l.hi += d;
        }
        const double pad = (l.hi - l.lo) * pad_fraction;
        lo = l.lo - pad;
        hi = l.hi + pad;
        const double given_lo = to_axis(axis.min, axis.log), given_hi = to_axis(axis.max, axis.log);
        if (std::isfinite(given_lo)) lo = given_lo;
        if (std::isfinite(given_hi)) hi = given_hi;
        if (!(hi > lo)) hi = lo + 1.0;
    };
    finish(lx, spec.x, 0.0, x0, x1);
    finish(ly, spec.y, 0.05, y0, y1);
}

std::string fixed_label(double v, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    std::string out = buf;
    if (out[0] == '-' && out.find_first_not_of("-0.") == std::string::npos) out.erase(0, 1);  // no "-0.0"
    return out;
}

// Decimals that show a step of `step` exactly (1-2-5 steps need at most one more).
int decimals_for(double step) {
    return std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
}

std::string log_label(double v) {
    char buf[64];
    const double k = std::log10(v);
    if (k >= -3 && k <= 4)
        std::snprintf(buf, sizeof buf, "%g", v);
    else
        std::snprintf(buf, sizeof buf, "%.0e", v);
    return buf;
}

// "10" + superscript digits of k: the multiplier of an axis, "×10⁻⁹".
std::string power_of_ten(int k) {
    static const char* sup[] = {"\xE2\x81\xB0", "\xC2\xB9", "\xC2\xB2", "\xC2\xB3", "\xE2\x81\xB4",
                                "\xE2\x81\xB5", "\xE2\x81\xB6", "\xE2\x81\xB7", "\xE2\x81\xB8", "\xE2\x81\xB9"};
    std::string out = "\xC3\x97" "10";
    if (k < 0) out += "\xE2\x81\xBB";
    for (char c : std::to_string(std::abs(k))) out += sup[c - '0'];
    return out;
}

}  // namespace

std::vector<std::string> format_ticks(const std::vector<double>& ticks, bool log, int* exponent) {
    std::vector<std::string> out;
    if (exponent) *exponent = 0;
    if (log) {
        for (double t : ticks) out.push_back(log_label(t));
        return out;
    }
    double big = 0;
    for (double t : ticks) big = std::max(big, std::abs(t));
    // the largest gap is the tick step (added scale ends make smaller ones)
    double step = 0;
    for (std::size_t i = 1; i < ticks.size(); ++i) step = std::max(step, std::abs(ticks[i] - ticks[i - 1]));
    if (ticks.size() < 2) step = big > 0 ? big : 1.0;
    if (!(step > 0)) step = 1.0;
    const int e = big > 0 ? static_cast<int>(std::floor(std::log10(big) + 1e-9)) : 0;
    // decimals: the step's, or more if a value (e.g. an added scale end) needs them
    auto decimals_of = [&](double unit_step, double scale) {
        int d = decimals_for(unit_step);
        for (double t : ticks)
            for (int extra = 0; extra < 3; ++extra) {
                const double v = t / scale * std::pow(10.0, d);
                if (std::abs(v - std::round(v)) <= 1e-6 * std::max(1.0, std::abs(v))) break;
                ++d;
            }
        return d;
    };
    if (big < 1e5 && big >= 1e-3 && step >= 1e-4) {
        const int d = decimals_of(step, 1.0);
        for (double t : ticks) out.push_back(fixed_label(std::abs(t) < step * 1e-6 ? 0.0 : t, d));
        return out;
    }
    // a common power of ten: "0, 0.5, 1.0, 1.5" with x10^-9 once, or "1.5e-09" each
    const double scale = std::pow(10.0, e);
    const int d = decimals_of(step / scale, scale);
    for (double t : ticks) {
        const double m = std::abs(t) < step * 1e-6 ? 0.0 : t / scale;
        if (exponent) {
            out.push_back(fixed_label(m, d));
        } else {
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.*fe%+03d", d, m, e);
            out.push_back(buf);
        }
    }
    if (exponent) *exponent = e;
    return out;
}

namespace {

// Estimated width of a tick label: digits of DejaVu Sans / ProggyClean are
// about 0.64 em; estimating keeps plot_transform free of ImGui.
float estimate_width(const std::string& s, float px) { return 0.64f * px * s.size(); }

struct Layout {
    PlotTransform transform;
    std::vector<double> xticks, yticks;
    std::vector<std::string> xlabels, ylabels;
    int xexp = 0, yexp = 0;  // common powers of ten of the tick numbers (0: none)
    float px = 13;
};

// The axis's given ticks inside [lo, hi] (data units) with their labels.
void custom_ticks(const PlotTicks& given, bool log, double lo, double hi, std::vector<double>& ticks,
                  std::vector<std::string>& labels) {
    ticks.clear();
    labels.clear();
    const double eps = (hi - lo) * 1e-9;
    for (std::size_t i = 0; i < given.at.size(); ++i) {
        const double v = given.at[i];
        if (!std::isfinite(v) || v < lo - eps || v > hi + eps) continue;
        ticks.push_back(v);
        labels.push_back(i < given.labels.size() ? given.labels[i] : format_ticks({v}, log).front());
    }
}

// right_extra: px kept free right of the data area (an outside legend).
Layout layout(const PixelRect& rect, const PlotSpec& spec, float font_px, float right_extra = 0) {
    Layout L;
    L.px = font_px > 0 ? font_px : plot_font_px(rect);
    const float px = L.px;
    PlotTransform& T = L.transform;
    T.log_x = spec.x.log;
    T.log_y = spec.y.log;
    double ax0, ax1, ay0, ay1;
    axis_limits(spec, ax0, ax1, ay0, ay1);

    const float pad = std::round(px * 0.6f);
    const float tick = std::round(px * 0.35f);
    const float top = pad + (spec.title.empty() ? px * 0.5f : px * 1.25f * 1.3f);
    const float bottom = tick + px * 1.2f + (spec.x.label.empty() ? 0.0f : px * 1.4f) + pad;
    T.area.y0 = std::round(rect.y0 + top);
    T.area.y1 = std::round(rect.y1 - bottom);
    if (T.area.y1 <= T.area.y0) T.area.y1 = T.area.y0 + 1;

    const int ytarget = std::max(2, static_cast<int>(T.area.height() / (px * 2.6f)));
    if (spec.y_ticks.at.empty()) {
        L.yticks = nice_ticks(T.log_y ? std::pow(10.0, ay0) : ay0, T.log_y ? std::pow(10.0, ay1) : ay1,
                              ytarget, T.log_y);
        L.ylabels = format_ticks(L.yticks, T.log_y, &L.yexp);
    } else {
        custom_ticks(spec.y_ticks, T.log_y, T.log_y ? std::pow(10.0, ay0) : ay0, T.log_y ? std::pow(10.0, ay1) : ay1, L.yticks,
                     L.ylabels);
    }
    float ylabel_w = 0;
    for (const auto& s : L.ylabels) ylabel_w = std::max(ylabel_w, estimate_width(s, px));
    const float left = pad + (spec.y.label.empty() ? 0.0f : px * 1.5f) + ylabel_w + tick + px * 0.3f;
    const float right = pad + px * 1.2f + right_extra;
    T.area.x0 = std::round(rect.x0 + left);
    T.area.x1 = std::round(rect.x1 - right);
    if (T.area.x1 <= T.area.x0) T.area.x1 = T.area.x0 + 1;
    const int xtarget = std::max(2, static_cast<int>(T.area.width() / (px * 6.0f)));
    if (spec.x_ticks.at.empty()) {
        L.xticks = nice_ticks(T.log_x ? std::pow(10.0, ax0) : ax0, T.log_x ? std::pow(10.0, ax1) : ax1,
                              xtarget, T.log_x);
        L.xlabels = format_ticks(L.xticks, T.log_x, &L.xexp);
    } else {
        custom_ticks(spec.x_ticks, T.log_x, T.log_x ? std::pow(10.0, ax0) : ax0, T.log_x ? std::pow(10.0, ax1) : ax1, L.xticks,
                     L.xlabels);
    }

    T.x0 = T.log_x ? std::pow(10.0, ax0) : ax0;
    T.x1 = T.log_x ? std::pow(10.0, ax1) : ax1;
    T.y0 = T.log_y ? std::pow(10.0, ay0) : ay0;
    T.y1 = T.log_y ? std::pow(10.0, ay1) : ay1;
    return L;
}

// Does segment a-b touch the rectangle? (Liang-Barsky clipping.)
bool segment_hits(ImVec2 a, ImVec2 b, const PixelRect& r) {
    double t0 = 0, t1 = 1;
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {a.x - r.x0, r.x1 - a.x, a.y - r.y0, r.y1 - a.y};
    for (int i = 0; i < 4; ++i) {
        if (p[i] == 0) {
            if (q[i] < 0) return false;
            continue;
        }
        const double t = q[i] / p[i];
        if (p[i] < 0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
        if (t0 > t1) return false;
    }
    return true;
}

// How many curve segments, band edges and dots a rectangle would cover.
long covered(const PlotSpec& spec, const PlotTransform& T, const PixelRect& box) {
    long cost = 0;
    auto series = [&](const std::vector<double>& x, const std::vector<double>& y, float grow) {
        const PixelRect b{box.x0 - grow, box.y0 - grow, box.x1 + grow, box.y1 + grow};
        const std::size_t n = std::min(x.size(), y.size());
        bool have = false;
        ImVec2 prev;
        for (std::size_t i = 0; i < n; ++i) {
            const ImVec2 p = T.to_pixel(x[i], y[i]);
            if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
                have = false;
                continue;
            }
            if (have ? segment_hits(prev, p, b) : segment_hits(p, p, b)) ++cost;
            prev = p;
            have = true;
        }
    };
    for (const auto& c : spec.curves) {
        const float grow = c.thickness / 2 + std::max(c.point_radius, 1.0f);
        series(c.x, c.y, grow);
        series(c.x, c.lower, grow);
        series(c.x, c.upper, grow);
        series(c.x, c.err_low, grow);
        series(c.x, c.err_high, grow);
    }
    return cost;
}

struct LegendBox {
    std::vector<std::size_t> shown;
    float w = 0, h = 0, row = 0, sample = 0, pad = 0, small = 13;
};

// Legend size; estimated text widths when measure is false (no ImGui context).
LegendBox legend_box(const PlotSpec& spec, float px, bool measure) {
    LegendBox L;
    if (!spec.legend) return L;
    L.small = std::round(px * 0.85f);
    float w = 0;
    for (std::size_t i = 0; i < spec.curves.size(); ++i)
        if (!spec.curves[i].name.empty()) {
            L.shown.push_back(i);
            const std::string name = typeset(spec.curves[i].name);
            w = std::max(w, measure ? text_size(L.small, name).x : estimate_width(name, L.small));
        }
    if (L.shown.empty()) return L;
    L.row = std::round(L.small * 1.35f);
    L.sample = L.small * 1.8f;
    L.pad = L.small * 0.5f;
    L.w = L.pad * 3 + L.sample + w;
    L.h = L.pad * 2 + L.row * L.shown.size() - (L.row - L.small);
    return L;
}

// The layout with the legend placed: the inside corner that covers no curve
// (the top-right first), else a column right of the data area.
Layout placed_layout(const PixelRect& rect, const PlotSpec& spec, float font_px) {
    Layout L = layout(rect, spec, font_px);
    // real text widths when a font atlas is at hand (drawing), else estimates
    const bool measure = ImGui::GetCurrentContext() && ImGui::GetIO().Fonts->IsBuilt();
    const LegendBox box = legend_box(spec, L.px, measure);
    if (box.shown.empty()) return L;
    const PixelRect& A = L.transform.area;
    const float inset = L.px * 0.6f;
    const ImVec2 corners[4] = {ImVec2(A.x1 - inset - box.w, A.y0 + inset), ImVec2(A.x0 + inset, A.y0 + inset),
                               ImVec2(A.x1 - inset - box.w, A.y1 - inset - box.h),
                               ImVec2(A.x0 + inset, A.y1 - inset - box.h)};
    for (const ImVec2& c : corners) {
        const PixelRect r{c.x, c.y, c.x + box.w, c.y + box.h};
        if (r.x0 < A.x0 || r.x1 > A.x1 || r.y0 < A.y0 || r.y1 > A.y1) continue;
        if (covered(spec, L.transform, r) == 0) {
            L.transform.legend = r;
            return L;
        }
    }
    const float gap = L.px * 0.8f;
    L = layout(rect, spec, font_px, box.w + gap);
    const PixelRect& B = L.transform.area;
    L.transform.legend = {B.x1 + gap, B.y0, B.x1 + gap + box.w, B.y0 + box.h};
    L.transform.legend_outside = true;
    return L;
}

// Along a polyline, dash_px on and gap_px off, the pattern running on across
// vertices. Works in arc length (double) and always advances, so rounding
// cannot stall it.
void dashed_polyline(ImDrawList* dl, const std::vector<ImVec2>& pts, ImU32 color, float thickness, float dash_px,
                     float gap_px) {
    const double period = std::max(1.0, static_cast<double>(dash_px) + gap_px);
    double base = 0;  // arc length at the start of segment i
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
        const ImVec2 a = pts[i], b = pts[i + 1];
        const double dx = b.x - a.x, dy = b.y - a.y, len = std::sqrt(dx * dx + dy * dy);
        if (!(len > 0)) continue;
        // the dashes [k period, k period + dash) that meet [base, base + len)
        for (double k = std::floor(base / period); k * period < base + len; k += 1.0) {
            const double s0 = std::max(base, k * period), s1 = std::min(base + len, k * period + dash_px);
            if (s1 <= s0) continue;
            const double u0 = (s0 - base) / len, u1 = (s1 - base) / len;
            const ImVec2 seg[2] = {ImVec2(static_cast<float>(a.x + dx * u0), static_cast<float>(a.y + dy * u0)),
                                   ImVec2(static_cast<float>(a.x + dx * u1), static_cast<float>(a.y + dy * u1))};
            dl->AddPolyline(seg, 2, color, 0, thickness);
        }
        base += len;
    }
}

// The centre of the pixel column / row a 1 px line at v lands in: crisp lines.
float snap(double v) { return static_cast<float>(std::floor(v) + 0.5); }

void line(ImDrawList* dl, ImVec2 a, ImVec2 b, ImU32 color, float thickness = 1.0f) {
    const ImVec2 pts[2] = {a, b};
    dl->AddPolyline(pts, 2, color, 0, thickness);
}

}  // namespace

double PlotTransform::pixel_x(double x) const {
    const double a = to_axis(x, log_x), a0 = to_axis(x0, log_x), a1 = to_axis(x1, log_x);
    return area.x0 + (a - a0) / (a1 - a0) * (area.x1 - area.x0);
}

double PlotTransform::pixel_y(double y) const {
    const double a = to_axis(y, log_y), a0 = to_axis(y0, log_y), a1 = to_axis(y1, log_y);
    return area.y1 - (a - a0) / (a1 - a0) * (area.y1 - area.y0);
}

ImVec2 PlotTransform::to_pixel(double x, double y) const {
    return ImVec2(static_cast<float>(pixel_x(x)), static_cast<float>(pixel_y(y)));
}

float plot_font_px(const PixelRect& rect) {
    return std::clamp(std::round(std::min(rect.width(), rect.height()) / 36.0f), 13.0f, 32.0f);
}

double nice_step(double span, int target) {
    if (!(span > 0) || !std::isfinite(span)) return 1.0;
    const double raw = span / std::max(1, target);
    const double mag = std::pow(10.0, std::floor(std::log10(raw)));
    const double norm = raw / mag;
    const double m = norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10;
    return m * mag;
}

std::vector<double> nice_ticks(double lo, double hi, int target, bool log) {
    std::vector<double> ticks;
    if (!(hi > lo)) return ticks;
    if (!log) {
        const double step = nice_step(hi - lo, target);
        const double eps = step * 1e-9;
        for (double k = std::ceil((lo - eps) / step); k * step <= hi + eps; k += 1.0)
            ticks.push_back(k * step);
        return ticks;
    }
    if (!(lo > 0)) return ticks;
    const double l0 = std::log10(lo), l1 = std::log10(hi);
    const double eps = 1e-9;
    // every n-th decade if there are many; 1-2-5 within decades if few
    const int decades = static_cast<int>(std::floor(l1 + eps) - std::ceil(l0 - eps)) + 1;
    const int every = std::max(1, static_cast<int>(std::ceil(decades / static_cast<double>(std::max(1, target)))));
    const bool fine = (l1 - l0) < 2.0;
    for (int k = static_cast<int>(std::floor(l0)); k <= static_cast<int>(std::ceil(l1)); ++k) {
        const double d = std::pow(10.0, k);
        const double mults[] = {1, 2, 5};
        for (double m : mults) {
            if (m != 1 && !fine) continue;
            if (m == 1 && !fine && k % every != 0) continue;
            const double v = m * d;
            if (v >= lo * (1 - eps) && v <= hi * (1 + eps)) ticks.push_back(v);
        }
    }
    return ticks;
}

PlotTransform plot_transform(const PixelRect& rect, const PlotSpec& spec, float font_px) {
    return placed_layout(rect, spec, font_px).transform;
}

PlotTransform draw_plot(ImDrawList* dl, const PixelRect& rect, const PlotSpec& spec,
                        float font_px) {
    const Layout L = placed_layout(rect, spec, font_px);
    const PlotTransform& T = L.transform;
    const float px = L.px;
    const PixelRect& A = T.area;

    dl->PushClipRect(ImVec2(rect.x0, rect.y0), ImVec2(rect.x1, rect.y1), true);
    if (spec.background)
        dl->AddRectFilled(ImVec2(rect.x0, rect.y0), ImVec2(rect.x1, rect.y1), IM_COL32_WHITE);

    // grid (minor decades on log axes, lighter) then ticks and their numbers
    if (T.log_y)
        for (int k = static_cast<int>(std::floor(std::log10(T.y0))); k <= std::ceil(std::log10(T.y1)); ++k)
            for (int m = 2; m <= 9; ++m) {
                const double v = m * std::pow(10.0, k);
                if (v > T.y0 && v < T.y1) line(dl, ImVec2(A.x0, snap(T.pixel_y(v))), ImVec2(A.x1, snap(T.pixel_y(v))), kMinorGrid);
            }
    if (T.log_x)
        for (int k = static_cast<int>(std::floor(std::log10(T.x0))); k <= std::ceil(std::log10(T.x1)); ++k)
            for (int m = 2; m <= 9; ++m) {
                const double v = m * std::pow(10.0, k);
                if (v > T.x0 && v < T.x1) line(dl, ImVec2(snap(T.pixel_x(v)), A.y0), ImVec2(snap(T.pixel_x(v)), A.y1), kMinorGrid);
            }
    const float tick = std::round(px * 0.35f);
    const auto& ylabels = L.ylabels;
    for (std::size_t i = 0; i < L.yticks.size(); ++i) {
        const float y = snap(T.pixel_y(L.yticks[i]));
        line(dl, ImVec2(A.x0, y), ImVec2(A.x1, y), kGrid);
        line(dl, ImVec2(A.x0 - tick, y), ImVec2(A.x0, y), kInk);
        const ImVec2 s = text_size(px, ylabels[i]);
        add_text(dl, px, ImVec2(A.x0 - tick - px * 0.25f - s.x, y - s.y / 2), kInk, ylabels[i]);
    }
    const auto& xlabels = L.xlabels;
    for (std::size_t i = 0; i < L.xticks.size(); ++i) {
        const float x = snap(T.pixel_x(L.xticks[i]));
        line(dl, ImVec2(x, A.y0), ImVec2(x, A.y1), kGrid);
        line(dl, ImVec2(x, A.y1), ImVec2(x, A.y1 + tick), kInk);
        const ImVec2 s = text_size(px, xlabels[i]);
        add_text(dl, px, ImVec2(x - s.x / 2, A.y1 + tick + px * 0.1f), kInk, xlabels[i]);
    }

    // curves, clipped to the data area
    dl->PushClipRect(ImVec2(A.x0, A.y0), ImVec2(A.x1, A.y1), true);
    std::vector<ImU32> colors;
    int next = 0;
    for (const auto& c : spec.curves)
        colors.push_back(c.color ? c.color : kPalette[next++ % 10]);
    for (std::size_t ci = 0; ci < spec.curves.size(); ++ci) {
        const PlotCurve& c = spec.curves[ci];
        const std::size_t n = std::min({c.x.size(), c.y.size(), c.lower.size(), c.upper.size()});
        if (n < 2) continue;
        // band: one convex quad per interval; antialiased fill would seam them
        const ImDrawListFlags flags = dl->Flags;
        dl->Flags &= ~ImDrawListFlags_AntiAliasedFill;
        const ImU32 band = (colors[ci] & ~IM_COL32_A_MASK) | (IM_COL32(0, 0, 0, 60) & IM_COL32_A_MASK);
        for (std::size_t i = 0; i + 1 < n; ++i) {
            const ImVec2 a = T.to_pixel(c.x[i], c.lower[i]), b = T.to_pixel(c.x[i + 1], c.lower[i + 1]);
            const ImVec2 d = T.to_pixel(c.x[i], c.upper[i]), e = T.to_pixel(c.x[i + 1], c.upper[i + 1]);
            if (!std::isfinite(a.x + a.y + b.x + b.y + d.x + d.y + e.x + e.y)) continue;
            dl->AddQuadFilled(a, b, e, d, band);
        }
        dl->Flags = flags;
    }
    // error bars: a vertical segment with caps at each point
    for (std::size_t ci = 0; ci < spec.curves.size(); ++ci) {
        const PlotCurve& c = spec.curves[ci];
        const std::size_t n = std::min({c.x.size(), c.err_low.size(), c.err_high.size()});
        const float cap = std::round(px * 0.45f);
        const float th = std::max(1.5f, c.thickness * 0.75f);
        for (std::size_t i = 0; i < n; ++i) {
            const ImVec2 a = T.to_pixel(c.x[i], c.err_low[i]), b = T.to_pixel(c.x[i], c.err_high[i]);
            if (!std::isfinite(a.x + a.y + b.x + b.y)) continue;
            line(dl, a, b, colors[ci], th);
            line(dl, ImVec2(a.x - cap, a.y), ImVec2(a.x + cap, a.y), colors[ci], th);
            line(dl, ImVec2(b.x - cap, b.y), ImVec2(b.x + cap, b.y), colors[ci], th);
        }
    }
    std::vector<ImVec2> pts;
    for (std::size_t ci = 0; ci < spec.curves.size(); ++ci) {
        const PlotCurve& c = spec.curves[ci];
        const std::size_t n = std::min(c.x.size(), c.y.size());
        if (c.point_radius > 0.0f)
            for (std::size_t i = 0; i < n; ++i) {
                const ImVec2 p = T.to_pixel(c.x[i], c.y[i]);
                if (std::isfinite(p.x) && std::isfinite(p.y)) dl->AddCircleFilled(p, c.point_radius, colors[ci], 16);
            }
        if (!c.line) continue;
        auto flush = [&] {
            if (pts.size() >= 2) {
                if (c.dashed) dashed_polyline(dl, pts, colors[ci], c.thickness, px * 0.7f, px * 0.45f);
                else dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), colors[ci], 0, c.thickness);
            }
            pts.clear();
        };
        for (std::size_t i = 0; i < n; ++i) {
            const ImVec2 p = T.to_pixel(c.x[i], c.y[i]);
            if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
                flush();
                continue;
            }
            // skip points that land on the previous pixel: long series stay cheap
            if (!pts.empty() && std::abs(p.x - pts.back().x) < 0.5f && std::abs(p.y - pts.back().y) < 0.5f &&
                i + 1 < n)
                continue;
            pts.push_back(p);
        }
        flush();
    }

    // reference lines and markers; labels on a white backing, kept off the
    // legend, each other and the marker lines
    const float small = std::round(px * 0.85f);
    std::vector<PixelRect> taken;
    if (T.legend.width() > 0 && !T.legend_outside) taken.push_back(T.legend);
    auto overlaps = [&](const PixelRect& r) {
        for (const auto& t : taken)
            if (r.x0 < t.x1 && r.x1 > t.x0 && r.y0 < t.y1 && r.y1 > t.y0) return true;
        return false;
    };
    std::vector<float> marker_x;
    for (const auto& m : spec.markers) {
        const double xx = T.pixel_x(m.x);
        if (std::isfinite(xx)) marker_x.push_back(snap(xx));
    }
    auto backed_text = [&](const PixelRect& r, ImU32 col, const std::string& text) {
        dl->AddRectFilled(ImVec2(r.x0 - 2, r.y0 - 1), ImVec2(r.x1 + 2, r.y1 + 1), IM_COL32(255, 255, 255, 225));
        add_text(dl, small, ImVec2(r.x0, r.y0), col, text);
        taken.push_back({r.x0 - 2, r.y0 - 1, r.x1 + 2, r.y1 + 1});
    };
    std::vector<std::pair<PixelRect, std::pair<ImU32, std::string>>> pending;
    for (const auto& r : spec.ref_lines) {
        const double yy = T.pixel_y(r.y);
        if (!std::isfinite(yy)) continue;
        const float y = snap(yy);
        const ImU32 col = r.color ? r.color : kRefDefault;
        add_dashed_line(dl, ImVec2(A.x0, y), ImVec2(A.x1, y), col, 1.5f, px * 0.6f, px * 0.4f);
        if (r.label.empty()) continue;
        const std::string label = typeset(r.label);
        const ImVec2 s = text_size(small, label);
        // the right end unless a marker line or the legend crosses it there
        PixelRect best{};
        bool found = false;
        for (const float at_x : {A.x1 - s.x - px * 0.4f, A.x0 + px * 0.4f})
            for (const float at_y : {y - s.y - 3, y + 3}) {
                const PixelRect box{at_x, at_y, at_x + s.x, at_y + s.y};
                bool crossed = overlaps(box);
                for (float mx : marker_x) crossed = crossed || (mx > box.x0 - 4 && mx < box.x1 + 4);
                if (!crossed && !found) best = box, found = true;
            }
        if (!found) best = {A.x1 - s.x - px * 0.4f, y - s.y - 3, A.x1 - px * 0.4f, y - 3};
        pending.push_back({best, {col, label}});
        taken.push_back(best);
    }
    for (const auto& m : spec.markers) {
        const double xx = T.pixel_x(m.x);
        if (!std::isfinite(xx)) continue;
        const float x = snap(xx);
        const ImU32 col = m.color ? m.color : kMarkerDefault;
        add_dashed_line(dl, ImVec2(x, A.y0), ImVec2(x, A.y1), col, 1.5f, px * 0.6f, px * 0.4f);
        if (m.label.empty()) continue;
        const std::string label = typeset(m.label);
        const ImVec2 s = text_size(small, label);
        float tx = x + px * 0.3f;
        if (tx + s.x > A.x1 - 2) tx = x - px * 0.3f - s.x;  // no room right: to the left
        PixelRect box{tx, A.y0 + px * 0.3f, tx + s.x, A.y0 + px * 0.3f + s.y};
        while (overlaps(box) && box.y1 + s.y < A.y1) box.y0 += s.y * 0.5f, box.y1 += s.y * 0.5f;  // below the legend
        pending.push_back({box, {col, label}});
        taken.push_back(box);
    }
    std::vector<PixelRect> drawn_labels;
    for (const auto& p : pending) {
        backed_text(p.first, p.second.first, p.second.second);
        drawn_labels.push_back(p.first);
    }
    dl->PopClipRect();

    // frame, legend, labels, title
    const ImVec2 frame[4] = {ImVec2(A.x0 - 0.5f, A.y0 - 0.5f), ImVec2(A.x1 + 0.5f, A.y0 - 0.5f),
                             ImVec2(A.x1 + 0.5f, A.y1 + 0.5f), ImVec2(A.x0 - 0.5f, A.y1 + 0.5f)};
    dl->AddPolyline(frame, 4, kInk, ImDrawFlags_Closed, 1.0f);

    const LegendBox lb = legend_box(spec, px, ImGui::GetIO().Fonts->IsBuilt());
    if (!lb.shown.empty() && T.legend.width() > 0) {
        const float x0 = T.legend.x0, y0 = T.legend.y0, x1 = T.legend.x1, y1 = T.legend.y1;
        dl->AddRectFilled(ImVec2(x0, y0), ImVec2(x1, y1), IM_COL32(255, 255, 255, 230), 3.0f);
        dl->AddRect(ImVec2(x0, y0), ImVec2(x1, y1), IM_COL32(190, 190, 190, 255), 3.0f);
        for (std::size_t k = 0; k < lb.shown.size(); ++k) {
            const PlotCurve& c = spec.curves[lb.shown[k]];
            const float ty = y0 + lb.pad + lb.row * k;
            const float ly = std::round(ty + lb.small * 0.55f) + 0.5f;
            const ImVec2 a(x0 + lb.pad, ly), b(x0 + lb.pad + lb.sample, ly);
            if (c.line && c.dashed) dashed_polyline(dl, {a, b}, colors[lb.shown[k]], c.thickness, px * 0.7f * 0.6f, px * 0.45f * 0.6f);
            else if (c.line) line(dl, a, b, colors[lb.shown[k]], c.thickness);
            if (c.point_radius > 0.0f)
                dl->AddCircleFilled(ImVec2(x0 + lb.pad + lb.sample / 2, ly), c.point_radius, colors[lb.shown[k]], 16);
            add_text(dl, lb.small, ImVec2(x0 + lb.pad * 2 + lb.sample, ty), kInk, typeset(c.name));
        }
    }
    // common powers of ten of the tick numbers: at the axes' far ends
    if (L.yexp != 0) add_text(dl, px, ImVec2(A.x0, A.y0 - px * 1.25f), kInk, power_of_ten(L.yexp));
    if (L.xexp != 0) {
        const std::string m = power_of_ten(L.xexp);
        add_text(dl, px, ImVec2(A.x1 - text_size(px, m).x, A.y1 + px * 1.6f), kInk, m);
    }
    if (!spec.x.label.empty()) {
        const std::string label = typeset(spec.x.label);
        const ImVec2 s = text_size(px, label);
        add_text(dl, px, ImVec2((A.x0 + A.x1) / 2 - s.x / 2, rect.y1 - std::round(px * 0.6f) - s.y), kInk, label);
    }
    if (!spec.y.label.empty())
        add_text_vertical(dl, px, ImVec2(rect.x0 + std::round(px * 0.6f) + px * 0.6f, (A.y0 + A.y1) / 2), kInk,
                          typeset(spec.y.label));
    if (!spec.title.empty()) {
        const float tp = std::round(px * 1.25f);
        const std::string title = typeset(spec.title);
        const ImVec2 s = text_size(tp, title);
        add_text(dl, tp, ImVec2((A.x0 + A.x1) / 2 - s.x / 2, rect.y0 + std::round(px * 0.6f)), kInk, title);
    }
    dl->PopClipRect();
    PlotTransform out = T;
    out.labels = drawn_labels;
    return out;
}

}  // namespace pb::render
