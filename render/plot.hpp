// 2D line plots drawn through an ImGui draw list: axes with nice ticks
// (1/2/5 x 10^k, or decades on log axes) or given ticks with labels
// (categories), grid, labelled axes with units, curves with optional shaded
// spread bands, error bars and dots, a legend, dashed horizontal reference
// lines and labelled vertical markers. The same code draws PNG
// plots off-screen and live plots in the window.
#pragma once

#include <imgui.h>

#include <cmath>
#include <string>
#include <vector>

namespace pb::render {

struct PixelRect {
    float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // continuous pixels, y down
    float width() const { return x1 - x0; }
    float height() const { return y1 - y0; }
};

struct PlotAxis {
    std::string label;         // with the unit, e.g. "t (s)"
    bool log = false;          // log10 scale; values <= 0 are skipped
    double min = NAN, max = NAN;  // NaN: from the data
};

// Given ticks (e.g. categories at 0 .. n-1) instead of nice ones; those inside
// the axis range are drawn. Labels: same length as `at`, or empty (numbers).
struct PlotTicks {
    std::vector<double> at;
    std::vector<std::string> labels;
};

struct PlotCurve {
    std::string name;            // legend entry ("" : not in the legend)
    std::vector<double> x, y;    // same length; non-finite y breaks the line
    std::vector<double> lower, upper;  // optional spread band (both or neither, same length as x)
    ImU32 color = 0;             // 0: the next palette colour
    float thickness = 2.0f;      // px
    // Optional error bars (both or neither, same length as x): a vertical
    // segment from err_low[i] to err_high[i] at x[i], with short caps.
    std::vector<double> err_low, err_high;
    float point_radius = 0.0f;   // px; > 0: a filled dot at every point
    bool dashed = false;         // a dashed line (e.g. a curve drawn over another it may coincide with)
    bool line = true;            // false: no line through the points (dots and bars only)
};

struct PlotRefLine {  // horizontal, dashed, across the plot
    double y = 0.0;
    std::string label;     // drawn at the right end, e.g. "0.2"
    ImU32 color = 0;       // 0: dark grey
};

struct PlotMarker {  // vertical, dashed, with a label at its top
    double x = 0.0;
    std::string label;     // e.g. "tau = 12.3 s"
    ImU32 color = 0;       // 0: dark red
};

struct PlotSpec {
    std::string title;
    PlotAxis x, y;
    std::vector<PlotCurve> curves;
    std::vector<PlotRefLine> ref_lines;
    std::vector<PlotMarker> markers;
    bool legend = true;
    bool background = true;   // fill the rect white first
    PlotTicks x_ticks, y_ticks;  // empty: nice ticks
};

// The data -> pixel mapping of one drawn plot.
struct PlotTransform {
    PixelRect area;                // the data area, px
    double x0 = 0, x1 = 1;         // axis limits, data units (not log10)
    double y0 = 0, y1 = 1;
    bool log_x = false, log_y = false;
    PixelRect legend;              // where the legend went (all zero: none)
    bool legend_outside = false;   // right of the data area: no corner was free of curves
    std::vector<PixelRect> labels; // reference-line and marker labels as drawn (draw_plot only)

    // Continuous pixel coordinates (pixel (i, j) covers [i, i+1) x [j, j+1)).
    ImVec2 to_pixel(double x, double y) const;
    double pixel_x(double x) const;
    double pixel_y(double y) const;
};

// Text size a plot uses for a rect when none is given.
float plot_font_px(const PixelRect& rect);

// The transform draw_plot will use (pure: no ImGui context needed).
// font_px 0: plot_font_px(rect).
PlotTransform plot_transform(const PixelRect& rect, const PlotSpec& spec, float font_px = 0);

// Draws the plot into rect and returns its transform. Needs a current ImGui
// context with a built font atlas (any context: window or off-screen).
PlotTransform draw_plot(ImDrawList* dl, const PixelRect& rect, const PlotSpec& spec,
                        float font_px = 0);

// Tick positions over [lo, hi]: multiples of 1, 2 or 5 x 10^k, about
// `target` of them; on a log axis, powers of ten (with 2 and 5 when the range
// spans less than two decades).
std::vector<double> nice_ticks(double lo, double hi, int target, bool log);
// Tick labels, one format per axis: the same number of decimals for all; on a
// linear axis whose numbers are very large or small, mantissas of a common
// power of ten, which goes to *exponent (if given; else "2.0e-09" labels).
std::vector<std::string> format_ticks(const std::vector<double>& ticks, bool log, int* exponent = nullptr);
// The step nice_ticks uses on a linear axis.
double nice_step(double span, int target);

}  // namespace pb::render
