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

std::string linear_label(double v, double step) {
    char buf[64];
    if (std::abs(v) < step * 1e-6) v = 0.0;  // no "-0" or "1e-17"
    if (std::abs(v) >= 1e5 || step < 1e-4) {
        std::snprintf(buf, sizeof buf, "%.3g", v);
    } else {
        const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
        std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    }
    return buf;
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

std::vector<std::string> tick_labels(const std::vector<double>& ticks, bool log) {
    std::vector<std::string> out;
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
    for (double t : ticks) out.push_back(log ? log_label(t) : linear_label(t, step));
    return out;
}

// Estimated width of a tick label: digits of DejaVu Sans / ProggyClean are
// about 0.64 em; estimating keeps plot_transform free of ImGui.
float estimate_width(const std::string& s, float px) { return 0.64f * px * s.size(); }

struct Layout {
    PlotTransform transform;
    std::vector<double> xticks, yticks;
    std::vector<std::string> xlabels, ylabels;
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
        labels.push_back(i < given.labels.size() ? given.labels[i] : tick_labels({v}, log).front());
    }
}

Layout layout(const PixelRect& rect, const PlotSpec& spec, float font_px) {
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
        L.ylabels = tick_labels(L.yticks, T.log_y);
    } else {
        custom_ticks(spec.y_ticks, T.log_y, T.log_y ? std::pow(10.0, ay0) : ay0, T.log_y ? std::pow(10.0, ay1) : ay1, L.yticks,
                     L.ylabels);
    }
    float ylabel_w = 0;
    for (const auto& s : L.ylabels) ylabel_w = std::max(ylabel_w, estimate_width(s, px));
    const float left = pad + (spec.y.label.empty() ? 0.0f : px * 1.5f) + ylabel_w + tick + px * 0.3f;
    const float right = pad + px * 1.2f;
    T.area.x0 = std::round(rect.x0 + left);
    T.area.x1 = std::round(rect.x1 - right);
    if (T.area.x1 <= T.area.x0) T.area.x1 = T.area.x0 + 1;
    const int xtarget = std::max(2, static_cast<int>(T.area.width() / (px * 6.0f)));
    if (spec.x_ticks.at.empty()) {
        L.xticks = nice_ticks(T.log_x ? std::pow(10.0, ax0) : ax0, T.log_x ? std::pow(10.0, ax1) : ax1,
                              xtarget, T.log_x);
        L.xlabels = tick_labels(L.xticks, T.log_x);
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
    return layout(rect, spec, font_px).transform;
}

PlotTransform draw_plot(ImDrawList* dl, const PixelRect& rect, const PlotSpec& spec,
                        float font_px) {
    const Layout L = layout(rect, spec, font_px);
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
            if (pts.size() >= 2) dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), colors[ci], 0, c.thickness);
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

    // reference lines and markers; their label boxes steer the legend away
    const float small = std::round(px * 0.85f);
    std::vector<PixelRect> labels;
    for (const auto& r : spec.ref_lines) {
        const double yy = T.pixel_y(r.y);
        if (!std::isfinite(yy)) continue;
        const float y = snap(yy);
        const ImU32 col = r.color ? r.color : kRefDefault;
        add_dashed_line(dl, ImVec2(A.x0, y), ImVec2(A.x1, y), col, 1.5f, px * 0.6f, px * 0.4f);
        if (!r.label.empty()) {
            const ImVec2 s = text_size(small, r.label);
            const ImVec2 at(A.x1 - s.x - px * 0.3f, y - s.y - 2);
            add_text(dl, small, at, col, r.label);
            labels.push_back({at.x, at.y, at.x + s.x, at.y + s.y});
        }
    }
    for (const auto& m : spec.markers) {
        const double xx = T.pixel_x(m.x);
        if (!std::isfinite(xx)) continue;
        const float x = snap(xx);
        const ImU32 col = m.color ? m.color : kMarkerDefault;
        add_dashed_line(dl, ImVec2(x, A.y0), ImVec2(x, A.y1), col, 1.5f, px * 0.6f, px * 0.4f);
        if (!m.label.empty()) {
            const ImVec2 s = text_size(small, m.label);
            float tx = x + px * 0.3f;
            if (tx + s.x > A.x1 - 2) tx = x - px * 0.3f - s.x;  // no room right: to the left
            const float ty = A.y0 + px * 0.3f;
            dl->AddRectFilled(ImVec2(tx - 2, ty - 1), ImVec2(tx + s.x + 2, ty + s.y + 1), IM_COL32(255, 255, 255, 210));
            add_text(dl, small, ImVec2(tx, ty), col, m.label);
            labels.push_back({tx, ty, tx + s.x, ty + s.y});
        }
    }
    dl->PopClipRect();

    // frame, legend, labels, title
    const ImVec2 frame[4] = {ImVec2(A.x0 - 0.5f, A.y0 - 0.5f), ImVec2(A.x1 + 0.5f, A.y0 - 0.5f),
                             ImVec2(A.x1 + 0.5f, A.y1 + 0.5f), ImVec2(A.x0 - 0.5f, A.y1 + 0.5f)};
    dl->AddPolyline(frame, 4, kInk, ImDrawFlags_Closed, 1.0f);

    if (spec.legend) {
        std::vector<std::size_t> shown;
        float w = 0;
        for (std::size_t i = 0; i < spec.curves.size(); ++i)
            if (!spec.curves[i].name.empty()) {
                shown.push_back(i);
                w = std::max(w, text_size(small, spec.curves[i].name).x);
            }
        if (!shown.empty()) {
            const float row = std::round(small * 1.35f), sample = small * 1.8f, pad = small * 0.5f;
            const float lw = pad * 3 + sample + w;
            const float lh = pad * 2 + row * shown.size() - (row - small);
            // the corner that hides the fewest curve points and labels
            const float inset = px * 0.6f;
            const ImVec2 corners[4] = {ImVec2(A.x1 - inset - lw, A.y0 + inset), ImVec2(A.x0 + inset, A.y0 + inset),
                                       ImVec2(A.x1 - inset - lw, A.y1 - inset - lh),
                                       ImVec2(A.x0 + inset, A.y1 - inset - lh)};
            int best = 0;
            long best_cost = -1;
            for (int k = 0; k < 4; ++k) {
                const PixelRect box{corners[k].x, corners[k].y, corners[k].x + lw, corners[k].y + lh};
                auto inside = [&](ImVec2 p) { return p.x >= box.x0 && p.x <= box.x1 && p.y >= box.y0 && p.y <= box.y1; };
                long cost = 0;
                for (const auto& c : spec.curves) {
                    const std::size_t n = std::min(c.x.size(), c.y.size());
                    const std::size_t stride = std::max<std::size_t>(1, n / 400);
                    for (std::size_t i = 0; i < n; i += stride) {
                        if (inside(T.to_pixel(c.x[i], c.y[i]))) ++cost;
                        if (i < c.lower.size() && inside(T.to_pixel(c.x[i], c.lower[i]))) ++cost;
                        if (i < c.upper.size() && inside(T.to_pixel(c.x[i], c.upper[i]))) ++cost;
                    }
                }
                for (const auto& l : labels)
                    if (l.x0 < box.x1 && l.x1 > box.x0 && l.y0 < box.y1 && l.y1 > box.y0) cost += 1000;
                if (best_cost < 0 || cost < best_cost) {
                    best_cost = cost;
                    best = k;
                }
            }
            const float x0 = corners[best].x, y0 = corners[best].y;
            const float x1 = x0 + lw, y1 = y0 + lh;
            dl->AddRectFilled(ImVec2(x0, y0), ImVec2(x1, y1), IM_COL32(255, 255, 255, 230), 3.0f);
            dl->AddRect(ImVec2(x0, y0), ImVec2(x1, y1), IM_COL32(190, 190, 190, 255), 3.0f);
            for (std::size_t k = 0; k < shown.size(); ++k) {
                const PlotCurve& c = spec.curves[shown[k]];
                const float ty = y0 + pad + row * k;
                const float ly = std::round(ty + small * 0.55f) + 0.5f;
                if (c.line)
                    line(dl, ImVec2(x0 + pad, ly), ImVec2(x0 + pad + sample, ly), colors[shown[k]], c.thickness);
                if (c.point_radius > 0.0f)
                    dl->AddCircleFilled(ImVec2(x0 + pad + sample / 2, ly), c.point_radius, colors[shown[k]], 16);
                add_text(dl, small, ImVec2(x0 + pad * 2 + sample, ty), kInk, c.name);
            }
        }
    }
    if (!spec.x.label.empty()) {
        const ImVec2 s = text_size(px, spec.x.label);
        add_text(dl, px, ImVec2((A.x0 + A.x1) / 2 - s.x / 2, rect.y1 - std::round(px * 0.6f) - s.y), kInk,
                 spec.x.label);
    }
    if (!spec.y.label.empty())
        add_text_vertical(dl, px, ImVec2(rect.x0 + std::round(px * 0.6f) + px * 0.6f, (A.y0 + A.y1) / 2), kInk,
                          spec.y.label);
    if (!spec.title.empty()) {
        const float tp = std::round(px * 1.25f);
        const ImVec2 s = text_size(tp, spec.title);
        add_text(dl, tp, ImVec2((A.x0 + A.x1) / 2 - s.x / 2, rect.y0 + std::round(px * 0.6f)), kInk, spec.title);
    }
    dl->PopClipRect();
    return T;
}

}  // namespace pb::render
